/* Shared by the spatial make-bench programs: one closed-loop run sampled as `mmsim run` samples it
 * (ssim_advance at the output rate), best of `runs` by wall and by CPU time, with the largest LCM
 * (body 0) and CPM (body 1) position errors and the last run's solver counts. */
#ifndef MMSIM_BENCH_SPATIAL_RUN_H
#define MMSIM_BENCH_SPATIAL_RUN_H

#include <math.h>
#include <stdio.h>

#include "sim/spatial_sim.h"

#include "bench.h"

typedef struct BenchRun {
  double wall, cpu;        /* s, best of the runs */
  double e_lcm, e_cpm;     /* m */
  SimStats st;
} BenchRun;

/* 0 ok; -1 on a failure, printed after tag and label */
static inline int bench_spatial_run(const char *tag, const char *label, const SpatialDef *def, double duration, int runs,
                                    BenchRun *out) {
  char err[2048];
  out->wall = out->cpu = 1e300;
  for (int r = 0; r < runs; r++) {
    double t0 = now_s(), c0 = cpu_s();
    SpatialSim *s = ssim_create(def, err, sizeof err);
    if (!s) return fprintf(stderr, "%s: %s: %s\n", tag, label, err), -1;
    long n = (long)(duration * def->output_rate + 1e-9);
    out->e_lcm = out->e_cpm = 0;
    for (long k = 1; k <= n; k++) {
      if (ssim_advance(s, (double)k / def->output_rate) != 0) {
        fprintf(stderr, "%s: %s: %s\n", tag, label, ssim_error(s));
        ssim_destroy(s);
        return -1;
      }
      const SpatialFrame *f = ssim_frame(s);
      out->e_lcm = fmax(out->e_lcm, sqrt(f->err_pos[0][0] * f->err_pos[0][0] + f->err_pos[0][1] * f->err_pos[0][1] +
                                         f->err_pos[0][2] * f->err_pos[0][2]));
      out->e_cpm = fmax(out->e_cpm, sqrt(f->err_pos[1][0] * f->err_pos[1][0] + f->err_pos[1][1] * f->err_pos[1][1] +
                                         f->err_pos[1][2] * f->err_pos[1][2]));
    }
    double w = now_s() - t0, c = cpu_s() - c0;
    out->st = ssim_frame(s)->stats;
    ssim_destroy(s);
    out->wall = fmin(out->wall, w);
    out->cpu = fmin(out->cpu, c);
  }
  return 0;
}

#endif
