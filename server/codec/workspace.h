/* The spec of `mmsim workspace` (docs/workspace.md, docs/workspace.schema.json): a scenario, the
 * body whose pose is mapped, a grid of poses (a sky: zenith x azimuth on a sphere; or a box: x, y,
 * z) and the checks to run at each. Parsing checks every field before anything runs; messages
 * name the field ("sky.zenith_deg: ..."). Prefix codec_workspace_. */
#ifndef MMSIM_CODEC_WORKSPACE_H
#define MMSIM_CODEC_WORKSPACE_H

#include <stddef.h>
#include "codec/sweep.h"
#include "sim/spatial_sim.h"

#define WS_MAX_POINTS 1000000

enum { WS_CHECK_STATIC = 1, WS_CHECK_STIFFNESS = 2, WS_CHECK_CLOSED_LOOP = 4 };
typedef enum { WS_SKY = 0, WS_BOX = 1 } WorkspaceGrid;

/* One axis of a grid: count values from..to, evenly spaced (count 1: from). */
typedef struct WorkspaceAxis {
  double from, to, n;           /* as given: [from, to, count] */
  long count;
} WorkspaceAxis;

typedef struct WorkspaceSpec {
  SpecScenario sc;              /* the spec and its scenario as given */
  SpatialDef *def;              /* the scenario (a planar scenario of the paper's robot is read
                                   into its robot-file form); owned */
  char body_name[32];           /* the mapped body, as given */
  int body;                     /* the mapped body */
  int below;                    /* the first body hung on it, or -1 */
  WorkspaceGrid grid;
  double radius, centre[3];     /* sky: m, world */
  WorkspaceAxis zenith, azimuth;    /* sky: deg */
  int radial;                   /* sky: orientation "radial" (1) or "home" (0) */
  WorkspaceAxis axis[3];        /* box: x, y, z (m) */
  unsigned checks;              /* WS_CHECK_* bits */
  double hold_s;                /* s, closed_loop */
  double run_timeout_s;         /* wall s one closed-loop hold may take (0: no limit) */
  long n_points;                /* sky: index = i_zenith * azimuth.count + i_azimuth; box: x fastest,
                                   index = (i_z * ny + i_y) * nx + i_x */
  char *text;                   /* the spec with the scenario written whole (what --resume compares) */
} WorkspaceSpec;

/* Parse spec text (len bytes); spec_path's folder is where a scenario path is looked up.
 * 0 ok (release with codec_workspace_free), -1 with err naming the field (nothing to free). */
int codec_workspace_parse(const char *text, size_t len, const char *spec_path, WorkspaceSpec *out, char *err,
                          size_t errlen);
void codec_workspace_free(WorkspaceSpec *s);     /* NULL-safe */

#endif
