/* Desired motion of both stages: cubic rest-to-rest segments between timed waypoints, with the
 * first pose held before the first waypoint and the last one held after the last. */
#include "sim/trajectory.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define PI 3.14159265358979323846

/* pose of waypoint w as the 6-vector of model.h: macro X then micro x */
static void waypoint_pose(const Waypoint *w, double q[6]) {
  for (int j = 0; j < 3; j++) {
    q[j] = w->X[j];
    q[3 + j] = w->x[j];
  }
}

int traj_check(const Trajectory *tr, char *err, size_t errlen) {
  if (tr->n < 1 || tr->n > TRAJ_MAX_WAYPOINTS) {
    snprintf(err, errlen, "traj.n: must be in 1..%d (got %d)", TRAJ_MAX_WAYPOINTS, tr->n);
    return -1;
  }
  for (int i = 0; i < tr->n; i++) {
    const Waypoint *w = &tr->w[i];
    if (!isfinite(w->t)) {
      snprintf(err, errlen, "traj.waypoints[%d].t: must be finite", i);
      return -1;
    }
    if (i > 0 && !(w->t > tr->w[i - 1].t)) {
      snprintf(err, errlen, "traj.waypoints[%d].t: times must increase (%g after %g)", i, w->t,
               tr->w[i - 1].t);
      return -1;
    }
    for (int j = 0; j < 3; j++) {
      if (!isfinite(w->X[j])) {
        snprintf(err, errlen, "traj.waypoints[%d].X[%d]: must be finite", i, j);
        return -1;
      }
      if (!isfinite(w->x[j])) {
        snprintf(err, errlen, "traj.waypoints[%d].x[%d]: must be finite", i, j);
        return -1;
      }
    }
  }
  return 0;
}

/* §5.1: third-order polynomial point-to-point motion, s(tau) = 3 tau^2 - 2 tau^3 with
 * s(0) = 0, s(1) = 1, s'(0) = s'(1) = 0 on each segment. */
void traj_eval(const Trajectory *tr, double t, double q[6], double qd[6], double qdd[6]) {
  double q0[6], q1[6];
  int n = tr->n;

  /* hold outside the waypoint times (and for a single waypoint). qdd jumps at every waypoint;
   * like dist_eval, the value at a waypoint is the one of the motion that starts there */
  if (n == 1 || t < tr->w[0].t || t >= tr->w[n - 1].t) {
    const Waypoint *w = (n == 1 || t < tr->w[0].t) ? &tr->w[0] : &tr->w[n - 1];
    if (q) waypoint_pose(w, q);
    if (qd) memset(qd, 0, 6 * sizeof qd[0]);
    if (qdd) memset(qdd, 0, 6 * sizeof qdd[0]);
    return;
  }

  /* binary search for the segment with w[lo].t <= t < w[lo + 1].t */
  int lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    int mid = lo + (hi - lo) / 2;
    if (tr->w[mid].t <= t) lo = mid;
    else hi = mid;
  }
  double T = tr->w[lo + 1].t - tr->w[lo].t;
  double tau = (t - tr->w[lo].t) / T;
  double s = tau * tau * (3.0 - 2.0 * tau);
  double sd = 6.0 * tau * (1.0 - tau) / T;
  double sdd = (6.0 - 12.0 * tau) / (T * T);
  waypoint_pose(&tr->w[lo], q0);
  waypoint_pose(&tr->w[lo + 1], q1);
  for (int j = 0; j < 6; j++) {
    double dq = q1[j] - q0[j];
    if (q) q[j] = q0[j] + dq * s;
    if (qd) qd[j] = dq * sd;
    if (qdd) qdd[j] = dq * sdd;
  }
}

/* §5.1, Fig. 16: (0, 0, 0) to (1 m, 1 m, -5 deg) in 10 s, micro x_d = X_d. */
Trajectory traj_paper(void) {
  Trajectory tr;
  memset(&tr, 0, sizeof tr);
  tr.n = 2;
  tr.w[0].t = 0.0;
  tr.w[1].t = 10.0;
  double end[3] = {1.0, 1.0, -5.0 * PI / 180.0};
  for (int j = 0; j < 3; j++) {
    tr.w[1].X[j] = end[j];
    tr.w[1].x[j] = end[j];
  }
  return tr;
}
