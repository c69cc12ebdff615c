/* The desired motion of every body of a spatial closed loop (spatial_sim.h, SpatialMove): timed
 * waypoints per body, the planar trajectory's rest-to-rest cubic between them. */
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define SSIM_PI 3.14159265358979323846

void ssim_move_segment(SpatialMove *mv, int n_bodies, double T, const double (*from)[3], const double (*to)[3],
                       const double (*rot)[3]) {
  mv->n = 2;
  mv->t[0] = 0;
  mv->t[1] = T;
  for (int j = 0; j < n_bodies; j++) {
    memcpy(mv->p[0][j], from[j], sizeof mv->p[0][j]);
    memcpy(mv->p[1][j], to[j], sizeof mv->p[1][j]);
    memset(mv->rot[0][j], 0, sizeof mv->rot[0][j]);
    memcpy(mv->rot[1][j], rot[j], sizeof mv->rot[1][j]);
  }
}

int ssim_move_check(const Robot *r, const SpatialMove *mv, const char *prefix, char *err, size_t errlen) {
  if (mv->n < 1 || mv->n > SSIM_MAX_WAYPOINTS)
    return snprintf(err, errlen, "%swaypoints: must hold 1..%d waypoints (got %d)", prefix, SSIM_MAX_WAYPOINTS, mv->n), -1;
  for (int i = 0; i < mv->n; i++) {
    if (!isfinite(mv->t[i])) return snprintf(err, errlen, "%swaypoints[%d].t: must be finite", prefix, i), -1;
    if (i > 0 && !(mv->t[i] > mv->t[i - 1]))
      return snprintf(err, errlen, "%swaypoints[%d].t: times must increase (%g after %g)", prefix, i, mv->t[i], mv->t[i - 1]), -1;
    for (int j = 0; j < r->n_bodies; j++) {
      const double *p = mv->p[i][j], *rv = mv->rot[i][j];
      const char *b = r->body[j].name;
      if (!isfinite(p[0]) || !isfinite(p[1]) || !isfinite(p[2]))
        return snprintf(err, errlen, "%swaypoints[%d].bodies.%s.p: must be finite", prefix, i, b), -1;
      if (!isfinite(rv[0]) || !isfinite(rv[1]) || !isfinite(rv[2]) || !(sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]) < SSIM_PI))
        return snprintf(err, errlen, "%swaypoints[%d].bodies.%s.rotation_deg: must be finite and below 180 degrees", prefix, i, b), -1;
      /* a dim-2 robot moves in its plane: z = 0, rotations about z only */
      if (r->dim == 2 && (p[2] != 0 || rv[0] != 0 || rv[1] != 0))
        return snprintf(err, errlen, "%swaypoints[%d].bodies.%s: a dim-2 robot moves in z = 0 about z", prefix, i, b), -1;
    }
  }
  return 0;
}

/* the rotation of segment a -> b about one world axis: the rotation vector of exp(b) exp(a)^-1,
 * exactly b - a when the two are parallel (they commute) */
static void segment_turn(const double a[3], const double b[3], double d[3]) {
  double c[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
  if (c[0] == 0 && c[1] == 0 && c[2] == 0) {
    for (int k = 0; k < 3; k++) d[k] = b[k] - a[k];
    return;
  }
  double qa[4], qb[4], dq[4];
  spatial_quat_from_rotvec(a, qa);
  spatial_quat_from_rotvec(b, qb);
  qa[1] = -qa[1], qa[2] = -qa[2], qa[3] = -qa[3];
  spatial_quat_mul(qb, qa, dq);
  spatial_quat_to_rotvec(dq, d);
}

/* §5.1 per segment: s(u) = 3u^2 - 2u^3, zero velocity at both ends, as traj_eval */
void ssim_desired(const SpatialDef *def, double t, SpatialTarget *o) {
  const SpatialMove *mv = &def->move;
  int n = mv->n, lo = 0, hi = n - 1;
  /* the segment with t[lo] <= t < t[lo + 1]; after the last waypoint, the last one at u = 1 */
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (mv->t[mid] <= t) lo = mid;
    else hi = mid;
  }
  int seg = n > 1;
  double T = seg ? mv->t[lo + 1] - mv->t[lo] : 1.0;
  double u = (t - mv->t[lo]) / T;
  if (u < 0 || !seg) u = 0;
  if (u > 1) u = 1;
  int moving = seg && t >= mv->t[lo] && t < mv->t[lo + 1];
  double s = u * u * (3 - 2 * u), sd = moving ? 6 * u * (1 - u) / T : 0.0;
  double sdd = moving ? (6 - 12 * u) / (T * T) : 0.0;
  const double(*p0)[3] = mv->p[lo], (*p1)[3] = mv->p[seg ? lo + 1 : lo];
  for (int j = 0; j < def->robot.n_bodies; j++) {
    double d[3], rv[3], dq[4], qi[4], qa[4];
    segment_turn(mv->rot[lo][j], mv->rot[seg ? lo + 1 : lo][j], d);
    for (int k = 0; k < 3; k++) {
      double dx = p1[j][k] - p0[j][k];
      o->p[j][k] = p0[j][k] + s * dx;
      o->v[j][k] = sd * dx;
      o->a[j][k] = sdd * dx;
      rv[k] = s * d[k];
      o->w[j][k] = sd * d[k];   /* rotation about a fixed world axis */
      o->alpha[j][k] = sdd * d[k];
    }
    spatial_quat_from_rotvec(mv->rot[lo][j], qa);
    spatial_quat_mul(qa, def->robot.body[j].q0, qi);
    spatial_quat_from_rotvec(rv, dq);
    spatial_quat_mul(dq, qi, o->q[j]);
  }
}

void ssim_move_hold(const SpatialDef *def, double t, double (*p)[3], double (*rot)[3]) {
  SpatialTarget g;
  ssim_desired(def, t, &g);
  for (int j = 0; j < def->robot.n_bodies; j++) {
    const double *q0 = def->robot.body[j].q0;
    double qinv[4] = {q0[0], -q0[1], -q0[2], -q0[3]}, dq[4];
    memcpy(p[j], g.p[j], sizeof p[j]);
    spatial_quat_mul(g.q[j], qinv, dq);
    spatial_quat_to_rotvec(dq, rot[j]);
  }
}
