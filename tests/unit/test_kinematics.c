/* Position analysis, eqs (1)–(14): closure of every vector loop and the symmetry of Table 1. */
#include "testutil.h"
#include "oracle/planar.h"

static Model model(void) {
  Model m;
  ModelParams p = model_default_params();
  model_init(&m, &p);
  return m;
}

/* At the central pose the four macro cables are equally long, and so are the micro ones. */
static void central_pose_is_symmetric(void **state) {
  (void)state;
  Model m = model();
  ModelData d = {0};
  model_kinematics(&m, &d);
  for (int i = 1; i < MODEL_NC; i++) {
    assert_close(d.L[i], d.L[0], 1e-12);
    assert_close(d.l[i], d.l[0], 1e-12);
  }
  /* B_1 at -45 deg on a 10 m circle, A_1 at -135 deg on 900 m */
  double ex = 10 * cos(-M_PI / 4) - 900 * cos(-3 * M_PI / 4), ey = 10 * sin(-M_PI / 4) - 900 * sin(-3 * M_PI / 4);
  assert_close(d.L[0], sqrt(ex * ex + ey * ey), 1e-12);
  /* the net horizontal pull of equal tensions vanishes at the central pose */
  double fx = 0, fy = 0;
  for (int i = 0; i < MODEL_NC; i++) { fx += d.S[i][0]; fy += d.S[i][1]; }
  assert_true(fabs(fx) < 1e-12 && fabs(fy) < 1e-12);
}

/* B_i = A_i + L_i S_i and b_i = a_i + l_i s_i, eqs (6)–(7) and (12), at random poses. */
static void loops_close_at_random_poses(void **state) {
  (void)state;
  Model m = model();
  uint64_t rng = 7;
  for (int trial = 0; trial < 200; trial++) {
    ModelData d = {0};
    d.q[0] = test_uniform(&rng, -50, 50);
    d.q[1] = test_uniform(&rng, -50, 50);
    d.q[2] = test_uniform(&rng, -10, 10) * M_PI / 180;
    d.q[3] = d.q[0] + test_uniform(&rng, -1, 1);
    d.q[4] = d.q[1] + test_uniform(&rng, -1, 1);
    d.q[5] = d.q[2] + test_uniform(&rng, -10, 10) * M_PI / 180;
    model_kinematics(&m, &d);
    double alpha[4], beta[4];
    model_limb_angles(&d, alpha, beta);
    for (int i = 0; i < MODEL_NC; i++) {
      for (int k = 0; k < 2; k++) {
        assert_close(d.B[i][k], m.A[i][k] + d.L[i] * d.S[i][k], 1e-9);
        assert_close(d.b[i][k], d.a[i][k] + d.l[i] * d.s[i][k], 1e-9);
        assert_close(d.a[i][k], d.B[i][k] + d.d[i][k], 1e-12);
      }
      assert_close(d.S[i][0], cos(alpha[i]), 1e-12);
      assert_close(d.S[i][1], sin(alpha[i]), 1e-12);
      assert_close(d.s[i][0], cos(beta[i]), 1e-12);
      /* eq (10), (11): B_i and a_i on circles of R_B and R_a around G */
      assert_close(hypot(d.B[i][0] - d.q[0], d.B[i][1] - d.q[1]), 10.0, 1e-12);
      assert_close(hypot(d.a[i][0] - d.q[0], d.a[i][1] - d.q[1]), 10.0, 1e-12);
      assert_close(hypot(d.b[i][0] - d.q[3], d.b[i][1] - d.q[4]), 2.0, 1e-12);
      /* eq (8) written out */
      double th = d.q[2] + m.p.theta_B[i];
      assert_close(d.L[i], hypot(d.q[0] - m.A[i][0] + 10 * cos(th), d.q[1] - m.A[i][1] + 10 * sin(th)), 1e-12);
    }
  }
}

static void bad_params_are_rejected(void **state) {
  (void)state;
  char err[128];
  ModelParams p = model_default_params();
  assert_int_equal(model_check_params(&p, err, sizeof err), 0);
  p.M = 0;
  assert_int_equal(model_check_params(&p, err, sizeof err), -1);
  assert_non_null(strstr(err, "M"));
  p = model_default_params();
  p.rho_m = -0.1;
  assert_int_equal(model_check_params(&p, err, sizeof err), -1);
  assert_non_null(strstr(err, "rho_m"));
  p = model_default_params();
  p.theta_b[2] = NAN;
  assert_int_equal(model_check_params(&p, err, sizeof err), -1);
  assert_non_null(strstr(err, "theta_b"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(central_pose_is_symmetric),
    cmocka_unit_test(loops_close_at_random_poses),
    cmocka_unit_test(bad_params_are_rejected),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
