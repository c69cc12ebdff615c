/* JSON <-> SpatialDef: scenarios of dim-3 robots and of dim-2 robots of other shapes than the
 * paper's (docs/scenario.md, "Spatial scenarios"). Everything names bodies by name; a disturbance is
 * the planar scenario's object with a body as target and, in 3-D, the full wrench. */
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"
#include "codec/command.h"
#include "codec/schema.h"
#include "sim/robot_sanity.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const double PI = 3.14159265358979323846;

int codec_robots_dir(const char *scenario_dir, char *out, size_t n) {
  const char *dir = scenario_dir && scenario_dir[0] ? scenario_dir : ".";
  snprintf(out, n, "%s/../../robots", dir);
  if (access(out, R_OK | X_OK) == 0) {
    char near[4096];
    snprintf(near, sizeof near, "%s/../robots", dir);
    if (access(near, R_OK | X_OK) != 0) return 0;   /* a scenario group's folder: scenarios/control */
  }
  snprintf(out, n, "%s/../robots", dir);
  return 0;
}

int codec_robot_path(const char *file, const char *base_dir, char *out, size_t n) {
  const char *dir = base_dir && base_dir[0] ? base_dir : ".";
  /* a plain name: the robot folder of the scenario's folder, as the server looks it up */
  if (codec_plain_name_ok(file)) {
    char robots[4096];
    codec_robots_dir(dir, robots, sizeof robots);
    codec_json_in_dir(out, n, robots, file);
    if (access(out, R_OK) == 0) return 0;
  }
  if (file[0] != '/' && base_dir && base_dir[0]) {
    snprintf(out, n, "%s/%s", base_dir, file);
    if (access(out, R_OK) == 0) return 0;
  }
  snprintf(out, n, "%s", file);
  return 0;
}

static const cJSON *item_of(const cJSON *obj, const char *key) { return cJSON_GetObjectItemCaseSensitive(obj, key); }

/* the bodies' poses of the short form's one segment, {from, to, rotation_deg} (to: from when
 * absent), or of a waypoint, {p, rotation_deg} (written; read by codec_body_traj_read): dim
 * numbers (m, world) and one angle about z in 2-D or a rotation vector in 3-D (deg), below 180
 * degrees. Declared once for the reader and the writer by the tables below, whose struct is
 * body j's row of the arrays (ROW_SIZE: they are one pose apart, the stride of FT_BODIES). */
typedef struct Poses {
  double from[ROBOT_MAX_BODIES][3], to[ROBOT_MAX_BODIES][3], deg[ROBOT_MAX_BODIES][3];
} Poses;
#define ROW_SIZE (3 * sizeof(double))
#define AT(row, m) ((double *)((char *)(row) + offsetof(Poses, m)))
static int segment_check(const cJSON *obj, const char *path, void *row, FieldsCtx *ctx, char *err, size_t errlen) {
  const double *deg = AT(row, deg);
  (void)ctx;
  if (!item_of(obj, "to")) memcpy(AT(row, to), AT(row, from), 3 * sizeof(double));
  if (sqrt(deg[0] * deg[0] + deg[1] * deg[1] + deg[2] * deg[2]) >= 180.0)
    return codec_errorf(err, errlen, "%s.rotation_deg: the rotation must be below 180 degrees", path);
  return 0;
}
#define MOVE_VEC(k, m) {.key = k, .type = FT_VEC, .off = offsetof(Poses, m), .n = FIELD_DIM}
static const Field rotations[] = {   /* by dim: an angle about z, a rotation vector */
  {.type = FT_NUM, .off = offsetof(Poses, deg[0][2])}, {.type = FT_VEC, .off = offsetof(Poses, deg), .n = 3}};
#define MOVE_ROT {.key = "rotation_deg", .type = FT_ONEOF, .alts = rotations, .n_alts = 2}
static const Field seg[] = {MOVE_VEC("from", from), MOVE_VEC("to", to), MOVE_ROT}, wp[] = {MOVE_VEC("p", from), MOVE_ROT};
static const FieldTable move_tables[2] = {   /* [a waypoint's] */
  {seg, 3, ROW_SIZE, NULL, NULL, segment_check, NULL}, {wp, 2, ROW_SIZE, NULL, NULL, NULL, NULL}};
/* {NAME: pose} of the bodies, each read over its home position (a waypoint's: written only) */
#define MOVE_BODIES(w) \
  {.key = "bodies", .type = FT_BODIES, .n = ROBOT_MAX_BODIES, .sub = &move_tables[w], .flags = FIELD_OVER}
static const Field wp_bodies = MOVE_BODIES(1);
/* the trajectory's members: the segment's duration and bodies (read by these fields), or the waypoints
 * (read by codec_body_traj_read, each by codec_body_waypoint_table); declared for the schema, which says the
 * two forms exclude each other */
static const Field move_fields[] = {
  {.key = "duration", .type = FT_NUM, .flags = FIELD_GT | FIELD_DEF, .lo = 0, .hi = INFINITY, .def = 10,
   .doc = "s, of the one segment from the home poses (or from) to the bodies' to"},
  MOVE_BODIES(0),
  {.key = "waypoints", .type = FT_LIST, .n = TRAJ_MAX_WAYPOINTS, .lo = 1, .sub = &codec_body_waypoint_table,
   .doc = "body-named waypoints (set_trajectory's): instead of duration and bodies"},
};
static const FieldTable move_table = {
  move_fields, FIELDS_N(move_fields), sizeof(SpatialMove), "absent: the home poses held for 10 s",
  "{\"not\": {\"required\": [\"waypoints\"], \"anyOf\": [{\"required\": [\"duration\"]}, {\"required\": [\"bodies\"]}]}}",
  NULL, NULL};

/* trajectory: the one segment of the short form, duration and bodies {NAME: pose} (move_fields); or
 * the body-named waypoints (codec_body_traj_read, the form of set_trajectory: a body a waypoint
 * does not name holds its pose of the waypoint before, at the first its home pose). Absent: the
 * home poses held for 10 s */
static int move_read(const cJSON *obj, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  static const char *const keys[] = {"duration", "bodies", "waypoints", NULL};
  static BodyTraj bt;   /* 9 kB, off the stack; scenarios are read by one thread */
  const Robot *r = &((const SpatialDef *)ctx->root)->robot;
  double T = 10, rot[ROBOT_MAX_BODIES][3] = {{0}};
  Poses sg = {0};
  const cJSON *w = item_of(obj, "waypoints"), *b = item_of(obj, "bodies"), *d = item_of(obj, "duration");
  CommandError e;
  if (obj && codec_check_keys(obj, path, keys, err, errlen)) return -1;
  if (w && (d || b)) return codec_errorf(err, errlen, "trajectory.waypoints: give waypoints or duration and bodies, not both");
  for (int j = 0; j < r->n_bodies; j++) {
    memcpy(sg.from[j], r->body[j].p0, sizeof sg.from[j]);
    memcpy(sg.to[j], sg.from[j], sizeof sg.to[j]);
  }
  if (w && (codec_body_traj_read(w, &bt, &e) ||
            codec_body_traj_resolve(&bt, r, (const double(*)[3])sg.from, (const double(*)[3])rot, 0.0, slot, &e)))
    return codec_errorf(err, errlen, "trajectory.%s", e.message);
  if (w) return 0;
  if (fields_read_value(d, "trajectory.duration", &move_fields[0], &T, ctx, err, errlen) ||
      fields_read_value(b, "trajectory.bodies", &move_fields[1], &sg, ctx, err, errlen))
    return -1;
  for (int j = 0; j < r->n_bodies; j++)
    for (int k = 0; k < 3; k++) rot[j][k] = sg.deg[j][k] * (PI / 180.0);
  ssim_move_segment(slot, r->n_bodies, T, (const double(*)[3])sg.from, (const double(*)[3])sg.to, (const double(*)[3])rot);
  return 0;
}

/* degrees that the reader turns back into exactly rad (deg * pi / 180) */
static double deg_of(double rad) {
  double deg = rad * (180.0 / PI);
  for (int prec = 15; prec <= 17; prec++) {
    char buf[40];
    snprintf(buf, sizeof buf, "%.*g", prec, deg);
    double v = strtod(buf, NULL);
    if (v * (PI / 180.0) == rad) return v;
  }
  return deg;
}

/* trajectory: the short form's one segment {duration, bodies} when it holds it (out of the home
 * orientation), else the waypoints [{t, bodies}] */
static cJSON *move_write(const void *slot, const FieldsCtx *ctx) {
  const SpatialMove *mv = slot;
  const Robot *r = &((const SpatialDef *)ctx->root)->robot;
  int segment = mv->n == 2 && mv->t[0] == 0;
  for (int j = 0; segment && j < r->n_bodies; j++)
    segment = mv->rot[0][j][0] == 0 && mv->rot[0][j][1] == 0 && mv->rot[0][j][2] == 0;
  cJSON *traj = cJSON_CreateObject(), *wps = NULL;
  int ok = segment ? cJSON_AddNumberToObject(traj, "duration", mv->t[1]) != NULL
                   : (wps = cJSON_AddArrayToObject(traj, "waypoints")) != NULL;
  Poses sg = {0};
  for (int i = 0; ok && i < (segment ? 1 : mv->n); i++) {
    for (int j = 0; j < r->n_bodies; j++) {
      memcpy(sg.from[j], mv->p[i][j], sizeof sg.from[j]);
      memcpy(sg.to[j], mv->p[1][j], sizeof sg.to[j]);
      for (int k = 0; k < 3; k++) sg.deg[j][k] = deg_of(mv->rot[segment ? 1 : i][j][k]);
    }
    cJSON *w = segment ? traj : cJSON_CreateObject();
    cJSON *bodies = fields_write_value(segment ? &move_fields[1] : &wp_bodies, &sg, ctx);
    ok = (segment || (cJSON_AddItemToArray(wps, w) && cJSON_AddNumberToObject(w, "t", mv->t[i]))) &&
         cJSON_AddItemToObject(w, "bodies", bodies);
    if (!ok) cJSON_Delete(bodies);
  }
  if (!ok) cJSON_Delete(traj);
  return ok ? traj : NULL;
}
static const FieldHook move_hook = {move_read, move_write, NULL};   /* described by move_table */

/* ---- the document's table: hooks for what names bodies ---------------------------------- */

static int robot_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  CodecScenarioUser *u = ctx->user;
  (void)path;
  if (!it) return codec_errorf(err, errlen, "robot: missing (a robot file or a robot object)");
  if (codec_scenario_robot(it, u->base_dir, slot, err, errlen)) return -1;
  ctx->robot = slot;   /* the fields after it name its bodies (disturbance targets; NULL in the short form: macro, micro) */
  ctx->dim = ctx->robot->dim;
  return 0;
}
static cJSON *robot_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return codec_robot_to_json(slot);
}
static const FieldHook robot_hook = {robot_read, robot_write, "{\"type\": [\"string\", \"object\"]}"};

/* every body's gains {kp, kd}, both required (the hook reads an absent one as missing), each >= 0: one body's axes
 * (codec_body_axes_read) */
static int axes_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  return codec_body_axes_read(it, path, ctx->dim, 0, slot, err, errlen);
}
static cJSON *axes_write(const void *slot, const FieldsCtx *ctx) { return codec_body_axes_json(slot, ctx->dim); }
static const FieldHook axes_hook = {
  axes_read, axes_write,
  "{\"type\": \"array\", \"minItems\": 3, \"maxItems\": 6, \"anyOf\": [{\"minItems\": 3, \"maxItems\": 3}, "
  "{\"minItems\": 6, \"maxItems\": 6}], \"items\": {\"type\": \"number\", \"minimum\": 0}}"};
static int body_gains_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  const SpatialGains *g = s;
  (void)obj, (void)ctx;
  for (int k = 0; k < 6; k++)
    if (g->kp[k] < 0 || g->kd[k] < 0) return codec_errorf(err, errlen, "%s: gains must be >= 0", path);
  return 0;
}
static const Field body_gains_fields[] = {
  {.key = "kp", .type = FT_HOOK, .off = offsetof(SpatialGains, kp), .hook = &axes_hook, .flags = FIELD_REQ,
   .doc = "per axis, each >= 0: x, y, angle (dim 2) or x, y, z, about x, y, z (dim 3); N/m, N*m/rad"},
  {.key = "kd", .type = FT_HOOK, .off = offsetof(SpatialGains, kd), .hook = &axes_hook, .flags = FIELD_REQ,
   .doc = "as kp; N*s/m, N*m*s/rad"},
};
static const FieldTable body_gains_table = {body_gains_fields, 2, sizeof(SpatialGains), NULL, NULL, body_gains_check, NULL};

static int ctrl_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  return it ? codec_controller_from_json(it, path, &((const SpatialDef *)ctx->root)->robot, slot, err, errlen) : 0;
}
static cJSON *ctrl_write(const void *slot, const FieldsCtx *ctx) {
  return codec_controller_to_json(&((const SpatialDef *)ctx->root)->robot, slot);
}
static const FieldHook ctrl_hook = {ctrl_read, ctrl_write, NULL};   /* described by codec_spatial_controller_table */

/* tau_min: {NAME: N} */
static const Field tau_fields[] = {{.key = FIELDS_ITEM, .type = FT_NUM, .flags = FIELD_REQ}};
static const FieldTable tau_table = {tau_fields, 1, sizeof(double), NULL, NULL, NULL, NULL};

/* the controller is written when it is not the default one, and always for the paper's shape,
 * so that it reads back onto this model */
static int scenario_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  const SpatialDef *def = s;
  ModelParams p;
  char msg[256];
  (void)ctx;
  return f->hook == &ctrl_hook && def->ctrl.law == SPATIAL_LAW_PD && def->ctrl.cable_model == SPATIAL_CABLES_RIGID &&
         !(def->robot.dim == 2 && codec_robot_params(&def->robot, &p, msg, sizeof msg) == 0);
}

/* the simulator's own checks of the definition and of its start state */
static int scenario_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)obj, (void)path, (void)ctx;
  return ssim_check_def(s, err, errlen) || ssim_check_start(s, err, errlen) ? -1 : 0;
}

static const Field scenario_fields[] = {
  {.key = "name", .type = FT_HOOK, .off = offsetof(SpatialDef, name), .hook = &codec_name_hook},
  {.key = "description", .type = FT_HOOK, .hook = &fields_text_hook},
  {.key = "robot", .type = FT_HOOK, .off = offsetof(SpatialDef, robot), .hook = &robot_hook, .flags = FIELD_REQ},
  {.key = "trajectory", .type = FT_HOOK, .off = offsetof(SpatialDef, move), .hook = &move_hook, .sub = &move_table},
  CODEC_DISTS_FIELD(SpatialDef),
  {.key = "gains", .type = FT_BODIES, .off = offsetof(SpatialDef, gains), .sub = &body_gains_table, .flags = FIELD_REQ,
   .need = "every body needs its gains"},
  {.key = "controller", .type = FT_HOOK, .off = offsetof(SpatialDef, ctrl), .hook = &ctrl_hook,
   .sub = &codec_spatial_controller_table},
  CODEC_RESOLVER_FIELD(SpatialDef),
  {.key = "tau_min", .type = FT_BODIES, .off = offsetof(SpatialDef, tau_pre), .sub = &tau_table},
  CODEC_RUN_FIELDS(SpatialDef),
};
const FieldTable codec_scenario_table = {
  scenario_fields, FIELDS_N(scenario_fields), sizeof(SpatialDef),
  "a scenario (docs/scenario.md): a robot, its trajectory, gains and disturbances by body name, the run's settings", NULL,
  scenario_check, scenario_omit};

/* a scenario file of either form, relative files next to it; messages start with the path */
static int load_file(const char *path, int spatial, void *out, char *err, size_t errlen) {
  char msg[1024], dir[4096];
  cJSON *root;
  if (codec_read_json_doc(path, &root, dir, sizeof dir, err, errlen)) return -1;
  int rc = codec_scenario_read(root, dir, spatial, out, msg, sizeof msg);
  if (rc) codec_errorf(err, errlen, "%s: %s", path, msg);
  cJSON_Delete(root);
  return rc;
}
int codec_load_spatial_scenario_file(const char *path, SpatialDef *out, char *err, size_t errlen) {
  return load_file(path, 1, out, err, errlen);
}
int codec_load_scenario_file(const char *path, SimDef *out, char *err, size_t errlen) { return load_file(path, 0, out, err, errlen); }

int codec_scenario_doc_is_spatial(const cJSON *doc, const char *base_dir) {
  char err[1024];
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(doc, "robot");
  const cJSON *tr = cJSON_GetObjectItemCaseSensitive(doc, "trajectory");
  const cJSON *w = cJSON_IsObject(tr) ? cJSON_GetObjectItemCaseSensitive(tr, "waypoints") : NULL;
  /* the body-named form (trajectory.bodies, waypoints of bodies, a controller) is the generic
   * stack's for every robot */
  int body_named = (cJSON_IsObject(tr) && cJSON_GetObjectItemCaseSensitive(tr, "bodies")) ||
                   (cJSON_IsArray(w) && cJSON_IsObject(w->child) && cJSON_GetObjectItemCaseSensitive(w->child, "bodies")) ||
                   cJSON_GetObjectItemCaseSensitive(doc, "controller") != NULL;
  Robot *r = it ? calloc(1, sizeof *r) : NULL;
  int spatial = 0;
  if (r && codec_scenario_robot(it, base_dir, r, err, sizeof err) == 0) {
    ModelParams p;
    spatial = r->dim == 3 || codec_robot_params(r, &p, err, sizeof err) != 0 || body_named;
  } else if (r) {
    spatial = body_named;   /* a robot that does not load: the reader of the form it is written in says why */
  }
  free(r);
  return spatial;
}

int codec_scenario_is_spatial(const char *path) {
  cJSON *root;
  char err[512], dir[4096];
  if (codec_read_json_doc(path, &root, dir, sizeof dir, err, sizeof err)) return 0;
  int spatial = codec_scenario_doc_is_spatial(root, dir);
  cJSON_Delete(root);
  return spatial;
}

/* ---- both forms: the body-named one (SpatialDef) and the short one (SimDef), each a table read
 * over its defaults and checked by the table's check hook ----------------------------------- */

static const FieldTable *const form_table[] = {&codec_short_scenario_table, &codec_scenario_table};

static const size_t form_dists[] = {offsetof(SimDef, n_dist), offsetof(SpatialDef, n_dist)};
void codec_scenario_free(SimDef *def) { codec_dists_free(def, form_dists[0]); }
void codec_spatial_scenario_free(SpatialDef *def) { codec_dists_free(def, form_dists[1]); }

int codec_scenario_read(const cJSON *doc, const char *base_dir, int spatial, void *out, char *err, size_t errlen) {
  size_t size = form_table[spatial]->size;
  CodecScenarioUser u = {base_dir, doc};
  FieldsCtx ctx = {.keep = 1, .items = 1, .user = &u};
  if (!spatial && !cJSON_IsObject(doc)) return codec_errorf(err, errlen, "scenario: expected an object");
  void *def = calloc(1, size);
  if (!def) return codec_errorf(err, errlen, "scenario: out of memory");
  /* what is absent: the table's defaults; in the short form the paper's (sim_default_def) */
  if (spatial) fields_defaults(form_table[1], def);
  else *(SimDef *)def = sim_default_def();
  int rc = fields_read(doc, "", form_table[spatial], def, &ctx, err, errlen);
  if (rc == 0) memcpy(out, def, size);   /* the csv rows now belong to *out */
  else codec_dists_free(def, form_dists[spatial]);
  free(def);
  return rc;
}

int codec_scenario_from_json(const cJSON *obj, SimDef *out, const char *base_dir, char *err, size_t errlen) {
  return codec_scenario_read(obj, base_dir, 0, out, err, errlen);
}
int codec_spatial_scenario_from_json(const cJSON *obj, SpatialDef *out, const char *base_dir, char *err, size_t errlen) {
  return codec_scenario_read(obj, base_dir, 1, out, err, errlen);
}

/* every field written by its form's table, a body-named one's robot inline */
static cJSON *write_form(const void *def, int spatial) {
  const Robot *r = spatial ? &((const SpatialDef *)def)->robot : NULL;
  CodecScenarioUser u = {NULL, NULL};
  FieldsCtx ctx = {.dim = r ? r->dim : 0, .user = &u, .robot = r};
  return fields_write(form_table[spatial], def, &ctx);
}
cJSON *codec_scenario_to_json(const SimDef *def) { return write_form(def, 0); }
cJSON *codec_spatial_scenario_to_json(const SpatialDef *def) { return write_form(def, 1); }

int codec_scenario_probe(const cJSON *doc, const char *base_dir, int spatial, cJSON **full, char *err, size_t errlen) {
  void *def = calloc(1, form_table[spatial]->size);
  int rc;
  if (!def) return codec_errorf(err, errlen, "out of memory");
  rc = codec_scenario_read(doc, base_dir, spatial, def, err, errlen);
  if (rc == 0 && full && !(*full = write_form(def, spatial))) rc = codec_errorf(err, errlen, "out of memory");
  codec_dists_free(def, form_dists[spatial]);
  free(def);
  return rc;
}
