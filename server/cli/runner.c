/* What every run shares (runner.h): its statuses and the summary's solver keys. */
#include "cli/runner.h"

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
