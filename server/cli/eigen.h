/* The closed loop of a scenario linearized at rest at its start pose, for `mmsim run --eigen`:
 * y = [q, qd] (12), y' = A y with A = d[qd; qdd(q, qd)]/dy, qdd from M(q) qdd = -(bias +
 * J_t^T tau(q, qd)) with the scenario's PD gains and resolver, no disturbance and no saturation
 * (at rest every tension command is zero). Its eigenvalues show how stiff the system is; the
 * per-axis figures treat each axis as M_ii s^2 + K_D s + K_P with M_ii the mass matrix
 * diagonal (limb inertia included). */
#ifndef MMSIM_EIGEN_H
#define MMSIM_EIGEN_H

#include <stddef.h>
#include <stdio.h>
#include "sim/sim.h"

typedef struct EigenReport {
  double q[6];                     /* linearization pose (m, rad) */
  double A[12 * 12];               /* row-major */
  double re[12], im[12];           /* eigenvalues (1/s), sorted by increasing modulus */
  double stiffness_ratio;          /* max |lambda| / min |lambda| */
  double mass[6];                  /* M_ii (kg, kg m^2) */
  double kp[6], kd[6];             /* gains per axis */
  double zeta[6];                  /* K_D / (2 sqrt(K_P M_ii)) */
  double root_re[6][2], root_im[6][2];  /* roots of M_ii s^2 + K_D s + K_P, slow one first */
} EigenReport;

/* 0 ok; -1 with a message (pose outside the workspace, LAPACK failure). */
int eigen_closed_loop(const SimDef *def, EigenReport *out, char *err, size_t errlen);

/* One JSON object, numbers with %.9g. 0 ok, -1 on a write error. */
int eigen_write_json(const EigenReport *r, const char *scenario, FILE *f);

#endif
