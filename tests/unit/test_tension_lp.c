/* Tests of server/sim/tension_lp.c: the LP finds tensions in bounds that give the wrench
 * whenever some exist (random 12 x 16 problems built around a known solution), prefers low
 * tensions, flags infeasible wrenches and then still respects the bounds; stage by stage (the
 * LAR at home with more wind on the LCM than its tethers can take), an infeasible LCM wrench
 * leaves the CPM's wrench exact, where the one LP moves part of the error onto the CPM. */
#include "testutil.h"

#include <stdio.h>

#include "codec/codec.h"
#include "model/spatial.h"
#include "sim/spatial_sim.h"
#include "sim/tension_lp.h"
#include "sim/wind.h"

#include <glpk.h>
#include <stdlib.h>
#include <math.h>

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

/* A lower estimate of the LCM's largest error in the design wind for any controller: the LCM
 * alone along x, m x'' = F(t) - c x' - u with |u| <= C (the margin at home, above), the drag
 * F = k U(t)^2 of scenarios/lar-wind.json's wind at the home CoM (wind_velocity) on the body at
 * rest and its linearized aerodynamic damping c = 2 k U0 (U0 the run's mean), from rest at home; an LP over the forces u_k of 0.02 s
 * steps (semi-implicit Euler) minimizes E with |x_k| <= E. Printed for the report. */
static void lar_wind_error_bound(double C, double *E_out) {
  char err[256];
  SpatialDef *def = calloc(1, sizeof *def);
  assert_non_null(def);
  if (codec_load_spatial_scenario_file("scenarios/lar-wind.json", def, err, sizeof err)) fail_msg("%s", err);
  assert_true(wind_any(def->dist, def->n_dist));
  const double *home = def->robot.body[0].p0;
  double m = def->robot.body[0].mass, U3[3];
  wind_velocity(def->dist, def->n_dist, -1.0, home, U3);   /* before the gusts' start: 0 */
  double k = 0.5 * def->robot.air_density * def->robot.body[0].drag_cd * def->robot.body[0].drag_area;
  double U0 = 0;
  for (int n = 0; n < 2000; n++) {   /* the mean speed: the wind averaged over the run */
    wind_velocity(def->dist, def->n_dist, def->duration * n / 2000.0, home, U3);
    U0 += U3[0] / 2000.0;
  }
  double c = 2 * k * U0;
  double T = def->duration, dt = 0.02;
  int N = (int)lround(T / dt);
  /* columns: x_1..x_N, v_1..v_N, u_0..u_{N-1}, E */
  glp_prob *P = glp_create_prob();
  glp_set_obj_dir(P, GLP_MIN);
  glp_add_cols(P, 3 * N + 1);
  int E = 3 * N + 1;
  for (int j = 1; j <= 2 * N; j++) glp_set_col_bnds(P, j, GLP_FR, 0, 0);
  for (int j = 2 * N + 1; j <= 3 * N; j++) glp_set_col_bnds(P, j, GLP_DB, -C, C);
  glp_set_col_bnds(P, E, GLP_LO, 0, 0);
  glp_set_obj_coef(P, E, 1);
  glp_add_rows(P, 4 * N);
  int ind[5];
  double val[5];
  for (int n = 0; n < N; n++) {
    wind_velocity(def->dist, def->n_dist, n * dt, home, U3);
    double F = k * U3[0] * fabs(U3[0]);
    int xv = 1 + n, vv = 1 + N + n, uu = 1 + 2 * N + n;
    /* v_{n+1} - (1 - c dt / m) v_n + dt / m u_n = dt / m F_n */
    int len = 0;
    ind[++len] = vv; val[len] = 1;
    if (n > 0) { ind[++len] = vv - 1; val[len] = -(1 - c * dt / m); }
    ind[++len] = uu; val[len] = dt / m;
    glp_set_mat_row(P, 1 + 4 * n, len, ind, val);
    glp_set_row_bnds(P, 1 + 4 * n, GLP_FX, dt / m * F, dt / m * F);
    /* x_{n+1} - x_n - dt v_{n+1} = 0 */
    len = 0;
    ind[++len] = xv; val[len] = 1;
    if (n > 0) { ind[++len] = xv - 1; val[len] = -1; }
    ind[++len] = vv; val[len] = -dt;
    glp_set_mat_row(P, 2 + 4 * n, len, ind, val);
    glp_set_row_bnds(P, 2 + 4 * n, GLP_FX, 0, 0);
    /* -E <= x_{n+1} <= E */
    ind[1] = xv; val[1] = 1; ind[2] = E; val[2] = -1;
    glp_set_mat_row(P, 3 + 4 * n, 2, ind, val);
    glp_set_row_bnds(P, 3 + 4 * n, GLP_UP, 0, 0);
    val[2] = 1;
    glp_set_mat_row(P, 4 + 4 * n, 2, ind, val);
    glp_set_row_bnds(P, 4 + 4 * n, GLP_LO, 0, 0);
  }
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_ON;
  assert_int_equal(glp_simplex(P, &parm), 0);
  assert_int_equal(glp_get_status(P), GLP_OPT);
  *E_out = glp_get_obj_val(P);
  glp_delete_prob(P);
  codec_spatial_scenario_free(def);
  free(def);
}

/* The margin of lar_takes_the_mean_drag_but_not_much_more into lar_wind_error_bound: the
 * issue's target in the design wind is out of reach of any gains (docs/findings.md). */
static void lar_wind_needs_more_than_the_gains(void **state) {
  (void)state;
  Lar L;
  lar_home(&L);
  TensionLP *lp = tlp_create(L.n, L.nc);
  double b[ROBOT_MAX_DOF], tau[ROBOT_MAX_CABLES], ok = 0, bad = 2e5;
  for (int it = 0; it < 50; it++) {
    double f = 0.5 * (ok + bad);
    for (int k = 0; k < L.n; k++) b[k] = -L.load[k];
    b[0] -= f;
    if (tlp_solve(lp, L.W, b, L.lo, L.hi, L.wt, tau) == 0) ok = f; else bad = f;
  }
  tlp_destroy(lp);
  double E, E2;
  lar_wind_error_bound(ok, &E);
  /* the margin grows by about 250 N per metre downwind (15.75 kN at home, 16.24 kN 2 m off) */
  lar_wind_error_bound(1.05 * ok, &E2);
  printf("lar_wind_bound: LCM error at least %.1f mm for any controller with |F_x| <= %.1f N (%.1f mm with 5 %% more)\n",
         1e3 * E, ok, 1e3 * E2);
  assert_true(E2 > 0.5 * 0.1734);   /* the target, half the paper gust's 173.4 mm: out of reach */
  assert_true(E2 < E);
}

/* the LP's objective at tau: the weighted tensions and the wrench error at the slacks' weight
 * (SLACK_WEIGHT of tension_lp.c: at an optimum s+ and s- are not both positive) */
static double lp_objective(const Lar *L, const double *b, const double *tau) {
  double f = 0;
  for (int i = 0; i < L->nc; i++) f += L->wt[i] * tau[i];
  for (int k = 0; k < L->n; k++) {
    double v = -b[k];
    for (int i = 0; i < L->nc; i++) v += L->W[k * L->nc + i] * tau[i];
    f += 1e3 * fabs(v);
  }
  return f;
}

/* The LAR along a path (both bodies 4 m along x and 2 m up, the LCM turning 3 degrees about z),
 * with a force on the LCM growing to 25 kN along x and y (infeasible from about 15 kN) and the
 * weights moving by half (so that the optimum moves to other vertices as well): one LP
 * kept along the path, which keeps its basis when it stays optimal (tension_lp.h), against a
 * fresh LP at each pose, which starts GLPK from the standard basis. The fresh LP solved a second
 * time on the same data starts at its own optimum: that answer, without GLPK, must equal GLPK's
 * to round-off; the kept LP must give the fresh one's objective (to GLPK's tolerance) and flag. */
static void a_kept_basis_gives_the_simplex_answer(void **state) {
  (void)state;
  Lar L;
  lar_home(&L);
  SpatialData home = L.d;
  double wt0[ROBOT_MAX_CABLES];
  memcpy(wt0, L.wt, sizeof wt0);
  TensionLP *warm = tlp_create(L.n, L.nc);
  assert_non_null(warm);
  int steps = 400, infeasible = 0;
  double worst_same = 0, worst_obj = 0;
  for (int s = 0; s < steps; s++) {
    double u = (double)s / (steps - 1), rv[3] = {0, 0, 3.0 * M_PI / 180 * u};
    L.d = home;
    for (int j = 0; j < 2; j++) {
      L.d.p[j][0] += 4 * u;
      L.d.p[j][2] += 2 * u;
    }
    spatial_quat_from_rotvec(rv, L.d.q[0]);
    spatial_kinematics(&L.r, &L.d);
    spatial_static_load(&L.r, &L.d, L.load);
    spatial_wrench_matrix(&L.r, &L.d, L.W);
    double b[ROBOT_MAX_DOF], tw[ROBOT_MAX_CABLES], tc[ROBOT_MAX_CABLES], tc2[ROBOT_MAX_CABLES];
    for (int k = 0; k < L.n; k++) b[k] = -L.load[k];
    b[0] += 25000 * u * cos(8 * u);
    b[1] += 25000 * u * sin(8 * u);
    for (int i = 0; i < L.nc; i++) L.wt[i] = wt0[i] * (1 + 0.5 * sin(6 * u + i));   /* other optima too */
    int rw = tlp_solve(warm, L.W, b, L.lo, L.hi, L.wt, tw);
    TensionLP *cold = tlp_create(L.n, L.nc);
    assert_non_null(cold);
    int rc = tlp_solve(cold, L.W, b, L.lo, L.hi, L.wt, tc);
    int rc2 = tlp_solve(cold, L.W, b, L.lo, L.hi, L.wt, tc2);
    TlpCounts cc = tlp_counts(cold);
    assert_int_equal(cc.solves, 2);
    assert_int_equal(cc.simplex, 1);   /* the second solve kept the first's basis */
    tlp_destroy(cold);
    assert_true(rc >= 0 && rw == rc && rc2 == rc);
    infeasible += rc;
    double big = 0;
    for (int i = 0; i < L.nc; i++) {
      big = fmax(big, fabs(tc[i]));
      worst_same = fmax(worst_same, fabs(tc2[i] - tc[i]));
      assert_true(tw[i] >= L.lo[i] - 1e-6 && tw[i] <= L.hi[i] + 1e-6);
    }
    worst_same /= big;
    double fc = lp_objective(&L, b, tc), fw = lp_objective(&L, b, tw);
    worst_obj = fmax(worst_obj, fabs(fw - fc) / fc);
  }
  TlpCounts wc = tlp_counts(warm);
  printf("kept_basis: %ld solves, %ld to the simplex (%ld pivots), %d infeasible; same basis: tensions within %.2g of "
         "the largest; kept vs fresh: objective within %.2g relative\n", wc.solves, wc.simplex, wc.pivots, infeasible,
         worst_same, worst_obj);
  assert_int_equal(wc.solves, steps);
  assert_true(wc.simplex < steps / 4);    /* the basis is kept at most poses */
  assert_true(infeasible > steps / 10 && infeasible < steps - steps / 10);
  assert_true(worst_same < 1e-12);
  /* GLPK's own tolerance: the simplex stops once no reduced cost is below -tol_dj (1e-7 per N,
   * over spans of kN), so two starting bases may end apart: 8.8e-5 relative here with every
   * solve in GLPK too; a kept basis that is no longer optimal is off by 0.1 */
  assert_true(worst_obj < 1e-3);
  tlp_destroy(warm);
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
    cmocka_unit_test(a_kept_basis_gives_the_simplex_answer),
    cmocka_unit_test(lar_takes_the_mean_drag_but_not_much_more),
    cmocka_unit_test(lar_wind_needs_more_than_the_gains),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
