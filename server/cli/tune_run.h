/* `mmsim tune` inside: one evaluation (the scenario at the parameters, every case, through the
 * runners of `mmsim run`), its row of tune.csv, and the outputs (tune_out.c). Rows are CSV:
 *   start, evaluation, one column per parameter, objective, score, feasible, one column per
 *   constraint (the summary value judged, 1/0 for status == ok), status, wall_s
 * with every number as %.17g, so that a row read back (the journal, --resume) gives the
 * optimizer exactly the score it had. Start -1 is the baseline: the scenario as it is. */
#ifndef MMSIM_TUNE_RUN_H
#define MMSIM_TUNE_RUN_H

#include <stddef.h>
#include "cli/summary.h"
#include "codec/tune.h"

#define TUNE_ROW_MAX 8192
#define TUNE_PENALTY_FAILED 1e12      /* score of an evaluation whose run failed or timed out */
#define TUNE_PENALTY_VIOLATED 1e6     /* added, times (1 + the relative violations), when a constraint fails */

typedef struct TuneJudge {
  const TuneSpec *s;
  Assertion term[TUNE_MAX_TERMS];    /* the objective's keys (a summary key, or a run key's entry
                                        "bodies.pos_err_max_mm[2]"), read by assertion_value */
  Assertion cons[TUNE_MAX_CONSTRAINTS];
} TuneJudge;

/* The summary keys of the objective and the constraints; -1 with err naming the spec field. */
int tune_judge_init(TuneJudge *j, const TuneSpec *s, char *err, size_t errlen);

/* What one case of an evaluation gives the score: the runner's status (a RunnerStatus), the
 * objective's weighted sum, and per constraint whether it holds (1/0) and the value judged.
 * All doubles, so that the cases a group of ranks ran are summed into one array exactly (each
 * slot filled by one rank, zero elsewhere). */
typedef struct TuneCase {
  double status, objective;
  double holds[TUNE_MAX_CONSTRAINTS], value[TUNE_MAX_CONSTRAINTS];
} TuneCase;

/* CLOCK_MONOTONIC in seconds */
double tune_now_s(void);

/* Run case c (0 .. n_cases - 1; 0 without cases) of values (NULL: the scenario's own). */
void tune_case(const TuneJudge *j, const double *values, int c, TuneCase *out);

/* Evaluate values (s->n_params, NULL: the scenario's own) as evaluation k of start st, begun
 * at tune_now_s() == t0: the cases in order (given: already run, else run here one after the
 * other), the first that fails ending it; its row (with a newline) into row; returns the score. */
double tune_evaluate(const TuneJudge *j, int st, long k, const double *values, const TuneCase *given, double t0,
                     char *row, size_t cap);

/* The fields of a row: start, evaluation, the parameter values (NaN for the baseline), the
 * objective and score, feasible and status (copied, at most 15 characters). 0 ok, -1 malformed. */
typedef struct TuneRow {
  int start;
  long eval;
  double values[TUNE_MAX_PARAMS];
  double objective, score;
  int feasible;
  char status[16];
} TuneRow;
int tune_row_parse(const TuneSpec *s, const char *line, TuneRow *out);

/* The header line of tune.csv (with a newline); its length or -1. */
int tune_csv_header(const TuneJudge *j, char *buf, size_t cap);

/* tune.csv, summary.json, best.json and convergence.svg in dir from the rows (n, in order:
 * the baseline, then start 0's, start 1's ...). 0 ok, -1 with err. */
int tune_write_outputs(const TuneJudge *j, const char *dir, char **rows, long n, char *err, size_t errlen);

#endif
