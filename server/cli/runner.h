/* What every headless run shares (srunner_run, spatial_runner.h, the one code path of `mmsim
 * run`, `mmsim sweep`, `mmsim tune` and `mmsim workspace`): how a run ended, and the summary's
 * solver keys. */
#ifndef MMSIM_RUNNER_H
#define MMSIM_RUNNER_H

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

#endif
