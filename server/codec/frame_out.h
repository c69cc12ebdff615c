/* The output buffer of the server-message writers (frame_json.c, frame_spatial.c): snprintf
 * into the caller's buffer, one pass, no allocation; "full" remembers that something did not
 * fit. Internal to server/codec. */
#ifndef MMSIM_FRAME_OUT_H
#define MMSIM_FRAME_OUT_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "codec/frame.h"

/* ---- output buffer ------------------------------------------------------------------------ */

typedef struct Out {
  char *p;
  size_t len, cap;
  int full;                           /* something did not fit */
} Out;

static inline void put(Out *o, const char *s, size_t n) {
  if (o->full || o->len + n >= o->cap) { o->full = 1; return; }
  memcpy(o->p + o->len, s, n);
  o->len += n;
  o->p[o->len] = '\0';
}
static inline void puts_(Out *o, const char *s) { put(o, s, strlen(s)); }

static inline void putf(Out *o, const char *fmt, ...) {
  if (o->full) return;
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(o->p + o->len, o->cap - o->len, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= o->cap - o->len) { o->full = 1; o->p[o->len] = '\0'; return; }
  o->len += (size_t)n;
}

/* a number (JSON has no NaN: null, which the schema rejects, so a test notices) */
static inline void put_num(Out *o, double v) {
  if (isfinite(v)) putf(o, "%.9g", v);
  else puts_(o, "null");
}
static inline void put_nums(Out *o, const double *v, int n, double scale) {
  put(o, "[", 1);
  for (int i = 0; i < n; i++) {
    if (i) put(o, ",", 1);
    put_num(o, v[i] * scale);
  }
  put(o, "]", 1);
}
/* {"kp":[...],"kd":[...]}: n gains of each */
static inline void put_kpkd(Out *o, const double *kp, const double *kd, int n) {
  puts_(o, "{\"kp\":");
  put_nums(o, kp, n, 1.0);
  puts_(o, ",\"kd\":");
  put_nums(o, kd, n, 1.0);
  put(o, "}", 1);
}
static inline void put_bools(Out *o, const unsigned char *v, int n) {
  put(o, "[", 1);
  for (int i = 0; i < n; i++) puts_(o, v[i] ? (i ? ",true" : "true") : (i ? ",false" : "false"));
  put(o, "]", 1);
}

/* length of the well-formed UTF-8 sequence at s (at most n bytes), 0 if malformed */
static inline size_t utf8_seq(const unsigned char *s, size_t n) {
  unsigned c = s[0];
  size_t k;
  unsigned cp;
  if (c < 0x80) return 1;
  if (c >= 0xC2 && c <= 0xDF) { k = 1; cp = c & 0x1F; }
  else if (c >= 0xE0 && c <= 0xEF) { k = 2; cp = c & 0x0F; }
  else if (c >= 0xF0 && c <= 0xF4) { k = 3; cp = c & 0x07; }
  else return 0;
  if (k >= n) return 0;
  for (size_t j = 1; j <= k; j++) {
    if ((s[j] & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (s[j] & 0x3F);
  }
  if ((k == 2 && cp < 0x800) || (k == 3 && (cp < 0x10000 || cp > 0x10FFFF)) ||
      (cp >= 0xD800 && cp <= 0xDFFF))
    return 0;
  return k + 1;
}

/* a JSON string; malformed UTF-8 becomes U+FFFD so the text frame stays valid */
static inline void put_str(Out *o, const char *str) {
  const unsigned char *s = (const unsigned char *)(str ? str : "");
  size_t n = strlen((const char *)s);
  put(o, "\"", 1);
  for (size_t i = 0; i < n;) {
    unsigned c = s[i];
    if (c == '"' || c == '\\') { char b[2] = {'\\', (char)c}; put(o, b, 2); i++; }
    else if (c < 0x20) { putf(o, "\\u%04x", c); i++; }
    else {
      size_t k = utf8_seq(s + i, n - i);
      if (k == 0) { puts_(o, "\\ufffd"); i++; }
      else { put(o, (const char *)s + i, k); i += k; }
    }
  }
  put(o, "\"", 1);
}

static inline int finish(Out *o) { return o->full ? -1 : (int)o->len; }

static inline Out out_init(char *buf, size_t cap) {
  Out o = {buf, 0, cap, cap == 0};
  if (cap) buf[0] = '\0';
  return o;
}

/* the robot of a hello (frame_spatial.c): given, or the paper's from the planar parameters */
void codec_put_robot(Out *o, const Robot *given, const ModelParams *p);
/* the hello of a spatial room (frame_spatial.c; codec_encode_hello calls it for h->spatial) */
int codec_encode_spatial_hello(char *buf, size_t cap, const HelloInfo *h);
/* hello from "rates" to the room's run state, no closing brace (frame_json.c) */
void codec_put_hello_tail(Out *o, const HelloInfo *h);
/* ,"catenary":[{"cable", "shape": 17 points, "sag", "T_B", "L0", "slack"}] of a frame's
 * catenary cables, inside its "cables" object, and of its lumped cables ("model": "lumped", the
 * shape their N + 1 nodes); nothing for a robot without them (catenary_json.c) */
void codec_put_catenary_frame(Out *o, const Robot *r, const SpatialFrame *f);
/* the waypoints of a spatial move by body, as set_trajectory's body-named form: p [x, y(, z)] (m)
 * and rotation_deg (a number about z in 2-D, the rotation vector in 3-D) of every body
 * (frame_spatial.c) */
void codec_put_body_waypoints(Out *o, const SpatialMove *mv, const Robot *r);
/* the members of a spatial room's gains_changed event (frame_spatial.c) */
void codec_put_spatial_gains_event(Out *o, const Event *e);

#endif
