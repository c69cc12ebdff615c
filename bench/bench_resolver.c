/* make bench: cost of one control evaluation's redundancy resolution — the paper's minimum-norm
 * pseudo-inverse and the tension-feasible resolver — at varying poses of the paper's workspace. */
#include "model/model.h"
#include "sim/resolver.h"

#include <stdio.h>

#include "bench.h"

int main(void) {
  Model m;
  ModelParams p = model_default_params();
  model_init(&m, &p);
  enum { NPOSE = 256 };
  static double J[NPOSE][48];
  for (int k = 0; k < NPOSE; k++) {
    ModelData d = {0};
    d.q[0] = 0.004 * k;
    d.q[1] = 0.003 * k;
    d.q[2] = -0.0003 * k;
    d.q[3] = d.q[0] + 0.001 * k;
    d.q[4] = d.q[1];
    d.q[5] = d.q[2];
    model_kinematics(&m, &d);
    model_velocity(&m, &d);
    model_total_jacobian(&d, J[k]);
  }
  ResolverWork w;
  if (resolver_init(&w) != 0) return 1;
  double W[6] = {300, 150, 2e3, 5, 3, 1}, tau[8], acc = 0;
  const double tmin[2] = {100, 1}, tmax[2] = {5000, 50};
  const int n = 400000;
  double best_p = 1e9, best_f = 1e9;
  for (int rep = 0; rep < 3; rep++) {
    double t0 = now_s();
    for (int k = 0; k < n; k++) {
      resolver_min_norm(&w, J[k % NPOSE], W, tau);
      acc += tau[0];
    }
    double t1 = now_s();
    for (int k = 0; k < n; k++) {
      resolver_feasible(&w, J[k % NPOSE], W, tmin, tmax, tau);
      acc += tau[0];
    }
    double t2 = now_s();
    if ((t1 - t0) / n < best_p) best_p = (t1 - t0) / n;
    if ((t2 - t1) / n < best_f) best_f = (t2 - t1) / n;
  }
  printf("bench_resolver: pinv (normal equations, dposv) %.0f ns per control evaluation\n", best_p * 1e9);
  printf("bench_resolver: feasible (2 stages, dgeqrf + dtrtrs + dormqr) %.0f ns; adds %.0f ns over pinv (target <= 1000)\n",
         best_f * 1e9, (best_f - best_p) * 1e9);
  return acc == 42.0;
}
