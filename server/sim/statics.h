/* Statics of one pose of a spatial robot (docs/workspace.md), the checks of `mmsim workspace`:
 * where every body is when one body is placed, the tensions that hold the robot at rest there
 * (the scenario's resolver) and whether any tensions within the limits do (the tension LP:
 * wrench feasibility), and the stiffness of the placed body with the winches locked and the
 * other bodies at rest on their cables. Prefix statics_. */
#ifndef MMSIM_STATICS_H
#define MMSIM_STATICS_H

#include <stddef.h>
#include "sim/spatial_ctrl.h"

/* d's inputs at rest with body `body` at (p, q) and every other body at its home offset from it
 * (the home configuration moved rigidly), then spatial_kinematics. */
void statics_place(const Robot *r, int body, const double p[3], const double q[4], SpatialData *d);

/* The point of a sky grid: centre + radius (sin z cos a, sin z sin a, cos z), zenith angle z
 * from the world's +z, azimuth a from +x toward +y (rad); q = q0 (home) or, radial, q0 turned by
 * the rotation that takes +z to the radius (about (-sin a, cos a, 0) by z). */
void statics_sky_pose(const double centre[3], double radius, double zenith, double azimuth, int radial,
                      const double q0[4], double p[3], double q[4]);

typedef struct StaticsTensions {
  double tau[ROBOT_MAX_CABLES];     /* the scenario's resolver's tensions at rest (N), before clipping */
  int feasible;                     /* 1 if the LP finds tensions in [lo, hi] holding the robot */
  double tau_min, tau_max;          /* of tau (N) */
  double margin;                    /* min over cables of min(tau - lo, hi - tau) (N; < 0 outside) */
  double margin_frac;               /* min over cables of that margin / (hi - lo) */
} StaticsTensions;

/* The tensions holding the robot at rest at the pose of d (after statics_place): the
 * controller's own computation (sctl_control) at zero error and velocity, so the static load
 * alone, with def's resolver, gains and tau_pre, and the robot's own cable models (cable_model
 * robot: a catenary robot's tensions at the winches whose end forces hold it; the LP's
 * feasibility on the map linearized there); bounds lo = max(tau_min, tau_pre of the
 * cable's body), hi = tau_max, as the feasible resolver has them. w is a workspace (its LP is
 * made and freed here, so that every pose is solved from scratch). 0 ok; -1 resolver failure
 * (singular W, LP failure, out of memory) with the reason in err. */
int statics_tensions(const SpatialDef *def, const SpatialData *d, SctlWork *w, StaticsTensions *out,
                     char *err, size_t errlen);

typedef struct StaticsStiffness {
  double k_trans_min;               /* N/m: smallest eigenvalue of the translational stiffness */
  double k_rot_min;                 /* N m/rad: of the rotational one */
  double compliance_los;            /* m/N along the line of sight; NaN without one */
} StaticsStiffness;

/* The stiffness of body `body` at the pose of d under tensions tau: spatial_stiffness condensed
 * on that body (every other body settles at rest: the Schur complement), over the rows the
 * robot moves in (spatial_dof_rows). C = Kc^-1; the translational stiffness is (C_tt)^-1 (a
 * force at the CoM, the body free to turn), the rotational (C_rr)^-1; their smallest
 * eigenvalues (of the symmetric parts); the compliance along the unit vector los (3, may be
 * NULL) is los' C_tt los. 0 ok; -1 if a matrix is singular (err says which). */
int statics_stiffness(const Robot *r, const SpatialData *d, const double *tau, int body, const double *los,
                      StaticsStiffness *out, char *err, size_t errlen);

#endif
