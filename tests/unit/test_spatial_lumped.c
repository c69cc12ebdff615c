/* Lumped-mass cables in the closed loop (server/sim/spatial_lumped.c, spatial_sim_lumped.c):
 * the LAR on eight lumped tethers starts at the relaxed lines (the winch law, the end forces of
 * the catenary of the same length), a lumped cable on a winch that rides the moving LCM follows
 * its tension through the LAR scenario, 200 segments stay finite, a failure names the cable. */
#include "testutil.h"

#include "codec/codec.h"
#include "model/catenary.h"
#include "sim/spatial_sim.h"

static void load(const char *scenario, const char *robot, SpatialDef *def) {
  char err[2048];
  static Robot r;
  if (codec_load_spatial_scenario_file(scenario, def, err, sizeof err)) fail_msg("%s", err);
  if (codec_load_robot_file(robot, &r, err, sizeof err)) fail_msg("%s", err);
  def->robot = r;
}

static double norm3(const double *x) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

static void lar_lumped_starts_relaxed(void **state) {
  (void)state;
  static SpatialDef def;
  char err[2048];
  load("scenarios/lar-spatial.json", "robots/lar-lumped.json", &def);
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  const SpatialFrame *f = ssim_frame(s);
  assert_int_equal(f->n_lump, 8);
  for (int i = 0; i < 8; i++) {
    assert_close(f->lump_TA[i], f->tau[i], 1e-9);   /* the winch law: the first segment holds tau */
    /* the catenary of the same unstretched length between the same ends: the force on B */
    double ex[3], ez[3], x, z, FA[3], FB[3];
    CatenarySol c;
    catenary_frame(f->A[i], f->B[i], def.robot.gravity, ex, ez, &x, &z);
    assert_int_equal(catenary_solve_length(x, z, 0.215 * 9.81, 1e7, f->lump_L0[i], NULL, &c), 0);
    catenary_forces(&c, ex, ez, FA, FB);
    double d[3] = {f->lump_FB[i][0] - FB[0], f->lump_FB[i][1] - FB[1], f->lump_FB[i][2] - FB[2]};
    assert_true(norm3(d) < 0.005 * norm3(FB));
    assert_true(f->lump_sag[i] > 40.0 && f->lump_sag[i] < 70.0);   /* the heavy-sag regime, ~56 m */
  }
  printf("  start: sag %.2f m, L0 %.3f m\n", f->lump_sag[0], f->lump_L0[0]);
  ssim_destroy(s);
}

/* the LAR scenario with a lumped CPM cable whose winch rides the LCM: as the rigid run, and the
 * first segment carries the delivered tension all along */
static void winch_on_a_moving_body(void **state) {
  (void)state;
  static SpatialDef def, rig;
  char err[2048];
  load("scenarios/lar-spatial.json", "robots/lar-cpm-lumped.json", &def);
  load("scenarios/lar-spatial.json", "robots/lar-spatial.json", &rig);
  SpatialSim *s = ssim_create(&def, err, sizeof err), *r = ssim_create(&rig, err, sizeof err);
  assert_non_null(s);
  assert_non_null(r);
  int i = 8;   /* the first CPM cable */
  assert_int_equal(def.robot.cable[i].model, ROBOT_CABLE_LUMPED);
  double e = 0, er = 0, worst = 0;
  for (int k = 1; k <= 150; k++) {
    if (ssim_advance(s, 0.1 * k) || ssim_advance(r, 0.1 * k)) fail_msg("%s %s", ssim_error(s), ssim_error(r));
    const SpatialFrame *f = ssim_frame(s);
    worst = fmax(worst, fabs(f->lump_TA[i] - f->tau[i]) / f->tau[i]);
    e = fmax(e, norm3(f->err_pos[1]));
    er = fmax(er, norm3(ssim_frame(r)->err_pos[1]));
  }
  printf("  CPM error %.3f mm (rigid %.3f mm), winch law off by %.2e\n", 1e3 * e, 1e3 * er, worst);
  assert_true(worst < 1e-9);
  assert_true(fabs(e - er) < 0.05 * er);
  ssim_destroy(s);
  ssim_destroy(r);
}

/* the start in the design wind (scenarios/lar-wind.json; issue 22: "start from the catenary
 * profile at rest, relaxed to the lumped equilibrium"): the start state of a sim in that wind,
 * its offsets (m), tensions and residual */
static void wind_start(const SpatialDef *def, double *off, double *tau, double res[2]) {
  char err[2048];
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(ssim_start_state(s, off, tau), 1);
  assert_int_equal(ssim_start_residual(s, &res[0], &res[1]), 1);
  ssim_destroy(s);
}

/* the start in the design wind is the lumped lines' own equilibrium, not their catenary twin's
 * (which a failed Newton on the lines fell back to): the closed loop's rows and every node's force
 * vanish there, and a rounding-level change of the wind, a gain or the desired pose moves it by
 * no more than that Newton's tolerance (before, one could switch it by a metre) */
static void wind_start_is_the_lumped_rest(void **state) {
  (void)state;
  static SpatialDef def, cat, pert;
  double off[ROBOT_MAX_BODIES], tau[ROBOT_MAX_CABLES], res[2], offc[ROBOT_MAX_BODIES], tauc[ROBOT_MAX_CABLES], resc[2];
  load("scenarios/lar-wind.json", "robots/lar-lumped.json", &def);
  load("scenarios/lar-wind.json", "robots/lar-catenary.json", &cat);
  wind_start(&def, off, tau, res);
  wind_start(&cat, offc, tauc, resc);
  double m = 0.0;
  for (int j = 0; j < def.robot.n_bodies; j++) m = fmax(m, def.robot.body[j].mass);
  printf("  design wind: LCM %.3f mm from home (catenary twin %.3f mm); residual: bodies %.2e N, nodes %.2e N\n",
         1e3 * off[0], 1e3 * offc[0], res[0], res[1]);
  assert_true(res[0] <= 1e-9 * 10.0 * m);   /* the start's Newton tolerance (of the weights' scale) */
  assert_true(res[1] <= 1e-9 * 50000.0);                    /* each line's: 1e-9 of its tension */
  int slack = 0;
  for (int i = 0; i < 8; i++) slack += tau[i] == 0.0;
  assert_true(slack >= 1);   /* the case that failed: a tether the controller asks nothing of */
  assert_true(fabs(off[0] - offc[0]) > 1e-3);   /* its own pose, not the twin's */
  for (int k = 0; k < 3; k++) {   /* one ulp of the mean wind, of the LCM's kp, of the desired height */
    pert = def;
    if (k == 0) pert.dist[0].gust.mean[0] = nextafter(pert.dist[0].gust.mean[0], 20.0);
    if (k == 1) pert.gains[0].kp[0] = nextafter(pert.gains[0].kp[0], 1e9);
    if (k == 2)
      for (int w = 0; w < pert.move.n; w++) pert.move.p[w][0][2] = nextafter(pert.move.p[w][0][2], 1e9);
    double o2[ROBOT_MAX_BODIES], t2[ROBOT_MAX_CABLES], r2[2], dt = 0.0;
    wind_start(&pert, o2, t2, r2);
    for (int i = 0; i < def.robot.n_cables; i++) dt = fmax(dt, fabs(t2[i] - tau[i]));
    printf("  one ulp (%s): start moves %.2e m, tensions %.2e N\n", k == 0 ? "wind" : k == 1 ? "kp" : "height",
           fabs(o2[0] - off[0]), dt);
    assert_true(fabs(o2[0] - off[0]) < 1e-8 && fabs(o2[1] - off[1]) < 1e-8);
    assert_true(dt < 1e-4);
  }
}

static void two_hundred_segments(void **state) {
  (void)state;
  static SpatialDef def;
  char err[2048];
  load("scenarios/lar-spatial.json", "robots/lar-cpm-lumped.json", &def);
  def.robot.cable[8].segments = 200;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  for (int k = 1; k <= 20; k++)
    if (ssim_advance(s, 0.1 * k)) fail_msg("%s", ssim_error(s));
  const SpatialFrame *f = ssim_frame(s);
  assert_true(isfinite(f->lump_TB[8]) && isfinite(f->lump_sag[8]) && isfinite(f->p[1][0]));
  printf("  N = 200: %ld steps in 2 s, T_B %.1f N\n", f->stats.steps, f->lump_TB[8]);
  ssim_destroy(s);
}

static void failure_names_the_cable(void **state) {
  (void)state;
  static SpatialDef def;
  char err[2048];
  load("scenarios/lar-spatial.json", "robots/lar-lumped.json", &def);
  def.max_steps = 3;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(ssim_advance(s, 5.0), -1);
  printf("  %s\n", ssim_error(s));
  assert_non_null(strstr(ssim_error(s), "largest lumped-line row: node "));
  assert_non_null(strstr(ssim_error(s), " of cables["));
  ssim_destroy(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(lar_lumped_starts_relaxed),
      cmocka_unit_test(winch_on_a_moving_body),
      cmocka_unit_test(wind_start_is_the_lumped_rest),
      cmocka_unit_test(two_hundred_segments),
      cmocka_unit_test(failure_names_the_cable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
