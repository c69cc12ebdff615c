/* make bench: inverse-dynamics samples per second on the one model (issue 3 target >= 200,000/s):
 * one state of the paper robot through the generic model and the minimum-norm resolver (the
 * residual and inverse_min_norm; also with the SVD driver alone), and one full study sample
 * (inverse_sample: trajectory, gust, the robot with and without cable inertia, 3 solves). */
#include "sim/inverse.h"
#include "sim/short_eval.h"

#include <stdio.h>
#include <stdlib.h>

#include "bench.h"

#define TARGET 200000.0   // samples/s

int main(void) {
  SimDef p = sim_default_def();
  SpatialDef *def = calloc(1, sizeof *def);
  Inverse *inv = malloc(sizeof *inv);
  SpatialData *d = malloc(sizeof *d);
  InverseSample s;
  double q[6], qd[6], qdd[6], F_ext[12] = {800, 400}, F_t[12], tau[8], acc = 0;
  double rate_state = 0, rate_svd = 0, rate_sample = 0;
  char err[256];
  const int n = 400000;
  int ok = 1;
  if (!def || !inv || !d || ssim_def_from_planar(&p, def, err, sizeof err) || inverse_init(inv, def, err, sizeof err)) {
    fprintf(stderr, "bench_inverse: %s\n", def && inv && d ? err : "out of memory");
    return 1;
  }
  const Robot *r = &def->robot;
  for (int rep = 0; rep < 2; rep++) {   // the first round warms caches and clocks
    double t0 = now_s();
    for (int k = 0; k < n; k++) {
      traj_eval(&p.traj, 15.0 * k / n, q, qd, qdd);
      short_eval_state(q, qd, qdd, d);
      spatial_kinematics(r, d);
      spatial_velocity(r, d);
      spatial_residual(r, d, NULL, F_ext, F_t);
      ok &= inverse_min_norm(inv, d, F_t, tau) >= 0;
      acc += tau[0];
    }
    double t1 = now_s();
    for (int k = 0; k < n; k++) {
      traj_eval(&p.traj, 15.0 * k / n, q, qd, qdd);
      short_eval_state(q, qd, qdd, d);
      spatial_kinematics(r, d);
      spatial_velocity(r, d);
      spatial_residual(r, d, NULL, F_ext, F_t);
      ok &= inverse_min_norm_svd(inv, d, F_t, tau) == 0;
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
  printf("bench_inverse: model + min-norm resolver (residual, inverse_min_norm): %.0f samples/s, %.0f ns (target >= %.0f/s)\n",
         rate_state, 1e9 / rate_state, TARGET);
  printf("bench_inverse: model + SVD driver dgelsd only:           %.0f samples/s, %.0f ns\n", rate_svd, 1e9 / rate_svd);
  printf("bench_inverse: full study sample (2 robots, 3 solves, gust): %.0f samples/s, %.0f ns\n", rate_sample,
         1e9 / rate_sample);
  free(inv);
  free(d);
  free(def);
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
