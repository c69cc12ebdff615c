/* make bench: the paper scenario (§5.2, 15 s simulated) in closed loop at rtol 1e-6, sampled at
 * its output rate the way `mmsim run` does it: wall time (best of several runs), times real
 * time, IDA steps, residual and Jacobian evaluations. Target: >= 1000x real time (<= 15 ms). */
#include "codec/codec.h"
#include "sim/spatial_sim.h"

#include <stdio.h>
#include <unistd.h>

#include "bench.h"
#include "bench_short.h"

#define RUNS 15
#define TARGET_RT 1000.0

/* one run; wall time of create + every advance in *wall, the final statistics in *st */
static int run_once(const SimDef *def, int sampled, double *wall, SimStats *st) {
  char err[512];
  double t0 = now_s();
  SpatialSim *s = bench_short_sim(def, err, sizeof err);
  if (!s) {
    fprintf(stderr, "bench_sim: %s\n", err);
    return -1;
  }
  long n = sampled ? (long)(def->duration * def->output_rate + 1e-9) : 1;
  for (long k = 1; k <= n; k++) {
    double t = sampled ? (double)k / def->output_rate : def->duration;
    if (ssim_advance(s, t) != 0) {
      fprintf(stderr, "bench_sim: %s\n", ssim_error(s));
      ssim_destroy(s);
      return -1;
    }
  }
  *wall = now_s() - t0;
  *st = ssim_frame(s)->stats;
  ssim_destroy(s);
  return 0;
}

int main(void) {
  SimDef def;
  char err[1024];
  const char *src = "scenarios/paper.json";
  if (access(src, R_OK) != 0 || codec_load_scenario_file(src, &def, err, sizeof err) != 0) {
    src = "sim_default_def()";
    def = sim_default_def();
  }
  /* the target is at rtol 1e-6; the scenario's own (more accurate) 1e-8 is shown too */
  const double scenario_rtol = def.rtol, rtols[2] = {1e-6, scenario_rtol};
  int ok = 1;
  for (int case_ = 0; case_ < 3; case_++) {
    int sampled = case_ != 1;
    def.rtol = rtols[case_ == 2];
    double best = 1e300, best_ida = 1e300;
    SimStats st = {0};
    for (int r = 0; r < RUNS; r++) {
      double w;
      if (run_once(&def, sampled, &w, &st) != 0) return 1;
      if (w < best) best = w;
      if (st.wall_s < best_ida) best_ida = st.wall_s;
    }
    double rt = def.duration / best;
    printf("bench_sim: %s, %.0f s at rtol %.0e, %s: best of %d %.2f ms wall (%.0fx real time; "
           "%.2f ms inside IDA), %ld steps, %ld residual evals, %ld Jacobian evals, %ld restarts\n",
           src, def.duration, def.rtol, sampled ? "sampled at output_rate" : "one advance",
           RUNS, 1e3 * best, rt, 1e3 * best_ida, st.steps, st.residual_evals, st.jacobian_evals,
           st.reinits);
    if (case_ == 0) {
      printf("bench_sim: target >= %.0fx real time (<= %.0f ms): %s\n", TARGET_RT,
             1e3 * def.duration / TARGET_RT, rt >= TARGET_RT ? "met" : "MISSED");
      ok = rt >= TARGET_RT;
    }
  }
  codec_scenario_free(&def);
  return ok ? 0 : 1;
}
