/* Catenary cables in the closed loop (spatial_plant.h). */
#include "sim/spatial_plant.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

void splant_init(SpatialPlant *p, const Robot *r) {
  memset(p, 0, sizeof *p);
  p->n_cat = spatial_cat_count(r);
  spatial_cat_plant(r, &p->plant);
}

int splant_forces(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau, double *v) {
  int it = 0;
  CatenarySol out[ROBOT_MAX_CABLES];
  const double (*q)[3] = p->wind ? (const double (*)[3])p->q : NULL;
  if (p->lin) {
    spatial_cat_wrench_lin(r, d, p->L, tau, v);
    return 0;
  }
  p->solves++;
  if (spatial_cat_solve_q(r, d, q, tau, p->warm ? p->sol : NULL, out, &p->bad, &it)) return -1;
  if (it > p->iters_max) p->iters_max = it;
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].model == ROBOT_CABLE_CATENARY) p->sol[i] = out[i];
  p->warm = 1;
  spatial_cat_wrench_q(r, d, q, p->sol, v);
  return 0;
}

void splant_linearize(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau) {
  spatial_cat_linearize_q(r, d, p->wind ? (const double (*)[3])p->q : NULL, p->sol, tau, p->L);
}

int splant_solve_frame(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau,
                       const CatenarySol *guess, CatenarySol *sol) {
  int it = 0;
  const CatenarySol *from = guess ? guess : (p->warm ? p->sol : NULL);
  if (spatial_cat_solve_q(r, d, p->wind ? (const double (*)[3])p->q : NULL, tau, from, sol, &p->bad, &it)) return -1;
  if (it > p->iters_max) p->iters_max = it;
  return 0;
}

int splant_residual(SpatialPlant *p, const Robot *r, SpatialData *d, const double *tau, const double *F_ext,
                    double *res) {
  spatial_cat_rigid_tau(r, tau, p->tau);
  spatial_residual(&p->plant, d, p->tau, F_ext, res);
  return splant_forces(p, r, d, tau, res);
}

int splant_newton(int n, double *x, const double *h, double ftol, SplantFn f, void *user) {
  double fx[ROBOT_MAX_DOF], J[ROBOT_MAX_DOF * ROBOT_MAX_DOF], fy[ROBOT_MAX_DOF], xt[ROBOT_MAX_DOF], dx[ROBOT_MAX_DOF];
  lapack_int ipiv[ROBOT_MAX_DOF];
  if (f(user, x, fx)) return -1;
  for (int it = 0; it < 50; it++) {
    double nf = 0.0;
    for (int a = 0; a < n; a++) nf = fmax(nf, fabs(fx[a]));
    if (nf <= ftol) return 0;
    for (int c = 0; c < n; c++) {   /* column-major forward differences */
      memcpy(xt, x, sizeof(double) * (size_t)n);
      xt[c] += h[c];
      if (f(user, xt, fy)) return -1;
      for (int a = 0; a < n; a++) J[a + n * c] = (fy[a] - fx[a]) / h[c];
    }
    for (int a = 0; a < n; a++) dx[a] = -fx[a];
    if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, J, n, ipiv, dx, n) != 0) return -1;
    int ok = 0;
    for (double lam = 1.0; lam > 1e-4 && !ok; lam *= 0.5) {
      double ng = 0.0;
      for (int a = 0; a < n; a++) xt[a] = x[a] + lam * dx[a];
      if (f(user, xt, fy)) continue;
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
