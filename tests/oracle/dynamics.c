/* Newton–Euler dynamics with varying-mass cables (paper §4, eqs 51–89): limb forces from the
 * stated laws (53)–(54), (71)–(72), then the platform equations. Signs: docs/model.md. */
#include "oracle/planar.h"

#include <math.h>
#include <stddef.h>

static inline double cross2(const double u[2], const double w[2]) { return u[0] * w[1] - u[1] * w[0]; }
static inline double dot2(const double u[2], const double w[2]) { return u[0] * w[0] + u[1] * w[1]; }

/* eqs (51)–(62), (69)–(82), with the actuator force as cable tension. The platform pulls each
 * cable at its end with F_S S + F_N N; the winch pulls it back with -tau S.
 * (53) along S: F_BS - tau = m a_C.S + mdot v_C.S    -> (57) and (61) with the sign of rho fixed
 * (54) about A:  F_BN L = I_A alphadd + Idot_A alphad -> (59) = (62)
 * (53) along N: F_AN + F_BN = m a_C.N + mdot v_C.N   -> F_AN = rho/6 (...), (60) up to sign
 * (71), (72) likewise for the micro cable (moments about its centre c_i) -> (75)–(82) */
void model_limb_forces(const Model *m, ModelData *d, const double tau[MODEL_NT]) {
  double rM = m->p.rho_M, rm = m->p.rho_m;
  for (int i = 0; i < MODEL_NC; i++) {
    double L = d->L[i], Ld = d->Ld[i], ad = d->alphad[i], add = d->alphadd[i];
    const double *S = d->S[i];
    double N[2] = {-S[1], S[0]};
    double mass = rM * L, massd = rM * Ld;
    double tA = tau ? tau[i] : 0.0;
    d->F_BS[i] = tA + mass * dot2(d->aC[i], S) + massd * dot2(d->vC[i], S);
    d->F_BN[i] = rM / 3.0 * (L * L * add + 3.0 * L * Ld * ad);
    d->F_AN[i] = mass * dot2(d->aC[i], N) + massd * dot2(d->vC[i], N) - d->F_BN[i];

    double l = d->l[i], ld = d->ld[i], bd = d->betad[i], bdd = d->betadd[i];
    const double *s = d->s[i];
    double n[2] = {-s[1], s[0]};
    double ma = rm * l, mad = rm * ld;
    double ta = tau ? tau[MODEL_NC + i] : 0.0;
    d->F_bs[i] = ta + ma * dot2(d->ac[i], s) + mad * dot2(d->vc[i], s);
    /* normal balance (73) and moment about c_i (74): F_bn + F_an = N_tot, F_bn - F_an = rho/6 Q */
    double Ntot = ma * dot2(d->ac[i], n) + mad * dot2(d->vc[i], n);
    double Q6 = rm / 6.0 * (l * l * bdd + 3.0 * l * ld * bd);
    d->F_bn[i] = 0.5 * (Ntot + Q6);
    d->F_an[i] = 0.5 * (Ntot - Q6);
  }
}

/* eq (89): all stages */
void model_residual(const Model *m, ModelData *d, const double tau[MODEL_NT],
                    const double F_D[3], const double F_d[3], double r[MODEL_NQ]) {
  model_kinematics(m, d);
  model_velocity(m, d);
  model_dynamics(m, d, tau, F_D, F_d, r);
}

/* eqs (65)–(67): the macro platform under its own cables and F_D (limb forces computed) */
static void macro_rows(const Model *m, const ModelData *d, const double F_D[3], double r[3]) {
  const ModelParams *p = &m->p;
  r[0] = p->M * d->qdd[0] - (F_D ? F_D[0] : 0.0);
  r[1] = p->M * d->qdd[1] - (F_D ? F_D[1] : 0.0);
  r[2] = p->I_M * d->qdd[2] - (F_D ? F_D[2] : 0.0);
  for (int i = 0; i < MODEL_NC; i++) {
    /* force of macro cable i on the macro platform: -(F_BS S + F_BN N), at B_i */
    const double *S = d->S[i];
    double fM[2] = {d->F_BS[i] * S[0] - d->F_BN[i] * S[1], d->F_BS[i] * S[1] + d->F_BN[i] * S[0]};
    r[0] += fM[0];
    r[1] += fM[1];
    r[2] += cross2(d->E[i], fM);
  }
}

/* eqs (83)–(88) in the residual form of (89) */
void model_dynamics(const Model *m, ModelData *d, const double tau[MODEL_NT],
                    const double F_D[3], const double F_d[3], double r[MODEL_NQ]) {
  model_acceleration(m, d);
  model_limb_forces(m, d, tau);
  const ModelParams *p = &m->p;
  macro_rows(m, d, F_D, r);
  r[3] = p->m * d->qdd[3] - (F_d ? F_d[0] : 0.0);
  r[4] = p->m * d->qdd[4] - (F_d ? F_d[1] : 0.0);
  r[5] = p->I_m * d->qdd[5] - (F_d ? F_d[2] : 0.0);
  for (int i = 0; i < MODEL_NC; i++) {
    /* force of micro cable i on the micro platform: -(F_bs s + F_bn n), at b_i */
    const double *s = d->s[i];
    double fm[2] = {d->F_bs[i] * s[0] - d->F_bn[i] * s[1], d->F_bs[i] * s[1] + d->F_bn[i] * s[0]};
    r[3] += fm[0];
    r[4] += fm[1];
    r[5] += cross2(d->e[i], fm);
    /* on the macro platform at a_i: the winch feels +tau_a s, the pivot -F_an n (86)–(88) */
    double ta = tau ? tau[MODEL_NC + i] : 0.0;
    double fa[2] = {ta * s[0] + d->F_an[i] * s[1], ta * s[1] - d->F_an[i] * s[0]};
    r[0] -= fa[0];
    r[1] -= fa[1];
    r[2] -= cross2(d->D[i], fa);
  }
}

/* eqs (65)–(67): the macro manipulator with no micro stage */
void model_residual_macro(const Model *m, ModelData *d, const double tau_A[MODEL_NC],
                          const double F_D[3], double r[3]) {
  double tau[MODEL_NT] = {0};
  for (int i = 0; i < MODEL_NC; i++) tau[i] = tau_A ? tau_A[i] : 0.0;
  model_kinematics(m, d);
  model_velocity(m, d);
  model_acceleration(m, d);
  model_limb_forces(m, d, tau);
  macro_rows(m, d, F_D, r);
}
