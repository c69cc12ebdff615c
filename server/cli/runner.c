/* One closed-loop run of a scenario, sampled at its output rate and reduced to the figures of
 * summary.json (runner.h): the loop `mmsim run` and `mmsim sweep` share. */
#include "cli/runner.h"
#include "cli/spatial_runner.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>

#define DEG (180.0 / M_PI)

static const char *const status_names[RUNNER_N_STATUS] = {
  "ok", "setup_failed", "solver_failed", "outside_workspace", "timeout", "row_failed",
};

const char *runner_status_name(RunnerStatus st) {
  return st >= 0 && st < RUNNER_N_STATUS ? status_names[st] : "unknown";
}

void runner_acc_init(RunnerAcc *a) { memset(a, 0, sizeof *a); }

void runner_acc_sample(RunnerAcc *a, const SimFrame *fr, double row[RUNCSV_NCOL]) {
  runcsv_row(fr, row);
  int sat = 0, push = 0;
  for (int i = 0; i < MODEL_NT; i++) {
    int st = i / MODEL_NC;
    sat |= fr->saturated[i];
    push |= fr->push[i];
    a->tau_peak[st] = fmax(a->tau_peak[st], fabs(fr->tau[i]));
    a->tau_cmd_peak[st] = fmax(a->tau_cmd_peak[st], fabs(fr->tau_cmd[i]));
    a->tau_min[st] = a->n == 0 && i % MODEL_NC == 0 ? fr->tau[i] : fmin(a->tau_min[st], fr->tau[i]);
  }
  for (int st = 0; st < 2; st++) {
    const double *e = fr->err + 3 * st, *F = st ? fr->F_d : fr->F_D;
    double pos = 1e3 * hypot(e[0], e[1]), rot = DEG * fabs(e[2]);
    a->pos_max[st] = fmax(a->pos_max[st], pos);
    a->rot_max[st] = fmax(a->rot_max[st], rot);
    a->pos_sq[st] += pos * pos;
    a->pos_last[st] = pos;
    a->rot_last[st] = rot;
    a->F_peak[st] = fmax(a->F_peak[st], hypot(F[0], F[1]));
  }
  a->n_sat += sat;
  a->n_push += push;
  a->n_infeasible += fr->infeasible;
  a->n++;
}

void runner_acc_summary(const RunnerAcc *a, const SimFrame *fr, const SimDef *def, Summary *s) {
  static const char *const stage[2] = {"macro", "micro"};
  char key[64];
  summary_set(s, "duration_s", fr->t);
  summary_set(s, "samples", (double)a->n);
  for (int st = 0; st < 2; st++) {
#define SET(name, v) (snprintf(key, sizeof key, "%s." name, stage[st]), summary_set(s, key, (v)))
    SET("pos_err_max_mm", a->pos_max[st]);
    SET("rot_err_max_deg", a->rot_max[st]);
    SET("pos_err_final_mm", a->pos_last[st]);
    SET("rot_err_final_deg", a->rot_last[st]);
    SET("pos_err_rms_mm", a->n ? sqrt(a->pos_sq[st] / a->n) : NAN);
    SET("tau_peak_N", a->tau_peak[st]);
    SET("tau_cmd_peak_N", a->tau_cmd_peak[st]);
    SET("tau_min_N", a->tau_min[st]);
#undef SET
    summary_set(s, st ? "micro.F_d_peak_N" : "macro.F_D_peak_N", a->F_peak[st]);
  }
  summary_set(s, "improvement_ratio", a->pos_max[1] > 0 ? a->pos_max[0] / a->pos_max[1] : INFINITY);
  summary_set(s, "rot_improvement_ratio", a->rot_max[1] > 0 ? a->rot_max[0] / a->rot_max[1] : INFINITY);
  summary_set(s, "saturated_fraction", a->n ? (double)a->n_sat / a->n : NAN);
  summary_set(s, "push_fraction", a->n ? (double)a->n_push / a->n : NAN);
  summary_set(s, "infeasible_fraction", a->n ? (double)a->n_infeasible / a->n : NAN);
  runner_summary_solver(s, &fr->stats, fr->t, def->rtol, fr->failed);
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
