/* The paper's planar redundancy resolution (§5.1–5.2) on the closed forms' J_t: cable tensions
 * for a wrench the cables must apply. The paper's choice is the minimum-norm solution through the
 * pseudo-inverse of J_t^T. The tests' oracle (compiled into the test binaries only): the product
 * resolves on the generic model (sim/spatial_ctrl.h, sim/tension_lp.h, sim/inverse.h). */
#ifndef MMSIM_RESOLVER_H
#define MMSIM_RESOLVER_H

#include "oracle/planar.h"

/* LAPACK workspaces, sized once by resolver_init; no allocation afterwards. */
typedef struct ResolverWork {
  double normal[MODEL_NQ * MODEL_NQ];      /* J_t^T J_t, column-major */
  double At[MODEL_NQ * MODEL_NT];          /* J_t^T, column-major, for the SVD route */
  double rhs[MODEL_NT];
  double sv[MODEL_NQ];
  double work[4096];
  int iwork[256];
  int lwork;
  double qr[MODEL_NC * 3];                 /* one stage's J (4x3), column-major, for QR */
  double qr_tau[3];
  double qr_c[MODEL_NC * 2];
} ResolverWork;

/* Size the workspaces. 0 ok, -1 if LAPACK asks for more than the fixed buffers hold. */
int resolver_init(ResolverWork *w);

/* tau = -(J_t^T)^+ W: the minimum-norm tensions whose wrench on the platforms, -J_t^T tau,
 * equals W (6: macro then micro). J_t is row-major 8x6 (model_total_jacobian). Cholesky on the
 * normal equations of the full-row-rank J_t^T; when that fails (a singular pose), the SVD
 * driver dgelsd. Returns 0, or 1 if the SVD route was taken, -1 if LAPACK failed. */
int resolver_min_norm(ResolverWork *w, const double J_t[MODEL_NT * MODEL_NQ], const double W[MODEL_NQ],
                      double tau[MODEL_NT]);

/* The same through the SVD driver only (for tests and singular poses). 0 ok, -1 on failure. */
int resolver_min_norm_svd(ResolverWork *w, const double J_t[MODEL_NT * MODEL_NQ], const double W[MODEL_NQ],
                          double tau[MODEL_NT]);

/* Tension-feasible resolution (cables only pull). Stage by stage, micro first: the tensions
 * producing a stage wrench lie on the line tau = tau0 + lambda n (tau0 minimum-norm, n the null
 * space of the stage's J^T, both from a LAPACK Householder QR of J). Bounds tau_min <= tau <=
 * tau_max cut an interval of lambda; the lambda of least norm in it is lambda = 0 clamped to the
 * interval (tau0 is orthogonal to n). The macro stage then carries its wrench plus the micro
 * cables' reaction through J_Mm. When the interval is empty, lambda minimizes the largest bound
 * violation and tau is clipped to the bounds. W as for resolver_min_norm; tau_min, tau_max
 * per stage. Returns a bit mask: 1 macro infeasible, 2 micro infeasible; -1 if LAPACK failed. */
int resolver_feasible(ResolverWork *w, const double J_t[MODEL_NT * MODEL_NQ], const double W[MODEL_NQ],
                      const double tau_min[2], const double tau_max[2], double tau[MODEL_NT]);

/* One stage: tensions t (4) with J^T t = b, J 4x3 row-major, lo <= t <= hi. 0 feasible,
 * 1 infeasible (best bounded), -1 LAPACK failure. Also gives tau0 and the unit null vector. */
int resolver_stage(ResolverWork *w, const double J[MODEL_NC * 3], const double b[3], double lo, double hi,
                   double t[MODEL_NC], double tau0[MODEL_NC], double n[MODEL_NC]);

#endif
