/* One closed-loop run of a spatial scenario, sampled at its output rate and reduced to the
 * figures of summary.json (spatial_runner.h): the loop `mmsim run` and `mmsim sweep` share. */
#include "cli/spatial_runner.h"
#include "codec/codec.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#define RAD2DEG (180.0 / 3.14159265358979323846)

/* per-stage figures over the samples (stage = body 0 "macro", body 1 "micro") */
typedef SrunnerAcc Acc;

_Static_assert(ROBOT_MAX_CABLES <= SUMMARY_LIST_MAX && ROBOT_MAX_BODIES <= SUMMARY_LIST_MAX, "SUMMARY_LIST_MAX");

void srunner_acc_init(Acc *a, const SpatialSim *sim) {
  memset(a, 0, sizeof *a);
  a->tau_min[0] = a->tau_min[1] = INFINITY;
  for (int j = 0; j < ROBOT_MAX_BODIES; j++) a->b_tau_min[j] = INFINITY;
  if (ssim_start_state(sim, a->start_offset_mm, a->start_tau_N)) {
    a->n_cat = ssim_frame(sim)->n_cat + ssim_frame(sim)->n_lump;
    for (int j = 0; j < ROBOT_MAX_BODIES; j++) a->start_offset_mm[j] *= 1e3;
  }
}

static double norm3(const double x[3]) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

void srunner_acc_sample(Acc *a, const Robot *r, const SpatialFrame *fr) {
  for (int j = 0; j < r->n_bodies; j++) {
    double pe = norm3(fr->err_pos[j]) * 1e3, re = norm3(fr->err_rot[j]) * RAD2DEG;
    a->b_pos_max[j] = fmax(a->b_pos_max[j], pe);
    a->b_rot_max[j] = fmax(a->b_rot_max[j], re);
    a->b_pos_sq[j] += pe * pe;
    a->b_pos_final[j] = pe;
    a->b_rot_final[j] = re;
    if (j < 2) a->F_peak[j] = fmax(a->F_peak[j], hypot(fr->F_ext[j][0], fr->F_ext[j][1]));
  }
  int sat = 0, push = 0;
  for (int i = 0; i < r->n_cables; i++) {
    int b = r->cable[i].body, st = b < 2 ? b : 1;
    a->b_tau_peak[b] = fmax(a->b_tau_peak[b], fabs(fr->tau[i]));
    a->b_tau_min[b] = fmin(a->b_tau_min[b], fr->tau[i]);
    a->tau_peak[st] = fmax(a->tau_peak[st], fabs(fr->tau[i]));
    a->cmd_peak[st] = fmax(a->cmd_peak[st], fabs(fr->tau_cmd[i]));
    a->tau_min[st] = fmin(a->tau_min[st], fr->tau[i]);
    sat |= fr->saturated[i];
    push |= fr->push[i];
  }
  a->n_sat += sat;
  a->n_push += push;
  a->n_inf += fr->infeasible;
  a->drift = fmax(a->drift, fr->quat_drift);
  a->winch_power = fmax(a->winch_power, fr->winch_power_W);
  a->n_winch_limited += fr->winch_limited;
  a->n++;
  if (!a->n_cat) return;
  int slack = 0;
  for (int i = 0; i < r->n_cables; i++) {
    if (r->cable[i].model == ROBOT_CABLE_LUMPED) {   /* issue 22: slack is a segment at zero */
      a->sag_max_m = fmax(a->sag_max_m, fr->lump_sag[i]);
      a->T_B_max_N = fmax(a->T_B_max_N, fr->lump_TB[i]);
      slack |= !(fr->lump_TA[i] > 0) || !(fr->lump_TB[i] > 0);
    }
    if (r->cable[i].model != ROBOT_CABLE_CATENARY) continue;
    a->sag_max_m = fmax(a->sag_max_m, catenary_sag(&fr->cat[i]));
    a->T_B_max_N = fmax(a->T_B_max_N, fr->cat[i].T_B);
    slack |= fr->cat[i].slack;
  }
  a->n_slack += slack;
  a->newton_iterations_max = fr->cat_iterations_max;
}

static int has_winches(const Robot *r) {
  int w = 0;
  for (int i = 0; i < r->n_cables; i++) w |= r->cable[i].winch.bandwidth_hz > 0;
  return w;
}

int srunner_key_len(const SpatialDef *def, int short_form, int key, int r) {
  const Robot *rb = &def->robot;
  int flexible = 0;
  for (int i = 0; i < rb->n_cables; i++) flexible |= rb->cable[i].model != ROBOT_CABLE_RIGID;
  if (key >= 0) return strncmp(summary_key(key), "winch.", 6) != 0 || has_winches(rb);
  const char *name = summary_run_key(r);
  if (strncmp(name, "bodies.", 7) == 0) return short_form ? 0 : rb->n_bodies;
  if (!flexible) return 0;
  return strcmp(name, "start.offset_mm") == 0 ? rb->n_bodies : strcmp(name, "start.tau_N") == 0 ? rb->n_cables : 1;
}

/* the run keys "bodies.*" of a body-named run: every body's figures, in the robot file's order */
void srunner_acc_bodies(Summary *s, const Acc *a, const SpatialDef *def) {
  int nb = def->robot.n_bodies;
  double rms[ROBOT_MAX_BODIES], tau_min[ROBOT_MAX_BODIES];
  for (int j = 0; j < nb; j++) {
    rms[j] = a->n ? sqrt(a->b_pos_sq[j] / a->n) : NAN;
    tau_min[j] = isfinite(a->b_tau_min[j]) ? a->b_tau_min[j] : NAN;   /* no cable, or no sample */
  }
  summary_set_run(s, "bodies.pos_err_max_mm", a->b_pos_max, nb);
  summary_set_run(s, "bodies.rot_err_max_deg", a->b_rot_max, nb);
  summary_set_run(s, "bodies.pos_err_final_mm", a->b_pos_final, nb);
  summary_set_run(s, "bodies.rot_err_final_deg", a->b_rot_final, nb);
  summary_set_run(s, "bodies.pos_err_rms_mm", rms, nb);
  summary_set_run(s, "bodies.tau_peak_N", a->b_tau_peak, nb);
  summary_set_run(s, "bodies.tau_min_N", tau_min, nb);
}

void srunner_acc_summary(Summary *s, const Acc *a, const SpatialFrame *fr, const SpatialDef *def) {
  static const char *const stage[2] = {"macro", "micro"};
  char key[64];
  int ns = def->robot.n_bodies < 2 ? 1 : 2;
  summary_set(s, "duration_s", fr->t);
  summary_set(s, "samples", (double)a->n);
  for (int st = 0; st < ns; st++) {
#define SET(name, v) (snprintf(key, sizeof key, "%s." name, stage[st]), summary_set(s, key, (v)))
    SET("pos_err_max_mm", a->b_pos_max[st]);
    SET("rot_err_max_deg", a->b_rot_max[st]);
    SET("pos_err_final_mm", a->b_pos_final[st]);
    SET("rot_err_final_deg", a->b_rot_final[st]);
    SET("pos_err_rms_mm", a->n ? sqrt(a->b_pos_sq[st] / a->n) : NAN);
    SET("tau_peak_N", a->tau_peak[st]);
    SET("tau_cmd_peak_N", a->cmd_peak[st]);
    SET("tau_min_N", a->tau_min[st]);
#undef SET
    summary_set(s, st ? "micro.F_d_peak_N" : "macro.F_D_peak_N", a->F_peak[st]);
  }
  if (ns == 2) {
    summary_set(s, "improvement_ratio", a->b_pos_max[1] > 0 ? a->b_pos_max[0] / a->b_pos_max[1] : INFINITY);
    summary_set(s, "rot_improvement_ratio", a->b_rot_max[1] > 0 ? a->b_rot_max[0] / a->b_rot_max[1] : INFINITY);
  }
  summary_set(s, "saturated_fraction", a->n ? (double)a->n_sat / a->n : NAN);
  summary_set(s, "push_fraction", a->n ? (double)a->n_push / a->n : NAN);
  summary_set(s, "infeasible_fraction", a->n ? (double)a->n_inf / a->n : NAN);
  runner_summary_solver(s, &fr->stats, fr->t, def->rtol, fr->failed);
  summary_set(s, "solver.quat_norm_drift_max", a->drift);
  if (has_winches(&def->robot)) {
    summary_set(s, "winch.power_peak_W", a->winch_power);
    summary_set(s, "winch.limited_fraction", a->n ? (double)a->n_winch_limited / a->n : NAN);
  }
  if (!a->n_cat) return;
  double slack = a->n ? (double)a->n_slack / (double)a->n : NAN, it = a->newton_iterations_max;
  summary_set_run(s, "cables.sag_max_m", &a->sag_max_m, 1);
  summary_set_run(s, "cables.T_B_max_N", &a->T_B_max_N, 1);
  summary_set_run(s, "cables.slack_fraction", &slack, 1);
  summary_set_run(s, "cables.newton_iterations_max", &it, 1);
  summary_set_run(s, "start.offset_mm", a->start_offset_mm, def->robot.n_bodies);
  summary_set_run(s, "start.tau_N", a->start_tau_N, def->robot.n_cables);
}

void srunner_method_summary(Summary *s, const SpatialSim *sim) {
  SsimStepInfo in;
  ssim_step_info(sim, &in);
  if (in.method == SIM_METHOD_IDA) return;
  snprintf(s->method, sizeof s->method, "%s", in.method == SIM_METHOD_RK4 ? "rk4" : "rk2");
  s->dt = in.dt;
  s->dt_bound = in.bound_cable >= 0 || in.bound_loop ? in.bound : NAN;
  if (in.bound_cable >= 0)
    snprintf(s->dt_bound_by, sizeof s->dt_bound_by, "cables[%d] %s", in.bound_cable, in.bound_winch ? "winch" : "lumped line");
  else if (in.bound_loop && isnan(in.loop_t))
    snprintf(s->dt_bound_by, sizeof s->dt_bound_by, "closed loop at the start");
  else if (in.bound_loop)
    snprintf(s->dt_bound_by, sizeof s->dt_bound_by, "closed loop at t = %.9g s (a change)", in.loop_t);
}

long srunner_n_samples(const SpatialDef *def) {
  double rate = def->output_rate, T = def->duration;
  double kmax = floor(T * rate + 1e-9);
  return (long)kmax + 1 + (kmax / rate < T * (1 - 1e-12) ? 1 : 0);
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

RunnerStatus srunner_run(const SpatialDef *def, const SrunnerHooks *h, Summary *sum) {
  static const SrunnerHooks none;
  char err[512];
  if (!h) h = &none;
  double deadline = h->wall_limit_s > 0 ? now_s() + h->wall_limit_s : INFINITY;
  summary_init(sum, def->name);
  SpatialSim *sim = ssim_create(def, err, sizeof err);
  if (!sim) {
    snprintf(sum->status, sizeof sum->status, "failed");
    snprintf(sum->message, sizeof sum->message, "%s", err);
    return RUNNER_SETUP_FAILED;
  }
  double rate = def->output_rate, T = def->duration;
  long n_k = (long)floor(T * rate + 1e-9) + 1, n_samples = srunner_n_samples(def);
  RunnerStatus st = RUNNER_OK;
  Acc acc;
  srunner_acc_init(&acc, sim);
  for (long k = 0; k < n_samples; k++) {
    double t = k < n_k ? (double)k / rate : T;
    /* the deadline inside each advance (every few solver steps) and between samples, where
     * short output intervals would never let the advance see it */
    int adv = k > 0 ? ssim_advance_until(sim, t, deadline) : 0;
    if (adv == 0 && k + 1 < n_samples && now_s() > deadline) adv = 1;
    if (adv < 0) {   /* IDA gave up; because a body left its workspace (spatial_ws.c's message), or not */
      st = strstr(ssim_error(sim), "left the workspace") ? RUNNER_OUTSIDE_WORKSPACE : RUNNER_SOLVER_FAILED;
      snprintf(sum->status, sizeof sum->status, "failed");
      snprintf(sum->message, sizeof sum->message, "%s", ssim_error(sim));
      break;
    }
    if (adv > 0) {
      st = RUNNER_TIMEOUT;
      snprintf(sum->status, sizeof sum->status, "timeout");
      snprintf(sum->message, sizeof sum->message, "wall-time limit of %.9g s reached", h->wall_limit_s);
      break;
    }
    const SpatialFrame *fr = ssim_frame(sim);
    srunner_acc_sample(&acc, &def->robot, fr);
    if (h->row && h->row(h->user, fr) != 0) {
      st = RUNNER_ROW_FAILED;
      break;
    }
    if (h->progress) h->progress(h->user, t, T);
  }
  srunner_acc_summary(sum, &acc, ssim_frame(sim), def);
  if (!h->short_form) srunner_acc_bodies(sum, &acc, def);
  srunner_method_summary(sum, sim);
  ssim_destroy(sim);
  return st;
}

int srunner_def_of_short(SimDef *def, SpatialDef *out, char *err, size_t errlen) {
  int rc = ssim_def_from_planar(def, out, err, errlen);
  codec_scenario_free(def);
  return rc;
}
