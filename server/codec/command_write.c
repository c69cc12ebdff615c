/* Writing a parsed command back as mmsim.v1 JSON (recordings, command_record.h): the inverse
 * of codec_parse_command, exact to the last bit of every number. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "codec/command.h"
#include "codec/command_internal.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef struct Buf {
  char *p;
  size_t len, cap;
  int full;
} Buf;

static void bputf(Buf *b, const char *fmt, ...) {
  if (b->full) return;
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(b->p + b->len, b->cap - b->len, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= b->cap - b->len) { b->full = 1; return; }
  b->len += (size_t)n;
}

/* a JSON string (a body name: UTF-8 passes through, quotes, backslashes, controls escaped) */
static void bstr(Buf *b, const char *str) {
  bputf(b, "\"");
  for (const unsigned char *c = (const unsigned char *)str; *c; c++) {
    if (*c == '"' || *c == '\\') bputf(b, "\\%c", *c);
    else if (*c < 0x20) bputf(b, "\\u%04x", *c);
    else bputf(b, "%c", *c);
  }
  bputf(b, "\"");
}

/* the degrees that the parser's `deg * DEG` turns back into exactly rad */
static double exact_deg(double rad) {
  double d0 = rad / DEG, up = d0, down = d0;
  if (d0 * DEG == rad) return d0;
  for (int k = 0; k < 16; k++) {
    up = nextafter(up, INFINITY);
    down = nextafter(down, -INFINITY);
    if (up * DEG == rad) return up;
    if (down * DEG == rad) return down;
  }
  return d0;   /* not reached for angles that came through the parser */
}

static void bpose(Buf *b, const char *key, const double X[3], const char *ang) {
  bputf(b, ",\"%s\":{\"x\":%.17g,\"y\":%.17g,\"%s_deg\":%.17g}", key, X[0], X[1], ang, exact_deg(X[2]));
}

/* the body-named waypoints as given (the "[" is written), "]" closed */
static void bbody_traj(Buf *b, const BodyTraj *bt) {
  int at = 0;
  for (int i = 0; i < bt->n; i++) {
    bputf(b, "%s{\"t\":%.17g,\"bodies\":{", i ? "," : "", bt->t[i]);
    for (int first = 1; at < bt->n_poses && bt->pose[at].wp == i; at++, first = 0) {
      const BodyPose *ps = &bt->pose[at];
      if (!first) bputf(b, ",");
      bstr(b, bt->names[ps->name]);
      bputf(b, ":{");
      if (ps->np) {
        bputf(b, "\"p\":[");
        for (int k = 0; k < ps->np; k++) bputf(b, k ? ",%.17g" : "%.17g", ps->p[k]);
        bputf(b, "]%s", ps->nrot ? "," : "");
      }
      if (ps->nrot == 1) bputf(b, "\"rotation_deg\":%.17g", ps->rot_deg[0]);
      if (ps->nrot == 3) bputf(b, "\"rotation_deg\":[%.17g,%.17g,%.17g]", ps->rot_deg[0], ps->rot_deg[1], ps->rot_deg[2]);
      bputf(b, "}");
    }
    bputf(b, "}}");
  }
  bputf(b, "]");
}

/* a command of a table (command_fields.c), its counts from six and planar gains from g (a
 * command the room built may not have them); numbers as the shortest text that reads back */
static int table_json(const FieldTable *t, const Command *c, char *buf, size_t cap) {
  Command *w = malloc(sizeof *w);   /* 9 kB: not on the stack */
  FieldsCtx ctx = {.items = 1};
  if (!w) return -1;
  *w = *c;
  if (w->type == CMD_SET_GAINS) {
    w->u.gains.nkp = w->u.gains.nkd = w->u.gains.six ? 6 : 3;
    if (!w->u.gains.six) {
      memcpy(w->u.gains.sg.kp, w->u.gains.g.kp, sizeof w->u.gains.g.kp);
      memcpy(w->u.gains.sg.kd, w->u.gains.g.kd, sizeof w->u.gains.g.kd);
    }
  }
  if (w->type == CMD_DISTURBANCE) w->u.dist.n_F = w->u.dist.n_sigma = w->u.dist.six ? 6 : 3;
  cJSON *o = fields_write(t, w, &ctx);
  free(w);
  char *text = o && codec_exact_numbers(o) == 0 ? cJSON_PrintUnformatted(o) : NULL;
  cJSON_Delete(o);
  if (!text) return -1;
  size_t n = strlen(text);
  int rc = n < cap ? (memcpy(buf, text, n + 1), (int)n) : -1;
  cJSON_free(text);
  return rc;
}

int codec_command_to_json(const Command *c, char *buf, size_t cap) {
  Buf b = {buf, 0, cap, cap == 0};
  const char *name = codec_command_name(c->type);
  const FieldTable *t = codec_command_table(c->type);
  if (!name || cap == 0 || c->type == CMD_AUTH) return -1;   /* a token is a secret: never written anywhere */
  if (t) return table_json(t, c, buf, cap);
  buf[0] = '\0';
  bputf(&b, "{\"type\":\"%s\"", name);
  switch (c->type) {
    case CMD_SET_TRAJECTORY: {
      const Trajectory *tr = &c->u.traj.tr;
      bputf(&b, ",\"relative\":%s,\"waypoints\":[", c->u.traj.relative ? "true" : "false");
      if (c->u.traj.bodies) {
        bbody_traj(&b, &c->u.traj.bt);
        break;
      }
      for (int i = 0; i < tr->n; i++) {
        bputf(&b, "%s{\"t\":%.17g", i ? "," : "", tr->w[i].t);
        bpose(&b, "macro", tr->w[i].X, "phi");
        bpose(&b, "micro", tr->w[i].x, "psi");
        bputf(&b, "}");
      }
      bputf(&b, "]");
      break;
    }
    case CMD_SET_CONTROLLER:
      bputf(&b, ",\"controller\":%s", c->u.controller);
      break;
    default:
      break;
  }
  bputf(&b, "}");
  return b.full ? -1 : (int)b.len;
}
