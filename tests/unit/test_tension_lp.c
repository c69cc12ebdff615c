/* Tests of server/sim/tension_lp.c: the LP finds tensions in bounds that give the wrench
 * whenever some exist (random 12 x 16 problems built around a known solution), prefers low
 * tensions, flags infeasible wrenches and then still respects the bounds; stage by stage (the
 * LAR at home with more wind on the LCM than its tethers can take), an infeasible LCM wrench
 * leaves the CPM's wrench exact, where the one LP moves part of the error onto the CPM. */
#include "testutil.h"

#include <stdio.h>

#include "codec/codec.h"
#include "model/spatial.h"
#include "sim/tension_lp.h"

#define M 12
#define NC 16

static void random_W(double W[M * NC], uint64_t *rng) {
  for (int k = 0; k < M * NC; k++) W[k] = test_uniform(rng, -1, 1);
}

static void lp_finds_tensions_in_bounds_giving_the_wrench(void **state) {
  (void)state;
  uint64_t rng = 31;
  TensionLP *lp = tlp_create(M, NC);
  assert_non_null(lp);
  for (int trial = 0; trial < 200; trial++) {
    double W[M * NC], t0[NC], b[M], lo[NC], hi[NC], wt[NC], tau[NC];
    random_W(W, &rng);
    for (int i = 0; i < NC; i++) {
      lo[i] = 100;
      hi[i] = 5000;
      wt[i] = 1.0 / (hi[i] - lo[i]);
      t0[i] = test_uniform(&rng, 200, 4000);
    }
    for (int k = 0; k < M; k++) {
      b[k] = 0;
      for (int i = 0; i < NC; i++) b[k] += W[k * NC + i] * t0[i];
    }
    assert_int_equal(tlp_solve(lp, W, b, lo, hi, wt, tau), 0);
    double sum = 0, sum0 = 0;
    for (int i = 0; i < NC; i++) {
      assert_true(tau[i] >= lo[i] - 1e-9 && tau[i] <= hi[i] + 1e-9);
      sum += tau[i];
      sum0 += t0[i];
    }
    for (int k = 0; k < M; k++) {
      double v = 0;
      for (int i = 0; i < NC; i++) v += W[k * NC + i] * tau[i];
      assert_close(v, b[k], 1e-7);
    }
    assert_true(sum <= sum0 + 1e-6);   /* the objective: no more tension than the known solution */
  }
  tlp_destroy(lp);
}

static void lp_flags_an_infeasible_wrench_and_keeps_the_bounds(void **state) {
  (void)state;
  uint64_t rng = 37;
  TensionLP *lp = tlp_create(M, NC);
  double W[M * NC], b[M], lo[NC], hi[NC], wt[NC], tau[NC];
  random_W(W, &rng);
  for (int i = 0; i < NC; i++) {
    lo[i] = 100;
    hi[i] = 200;
    wt[i] = 0.01;
  }
  for (int k = 0; k < M; k++) b[k] = 1e6;   /* far beyond what 16 cables of 200 N give */
  assert_int_equal(tlp_solve(lp, W, b, lo, hi, wt, tau), 1);
  for (int i = 0; i < NC; i++) assert_true(tau[i] >= lo[i] - 1e-9 && tau[i] <= hi[i] + 1e-9);
  tlp_destroy(lp);
}

/* the LAR at its home pose: W, and b = the static load plus fx along x on the LCM (b = -wrench
 * asked, as spatial_ctrl.c gives it); bounds as the LP of a run with tau_min 100 / 10 N */
typedef struct Lar {
  Robot r;
  SpatialData d;
  int n, nc, row_stage[ROBOT_MAX_DOF], col_stage[ROBOT_MAX_CABLES];
  double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], load[ROBOT_MAX_DOF];
  double lo[ROBOT_MAX_CABLES], hi[ROBOT_MAX_CABLES], wt[ROBOT_MAX_CABLES];
} Lar;

static void lar_home(Lar *L) {
  char err[256];
  assert_int_equal(codec_load_robot_file("robots/lar-spatial.json", &L->r, err, sizeof err), 0);
  spatial_home(&L->r, &L->d);
  spatial_kinematics(&L->r, &L->d);
  spatial_static_load(&L->r, &L->d, L->load);
  spatial_wrench_matrix(&L->r, &L->d, L->W);
  L->n = spatial_ndof(&L->r);
  L->nc = L->r.n_cables;
  for (int k = 0; k < L->n; k++) L->row_stage[k] = k / 6;
  for (int i = 0; i < L->nc; i++) {
    const RobotCable *c = &L->r.cable[i];
    L->col_stage[i] = c->body;
    L->lo[i] = c->body == 0 ? 100 : 10;
    L->hi[i] = c->tau_max;
    L->wt[i] = 1.0 / (c->tau_max - c->tau_min);
  }
}

/* largest |(W tau - b)_k| over the rows of body j */
static double body_error(const Lar *L, int j, const double *b, const double *tau) {
  double e = 0;
  for (int k = 6 * j; k < 6 * j + 6; k++) {
    double v = -b[k];
    for (int i = 0; i < L->nc; i++) v += L->W[k * L->nc + i] * tau[i];
    e = fmax(e, fabs(v));
  }
  return e;
}

static void stages_keep_the_cpm_exact_when_the_lcm_is_infeasible(void **state) {
  (void)state;
  Lar L;
  lar_home(&L);
  TensionLP *lp = tlp_create(L.n, L.nc);
  TensionStages *st = tlp_stages_create(L.n, L.nc, L.row_stage, L.col_stage);
  assert_non_null(lp);
  assert_non_null(st);
  double b[ROBOT_MAX_DOF], tau[ROBOT_MAX_CABLES];
  /* 15 kN on the LCM is within what the tethers take at home (15.7 kN), 20 kN is not */
  for (int k = 0; k < L.n; k++) b[k] = -L.load[k];
  b[0] += 15000;
  assert_int_equal(tlp_stages_solve(st, L.W, b, L.lo, L.hi, L.wt, tau), 0);
  for (int j = 0; j < 2; j++) assert_true(body_error(&L, j, b, tau) < 1e-6 * 3e4);
  b[0] += 5000;
  /* the one LP: infeasible, and its least error lies partly on the CPM (1.4 kN along y) */
  assert_int_equal(tlp_solve(lp, L.W, b, L.lo, L.hi, L.wt, tau), 1);
  assert_true(body_error(&L, 1, b, tau) > 100);
  /* stage by stage: the CPM's wrench exact, the error on the LCM only */
  assert_int_equal(tlp_stages_solve(st, L.W, b, L.lo, L.hi, L.wt, tau), 1);
  assert_true(body_error(&L, 1, b, tau) < 1e-6 * 3e4);
  assert_true(body_error(&L, 0, b, tau) > 100);
  for (int i = 0; i < L.nc; i++) assert_true(tau[i] >= L.lo[i] - 1e-9 && tau[i] <= L.hi[i] + 1e-9);
  tlp_stages_destroy(st);
  tlp_destroy(lp);
}

/* The design wind's margin (docs/findings.md, "The LAR in its design wind"): the largest steady
 * force along +x or -x on the LCM at home that tensions within the LP's bounds balance with the
 * static load (bisection on the one LP's feasibility), against the aerostat's drag
 * 1/2 rho cd A U^2 of the mean 10 m/s (9.52 kN); the same with the upper limits ten times
 * higher (the net lift, which the tethers' vertical pulls must balance, bounds it, not the
 * limits). Printed for the report (scripts/report_control.sh). */
static void lar_takes_the_mean_drag_but_not_much_more(void **state) {
  (void)state;
  Lar L;
  lar_home(&L);
  TensionLP *lp = tlp_create(L.n, L.nc);
  double b[ROBOT_MAX_DOF], tau[ROBOT_MAX_CABLES], cap[3], hi10[ROBOT_MAX_CABLES];
  for (int i = 0; i < L.nc; i++) hi10[i] = 10 * L.hi[i];
  /* +x, -x, and +x with every upper limit ten times higher */
  for (int side = 0; side < 3; side++) {
    double ok = 0, bad = 2e5;
    for (int it = 0; it < 50; it++) {
      double f = 0.5 * (ok + bad);
      for (int k = 0; k < L.n; k++) b[k] = -L.load[k];
      b[0] += side == 1 ? -f : f;
      if (tlp_solve(lp, L.W, b, L.lo, side == 2 ? hi10 : L.hi, L.wt, tau) == 0) ok = f; else bad = f;
    }
    cap[side] = ok;
  }
  double drag = 0.5 * 1.225 * 0.5 * 311.0 * 100.0, lift = 0;
  for (int k = 0; k < L.n; k++) if (k % 6 == 2) lift -= L.load[k];
  printf("lar_margin: x force at home %.1f N (+x) %.1f N (-x), tensions in [100|10, limits]; %.1f N with the upper "
         "limits x10; mean drag %.1f N; net lift of the LCM with the CPM %.1f N\n", cap[0], cap[1], cap[2], drag, lift);
  assert_true(cap[0] > drag && cap[1] > drag);
  assert_true(fabs(cap[2] - cap[0]) < 1.0);   /* the lift binds, not the upper limits */
  assert_true(cap[0] < 2 * drag && cap[1] < 2 * drag);
  tlp_destroy(lp);
}

static void stages_need_two_bodies(void **state) {
  (void)state;
  int rows[6] = {0, 0, 0, 0, 0, 0}, cols[8] = {0};
  assert_null(tlp_stages_create(6, 8, rows, cols));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(lp_finds_tensions_in_bounds_giving_the_wrench),
    cmocka_unit_test(lp_flags_an_infeasible_wrench_and_keeps_the_bounds),
    cmocka_unit_test(stages_keep_the_cpm_exact_when_the_lcm_is_infeasible),
    cmocka_unit_test(stages_need_two_bodies),
    cmocka_unit_test(lar_takes_the_mean_drag_but_not_much_more),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
