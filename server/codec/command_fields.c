/* The client commands of mmsim.v1 declared once, in field tables (codec/fields.h): the reader
 * (codec_command_from_json), the writer of recordings (codec_command_to_json) and the JSON
 * Schemas of protocol/schema/ (`mmsim schema NAME`) come from them. What a table cannot say is
 * a check hook next to it: stage or body, n or dt, a gust's spectrum and bounds. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/command_internal.h"
#include "sim/disturbance.h"

_Static_assert(sizeof(long) == sizeof(int64_t), "step.n is read as an int64_t");

#define U(m) offsetof(Command, u.m)
#define D(m) offsetof(Command, u.dist.m)
#define DEG (3.14159265358979323846 / 180.0)
#define SAFE_INT_MAX 9007199254740992.0   /* 2^53: seeds */
#define WIND_MAX_MS 150.0                 /* m/s, bound on |velocity| + 3 sigma of a live wind */
#define TABLE(f, check, omit) {f, FIELDS_N(f), sizeof(Command), NULL, NULL, check, omit}

/* ---- type and id: read by codec_command_from_json before the table ------------------------ */

static int head_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)it, (void)path, (void)slot, (void)ctx, (void)err, (void)errlen;
  return 0;
}
static cJSON *type_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return cJSON_CreateString(codec_command_name(*(const CommandType *)slot));
}
const FieldHook codec_type_hook = {head_read, type_write, "{\"type\": \"string\"}"};
const FieldHook codec_id_hook = {
  head_read, NULL,
  "{\"oneOf\": [{\"type\": \"string\", \"maxLength\": 64}, {\"type\": \"integer\", \"minimum\": -9007199254740991, "
  "\"maximum\": 9007199254740991}]}"};
static const Field bare_fields[] = {CMD_HEAD};
static const FieldTable bare_table = TABLE(bare_fields, NULL, NULL);

/* ---- subscribe, set_time_scale, set_resolver, step, auth ----------------------------------- */

const char *const codec_frame_fields[] = {"macro", "micro", "desired", "error", "cables", "disturbance", "solver", NULL};
static const Field subscribe_fields[] = {
  CMD_HEAD,
  {.key = "rate_hz", .type = FT_NUM, .off = U(subscribe.rate_hz), .flags = FIELD_REQ, .lo = 1, .hi = 120,
   .range = CMD_R_RATE, .unit = "Hz", .doc = "state messages per second of wall time"},
  {.key = "fields", .type = FT_FLAGS, .off = U(subscribe.fields), .names = codec_frame_fields, .def = FRAME_F_ALL,
   .doc = "the groups of the state message to send; absent: all"},
};

static const Field time_scale_fields[] = {
  CMD_HEAD,
  {.key = "time_scale", .type = FT_NUM, .off = U(time_scale), .flags = FIELD_REQ, .hi = 100, .range = CMD_R_TIME_SCALE,
   .doc = "simulated seconds per wall second; 0 holds the clock"},
};

const char *const codec_resolver_names[] = {"pinv", "feasible", NULL};
static const Field resolver_fields[] = {
  CMD_HEAD,
  {.key = "resolver", .type = FT_ENUM, .off = U(resolver), .flags = FIELD_REQ, .names = codec_resolver_names},
};

static const Field auth_fields[] = {
  CMD_HEAD,
  {.key = "token", .type = FT_STR, .off = U(token), .n = CMD_TOKEN_MAX + 1, .flags = FIELD_REQ,
   .doc = "the server's access token"},
};

static int step_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)obj, (void)path;
  const Command *c = s;
  if (c->u.step.n && c->u.step.dt > 0) return fields_fail(ctx, FERR_BAD, "dt", err, errlen, "give either n or dt, not both");
  if (!c->u.step.n && !(c->u.step.dt > 0))
    return fields_fail(ctx, FERR_BAD, "n", err, errlen, "missing (give n steps or dt seconds)");
  return 0;
}
static const Field step_fields[] = {
  CMD_HEAD,
  {.key = "n", .type = FT_INT, .off = U(step.n), .n = 8, .flags = FIELD_OMIT0, .lo = 1, .hi = 10000, .range = CMD_R_STEP_N,
   .doc = "output steps to advance (not with dt)"},
  {.key = "dt", .type = FT_NUM, .off = U(step.dt), .flags = FIELD_GT | FIELD_OMIT0, .hi = 60, .range = CMD_R_STEP_DT,
   .unit = "s", .doc = "simulated seconds to advance (not with n)"},
};

/* ---- set_gains: a stage or a body, 3 gains (planar) or 6 (spatial rooms) ------------------- */

const char *const codec_stage_names[] = {"macro", "micro", NULL};
static int gains_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path;
  Command *c = s;
  int stage = cJSON_GetObjectItemCaseSensitive(obj, "stage") != NULL;
  if (stage && c->u.gains.body[0]) return fields_fail(ctx, FERR_BAD, "body", err, errlen, "give stage or body, not both");
  if (!stage && !c->u.gains.body[0])
    return fields_fail(ctx, FERR_BAD, "stage", err, errlen, "missing (expected \"macro\" or \"micro\", or a body)");
  if (c->u.gains.nkd != c->u.gains.nkp)
    return fields_fail(ctx, FERR_BAD, "kd", err, errlen, "expected %d numbers, as kp", c->u.gains.nkp);
  c->u.gains.six = c->u.gains.nkp == 6;
  return 0;
}
static int gains_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  (void)ctx;
  return strcmp(f->key, "stage") == 0 && ((const Command *)s)->u.gains.body[0] != 0;   /* a body by name, or a stage */
}
#define GAIN_DOC "3 (planar: x, y, angle) or 6 (spatial rooms: x, y, z, about x, y, z), SI per radian"
static const Field gains_fields[] = {
  CMD_HEAD,
  {.key = "stage", .type = FT_ENUM, .off = U(gains.stage), .names = codec_stage_names,
   .doc = "planar and spatial rooms; in a spatial room macro is body 0 and micro body 1"},
  {.key = "body", .type = FT_STR, .off = U(gains.body), .n = sizeof ((Command *)0)->u.gains.body,
   .flags = FIELD_OMIT0 | FIELD_BADNAME, .doc = "spatial rooms: the body by its name in the robot file (instead of stage)"},
  {.key = "kp", .type = FT_VEC, .off = U(gains.sg.kp), .n = 3, .n2 = 6, .count_off = U(gains.nkp), .flags = FIELD_REQ,
   .hi = 1e10, .range = CMD_R_GAIN, .doc = GAIN_DOC},
  {.key = "kd", .type = FT_VEC, .off = U(gains.sg.kd), .n = 3, .n2 = 6, .count_off = U(gains.nkd), .flags = FIELD_REQ,
   .hi = 1e10, .range = CMD_R_GAIN, .doc = GAIN_DOC},
};

/* ---- disturbance: oneOf by kind ------------------------------------------------------------ */

#define WRENCH_DOC "[fx, fy, tau] (N, N, N*m); in a room of a 3-D robot the full wrench [fx, fy, fz, mx, my, mz] (N, N*m)"
/* the body's name (as a string field's): macro and micro are bodies 0 and 1 (body ""), another name is kept in body for
 * the room to resolve (target -1) */
static const Field target_name = {.key = "target", .type = FT_STR, .off = offsetof(DistSpec, body),
                                  .n = sizeof ((DistSpec *)0)->body, .flags = FIELD_REQ};
static int target_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  DistSpec *d = slot;
  if (fields_read_value(it, path, &target_name, d, ctx, err, errlen)) return -1;
  d->target = strcmp(d->body, "macro") == 0 ? DIST_MACRO : strcmp(d->body, "micro") == 0 ? DIST_MICRO : -1;
  if (d->target >= 0) d->body[0] = '\0';
  return 0;
}
static cJSON *target_write(const void *slot, const FieldsCtx *ctx) {
  const DistSpec *d = slot;
  (void)ctx;
  return cJSON_CreateString(d->body[0] ? d->body : codec_stage_names[d->target == DIST_MICRO]);
}
static const FieldHook target_hook = {target_read, target_write, "{\"type\": \"string\", \"minLength\": 1, \"maxLength\": 31}"};
#define TARGET {.key = "target", .type = FT_HOOK, .off = D(target), .flags = FIELD_REQ, .hook = &target_hook, \
                .doc = "the body: macro, micro (bodies 0 and 1) or, in a spatial room, any body's name"}
#define DELAY {.key = "delay", .type = FT_NUM, .off = D(delay), .hi = 1e6, .unit = "s", .doc = "s after the command takes effect"}
#define DURATION {.key = "duration", .type = FT_NUM, .off = D(duration), .hi = 1e6, .unit = "s", .doc = "s; 0: forever"}
#define FORCE {.key = "F", .type = FT_VEC, .off = D(F), .n = 3, .n2 = 6, .count_off = D(n_F), .flags = FIELD_REQ, \
               .lo = -1e5, .hi = 1e5, .range = CMD_R_FORCE, .doc = WRENCH_DOC}
static const Field step_dist_fields[] = {TARGET, DELAY, DURATION, FORCE};
static const Field pulse_fields[] = {
  TARGET, DELAY,
  {.key = "duration", .type = FT_NUM, .off = D(duration), .flags = FIELD_REQ | FIELD_GT, .hi = 1e6, .unit = "s",
   .doc = "s: the pulse's length, the ramp's rise time"},
  FORCE,
};
static const Field sine_fields[] = {
  TARGET, DELAY, DURATION, FORCE,
  {.key = "freq_hz", .type = FT_NUM, .off = D(freq_hz), .flags = FIELD_REQ | FIELD_GT, .hi = 100, .unit = "Hz"},
  {.key = "phase_deg", .type = FT_NUM, .off = D(phase_deg), .lo = -1e6, .hi = 1e6, .unit = "deg"},
};
/* the spectrum of a gust or a wind (and, for a gust, the scenario files' older names) */
#define SPECTRUM(alias)                                                                                                   \
  {.key = "f_c_hz", .type = FT_NUM, .off = D(f_c_hz), .flags = FIELD_GT | FIELD_DEF | FIELD_KEEP, .hi = 100, .def = 0.1, \
   .unit = "Hz"},                                                                                                         \
  alias("f_c", f_c_hz)                                                                                                    \
  {.key = "f_min_hz", .type = FT_NUM, .off = D(f_min_hz), .flags = FIELD_GT | FIELD_DEF | FIELD_KEEP, .hi = 100,         \
   .def = 0.01, .unit = "Hz"},                                                                                            \
  alias("f_min", f_min_hz)                                                                                                \
  {.key = "f_max_hz", .type = FT_NUM, .off = D(f_max_hz), .flags = FIELD_GT | FIELD_DEF | FIELD_KEEP, .hi = 100,         \
   .def = 2, .unit = "Hz"},                                                                                               \
  alias("f_max", f_max_hz)                                                                                                \
  {.key = "n", .type = FT_INT, .off = D(n), .flags = FIELD_DEF | FIELD_KEEP, .lo = 1, .hi = GUST_MAX_COMPONENTS, .def = 32, \
   .doc = "components per axis"},                                                                                         \
  {.key = "seed", .type = FT_INT, .off = D(seed), .n = 8, .flags = FIELD_DEF | FIELD_KEEP, .hi = SAFE_INT_MAX, .def = 1}
#define ALIAS(k, m) {.key = k, .type = FT_NUM, .off = D(m), .flags = FIELD_ALIAS | FIELD_GT, .hi = 100, .unit = "Hz", \
                     .doc = "the same as " #m " (the older scenario name); not both"},
#define NO_ALIAS(k, m)
static const Field gust_fields[] = {
  TARGET, DELAY, DURATION,
  {.key = "mean", .type = FT_VEC, .off = D(mean), .n = 3, .n2 = 6, .count_off = D(n_F), .flags = FIELD_REQ, .lo = -1e5,
   .hi = 1e5, .range = CMD_R_FORCE, .doc = WRENCH_DOC},
  {.key = "sigma", .type = FT_VEC, .off = D(sigma), .n = 3, .n2 = 6, .count_off = D(n_sigma), .flags = FIELD_REQ,
   .hi = 1e5, .range = CMD_R_FORCE_RMS, .doc = "RMS per axis, as mean; |mean| + 3 sigma within the force limit"},
  SPECTRUM(ALIAS),
};
static const Field shear_fields[] = {
  {.key = "z_ref", .type = FT_NUM, .off = 0, .flags = FIELD_REQ | FIELD_GT, .hi = 1e5, .unit = "m"},
  {.key = "alpha", .type = FT_NUM, .off = sizeof(double), .flags = FIELD_REQ, .lo = -10, .hi = 10},
};
_Static_assert(offsetof(DistSpec, shear_alpha) == offsetof(DistSpec, shear_z_ref) + sizeof(double), "shear: z_ref, alpha");
static const FieldTable shear_table = {shear_fields, 2, 2 * sizeof(double), NULL, NULL, NULL, NULL};
static const Field wind_fields[] = {
  DELAY, DURATION,
  {.key = "velocity", .type = FT_VEC, .off = D(mean), .n = 3, .flags = FIELD_REQ, .lo = -WIND_MAX_MS, .hi = WIND_MAX_MS,
   .unit = "m/s", .doc = "wind: mean velocity [ux, uy, uz] (m/s, world)"},
  {.key = "sigma", .type = FT_VEC, .off = D(sigma), .n = 3, .hi = WIND_MAX_MS,
   .unit = "m/s", .doc = "the gust's RMS per axis (m/s, optional, |velocity| + 3 sigma <= 150)"},
  SPECTRUM(NO_ALIAS),
  {.key = "shear", .type = FT_OBJ, .off = D(shear_z_ref), .flags = FIELD_OMIT0, .sub = &shear_table,
   .doc = "wind: U(z) = U (z / z_ref)^alpha"},
};

static const FieldTable step_dist_table = TABLE(step_dist_fields, NULL, NULL), pulse_table = TABLE(pulse_fields, NULL, NULL);
static const FieldTable sine_table = TABLE(sine_fields, NULL, NULL), gust_table = TABLE(gust_fields, NULL, NULL);
static const FieldTable wind_table = {wind_fields, FIELDS_N(wind_fields), sizeof(Command), "a wind: no target, every body with drag feels it",
                                      NULL, NULL, NULL};
const char *const codec_kind_names[] = {"step", "pulse", "ramp", "sine", "gust", "wind", NULL};
static const int kind_values[] = {DIST_STEP, DIST_PULSE, DIST_RAMP, DIST_SINE, DIST_GUST, DIST_WIND};
static const FieldTable *const kind_tables[] = {&step_dist_table, &pulse_table, &pulse_table, &sine_table, &gust_table, &wind_table};

/* the simulator's disturbance of a client's (command.h): a gust or a wind synthesized from its
 * spectrum (sim/disturbance.h gust_synthesize), then checked */
int codec_dist_build(const DistSpec *spec, double t_now, Disturbance *out, char *err,
                     size_t errlen) {
  memset(out, 0, sizeof *out);
  out->kind = spec->kind;
  out->target = spec->target;
  out->six = spec->six;
  out->start = t_now + spec->delay;
  out->duration = spec->duration;
  out->scale = 1.0;
  memcpy(out->F, spec->F, sizeof out->F);
  if (spec->kind == DIST_SINE) {
    out->freq = spec->freq_hz;
    out->phase = spec->phase_deg * DEG;
  }
  out->shear_z_ref = spec->shear_z_ref;
  out->shear_alpha = spec->shear_alpha;
  if ((spec->kind == DIST_GUST || spec->kind == DIST_WIND) &&
      gust_synthesize(spec->six ? 6 : 3, spec->mean, spec->sigma, spec->f_c_hz, spec->f_min_hz, spec->f_max_hz,
                      spec->n, spec->seed, &out->gust, err, errlen))
    return -1;
  return dist_check(out, err, errlen);
}

/* the counts agree, the spectrum is ordered, |mean| + 3 sigma within the bound, and what the
 * simulator would refuse refused here with its message */
static int dist_rules(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)obj, (void)path;
  DistSpec *d = &((Command *)s)->u.dist, probe;
  Disturbance tmp;
  char msg[200];
  int wind = d->kind == DIST_WIND, gust = d->kind == DIST_GUST || wind;
  d->six = d->n_F == 6;
  if (wind) d->target = DIST_MACRO;   /* no target: every body with drag */
  if (gust && !wind && d->n_sigma != d->n_F)
    return fields_fail(ctx, FERR_BAD, "sigma", err, errlen, "expected %d numbers, as mean", d->n_F);
  if (gust && !(d->f_min_hz < d->f_max_hz))
    return fields_fail(ctx, FERR_RANGE, "f_max_hz", err, errlen, "must be greater than f_min_hz = %g (got %s)", d->f_min_hz,
                       sim_num(d->f_max_hz).s);
  double FL = wind ? WIND_MAX_MS : ctx->range[CMD_R_FORCE - 1][1];
  for (int j = 0; gust && j < (d->six ? 6 : 3); j++)
    if (fabs(d->mean[j]) + 3.0 * d->sigma[j] > FL) {
      char p[24];
      snprintf(p, sizeof p, "sigma[%d]", j);
      return fields_fail(ctx, FERR_RANGE, p, err, errlen,
                         wind ? "|velocity| + 3 sigma must be <= %g m/s (got %s)" : "|mean| + 3 sigma must be <= the force limit %g (got %s)",
                         FL, sim_num(fabs(d->mean[j]) + 3.0 * d->sigma[j]).s);
    }
  probe = *d;
  if (probe.body[0]) probe.target = DIST_MACRO;
  if (codec_dist_build(&probe, 0.0, &tmp, msg, sizeof msg)) return fields_fail(ctx, FERR_RANGE, "", err, errlen, "%s", msg);
  return 0;
}
static const Field dist_fields[] = {
  CMD_HEAD,
  {.key = "kind", .type = FT_ENUM, .off = D(kind), .names = codec_kind_names, .values = kind_values, .variants = kind_tables},
};

/* ---- the commands' tables ------------------------------------------------------------------ */

#define ONE_OF(a, b) "{\"oneOf\": [{\"required\": [\"" a "\"]}, {\"required\": [\"" b "\"]}]}"
static const FieldTable subscribe_table = TABLE(subscribe_fields, NULL, NULL);
static const FieldTable gains_table = {gains_fields, FIELDS_N(gains_fields), sizeof(Command), NULL, ONE_OF("stage", "body"),
                                       gains_check, gains_omit};
static const FieldTable dist_table = TABLE(dist_fields, dist_rules, NULL);
static const FieldTable step_table = {step_fields, FIELDS_N(step_fields), sizeof(Command), NULL, ONE_OF("n", "dt"), step_check, NULL};
static const FieldTable time_scale_table = TABLE(time_scale_fields, NULL, NULL);
static const FieldTable resolver_table = TABLE(resolver_fields, NULL, NULL);
static const FieldTable auth_table = TABLE(auth_fields, NULL, NULL);

/* by type; the commands of no members but type and id: bare_table */
static const FieldTable *const tables[CMD_COUNT] = {
  [CMD_SUBSCRIBE] = &subscribe_table, [CMD_SET_GAINS] = &gains_table, [CMD_DISTURBANCE] = &dist_table,
  [CMD_STEP] = &step_table, [CMD_SET_TIME_SCALE] = &time_scale_table, [CMD_SET_RESOLVER] = &resolver_table,
  [CMD_AUTH] = &auth_table, [CMD_SET_TRAJECTORY] = &codec_traj_table, [CMD_SET_CONTROLLER] = &codec_controller_table,
  [CMD_CREATE_ROOM] = &codec_create_room_table, [CMD_JOIN_ROOM] = &codec_room_table, [CMD_CLOSE_ROOM] = &codec_room_table,
};
const FieldTable *codec_command_table(CommandType t) {
  return t < 0 || t >= CMD_COUNT ? NULL : tables[t] ? tables[t] : &bare_table;
}

void codec_command_ranges(const CommandLimits *lim, double range[CMD_R_COUNT][2]) {
  const double r[CMD_R_COUNT][2] = {
    {lim->rate_min_hz, lim->rate_max_hz}, {0, lim->gain_max}, {-lim->force_limit, lim->force_limit}, {0, lim->force_limit},
    {0, lim->time_scale_max}, {1, (double)lim->step_n_max}, {0, lim->step_dt_max}};
  memcpy(range, r, sizeof r);
}
