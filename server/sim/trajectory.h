/* Desired motion: cubic point-to-point segments (zero end velocities) through timed waypoints,
 * held after the last one. Positions, velocities and accelerations are analytic. */
#ifndef MMSIM_TRAJECTORY_H
#define MMSIM_TRAJECTORY_H

#include <stddef.h>

#define TRAJ_MAX_WAYPOINTS 64

/* One waypoint: the time and the desired poses of both stages, SI units (m, m, rad). */
typedef struct Waypoint {
  double t;        /* s, strictly increasing along the list; the first is the start pose */
  double X[3];     /* macro [x_G, y_G, phi] */
  double x[3];     /* micro [x_g, y_g, psi]; the paper's choice (§5.1) is x = X */
} Waypoint;

typedef struct Trajectory {
  int n;                               /* 1..TRAJ_MAX_WAYPOINTS */
  Waypoint w[TRAJ_MAX_WAYPOINTS];
} Trajectory;

/* 0 if valid (n in range, times finite and strictly increasing, poses finite), else -1 and a
 * message naming the waypoint and field. */
int traj_check(const Trajectory *tr, char *err, size_t errlen);

/* Desired q, qd, qdd (6 each, layout of model.h: macro then micro) at time t. Before the first
 * waypoint it holds the first pose, after the last it holds the last. Any output may be NULL. */
void traj_eval(const Trajectory *tr, double t, double q[6], double qd[6], double qdd[6]);

/* The paper's run (§5.1): (0, 0, 0) to (1 m, 1 m, -5 deg) in 10 s, micro = macro. */
Trajectory traj_paper(void);

#endif
