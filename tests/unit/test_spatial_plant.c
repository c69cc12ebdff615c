/* Catenary cables in the body equations (server/model/spatial_cat.c, server/sim/spatial_plant.c)
 * and the equilibrium start of the closed loop (server/sim/spatial_sim.c): a weightless, nearly
 * inextensible catenary acts as the massless rigid rod; the wrenches of a heavy one carry its
 * weight; the LAR catenary run starts at rest where the controller and the real cables balance. */
#include "spatial_fixture.h"

#include "codec/codec.h"
#include "model/spatial_cat.h"
#include "sim/spatial_ctrl.h"
#include "sim/spatial_plant.h"

/* with no weight and EA -> infinity the catenary is the straight inextensible cable: the plant's
 * residual equals the rigid model's with massless cables at the same tensions */
static void weightless_catenary_is_the_massless_rod(void **state) {
  (void)state;
  uint64_t rng = 7;
  Robot r, rod;
  SpatialData d;
  fixture_robot(&r, &rng);
  r.gravity[0] = r.gravity[1] = r.gravity[2] = 0.0;
  for (int i = 0; i < r.n_cables; i++) {
    r.cable[i].rho = 0.0;
    if (i % 3 == 0) { r.cable[i].model = ROBOT_CABLE_CATENARY; r.cable[i].EA = 1e15; }
  }
  rod = r;
  for (int i = 0; i < r.n_cables; i++) { rod.cable[i].model = ROBOT_CABLE_RIGID; rod.cable[i].EA = 0; }
  char err[256];
  assert_int_equal(robot_check(&r, err, sizeof err), 0);
  for (int k = 0; k < 5; k++) {
    fixture_state(&r, &d, &rng);
    spatial_kinematics(&r, &d);
    spatial_velocity(&r, &d);
    double tau[ROBOT_MAX_CABLES], F[ROBOT_MAX_DOF] = {0}, a[ROBOT_MAX_DOF], b[ROBOT_MAX_DOF];
    for (int i = 0; i < r.n_cables; i++) tau[i] = test_uniform(&rng, 100.0, 5000.0);
    SpatialPlant p;
    splant_init(&p, &r);
    assert_int_equal(p.n_cat, 6);
    assert_int_equal(splant_residual(&p, &r, &d, tau, F, a), 0);
    spatial_residual(&rod, &d, tau, F, b);
    for (int m = 0; m < 12; m++) assert_close(a[m], b[m], 1e-9);
  }
}

/* a heavy catenary from the ground: its wrench on the body is -F_B, and the ground takes F_A; the
 * sum is the cable's weight (the vertical body row gains w L0 less the ground's share) */
static void heavy_catenary_wrench_is_minus_F_B(void **state) {
  (void)state;
  uint64_t rng = 11;
  Robot r;
  SpatialData d;
  fixture_robot(&r, &rng);
  r.cable[0].model = ROBOT_CABLE_CATENARY;
  r.cable[0].EA = 1e6;
  r.cable[0].rho = 2.0;
  spatial_home(&r, &d);
  spatial_kinematics(&r, &d);
  double tau[ROBOT_MAX_CABLES] = {0}, res[ROBOT_MAX_DOF] = {0};
  tau[0] = 3000.0;
  CatenarySol sol[ROBOT_MAX_CABLES];
  int bad = -1, it = 0;
  assert_int_equal(spatial_cat_solve(&r, &d, tau, NULL, sol, &bad, &it), 0);
  spatial_cat_wrench(&r, &d, sol, res);
  double ex[3], ez[3], F_A[3], F_B[3];
  spatial_cat_frame(&r, &d, 0, ex, ez);
  catenary_forces(&sol[0], ex, ez, F_A, F_B);
  for (int k = 0; k < 3; k++) assert_close(res[k], -F_B[k], 1e-12);
  double m[3] = {d.rB[0][1] * F_B[2] - d.rB[0][2] * F_B[1], d.rB[0][2] * F_B[0] - d.rB[0][0] * F_B[2],
                 d.rB[0][0] * F_B[1] - d.rB[0][1] * F_B[0]};
  for (int k = 0; k < 3; k++) assert_close(res[3 + k], -m[k], 1e-12);
  for (int k = 6; k < 12; k++) assert_true(res[k] == 0.0);   /* the other body: not touched */
  assert_close(hypot(sol[0].H, sol[0].V_A), 3000.0, 1e-12);
  /* a push is a slack cable at its least tension, no failure */
  tau[0] = -50.0;
  assert_int_equal(spatial_cat_solve(&r, &d, tau, NULL, sol, &bad, &it), 0);
  assert_int_equal(sol[0].slack, 1);
  /* a tension that is not a number: a failure naming the cable, not a value */
  r.cable[5].model = ROBOT_CABLE_CATENARY;
  r.cable[5].EA = 1e6;
  tau[0] = 3000.0;
  tau[5] = NAN;
  SpatialPlant p;
  splant_init(&p, &r);
  double res2[ROBOT_MAX_DOF];
  assert_int_equal(splant_residual(&p, &r, &d, tau, NULL, res2), -1);
  assert_int_equal(p.bad, 5);
}

/* the structured Jacobian of the catenary wrenches (fixed tensions) equals central differences
 * over both bodies' positions and rotation vectors, for a ground-anchored and a body-anchored
 * catenary */
static void catenary_jacobian_is_the_finite_difference(void **state) {
  (void)state;
  uint64_t rng = 5;
  Robot r;
  SpatialData d, e;
  fixture_robot(&r, &rng);
  int cats[2] = {0, 9};
  for (int k = 0; k < 2; k++) {
    r.cable[cats[k]].model = ROBOT_CABLE_CATENARY;
    r.cable[cats[k]].EA = 2e5;
    r.cable[cats[k]].rho = 1.5;
  }
  spatial_home(&r, &d);
  spatial_kinematics(&r, &d);
  double tau[ROBOT_MAX_CABLES] = {0}, J[ROBOT_MAX_DOF * ROBOT_MAX_DOF] = {0};
  tau[0] = 3000.0;
  tau[9] = 400.0;
  CatenarySol sol[ROBOT_MAX_CABLES];
  int bad, it, n = 12;
  assert_int_equal(spatial_cat_solve(&r, &d, tau, NULL, sol, &bad, &it), 0);
  assert_true(!sol[0].slack && !sol[9].slack);
  spatial_cat_jacobian(&r, &d, sol, J);
  for (int c = 0; c < n; c++) {
    double rp[ROBOT_MAX_DOF], rm[ROBOT_MAX_DOF], h = 1e-5;
    for (int sgn = 0; sgn < 2; sgn++) {
      double *out = sgn ? rm : rp, step = sgn ? -h : h, dq[4], rv[3] = {0, 0, 0};
      e = d;
      int j = c / 6, k = c % 6;
      if (k < 3) e.p[j][k] += step;
      else {
        rv[k - 3] = step;
        spatial_quat_from_rotvec(rv, dq);
        spatial_quat_mul(dq, d.q[j], e.q[j]);
      }
      spatial_kinematics(&r, &e);
      CatenarySol s2[ROBOT_MAX_CABLES];
      assert_int_equal(spatial_cat_solve(&r, &e, tau, sol, s2, &bad, &it), 0);
      memset(out, 0, sizeof(double) * (size_t)n);
      spatial_cat_wrench(&r, &e, s2, out);
    }
    for (int a = 0; a < n; a++) assert_close((rp[a] - rm[a]) / (2 * h), J[a * n + c], 1e-5 * 3000.0);
  }
}

/* the linearised end forces (IDA's Jacobian columns) are exact to first order in both bodies' poses
 * and the tensions, for a ground-anchored and a body-anchored catenary: moving along a random
 * direction by e, the error against solving again falls as e^2 (a tenth of e, a hundredth of the
 * error) */
static void linearised_wrench_is_first_order_exact(void **state) {
  (void)state;
  uint64_t rng = 9;
  Robot r;
  SpatialData d, e;
  fixture_robot(&r, &rng);
  int cats[2] = {0, 9};
  for (int k = 0; k < 2; k++) {
    r.cable[cats[k]].model = ROBOT_CABLE_CATENARY;
    r.cable[cats[k]].EA = 2e5;
    r.cable[cats[k]].rho = 1.5;
  }
  assert_true(r.cable[9].anchor != ROBOT_GROUND);
  spatial_home(&r, &d);
  spatial_kinematics(&r, &d);
  double tau[ROBOT_MAX_CABLES] = {0}, dir[12], dtau[2];
  tau[0] = 3000.0;
  tau[9] = 400.0;
  CatenarySol sol[ROBOT_MAX_CABLES], s2[ROBOT_MAX_CABLES];
  SpatialCatLin lin[ROBOT_MAX_CABLES];
  int bad = -1, it;
  assert_int_equal(spatial_cat_solve(&r, &d, tau, NULL, sol, &bad, &it), 0);
  spatial_cat_linearize_q(&r, &d, NULL, sol, tau, lin);
  for (int k = 0; k < 12; k++) dir[k] = test_uniform(&rng, -1.0, 1.0);
  dtau[0] = test_uniform(&rng, -1.0, 1.0);
  dtau[1] = test_uniform(&rng, -1.0, 1.0);
  double err[2];
  for (int m = 0; m < 2; m++) {
    double step = m ? 1e-3 : 1e-2, t2[ROBOT_MAX_CABLES], a[12] = {0}, b[12] = {0};
    e = d;
    for (int j = 0; j < 2; j++) {
      double rv[3], dq[4];
      for (int k = 0; k < 3; k++) {
        e.p[j][k] += step * dir[6 * j + k];
        rv[k] = 0.01 * step * dir[6 * j + 3 + k];
      }
      spatial_quat_from_rotvec(rv, dq);
      spatial_quat_mul(dq, d.q[j], e.q[j]);
    }
    spatial_kinematics(&r, &e);
    memcpy(t2, tau, sizeof t2);
    t2[0] += 100.0 * step * dtau[0];
    t2[9] += 100.0 * step * dtau[1];
    assert_int_equal(spatial_cat_solve(&r, &e, t2, sol, s2, &bad, &it), 0);
    spatial_cat_wrench(&r, &e, s2, a);
    spatial_cat_wrench_lin(&r, &e, lin, t2, b);
    err[m] = 0.0;
    for (int k = 0; k < 12; k++) err[m] = fmax(err[m], fabs(a[k] - b[k]));
    assert_true(b[6] != 0.0 || b[7] != 0.0);   /* the anchor body carries F_A */
  }
  assert_true(err[0] > 0.0 && err[1] < 0.02 * err[0]);
}

/* the LAR on catenaries starts at rest at the closed loop's own equilibrium: there the static
 * residual with the controller's tensions of t = 0 vanishes; a rigid robot starts on the
 * trajectory */
static void lar_catenary_starts_at_equilibrium(void **state) {
  (void)state;
  static SpatialDef def;
  char err[512] = "";
  if (codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &def, err, sizeof err)) fail_msg("%s", err);
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  double off[ROBOT_MAX_BODIES], tau0[ROBOT_MAX_CABLES];
  assert_int_equal(ssim_start_state(s, off, tau0), 1);
  const SpatialFrame *fr = ssim_frame(s);
  const Robot *r = &def.robot;
  SpatialData d;
  memset(&d, 0, sizeof d);
  for (int j = 0; j < r->n_bodies; j++) {
    memcpy(d.p[j], fr->p[j], sizeof d.p[j]);
    memcpy(d.q[j], fr->q[j], sizeof d.q[j]);
    assert_close(off[j], sqrt(fr->err_pos[j][0] * fr->err_pos[j][0] + fr->err_pos[j][1] * fr->err_pos[j][1] +
                              fr->err_pos[j][2] * fr->err_pos[j][2]), 1e-12);
  }
  spatial_kinematics(r, &d);
  spatial_velocity(r, &d);
  SpatialTarget g;
  static SctlWork w;
  SctlOut co;
  ssim_desired(&def, 0.0, &g);
  assert_int_equal(sctl_init(&w, r), 0);
  assert_int_equal(sctl_control(r, &d, def.gains, &def.ctrl, def.resolver, def.tau_pre, &g, &w, &co), 0);
  double F[ROBOT_MAX_DOF], res[ROBOT_MAX_DOF];
  ssim_disturbances(&def, 0.0, F);
  SpatialPlant p;
  splant_init(&p, r);
  assert_int_equal(splant_residual(&p, r, &d, co.tau, F, res), 0);
  for (int k = 0; k < 6 * r->n_bodies; k++) assert_true(fabs(res[k]) < 1e-3);   /* N, N m; weights ~3e4 N */
  for (int i = 0; i < r->n_cables; i++) assert_close(tau0[i], co.tau[i], 1e-9);
  /* a frame's catenaries from a guess at its own d and tau (the controller's, cable_model robot)
   * in no Newton step; from the integration's last solve 5 cm away in some */
  CatenarySol at_d[ROBOT_MAX_CABLES], fs[ROBOT_MAX_CABLES];
  memcpy(at_d, p.sol, sizeof at_d);
  SpatialData d2 = d;
  d2.p[0][0] += 0.05;
  spatial_kinematics(r, &d2);
  spatial_velocity(r, &d2);
  assert_int_equal(splant_residual(&p, r, &d2, co.tau, F, res), 0);
  assert_int_equal(splant_solve_frame(&p, r, &d, co.tau, at_d, fs), 0);
  int most = 0;
  for (int i = 0; i < r->n_cables; i++) {
    if (r->cable[i].model != ROBOT_CABLE_CATENARY) continue;
    assert_int_equal(fs[i].iterations, 0);
    assert_close(fs[i].L0, at_d[i].L0, 1e-9 * at_d[i].L0);
  }
  assert_int_equal(splant_solve_frame(&p, r, &d, co.tau, NULL, fs), 0);
  for (int i = 0; i < r->n_cables; i++) most = fs[i].iterations > most ? fs[i].iterations : most;
  assert_true(most > 0);
  /* the LCM leaves its desired pose (the gust's mean and the sag), a few cm, not metres */
  assert_true(off[0] > 1e-3 && off[0] < 1.0);
  /* the frame has every tether's solution, taut, its tension at A the applied one */
  for (int i = 0; i < r->n_cables; i++) {
    if (r->cable[i].model != ROBOT_CABLE_CATENARY) continue;
    assert_close(fr->cat[i].T_A, fr->tau[i], 1e-9);
    assert_true(fr->cat[i].T_B > fr->cat[i].T_A && !fr->cat[i].slack);
  }
  sctl_free(&w);
  /* deterministic: a reset starts over at the same equilibrium and gives the same run, bit for bit */
  assert_int_equal(ssim_advance(s, 0.5), 0);
  SpatialFrame first = *ssim_frame(s);
  assert_int_equal(ssim_reset(s), 0);
  double off2[ROBOT_MAX_BODIES], tau2[ROBOT_MAX_CABLES];
  assert_int_equal(ssim_start_state(s, off2, tau2), 1);
  assert_memory_equal(off, off2, sizeof(double) * (size_t)r->n_bodies);
  assert_int_equal(ssim_advance(s, 0.5), 0);
  const SpatialFrame *again = ssim_frame(s);
  assert_memory_equal(first.p, again->p, sizeof first.p);
  assert_memory_equal(first.tau, again->tau, sizeof first.tau);
  assert_memory_equal(first.cat, again->cat, sizeof first.cat);
  assert_true(first.stats.steps == again->stats.steps && first.cat_iterations_max == again->cat_iterations_max);
  ssim_destroy(s);
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &def, err, sizeof err)) fail_msg("%s", err);
  if (!(s = ssim_create(&def, err, sizeof err))) fail_msg("%s", err);
  assert_int_equal(ssim_start_state(s, off, tau0), 0);
  assert_true(ssim_frame(s)->n_cat == 0);
  ssim_destroy(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(weightless_catenary_is_the_massless_rod),
      cmocka_unit_test(heavy_catenary_wrench_is_minus_F_B),
      cmocka_unit_test(catenary_jacobian_is_the_finite_difference),
      cmocka_unit_test(linearised_wrench_is_first_order_exact),
      cmocka_unit_test(lar_catenary_starts_at_equilibrium),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
