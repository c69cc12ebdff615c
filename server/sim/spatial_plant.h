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
                                         sequence -> same numbers; the frames solve cold) */
  int iters_max;                      /* the largest Newton count of any solve since the start */
  int bad;                            /* the cable of the last failure */
  int failed;                         /* 1 + the cable of the last failure since the start, else 0 */
  double start_offset[ROBOT_MAX_BODIES], start_tau[ROBOT_MAX_CABLES];   /* of splant_start (m, N) */
} SpatialPlant;

void splant_init(SpatialPlant *p, const Robot *r);

/* Body rows of the residual (6 n_bodies) for tensions tau and F_ext (may be NULL) at d (its
 * kinematics, velocities and a, alpha set): the rigid rods of the plant, then -= the catenary
 * wrenches. 0 ok, -1 when a catenary did not solve (p->bad names it). */
int splant_residual(SpatialPlant *p, const Robot *r, SpatialData *d, const double *tau, const double *F_ext,
                    double *res);

/* v (6 n_bodies) -= the catenary wrenches for tau at d, solved from p->sol when p->warm (then
 * warm stays set); for the accelerations of a restart. */
int splant_forces(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau, double *v);

/* The catenaries at d for tau from a cold start (a function of the state alone), into sol. */
int splant_solve_cold(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau, CatenarySol *sol);

/* The accelerations [a; alpha] (6 n_bodies) at d (kinematics and velocities done) for tensions
 * tau and F_ext: M [a; alpha] = -(h + W tau - F_ext), with the plant's rigid terms and the
 * catenaries' forces when p->n_cat (else the robot's own laws, exactly as before). 0 ok, -1 a
 * singular mass matrix, -2 a catenary that did not solve (p->bad). */
int splant_accelerations(SpatialPlant *p, const Robot *r, const SpatialData *d, const double *tau,
                         const double *F_ext, double *acc);

/* The body rows at rest (6 n_bodies, zero velocities and accelerations) at the pose p, q, with
 * the tensions the caller's controller gives there; 0 ok, nonzero when they cannot be had. */
typedef int (*SplantRestFn)(void *user, const double (*p)[3], const double (*q)[4], double *res);

/* The start of a run: p, q = the desired pose (p0, q0), and with catenary cables the closed
 * loop's equilibrium near it: a damped Newton (forward differences, LAPACK's dgesv) on the rows
 * the robot moves in (spatial_dof_rows) over each body's position and rotation vector from
 * (p0, q0), until every row is within 1e-9 of ten times the heaviest body's mass (N, N m); the
 * offsets go to p->start_offset, and tau (the controller's tensions at the last call of f, that
 * is at the equilibrium) to p->start_tau. Resets the warm start and the counters. 0 ok; -1 with
 * a message in err (a catenary that did not solve, the controller, no convergence). */
int splant_start(SpatialPlant *p, const Robot *r, const double (*p0)[3], const double (*q0)[4], SplantRestFn f,
                 void *user, const double *tau, double (*pos)[3], double (*q)[4], char *err, size_t errlen);

#endif
