/* make bench (issue 22): the LAR on lumped-mass tethers (robots/lar-lumped.json: eight MoorDyn
 * lines of 20 segments) against the same runs on rigid and catenary tethers, sampled as `mmsim
 * run` does: the LAR scenario (scenarios/lar-spatial.json, 15 s; on lumped tethers with IDA, rk2
 * and rk4 at the automatic step) and the 10 m/s design wind (scenarios/lar-wind.json, all 60 s)
 * on lumped (rk2/rk4 at scenarios/lar-wind-rk2.json's 6 ms) and catenary tethers with each integrator (solver.method: IDA in KLU, the fixed-step
 * rk2 and rk4; docs/sim.md). CPU and wall time of create + every advance, best of RUNS; steps,
 * residuals (rates for rk2/rk4), Jacobians, error-test and Newton failures and the CPU time a
 * step; for the wind the largest LCM and CPM position differences from the IDA run over the
 * first 10 s (before the LCM is lost: the tethers balance at most 15.75 kN sideways against the
 * gust's 29.1 kN) and over the 60 s; and the explicit step bounds of a LAR tether: MoorDyn's
 * pi l0 / c and the one that accounts for the segment damping (lumped_step_bound_rk). Targets of
 * the issue: lar-lumped >= 185x real time on the LAR scenario, >= 120x in the wind, the wind on
 * lar-catenary >= 500x. Figures, not a test. */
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
#define CMP_S 10.0           /* s: the LAR holds in the wind this long (the runs can be compared) */
#define CAT_DT 0.02          /* s: rk2/rk4's step on catenary tethers (the automatic one, the closed loop's, is 0.25 s) */
#define LUMP_WIND_DT 0.006   /* s: on lumped tethers in the wind, scenarios/lar-wind-rk2.json's (0.8 x the lines' bound:
                                the automatic 0.9 x blew a line at t = 46.8 s with OpenBLAS's SkylakeX kernels) */
#define MAX_SAMPLES 2000     /* 60 s at lar-wind's 20 Hz, and the start */

static const char *const method_names[3] = {"ida", "rk2", "rk4"};

/* one run of def (CPU and wall timed, create included) with bodies 0 and 1's positions at every
 * output sample into p; the number of samples, or -1 (printed) */
static long track(const SpatialDef *def, double (*p)[2][3], BenchRun *b) {
  char err[2048];
  double t0 = now_s(), c0 = cpu_s();
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) return fprintf(stderr, "bench_lumped: %s\n", err), -1;
  long n = (long)(def->duration * def->output_rate + 1e-9);
  if (n >= MAX_SAMPLES) n = MAX_SAMPLES - 1;
  for (long k = 0; k <= n; k++) {
    if (k > 0 && ssim_advance(s, (double)k / def->output_rate)) {
      fprintf(stderr, "bench_lumped: %s\n", ssim_error(s));
      ssim_destroy(s);
      return -1;
    }
    memcpy(p[k], ssim_frame(s)->p, sizeof p[k]);
  }
  b->wall = now_s() - t0;
  b->cpu = cpu_s() - c0;
  b->st = ssim_frame(s)->stats;
  ssim_destroy(s);
  return n + 1;
}

/* the largest distance of body j between two tracks over the samples up to T */
static double track_diff(double (*a)[2][3], double (*b)[2][3], long n, double rate, double T, int j) {
  double e = 0;
  for (long k = 0; k < n && k <= (long)(T * rate + 1e-9); k++) {
    double d[3] = {a[k][j][0] - b[k][j][0], a[k][j][1] - b[k][j][1], a[k][j][2] - b[k][j][2]};
    e = fmax(e, sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]));
  }
  return e;
}

/* the wind on one robot with each integrator (rk2, rk4 at step dt; 0 automatic): CPU, real-time
 * factor, steps, and the differences from the IDA run */
static int methods(const char *label, const SpatialDef *wind, double dt, double target) {
  static double p[3][MAX_SAMPLES][2][3];
  static SpatialDef d;
  long n = 0;
  for (int m = 0; m < 3; m++) {
    BenchRun b;
    d = *wind;
    d.method = (SimMethod)m;
    d.dt = m ? dt : 0.0;
    if ((n = track(&d, p[m], &b)) < 0) return -1;
    double rtf = d.duration / b.cpu;
    printf("bench_lumped: %-26s %s%s: CPU %8.1f ms, %6.0fx real time (wall %6.0fx)%s; %6ld steps, %7ld %s",
           label, method_names[m], m ? (dt > 0 ? " (dt given)" : " (dt auto)") : "           ", b.cpu * 1e3, rtf,
           d.duration / b.wall, rtf >= target ? " [target met]" : " [below target]", b.st.steps, b.st.residual_evals,
           m ? "rates" : "residuals");
    /* IDA: how far the bodies went from the start (the scale of the differences); rk2/rk4: the
     * differences from IDA, over 5 s, CMP_S and all of it */
    static double start[MAX_SAMPLES][2][3];
    for (long k = 0; k < n && !m; k++) memcpy(start[k], p[0][0], sizeof start[k]);
    double (*ref)[2][3] = m ? p[0] : start, win[3] = {5.0, CMP_S, d.duration};
    printf("; %s", m ? "vs IDA" : "moved");
    for (int w = 0; w < 3; w++)
      printf("%s LCM %.3g m, CPM %.3g m over %.0f s", w ? "," : "", track_diff(ref, p[m], n, d.output_rate, win[w], 0),
             track_diff(ref, p[m], n, d.output_rate, win[w], 1), win[w]);
    printf("\n");
  }
  return 0;
}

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
  for (int m = SIM_METHOD_RK2; m <= SIM_METHOD_RK4 && !rc; m++) {   /* the same on lumped tethers, explicit */
    other = lar;
    other.robot = robots[2];
    other.method = (SimMethod)m;
    snprintf(label, sizeof label, "lar-spatial on lumped, %s (dt auto)", method_names[m]);
    rc = bench_one(label, &other, lar.duration, 185.0);
  }
  other = wind;
  other.robot = robots[2];
  if (!rc) rc = methods("lar-wind on lumped", &other, LUMP_WIND_DT, 120.0);
  other.robot = robots[1];
  if (!rc) rc = methods("lar-wind on catenary", &other, CAT_DT, 500.0);
  for (int i = 0; i < robots[2].n_cables && !rc; i++) {
    if (robots[2].cable[i].model != ROBOT_CABLE_LUMPED) continue;
    LumpedLine ln;
    double cfl;
    lumped_line(&robots[2], i, &ln);
    double l0 = 1029.57 / ln.n, h = lumped_step_bound(&ln, l0, &cfl);
    printf("bench_lumped: explicit step bound of a LAR tether (N %d, l0 %.2f m, zeta %.2f): MoorDyn's pi l0/c %.5f s, "
           "RK2 stable with the damping %.5f s (%.2fx smaller), RK4 %.5f s (at the nominal length; rk2/rk4 take 0.9 x "
           "the bound at the start's)\n", ln.n, l0, ln.zeta, cfl, h, cfl / h, lumped_step_bound_rk(&ln, l0, 4, NULL));
    break;
  }
  codec_spatial_scenario_free(&lar);
  codec_spatial_scenario_free(&wind);
  return rc ? 1 : 0;
}
