/* JSON for `mmsim model --robot` with a dim-3 robot (or a dim-2 robot of another shape than the
 * paper's): one state with its inputs, and the stage results (cables, residual, W, mass
 * matrix, bias) as issue 14 gives them, in 2-D reduced to the plane's rows; a catenary's or a
 * lumped line's results by a table (issue 21, 22). */
#include "codec/codec.h"
#include "codec/fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const state_keys[] = {"bodies", "tau", "F_ext", NULL};
static const char *const body_keys[] = {"p", "q", "v", "w", "a", "alpha", NULL};

static int read_opt(const cJSON *o, const char *key, const char *path, double *out, int n, char *err, size_t errlen) {
  const cJSON *item = cJSON_GetObjectItemCaseSensitive(o, key);
  char f[96];
  if (!item) return 0;
  snprintf(f, sizeof f, "%s.%s", path, key);
  return codec_read_numbers(item, f, out, n, err, errlen);
}

/* "F_ext": a list of nb wrenches of m numbers each (form names them) into F, m a body */
static int read_wrenches(const cJSON *obj, int nb, int m, const char *form, double *F, char *err, size_t errlen) {
  const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, "F_ext");
  if (it && (!cJSON_IsArray(it) || cJSON_GetArraySize(it) != nb))
    return codec_errorf(err, errlen, "state.F_ext: expected a list of %d wrenches %s", nb, form);
  for (int j = 0; it && j < nb; j++) {
    char f[48];
    snprintf(f, sizeof f, "state.F_ext[%d]", j);
    if (codec_read_numbers(cJSON_GetArrayItem(it, j), f, F + m * j, m, err, errlen)) return -1;
  }
  return 0;
}

/* a dim-3 robot's state (codec_spatial_state_parse) */
static int spatial_state_from_json(const cJSON *obj, const Robot *r, SpatialData *d, double *tau, double *F_ext,
                                   char *err, size_t errlen) {
  SpatialData *t = calloc(1, sizeof *t);
  double tt[ROBOT_MAX_CABLES] = {0}, FF[ROBOT_MAX_DOF] = {0};
  int rc = -1, nb = r->n_bodies;
  if (!t) return codec_errorf(err, errlen, "state: out of memory");
  if (codec_check_keys(obj, "state", state_keys, err, errlen)) goto done;
  const cJSON *bodies = cJSON_GetObjectItemCaseSensitive(obj, "bodies");
  if (!cJSON_IsArray(bodies) || cJSON_GetArraySize(bodies) != nb) {
    codec_errorf(err, errlen, "state.bodies: expected a list of %d bodies (the robot's)", nb);
    goto done;
  }
  for (int j = 0; j < nb; j++) {
    const cJSON *b = cJSON_GetArrayItem(bodies, j);
    char path[48], f[64];
    snprintf(path, sizeof path, "state.bodies[%d]", j);
    if (codec_check_keys(b, path, body_keys, err, errlen)) goto done;
    snprintf(f, sizeof f, "%s.p", path);
    if (codec_read_numbers(cJSON_GetObjectItemCaseSensitive(b, "p"), f, t->p[j], 3, err, errlen)) goto done;
    snprintf(f, sizeof f, "%s.q", path);
    if (codec_read_numbers(cJSON_GetObjectItemCaseSensitive(b, "q"), f, t->q[j], 4, err, errlen)) goto done;
    const double *q = t->q[j];
    double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (fabs(n - 1.0) > 1e-6) {
      codec_errorf(err, errlen, "%s: must be a unit quaternion [w, x, y, z] (norm %.9g)", f, n);
      goto done;
    }
    if (read_opt(b, "v", path, t->v[j], 3, err, errlen) || read_opt(b, "w", path, t->w[j], 3, err, errlen) ||
        read_opt(b, "a", path, t->a[j], 3, err, errlen) || read_opt(b, "alpha", path, t->alpha[j], 3, err, errlen))
      goto done;
  }
  if (read_opt(obj, "tau", "state", tt, r->n_cables, err, errlen) ||
      read_wrenches(obj, nb, 6, "[fx, fy, fz, mx, my, mz]", FF, err, errlen))
    goto done;
  *d = *t;
  memcpy(tau, tt, sizeof(double) * (size_t)r->n_cables);
  memcpy(F_ext, FF, sizeof(double) * (size_t)(6 * nb));
  rc = 0;
done:
  free(t);
  return rc;
}

/* a dim-2 robot's state: x, y, phi per body in the plane (z = 0, rotation about z) */
static int planar_state_from_json(const cJSON *obj, const Robot *r, SpatialData *d, double *tau, double *F_ext,
                                  char *err, size_t errlen) {
  static const char *const keys[] = {"q", "qd", "qdd", "tau", "F_ext", NULL};
  double q[3 * ROBOT_MAX_BODIES] = {0}, qd[3 * ROBOT_MAX_BODIES] = {0}, qdd[3 * ROBOT_MAX_BODIES] = {0};
  double tt[ROBOT_MAX_CABLES] = {0}, FF[3 * ROBOT_MAX_BODIES] = {0};
  int nb = r->n_bodies;
  if (codec_check_keys(obj, "state", keys, err, errlen)) return -1;
  if (codec_read_numbers(cJSON_GetObjectItemCaseSensitive(obj, "q"), "state.q", q, 3 * nb, err, errlen) ||
      read_opt(obj, "qd", "state", qd, 3 * nb, err, errlen) || read_opt(obj, "qdd", "state", qdd, 3 * nb, err, errlen) ||
      read_opt(obj, "tau", "state", tt, r->n_cables, err, errlen) ||
      read_wrenches(obj, nb, 3, "[fx, fy, mz]", FF, err, errlen))
    return -1;
  memset(d, 0, sizeof *d);
  memset(F_ext, 0, sizeof(double) * (size_t)(6 * nb));
  for (int j = 0; j < nb; j++) {
    const double *x = q + 3 * j, *xd = qd + 3 * j, *xdd = qdd + 3 * j;
    d->p[j][0] = x[0], d->p[j][1] = x[1];
    d->q[j][0] = cos(0.5 * x[2]), d->q[j][3] = sin(0.5 * x[2]);
    d->v[j][0] = xd[0], d->v[j][1] = xd[1], d->w[j][2] = xd[2];
    d->a[j][0] = xdd[0], d->a[j][1] = xdd[1], d->alpha[j][2] = xdd[2];
    F_ext[6 * j] = FF[3 * j], F_ext[6 * j + 1] = FF[3 * j + 1], F_ext[6 * j + 5] = FF[3 * j + 2];
  }
  memcpy(tau, tt, sizeof(double) * (size_t)r->n_cables);
  return 0;
}

int codec_spatial_state_parse(const char *text, size_t len, const Robot *r, SpatialData *d, double *tau,
                              double *F_ext, char *err, size_t errlen) {
  cJSON *root;
  if (codec_parse(text, len, "state", &root, err, errlen)) return -1;
  int rc = r->dim == 2 ? planar_state_from_json(root, r, d, tau, F_ext, err, errlen)
                       : spatial_state_from_json(root, r, d, tau, F_ext, err, errlen);
  cJSON_Delete(root);
  return rc;
}

/* a cable's results: a rigid cable's end at "model"; a lumped line has segments and no catenary keys */
static int cable_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  const CodecCableEval *c = s;
  (void)ctx;
  if (f->off <= offsetof(CodecCableEval, model)) return 0;
  if (f->off == offsetof(CodecCableEval, segments)) return c->model != ROBOT_CABLE_LUMPED;
  return c->model == ROBOT_CABLE_RIGID || (c->model == ROBOT_CABLE_LUMPED && f->off >= offsetof(CodecCableEval, H));
}
static cJSON *rows3_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return codec_rows(slot, 3, 3);
}
static const FieldHook rows3_hook = {NULL, rows3_write, NULL};
static const char *const cable_models[] = {"rigid", "catenary", "lumped", NULL};
static const Field point_fields[] = {{.key = FIELDS_ITEM, .type = FT_VEC, .n = FIELD_DIM}};
static const FieldTable point_table = {point_fields, 1, sizeof(double[3]), NULL, NULL, NULL, NULL};
#define NUM(k, m) {.key = k, .type = FT_NUM, .off = offsetof(CodecCableEval, m)}
#define VEC(k, m) {.key = k, .type = FT_VEC, .off = offsetof(CodecCableEval, m), .n = FIELD_DIM}
static const Field cable_fields[] = {
  VEC("A", A), VEC("B", B), NUM("L", L), NUM("Ld", Ld), NUM("Ldd", Ldd),
  {.key = "model", .type = FT_ENUM, .off = offsetof(CodecCableEval, model), .names = cable_models},
  {.key = "segments", .type = FT_INT, .off = offsetof(CodecCableEval, segments)},
  NUM("L0", L0), NUM("H", H), NUM("V_A", V_A), NUM("V_B", V_B), NUM("T_A", T_A), NUM("T_B", T_B), VEC("F_A", F_A),
  VEC("F_B", F_B), NUM("T_min", T_min), {.key = "slack", .type = FT_BOOL, .off = offsetof(CodecCableEval, slack)},
  NUM("sag", sag), {.key = "K_B", .type = FT_HOOK, .off = offsetof(CodecCableEval, K_B), .hook = &rows3_hook},
  {.key = "shape", .type = FT_LIST, .off = offsetof(CodecCableEval, shape), .sub = &point_table,
   .count_off = offsetof(CodecCableEval, n_shape)},
};
static const FieldTable cable_table = {
  cable_fields, FIELDS_N(cable_fields), sizeof(CodecCableEval), NULL, NULL, NULL, cable_omit};

cJSON *codec_spatial_eval_to_json(const Robot *r, const CodecCableEval *cab, const double *res, const double *M,
                                  const double *h, const double *W) {
  /* the rows the robot moves in: all in 3-D, x, y and the moment about z per body in 2-D */
  static double Wr[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], Mr[ROBOT_MAX_DOF * ROBOT_MAX_DOF], hr[ROBOT_MAX_DOF], rr[ROBOT_MAX_DOF];
  int at[ROBOT_MAX_DOF], n = spatial_dof_rows(r, at), nc = r->n_cables, N = spatial_ndof(r);
  for (int a = 0; a < n; a++) {
    rr[a] = res[at[a]];
    hr[a] = h[at[a]];
    for (int i = 0; i < nc; i++) Wr[a * nc + i] = W[at[a] * nc + i];
    for (int b = 0; b < n; b++) Mr[a * n + b] = M[at[a] * N + at[b]];
  }
  FieldsCtx ctx = {.dim = r->dim};
  cJSON *o = cJSON_CreateObject(), *cables = cJSON_AddArrayToObject(o, "cables");
  int ok = cables != NULL;
  for (int i = 0; ok && i < nc; i++) ok = cJSON_AddItemToArray(cables, fields_write(&cable_table, &cab[i], &ctx));
  ok = ok && cJSON_AddItemToObject(o, "residual", codec_rows(rr, r->n_bodies, n / r->n_bodies)) &&
       cJSON_AddItemToObject(o, "W", codec_rows(Wr, n, nc)) && cJSON_AddItemToObject(o, "mass_matrix", codec_rows(Mr, n, n)) &&
       cJSON_AddItemToObject(o, "bias", cJSON_CreateDoubleArray(hr, n));
  if (!ok) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}
