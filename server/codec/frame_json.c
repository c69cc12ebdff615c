/* The server's messages of mmsim.v1 (protocol/README.md): state frames, hello, events, acks,
 * errors and the room list, written into the caller's buffer in one pass with no allocation
 * (state frames go out 30 times a second to up to 1000 clients; hello's robot, once per
 * connection, goes through the robot file's cJSON writer). Each message is declared once,
 * as a template of its JSON for jput (keys, the kind of each value, in order), as the
 * json_printf of Cesanta's frozen and mjson libraries does; members that are one member of a
 * struct each (an event's, a room's) are written from their schema's table (put_fields). */
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "codec/codec.h"
#include "codec/command_internal.h"
#include "codec/frame.h"
#include "codec/message_fields.h"
#include "model/catenary.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

/* ---- the writer --------------------------------------------------------------------------- */

typedef struct Out {
  char *p;
  size_t len, cap;
  int full;                           /* something did not fit */
} Out;

static Out out_init(char *buf, size_t cap) {
  Out o = {buf, 0, cap, cap == 0};
  if (cap) buf[0] = '\0';
  return o;
}

static int finish(const Out *o) { return o->full ? -1 : (int)o->len; }

static void put(Out *o, const char *s, size_t n) {
  if (o->full || o->len + n >= o->cap) { o->full = 1; return; }
  memcpy(o->p + o->len, s, n);
  o->len += n;
  o->p[o->len] = '\0';
}

/* a number (or "\\u00XX") by printf's fmt: at most 316 characters, a double's %.6f */
static void putf(Out *o, const char *fmt, ...) {
  char t[400];
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(t, sizeof t, fmt, ap);
  va_end(ap);
  put(o, t, n > 0 ? (size_t)n : 0);
}

/* a number with prec digits, printed in place (JSON has no NaN: null, which the schemas reject, so a
 * test notices) */
static void put_num(Out *o, double v, int prec) {   /* prec 9, 12, 15 or 17 */
  static const char *const f[] = {[9] = "%.9g", [12] = "%.12g", [15] = "%.15g", [17] = "%.17g"};
  int whole = fabs(v) < 1e9 && v == (double)(long)v && !(v == 0 && signbit(v));   /* %.9g prints it as %ld */
  int n = isfinite(v) && !o->full ? whole ? snprintf(o->p + o->len, o->cap - o->len, "%ld", (long)v)
                                          : snprintf(o->p + o->len, o->cap - o->len, f[prec], v) : -1;
  if (n >= 0 && (size_t)n < o->cap - o->len) o->len += (size_t)n;
  else if (isfinite(v)) {
    o->full = 1;
    if (o->cap) o->p[o->len] = '\0';
  } else put(o, "null", 4);
}

/* a number as cJSON prints it (the room list's, as before): an int, else 15 digits when they read
 * back within DBL_EPSILON, else 17 */
static void put_cjson_num(Out *o, double v) {
  char t[32];
  if (!isfinite(v)) {
    put(o, "null", 4);
    return;
  }
  int i = v >= INT_MAX ? INT_MAX : v <= (double)INT_MIN ? INT_MIN : (int)v;
  snprintf(t, sizeof t, "%1.15g", v);
  double back = strtod(t, NULL);
  if (v == (double)i) putf(o, "%d", i);
  else putf(o, fabs(back - v) <= fmax(fabs(back), fabs(v)) * DBL_EPSILON ? "%1.15g" : "%1.17g", v);
}

static void put_raw(Out *o, const char *s) { put(o, s, strlen(s)); }
static void put_bool(Out *o, int b) { put(o, b ? "true" : "false", b ? 4 : 5); }

/* [v[0] * scale, ...] with prec digits, or the booleans [b[0], ...] when v is NULL */
static void put_list(Out *o, const double *v, const unsigned char *b, int n, int prec, double scale) {
  put(o, "[", 1);
  for (int i = 0; i < n; i++) {
    if (i) put(o, ",", 1);
    if (v) put_num(o, v[i] * scale, prec);
    else put_bool(o, b[i]);
  }
  put(o, "]", 1);
}

/* a JSON string; malformed UTF-8 becomes U+FFFD so the text frame stays valid */
static void put_str(Out *o, const char *str) {
  const unsigned char *s = (const unsigned char *)(str ? str : "");
  size_t n = strlen((const char *)s);
  put(o, "\"", 1);
  for (size_t i = 0; i < n;) {
    unsigned c = s[i];
    size_t k = c < 0x80 ? 1 : c < 0xE0 ? 2 : c < 0xF0 ? 3 : 4;   /* the length its lead byte says */
    if (c == '"' || c == '\\') put(o, c == '"' ? "\\\"" : "\\\\", 2);
    else if (c < 0x20) putf(o, "\\u%04x", c);
    else if (c >= 0x80 && (k > n - i || !codec_utf8_valid(s + i, k))) { put(o, "\\ufffd", 6); k = 1; }
    else put(o, (const char *)s + i, k);
    i += k;
  }
  put(o, "\"", 1);
}

/* Write fmt, the JSON of a message with its keys in single quotes ('t' is "t"), each % a value:
 *   %g a double (%.9g; %.Ng: N digits; null if not finite)  %a the same in degrees from radians
 *   %.6f a double with 6 decimals (wall times)   %j a double as cJSON prints it
 *   %v an array (const double *, int n)  %V the same in degrees  %m rows (const double *, int rows, int cols)
 *   %B booleans (const unsigned char *, int n)
 *   %s a string, escaped (NULL: "")  %S the same, or null for NULL  %r JSON text as it is
 *   %b a boolean (int)  %d an int  %l a long  %u a uint64_t
 *   %i the member ,"id":TEXT of a request's id as JSON text (nothing for NULL)
 *   %, a comma when the int is not 0 (before each item of a list but the first) */
static void jput(Out *o, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  for (const char *s = fmt; *s && !o->full;) {
    size_t n = strcspn(s, "%");   /* the text up to the next value, ' as " */
    put(o, s, n);
    for (char *d = o->p + o->len, *q = o->full ? d : d - n; q < d; q++)
      if (*q == '\'') *q = '"';
    s += n;
    if (*s++ != '%') break;
    int prec = 9;
    if (*s == '.') prec = (int)strtol(s + 1, (char **)&s, 10);
    char c = *s++;
    double scale = c == 'a' || c == 'V' ? RAD2DEG : 1.0;
    if (c == 'g' || c == 'a') put_num(o, va_arg(ap, double) * scale, prec);
    else if (c == 'f') putf(o, "%.6f", va_arg(ap, double));
    else if (c == 'j') put_cjson_num(o, va_arg(ap, double));
    else if (c == 's') put_str(o, va_arg(ap, const char *));
    else if (c == 'd') putf(o, "%d", va_arg(ap, int));
    else if (c == 'l') putf(o, "%ld", va_arg(ap, long));
    else if (c == 'u') putf(o, "%llu", (unsigned long long)va_arg(ap, uint64_t));
    else if (c == 'b') put_bool(o, va_arg(ap, int));
    else if (c == ',' && va_arg(ap, int)) put(o, ",", 1);
    else if (c == 'r') put_raw(o, va_arg(ap, const char *));
    else if (c == 'S' || c == 'i') {
      const char *t = va_arg(ap, const char *);
      if (c == 'i' && t) put(o, ",\"id\":", 6);
      if (t) (c == 'S' ? put_str : put_raw)(o, t);
      else if (c == 'S') put(o, "null", 4);
    } else if (c == 'v' || c == 'V' || c == 'm' || c == 'B') {
      const double *v = c == 'B' ? NULL : va_arg(ap, const double *);
      const unsigned char *b = c == 'B' ? va_arg(ap, const unsigned char *) : NULL;
      int rows = c == 'm' ? va_arg(ap, int) : 1, cols = va_arg(ap, int);
      if (c == 'm') put(o, "[", 1);
      for (int r = 0; r < rows; r++) {
        if (r) put(o, ",", 1);
        put_list(o, v ? v + r * cols : NULL, b, cols, prec, scale);
      }
      if (c == 'm') put(o, "]", 1);
    }
  }
  va_end(ap);
}

/* The members of message table t (message_fields.h, M_AT) from the struct s, in table order, each
 * after a comma (but the first, with first): the one declaration of these members. */
static void put_fields(Out *o, const FieldTable *t, const void *s, int first) {
  for (int i = 0; i < t->n; i++) {
    const Field *f = &t->f[i];
    const void *p = (const char *)s + f->off;
    int text = f->type != FT_NUM && f->type != FT_INT && f->type != FT_BOOL;
    const char *str = text ? *(const char *const *)p : NULL;
    if (text && !str && f->type == FT_ENUM && (f->flags & FIELD_REQ)) str = f->names[(int)f->def];
    if (text && !str && !(f->flags & (FIELD_REQ | FIELD_NULL))) continue;   /* optional, absent */
    jput(o, first ? "'%r':" : ",'%r':", f->key);
    first = 0;
    if (f->type == FT_NUM && (f->flags & M_CJSON)) put_cjson_num(o, *(const double *)p);
    else if (f->type == FT_NUM) put_num(o, *(const double *)p, 9);
    else if (f->type == FT_INT) putf(o, "%d", *(const int *)p);
    else if (f->type == FT_BOOL) put_bool(o, *(const int *)p);
    else if (f->type == FT_OBJ) put_raw(o, str ? str : "null");
    else if ((f->flags & FIELD_NULL) && !(str && str[0])) put(o, "null", 4);
    else put_str(o, str);
  }
}

/* the field key of message table t */
static const Field *member(const FieldTable *t, const char *key) {
  for (int i = 0; i < t->n; i++)
    if (t->f[i].key && strcmp(t->f[i].key, key) == 0) return &t->f[i];
  return NULL;
}

/* ---- pieces ------------------------------------------------------------------------------- */

const char *codec_event_name(EventKind k) { return (k >= 0 && k < EV_COUNT) ? codec_event_names[k] : NULL; }

static const char *kind_name(DistKind k) { return codec_dist_kind_name(k) ? codec_dist_kind_name(k) : "step"; }
static const char *resolver_name(SimResolver r) { return r == SIM_RESOLVER_FEASIBLE ? "feasible" : "pinv"; }
/* bodies 0 and 1 are the stages macro and micro; others go by their body name */
static const char *stage_key(const Robot *r, int j) { return j == 0 ? "macro" : j == 1 ? "micro" : r->body[j].name; }

/* the short form's poses of its two stages (m, m, rad): in its waypoints, desired pose and error */
#define STAGE_POSES "'macro':{'x':%g,'y':%g,'phi_deg':%a},'micro':{'x':%g,'y':%g,'psi_deg':%a}"

/* the short form's waypoints: t, macro {x, y, phi_deg} and micro {x, y, psi_deg} */
static void put_waypoints(Out *o, const Trajectory *tr) {
  put(o, "[", 1);
  for (int i = 0; i < tr->n; i++) {
    const Waypoint *w = &tr->w[i];
    jput(o, "%,{'t':%g," STAGE_POSES "}", i, w->t, w->X[0], w->X[1], w->X[2], w->x[0], w->x[1], w->x[2]);
  }
  put(o, "]", 1);
}

/* the waypoints of a spatial move by body, as set_trajectory's body-named form: p [x, y(, z)] (m)
 * and rotation_deg (a number about z in 2-D, the rotation vector in 3-D) of every body */
static void put_body_waypoints(Out *o, const SpatialMove *mv, const Robot *r) {
  put(o, "[", 1);
  for (int i = 0; i < mv->n; i++) {
    jput(o, "%,{'t':%g,'bodies':{", i, mv->t[i]);
    for (int j = 0; j < r->n_bodies; j++) {
      jput(o, "%,%s:{'p':%v,'rotation_deg':", j, r->body[j].name, mv->p[i][j], r->dim);
      if (r->dim == 2) jput(o, "%a}", mv->rot[i][j][2]);
      else jput(o, "%V}", mv->rot[i][j], 3);
    }
    jput(o, "}}");
  }
  put(o, "]", 1);
}

/* the robot as its robot file's writer writes it (codec_robot_to_json, robot_json.c's table: one
 * declaration for both), its numbers exact; cJSON is fine here, hello goes once per connection */
char *codec_robot_text(const Robot *r) {
  cJSON *j = codec_robot_to_json(r);
  char *text = j && codec_exact_numbers(j) == 0 ? cJSON_PrintUnformatted(j) : NULL;
  cJSON_Delete(j);
  return text;
}

/* the robot's text: the one the room keeps (h->robot_json), else written now */
static void put_robot(Out *o, const Robot *r, const char *kept) {
  char *text = kept ? NULL : codec_robot_text(r);
  if (!kept && !text) o->full = 1;
  else put(o, kept ? kept : text, strlen(kept ? kept : text));
  free(text);
}

/* ---- state -------------------------------------------------------------------------------- */

int codec_encode_state_tail(char *buf, size_t cap, uint64_t skipped, const char *id_json) {
  Out o = out_init(buf, cap);
  jput(&o, ",'skipped':%u%i}", skipped, id_json);
  return finish(&o);
}

/* the angle about z of a unit quaternion [w, x, y, z] of a rotation about z (rad) */
static double yaw(const double q[4]) { return 2.0 * atan2(q[3], q[0]); }

/* the short form's groups macro, micro (with rates), desired and error: bodies 0 and 1 in the plane,
 * x, y and the angle about z (their errors p_des - p and the rotation error about z) */
static void put_short_poses(Out *o, const SpatialFrame *f, unsigned fields) {
  static const char *const stage[2] = {"macro", "micro"}, *const ang[2] = {"phi", "psi"};
  const double (*p)[3] = f->p_des, (*e)[3] = f->err_pos;
  for (int j = 0; j < 2; j++)
    if (fields & (j ? FRAME_F_MICRO : FRAME_F_MACRO))
      jput(o, ",'%r':{'x':%g,'y':%g,'%r_deg':%a,'xd':%g,'yd':%g,'%rd_deg':%a}", stage[j], f->p[j][0], f->p[j][1], ang[j],
           yaw(f->q[j]), f->v[j][0], f->v[j][1], ang[j], f->w[j][2]);
  if (fields & FRAME_F_DESIRED)
    jput(o, ",'desired':{" STAGE_POSES "}", p[0][0], p[0][1], yaw(f->q_des[0]), p[1][0], p[1][1], yaw(f->q_des[1]));
  if (fields & FRAME_F_ERROR)
    jput(o, ",'error':{" STAGE_POSES "}", e[0][0], e[0][1], f->err_rot[0][2], e[1][0], e[1][1], f->err_rot[1][2]);
}

/* {"name", "p", "q", "euler_deg", "v", "w", "p_des", "q_des", "err_mm", "rot_err_deg"} of body j */
static void put_body(Out *o, const Robot *r, const SpatialFrame *f, int j) {
  double eul[3], e2 = 0, r2 = 0;
  spatial_quat_to_euler(f->q[j], eul);
  for (int k = 0; k < 3; k++) {
    e2 += f->err_pos[j][k] * f->err_pos[j][k];
    r2 += f->err_rot[j][k] * f->err_rot[j][k];
  }
  jput(o, "%,{'name':%s,'p':%v,'q':%v,'euler_deg':%V,'v':%v,'w':%v,'p_des':%v,'q_des':%v,'err_mm':%g,'rot_err_deg':%a}",
       j, r->body[j].name, f->p[j], 3, f->q[j], 4, eul, 3, f->v[j], 3, f->w[j], 3, f->p_des[j], 3, f->q_des[j], 4,
       1e3 * sqrt(e2), sqrt(r2));
}

/* ,"catenary":[{"cable", "shape", "sag", "T_B", "L0", "slack"}] of the catenary cables (17 points of
 * the curve) and the lumped ones ("model": "lumped", the shape their N + 1 nodes), inside "cables";
 * nothing for a robot without them */
static void put_curves(Out *o, const Robot *r, const SpatialFrame *f) {
  if (!f->n_cat && !f->n_lump) return;
  jput(o, ",'catenary':[");
  for (int i = 0, n = 0; i < r->n_cables; i++) {
    const CatenarySol *s = &f->cat[i];
    double ex[3], ez[3], x, z, pts[CATENARY_SHAPE_POINTS][3];
    if (r->cable[i].model == ROBOT_CABLE_LUMPED)
      jput(o, "%,{'cable':%d,'model':'lumped','shape':%m,'sag':%g,'T_B':%g,'L0':%g,'slack':%b}", n++, i,
           f->lump_shape[f->lump_at[i]], r->cable[i].segments + 1, 3, f->lump_sag[i], f->lump_TB[i], f->lump_L0[i],
           !(f->lump_TA[i] > 0 && f->lump_TB[i] > 0));
    if (r->cable[i].model != ROBOT_CABLE_CATENARY) continue;
    catenary_frame(f->A[i], f->B[i], f->cat_load[i], ex, ez, &x, &z);   /* gravity, or the wind's load */
    catenary_shape(s, f->A[i], ex, ez, pts);
    jput(o, "%,{'cable':%d,'shape':%m,'sag':%g,'T_B':%g,'L0':%g,'slack':%b}", n++, i, pts[0], CATENARY_SHAPE_POINTS, 3,
         catenary_sag(s), s->T_B, s->L0, s->slack);
  }
  put(o, "]", 1);
}

/* the head of a state frame; short_view: with the short form's planar groups too */
static int state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                      unsigned fields, int short_view) {
  Out o = out_init(buf, cap);
  int nc = r->n_cables;
  jput(&o, "{'type':'state','seq':%u,'t':%g,'wall_time':%.6f,'paused':%b,'failed':%b,'time_scale':%g,'rtf':%g", m->seq,
       f->t, m->wall_time, m->paused, f->failed, m->time_scale, m->rtf);
  if (short_view) put_short_poses(&o, f, fields);
  if (fields & (FRAME_F_MACRO | FRAME_F_MICRO | FRAME_F_DESIRED | FRAME_F_ERROR)) {
    jput(&o, ",'bodies':[");
    for (int j = 0; j < r->n_bodies; j++) put_body(&o, r, f, j);
    put(&o, "]", 1);
  }
  if (fields & FRAME_F_CABLES) {
    /* the short form's cables have no names in the frame (hello.robot has them): clients that
     * index its arrays by position (mmsim_client's columns cables.tension[3]) keep their columns */
    jput(&o, ",'cables':{");
    if (!short_view) {
      jput(&o, "'name':[");
      for (int i = 0; i < nc; i++) jput(&o, "%,%s", i, r->cable[i].name);
      jput(&o, "],");
    }
    jput(&o, "'A':%m,'B':%m,'length':%v", f->A[0], nc, 3, f->B[0], nc, 3, f->L, nc);
    if (short_view) {   /* each cable's direction from A to B in the plane (the paper's alpha_i, beta_i) */
      double a[ROBOT_MAX_CABLES];
      for (int i = 0; i < nc; i++) a[i] = atan2(f->B[i][1] - f->A[i][1], f->B[i][0] - f->A[i][0]);
      jput(&o, ",'angle_deg':%V", a, nc);
    }
    jput(&o, ",'tension':%v,'tension_cmd':%v,'saturated':%B,'push':%B,'infeasible':%b", f->tau, nc, f->tau_cmd, nc,
         f->saturated, nc, f->push, nc, f->infeasible);
    put_curves(&o, r, f);
    put(&o, "}", 1);
  }
  if (fields & FRAME_F_DISTURBANCE) {
    const double (*F)[6] = f->F_ext;
    if (short_view)   /* [fx, fy, mz] on bodies 0 and 1 */
      jput(&o, ",'disturbance':{'F_D':[%g,%g,%g],'F_d':[%g,%g,%g],'F_ext':%m}", F[0][0], F[0][1], F[0][5], F[1][0], F[1][1],
           F[1][5], F[0], r->n_bodies, 6);
    else jput(&o, ",'disturbance':{'F_ext':%m}", F[0], r->n_bodies, 6);
  }
  if (fields & FRAME_F_SOLVER) {
    const SimStats *st = &f->stats;
    jput(&o, ",'solver':{'steps':%l,'residual_evals':%l,'jacobian_evals':%l,'error_test_fails':%l,'nonlin_conv_fails':%l,"
             "'reinits':%l,'last_step':%g,'wall_s':%g,'push_time':%g,'saturated_time':%g,'infeasible_time':%g,'quat_drift':%g}",
         st->steps, st->residual_evals, st->jacobian_evals, st->error_test_fails, st->nonlin_conv_fails, st->reinits,
         st->last_step, st->wall_s, st->push_time, st->saturated_time, st->infeasible_time, f->quat_drift);
  }
  return finish(&o);
}

int codec_encode_spatial_state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                                    unsigned fields) {
  return state_head(buf, cap, r, f, m, fields, 0);
}

int codec_encode_short_state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                                  unsigned fields) {
  return state_head(buf, cap, r, f, m, fields, 1);
}

/* ---- hello -------------------------------------------------------------------------------- */

/* One writer for both forms: a short-form room's hello has its planar "params" and "waypoints" and
 * the stages' 3 gains, a spatial room's its "trajectory" by body and 6 gains per body. */
int codec_encode_hello(char *buf, size_t cap, const HelloInfo *h) {
  const SimDef *pd = h->spatial ? NULL : h->def;
  const SpatialDef *sd = h->spatial;
  const CommandLimits *l = h->lim;
  Robot paper;
  const Robot *r = sd ? &sd->robot : h->robot;
  if (!r) {
    robot_from_params(&pd->params, &paper);
    r = &paper;
  }
  int nb = sd ? r->n_bodies : 2, ng = sd ? 6 : 3, n_dist = sd ? sd->n_dist : pd->n_dist;
  const Disturbance *dist = sd ? sd->dist : pd->dist;
  Out o = out_init(buf, cap);
  jput(&o, "{'type':'hello','protocol':'" CMD_PROTOCOL "','server':%s,'client_id':%d,'t':%g,'paused':%b,'failed':%b,"
           "'time_scale':%g,'resolver':'%r'", h->server, h->client_id, h->t, h->paused, h->failed, h->time_scale,
       resolver_name(sd ? sd->resolver : pd->resolver));
  if (pd) {   /* 12 digits give -135 back for -135 deg stored in radians */
    const ModelParams *p = &pd->params;
    jput(&o, ",'params':{'R_A':%.15g,'R_B':%.15g,'R_a':%.15g,'R_b':%.15g,'theta_A_deg':%.12V,'theta_B_deg':%.12V,"
             "'theta_a_deg':%.12V,'theta_b_deg':%.12V,'M':%.15g,'I_M':%.15g,'rho_M':%.15g,'m':%.15g,'I_m':%.15g,"
             "'rho_m':%.15g,'tau_A_max':%.15g,'tau_a_max':%.15g}", p->R_A, p->R_B, p->R_a, p->R_b, p->theta_A, MODEL_NC,
         p->theta_B, MODEL_NC, p->theta_a, MODEL_NC, p->theta_b, MODEL_NC, p->M, p->I_M, p->rho_M, p->m, p->I_m, p->rho_m,
         p->tau_A_max, p->tau_a_max);
  }
  jput(&o, ",'robot':");
  put_robot(&o, r, h->robot_json);
  jput(&o, ",'scenario':{'name':%s,'duration':%g,'end_mode':'%r',", sd ? sd->name : pd->name, sd ? sd->duration : pd->duration,
       (sd ? sd->end_mode : pd->end_mode) == SIM_END_HOLD ? "hold" : "restart");
  if (pd) {
    jput(&o, "'waypoints':");
    put_waypoints(&o, &pd->traj);
  } else {   /* the first and the last waypoint (the scenario's one segment); the rest is in get_scenario */
    const SpatialMove *mv = &sd->move;
    jput(&o, "'trajectory':{'duration':%g,'bodies':{", mv->t[mv->n - 1]);
    for (int j = 0; j < nb; j++)
      jput(&o, "%,%s:{'from':%v,'to':%v,'rotation_deg':%V}", j, r->body[j].name, mv->p[0][j], 3, mv->p[mv->n - 1][j], 3,
           mv->rot[mv->n - 1][j], 3);
    jput(&o, "}}");
  }
  jput(&o, ",'disturbances':[");
  for (int i = 0; i < n_dist && i < SIM_MAX_DIST; i++)
    jput(&o, "%,{'target':%s,'kind':'%r','start':%g,'duration':%g}", i, stage_key(r, dist[i].target),
         kind_name(dist[i].kind), dist[i].start, dist[i].duration > 0.0 ? dist[i].duration : 0.0);
  /* tau_max: the stages' limits (short form), else per body the largest of its cables; tau_min: the
   * feasible resolver's floor */
  double tau_max[ROBOT_MAX_BODIES] = {0};
  jput(&o, "]},'gains':{");
  for (int j = 0; j < nb; j++) {
    jput(&o, "%,%s:{'kp':%v,'kd':%v}", j, stage_key(r, j), sd ? sd->gains[j].kp : pd->gains[j].kp, ng,
         sd ? sd->gains[j].kd : pd->gains[j].kd, ng);
    for (int i = 0; sd && i < r->n_cables; i++)
      if (r->cable[i].body == j && r->cable[i].tau_max > tau_max[j]) tau_max[j] = r->cable[i].tau_max;
  }
  if (pd) {
    tau_max[0] = pd->params.tau_A_max;
    tau_max[1] = pd->params.tau_a_max;
  }
  jput(&o, "},'limits':{'max_message_bytes':%d,'gain_max':%g,'force_limit':%g,'time_scale_max':%g,'step_n_max':%l,"
           "'step_dt_max':%g,'max_waypoints':%d,'max_disturbances':%d,'gust_max_components':%d,'tau_max':%v,'tau_min':%v}",
       CMD_MAX_BYTES, l->gain_max, l->force_limit, l->time_scale_max, l->step_n_max, l->step_dt_max, TRAJ_MAX_WAYPOINTS,
       SIM_MAX_DIST, GUST_MAX_COMPONENTS, tau_max, nb, sd ? sd->tau_pre : pd->tau_min, nb);
  jput(&o, ",'rates':{'default_hz':%g,'min_hz':%g,'max_hz':%g},'state_fields':[", h->default_rate_hz, l->rate_min_hz,
       l->rate_max_hz);
  for (int b = 0; b < FRAME_F_COUNT; b++) jput(&o, "%,'%r'", b, codec_field_name(b));
  put(&o, "]", 1);
  if (h->room_id)
    jput(&o, ",'room':{'id':%s,'name':%s,'clock':%s}", h->room_id, h->room_name ? h->room_name : h->room_id,
         h->clock ? h->clock : "realtime");
  if (h->run_state)
    jput(&o, ",'run_state':%s,'pause_reason':%S,'failure':%S,'lap':%d", h->run_state, h->pause_reason,
         h->failure && h->failure[0] ? h->failure : NULL, h->lap);
  put(&o, "}", 1);
  return finish(&o);
}

/* ---- event -------------------------------------------------------------------------------- */

/* ,"disturbance":{...} of disturbance_added: the spec as the client gave it, with its absolute start */
static void put_dist_spec(Out *o, const DistSpec *d, double start) {
  int wind = d->kind == DIST_WIND;
  jput(o, ",'disturbance':{'target':%s,'kind':'%r','start':%g,'duration':%g",
       d->body[0] ? d->body : d->target == DIST_MICRO ? "micro" : "macro", kind_name(d->kind), start, d->duration);
  if (wind && d->shear_z_ref > 0) jput(o, ",'shear':{'z_ref':%g,'alpha':%g}", d->shear_z_ref, d->shear_alpha);
  int n = wind || !d->six ? 3 : 6;   /* a wind's velocity [ux, uy, uz]; a wrench of 3 (2-D) or 6 (3-D) */
  if (wind || d->kind == DIST_GUST)
    jput(o, ",'%r':%v,'sigma':%v,'f_c_hz':%g,'f_min_hz':%g,'f_max_hz':%g,'n':%d,'seed':%u", wind ? "velocity" : "mean",
         d->mean, n, d->sigma, n, d->f_c_hz, d->f_min_hz, d->f_max_hz, d->n, d->seed);
  else jput(o, ",'F':%v", d->F, n);
  if (d->kind == DIST_SINE) jput(o, ",'freq_hz':%g,'phase_deg':%g", d->freq_hz, d->phase_deg);
  put(o, "}", 1);
}

int codec_encode_event(char *buf, size_t cap, const Event *e) {
  Out o = out_init(buf, cap);
  const char *name = codec_event_name(e->kind);
  if (!name) return -1;
  jput(&o, "{'type':'event','event':'%r','t':%g,'source':%d", name, e->t, e->source > 0 ? e->source : 0);
  switch (e->kind) {
    case EV_DISTURBANCE_ADDED:
      put_dist_spec(&o, e->dist, e->dist_start);
      break;
    case EV_DISTURBANCE_STARTED:
    case EV_DISTURBANCE_ENDED:
      jput(&o, ",'index':%d,'target':%s,'kind':'%r'", e->index, e->target == DIST_MACRO ? "macro"
           : e->target == DIST_MICRO || !e->target_name ? "micro" : e->target_name, kind_name(e->dist_kind));
      break;
    case EV_GAINS_CHANGED:   /* the stage (bodies 0 and 1 only), a spatial room's body, and its gains */
      if (!e->sgains || e->stage == 0 || e->stage == 1) jput(&o, ",'stage':'%r'", e->stage == SIM_MICRO ? "micro" : "macro");
      if (e->sgains) jput(&o, ",'body':%s", e->body);
      jput(&o, ",'kp':%v,'kd':%v", e->sgains ? e->sgains->kp : e->gains->kp, e->sgains ? 6 : 3,
           e->sgains ? e->sgains->kd : e->gains->kd, e->sgains ? 6 : 3);
      break;
    case EV_RESOLVER_CHANGED:
      jput(&o, ",'resolver':'%r'", resolver_name(e->resolver));
      break;
    case EV_TRAJECTORY_CHANGED:
      jput(&o, ",'waypoints':");
      if (e->move) put_body_waypoints(&o, e->move, e->robot);
      else put_waypoints(&o, e->traj);
      break;
    default:   /* members that are one member of the Event each: its kind's table (message_schema.c) */
      put_fields(&o, member(&codec_event_msg, "event")->variants[e->kind], e, 0);
      break;
  }
  put(&o, "}", 1);
  return finish(&o);
}

/* ---- replies ------------------------------------------------------------------------------ */

int codec_encode_ack(char *buf, size_t cap, CommandType type, const char *id_json, double t, double wall_time) {
  Out o = out_init(buf, cap);
  const char *name = codec_command_name(type);
  if (!name) return -1;
  jput(&o, "{'type':'ack'%i,'command':'%r','t':%g", id_json, name, t);
  if (wall_time >= 0.0) jput(&o, ",'wall_time':%.6f", wall_time);
  put(&o, "}", 1);
  return finish(&o);
}

int codec_encode_error(char *buf, size_t cap, CommandErrorCode code, const char *field, const char *message,
                       const char *id_json) {
  Out o = out_init(buf, cap);
  const char *name = codec_error_name(code);
  jput(&o, "{'type':'error','code':'%r'", name && code != CERR_NONE ? name : "internal");
  if (field && field[0]) jput(&o, ",'field':%s", field);
  jput(&o, ",'message':%s%i}", message, id_json);
  return finish(&o);
}

/* ---- rooms (protocol/README.md, "Rooms") -------------------------------------------------- */

int codec_encode_rooms(char *buf, size_t cap, const RoomSummary *rooms, int n, int type_rooms, const char *id_json) {
  Out o = out_init(buf, cap);
  const FieldTable *room = member(&codec_rooms_msg, "rooms")->sub;
  jput(&o, type_rooms ? "{'type':'rooms'%i,'rooms':[" : "{'rooms':[", id_json);
  for (int i = 0; i < n; i++) {
    jput(&o, "%,{", i);
    put_fields(&o, room, &rooms[i], 1);
    put(&o, "}", 1);
  }
  jput(&o, "]}");
  return finish(&o);
}

int codec_encode_room_ack(char *buf, size_t cap, CommandType type, const char *id_json, double t,
                          const RoomSummary *room) {
  Out o = out_init(buf, cap);
  jput(&o, "{'type':'ack'%i,'command':%s,'t':%j,'room':%s,'name':%s,'clock':%s}", id_json, codec_command_name(type), t,
       room->id, room->name, room->clock);
  return finish(&o);
}
