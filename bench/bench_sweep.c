/* make bench: the bare simulation behind one `mmsim sweep` run, the baseline of the sweep's
 * overhead per run: the paper scenario (15 s at its rtol, sampled at its output rate the way
 * srunner_run samples it) created, advanced sample by sample and destroyed, RUNS times in a row.
 * bench/run-sweep-bench.sh compares `mmsim sweep` of the same runs with it.
 * usage: bench_sweep [RUNS]   (default 200; prints the wall time of the loop) */
#include "codec/codec.h"
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "bench.h"
#include "bench_short.h"

int main(int argc, char **argv) {
  SimDef def;
  char err[1024];
  long runs = argc > 1 ? strtol(argv[1], NULL, 10) : 200;
  if (runs < 1 || access("scenarios/paper.json", R_OK) != 0 ||
      codec_load_scenario_file("scenarios/paper.json", &def, err, sizeof err) != 0) {
    fprintf(stderr, "bench_sweep: run from the repository root with RUNS >= 1\n");
    return 1;
  }
  double rate = def.output_rate, T = def.duration, kmax = floor(T * rate + 1e-9);
  long n_k = (long)kmax + 1, n = n_k + (kmax / rate < T * (1 - 1e-12) ? 1 : 0);
  double t0 = now_s();
  for (long r = 0; r < runs; r++) {
    SpatialSim *s = bench_short_sim(&def, err, sizeof err);
    if (!s) {
      fprintf(stderr, "bench_sweep: %s\n", err);
      return 1;
    }
    for (long k = 1; k < n; k++)
      if (ssim_advance(s, k < n_k ? (double)k / rate : T) != 0) {
        fprintf(stderr, "bench_sweep: %s\n", ssim_error(s));
        return 1;
      }
    ssim_destroy(s);
  }
  double wall = now_s() - t0;
  printf("bench_sweep: bare simulation of the paper scenario (%.0f s, rtol %.0e, %ld samples): %ld runs in "
         "%.3f s, %.3f ms per run\n", T, def.rtol, n, runs, wall, 1e3 * wall / (double)runs);
  codec_scenario_free(&def);
  return 0;
}
