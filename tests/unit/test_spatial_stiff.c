/* spatial_stiffness (server/model/spatial_stiff.c) against central finite differences of the
 * static residual res = static load + W tau with the winches locked (each tension
 * tau_i + EA_i / L_i (L_i(x) - L_i)), on the fixture's heavy-cabled robot with an off-centre
 * load and on a planar chain, at random poses and tensions; with catenary cables (ground- and
 * body-anchored) the locked residual is the plant's (spatial_cat.h) with each catenary at its
 * unstretched length (catenary_solve_length). */
#include "model/spatial.h"
#include "model/spatial_cat.h"
#include "spatial_fixture.h"

#include <stdlib.h>

/* the plant's static residual at d with the rigid cables under tau and every catenary at the
 * unstretched length it has at d0 under tau0 */
static void locked_catenaries(const Robot *r, const SpatialData *d0, const double *tau0, const SpatialData *d,
                              const double *tau, double *res) {
  static Robot plant;
  static CatenarySol sol0[ROBOT_MAX_CABLES], sol[ROBOT_MAX_CABLES];
  double tp[ROBOT_MAX_CABLES], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], gn = fabs(r->gravity[2]);
  int n = spatial_ndof(r), nc = r->n_cables, bad;
  assert_int_equal(spatial_cat_solve(r, d0, tau0, NULL, sol0, &bad, NULL), 0);
  for (int i = 0; i < nc; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->model != ROBOT_CABLE_CATENARY) continue;
    double ex[3], ez[3], x, z;
    catenary_frame(d->A[i], d->B[i], r->gravity, ex, ez, &x, &z);
    assert_int_equal(catenary_solve_length(x, z, c->rho * gn, c->EA, sol0[i].L0, &sol0[i], &sol[i]), 0);
  }
  spatial_cat_plant(r, &plant);
  spatial_cat_rigid_tau(r, tau, tp);
  spatial_static_load(&plant, d, res);
  spatial_wrench_matrix(&plant, d, W);
  for (int a = 0; a < n; a++)
    for (int i = 0; i < nc; i++) res[a] += W[a * nc + i] * tp[i];
  spatial_cat_wrench(r, d, sol, res);
}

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
  if (spatial_cat_count(r)) {
    locked_catenaries(r, d0, tau0, &d, tau, res);
    return;
  }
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

/* the fixture with catenaries from the ground and from body 0 (the A-end on a body): K_B at
 * fixed L0 in the stiffness is the derivative of the locked residual, at random poses */
static void stiffness_with_catenaries(void **state) {
  (void)state;
  uint64_t rng = 17;
  Robot r;
  SpatialData d;
  double tau[ROBOT_MAX_CABLES];
  static const int cats[4] = {0, 3, 9, 14};
  for (int trial = 0; trial < 3; trial++) {
    fixture_robot(&r, &rng);
    for (int i = 0; i < r.n_cables; i++) {
      r.cable[i].EA = test_uniform(&rng, 1e5, 1e7);
      tau[i] = test_uniform(&rng, 2e3, 5e4);
    }
    for (int k = 0; k < 4; k++) {
      r.cable[cats[k]].model = ROBOT_CABLE_CATENARY;
      r.cable[cats[k]].rho = test_uniform(&rng, 0.5, 5);
    }
    fixture_state(&r, &d, &rng);
    check_fd(&r, &d, tau);
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(stiffness_is_the_derivative_of_the_locked_residual),
    cmocka_unit_test(stiffness_of_a_planar_chain),
    cmocka_unit_test(geometric_part_alone),
    cmocka_unit_test(stiffness_with_catenaries),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
