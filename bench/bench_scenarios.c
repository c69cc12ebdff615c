/* make bench: every shipped scenario (each .json of scenarios/ and scenarios/control/) in closed loop
 * over its whole duration, sampled at its output rate and read frame by frame the way `mmsim run`
 * runs it (on the generic model, ssim_*; a short-form one through ssim_def_from_planar), plus
 * the LAR with the tension LP (issue 20 counts it). ROUNDS interleaved rounds (the other agents'
 * load falls on all alike), best CPU time of the process per case, so times real
 * time by CPU; IDA steps. Target (issue 20): every example >= 500x real time. The catenary and
 * lumped-tether runs are listed but belong to their own issues (21, 22). Not a test: it prints. */
#include "codec/codec.h"
#include "sim/sim.h"
#include "sim/spatial_sim.h"

#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "bench_short.h"

#define ROUNDS 5
#define TARGET_RT 500.0
#define MAX_CASES 64

typedef struct Case {
  char file[256], label[320];
  int spatial, tethers;          /* tethers: catenary or lumped cables (not this bench's target) */
  SpatialDef sdef;
  SimDef pdef;
  double duration, best_cpu;
  double read;                   /* a sum of what the frames showed (so that they are read) */
  long steps;
} Case;

/* one run, every output sample read as mmsim run reads it (a short-form scenario on the generic
 * model through ssim_def_from_planar, bench_short.h); -1 on a failure (printed) */
static int run_case(Case *c) {
  char err[1024];
  double acc = 0;
  SpatialSim *s = c->spatial ? ssim_create(&c->sdef, err, sizeof err) : bench_short_sim(&c->pdef, err, sizeof err);
  if (!s) return fprintf(stderr, "bench_scenarios: %s: %s\n", c->file, err), -1;
  double rate = c->spatial ? c->sdef.output_rate : c->pdef.output_rate;
  long n = (long)(c->duration * rate + 1e-9);
  for (long k = 1; k <= n; k++) {
    if (ssim_advance(s, (double)k / rate) != 0) {
      fprintf(stderr, "bench_scenarios: %s: %s\n", c->file, ssim_error(s));
      ssim_destroy(s);
      return -1;
    }
    const SpatialFrame *f = ssim_frame(s);
    acc += f->tau[0] + f->err_pos[0][0];
  }
  c->steps = ssim_frame(s)->stats.steps;
  ssim_destroy(s);
  c->read = acc;
  return 0;
}

static int load_case(Case *c, const char *file, int resolver) {
  char err[2048];
  snprintf(c->file, sizeof c->file, "%s", file);
  snprintf(c->label, sizeof c->label, "%s%s", file, resolver >= 0 ? " (resolver feasible: the LP)" : "");
  c->spatial = codec_scenario_is_spatial(file);
  c->best_cpu = 1e300;
  if (c->spatial) {
    if (codec_load_spatial_scenario_file(file, &c->sdef, err, sizeof err))
      return fprintf(stderr, "bench_scenarios: %s\n", err), -1;
    if (resolver >= 0) c->sdef.resolver = (SimResolver)resolver;
    for (int i = 0; i < c->sdef.robot.n_cables; i++) c->tethers |= c->sdef.robot.cable[i].model != ROBOT_CABLE_RIGID;
    c->duration = c->sdef.duration;
  } else {
    if (codec_load_scenario_file(file, &c->pdef, err, sizeof err)) return fprintf(stderr, "bench_scenarios: %s\n", err), -1;
    c->duration = c->pdef.duration;
  }
  return 0;
}

int main(void) {
  static Case cases[MAX_CASES];
  int nc = 0;
  glob_t g;
  const char *const pats[2] = {"scenarios/*.json", "scenarios/control/*.json"};
  for (int p = 0; p < 2; p++) {
    if (glob(pats[p], 0, NULL, &g) != 0) continue;
    for (size_t k = 0; k < g.gl_pathc && nc < MAX_CASES - 1; k++) {
      if (load_case(&cases[nc], g.gl_pathv[k], -1)) return 1;
      nc++;
      if (strcmp(g.gl_pathv[k], "scenarios/lar-spatial.json") == 0 && nc < MAX_CASES - 1) {
        if (load_case(&cases[nc], g.gl_pathv[k], SIM_RESOLVER_FEASIBLE)) return 1;
        nc++;
      }
    }
    globfree(&g);
  }
  const char *env = getenv("BENCH_SCENARIO_ROUNDS");
  int rounds = env && atoi(env) > 0 ? atoi(env) : ROUNDS;
  for (int r = 0; r < rounds; r++)
    for (int i = 0; i < nc; i++) {
      double c0 = cpu_s();
      if (run_case(&cases[i])) return 1;
      double cpu = cpu_s() - c0;
      if (cpu < cases[i].best_cpu) cases[i].best_cpu = cpu;
    }
  double la[3] = {0, 0, 0};
  FILE *f = fopen("/proc/loadavg", "r");
  if (f) {
    if (fscanf(f, "%lf %lf %lf", &la[0], &la[1], &la[2]) != 3) la[0] = la[1] = la[2] = 0;
    fclose(f);
  }
  printf("bench_scenarios: every shipped scenario, sampled and read at its output rate, best CPU of %d rounds "
         "(load average %.2f %.2f %.2f); target >= %.0fx real time\n", rounds, la[0], la[1], la[2], TARGET_RT);
  printf("  %-62s %-8s %7s %6s %10s %9s\n", "scenario", "form", "sim s", "steps", "CPU ms", "x real");
  for (int i = 0; i < nc; i++) {
    const Case *c = &cases[i];
    double rt = c->duration / c->best_cpu;
    printf("  %-62s %-8s %7.1f %6ld %10.2f %8.0fx%s\n", c->label, c->spatial ? "bodies" : "short", c->duration,
           c->steps, c->best_cpu * 1e3, rt,
           c->tethers ? "  (tethers: issues 21/22, not this target)" : rt >= TARGET_RT ? "" : "  BELOW the target");
  }
  for (int i = 0; i < nc; i++) {
    if (cases[i].spatial) codec_spatial_scenario_free(&cases[i].sdef);
    else codec_scenario_free(&cases[i].pdef);
  }
  return 0;   /* figures, not a test */
}
