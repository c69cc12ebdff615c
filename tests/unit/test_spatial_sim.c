/* Tests of server/sim/spatial_sim.c and spatial_ctrl.c on the LAR (robots/lar-spatial.json,
 * scenarios/lar-spatial.json): the static-load feedforward holds the robot still with zero error,
 * the quaternion norm stays within 1e-9 of 1, the solution converges with the tolerance, the
 * feasible resolver keeps every tension in its bounds and gives the same motion as the
 * pseudo-inverse while both deliver the asked wrench, PD pulls a displaced robot back, an
 * advance cut by a deadline goes on exactly, and dim-2 robots of other shapes are resolved in
 * the plane's rows, and reset / restart go back to t = 0 without / with the changes
 * made. */
#include "testutil.h"

#include "codec/codec.h"
#include "sim/spatial_ctrl.h"
#include "sim/spatial_sim.h"
#include "spatial_fixture.h"
#include "lar_fixture.h"

static SpatialDef lar;

static int setup(void **state) { return (void)state, lar_load(&lar); }
static int teardown(void **state) { return (void)state, lar_free(&lar); }

static double norm3(const double x[3]) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

/* run def to t, sampling at 10 Hz; the largest errors and tension range seen */
typedef struct Seen {
  double pos[2], rot[2], tau_lo, tau_hi, drift;
  SpatialFrame last;
} Seen;

static void run(const SpatialDef *def, double T, Seen *seen) {
  char err[1024];
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  memset(seen, 0, sizeof *seen);
  seen->tau_lo = INFINITY;
  seen->tau_hi = -INFINITY;
  for (int k = 1; k <= (int)(T * 10 + 0.5); k++) {
    if (ssim_advance(s, k / 10.0)) fail_msg("%s", ssim_error(s));
    const SpatialFrame *f = ssim_frame(s);
    for (int j = 0; j < 2; j++) {
      seen->pos[j] = fmax(seen->pos[j], norm3(f->err_pos[j]));
      seen->rot[j] = fmax(seen->rot[j], norm3(f->err_rot[j]));
    }
    for (int i = 0; i < def->robot.n_cables; i++) {
      seen->tau_lo = fmin(seen->tau_lo, f->tau[i]);
      seen->tau_hi = fmax(seen->tau_hi, f->tau[i]);
    }
    seen->drift = fmax(seen->drift, f->quat_drift);
  }
  seen->last = *ssim_frame(s);
  ssim_destroy(s);
}

static void static_feedforward_holds_the_robot_still(void **state) {
  (void)state;
  static SpatialDef def;
  def = lar;
  def.n_dist = 0;
  for (int j = 0; j < 2; j++) memcpy(def.move.p[1][j], def.move.p[0][j], sizeof def.move.p[1][j]), memset(def.move.rot[1][j], 0, sizeof def.move.rot[1][j]);
  Seen seen;
  run(&def, 5.0, &seen);
  for (int j = 0; j < 2; j++) {
    assert_true(seen.pos[j] < 1e-9);
    assert_true(seen.rot[j] < 1e-12);
  }
  assert_true(seen.tau_lo > 0);   /* the lift keeps every cable taut */
}

static void quaternion_norm_stays_unit_and_tolerance_converges(void **state) {
  (void)state;
  static SpatialDef fine;
  Seen a, b;
  run(&lar, 15.0, &a);
  fine = lar;
  fine.rtol = fine.atol = 1e-10;
  run(&fine, 15.0, &b);
  assert_true(a.drift < 1e-9);
  assert_true(b.drift < 1e-9);
  /* the scenario's rtol 1e-8, atol 1e-6 against 1e-10: error maxima to 1e-5, positions to 1 um */
  for (int j = 0; j < 2; j++) {
    assert_close(a.pos[j], b.pos[j], 1e-5);
    assert_close(a.rot[j], b.rot[j], 1e-5);
    for (int k = 0; k < 3; k++) assert_true(fabs(a.last.p[j][k] - b.last.p[j][k]) < 1e-6);
  }
}

static void feasible_resolver_keeps_bounds_and_the_motion(void **state) {
  (void)state;
  static SpatialDef def;
  Seen p, f;
  run(&lar, 15.0, &p);
  def = lar;
  def.resolver = SIM_RESOLVER_FEASIBLE;
  run(&def, 15.0, &f);
  assert_true(f.tau_lo >= fmin(def.tau_pre[0], def.tau_pre[1]) - 1e-6);
  assert_true(f.tau_hi <= 5e4 + 1e-6);
  assert_int_equal(f.last.infeasible, 0);
  /* both resolvers give the asked wrench, so the bodies move alike */
  for (int j = 0; j < 2; j++)
    for (int k = 0; k < 3; k++) assert_close(p.last.p[j][k], f.last.p[j][k], 1e-6);
}

static void pd_pulls_a_displaced_robot_back(void **state) {
  (void)state;
  static SpatialDef def;
  def = lar;
  def.n_dist = 0;
  /* desired pose 0.1 m east of where it starts and held from t = 0: a step the PD must close */
  for (int j = 0; j < 2; j++) {
    memcpy(def.move.p[1][j], def.move.p[0][j], sizeof def.move.p[1][j]);
    memset(def.move.rot[1][j], 0, sizeof def.move.rot[1][j]);
  }
  def.move.t[1] = 0.5;
  def.move.p[1][0][0] += 0.1;
  def.move.p[1][1][0] += 0.1;
  Seen seen;
  run(&def, 15.0, &seen);
  assert_true(norm3(seen.last.err_pos[0]) < 0.01 * 0.1);
  assert_true(norm3(seen.last.err_pos[1]) < 0.01 * 0.1);
  assert_close(seen.last.p[0][0], 0.1, 1e-3);
}

/* 1500 advances of 10 ms and one of 15 s give the same state bit for bit (replayable) */
static void sampling_does_not_change_the_solution(void **state) {
  (void)state;
  char err[1024];
  SpatialSim *a = ssim_create(&lar, err, sizeof err), *b = ssim_create(&lar, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  for (int k = 1; k <= 1500; k++) assert_int_equal(ssim_advance(a, k / 100.0), 0);
  assert_int_equal(ssim_advance(b, 15.0), 0);
  const SpatialFrame *fa = ssim_frame(a), *fb = ssim_frame(b);
  assert_memory_equal(fa->p, fb->p, sizeof fa->p);
  assert_memory_equal(fa->q, fb->q, sizeof fa->q);
  assert_memory_equal(fa->tau, fb->tau, sizeof fa->tau);
  ssim_destroy(a);
  ssim_destroy(b);
}

/* an advance cut by deadlines already passed (every few steps) goes on where it stopped: the
 * same state bit for bit as one uninterrupted advance */
static void an_interrupted_advance_goes_on_exactly(void **state) {
  (void)state;
  char err[1024];
  SpatialSim *a = ssim_create(&lar, err, sizeof err), *b = ssim_create(&lar, err, sizeof err);
  int rc, cuts = 0;
  assert_non_null(a);
  assert_non_null(b);
  while ((rc = ssim_advance_until(a, 15.0, 0.0)) == 1) {
    assert_true(ssim_frame(a)->t < 15.0);
    cuts++;
  }
  assert_int_equal(rc, 0);
  assert_true(cuts > 10);
  assert_int_equal(ssim_advance(b, 15.0), 0);
  const SpatialFrame *fa = ssim_frame(a), *fb = ssim_frame(b);
  assert_true(fa->t == 15.0);
  assert_memory_equal(fa->p, fb->p, sizeof fa->p);
  assert_memory_equal(fa->q, fb->q, sizeof fa->q);
  assert_memory_equal(fa->v, fb->v, sizeof fa->v);
  assert_memory_equal(fa->tau, fb->tau, sizeof fa->tau);
  assert_int_equal(fa->stats.steps, fb->stats.steps);
  ssim_destroy(a);
  ssim_destroy(b);
}

/* a change made where a deadline cut the advance (after a slice of IDA steps, at a step's own
 * time) is the change a replay makes when it reaches that time as an output: the live room
 * and `mmsim run --replay` go on bit for bit alike (test_server_spatial_csv.py, under ASan,
 * where the deadlines cut often) */
static void a_change_where_a_deadline_cut_is_the_replays_change(void **state) {
  (void)state;
  char err[1024];
  SpatialSim *a = ssim_create(&lar, err, sizeof err), *b = ssim_create(&lar, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  SpatialGains g = lar.gains[0];
  for (int k = 0; k < 6; k++) g.kp[k] *= 1.5;
  int changes = 0;
  for (int cut = 0; cut < 40; cut++) {
    assert_int_equal(ssim_advance_until(a, 15.0, 0.0), 1);
    if (cut % 8 != 7) continue;
    double tc = ssim_frame(a)->t;         /* a step's time: neither an output nor a breakpoint */
    assert_int_equal(ssim_advance(b, tc), 0);
    assert_true(ssim_frame(b)->t == tc);
    assert_memory_equal(ssim_frame(a)->p, ssim_frame(b)->p, sizeof ssim_frame(a)->p);
    g.kd[changes % 6] *= 1.1;
    assert_int_equal(ssim_set_gains(a, 0, &g, err, sizeof err), 0);
    assert_int_equal(ssim_set_gains(b, 0, &g, err, sizeof err), 0);
    changes++;
  }
  assert_int_equal(ssim_advance(a, 15.0), 0);
  assert_int_equal(ssim_advance(b, 15.0), 0);
  const SpatialFrame *fa = ssim_frame(a), *fb = ssim_frame(b);
  assert_int_equal(changes, 5);
  assert_memory_equal(fa->p, fb->p, sizeof fa->p);
  assert_memory_equal(fa->q, fb->q, sizeof fa->q);
  assert_memory_equal(fa->v, fb->v, sizeof fa->v);
  assert_memory_equal(fa->tau, fb->tau, sizeof fa->tau);
  ssim_destroy(a);
  ssim_destroy(b);
}

/* dim-2 robots of other shapes (2 x 6, a chain of three): the resolvers work in the plane's rows
 * (fx, fy, mz per body) where W W^T over all six rows would be singular: the pseudo-inverse
 * and the tension LP both give tensions whose wrench -W tau is the one asked, the LP's within
 * the bounds */
static void planar_robots_resolve_in_their_rows(void **state) {
  (void)state;
  static const int shapes[2][3] = {{6, 6, 0}, {5, 4, 4}};
  uint64_t rng = 5;
  int solved_lp = 0;
  for (int sh = 0; sh < 2; sh++) {
    static Robot r;
    static SpatialData d;
    static SctlWork w;
    static SctlOut out;
    int nb = sh ? 3 : 2, rows[ROBOT_MAX_DOF], na;
    fixture_planar_chain(&r, nb, shapes[sh], &rng);
    for (int i = 0; i < r.n_cables; i++) r.cable[i].rho = 0.1;   /* cables the bounds can carry */
    na = spatial_dof_rows(&r, rows);
    assert_int_equal(sctl_init(&w, &r), 0);
    for (int trial = 0; trial < 20; trial++) {
      SpatialGains g[ROBOT_MAX_BODIES];
      SpatialTarget des;
      double tau_pre[ROBOT_MAX_BODIES] = {0}, Wm[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
      int nc = r.n_cables;
      fixture_planar_state(&r, &d, &rng);
      spatial_kinematics(&r, &d);
      spatial_velocity(&r, &d);
      spatial_wrench_matrix(&r, &d, Wm);
      memset(&des, 0, sizeof des);
      for (int j = 0; j < nb; j++) {
        memset(&g[j], 0, sizeof g[j]);
        g[j].kp[0] = g[j].kp[1] = 100, g[j].kp[5] = 1000;
        for (int k = 0; k < 3; k++) des.p[j][k] = d.p[j][k] + (k < 2 ? test_uniform(&rng, -1, 1) : 0);
        des.q[j][0] = 1.0;
      }
      for (int res = 0; res < 2; res++) {
        SimResolver which = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
        for (int i = 0; i < nc; i++) r.cable[i].tau_min = res ? 0 : -1e5;
        static const SpatialController pd;
        assert_int_equal(sctl_control(&r, &d, g, &pd, which, tau_pre, &des, &w, &out), 0);
        if (res && out.infeasible) continue;
        solved_lp += res;
        for (int a = 0; a < na; a++) {
          double v = 0;
          for (int i = 0; i < nc; i++) v -= Wm[rows[a] * nc + i] * out.tau_cmd[i];
          assert_close(v, out.wrench[rows[a]], 1e-8);
        }
        for (int i = 0; res && i < nc; i++) assert_true(out.tau_cmd[i] >= -1e-6 && out.tau_cmd[i] <= 1e5 + 1e-6);
      }
    }
    sctl_free(&w);
  }
  assert_true(solved_lp >= 20);   /* most poses have tensions >= 0 in bounds */
}

/* new gains, the LP, a disturbance, then reset: the run is a fresh one's; restart keeps them */
static void reset_and_restart(void **state) {
  (void)state;
  char err[1024];
  SpatialSim *a = ssim_create(&lar, err, sizeof err), *b = ssim_create(&lar, err, sizeof err);
  assert_non_null(a);
  assert_non_null(b);
  SpatialGains g = lar.gains[1];
  g.kp[0] *= 2;
  Disturbance d = {.kind = DIST_STEP, .target = DIST_MICRO, .six = 1, .start = 0.5, .scale = 1, .F = {50, 0, 0}};
  assert_int_equal(ssim_advance(a, 1.0), 0);
  assert_int_equal(ssim_set_gains(a, 1, &g, err, sizeof err), 0);
  assert_int_equal(ssim_set_resolver(a, SIM_RESOLVER_FEASIBLE, err, sizeof err), 0);
  assert_int_equal(ssim_add_disturbance(a, &d, err, sizeof err), 0);
  assert_int_equal(ssim_set_gains(a, 2, &g, err, sizeof err), -1);     /* no body 2 */
  assert_int_equal(ssim_advance(a, 1.5), 0);
  assert_int_equal(ssim_restart(a), 0);
  assert_true(ssim_frame(a)->t == 0.0);
  assert_int_equal(ssim_def(a)->n_dist, lar.n_dist + 1);
  assert_true(ssim_def(a)->resolver == SIM_RESOLVER_FEASIBLE && ssim_def(a)->gains[1].kp[0] == g.kp[0]);
  assert_int_equal(ssim_reset(a), 0);
  assert_int_equal(ssim_def(a)->n_dist, lar.n_dist);
  assert_int_equal(ssim_advance(a, 1.0), 0);
  assert_int_equal(ssim_advance(b, 1.0), 0);
  assert_memory_equal(ssim_frame(a)->p, ssim_frame(b)->p, sizeof ssim_frame(a)->p);
  assert_memory_equal(ssim_frame(a)->tau, ssim_frame(b)->tau, sizeof ssim_frame(a)->tau);
  ssim_destroy(a);
  ssim_destroy(b);
}

/* a change at t = 0.1 + ... + 0.1 (0.7999999999999999), then an advance to the sample time 0.8:
 * IDA refuses an output a rounding error after its restart; the advance still arrives */
static void an_advance_a_rounding_error_after_a_change_arrives(void **state) {
  (void)state;
  char err[1024];
  SpatialSim *a = ssim_create(&lar, err, sizeof err);
  assert_non_null(a);
  double t = 0;
  for (int k = 0; k < 8; k++) assert_int_equal(ssim_advance(a, t += 0.1), 0);
  assert_true(t < 0.8);
  assert_int_equal(ssim_set_resolver(a, SIM_RESOLVER_FEASIBLE, err, sizeof err), 0);
  assert_int_equal(ssim_advance(a, 0.8), 0);
  assert_true(ssim_frame(a)->t == 0.8);
  assert_int_equal(ssim_advance(a, 0.9), 0);
  assert_false(ssim_frame(a)->failed);
  ssim_destroy(a);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(static_feedforward_holds_the_robot_still),
    cmocka_unit_test(quaternion_norm_stays_unit_and_tolerance_converges),
    cmocka_unit_test(feasible_resolver_keeps_bounds_and_the_motion),
    cmocka_unit_test(pd_pulls_a_displaced_robot_back),
    cmocka_unit_test(sampling_does_not_change_the_solution),
    cmocka_unit_test(an_interrupted_advance_goes_on_exactly),
    cmocka_unit_test(a_change_where_a_deadline_cut_is_the_replays_change),
    cmocka_unit_test(planar_robots_resolve_in_their_rows),
    cmocka_unit_test(reset_and_restart),
    cmocka_unit_test(an_advance_a_rounding_error_after_a_change_arrives),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
