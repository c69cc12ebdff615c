/* sim/statics.c: placement keeps the home configuration rigid, a radial sky pose points the
 * body's z along the radius, the tensions at rest balance the static load (the pseudo-inverse
 * and the LP), the condensed compliance is the block of the full stiffness's inverse (a force on
 * the mapped body, every other body free to settle), on the fixture's robot and the LAR. */
#include "codec/codec.h"
#include "sim/statics.h"
#include "spatial_fixture.h"

#include <lapacke.h>
#include <stdlib.h>

/* the LAR (robots/lar-spatial.json: EA given, the aerostat's lift) with the scenario's pretensions */
static void lar_def(SpatialDef *def) {
  char err[512];
  memset(def, 0, sizeof *def);
  if (codec_load_robot_file("robots/lar-spatial.json", &def->robot, err, sizeof err)) fail_msg("%s", err);
  def->tau_pre[0] = 100, def->tau_pre[1] = 10;
}

static void placement_moves_the_home_configuration_rigidly(void **state) {
  (void)state;
  uint64_t rng = 7;
  Robot r;
  SpatialData d;
  fixture_robot(&r, &rng);
  double p[3] = {3, -2, 48}, rv[3] = {0.1, -0.2, 0.3}, q[4];
  spatial_quat_from_rotvec(rv, q);
  statics_place(&r, 0, p, q, &d);
  for (int k = 0; k < 3; k++) assert_close(d.p[0][k], p[k], 1e-15);
  /* body 1's offset from body 0, turned by the same rotation */
  double R[9], off[3];
  spatial_quat_to_rot(q, R);
  for (int k = 0; k < 3; k++) off[k] = r.body[1].p0[k] - r.body[0].p0[k];
  for (int k = 0; k < 3; k++) assert_close(d.p[1][k], p[k] + R[3 * k] * off[0] + R[3 * k + 1] * off[1] + R[3 * k + 2] * off[2], 1e-12);
  for (int k = 0; k < 4; k++) assert_close(d.q[1][k], q[k], 1e-15);   /* both homes are unrotated */
}

static void a_radial_pose_points_z_along_the_radius(void **state) {
  (void)state;
  double c[3] = {1, 2, 3}, q0[4] = {1, 0, 0, 0}, p[3], q[4], R[9];
  statics_sky_pose(c, 500, 0.7, 2.1, 1, q0, p, q);
  double n[3] = {sin(0.7) * cos(2.1), sin(0.7) * sin(2.1), cos(0.7)};
  spatial_quat_to_rot(q, R);
  for (int k = 0; k < 3; k++) {
    assert_close(p[k], c[k] + 500 * n[k], 1e-12);
    assert_close(R[3 * k + 2], n[k], 1e-12);       /* the third column: body z in the world */
  }
  statics_sky_pose(c, 500, 0.7, 2.1, 0, q0, p, q);
  assert_close(q[0], 1, 0);
}

static void tensions_at_rest_balance_the_static_load(void **state) {
  (void)state;
  SpatialDef *def = calloc(1, sizeof *def);
  SctlWork *w = calloc(1, sizeof *w);
  SpatialData d;
  StaticsTensions t;
  char err[256];
  assert_non_null(def);
  assert_non_null(w);
  lar_def(def);
  double p[3] = {40, -25, 480}, q[4] = {1, 0, 0, 0};
  statics_place(&def->robot, 0, p, q, &d);
  for (int res = 0; res < 2; res++) {
    def->resolver = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
    if (statics_tensions(def, &d, w, &t, err, sizeof err)) fail_msg("%s", err);
    int n = spatial_ndof(&def->robot), nc = def->robot.n_cables;
    double load[ROBOT_MAX_DOF], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
    spatial_static_load(&def->robot, &d, load);
    spatial_wrench_matrix(&def->robot, &d, W);
    for (int a = 0; a < n; a++) {
      double v = load[a];
      for (int i = 0; i < nc; i++) v += W[a * nc + i] * t.tau[i];
      assert_close(v, 0, 1e-6);
    }
    assert_int_equal(t.feasible, 1);
    if (res) assert_true(t.margin >= -1e-6);        /* the LP's tensions are within the bounds */
    double lo = INFINITY;
    for (int i = 0; i < nc; i++) lo = fmin(lo, t.tau[i]);
    assert_close(t.tau_min, lo, 0);
  }
  free(w);
  free(def);
}

/* x = K^-1 f over all bodies for a force f on body 0: its translation along f is the compliance */
static void the_condensed_compliance_is_the_full_inverse(void **state) {
  (void)state;
  SpatialDef *def = calloc(1, sizeof *def);
  SctlWork *w = calloc(1, sizeof *w);
  SpatialData d;
  StaticsTensions t;
  StaticsStiffness k;
  char err[256];
  lar_def(def);
  double p[3] = {40, -25, 480}, q[4] = {1, 0, 0, 0}, los[3] = {0.36, 0.48, 0.8};
  statics_place(&def->robot, 0, p, q, &d);
  if (statics_tensions(def, &d, w, &t, err, sizeof err)) fail_msg("%s", err);
  if (statics_stiffness(&def->robot, &d, t.tau, 0, los, &k, err, sizeof err)) fail_msg("%s", err);
  int n = spatial_ndof(&def->robot);
  double K[ROBOT_MAX_DOF * ROBOT_MAX_DOF], A[ROBOT_MAX_DOF * ROBOT_MAX_DOF], x[ROBOT_MAX_DOF] = {0};
  lapack_int ipiv[ROBOT_MAX_DOF];
  spatial_stiffness(&def->robot, &d, t.tau, K);
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) A[a + n * b] = K[a * n + b];
  for (int c = 0; c < 3; c++) x[c] = los[c];
  assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, n, 1, A, n, ipiv, x, n), 0);
  assert_close(k.compliance_los, x[0] * los[0] + x[1] * los[1] + x[2] * los[2], 1e-9);
  /* k_trans_min, k_rot_min: the smallest eigenvalues of the inverses of C's blocks, by LAPACK */
  double C[ROBOT_MAX_DOF * ROBOT_MAX_DOF] = {0};
  for (int a = 0; a < n; a++) {
    C[a + n * a] = 1;
    for (int b = 0; b < n; b++) A[a + n * b] = K[a * n + b];
  }
  assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, n, n, A, n, ipiv, C, n), 0);
  for (int blk = 0; blk < 2; blk++) {
    double B[9], Id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1}, ev[3];
    lapack_int piv[3];
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) B[a + 3 * b] = C[3 * blk + a + n * (3 * blk + b)];
    assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, 3, 3, B, 3, piv, Id, 3), 0);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < a; b++) Id[a + 3 * b] = Id[b + 3 * a] = 0.5 * (Id[a + 3 * b] + Id[b + 3 * a]);
    assert_int_equal(LAPACKE_dsyev(LAPACK_COL_MAJOR, 'N', 'U', 3, Id, 3, ev), 0);
    assert_close(blk ? k.k_rot_min : k.k_trans_min, ev[0], 1e-9);
  }
  assert_true(k.compliance_los > 0 && k.k_trans_min > 0 && k.k_rot_min > 0);
  /* the smallest translational stiffness bounds the compliance along any direction */
  assert_true(k.compliance_los <= 1 / k.k_trans_min * (1 + 1e-9));
  free(w);
  free(def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(placement_moves_the_home_configuration_rigidly),
    cmocka_unit_test(a_radial_pose_points_z_along_the_radius),
    cmocka_unit_test(tensions_at_rest_balance_the_static_load),
    cmocka_unit_test(the_condensed_compliance_is_the_full_inverse),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
