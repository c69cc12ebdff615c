/* The tension LP weights each cable by 1 / (tau_max,i - tau_min,i) of its own tension limits
 * (docs/sim.md), not by the span of its bounds once a stage's tau_min raises the floor: a
 * two-cable problem where the two choices pick opposite cables, and the spatial controller on
 * robots/planar-2x6.json with cables of different limits, whose LP tensions are those of the
 * own-limit weights. */
#include "codec/codec.h"
#include "sim/spatial_ctrl.h"
#include "spatial_fixture.h"
#include "testutil.h"

/* W = [1 1], b = 1000, floor 100: cable 0 limits [-5000, 5000], cable 1 [50, 6000]. Own-limit
 * weights 1/10000 < 1/5950 load cable 0; floor-raised spans 4900 < 5900 would load cable 1 */
static void weights_are_the_spans_of_the_own_limits(void **state) {
  (void)state;
  double W[2] = {1, 1}, b[1] = {1000}, lo[2] = {100, 100}, hi[2] = {5000, 6000}, tau[2];
  double own[2] = {1.0 / 10000, 1.0 / 5950}, raised[2] = {1.0 / 4900, 1.0 / 5900};
  TensionLP *lp = tlp_create(1, 2);
  assert_non_null(lp);
  assert_int_equal(tlp_solve(lp, W, b, lo, hi, own, tau), 0);
  assert_close(tau[0], 900, 1e-9);
  assert_close(tau[1], 100, 1e-9);
  tlp_destroy(lp);
  lp = tlp_create(1, 2);
  assert_int_equal(tlp_solve(lp, W, b, lo, hi, raised, tau), 0);
  assert_close(tau[0], 100, 1e-9);
  tlp_destroy(lp);
}

static void controller_lp_uses_the_own_limits(void **state) {
  (void)state;
  static Robot r;
  static SctlWork w;
  static SctlOut out;
  static SpatialData d;
  char err[512];
  uint64_t rng = 5;
  if (codec_load_robot_file("robots/planar-2x6.json", &r, err, sizeof err)) fail_msg("%s", err);
  for (int i = 0; i < r.n_cables; i++) {
    r.cable[i].tau_min = i % 3 == 0 ? -50000.0 : 0.0;   /* own spans 53000.. vs 3000..: far apart */
    r.cable[i].tau_max = 3000.0 + 700.0 * (i % 5);
  }
  assert_int_equal(sctl_init(&w, &r), 0);
  int differ = 0, solved = 0;
  for (int trial = 0; trial < 30; trial++) {
    SpatialGains g[ROBOT_MAX_BODIES];
    SpatialTarget des;
    double tau_pre[ROBOT_MAX_BODIES] = {100, 1}, lo[ROBOT_MAX_CABLES], hi[ROBOT_MAX_CABLES];
    double own[ROBOT_MAX_CABLES], raised[ROBOT_MAX_CABLES], t_own[ROBOT_MAX_CABLES], t_raised[ROBOT_MAX_CABLES];
    int nc = r.n_cables;
    spatial_home(&r, &d);
    memset(&des, 0, sizeof des);
    for (int j = 0; j < r.n_bodies; j++) {
      memset(&g[j], 0, sizeof g[j]);
      g[j].kp[0] = g[j].kp[1] = 500, g[j].kp[5] = 5000;
      des.p[j][0] = test_uniform(&rng, -1, 1);
      des.p[j][1] = test_uniform(&rng, -1, 1);
      des.q[j][0] = 1.0;
    }
    spatial_kinematics(&r, &d);
    spatial_velocity(&r, &d);
    assert_int_equal(sctl_control(&r, &d, g, &(SpatialController){.law = SPATIAL_LAW_PD}, SIM_RESOLVER_FEASIBLE, tau_pre, &des, &w, &out), 0);
    if (out.infeasible) continue;
    solved++;
    for (int i = 0; i < nc; i++) {
      const RobotCable *c = &r.cable[i];
      lo[i] = fmax(c->tau_min, tau_pre[c->body]);
      hi[i] = c->tau_max;
      own[i] = 1.0 / (c->tau_max - c->tau_min);
      raised[i] = 1.0 / (hi[i] - lo[i]);
    }
    TensionLP *a = tlp_create(w.n_rows, nc), *b = tlp_create(w.n_rows, nc);
    assert_int_equal(tlp_solve(a, w.Wr, w.b, lo, hi, own, t_own), 0);
    assert_int_equal(tlp_solve(b, w.Wr, w.b, lo, hi, raised, t_raised), 0);
    tlp_destroy(a);
    tlp_destroy(b);
    double d_own = 0, d_raised = 0;
    for (int i = 0; i < nc; i++) {
      d_own = fmax(d_own, fabs(out.tau_cmd[i] - t_own[i]));
      d_raised = fmax(d_raised, fabs(out.tau_cmd[i] - t_raised[i]));
    }
    assert_true(d_own < 1e-6);
    differ += d_raised > 1e-3;
  }
  sctl_free(&w);
  assert_true(solved >= 10);
  assert_true(differ >= 1);   /* the two weightings are told apart */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(weights_are_the_spans_of_the_own_limits),
      cmocka_unit_test(controller_lp_uses_the_own_limits),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
