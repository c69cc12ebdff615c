/* The outputs of catenary cables in `mmsim run` on a spatial scenario (issue 21): the run.csv
 * columns L0_k_m, T_B_k_N, sag_k_m per catenary cable k (after the others; none for a robot of
 * rigid cables, whose run.csv is unchanged), and summary.json's "cables" and "start" groups. */
#ifndef MMSIM_CLI_CATENARY_H
#define MMSIM_CLI_CATENARY_H

#include <stdio.h>
#include "cli/spatial_runner.h"

void catcsv_header(FILE *f, const Robot *r);
void catcsv_row(FILE *f, const Robot *r, const SpatialFrame *fr);

/* summary.json: the summary's keys, "cable_names" (per cable, the robot file's order), then for
 * a run with catenary cables (c->n_cat > 0)
 * "cables": {"sag_max_m", "T_B_max_N", "slack_fraction", "newton_iterations_max"} and
 * "start": {"offset_mm": [per body], "tau_N": [per cable]}. 0 ok, -1 on a write error. */
int catsum_write(FILE *f, const Summary *s, const SrunnerCat *c, const Robot *r);

#endif
