/* The wrench the cables deliver at rest, each by its own model (cable_deliver.h). */
#include "model/cable_deliver.h"

#include <math.h>
#include <string.h>

/* d(H, V_A, L0)/dtau of a taut catenary at its chord: the third column of
 * [flex c; (H, V_A)/T_A 0]^-1 (Irvine 1981, Eqs. 2.23-2.24 differentiated); 0 for a slack one */
static int tension_rates(const CatenarySol *c, double *dH, double *dV, double *dL) {
  double TB = sqrt(c->H * c->H + c->V_B * c->V_B), T = c->T_A;
  if (c->slack || !(T > 0.0) || !(TB > 0.0)) return -1;
  const double *F = c->flex;
  double k = 1.0 / TB + 1.0 / c->EA;
  double M[9] = {F[0], F[1], c->H * k, F[2], F[3], c->V_B * k, c->H / T, c->V_A / T, 0.0};
  double det = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
               M[2] * (M[3] * M[7] - M[4] * M[6]);
  *dH = (M[1] * M[5] - M[2] * M[4]) / det;
  *dV = (M[2] * M[3] - M[0] * M[5]) / det;
  *dL = (M[0] * M[4] - M[1] * M[3]) / det;
  return 0;
}

void cdeliver_catenary_dtau(const CatenarySol *c, const double ex[3], const double ez[3], double dFA[3],
                            double dFB[3]) {
  double dH, dV, dL;
  if (tension_rates(c, &dH, &dV, &dL)) {
    for (int k = 0; k < 3; k++) dFA[k] = dFB[k] = 0.0;
    return;
  }
  for (int a = 0; a < 3; a++) {
    dFA[a] = dH * ex[a] + dV * ez[a];
    dFB[a] = -(dH * ex[a] + (dV + c->w * dL) * ez[a]);
  }
}

/* v rows of body j += sign * [f; r x f] */
static void add_wrench(double *v, int stride, int j, const double r[3], const double f[3], double sign) {
  double m[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  for (int k = 0; k < 3; k++) {
    v[(6 * j + k) * stride] += sign * f[k];
    v[(6 * j + 3 + k) * stride] += sign * m[k];
  }
}

int cdeliver_wrench(const Robot *r, const SpatialData *d, const double *W, const double *tau, const CatenarySol *warm,
                    CatenarySol *sol, double *wrench, double *D, int *bad) {
  int n = spatial_ndof(r), nc = r->n_cables;
  double gn = sqrt(r->gravity[0] * r->gravity[0] + r->gravity[1] * r->gravity[1] + r->gravity[2] * r->gravity[2]);
  /* the rigid cables' -W tau, by columns (each row summed in cable order); D = -W, then the
   * catenaries' columns from zero */
  for (int a = 0; a < n; a++) wrench[a] = 0.0;
  if (D)
    for (int k = 0; k < n * nc; k++) D[k] = -W[k];
  for (int i = 0; i < nc; i++) {
    if (r->cable[i].model != ROBOT_CABLE_CATENARY)
      for (int a = 0; a < n; a++) wrench[a] -= W[a * nc + i] * tau[i];
    else if (D)
      for (int a = 0; a < n; a++) D[a * nc + i] = 0.0;
  }
  for (int i = 0; i < nc; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], x, z, FA[3], FB[3], G[3], GS = 0.0, wB[3], wA[3];
    double t = tau[i] < 0.0 ? 0.0 : tau[i];   /* a push is slack (spatial_cat_solve) */
    catenary_frame(d->A[i], d->B[i], r->gravity, ex, ez, &x, &z);
    /* a warm start at the same chord moves along its tension rates to tau first (a Newton
     * iterate's solution: the step in tau is the Newton's, so the guess is second-order close) */
    CatenarySol guess;
    const CatenarySol *from = NULL;
    if (warm) {
      double dH, dV, dL;
      guess = warm[i];
      from = &guess;
      if (tension_rates(&warm[i], &dH, &dV, &dL) == 0) {
        double dt = t - warm[i].T_A, H = warm[i].H + dH * dt, L0 = warm[i].L0 + dL * dt;
        if (H > 0.0 && L0 > 0.0) {
          guess.H = H;
          guess.V_A = warm[i].V_A + dV * dt;
          guess.L0 = L0;
        }
      }
    }
    if (catenary_solve(x, z, c->rho * gn, c->EA, t, from, &sol[i])) {
      *bad = i;
      return -1;
    }
    catenary_forces(&sol[i], ex, ez, FA, FB);
    /* the rod's weight as the static load splits it (spatial_stiff.c's end forces at tau = 0) */
    for (int k = 0; k < 3; k++) G[k] = -c->rho * d->L[i] * r->gravity[k];
    for (int k = 0; k < 3; k++) GS += G[k] * d->S[i][k];
    for (int k = 0; k < 3; k++) {
      wB[k] = 0.5 * (G[k] + d->S[i][k] * GS) + FB[k];
      wA[k] = 0.5 * (G[k] - d->S[i][k] * GS) + FA[k];
    }
    add_wrench(wrench, 1, c->body, d->rB[i], wB, 1.0);
    if (c->anchor != ROBOT_GROUND) add_wrench(wrench, 1, c->anchor, d->rA[i], wA, 1.0);
    if (!D) continue;
    double dA[3], dB[3];
    cdeliver_catenary_dtau(&sol[i], ex, ez, dA, dB);
    add_wrench(D + i, nc, c->body, d->rB[i], dB, 1.0);
    if (c->anchor != ROBOT_GROUND) add_wrench(D + i, nc, c->anchor, d->rA[i], dA, 1.0);
  }
  return 0;
}

int cdeliver_tmin(const Robot *r, const SpatialData *d, double *t_min, int *bad) {
  double gn = sqrt(r->gravity[0] * r->gravity[0] + r->gravity[1] * r->gravity[1] + r->gravity[2] * r->gravity[2]);
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    t_min[i] = 0.0;
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], x, z;
    CatenarySol s;
    catenary_frame(d->A[i], d->B[i], r->gravity, ex, ez, &x, &z);
    if (catenary_solve(x, z, c->rho * gn, c->EA, 0.0, NULL, &s)) {
      *bad = i;
      return -1;
    }
    t_min[i] = s.T_min;
  }
  return 0;
}
