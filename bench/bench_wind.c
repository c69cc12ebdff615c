/* make bench (issue 22): the LAR's design wind (scenarios/lar-wind.json: 10 m/s along x with
 * 2.5 m/s RMS gusts, holding home) on the rigid, catenary and winch robot files, sampled as
 * `mmsim run` does: wall and CPU time (best of RUNS), the real-time factor, IDA's steps,
 * Jacobians, error-test and Newton failures, and the largest LCM and CPM errors; and the same
 * rigid run without the wind, for the cost of the drag; then the whole 60 s on lar-catenary. The
 * issue's target: the wind scenario on lar-catenary >= 500x real time (the LCM is lost there: the
 * tethers balance at most 15.75 kN sideways against the gust's 29.1 kN, docs/findings.md, and
 * after about 8 s the saturated tethers switch between slack and taut), with the run's history
 * per 5 s (what limits it). IDA only: the fixed-step rk2 and rk4 on the same wind are in
 * bench_lumped. Figures, not a test. */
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

/* what limits the catenary run: per 5 s of it, IDA's steps, Jacobians, error-test and Newton
 * failures, and how often a commanded tension crossed into or out of its limits or a catenary
 * changed between slack and taut (sampled at 1 kHz: a lower bound on the switchings); not timed */
static int history(const SpatialDef *def) {
  char err[2048];
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) return fprintf(stderr, "bench_wind: history: %s\n", err), -1;
  int nc = def->robot.n_cables, side[ROBOT_MAX_CABLES] = {0}, slack[ROBOT_MAX_CABLES] = {0}, bounds = 0, slacks = 0;
  SimStats last = {0};
  printf("bench_wind: lar-wind on lar-catenary, per 5 s: IDA steps, Jacobians, error-test / Newton failures; tension "
         "limit crossings and slack/taut changes at 1 kHz samples; cables at a limit at the end of the 5 s\n");
  for (long k = 1; k <= (long)(def->duration * 1000 + 1e-9); k++) {
    if (ssim_advance(s, k / 1000.0)) {
      fprintf(stderr, "bench_wind: history: %s\n", ssim_error(s));
      ssim_destroy(s);
      return -1;
    }
    const SpatialFrame *f = ssim_frame(s);
    int at = 0;
    for (int i = 0; i < nc; i++) {
      double t = f->tau_cmd[i];
      int v = t > def->robot.cable[i].tau_max ? 1 : t < def->robot.cable[i].tau_min ? -1 : 0;
      bounds += v != side[i];
      slacks += f->cat[i].slack != slack[i];
      side[i] = v;
      slack[i] = f->cat[i].slack;
      at += v != 0;
    }
    if (k % 5000) continue;
    SimStats st = f->stats;
    printf("  %4.0f-%-4.0f s: %5ld steps, %5ld Jacobians, %4ld / %3ld failures; %4d crossings, %3d slack/taut; %2d of %d "
           "at a limit\n", k / 1000.0 - 5, k / 1000.0, st.steps - last.steps, st.jacobian_evals - last.jacobian_evals,
           st.error_test_fails - last.error_test_fails, st.nonlin_conv_fails - last.nonlin_conv_fails, bounds, slacks, at,
           nc);
    last = st;
    bounds = slacks = 0;
  }
  ssim_destroy(s);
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
  if (!rc) rc = history(&other);
  codec_spatial_scenario_free(&def);
  return rc ? 1 : 0;
}
