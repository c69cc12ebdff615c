/* Tests of a change refused at its restart (spatial_sim_cmd.c): a command whose setting gives no
 * consistent accelerations at the last good state ("no consistent initial accelerations") changes
 * nothing: the setting is put back, a running sim goes on from the same state without a restart
 * of its integrator (every later frame and counter is a twin's that never got the command, for
 * IDA and rk4), a failed sim stays failed with its own message. The states that cannot restart:
 * ctc asked while the tension LP is infeasible (no last feasible tensions to hold), and the
 * pseudo-inverse asked of cables that all meet at the bodies' centres (W W^T singular).
 * clear_disturbances is checked as they are. */
#include "testutil.h"

#include "codec/codec.h"
#include "sim/spatial_sim.h"
#include "lar_fixture.h"

static SpatialDef lar;

static int setup(void **state) { return (void)state, lar_load(&lar); }
static int teardown(void **state) { return (void)state, lar_free(&lar); }

/* the LAR with the tension LP and cables of tau_max too weak to hold it (infeasible once it sags:
 * PD clips and goes on), by IDA or rk4 */
static void weak_lar(SpatialDef *def, int rk4) {
  *def = lar;
  def->resolver = SIM_RESOLVER_FEASIBLE;
  for (int i = 0; i < def->robot.n_cables; i++) def->robot.cable[i].tau_max = 2000;
  if (rk4) def->method = SIM_METHOD_RK4, def->dt = 1e-3;
}

/* the LAR with every cable's body end (and the CPM's cables' anchors on the LCM) at the CoM */
static void concurrent_lar(SpatialDef *def, int rk4) {
  *def = lar;
  def->resolver = SIM_RESOLVER_FEASIBLE;
  for (int i = 0; i < def->robot.n_cables; i++) {
    RobotCable *c = &def->robot.cable[i];
    memset(c->B0, 0, sizeof c->B0);
    if (c->anchor != ROBOT_GROUND) memset(c->A0, 0, sizeof c->A0);
  }
  if (rk4) def->method = SIM_METHOD_RK4, def->dt = 1e-3;
}

static SpatialController ctc(const SpatialDef *def) {
  SpatialController c = def->ctrl;
  c.law = SPATIAL_LAW_CTC;
  for (int j = 0; j < def->robot.n_bodies; j++)
    for (int k = 0; k < 6; k++) c.omega_n[j][k] = 2, c.zeta[j][k] = 1;
  return c;
}

/* the change's setter on s; its return */
typedef int (*Change)(SpatialSim *s, const SpatialDef *def, char *err, size_t errlen);

static int to_ctc(SpatialSim *s, const SpatialDef *def, char *err, size_t errlen) {
  SpatialController c = ctc(def);
  return ssim_set_controller(s, &c, err, errlen);
}

static int to_pinv(SpatialSim *s, const SpatialDef *def, char *err, size_t errlen) {
  (void)def;
  return ssim_set_resolver(s, SIM_RESOLVER_PINV, err, errlen);
}

static void same_frames(const SpatialFrame *a, const SpatialFrame *b) {
  assert_true(a->t == b->t);
  assert_memory_equal(a->p, b->p, sizeof a->p);
  assert_memory_equal(a->q, b->q, sizeof a->q);
  assert_memory_equal(a->v, b->v, sizeof a->v);
  assert_memory_equal(a->w, b->w, sizeof a->w);
  assert_memory_equal(a->tau, b->tau, sizeof a->tau);
  assert_int_equal(a->failed, b->failed);
  assert_int_equal(a->stats.steps, b->stats.steps);
  assert_int_equal(a->stats.residual_evals, b->stats.residual_evals);
  assert_int_equal(a->stats.reinits, b->stats.reinits);
}

/* sims a and b of def to 0.5 s; the change refused on a; both to 2 s, sampled at 10 Hz: the
 * same def, frames and counters */
static void refused_on_a_running_sim(const SpatialDef *def, Change change) {
  char err[1024];
  SpatialSim *a = ssim_create(def, err, sizeof err), *b = ssim_create(def, err, sizeof err);
  if (!a || !b) fail_msg("%s", err);
  assert_int_equal(ssim_advance(a, 0.5), 0);
  assert_int_equal(ssim_advance(b, 0.5), 0);
  assert_int_equal(change(a, def, err, sizeof err), -2);
  assert_non_null(strstr(err, "no consistent initial accelerations at t = 0.5 s"));
  assert_memory_equal(&ssim_def(a)->ctrl, &ssim_def(b)->ctrl, sizeof ssim_def(a)->ctrl);
  assert_int_equal(ssim_def(a)->resolver, ssim_def(b)->resolver);
  assert_false(ssim_frame(a)->failed);
  assert_string_equal(ssim_error(a), "");
  same_frames(ssim_frame(a), ssim_frame(b));
  for (int k = 6; k <= 20; k++) {
    assert_int_equal(ssim_advance(a, k / 10.0), 0);
    assert_int_equal(ssim_advance(b, k / 10.0), 0);
    same_frames(ssim_frame(a), ssim_frame(b));
  }
  ssim_destroy(a);
  ssim_destroy(b);
}

static void a_refused_controller_changes_nothing(void **state) {
  (void)state;
  static SpatialDef def;
  for (int rk4 = 0; rk4 < 2; rk4++) {
    weak_lar(&def, rk4);
    refused_on_a_running_sim(&def, to_ctc);
  }
}

static void a_refused_resolver_changes_nothing(void **state) {
  (void)state;
  static SpatialDef def;
  for (int rk4 = 0; rk4 < 2; rk4++) {
    concurrent_lar(&def, rk4);
    refused_on_a_running_sim(&def, to_pinv);
  }
}

/* a sim failed by IDA (max_steps) stays failed with its own message, its setting unchanged (rk4
 * has no max_steps, and on this robot stays finite at every step it takes, so IDA only) */
static void a_failed_sim_refused_stays_failed(void **state) {
  (void)state;
  static SpatialDef def;
  char err[1024], msg[1024];
  concurrent_lar(&def, 0);
  def.max_steps = 200;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(ssim_advance(s, 100.0), -1);
  assert_true(ssim_frame(s)->failed);
  snprintf(msg, sizeof msg, "%s", ssim_error(s));
  assert_non_null(strstr(msg, "max_steps"));
  SpatialFrame f = *ssim_frame(s);
  assert_int_equal(to_pinv(s, &def, err, sizeof err), -2);
  assert_non_null(strstr(err, "no consistent initial accelerations"));
  assert_string_equal(ssim_error(s), msg);
  assert_int_equal(ssim_def(s)->resolver, SIM_RESOLVER_FEASIBLE);
  assert_true(ssim_frame(s)->failed);
  same_frames(ssim_frame(s), &f);
  assert_int_equal(ssim_advance(s, 101.0), -1);   /* still failed, with its message */
  assert_string_equal(ssim_error(s), msg);
  ssim_destroy(s);
}

/* the design wind on the lumped tethers (scenarios/lar-wind.json, robots/lar-lumped.json) of
 * 1e160 m/s from 0.1 s: at its start the nodes' drag is not finite, no consistent y' there, and
 * IDA's restart at that breakpoint fails (rk4 fails before it, in the last step's stage at 0.1 s,
 * its last good state before the wind: IDA only). There a change that keeps the wind is
 * refused (-2) and the failure stays; clear_disturbances, checked as they are, passes: the
 * failure is cleared and the sim goes on from 0.1 s without the wind. A clear refused itself
 * needs a state with no consistent y' under every setting, or a catenary that does not solve
 * without the wind's drag: none found (docs/sim.md). */
static void a_clear_is_checked_as_the_others(void **state) {
  (void)state;
  static SpatialDef def;
  char err[1024], msg[1024];
  lar_wind_lumped(&def, 0.1, 1e160);
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(ssim_advance(s, 0.2), -1);
  snprintf(msg, sizeof msg, "%s", ssim_error(s));
  if (!strstr(msg, "no consistent initial accelerations at t = 0.1 s")) fail_msg("%s", msg);
  assert_true(ssim_frame(s)->failed && ssim_frame(s)->t == 0.1);
  SpatialGains g = ssim_def(s)->gains[0];
  g.kp[0] *= 2;
  assert_int_equal(ssim_set_gains(s, 0, &g, err, sizeof err), -2);
  assert_non_null(strstr(err, "no consistent initial accelerations at t = 0.1 s"));
  assert_string_equal(ssim_error(s), msg);
  assert_int_equal(ssim_def(s)->n_dist, def.n_dist);
  assert_int_equal(ssim_clear_disturbances(s, err, sizeof err), 0);
  assert_int_equal(ssim_def(s)->n_dist, 0);
  assert_false(ssim_frame(s)->failed);
  assert_string_equal(ssim_error(s), "");
  assert_int_equal(ssim_advance(s, 0.3), 0);
  assert_true(ssim_frame(s)->t == 0.3);
  printf("  failed at the wind's start (%.60s...), set_gains refused, clear_disturbances passed\n", msg);
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(a_refused_controller_changes_nothing),
    cmocka_unit_test(a_refused_resolver_changes_nothing),
    cmocka_unit_test(a_failed_sim_refused_stays_failed),
    cmocka_unit_test(a_clear_is_checked_as_the_others),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
