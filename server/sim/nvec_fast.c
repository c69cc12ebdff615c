/* Serial N_Vector kernels (nvec_fast.h). */
#include "sim/nvec_fast.h"

#include <math.h>

#define LEN(v) NV_LENGTH_S(v)
#define DAT(v) NV_DATA_S(v)
#define BLOCK 64   /* elements a pass: loops of a fixed length vectorise at -O2 (GCC's very-cheap model) */

/* z[i] = c x[i] + s y[i] (s = 0: no y), x, y, z of distinct vectors, block by block */
static void axpby_blocks(double c, const double *restrict x, double s, const double *restrict y, double *restrict z,
                         sunindextype n) {
  sunindextype i = 0;
  if (y)
    for (; i + BLOCK <= n; i += BLOCK)
      for (int j = 0; j < BLOCK; j++) z[i + j] = c * x[i + j] + s * y[i + j];
  else
    for (; i + BLOCK <= n; i += BLOCK)
      for (int j = 0; j < BLOCK; j++) z[i + j] = c * x[i + j];
  for (; i < n; i++) z[i] = y ? c * x[i] + s * y[i] : c * x[i];
}

/* y[i] += a x[i], x and y of distinct vectors, block by block */
static void axpy_blocks(double a, const double *restrict x, double *restrict y, sunindextype n) {
  sunindextype i = 0;
  for (; i + BLOCK <= n; i += BLOCK)
    for (int j = 0; j < BLOCK; j++) y[i + j] += a * x[i + j];
  for (; i < n; i++) y[i] += a * x[i];
}

/* y <- a x + y, as SUNDIALS' Vaxpy (a = +-1 an add or subtract: the same value) */
static void axpy(double a, N_Vector x, N_Vector y) {
  sunindextype n = LEN(x);
  const double *xd = DAT(x);
  double *yd = DAT(y);
  if (a == 1.0)
    for (sunindextype i = 0; i < n; i++) yd[i] += xd[i];
  else if (a == -1.0)
    for (sunindextype i = 0; i < n; i++) yd[i] -= xd[i];
  else if (xd != yd)
    axpy_blocks(a, xd, yd, n);
  else
    for (sunindextype i = 0; i < n; i++) yd[i] += a * xd[i];
}

/* z = a x + b y with SUNDIALS' special cases (N_VLinearSum_Serial), which round differently */
static void linear_sum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  if (b == 1.0 && z == y) {
    axpy(a, x, y);
    return;
  }
  if (a == 1.0 && z == x) {
    axpy(b, y, x);
    return;
  }
  sunindextype n = LEN(x);
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  if (a == 1.0 && b == 1.0) {
    for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i];
  } else if ((a == 1.0 && b == -1.0) || (a == -1.0 && b == 1.0)) {
    const double *p = a == 1.0 ? xd : yd, *m = a == 1.0 ? yd : xd;
    for (sunindextype i = 0; i < n; i++) zd[i] = p[i] - m[i];
  } else if (a == 1.0 || b == 1.0) {   /* c v1 + v2 */
    double c = a == 1.0 ? b : a;
    const double *v1 = a == 1.0 ? yd : xd, *v2 = a == 1.0 ? xd : yd;
    for (sunindextype i = 0; i < n; i++) zd[i] = c * v1[i] + v2[i];
  } else if (a == -1.0 || b == -1.0) {   /* c v1 - v2 */
    double c = a == -1.0 ? b : a;
    const double *v1 = a == -1.0 ? yd : xd, *v2 = a == -1.0 ? xd : yd;
    for (sunindextype i = 0; i < n; i++) zd[i] = c * v1[i] - v2[i];
  } else if (a == b) {
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
  } else if (zd != xd && zd != yd) {
    axpby_blocks(a, xd, b, yd, zd, n);
  } else {
    for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
  }
}

static void vconst(double c, N_Vector z) {
  double *zd = DAT(z);
  for (sunindextype i = 0; i < LEN(z); i++) zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < LEN(x); i++) zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z) {
  const double *xd = DAT(x), *yd = DAT(y);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < LEN(x); i++) zd[i] = xd[i] / yd[i];
}

/* z = c x (SUNDIALS' copy for c = 1 and negation for c = -1 are the same values) */
static void scale(double c, N_Vector x, N_Vector z) {
  const double *xd = DAT(x);
  double *zd = DAT(z);
  if (xd != zd) {
    axpby_blocks(c, xd, 0.0, NULL, zd, LEN(x));
    return;
  }
  for (sunindextype i = 0; i < LEN(x); i++) zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z) {
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < LEN(x); i++) zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z) {
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < LEN(x); i++) zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, double b, N_Vector z) {
  const double *xd = DAT(x);
  double *zd = DAT(z);
  for (sunindextype i = 0; i < LEN(x); i++) zd[i] = xd[i] + b;
}

static double dot(N_Vector x, N_Vector y) {
  const double *xd = DAT(x), *yd = DAT(y);
  double s = 0.0;
  for (sunindextype i = 0; i < LEN(x); i++) s += xd[i] * yd[i];
  return s;
}

static double max_norm(N_Vector x) {
  const double *xd = DAT(x);
  double m = 0.0;
  for (sunindextype i = 0; i < LEN(x); i++)
    if (fabs(xd[i]) > m) m = fabs(xd[i]);
  return m;
}

static double wsqr_sum(N_Vector x, N_Vector w) {
  const double *xd = DAT(x), *wd = DAT(w);
  double s = 0.0;
  for (sunindextype i = 0; i < LEN(x); i++) {
    double p = xd[i] * wd[i];
    s += p * p;
  }
  return s;
}

static double wsqr_sum_mask(N_Vector x, N_Vector w, N_Vector id) {
  const double *xd = DAT(x), *wd = DAT(w), *md = DAT(id);
  double s = 0.0;
  for (sunindextype i = 0; i < LEN(x); i++)
    if (md[i] > 0.0) {
      double p = xd[i] * wd[i];
      s += p * p;
    }
  return s;
}

static double wrms(N_Vector x, N_Vector w) { return sqrt(wsqr_sum(x, w) / (double)LEN(x)); }

static double wrms_mask(N_Vector x, N_Vector w, N_Vector id) { return sqrt(wsqr_sum_mask(x, w, id) / (double)LEN(x)); }

/* acc = x_k c_k + acc as the fallback sums it; x_k NULL: the sum so far */
static inline void combine_one(const double *xk, double ck, double *acc, int m) {
  if (!xk)
    for (int j = 0; j < m; j++) acc[j] = acc[j] * ck + acc[j];
  else if (m == BLOCK)
    for (int j = 0; j < BLOCK; j++) acc[j] = xk[j] * ck + acc[j];
  else
    for (int j = 0; j < m; j++) acc[j] = xk[j] * ck + acc[j];
}

/* acc[0..m) = c_0 x_0 + c_1 x_1 + ... as the fallback sums it (x_k NULL: the sum so far), four
 * or two terms a pass while they are vectors: each element x_k c_k first, then x_{k+1} c_{k+1}, ... */
static void combine(int nvec, const double *c, const double *const *x, double *acc, int m) {
  for (int j = 0; j < m; j++) acc[j] = c[0] * x[0][j];
  int k = 1;
  for (; k + 3 < nvec && x[k] && x[k + 1] && x[k + 2] && x[k + 3]; k += 4) {
    const double *xa = x[k], *xb = x[k + 1], *xc = x[k + 2], *xd = x[k + 3];
    double ca = c[k], cb = c[k + 1], cc = c[k + 2], cd = c[k + 3];
    if (m == BLOCK)
      for (int j = 0; j < BLOCK; j++) acc[j] = xd[j] * cd + (xc[j] * cc + (xb[j] * cb + (xa[j] * ca + acc[j])));
    else
      for (int j = 0; j < m; j++) acc[j] = xd[j] * cd + (xc[j] * cc + (xb[j] * cb + (xa[j] * ca + acc[j])));
  }
  for (; k + 1 < nvec; k += 2) {
    const double *xa = x[k], *xb = x[k + 1];
    double ca = c[k], cb = c[k + 1];
    if (!xa || !xb) {
      combine_one(xa, ca, acc, m);
      combine_one(xb, cb, acc, m);
    } else if (m == BLOCK) {
      for (int j = 0; j < BLOCK; j++) acc[j] = xb[j] * cb + (xa[j] * ca + acc[j]);
    } else {
      for (int j = 0; j < m; j++) acc[j] = xb[j] * cb + (xa[j] * ca + acc[j]);
    }
  }
  for (; k < nvec; k++) combine_one(x[k], c[k], acc, m);
}

/* z = sum c_i X_i as SUNDIALS' fallback: z = c_0 X_0, then z = c_i X_i + z for i = 1.. (an X_i
 * that is z reads the sum so far), a block of elements at a time */
static int linear_combination(int nvec, double *c, N_Vector *X, N_Vector z) {
  if (nvec < 1) return -1;
  if (nvec > 8) {   /* rare: the fallback itself */
    scale(c[0], X[0], z);
    for (int k = 1; k < nvec; k++) linear_sum(c[k], X[k], 1.0, z, z);
    return 0;
  }
  sunindextype n = LEN(z);
  double *zd = DAT(z), acc[BLOCK];
  const double *x[8];
  for (sunindextype i = 0; i < n; i += BLOCK) {
    int m = n - i < BLOCK ? (int)(n - i) : BLOCK;
    for (int k = 0; k < nvec; k++) x[k] = k > 0 && X[k] == z ? NULL : DAT(X[k]) + i;
    combine(nvec, c, x, acc, m);
    for (int j = 0; j < m; j++) zd[i + j] = acc[j];
  }
  return 0;
}

void nvf_use(N_Vector v) {
  N_Vector_Ops o = v->ops;
  o->nvlinearsum = linear_sum;
  o->nvconst = vconst;
  o->nvprod = prod;
  o->nvdiv = vdiv;
  o->nvscale = scale;
  o->nvabs = vabs;
  o->nvinv = inv;
  o->nvaddconst = add_const;
  o->nvdotprod = dot;
  o->nvdotprodlocal = dot;
  o->nvmaxnorm = max_norm;
  o->nvmaxnormlocal = max_norm;
  o->nvwrmsnorm = wrms;
  o->nvwrmsnormmask = wrms_mask;
  o->nvwsqrsumlocal = wsqr_sum;
  o->nvwsqrsummasklocal = wsqr_sum_mask;
  o->nvlinearcombination = linear_combination;
}
