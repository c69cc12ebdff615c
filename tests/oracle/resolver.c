/* Minimum-norm redundancy resolution tau = -(J_t^T)^+ W (paper §5.1, Fig. 15) through LAPACK:
 * dposv on the normal equations, dgelsd (SVD) as the fallback. Column-major *_work calls so
 * nothing is allocated per call. */
#include "oracle/resolver.h"

#include <lapacke.h>
#include <math.h>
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

/* minimum-norm tau0 and unit null vector n of J^T (J 4x3, full column rank) from J = QR:
 * n = Q e4, tau0 = Q [R^-T b; 0] */
static int stage_qr(ResolverWork *w, const double J[MODEL_NC * 3], const double b[3], double tau0[MODEL_NC],
                    double n[MODEL_NC]) {
  double *A = w->qr, *C = w->qr_c;
  for (int r = 0; r < MODEL_NC; r++)
    for (int c = 0; c < 3; c++) A[r + MODEL_NC * c] = J[3 * r + c];
  if (LAPACKE_dgeqrf_work(LAPACK_COL_MAJOR, MODEL_NC, 3, A, MODEL_NC, w->qr_tau, w->work, w->lwork) != 0) return -1;
  /* z = R^-T b, into the first column of C; e4 into the second */
  double z[3] = {b[0], b[1], b[2]};
  if (LAPACKE_dtrtrs_work(LAPACK_COL_MAJOR, 'U', 'T', 'N', 3, 1, A, MODEL_NC, z, 3) != 0) return -1;
  C[0] = z[0]; C[1] = z[1]; C[2] = z[2]; C[3] = 0;
  C[4] = 0; C[5] = 0; C[6] = 0; C[7] = 1;
  if (LAPACKE_dormqr_work(LAPACK_COL_MAJOR, 'L', 'N', MODEL_NC, 2, 3, A, MODEL_NC, w->qr_tau, C, MODEL_NC,
                          w->work, w->lwork) != 0)
    return -1;
  for (int i = 0; i < MODEL_NC; i++) {
    tau0[i] = C[i];
    n[i] = C[MODEL_NC + i];
  }
  return 0;
}

/* largest violation of lo <= tau0 + lambda n <= hi */
static double violation(const double tau0[MODEL_NC], const double n[MODEL_NC], double lambda, double lo, double hi) {
  double v = 0;
  for (int i = 0; i < MODEL_NC; i++) {
    double t = tau0[i] + lambda * n[i];
    v = fmax(v, fmax(lo - t, t - hi));
  }
  return v;
}

int resolver_stage(ResolverWork *w, const double J[MODEL_NC * 3], const double b[3], double lo, double hi,
                   double t[MODEL_NC], double tau0[MODEL_NC], double n[MODEL_NC]) {
  if (stage_qr(w, J, b, tau0, n) != 0) return -1;
  double lmin = -INFINITY, lmax = INFINITY;
  for (int i = 0; i < MODEL_NC; i++) {
    if (fabs(n[i]) < 1e-14) {
      if (tau0[i] < lo || tau0[i] > hi) lmin = INFINITY;   /* this cable cannot be helped */
      continue;
    }
    double a = (lo - tau0[i]) / n[i], c = (hi - tau0[i]) / n[i];
    lmin = fmax(lmin, fmin(a, c));
    lmax = fmin(lmax, fmax(a, c));
  }
  int infeasible = !(lmin <= lmax);
  double lambda = 0;
  if (!infeasible) {
    lambda = fmin(fmax(0.0, lmin), lmax);
  } else {
    /* each bound's violation is a line a + s lambda; their maximum is convex and piecewise
     * linear, so its minimum lies where two of the lines cross: try every crossing */
    double a[2 * MODEL_NC], sl[2 * MODEL_NC], best = INFINITY;
    for (int i = 0; i < MODEL_NC; i++) {
      a[2 * i] = lo - tau0[i];     sl[2 * i] = -n[i];       /* lo - t_i */
      a[2 * i + 1] = tau0[i] - hi; sl[2 * i + 1] = n[i];    /* t_i - hi */
    }
    for (int p = 0; p < 2 * MODEL_NC; p++)
      for (int q = p + 1; q < 2 * MODEL_NC; q++) {
        if (fabs(sl[p] - sl[q]) < 1e-14) continue;
        double l = (a[q] - a[p]) / (sl[p] - sl[q]), v = violation(tau0, n, l, lo, hi);
        if (v < best) { best = v; lambda = l; }
      }
  }
  for (int i = 0; i < MODEL_NC; i++) {
    double v = tau0[i] + lambda * n[i];
    t[i] = infeasible ? fmin(fmax(v, lo), hi) : v;
  }
  return infeasible;
}

int resolver_feasible(ResolverWork *w, const double J_t[MODEL_NT * MODEL_NQ], const double W[MODEL_NQ],
                      const double tau_min[2], const double tau_max[2], double tau[MODEL_NT]) {
  double Jm[MODEL_NC * 3], JM[MODEL_NC * 3], b[3], tau0[MODEL_NC], n[MODEL_NC];
  for (int i = 0; i < MODEL_NC; i++)
    for (int k = 0; k < 3; k++) {
      JM[3 * i + k] = J_t[MODEL_NQ * i + k];
      Jm[3 * i + k] = J_t[MODEL_NQ * (MODEL_NC + i) + 3 + k];
    }
  /* micro: -J_m^T tau_a = W_m */
  for (int k = 0; k < 3; k++) b[k] = -W[3 + k];
  int rm = resolver_stage(w, Jm, b, tau_min[1], tau_max[1], tau + MODEL_NC, tau0, n);
  if (rm < 0) return -1;
  /* macro: -J_M^T tau_A + J_Mm^T tau_a = W_M, with -J_Mm = the lower-left block of J_t */
  for (int k = 0; k < 3; k++) {
    double v = -W[k];
    for (int i = 0; i < MODEL_NC; i++) v -= J_t[MODEL_NQ * (MODEL_NC + i) + k] * tau[MODEL_NC + i];
    b[k] = v;
  }
  int rM = resolver_stage(w, JM, b, tau_min[0], tau_max[0], tau, tau0, n);
  if (rM < 0) return -1;
  return (rM ? 1 : 0) | (rm ? 2 : 0);
}
