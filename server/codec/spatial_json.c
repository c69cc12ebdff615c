/* JSON for `mmsim model --robot` with a dim-3 robot (or a dim-2 robot of another shape than the
 * paper's): one state with its inputs, and the stage results (cables, residual, W, mass
 * matrix, bias) as issue 14 gives them, in 2-D reduced to the plane's rows; a catenary's or a
 * lumped line's results by a table (issue 21, 22). */
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* a body's state, world frame: p and q (a unit quaternion) required, the rest zero by default */
typedef struct BodyState {
  double p[3], q[4], v[3], w[3], a[3], alpha[3];
} BodyState;
static int body_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  const double *q = ((const BodyState *)s)->q;
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  (void)obj, (void)ctx;
  if (fabs(n - 1.0) > 1e-6) return codec_errorf(err, errlen, "%s.q: must be a unit quaternion [w, x, y, z] (norm %.9g)", path, n);
  return 0;
}
#define BODY(k, m, n_, fl) {.key = k, .type = FT_VEC, .off = offsetof(BodyState, m), .n = n_, .flags = fl}
static const Field body_fields[] = {
  BODY("p", p, 3, FIELD_REQ), BODY("q", q, 4, FIELD_REQ), BODY("v", v, 3, 0), BODY("w", w, 3, 0), BODY("a", a, 3, 0),
  BODY("alpha", alpha, 3, 0)};
static const FieldTable body_table = {body_fields, FIELDS_N(body_fields), sizeof(BodyState), NULL, NULL, body_check, NULL};

/* a state as read: a dim-3 robot's bodies or a dim-2 robot's q, qd, qdd (x, y, phi per body), and the inputs */
typedef struct StateDoc {
  const Robot *r;
  int nb, nF;
  BodyState b[ROBOT_MAX_BODIES];
  double q[3][3 * ROBOT_MAX_BODIES], tau[ROBOT_MAX_CABLES], F[ROBOT_MAX_BODIES][6];
} StateDoc;

/* one body per robot body, and one wrench per body */
static int state_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  const StateDoc *s = p;
  int nb = s->r->n_bodies;
  (void)ctx;
  if (s->r->dim == 3 && s->nb != nb)
    return codec_errorf(err, errlen, "%s.bodies: expected a list of %d bodies (the robot's)", path, nb);
  if (cJSON_GetObjectItemCaseSensitive(obj, "F_ext") && s->nF != nb)
    return codec_errorf(err, errlen, "%s.F_ext: expected a list of %d wrenches %s", path, nb,
                        s->r->dim == 3 ? "[fx, fy, fz, mx, my, mz]" : "[fx, fy, mz]");
  return 0;
}

/* the state's fields by the robot's dim and counts, then the pose in the plane as a spatial one
 * (z = 0, a rotation phi about z) */
int codec_spatial_state_parse(const char *text, size_t len, const Robot *r, SpatialData *d, double *tau,
                              double *F_ext, char *err, size_t errlen) {
  int nb = r->n_bodies, m = r->dim == 3 ? 6 : 3;
  const Field wrench[] = {{.key = FIELDS_ITEM, .type = FT_VEC, .n = m}};
  const FieldTable wrench_table = {wrench, 1, sizeof(double[6]), NULL, NULL, NULL, NULL};
  const Field tail[] = {
    {.key = "tau", .type = FT_VEC, .off = offsetof(StateDoc, tau), .n = r->n_cables},
    {.key = "F_ext", .type = FT_LIST, .off = offsetof(StateDoc, F), .n = ROBOT_MAX_BODIES, .sub = &wrench_table,
     .count_off = offsetof(StateDoc, nF)}};
#define Q(k, i, fl) {.key = k, .type = FT_VEC, .off = offsetof(StateDoc, q[i]), .n = 3 * nb, .flags = fl}
  const Field planar[] = {Q("q", 0, FIELD_REQ), Q("qd", 1, 0), Q("qdd", 2, 0), tail[0], tail[1]};
  const Field spatial[] = {{.key = "bodies", .type = FT_LIST, .off = offsetof(StateDoc, b), .n = ROBOT_MAX_BODIES,
                            .sub = &body_table, .count_off = offsetof(StateDoc, nb)}, tail[0], tail[1]};
  const FieldTable t = {r->dim == 3 ? spatial : planar, r->dim == 3 ? 3 : 5, sizeof(StateDoc), NULL, NULL, state_check, NULL};
  StateDoc *s = calloc(1, sizeof *s);
  FieldsCtx ctx = {.items = 1};
  cJSON *root = NULL;
  if (!s) return codec_errorf(err, errlen, "state: out of memory");
  s->r = r;
  int rc = codec_parse(text, len, "state", &root, err, errlen) ? -1 : fields_read(root, "state", &t, s, &ctx, err, errlen);
  cJSON_Delete(root);
  if (rc == 0) {
    memset(d, 0, sizeof *d);
    memset(F_ext, 0, sizeof(double) * (size_t)(6 * nb));
    memcpy(tau, s->tau, sizeof(double) * (size_t)r->n_cables);
  }
  for (int j = 0; rc == 0 && j < nb; j++) {
    const BodyState *b = &s->b[j];
    const double *x = s->q[0] + 3 * j, *xd = s->q[1] + 3 * j, *xdd = s->q[2] + 3 * j, *F = s->F[j];
    if (r->dim == 3) {
      memcpy(d->p[j], b->p, sizeof b->p);
      memcpy(d->q[j], b->q, sizeof b->q);
      memcpy(d->v[j], b->v, sizeof b->v);
      memcpy(d->w[j], b->w, sizeof b->w);
      memcpy(d->a[j], b->a, sizeof b->a);
      memcpy(d->alpha[j], b->alpha, sizeof b->alpha);
      memcpy(F_ext + 6 * j, F, 6 * sizeof *F);
      continue;
    }
    d->p[j][0] = x[0], d->p[j][1] = x[1];
    d->q[j][0] = cos(0.5 * x[2]), d->q[j][3] = sin(0.5 * x[2]);
    d->v[j][0] = xd[0], d->v[j][1] = xd[1], d->w[j][2] = xd[2];
    d->a[j][0] = xdd[0], d->a[j][1] = xdd[1], d->alpha[j][2] = xdd[2];
    F_ext[6 * j] = F[0], F_ext[6 * j + 1] = F[1], F_ext[6 * j + 5] = F[2];
  }
  free(s);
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
  const CodecArray rows[] = {
    {"residual", rr, r->n_bodies, n / r->n_bodies}, {"W", Wr, n, nc}, {"mass_matrix", Mr, n, n}, {"bias", hr, n, 0}};
  cJSON *o = cJSON_CreateObject(), *cables = cJSON_AddArrayToObject(o, "cables");
  for (int i = 0; cables && i < nc; i++)
    if (!cJSON_AddItemToArray(cables, fields_write(&cable_table, &cab[i], &ctx))) cables = NULL;
  if (!cables) cJSON_Delete(o);
  return cables ? codec_arrays(o, rows, FIELDS_N(rows)) : NULL;
}
