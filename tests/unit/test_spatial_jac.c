/* IDA's Jacobian (server/sim/spatial_jac.c): with catenary cables (issue 21), at random states of
 * the LAR on catenary tethers it equals central differences of the residual with every catenary
 * solved; the run with it equals the run with IDA's own difference quotients within the
 * integration's tolerance and is deterministic. On the rigid LAR (issue 20, speed) the same,
 * with one quaternion column per body from the other three and no residual. */
#include "testutil.h"

#include "codec/codec.h"
#include "sim/spatial_sim.h"

#define NY_MAX (13 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES)

static SpatialSim *lar(const char *file, SpatialDef *def) {
  char err[512] = "";
  if (codec_load_spatial_scenario_file(file, def, err, sizeof err)) fail_msg("%s", err);
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  return s;
}

/* the column of dF/dy + cj dF/dy' for state j by central differences of the residual, step e */
static void central_column(SpatialSim *s, double t, const double *y, const double *yp, double cj, int n, int j,
                           double e, double *col) {
  double yl[NY_MAX], ypl[NY_MAX], rp[NY_MAX], rm[NY_MAX];
  memcpy(yl, y, sizeof(double) * (size_t)n);
  memcpy(ypl, yp, sizeof(double) * (size_t)n);
  yl[j] = y[j] + e;
  ypl[j] = yp[j] + cj * e;
  assert_int_equal(ssim_residual(s, t, yl, ypl, rp), 0);
  yl[j] = y[j] - e;
  ypl[j] = yp[j] - cj * e;
  assert_int_equal(ssim_residual(s, t, yl, ypl, rm), 0);
  for (int i = 0; i < n; i++) col[i] = (rp[i] - rm[i]) / (2.0 * e);
}

/* At the state of the run at 2 s and three random states around it (0.3 m, 2e-3 in q, so that
 * the controller saturates and some tethers go slack), per column the largest error over the
 * rows against the column's largest entry. The structured Jacobian takes IDA's forward increments
 * (about 1e-8 |y| + 1e-6: a truncation near 1e-6 of the column where the short CPM cables are
 * most curved), the reference central steps of 1e-6 |y| (truncation ~1e-9; the catenary solves
 * close to 1e-12 of the 1 km chords, a noise ~1e-8 of the column). So 1e-4 leaves a margin of
 * about 28 over the 3.6e-6 measured (1.7e-5 when the slack tethers were solved in each column),
 * and it fails on a wrong catenary term: the fixed-L0 law for the tethers that are slack at the
 * random states (the first version) is off by 6.6e-4. */
static void jacobian_vs_central(const char *file, double bound) {
  static SpatialDef def;
  SpatialSim *s = lar(file, &def);
  assert_int_equal(ssim_advance(s, 2.0), 0);   /* in the gust, moving */
  double y0[NY_MAX], yp0[NY_MAX], ewt[NY_MAX], J[NY_MAX * NY_MAX], col[NY_MAX];
  int n = ssim_state(s, y0, yp0);
  assert_int_equal(n, 26);
  uint64_t rng = 21;
  double worst = 0.0, worst_q = 0.0;
  for (int k = 0; k < 4; k++) {
    double y[NY_MAX], yp[NY_MAX], t = 2.0 + 0.1 * k, h = test_uniform(&rng, 1e-3, 5e-2), cj = 1.0 / h;
    for (int i = 0; i < n; i++) {
      int c = i % 13;
      double span = k == 0 ? 0.0 : c < 3 ? 0.3 : c < 7 ? 2e-3 : c < 10 ? 0.05 : 5e-3;   /* m, -, m/s, rad/s */
      y[i] = y0[i] + test_uniform(&rng, -span, span);
      yp[i] = yp0[i] + test_uniform(&rng, -span, span);
      ewt[i] = 1.0 / (def.rtol * fabs(y[i]) + def.atol);
    }
    assert_int_equal(ssim_jacobian(s, t, y, yp, cj, h, ewt, J), 0);
    for (int j = 0; j < n; j++) {
      central_column(s, t, y, yp, cj, n, j, 1e-6 * fmax(fabs(y[j]), 1e-2), col);
      double big = 0.0, err = 0.0;
      for (int i = 0; i < n; i++) big = fmax(big, fabs(col[i]));
      for (int i = 0; i < n; i++) err = fmax(err, fabs(J[(size_t)j * (size_t)n + (size_t)i] - col[i]));
      worst = fmax(worst, err / big);
      /* the rigid robot's quaternion column that follows from the others: its largest |q_c| */
      const double *q = y + 13 * (j / 13) + 3;
      int c = j % 13 - 3, m = 0;
      for (int l = 1; l < 4; l++)
        if (fabs(q[l]) > fabs(q[m])) m = l;
      if (c == m) worst_q = fmax(worst_q, err / big);
    }
  }
  print_message("%s: largest column error %.3g of the column (%.3g in the largest quaternion columns)\n", file, worst,
                worst_q);
  assert_true(worst < bound);
  assert_true(worst_q < bound);
  ssim_destroy(s);
}

static void structured_jacobian_is_the_difference_quotient(void **state) {
  (void)state;
  jacobian_vs_central("scenarios/lar-catenary.json", 1e-4);
}

/* the rigid LAR: IDA's forward columns (truncation ~1e-6 of a column, as above) and the
 * quaternion columns from the others */
static void rigid_jacobian_is_the_difference_quotient(void **state) {
  (void)state;
  jacobian_vs_central("scenarios/lar-spatial.json", 1e-4);
}

/* 15 s of the LAR on catenaries sampled at 10 Hz: poses, tensions and the catenaries' tensions at
 * B of every sample */
typedef struct Run {
  double p[151][ROBOT_MAX_BODIES][3], tau[151][ROBOT_MAX_CABLES], T_B[151][ROBOT_MAX_CABLES];
  SimStats st;
  long solves;
} Run;

static void run_lar(int structured, Run *out) {
  static SpatialDef def;
  SpatialSim *s = lar("scenarios/lar-catenary.json", &def);
  assert_int_equal(ssim_use_jacobian(s, structured), 0);
  for (int k = 0; k <= 150; k++) {
    assert_int_equal(ssim_advance(s, 0.1 * k), 0);
    const SpatialFrame *f = ssim_frame(s);
    memcpy(out->p[k], f->p, sizeof out->p[k]);
    memcpy(out->tau[k], f->tau, sizeof out->tau[k]);
    for (int i = 0; i < def.robot.n_cables; i++) out->T_B[k][i] = f->cat[i].T_B;
  }
  out->st = ssim_frame(s)->stats;
  out->solves = ssim_frame(s)->cat_solves;
  ssim_destroy(s);
}

/* the run with the structured Jacobian is the run with IDA's own within what the tolerances
 * (rtol 1e-8, atol 1e-6) leave to the Newton iterations' matrix: a position within 1e-6 m, a
 * tension within 1e-5 of the largest (measured: 6e-13 m, 1.3e-8 N of 5 kN); it solves the
 * catenaries once per Jacobian, not once per column, and it is deterministic */
static void run_with_it_is_the_run_without_it(void **state) {
  (void)state;
  static Run a, b, c;
  run_lar(1, &a);
  run_lar(0, &b);
  run_lar(1, &c);
  double dp = 0.0, dt = 0.0, tmax = 0.0;
  for (int k = 0; k <= 150; k++)
    for (int i = 0; i < ROBOT_MAX_CABLES; i++) {
      if (i < ROBOT_MAX_BODIES)
        for (int m = 0; m < 3; m++) dp = fmax(dp, fabs(a.p[k][i][m] - b.p[k][i][m]));
      dt = fmax(dt, fmax(fabs(a.tau[k][i] - b.tau[k][i]), fabs(a.T_B[k][i] - b.T_B[k][i])));
      tmax = fmax(tmax, fabs(b.tau[k][i]));
    }
  print_message("structured vs IDA's Jacobian: %.3g m, %.3g N of %.4g N; catenary solves %ld vs %ld; steps %ld vs %ld, "
                "Jacobians %ld vs %ld\n", dp, dt, tmax, a.solves, b.solves, a.st.steps, b.st.steps,
                a.st.jacobian_evals, b.st.jacobian_evals);
  assert_true(dp < 1e-6);
  assert_true(dt < 1e-5 * tmax);
  assert_true(dp > 0.0 || dt > 0.0);   /* two paths, not one */
  /* IDA's columns solve every catenary, 26 per Jacobian; the structured one solves once */
  assert_true(a.solves < b.solves);
  if (a.st.steps == b.st.steps && a.st.residual_evals == b.st.residual_evals && a.st.jacobian_evals == b.st.jacobian_evals)
    assert_int_equal(b.solves - a.solves, 25 * a.st.jacobian_evals);
  assert_memory_equal(a.p, c.p, sizeof a.p);
  assert_memory_equal(a.tau, c.tau, sizeof a.tau);
  assert_memory_equal(a.T_B, c.T_B, sizeof a.T_B);
  assert_true(a.solves == c.solves && a.st.steps == c.st.steps && a.st.residual_evals == c.st.residual_evals);
}

/* the rigid LAR, 15 s sampled at 10 Hz, with the rigid Jacobian and with IDA's own: the same
 * run within the integration's round-off (the Newton iterations' matrix differs by a truncation
 * of ~1e-6 in the quaternion and velocity columns; measured 1.1e-13 m, 1.5e-9 N), the same steps,
 * and one model evaluation per Jacobian instead of IDA's 26 when the steps agree (per body the six
 * velocity, three position and three quaternion columns exact, the fourth quaternion column from
 * the other three; the one evaluation is the pose columns' base without the clip: no tension of
 * this run is clipped at a Jacobian); deterministic */
static void rigid_run_with_it_is_the_run_without_it(void **state) {
  (void)state;
  static Run a, b, c;
  long evals[3];
  Run *runs[3] = {&a, &b, &c};
  int structured[3] = {1, 0, 1};
  for (int r = 0; r < 3; r++) {
    static SpatialDef def;
    SpatialSim *s = lar("scenarios/lar-spatial.json", &def);
    assert_int_equal(ssim_use_jacobian(s, structured[r]), 0);
    for (int k = 0; k <= 150; k++) {
      assert_int_equal(ssim_advance(s, 0.1 * k), 0);
      memcpy(runs[r]->p[k], ssim_frame(s)->p, sizeof runs[r]->p[k]);
      memcpy(runs[r]->tau[k], ssim_frame(s)->tau, sizeof runs[r]->tau[k]);
    }
    runs[r]->st = ssim_frame(s)->stats;
    evals[r] = ssim_frame(s)->stats.model_evals;
    ssim_destroy(s);
  }
  double dp = 0.0, dt = 0.0;
  for (int k = 0; k <= 150; k++)
    for (int i = 0; i < ROBOT_MAX_CABLES; i++) {
      if (i < ROBOT_MAX_BODIES)
        for (int m = 0; m < 3; m++) dp = fmax(dp, fabs(a.p[k][i][m] - b.p[k][i][m]));
      dt = fmax(dt, fabs(a.tau[k][i] - b.tau[k][i]));
    }
  print_message("rigid Jacobian vs IDA's: %.3g m, %.3g N; steps %ld vs %ld, Jacobians %ld vs %ld, model evaluations "
                "%ld vs %ld\n", dp, dt, a.st.steps, b.st.steps, a.st.jacobian_evals, b.st.jacobian_evals, evals[0], evals[1]);
  assert_true(dp < 1e-7);
  assert_true(dt < 1e-3);
  assert_true(dp > 0.0 || dt > 0.0);   /* two paths, not one */
  assert_int_equal(a.st.steps, b.st.steps);
  if (a.st.residual_evals == b.st.residual_evals && a.st.jacobian_evals == b.st.jacobian_evals)
    assert_int_equal(evals[1] - evals[0], 25 * a.st.jacobian_evals);
  assert_memory_equal(a.p, c.p, sizeof a.p);
  assert_memory_equal(a.tau, c.tau, sizeof a.tau);
  assert_int_equal(evals[0], evals[2]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(structured_jacobian_is_the_difference_quotient),
      cmocka_unit_test(rigid_jacobian_is_the_difference_quotient),
      cmocka_unit_test(rigid_run_with_it_is_the_run_without_it),
      cmocka_unit_test(run_with_it_is_the_run_without_it),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
