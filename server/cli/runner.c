/* One closed-loop run of a scenario, sampled at its output rate and reduced to the figures of
 * summary.json (runner.h): the loop `mmsim run` and `mmsim sweep` share. */
#include "cli/runner.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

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

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

RunnerStatus runner_run(const SimDef *def, const RunnerHooks *h, Summary *sum) {
  static const RunnerHooks none;
  char err[512];
  if (!h) h = &none;
  double t0 = now_s();
  summary_init(sum, def->name);
  Sim *sim = sim_create(def, err, sizeof err);
  if (!sim) {
    snprintf(sum->status, sizeof sum->status, "failed");
    snprintf(sum->message, sizeof sum->message, "%s", err);
    return RUNNER_SETUP_FAILED;
  }

  /* samples at k / output_rate, and the end of the run if it falls between two */
  double rate = def->output_rate, T = def->duration;
  long n_k = (long)floor(T * rate + 1e-9) + 1, n_samples = runner_n_samples(def);
  RunnerStatus st = RUNNER_OK;
  RunnerAcc acc;
  double row[RUNCSV_NCOL];
  runner_acc_init(&acc);
  double deadline = h->wall_limit_s > 0 ? t0 + h->wall_limit_s : INFINITY;
  for (long k = 0; k < n_samples; k++) {
    double t = k < n_k ? (double)k / rate : T;
    /* the deadline inside each advance (every few solver steps) and between samples, where
     * short output intervals would never let the advance see it */
    int adv = k > 0 ? sim_advance_until(sim, t, deadline) : 0;
    if (adv == 0 && k + 1 < n_samples && now_s() > deadline) adv = 1;
    if (adv < 0) {
      const char *msg = sim_error(sim);
      st = strstr(msg, "left the workspace") ? RUNNER_OUTSIDE_WORKSPACE : RUNNER_SOLVER_FAILED;
      snprintf(sum->status, sizeof sum->status, "failed");
      snprintf(sum->message, sizeof sum->message, "%s", msg);
      break;
    }
    if (adv > 0) {
      st = RUNNER_TIMEOUT;
      snprintf(sum->status, sizeof sum->status, "timeout");
      snprintf(sum->message, sizeof sum->message, "wall-time limit of %.9g s reached", h->wall_limit_s);
      break;
    }
    runner_acc_sample(&acc, sim_frame(sim), row);
    if (h->row && h->row(h->user, row) != 0) {
      st = RUNNER_ROW_FAILED;
      break;
    }
    if (h->progress) h->progress(h->user, t, T);
  }
  runner_acc_summary(&acc, sim_frame(sim), def, sum);
  sim_destroy(sim);
  return st;
}
