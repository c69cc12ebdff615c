/* The sweep engine: many independent jobs (the runs of `mmsim sweep`, the points of `mmsim
 * workspace`) in one process or on the ranks of `mpirun`, each job's result one text row. Rank
 * 0 is the manager: it hands out job indices one at a time (three in flight per worker), runs
 * jobs itself between messages, appends each finished row to the journal in the output folder
 * (what --resume reads back), and draws a progress bar on a terminal (a line per tenth
 * otherwise). The rows come back in index order, whatever the number of ranks. */
#ifndef MMSIM_SWEEP_ENGINE_H
#define MMSIM_SWEEP_ENGINE_H

#include <stddef.h>
#include "mpi/par.h"

/* The manager's state during a job (NULL on a worker or in one process): pass it to
 * sweep_engine_serve now and then during a long job so the manager answers its workers. */
typedef struct SweepManager SweepManager;

typedef struct SweepJobs {
  const char *prog;                 /* message prefix, "mmsim sweep" */
  const char *unit;                 /* "runs", "points" */
  const char *spec_file;            /* in the output folder: the spec as run ("sweep.spec.json") */
  const char *journal_file;         /* the rows in the order they finished ("sweep.journal") */
  const char *spec_text;            /* what spec_file holds; --resume refuses another */
  long n;                           /* jobs 0 .. n - 1 */
  /* job index's row into row (cap bytes): it starts "index," and ends with '\n'; its length
   * (> 0). m is for sweep_engine_serve (may be NULL). */
  int (*compute)(void *user, long index, SweepManager *m, char *row, size_t cap);
  /* of a finished row: 1 if it did not succeed, and its wall seconds (0 if unknown) */
  int (*row_failed)(void *user, const char *row, double *wall_s);
  /* of a journal row on --resume: 1 if this build reads it, 0 if it is of another layout (a
   * build with other columns wrote it: the job runs again). May be NULL: every row is read. */
  int (*row_readable)(void *user, const char *row);
  void *user;
  size_t row_max;                   /* bytes a row may take */
  int bar;                          /* 1: the progress bar even when stderr is not a terminal */
} SweepJobs;

/* What one start did. rows[i] is job i's row (every job's, this start's and the journal's). */
typedef struct SweepResult {
  char **rows;
  long total, failed;               /* jobs run in this start, of them not ok */
  double wall_s;                    /* this start's wall seconds */
  long *rank_runs;                  /* per rank: jobs done in this start */
  double *rank_busy_s;              /* per rank: their wall seconds */
} SweepResult;

/* Run the jobs on the ranks of w. On rank 0: opens (creates) out_dir, refuses a folder holding
 * a spec already unless resume (then only a spec equal to spec_text), reads the journal back,
 * runs what it lacks and fills res. On a worker: runs what it is given. Returns 0 ok, 1 an I/O
 * failure, 2 a refused folder; every rank returns the same, and the rank that failed prints why
 * as "PROG: ERR" (as sweep_engine_start does). */
int sweep_engine_run(const SweepJobs *j, const ParWorld *w, const char *out_dir, int resume, SweepResult *res);
void sweep_result_free(SweepResult *res, long n);

/* The start of every command on the engine (sweep, workspace, tune): MPI when launched
 * (par_start), then on every rank the spec at path read and handed to parse (its text and
 * length; 0, or an exit status with err, which names path itself), the ranks agreeing on the
 * outcome. Rank 0 prints a failure as "PROG: ERR"; release(user) frees what a rank parsed when
 * another failed. Returns 0 (the spec loaded on every rank, MPI on) or the exit status (1: MPI
 * failed; 2: the file could not be read; else parse's largest), MPI then stopped. */
typedef int (*SweepParseFn)(void *user, const char *text, size_t len, char *err, size_t errlen);
int sweep_engine_start(const char *prog, const char *path, ParWorld *w, int *argc, char ***argv, SweepParseFn parse,
                       void (*release)(void *user), void *user);

/* The manager answers its workers (at most every half millisecond); a no-op for NULL. The
 * signature is srunner's progress hook's: (m, simulated t, duration). */
void sweep_engine_serve(void *m, double t, double T);

#endif
