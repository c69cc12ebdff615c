/* The SVG figures of `mmsim run` (Figs 16-18 of the paper) from the rows of run.csv. */
#ifndef MMSIM_RUNFIG_H
#define MMSIM_RUNFIG_H

#include "cli/runcsv.h"

/* Write fig16_tracking.svg, fig17_errors.svg and fig18_actuator_forces.svg into dir from n
 * rows of RUNCSV_NCOL numbers (runcsv.h). 0 ok, -1 on a write error or out of memory. */
int runfig_write(const char *dir, const double *rows, long n);

#endif
