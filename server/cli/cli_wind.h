/* --wind-csv FILE [--wind-scale K] [--wind-target BODY] of `mmsim run` on a spatial scenario: a
 * measured record replayed on a body by name, 3 components (t,fx,fy,tau) for a dim-2 robot, 6
 * (t,fx,fy,fz,mx,my,mz) for a dim-3 one, in place of the scenario's disturbances on that body. */
#ifndef MMSIM_CLI_WIND_H
#define MMSIM_CLI_WIND_H

#include "sim/spatial_sim.h"

#include <stddef.h>

typedef struct CliWind {
  const char *csv;      /* NULL: no record */
  const char *target;   /* NULL: body 0 */
  double scale;         /* NaN: 1 */
} CliWind;

/* Reads the option at argv[*i] if it is one of the three: 1 taken (with *i past its value), 0
 * not one of them, -1 a missing or bad value (the message printed). */
int cli_wind_option(int argc, char **argv, int *i, CliWind *w);

/* The record into def's disturbances; 0 ok, -1 with a message naming the option. */
int cli_wind_apply(const CliWind *w, SpatialDef *def, char *err, size_t errlen);

#endif
