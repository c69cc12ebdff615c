/* JSON <-> SpatialController: the scenario key `controller` and the command set_controller
 * (docs/scenario.md, "Control laws"): {"law": "pd"}, {"law": "pd_ff"}, {"law": "ctc",
 * "omega_n": X, "zeta": Y} with X, Y a number (every body and axis), an array of the axes of
 * one body (x, y, angle in 2-D; x, y, z, about x, y, z in 3-D; every body) or an object keyed
 * by body names of such numbers or arrays; every law takes "cable_model": "rigid" (the default)
 * or "robot" (the tension distribution on the robot's own cable models). A field table, a oneOf
 * by law; the per-body values are keyed by the robot's body names (FT_BODIES, FieldsCtx.robot). */
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"
#include "codec/schema.h"

#include <math.h>
#include <string.h>

int codec_body_axes_read(const cJSON *it, const char *path, int dim, int scalar_ok, double k[6], char *err, size_t errlen) {
  double v[6] = {0, 0, 0, 0, 0, 0};
  int n = dim == 2 ? 3 : 6;
  if (scalar_ok && cJSON_IsNumber(it)) {
    double x;
    if (codec_read_number(it, path, &x, err, errlen)) return -1;
    for (int a = 0; a < n; a++) v[a] = x;
  } else if (codec_read_numbers(it, path, v, n, err, errlen)) {
    return -1;
  }
  if (dim == 2) {
    v[5] = v[2];
    v[2] = 0;
  }
  memcpy(k, v, sizeof v);
  return 0;
}

cJSON *codec_body_axes_json(const double k[6], int dim) {
  double k2[3] = {k[0], k[1], k[5]};
  return cJSON_CreateDoubleArray(dim == 2 ? k2 : k, dim == 2 ? 3 : 6);
}

/* omega_n or zeta: one body's axes for every body, or an object of every body's */
static int axes_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  return codec_body_axes_read(it, path, ctx->dim, 1, slot, err, errlen);
}
static cJSON *axes_write(const void *slot, const FieldsCtx *ctx) { return codec_body_axes_json(slot, ctx->dim); }
static const FieldHook axes_hook = {axes_read, axes_write, NULL};
static const Field axes_fields[] = {{.key = FIELDS_ITEM, .type = FT_HOOK, .hook = &axes_hook}};
static const FieldTable axes_table = {axes_fields, 1, sizeof(double[6]), NULL, NULL, NULL, NULL};
static const Field per_body = {.key = "", .type = FT_BODIES, .sub = &axes_table, .need = "every body needs its own"};
static int set_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  if (!it) return codec_errorf(err, errlen, "%s: missing (ctc needs omega_n and zeta)", path);
  if (cJSON_IsObject(it)) return fields_read_value(it, path, &per_body, slot, ctx, err, errlen);
  for (int j = 0; j < ctx->robot->n_bodies; j++)
    if (axes_read(it, path, (double(*)[6])slot + j, ctx, err, errlen)) return -1;
  return 0;
}
static cJSON *set_write(const void *slot, const FieldsCtx *ctx) { return fields_write_value(&per_body, slot, ctx); }
static const FieldHook set_hook = {set_read, set_write, NULL};   /* described by its field's sub */

/* the schema of omega_n (> 0) or zeta (>= 0), what set_read reads and ctc_check bounds: one number, one body's
 * axes (3 in 2-D, 6 in 3-D) or {NAME: either} of every body */
#define AXES(gt) {.type = FT_NUM, .hi = INFINITY, .flags = gt}, {.type = FT_VEC, .n = 3, .n2 = 6, .hi = INFINITY, .flags = gt}
static const Field omega_axes[] = {AXES(FIELD_GT)}, zeta_axes[] = {AXES(0)};
static const Field omega_one[] = {{.key = FIELDS_ITEM, .type = FT_ONEOF, .alts = omega_axes, .n_alts = 2}},
                   zeta_one[] = {{.key = FIELDS_ITEM, .type = FT_ONEOF, .alts = zeta_axes, .n_alts = 2}};
static const FieldTable omega_body = {omega_one, 1, sizeof(double[6]), NULL, NULL, NULL, NULL},
                        zeta_body = {zeta_one, 1, sizeof(double[6]), NULL, NULL, NULL, NULL};
static const Field omega_sets[] = {AXES(FIELD_GT), {.type = FT_BODIES, .n = ROBOT_MAX_BODIES, .sub = &omega_body}},
                   zeta_sets[] = {AXES(0), {.type = FT_BODIES, .n = ROBOT_MAX_BODIES, .sub = &zeta_body}};
static const Field omega_set[] = {{.key = FIELDS_ITEM, .type = FT_ONEOF, .alts = omega_sets, .n_alts = 3}},
                   zeta_set[] = {{.key = FIELDS_ITEM, .type = FT_ONEOF, .alts = zeta_sets, .n_alts = 3}};
static const FieldTable omega_table = {omega_set, 1, sizeof(SpatialController), NULL, NULL, NULL, NULL},
                        zeta_table = {zeta_set, 1, sizeof(SpatialController), NULL, NULL, NULL, NULL};

/* the sim's message names controller.*; say it with this path */
static int ctc_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  char msg[512];
  (void)obj;
  if (!ssim_check_controller(ctx->robot, s, msg, sizeof msg)) return 0;
  return codec_errorf(err, errlen, "%s%s", path, strncmp(msg, "controller", 10) == 0 ? msg + 10 : msg);
}
#define SET_DOC "one number for every body and axis, the axes of one body for every body (x, y, angle in 2-D; x, y, z, " \
                "about x, y, z in 3-D), or an object keyed by body names of those"
/* required: set_read refuses an absent one */
static const Field ctc_fields[] = {
  {.key = "omega_n", .type = FT_HOOK, .off = offsetof(SpatialController, omega_n), .flags = FIELD_REQ, .hook = &set_hook,
   .sub = &omega_table, .doc = "rad/s, each > 0: " SET_DOC},
  {.key = "zeta", .type = FT_HOOK, .off = offsetof(SpatialController, zeta), .flags = FIELD_REQ, .hook = &set_hook,
   .sub = &zeta_table, .doc = "1, each >= 0: " SET_DOC},
};
static const FieldTable pd_table = {NULL, 0, sizeof(SpatialController), NULL, NULL, NULL, NULL},
                        ctc_table = {ctc_fields, 2, sizeof(SpatialController), NULL, NULL, ctc_check, NULL};
static const FieldTable *const law_tables[] = {&pd_table, &pd_table, &ctc_table};
const char *const codec_controller_laws[] = {"pd", "pd_ff", "ctc", NULL};
const char *const codec_cable_models[] = {"rigid", "robot", NULL};
static const Field controller_fields[] = {
  {.key = "law", .type = FT_ENUM, .off = offsetof(SpatialController, law), .flags = FIELD_REQ, .names = codec_controller_laws,
   .variants = law_tables},
  /* the default (rigid) is left out, so that a controller without the key writes as before */
  {.key = "cable_model", .type = FT_ENUM, .off = offsetof(SpatialController, cable_model), .flags = FIELD_DEF,
   .names = codec_cable_models,
   .doc = CODEC_CABLE_MODEL_DOC},
};
const FieldTable codec_spatial_controller_table = {
  controller_fields, 2, sizeof(SpatialController), "the control law (docs/scenario.md, \"Control laws\")", NULL, NULL, NULL};

int codec_controller_from_json(const cJSON *obj, const char *path, const Robot *r, SpatialController *out, char *err,
                               size_t errlen) {
  SpatialController c = {0};
  FieldsCtx ctx = {.dim = r->dim, .robot = r};
  if (fields_read(obj, path, &codec_spatial_controller_table, &c, &ctx, err, errlen)) return -1;
  *out = c;
  return 0;
}

cJSON *codec_controller_to_json(const Robot *r, const SpatialController *c) {
  FieldsCtx ctx = {.dim = r->dim, .robot = r};
  return fields_write(&codec_spatial_controller_table, c, &ctx);
}

int codec_controller_parse(const char *text, const Robot *r, SpatialController *out, char *err, size_t errlen) {
  cJSON *o = cJSON_Parse(text);
  if (!o) return codec_errorf(err, errlen, "controller: not JSON");
  int rc = codec_controller_from_json(o, "controller", r, out, err, errlen);
  cJSON_Delete(o);
  return rc;
}
