/* make bench (issue 22): the LAR's design wind (scenarios/lar-wind.json: 10 m/s along x with
 * 2.5 m/s RMS gusts, holding home) on the rigid, catenary and winch robot files, sampled as
 * `mmsim run` does: wall and CPU time (best of RUNS), the real-time factor, IDA's steps,
 * Jacobians, error-test and Newton failures, and the largest LCM and CPM errors; and the same
 * rigid run without the wind, for the cost of the drag; then the whole 60 s on lar-catenary. The
 * issue's target: the wind scenario on lar-catenary >= 500x real time (the LCM is lost there: the
 * tethers balance at most 15.75 kN sideways against the gust's 29.1 kN, docs/findings.md, and
 * after about 8 s the saturated tethers switch between slack and taut). Figures, not a test. */
#include "codec/codec.h"
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "spatial_run.h"

#define RUNS 3
#define DURATION 10.0   /* s of the 60 s scenario: the catenary run loses the LCM after a few seconds */

/* def run to DURATION at its output rate, best of RUNS; -1 on a failure */
static int bench_one(const char *label, const SpatialDef *def, double duration, int runs, double target) {
  BenchRun b;
  if (bench_spatial_run("bench_wind", label, def, duration, runs, &b)) return -1;
  printf("bench_wind: %-34s %.0f s: %8.1f ms wall, %6.0fx real time (CPU %.1f ms, %.0fx)%s, %ld steps, %ld Jacobians, "
         "%ld error-test and %ld Newton failures; max error LCM %.3f m, CPM %.3f m\n",
         label, duration, b.wall * 1e3, duration / b.wall, b.cpu * 1e3, duration / b.cpu,
         target > 0 ? (duration / b.cpu >= target ? " [target 500x met]" : " [below the 500x target]") : "", b.st.steps,
         b.st.jacobian_evals, b.st.error_test_fails, b.st.nonlin_conv_fails, b.e_lcm, b.e_cpm);
  return 0;
}

int main(void) {
  static SpatialDef def, other;
  static Robot robots[3];
  static const char *const files[3] = {"robots/lar-spatial.json", "robots/lar-catenary.json", "robots/lar-winches.json"};
  static const char *const labels[3] = {"lar-wind on lar-spatial (rigid)", "lar-wind on lar-catenary (tether drag)",
                                        "lar-wind on lar-winches"};
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-wind.json", &def, err, sizeof err))
    return fprintf(stderr, "bench_wind: %s\n", err), 1;
  int rc = 0;
  for (int i = 0; i < 3 && !rc; i++) {
    if (codec_load_robot_file(files[i], &robots[i], err, sizeof err)) return fprintf(stderr, "bench_wind: %s\n", err), 1;
    other = def;
    other.robot = robots[i];
    rc = bench_one(labels[i], &other, DURATION, RUNS, i == 1 ? 500.0 : 0.0);
  }
  other = def;
  other.n_dist = 0;
  if (!rc) rc = bench_one("no wind on lar-spatial (holding home)", &other, DURATION, RUNS, 0.0);
  other = def;
  other.robot = robots[1];
  if (!rc) rc = bench_one("lar-wind on lar-catenary, all of it", &other, def.duration, 1, 500.0);
  codec_spatial_scenario_free(&def);
  return rc ? 1 : 0;
}
