/* Tests of the automatic step of rk2/rk4 without lumped cables (spatial_sim_rk_loop.c,
 * model/rk_stab.c): rk_stab_step is the boundary |R(h lambda)| = 1 on the ray (known values on
 * the axes, a 1 % longer step outside, every shorter one inside); the sim's bound is the closed
 * loop's, the linear loop z' = A z of ssim_linearize stepped at the chosen dt decays and at 1.01
 * times the bound grows; and the refusals naming solver.dt: an unstable loop, rk2 on undamped
 * modes, a bound above SIM_DT_MAX, a loop too stiff for an explicit step; and a change of the
 * gains in a running sim moves the bound: the automatic step follows it (and tracks IDA under the
 * same change), a given step above it is refused and changes nothing, reset puts the start's
 * step back. */
#include "testutil.h"

#include <complex.h>
#include <stdlib.h>

#include "codec/codec.h"
#include "model/rk_stab.h"
#include "sim/spatial_sim.h"

static void boundary_on_the_ray(double re, double im, int order) {
  double h = rk_stab_step(re, im, order);
  double complex lam = re + I * im;
  assert_true(h > 0 && isfinite(h));
  for (int k = 1; k <= 200; k++) assert_true(cabs(rk_stab_poly(h * k / 200.0 * lam, order)) <= 1.0 + 1e-12);   /* rounding at h */
  assert_true(cabs(rk_stab_poly(1.01 * h * lam, order)) > 1.0);
}

static void the_step_is_the_stability_boundary(void **state) {
  (void)state;
  /* the axes: rk2 and rk4 on the real axis at -2 and -2.785293563405282, rk4 on the imaginary
   * axis at 2 sqrt 2; rk2 has no stable step there (|R(iy)|^2 = 1 + y^4 / 4), nor any method
   * on an eigenvalue with a positive real part; lambda = 0 allows every step */
  assert_close(rk_stab_step(-100.0, 0.0, 2), 0.02, 1e-12);
  assert_close(rk_stab_step(-100.0, 0.0, 4) * 100.0, 2.785293563405282, 1e-12);
  assert_close(rk_stab_step(0.0, 10.0, 4) * 10.0, 2.0 * sqrt(2.0), 1e-12);
  assert_true(rk_stab_step(0.0, 10.0, 2) == 0.0);
  assert_true(rk_stab_step(1e-3, 10.0, 4) == 0.0);
  assert_true(rk_stab_step(1.0, 0.0, 2) == 0.0);
  assert_true(isinf(rk_stab_step(0.0, 0.0, 4)));
  uint64_t seed = 22;
  for (int k = 0; k < 300; k++) {
    double re = -pow(10.0, test_uniform(&seed, -3, 4)), im = re * test_uniform(&seed, -20, 20);
    boundary_on_the_ray(re, im, 2);
    boundary_on_the_ray(re, im, 4);
  }
  boundary_on_the_ray(0.0, 3.0, 4);
}

/* |z| after n steps of rk2 or rk4 with step h on z' = A z (m x m, row-major) from z = 1 */
static double linear_growth(const double *A, int m, int order, double h, int n) {
  double z[SSIM_LIN_MAX], k[4][SSIM_LIN_MAX], y[SSIM_LIN_MAX], n0 = sqrt((double)m), nz = 0;
  for (int i = 0; i < m; i++) z[i] = 1.0;
  for (int s = 0; s < n; s++) {
    static const double c[4] = {0.0, 0.5, 0.5, 1.0};
    for (int st = 0; st < order; st++) {
      for (int i = 0; i < m; i++) y[i] = z[i] + (st ? c[order == 2 ? 1 : st] * h * k[st - 1][i] : 0.0);
      for (int i = 0; i < m; i++) {
        k[st][i] = 0;
        for (int j = 0; j < m; j++) k[st][i] += A[m * i + j] * y[j];
      }
    }
    for (int i = 0; i < m; i++)
      z[i] += order == 2 ? h * k[1][i] : h / 6.0 * (k[0][i] + 2.0 * (k[1][i] + k[2][i]) + k[3][i]);
  }
  for (int i = 0; i < m; i++) nz += z[i] * z[i];
  return sqrt(nz) / n0;
}

static void linear_mode_on(SpatialDef *def) {
  static SsimLinear lin;
  char err[2048];
  if (ssim_linearize(def, &lin, err, sizeof err)) fail_msg("%s", err);
  int m = 2 * lin.n_dof + lin.n_winch;
  for (int order = 2; order <= 4; order += 2) {
    def->method = order == 4 ? SIM_METHOD_RK4 : SIM_METHOD_RK2;
    def->dt = 0;
    SpatialSim *s = ssim_create(def, err, sizeof err);
    if (!s) fail_msg("%s", err);
    SsimStepInfo in;
    ssim_step_info(s, &in);
    ssim_destroy(s);
    assert_int_equal(in.bound_loop, 1);
    assert_int_equal(in.bound_cable, -1);
    assert_true(in.dt == fmin(0.9 * in.bound, 1.0 / def->output_rate));   /* at most the output interval */
    const int n = 300;   /* steps of the linear run at dt */
    double at_dt = linear_growth(lin.A, m, order, 0.9 * in.bound, n);
    double above = linear_growth(lin.A, m, order, 1.01 * in.bound, 20 * n);
    printf("  %s rk%d: bound %.6g s, dt %.6g s; |z| x %.3g after %d steps of 0.9 x the bound, x %.3g after %d of 1.01 x\n",
           def->name, order, in.bound, in.dt, at_dt, n, above, 20 * n);
    assert_true(at_dt < 1.0);
    assert_true(above > 10.0);
  }
}

static void the_linear_loop_decays_at_dt_and_grows_above_the_bound(void **state) {
  (void)state;
  static SpatialDef lar, paper;
  static SimDef p;
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &lar, err, sizeof err)) fail_msg("%s", err);
  linear_mode_on(&lar);
  if (codec_load_scenario_file("scenarios/paper.json", &p, err, sizeof err) || ssim_def_from_planar(&p, &paper, err, sizeof err))
    fail_msg("%s", err);
  linear_mode_on(&paper);
  codec_spatial_scenario_free(&lar);
  codec_spatial_scenario_free(&paper);
  codec_scenario_free(&p);
}

/* ssim_create of def with the method at dt 0 fails with a message starting "solver.dt: " and
 * holding what */
static void refused(SpatialDef *def, SimMethod m, const char *what) {
  char err[2048];
  def->method = m;
  def->dt = 0;
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (s) {
    SsimStepInfo in;
    ssim_step_info(s, &in);
    ssim_destroy(s);
    fail_msg("%s at dt 0 was not refused (bound %g s, dt %g s)", def->name, in.bound, in.dt);
  }
  printf("  %s\n", err);
  assert_true(strncmp(err, "solver.dt: 0 (automatic)", 24) == 0);
  assert_non_null(strstr(err, what));
}

static void absurd_bounds_are_refused(void **state) {
  (void)state;
  static SpatialDef def, base;
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &base, err, sizeof err)) fail_msg("%s", err);
  /* winches 40 times slower than lar-winches' 2 Hz under the LAR's gains: a lag that makes
   * the loop unstable (eigenvalues with a positive real part) */
  static SpatialDef slow;
  if (codec_load_spatial_scenario_file("scenarios/lar-winches.json", &slow, err, sizeof err)) fail_msg("%s", err);
  for (int c = 0; c < slow.robot.n_cables; c++) slow.robot.cable[c].winch.bandwidth_hz /= 40.0;
  refused(&slow, SIM_METHOD_RK4, "unstable");
  codec_spatial_scenario_free(&slow);
  /* no damping gain: undamped modes, rk2 has no stable step on them, rk4 does (2 sqrt 2 / w) */
  def = base;
  for (int j = 0; j < def.robot.n_bodies; j++)
    for (int k = 0; k < 6; k++) def.gains[j].kd[k] = 0.0;
  refused(&def, SIM_METHOD_RK2, "undamped");
  def.method = SIM_METHOD_RK4;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  SsimStepInfo in;
  ssim_step_info(s, &in);
  printf("  undamped LAR, rk4: bound %.6g s\n", in.bound);
  assert_true(in.bound_loop == 1 && in.bound > 0 && in.bound < 1.0);
  ssim_destroy(s);
  /* gains a millionth of the LAR's: a stable step of many seconds, above SIM_DT_MAX */
  def = base;
  for (int j = 0; j < def.robot.n_bodies; j++)
    for (int k = 0; k < 6; k++) def.gains[j].kp[k] *= 1e-6, def.gains[j].kd[k] *= 1e-6;
  refused(&def, SIM_METHOD_RK4, "above the largest step");
  /* winches of 1e8 Hz: a lag eigenvalue of -6.3e8 / s, a bound near 4e-9 s */
  if (codec_load_spatial_scenario_file("scenarios/lar-winches.json", &def, err, sizeof err)) fail_msg("%s", err);
  for (int c = 0; c < def.robot.n_cables; c++)
    if (def.robot.cable[c].winch.bandwidth_hz > 0) def.robot.cable[c].winch.bandwidth_hz = 1e8;
  refused(&def, SIM_METHOD_RK4, "too stiff");
  codec_spatial_scenario_free(&def);
  codec_spatial_scenario_free(&base);
}

/* the paper (short form) under method m at dt (0: automatic) */
static SpatialSim *paper_sim(SimMethod m, double dt, SpatialDef *def) {
  static SimDef p;
  char err[2048];
  if (codec_load_scenario_file("scenarios/paper.json", &p, err, sizeof err) || ssim_def_from_planar(&p, def, err, sizeof err))
    fail_msg("%s", err);
  codec_scenario_free(&p);
  def->method = m;
  def->dt = dt;
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  return s;
}

/* the paper's macro gains stiffer: kp x 4, kd x 2 (every pole twice as fast) */
static SpatialGains stiffer(const SpatialDef *def) {
  SpatialGains g = def->gains[0];
  for (int k = 0; k < 6; k++) g.kp[k] *= 4.0, g.kd[k] *= 2.0;
  return g;
}

static void a_change_of_gains_moves_the_step(void **state) {
  (void)state;
  static SpatialDef def, ida_def, changed;
  char err[2048];
  SpatialSim *s = paper_sim(SIM_METHOD_RK4, 0, &def), *ida = paper_sim(SIM_METHOD_IDA, 0, &ida_def);
  SsimStepInfo at0, after;
  ssim_step_info(s, &at0);
  assert_int_equal(ssim_advance_until(s, 0.5, INFINITY), 0);
  assert_int_equal(ssim_advance_until(ida, 0.5, INFINITY), 0);
  SpatialGains g = stiffer(&def);
  assert_int_equal(ssim_set_gains(s, 0, &g, err, sizeof err), 0);
  assert_int_equal(ssim_set_gains(ida, 0, &g, err, sizeof err), 0);
  ssim_step_info(s, &after);
  /* the bound is the changed loop's, the start's step would be above it */
  changed = def;
  changed.gains[0] = g;
  SpatialSim *fresh = ssim_create(&changed, err, sizeof err);   /* a sim started with the changed gains */
  if (!fresh) fail_msg("%s", err);
  SsimStepInfo of_changed;
  ssim_step_info(fresh, &of_changed);
  ssim_destroy(fresh);
  double bound = of_changed.bound;
  printf("  paper rk4: bound %.6g s, dt %.6g s at the start; %.6g s, %.6g s with kp x 4, kd x 2\n", at0.bound, at0.dt,
         after.bound, after.dt);
  assert_true(after.bound == bound && after.bound_loop == 1);
  assert_true(at0.dt > after.bound);
  assert_true(after.dt == fmin(0.9 * after.bound, 1.0 / def.output_rate));
  /* and it tracks IDA under the same change */
  double worst = 0.0;
  for (int k = 1; k <= 30; k++) {
    double t = 0.5 + 0.1 * k;
    assert_int_equal(ssim_advance_until(s, t, INFINITY), 0);
    assert_int_equal(ssim_advance_until(ida, t, INFINITY), 0);
    const SpatialFrame *a = ssim_frame(s), *b = ssim_frame(ida);
    for (int j = 0; j < 2; j++)
      for (int c = 0; c < 2; c++) worst = fmax(worst, fabs(a->p[j][c] - b->p[j][c]));
  }
  printf("  largest position difference from IDA over 3 s after the change: %.3g m\n", worst);
  assert_true(worst < 1e-5);
  /* reset: the start's gains and step */
  assert_int_equal(ssim_reset(s), 0);
  ssim_step_info(s, &after);
  assert_true(after.dt == at0.dt && after.bound == at0.bound);
  ssim_destroy(s);
  ssim_destroy(ida);
  codec_spatial_scenario_free(&def);
  codec_spatial_scenario_free(&ida_def);
}

static void a_given_step_above_the_changed_bound_is_refused(void **state) {
  (void)state;
  static SpatialDef def, twin_def;
  char err[2048];
  SpatialSim *probe = paper_sim(SIM_METHOD_RK4, 0, &def);
  SsimStepInfo in;
  ssim_step_info(probe, &in);
  ssim_destroy(probe);
  codec_spatial_scenario_free(&def);
  double dt = 0.95 * in.bound;   /* stable at the start, above the stiffer loop's bound */
  SpatialSim *s = paper_sim(SIM_METHOD_RK4, dt, &def), *twin = paper_sim(SIM_METHOD_RK4, dt, &twin_def);
  assert_int_equal(ssim_advance_until(s, 0.5, INFINITY), 0);
  assert_int_equal(ssim_advance_until(twin, 0.5, INFINITY), 0);
  SpatialGains g = stiffer(&def);
  assert_int_equal(ssim_set_gains(s, 0, &g, err, sizeof err), -2);
  printf("  %s\n", err);
  assert_true(strncmp(err, "solver.dt: ", 11) == 0);
  assert_non_null(strstr(err, "with this change"));
  /* nothing changed: the run goes on as its twin that was never asked */
  for (int k = 1; k <= 10; k++) {
    assert_int_equal(ssim_advance_until(s, 0.5 + 0.1 * k, INFINITY), 0);
    assert_int_equal(ssim_advance_until(twin, 0.5 + 0.1 * k, INFINITY), 0);
    assert_memory_equal(ssim_frame(s)->p, ssim_frame(twin)->p, sizeof ssim_frame(s)->p);
    assert_memory_equal(ssim_frame(s)->tau, ssim_frame(twin)->tau, sizeof ssim_frame(s)->tau);
  }
  ssim_destroy(s);
  ssim_destroy(twin);
  codec_spatial_scenario_free(&def);
  codec_spatial_scenario_free(&twin_def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_step_is_the_stability_boundary),
      cmocka_unit_test(the_linear_loop_decays_at_dt_and_grows_above_the_bound),
      cmocka_unit_test(absurd_bounds_are_refused),
      cmocka_unit_test(a_change_of_gains_moves_the_step),
      cmocka_unit_test(a_given_step_above_the_changed_bound_is_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
