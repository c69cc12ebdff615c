/* The stiffness of a spatial robot at rest with its winches locked (docs/workspace.md,
 * "Stiffness"): the derivative of the static residual r = static load + W tau with respect to
 * small displacements of the bodies, each cable's tension following its cable model. One
 * function per cable model gives the end forces and the 3x3 end stiffnesses (cable_ends: rigid
 * rods with EA, Irvine's catenary at fixed L0); the assembly over bodies is the same for every
 * model. */
#include "model/catenary.h"
#include "model/spatial.h"

#include <math.h>
#include <string.h>
#include "model/vec3.h"


/* the rigid cable at rest (spatial_dyn.c's static end forces with G = -rho L g, plus the
 * tension): F_B = (G + S (S.G)) / 2 + tau S, F_A = (G - S (S.G)) / 2 - tau S; with u = B - A,
 * dL/du = S^T, dS/du = P / L and the locked winch's law dtau/dL = EA / L:
 *   d[(G + S (S.G)) / 2]/du = (gv S^T + (S.gv) P + S gv^T) / 2,  gv = -rho g,
 *   d[tau S]/du = (EA / L) S S^T + (tau / L) P */
static void rigid_stiffness(const Robot *r, const SpatialData *d, int i, double tau, double KB[9], double KA[9]) {
  const RobotCable *c = &r->cable[i];
  const double *S = d->S[i];
  double L = d->L[i], gv[3], k = c->EA / L, t = tau / L;
  for (int a = 0; a < 3; a++) gv[a] = -c->rho * r->gravity[a];
  double Sg = dot3(S, gv);
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      double SS = S[a] * S[b], P = (a == b) - SS;
      double w_sym = 0.5 * (gv[a] * S[b]), w_rest = 0.5 * (Sg * P + S[a] * gv[b]);
      double el = k * SS + t * P;
      KB[3 * a + b] = w_sym + w_rest + el;
      KA[3 * a + b] = w_sym - w_rest - el;
    }
}

/* a catenary cable at rest (model/catenary.h) under winch tension tau (a push: slack at T_min),
 * solved from the chord: the residual's F_B = -(Irvine's force on the body), F_A = -(the force
 * on the anchor); with the winch locked its unstretched length is held, so KB = -K_B of
 * catenary_stiffness and, F_A + F_B = w L0 e_z being constant, KA = -KB. A catenary that does
 * not solve gives NaN (the stiffness is then singular, not a number). */
static void catenary_ends(const Robot *r, const SpatialData *d, int i, double tau, double FB[3], double FA[3],
                          double KB[9], double KA[9]) {
  const RobotCable *c = &r->cable[i];
  double ex[3], ez[3], x, z, gn = sqrt(dot3(r->gravity, r->gravity)), K[9], fa[3], fb[3];
  CatenarySol sol;
  catenary_frame(d->A[i], d->B[i], r->gravity, ex, ez, &x, &z);
  if (catenary_solve(x, z, c->rho * gn, c->EA, tau > 0.0 ? tau : 0.0, NULL, &sol)) {
    for (int k = 0; k < 9; k++) KB[k] = KA[k] = NAN;
    for (int k = 0; k < 3; k++) FB[k] = FA[k] = NAN;
    return;
  }
  catenary_forces(&sol, ex, ez, fa, fb);
  catenary_stiffness(&sol, ex, ez, K);
  for (int k = 0; k < 9; k++) {
    KB[k] = -K[k];
    KA[k] = K[k];
  }
  for (int k = 0; k < 3; k++) {
    FB[k] = -fb[k];
    FA[k] = -fa[k];
  }
}

/* the end forces F_B, F_A of rigid cable i at rest under tension tau (residual sign, as above) */
static void end_forces(const Robot *r, const SpatialData *d, int i, double tau, double FB[3], double FA[3]) {
  const double *S = d->S[i];
  double G[3], m = r->cable[i].rho * d->L[i];
  for (int k = 0; k < 3; k++) G[k] = -m * r->gravity[k];
  double GS = dot3(G, S);
  for (int k = 0; k < 3; k++) {
    FB[k] = 0.5 * (G[k] + S[k] * GS) + tau * S[k];
    FA[k] = 0.5 * (G[k] - S[k] * GS) - tau * S[k];
  }
}

/* the end forces and end stiffnesses of cable i by its model: one case per cable model */
static void cable_ends(const Robot *r, const SpatialData *d, int i, double tau, double FB[3], double FA[3], double KB[9],
                       double KA[9]) {
  if (r->cable[i].model == ROBOT_CABLE_CATENARY) {
    catenary_ends(r, d, i, tau, FB, FA, KB, KA);
    return;
  }
  rigid_stiffness(r, d, i, tau, KB, KA);
  end_forces(r, d, i, tau, FB, FA);
}

void spatial_cable_stiffness(const Robot *r, const SpatialData *d, int i, double tau, double KB[9], double KA[9]) {
  double FB[3], FA[3];
  cable_ends(r, d, i, tau, FB, FA, KB, KA);
}

/* [a]x [b]x, row-major */
static void cross_cross(const double a[3], const double b[3], double out[9]) {
  double ab = dot3(a, b);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) out[3 * i + k] = b[i] * a[k] - (i == k) * ab;
}

/* K[rows of body X, cols of body Y] += sign * T_X' C T_Y for the end force X feels from C du,
 * where the force rows get C T_Y and the moment rows rX x (C T_Y): T_Y = [I, -[rY]x] */
static void add_end(double *K, int n, int X, const double rX[3], int Y, const double rY[3], const double C[9], double sign) {
  for (int col = 0; col < 6; col++) {
    double e[3] = {0, 0, 0}, dv[3], f[3], m[3];
    if (col < 3) {
      e[col] = 1.0;
      memcpy(dv, e, sizeof dv);
    } else {
      e[col - 3] = 1.0;
      cross3(e, rY, dv);                    /* dtheta x rY */
    }
    for (int a = 0; a < 3; a++) f[a] = sign * (C[3 * a] * dv[0] + C[3 * a + 1] * dv[1] + C[3 * a + 2] * dv[2]);
    cross3(rX, f, m);
    for (int a = 0; a < 3; a++) {
      K[(6 * X + a) * n + 6 * Y + col] += f[a];
      K[(6 * X + 3 + a) * n + 6 * Y + col] += m[a];
    }
  }
}

/* the moment rows of body j += M dtheta_j (a force's lever arm turning with the body) */
static void add_turn(double *K, int n, int j, const double M[9]) {
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) K[(6 * j + 3 + a) * n + 6 * j + 3 + b] += M[3 * a + b];
}

void spatial_stiffness(const Robot *r, const SpatialData *d, const double *tau, double *K) {
  int n = spatial_ndof(r);
  memset(K, 0, sizeof(double) * (size_t)n * (size_t)n);
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    double KB[9], KA[9], FB[3], FA[3], M[9];
    cable_ends(r, d, i, tau[i], FB, FA, KB, KA);
    /* du = T_B x_b - T_A x_a; the body feels [F; r x F] at B, the anchor at A */
    add_end(K, n, c->body, d->rB[i], c->body, d->rB[i], KB, 1.0);
    cross_cross(FB, d->rB[i], M);
    add_turn(K, n, c->body, M);
    if (c->anchor == ROBOT_GROUND) continue;
    add_end(K, n, c->body, d->rB[i], c->anchor, d->rA[i], KB, -1.0);
    add_end(K, n, c->anchor, d->rA[i], c->body, d->rB[i], KA, 1.0);
    add_end(K, n, c->anchor, d->rA[i], c->anchor, d->rA[i], KA, -1.0);
    cross_cross(FA, d->rA[i], M);
    add_turn(K, n, c->anchor, M);
  }
  /* a load's moment -rp x f: d/dtheta = -[f]x [rp]x */
  for (int l = 0; l < r->n_loads; l++) {
    const RobotLoad *ld = &r->load[l];
    const double *R = d->R[ld->body];
    double rp[3], M[9];
    for (int a = 0; a < 3; a++) rp[a] = R[3 * a] * ld->point[0] + R[3 * a + 1] * ld->point[1] + R[3 * a + 2] * ld->point[2];
    cross_cross(ld->force, rp, M);
    for (int a = 0; a < 9; a++) M[a] = -M[a];
    add_turn(K, n, ld->body, M);
  }
}
