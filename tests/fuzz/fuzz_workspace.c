/* libFuzzer target: a workspace spec (docs/workspace.md) through the spec parser, which reads its
 * scenario (planar or spatial, robots inline) and checks every field; then, for what parses, the
 * first and the last point of the grid: its pose, the placement of every body, the static
 * tensions (the resolver and the tension LP) and, when asked, the condensed stiffness. Scenario
 * files named by the input are looked up in a directory that does not exist, so nothing is read. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "cli/workspace.h"
#include "sim/statics.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static SctlWork work;
  WorkspaceSpec s;
  char err[1024];
  if (codec_workspace_parse((const char *)data, size, "/nonexistent-mmsim-fuzz/spec.json", &s, err, sizeof err) != 0) return 0;
  long last = s.n_points - 1;
  for (long i = 0; i <= last; i += last > 0 ? last : 1) {
    double p[3], q[4], coord[3], los[3];
    SpatialData d;
    StaticsTensions t;
    StaticsStiffness k;
    ws_point(&s, i, p, q, coord, los);
    statics_place(&s.def->robot, s.body, p, q, &d);
    if (statics_tensions(s.def, &d, &work, &t, err, sizeof err) != 0) continue;
    if (s.checks & WS_CHECK_STIFFNESS)
      (void)statics_stiffness(&s.def->robot, &d, t.tau, s.body, s.grid == WS_SKY ? los : NULL, &k, err, sizeof err);
  }
  codec_workspace_free(&s);
  return 0;
}
