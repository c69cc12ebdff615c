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

/* 0 if the wind's own fields are valid (shear: z_ref > 0 and finite alpha, or no shear), else -1
 * and a message naming the field. dist_check calls it for DIST_WIND. */
int wind_check(const Disturbance *d, char *err, size_t errlen);

/* 1 if any of the n disturbances is a wind. */
int wind_any(const Disturbance *dist, int n);

/* 1 if no wind among the n disturbances has shear: the velocity is then the same at every point
 * (above z = 0 or not). */
int wind_uniform(const Disturbance *dist, int n);

/* The wind velocity U (m/s, world) at point x (m, world) and time t: the sum of the winds among
 * the n disturbances; zero outside their time windows and at or below z = 0 under shear. */
void wind_velocity(const Disturbance *dist, int n, double t, const double x[3], double U[3]);

/* F_ext (6 per body) += the drag of the wind at t on every body with drag, at the body's CoM
 * d->p with its velocity d->v. */
void wind_body_drag(const Robot *r, const Disturbance *dist, int n, double t, const SpatialData *d,
                    double *F_ext);

/* The uniform load per unstretched length on cable i of a catenary in the wind at t (issue 22,
 * FRyDoM's vector catenary): q = rho g + 1/2 rho_air d C_dn |u_n| u_n, u_n the wind at the
 * chord's midpoint normal to the chord A -> B of d's kinematics (the cable at rest: its own
 * velocity is not in it). d = 0 or no wind: the weight rho g alone. */
void wind_cable_load(const Robot *r, const Disturbance *dist, int n, double t, const SpatialData *d, int i,
                     double q[3]);

#endif
