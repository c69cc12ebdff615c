/* The plant of a spatial run with catenary cables (issue 21): the rigid cables' terms from the
 * plant robot (model/spatial_cat.h) plus Irvine's end forces for the tensions the controller
 * asked, and the Newton solve for the closed loop's own equilibrium before t = 0. The controller
 * keeps the rigid model of the same robot. Prefix splant_. */
#ifndef MMSIM_SPATIAL_PLANT_H
#define MMSIM_SPATIAL_PLANT_H

#include <stddef.h>
#include "model/spatial_cat.h"

typedef struct SpatialPlant {
  int n_cat;                          /* catenary cables; 0: the robot's own laws, nothing here is used */
  Robot plant;                        /* the robot with massless catenary cables */
  double tau[ROBOT_MAX_CABLES];       /* the tensions of the rigid cables, 0 on the catenaries (N) */
  CatenarySol sol[ROBOT_MAX_CABLES];  /* of the last solve */
  int warm;                           /* 1: sol starts the next solve of the integration (same call
                                         sequence -> same numbers; a frame starts there too and
                                         leaves it) */
  int iters_max;                      /* the largest Newton count of any solve since splant_init */
  int bad;                            /* the cable of the last failure */
  int wind;                           /* 1: the catenaries carry q below instead of their weight */
  double q[ROBOT_MAX_CABLES][3];      /* load per length (N/m, world): weight + the wind's normal drag
                                         (sim/wind.h wind_cable_load), set by the caller per state */
  int lin;                            /* 1: splant_forces uses the end forces linearised in L (IDA's
                                         Jacobian columns, sim/spatial_jac.c), no solve */
  SpatialCatLin L[ROBOT_MAX_CABLES];  /* of splant_linearize */
  long solves;                        /* splant_forces calls that solved the catenaries */
} SpatialPlant;

void splant_init(SpatialPlant *p, const Robot *r);

/* Body rows of the residual (6 n_bodies) for tensions tau and F_ext (may be NULL) at d (its
 * kinematics, velocities and a, alpha set): the rigid rods of the plant, then -= the catenary
 * wrenches. 0 ok, -1 when a catenary did not solve (p->bad names it). */
int splant_residual(SpatialPlant *p, const Robot *r, SpatialData *d, const double *tau, const double *F_ext,
                    double *res);

/* v (6 n_bodies) -= the catenary wrenches for tau at d, solved from p->sol when p->warm (then
 * warm stays set); for the accelerations of a restart. With p->lin the linearised end forces of
 * p->L instead, no solve. */
int splant_forces(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau, double *v);

/* L about the last solutions (sol) at d for tau (those of the last splant_forces). */
void splant_linearize(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau);

/* The catenaries at d for tau into sol (a frame's), from guess (may be NULL: the controller's
 * own catenaries at this d, with cable_model robot, mostly at this tau already) else the
 * integration's last solve (p->sol, left as it was: the integration does not depend on its
 * sampling) or cold before the first. */
int splant_solve_frame(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau,
                       const CatenarySol *guess, CatenarySol *sol);

/* A damped Newton on n unknowns with a forward-difference Jacobian (steps h), LAPACK's dgesv:
 * f(user, x, fx) returns 0 ok, nonzero when x is not admissible. Stops when max |fx| <= ftol.
 * 0 ok, -1 no convergence within 50 steps. */
typedef int (*SplantFn)(void *user, const double *x, double *fx);
int splant_newton(int n, double *x, const double *h, double ftol, SplantFn f, void *user);

#endif
