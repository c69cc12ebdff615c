/* The closed loop of a scenario linearized at rest at its start pose, for `mmsim run --eigen`
 * (every robot on the generic model; a planar short-form scenario read into the body-named one,
 * its axes named macro.x .. micro.psi as before): y = [x, x'] over the robot's degrees of
 * freedom, y' = A y, with the scenario's law, gains and resolver, no disturbance. Its
 * eigenvalues show how stiff the system is; the per-axis figures treat each axis as M_ii s^2 + K_D s + K_P with M_ii the mass matrix
 * diagonal (limb inertia included). */
#ifndef MMSIM_EIGEN_H
#define MMSIM_EIGEN_H

#include <stddef.h>
#include <stdio.h>
#include "model/spatial.h"
#include "sim/sim.h"
#include "sim/spatial_sim.h"

#define EIGEN_MAX_AXES ROBOT_MAX_DOF
#define EIGEN_MAX_N SSIM_LIN_MAX

typedef struct EigenReport {
  int n_axes;                      /* degrees of freedom */
  int n_states;                    /* 2 n_axes, plus one per winch (its delivered tension) */
  int n_winch;
  int winch_cable[ROBOT_MAX_CABLES];
  double winch_tau[ROBOT_MAX_CABLES];   /* N, the winches' tensions at the linearization state */
  char axis[EIGEN_MAX_AXES][48];   /* "LCM.rz", "macro.angle"; "macro.phi" for the short form */
  double q[EIGEN_MAX_AXES];        /* linearization pose (m, rad; a spatial robot's rotations: 0, about its start) */
  double A[EIGEN_MAX_N * EIGEN_MAX_N];   /* row-major, n_states square */
  double re[EIGEN_MAX_N], im[EIGEN_MAX_N];   /* eigenvalues (1/s), sorted by increasing modulus */
  double stiffness_ratio;          /* max |lambda| / min |lambda| */
  double mass[EIGEN_MAX_AXES];     /* M_ii (kg, kg m^2) */
  double kp[EIGEN_MAX_AXES], kd[EIGEN_MAX_AXES];   /* gains per axis */
  double zeta[EIGEN_MAX_AXES];     /* K_D / (2 sqrt(K_P M_ii)) */
  double root_re[EIGEN_MAX_AXES][2], root_im[EIGEN_MAX_AXES][2];  /* roots of M_ii s^2 + K_D s + K_P, slow one first */
} EigenReport;

/* The closed loop of a body-named scenario, 0 ok or -1 with a message (ssim_linearize: the
 * run's own equations, so its winches and catenary cables too): axes per body x, y, z, rx, ry, rz in 3-D (rotations about world axes),
 * x, y, angle in 2-D, then one state per winch. */
int eigen_closed_loop_spatial(const SpatialDef *def, EigenReport *out, char *err, size_t errlen);

/* One JSON object, numbers with %.9g. 0 ok, -1 on a write error. */
int eigen_write_json(const EigenReport *r, const char *scenario, FILE *f);

#endif
