/* mmsim scenario --normalize FILE: the body-named form (docs/scenario.md, "Spatial scenarios")
 * of a scenario, on stdout as JSON: a planar-form scenario of the paper's robot (params,
 * waypoints, X / x) translated by ssim_def_from_planar, the robot written inline; a body-named
 * one as the loader reads it. Issue 20: one scenario format for every robot. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "cli/scenario_load.h"
#include "codec/codec.h"
#include "sim/spatial_sim.h"

static const char *usage_text =
    "usage: mmsim scenario --normalize FILE\n"
    "Print the body-named form of the scenario FILE (a planar-form scenario of the paper's robot\n"
    "is translated: params -> an inline robot, waypoints -> trajectory.bodies (one segment from\n"
    "t = 0) or trajectory.waypoints by body, gains and tau_min by body). Exit 2 on bad input.\n";

int cli_scenario(int argc, char **argv) {
  const char *file = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--help")) { fputs(usage_text, stdout); return 0; }
    if (!strcmp(argv[i], "--normalize") && i + 1 < argc) { file = argv[++i]; continue; }
    fprintf(stderr, "mmsim scenario: unknown or incomplete option '%s'\n%s", argv[i], usage_text);
    return 2;
  }
  if (!file) return fprintf(stderr, "mmsim scenario: --normalize FILE is required\n%s", usage_text), 2;
  SpatialDef *sd = calloc(1, sizeof *sd);
  int rc = sd ? cli_load_scenario("mmsim scenario", file, sd, NULL) : 1;
  if (!sd) fprintf(stderr, "mmsim scenario: out of memory\n");
  if (rc) {
    free(sd);
    return rc;
  }
  cJSON *o = codec_spatial_scenario_to_json(sd);
  char *text = o ? cJSON_Print(o) : NULL;
  cJSON_Delete(o);
  if (text) printf("%s\n", text);
  else fprintf(stderr, "mmsim scenario: out of memory\n");
  free(text);
  codec_spatial_scenario_free(sd);
  free(sd);
  return text ? 0 : 1;
}
