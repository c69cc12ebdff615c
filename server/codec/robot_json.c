/* JSON <-> Robot: robot files (docs/robot.md), declared once in field tables (codec/fields.h)
 * from which the reader, the writer and docs/robot.schema.json come. Every message names the
 * field ("cables[3].density: must be in [0, 100000] kg/m (got -1)"); file loads prefix the
 * path. Hand code only for what a table cannot say: the inertia's tensor form (its number form, a
 * dim-2 one, is the table's) and the cross-field rules in the check hooks. */
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"
#include "codec/schema.h"
#include "model/lumped.h"
#include "sim/robot_sanity.h"

#include <math.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* ---- hooks: what a table cannot say ------------------------------------------------------ */

/* dim 3: a 3x3 tensor as 3 rows (dim 2: a number, the table's inertias[0]) */
static int inertia_read(const cJSON *in, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  double *I = slot;
  const Field row = {.key = "", .type = FT_VEC, .n = 3};
  if (!cJSON_IsArray(in) || cJSON_GetArraySize(in) != 3)
    return codec_errorf(err, errlen, "%s: %s (a 3x3 tensor as 3 rows)", path, in ? "expected an array of 3 rows" : "missing");
  for (int i = 0; i < 3; i++) {
    char fr[288];
    snprintf(fr, sizeof fr, "%s[%d]", path, i);
    if (fields_read_value(cJSON_GetArrayItem(in, i), fr, &row, I + 3 * i, ctx, err, errlen)) return -1;
    for (int k = 0; k < 3; k++)
      if (!(fabs(I[3 * i + k]) <= ROBOT_INERTIA_MAX))
        return codec_errorf(err, errlen, "%s: every entry must be in [-%g, %g] kg m^2 (got %s)", path, ROBOT_INERTIA_MAX,
                            ROBOT_INERTIA_MAX, sim_num(I[3 * i + k]).s);
  }
  return 0;
}

cJSON *codec_rows(const double *M, int n, int m) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++)
    if (!cJSON_AddItemToArray(a, cJSON_CreateDoubleArray(M + (size_t)i * (size_t)m, m))) {
      cJSON_Delete(a);
      return NULL;
    }
  return a;
}

static cJSON *inertia_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return codec_rows(slot, 3, 3);
}

static const FieldHook inertia_hook = {
  inertia_read, inertia_write,
  "{\"type\": \"array\", \"minItems\": 3, \"maxItems\": 3, \"items\": {\"type\": \"array\", \"minItems\": 3,"
  " \"maxItems\": 3, \"items\": {\"type\": \"number\", \"minimum\": -1e15, \"maximum\": 1e15}}}"};
/* by dim: kg m^2 about z (the diagonal's other two equal it: body_check), or the tensor */
static const Field inertias[] = {
  {.type = FT_NUM, .off = offsetof(RobotBody, inertia[8]), .flags = FIELD_REQ | FIELD_GT, .hi = ROBOT_INERTIA_MAX,
   .unit = "kg m^2"},
  {.type = FT_HOOK, .off = offsetof(RobotBody, inertia), .hook = &inertia_hook}};

/* ---- the tables ------------------------------------------------------------------------- */

#define VEC_DOC "dim numbers: [x, y] for dim 2, [x, y, z] for dim 3"
#define POINT(k, st, m, fl, text)                                                                      \
  {.key = k, .type = FT_VEC, .off = offsetof(st, m), .n = FIELD_DIM, .flags = fl, .lo = -ROBOT_LENGTH_MAX,      \
   .hi = ROBOT_LENGTH_MAX, .unit = "m", .doc = text}

typedef struct DragView { double area, cd; } DragView;   /* RobotBody's drag_area, drag_cd */
_Static_assert(offsetof(RobotBody, drag_cd) == offsetof(RobotBody, drag_area) + sizeof(double), "drag layout");
_Static_assert(offsetof(RobotCable, tau_max) == offsetof(RobotCable, tau_min) + sizeof(double), "limits layout");

static const Field drag_fields[] = {
  {.key = "area", .type = FT_NUM, .off = offsetof(DragView, area), .flags = FIELD_REQ, .hi = INFINITY,
   .doc = "m^2, frontal area"},
  {.key = "cd", .type = FT_NUM, .off = offsetof(DragView, cd), .flags = FIELD_REQ, .hi = INFINITY, .doc = "drag coefficient"},
};
const FieldTable codec_robot_drag_table = {drag_fields, FIELDS_N(drag_fields), sizeof(DragView), NULL, NULL, NULL, NULL};

static const double Q_HOME[4] = {1, 0, 0, 0}, CD_DEFAULT[2] = {1.2, 0.008};   /* MoorDyn's usual C_dn, C_dt */

/* "ground" is reserved; a dim-2 body's inertia about z is the diagonal of its tensor */
static int body_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  RobotBody *b = s;
  (void)obj;
  if (ctx->dim == 2) b->inertia[0] = b->inertia[4] = b->inertia[8];
  if (strcmp(b->name, "ground") == 0) return codec_errorf(err, errlen, "%s.name: \"ground\" is reserved", path);
  return 0;
}

static const Field body_fields[] = {
  {.key = "name", .type = FT_STR, .off = offsetof(RobotBody, name), .n = 32, .flags = FIELD_REQ,
   .doc = "unique; not \"ground\""},
  {.key = "mass", .type = FT_NUM, .off = offsetof(RobotBody, mass), .flags = FIELD_REQ, .lo = ROBOT_MASS_MIN,
   .hi = ROBOT_MASS_MAX, .unit = "kg", .doc = "kg, 1e-6 to 1e9"},
  {.key = "inertia", .type = FT_ONEOF, .flags = FIELD_REQ, .alts = inertias, .n_alts = 2,
   .doc = "about the CoM in the body frame: kg m^2 about z (dim 2), or a symmetric positive definite 3x3 tensor as 3 "
          "rows (dim 3), each entry within +-1e15"},
  POINT("position", RobotBody, p0, 0, "home position of the CoM (m, world), " VEC_DOC ", each within +-1e5; default the origin"),
  {.key = "orientation", .type = FT_VEC, .off = offsetof(RobotBody, q0), .n = 4, .flags = FIELD_DIM3, .defv = Q_HOME,
   .doc = "dim 3 only: home orientation, unit quaternion [w, x, y, z] body -> world; default [1, 0, 0, 0]"},
  {.key = "drag", .type = FT_OBJ, .off = offsetof(RobotBody, drag_area), .flags = FIELD_OMIT0, .sub = &codec_robot_drag_table,
   .doc = "aerodynamic drag in a wind disturbance: 1/2 air_density cd area |u| u at the CoM, u = wind at the CoM - "
          "body velocity; default none"},
};
static const FieldTable body_table = {body_fields, FIELDS_N(body_fields), sizeof(RobotBody), NULL,
                                      "{\"not\": {\"properties\": {\"name\": {\"const\": \"ground\"}}}}", body_check, NULL};

static int winch_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  (void)ctx;
  return !isfinite(*(const double *)((const char *)s + f->off));   /* a limit not given is absent */
}

static const Field winch_fields[] = {
  {.key = "bandwidth_hz", .type = FT_NUM, .off = offsetof(RobotWinch, bandwidth_hz), .flags = FIELD_REQ | FIELD_GT,
   .hi = INFINITY,
   .doc = "Hz"},
  {.key = "rate_max_N_per_s", .type = FT_NUM, .off = offsetof(RobotWinch, rate_max), .flags = FIELD_GT, .hi = INFINITY,
   .def = INFINITY, .doc = "N/s; default: no limit"},
  {.key = "power_max_W", .type = FT_NUM, .off = offsetof(RobotWinch, power_max), .flags = FIELD_GT, .hi = INFINITY,
   .def = INFINITY, .doc = "W; default: no limit"},
};
const FieldTable codec_robot_winch_table = {winch_fields, FIELDS_N(winch_fields), sizeof(RobotWinch), NULL, NULL, NULL,
                                             winch_omit};

static const char *const cable_models[] = {"rigid", "catenary", "lumped", NULL};

/* cross-field rules of a cable: min < max; EA for a catenary or lumped cable; segments and
 * damping_ratio for a lumped one only; no winch key: no winch */
static int cable_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  RobotCable *c = s;
  (void)ctx;
  if (!(c->tau_min < c->tau_max))
    return codec_errorf(err, errlen, "%s.tension_limits: expected [min, max] with min < max (got [%g, %g])", path,
                        c->tau_min, c->tau_max);
  const cJSON *sg = cJSON_GetObjectItemCaseSensitive(obj, "segments"), *z = cJSON_GetObjectItemCaseSensitive(obj, "damping_ratio");
  if (c->model != ROBOT_CABLE_LUMPED) {
    if (sg || z) return codec_errorf(err, errlen, "%s.%s: only for a \"lumped\" cable", path, sg ? "segments" : "damping_ratio");
    c->segments = 0;
    c->damping_ratio = 0.0;
  }
  if (c->model != ROBOT_CABLE_RIGID && !cJSON_GetObjectItemCaseSensitive(obj, "EA"))
    return codec_errorf(err, errlen, "%s.EA: missing (a %s cable needs its axial stiffness, N)", path,
                        c->model == ROBOT_CABLE_LUMPED ? "lumped" : "catenary");
  if (!cJSON_GetObjectItemCaseSensitive(obj, "winch")) memset(&c->winch, 0, sizeof c->winch);
  return 0;
}

/* a variant's keys: segments and damping_ratio for a lumped cable, drag_coefficients with a diameter */
static int cable_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  const RobotCable *c = s;
  (void)ctx;
  if (f->off == offsetof(RobotCable, segments) || f->off == offsetof(RobotCable, damping_ratio))
    return c->model != ROBOT_CABLE_LUMPED;
  return f->off == offsetof(RobotCable, cd) && !(c->diameter > 0);
}

static const char *const ground[] = {"ground", NULL};
static const int GROUND[] = {ROBOT_GROUND};
static const Field cable_fields[] = {
  {.key = "name", .type = FT_STR, .off = offsetof(RobotCable, name), .n = ROBOT_CABLE_NAME, .flags = FIELD_OMIT0,
   .doc = "the cable's name in frames, summaries and the dashboard; default: its body's initial and a count per body "
          "(L1..L8, C1..C8), unique"},
  {.key = "anchor", .type = FT_BODY, .off = offsetof(RobotCable, anchor), .flags = FIELD_REQ, .names = ground, .values = GROUND,
   .doc = "\"ground\" or the name of an earlier body: where the winch is"},
  POINT("anchor_point", RobotCable, A0, FIELD_REQ,
        "winch point A in the anchor's frame (the world for the ground), m, " VEC_DOC ", each within +-1e5"),
  {.key = "body", .type = FT_BODY, .off = offsetof(RobotCable, body), .flags = FIELD_REQ,
   .doc = "the body the cable is attached to"},
  POINT("point", RobotCable, B0, FIELD_REQ, "attachment point B in that body's frame, m, " VEC_DOC ", each within +-1e5"),
  {.key = "density", .type = FT_NUM, .off = offsetof(RobotCable, rho), .flags = FIELD_REQ, .hi = ROBOT_DENSITY_MAX,
   .unit = "kg/m", .doc = "kg/m, at most 1e5"},
  {.key = "tension_limits", .type = FT_VEC, .off = offsetof(RobotCable, tau_min), .n = 2, .flags = FIELD_REQ,
   .lo = -ROBOT_FORCE_MAX, .hi = ROBOT_FORCE_MAX, .unit = "N", .doc = "[min, max] N, min < max, within +-1e12"},
  {.key = "model", .type = FT_ENUM, .off = offsetof(RobotCable, model), .flags = FIELD_DEF, .names = cable_models,
   .doc = "a straight rigid rod (the paper's law), Irvine's elastic catenary (docs/model.md, \"Catenary cables\") or "
          "MoorDyn's lumped-mass line (docs/model.md, \"Lumped-mass cables\"; dim 3 only)"},
  {.key = "segments", .type = FT_INT, .off = offsetof(RobotCable, segments), .flags = FIELD_DEF | FIELD_KEEP, .lo = LUMPED_MIN_SEG,
   .hi = LUMPED_MAX_SEG, .def = 20,
   .doc = "a lumped cable's number of equal segments N (N + 1 nodes); only for \"lumped\""},
  {.key = "damping_ratio", .type = FT_NUM, .off = offsetof(RobotCable, damping_ratio), .flags = FIELD_DEF | FIELD_KEEP, .hi = INFINITY,
   .def = 1.0,
   .doc = "a lumped cable's damping ratio zeta of its segments' axial modes: BA = zeta l0 sqrt(EA rho) (MoorDyn's); "
          "only for \"lumped\""},
  {.key = "EA", .type = FT_NUM, .off = offsetof(RobotCable, EA), .flags = FIELD_GT | FIELD_OMIT0, .hi = INFINITY, .unit = "N",
   .doc = "axial stiffness E A, N: required for a catenary or lumped cable; optional for a rigid one, whose dynamics "
          "ignore it (the statics of mmsim workspace use it: EA/L along the cable)"},
  {.key = "diameter", .type = FT_NUM, .off = offsetof(RobotCable, diameter), .flags = FIELD_OMIT0, .hi = INFINITY,
   .unit = "m",
   .doc = "m, for a wind's drag on the cable (catenary cables: a uniform load; lumped cables: on each node, "
          "docs/robot.md); default 0: none"},
  {.key = "drag_coefficients", .type = FT_VEC, .off = offsetof(RobotCable, cd), .n = 2, .hi = INFINITY, .defv = CD_DEFAULT,
   .doc = "[C_dn, C_dt], both >= 0; default [1.2, 0.008]"},
  {.key = "winch", .type = FT_OBJ, .off = offsetof(RobotCable, winch), .flags = FIELD_OMIT0, .sub = &codec_robot_winch_table,
   .doc = "optional: the winch that delivers this cable's tension (issue 23): the tension follows the command through "
          "a first-order lag of bandwidth_hz, its rate limited to rate_max_N_per_s and its power |tau L'| to "
          "power_max_W (a limit not given is absent). Without it the tension is applied as commanded."},
};
static const FieldTable cable_table = {
  cable_fields, FIELDS_N(cable_fields), sizeof(RobotCable), NULL,
  "{\"allOf\": [{\"if\": {\"properties\": {\"model\": {\"enum\": [\"catenary\", \"lumped\"]}}, \"required\": [\"model\"]},"
  " \"then\": {\"required\": [\"EA\"]}}, {\"if\": {\"not\": {\"properties\": {\"model\": {\"const\": \"lumped\"}},"
  " \"required\": [\"model\"]}}, \"then\": {\"not\": {\"anyOf\": [{\"required\": [\"segments\"]}, {\"required\":"
  " [\"damping_ratio\"]}]}}}]}",
  cable_check, cable_omit};

static const Field load_fields[] = {
  {.key = "body", .type = FT_BODY, .off = offsetof(RobotLoad, body), .flags = FIELD_REQ},
  POINT("point", RobotLoad, point, FIELD_REQ, "m, body frame, " VEC_DOC ", each within +-1e5"),
  {.key = "force", .type = FT_VEC, .off = offsetof(RobotLoad, force), .n = FIELD_DIM, .flags = FIELD_REQ,
   .lo = -ROBOT_FORCE_MAX, .hi = ROBOT_FORCE_MAX, .unit = "N",
   .doc = "N, world frame, constant, " VEC_DOC ", each within +-1e12"},
};
static const FieldTable load_table = {load_fields, FIELDS_N(load_fields), sizeof(RobotLoad), NULL, NULL, NULL, NULL};

static int robot_check_all(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen);

static const Field robot_fields[] = {
  {.key = "name", .type = FT_STR, .off = offsetof(Robot, name), .n = 64, .flags = FIELD_OMIT0},
  {.key = "description", .type = FT_HOOK, .hook = &fields_text_hook},
  {.key = "dim", .type = FT_INT, .off = offsetof(Robot, dim), .flags = FIELD_REQ, .lo = 2, .hi = 3,
   .doc = "2 (the planar model, in the x-y plane) or 3"},
  {.key = "gravity", .type = FT_VEC, .off = offsetof(Robot, gravity), .n = FIELD_DIM, .lo = -ROBOT_GRAVITY_MAX,
   .hi = ROBOT_GRAVITY_MAX, .unit = "m/s^2", .doc = "m/s^2, world frame, " VEC_DOC ", each within +-1e3; default zero"},
  {.key = "air_density", .type = FT_NUM, .off = offsetof(Robot, air_density), .flags = FIELD_DEF, .hi = INFINITY,
   .def = ROBOT_AIR_DENSITY, .doc = "kg/m^3, the air for drag in a wind (sim/wind.h); default 1.225 (ISA sea level)"},
  {.key = "workspace", .type = FT_BOOL, .off = offsetof(Robot, workspace), .flags = FIELD_OMIT0,
   .doc = "true: a dim-2 robot's run ends when a body leaves its anchors' disc (the paper's section 2 bound |G| < R_A - R_B, "
          "sim/spatial_ws.h), as the short form's robot does; default false"},
  {.key = "bodies", .type = FT_LIST, .off = offsetof(Robot, body), .n = ROBOT_MAX_BODIES, .flags = FIELD_REQ, .lo = 1,
   .sub = &body_table, .count_off = offsetof(Robot, n_bodies)},
  {.key = "cables", .type = FT_LIST, .off = offsetof(Robot, cable), .n = ROBOT_MAX_CABLES, .flags = FIELD_REQ,
   .sub = &cable_table, .count_off = offsetof(Robot, n_cables)},
  {.key = "loads", .type = FT_LIST, .off = offsetof(Robot, load), .n = ROBOT_MAX_LOADS, .sub = &load_table,
   .count_off = offsetof(Robot, n_loads)},
};
const FieldTable codec_robot_table = {
  robot_fields, FIELDS_N(robot_fields), sizeof(Robot),
  "A chain of rigid bodies hung on cables (docs/robot.md). SI units; body frames at the CoM. The bounds are physical "
  "sanity bounds the reader enforces (server/sim/robot_sanity.h); a robot within them is also evaluated once at a "
  "scenario's start state (finite model, mass matrix condition number <= 1e14).",
  NULL, robot_check_all, NULL};

/* Cables without a name get their stage's tag and a count per stage, as the dashboard names
 * them: the attached body's initial (upper case, lower case for the second body with that
 * initial: L1..L8 and C1..C8 on the LAR, M1.. and m1.. for macro and micro), the body's name
 * when three share an initial. Names must differ. */
static int name_cables(Robot *r, char *err, size_t errlen) {
  char tag[ROBOT_MAX_BODIES][32];
  int count[ROBOT_MAX_BODIES] = {0}, unique = 1;
  for (int j = 0; j < r->n_bodies; j++) {
    char up = (char)toupper((unsigned char)r->body[j].name[0]);
    int seen = 0;
    for (int k = 0; k < j; k++) seen |= tag[k][0] == up && tag[k][1] == '\0';
    snprintf(tag[j], sizeof tag[j], "%c", seen ? (char)tolower((unsigned char)up) : up);
    for (int k = 0; k < j; k++) unique &= strcmp(tag[k], tag[j]) != 0;
  }
  for (int i = 0; i < r->n_cables; i++) {
    RobotCable *c = &r->cable[i];
    int n = ++count[c->body];
    if (!c->name[0]) {
      char buf[48];
      size_t len = (size_t)snprintf(buf, sizeof buf, "%.12s%d", unique ? tag[c->body] : r->body[c->body].name, n);
      len = len < sizeof c->name ? len : sizeof c->name - 1;
      memcpy(c->name, buf, len);
      c->name[len] = '\0';
    }
    for (int k = 0; k < i; k++)
      if (strcmp(r->cable[k].name, c->name) == 0)
        return codec_errorf(err, errlen, "cables[%d].name: '%s' is already the name of cables[%d]", i, c->name, k);
  }
  return 0;
}

/* the robot's cross-field rules: body names unique, cables named (and unique), then the
 * model's own checks (robot_check: chains hang on the ground) and the sanity bounds */
static int robot_check_all(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  Robot *r = s;
  char msg[512];
  (void)obj, (void)path, (void)ctx;
  for (int j = 0; j < r->n_bodies; j++)
    for (int k = 0; k < j; k++)
      if (strcmp(r->body[k].name, r->body[j].name) == 0)
        return codec_errorf(err, errlen, "bodies[%d].name: '%s' is already bodies[%d]", j, r->body[j].name, k);
  if (name_cables(r, err, errlen)) return -1;
  if (robot_check(r, msg, sizeof msg) || ssim_robot_bounds(r, msg, sizeof msg)) return codec_errorf(err, errlen, "%s", msg);
  return 0;
}

int codec_robot_from_json(const cJSON *obj, Robot *out, char *err, size_t errlen) {
  Robot *r = calloc(1, sizeof *r);
  FieldsCtx ctx = {.dim = 3, .robot = r};   /* cables name the bodies read before them */
  if (!r) return codec_errorf(err, errlen, "robot: out of memory");
  int rc = fields_read(obj, "", &codec_robot_table, r, &ctx, err, errlen);
  if (rc == 0) *out = *r;
  free(r);
  return rc;
}

/* hypot and atan2 of the file's points give Table 1 back up to an ulp; round them to the
 * decimals a person would write (15 digits, and degrees), so that a dim-2 file of the paper's
 * robot gives exactly the numbers of scenarios/paper.json */
static double tidy_length(double x) {
  char buf[40];
  snprintf(buf, sizeof buf, "%.15g", x);
  return strtod(buf, NULL);
}

int codec_robot_params(const Robot *r, ModelParams *p, char *err, size_t errlen) {
  ModelParams q;
  if (robot_to_params(r, &q, err, errlen)) return -1;
  double *len[] = {&q.R_A, &q.R_B, &q.R_a, &q.R_b}, *ang[] = {q.theta_A, q.theta_B, q.theta_a, q.theta_b};
  for (int k = 0; k < 4; k++) {
    *len[k] = tidy_length(*len[k]);
    for (int i = 0; i < MODEL_NC; i++) ang[k][i] = codec_rad_from_deg(codec_deg_from_rad(ang[k][i]));
  }
  *p = q;
  return 0;
}

int codec_load_robot_file(const char *path, Robot *out, char *err, size_t errlen) {
  cJSON *root;
  char msg[768];
  if (codec_read_json_file(path, &root, err, errlen)) return -1;
  int rc = codec_robot_from_json(root, out, msg, sizeof msg);
  cJSON_Delete(root);
  if (rc) return codec_errorf(err, errlen, "%s: %s", path, msg);
  return 0;
}

int codec_scenario_robot(const cJSON *it, const char *base_dir, Robot *out, char *err, size_t errlen) {
  char path[4096], msg[768];
  if (cJSON_IsObject(it)) {
    if (codec_robot_from_json(it, out, msg, sizeof msg)) return codec_errorf(err, errlen, "robot.%s", msg);
    return 0;
  }
  if (!cJSON_IsString(it)) return codec_errorf(err, errlen, "robot: expected a file name or a robot object");
  codec_robot_path(it->valuestring, base_dir, path, sizeof path);
  if (access(path, R_OK) != 0 && codec_plain_name_ok(it->valuestring)) {
    char robots[4096];
    codec_robots_dir(base_dir, robots, sizeof robots);
    return codec_errorf(err, errlen, "robot: no robot '%s' in %s (a robot's name is looked up in the robots folder "
                        "beside the scenario's folder; else give the path of its file)", it->valuestring, robots);
  }
  if (codec_load_robot_file(path, out, msg, sizeof msg)) return codec_errorf(err, errlen, "robot: %s", msg);
  return 0;
}


cJSON *codec_robot_to_json(const Robot *r) {
  FieldsCtx ctx = {.dim = r->dim, .root = (void *)r, .robot = r};
  return fields_write(&codec_robot_table, r, &ctx);
}
