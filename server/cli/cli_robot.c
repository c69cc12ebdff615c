/* `mmsim run --robot FILE` (issue 22): one scenario on another robot file with the same bodies,
 * e.g. the LAR's wind on lar-spatial, lar-catenary and lar-lumped. */
#include "cli/cli.h"
#include "codec/codec.h"
#include "sim/spatial_sim.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_swap_robot(SpatialDef *def, const char *file, const char *base_dir, char *err, size_t errlen) {
  char path[4096], msg[1024];
  Robot *r = malloc(sizeof *r);
  int rc = -1;
  if (!r) return snprintf(err, errlen, "--robot: out of memory"), -1;
  codec_robot_path(file, base_dir, path, sizeof path);
  if (codec_load_robot_file(path, r, msg, sizeof msg)) {
    snprintf(err, errlen, "--robot: %s", msg);
    goto done;
  }
  if (r->dim != def->robot.dim || r->n_bodies != def->robot.n_bodies) {
    snprintf(err, errlen, "--robot: '%s' has %d bodies in dim %d, the scenario's robot %d in dim %d", file, r->n_bodies,
             r->dim, def->robot.n_bodies, def->robot.dim);
    goto done;
  }
  for (int j = 0; j < r->n_bodies; j++)
    if (strcmp(r->body[j].name, def->robot.body[j].name) != 0) {
      snprintf(err, errlen, "--robot: bodies[%d] is '%s', the scenario's robot has '%s' there", j, r->body[j].name,
               def->robot.body[j].name);
      goto done;
    }
  def->robot = *r;
  if (ssim_check_def(def, msg, sizeof msg)) {
    snprintf(err, errlen, "--robot: %s", msg);
    goto done;
  }
  rc = 0;
done:
  free(r);
  return rc;
}
