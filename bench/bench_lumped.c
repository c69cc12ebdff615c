/* make bench (issue 22): the LAR on lumped-mass tethers (robots/lar-lumped.json: eight MoorDyn
 * lines of 20 segments in IDA, KLU) against the same runs on rigid and catenary tethers, sampled
 * as `mmsim run` does: the LAR scenario (scenarios/lar-spatial.json, 15 s) and the 10 m/s
 * design wind (scenarios/lar-wind.json, its first WIND_S s; the catenary's is in bench_wind). CPU and wall time of create + every
 * advance, best of RUNS; IDA's steps, residuals, Jacobians, error-test and Newton failures and
 * the CPU time a step (what limits the wind: the LCM is lost there and its slack tethers' segments
 * go slack and taut, so IDA's steps shrink); and the step bound an explicit
 * integrator (MoorDyn's RK2) would need on these lines: MoorDyn's pi l0 / c and the one that
 * accounts for the segment damping (lumped_step_bound). Targets of the issue: lar-lumped >= 185x
 * real time on the LAR scenario, >= 120x in the wind. Figures, not a test. */
#include "codec/codec.h"
#include "model/lumped.h"
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "bench.h"
#include "spatial_run.h"

#define RUNS 3
#define WIND_S 5.0

static int bench_one(const char *label, const SpatialDef *def, double duration, double target) {
  BenchRun b;
  if (bench_spatial_run("bench_lumped", label, def, duration, RUNS, &b)) return -1;
  printf("bench_lumped: %-36s %4.0f s: CPU %7.1f ms, %5.0fx real time (wall %5.0fx)%s; %ld steps (%.1f us CPU each), "
         "%ld residuals, %ld Jacobians, %ld error-test and %ld Newton failures; max error LCM %.1f mm, CPM %.2f mm\n",
         label, duration, b.cpu * 1e3, duration / b.cpu, duration / b.wall,
         target > 0 ? (duration / b.cpu >= target ? " [target met]" : " [below target]") : "", b.st.steps,
         1e6 * b.cpu / (double)(b.st.steps > 0 ? b.st.steps : 1), b.st.residual_evals, b.st.jacobian_evals,
         b.st.error_test_fails, b.st.nonlin_conv_fails, 1e3 * b.e_lcm, 1e3 * b.e_cpm);
  return 0;
}

int main(void) {
  static SpatialDef lar, wind, other;
  static Robot robots[3];
  static const char *const files[3] = {"robots/lar-spatial.json", "robots/lar-catenary.json", "robots/lar-lumped.json"};
  static const char *const names[3] = {"rigid", "catenary", "lumped"};
  char err[2048], label[96];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &lar, err, sizeof err) ||
      codec_load_spatial_scenario_file("scenarios/lar-wind.json", &wind, err, sizeof err))
    return fprintf(stderr, "bench_lumped: %s\n", err), 1;
  int rc = 0;
  for (int i = 0; i < 3 && !rc; i++)
    if (codec_load_robot_file(files[i], &robots[i], err, sizeof err)) return fprintf(stderr, "bench_lumped: %s\n", err), 1;
  for (int i = 0; i < 3 && !rc; i++) {
    other = lar;
    other.robot = robots[i];
    snprintf(label, sizeof label, "lar-spatial on %s tethers", names[i]);
    rc = bench_one(label, &other, lar.duration, i == 2 ? 185.0 : 0.0);
  }
  for (int i = 0; i < 3 && !rc; i += 2) {   /* the catenary in the wind: bench_wind */
    other = wind;
    other.robot = robots[i];
    snprintf(label, sizeof label, "lar-wind on %s tethers", names[i]);
    if (bench_one(label, &other, WIND_S, i == 2 ? 120.0 : 0.0)) printf("bench_lumped: %s: no figure (above)\n", label);
  }
  for (int i = 0; i < robots[2].n_cables && !rc; i++) {
    if (robots[2].cable[i].model != ROBOT_CABLE_LUMPED) continue;
    LumpedLine ln;
    double cfl;
    lumped_line(&robots[2], i, &ln);
    double l0 = 1029.57 / ln.n, h = lumped_step_bound(&ln, l0, &cfl);
    printf("bench_lumped: explicit step bound of a LAR tether (N %d, l0 %.2f m, zeta %.2f): MoorDyn's pi l0/c %.5f s, "
           "RK2 stable with the damping %.5f s (%.2fx smaller); mmsim integrates the nodes implicitly in IDA\n",
           ln.n, l0, ln.zeta, cfl, h, cfl / h);
    break;
  }
  codec_spatial_scenario_free(&lar);
  codec_spatial_scenario_free(&wind);
  return rc ? 1 : 0;
}
