/* Catenary cables in the body equations (spatial_cat.h): per cable, the plane of its chord
 * under gravity, Irvine's solution for the winch's tension, and the end forces' wrenches. */
#include "model/spatial_cat.h"

#include <math.h>
#include <string.h>

int spatial_cat_count(const Robot *r) {
  int n = 0;
  for (int i = 0; i < r->n_cables; i++) n += r->cable[i].model == ROBOT_CABLE_CATENARY;
  return n;
}

void spatial_cat_plant(const Robot *r, Robot *plant) {
  *plant = *r;
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].model == ROBOT_CABLE_CATENARY) plant->cable[i].rho = 0.0;
}

void spatial_cat_rigid_tau(const Robot *r, const double *tau, double *tau_plant) {
  for (int i = 0; i < r->n_cables; i++)
    tau_plant[i] = r->cable[i].model == ROBOT_CABLE_CATENARY ? 0.0 : tau[i];
}

void spatial_cat_frame(const Robot *r, const SpatialData *d, int i, double ex[3], double ez[3]) {
  double x, z;
  catenary_frame(d->A[i], d->B[i], r->gravity, ex, ez, &x, &z);
}

int spatial_cat_solve(const Robot *r, const SpatialData *d, const double *tau, const CatenarySol *warm,
                      CatenarySol *sol, int *bad, int *iters) {
  double gn = sqrt(r->gravity[0] * r->gravity[0] + r->gravity[1] * r->gravity[1] + r->gravity[2] * r->gravity[2]);
  int most = 0;
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], x, z;
    catenary_frame(d->A[i], d->B[i], r->gravity, ex, ez, &x, &z);
    if (catenary_solve(x, z, c->rho * gn, c->EA, fmax(tau[i], 0.0), warm ? &warm[i] : NULL, &sol[i])) {
      *bad = i;
      return -1;
    }
    if (sol[i].iterations > most) most = sol[i].iterations;
  }
  if (iters) *iters = most;
  return 0;
}

/* res rows of body j -= the wrench of force f at r from its CoM */
static void sub_wrench(double *res, int j, const double r[3], const double f[3]) {
  double m[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  for (int k = 0; k < 3; k++) {
    res[6 * j + k] -= f[k];
    res[6 * j + 3 + k] -= m[k];
  }
}

void spatial_cat_wrench(const Robot *r, const SpatialData *d, const CatenarySol *sol, double *res) {
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], F_A[3], F_B[3];
    spatial_cat_frame(r, d, i, ex, ez);
    catenary_forces(&sol[i], ex, ez, F_A, F_B);
    sub_wrench(res, c->body, d->rB[i], F_B);
    if (c->anchor != ROBOT_GROUND) sub_wrench(res, c->anchor, d->rA[i], F_A);
  }
}
