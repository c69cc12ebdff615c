/* One run.csv row of a spatial frame (spatial_csv.c); the header is cli_spatial_csv_header (cli.h). */
#ifndef MMSIM_CLI_SPATIAL_CSV_H
#define MMSIM_CLI_SPATIAL_CSV_H

#include <stdio.h>

#include "sim/spatial_sim.h"

/* the row of fr; its 3-D errors (mm) and rotation errors (deg) per body into pe_out, re_out (NULL:
 * not kept) */
void cli_spatial_csv_write(FILE *f, const Robot *r, const SpatialFrame *fr, double *pe_out, double *re_out);

#endif
