/* The closed-loop simulator (paper §5.2) on the paper's short form, which runs on the generic
 * model (ssim_def_from_planar): physics checks independent of the controller (against the
 * paper's closed-form planar equations, model/), the stepping API (changes between steps,
 * reset, failures) and the stiffness that asks for IDA. */
#include "model_fixture.h"

#include <lapacke.h>
#include <string.h>

#include "sim/spatial_sim.h"

/* a definition with no control, no disturbance, holding the central pose */
static SimDef quiet_def(void) {
  SimDef def = sim_default_def();
  for (int i = 0; i < def.n_dist; i++) dist_free(&def.dist[i]);
  def.n_dist = 0;
  memset(def.gains, 0, sizeof def.gains);
  def.traj.n = 1;
  memset(&def.traj.w[0], 0, sizeof def.traj.w[0]);
  return def;
}

static Disturbance step_force(DistTarget target, double start, double duration, double fx, double fy, double tz) {
  Disturbance d;
  memset(&d, 0, sizeof d);
  d.kind = duration > 0 ? DIST_PULSE : DIST_STEP;
  d.target = target;
  d.start = start;
  d.duration = duration;
  d.F[0] = fx;
  d.F[1] = fy;
  d.F[2] = tz;
  d.scale = 1;
  return d;
}

/* the short form's definition on the generic model, as every run and room of it goes
 * (ssim_def_from_planar) */
static SpatialSim *create(const SimDef *def) {
  static SpatialDef sd;
  char err[512];
  if (ssim_def_from_planar(def, &sd, err, sizeof err)) fail_msg("ssim_def_from_planar: %s", err);
  SpatialSim *s = ssim_create(&sd, err, sizeof err);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
  if (!s) fail_msg("ssim_create: %s", err);
  return s;
}

/* the short form's view of the generic state: q = (x, y, phi) of macro then micro, their rates,
 * and the error q_des - q */
typedef struct Planar {
  double q[6], qd[6], err[6];
} Planar;

static Planar planar(const SpatialSim *s) {
  const SpatialFrame *f = ssim_frame(s);
  Planar v;
  for (int j = 0; j < 2; j++) {
    v.q[3 * j] = f->p[j][0];
    v.q[3 * j + 1] = f->p[j][1];
    v.q[3 * j + 2] = 2.0 * atan2(f->q[j][3], f->q[j][0]);
    v.qd[3 * j] = f->v[j][0];
    v.qd[3 * j + 1] = f->v[j][1];
    v.qd[3 * j + 2] = f->w[j][2];
    v.err[3 * j] = f->err_pos[j][0];
    v.err[3 * j + 1] = f->err_pos[j][1];
    v.err[3 * j + 2] = f->err_rot[j][2];
  }
  return v;
}

/* the short form's gains of a stage as the generic rows x, y and about z */
static SpatialGains six(const Gains *g) {
  SpatialGains s;
  memset(&s, 0, sizeof s);
  for (int k = 0; k < 3; k++) {
    s.kp[k < 2 ? k : 5] = g->kp[k];
    s.kd[k < 2 ? k : 5] = g->kd[k];
  }
  return s;
}

/* At rest, with no load and no control, the machine stays exactly at rest. */
static void rest_without_load_stays_at_rest(void **state) {
  (void)state;
  SimDef def = quiet_def();
  SpatialSim *s = create(&def);
  assert_int_equal(ssim_advance(s, 5.0), 0);
  Planar v = planar(s);
  assert_close(ssim_frame(s)->t, 5.0, 1e-15);
  for (int k = 0; k < 6; k++) {
    assert_true(fabs(v.q[k]) < 1e-12);
    assert_true(fabs(v.qd[k]) < 1e-12);
  }
  ssim_destroy(s);
}

/* With massless cables and no control, a constant force F from t0 on accelerates the macro
 * platform as F/M: x = F/(2M) (t - t0)^2 — exact only if IDA stops at the discontinuity. */
static void massless_platform_accelerates_as_F_over_M(void **state) {
  (void)state;
  SimDef def = quiet_def();
  def.params.rho_M = def.params.rho_m = 0;
  def.rtol = 1e-10;
  def.atol = 1e-12;
  def.dist[def.n_dist++] = step_force(DIST_MACRO, 0.7654321, 0, 250.0, -100.0, 0);
  def.dist[def.n_dist++] = step_force(DIST_MICRO, 0.25, 1.0, 5.0, 0, 0);   /* a pulse */
  SpatialSim *s = create(&def);
  for (int n = 1; n <= 30; n++) {
    double t = 0.1 * n;
    assert_int_equal(ssim_advance(s, t), 0);
    Planar v = planar(s);
    double dt = fmax(0.0, t - 0.7654321);
    assert_close(v.q[0], 0.5 * 250.0 / 2500.0 * dt * dt, 1e-8);
    assert_close(v.q[1], -0.5 * 100.0 / 2500.0 * dt * dt, 1e-8);
    /* micro: pushed by 5 N during [0.25, 1.25), coasting afterwards */
    double a = 5.0 / 500.0, t1 = fmin(fmax(t - 0.25, 0.0), 1.0), t2 = fmax(t - 1.25, 0.0);
    assert_close(v.q[3], 0.5 * a * t1 * t1 + a * 1.0 * t2, 1e-8);
  }
  ssim_destroy(s);
}

/* eq (89) solved for q'' as M(q) q'' = F - bias(q, q') with tau = 0 */
static void free_rhs(const Model *m, const double *y, const double F[6], double *ydot) {
  ModelData d;
  memset(&d, 0, sizeof d);
  memcpy(d.q, y, sizeof d.q);
  memcpy(d.qd, y + 6, sizeof d.qd);
  model_kinematics(m, &d);
  model_velocity(m, &d);
  double Mass[36], bias[6], b[6];
  model_mass_bias(m, &d, Mass, bias);
  for (int i = 0; i < 6; i++) b[i] = F[i] - bias[i];
  lapack_int ipiv[6];
  assert_int_equal(LAPACKE_dgesv(LAPACK_ROW_MAJOR, 6, 1, Mass, 6, ipiv, b, 1), 0);
  for (int i = 0; i < 6; i++) {
    ydot[i] = y[6 + i];
    ydot[6 + i] = b[i];
  }
}

/* A free motion with heavy cables, integrated by IDA, agrees with a classical RK4 integration
 * of M(q) q'' = F - bias(q, q') at a tiny fixed step to 1e-6. */
static void ida_agrees_with_explicit_rk4(void **state) {
  (void)state;
  SimDef def = quiet_def();
  def.params.rho_M *= 20;       /* make the velocity-dependent cable terms matter */
  def.params.rho_m *= 200;
  def.rtol = 1e-10;
  def.atol = 1e-12;
  double F[6] = {400, -300, 2000, 6, 4, -3};
  def.dist[def.n_dist++] = step_force(DIST_MACRO, 0, 0, F[0], F[1], F[2]);
  def.dist[def.n_dist++] = step_force(DIST_MICRO, 0, 0, F[3], F[4], F[5]);
  SpatialSim *s = create(&def);
  assert_int_equal(ssim_advance(s, 3.0), 0);
  Planar v = planar(s);

  Model m;
  model_init(&m, &def.params);
  double y[12] = {0}, k1[12], k2[12], k3[12], k4[12], yt[12];
  const double h = 1e-3;
  for (int n = 0; n < 3000; n++) {
    free_rhs(&m, y, F, k1);
    for (int i = 0; i < 12; i++) yt[i] = y[i] + 0.5 * h * k1[i];
    free_rhs(&m, yt, F, k2);
    for (int i = 0; i < 12; i++) yt[i] = y[i] + 0.5 * h * k2[i];
    free_rhs(&m, yt, F, k3);
    for (int i = 0; i < 12; i++) yt[i] = y[i] + h * k3[i];
    free_rhs(&m, yt, F, k4);
    for (int i = 0; i < 12; i++) y[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  for (int k = 0; k < 6; k++) {
    assert_close(v.q[k], y[k], 1e-6);
    assert_close(v.qd[k], y[6 + k], 1e-6);
  }
  /* and the motion is not trivial */
  assert_true(fabs(y[0]) > 0.05 && fabs(y[2]) > 1e-3);
  ssim_destroy(s);
}

static double macro_err(const SpatialSim *s) { Planar v = planar(s); return hypot(v.err[0], v.err[1]); }

/* A 2 kN pulse on the macro platform: the error rises while it acts, then decays. */
static void pulse_disturbance_error_rises_then_decays(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  for (int i = 0; i < def.n_dist; i++) dist_free(&def.dist[i]);
  def.n_dist = 0;
  def.traj.n = 1;
  def.dist[def.n_dist++] = step_force(DIST_MACRO, 1.0, 2.0, 2000, 0, 0);
  SpatialSim *s = create(&def);
  assert_int_equal(ssim_advance(s, 1.0), 0);
  double e0 = macro_err(s);
  assert_int_equal(ssim_advance(s, 3.0), 0);
  double peak = macro_err(s);
  assert_int_equal(ssim_advance(s, 40.0), 0);
  double later = macro_err(s);
  assert_true(e0 < 1e-12);
  assert_true(peak > 1e-5);            /* F/K_D * 2 s = 4e-5 m, under K_D = 1e8 */
  assert_true(later < 0.8 * peak);     /* decays with K_P/K_D = 0.01 /s */
  ssim_destroy(s);
}

/* Gains changed mid-run change the response from that moment on, not before. */
static void gains_changed_mid_run_change_the_response(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  SpatialSim *a = create(&def), *b = create(&def);
  assert_int_equal(ssim_advance(a, 2.0), 0);
  assert_int_equal(ssim_advance(b, 2.0), 0);
  Planar pa = planar(a), pb = planar(b);
  assert_memory_equal(pa.q, pb.q, sizeof pa.q);
  Gains g = {{1e6, 1e6, 1e6}, {1e7, 1e7, 1e7}};
  SpatialGains sg = six(&g);
  char err[256];
  assert_int_equal(ssim_set_gains(b, SIM_MACRO, &sg, err, sizeof err), 0);
  assert_int_equal(ssim_advance(a, 6.0), 0);
  assert_int_equal(ssim_advance(b, 6.0), 0);
  double ea = macro_err(a), eb = macro_err(b);
  assert_true(eb > 3 * ea);            /* a tenth of the damping: the gust pushes it further */
  /* bad gains are refused and change nothing */
  Gains bad = {{-1, 0, 0}, {0, 0, 0}};
  sg = six(&bad);
  assert_int_equal(ssim_set_gains(b, SIM_MICRO, &sg, err, sizeof err), -1);
  assert_non_null(strstr(err, "kp"));
  assert_close(ssim_def(b)->gains[SIM_MICRO].kp[0], 1e5, 0);
  ssim_destroy(a);
  ssim_destroy(b);
}

/* Reset returns the exact initial state; two simulators side by side do not interact. */
static void reset_returns_the_initial_state(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  SpatialSim *s = create(&def), *other = create(&def);
  Planar f0 = planar(s);
  assert_int_equal(ssim_advance(s, 3.0), 0);
  assert_int_equal(ssim_advance(other, 1.5), 0);
  Planar f3 = planar(s);
  assert_int_equal(ssim_reset(s), 0);
  Planar fr = planar(s);
  assert_true(ssim_frame(s)->t == 0.0);
  assert_memory_equal(fr.q, f0.q, sizeof f0.q);
  assert_memory_equal(fr.qd, f0.qd, sizeof f0.qd);
  assert_int_equal(ssim_advance(s, 3.0), 0);
  fr = planar(s);
  assert_memory_equal(fr.q, f3.q, sizeof f3.q);   /* deterministic replay */
  ssim_destroy(s);
  ssim_destroy(other);
}

/* A step budget that cannot be met ends in a failure that names the flag, keeps the last
 * good state, and a reset brings the simulator back. */
static void solver_failure_is_reported_and_recoverable(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  def.max_steps = 3;
  SpatialSim *s = create(&def);
  int rc = 0;
  double t = 0;
  for (int n = 1; n <= 100 && rc == 0; n++) rc = ssim_advance(s, t = 0.5 * n);
  assert_int_equal(rc, -1);
  assert_non_null(strstr(ssim_error(s), "IDA_TOO_MUCH_WORK"));
  const SpatialFrame *f = ssim_frame(s);
  Planar v = planar(s);
  assert_true(f->failed);
  assert_true(f->t < t);
  for (int k = 0; k < 6; k++) assert_true(isfinite(v.q[k]));
  assert_int_equal(ssim_advance(s, t + 1), -1);   /* stays failed */
  assert_int_equal(ssim_reset(s), 0);
  assert_false(ssim_frame(s)->failed);
  assert_true(ssim_frame(s)->t == 0.0);
  assert_string_equal(ssim_error(s), "");
  ssim_destroy(s);
}

/* A force that drives the micro platform onto its anchors ends the run with a message. */
static void leaving_the_workspace_fails_cleanly(void **state) {
  (void)state;
  SimDef def = quiet_def();
  def.dist[def.n_dist++] = step_force(DIST_MICRO, 0, 0, 1e5, 0, 0);
  SpatialSim *s = create(&def);
  int rc = 0;
  for (int n = 1; n <= 300 && rc == 0; n++) rc = ssim_advance(s, 0.1 * n);
  assert_int_equal(rc, -1);
  assert_non_null(strstr(ssim_error(s), "micro left the workspace"));
  Planar v = planar(s);
  assert_true(ssim_frame(s)->t < 1.0);             /* 8 m at 200 m/s^2 takes 0.28 s */
  assert_true(hypot(v.q[3], v.q[4]) < 8.0);
  ssim_destroy(s);
}

/* The printed gains make the closed loop stiff: the linearization at the start has a fast
 * mode near K_D/M = 4e4 /s and a slow one near K_P/K_D = 1e-2 /s (the reason for an implicit
 * integrator, §5.2). */
static void closed_loop_is_stiff(void **state) {
  (void)state;
  static SpatialDef sd;
  static SsimLinear lin;
  char err[256];
  SimDef def = sim_default_def();
  assert_int_equal(ssim_def_from_planar(&def, &sd, err, sizeof err), 0);
  assert_int_equal(ssim_linearize(&sd, &lin, err, sizeof err), 0);
  assert_int_equal(2 * lin.n_dof + lin.n_winch, 12);
  double *A = lin.A, wr[12], wi[12];
  assert_int_equal(LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'N', 12, A, 12, wr, wi, NULL, 1, NULL, 1), 0);
  double fast = 0, slow = INFINITY;
  for (int i = 0; i < 12; i++) {
    assert_true(wr[i] < 1e-9);        /* stable */
    double mag = hypot(wr[i], wi[i]);
    fast = fmax(fast, mag);
    slow = fmin(slow, mag);
  }
  assert_true(fast > 1e4);
  assert_true(slow < 2e-2);
  assert_true(fast / slow > 1e6);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
}

/* The paper scenario with the tension-feasible resolver: no cable is ever asked to push, the
 * tensions stay within [tau_min, tau_max], and the tracking is that of the pseudo-inverse
 * (both resolvers give the platforms the same PD wrench). With pinv, cables push. */
static void feasible_resolver_keeps_every_cable_taut(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  SpatialSim *pinv = create(&def);
  def.resolver = SIM_RESOLVER_FEASIBLE;
  SpatialSim *feas = create(&def);
  double max_diff = 0, min_tau[2] = {INFINITY, INFINITY}, max_err = 0;
  for (int n = 1; n <= 1500; n++) {
    assert_int_equal(ssim_advance(pinv, 0.01 * n), 0);
    assert_int_equal(ssim_advance(feas, 0.01 * n), 0);
    const SpatialFrame *b = ssim_frame(feas);
    Planar pa = planar(pinv), pb = planar(feas);
    for (int k = 0; k < 6; k++) max_diff = fmax(max_diff, fabs(pa.q[k] - pb.q[k]));
    for (int i = 0; i < 8; i++) {
      assert_false(b->push[i]);
      min_tau[i / 4] = fmin(min_tau[i / 4], b->tau[i]);
      assert_true(b->tau[i] <= (i < 4 ? 5000.0 : 50.0));
    }
    assert_false(b->infeasible);
    max_err = fmax(max_err, hypot(pb.err[3], pb.err[4]));
  }
  assert_true(ssim_frame(feas)->stats.push_time == 0.0);
  assert_true(ssim_frame(pinv)->stats.push_time > 1.0);   /* the paper's resolver pushes */
  assert_true(min_tau[0] >= 100.0 - 1e-9 && min_tau[1] >= 1.0 - 1e-9);
  assert_true(max_diff < 1e-7);                          /* same wrench, same motion */
  assert_true(max_err < 1e-4);                           /* micro error < 0.1 mm, as the paper's */
  ssim_destroy(pinv);
  ssim_destroy(feas);
}

/* The solution does not depend on how often it is sampled: 1500 advances of 10 ms and one
 * advance of 15 s give the same state bit for bit (what makes a live run replayable). */
static void sampling_does_not_change_the_solution(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  SpatialSim *fine = create(&def), *coarse = create(&def);
  for (int n = 1; n <= 1500; n++) assert_int_equal(ssim_advance(fine, 0.01 * n), 0);
  assert_int_equal(ssim_advance(coarse, 15.0), 0);
  Planar a = planar(fine), b = planar(coarse);
  assert_memory_equal(a.q, b.q, sizeof a.q);
  assert_memory_equal(a.qd, b.qd, sizeof a.qd);
  assert_int_equal(ssim_frame(fine)->stats.steps, ssim_frame(coarse)->stats.steps);
  ssim_destroy(fine);
  ssim_destroy(coarse);
}

/* An advance cut by its wall-clock budget after every slice of IDA steps, continued until it
 * arrives, gives the same state, step count and push time as one uninterrupted advance, and
 * the frames on the way show it progressing. */
static void interrupted_advance_equals_one_advance(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  SpatialSim *cut = create(&def), *whole = create(&def);
  int calls = 0, rc;
  double t_prev = 0.0;
  while ((rc = ssim_advance_until(cut, 15.0, 0.0)) == 1) {
    assert_true(ssim_frame(cut)->t > t_prev && ssim_frame(cut)->t < 15.0);
    t_prev = ssim_frame(cut)->t;
    calls++;
  }
  assert_int_equal(rc, 0);
  assert_true(calls > 10);
  assert_int_equal(ssim_advance(whole, 15.0), 0);
  Planar a = planar(cut), b = planar(whole);
  assert_memory_equal(a.q, b.q, sizeof a.q);
  assert_memory_equal(a.qd, b.qd, sizeof a.qd);
  assert_int_equal(ssim_frame(cut)->stats.steps, ssim_frame(whole)->stats.steps);
  assert_true(ssim_frame(cut)->stats.push_time == ssim_frame(whole)->stats.push_time);
  ssim_destroy(cut);
  ssim_destroy(whole);
}

/* Steps of 0.01 s added up (t = 9.99999999999983 where 10 was meant, a hair before the
 * trajectory's breakpoint at 10 s) still stop and restart at the breakpoint: the same state
 * as one advance across it. */
static void summed_steps_still_stop_at_a_breakpoint(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  SpatialSim *summed = create(&def), *whole = create(&def);
  double t = 0.0;
  for (int k = 0; k < 1500; k++) assert_int_equal(ssim_advance(summed, t += 0.01), 0);
  assert_true(t != 15.0);
  assert_int_equal(ssim_advance(summed, 15.0), 0);
  assert_int_equal(ssim_advance(whole, 15.0), 0);
  Planar a = planar(summed), b = planar(whole);
  assert_memory_equal(a.q, b.q, sizeof a.q);
  assert_memory_equal(a.qd, b.qd, sizeof a.qd);
  ssim_destroy(summed);
  ssim_destroy(whole);
}

/* max_steps still bounds the steps toward one output time when the advance is cut into calls. */
static void max_steps_bounds_an_interrupted_advance(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  def.max_steps = 50;
  SpatialSim *s = create(&def);
  int rc;
  while ((rc = ssim_advance_until(s, 15.0, 0.0)) == 1) {}
  assert_int_equal(rc, -1);
  assert_non_null(strstr(ssim_error(s), "IDA_TOO_MUCH_WORK"));
  assert_non_null(strstr(ssim_error(s), "50 steps"));
  ssim_destroy(s);
}

/* a change at t = 0.1 + ... + 0.1 (0.7999999999999999), then an advance to 0.8 (a row's sample
 * time in a room with --record-csv): IDA refuses an output a rounding error after its restart,
 * and the advance still arrives */
static void an_advance_a_rounding_error_after_a_change_arrives(void **state) {
  (void)state;
  char err[1024];
  SimDef d = sim_default_def();
  SpatialSim *s = create(&d);
  double t = 0;
  for (int k = 0; k < 8; k++) assert_int_equal(ssim_advance(s, t += 0.1), 0);
  assert_true(t < 0.8);
  Gains g = d.gains[SIM_MICRO];
  g.kp[0] *= 2;
  SpatialGains sg = six(&g);
  assert_int_equal(ssim_set_gains(s, SIM_MICRO, &sg, err, sizeof err), 0);
  assert_int_equal(ssim_advance(s, 0.8), 0);
  assert_true(ssim_frame(s)->t == 0.8);
  assert_int_equal(ssim_advance(s, 0.9), 0);
  assert_false(ssim_frame(s)->failed);
  ssim_destroy(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(interrupted_advance_equals_one_advance),
    cmocka_unit_test(max_steps_bounds_an_interrupted_advance),
    cmocka_unit_test(summed_steps_still_stop_at_a_breakpoint),
    cmocka_unit_test(rest_without_load_stays_at_rest),
    cmocka_unit_test(massless_platform_accelerates_as_F_over_M),
    cmocka_unit_test(ida_agrees_with_explicit_rk4),
    cmocka_unit_test(pulse_disturbance_error_rises_then_decays),
    cmocka_unit_test(gains_changed_mid_run_change_the_response),
    cmocka_unit_test(reset_returns_the_initial_state),
    cmocka_unit_test(solver_failure_is_reported_and_recoverable),
    cmocka_unit_test(leaving_the_workspace_fails_cleanly),
    cmocka_unit_test(closed_loop_is_stiff),
    cmocka_unit_test(feasible_resolver_keeps_every_cable_taut),
    cmocka_unit_test(sampling_does_not_change_the_solution),
    cmocka_unit_test(an_advance_a_rounding_error_after_a_change_arrives),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
