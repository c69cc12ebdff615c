/* Writing a parsed command back as mmsim.v1 JSON (recordings, command_record.h): the inverse
 * of codec_parse_command, exact to the last bit of every number. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "codec/command.h"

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

static void bnums(Buf *b, const char *key, const double *v, int n) {
  bputf(b, ",\"%s\":[", key);
  for (int i = 0; i < n; i++) bputf(b, i ? ",%.17g" : "%.17g", v[i]);
  bputf(b, "]");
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

int codec_command_to_json(const Command *c, char *buf, size_t cap) {
  Buf b = {buf, 0, cap, cap == 0};
  const char *name = codec_command_name(c->type);
  if (!name || cap == 0) return -1;
  buf[0] = '\0';
  bputf(&b, "{\"type\":\"%s\"", name);
  switch (c->type) {
    case CMD_SUBSCRIBE: {
      bputf(&b, ",\"rate_hz\":%.17g,\"fields\":[", c->u.subscribe.rate_hz);
      int first = 1;
      for (int bit = 0; bit < FRAME_F_COUNT; bit++)
        if (c->u.subscribe.fields & (1u << bit)) {
          bputf(&b, "%s\"%s\"", first ? "" : ",", codec_field_name(bit));
          first = 0;
        }
      bputf(&b, "]");
      break;
    }
    case CMD_SET_GAINS:
      if (c->u.gains.body[0]) {
        bputf(&b, ",\"body\":");
        bstr(&b, c->u.gains.body);
      } else {
        bputf(&b, ",\"stage\":\"%s\"", codec_stage_name(c->u.gains.stage));
      }
      bnums(&b, "kp", c->u.gains.six ? c->u.gains.sg.kp : c->u.gains.g.kp, c->u.gains.six ? 6 : 3);
      bnums(&b, "kd", c->u.gains.six ? c->u.gains.sg.kd : c->u.gains.g.kd, c->u.gains.six ? 6 : 3);
      break;
    case CMD_DISTURBANCE: {
      const DistSpec *d = &c->u.dist;
      const char *kind = codec_dist_kind_name(d->kind);
      if (!(d->kind >= DIST_STEP && d->kind <= DIST_GUST) && d->kind != DIST_WIND) return -1;
      if (!kind) return -1;
      if (d->kind != DIST_WIND) {
        bputf(&b, ",\"target\":");
        bstr(&b, d->body[0] ? d->body : d->target == DIST_MICRO ? "micro" : "macro");
      }
      bputf(&b, ",\"kind\":\"%s\",\"delay\":%.17g,\"duration\":%.17g", kind, d->delay, d->duration);
      if (d->kind == DIST_WIND && d->shear_z_ref > 0)
        bputf(&b, ",\"shear\":{\"z_ref\":%.17g,\"alpha\":%.17g}", d->shear_z_ref, d->shear_alpha);
      if (d->kind == DIST_GUST || d->kind == DIST_WIND) {
        bnums(&b, d->kind == DIST_WIND ? "velocity" : "mean", d->mean, d->six ? 6 : 3);
        bnums(&b, "sigma", d->sigma, d->six ? 6 : 3);
        bputf(&b, ",\"f_c_hz\":%.17g,\"f_min_hz\":%.17g,\"f_max_hz\":%.17g,\"n\":%d,\"seed\":%llu",
              d->f_c_hz, d->f_min_hz, d->f_max_hz, d->n, (unsigned long long)d->seed);
      } else {
        bnums(&b, "F", d->F, d->six ? 6 : 3);
        if (d->kind == DIST_SINE) bputf(&b, ",\"freq_hz\":%.17g,\"phase_deg\":%.17g", d->freq_hz, d->phase_deg);
      }
      break;
    }
    case CMD_STEP:
      if (c->u.step.n > 0) bputf(&b, ",\"n\":%ld", c->u.step.n);
      else bputf(&b, ",\"dt\":%.17g", c->u.step.dt);
      break;
    case CMD_SET_TIME_SCALE:
      bputf(&b, ",\"time_scale\":%.17g", c->u.time_scale);
      break;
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
    case CMD_SET_RESOLVER:
      bputf(&b, ",\"resolver\":\"%s\"", codec_resolver_name(c->u.resolver));
      break;
    case CMD_SET_CONTROLLER:
      bputf(&b, ",\"controller\":%s", c->u.controller);
      break;
    case CMD_AUTH:
      return -1;     /* a secret: never written anywhere */
    default:
      break;
  }
  bputf(&b, "}");
  return b.full ? -1 : (int)b.len;
}
