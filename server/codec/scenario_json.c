/* The short form of scenarios <-> SimDef (format: docs/scenario.md): its table, read over
 * sim_default_def() with messages that name the JSON field path and written back whole by the
 * reader and writer of both forms (spatial_scenario_json.c). */
#include "codec/codec.h"
#include "codec/json_build.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* sim/ names struct fields; the user wrote JSON paths. Prefixes of sim_check_def's messages
 * mapped to the path in the file ("rtol: ..." -> "solver.rtol: ..."). */
static const CodecRename sim_renames[] = {
  {"traj.n", "trajectory.waypoints"}, {"traj.", "trajectory."},
  {"tau_min[0]", "tau_min.macro"},    {"tau_min[1]", "tau_min.micro"},
  {"rtol", "solver.rtol"},            {"atol", "solver.atol"},
  {"max_steps", "solver.max_steps"},  {"max_step", "solver.max_step"},
  {"method", "solver.method"},        {"dt", "solver.dt"},
  {"end_mode", "end"},                {"n_dist", "disturbances"},
  {NULL, NULL},
};

static const cJSON *item_of(const cJSON *obj, const char *key) { return cJSON_GetObjectItemCaseSensitive(obj, key); }

/* ---- trajectory: waypoints {t, X, x} with the angles in degrees ---------------------------- */

static const double POSE_SCALES[3] = {0, 0, FIELD_DEG};   /* [x, y, angle_deg], kept with the angle in radians */
/* X is required; x defaults to X */
static int waypoint_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  Waypoint *w = s;
  char p[160];
  codec_errorf(p, sizeof p, "%s.X", path);
  if (!item_of(obj, "X")) return fields_fail(ctx, FERR_BAD, p, err, errlen, "missing (an array of 3 numbers)");
  if (!item_of(obj, "x")) memcpy(w->x, w->X, sizeof w->x);
  return 0;
}
static int waypoint_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  const Waypoint *w = s;
  (void)ctx;
  return strcmp(f->key, "x") == 0 && memcmp(w->X, w->x, sizeof w->X) == 0;
}
static const Field waypoint_fields[] = {
  {.key = "t", .type = FT_NUM, .off = offsetof(Waypoint, t), .flags = FIELD_REQ, .unit = "s"},
  {.key = "X", .type = FT_VEC, .off = offsetof(Waypoint, X), .n = 3, .scales = POSE_SCALES,
   .doc = "macro [x, y (m), phi (deg)]"},
  {.key = "x", .type = FT_VEC, .off = offsetof(Waypoint, x), .n = 3, .scales = POSE_SCALES,
   .doc = "micro [x, y (m), psi (deg)]; absent: X"},
};
static const FieldTable waypoint_table = {waypoint_fields, FIELDS_N(waypoint_fields), sizeof(Waypoint), NULL, NULL,
                                          waypoint_check, waypoint_omit};
/* the waypoints after the last zeroed, as a trajectory read whole */
static int traj_tail(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  Trajectory *tr = s;
  (void)obj, (void)path, (void)ctx, (void)err, (void)errlen;
  memset(tr->w + tr->n, 0, sizeof tr->w[0] * (size_t)(TRAJ_MAX_WAYPOINTS - tr->n));
  return 0;
}
static const Field traj_fields[] = {
  {.key = "waypoints", .type = FT_LIST, .off = offsetof(Trajectory, w), .n = TRAJ_MAX_WAYPOINTS, .lo = 1,
   .flags = FIELD_REQ, .sub = &waypoint_table, .count_off = offsetof(Trajectory, n)},
};
static const FieldTable traj_table = {traj_fields, 1, sizeof(Trajectory), NULL, NULL, traj_tail, NULL};

/* ---- the rest --------------------------------------------------------------------------- */

/* "robot": a dim-2 robot file of the paper's shape instead of "params" (docs/robot.md) */
static int planar_robot_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  const CodecScenarioUser *u = ctx->user;
  Robot *r;
  char msg[768];
  int rc = -1;
  (void)path;
  if (!it) return 0;
  if (!(r = malloc(sizeof *r))) return codec_errorf(err, errlen, "robot: out of memory");
  if (item_of(u->doc, "params")) codec_errorf(err, errlen, "robot: a scenario gives \"robot\" or \"params\", not both");
  else if (codec_scenario_robot(it, u->base_dir, r, err, errlen)) rc = -1;
  else if (r->dim != 2) codec_errorf(err, errlen, "robot: a dim-3 robot (a spatial scenario)");
  else if (codec_robot_params(r, slot, msg, sizeof msg)) codec_errorf(err, errlen, "robot: %s", msg);
  else rc = 0;
  free(r);
  return rc;
}
static const FieldHook planar_robot_hook = {planar_robot_read, NULL, "{\"type\": [\"string\", \"object\"]}"};

static int params_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path, (void)ctx;
  return it ? codec_params_update(it, slot, err, errlen) : 0;
}
static cJSON *params_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return codec_params_to_json(slot);
}
static const FieldHook params_hook = {params_read, params_write, "{\"type\": \"object\"}"};

#define GAIN(k, m, v) {.key = k, .type = FT_VEC, .off = offsetof(Gains, m), .n = 3, .def = v}
static const Field macro_gains[] = {GAIN("kp", kp, 1e6), GAIN("kd", kd, 1e8)}, micro_gains[] = {GAIN("kp", kp, 1e5), GAIN("kd", kd, 1e7)};
static const FieldTable macro_gain_table = {macro_gains, 2, sizeof(Gains), NULL, NULL, NULL, NULL};
static const FieldTable micro_gain_table = {micro_gains, 2, sizeof(Gains), NULL, NULL, NULL, NULL};
static const Field gains_fields[] = {
  {.key = "macro", .type = FT_OBJ, .off = 0, .sub = &macro_gain_table},
  {.key = "micro", .type = FT_OBJ, .off = sizeof(Gains), .sub = &micro_gain_table},
};
static const FieldTable gains_table = {gains_fields, 2, 2 * sizeof(Gains), NULL, NULL, NULL, NULL};
static const Field tau_fields[] = {
  {.key = "macro", .type = FT_NUM, .off = 0, .def = 100, .unit = "N"},
  {.key = "micro", .type = FT_NUM, .off = sizeof(double), .def = 1, .unit = "N"},
};
static const FieldTable tau_table = {tau_fields, 2, 2 * sizeof(double), NULL, NULL, NULL, NULL};

/* what sim_check_def refuses, with the field renamed to its JSON path */
static int short_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  char msg[512];
  (void)obj, (void)path, (void)ctx;
  return sim_check_def(s, msg, sizeof msg) ? codec_renamed(err, errlen, "", sim_renames, msg) : 0;
}

/* the short form (docs/scenario.md), read over sim_default_def(): what is absent stays the paper's */
static const Field scenario_fields[] = {
  {.key = "name", .type = FT_HOOK, .off = offsetof(SimDef, name), .hook = &codec_name_hook},
  {.key = "description", .type = FT_HOOK, .hook = &fields_text_hook},
  {.key = "params", .type = FT_HOOK, .off = offsetof(SimDef, params), .hook = &params_hook},
  {.key = "robot", .type = FT_HOOK, .off = offsetof(SimDef, params), .hook = &planar_robot_hook},
  {.key = "trajectory", .type = FT_OBJ, .off = offsetof(SimDef, traj), .sub = &traj_table},
  CODEC_DISTS_FIELD(SimDef),
  {.key = "gains", .type = FT_OBJ, .off = offsetof(SimDef, gains), .sub = &gains_table},
  CODEC_RESOLVER_FIELD(SimDef),
  {.key = "tau_min", .type = FT_OBJ, .off = offsetof(SimDef, tau_min), .sub = &tau_table},
  CODEC_RUN_FIELDS(SimDef),
};
const FieldTable codec_short_scenario_table = {
  scenario_fields, FIELDS_N(scenario_fields), sizeof(SimDef),
  "the short form of a scenario for the paper's robot (params, macro/micro waypoints X, x), translated at load into the "
  "body-named form; every key has the paper scenario's value when absent", NULL, short_check, NULL};
