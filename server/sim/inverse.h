/* Open-loop inverse dynamics along the desired motion (paper §5.1, Fig. 8): trajectory ->
 * inverse kinematics -> Jacobians -> accelerations -> interaction forces -> the Cartesian force
 * the cables must apply, F_t, -> the minimum-norm actuator forces tau_t. With and without limb
 * (cable) inertia and with and without the disturbances.
 *
 * Signs (model.h): the residual is r = Mass qdd + bias + J_t^T tau - F_ext, F_ext = [F_D; F_d].
 *   F_t   := r(q, qd, qdd, tau = 0) = Mass qdd + bias - F_ext    (6: macro x, y, phi; micro x, y, psi)
 *          = the wrench the cables must apply on the platforms (same sign as M qdd, Fig. 9);
 *   tau_t := -(J_t^T)^+ F_t, the minimum-norm tensions with -J_t^T tau_t = F_t, so r = 0.
 * "Without limb inertia" is the same model with rho_M = rho_m = 0. */
#ifndef MMSIM_INVERSE_H
#define MMSIM_INVERSE_H

#include <stddef.h>
#include "model/model.h"
#include "sim/resolver.h"
#include "sim/sim.h"

/* Everything the study needs at one time t. N, N, N*m throughout. */
typedef struct InverseSample {
  double t;                          /* s */
  double q[MODEL_NQ], qd[MODEL_NQ], qdd[MODEL_NQ];   /* desired motion, traj_eval (m, rad, /s, /s^2) */
  double F_ext[MODEL_NQ];            /* [F_D; F_d]: the disturbances summed per platform */
  double F_t[MODEL_NQ];              /* cable wrench, limb inertia on, disturbances off */
  double F_t_rigid[MODEL_NQ];        /* the same with rho_M = rho_m = 0 */
  double F_t_dist[MODEL_NQ];         /* limb inertia on, disturbances on: F_t - F_ext */
  double tau[MODEL_NT];              /* -(J_t^T)^+ F_t: [tau_A (4), tau_a (4)] */
  double tau_rigid[MODEL_NT];        /* -(J_t^T)^+ F_t_rigid */
  double tau_dist[MODEL_NT];         /* -(J_t^T)^+ F_t_dist */
  int svd_used;                      /* how many of the three solves fell back to the SVD */
} InverseSample;

/* The study's constant data and workspaces; fill with inverse_init. Holds a pointer to the
 * SimDef (trajectory, disturbances), which must outlive it and stay unchanged. */
typedef struct Inverse {
  const SimDef *def;                 /* borrowed */
  Model model;                       /* def->params */
  Model rigid;                       /* def->params with rho_M = rho_m = 0 */
  ModelData d;                       /* stage results of the last sample (full model) */
  double J_t[MODEL_NT * MODEL_NQ];   /* row-major 8x6 of the last sample, eq (37) */
  ResolverWork rw;
} Inverse;

/* Checks the parameters, trajectory and disturbances of def (messages name the field) and
 * prepares the models and LAPACK workspaces. 0 ok, -1 with err. No allocation. */
int inverse_init(Inverse *inv, const SimDef *def, char *err, size_t errlen);

/* The disturbances of def at time t summed per platform: F_ext = [F_D (3); F_d (3)]. */
void inverse_disturbance(const SimDef *def, double t, double F_ext[MODEL_NQ]);

/* One sample of the study at time t: desired motion from the trajectory, every stage of the
 * model, the three Cartesian forces and their minimum-norm tensions. No allocation.
 * Returns 0, or -1 if LAPACK failed (out is then incomplete). */
int inverse_sample(Inverse *inv, double t, InverseSample *out);

/* The pipeline for one state: d->q, d->qd, d->qdd set, everything else computed here.
 * F_ext may be NULL (no disturbance). Writes F_t (6) and tau (8) and leaves J_t (row-major 8x6,
 * may be NULL) and the stage results in d. Returns what resolver_min_norm returns: 0, 1 (SVD
 * route taken) or -1. */
int inverse_state(const Model *m, ModelData *d, const double F_ext[MODEL_NQ], ResolverWork *w,
                  double F_t[MODEL_NQ], double tau[MODEL_NT], double J_t[MODEL_NT * MODEL_NQ]);

/* ---- the study: peaks and shares over a run of samples ------------------------------------
 * Per stage s (0 macro, 1 micro) and axis j (x, y, angle), all without disturbance unless
 * named _dist; "peak" is the largest absolute value over the samples. */
typedef struct InverseStudy {
  long n;                            /* samples added */
  double F_peak[2][3];               /* peak |F_t| (N, N*m) */
  double F_peak_no_limb[2][3];       /* peak |F_t_rigid| */
  double limb_diff_peak[2][3];       /* peak |F_t - F_t_rigid| */
  double F_peak_dist[2][3];          /* peak |F_t_dist| */
  double tau_peak[2][MODEL_NC];      /* peak |tau| per cable (N) */
  double tau_peak_no_limb[2][MODEL_NC];
  double tau_peak_dist[2][MODEL_NC];
  long push, push_dist;              /* samples where some tension of tau (tau_dist) is < -INVERSE_PUSH_TOL */
  long svd_used;                     /* resolves that fell back to the SVD */

  /* computed by inverse_study_finish; NaN where the denominator is zero */
  double limb_share[2][3];           /* limb_diff_peak / F_peak: limb inertia's share */
  double dist_share[2][3];           /* F_peak / F_peak_dist: the dynamic forces' share of the total with the disturbance */
  double push_fraction, push_fraction_dist;   /* push / n, push_dist / n */
} InverseStudy;

#define INVERSE_PUSH_TOL 1e-6        /* N: a tension below -INVERSE_PUSH_TOL is a push */

/* Zeroes st. */
void inverse_study_init(InverseStudy *st);
/* Folds one sample into the peaks and counts. */
void inverse_study_add(InverseStudy *st, const InverseSample *s);
/* Fills the shares and fractions from the peaks and counts. */
void inverse_study_finish(InverseStudy *st);

/* Samples in [0, duration] at rate Hz: t_k = k / rate, k = 0 .. floor(duration rate) (both ends
 * included when duration rate is whole). 0 if duration < 0 or rate <= 0 or not finite. */
long inverse_n_samples(double duration, double rate);

/* The whole study at the n times k / rate: each sample into samples[k] (may be NULL), all of
 * them into st (may be NULL; finished). Returns 0, or -1 if LAPACK failed (at samples[k] when
 * *failed_k is not NULL). */
int inverse_run(Inverse *inv, double rate, long n, InverseSample *samples, InverseStudy *st,
                long *failed_k);

#endif
