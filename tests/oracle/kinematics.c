/* Position, velocity and acceleration analysis of the 2x4RPR (paper §3, eqs 1–50).
 * Trig is limited to one sin/cos pair per platform: attachment vectors are rotated. */
#include "oracle/planar.h"

#include <math.h>

static inline double cross2(const double u[2], const double w[2]) { return u[0] * w[1] - u[1] * w[0]; }
static inline double dot2(const double u[2], const double w[2]) { return u[0] * w[0] + u[1] * w[1]; }

/* eqs (1)–(14), (17)–(18), (29)–(30); (30) as printed uses R_a for both terms: d_i = a_i - B_i */
void model_kinematics(const Model *m, ModelData *d) {
  const double *q = d->q;
  double cM = cos(q[2]), sM = sin(q[2]), cm = cos(q[5]), sm = sin(q[5]);
  for (int i = 0; i < MODEL_NC; i++) {
    const double *E0 = m->E0[i], *D0 = m->D0[i], *e0 = m->e0[i];
    d->E[i][0] = cM * E0[0] - sM * E0[1];
    d->E[i][1] = sM * E0[0] + cM * E0[1];
    d->D[i][0] = cM * D0[0] - sM * D0[1];
    d->D[i][1] = sM * D0[0] + cM * D0[1];
    d->d[i][0] = d->D[i][0] - d->E[i][0];
    d->d[i][1] = d->D[i][1] - d->E[i][1];
    d->e[i][0] = cm * e0[0] - sm * e0[1];
    d->e[i][1] = sm * e0[0] + cm * e0[1];
    d->B[i][0] = q[0] + d->E[i][0];
    d->B[i][1] = q[1] + d->E[i][1];
    d->a[i][0] = q[0] + d->D[i][0];
    d->a[i][1] = q[1] + d->D[i][1];
    d->b[i][0] = q[3] + d->e[i][0];
    d->b[i][1] = q[4] + d->e[i][1];
    double Lx = d->B[i][0] - m->A[i][0], Ly = d->B[i][1] - m->A[i][1];
    d->L[i] = sqrt(Lx * Lx + Ly * Ly);
    d->S[i][0] = Lx / d->L[i];
    d->S[i][1] = Ly / d->L[i];
    double lx = d->b[i][0] - d->a[i][0], ly = d->b[i][1] - d->a[i][1];
    d->l[i] = sqrt(lx * lx + ly * ly);
    d->s[i][0] = lx / d->l[i];
    d->s[i][1] = ly / d->l[i];
  }
}

/* eqs (9), (14) */
void model_limb_angles(const ModelData *d, double alpha[MODEL_NC], double beta[MODEL_NC]) {
  for (int i = 0; i < MODEL_NC; i++) {
    if (alpha) alpha[i] = atan2(d->S[i][1], d->S[i][0]);
    if (beta) beta[i] = atan2(d->s[i][1], d->s[i][0]);
  }
}

/* eqs (20)–(25), (32)–(35), (39); (16) as printed has alphad*Ld where alphad*L belongs */
void model_velocity(const Model *m, ModelData *d) {
  (void)m;
  const double *Xd = d->qd, *xd = d->qd + 3;
  for (int i = 0; i < MODEL_NC; i++) {
    const double *S = d->S[i], *E = d->E[i], *s = d->s[i], *e = d->e[i], *D = d->D[i];
    double L = d->L[i], l = d->l[i];
    double *JM = d->J_M[i], *Ja = d->J_alpha[i], *Jm = d->J_m[i], *JMm = d->J_Mm[i];
    double *Jb = d->J_beta[i], *JbM = d->J_betaM[i];
    JM[0] = S[0]; JM[1] = S[1]; JM[2] = cross2(E, S);
    Ja[0] = -S[1] / L; Ja[1] = S[0] / L; Ja[2] = dot2(E, S) / L;
    Jm[0] = s[0]; Jm[1] = s[1]; Jm[2] = cross2(e, s);
    JMm[0] = s[0]; JMm[1] = s[1]; JMm[2] = cross2(D, s);
    Jb[0] = -s[1] / l; Jb[1] = s[0] / l; Jb[2] = dot2(e, s) / l;
    JbM[0] = -s[1] / l; JbM[1] = s[0] / l; JbM[2] = dot2(D, s) / l;
    d->Ld[i] = JM[0] * Xd[0] + JM[1] * Xd[1] + JM[2] * Xd[2];
    d->alphad[i] = Ja[0] * Xd[0] + Ja[1] * Xd[1] + Ja[2] * Xd[2];
    d->ld[i] = Jm[0] * xd[0] + Jm[1] * xd[1] + Jm[2] * xd[2] - (JMm[0] * Xd[0] + JMm[1] * Xd[1] + JMm[2] * Xd[2]);
    d->betad[i] = Jb[0] * xd[0] + Jb[1] * xd[1] + Jb[2] * xd[2] - (JbM[0] * Xd[0] + JbM[1] * Xd[1] + JbM[2] * Xd[2]);
  }
}

/* eqs (41), (43)–(45), (47)–(50) */
void model_acceleration(const Model *m, ModelData *d) {
  (void)m;
  const double *Xd = d->qd, *xd = d->qd + 3, *Xdd = d->qdd, *xdd = d->qdd + 3;
  double phid2 = Xd[2] * Xd[2], psid2 = xd[2] * xd[2];
  for (int i = 0; i < MODEL_NC; i++) {
    const double *S = d->S[i], *E = d->E[i], *s = d->s[i], *e = d->e[i], *D = d->D[i];
    double L = d->L[i], l = d->l[i], Ld = d->Ld[i], ad = d->alphad[i], ld = d->ld[i], bd = d->betad[i];
    const double *JM = d->J_M[i], *Ja = d->J_alpha[i], *Jm = d->J_m[i], *JMm = d->J_Mm[i];
    const double *Jb = d->J_beta[i], *JbM = d->J_betaM[i];
    double N[2] = {-S[1], S[0]}, n[2] = {-s[1], s[0]};

    /* (41), (43) */
    d->Ldd[i] = JM[0] * Xdd[0] + JM[1] * Xdd[1] + JM[2] * Xdd[2] - phid2 * dot2(E, S) + ad * ad * L;
    d->alphadd[i] = Ja[0] * Xdd[0] + Ja[1] * Xdd[1] + Ja[2] * Xdd[2]
                    - (phid2 * (E[1] * S[0] - E[0] * S[1]) + 2.0 * Ld * ad) / L;
    /* (47), (48) */
    d->ldd[i] = l * bd * bd + Jm[0] * xdd[0] + Jm[1] * xdd[1] + Jm[2] * xdd[2] - psid2 * dot2(e, s)
                - (JMm[0] * Xdd[0] + JMm[1] * Xdd[1] + JMm[2] * Xdd[2]) + phid2 * dot2(D, s);
    d->betadd[i] = Jb[0] * xdd[0] + Jb[1] * xdd[1] + Jb[2] * xdd[2]
                   - (JbM[0] * Xdd[0] + JbM[1] * Xdd[1] + JbM[2] * Xdd[2])
                   + (-2.0 * ld * bd - psid2 * (e[1] * s[0] - e[0] * s[1]) + phid2 * (D[1] * s[0] - D[0] * s[1])) / l;

    /* (44), (45): macro cable centre of mass, midway along A_i B_i */
    double Ldd = d->Ldd[i], add = d->alphadd[i];
    for (int k = 0; k < 2; k++) {
      d->vC[i][k] = 0.5 * (Ld * S[k] + ad * L * N[k]);
      d->aC[i][k] = 0.5 * ((Ldd - ad * ad * L) * S[k] + (add * L + 2.0 * Ld * ad) * N[k]);
    }
    /* (49), (50): micro cable centre of mass, a_i moves with the macro platform */
    double ldd = d->ldd[i], bdd = d->betadd[i];
    double va[2] = {Xd[0] - Xd[2] * D[1], Xd[1] + Xd[2] * D[0]};
    double aa[2] = {Xdd[0] - Xdd[2] * D[1] - phid2 * D[0], Xdd[1] + Xdd[2] * D[0] - phid2 * D[1]};
    for (int k = 0; k < 2; k++) {
      d->vc[i][k] = va[k] + 0.5 * (ld * s[k] + l * bd * n[k]);
      d->ac[i][k] = aa[k] + 0.5 * ((ldd - l * bd * bd) * s[k] + (2.0 * ld * bd + l * bdd) * n[k]);
    }
  }
}
