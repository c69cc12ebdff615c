/* The outputs of `mmsim sweep` (docs/sweep.md): the rows of sweep.csv (also the lines of the
 * journal a --resume reads back), sweep.json and the figures sweep_<key>.svg. Wiring only: the
 * spec comes from codec/sweep.h, each run from srunner_run. */
#ifndef MMSIM_CLI_SWEEP_H
#define MMSIM_CLI_SWEEP_H

#include <stddef.h>
#include <stdio.h>
#include "cli/summary.h"
#include "codec/sweep.h"

/* sweep.csv's columns: index, one per axis and per variable (named by its path), status,
 * message, every summary key except the two wall-clock ones, a body-named sweep's run columns
 * (below), then solver.wall_s, solver.realtime_factor and wall_s: everything before the last
 * three is the same whatever the number of processes. Numbers as summary.json writes them
 * (%.9g), empty for null. */
#define SWEEP_WALL_COLUMNS 3

/* The value columns (sweep.csv's, sweep.json's keys, the objective, the figures), by id: the
 * summary keys (id = the summary index), then, for a body-named sweep, each per-body run key
 * "bodies.*" entry by entry over the bodies of the base scenario's robot,
 * "bodies.pos_err_max_mm[0]", "bodies.pos_err_max_mm[1]", ... (a run whose robot has fewer
 * bodies leaves the rest empty). Found once per spec by sweep_columns. */
#define SWEEP_MAX_RUN_COLUMNS 64
#define SWEEP_MAX_COLUMNS (SUMMARY_N_KEYS + SWEEP_MAX_RUN_COLUMNS)
typedef struct SweepColumns {
  int n;                                       /* ids 0 .. n - 1 (some name nothing: sweep_column_name) */
  int n_csv;                                   /* the columns of sweep.csv: csv[0 .. n_csv - 1] */
  int nb;                                      /* bodies of the base robot; 0 for the short form */
  int run_key[SWEEP_MAX_RUN_COLUMNS];          /* of id SUMMARY_N_KEYS + c: the run key, its entry */
  int item[SWEEP_MAX_RUN_COLUMNS];
  int csv[SWEEP_MAX_COLUMNS];                  /* the ids in sweep.csv's order */
} SweepColumns;
void sweep_columns(const SweepSpec *s, SweepColumns *c);
int sweep_column_find(const SweepColumns *c, const char *name);              /* its id, or -1 */
int sweep_column_name(const SweepColumns *c, int id, char *buf, size_t n);   /* 0, or -1 past the end */
double sweep_column_value(const SweepColumns *c, int id, const Summary *sum);   /* NaN when not set */
/* its meaning for a figure's title (bodies by name) */
void sweep_column_title(const SweepSpec *s, const SweepColumns *c, int id, char *buf, size_t n);
/* a row always fits: 24 swept values of at most SWEEP_MAX_VALUE_TEXT characters (quoted, quotes
 * doubled), a message of 512, SWEEP_MAX_COLUMNS numbers */
#define SWEEP_ROW_MAX (64 * 1024)

/* The header line (with its newline) into buf; its length, or -1 if cap is too small. */
int sweep_csv_header(const SweepSpec *s, char *buf, size_t cap);

/* The row of run index (with its newline): status name, the summary (values left empty
 * unless the run took samples and did not time out), wall seconds; cols is sweep_columns(s),
 * found once per spec. Its length, or -1. */
int sweep_csv_row(const SweepSpec *s, const SweepColumns *cols, long index, const char *status, const Summary *sum,
                  double wall_s, char *buf, size_t cap);

/* The index a row starts with; -1 if it does not start with one followed by ','. */
long sweep_row_index(const char *row);

/* One row read back (cols: sweep_columns(s)): status and the summary values (NaN where empty).
 * 0 ok, -1 malformed or of another layout (more or fewer cells than the header: a journal row
 * written by a build with other columns). */
typedef struct SweepRowValues {
  char status[32];
  double value[SWEEP_MAX_COLUMNS];   /* by column id */
  double wall_s;
} SweepRowValues;
int sweep_row_parse(const SweepSpec *s, const SweepColumns *cols, const char *row, SweepRowValues *out);

/* What one start of a sweep did: per rank, the runs and their wall seconds. */
typedef struct SweepStart {
  int processes;
  double wall_s;
  const long *rank_runs;
  const double *rank_busy_s;
} SweepStart;

/* sweep.json: the spec as run, counts by status, per key min / median / max over the ok
 * runs, the best run by the objective, the ranks of this start. rows[i] is run i's row.
 * 0 ok, -1 with err. */
int sweep_write_json(const SweepSpec *s, char *const *rows, const SweepStart *start, const char *path,
                     char *err, size_t errlen);

/* The figures sweep_<key>.svg in dir (the spec's "figures", or the defaults): a heat map for
 * 2-D grids, lines over the axis for 1-D grids, a histogram for Monte-Carlo alone. Grid points
 * with several samples show their median. 0 ok, -1 with err. */
int sweep_write_figures(const SweepSpec *s, char *const *rows, const char *dir, char *err,
                        size_t errlen);

/* Viridis at f in [0, 1] (clamped; NaN gives 0) as "#rrggbb" (the colour scale of the sweep's
 * and the workspace's maps). */
void sweep_colour(double f, char out[8]);

/* A value scale over the finite values of v (n): linear over [min, max], or log10 when all are
 * positive and span more than 100x (then lo, hi are log10); a single value gets +-0.5. */
typedef struct SweepScale {
  double lo, hi;
  int log;
} SweepScale;
SweepScale sweep_scale_of(const double *v, long n);
/* Where v falls on the scale, 0 .. 1 (NaN for v <= 0 on a log scale); and back. */
double sweep_scale_frac(const SweepScale *sc, double v);
double sweep_scale_value(const SweepScale *sc, double f);

#endif
