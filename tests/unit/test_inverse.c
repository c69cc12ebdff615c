/* Tests of server/sim/inverse.c, the study on the generic model: the round trip through the
 * residual (against the paper's closed forms, tests/oracle/dynamics.c, as the oracle), the cable wrench
 * and the minimum-norm property of tau_t (null space of J_t^T = W's rows by LAPACK dgesvd), the
 * SVD route, the disturbance sum, and the paper's findings of §5.1 on the paper scenario (the
 * short form read by ssim_def_from_planar, as `mmsim inverse` does). */
#include "model_fixture.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "sim/inverse.h"
#include "sim/short_eval.h"

static double norm(const double *v, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += v[i] * v[i];
  return sqrt(s);
}

/* r / max(1, |F|): the residual relative to the forces in play */
static double rel(const double r[MODEL_NQ], const double F[MODEL_NQ]) {
  return norm(r, MODEL_NQ) / fmax(1.0, norm(F, MODEL_NQ));
}

/* -J_t^T tau, the wrench the cables apply (model.h) */
static void cable_wrench(const double J_t[MODEL_NT * MODEL_NQ], const double tau[MODEL_NT], double W[MODEL_NQ]) {
  for (int a = 0; a < MODEL_NQ; a++) {
    W[a] = 0;
    for (int c = 0; c < MODEL_NT; c++) W[a] -= J_t[MODEL_NQ * c + a] * tau[c];
  }
}

/* the two right singular vectors of J_t^T (6x8) that span its null space, by dgesvd */
static void null_space(const double J_t[MODEL_NT * MODEL_NQ], double Z[2][MODEL_NT]) {
  double A[MODEL_NQ * MODEL_NT], s[MODEL_NQ], U[1], VT[MODEL_NT * MODEL_NT], superb[MODEL_NQ];
  for (int c = 0; c < MODEL_NT; c++)   // column-major J_t^T: element (r, c) = J_t[c][r]
    for (int r = 0; r < MODEL_NQ; r++) A[r + MODEL_NQ * c] = J_t[MODEL_NQ * c + r];
  assert_int_equal(LAPACKE_dgesvd(LAPACK_COL_MAJOR, 'N', 'A', MODEL_NQ, MODEL_NT, A, MODEL_NQ, s, U, 1, VT, MODEL_NT,
                                  superb), 0);
  assert_true(s[MODEL_NQ - 1] > 1e-9 * s[0]);   // full row rank: the null space is 2-D
  for (int z = 0; z < 2; z++)
    for (int c = 0; c < MODEL_NT; c++) Z[z][c] = VT[(MODEL_NQ + z) + MODEL_NT * c];
}

static void assert_min_norm(const double J_t[MODEL_NT * MODEL_NQ], const double tau[MODEL_NT], const double F_t[MODEL_NQ]) {
  double W[MODEL_NQ], Z[2][MODEL_NT], diff[MODEL_NQ];
  cable_wrench(J_t, tau, W);
  for (int a = 0; a < MODEL_NQ; a++) diff[a] = W[a] - F_t[a];
  if (rel(diff, F_t) > 1e-9) fail_msg("-J_t^T tau misses F_t by %.3g relative", rel(diff, F_t));
  null_space(J_t, Z);
  for (int z = 0; z < 2; z++) {
    double dot = 0;
    for (int c = 0; c < MODEL_NT; c++) dot += Z[z][c] * tau[c];
    if (fabs(dot) > 1e-9 * fmax(1.0, norm(tau, MODEL_NT)))
      fail_msg("tau has %.3g N along null vector %d (|tau| = %.3g N)", dot, z, norm(tau, MODEL_NT));
  }
}

/* J_t (8x6) of the paper robot at the pose of d: W's rows x, y, moment z transposed */
static void planar_jacobian(const Robot *r, const SpatialData *d, double J_t[MODEL_NT * MODEL_NQ]) {
  static const int plane[MODEL_NQ] = {0, 1, 5, 6, 7, 11};
  double W[12 * MODEL_NT];
  spatial_wrench_matrix(r, d, W);
  for (int i = 0; i < MODEL_NT; i++)
    for (int a = 0; a < MODEL_NQ; a++) J_t[MODEL_NQ * i + a] = W[MODEL_NT * plane[a] + i];
}

/* the paper scenario in the short form, and its body-named definition (heap) */
static SpatialDef *paper_def(SimDef *p) {
  SpatialDef *def = calloc(1, sizeof *def);
  char err[256];
  *p = sim_default_def();   // the paper scenario, as scenarios/paper.json
  assert_non_null(def);
  if (ssim_def_from_planar(p, def, err, sizeof err)) fail_msg("%s", err);
  return def;
}

static void free_def(SpatialDef *def) {
  for (int i = 0; i < def->n_dist; i++) dist_free(&def->dist[i]);
  free(def);
}

/* the closed-form model of the short form's parameters, with rho = 0 for the rigid one */
static void closed_forms(const SimDef *p, Model *m, Model *rigid) {
  ModelParams q = p->params;
  model_init(m, &q);
  q.rho_M = q.rho_m = 0;
  model_init(rigid, &q);
}

/* every sample of the paper run at 20 Hz: the residual of the closed forms with the computed
 * tensions is zero for the three cases, each against its own model evaluated from scratch; F_t
 * is the closed forms' residual with the actuators off, to 1e-12 */
static void test_round_trip_residual_zero(void **state) {
  (void)state;
  SimDef p;
  SpatialDef *def = paper_def(&p);
  Inverse *inv = malloc(sizeof *inv);
  Model m, rigid;
  char err[256];
  InverseSample s;
  ModelData d;
  double r[MODEL_NQ], worst = 0;
  assert_non_null(inv);
  closed_forms(&p, &m, &rigid);
  assert_int_equal(inverse_init(inv, def, err, sizeof err), 0);
  assert_int_equal(inv->n_rows, MODEL_NQ);
  for (int k = 0; k <= 300; k++) {
    double t = 0.05 * k;
    assert_int_equal(inverse_sample(inv, t, &s), 0);
    memset(&d, 0, sizeof d);
    traj_eval(&p.traj, t, d.q, d.qd, d.qdd);
    model_residual(&m, &d, s.tau, NULL, NULL, r);
    worst = fmax(worst, rel(r, s.F_t));
    model_residual(&rigid, &d, s.tau_rigid, NULL, NULL, r);
    worst = fmax(worst, rel(r, s.F_t_rigid));
    model_residual(&m, &d, s.tau_dist, s.F_ext, s.F_ext + 3, r);
    worst = fmax(worst, rel(r, s.F_t_dist));
    // F_t itself is the residual with the actuators off
    model_residual(&m, &d, NULL, NULL, NULL, r);
    for (int a = 0; a < MODEL_NQ; a++) assert_close(r[a], s.F_t[a], 1e-12);
    model_residual(&rigid, &d, NULL, NULL, NULL, r);
    for (int a = 0; a < MODEL_NQ; a++) assert_close(r[a], s.F_t_rigid[a], 1e-12);
  }
  if (worst > 1e-6) fail_msg("residual %.3g relative (limit 1e-6)", worst);
  free(inv);
  free_def(def);
}

/* -J_t^T tau_t = F_t and tau_t has no component in the null space of J_t^T, along the paper
 * run and at random states with random disturbances; the SVD route gives the same tensions */
static void test_min_norm_tensions(void **state) {
  (void)state;
  SimDef p;
  SpatialDef *def = paper_def(&p);
  Inverse *inv = malloc(sizeof *inv);
  const Robot *rb = &def->robot;
  char err[256];
  InverseSample s;
  uint64_t rng = 11;
  Model m = fixture_model();
  ModelData d;
  SpatialData sd;
  double J_t[MODEL_NT * MODEL_NQ], F_ext[MODEL_NQ], F[12], F_t[MODEL_NQ], tau[MODEL_NT], tau_svd[MODEL_NT];
  double r[MODEL_NQ], res[12];
  static const int plane[MODEL_NQ] = {0, 1, 5, 6, 7, 11};
  assert_non_null(inv);
  assert_int_equal(inverse_init(inv, def, err, sizeof err), 0);
  for (int k = 0; k <= 150; k++) {
    assert_int_equal(inverse_sample(inv, 0.1 * k, &s), 0);
    planar_jacobian(rb, &inv->d, J_t);
    assert_min_norm(J_t, s.tau, s.F_t);
    assert_min_norm(J_t, s.tau_rigid, s.F_t_rigid);
    assert_min_norm(J_t, s.tau_dist, s.F_t_dist);
  }
  for (int k = 0; k < 200; k++) {
    memset(&d, 0, sizeof d);
    fixture_random_state(&rng, &d);
    memset(F, 0, sizeof F);
    for (int a = 0; a < MODEL_NQ; a++) F[plane[a]] = F_ext[a] = test_uniform(&rng, -2000, 2000);
    short_eval_state(d.q, d.qd, d.qdd, &sd);
    spatial_kinematics(rb, &sd);
    spatial_velocity(rb, &sd);
    spatial_residual(rb, &sd, NULL, F, res);
    for (int a = 0; a < MODEL_NQ; a++) F_t[a] = res[plane[a]];
    assert_true(inverse_min_norm(inv, &sd, res, tau) >= 0);
    planar_jacobian(rb, &sd, J_t);
    assert_min_norm(J_t, tau, F_t);
    model_residual(&m, &d, tau, F_ext, F_ext + 3, r);
    if (rel(r, F_t) > 1e-6) fail_msg("state %d: residual %.3g relative", k, rel(r, F_t));
    // the same tensions through the SVD driver
    assert_int_equal(inverse_min_norm_svd(inv, &sd, res, tau_svd), 0);
    for (int c = 0; c < MODEL_NT; c++) assert_close(tau[c], tau_svd[c], 1e-8);
  }
  free(inv);
  free_def(def);
}

/* disturbances add up per body; F_t_dist = F_t - F_ext */
static void test_disturbances_sum_per_platform(void **state) {
  (void)state;
  SimDef p = sim_default_def();
  SpatialDef *def = calloc(1, sizeof *def);
  Inverse *inv = malloc(sizeof *inv);
  char err[256];
  InverseSample s;
  double F_ext[12];
  p.n_dist = 3;
  memset(&p.dist[0], 0, sizeof p.dist[0]);
  p.dist[0].kind = DIST_STEP;
  p.dist[0].target = DIST_MACRO;
  p.dist[0].F[0] = 100;
  p.dist[0].F[2] = -7;
  p.dist[1] = p.dist[0];
  p.dist[1].F[0] = 20;
  p.dist[1].F[1] = 3;
  p.dist[2] = p.dist[0];
  p.dist[2].target = DIST_MICRO;
  p.dist[2].start = 5;
  assert_non_null(def);
  assert_int_equal(ssim_def_from_planar(&p, def, err, sizeof err), 0);
  ssim_disturbances(def, 1.0, F_ext);
  assert_close(F_ext[0], 120, 1e-15);
  assert_close(F_ext[1], 3, 1e-15);
  assert_close(F_ext[5], -14, 1e-15);
  for (int a = 6; a < 12; a++) assert_true(F_ext[a] == 0.0);
  ssim_disturbances(def, 6.0, F_ext);
  assert_close(F_ext[6], 100, 1e-15);
  assert_close(F_ext[11], -7, 1e-15);
  assert_non_null(inv);
  assert_int_equal(inverse_init(inv, def, err, sizeof err), 0);
  assert_int_equal(inverse_sample(inv, 6.0, &s), 0);
  static const int plane[MODEL_NQ] = {0, 1, 5, 6, 7, 11};
  for (int a = 0; a < MODEL_NQ; a++) {
    assert_true(s.F_ext[a] == F_ext[plane[a]]);
    assert_close(s.F_t_dist[a], s.F_t[a] - F_ext[plane[a]], 1e-12);
  }
  // a bad disturbance is named
  def->dist[1].kind = (DistKind)99;
  assert_int_equal(inverse_init(inv, def, err, sizeof err), -1);
  assert_non_null(strstr(err, "disturbances[1]"));
  free(inv);
  free(def);
}

static void test_sample_count(void **state) {
  (void)state;
  assert_int_equal(inverse_n_samples(15, 100), 1501);
  assert_int_equal(inverse_n_samples(15, 1000), 15001);
  assert_int_equal(inverse_n_samples(0.1, 30), 4);
  assert_int_equal(inverse_n_samples(0, 100), 1);
  assert_int_equal(inverse_n_samples(-1, 100), 0);
  assert_int_equal(inverse_n_samples(15, 0), 0);
}

/* The paper's findings (§5.1) on the paper scenario at its output rate. Measured (100 Hz):
 *   macro limb share  x 0.1152, y 0.1140, phi 0.0999    (paper: about 10%; band 5-20%)
 *   micro limb share  x 0.0054, y 0.0070, psi 0.0066    (paper: negligible; band < 2%)
 *   dynamic share with the gust  x 0.147, y 0.159       (paper: about 10%; band 3-25%)
 * The gust has no torque component, so on phi the "total with the gust" is the dynamic torque
 * itself and the share is 1: the finding is about the forces x, y. Packed rows: macro 0..2,
 * micro 3..5; cables A1..A4 are 0..3. */
static void test_paper_findings(void **state) {
  (void)state;
  SimDef p;
  SpatialDef *def = paper_def(&p);
  Inverse *inv = malloc(sizeof *inv);
  InverseSample *samples;
  InverseStudy st;
  char err[256];
  long n = inverse_n_samples(def->duration, def->output_rate);
  double diff_peak = 0, F_peak = 0;
  assert_int_equal(n, 1501);
  samples = calloc((size_t)n, sizeof *samples);
  assert_non_null(inv);
  assert_non_null(samples);
  assert_int_equal(inverse_init(inv, def, err, sizeof err), 0);
  assert_int_equal(inverse_run(inv, def->output_rate, n, samples, &st, NULL), 0);
  assert_int_equal(st.n, n);
  assert_int_equal(st.svd_used, 0);

  for (int j = 0; j < 3; j++) {
    print_message("limb share macro[%d] = %.4f, micro[%d] = %.4f, dynamic share[%d] = %.4f\n", j, st.limb_share[j], j,
                  st.limb_share[3 + j], j, st.dist_share[j]);
    assert_true(st.limb_share[j] >= 0.05 && st.limb_share[j] <= 0.20);
    assert_true(st.limb_share[3 + j] < 0.02);
  }
  for (int j = 0; j < 2; j++) assert_true(st.dist_share[j] >= 0.03 && st.dist_share[j] <= 0.25);
  assert_close(st.dist_share[2], 1.0, 1e-12);

  // the share as the issue defines it, recomputed from the samples: macro x
  for (long k = 0; k < n; k++) {
    diff_peak = fmax(diff_peak, fabs(samples[k].F_t[0] - samples[k].F_t_rigid[0]));
    F_peak = fmax(F_peak, fabs(samples[k].F_t[0]));
  }
  assert_close(st.limb_share[0], diff_peak / F_peak, 1e-15);

  // the rigid macro platform needs exactly M Xdd: 2500 kg * 6 m / (10 s)^2 at the ends
  assert_close(st.F_peak_no_limb[0], 150.0, 1e-9);
  assert_close(st.F_peak_no_limb[3], 30.0, 1e-9);
  // "the actuator forces of the first and third limbs are dominant" (moving in +x, +y)
  assert_true(st.tau_peak[0] > st.tau_peak[1] && st.tau_peak[0] > st.tau_peak[3]);
  assert_true(st.tau_peak[2] > st.tau_peak[1] && st.tau_peak[2] > st.tau_peak[3]);
  // held after 10 s: no force, no tension
  for (int a = 0; a < MODEL_NQ; a++) assert_true(fabs(samples[n - 1].F_t[a]) < 1e-9);
  free(samples);
  free(inv);
  free_def(def);
}

/* the findings do not hinge on the sampling: 1 kHz gives the same shares to 1e-3 */
static void test_findings_stable_in_rate(void **state) {
  (void)state;
  SimDef p;
  SpatialDef *def = paper_def(&p);
  Inverse *inv = malloc(sizeof *inv);
  InverseStudy a, b;
  char err[256];
  assert_non_null(inv);
  assert_int_equal(inverse_init(inv, def, err, sizeof err), 0);
  assert_int_equal(inverse_run(inv, 100, inverse_n_samples(15, 100), NULL, &a, NULL), 0);
  assert_int_equal(inverse_run(inv, 1000, inverse_n_samples(15, 1000), NULL, &b, NULL), 0);
  for (int j = 0; j < 3; j++) {
    assert_close(a.limb_share[j], b.limb_share[j], 1e-3);
    assert_close(a.limb_share[3 + j], b.limb_share[3 + j], 1e-3);
    assert_close(a.dist_share[j], b.dist_share[j], 1e-2);
  }
  free(inv);
  free_def(def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_round_trip_residual_zero),
    cmocka_unit_test(test_min_norm_tensions),
    cmocka_unit_test(test_disturbances_sum_per_platform),
    cmocka_unit_test(test_sample_count),
    cmocka_unit_test(test_paper_findings),
    cmocka_unit_test(test_findings_stable_in_rate),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
