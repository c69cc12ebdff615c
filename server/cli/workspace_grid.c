/* The poses of `mmsim workspace`'s grid (cli/workspace.h): point index of the spec's sky or box
 * as the mapped body's pose, math on the parsed spec (its reading is codec/workspace_json.c). */
#include "cli/workspace.h"

#include <math.h>
#include <string.h>

#include "sim/statics.h"

#define DEG2RAD (3.14159265358979323846 / 180.0)

double ws_axis_value(const WorkspaceAxis *a, long k) {
  return a->count > 1 ? a->from + (a->to - a->from) * (double)k / (double)(a->count - 1) : a->from;
}

void ws_point(const WorkspaceSpec *s, long index, double p[3], double q[4], double coord[3], double los[3]) {
  const RobotBody *b = &s->def->robot.body[s->body];
  if (s->grid == WS_SKY) {
    double z = ws_axis_value(&s->zenith, index / s->azimuth.count);
    double a = ws_axis_value(&s->azimuth, index % s->azimuth.count);
    statics_sky_pose(s->centre, s->radius, z * DEG2RAD, a * DEG2RAD, s->radial, b->q0, p, q);
    coord[0] = z, coord[1] = a, coord[2] = NAN;
    for (int k = 0; k < 3; k++) los[k] = (p[k] - s->centre[k]) / s->radius;
    return;
  }
  long nx = s->axis[0].count, ny = s->axis[1].count;
  coord[0] = ws_axis_value(&s->axis[0], index % nx);
  coord[1] = ws_axis_value(&s->axis[1], (index / nx) % ny);
  coord[2] = ws_axis_value(&s->axis[2], index / (nx * ny));
  memcpy(p, coord, 3 * sizeof *p);
  memcpy(q, b->q0, 4 * sizeof *q);
  los[0] = los[1] = los[2] = NAN;
}
