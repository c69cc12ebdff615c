/* The outputs of `mmsim workspace` (docs/workspace.md): one row per point of the grid (the
 * journal's line and workspace.csv's row), summary.json and the SVG maps. Wiring only: the spec
 * comes from codec/workspace.h, the figures of a point from sim/statics.h and srunner_run. */
#ifndef MMSIM_CLI_WORKSPACE_H
#define MMSIM_CLI_WORKSPACE_H

#include <stddef.h>
#include "codec/workspace.h"

/* the figures of a point, in workspace.csv's order after the pose and the status */
enum {
  WS_FEASIBLE, WS_TAU_MIN, WS_TAU_MAX, WS_MARGIN, WS_MARGIN_FRAC, WS_K_TRANS, WS_K_ROT, WS_COMPLIANCE,
  WS_ERR_MAX, WS_ERR_RMS, WS_BELOW_ERR_MAX, WS_BELOW_ERR_RMS, WS_N_VALUES
};
extern const char *const ws_value_names[WS_N_VALUES];   /* the column names */

#define WS_ROW_MAX 2048

/* One point's row. NaN values are empty cells (a check not run, or not reached). */
typedef struct WsRow {
  long index;
  double coord[3];                 /* sky: zenith, azimuth (deg); box: x, y, z (m) */
  char status[32];                 /* "ok", "failed", "timeout" */
  double v[WS_N_VALUES];
  char message[256];               /* why a point failed ("" if ok) */
} WsRow;

/* The value of axis a at k (workspace_grid.c). */
double ws_axis_value(const WorkspaceAxis *a, long k);
/* Point index's pose of the mapped body: p (m, world), q (unit quaternion); the grid's
 * coordinates (sky: zenith, azimuth deg; box: x, y, z m) in coord (3; the sky's third is NaN);
 * the line of sight (unit vector from the sky's centre; NaN for a box). */
void ws_point(const WorkspaceSpec *s, long index, double p[3], double q[4], double coord[3], double los[3]);

/* The journal line of a row: "index,<the csv row>,message\n" (the message without commas,
 * quotes or line breaks). Its length, or -1 if cap is too small. */
int ws_row_format(const WorkspaceSpec *s, const WsRow *row, char *buf, size_t cap);
/* A journal line back; 0 ok, -1 malformed. */
int ws_row_parse(const WorkspaceSpec *s, const char *line, WsRow *row);

/* workspace.csv (header, rows in index order, without index and message), summary.json and
 * the maps in dir. rows[i] is point i's. 0 ok, -1 with err. */
int ws_write_outputs(const WorkspaceSpec *s, const WsRow *rows, const char *dir, char *err, size_t errlen);

/* The maps workspace_<column>.svg of every column with a value (sky: a polar map, zenith as
 * radius and azimuth as angle; box: one x-y panel per z), a colour scale each, the infeasible
 * points crossed out and failed ones grey. 0 ok, -1 with err. */
int ws_write_maps(const WorkspaceSpec *s, const WsRow *rows, const char *dir, char *err, size_t errlen);

#endif
