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

/* the load direction ("gravity" of catenary_frame) and w of cable i: its weight, or q[i] */
static double cable_load(const Robot *r, const double (*q)[3], int i, double gn, const double **g) {
  if (!q) {
    *g = r->gravity;
    return r->cable[i].rho * gn;
  }
  *g = q[i];
  return sqrt(q[i][0] * q[i][0] + q[i][1] * q[i][1] + q[i][2] * q[i][2]);
}

int spatial_cat_solve_q(const Robot *r, const SpatialData *d, const double (*q)[3], const double *tau,
                        const CatenarySol *warm, CatenarySol *sol, int *bad, int *iters) {
  double gn = sqrt(r->gravity[0] * r->gravity[0] + r->gravity[1] * r->gravity[1] + r->gravity[2] * r->gravity[2]);
  int most = 0;
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], x, z;
    const double *g;
    double w = cable_load(r, q, i, gn, &g);
    catenary_frame(d->A[i], d->B[i], g, ex, ez, &x, &z);
    double t = tau[i] < 0.0 ? 0.0 : tau[i];   /* a push is slack; NaN stays NaN (an error) */
    if (catenary_solve(x, z, w, c->EA, t, warm ? &warm[i] : NULL, &sol[i])) {
      *bad = i;
      return -1;
    }
    if (sol[i].iterations > most) most = sol[i].iterations;
  }
  if (iters) *iters = most;
  return 0;
}

int spatial_cat_solve(const Robot *r, const SpatialData *d, const double *tau, const CatenarySol *warm,
                      CatenarySol *sol, int *bad, int *iters) {
  return spatial_cat_solve_q(r, d, NULL, tau, warm, sol, bad, iters);
}

/* res rows of body j -= the wrench of force f at r from its CoM */
static void sub_wrench(double *res, int j, const double r[3], const double f[3]) {
  double m[3] = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  for (int k = 0; k < 3; k++) {
    res[6 * j + k] -= f[k];
    res[6 * j + 3 + k] -= m[k];
  }
}

void spatial_cat_wrench_q(const Robot *r, const SpatialData *d, const double (*q)[3], const CatenarySol *sol,
                          double *res) {
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], F_A[3], F_B[3], x, z;
    catenary_frame(d->A[i], d->B[i], q ? q[i] : r->gravity, ex, ez, &x, &z);
    catenary_forces(&sol[i], ex, ez, F_A, F_B);
    sub_wrench(res, c->body, d->rB[i], F_B);
    if (c->anchor != ROBOT_GROUND) sub_wrench(res, c->anchor, d->rA[i], F_A);
  }
}

void spatial_cat_wrench(const Robot *r, const SpatialData *d, const CatenarySol *sol, double *res) {
  spatial_cat_wrench_q(r, d, NULL, sol, res);
}

void spatial_cat_linearize_q(const Robot *r, const SpatialData *d, const double (*q)[3], const CatenarySol *sol,
                             const double *tau, SpatialCatLin *lin) {
  for (int i = 0; i < r->n_cables; i++) {
    if (r->cable[i].model != ROBOT_CABLE_CATENARY) continue;
    SpatialCatLin *l = &lin[i];
    double ex[3], ez[3], x, z, dL0[3], dL0T;
    catenary_frame(d->A[i], d->B[i], q ? q[i] : r->gravity, ex, ez, &x, &z);
    catenary_forces(&sol[i], ex, ez, l->F_A, l->F_B);
    catenary_stiffness_tau(&sol[i], ex, ez, l->K_B, dL0);
    catenary_tension_rate(&sol[i], ex, ez, l->g_B, l->g_A, &dL0T);
    for (int a = 0; a < 3; a++) {
      l->d0[a] = d->B[i][a] - d->A[i][a];
      for (int b = 0; b < 3; b++) l->K_A[3 * a + b] = -l->K_B[3 * a + b] - sol[i].w * ez[a] * dL0[b];
    }
    l->T0 = tau[i] < 0.0 ? 0.0 : tau[i];
  }
}

void spatial_cat_wrench_lin(const Robot *r, const SpatialData *d, const SpatialCatLin *lin, const double *tau,
                            double *res) {
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    const SpatialCatLin *l = &lin[i];
    double dd[3], dT = (tau[i] < 0.0 ? 0.0 : tau[i]) - l->T0, F_B[3], F_A[3];
    for (int k = 0; k < 3; k++) dd[k] = d->B[i][k] - d->A[i][k] - l->d0[k];
    for (int a = 0; a < 3; a++) {
      F_B[a] = l->F_B[a] + l->g_B[a] * dT;
      F_A[a] = l->F_A[a] + l->g_A[a] * dT;
      for (int b = 0; b < 3; b++) {
        F_B[a] += l->K_B[3 * a + b] * dd[b];
        F_A[a] += l->K_A[3 * a + b] * dd[b];
      }
    }
    sub_wrench(res, c->body, d->rB[i], F_B);
    if (c->anchor != ROBOT_GROUND) sub_wrench(res, c->anchor, d->rA[i], F_A);
  }
}

static void skew(const double v[3], double S[9]) {
  S[0] = 0; S[1] = -v[2]; S[2] = v[1];
  S[3] = v[2]; S[4] = 0; S[5] = -v[0];
  S[6] = -v[1]; S[7] = v[0]; S[8] = 0;
}

/* J rows of body j -= [I; [r]x] KF T_b + (moment rows, theta_j columns) [F]x [r]x, and += the
 * same through T_a for the anchor body a (a force F(B - A) at point r of body j, T_z = [I, -[r_z]x]) */
static void add_force(double *J, int n, int j, const double r[3], const double F[3], const double KF[9], int b,
                      const double rB[3], int a, const double rA[3]) {
  double Rj[9], Fx[9];
  skew(r, Rj);
  skew(F, Fx);
  for (int side = 0; side < 2; side++) {
    int body = side ? a : b;
    if (body == ROBOT_GROUND) continue;
    const double *rp = side ? rA : rB;
    double Rp[9], T[3][6], PKT[6][6];
    skew(rp, Rp);
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 6; k++) {
        double t = 0.0;   /* (KF T)[i][k] */
        for (int m = 0; m < 3; m++) t += KF[3 * i + m] * (k < 3 ? (m == k) : -Rp[3 * m + k - 3]);
        T[i][k] = t;
      }
    for (int k = 0; k < 6; k++)
      for (int i = 0; i < 3; i++) {
        PKT[i][k] = T[i][k];
        PKT[3 + i][k] = Rj[3 * i] * T[0][k] + Rj[3 * i + 1] * T[1][k] + Rj[3 * i + 2] * T[2][k];
      }
    double sgn = side ? 1.0 : -1.0;
    for (int i = 0; i < 6; i++)
      for (int k = 0; k < 6; k++) J[(6 * j + i) * n + 6 * body + k] += sgn * PKT[i][k];
  }
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) {
      double FR = Fx[3 * i] * Rj[k] + Fx[3 * i + 1] * Rj[3 + k] + Fx[3 * i + 2] * Rj[6 + k];
      J[(6 * j + 3 + i) * n + 6 * j + 3 + k] -= FR;
    }
}

void spatial_cat_jacobian(const Robot *r, const SpatialData *d, const CatenarySol *sol, double *J) {
  int n = spatial_ndof(r);
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], F_A[3], F_B[3], K[9], dL0[3], KA[9];
    spatial_cat_frame(r, d, i, ex, ez);
    catenary_forces(&sol[i], ex, ez, F_A, F_B);
    catenary_stiffness_tau(&sol[i], ex, ez, K, dL0);
    add_force(J, n, c->body, d->rB[i], F_B, K, c->body, d->rB[i], c->anchor, d->rA[i]);
    if (c->anchor == ROBOT_GROUND) continue;
    /* F_A = -F_B - w L0 e_z */
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) KA[3 * a + b] = -K[3 * a + b] - sol[i].w * ez[a] * dL0[b];
    add_force(J, n, c->anchor, d->rA[i], F_A, KA, c->body, d->rB[i], c->anchor, d->rA[i]);
  }
}
