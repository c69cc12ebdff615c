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
      cmocka_unit_test(two_hundred_segments),
      cmocka_unit_test(failure_names_the_cable),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
