/* One closed-loop run of a scenario, sampled at its output rate and reduced to the figures of
 * summary.json (runner.h): the loop `mmsim run` and `mmsim sweep` share. */
#include "cli/runner.h"
#include "cli/spatial_runner.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>

static const char *const status_names[RUNNER_N_STATUS] = {
  "ok", "setup_failed", "solver_failed", "outside_workspace", "timeout", "row_failed",
};

const char *runner_status_name(RunnerStatus st) {
  return st >= 0 && st < RUNNER_N_STATUS ? status_names[st] : "unknown";
}

void runner_summary_solver(Summary *s, const SimStats *st, double t, double rtol, int failed) {
  summary_set(s, "solver.steps", (double)st->steps);
  summary_set(s, "solver.residual_evals", (double)st->residual_evals);
  summary_set(s, "solver.jacobian_evals", (double)st->jacobian_evals);
  summary_set(s, "solver.error_test_fails", (double)st->error_test_fails);
  summary_set(s, "solver.nonlin_conv_fails", (double)st->nonlin_conv_fails);
  summary_set(s, "solver.reinits", (double)st->reinits);
  summary_set(s, "solver.rtol", rtol);
  summary_set(s, "solver.wall_s", st->wall_s);
  summary_set(s, "solver.realtime_factor", st->wall_s > 0 ? t / st->wall_s : INFINITY);
  summary_set(s, "solver.failed", failed ? 1.0 : 0.0);
}

long runner_n_samples(const SimDef *def) {
  double rate = def->output_rate, T = def->duration;
  double kmax = floor(T * rate + 1e-9);
  return (long)kmax + 1 + (kmax / rate < T * (1 - 1e-12) ? 1 : 0);
}

/* the planar row of each generic sample for the caller's hooks */
typedef struct View {
  const RunnerHooks *h;
  const Robot *r;
  double row[RUNCSV_NCOL];
} View;

static int view_row(void *user, const SpatialFrame *fr) {
  View *v = user;
  runcsv_row_spatial(v->r, fr, v->row);
  return v->h->row ? v->h->row(v->h->user, v->row) : 0;
}

static void view_progress(void *user, double t, double T) {
  const View *v = user;
  v->h->progress(v->h->user, t, T);
}

/* the short form read into the body-named definition, run by srunner_run (one simulator) */
RunnerStatus runner_run(const SimDef *def, const RunnerHooks *h, Summary *sum) {
  static const RunnerHooks none;
  char err[512];
  if (!h) h = &none;
  SpatialDef *sd = malloc(sizeof *sd);
  if (!sd || ssim_def_from_planar(def, sd, err, sizeof err)) {
    summary_init(sum, def->name);
    snprintf(sum->status, sizeof sum->status, "failed");
    snprintf(sum->message, sizeof sum->message, "%s", sd ? err : "out of memory");
    free(sd);
    return RUNNER_SETUP_FAILED;
  }
  View v = {.h = h, .r = &sd->robot};
  SrunnerHooks sh = {.row = view_row, .progress = h->progress ? view_progress : NULL, .user = &v,
                     .wall_limit_s = h->wall_limit_s};
  RunnerStatus st = srunner_run(sd, &sh, sum);
  if (st == RUNNER_SOLVER_FAILED && strstr(sum->message, "left the workspace")) st = RUNNER_OUTSIDE_WORKSPACE;
  for (int i = 0; i < sd->n_dist; i++) dist_free(&sd->dist[i]);
  free(sd);
  return st;
}
