/* spatial_stiffness (server/model/spatial_stiff.c) against central finite differences of the
 * static residual res = static load + W tau with the winches locked (each tension
 * tau_i + EA_i / L_i (L_i(x) - L_i)), on the fixture's heavy-cabled robot with an off-centre
 * load and on a planar chain, at random poses and tensions. */
#include "model/spatial.h"
#include "spatial_fixture.h"

#include <stdlib.h>

/* res at the pose of d0 displaced by x (6 per body), the locked-winch tensions from tau0 */
static void locked_residual(const Robot *r, const SpatialData *d0, const double *tau0, const double *x, double *res) {
  SpatialData d = *d0;
  double tau[ROBOT_MAX_CABLES], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  int n = spatial_ndof(r), nc = r->n_cables;
  for (int j = 0; j < r->n_bodies; j++) {
    double dq[4], q[4];
    for (int k = 0; k < 3; k++) d.p[j][k] += x[6 * j + k];
    spatial_quat_from_rotvec(x + 6 * j + 3, dq);
    spatial_quat_mul(dq, d0->q[j], q);
    memcpy(d.q[j], q, sizeof q);
  }
  spatial_kinematics(r, &d);
  for (int i = 0; i < nc; i++) tau[i] = tau0[i] + r->cable[i].EA / d0->L[i] * (d.L[i] - d0->L[i]);
  spatial_static_load(r, &d, res);
  spatial_wrench_matrix(r, &d, W);
  for (int a = 0; a < n; a++)
    for (int i = 0; i < nc; i++) res[a] += W[a * nc + i] * tau[i];
}

static void check_fd(const Robot *r, SpatialData *d, const double *tau) {
  int n = spatial_ndof(r);
  double *K = calloc((size_t)n * n, sizeof *K), x[ROBOT_MAX_DOF] = {0}, rp[ROBOT_MAX_DOF], rm[ROBOT_MAX_DOF];
  assert_non_null(K);
  spatial_kinematics(r, d);
  spatial_stiffness(r, d, tau, K);
  double scale = 0;
  for (int a = 0; a < n * n; a++) scale = fmax(scale, fabs(K[a]));
  for (int col = 0; col < n; col++) {
    double h = col % 6 < 3 ? 1e-4 : 1e-6;
    x[col] = h;
    locked_residual(r, d, tau, x, rp);
    x[col] = -h;
    locked_residual(r, d, tau, x, rm);
    x[col] = 0;
    for (int row = 0; row < n; row++) {
      double fd = (rp[row] - rm[row]) / (2 * h), k = K[row * n + col];
      if (!(fabs(fd - k) <= 1e-6 * scale + 1e-5 * fabs(k)))
        fail_msg("K[%d][%d] = %.10g, finite differences %.10g (scale %.3g)", row, col, k, fd, scale);
    }
  }
  free(K);
}

static void stiffness_is_the_derivative_of_the_locked_residual(void **state) {
  (void)state;
  uint64_t rng = 11;
  Robot r;
  SpatialData d;
  double tau[ROBOT_MAX_CABLES];
  for (int trial = 0; trial < 5; trial++) {
    fixture_robot(&r, &rng);
    for (int i = 0; i < r.n_cables; i++) {
      r.cable[i].EA = test_uniform(&rng, 1e5, 1e7);
      tau[i] = test_uniform(&rng, -100, 5e4);
    }
    fixture_state(&r, &d, &rng);
    check_fd(&r, &d, tau);
  }
}

static void stiffness_of_a_planar_chain(void **state) {
  (void)state;
  uint64_t rng = 5;
  static const int cables[3] = {6, 4, 4};
  Robot r;
  SpatialData d;
  double tau[ROBOT_MAX_CABLES];
  fixture_planar_chain(&r, 3, cables, &rng);
  for (int i = 0; i < r.n_cables; i++) {
    r.cable[i].EA = test_uniform(&rng, 1e5, 1e7);
    tau[i] = test_uniform(&rng, 10, 5e3);
  }
  fixture_planar_state(&r, &d, &rng);
  check_fd(&r, &d, tau);
}

/* without EA and tension, gravity and loads alone: the stiffness of the cables' weights and of
 * the load's lever arm, still the derivative */
static void geometric_part_alone(void **state) {
  (void)state;
  uint64_t rng = 3;
  Robot r;
  SpatialData d;
  double tau[ROBOT_MAX_CABLES] = {0};
  fixture_robot(&r, &rng);
  fixture_state(&r, &d, &rng);
  check_fd(&r, &d, tau);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(stiffness_is_the_derivative_of_the_locked_residual),
    cmocka_unit_test(stiffness_of_a_planar_chain),
    cmocka_unit_test(geometric_part_alone),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
