/* The outputs of catenary cables in `mmsim run` on a spatial scenario (issue 21): the run.csv
 * columns L0_k_m, T_B_k_N, sag_k_m per catenary cable k (after the others; none for a robot of
 * rigid cables, whose run.csv is unchanged), and summary.json's cable names. */
#ifndef MMSIM_CLI_CATENARY_H
#define MMSIM_CLI_CATENARY_H

#include <stdio.h>
#include "cli/spatial_runner.h"

void catcsv_header(FILE *f, const Robot *r);
void catcsv_row(FILE *f, const Robot *r, const SpatialFrame *fr);

/* summary.json: the summary's keys (and run keys: for a run with catenary cables its "cables"
 * and "start" groups, cli/summary.h), then "cable_names" (per cable, the robot file's order).
 * 0 ok, -1 on a write error. */
int catsum_write(FILE *f, const Summary *s, const Robot *r);

#endif
