/* cable_model robot started from the integration's last answer (spatial_ctrl.h, sctl_warm_start)
 * on the LAR's catenary tethers (scenarios/lar-catenary.json): a warm call delivers the asked
 * wrench as the cold one does, in fewer Newton steps, with the same tensions but for the
 * null-space part the Newton leaves; a look (a frame) reads the memory and leaves it as it was;
 * without sctl_warm_start every call is cold (a function of the state alone, as statics needs). */
#include "codec/codec.h"
#include "model/cable_deliver.h"
#include "sim/spatial_ctrl.h"
#include "spatial_fixture.h"

#include <math.h>
#include <string.h>

static SpatialDef def;

/* d at the desired state of t, offset by dx (m) in x on every body; g the desired motion */
static void state_at(double t, double dx, SpatialData *d, SpatialTarget *g) {
  const Robot *r = &def.robot;
  ssim_desired(&def, t, g);
  spatial_home(r, d);
  for (int j = 0; j < r->n_bodies; j++) {
    memcpy(d->p[j], g->p[j], sizeof d->p[j]);
    memcpy(d->q[j], g->q[j], sizeof d->q[j]);
    memcpy(d->v[j], g->v[j], sizeof d->v[j]);
    memcpy(d->w[j], g->w[j], sizeof d->w[j]);
    d->p[j][0] += 0.01 + dx, d->p[j][2] -= 0.01;
    d->v[j][1] += 0.01;
  }
  spatial_kinematics(r, d);
  spatial_velocity(r, d);
}

static void control(SctlWork *w, SimResolver rs, double t, double dx, SctlOut *o) {
  SpatialData d;
  SpatialTarget g;
  SpatialController c = def.ctrl;
  c.cable_model = SPATIAL_CABLES_ROBOT;
  state_at(t, dx, &d, &g);
  assert_int_equal(sctl_control(&def.robot, &d, def.gains, &c, rs, def.tau_pre, &g, w, o), 0);
  assert_false(o->infeasible);
}

/* the largest row of the wrench tau delivers (solved cold) off the asked one, over the largest
 * asked row */
static double delivered_error(double t, double dx, const SctlOut *o) {
  static CatenarySol sol[ROBOT_MAX_CABLES];
  static double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  double got[ROBOT_MAX_DOF], big = 0, e = 0;
  int bad, n = spatial_ndof(&def.robot);
  SpatialData d;
  SpatialTarget g;
  state_at(t, dx, &d, &g);
  spatial_wrench_matrix(&def.robot, &d, W);
  assert_int_equal(cdeliver_wrench(&def.robot, &d, W, o->tau_cmd, NULL, sol, got, NULL, &bad), 0);
  for (int a = 0; a < n; a++) big = fmax(big, fabs(o->wrench[a]));
  for (int a = 0; a < n; a++) e = fmax(e, fabs(got[a] - o->wrench[a]) / big);
  return e;
}

static void warm_newton_delivers_in_fewer_steps(void **state) {
  (void)state;
  static SctlWork warm, cold;
  for (int res = 0; res < 2; res++) {
    SimResolver rs = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
    SctlOut ow, oc;
    if (sctl_init(&warm, &def.robot) || sctl_init(&cold, &def.robot)) fail_msg("out of memory");
    sctl_warm_start(&warm);
    control(&warm, rs, 3.0, 0.0, &ow);
    int first = warm.newton_steps, steps_w = 0, steps_c = 0, evals_w = 0;
    double dt = 0, ew = 0;
    for (int k = 1; k <= 10; k++) {   /* an iterate of the integration's Newton: 1 ms, 10 um */
      double t = 3.0 + 0.001 * k, dx = 1e-5 * k;
      control(&warm, rs, t, dx, &ow);
      control(&cold, rs, t, dx, &oc);
      steps_w += warm.newton_steps;
      evals_w += warm.newton_evals;
      steps_c += cold.newton_steps;
      ew = fmax(ew, delivered_error(t, dx, &ow));
      for (int i = 0; i < def.robot.n_cables; i++) dt = fmax(dt, fabs(ow.tau_cmd[i] - oc.tau_cmd[i]) / oc.tau_cmd[i]);
    }
    print_message("%s: warm %d Newton steps, %d delivered wrenches in 10 calls, cold %d steps (the first call, cold: "
                  "%d); delivered to %.3g, tensions off the cold ones by %.3g relative\n", res ? "feasible" : "pinv",
                  steps_w, evals_w, steps_c, first, ew, dt);
    /* IDA's corrector iterates, 1 us and 1 nm apart: the pseudo-inverse's step from within
     * SCTL_NEWTON_LAST is the last, not evaluated again, and delivers within SCTL_NEWTON_TOL */
    for (int m = 1; !res && m <= 6; m++) {
      control(&warm, rs, 3.01 + 1e-6 * m, 1e-4 + 1e-9 * m, &ow);
      assert_int_equal(warm.newton_steps, 1);
      assert_int_equal(warm.newton_evals, 1);
      assert_true(delivered_error(3.01 + 1e-6 * m, 1e-4 + 1e-9 * m, &ow) <= 1e-10);
    }
    assert_true(res ? steps_w <= steps_c : steps_w < steps_c);
    assert_true(ew <= 1e-10);
    assert_true(dt <= 1e-5);
    sctl_free(&warm);
    sctl_free(&cold);
  }
}

static void a_look_leaves_the_memory(void **state) {
  (void)state;
  static SctlWork a, b;
  SctlOut oa, ob, ol;
  SctlLook look;
  if (sctl_init(&a, &def.robot) || sctl_init(&b, &def.robot)) fail_msg("out of memory");
  sctl_warm_start(&a);
  sctl_warm_start(&b);
  control(&a, SIM_RESOLVER_PINV, 3.0, 0.0, &oa);
  control(&b, SIM_RESOLVER_PINV, 3.0, 0.0, &ob);
  sctl_look_begin(&a, &look);
  control(&a, SIM_RESOLVER_PINV, 4.0, 0.02, &ol);   /* a frame elsewhere */
  sctl_look_end(&a, &look);
  print_message("a look elsewhere: delivered to %.3g in %d Newton steps\n", delivered_error(4.0, 0.02, &ol), a.newton_steps);
  assert_true(delivered_error(4.0, 0.02, &ol) <= 1e-9);
  control(&a, SIM_RESOLVER_PINV, 3.01, 0.001, &oa);
  control(&b, SIM_RESOLVER_PINV, 3.01, 0.001, &ob);
  assert_memory_equal(oa.tau_cmd, ob.tau_cmd, sizeof(double) * (size_t)def.robot.n_cables);
  assert_int_equal(a.newton_steps, b.newton_steps);
  sctl_free(&a);
  sctl_free(&b);
}

/* frames 10 to 80 ms on along the motion (samples between the integrator's steps): a frame's
 * first tensions are the last answer moved by its D^+ to the new wrench and to the new pose's
 * rigid -W tau_mem, so one Newton step delivers the wrench (moved to the new wrench only: 15
 * steps in the 8 calls) */
static void a_moved_pose_converges_in_one_step(void **state) {
  (void)state;
  static SctlWork w;
  SctlOut o;
  SctlLook look;
  if (sctl_init(&w, &def.robot)) fail_msg("out of memory");
  sctl_warm_start(&w);
  control(&w, SIM_RESOLVER_PINV, 3.0, 0.0, &o);
  control(&w, SIM_RESOLVER_PINV, 3.001, 1e-5, &o);
  int steps = 0, calls = 0, evals = 0;
  for (int k = 1; k <= 8; k++, calls++) {
    sctl_look_begin(&w, &look);
    control(&w, SIM_RESOLVER_PINV, 3.001 + 0.01 * k, 1e-5, &o);
    sctl_look_end(&w, &look);
    steps += w.newton_steps;
    evals += w.newton_evals;
    assert_true(delivered_error(3.001 + 0.01 * k, 1e-5, &o) <= 1e-10);
    assert_non_null(w.cat_last);   /* its catenaries at these tensions: the frame's plant starts there */
    for (int i = 0; i < def.robot.n_cables; i++)
      if (def.robot.cable[i].model == ROBOT_CABLE_CATENARY)
        assert_true(fabs(w.cat_last[i].T_A - o.tau_cmd[i]) <= 1e-12 * o.tau_cmd[i]);
  }
  print_message("frames 10-80 ms on: %d Newton steps, %d delivered wrenches in %d calls\n", steps, evals, calls);
  assert_int_equal(steps, calls);
  sctl_free(&w);
}

static void without_warm_start_every_call_is_cold(void **state) {
  (void)state;
  static SctlWork a, b;
  SctlOut oa, ob;
  if (sctl_init(&a, &def.robot) || sctl_init(&b, &def.robot)) fail_msg("out of memory");
  control(&a, SIM_RESOLVER_PINV, 3.0, 0.0, &oa);
  control(&a, SIM_RESOLVER_PINV, 3.01, 0.001, &oa);
  control(&b, SIM_RESOLVER_PINV, 3.01, 0.001, &ob);
  assert_memory_equal(oa.tau_cmd, ob.tau_cmd, sizeof(double) * (size_t)def.robot.n_cables);
  sctl_free(&a);
  sctl_free(&b);
}

static int setup(void **state) {
  (void)state;
  char err[512] = "";
  if (codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &def, err, sizeof err)) {
    print_error("%s\n", err);
    return -1;
  }
  return 0;
}

static int teardown(void **state) {
  (void)state;
  codec_spatial_scenario_free(&def);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(warm_newton_delivers_in_fewer_steps),
    cmocka_unit_test(a_look_leaves_the_memory),
    cmocka_unit_test(a_moved_pose_converges_in_one_step),
    cmocka_unit_test(without_warm_start_every_call_is_cold),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
