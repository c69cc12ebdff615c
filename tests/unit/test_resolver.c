/* Redundancy resolution: the paper's minimum-norm pseudo-inverse (§5.1) and the
 * tension-feasible resolver (cables only pull), against LAPACK's SVD and a brute-force search. */
#include "model_fixture.h"

#include <lapacke.h>
#include <string.h>

#include "oracle/resolver.h"

static void random_jacobian(uint64_t *rng, const Model *m, double J[48]) {
  ModelData d = {0};
  fixture_random_state(rng, &d);
  model_kinematics(m, &d);
  model_velocity(m, &d);
  model_total_jacobian(&d, J);
}

/* J_t^T tau (6) */
static void wrench_of(const double J[48], const double tau[8], double out[6]) {
  for (int r = 0; r < 6; r++) {
    out[r] = 0;
    for (int c = 0; c < 8; c++) out[r] += J[6 * c + r] * tau[c];
  }
}

/* tau = -(J_t^T)^+ W: -J_t^T tau = W, tau orthogonal to the null space of J_t^T (from
 * dgesvd), and the Cholesky route equals the SVD route. */
static void min_norm_solves_and_is_orthogonal_to_the_null_space(void **state) {
  (void)state;
  Model m = fixture_model();
  ResolverWork w;
  assert_int_equal(resolver_init(&w), 0);
  uint64_t rng = 77;
  for (int trial = 0; trial < 200; trial++) {
    double J[48], W[6], tau[8], tau_svd[8], back[6];
    random_jacobian(&rng, &m, J);
    for (int k = 0; k < 6; k++) W[k] = test_uniform(&rng, -5000, 5000);
    assert_int_equal(resolver_min_norm(&w, J, W, tau), 0);
    assert_int_equal(resolver_min_norm_svd(&w, J, W, tau_svd), 0);
    wrench_of(J, tau, back);
    for (int k = 0; k < 6; k++) assert_close(-back[k], W[k], 1e-9);
    for (int c = 0; c < 8; c++) assert_close(tau[c], tau_svd[c], 1e-8);
    /* null space of J_t^T (6x8): the last two rows of V^T */
    double A[48], s[6], U[36], VT[64], superb[6];
    for (int r = 0; r < 6; r++)
      for (int c = 0; c < 8; c++) A[8 * r + c] = J[6 * c + r];
    assert_int_equal(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', 6, 8, A, 8, s, U, 6, VT, 8, superb), 0);
    double norm = 0;
    for (int c = 0; c < 8; c++) norm += tau[c] * tau[c];
    for (int row = 6; row < 8; row++) {
      double dot = 0;
      for (int c = 0; c < 8; c++) dot += VT[8 * row + c] * tau[c];
      assert_true(fabs(dot) <= 1e-9 * sqrt(norm));
    }
  }
}

/* brute force: scan lambda finely over the feasible interval for the least-norm tension */
static double brute_force_norm(const double tau0[4], const double n[4], double lo, double hi) {
  double best = INFINITY;
  for (int k = -200000; k <= 200000; k++) {
    double l = 1e-3 * k * hi / 50.0, nn = 0;
    int ok = 1;
    for (int i = 0; i < 4; i++) {
      double t = tau0[i] + l * n[i];
      ok &= t >= lo - 1e-9 && t <= hi + 1e-9;
      nn += t * t;
    }
    if (ok && nn < best) best = nn;
  }
  return sqrt(best);
}

/* For random wrenches made by tensions inside the bounds: the wrench is reproduced to 1e-9,
 * every tension is within bounds, and the norm is the least a search over lambda finds. */
static void feasible_wrenches_get_bounded_least_norm_tensions(void **state) {
  (void)state;
  Model m = fixture_model();
  ResolverWork w;
  assert_int_equal(resolver_init(&w), 0);
  uint64_t rng = 88;
  const double tmin[2] = {100, 1}, tmax[2] = {5000, 50};
  for (int trial = 0; trial < 100; trial++) {
    double J[48], truth[8], W[6], tau[8], back[6];
    random_jacobian(&rng, &m, J);
    for (int i = 0; i < 8; i++) truth[i] = test_uniform(&rng, tmin[i / 4], tmax[i / 4]);
    wrench_of(J, truth, back);
    for (int k = 0; k < 6; k++) W[k] = -back[k];
    assert_int_equal(resolver_feasible(&w, J, W, tmin, tmax, tau), 0);
    wrench_of(J, tau, back);
    for (int k = 0; k < 6; k++) assert_close(-back[k], W[k], 1e-9);
    for (int i = 0; i < 8; i++) {
      assert_true(tau[i] >= tmin[i / 4] - 1e-9);
      assert_true(tau[i] <= tmax[i / 4] + 1e-9);
    }
    /* the micro stage against the brute force */
    double Jm[12], b[3], t[4], tau0[4], n[4];
    for (int i = 0; i < 4; i++)
      for (int k = 0; k < 3; k++) Jm[3 * i + k] = J[6 * (4 + i) + 3 + k];
    for (int k = 0; k < 3; k++) b[k] = -W[3 + k];
    assert_int_equal(resolver_stage(&w, Jm, b, tmin[1], tmax[1], t, tau0, n), 0);
    double norm = sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] + t[3] * t[3]);
    double bf = brute_force_norm(tau0, n, tmin[1], tmax[1]);
    assert_true(norm <= bf + 1e-6);
    assert_true(norm >= bf - 0.01);    /* the grid step bounds how close the search gets */
  }
}

/* The QR null vector is the SVD's (up to sign) and the minimum-norm tau0 is orthogonal to it. */
static void qr_null_space_matches_svd(void **state) {
  (void)state;
  Model m = fixture_model();
  ResolverWork w;
  assert_int_equal(resolver_init(&w), 0);
  uint64_t rng = 99;
  for (int trial = 0; trial < 100; trial++) {
    double J[48], JM[12], b[3] = {1000, -2000, 3000}, t[4], tau0[4], n[4];
    random_jacobian(&rng, &m, J);
    for (int i = 0; i < 4; i++)
      for (int k = 0; k < 3; k++) JM[3 * i + k] = J[6 * i + k];
    resolver_stage(&w, JM, b, -1e9, 1e9, t, tau0, n);
    double A[12], s[3], U[9], VT[16], superb[3];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 4; c++) A[4 * r + c] = JM[3 * c + r];
    assert_int_equal(LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'N', 'A', 3, 4, A, 4, s, U, 3, VT, 4, superb), 0);
    double dot = 0, d0 = 0;
    for (int i = 0; i < 4; i++) {
      dot += VT[12 + i] * n[i];
      d0 += tau0[i] * n[i];
    }
    assert_close(fabs(dot), 1.0, 1e-12);
    assert_true(fabs(d0) < 1e-9 * 3000);
  }
}

/* Wrenches beyond what the cables can give: flagged infeasible, bounds still held. */
static void infeasible_wrenches_are_flagged_and_bounded(void **state) {
  (void)state;
  Model m = fixture_model();
  ResolverWork w;
  assert_int_equal(resolver_init(&w), 0);
  uint64_t rng = 111;
  const double tmin[2] = {100, 1}, tmax[2] = {5000, 50};
  for (int trial = 0; trial < 100; trial++) {
    double J[48], W[6], tau[8];
    random_jacobian(&rng, &m, J);
    for (int k = 0; k < 6; k++) W[k] = test_uniform(&rng, -1, 1) * (k < 3 ? 1e5 : 1e4);
    int rc = resolver_feasible(&w, J, W, tmin, tmax, tau);
    assert_int_equal(rc, 3);
    for (int i = 0; i < 8; i++) {
      assert_true(tau[i] >= tmin[i / 4]);
      assert_true(tau[i] <= tmax[i / 4]);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(min_norm_solves_and_is_orthogonal_to_the_null_space),
    cmocka_unit_test(feasible_wrenches_get_bounded_least_norm_tensions),
    cmocka_unit_test(qr_null_space_matches_svd),
    cmocka_unit_test(infeasible_wrenches_are_flagged_and_bounded),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
