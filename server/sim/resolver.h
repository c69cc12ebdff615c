/* Redundancy resolution (paper §5.1–5.2): cable tensions for a wrench the cables must apply.
 * The paper's choice is the minimum-norm solution through the pseudo-inverse of J_t^T. */
#ifndef MMSIM_RESOLVER_H
#define MMSIM_RESOLVER_H

#include "model/model.h"

/* LAPACK workspaces, sized once by resolver_init; no allocation afterwards. */
typedef struct ResolverWork {
  double normal[MODEL_NQ * MODEL_NQ];      /* J_t^T J_t, column-major */
  double At[MODEL_NQ * MODEL_NT];          /* J_t^T, column-major, for the SVD route */
  double rhs[MODEL_NT];
  double sv[MODEL_NQ];
  double work[4096];
  int iwork[256];
  int lwork;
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

#endif
