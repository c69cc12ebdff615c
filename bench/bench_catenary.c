/* make bench (issue 21): one catenary solve at the LAR geometry, warm-started from the solution
 * of a nearby state (the integration's case) and cold (from the chord); and the LAR on catenary
 * tethers (scenarios/lar-catenary.json, 15 s) in closed loop, sampled as `mmsim run` does, best
 * of several runs (wall and CPU), with IDA's own difference-quotient Jacobian and with the
 * structured one (sim/spatial_jac.c); and the same with the tension distribution on the
 * catenaries themselves (scenarios/control/lar-catenary-robot.json: "cable_model": "robot").
 * Targets: warm <= 2 us, cold <= 20 us, the runs >= 500x real time (issue 20: every shipped example). */
#include "codec/codec.h"
#include "model/catenary.h"
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>
#include <time.h>

#include "bench.h"
#include "spatial_run.h"

#define N_SOLVE 200000
#define RUNS 7

/* ns per solve, best of 5 rounds; states wander around the LAR's 5 kN tether */
static double solve_ns(int warm, double *iters) {
  double z = sqrt(1025.0 * 1025.0 - 893.6 * 893.6), w = 0.215 * 9.81, best = 1e300, sink = 0;
  CatenarySol prev, out;
  long it = 0;
  catenary_solve(893.6, z, w, 1e7, 3941.5, NULL, &prev);
  for (int round = 0; round < 5; round++) {
    double t0 = cpu_s();
    it = 0;
    for (int k = 0; k < N_SOLVE; k++) {
      double e = 1e-3 * sin(0.37 * k);   /* mm-scale moves and ~1 N tension changes per step */
      if (catenary_solve(893.6 + e, z - 0.5 * e, w, 1e7, 3941.5 + 1e3 * e, warm ? &prev : NULL, &out)) return -1;
      if (warm) prev = out;
      sink += out.L0;
      it += out.iterations;
    }
    double dt = (cpu_s() - t0) / N_SOLVE * 1e9;
    if (dt < best) best = dt;
  }
  *iters = (double)it / N_SOLVE + 0 * sink;
  return best;
}

int main(void) {
  static SpatialDef def;
  char err[2048];
  double iw, ic, warm = solve_ns(1, &iw), cold = solve_ns(0, &ic);
  printf("bench_catenary: one solve at the LAR tether (893.6 m, chord 1025 m, EA 1e7, T_A 3.94 kN): warm %.0f ns "
         "(%.1f Newton iterations; target <= 2000 ns), cold %.0f ns (%.1f iterations; target <= 20000 ns)\n",
         warm, iw, cold, ic);
  if (codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &def, err, sizeof err)) {
    fprintf(stderr, "bench_catenary: %s\n", err);
    return 1;
  }
  for (int structured = 0; structured < 2; structured++) {
    double best = 1e300, best_cpu = 1e300;
    SpatialFrame last;
    for (int r = 0; r < RUNS; r++) {
      double t0 = now_s(), c0 = cpu_s();
      SpatialSim *s = ssim_create(&def, err, sizeof err);
      if (!s || ssim_use_jacobian(s, structured)) return fprintf(stderr, "bench_catenary: %s\n", err), 1;
      long n = (long)(def.duration * def.output_rate + 1e-9);
      for (long k = 1; k <= n; k++)
        if (ssim_advance(s, (double)k / def.output_rate) != 0) {
          fprintf(stderr, "bench_catenary: %s\n", ssim_error(s));
          ssim_destroy(s);
          return 1;
        }
      double w = now_s() - t0, c = cpu_s() - c0;
      last = *ssim_frame(s);
      ssim_destroy(s);
      if (w < best) best = w;
      if (c < best_cpu) best_cpu = c;
    }
    printf("bench_catenary: LAR on catenary tethers, %.0f s simulated at rtol %g, sampled at %.0f Hz (frames with the "
           "curves), %s: %.1f ms wall, %.0fx real time (CPU %.1f ms, %.0fx; %ld steps, %ld residual evals by IDA, %ld "
           "in all with the Jacobians' columns, %ld of them solving the catenaries; %ld Jacobians; target >= 500x)\n",
           def.duration, def.rtol, def.output_rate,
           structured ? "structured Jacobian (K_B, dF/dT_A)" : "IDA's difference-quotient Jacobian", best * 1e3,
           def.duration / best, best_cpu * 1e3, def.duration / best_cpu, last.stats.steps, last.stats.residual_evals,
           last.stats.model_evals, last.cat_solves, last.stats.jacobian_evals);
  }
  codec_spatial_scenario_free(&def);
  if (codec_load_spatial_scenario_file("scenarios/control/lar-catenary-robot.json", &def, err, sizeof err)) {
    fprintf(stderr, "bench_catenary: %s\n", err);
    return 1;
  }
  BenchRun b;
  if (bench_spatial_run("bench_catenary", "lar-catenary-robot", &def, def.duration, RUNS, &b)) return 1;
  printf("bench_catenary: LAR on catenary tethers with \"cable_model\": \"robot\" (scenarios/control/lar-catenary-robot.json), "
         "%.0f s at %.0f Hz: %.1f ms wall, %.0fx real time (CPU %.1f ms, %.0fx; %ld steps, %ld Jacobians)%s\n",
         def.duration, def.output_rate, b.wall * 1e3, def.duration / b.wall, b.cpu * 1e3, def.duration / b.cpu,
         b.st.steps, b.st.jacobian_evals, def.duration / b.cpu >= 500.0 ? "" : " BELOW the 500x target");
  codec_spatial_scenario_free(&def);
  return 0;   /* figures, not a test */
}
