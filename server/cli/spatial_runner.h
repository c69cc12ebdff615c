/* One headless closed-loop run of a spatial scenario (a SpatialDef), the code path of
 * `mmsim run` on a spatial scenario and of `mmsim sweep` over one: create the simulator,
 * sample it at the scenario's output_rate to its duration, and reduce the samples to the
 * figures of summary.json (the planar keys: body 0 is "macro", body 1 "micro", errors are 3-D
 * distances and rotation angles). Whoever calls srunner_run gets, for the same SpatialDef,
 * exactly the numbers `mmsim run` prints. Statuses as runner.h's. */
#ifndef MMSIM_SPATIAL_RUNNER_H
#define MMSIM_SPATIAL_RUNNER_H

#include "cli/runner.h"
#include "cli/summary.h"
#include "sim/spatial_sim.h"

/* What the caller wants to see of a run; every member may be 0 / NULL. */
typedef struct SrunnerHooks {
  /* each sample's frame, in time order; nonzero stops the run with RUNNER_ROW_FAILED */
  int (*row)(void *user, const SpatialFrame *fr);
  /* after each sample: simulated time t (s) of the duration T (s) */
  void (*progress)(void *user, double t, double T);
  void *user;
  /* > 0: wall seconds after which the run stops with RUNNER_TIMEOUT (looked at every few
   * solver steps, ssim_advance_until) */
  double wall_limit_s;
  /* 1: the scenario was the short form, whose summary keeps the planar stack's keys (no run keys
   * "bodies.*", which every body-named run's summary has) */
  int short_form;
} SrunnerHooks;

/* How many values a run of def reports for summary key k (key >= 0, 1 or 0) or run key r (key
 * ASSERT_RUN_KEY, r >= 0), from the definition alone: winch.* only with winches; the run keys
 * "bodies.*" (one per body) unless short_form; "cables.*" (one) and "start.*" (per body, per
 * cable) only with catenary or lumped cables. The conditions of srunner_acc_summary and
 * srunner_acc_bodies, for refusing a key before any run (mmsim tune). */
int srunner_key_len(const SpatialDef *def, int short_form, int key, int r);

/* The reduction of samples to the summary's figures, for callers that sample a run their own
 * way (mmsim run --replay): srunner_acc_init, srunner_acc_sample per sample in time order,
 * srunner_acc_summary at the end with the last frame (the summary's keys, and for a robot with
 * catenary cables its run keys "cables.*" and "start.*"). srunner_run uses the same. */
typedef struct SrunnerAcc {
  long n, n_sat, n_push, n_inf;
  double tau_peak[2], cmd_peak[2], tau_min[2], F_peak[2], drift;   /* per stage (micro: bodies >= 1) */
  double winch_power;
  long n_winch_limited;
  /* catenary cables (issue 21): the run keys "cables.*" over the samples and "start.*" */
  int n_cat;
  double sag_max_m, T_B_max_N;
  long n_slack;
  int newton_iterations_max;
  double start_offset_mm[ROBOT_MAX_BODIES], start_tau_N[ROBOT_MAX_CABLES];
  /* every body's (the run keys "bodies.*", and the stages' errors: bodies 0 and 1): errors, its
   * cables' tensions */
  double b_pos_max[ROBOT_MAX_BODIES], b_rot_max[ROBOT_MAX_BODIES], b_pos_sq[ROBOT_MAX_BODIES];
  double b_pos_final[ROBOT_MAX_BODIES], b_rot_final[ROBOT_MAX_BODIES], b_tau_peak[ROBOT_MAX_BODIES], b_tau_min[ROBOT_MAX_BODIES];
} SrunnerAcc;
/* init also takes the start of sim (ssim_start_state: with catenary cables, the closed loop's
 * equilibrium), before its first advance */
void srunner_acc_init(SrunnerAcc *a, const SpatialSim *sim);
void srunner_acc_sample(SrunnerAcc *a, const Robot *r, const SpatialFrame *fr);
void srunner_acc_summary(Summary *s, const SrunnerAcc *a, const SpatialFrame *fr, const SpatialDef *def);
/* the run keys "bodies.*" (every body's errors and tensions), for a body-named run's summary */
void srunner_acc_bodies(Summary *s, const SrunnerAcc *a, const SpatialDef *def);
/* With rk2/rk4, the summary's solver.method, dt, dt_bound and dt_bound_by (nothing for ida). */
void srunner_method_summary(Summary *s, const SpatialSim *sim);

/* Samples a run of def takes: at k / output_rate for k = 0 .. floor(duration * rate), and at
 * the duration when it falls between two. */
long srunner_n_samples(const SpatialDef *def);

/* A short-form definition, read by the codec, into out, as `mmsim run` translates it at load
 * (ssim_def_from_planar); def is freed (codec_scenario_free). 0 ok, -1 with err. */
int srunner_def_of_short(SimDef *def, SpatialDef *out, char *err, size_t errlen);

/* Run def to its duration; a body that leaves its workspace (sim/spatial_ws.h) ends it with
 * RUNNER_OUTSIDE_WORKSPACE. sum is filled with every key whenever a sample was taken; on a
 * failure its status is "failed" (or "timeout") and its message says why. On
 * RUNNER_SETUP_FAILED sum holds only the message. */
RunnerStatus srunner_run(const SpatialDef *def, const SrunnerHooks *h, Summary *sum);

#endif
