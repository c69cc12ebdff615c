/* Minimum-norm redundancy resolution tau = -(J_t^T)^+ W (paper §5.1, Fig. 15) through LAPACK:
 * dposv on the normal equations, dgelsd (SVD) as the fallback. Column-major *_work calls so
 * nothing is allocated per call. */
#include "sim/resolver.h"

#include <lapacke.h>
#include <string.h>

int resolver_init(ResolverWork *w) {
  memset(w, 0, sizeof *w);
  double query = 0;
  lapack_int rank = 0, iw = 0;
  double A[MODEL_NQ * MODEL_NT] = {0}, b[MODEL_NT] = {0}, s[MODEL_NQ];
  if (LAPACKE_dgelsd_work(LAPACK_COL_MAJOR, MODEL_NQ, MODEL_NT, 1, A, MODEL_NQ, b, MODEL_NT, s, -1.0,
                          &rank, &query, -1, &iw) != 0)
    return -1;
  if (query > (double)(sizeof w->work / sizeof w->work[0]) || iw > (lapack_int)(sizeof w->iwork / sizeof w->iwork[0]))
    return -1;
  w->lwork = (int)(sizeof w->work / sizeof w->work[0]);
  return 0;
}

int resolver_min_norm_svd(ResolverWork *w, const double J_t[MODEL_NT * MODEL_NQ], const double W[MODEL_NQ],
                          double tau[MODEL_NT]) {
  /* J_t^T is 6x8; column-major element (r, c) = J_t[c][r] */
  for (int c = 0; c < MODEL_NT; c++)
    for (int r = 0; r < MODEL_NQ; r++) w->At[r + MODEL_NQ * c] = J_t[MODEL_NQ * c + r];
  for (int r = 0; r < MODEL_NQ; r++) w->rhs[r] = -W[r];
  w->rhs[6] = w->rhs[7] = 0;
  lapack_int rank = 0;
  lapack_int info = LAPACKE_dgelsd_work(LAPACK_COL_MAJOR, MODEL_NQ, MODEL_NT, 1, w->At, MODEL_NQ, w->rhs,
                                        MODEL_NT, w->sv, 1e-12, &rank, w->work, w->lwork, w->iwork);
  if (info != 0) return -1;
  memcpy(tau, w->rhs, sizeof(double) * MODEL_NT);
  return 0;
}

int resolver_min_norm(ResolverWork *w, const double J_t[MODEL_NT * MODEL_NQ], const double W[MODEL_NQ],
                      double tau[MODEL_NT]) {
  /* (J_t^T J_t) y = -W, tau = J_t y */
  double *N = w->normal, *y = w->rhs;
  for (int a = 0; a < MODEL_NQ; a++)
    for (int b = 0; b <= a; b++) {
      double v = 0;
      for (int c = 0; c < MODEL_NT; c++) v += J_t[MODEL_NQ * c + a] * J_t[MODEL_NQ * c + b];
      N[a + MODEL_NQ * b] = N[b + MODEL_NQ * a] = v;
    }
  for (int a = 0; a < MODEL_NQ; a++) y[a] = -W[a];
  if (LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'L', MODEL_NQ, 1, N, MODEL_NQ, y, MODEL_NQ) != 0)
    return resolver_min_norm_svd(w, J_t, W, tau) == 0 ? 1 : -1;
  for (int c = 0; c < MODEL_NT; c++) {
    double v = 0;
    for (int a = 0; a < MODEL_NQ; a++) v += J_t[MODEL_NQ * c + a] * y[a];
    tau[c] = v;
  }
  return 0;
}
