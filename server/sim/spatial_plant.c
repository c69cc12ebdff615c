/* Catenary cables in the closed loop (spatial_plant.h). */
#include "sim/spatial_plant.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

void splant_init(SpatialPlant *p, const Robot *r) {
  memset(p, 0, sizeof *p);
  p->n_cat = spatial_cat_count(r);
  spatial_cat_plant(r, &p->plant);
}

int splant_forces(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau, double *v) {
  int it = 0;
  CatenarySol out[ROBOT_MAX_CABLES];
  if (spatial_cat_solve(r, d, tau, p->warm ? p->sol : NULL, out, &p->bad, &it)) {
    p->failed = 1 + p->bad;
    return -1;
  }
  if (it > p->iters_max) p->iters_max = it;
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].model == ROBOT_CABLE_CATENARY) p->sol[i] = out[i];
  p->warm = 1;
  spatial_cat_wrench(r, d, p->sol, v);
  return 0;
}

int splant_solve_cold(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau, CatenarySol *sol) {
  int it = 0;
  if (spatial_cat_solve(r, d, tau, NULL, sol, &p->bad, &it)) {
    p->failed = 1 + p->bad;
    return -1;
  }
  if (it > p->iters_max) p->iters_max = it;
  return 0;
}

int splant_residual(SpatialPlant *p, const Robot *r, SpatialData *d, const double *tau, const double *F_ext,
                    double *res) {
  spatial_cat_rigid_tau(r, tau, p->tau);
  spatial_residual(&p->plant, d, p->tau, F_ext, res);
  return splant_forces(p, r, d, tau, res);
}

/* f of the unknowns x: the moving rows at rest */
typedef struct Rest {
  const Robot *r;
  const double (*p0)[3], (*q0)[4];
  SplantRestFn f;
  void *user;
  int nr, rows[ROBOT_MAX_DOF];
  double p[ROBOT_MAX_BODIES][3], q[ROBOT_MAX_BODIES][4];
} Rest;

/* x (the moving rows of [dp, rotation vector] per body) -> the pose */
static void pose_of(Rest *w, const double *x) {
  double dx[ROBOT_MAX_DOF] = {0};
  for (int k = 0; k < w->nr; k++) dx[w->rows[k]] = x[k];
  for (int j = 0; j < w->r->n_bodies; j++) {
    double dq[4];
    spatial_quat_from_rotvec(dx + 6 * j + 3, dq);
    for (int k = 0; k < 3; k++) w->p[j][k] = w->p0[j][k] + dx[6 * j + k];
    spatial_quat_mul(dq, w->q0[j], w->q[j]);
  }
}

static int rest_rows(Rest *w, const double *x, double *fx) {
  double res[ROBOT_MAX_DOF];
  pose_of(w, x);
  if (w->f(w->user, (const double (*)[3])w->p, (const double (*)[4])w->q, res)) return 1;
  for (int k = 0; k < w->nr; k++) fx[k] = res[w->rows[k]];
  return 0;
}

/* a damped Newton with a forward-difference Jacobian (steps h); 0 when max |fx| <= ftol */
static int newton(Rest *w, double *x, const double *h, double ftol) {
  int n = w->nr;
  double fx[ROBOT_MAX_DOF], J[ROBOT_MAX_DOF * ROBOT_MAX_DOF], fy[ROBOT_MAX_DOF], xt[ROBOT_MAX_DOF], dx[ROBOT_MAX_DOF];
  lapack_int ipiv[ROBOT_MAX_DOF];
  if (rest_rows(w, x, fx)) return -1;
  for (int it = 0; it < 50; it++) {
    double nf = 0.0;
    for (int a = 0; a < n; a++) nf = fmax(nf, fabs(fx[a]));
    if (nf <= ftol) return 0;
    for (int c = 0; c < n; c++) {   /* column-major forward differences */
      memcpy(xt, x, sizeof(double) * (size_t)n);
      xt[c] += h[c];
      if (rest_rows(w, xt, fy)) return -1;
      for (int a = 0; a < n; a++) J[a + n * c] = (fy[a] - fx[a]) / h[c];
    }
    for (int a = 0; a < n; a++) dx[a] = -fx[a];
    if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, J, n, ipiv, dx, n) != 0) return -1;
    int ok = 0;
    for (double lam = 1.0; lam > 1e-4 && !ok; lam *= 0.5) {
      double ng = 0.0;
      for (int a = 0; a < n; a++) xt[a] = x[a] + lam * dx[a];
      if (rest_rows(w, xt, fy)) continue;
      for (int a = 0; a < n; a++) ng = fmax(ng, fabs(fy[a]));
      if (ng < nf) {
        memcpy(x, xt, sizeof(double) * (size_t)n);
        memcpy(fx, fy, sizeof(double) * (size_t)n);
        ok = 1;
      }
    }
    if (!ok) return -1;
  }
  return -1;
}

int splant_start(SpatialPlant *p, const Robot *r, const double (*p0)[3], const double (*q0)[4], SplantRestFn f,
                 void *user, const double *tau, double (*pos)[3], double (*q)[4], char *err, size_t errlen) {
  static const double zero[ROBOT_MAX_DOF];
  Rest w = {.r = r, .p0 = p0, .q0 = q0, .f = f, .user = user};
  double x[ROBOT_MAX_DOF] = {0}, h[ROBOT_MAX_DOF], fx[ROBOT_MAX_DOF], scale = 0.0;
  memcpy(pos, p0, sizeof(double) * 3 * (size_t)r->n_bodies);
  memcpy(q, q0, sizeof(double) * 4 * (size_t)r->n_bodies);
  p->warm = p->iters_max = p->failed = 0;
  if (!p->n_cat) return 0;
  w.nr = spatial_dof_rows(r, w.rows);
  for (int k = 0; k < w.nr; k++) h[k] = w.rows[k] % 6 < 3 ? 1e-6 : 1e-8;   /* m, rad */
  for (int j = 0; j < r->n_bodies; j++) scale = fmax(scale, 10.0 * r->body[j].mass);
  if (rest_rows(&w, zero, fx)) {
    if (p->failed) return snprintf(err, errlen, "start: the catenary of cables[%d] did not solve", p->failed - 1), -1;
    return snprintf(err, errlen, "start: the controller failed at the desired pose of t = 0"), -1;
  }
  if (newton(&w, x, h, 1e-9 * scale) || rest_rows(&w, x, fx))
    return snprintf(err, errlen, "start: no equilibrium of the closed loop near the desired pose of t = 0 (Newton)"), -1;
  for (int j = 0; j < r->n_bodies; j++) {
    memcpy(pos[j], w.p[j], sizeof w.p[j]);
    memcpy(q[j], w.q[j], sizeof w.q[j]);
    double d0 = pos[j][0] - p0[j][0], d1 = pos[j][1] - p0[j][1], d2 = pos[j][2] - p0[j][2];
    p->start_offset[j] = sqrt(d0 * d0 + d1 * d1 + d2 * d2);
  }
  memcpy(p->start_tau, tau, sizeof(double) * (size_t)r->n_cables);
  return 0;
}

int splant_accelerations(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau,
                         const double *F_ext, double *acc) {
  int n = 6 * r->n_bodies;
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], Mc[ROBOT_MAX_DOF * ROBOT_MAX_DOF], h[ROBOT_MAX_DOF];
  double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  lapack_int ipiv[ROBOT_MAX_DOF];
  const Robot *rp = p->n_cat ? &p->plant : r;
  const double *t = tau;
  if (p->n_cat) {
    spatial_cat_rigid_tau(r, tau, p->tau);
    t = p->tau;
  }
  spatial_mass_bias(rp, d, M, h);
  spatial_wrench_matrix(rp, d, W);
  for (int a = 0; a < n; a++) {
    double v = h[a] - F_ext[a];
    for (int i = 0; i < rp->n_cables; i++) v += W[a * rp->n_cables + i] * t[i];
    acc[a] = v;
    for (int c = 0; c < n; c++) Mc[a + n * c] = M[a * n + c];
  }
  if (p->n_cat && splant_forces(p, r, d, tau, acc)) return -2;
  for (int a = 0; a < n; a++) acc[a] = -acc[a];
  return LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, Mc, n, ipiv, acc, n) != 0 ? -1 : 0;
}
