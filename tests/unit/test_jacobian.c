/* Velocity analysis, eqs (15)–(39): every Jacobian against central finite differences of the
 * inverse kinematics, at 200 random poses and velocities. */
#include "model_fixture.h"

/* lengths and angles of all 8 cables at q + h qd */
static void ik_along(const Model *m, const ModelData *d0, double h, double L[4], double al[4], double l[4], double be[4]) {
  ModelData d = *d0;
  for (int k = 0; k < 6; k++) d.q[k] = d0->q[k] + h * d0->qd[k];
  model_kinematics(m, &d);
  for (int i = 0; i < 4; i++) { L[i] = d.L[i]; l[i] = d.l[i]; }
  model_limb_angles(&d, al, be);
}

static double rel_err(double a, double b, double scale) { return fabs(a - b) / fmax(scale, 1e-300); }

static void jacobians_match_finite_differences(void **state) {
  (void)state;
  Model m = fixture_model();
  uint64_t rng = 11;
  double worst = 0;
  for (int trial = 0; trial < 200; trial++) {
    ModelData d = {0};
    fixture_random_state(&rng, &d);
    model_kinematics(&m, &d);
    model_velocity(&m, &d);
    const double h = 1e-5;
    double Lp[4], ap[4], lp[4], bp[4], Lm[4], am[4], lm[4], bm[4];
    ik_along(&m, &d, h, Lp, ap, lp, bp);
    ik_along(&m, &d, -h, Lm, am, lm, bm);
    /* scale of each rate: what the Jacobian row would give for |qd| */
    double vs = 0, ws = 0;
    for (int k = 0; k < 6; k++) vs += fabs(d.qd[k]);
    for (int i = 0; i < 4; i++) {
      ws = vs * 12.0;   /* lever arms up to ~12 m */
      double e1 = rel_err(d.Ld[i], (Lp[i] - Lm[i]) / (2 * h), ws);
      double e2 = rel_err(d.alphad[i], (ap[i] - am[i]) / (2 * h), ws / d.L[i]);
      double e3 = rel_err(d.ld[i], (lp[i] - lm[i]) / (2 * h), ws);
      double e4 = rel_err(d.betad[i], (bp[i] - bm[i]) / (2 * h), ws / d.l[i]);
      worst = fmax(worst, fmax(fmax(e1, e2), fmax(e3, e4)));
    }
  }
  if (!(worst < 1e-6)) fail_msg("worst relative error %.3g", worst);
}

/* eq (36)–(37): Ldot_total = J_t Xdot_total, and J_t is block triangular */
static void total_jacobian_maps_velocities(void **state) {
  (void)state;
  Model m = fixture_model();
  uint64_t rng = 5;
  for (int trial = 0; trial < 100; trial++) {
    ModelData d = {0};
    fixture_random_state(&rng, &d);
    model_kinematics(&m, &d);
    model_velocity(&m, &d);
    double J[48];
    model_total_jacobian(&d, J);
    for (int r = 0; r < 8; r++) {
      double v = 0;
      for (int k = 0; k < 6; k++) v += J[6 * r + k] * d.qd[k];
      assert_close(v, r < 4 ? d.Ld[r] : d.ld[r - 4], 1e-12);
      if (r < 4) for (int k = 3; k < 6; k++) assert_true(J[6 * r + k] == 0.0);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(jacobians_match_finite_differences),
    cmocka_unit_test(total_jacobian_maps_velocities),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
