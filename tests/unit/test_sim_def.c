/* Tests of server/sim/sim_def.c: the paper scenario's values pass validation, and each broken
 * field of a SimDef is reported by name. */
#include "testutil.h"

#include <string.h>

#include "sim/sim.h"

static void test_default_def_is_valid_paper_scenario(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  char err[256] = "";
  if (sim_check_def(&def, err, sizeof err) != 0) fail_msg("default def rejected: %s", err);
  assert_string_equal(def.name, "paper");
  for (int j = 0; j < 3; j++) {
    assert_true(def.gains[SIM_MACRO].kp[j] == 1e6 && def.gains[SIM_MACRO].kd[j] == 1e8);
    assert_true(def.gains[SIM_MICRO].kp[j] == 1e5 && def.gains[SIM_MICRO].kd[j] == 1e7);
  }
  assert_int_equal(def.resolver, SIM_RESOLVER_PINV);
  assert_int_equal(def.end_mode, SIM_END_RESTART);
  assert_true(def.tau_min[0] == 100.0 && def.tau_min[1] == 1.0);
  assert_true(def.rtol == 1e-8 && def.atol == 1e-8 && def.max_step == 0.0);
  assert_int_equal(def.max_steps, 500000);
  assert_true(def.duration == 15.0 && def.output_rate == 100.0 && def.force_limit == 1e5);
  assert_true(def.params.tau_A_max == 5000.0 && def.params.tau_a_max == 50.0);
  assert_int_equal(def.traj.n, 2);
  assert_true(def.traj.w[1].t == 10.0 && def.traj.w[1].X[0] == 1.0 && def.traj.w[1].x[1] == 1.0);
  assert_int_equal(def.n_dist, 1);
  assert_int_equal(def.dist[0].gust.n[0], 20);
  assert_true(def.dist[0].gust.mean[0] == 800.0 && def.dist[0].gust.mean[1] == 400.0);
  assert_true(def.dist[0].gust.amp[1][19] == 60.9239124785969);
  assert_true(def.dist[0].gust.phase[1][0] == 0.5126738004932451);
}

/* break one field of the default def */
static void break_def(SimDef *d, int which) {
  switch (which) {
  case 0: d->params.M = -1.0; break;
  case 1: d->params.R_B = NAN; break;
  case 2: d->traj.w[1].t = 0.0; break;
  case 3: d->traj.n = 0; break;
  case 4: d->n_dist = SIM_MAX_DIST + 1; break;
  case 5: d->n_dist = -1; break;
  case 6:
    d->n_dist = 3;
    d->dist[1] = d->dist[0];
    d->dist[2].kind = DIST_PULSE;
    d->dist[2].duration = 0.0;
    break;
  case 7: d->dist[0].gust.amp[1][4] = NAN; break;
  case 8: d->gains[SIM_MACRO].kp[2] = -1.0; break;
  case 9: d->gains[SIM_MICRO].kd[0] = INFINITY; break;
  case 10: d->gains[SIM_MICRO].kp[1] = NAN; break;
  case 11: d->resolver = (SimResolver)7; break;
  case 12: d->tau_min[0] = -1.0; break;
  case 13: d->tau_min[1] = 50.0; break;
  case 14: d->tau_min[0] = 6000.0; break;
  case 15: d->rtol = 0.0; break;
  case 16: d->atol = -1e-8; break;
  case 17: d->max_step = -0.1; break;
  case 18: d->max_steps = 0; break;
  case 19: d->duration = 0.0; break;
  case 20: d->duration = INFINITY; break;
  case 21: d->output_rate = 0.0; break;
  case 22: d->output_rate = 10001.0; break;
  case 23: d->output_rate = NAN; break;
  case 24: d->end_mode = (SimEndMode)3; break;
  case 25: d->force_limit = 0.0; break;
  case 26: memset(d->name, 'a', sizeof d->name); break;
  case 27: d->dist[0].target = (DistTarget)5; break;
  }
}

static void test_bad_defs_name_the_field(void **state) {
  (void)state;
  static const char *const expect[] = {
    "params.M",
    "params.R_B",
    "traj.waypoints[1].t",
    "traj.n",
    "n_dist",
    "n_dist",
    "disturbances[2].duration: must be > 0 for a pulse",
    "disturbances[0].gust.amp[1][4]",
    "gains.macro.kp[2]",
    "gains.micro.kd[0]",
    "gains.micro.kp[1]",
    "resolver",
    "tau_min[0]",
    "tau_min[1]",
    "tau_min[0]",
    "rtol",
    "atol",
    "max_step",
    "max_steps",
    "duration",
    "duration",
    "output_rate",
    "output_rate",
    "output_rate",
    "end_mode",
    "force_limit",
    "name",
    "disturbances[0].target",
  };
  for (int c = 0; c < (int)(sizeof expect / sizeof expect[0]); c++) {
    SimDef def = sim_default_def();
    break_def(&def, c);
    char err[256] = "";
    if (sim_check_def(&def, err, sizeof err) != -1) fail_msg("case %d (%s) accepted", c, expect[c]);
    /* the message starts with the field, so "duration" does not match "disturbances[..].duration" */
    if (strncmp(err, expect[c], strlen(expect[c])) != 0)
      fail_msg("case %d: got \"%s\", want it to start with \"%s\"", c, err, expect[c]);
  }
}

static void test_boundaries_accepted(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  char err[256] = "";
  def.output_rate = 10000.0;
  def.n_dist = 0;
  def.tau_min[0] = 0.0;
  def.tau_min[1] = 49.999;
  def.max_step = 0.01;
  for (int j = 0; j < 3; j++) def.gains[SIM_MICRO].kp[j] = 0.0;
  def.resolver = SIM_RESOLVER_FEASIBLE;
  def.end_mode = SIM_END_HOLD;
  if (sim_check_def(&def, err, sizeof err) != 0) fail_msg("rejected: %s", err);
  def.n_dist = SIM_MAX_DIST;
  for (int i = 1; i < SIM_MAX_DIST; i++) def.dist[i] = def.dist[0];
  if (sim_check_def(&def, err, sizeof err) != 0) fail_msg("rejected: %s", err);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_default_def_is_valid_paper_scenario),
    cmocka_unit_test(test_bad_defs_name_the_field),
    cmocka_unit_test(test_boundaries_accepted),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
