/* One headless closed-loop run of a planar short-form scenario (paper §5.2), the code path of
 * `mmsim run`, `mmsim sweep` and `mmsim tune` on one: the SimDef read into the body-named
 * definition (ssim_def_from_planar) and run by srunner_run on the generic model, each sample's
 * run.csv row a view of the generic state (runcsv_row_spatial), the summary srunner's. Whoever
 * calls runner_run gets, for the same SimDef, exactly the numbers `mmsim run` prints (same
 * samples, same reductions). */
#ifndef MMSIM_RUNNER_H
#define MMSIM_RUNNER_H

#include "cli/runcsv.h"
#include "cli/summary.h"
#include "sim/sim.h"

/* The solver.* keys of the summary from a run's solver statistics at its end (time t, s). */
void runner_summary_solver(Summary *s, const SimStats *st, double t, double rtol, int failed);

/* How a run ended. */
typedef enum RunnerStatus {
  RUNNER_OK = 0,
  RUNNER_SETUP_FAILED,        /* sim_create refused (no consistent start): no sample taken */
  RUNNER_SOLVER_FAILED,       /* IDA gave up before the end */
  RUNNER_OUTSIDE_WORKSPACE,   /* IDA gave up because a platform left its workspace */
  RUNNER_TIMEOUT,             /* the wall-time limit of the hooks was reached */
  RUNNER_ROW_FAILED,          /* the row hook returned nonzero (e.g. a write error) */
  RUNNER_N_STATUS
} RunnerStatus;

/* "ok", "setup_failed", "solver_failed", "outside_workspace", "timeout", "row_failed". */
const char *runner_status_name(RunnerStatus st);

/* What the caller wants to see of a run; every member may be 0 / NULL. */
typedef struct RunnerHooks {
  /* each sample's row, in time order; nonzero stops the run with RUNNER_ROW_FAILED */
  int (*row)(void *user, const double row[RUNCSV_NCOL]);
  /* after each sample: simulated time t (s) of the duration T (s) */
  void (*progress)(void *user, double t, double T);
  void *user;
  /* > 0: wall seconds after which the run stops with RUNNER_TIMEOUT (looked at every few
   * solver steps inside an output interval, sim_advance_until) */
  double wall_limit_s;
} RunnerHooks;

/* Samples a run of def takes: at k / output_rate for k = 0 .. floor(duration * rate), and at
 * the duration when it falls between two. */
long runner_n_samples(const SimDef *def);

/* Run def (checked by the caller with sim_check_def) to its duration on the generic model; a
 * platform that leaves its workspace (sim/spatial_ws.h) ends it with RUNNER_OUTSIDE_WORKSPACE. sum is filled with
 * every key whenever a sample was taken; on a failure its status is "failed" (or "timeout")
 * and its message says why. On RUNNER_SETUP_FAILED sum holds only the message. */
RunnerStatus runner_run(const SimDef *def, const RunnerHooks *h, Summary *sum);

#endif
