/* Tests of server/sim/trajectory.c: analytic derivatives against finite differences, exact
 * waypoints, holding outside the waypoint times, the paper's run, and traj_check. */
#include "testutil.h"

#include <string.h>

#include "sim/trajectory.h"

#define PI 3.14159265358979323846

/* n waypoints at random increasing times with random poses */
static Trajectory random_traj(uint64_t *rng, int n) {
  Trajectory tr;
  memset(&tr, 0, sizeof tr);
  tr.n = n;
  double t = test_uniform(rng, -2.0, 2.0);
  for (int i = 0; i < n; i++) {
    tr.w[i].t = t;
    t += test_uniform(rng, 0.5, 5.0);
    for (int j = 0; j < 3; j++) {
      tr.w[i].X[j] = test_uniform(rng, -3.0, 3.0);
      tr.w[i].x[j] = test_uniform(rng, -3.0, 3.0);
    }
  }
  return tr;
}

static void test_derivatives_match_finite_differences(void **state) {
  (void)state;
  uint64_t rng = 7;
  const double h = 1e-5;
  int checked = 0;
  for (int r = 0; r < 20; r++) {
    Trajectory tr = random_traj(&rng, 2 + r % 5);
    double t0 = tr.w[0].t, t1 = tr.w[tr.n - 1].t;
    for (int s = 0; s < 200; s++) {
      double t = test_uniform(&rng, t0, t1);
      /* central differences across a waypoint see the kink in qdd: stay clear of them */
      int near = 0;
      for (int i = 0; i < tr.n; i++)
        if (fabs(t - tr.w[i].t) < 10 * h) near = 1;
      if (near) continue;
      double q[6], qd[6], qdd[6], qp[6], qm[6], qdp[6], qdm[6];
      traj_eval(&tr, t, q, qd, qdd);
      traj_eval(&tr, t + h, qp, qdp, NULL);
      traj_eval(&tr, t - h, qm, qdm, NULL);
      for (int j = 0; j < 6; j++) {
        assert_close(qd[j], (qp[j] - qm[j]) / (2 * h), 1e-7);
        assert_close(qdd[j], (qdp[j] - qdm[j]) / (2 * h), 1e-7);
      }
      checked++;
    }
  }
  assert_true(checked > 3500);
}

static void test_waypoints_are_exact_with_zero_velocity(void **state) {
  (void)state;
  uint64_t rng = 11;
  Trajectory tr = random_traj(&rng, 6);
  for (int i = 0; i < tr.n; i++) {
    double q[6], qd[6];
    traj_eval(&tr, tr.w[i].t, q, qd, NULL);
    for (int j = 0; j < 3; j++) {
      assert_true(q[j] == tr.w[i].X[j]);
      assert_true(q[3 + j] == tr.w[i].x[j]);
    }
    for (int j = 0; j < 6; j++) assert_true(qd[j] == 0.0);
  }
}

static void test_segment_midpoint_and_end_accelerations(void **state) {
  (void)state;
  uint64_t rng = 13;
  Trajectory tr = random_traj(&rng, 4);
  for (int i = 0; i + 1 < tr.n; i++) {
    const Waypoint *a = &tr.w[i], *b = &tr.w[i + 1];
    double T = b->t - a->t, q[6], qd[6], qdd[6];
    /* s(1/2) = 1/2, s'(1/2) = 3/2 / T, s''(1/2) = 0 */
    traj_eval(&tr, a->t + 0.5 * T, q, qd, qdd);
    for (int j = 0; j < 3; j++) {
      assert_close(q[j], 0.5 * (a->X[j] + b->X[j]), 1e-14);
      assert_close(q[3 + j], 0.5 * (a->x[j] + b->x[j]), 1e-14);
      assert_close(qd[j], 1.5 * (b->X[j] - a->X[j]) / T, 1e-13);
      assert_close(qdd[j], 0.0, 1e-12);
    }
    /* s''(0) = 6 / T^2 at the start of the segment */
    traj_eval(&tr, a->t, NULL, NULL, qdd);
    for (int j = 0; j < 3; j++) assert_close(qdd[3 + j], 6.0 * (b->x[j] - a->x[j]) / (T * T), 1e-13);
  }
}

static void test_holds_outside_the_waypoints(void **state) {
  (void)state;
  uint64_t rng = 17;
  Trajectory tr = random_traj(&rng, 3);
  const double ts[] = {tr.w[0].t - 100.0, tr.w[0].t - 1e-9, tr.w[2].t + 1e-9, tr.w[2].t + 1e6};
  for (int k = 0; k < 4; k++) {
    const Waypoint *w = k < 2 ? &tr.w[0] : &tr.w[2];
    double q[6], qd[6], qdd[6];
    memset(qd, 0xff, sizeof qd);
    memset(qdd, 0xff, sizeof qdd);
    traj_eval(&tr, ts[k], q, qd, qdd);
    for (int j = 0; j < 3; j++) {
      assert_true(q[j] == w->X[j]);
      assert_true(q[3 + j] == w->x[j]);
    }
    for (int j = 0; j < 6; j++) {
      assert_true(qd[j] == 0.0);
      assert_true(qdd[j] == 0.0);
    }
  }
  /* a single waypoint holds everywhere */
  tr.n = 1;
  double q[6], qd[6];
  traj_eval(&tr, tr.w[0].t + 3.0, q, qd, NULL);
  assert_true(q[4] == tr.w[0].x[1]);
  assert_true(qd[4] == 0.0);
}

static void test_paper_trajectory(void **state) {
  (void)state;
  Trajectory tr = traj_paper();
  char err[128];
  assert_int_equal(traj_check(&tr, err, sizeof err), 0);
  assert_int_equal(tr.n, 2);
  double q[6], qd[6], qdd[6];
  traj_eval(&tr, 0.0, q, qd, qdd);
  for (int j = 0; j < 6; j++) assert_true(q[j] == 0.0);
  /* s''(0) = 6 / T^2 = 0.06 1/s^2 on the 1 m legs */
  assert_close(qdd[0], 0.06, 1e-14);
  assert_close(qdd[5], 0.06 * (-5.0 * PI / 180.0), 1e-14);
  traj_eval(&tr, 5.0, q, qd, qdd);
  double mid[6] = {0.5, 0.5, -2.5 * PI / 180.0, 0.5, 0.5, -2.5 * PI / 180.0};
  for (int j = 0; j < 6; j++) assert_close(q[j], mid[j], 1e-15);
  assert_close(qd[1], 0.15, 1e-14);   /* 1.5 m / 10 s peak speed */
  traj_eval(&tr, 12.0, q, qd, qdd);
  double end[6] = {1.0, 1.0, -5.0 * PI / 180.0, 1.0, 1.0, -5.0 * PI / 180.0};
  for (int j = 0; j < 6; j++) {
    assert_close(q[j], end[j], 1e-15);
    assert_true(qd[j] == 0.0 && qdd[j] == 0.0);
  }
}

static void test_check_rejects_bad_trajectories(void **state) {
  (void)state;
  struct { int which; const char *expect; } cases[] = {
    {0, "traj.n"},
    {1, "traj.n"},
    {2, "traj.waypoints[2].t: times must increase"},
    {3, "traj.waypoints[1].t: times must increase"},
    {4, "traj.waypoints[3].t: must be finite"},
    {5, "traj.waypoints[0].X[2]: must be finite"},
    {6, "traj.waypoints[1].x[0]: must be finite"},
  };
  uint64_t rng = 19;
  Trajectory good = random_traj(&rng, 4);
  char err[160];
  assert_int_equal(traj_check(&good, err, sizeof err), 0);
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    Trajectory tr = good;
    switch (cases[c].which) {
    case 0: tr.n = 0; break;
    case 1: tr.n = TRAJ_MAX_WAYPOINTS + 1; break;
    case 2: tr.w[2].t = tr.w[1].t; break;
    case 3: tr.w[1].t = tr.w[0].t - 1.0; break;
    case 4: tr.w[3].t = NAN; break;
    case 5: tr.w[0].X[2] = INFINITY; break;
    case 6: tr.w[1].x[0] = NAN; break;
    }
    err[0] = '\0';
    assert_int_equal(traj_check(&tr, err, sizeof err), -1);
    if (!strstr(err, cases[c].expect)) fail_msg("case %zu: got \"%s\", want \"%s\"", c, err, cases[c].expect);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_derivatives_match_finite_differences),
    cmocka_unit_test(test_waypoints_are_exact_with_zero_velocity),
    cmocka_unit_test(test_segment_midpoint_and_end_accelerations),
    cmocka_unit_test(test_holds_outside_the_waypoints),
    cmocka_unit_test(test_paper_trajectory),
    cmocka_unit_test(test_check_rejects_bad_trajectories),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
