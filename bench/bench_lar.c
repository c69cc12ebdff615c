/* make bench: every shipped example in closed loop, 15 s simulated, sampled at its output rate
 * the way `mmsim run` does it, side by side in one run (the rounds interleave the cases, so the
 * other agents' load falls on all alike): the spatial LAR (scenarios/lar-spatial.json) with
 * both resolvers, the three-body chain (chain-3.json), the 2x6 planar robot (planar-2x6.json),
 * the LAR with winches and on catenaries, and the paper's run on the one model (paper-bodies.json,
 * the paper robot as a robot file; bench/run-prev-bench.sh compares it with the previous
 * release). Wall time of create + every advance, best of RUNS; times real time; best CPU time of
 * the process; IDA steps, residual and Jacobian evaluations. Target (issues 14, 20): every
 * example >= 500x real time, judged on the CPU time (the machine is shared). */
#include "codec/codec.h"
#include "sim/spatial_sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bench.h"

#define RUNS 9
#define TARGET_RT 500.0

typedef struct Case {
  const char *file, *label;
  int resolver;                /* -1: the scenario's own, else a SimResolver */
  SpatialDef sdef;
  double best, best_cpu;
  SimStats st;
} Case;

static int run_spatial(const SpatialDef *def, SimStats *st) {
  char err[1024];
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) return fprintf(stderr, "bench_lar: %s\n", err), -1;
  long n = (long)(def->duration * def->output_rate + 1e-9);
  for (long k = 1; k <= n; k++)
    if (ssim_advance(s, (double)k / def->output_rate) != 0) {
      fprintf(stderr, "bench_lar: %s\n", ssim_error(s));
      ssim_destroy(s);
      return -1;
    }
  *st = ssim_frame(s)->stats;
  ssim_destroy(s);
  return 0;
}

/* usage: bench_lar [LABEL_PART [RUNS]]: only the cases whose label contains LABEL_PART (for a
 * profiler), RUNS rounds */
int main(int argc, char **argv) {
  const char *only = argc > 1 ? argv[1] : NULL;
  int runs = argc > 2 ? atoi(argv[2]) : RUNS;
  static Case cases[] = {
      {.file = "scenarios/lar-spatial.json", .label = "LAR, pinv", .resolver = SIM_RESOLVER_PINV},
      {.file = "scenarios/lar-spatial.json", .label = "LAR, feasible (GLPK LP)", .resolver = SIM_RESOLVER_FEASIBLE},
      {.file = "scenarios/chain-3.json", .label = "chain-3 (3 bodies, 24 cables)", .resolver = -1},
      {.file = "scenarios/planar-2x6.json", .label = "planar-2x6 (dim 2, LP)", .resolver = -1},
      {.file = "scenarios/lar-winches.json", .label = "LAR with winches", .resolver = -1},
      {.file = "scenarios/lar-catenary.json", .label = "LAR on catenaries", .resolver = -1},
      {.file = "scenarios/paper-bodies.json", .label = "paper robot, one model", .resolver = -1},
  };
  int nc = (int)(sizeof cases / sizeof cases[0]), kept = 0;
  char err[2048];
  for (int i = 0; i < nc; i++)
    if (!only || strstr(cases[i].label, only)) cases[kept++] = cases[i];
  nc = kept;
  for (int i = 0; i < nc; i++) {
    Case *c = &cases[i];
    if (codec_load_spatial_scenario_file(c->file, &c->sdef, err, sizeof err))
      return fprintf(stderr, "bench_lar: %s\n", err), 1;
    if (c->resolver >= 0) c->sdef.resolver = (SimResolver)c->resolver;
    c->best = c->best_cpu = 1e300;
  }
  for (int r = 0; r < runs; r++)
    for (int i = 0; i < nc; i++) {
      Case *c = &cases[i];
      double t0 = now_s(), c0 = cpu_s();
      if (run_spatial(&c->sdef, &c->st)) return 1;
      double w = now_s() - t0, cpu = cpu_s() - c0;
      if (w < c->best) c->best = w;
      if (cpu < c->best_cpu) c->best_cpu = cpu;
    }
  for (int i = 0; i < nc; i++) {
    const Case *c = &cases[i];
    double T = c->sdef.duration, rt = T / c->best;
    printf("bench_lar: %-30s %.0f s simulated, %s: %6.2f ms wall, %5.0fx real time (CPU %6.2f ms, %5.0fx; "
           "%ld steps, %ld residual evals, %ld Jacobians)%s\n",
           c->label, T, c->file, c->best * 1e3, rt, c->best_cpu * 1e3, T / c->best_cpu, c->st.steps,
           c->st.residual_evals, c->st.jacobian_evals, T / c->best_cpu >= TARGET_RT ? "" : " BELOW the 500x target");
  }
  for (int i = 0; i < nc; i++) codec_spatial_scenario_free(&cases[i].sdef);
  return 0;   /* figures, not a test */
}
