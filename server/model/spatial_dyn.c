/* Spatial Newton–Euler dynamics with varying-mass cables: the laws (53)–(54), (71)–(72) of the
 * paper in 3-D, then the body equations; and the same physics split as M [a; alpha] + h + W tau.
 * Derivation and signs: docs/model.md, "The spatial model".
 *
 * Each cable is a uniform straight rod of mass m = rho L between A and B with the uniform-stretch
 * velocity field v(xi) = vA + xi (vB - vA); its centre C has vC = (vA + vB) / 2, and its angular
 * momentum about C is I_c Om, I_c = rho L^3 / 12 across it, none about its axis. The laws:
 *   linear (53), (71) in 3-D:  fA + fB + m g = d/dt (m vC) = m aC + rho Ld vC   (paid-out mass
 *                              enters at rest in the world, eq 71)
 *   moment about C (72):       (L/2) S x (fB - fA) = d/dt (I_c Om)
 * and the axial part of fA is the winch's pull, -tau S. Solving:
 *   G = m aC + rho Ld vC - m g,   K = d/dt (I_c Om) = rho L^2 Ld Om / 4 + I_c dOm/dt
 *   fB = S (S.G + tau) + P G / 2 + (K x S) / L,   fA = -tau S + P G / 2 - (K x S) / L
 * with P = I - S S^T. The attached body feels -fB at B, the anchor body -fA at A.
 * Om x S = P (vB - vA) / L, so (K x S) / L = rho / 12 [Ld P (vB - vA) + L P (aB - aA)]. */
#include "model/spatial.h"

#include <string.h>
#include "model/vec3.h"


/* acceleration of a point r from the CoM of a body: a + alpha x r + w x (w x r) */
static inline void point_acc(const double a[3], const double al[3], const double w[3], const double r[3], double out[3]) {
  double ar[3], wr = dot3(w, r), ww = dot3(w, w);
  cross3(al, r, ar);
  for (int k = 0; k < 3; k++) out[k] = a[k] + ar[k] + w[k] * wr - r[k] * ww;
}

/* the body rows without cables: m a - m g - loads - F_ext; Iw alpha + w x Iw w - load moments - M_ext */
static void body_rows(const Robot *r, const SpatialData *d, int use_acc, int use_rates, const double *F_ext, double *res) {
  for (int j = 0; j < r->n_bodies; j++) {
    double *f = res + 6 * j, *mo = f + 3, Iw_w[3], gyro[3], Ia[3] = {0, 0, 0};
    double m = r->body[j].mass;
    if (use_rates) {
      mat_vec3(d->Iw[j], d->w[j], Iw_w);
      cross3(d->w[j], Iw_w, gyro);
    } else {
      gyro[0] = gyro[1] = gyro[2] = 0.0;
    }
    if (use_acc) mat_vec3(d->Iw[j], d->alpha[j], Ia);
    for (int k = 0; k < 3; k++) {
      f[k] = (use_acc ? m * d->a[j][k] : 0.0) - m * r->gravity[k] - (F_ext ? F_ext[6 * j + k] : 0.0);
      mo[k] = Ia[k] + gyro[k] - (F_ext ? F_ext[6 * j + 3 + k] : 0.0);
    }
  }
  for (int l = 0; l < r->n_loads; l++) {
    const RobotLoad *ld = &r->load[l];
    double rp[3], mom[3];
    mat_vec3(d->R[ld->body], ld->point, rp);
    cross3(rp, ld->force, mom);
    for (int k = 0; k < 3; k++) {
      res[6 * ld->body + k] -= ld->force[k];
      res[6 * ld->body + 3 + k] -= mom[k];
    }
  }
}

/* res rows of body j += the reaction of force f applied by the body on a cable at r from its CoM */
static inline void add_reaction(double *res, int j, const double r[3], const double f[3]) {
  double m[3];
  cross3(r, f, m);
  for (int k = 0; k < 3; k++) {
    res[6 * j + k] += f[k];
    res[6 * j + 3 + k] += m[k];
  }
}

/* res rows x, y, m_z of body j += the reaction of force f (in the plane) at r */
static inline void add_reaction_2d(double *res, int j, const double r[3], const double f[3]) {
  res[6 * j] += f[0];
  res[6 * j + 1] += f[1];
  res[6 * j + 5] += r[0] * f[1] - r[1] * f[0];
}

/* a + M r of spatial_residual in the plane: w = wz e_z, alpha = az e_z, r in the plane, the
 * same operations in the same order (M = [[-ww, -az], [az, -ww]]) */
static inline void point_acc_2d(const double a[3], double az, double wz, const double r[3], double out[3]) {
  double ww = wz * wz;
  out[0] = (-ww * r[0] + -az * r[1]) + a[0];
  out[1] = (az * r[0] + -ww * r[1]) + a[1];
  out[2] = 0;
}

/* the cable loop of spatial_residual for a state in the plane: the same laws, their x, y and
 * m_z rows */
static void residual_2d(const Robot *r, SpatialData *d, const double *tau, double *res) {
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    const double *S = d->S[i], *vA = d->vA[i], *vB = d->vB[i], *g = r->gravity;
    double *aA = d->aA[i], *aB = d->aB[i], *fA = d->fA[i], *fB = d->fB[i];
    double L = d->L[i], Ld = d->Ld[i], rho = c->rho, m = rho * L, t = tau ? tau[i] : 0.0, k12 = rho / 12.0;
    double da[2], dv[2], H[2];
    if (c->anchor == ROBOT_GROUND) aA[0] = aA[1] = aA[2] = 0;
    else point_acc_2d(d->a[c->anchor], d->alpha[c->anchor][2], d->w[c->anchor][2], d->rA[i], aA);
    point_acc_2d(d->a[c->body], d->alpha[c->body][2], d->w[c->body][2], d->rB[i], aB);
    for (int k = 0; k < 2; k++) {
      da[k] = aB[k] - aA[k];
      dv[k] = vB[k] - vA[k];
      H[k] = 0.25 * m * (aA[k] + aB[k]) + 0.25 * rho * Ld * (vA[k] + vB[k]) - 0.5 * m * g[k];
    }
    double Sa = S[0] * da[0] + S[1] * da[1], HS = H[0] * S[0] + H[1] * S[1];
    d->Ldd[i] = Sa + (dv[0] * dv[0] + dv[1] * dv[1] - Ld * Ld) / L;
    double sS = HS + t - k12 * (Ld * Ld + L * Sa);
    for (int k = 0; k < 2; k++) {
      double X = k12 * (Ld * dv[k] + L * da[k]) + sS * S[k];
      fB[k] = H[k] + X;
      fA[k] = H[k] - X;
    }
    fA[2] = fB[2] = 0;
    add_reaction_2d(res, c->body, d->rB[i], fB);
    if (c->anchor != ROBOT_GROUND) add_reaction_2d(res, c->anchor, d->rA[i], fA);
  }
}

/* the point-acceleration map of body j without a: M r = alpha x r + w x (w x r), so
 * M = [alpha]x + w w^T - (w.w) I, row-major */
static void acc_map(const double al[3], const double w[3], double M[9]) {
  double ww = dot3(w, w);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) M[3 * i + k] = w[i] * w[k] - (i == k ? ww : 0.0);
  M[1] -= al[2]; M[2] += al[1];
  M[3] += al[2]; M[5] -= al[0];
  M[6] -= al[1]; M[7] += al[0];
}

void spatial_residual(const Robot *r, SpatialData *d, const double *tau, const double *F_ext, double *res) {
  body_rows(r, d, 1, 1, F_ext, res);
  if (spatial_in_plane(r, d)) {
    residual_2d(r, d, tau, res);
    return;
  }
  double M[ROBOT_MAX_BODIES][9];
  for (int j = 0; j < r->n_bodies; j++) acc_map(d->alpha[j], d->w[j], M[j]);
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    const double *S = d->S[i], *vA = d->vA[i], *vB = d->vB[i], *g = r->gravity;
    double L = d->L[i], Ld = d->Ld[i], rho = c->rho, m = rho * L, t = tau ? tau[i] : 0.0, k12 = rho / 12.0;
    double aA[3] = {0, 0, 0}, aB[3], da[3], dv[3], H[3], fA[3], fB[3];
    if (c->anchor != ROBOT_GROUND) {
      mat_vec3(M[c->anchor], d->rA[i], aA);
      for (int k = 0; k < 3; k++) aA[k] += d->a[c->anchor][k];
    }
    mat_vec3(M[c->body], d->rB[i], aB);
    /* H = G / 2 */
    for (int k = 0; k < 3; k++) {
      aB[k] += d->a[c->body][k];
      da[k] = aB[k] - aA[k];
      dv[k] = vB[k] - vA[k];
      H[k] = 0.25 * m * (aA[k] + aB[k]) + 0.25 * rho * Ld * (vA[k] + vB[k]) - 0.5 * m * g[k];
    }
    double Sa = dot3(S, da), HS = dot3(H, S);
    /* eq (40) in 3-D: Ldd = S.(aB - aA) + (|vB - vA|^2 - Ld^2) / L */
    d->Ldd[i] = Sa + (dot3(dv, dv) - Ld * Ld) / L;
    /* fB = G / 2 + X, fA = G / 2 - X with X = (S.G / 2 + tau) S + (K x S) / L and, by dOm/dt =
     * S x (aB - aA) / L - 2 Ld Om / L and Om x S = P (vB - vA) / L, (K x S) / L =
     * rho / 12 [Ld P (vB - vA) + L P (aB - aA)] */
    double sS = HS + t - k12 * (Ld * Ld + L * Sa);
    for (int k = 0; k < 3; k++) {
      double X = k12 * (Ld * dv[k] + L * da[k]) + sS * S[k];
      fB[k] = H[k] + X;
      fA[k] = H[k] - X;
    }
    memcpy(d->aA[i], aA, sizeof aA);
    memcpy(d->aB[i], aB, sizeof aB);
    memcpy(d->fA[i], fA, sizeof fA);
    memcpy(d->fB[i], fB, sizeof fB);
    add_reaction(res, c->body, d->rB[i], fB);
    if (c->anchor != ROBOT_GROUND) add_reaction(res, c->anchor, d->rA[i], fA);
  }
}

/* spatial_residual differentiated term by term (its comments) along body b's velocity e_c with
 * its rate cj e_c: the body rows m cj e_c, and cj Iw e_c + e_c x Iw w + w x Iw e_c; per cable with
 * an end E on b (sign +1 at B, -1 at A), dvE = e_c or e_c x rE, daE = cj dvE plus for w
 * e_c (w.rE) + w rE_c - 2 w_c rE, then dLd = sign S.dvE, dH, dsS = dH.S - k12 (2 Ld dLd + L dSa),
 * dX = k12 (dLd dv + Ld d(dv) + L d(da)) + dsS S, dfB = dH + dX, dfA = dH - dX */
void spatial_residual_rates(const Robot *r, const SpatialData *d, int b, double cj, double *cols) {
  int n = 6 * r->n_bodies;
  const double *w = d->w[b];
  double Iw_w[3];
  memset(cols, 0, sizeof(double) * 6 * (size_t)n);
  mat_vec3(d->Iw[b], w, Iw_w);
  for (int c = 0; c < 6; c++) {
    double *f = cols + n * c + 6 * b;
    if (c < 3) {
      f[c] = r->body[b].mass * cj;
      continue;
    }
    double e[3] = {0, 0, 0}, Ie[3], g1[3], g2[3];
    e[c - 3] = 1.0;
    mat_vec3(d->Iw[b], e, Ie);
    cross3(e, Iw_w, g1);
    cross3(w, Ie, g2);
    for (int k = 0; k < 3; k++) f[3 + k] = cj * Ie[k] + g1[k] + g2[k];
  }
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *cb = &r->cable[i];
    if (cb->body != b && cb->anchor != b) continue;
    const double *S = d->S[i], *vA = d->vA[i], *vB = d->vB[i], *rE = cb->body == b ? d->rB[i] : d->rA[i];
    double L = d->L[i], Ld = d->Ld[i], rho = cb->rho, m = rho * L, k12 = rho / 12.0, sign = cb->body == b ? 1.0 : -1.0;
    double dv[3], vs[3], wr = dot3(w, rE);
    for (int k = 0; k < 3; k++) {
      dv[k] = vB[k] - vA[k];
      vs[k] = vA[k] + vB[k];
    }
    for (int c = 0; c < 6; c++) {
      double dvE[3] = {0, 0, 0}, daE[3], dH[3], dfB[3], dfA[3];
      if (c < 3) {
        dvE[c] = 1.0;
        for (int k = 0; k < 3; k++) daE[k] = cj * dvE[k];
      } else {
        double e[3] = {0, 0, 0};
        e[c - 3] = 1.0;
        cross3(e, rE, dvE);
        for (int k = 0; k < 3; k++) daE[k] = cj * dvE[k] + e[k] * wr + w[k] * rE[c - 3] - 2.0 * w[c - 3] * rE[k];
      }
      double dLd = sign * dot3(S, dvE), dSa = sign * dot3(S, daE);
      for (int k = 0; k < 3; k++) dH[k] = 0.25 * m * daE[k] + 0.25 * rho * (dLd * vs[k] + Ld * dvE[k]);
      double dsS = dot3(dH, S) - k12 * (2.0 * Ld * dLd + L * dSa);
      for (int k = 0; k < 3; k++) {
        double dX = k12 * (dLd * dv[k] + sign * (Ld * dvE[k] + L * daE[k])) + dsS * S[k];
        dfB[k] = dH[k] + dX;
        dfA[k] = dH[k] - dX;
      }
      add_reaction(cols + n * c, cb->body, d->rB[i], dfB);
      if (cb->anchor != ROBOT_GROUND) add_reaction(cols + n * c, cb->anchor, d->rA[i], dfA);
    }
  }
}

/* spatial_residual differentiated along a shift of body b's position (rB, rA, the point
 * accelerations and velocities and the body rows held): per cable with an end on b, du = +-e_k,
 * dL = S.du, dS = (du - S dL) / L, dLd = dS.(vB - vA), dm = rho dL, then dH, dsS and dX of its
 * laws, with the terms in dS and dL of HS, Sa and X */
void spatial_residual_shift(const Robot *r, const SpatialData *d, const double *tau, int b, int k, double *dres) {
  memset(dres, 0, sizeof(double) * 6 * (size_t)r->n_bodies);
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->body != b && c->anchor != b) continue;
    const double *S = d->S[i], *vA = d->vA[i], *vB = d->vB[i], *aA = d->aA[i], *aB = d->aB[i], *g = r->gravity;
    double L = d->L[i], Ld = d->Ld[i], rho = c->rho, m = rho * L, t = tau ? tau[i] : 0.0, k12 = rho / 12.0;
    double sign = c->body == b ? 1.0 : -1.0, dL = sign * S[k], dm = rho * dL, dS[3], dv[3], da[3], H[3], dH[3];
    for (int a = 0; a < 3; a++) {
      dS[a] = ((a == k ? sign : 0.0) - S[a] * dL) / L;
      dv[a] = vB[a] - vA[a];
      da[a] = aB[a] - aA[a];
    }
    double dLd = dot3(dS, dv);
    for (int a = 0; a < 3; a++) {
      H[a] = 0.25 * m * (aA[a] + aB[a]) + 0.25 * rho * Ld * (vA[a] + vB[a]) - 0.5 * m * g[a];
      dH[a] = 0.25 * dm * (aA[a] + aB[a]) + 0.25 * rho * dLd * (vA[a] + vB[a]) - 0.5 * dm * g[a];
    }
    double Sa = dot3(S, da), sS = dot3(H, S) + t - k12 * (Ld * Ld + L * Sa);
    double dsS = dot3(dH, S) + dot3(H, dS) - k12 * (2.0 * Ld * dLd + dL * Sa + L * dot3(dS, da));
    double dfB[3], dfA[3];
    for (int a = 0; a < 3; a++) {
      double dX = k12 * (dLd * dv[a] + dL * da[a]) + dsS * S[a] + sS * dS[a];
      dfB[a] = dH[a] + dX;
      dfA[a] = dH[a] - dX;
    }
    add_reaction(dres, c->body, d->rB[i], dfB);
    if (c->anchor != ROBOT_GROUND) add_reaction(dres, c->anchor, d->rA[i], dfA);
  }
}

/* d(alpha x r + w (w.r) - r (w.w)) along dr */
static inline void point_acc_turn(const double al[3], const double w[3], const double dr[3], double out[3]) {
  double ar[3], wdr = dot3(w, dr), ww = dot3(w, w);
  cross3(al, dr, ar);
  for (int k = 0; k < 3; k++) out[k] = ar[k] + w[k] * wdr - dr[k] * ww;
}

/* spatial_residual differentiated along a turn of body b by e_k: drE = e_k x rE at the ends on b,
 * dvE = w x drE, daE = point_acc_turn, dIw = [e_k]x Iw - Iw [e_k]x, a load's moment
 * -(e_k x rp) x force; per cable du = drB - drA, dL, dS as in a shift, dLd = dS.dv + S.d(dv), and
 * every term of its laws and of its reactions' moments (drE x f + rE x df) */
void spatial_residual_turn(const Robot *r, const SpatialData *d, const double *tau, int b, int k, double *dres) {
  double e[3] = {0, 0, 0}, *mo = dres + 6 * b + 3, Iw_w[3], dIw_w[3], dIw_a[3], Ie[9];
  e[k] = 1.0;
  memset(dres, 0, sizeof(double) * 6 * (size_t)r->n_bodies);
  const double *I = d->Iw[b], *w = d->w[b];
  for (int c = 0; c < 3; c++) {   /* dIw = [e]x Iw - Iw [e]x, column by column */
    double col[3] = {I[c], I[3 + c], I[6 + c]}, ex[3], ec[3] = {0, 0, 0}, Iec[3];
    cross3(e, col, ex);
    ec[c] = 1.0;
    double t[3];
    cross3(e, ec, t);
    mat_vec3(I, t, Iec);
    for (int a = 0; a < 3; a++) Ie[3 * a + c] = ex[a] - Iec[a];
  }
  mat_vec3(I, w, Iw_w);
  mat_vec3(Ie, w, dIw_w);
  mat_vec3(Ie, d->alpha[b], dIw_a);
  double g1[3];
  cross3(w, dIw_w, g1);
  for (int a = 0; a < 3; a++) mo[a] = dIw_a[a] + g1[a];
  for (int l = 0; l < r->n_loads; l++) {
    const RobotLoad *ld = &r->load[l];
    if (ld->body != b) continue;
    double rp[3], drp[3], m[3];
    mat_vec3(d->R[b], ld->point, rp);
    cross3(e, rp, drp);
    cross3(drp, ld->force, m);
    for (int a = 0; a < 3; a++) mo[a] -= m[a];
  }
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    int onB = c->body == b, onA = c->anchor == b;
    if (!onB && !onA) continue;
    const double *S = d->S[i], *vA = d->vA[i], *vB = d->vB[i], *aA = d->aA[i], *aB = d->aB[i], *g = r->gravity;
    double L = d->L[i], Ld = d->Ld[i], rho = c->rho, m = rho * L, t = tau ? tau[i] : 0.0, k12 = rho / 12.0;
    double drB[3] = {0, 0, 0}, drA[3] = {0, 0, 0}, dvB[3] = {0, 0, 0}, dvA[3] = {0, 0, 0};
    double daB[3] = {0, 0, 0}, daA[3] = {0, 0, 0};
    if (onB) {
      cross3(e, d->rB[i], drB);
      cross3(w, drB, dvB);
      point_acc_turn(d->alpha[b], w, drB, daB);
    } else {
      cross3(e, d->rA[i], drA);
      cross3(w, drA, dvA);
      point_acc_turn(d->alpha[b], w, drA, daA);
    }
    double du[3], dv[3], da[3], ddv[3], dda[3], H[3], dH[3], dS[3];
    for (int a = 0; a < 3; a++) {
      du[a] = drB[a] - drA[a];
      dv[a] = vB[a] - vA[a];
      da[a] = aB[a] - aA[a];
      ddv[a] = dvB[a] - dvA[a];
      dda[a] = daB[a] - daA[a];
    }
    double dL = dot3(S, du), dm = rho * dL;
    for (int a = 0; a < 3; a++) dS[a] = (du[a] - S[a] * dL) / L;
    double dLd = dot3(dS, dv) + dot3(S, ddv);
    for (int a = 0; a < 3; a++) {
      H[a] = 0.25 * m * (aA[a] + aB[a]) + 0.25 * rho * Ld * (vA[a] + vB[a]) - 0.5 * m * g[a];
      dH[a] = 0.25 * dm * (aA[a] + aB[a]) + 0.25 * m * (daA[a] + daB[a]) +
              0.25 * rho * (dLd * (vA[a] + vB[a]) + Ld * (dvA[a] + dvB[a])) - 0.5 * dm * g[a];
    }
    double Sa = dot3(S, da), sS = dot3(H, S) + t - k12 * (Ld * Ld + L * Sa);
    double dSa = dot3(dS, da) + dot3(S, dda);
    double dsS = dot3(dH, S) + dot3(H, dS) - k12 * (2.0 * Ld * dLd + dL * Sa + L * dSa);
    double dfB[3], dfA[3], mB[3], mA[3];
    for (int a = 0; a < 3; a++) {
      double dX = k12 * (dLd * dv[a] + Ld * ddv[a] + dL * da[a] + L * dda[a]) + dsS * S[a] + sS * dS[a];
      dfB[a] = dH[a] + dX;
      dfA[a] = dH[a] - dX;
    }
    add_reaction(dres, c->body, d->rB[i], dfB);
    cross3(drB, d->fB[i], mB);
    for (int a = 0; a < 3; a++) dres[6 * c->body + 3 + a] += mB[a];
    if (c->anchor == ROBOT_GROUND) continue;
    add_reaction(dres, c->anchor, d->rA[i], dfA);
    cross3(drA, d->fA[i], mA);
    for (int a = 0; a < 3; a++) dres[6 * c->anchor + 3 + a] += mA[a];
  }
}

/* M[row block X, col block Y] += T_X^T C T_Y with T_Z = [I, -[r_Z]x] (point acceleration map) */
static void add_block(double *M, int n, int X, const double rX[3], int Y, const double rY[3], const double C[9]) {
  /* CT = C T_Y (3x6): [C, -C [rY]x]; -C [rY]x e_k = -C (rY x e_k) = C (e_k x rY) */
  double CT[3][6];
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) CT[i][k] = C[3 * i + k];
  for (int k = 0; k < 3; k++) {
    double e[3] = {0, 0, 0}, ex[3], col[3];
    e[k] = 1.0;
    cross3(e, rY, ex);
    mat_vec3(C, ex, col);
    for (int i = 0; i < 3; i++) CT[i][3 + k] = col[i];
  }
  /* T_X^T CT: force rows CT, moment rows rX x (CT column) */
  for (int k = 0; k < 6; k++) {
    double col[3] = {CT[0][k], CT[1][k], CT[2][k]}, mom[3];
    cross3(rX, col, mom);
    for (int i = 0; i < 3; i++) {
      M[(6 * X + i) * n + 6 * Y + k] += col[i];
      M[(6 * X + 3 + i) * n + 6 * Y + k] += mom[i];
    }
  }
}

/* The end forces are affine in the end accelerations (docs/model.md):
 *   fB = rho L (S S^T / 2 + P / 6) aA + rho L (S S^T / 2 + P / 3) aB + fB0
 *   fA = rho L (P / 3) aA + rho L (P / 6) aB + fA0
 * with fB0, fA0 the terms of G and K free of aA, aB (tau apart: that is W). */
void spatial_mass_bias(const Robot *r, const SpatialData *d, double *M, double *h) {
  int n = spatial_ndof(r);
  memset(M, 0, sizeof(double) * (size_t)n * (size_t)n);
  body_rows(r, d, 0, 1, NULL, h);
  for (int j = 0; j < r->n_bodies; j++)
    for (int i = 0; i < 3; i++) {
      M[(6 * j + i) * n + 6 * j + i] = r->body[j].mass;
      for (int k = 0; k < 3; k++) M[(6 * j + 3 + i) * n + 6 * j + 3 + k] = d->Iw[j][3 * i + k];
    }
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    const double *S = d->S[i], *Om = d->Om[i];
    double L = d->L[i], Ld = d->Ld[i], rho = c->rho, m = rho * L;
    double CBA[9], CBB[9], CAA[9], CAB[9];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) {
        double SS = S[a] * S[b], P = (a == b) - SS;
        CBA[3 * a + b] = m * (0.5 * SS + P / 6.0);
        CBB[3 * a + b] = m * (0.5 * SS + P / 3.0);
        CAA[3 * a + b] = m * P / 3.0;
        CAB[3 * a + b] = m * P / 6.0;
      }
    /* velocity parts of the end accelerations: w x (w x r) */
    double zero[3] = {0, 0, 0}, cA[3] = {0, 0, 0}, cB[3];
    if (c->anchor != ROBOT_GROUND) point_acc(zero, zero, d->w[c->anchor], d->rA[i], cA);
    point_acc(zero, zero, d->w[c->body], d->rB[i], cB);
    /* g0 = rho Ld vC - m g; the K terms free of accelerations: rho L Ld Om / 12 after (x S)/L */
    double g0[3], OmxS[3], fB0[3], fA0[3], t1[3], t2[3];
    for (int k = 0; k < 3; k++) g0[k] = rho * Ld * 0.5 * (d->vA[i][k] + d->vB[i][k]) - m * r->gravity[k];
    cross3(Om, S, OmxS);
    double gS = dot3(g0, S);
    for (int k = 0; k < 3; k++) {
      double gp = 0.5 * (g0[k] - gS * S[k]), kv = rho * L * Ld / 12.0 * OmxS[k];
      fB0[k] = S[k] * gS + gp + kv;
      fA0[k] = gp - kv;
    }
    mat_vec3(CBA, cA, t1);
    mat_vec3(CBB, cB, t2);
    for (int k = 0; k < 3; k++) fB0[k] += t1[k] + t2[k];
    add_reaction(h, c->body, d->rB[i], fB0);
    add_block(M, n, c->body, d->rB[i], c->body, d->rB[i], CBB);
    if (c->anchor == ROBOT_GROUND) continue;
    mat_vec3(CAA, cA, t1);
    mat_vec3(CAB, cB, t2);
    for (int k = 0; k < 3; k++) fA0[k] += t1[k] + t2[k];
    add_reaction(h, c->anchor, d->rA[i], fA0);
    add_block(M, n, c->body, d->rB[i], c->anchor, d->rA[i], CBA);
    add_block(M, n, c->anchor, d->rA[i], c->anchor, d->rA[i], CAA);
    add_block(M, n, c->anchor, d->rA[i], c->body, d->rB[i], CAB);
  }
}

/* The static load: the residual at the pose with zero velocity, acceleration and tension (no
 * F_ext): the weights of bodies and cables and the loads as the bodies feel them, sign of r.
 * Needs spatial_kinematics only. A cable at rest has G = -m g: fB = S (S.G) + P G / 2 and
 * fA = P G / 2. */
void spatial_static_load(const Robot *r, const SpatialData *d, double *res) {
  body_rows(r, d, 0, 0, NULL, res);
  int plane = spatial_in_plane(r, d);
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    const double *S = d->S[i];
    double m = c->rho * d->L[i], G[3], fA[3], fB[3];
    for (int k = 0; k < 3; k++) G[k] = -m * r->gravity[k];
    double GS = dot3(G, S);
    for (int k = 0; k < 3; k++) {
      fA[k] = 0.5 * (G[k] - GS * S[k]);
      fB[k] = S[k] * GS + fA[k];
    }
    if (plane) add_reaction_2d(res, c->body, d->rB[i], fB);
    else add_reaction(res, c->body, d->rB[i], fB);
    if (c->anchor == ROBOT_GROUND) continue;
    if (plane) add_reaction_2d(res, c->anchor, d->rA[i], fA);
    else add_reaction(res, c->anchor, d->rA[i], fA);
  }
}
