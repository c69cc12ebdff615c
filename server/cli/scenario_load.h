/* A scenario file of either form read into the one definition (sim/spatial_sim.h's SpatialDef):
 * a body-named scenario as it is, a short-form one (params) through ssim_def_from_planar. For
 * the commands that take any scenario (mmsim scenario --normalize, mmsim inverse). */
#ifndef MMSIM_SCENARIO_LOAD_H
#define MMSIM_SCENARIO_LOAD_H

#include "sim/spatial_sim.h"

/* 0 ok (*short_form, when not NULL, 1 for the short form; release with
 * codec_spatial_scenario_free), 2 after printing "mmsim CMD: <the message naming the field>",
 * 1 out of memory (printed). */
int cli_load_scenario(const char *cmd, const char *file, SpatialDef *out, int *short_form);

/* The same for a short form already read: def checked (sim_check_def) and translated. */
int cli_scenario_from_planar(const char *cmd, const SimDef *def, SpatialDef *out);

#endif
