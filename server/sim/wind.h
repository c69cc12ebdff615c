/* The wind (issue 22): a disturbance of kind DIST_WIND is a velocity field, the mean
 * U = gust.mean plus sums of sines per axis (as the force gust), scaled with height by the power
 * law U(z) = U (z / z_ref)^alpha (shear), between start and start + duration. Several winds add
 * up. Bodies with "drag" feel 1/2 rho_air cd A |u| u at the CoM, u = wind at the CoM minus the
 * body's velocity (docs/scenario.md, "Wind"). Prefix wind_. */
#ifndef MMSIM_WIND_H
#define MMSIM_WIND_H

#include <stddef.h>
#include "model/spatial.h"
#include "sim/disturbance.h"
#include "sim/sim.h"

/* The winds' time terms at one t: for each of the first SIM_MAX_DIST disturbances that is a wind
 * blowing at t, its mean plus its gusts' sines (m/s, before the shear). The sines depend on t
 * alone, so a Jacobian (every column at one t) or the cables of one state evaluate them once. */
typedef struct WindAt {
  unsigned char on[SIM_MAX_DIST];
  double v[SIM_MAX_DIST][3];
} WindAt;

/* 0 if the wind's own fields are valid (shear: z_ref > 0 and finite alpha, or no shear), else -1
 * and a message naming the field. dist_check calls it for DIST_WIND. */
int wind_check(const Disturbance *d, char *err, size_t errlen);

/* 1 if any of the n disturbances is a wind. */
int wind_any(const Disturbance *dist, int n);

/* 1 if no wind among the n disturbances has shear: the velocity is then the same at every point
 * (above z = 0 or not). */
int wind_uniform(const Disturbance *dist, int n);

/* w at time t for the n disturbances. */
void wind_at(const Disturbance *dist, int n, double t, WindAt *w);

/* The wind velocity U (m/s, world) at point x (m, world): the sum of the winds of w (wind_at of
 * the same n disturbances), each scaled by its shear; zero at or below z = 0 under shear. */
void wind_at_velocity(const Disturbance *dist, int n, const WindAt *w, const double x[3], double U[3]);

/* The wind velocity U (m/s, world) at point x (m, world) and time t: the sum of the winds among
 * the n disturbances; zero outside their time windows and at or below z = 0 under shear (wind_at
 * and wind_at_velocity, to the bit). */
void wind_velocity(const Disturbance *dist, int n, double t, const double x[3], double U[3]);

/* F_ext (6 per body) += the drag of the wind w (wind_at) on every body with drag, at the body's
 * CoM d->p with its velocity d->v. */
void wind_body_drag(const Robot *r, const Disturbance *dist, int n, const WindAt *w, const SpatialData *d,
                    double *F_ext);

/* The uniform load per unstretched length on cable i of a catenary in the wind w (issue 22,
 * FRyDoM's vector catenary): q = rho g + 1/2 rho_air d C_dn |u_n| u_n, u_n the wind at the
 * chord's midpoint normal to the chord A -> B of d's kinematics (the cable at rest: its own
 * velocity is not in it). d = 0 or no wind: the weight rho g alone. */
void wind_cable_load(const Robot *r, const Disturbance *dist, int n, const WindAt *w, const SpatialData *d, int i,
                     double q[3]);

#endif
