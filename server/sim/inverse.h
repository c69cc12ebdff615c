/* Open-loop inverse dynamics along the desired motion (paper §5.1, Fig. 8), on the generic model
 * of every robot: trajectory -> inverse kinematics -> Jacobians -> accelerations -> interaction
 * forces -> the wrench the cables must apply, F_t, -> the minimum-norm tensions tau_t. With and
 * without limb (cable) inertia and with and without the disturbances.
 *
 * Signs (model/spatial.h): the residual is r = M acc + h + W tau - F_ext, 6 rows per body.
 *   F_t   := r(desired motion, tau = 0, F_ext = 0) = M acc + h (the wrench the cables must apply
 *            on the bodies, same sign as M acc, Fig. 9);
 *   tau_t := -W^+ F_t over the rows the robot moves in (spatial_dof_rows), so -W tau_t = F_t.
 * "Without limb inertia" is the same robot with every cable's density 0; "with the disturbances"
 * is F_t - F_ext. The rows are packed: the robot's rows only (3 per body in 2-D, 6 in 3-D).
 * Prefix inverse_. */
#ifndef MMSIM_INVERSE_H
#define MMSIM_INVERSE_H

#include <stddef.h>
#include "sim/spatial_ctrl.h"
#include "sim/spatial_sim.h"

/* Everything the study gives at one time t, over the robot's rows (n_rows of Inverse) and its
 * cables. N, N*m throughout. */
typedef struct InverseSample {
  double t;                               /* s */
  double F_ext[ROBOT_MAX_DOF];            /* the disturbances at t */
  double F_t[ROBOT_MAX_DOF];              /* cable wrench, limb inertia on, disturbances off */
  double F_t_rigid[ROBOT_MAX_DOF];        /* the same with every cable's density 0 */
  double F_t_dist[ROBOT_MAX_DOF];         /* limb inertia on, disturbances on: F_t - F_ext */
  double tau[ROBOT_MAX_CABLES];           /* -W^+ F_t */
  double tau_rigid[ROBOT_MAX_CABLES];     /* -W^+ F_t_rigid */
  double tau_dist[ROBOT_MAX_CABLES];      /* -W^+ F_t_dist */
  int svd_used;                           /* how many of the three solves fell back to the SVD */
} InverseSample;

/* The study's constant data and workspaces; fill with inverse_init (heap-allocate: about 0.5 MB).
 * Holds a pointer to the SpatialDef (robot, trajectory, disturbances), which must outlive it and
 * stay unchanged. */
typedef struct Inverse {
  const SpatialDef *def;                  /* borrowed */
  Robot rigid;                            /* def->robot with every cable's density 0 */
  int n_rows, rows[ROBOT_MAX_DOF];        /* the rows the robot moves in (spatial_dof_rows) */
  int per_body;                           /* n_rows / n_bodies: 3 or 6 */
  SpatialData d;                          /* the last sample's state and stage results */
  SctlWork w;                             /* the pseudo-inverse's */
  double Wfull[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];   /* the SVD route's W, row-major */
  double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];   /* its rows of the robot, column-major */
  double rhs[ROBOT_MAX_CABLES > ROBOT_MAX_DOF ? ROBOT_MAX_CABLES : ROBOT_MAX_DOF], sv[ROBOT_MAX_DOF];
} Inverse;

/* Prepares the study of def (checked by its reader). 0 ok; -1 with err. No allocation. */
int inverse_init(Inverse *inv, const SpatialDef *def, char *err, size_t errlen);

/* tau = -W^+ F over the robot's rows at the pose of d (spatial_kinematics done): the Cholesky of
 * W_r W_r^T (sctl_min_norm); at a singular pose the SVD driver dgelsd (which allocates LAPACK's
 * workspace). F has 6 rows per body.
 * Returns 0, 1 if the SVD route was taken, -1 if LAPACK failed. */
int inverse_min_norm(Inverse *inv, const SpatialData *d, const double *F, double *tau);
/* The same through the SVD driver only (for tests and singular poses). 0 ok, -1 on failure. */
int inverse_min_norm_svd(Inverse *inv, const SpatialData *d, const double *F, double *tau);

/* One sample at time t: desired motion, every stage of the model with and without the cables'
 * inertia, the three wrenches (packed rows) and their minimum-norm tensions. No allocation but
 * the SVD route's.
 * Returns 0, or -1 if LAPACK failed (out is then incomplete). */
int inverse_sample(Inverse *inv, double t, InverseSample *out);

/* ---- the study: peaks and shares over a run of samples ------------------------------------
 * Per packed row a (body a / per_body, component a % per_body) and per cable; all without
 * disturbance unless named _dist; "peak" is the largest absolute value over the samples. */
typedef struct InverseStudy {
  long n;                                 /* samples added */
  double F_peak[ROBOT_MAX_DOF];           /* peak |F_t| (N, N*m) */
  double F_peak_no_limb[ROBOT_MAX_DOF];   /* peak |F_t_rigid| */
  double limb_diff_peak[ROBOT_MAX_DOF];   /* peak |F_t - F_t_rigid| */
  double F_peak_dist[ROBOT_MAX_DOF];      /* peak |F_t_dist| */
  double tau_peak[ROBOT_MAX_CABLES];      /* peak |tau| per cable (N) */
  double tau_peak_no_limb[ROBOT_MAX_CABLES];
  double tau_peak_dist[ROBOT_MAX_CABLES];
  long push, push_dist;                   /* samples where some tension of tau (tau_dist) is < -INVERSE_PUSH_TOL */
  long svd_used;                          /* resolves that fell back to the SVD */

  /* computed by inverse_study_finish; NaN where the denominator is zero */
  double limb_share[ROBOT_MAX_DOF];       /* limb_diff_peak / F_peak: limb inertia's share */
  double dist_share[ROBOT_MAX_DOF];       /* F_peak / F_peak_dist: the dynamic forces' share of the total with the disturbance */
  double push_fraction, push_fraction_dist;   /* push / n, push_dist / n */
} InverseStudy;

#define INVERSE_PUSH_TOL 1e-6             /* N: a tension below -INVERSE_PUSH_TOL is a push */

/* Zeroes st. */
void inverse_study_init(InverseStudy *st);
/* Folds one sample of inv's robot into the peaks and counts. */
void inverse_study_add(const Inverse *inv, InverseStudy *st, const InverseSample *s);
/* Fills the shares and fractions from the peaks and counts. */
void inverse_study_finish(const Inverse *inv, InverseStudy *st);

/* Samples in [0, duration] at rate Hz: t_k = k / rate, k = 0 .. floor(duration rate) (both ends
 * included when duration rate is whole). 0 if duration < 0 or rate <= 0 or not finite. */
long inverse_n_samples(double duration, double rate);

/* The whole study at the n times k / rate: each sample into samples[k] (may be NULL), all of
 * them into st (may be NULL; finished). Returns 0, or -1 if LAPACK failed (at samples[k] when
 * *failed_k is not NULL). */
int inverse_run(Inverse *inv, double rate, long n, InverseSample *samples, InverseStudy *st, long *failed_k);

#endif
