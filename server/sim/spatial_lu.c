/* IDA's dense linear solver for the rigid and catenary closed loop (spatial_sim_impl.h,
 * ssim_dense_solver): SUNDIALS' own SUNLinSol_Dense, step for step, built with this project's
 * flags. Debian's libsundials_ida is compiled without optimization, so its LU factorization and
 * triangular solves took 12 % of a LAR run (callgrind, issue 20); this file does the same
 * operations in the same order (denseGETRF: column k's first largest |a_ik| as the pivot, the
 * row swap across every column, the multipliers a_ik * (1 / a_kk), the column updates skipping
 * a zero a_kj; denseGETRS: the pivots in order, then L, then U), so every result is the same
 * number. Also the small row-major solve of the consistent accelerations (ssim_lu_solve). */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct DenseLU {
  sunindextype n;
  sunindextype *pivot;
  sunindextype last_flag;
} DenseLU;

#define LU(S) ((DenseLU *)(S)->content)

static SUNLinearSolver_Type lu_type(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_DIRECT;
}

static SUNLinearSolver_ID lu_id(SUNLinearSolver S) {
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}

static int lu_initialize(SUNLinearSolver S) {
  LU(S)->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

/* A = P L U in place (column-major columns a[j]); 0, or k + 1 at a zero pivot in column k */
static sunindextype lu_factor(realtype **a, sunindextype n, sunindextype *p) {
  for (sunindextype k = 0; k < n; k++) {
    realtype *col_k = a[k];
    sunindextype l = k;
    for (sunindextype i = k + 1; i < n; i++)
      if (fabs(col_k[i]) > fabs(col_k[l])) l = i;
    p[k] = l;
    if (col_k[l] == 0) return k + 1;
    if (l != k)
      for (sunindextype i = 0; i < n; i++) {
        realtype t = a[i][l];
        a[i][l] = a[i][k];
        a[i][k] = t;
      }
    realtype mult = 1.0 / col_k[k];
    for (sunindextype i = k + 1; i < n; i++) col_k[i] *= mult;
    for (sunindextype j = k + 1; j < n; j++) {
      realtype *restrict col_j = a[j], a_kj = col_j[k];
      if (a_kj != 0)
        for (sunindextype i = k + 1; i < n; i++) col_j[i] -= a_kj * col_k[i];
    }
  }
  return 0;
}

/* b = A^-1 b with the factors of lu_factor (b apart from A: b_k stays while column k updates
 * the others, so it is read once). Four columns k .. k + 3 update the rest in one pass (then two,
 * then one), each element by k first, then k + 1, ...: the same operations in the same order as
 * one column at a time, with b read and written a quarter as often. */
static void lu_solve(realtype **a, sunindextype n, const sunindextype *p, realtype *restrict b) {
  for (sunindextype k = 0; k < n; k++) {
    sunindextype pk = p[k];
    if (pk != k) {
      realtype t = b[k];
      b[k] = b[pk];
      b[pk] = t;
    }
  }
  sunindextype k = 0;
  for (; k + 4 < n; k += 4) {   /* L: columns k .. k + 3, their own rows first */
    const realtype *restrict c0 = a[k], *restrict c1 = a[k + 1], *restrict c2 = a[k + 2], *restrict c3 = a[k + 3];
    realtype b0 = b[k];
    b[k + 1] -= c0[k + 1] * b0;
    realtype b1 = b[k + 1];
    b[k + 2] = (b[k + 2] - c0[k + 2] * b0) - c1[k + 2] * b1;
    realtype b2 = b[k + 2];
    b[k + 3] = ((b[k + 3] - c0[k + 3] * b0) - c1[k + 3] * b1) - c2[k + 3] * b2;
    realtype b3 = b[k + 3];
    for (sunindextype i = k + 4; i < n; i++) b[i] = (((b[i] - c0[i] * b0) - c1[i] * b1) - c2[i] * b2) - c3[i] * b3;
  }
  for (; k + 2 < n; k += 2) {
    const realtype *restrict c0 = a[k], *restrict c1 = a[k + 1];
    realtype b0 = b[k];
    b[k + 1] -= c0[k + 1] * b0;
    realtype b1 = b[k + 1];
    for (sunindextype i = k + 2; i < n; i++) b[i] = (b[i] - c0[i] * b0) - c1[i] * b1;
  }
  for (; k < n - 1; k++) {
    const realtype *restrict col_k = a[k];
    realtype bk = b[k];
    for (sunindextype i = k + 1; i < n; i++) b[i] -= col_k[i] * bk;
  }
  k = n - 1;
  for (; k > 3; k -= 4) {   /* U: columns k .. k - 3, their own rows first */
    const realtype *restrict c0 = a[k], *restrict c1 = a[k - 1], *restrict c2 = a[k - 2], *restrict c3 = a[k - 3];
    realtype b0 = b[k] / c0[k];
    b[k] = b0;
    b[k - 1] -= c0[k - 1] * b0;
    realtype b1 = b[k - 1] / c1[k - 1];
    b[k - 1] = b1;
    b[k - 2] = (b[k - 2] - c0[k - 2] * b0) - c1[k - 2] * b1;
    realtype b2 = b[k - 2] / c2[k - 2];
    b[k - 2] = b2;
    b[k - 3] = ((b[k - 3] - c0[k - 3] * b0) - c1[k - 3] * b1) - c2[k - 3] * b2;
    realtype b3 = b[k - 3] / c3[k - 3];
    b[k - 3] = b3;
    for (sunindextype i = 0; i < k - 3; i++) b[i] = (((b[i] - c0[i] * b0) - c1[i] * b1) - c2[i] * b2) - c3[i] * b3;
  }
  for (; k > 1; k -= 2) {
    const realtype *restrict c0 = a[k], *restrict c1 = a[k - 1];
    realtype b0 = b[k] / c0[k];
    b[k] = b0;
    b[k - 1] -= c0[k - 1] * b0;
    realtype b1 = b[k - 1] / c1[k - 1];
    b[k - 1] = b1;
    for (sunindextype i = 0; i < k - 1; i++) b[i] = (b[i] - c0[i] * b0) - c1[i] * b1;
  }
  for (; k > 0; k--) {
    const realtype *restrict col_k = a[k];
    realtype bk = b[k] / col_k[k];
    b[k] = bk;
    for (sunindextype i = 0; i < k; i++) b[i] -= col_k[i] * bk;
  }
  b[0] /= a[0][0];
}

static int lu_setup(SUNLinearSolver S, SUNMatrix A) {
  DenseLU *c = LU(S);
  c->last_flag = lu_factor(SUNDenseMatrix_Cols(A), c->n, c->pivot);
  return c->last_flag > 0 ? SUNLS_LUFACT_FAIL : SUNLS_SUCCESS;
}

static int lu_solve_op(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype tol) {
  (void)tol;
  DenseLU *c = LU(S);
  realtype *xd = N_VGetArrayPointer(x);
  memcpy(xd, N_VGetArrayPointer(b), sizeof(realtype) * (size_t)c->n);
  lu_solve(SUNDenseMatrix_Cols(A), c->n, c->pivot, xd);
  c->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

static sunindextype lu_last_flag(SUNLinearSolver S) { return LU(S)->last_flag; }

static int lu_space(SUNLinearSolver S, long *lenrw, long *leniw) {
  *lenrw = 0;
  *leniw = 2 + (long)LU(S)->n;
  return SUNLS_SUCCESS;
}

static int lu_free(SUNLinearSolver S) {
  if (!S) return SUNLS_SUCCESS;
  if (S->content) {
    free(LU(S)->pivot);
    free(S->content);
    S->content = NULL;
  }
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver ssim_dense_solver(N_Vector y, SUNMatrix A, SUNContext ctx) {
  sunindextype n = SUNDenseMatrix_Rows(A);
  if (n != SUNDenseMatrix_Columns(A) || n != N_VGetLength(y)) return NULL;
  SUNLinearSolver S = SUNLinSolNewEmpty(ctx);
  if (!S) return NULL;
  S->ops->gettype = lu_type;
  S->ops->getid = lu_id;
  S->ops->initialize = lu_initialize;
  S->ops->setup = lu_setup;
  S->ops->solve = lu_solve_op;
  S->ops->lastflag = lu_last_flag;
  S->ops->space = lu_space;
  S->ops->free = lu_free;
  DenseLU *c = calloc(1, sizeof *c);
  if (c) c->pivot = calloc((size_t)n, sizeof *c->pivot);
  S->content = c;
  if (!c || !c->pivot) {
    lu_free(S);
    return NULL;
  }
  c->n = n;
  return S;
}

/* b = A^-1 b by partial pivoting (A n x n row-major, overwritten); -1 if singular. Not LAPACK's
 * dgesv: after each call the threaded OpenBLAS keeps a second thread spinning for a while. */
int ssim_lu_solve(double *A, int n, double *b) {
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > fabs(A[p * n + k])) p = i;
    if (!(A[p * n + k] != 0)) return -1;
    if (p != k) {
      for (int c = 0; c < n; c++) {
        double t = A[k * n + c];
        A[k * n + c] = A[p * n + c];
        A[p * n + c] = t;
      }
      double t = b[k];
      b[k] = b[p];
      b[p] = t;
    }
    for (int i = k + 1; i < n; i++) {
      double f = A[i * n + k] / A[k * n + k];
      for (int c = k + 1; c < n; c++) A[i * n + c] -= f * A[k * n + c];
      b[i] -= f * b[k];
    }
  }
  for (int i = n - 1; i >= 0; i--) {
    double v = b[i];
    for (int c = i + 1; c < n; c++) v -= A[i * n + c] * b[c];
    b[i] = v / A[i * n + i];
  }
  return 0;
}
