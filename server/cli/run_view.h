/* What `mmsim run` and `mmsim run --replay` write of a run, by the scenario's form
 * (docs/scenario.md), both from the generic frame of the one simulator:
 * - the short form's view: run.csv's 27 columns (runcsv.h), Figs 16-18 (runfig.h) and
 *   summary.json's keys;
 * - the body-named view: run.csv per body and cable (spatial_csv.c), the spatial figures and
 *   summary.json with the cables' names (cli_catenary.c).
 * Wiring only: frames in, files out. */
#ifndef MMSIM_RUN_VIEW_H
#define MMSIM_RUN_VIEW_H

#include <stdio.h>

#include "cli/spatial_runner.h"
#include "cli/summary.h"
#include "sim/spatial_sim.h"

typedef struct RunView {
  int short_form;
  const Robot *r;
  FILE *csv;                      /* run.csv, its header written with the first row */
  long written;                   /* rows in run.csv */
  long k, n;                      /* rows kept for the figures, of at most n (0: none kept) */
  double *rows;                   /* the kept rows: the short form's n x RUNCSV_NCOL, or the body-named arrays */
  double *t, *pe, *re, *tau, *tb; /* body-named (in rows): time; per body 3-D and rotation errors; per cable T_A, T_B */
  SrunnerAcc *acc;                /* non-NULL: each row also reduced for the summary (a replay) */
} RunView;

/* A view of robot r writing dir/run.csv, keeping at most keep rows for the figures (0 for none).
 * 0 ok, -1 with the message printed (the file, or out of memory). */
int run_view_open(RunView *v, int short_form, const Robot *r, const char *dir, long keep);
/* One sample's row (SrunnerHooks' and SpatialSampler's row): 0 ok, -1 a write error or more rows
 * than kept. */
int run_view_row(void *user, const SpatialFrame *f);
/* Closes run.csv; 0 ok, -1 if a row could not be written. */
int run_view_close_csv(RunView *v);
/* The figures of the kept rows into dir; 0 ok, -1 a write error. */
int run_view_figures(const RunView *v, const char *dir);
/* dir/summary.json; 0 ok, -1 a write error. */
int run_view_summary(const RunView *v, const char *dir, const Summary *s);
/* The lines `mmsim run` prints of a finished run. */
void run_view_print(const RunView *v, const Summary *s, const char *name);
void run_view_free(RunView *v);

#endif
