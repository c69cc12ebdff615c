/* Eq (89) split as r = Mass(q) qdd + bias(q, qd) + J_t^T tau - F_ext: every limb force is
 * affine in qdd, so Mass is assembled from the acceleration rows of (41), (43), (47), (48).
 * A second, independent route to the residual of dynamics.c; the tests hold them equal. */
#include "oracle/planar.h"

#include <string.h>

static inline double cross2(const double u[2], const double w[2]) { return u[0] * w[1] - u[1] * w[0]; }
static inline double dot2(const double u[2], const double w[2]) { return u[0] * w[0] + u[1] * w[1]; }

/* Mass += w g^T over the rows r0.. of w and all 6 columns of g; bias += w c */
static void add_force(double Mass[36], double bias[6], int r0, const double w[3], const double g[6], double c) {
  for (int r = 0; r < 3; r++) {
    double *row = Mass + 6 * (r0 + r);
    for (int k = 0; k < 6; k++) row[k] += w[r] * g[k];
    bias[r0 + r] += w[r] * c;
  }
}

/* eqs (41), (43), (47), (48) in qdd-affine form, then (61)–(62), (80)–(82), (83)–(88) */
void model_mass_bias(const Model *m, const ModelData *d, double Mass[MODEL_NQ * MODEL_NQ],
                     double bias[MODEL_NQ]) {
  const ModelParams *p = &m->p;
  const double *Xd = d->qd, *xd = d->qd + 3;
  double phid2 = Xd[2] * Xd[2], psid2 = xd[2] * xd[2];
  double rM = p->rho_M, rm = p->rho_m;
  memset(Mass, 0, sizeof(double) * 36);
  memset(bias, 0, sizeof(double) * 6);
  Mass[0] = Mass[7] = p->M;
  Mass[14] = p->I_M;
  Mass[21] = Mass[28] = p->m;
  Mass[35] = p->I_m;
  for (int i = 0; i < MODEL_NC; i++) {
    const double *S = d->S[i], *E = d->E[i], *s = d->s[i], *e = d->e[i], *D = d->D[i];
    const double *JM = d->J_M[i], *Ja = d->J_alpha[i], *Jm = d->J_m[i], *JMm = d->J_Mm[i];
    const double *Jb = d->J_beta[i], *JbM = d->J_betaM[i];
    double L = d->L[i], Ld = d->Ld[i], ad = d->alphad[i];
    double l = d->l[i], ld = d->ld[i], bd = d->betad[i];

    /* macro cable: Ldd = J_M Xdd + cL, alphadd = J_alpha Xdd + cA */
    double cL = -phid2 * dot2(E, S) + ad * ad * L;
    double cA = -(phid2 * (E[1] * S[0] - E[0] * S[1]) + 2.0 * Ld * ad) / L;
    double gS[6] = {0}, gN[6] = {0};
    for (int k = 0; k < 3; k++) {
      gS[k] = 0.5 * rM * L * JM[k];
      gN[k] = rM / 3.0 * L * L * Ja[k];
    }
    double cS = 0.5 * rM * (L * cL - L * L * ad * ad + Ld * Ld);        /* (61), tau apart */
    double cN = rM / 3.0 * (L * L * cA + 3.0 * L * Ld * ad);            /* (62) */
    double wS[3] = {S[0], S[1], cross2(E, S)}, wN[3] = {-S[1], S[0], dot2(E, S)};
    add_force(Mass, bias, 0, wS, gS, cS);
    add_force(Mass, bias, 0, wN, gN, cN);

    /* micro cable: ldd = J_m xdd - J_Mm Xdd + cl, betadd = J_beta xdd - J_betaM Xdd + cb */
    double cl = l * bd * bd - psid2 * dot2(e, s) + phid2 * dot2(D, s);
    double cb = (-2.0 * ld * bd - psid2 * (e[1] * s[0] - e[0] * s[1]) + phid2 * (D[1] * s[0] - D[0] * s[1])) / l;
    /* a_a.s = J_Mm Xdd - phid^2 D.s, a_a.n = l J_betaM Xdd + phid^2 D x s; v_a.s = J_Mm Xd, v_a.n = l J_betaM Xd */
    double vas = JMm[0] * Xd[0] + JMm[1] * Xd[1] + JMm[2] * Xd[2];
    double van = l * (JbM[0] * Xd[0] + JbM[1] * Xd[1] + JbM[2] * Xd[2]);
    double gs[6], gQ[6], gP[6];
    for (int k = 0; k < 3; k++) {
      /* F_bs = tau + rho (l a_a.s + ld v_a.s) + rho/2 (l ldd - l^2 bd^2 + ld^2)   (78), (80) */
      gs[k] = rm * l * JMm[k] - 0.5 * rm * l * JMm[k];
      gs[3 + k] = 0.5 * rm * l * Jm[k];
      /* P_n = rho (l a_a.n + ld v_a.n) (79);  Q = l^2 betadd + 3 l ld bd */
      gP[k] = rm * l * l * JbM[k];
      gP[3 + k] = 0.0;
      gQ[k] = -l * l * JbM[k];
      gQ[3 + k] = l * l * Jb[k];
    }
    double cs = rm * (l * (-phid2 * dot2(D, s)) + ld * vas) + 0.5 * rm * (l * cl - l * l * bd * bd + ld * ld);
    double cP = rm * (l * phid2 * cross2(D, s) + ld * van);
    double cQ = l * l * cb + 3.0 * l * ld * bd;
    /* F_bn = P_n/2 + rho/3 Q (81), F_an = P_n/2 - rho/6 Q... in our sign: F_an = P_n/2 + rho/6 Q - rho/3 Q */
    double gbn[6], gan[6];
    for (int k = 0; k < 6; k++) {
      gbn[k] = 0.5 * gP[k] + rm / 3.0 * gQ[k];
      gan[k] = 0.5 * gP[k] + rm / 6.0 * gQ[k];
    }
    double cbn = 0.5 * cP + rm / 3.0 * cQ, can = 0.5 * cP + rm / 6.0 * cQ;
    double ws[3] = {s[0], s[1], cross2(e, s)}, wn[3] = {-s[1], s[0], dot2(e, s)};
    double wan[3] = {-s[1], s[0], dot2(D, s)};
    add_force(Mass, bias, 3, ws, gs, cs);
    add_force(Mass, bias, 3, wn, gbn, cbn);
    add_force(Mass, bias, 0, wan, gan, can);
  }
}

/* eq (37): J_t = [J_M 0; -J_Mm J_m] */
void model_total_jacobian(const ModelData *d, double J_t[MODEL_NT * MODEL_NQ]) {
  memset(J_t, 0, sizeof(double) * MODEL_NT * MODEL_NQ);
  for (int i = 0; i < MODEL_NC; i++)
    for (int k = 0; k < 3; k++) {
      J_t[6 * i + k] = d->J_M[i][k];
      J_t[6 * (MODEL_NC + i) + k] = -d->J_Mm[i][k];
      J_t[6 * (MODEL_NC + i) + 3 + k] = d->J_m[i][k];
    }
}
