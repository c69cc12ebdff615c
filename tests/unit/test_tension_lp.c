/* Tests of server/sim/tension_lp.c: the LP finds tensions in bounds that give the wrench
 * whenever some exist (random 12 x 16 problems built around a known solution), prefers low
 * tensions, flags infeasible wrenches and then still respects the bounds. */
#include "testutil.h"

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

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(lp_finds_tensions_in_bounds_giving_the_wrench),
    cmocka_unit_test(lp_flags_an_infeasible_wrench_and_keeps_the_bounds),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
