/* `mmsim run`'s options and what its run (cli_run.c) and its replay (cli_replay.c) share. */
#ifndef MMSIM_CLI_RUN_H
#define MMSIM_CLI_RUN_H

#include "cli/cli_wind.h"
#include "cli/summary.h"
#include "sim/spatial_sim.h"

#define RUN_MAX_ASSERTS 64

typedef struct RunOpts {
  const char *scenario, *out_dir, *replay, *robot;   /* NULL when not given */
  double duration, rtol, dt;                          /* NaN when not given */
  int resolver, method;                               /* -1 when not given */
  int eigen;
  CliWind wind;                                       /* --wind-csv, --wind-scale, --wind-target */
  int n_assert;
  Assertion asserts[RUN_MAX_ASSERTS];
} RunOpts;

/* o's assertions against sum, each printed ("assert ok: ..." or the failure on stderr): 0 all
 * hold, 1 one failed. */
int cli_run_asserts(const RunOpts *o, const Summary *sum);
/* mmsim run --replay (cli_replay.c): the exit status. */
int cli_run_replay(const RunOpts *o);

#endif
