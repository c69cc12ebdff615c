/* Newton–Euler dynamics, eqs (51)–(89): equilibrium, superposition, the mass-matrix route
 * against the direct residual, rigid limit, and momentum balance of the whole machine. */
#include "model_fixture.h"

#include <lapacke.h>
#include <string.h>

static void random_loads(uint64_t *rng, double tau[8], double FD[3], double Fd[3]) {
  for (int i = 0; i < 8; i++) tau[i] = test_uniform(rng, 0, i < 4 ? 5000 : 50);
  for (int k = 0; k < 3; k++) {
    FD[k] = test_uniform(rng, -1000, 1000) * (k == 2 ? 10 : 1);
    Fd[k] = test_uniform(rng, -20, 20);
  }
}

/* a random pose of the workspace with zero velocity and acceleration */
static void random_pose_at_rest(uint64_t *rng, ModelData *d) {
  fixture_random_state(rng, d);
  memset(d->qd, 0, sizeof d->qd);
  memset(d->qdd, 0, sizeof d->qdd);
}

/* At rest, with no load and no tension, nothing moves: r = 0. */
static void rest_without_load_is_equilibrium(void **state) {
  (void)state;
  Model m = fixture_model();
  uint64_t rng = 3;
  for (int trial = 0; trial < 50; trial++) {
    ModelData d = {0};
    random_pose_at_rest(&rng, &d);
    double r[6];
    model_residual(&m, &d, NULL, NULL, NULL, r);
    for (int k = 0; k < 6; k++) assert_true(r[k] == 0.0);
  }
}

/* At rest under an external wrench, the minimum-norm tensions solving J_t^T tau = F_ext
 * (LAPACK dgels) hold the machine still: r = 0. */
static void tensions_balancing_a_load_hold_it_still(void **state) {
  (void)state;
  Model m = fixture_model();
  uint64_t rng = 9;
  for (int trial = 0; trial < 50; trial++) {
    ModelData d = {0};
    random_pose_at_rest(&rng, &d);
    double tau[8], FD[3], Fd[3];
    random_loads(&rng, tau, FD, Fd);
    model_kinematics(&m, &d);
    model_velocity(&m, &d);
    double J[48], A[6 * 8], b[8] = {FD[0], FD[1], FD[2], Fd[0], Fd[1], Fd[2], 0, 0};
    model_total_jacobian(&d, J);
    for (int r = 0; r < 6; r++)
      for (int c = 0; c < 8; c++) A[8 * r + c] = J[6 * c + r];   /* A = J_t^T, row-major 6x8 */
    assert_int_equal(LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', 6, 8, 1, A, 8, b, 1), 0);
    double r[6];
    model_residual(&m, &d, b, FD, Fd, r);
    for (int k = 0; k < 6; k++) if (!(fabs(r[k]) < 1e-9 * 5000)) fail_msg("r[%d] = %g", k, r[k]);
  }
}

/* (89) is linear in qdd and tau: r(q1 + q2, t1 + t2) = r(q1, t1) + r(q2, t2) - r(0, 0). */
static void residual_superposes_in_accelerations_and_tensions(void **state) {
  (void)state;
  Model m = fixture_model();
  uint64_t rng = 21;
  for (int trial = 0; trial < 100; trial++) {
    ModelData d = {0}, d2;
    fixture_random_state(&rng, &d);
    double t1[8], t2[8], t12[8], FD[3], Fd[3], qdd2[6];
    random_loads(&rng, t1, FD, Fd);
    random_loads(&rng, t2, FD, Fd);
    for (int k = 0; k < 6; k++) qdd2[k] = test_uniform(&rng, -1, 1);
    for (int i = 0; i < 8; i++) t12[i] = t1[i] + t2[i];
    double r1[6], r2[6], r0[6], r12[6];
    d2 = d;
    model_residual(&m, &d2, t1, FD, Fd, r1);
    memcpy(d2.qdd, qdd2, sizeof qdd2);
    model_residual(&m, &d2, t2, FD, Fd, r2);
    memset(d2.qdd, 0, sizeof d2.qdd);
    model_residual(&m, &d2, NULL, FD, Fd, r0);
    for (int k = 0; k < 6; k++) d2.qdd[k] = d.qdd[k] + qdd2[k];
    model_residual(&m, &d2, t12, FD, Fd, r12);
    for (int k = 0; k < 6; k++) assert_close(r12[k], r1[k] + r2[k] - r0[k], 1e-9);
  }
}

/* Two routes to (89): the direct residual and Mass qdd + bias + J_t^T tau - F. */
static void mass_matrix_route_equals_direct_residual(void **state) {
  (void)state;
  Model m = fixture_model();
  uint64_t rng = 33;
  for (int trial = 0; trial < 200; trial++) {
    ModelData d = {0};
    fixture_random_state(&rng, &d);
    double tau[8], FD[3], Fd[3], r[6];
    random_loads(&rng, tau, FD, Fd);
    model_residual(&m, &d, tau, FD, Fd, r);
    double Mass[36], bias[6], J[48];
    model_mass_bias(&m, &d, Mass, bias);
    model_total_jacobian(&d, J);
    for (int row = 0; row < 6; row++) {
      double v = bias[row] - (row < 3 ? FD[row] : Fd[row - 3]);
      for (int c = 0; c < 6; c++) v += Mass[6 * row + c] * d.qdd[c];
      for (int c = 0; c < 8; c++) v += J[6 * c + row] * tau[c];
      assert_close(v, r[row], 1e-10);
    }
  }
}

/* With massless cables the platforms are rigid bodies pulled by the tensions:
 * M a_G = F_D - sum tau_A S + sum tau_a s, m a_g = F_d - sum tau_a s. */
static void massless_cables_leave_rigid_platforms(void **state) {
  (void)state;
  ModelParams p = model_default_params();
  p.rho_M = p.rho_m = 0;
  Model m;
  model_init(&m, &p);
  uint64_t rng = 44;
  for (int trial = 0; trial < 50; trial++) {
    ModelData d = {0};
    fixture_random_state(&rng, &d);
    double tau[8], FD[3], Fd[3], r[6];
    random_loads(&rng, tau, FD, Fd);
    model_residual(&m, &d, tau, FD, Fd, r);
    double fM[3] = {FD[0], FD[1], FD[2]}, fm[3] = {Fd[0], Fd[1], Fd[2]};
    for (int i = 0; i < 4; i++) {
      const double *S = d.S[i], *s = d.s[i];
      fM[0] -= tau[i] * S[0];
      fM[1] -= tau[i] * S[1];
      fM[2] -= d.E[i][0] * tau[i] * S[1] - d.E[i][1] * tau[i] * S[0];
      fM[0] += tau[4 + i] * s[0];
      fM[1] += tau[4 + i] * s[1];
      fM[2] += d.D[i][0] * tau[4 + i] * s[1] - d.D[i][1] * tau[4 + i] * s[0];
      fm[0] -= tau[4 + i] * s[0];
      fm[1] -= tau[4 + i] * s[1];
      fm[2] -= d.e[i][0] * tau[4 + i] * s[1] - d.e[i][1] * tau[4 + i] * s[0];
    }
    double want[6] = {p.M * d.qdd[0] - fM[0], p.M * d.qdd[1] - fM[1], p.I_M * d.qdd[2] - fM[2],
                      p.m * d.qdd[3] - fm[0], p.m * d.qdd[4] - fm[1], p.I_m * d.qdd[5] - fm[2]};
    for (int k = 0; k < 6; k++) assert_close(r[k], want[k], 1e-12);
  }
}

/* linear and angular momentum (about O) of platforms and cables, under laws (53)–(54), (71)–(72) */
static void momentum(const Model *m, ModelData *d, double P[2], double *H) {
  model_kinematics(m, d);
  model_velocity(m, d);
  model_acceleration(m, d);
  const ModelParams *p = &m->p;
  const double *q = d->q, *qd = d->qd;
  P[0] = p->M * qd[0] + p->m * qd[3];
  P[1] = p->M * qd[1] + p->m * qd[4];
  *H = p->M * (q[0] * qd[1] - q[1] * qd[0]) + p->I_M * qd[2] + p->m * (q[3] * qd[4] - q[4] * qd[3]) + p->I_m * qd[5];
  for (int i = 0; i < 4; i++) {
    double mC = p->rho_M * d->L[i], mc = p->rho_m * d->l[i];
    P[0] += mC * d->vC[i][0] + mc * d->vc[i][0];
    P[1] += mC * d->vC[i][1] + mc * d->vc[i][1];
    *H += mC * (m->A[i][0] * d->vC[i][1] - m->A[i][1] * d->vC[i][0]) + p->rho_M / 3 * pow(d->L[i], 3) * d->alphad[i];
    double c[2] = {d->a[i][0] + 0.5 * d->l[i] * d->s[i][0], d->a[i][1] + 0.5 * d->l[i] * d->s[i][1]};
    *H += mc * (c[0] * d->vc[i][1] - c[1] * d->vc[i][0]) + p->rho_m / 12 * pow(d->l[i], 3) * d->betad[i];
  }
}

/* Summed over both platforms, the residual is what Newton's laws leave over for the whole
 * machine: (r_M + r_m) = dP/dt - F_ext and its moment about O = dH/dt - T_ext, where the only
 * outside forces are the disturbances and the ground's pull on each macro cable at A_i. This
 * checks the third-law bookkeeping of the micro-to-macro coupling in (86)–(88). */
static void whole_machine_obeys_momentum_balance(void **state) {
  (void)state;
  ModelParams p = model_default_params();
  p.rho_M *= 100;   /* make the cable terms carry weight in the balance */
  p.rho_m *= 100;
  Model m;
  model_init(&m, &p);
  uint64_t rng = 55;
  for (int trial = 0; trial < 50; trial++) {
    ModelData d = {0};
    fixture_random_state(&rng, &d);
    double tau[8], FD[3], Fd[3], r[6];
    random_loads(&rng, tau, FD, Fd);
    model_residual(&m, &d, tau, FD, Fd, r);
    double Fext[2] = {FD[0] + Fd[0], FD[1] + Fd[1]};
    double Text = FD[2] + Fd[2] + (d.q[0] * FD[1] - d.q[1] * FD[0]) + (d.q[3] * Fd[1] - d.q[4] * Fd[0]);
    for (int i = 0; i < 4; i++) {
      double f[2] = {-tau[i] * d.S[i][0] - d.F_AN[i] * d.S[i][1], -tau[i] * d.S[i][1] + d.F_AN[i] * d.S[i][0]};
      Fext[0] += f[0];
      Fext[1] += f[1];
      Text += m.A[i][0] * f[1] - m.A[i][1] * f[0];
    }
    /* dP/dt, dH/dt along (q, qd, qdd) by central differences */
    const double h = 1e-5;
    ModelData dp = d, dm = d;
    for (int k = 0; k < 6; k++) {
      dp.q[k] = d.q[k] + h * d.qd[k] + 0.5 * h * h * d.qdd[k];
      dp.qd[k] = d.qd[k] + h * d.qdd[k];
      dm.q[k] = d.q[k] - h * d.qd[k] + 0.5 * h * h * d.qdd[k];
      dm.qd[k] = d.qd[k] - h * d.qdd[k];
    }
    double Pp[2], Pm[2], Hp, Hm;
    momentum(&m, &dp, Pp, &Hp);
    momentum(&m, &dm, Pm, &Hm);
    double rF[2] = {r[0] + r[3], r[1] + r[4]};
    double rT = r[2] + r[5] + (d.q[0] * r[1] - d.q[1] * r[0]) + (d.q[3] * r[4] - d.q[4] * r[3]);
    for (int k = 0; k < 2; k++) assert_close(rF[k], (Pp[k] - Pm[k]) / (2 * h) - Fext[k], 1e-6);
    assert_close(rT / 100, ((Hp - Hm) / (2 * h) - Text) / 100, 1e-6);
  }
}

/* (65)–(67) are (86)–(88) without the micro stage. */
static void macro_alone_is_full_model_without_micro_terms(void **state) {
  (void)state;
  ModelParams p = model_default_params();
  p.rho_m = 0;
  Model m;
  model_init(&m, &p);
  uint64_t rng = 66;
  for (int trial = 0; trial < 50; trial++) {
    ModelData d = {0};
    fixture_random_state(&rng, &d);
    double tau[8], FD[3], Fd[3], r[6], rM[3];
    random_loads(&rng, tau, FD, Fd);
    for (int i = 4; i < 8; i++) tau[i] = 0;
    model_residual(&m, &d, tau, FD, Fd, r);
    model_residual_macro(&m, &d, tau, FD, rM);
    for (int k = 0; k < 3; k++) assert_close(rM[k], r[k], 1e-12);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(rest_without_load_is_equilibrium),
    cmocka_unit_test(tensions_balancing_a_load_hold_it_still),
    cmocka_unit_test(residual_superposes_in_accelerations_and_tensions),
    cmocka_unit_test(mass_matrix_route_equals_direct_residual),
    cmocka_unit_test(massless_cables_leave_rigid_platforms),
    cmocka_unit_test(whole_machine_obeys_momentum_balance),
    cmocka_unit_test(macro_alone_is_full_model_without_micro_terms),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
