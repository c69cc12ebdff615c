/* make bench: inverse-dynamics samples per second (issue 3 target >= 200,000/s): one state
 * through the model and the minimum-norm resolver (inverse_state; also with the SVD driver
 * alone), and one full study sample (inverse_sample: trajectory, gust, both models, 3 solves). */
#include "model/model.h"
#include "sim/inverse.h"
#include "sim/resolver.h"

#include <stdio.h>
#include <stdlib.h>

#include "bench.h"

#define TARGET 200000.0   // samples/s

int main(void) {
  SimDef def = sim_default_def();
  Inverse *inv = malloc(sizeof *inv);
  InverseSample s;
  ModelData d = {0};
  double F_ext[6] = {800, 400, 0, 0, 0, 0}, F_t[6], tau[8], J_t[48], acc = 0;
  double rate_state = 0, rate_svd = 0, rate_sample = 0;
  char err[256];
  const int n = 400000;
  int ok = 1;
  if (!inv || inverse_init(inv, &def, err, sizeof err)) {
    fprintf(stderr, "bench_inverse: %s\n", inv ? err : "out of memory");
    return 1;
  }
  for (int rep = 0; rep < 2; rep++) {   // the first round warms caches and clocks
    double t0 = now_s();
    for (int k = 0; k < n; k++) {
      traj_eval(&def.traj, 15.0 * k / n, d.q, d.qd, d.qdd);
      ok &= inverse_state(&inv->model, &d, F_ext, &inv->rw, F_t, tau, J_t) >= 0;
      acc += tau[0];
    }
    double t1 = now_s();
    for (int k = 0; k < n; k++) {
      traj_eval(&def.traj, 15.0 * k / n, d.q, d.qd, d.qdd);
      model_residual(&inv->model, &d, NULL, F_ext, NULL, F_t);
      model_total_jacobian(&d, J_t);
      ok &= resolver_min_norm_svd(&inv->rw, J_t, F_t, tau) == 0;
      acc += tau[0];
    }
    double t2 = now_s();
    for (int k = 0; k < n; k++) {
      ok &= inverse_sample(inv, 15.0 * k / n, &s) == 0;
      acc += s.tau_dist[0];
    }
    double t3 = now_s();
    rate_state = n / (t1 - t0);
    rate_svd = n / (t2 - t1);
    rate_sample = n / (t3 - t2);
  }
  printf("bench_inverse: model + min-norm resolver (inverse_state): %.0f samples/s, %.0f ns (target >= %.0f/s)\n",
         rate_state, 1e9 / rate_state, TARGET);
  printf("bench_inverse: model + SVD driver dgelsd only:           %.0f samples/s, %.0f ns\n",
         rate_svd, 1e9 / rate_svd);
  printf("bench_inverse: full study sample (2 models, 3 solves, gust): %.0f samples/s, %.0f ns\n",
         rate_sample, 1e9 / rate_sample);
  free(inv);
  if (!ok) {
    fprintf(stderr, "bench_inverse: a solve failed\n");
    return 1;
  }
  if (rate_state < TARGET) {
    fprintf(stderr, "bench_inverse: below the target of %.0f samples/s\n", TARGET);
    return 1;
  }
  return acc == 42.0;   // keep the work observable
}
