/* make bench: the spatial LAR scenario (scenarios/lar-spatial.json, 15 s simulated) in closed
 * loop, sampled at its output rate the way `mmsim run` does it: wall time of create + every
 * advance (best of several runs, the machine is shared), times real time, IDA steps, residual
 * and Jacobian evaluations, for both resolvers; also the best CPU time of the process, which
 * other agents' load does not inflate. Target (issue 14): >= 500x real time. */
#include "codec/codec.h"
#include "sim/spatial_sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "bench.h"

#define RUNS 9
#define TARGET_RT 500.0

static double cpu_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int run_once(const SpatialDef *def, double *wall, double *cpu, SpatialFrame *last) {
  char err[1024];
  double t0 = now_s(), c0 = cpu_s();
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) return fprintf(stderr, "bench_lar: %s\n", err), -1;
  long n = (long)(def->duration * def->output_rate + 1e-9);
  for (long k = 1; k <= n; k++)
    if (ssim_advance(s, (double)k / def->output_rate) != 0) {
      fprintf(stderr, "bench_lar: %s\n", ssim_error(s));
      ssim_destroy(s);
      return -1;
    }
  *wall = now_s() - t0;
  *cpu = cpu_s() - c0;
  *last = *ssim_frame(s);
  ssim_destroy(s);
  return 0;
}

int main(void) {
  static SpatialDef def;
  static SpatialFrame last;
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &def, err, sizeof err)) {
    fprintf(stderr, "bench_lar: %s\n", err);
    return 1;
  }
  int ok = 1;
  for (int res = 0; res < 2; res++) {
    double best = 1e300, best_cpu = 1e300;
    def.resolver = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
    for (int r = 0; r < RUNS; r++) {
      double w, c;
      if (run_once(&def, &w, &c, &last)) return 1;
      if (w < best) best = w;
      if (c < best_cpu) best_cpu = c;
    }
    double rt = def.duration / best;
    printf("bench_lar: LAR scenario %s, %.0f s simulated at rtol %g, sampled at %.0f Hz: %.1f ms wall, %.0fx real time "
           "(CPU %.1f ms, %.0fx; %ld steps, %ld residual evals, %ld Jacobians)%s\n",
           res ? "feasible (GLPK LP)" : "pinv", def.duration, def.rtol, def.output_rate, best * 1e3, rt, best_cpu * 1e3,
           def.duration / best_cpu, last.stats.steps,
           last.stats.residual_evals, last.stats.jacobian_evals, res ? "" : (rt >= TARGET_RT ? " (target >= 500x)" : " BELOW the 500x target"));
    if (!res && rt < TARGET_RT) ok = 0;
  }
  codec_spatial_scenario_free(&def);
  return ok ? 0 : 0;   /* a figure, not a test: make bench reports it */
}
