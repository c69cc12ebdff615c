/* The rows of run.csv, written by `mmsim run` and by `mmsim serve --record-csv`: one header,
 * then one row per sample with every number as %.15g. Wiring only: a generic frame in, text out. */
#ifndef MMSIM_RUNCSV_H
#define MMSIM_RUNCSV_H

#include <stdio.h>
#include "sim/sim.h"
#include "sim/spatial_sim.h"

/* columns, in order: t, X (3), X_d (3), x (3), x_d (3), tau_A (4), tau_a (4), F_D (3), F_d (3);
 * SI, angles in degrees (the header names carry the units) */
enum {
  RUNCSV_T = 0, RUNCSV_X = 1, RUNCSV_XD = 4, RUNCSV_MX = 7, RUNCSV_MXD = 10, RUNCSV_TAU_A = 13,
  RUNCSV_TAU_a = 17, RUNCSV_FD = 21, RUNCSV_Fd = 24, RUNCSV_NCOL = 27
};

/* The header line, with its newline. */
extern const char runcsv_header[];

/* The row of a generic frame of a dim-2 robot of two bodies (the short form's robot,
 * robot_from_params): X, x the poses of bodies 0 and 1 (the angle about z of q), tau_A, tau_a the
 * tensions of their cables in file order (at most 4 each), F_D, F_d their disturbances
 * [fx, fy, mz]. The planar columns as a view of the generic state. */
void runcsv_row_spatial(const Robot *r, const SpatialFrame *f, double row[RUNCSV_NCOL]);

/* Write one row and its newline; 0 ok, -1 on a write error. */
int runcsv_write_row(FILE *out, const double row[RUNCSV_NCOL]);

#endif
