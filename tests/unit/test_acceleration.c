/* Acceleration analysis, eqs (40)–(50): against finite differences of the velocities along a
 * smooth trajectory, and the cable centre-of-mass velocities against differences of positions. */
#include "model_fixture.h"

/* a smooth motion through the workspace: q(t) = q0 + A sin(w t + p) */
static void motion(double t, double q[6], double qd[6], double qdd[6]) {
  static const double q0[6] = {12, -7, 0.05, 12.3, -6.8, 0.02};
  static const double A[6] = {3, 2, 0.08, 3.4, 2.5, 0.12};
  static const double w[6] = {0.7, 1.1, 0.9, 1.3, 0.8, 1.7};
  static const double p[6] = {0.1, 0.5, 1.0, 2.0, 0.3, 0.7};
  for (int k = 0; k < 6; k++) {
    q[k] = q0[k] + A[k] * sin(w[k] * t + p[k]);
    qd[k] = A[k] * w[k] * cos(w[k] * t + p[k]);
    qdd[k] = -A[k] * w[k] * w[k] * sin(w[k] * t + p[k]);
  }
}

static void at(const Model *m, double t, ModelData *d) {
  motion(t, d->q, d->qd, d->qdd);
  model_kinematics(m, d);
  model_velocity(m, d);
  model_acceleration(m, d);
}

static void accelerations_match_differences_of_velocities(void **state) {
  (void)state;
  Model m = fixture_model();
  const double h = 1e-4;
  for (int n = 0; n < 50; n++) {
    double t = 0.37 * n;
    ModelData d = {0}, dp = {0}, dm = {0};
    at(&m, t, &d);
    at(&m, t + h, &dp);
    at(&m, t - h, &dm);
    for (int i = 0; i < 4; i++) {
      assert_close(d.Ldd[i], (dp.Ld[i] - dm.Ld[i]) / (2 * h), 1e-6);
      assert_close(d.alphadd[i] * 1e3, (dp.alphad[i] - dm.alphad[i]) / (2 * h) * 1e3, 1e-6);
      assert_close(d.ldd[i], (dp.ld[i] - dm.ld[i]) / (2 * h), 1e-6);
      assert_close(d.betadd[i], (dp.betad[i] - dm.betad[i]) / (2 * h), 1e-6);
      for (int k = 0; k < 2; k++) {
        assert_close(d.aC[i][k], (dp.vC[i][k] - dm.vC[i][k]) / (2 * h), 1e-6);
        assert_close(d.ac[i][k], (dp.vc[i][k] - dm.vc[i][k]) / (2 * h), 1e-6);
        /* (44), (49): centres of mass midway along each cable */
        double pCp = m.A[i][k] + 0.5 * dp.L[i] * dp.S[i][k], pCm = m.A[i][k] + 0.5 * dm.L[i] * dm.S[i][k];
        assert_close(d.vC[i][k], (pCp - pCm) / (2 * h), 1e-6);
        double pcp = dp.a[i][k] + 0.5 * dp.l[i] * dp.s[i][k], pcm = dm.a[i][k] + 0.5 * dm.l[i] * dm.s[i][k];
        assert_close(d.vc[i][k], (pcp - pcm) / (2 * h), 1e-6);
      }
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(accelerations_match_differences_of_velocities),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
