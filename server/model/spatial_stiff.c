/* The stiffness of a spatial robot at rest with its winches locked (docs/workspace.md,
 * "Stiffness"): the derivative of the static residual r = static load + W tau with respect to
 * small displacements of the bodies, each cable's tension following its cable model. One
 * function per cable model gives the 3x3 end stiffness (spatial_cable_stiffness); the assembly
 * over bodies is the same for every model. */
#include "model/spatial.h"

#include <string.h>

static inline double dot3(const double u[3], const double w[3]) { return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]; }
static inline void cross3(const double u[3], const double w[3], double out[3]) {
  double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
  out[0] = x; out[1] = y; out[2] = z;
}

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

void spatial_cable_stiffness(const Robot *r, const SpatialData *d, int i, double tau, double KB[9], double KA[9]) {
  /* the cable models: rigid (EA for the locked winch); a new model adds its case here */
  rigid_stiffness(r, d, i, tau, KB, KA);
}

/* the end forces F_B, F_A of cable i at rest under tension tau (residual sign, as above) */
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
    spatial_cable_stiffness(r, d, i, tau[i], KB, KA);
    end_forces(r, d, i, tau[i], FB, FA);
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
