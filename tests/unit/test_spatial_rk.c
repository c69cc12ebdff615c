/* Tests of server/sim/spatial_sim_rk.c, the fixed-step explicit integrators (solver.method rk2,
 * rk4): their order of accuracy against IDA at tight tolerances on the paper robot and the LAR,
 * a trajectory that does not depend on where it is sampled nor on interrupted advances,
 * ssim_state at the sim's time, the automatic step on lumped lines (the scheme's stability bound
 * times 0.9, a larger step refused naming solver.dt), MoorDyn's winch law and slack segments
 * under rk2, a failure naming the lumped line that went bad, and bad solver keys in both
 * scenario forms. */
#include "testutil.h"

#include <stdlib.h>

#include "codec/codec.h"
#include "model/lumped.h"
#include "sim/spatial_sim.h"
#include "lar_fixture.h"

static void load(const char *scenario, const char *robot, SpatialDef *def) {
  char err[2048];
  static Robot r;
  if (codec_load_spatial_scenario_file(scenario, def, err, sizeof err)) fail_msg("%s", err);
  if (!robot) return;
  if (codec_load_robot_file(robot, &r, err, sizeof err)) fail_msg("%s", err);
  def->robot = r;
}

static double norm3(const double *x) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

/* the bodies' positions at the n samples k T / n, k = 1..n */
#define NS 20
typedef struct Track {
  double p[NS][ROBOT_MAX_BODIES][3];
} Track;

static void track(const SpatialDef *def, SimMethod m, double dt, double T, Track *out) {
  static SpatialDef d;
  char err[2048];
  d = *def;
  d.method = m;
  d.dt = dt;
  SpatialSim *s = ssim_create(&d, err, sizeof err);
  if (!s) fail_msg("%s", err);
  for (int k = 1; k <= NS; k++) {
    if (ssim_advance(s, T * k / NS)) fail_msg("%s", ssim_error(s));
    memcpy(out->p[k - 1], ssim_frame(s)->p, sizeof out->p[0]);
  }
  ssim_destroy(s);
}

static double track_diff(const Track *a, const Track *b, int nb) {
  double e = 0;
  for (int k = 0; k < NS; k++)
    for (int j = 0; j < nb; j++) {
      double d[3] = {a->p[k][j][0] - b->p[k][j][0], a->p[k][j][1] - b->p[k][j][1], a->p[k][j][2] - b->p[k][j][2]};
      e = fmax(e, norm3(d));
    }
  return e;
}

/* the error at dt and dt / 2 against IDA at rtol 1e-11 falls by at least ratio */
static void order_on(SpatialDef *def, double T, SimMethod m, double dt, double ratio) {
  static Track ref, a, b;
  def->rtol = 1e-11;
  def->atol = 1e-12;
  track(def, SIM_METHOD_IDA, 0, T, &ref);
  track(def, m, dt, T, &a);
  track(def, m, dt / 2, T, &b);
  double ea = track_diff(&ref, &a, def->robot.n_bodies), eb = track_diff(&ref, &b, def->robot.n_bodies);
  printf("  %s %s, %g s: error %.3g m at dt %g s, %.3g m at dt / 2: %.1fx (ideal %d)\n", def->name,
         m == SIM_METHOD_RK4 ? "rk4" : "rk2", T, ea, dt, eb, ea / eb, m == SIM_METHOD_RK4 ? 16 : 4);
  assert_true(ea / eb >= ratio);
  assert_true(eb < 1e-4);
}

static void order_of_accuracy(void **state) {
  (void)state;
  static SpatialDef lar, paper;
  static SimDef p;
  char err[2048];
  load("scenarios/lar-spatial.json", NULL, &lar);
  order_on(&lar, 2.0, SIM_METHOD_RK4, 0.04, 12.0);
  order_on(&lar, 2.0, SIM_METHOD_RK2, 0.02, 3.0);
  /* the paper robot with softer gains (omega 2 rad/s, zeta 1: K_P = K_D = 4 x mass or inertia):
   * the paper's K_D = 1e8 on 2500 kg puts eigenvalues at -3.5e4 / s (rk4 stable below 7.9e-5 s,
   * where its error is below IDA's at rtol 1e-11) */
  if (codec_load_scenario_file("scenarios/paper.json", &p, err, sizeof err) || ssim_def_from_planar(&p, &paper, err, sizeof err))
    fail_msg("%s", err);
  for (int j = 0; j < 2; j++)
    for (int k = 0; k < 6; k++)
      paper.gains[j].kp[k] = paper.gains[j].kd[k] = 4.0 * (k < 3 ? paper.robot.body[j].mass : paper.robot.body[j].inertia[8]);
  order_on(&paper, 3.0, SIM_METHOD_RK4, 0.04, 12.0);
  order_on(&paper, 3.0, SIM_METHOD_RK2, 0.02, 3.0);
  codec_spatial_scenario_free(&lar);
  codec_spatial_scenario_free(&paper);
  codec_scenario_free(&p);
}

/* the same run sampled at 20 Hz, at 7 Hz and in advances cut after every step: the same bits at
 * the whole seconds, and at 20 Hz with and without the cuts */
static void sampling_does_not_matter(void **state) {
  (void)state;
  static SpatialDef def;
  static SpatialFrame at20[3], at7[3], cut[3];
  char err[2048];
  load("scenarios/lar-spatial.json", NULL, &def);
  def.method = SIM_METHOD_RK4;
  def.dt = 0.013;   /* no divisor of a sample interval */
  for (int run = 0; run < 3; run++) {
    SpatialSim *s = ssim_create(&def, err, sizeof err);
    if (!s) fail_msg("%s", err);
    int rate = run == 1 ? 7 : 20;
    long pieces = 0;
    for (int k = 1; k <= 2 * rate; k++) {
      int rc;
      while ((rc = ssim_advance_until(s, (double)k / rate, run == 2 ? 0.0 : INFINITY)) == 1) pieces++;
      if (rc) fail_msg("%s", ssim_error(s));
      if (k % rate == 0) (run == 0 ? at20 : run == 1 ? at7 : cut)[k / rate] = *ssim_frame(s);
    }
    if (run == 2) assert_true(pieces > 100);   /* 2 s / 0.013 s steps, each a cut */
    ssim_destroy(s);
  }
  for (int k = 1; k <= 2; k++) {
    assert_true(at20[k].t == k && at7[k].t == k);
    assert_memory_equal(at20[k].p, at7[k].p, sizeof at20[k].p);
    assert_memory_equal(at20[k].q, at7[k].q, sizeof at20[k].q);
    assert_memory_equal(at20[k].v, at7[k].v, sizeof at20[k].v);
    assert_memory_equal(at20[k].tau, at7[k].tau, sizeof at20[k].tau);
    assert_memory_equal(at20[k].p, cut[k].p, sizeof at20[k].p);
    assert_memory_equal(at20[k].w, cut[k].w, sizeof at20[k].w);
    assert_memory_equal(at20[k].tau, cut[k].tau, sizeof at20[k].tau);
  }
  assert_int_equal(at20[2].stats.steps, at7[2].stats.steps);
  codec_spatial_scenario_free(&def);
}

/* ssim_state after an rk4 advance is the state at the sim's time: its y is the frame's pose
 * (between grid points and on one), near IDA's at tight tolerances, and its y' near IDA's (the
 * interpolant's derivative between grid points, the rate itself on one, where the residual is 0
 * to rounding). It was the start's state, as IDA's vectors the rk path does not write. */
static void state_at_the_sims_time(void **state) {
  (void)state;
  static SpatialDef def, d;
  char err[2048];
  load("scenarios/lar-spatial.json", NULL, &def);
  def.rtol = 1e-11;
  def.atol = 1e-12;
  d = def;
  d.method = SIM_METHOD_RK4;
  d.dt = 0.013;
  SpatialSim *rk = ssim_create(&d, err, sizeof err), *ida = rk ? ssim_create(&def, err, sizeof err) : NULL;
  if (!ida) fail_msg("%s", err);
  enum { NY = 13 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES };
  static const double at[] = {0.5, 77 * 0.013, 1.5, 2.0};   /* the second on the grid */
  double y[NY], yp[NY], yi[NY], ypi[NY], res[NY], ey = 0, ep = 0, big = 0, r_grid = 0;
  for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
    if (ssim_advance(rk, at[k]) || ssim_advance(ida, at[k])) fail_msg("%s %s", ssim_error(rk), ssim_error(ida));
    int n = ssim_state(rk, y, yp);
    assert_int_equal(n, ssim_state(ida, yi, ypi));
    const SpatialFrame *f = ssim_frame(rk);
    assert_true(f->t == at[k]);
    for (int j = 0; j < d.robot.n_bodies; j++) {
      assert_memory_equal(y + 13 * j, f->p[j], 3 * sizeof(double));
      assert_memory_equal(y + 13 * j + 3, f->q[j], 4 * sizeof(double));
    }
    for (int i = 0; i < n; i++) {
      ey = fmax(ey, fabs(y[i] - yi[i]));
      ep = fmax(ep, fabs(yp[i] - ypi[i]));
      big = fmax(big, fabs(ypi[i]));
    }
    if (k == 1) {
      assert_int_equal(ssim_residual(rk, at[k], y, yp, res), 0);
      for (int i = 0; i < n; i++) r_grid = fmax(r_grid, fabs(res[i]));
    }
  }
  printf("  rk4 dt 0.013 s vs IDA at 1e-11: state %.3g, rates %.3g of the largest rate %.3g; residual on the grid "
         "%.3g\n", ey, ep, big, r_grid);
  assert_true(ey < 1e-5);
  assert_true(ep < 1e-4 * big);
  assert_true(r_grid < 1e-6);
  ssim_destroy(rk);
  ssim_destroy(ida);
  codec_spatial_scenario_free(&def);
}

/* the automatic step is 0.9 x the smallest bound of the lines' stiffest modes, at the start's
 * unstretched lengths (ssim_step_info, the frame's lump_L0); 1.5 x the bound is refused */
static void automatic_step_on_lumped_lines(void **state) {
  (void)state;
  static SpatialDef def;
  char err[2048];
  load("scenarios/lar-spatial.json", "robots/lar-lumped.json", &def);
  for (int m = SIM_METHOD_RK2; m <= SIM_METHOD_RK4; m++) {
    def.method = (SimMethod)m;
    def.dt = 0;
    SpatialSim *s = ssim_create(&def, err, sizeof err);
    if (!s) fail_msg("%s", err);
    SsimStepInfo in;
    ssim_step_info(s, &in);
    const SpatialFrame *f = ssim_frame(s);
    double bound = INFINITY;
    for (int i = 0; i < def.robot.n_cables; i++) {
      if (def.robot.cable[i].model != ROBOT_CABLE_LUMPED) continue;
      LumpedLine ln;
      lumped_line(&def.robot, i, &ln);
      bound = fmin(bound, lumped_step_bound_rk(&ln, f->lump_L0[i] / ln.n, m == SIM_METHOD_RK4 ? 4 : 2, NULL));
    }
    printf("  %s: bound %.6g s (cables[%d]), dt %.6g s\n", m == SIM_METHOD_RK4 ? "rk4" : "rk2", in.bound, in.bound_cable,
           in.dt);
    assert_true(fabs(in.bound - bound) <= 1e-12 * bound);
    assert_true(in.dt == 0.9 * in.bound);
    assert_int_equal(def.robot.cable[in.bound_cable].model, ROBOT_CABLE_LUMPED);
    if (m == SIM_METHOD_RK2) assert_true(fabs(in.bound - 0.00755) < 5e-5);   /* bench_lumped's figure */
    ssim_destroy(s);
    def.dt = 1.5 * bound;
    assert_null(ssim_create(&def, err, sizeof err));
    printf("  %s\n", err);
    assert_true(strncmp(err, "solver.dt: ", 11) == 0);
    assert_non_null(strstr(err, "stability bound"));
    assert_non_null(strstr(err, "cables["));
  }
  /* a robot without lumped cables: the closed loop's bound (test_spatial_rk_loop) */
  load("scenarios/lar-spatial.json", NULL, &def);
  def.method = SIM_METHOD_RK2;
  def.dt = 0;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  SsimStepInfo in;
  ssim_step_info(s, &in);
  /* the LAR's bound 0.2 s is stable, not accurate: the step is the output interval */
  assert_true(in.bound_loop == 1 && in.bound_cable == -1 && 0.9 * in.bound > 0.01 && in.dt == 1.0 / def.output_rate);
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

/* test_spatial_lumped's winch on a moving body under rk2 at the automatic step: the first
 * segment carries the delivered tension, the CPM error is the rigid run's within 5 % */
static void winch_law_under_rk2(void **state) {
  (void)state;
  static SpatialDef def, rig;
  char err[2048];
  load("scenarios/lar-spatial.json", "robots/lar-cpm-lumped.json", &def);
  load("scenarios/lar-spatial.json", "robots/lar-spatial.json", &rig);
  def.method = SIM_METHOD_RK2;
  SpatialSim *s = ssim_create(&def, err, sizeof err), *r = ssim_create(&rig, err, sizeof err);
  assert_non_null(s);
  assert_non_null(r);
  int i = 8;
  double e = 0, er = 0, worst = 0;
  for (int k = 1; k <= 150; k++) {
    if (ssim_advance(s, 0.1 * k) || ssim_advance(r, 0.1 * k)) fail_msg("%s %s", ssim_error(s), ssim_error(r));
    const SpatialFrame *f = ssim_frame(s);
    worst = fmax(worst, fabs(f->lump_TA[i] - f->tau[i]) / f->tau[i]);
    e = fmax(e, norm3(f->err_pos[1]));
    er = fmax(er, norm3(ssim_frame(r)->err_pos[1]));
  }
  printf("  rk2: CPM error %.3f mm (rigid, IDA %.3f mm), winch law off by %.2e, %ld steps\n", 1e3 * e, 1e3 * er, worst,
         ssim_frame(s)->stats.steps);
  assert_true(worst < 1e-9);
  assert_true(fabs(e - er) < 0.05 * er);
  ssim_destroy(s);
  ssim_destroy(r);
  codec_spatial_scenario_free(&def);
  codec_spatial_scenario_free(&rig);
}

/* the design wind on lumped tethers under rk2 for 15 s, where the LCM is lost and segments go
 * slack and taut: the end tensions never negative (a segment never pushes), segments seen slack
 * (chord shorter than l0), everything finite */
static void slack_segments_under_rk2(void **state) {
  (void)state;
  static SpatialDef def;
  char err[2048];
  load("scenarios/lar-wind.json", "robots/lar-lumped.json", &def);
  def.method = SIM_METHOD_RK2;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  long slack = 0;
  double tmin = INFINITY;
  for (int k = 1; k <= 300; k++) {
    if (ssim_advance(s, 0.05 * k)) fail_msg("%s", ssim_error(s));
    const SpatialFrame *f = ssim_frame(s);
    for (int i = 0; i < def.robot.n_cables; i++) {
      if (def.robot.cable[i].model != ROBOT_CABLE_LUMPED) continue;
      int n = def.robot.cable[i].segments;
      double l0 = f->lump_L0[i] / n;
      assert_true(isfinite(f->lump_TA[i]) && isfinite(f->lump_TB[i]));
      tmin = fmin(tmin, fmin(f->lump_TA[i], f->lump_TB[i]));
      for (int a = 0; a < n; a++) {
        const double *p = f->lump_shape[f->lump_at[i] + a], *q = f->lump_shape[f->lump_at[i] + a + 1];
        double d[3] = {q[0] - p[0], q[1] - p[1], q[2] - p[2]};
        slack += norm3(d) < l0;
      }
    }
  }
  printf("  rk2 in the wind, 15 s: %ld slack segment samples, least end tension %.3g N\n", slack, tmin);
  assert_true(tmin >= 0);
  assert_true(slack > 0);
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

/* a state that is not finite stops the run with a message naming the method, the time and the
 * lumped line whose nodes went bad, and what to do (the automatic step was stable only at the
 * start's motion): a wind of 1e120 m/s from 0.1 s (the drag on a node, ~0.5 u^2 N on 11 kg,
 * outruns the LCM's, ~95 u^2 N on its mass) */
static void a_blown_line_is_named(void **state) {
  (void)state;
  static SpatialDef def;
  char err[2048];
  lar_wind_lumped(&def, 0.1, 1e120);
  def.method = SIM_METHOD_RK2;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  assert_int_equal(ssim_advance(s, 1.0), -1);
  printf("  %s\n", ssim_error(s));
  assert_true(strncmp(ssim_error(s), "rk2 failed at t = ", 18) == 0);
  assert_non_null(strstr(ssim_error(s), "lumped line"));
  assert_non_null(strstr(ssim_error(s), "cables["));
  assert_non_null(strstr(ssim_error(s), "the automatic step (0.9 x the stability bound at the start) has no margin"));
  assert_non_null(strstr(ssim_error(s), "solver.dt, or solver.method \"ida\""));
  assert_true(ssim_frame(s)->failed);
  assert_int_equal(ssim_advance(s, 2.0), -1);   /* failed until a restart */
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

/* solver.method and solver.dt read from a scenario: bad ones named */
static void bad_solver_keys(void **state) {
  (void)state;
  static const struct { const char *solver, *starts; } bad[] = {
      {"{\"method\": \"euler\"}", "solver.method"},
      {"{\"method\": 2}", "solver.method"},
      {"{\"dt\": -1}", "solver.dt"},
      {"{\"dt\": \"small\"}", "solver.dt"},
      {"{\"dt\": 1e400}", "solver.dt"},
  };
  char *text = NULL, err[2048];
  size_t len = 0;
  if (codec_read_file("scenarios/lar-spatial.json", "scenarios/lar-spatial.json", &text, &len, err, sizeof err)) fail_msg("%s", err);
  for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
    cJSON *doc = cJSON_Parse(text);
    assert_non_null(doc);
    cJSON_ReplaceItemInObject(doc, "solver", cJSON_Parse(bad[k].solver));
    static SpatialDef def;
    assert_int_equal(codec_spatial_scenario_from_json(doc, &def, "scenarios", err, sizeof err), -1);
    printf("  %s: %s\n", bad[k].solver, err);
    assert_non_null(strstr(err, bad[k].starts));
    cJSON_Delete(doc);
  }
  /* and a good one, read back */
  cJSON *doc = cJSON_Parse(text);
  cJSON_ReplaceItemInObject(doc, "solver", cJSON_Parse("{\"method\": \"rk4\", \"dt\": 0.01}"));
  static SpatialDef def;
  assert_int_equal(codec_spatial_scenario_from_json(doc, &def, "scenarios", err, sizeof err), 0);
  assert_int_equal(def.method, SIM_METHOD_RK4);
  assert_true(def.dt == 0.01);
  codec_spatial_scenario_free(&def);
  cJSON_Delete(doc);
  free(text);
  /* the short form reads them through the same table */
  if (codec_read_file("scenarios/paper.json", "scenarios/paper.json", &text, &len, err, sizeof err)) fail_msg("%s", err);
  static SimDef p;
  doc = cJSON_Parse(text);
  cJSON_ReplaceItemInObject(doc, "solver", cJSON_Parse("{\"method\": \"rk2\", \"dt\": 5e-5}"));
  assert_int_equal(codec_scenario_from_json(doc, &p, "scenarios", err, sizeof err), 0);
  assert_int_equal(p.method, SIM_METHOD_RK2);
  assert_true(p.dt == 5e-5);
  static SpatialDef sp;
  assert_int_equal(ssim_def_from_planar(&p, &sp, err, sizeof err), 0);
  assert_true(sp.method == SIM_METHOD_RK2 && sp.dt == 5e-5);
  codec_scenario_free(&p);
  codec_spatial_scenario_free(&sp);
  cJSON_ReplaceItemInObject(doc, "solver", cJSON_Parse("{\"method\": \"euler\"}"));
  assert_int_equal(codec_scenario_from_json(doc, &p, "scenarios", err, sizeof err), -1);
  printf("  short form: %s\n", err);
  assert_non_null(strstr(err, "solver.method"));
  cJSON_Delete(doc);
  free(text);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(order_of_accuracy),
      cmocka_unit_test(sampling_does_not_matter),
      cmocka_unit_test(state_at_the_sims_time),
      cmocka_unit_test(automatic_step_on_lumped_lines),
      cmocka_unit_test(winch_law_under_rk2),
      cmocka_unit_test(slack_segments_under_rk2),
      cmocka_unit_test(a_blown_line_is_named),
      cmocka_unit_test(bad_solver_keys),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
