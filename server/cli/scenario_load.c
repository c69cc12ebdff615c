/* A scenario of either form as the one body-named definition (cli/scenario_load.h). */
#include "cli/scenario_load.h"
#include "codec/codec.h"

#include <stdio.h>
#include <stdlib.h>

int cli_scenario_from_planar(const char *cmd, const SimDef *def, SpatialDef *out) {
  char err[2048];
  if (sim_check_def(def, err, sizeof err)) return fprintf(stderr, "%s: %s\n", cmd, err), 2;
  if (ssim_def_from_planar(def, out, err, sizeof err)) return fprintf(stderr, "%s: %s\n", cmd, err), 1;
  return 0;
}

int cli_load_scenario(const char *cmd, const char *file, SpatialDef *out, int *short_form) {
  char err[2048];
  int is_short = !codec_scenario_is_spatial(file), rc = 2;
  if (short_form) *short_form = is_short;
  if (!is_short) {
    if (codec_load_spatial_scenario_file(file, out, err, sizeof err) == 0) return 0;
    return fprintf(stderr, "%s: %s\n", cmd, err), 2;
  }
  SimDef *p = malloc(sizeof *p);
  if (!p) return fprintf(stderr, "%s: out of memory\n", cmd), 1;
  if (codec_load_scenario_file(file, p, err, sizeof err) == 0) {
    rc = cli_scenario_from_planar(cmd, p, out);
    codec_scenario_free(p);
  } else {
    fprintf(stderr, "%s: %s\n", cmd, err);
  }
  free(p);
  return rc;
}
