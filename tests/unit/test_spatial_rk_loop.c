/* Tests of the automatic step of rk2/rk4 without lumped cables (spatial_sim_rk_loop.c,
 * model/rk_stab.c): rk_stab_step is the boundary |R(h lambda)| = 1 on the ray (known values on
 * the axes, a 1 % longer step outside, every shorter one inside); the sim's bound is the closed
 * loop's, the linear loop z' = A z of ssim_linearize stepped at the chosen dt decays and at 1.01
 * times the bound grows; and the refusals naming solver.dt: an unstable loop, rk2 on undamped
 * modes, a bound above SIM_DT_MAX, a loop too stiff for an explicit step. */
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

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(the_step_is_the_stability_boundary),
      cmocka_unit_test(the_linear_loop_decays_at_dt_and_grows_above_the_bound),
      cmocka_unit_test(absurd_bounds_are_refused),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
