/* mmsim scenario --normalize FILE: the body-named form (docs/scenario.md, "Spatial scenarios")
 * of a scenario, on stdout as JSON: a planar-form scenario of the paper's robot (params,
 * waypoints, X / x) translated by ssim_def_from_planar, the robot written inline; a body-named
 * one as the loader reads it. Issue 20: one scenario format for every robot. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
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
  char err[2048];
  SpatialDef *sd = calloc(1, sizeof *sd);
  SimDef *pd = calloc(1, sizeof *pd);
  int rc = 2;
  if (!sd || !pd) {
    fprintf(stderr, "mmsim scenario: out of memory\n");
    goto done;
  }
  if (codec_scenario_is_spatial(file)) {
    if (codec_load_spatial_scenario_file(file, sd, err, sizeof err)) {
      fprintf(stderr, "mmsim scenario: %s\n", err);
      goto done;
    }
  } else {
    if (codec_load_scenario_file(file, pd, err, sizeof err)) {
      fprintf(stderr, "mmsim scenario: %s\n", err);
      goto done;
    }
    int t = ssim_def_from_planar(pd, sd, err, sizeof err);
    codec_scenario_free(pd);
    if (t) {
      fprintf(stderr, "mmsim scenario: %s: %s\n", file, err);
      goto done;
    }
  }
  cJSON *o = codec_spatial_scenario_to_json(sd);
  char *text = o ? cJSON_Print(o) : NULL;
  cJSON_Delete(o);
  if (!text) {
    fprintf(stderr, "mmsim scenario: out of memory\n");
    codec_spatial_scenario_free(sd);
    goto done;
  }
  printf("%s\n", text);
  free(text);
  codec_spatial_scenario_free(sd);
  rc = 0;
done:
  free(sd);
  free(pd);
  return rc;
}
