/* The text checks of a client message before cJSON reads it: well-formed UTF-8, and JSON
 * exactly as RFC 8259 writes it. cJSON is lenient (leading zeros, "1.", a byte order mark,
 * trailing NULs, and a string with \u0000 cut short there), so the grammar is checked here,
 * naming the member where the text goes wrong. */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "codec/command.h"
#include "codec/command_internal.h"

#define DEPTH_MAX 32            /* nesting of objects and arrays in one message */

int codec_utf8_valid(const unsigned char *s, size_t n) {
  for (size_t i = 0; i < n;) {
    unsigned c = s[i], cp, k = c >= 0xC2 && c <= 0xDF ? 1 : c >= 0xE0 && c <= 0xEF ? 2 : c >= 0xF0 && c <= 0xF4 ? 3 : 0;
    if (c < 0x80) { i++; continue; }
    if (k == 0 || i + k >= n) return 0;
    cp = c & (0x3Fu >> k);   /* the lead byte's bits */
    for (size_t j = 1; j <= k; j++) {
      if ((s[i + j] & 0xC0) != 0x80) return 0;
      cp = (cp << 6) | (s[i + j] & 0x3F);
    }
    if ((k == 2 && cp < 0x800) || (k == 3 && (cp < 0x10000 || cp > 0x10FFFF)) || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
    i += k + 1;
  }
  return 1;
}

/* one open object or array: where its current member's key is, or its element index */
typedef struct Level {
  int is_array;
  int index;
  size_t key_at, key_len;       /* the raw key text (between its quotes) */
} Level;

typedef struct Scan {
  const char *p, *end, *buf;
  Level lv[DEPTH_MAX];
  int depth;
  CommandError *e;
} Scan;

/* the path of the value being read: "waypoints[1].macro.x" (keys with escapes as "?") */
static void path_of(const Scan *s, char *out, size_t cap) {
  size_t n = 0;
  out[0] = '\0';
  for (int i = 0; i < s->depth; i++) {
    const Level *l = &s->lv[i];
    const char *k = s->buf + l->key_at;
    int plain = l->key_len < 64 && !memchr(k, '\\', l->key_len), w;
    if (!l->is_array && l->key_len == 0) continue;   /* before an object's first key */
    w = l->is_array ? snprintf(out + n, cap - n, "[%d]", l->index)
                    : snprintf(out + n, cap - n, "%s%.*s", n ? "." : "", plain ? (int)l->key_len : 1, plain ? k : "?");
    if (w < 0 || (size_t)w >= cap - n) break;
    n += (size_t)w;
  }
}

static int bad(Scan *s, CommandErrorCode code, const char *fmt, ...) {
  char field[128], text[200];
  path_of(s, field, sizeof field);
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  if (n >= 0 && (size_t)n < sizeof text)
    snprintf(text + n, sizeof text - (size_t)n, " (at byte %zu)", (size_t)(s->p - s->buf));
  return codec_command_error(s->e, code, field, text);
}

static void skip_ws(Scan *s) {
  while (s->p < s->end && (*s->p == ' ' || *s->p == '\t' || *s->p == '\n' || *s->p == '\r')) s->p++;
}

static int is_digit(const Scan *s) { return s->p < s->end && *s->p >= '0' && *s->p <= '9'; }

static int hex4(const char *p, unsigned *out) {
  char h[5] = "";
  for (int i = 0; i < 4; i++)
    if (!isxdigit((unsigned char)(h[i] = p[i]))) return -1;
  *out = (unsigned)strtoul(h, NULL, 16);
  return 0;
}

/* a string from its opening quote; what says "key" or "string" in messages */
static int string(Scan *s, const char *what) {
  s->p++;
  while (s->p < s->end) {
    unsigned char c = (unsigned char)*s->p;
    if (c == '"') { s->p++; return 0; }
    if (c < 0x20) return bad(s, CERR_BAD_JSON, "a control character (0x%02x) in a %s: escape it", c, what);
    if (c != '\\') { s->p++; continue; }
    if (s->end - s->p < 2) break;
    unsigned char x = (unsigned char)s->p[1];
    /* a NUL first: strchr would match it with its terminator */
    if (x == '\0') return bad(s, CERR_BAD_JSON, "a NUL byte after '\\' in a %s", what);
    if (strchr("\"\\/bfnrt", x)) { s->p += 2; continue; }
    if (x < 0x20 || x >= 0x7F)   /* named by its code, not copied into the message */
      return bad(s, CERR_BAD_JSON, "'\\' followed by the byte 0x%02x is not an escape in JSON", x);
    if (x != 'u') return bad(s, CERR_BAD_JSON, "'\\%c' is not an escape in JSON", x);
    unsigned u, lo;
    if (s->end - s->p < 6 || hex4(s->p + 2, &u))
      return bad(s, CERR_BAD_JSON, "\\u needs four hex digits");
    if (u == 0) return bad(s, CERR_BAD_JSON, "\\u0000 is not allowed in a %s", what);
    if (u >= 0xDC00 && u <= 0xDFFF) return bad(s, CERR_BAD_JSON, "a lone low surrogate \\u%04x", u);
    if (u >= 0xD800 && u <= 0xDBFF) {
      if (s->end - s->p < 12 || s->p[6] != '\\' || s->p[7] != 'u' || hex4(s->p + 8, &lo) ||
          lo < 0xDC00 || lo > 0xDFFF)
        return bad(s, CERR_BAD_JSON, "a high surrogate \\u%04x without its low half", u);
      s->p += 6;
    }
    s->p += 6;
  }
  return bad(s, CERR_BAD_JSON, "unterminated %s", what);
}

static int digits(Scan *s) {
  const char *from = s->p;
  while (is_digit(s)) s->p++;
  return s->p > from;
}

/* -?(0|[1-9][0-9]*)(.[0-9]+)?([eE][+-]?[0-9]+)? */
static int number(Scan *s) {
  if (*s->p == '-') s->p++;
  if (!is_digit(s)) return bad(s, CERR_BAD_JSON, "a digit expected");
  if (*s->p == '0') {
    s->p++;
    if (is_digit(s)) return bad(s, CERR_BAD_JSON, "a number with a leading zero");
  }
  digits(s);
  if (s->p < s->end && *s->p == '.') {
    s->p++;
    if (!digits(s)) return bad(s, CERR_BAD_JSON, "a digit expected after the decimal point");
  }
  if (s->p < s->end && (*s->p == 'e' || *s->p == 'E')) {
    s->p++;
    if (s->p < s->end && (*s->p == '+' || *s->p == '-')) s->p++;
    if (!digits(s)) return bad(s, CERR_BAD_JSON, "a digit expected in the exponent");
  }
  return 0;
}

static int word(Scan *s, const char *w) {
  size_t n = strlen(w);
  if ((size_t)(s->end - s->p) < n || memcmp(s->p, w, n) != 0) return -1;
  s->p += n;
  return 0;
}

/* NaN, Inf, Infinity with an optional sign */
static int nonfinite_at(const Scan *s) {
  const char *p = s->p + (*s->p == '-' || *s->p == '+');
  return s->end - p >= 3 && (strncmp(p, "NaN", 3) == 0 || strncmp(p, "Inf", 3) == 0);
}

static int value(Scan *s);

/* an object or an array from its opening, each member or element a value */
static int container(Scan *s) {
  if (s->depth == DEPTH_MAX) return bad(s, CERR_BAD_JSON, "nested deeper than %d levels", DEPTH_MAX);
  Level *l = &s->lv[s->depth++];
  char close = *s->p == '[' ? ']' : '}';
  *l = (Level){close == ']', -1, 0, 0};
  for (s->p++;;) {
    skip_ws(s);
    if (s->p >= s->end) return bad(s, CERR_BAD_JSON, "the text ended inside an %s", l->is_array ? "array" : "object");
    if (*s->p == close) break;
    if (l->index >= 0) {
      if (*s->p != ',') return bad(s, CERR_BAD_JSON, "',' or '%c' expected", close);
      s->p++;
      skip_ws(s);
    }
    l->index++;
    l->key_len = 0;
    if (!l->is_array) {
      size_t at = (size_t)(s->p - s->buf) + 1;
      if (s->p >= s->end || *s->p != '"') return bad(s, CERR_BAD_JSON, "a key (a string) expected");
      if (string(s, "key")) return -1;
      l->key_at = at;
      l->key_len = (size_t)(s->p - s->buf) - 1 - at;
      skip_ws(s);
      if (s->p >= s->end || *s->p != ':') return bad(s, CERR_BAD_JSON, "':' expected after the key");
      s->p++;
    }
    if (value(s)) return -1;
  }
  s->p++;
  s->depth--;
  return 0;
}

/* one value: a scalar, or an object or array with everything in it */
static int value(Scan *s) {
  skip_ws(s);
  if (s->p >= s->end) return bad(s, CERR_BAD_JSON, "a value expected, the text ended");
  char c = *s->p;
  if (c == '{' || c == '[') return container(s);
  if (c == '"') return string(s, "string");
  if (nonfinite_at(s)) return bad(s, CERR_NOT_FINITE, "NaN and Infinity are not numbers in JSON");
  if (c == '-' || (c >= '0' && c <= '9')) return number(s);
  if (word(s, "true") == 0 || word(s, "false") == 0 || word(s, "null") == 0) return 0;
  return bad(s, CERR_BAD_JSON, "a value expected");
}

int codec_json_check(const char *buf, size_t len, CommandError *e) {
  Scan s = {.p = buf, .end = buf + len, .buf = buf, .e = e};
  if (len >= 3 && memcmp(buf, "\xEF\xBB\xBF", 3) == 0)
    return bad(&s, CERR_BAD_JSON, "a byte order mark is not allowed before the JSON text");
  if (value(&s)) return -1;
  skip_ws(&s);
  if (s.p < s.end)
    return bad(&s, CERR_BAD_JSON, "text after the JSON value%s", *s.p == '\0' ? " (a NUL byte)" : "");
  return 0;
}
