/* The wrench the cables deliver by their own models (model/cable_deliver.h) and the tension
 * distribution that uses it (cable_model robot, sim/spatial_ctrl.c; the workspace's static check,
 * sim/statics.c): the catenary's dF/dtau against finite differences of catenary_solve, a rigid
 * robot's delivered wrench is -W tau, a catenary robot's is the static load less the plant's
 * residual at rest, and on the LAR on catenaries (scenarios/lar-catenary.json) the tensions hold
 * the robot at rest / deliver the commanded wrench. */
#include "codec/codec.h"
#include "model/cable_deliver.h"
#include "sim/spatial_plant.h"
#include "sim/statics.h"
#include "spatial_fixture.h"

#include <stdlib.h>
#include <string.h>

static void dtau_is_the_finite_difference(void **state) {
  (void)state;
  /* rising, falling, nearly level, heavy and light chords */
  static const double cases[][4] = {{600, 480, 0.215, 1e7}, {900, -50, 2.0, 1e6}, {300, 1, 5.0, 2e5}, {40, 3, 20, 1e5}};
  static const double taus[] = {4e4, 3e4, 2e4, 1e4};
  double ex[3] = {0.6, 0.8, 0}, ez[3] = {0, 0, 1};
  for (int c = 0; c < 4; c++) {
    CatenarySol s0, sp, sm;
    double x = cases[c][0], z = cases[c][1], wl = cases[c][2] * 9.81, EA = cases[c][3], t = taus[c], h = 1e-3 * t;
    assert_int_equal(catenary_solve(x, z, wl, EA, t, NULL, &s0), 0);
    if (s0.slack) fail_msg("case %d is slack", c);
    assert_int_equal(catenary_solve(x, z, wl, EA, t + h, &s0, &sp), 0);
    assert_int_equal(catenary_solve(x, z, wl, EA, t - h, &s0, &sm), 0);
    double dA[3], dB[3], Ap[3], Bp[3], Am[3], Bm[3];
    cdeliver_catenary_dtau(&s0, ex, ez, dA, dB);
    catenary_forces(&sp, ex, ez, Ap, Bp);
    catenary_forces(&sm, ex, ez, Am, Bm);
    for (int k = 0; k < 3; k++) {
      assert_close(dA[k], (Ap[k] - Am[k]) / (2 * h), 1e-6);
      assert_close(dB[k], (Bp[k] - Bm[k]) / (2 * h), 1e-6);
    }
    /* the winch end's tension grows one for one */
    assert_close((s0.H * (dA[0] * ex[0] + dA[1] * ex[1]) + s0.V_A * dA[2]) / s0.T_A, 1.0, 1e-9);
  }
}

static void a_rigid_robot_delivers_minus_W_tau(void **state) {
  (void)state;
  uint64_t rng = 3;
  Robot r;
  SpatialData d;
  static CatenarySol sol[ROBOT_MAX_CABLES];
  static double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], D[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  double tau[ROBOT_MAX_CABLES], wr[ROBOT_MAX_DOF];
  int bad = -1;
  fixture_robot(&r, &rng);
  fixture_state(&r, &d, &rng);
  spatial_kinematics(&r, &d);
  spatial_wrench_matrix(&r, &d, W);
  for (int i = 0; i < r.n_cables; i++) tau[i] = test_uniform(&rng, 10, 5e4);
  assert_int_equal(cdeliver_wrench(&r, &d, W, tau, NULL, sol, wr, D, &bad), 0);
  int n = spatial_ndof(&r), nc = r.n_cables;
  for (int a = 0; a < n; a++) {
    double v = 0;
    for (int i = 0; i < nc; i++) {
      v -= W[a * nc + i] * tau[i];
      assert_true(D[a * nc + i] == -W[a * nc + i]);
    }
    assert_true(wr[a] == v);
  }
}

/* with catenaries, ground- and body-anchored: delivered = static load of the robot (rods) less
 * the plant's residual at rest, and D is its derivative in tau */
static void catenaries_deliver_load_less_the_residual(void **state) {
  (void)state;
  uint64_t rng = 9;
  Robot r;
  SpatialData d;
  static CatenarySol sol[ROBOT_MAX_CABLES], sol2[ROBOT_MAX_CABLES];
  static double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], D[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  static SpatialPlant p;
  double tau[ROBOT_MAX_CABLES], wr[ROBOT_MAX_DOF], load[ROBOT_MAX_DOF], res[ROBOT_MAX_DOF];
  int bad = -1, cats[3] = {0, 5, 9};
  fixture_robot(&r, &rng);
  for (int k = 0; k < 3; k++) {
    r.cable[cats[k]].model = ROBOT_CABLE_CATENARY;
    r.cable[cats[k]].EA = 2e5;
    r.cable[cats[k]].rho = 1.5;
  }
  spatial_home(&r, &d);
  spatial_kinematics(&r, &d);
  spatial_velocity(&r, &d);
  spatial_wrench_matrix(&r, &d, W);
  for (int i = 0; i < r.n_cables; i++) tau[i] = test_uniform(&rng, 500, 5e3);
  assert_int_equal(cdeliver_wrench(&r, &d, W, tau, NULL, sol, wr, D, &bad), 0);
  spatial_static_load(&r, &d, load);
  splant_init(&p, &r);
  assert_int_equal(splant_residual(&p, &r, &d, tau, NULL, res), 0);
  int n = spatial_ndof(&r), nc = r.n_cables;
  for (int a = 0; a < n; a++) assert_close(wr[a], load[a] - res[a], 1e-9 * 5e4);
  for (int k = 0; k < 3; k++) {
    int i = cats[k];
    double h = 1e-2, wp[ROBOT_MAX_DOF], wm[ROBOT_MAX_DOF], t0 = tau[i];
    tau[i] = t0 + h;
    assert_int_equal(cdeliver_wrench(&r, &d, W, tau, sol, sol2, wp, NULL, &bad), 0);
    tau[i] = t0 - h;
    assert_int_equal(cdeliver_wrench(&r, &d, W, tau, sol, sol2, wm, NULL, &bad), 0);
    tau[i] = t0;
    for (int a = 0; a < n; a++) assert_close(D[a * nc + i], (wp[a] - wm[a]) / (2 * h), 1e-6);
  }
}

/* the plant's residual at rest (the real cables) under tau at d, relative to the body weights */
static double rest_residual(const Robot *r, SpatialData *d, const double *tau) {
  static SpatialPlant p;
  double res[ROBOT_MAX_DOF], big = 0, wt = 0;
  spatial_velocity(r, d);
  memset(d->a, 0, sizeof d->a);
  memset(d->alpha, 0, sizeof d->alpha);
  splant_init(&p, r);
  assert_int_equal(splant_residual(&p, r, d, tau, NULL, res), 0);
  for (int j = 0; j < r->n_bodies; j++) wt += r->body[j].mass * 9.81;
  for (int a = 0; a < spatial_ndof(r); a++) big = fmax(big, fabs(res[a]));
  return big / wt;
}

/* the workspace's static check on the LAR on catenaries: the tensions at the winches hold the
 * robot at rest through the catenary end forces (the rigid tensions do not), at home and off
 * axis, with both resolvers; the LP's stay within their bounds */
static void lar_catenary_static_tensions_hold_it(void **state) {
  (void)state;
  static SpatialDef def, rig;
  static SctlWork w;
  char err[512] = "";
  if (codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &def, err, sizeof err)) fail_msg("%s", err);
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &rig, err, sizeof err)) fail_msg("%s", err);
  static const double pts[2][3] = {{0, 0, 500}, {150, -90, 440}};
  for (int k = 0; k < 2; k++)
    for (int res = 0; res < 2; res++) {
      SpatialData d, dr;
      StaticsTensions t, tr;
      double q[4] = {1, 0, 0, 0};
      def.resolver = rig.resolver = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
      statics_place(&def.robot, 0, pts[k], q, &d);
      statics_place(&rig.robot, 0, pts[k], q, &dr);
      if (statics_tensions(&def, &d, &w, &t, err, sizeof err)) fail_msg("%s", err);
      if (statics_tensions(&rig, &dr, &w, &tr, err, sizeof err)) fail_msg("%s", err);
      double e = rest_residual(&def.robot, &d, t.tau), er = rest_residual(&def.robot, &d, tr.tau);
      print_message("point %d %s: residual %.3g (rigid tensions on the catenaries: %.3g), tether 0 %.1f N vs rigid %.1f N\n",
                    k, res ? "feasible" : "pinv", e, er, t.tau[0], tr.tau[0]);
      assert_true(e < 1e-9);
      assert_true(er > 1e-4);            /* the sag matters: the straight-cable tensions do not hold it */
      assert_int_equal(t.feasible, 1);
      if (res) assert_true(t.margin >= -1e-6 * 5e4);
      if (!res && k == 0)   /* at home the pseudo-inverse's tethers carry their weight too */
        for (int i = 0; i < 8; i++) assert_true(t.tau[i] > tr.tau[i]);
    }
}

/* cable_model robot (issue 23): with an error and a velocity the PD's wrench is delivered through
 * the catenary end forces to 1e-6 (relative), under pd and ctc, with both resolvers; the rigid
 * model's tensions miss it */
static void robot_cables_deliver_the_commanded_wrench(void **state) {
  (void)state;
  static SpatialDef def;
  static SctlWork w;
  static CatenarySol sol[ROBOT_MAX_CABLES];
  static double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  char err[512] = "";
  if (codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &def, err, sizeof err)) fail_msg("%s", err);
  const Robot *r = &def.robot;
  int n = spatial_ndof(r), bad;
  SpatialData d;
  SpatialTarget g;
  ssim_desired(&def, 3.0, &g);
  spatial_home(r, &d);
  for (int j = 0; j < r->n_bodies; j++) {
    memcpy(d.p[j], g.p[j], sizeof d.p[j]);
    memcpy(d.q[j], g.q[j], sizeof d.q[j]);
    memcpy(d.v[j], g.v[j], sizeof d.v[j]);
    memcpy(d.w[j], g.w[j], sizeof d.w[j]);
    d.p[j][0] += 0.01, d.p[j][2] -= 0.01;   /* the PD asks some 100 N of the LCM, 500 N of the CPM */
    d.v[j][1] += 0.01;
  }
  spatial_kinematics(r, &d);
  spatial_velocity(r, &d);
  spatial_wrench_matrix(r, &d, W);
  for (int law = 0; law < 2; law++)
    for (int res = 0; res < 2; res++) {
      SpatialController c = def.ctrl;
      c.law = law ? SPATIAL_LAW_CTC : SPATIAL_LAW_PD;
      for (int j = 0; j < r->n_bodies; j++)
        for (int k = 0; k < 6; k++) c.omega_n[j][k] = 0.5, c.zeta[j][k] = 0.9;
      SimResolver rs = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
      double got[ROBOT_MAX_DOF], big = 0, e = 0, er = 0;
      SctlOut o, orig;
      if (sctl_init(&w, r)) fail_msg("out of memory");
      c.cable_model = SPATIAL_CABLES_RIGID;
      assert_int_equal(sctl_control(r, &d, def.gains, &c, rs, def.tau_pre, &g, &w, &orig), 0);
      assert_int_equal(cdeliver_wrench(r, &d, W, orig.tau_cmd, NULL, sol, got, NULL, &bad), 0);
      for (int a = 0; a < n; a++) big = fmax(big, fabs(orig.wrench[a]));
      for (int a = 0; a < n; a++) er = fmax(er, fabs(got[a] - orig.wrench[a]) / big);
      c.cable_model = SPATIAL_CABLES_ROBOT;
      if (sctl_control(r, &d, def.gains, &c, rs, def.tau_pre, &g, &w, &o))
        fail_msg("%s %s: sctl_control failed after %d Newton steps", law ? "ctc" : "pd", res ? "feasible" : "pinv", w.newton_steps);
      if (o.infeasible) fail_msg("infeasible after %d Newton steps (the rigid model's: %d)", w.newton_steps, orig.infeasible);
      assert_true(w.newton_steps >= 1 && w.newton_steps <= 8);
      assert_int_equal(cdeliver_wrench(r, &d, W, o.tau_cmd, NULL, sol, got, NULL, &bad), 0);
      for (int a = 0; a < n; a++) e = fmax(e, fabs(got[a] - o.wrench[a]) / big);
      for (int a = 0; a < n; a++) assert_true(o.wrench[a] == orig.wrench[a]);   /* the same wrench asked */
      print_message("%s %s: delivered to %.3g relative in %d Newton steps (rigid tensions: %.3g)\n",
                    law ? "ctc" : "pd", res ? "feasible" : "pinv", e, w.newton_steps, er);
      assert_true(e <= 1e-6);
      assert_true(er > 1e-4);
      sctl_free(&w);
    }
}

/* the scenario key: read, written back (the default left out), a wrong value named; on a robot of
 * rigid cables robot is rigid bit for bit, on the LAR's catenaries a run under robot asks other
 * tensions than under rigid and holds the LCM */
static void cable_model_in_scenarios_and_runs(void **state) {
  (void)state;
  static SpatialDef def, rig;
  char err[1024];
  SpatialController c;
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &rig, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(codec_controller_parse("{\"law\": \"pd\", \"cable_model\": \"robot\"}", &rig.robot, &c, err, sizeof err), 0);
  assert_int_equal(c.cable_model, SPATIAL_CABLES_ROBOT);
  cJSON *j = codec_controller_to_json(&rig.robot, &c);
  char *t = cJSON_PrintUnformatted(j);
  assert_string_equal(t, "{\"law\":\"pd\",\"cable_model\":\"robot\"}");
  cJSON_free(t);
  cJSON_Delete(j);
  j = codec_controller_to_json(&rig.robot, &rig.ctrl);
  t = cJSON_PrintUnformatted(j);
  assert_string_equal(t, "{\"law\":\"pd\"}");
  cJSON_free(t);
  cJSON_Delete(j);
  assert_int_equal(codec_controller_parse("{\"law\": \"pd\", \"cable_model\": \"sagging\"}", &rig.robot, &c, err, sizeof err), -1);
  assert_non_null(strstr(err, "controller.cable_model"));
  assert_int_equal(codec_controller_parse("{\"law\": \"ctc\", \"omega_n\": 1, \"zeta\": 1, \"cable_model\": \"rigid\"}", &rig.robot, &c, err, sizeof err), 0);
  assert_int_equal(c.cable_model, SPATIAL_CABLES_RIGID);
  /* rigid cables: robot changes nothing */
  static SpatialDef rig2;
  rig2 = rig;
  rig2.ctrl.cable_model = SPATIAL_CABLES_ROBOT;
  SpatialSim *a = ssim_create(&rig, err, sizeof err), *b = ssim_create(&rig2, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  assert_int_equal(ssim_advance(a, 2.0), 0);
  assert_int_equal(ssim_advance(b, 2.0), 0);
  assert_memory_equal(ssim_frame(a)->p, ssim_frame(b)->p, sizeof ssim_frame(a)->p);
  assert_memory_equal(ssim_frame(a)->tau, ssim_frame(b)->tau, sizeof ssim_frame(a)->tau);
  ssim_destroy(a);
  ssim_destroy(b);
  /* the scenario written back keeps it (pd with robot is not the default) */
  j = codec_spatial_scenario_to_json(&rig2);
  static SpatialDef back;
  assert_int_equal(codec_spatial_scenario_from_json(j, &back, ".", err, sizeof err), 0);
  assert_int_equal(back.ctrl.cable_model, SPATIAL_CABLES_ROBOT);
  codec_spatial_scenario_free(&back);
  cJSON_Delete(j);
  /* catenaries: the run under robot asks other tensions and holds the LCM */
  if (codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &def, err, sizeof err)) fail_msg("%s", err);
  static SpatialDef def2;
  def2 = def;
  def2.ctrl.cable_model = SPATIAL_CABLES_ROBOT;
  a = ssim_create(&def, err, sizeof err);
  b = ssim_create(&def2, err, sizeof err);
  if (!a || !b) fail_msg("%s", err);
  assert_int_equal(ssim_advance(a, 2.0), 0);
  assert_int_equal(ssim_advance(b, 2.0), 0);
  const SpatialFrame *fa = ssim_frame(a), *fb = ssim_frame(b);
  double dt = 0, eb = 0;
  for (int i = 0; i < def.robot.n_cables; i++) dt = fmax(dt, fabs(fa->tau_cmd[i] - fb->tau_cmd[i]));
  for (int k = 0; k < 3; k++) eb = fmax(eb, fabs(fb->err_pos[0][k]));
  print_message("at 2 s: tensions differ by up to %.1f N; the LCM's error under robot %.1f mm\n", dt, 1e3 * eb);
  assert_true(dt > 1.0);
  assert_true(eb < 0.5);
  ssim_destroy(a);
  ssim_destroy(b);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(dtau_is_the_finite_difference),
    cmocka_unit_test(a_rigid_robot_delivers_minus_W_tau),
    cmocka_unit_test(catenaries_deliver_load_less_the_residual),
    cmocka_unit_test(lar_catenary_static_tensions_hold_it),
    cmocka_unit_test(robot_cables_deliver_the_commanded_wrench),
    cmocka_unit_test(cable_model_in_scenarios_and_runs),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
