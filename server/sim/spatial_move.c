/* The desired motion of a spatial run (spatial_sim.h, SpatialMove): per body a cubic
 * s = 3u^2 - 2u^3 of u = t / T from the start pose to the end pose and rotation, held after T. */
#include "sim/spatial_sim.h"

void ssim_desired(const SpatialDef *def, double t, SpatialTarget *o) {
  const SpatialMove *mv = &def->move;
  double u = t / mv->T;
  if (u < 0) u = 0;
  if (u > 1) u = 1;
  int moving = t >= 0 && t < mv->T;   /* the segment from t = 0 on, as the planar trajectory */
  double s = u * u * (3 - 2 * u), sd = moving ? 6 * u * (1 - u) / mv->T : 0.0;
  double sdd = moving ? (6 - 12 * u) / (mv->T * mv->T) : 0.0;
  for (int j = 0; j < def->robot.n_bodies; j++) {
    double rv[3], dq[4];
    for (int k = 0; k < 3; k++) {
      double dx = mv->to[j][k] - mv->from[j][k];
      o->p[j][k] = mv->from[j][k] + s * dx;
      o->v[j][k] = sd * dx;
      o->a[j][k] = sdd * dx;
      rv[k] = s * mv->rot[j][k];
      o->w[j][k] = sd * mv->rot[j][k];   /* rotation about a fixed world axis */
      o->alpha[j][k] = sdd * mv->rot[j][k];
    }
    spatial_quat_from_rotvec(rv, dq);
    spatial_quat_mul(dq, def->robot.body[j].q0, o->q[j]);
  }
}
