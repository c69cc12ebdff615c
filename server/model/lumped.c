/* MoorDyn's lumped-mass line (lumped.h). */
#include "model/lumped.h"
#include "model/rk_stab.h"

#include <complex.h>
#include <math.h>
#include <string.h>

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

void lumped_line(const Robot *r, int i, LumpedLine *ln) {
  const RobotCable *c = &r->cable[i];
  memset(ln, 0, sizeof *ln);
  ln->n = c->segments;
  ln->EA = c->EA;
  ln->rho = c->rho;
  ln->zeta = c->damping_ratio;
  ln->dia = c->diameter;
  ln->cdn = c->cd[0];
  ln->cdt = c->cd[1];
  ln->rho_air = r->air_density;
  memcpy(ln->g, r->gravity, sizeof ln->g);
}

/* MoorDyn's unstretched-length update, for a force-controlled winch (issue 22) */
void lumped_winch(const LumpedLine *ln, const double r0[3], const double r1[3], const double v0[3],
                  const double v1[3], double tau, double *l0, double *l0d) {
  double d[3] = {r1[0] - r0[0], r1[1] - r0[1], r1[2] - r0[2]}, dv[3] = {0, 0, 0};
  double l1 = sqrt(dot3(d, d)), k = ln->EA / (ln->EA + (tau > 0 ? tau : 0.0));
  if (v0 && v1)
    for (int a = 0; a < 3; a++) dv[a] = v1[a] - v0[a];
  *l0 = l1 * k;
  if (l0d) *l0d = l1 > 0 ? k * dot3(d, dv) / l1 : 0.0;
}

double lumped_node_mass(const LumpedLine *ln, double l0, int k) {
  return (k == 0 || k == ln->n) ? 0.5 * ln->rho * l0 : ln->rho * l0;
}

/* segment a -> b: its length *l, unit q and tension (tension only; NaN stays NaN), va/vb NULL
 * for nodes at rest (Line.cpp's getStateDeriv) */
static inline double seg_tension(const LumpedLine *ln, const double *ra, const double *rb, const double *va, const double *vb,
                          double l0, double l0d, double BA, double q[3], double *l) {
  double d[3], ld = 0.0;
  for (int a = 0; a < 3; a++) d[a] = rb[a] - ra[a];
  *l = sqrt(dot3(d, d));
  for (int a = 0; a < 3; a++) q[a] = *l > 0 ? d[a] / *l : 0.0;
  if (va)
    for (int a = 0; a < 3; a++) ld += q[a] * (vb[a] - va[a]);
  double e = *l / l0 - 1.0, ed = ld / l0 - *l * l0d / (l0 * l0);
  double t = *l > l0 ? ln->EA * e + BA * ed : 0.0;
  if (!(t > 0)) t = t != t ? t : 0.0;   /* never pushes; NaN stays NaN */
  return t;
}

/* f += Morison's drag on a node of tangent tg and length ell in the wind U (NULL: still air) at
 * velocity v (NULL: at rest) */
static inline void node_drag(const LumpedLine *ln, const double tg[3], double ell, const double *U, const double *v, double f[3]) {
  double u[3], un[3];
  for (int a = 0; a < 3; a++) u[a] = (U ? U[a] : 0.0) - (v ? v[a] : 0.0);
  double ut = dot3(u, tg);
  for (int a = 0; a < 3; a++) un[a] = u[a] - ut * tg[a];
  double cn = 0.5 * ln->rho_air * ln->dia * ell * ln->cdn * sqrt(dot3(un, un));
  double ct = 0.5 * ln->rho_air * M_PI * ln->dia * ell * ln->cdt * fabs(ut);
  for (int a = 0; a < 3; a++) f[a] += cn * un[a] + ct * ut * tg[a];
}

static double damping_BA(const LumpedLine *ln, double l0) { return ln->zeta * l0 * sqrt(ln->EA * ln->rho); }

static int has_drag(const LumpedLine *ln, const double (*v)[3], const double (*U)[3]) { return ln->dia > 0 && (U || v); }

void lumped_forces_range(const LumpedLine *ln, const double (*r)[3], const double (*v)[3], const double (*U)[3],
                         double l0, double l0d, int k0, int k1, double (*f)[3], double *T) {
  int n = ln->n, s0 = k0 > 0 ? k0 - 1 : 0, s1 = k1 < n ? k1 : n - 1;
  double q[LUMPED_MAX_SEG][3], l[LUMPED_MAX_SEG];
  double BA = damping_BA(ln, l0);
  for (int k = k0; k <= k1; k++) {
    double m = lumped_node_mass(ln, l0, k);
    for (int a = 0; a < 3; a++) f[k][a] = m * ln->g[a];
  }
  for (int k = s0; k <= s1; k++) {
    double t = seg_tension(ln, r[k], r[k + 1], v ? v[k] : NULL, v ? v[k + 1] : NULL, l0, l0d, BA, q[k], &l[k]);
    for (int a = 0; a < 3; a++) {
      if (k >= k0) f[k][a] += t * q[k][a];
      if (k + 1 <= k1) f[k + 1][a] -= t * q[k][a];
    }
    if (T) T[k] = t;
  }
  if (!has_drag(ln, v, U)) return;
  for (int k = k0; k <= k1; k++) {
    double tg[3], ell;
    if (k == 0 || k == n) {
      memcpy(tg, q[k == 0 ? 0 : n - 1], sizeof tg);
      ell = 0.5 * l[k == 0 ? 0 : n - 1];
    } else {
      double d[3] = {r[k + 1][0] - r[k - 1][0], r[k + 1][1] - r[k - 1][1], r[k + 1][2] - r[k - 1][2]};
      double dn = sqrt(dot3(d, d));
      for (int a = 0; a < 3; a++) tg[a] = dn > 0 ? d[a] / dn : 0.0;
      ell = 0.5 * (l[k - 1] + l[k]);
    }
    node_drag(ln, tg, ell, U ? U[k] : NULL, v ? v[k] : NULL, f[k]);
  }
}

void lumped_forces_l0(const LumpedLine *ln, const double (*r)[3], const double (*v)[3],
                      const double (*U)[3], double l0, double l0d, double (*f)[3], double *T) {
  lumped_forces_range(ln, r, v, U, l0, l0d, 0, ln->n, f, T);
}

double lumped_ends(const LumpedLine *ln, const double (*r)[3], const double (*v)[3], const double (*U)[3],
                   double tau, double FA[3], double FB[3], double *TA, double *TB) {
  int n = ln->n;
  double l0, l0d, qA[3], qB[3], lA, lB;
  lumped_winch(ln, r[0], r[1], v ? v[0] : NULL, v ? v[1] : NULL, tau, &l0, &l0d);
  double BA = damping_BA(ln, l0), mA = lumped_node_mass(ln, l0, 0), mB = lumped_node_mass(ln, l0, n);
  *TA = seg_tension(ln, r[0], r[1], v ? v[0] : NULL, v ? v[1] : NULL, l0, l0d, BA, qA, &lA);
  *TB = seg_tension(ln, r[n - 1], r[n], v ? v[n - 1] : NULL, v ? v[n] : NULL, l0, l0d, BA, qB, &lB);
  for (int a = 0; a < 3; a++) {
    FA[a] = mA * ln->g[a];
    FB[a] = mB * ln->g[a];
    FA[a] += *TA * qA[a];
    FB[a] -= *TB * qB[a];
  }
  if (has_drag(ln, v, U)) {
    node_drag(ln, qA, 0.5 * lA, U ? U[0] : NULL, v ? v[0] : NULL, FA);
    node_drag(ln, qB, 0.5 * lB, U ? U[1] : NULL, v ? v[n] : NULL, FB);
  }
  return l0;
}

double lumped_forces(const LumpedLine *ln, const double (*r)[3], const double (*v)[3],
                     const double (*U)[3], double tau, double (*f)[3], double *T, double *l0d) {
  double l0, ld;
  lumped_winch(ln, r[0], r[1], v ? v[0] : NULL, v ? v[1] : NULL, tau, &l0, &ld);
  lumped_forces_l0(ln, r, v, U, l0, ld, f, T);
  if (l0d) *l0d = ld;
  return l0;
}

/* 3x3 inverse (row-major) by the adjugate; -1 when singular */
static int inv3(const double *m, double *o) {
  o[0] = m[4] * m[8] - m[5] * m[7];
  o[1] = m[2] * m[7] - m[1] * m[8];
  o[2] = m[1] * m[5] - m[2] * m[4];
  o[3] = m[5] * m[6] - m[3] * m[8];
  o[4] = m[0] * m[8] - m[2] * m[6];
  o[5] = m[2] * m[3] - m[0] * m[5];
  o[6] = m[3] * m[7] - m[4] * m[6];
  o[7] = m[1] * m[6] - m[0] * m[7];
  o[8] = m[0] * m[4] - m[1] * m[3];
  double det = m[0] * o[0] + m[1] * o[3] + m[2] * o[6];
  if (!(fabs(det) > 0) || !isfinite(det)) return -1;
  for (int k = 0; k < 9; k++) o[k] /= det;
  return 0;
}

static void mul33(const double *a, const double *b, double *o) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) o[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

static void mulv3(const double *a, const double *x, double *o) {
  for (int i = 0; i < 3; i++) o[i] = a[3 * i] * x[0] + a[3 * i + 1] * x[1] + a[3 * i + 2] * x[2];
}

/* the block-tridiagonal system of the relaxation: rows/blocks 1..m (m = N - 1 interior nodes) */
typedef struct Tri {
  double L[LUMPED_MAX_SEG][9], D[LUMPED_MAX_SEG][9], U[LUMPED_MAX_SEG][9];
  double Mi[LUMPED_MAX_SEG][9], C[LUMPED_MAX_SEG][9];   /* the factors */
} Tri;

static int tri_factor(Tri *t, int m) {
  for (int j = 1; j <= m; j++) {
    double M[9];
    memcpy(M, t->D[j], sizeof M);
    if (j > 1) {
      double LC[9];
      mul33(t->L[j], t->C[j - 1], LC);
      for (int k = 0; k < 9; k++) M[k] -= LC[k];
    }
    if (inv3(M, t->Mi[j])) return -1;
    if (j < m) mul33(t->Mi[j], t->U[j], t->C[j]);
  }
  return 0;
}

static void tri_solve(const Tri *t, int m, double (*b)[3]) {
  for (int j = 1; j <= m; j++) {
    double y[3];
    if (j > 1) {
      double Lx[3];
      mulv3(t->L[j], b[j - 1], Lx);
      for (int a = 0; a < 3; a++) b[j][a] -= Lx[a];
    }
    mulv3(t->Mi[j], b[j], y);
    memcpy(b[j], y, sizeof y);
  }
  for (int j = m - 1; j >= 1; j--) {
    double Cx[3];
    mulv3(t->C[j], b[j + 1], Cx);
    for (int a = 0; a < 3; a++) b[j][a] -= Cx[a];
  }
}

static double fmax_interior(int n, const double (*f)[3]) {
  double m = 0.0;
  for (int k = 1; k < n; k++)
    for (int a = 0; a < 3; a++) m = fmax(m, fabs(f[k][a]));
  return m;
}

/* Newton's method for MoorDyn's static solve (its dynamic relaxation replaced, issue 22) */
int lumped_relax(const LumpedLine *ln, double (*r)[3], const double (*U)[3], double tau, double ftol,
                 int *iters) {
  int n = ln->n, m = n - 1;
  double f[LUMPED_MAX_SEG + 1][3], fp[LUMPED_MAX_SEG + 1][3], fm[LUMPED_MAX_SEG + 1][3], rt[LUMPED_MAX_SEG + 1][3];
  double dx[LUMPED_MAX_SEG + 1][3], z[LUMPED_MAX_SEG + 1][3];
  Tri t;
  double chord[3] = {r[n][0] - r[0][0], r[n][1] - r[0][1], r[n][2] - r[0][2]};
  double h = 1e-6 * fmax(sqrt(dot3(chord, chord)), 1e-3);
  if (iters) *iters = 0;
  if (n < LUMPED_MIN_SEG || n > LUMPED_MAX_SEG || !(tau > 0)) return -1;
  double l0 = lumped_forces(ln, (const double (*)[3])r, NULL, U, tau, f, NULL, NULL);
  for (int it = 0; it < 60; it++) {
    double nf = fmax_interior(n, (const double (*)[3])f);
    if (!isfinite(nf)) return -1;
    if (nf <= ftol) return 0;
    if (iters) *iters = it + 1;
    /* the blocks at fixed l0, 3 colours x 3 axes */
    for (int c = 0; c < 3; c++)   /* central: the small transverse stiffness beside EA / l0 */
      for (int a = 0; a < 3; a++) {
        memcpy(rt, r, sizeof(double) * 3 * (size_t)(n + 1));
        for (int i = 1 + c; i < n; i += 3) rt[i][a] += h;
        lumped_forces_l0(ln, (const double (*)[3])rt, NULL, U, l0, 0.0, fp, NULL);
        for (int i = 1 + c; i < n; i += 3) rt[i][a] -= 2 * h;
        lumped_forces_l0(ln, (const double (*)[3])rt, NULL, U, l0, 0.0, fm, NULL);
        for (int j = 1; j < n; j++)
          for (int i = j - 1; i <= j + 1; i++) {
            if (i < 1 || i > m || (i - 1) % 3 != c) continue;
            double *B = i == j ? t.D[j] : i < j ? t.L[j] : t.U[j];
            for (int b = 0; b < 3; b++) B[3 * b + a] = (fp[j][b] - fm[j][b]) / (2 * h);
          }
      }
    if (tri_factor(&t, m)) return -1;
    /* the winch's l0 through node 1: J = T + u w^T, u = dF/dl0, w = dl0/dr_1 */
    double hl = 1e-6 * l0, wv[3], d1[3] = {r[1][0] - r[0][0], r[1][1] - r[0][1], r[1][2] - r[0][2]};
    double l1 = sqrt(dot3(d1, d1));
    lumped_forces_l0(ln, (const double (*)[3])r, NULL, U, l0 + hl, 0.0, fp, NULL);
    lumped_forces_l0(ln, (const double (*)[3])r, NULL, U, l0 - hl, 0.0, fm, NULL);
    for (int j = 1; j < n; j++)
      for (int a = 0; a < 3; a++) {
        z[j][a] = (fp[j][a] - fm[j][a]) / (2 * hl);
        dx[j][a] = -f[j][a];
      }
    for (int a = 0; a < 3; a++) wv[a] = ln->EA / (ln->EA + tau) * d1[a] / l1;
    tri_solve(&t, m, dx);
    tri_solve(&t, m, z);
    double wy = dot3(wv, dx[1]), wz = dot3(wv, z[1]);
    if (!(fabs(1.0 + wz) > 1e-14)) return -1;
    for (int j = 1; j < n; j++)
      for (int a = 0; a < 3; a++) dx[j][a] -= z[j][a] * wy / (1.0 + wz);
    int ok = 0;
    for (double lam = 1.0; lam > 1e-3 && !ok; lam *= 0.5) {
      memcpy(rt, r, sizeof(double) * 3 * (size_t)(n + 1));
      for (int j = 1; j < n; j++)
        for (int a = 0; a < 3; a++) rt[j][a] += lam * dx[j][a];
      double l0t = lumped_forces(ln, (const double (*)[3])rt, NULL, U, tau, fp, NULL, NULL);
      double ng = fmax_interior(n, (const double (*)[3])fp);
      if (ng < nf) {
        memcpy(r, rt, sizeof(double) * 3 * (size_t)(n + 1));
        memcpy(f, fp, sizeof(double) * 3 * (size_t)(n + 1));
        l0 = l0t;
        ok = 1;
      }
    }
    if (!ok) return fmax_interior(n, (const double (*)[3])f) <= 10 * ftol ? 0 : -1;
  }
  return -1;
}

/* x = A^-1 b for the 4x4 row-major A (overwritten), Gaussian elimination with partial pivoting */
static int solve4(double *A, double *b) {
  for (int c = 0; c < 4; c++) {
    int p = c;
    for (int r = c + 1; r < 4; r++)
      if (fabs(A[4 * r + c]) > fabs(A[4 * p + c])) p = r;
    if (!(fabs(A[4 * p + c]) > 0)) return -1;
    for (int k = 0; k < 4 && p != c; k++) {
      double t = A[4 * c + k];
      A[4 * c + k] = A[4 * p + k];
      A[4 * p + k] = t;
    }
    double t = b[c];
    b[c] = b[p];
    b[p] = t;
    for (int r = c + 1; r < 4; r++) {
      double f = A[4 * r + c] / A[4 * c + c];
      for (int k = c; k < 4; k++) A[4 * r + k] -= f * A[4 * c + k];
      b[r] -= f * b[c];
    }
  }
  for (int c = 3; c >= 0; c--) {
    for (int k = c + 1; k < 4; k++) b[c] -= A[4 * c + k] * b[k];
    b[c] /= A[4 * c + c];
  }
  return 0;
}

/* the shooting residual at x = (P0, l0): res[0..2] the closure sum_k l0 g(P_k) - (B - A) with
 * P_k = P0 - k l0 q - D_1 - .. - D_k, res[3] = |P0| - tau; J (may be NULL) its 4x4 Jacobian at
 * fixed D; -1 when a segment has no tension */
static int shoot(const LumpedLine *ln, const double D[3], const double q[3], const double (*Dn)[3], double tau,
                 const double *x, double *res, double *J) {
  double l0 = x[3], S[3] = {0, 0, 0};
  for (int a = 0; a < 3; a++) res[a] = -D[a];
  if (J) memset(J, 0, 16 * sizeof *J);
  for (int k = 0; k < ln->n; k++) {
    if (k > 0)
      for (int a = 0; a < 3; a++) S[a] += Dn[k][a];
    double P[3] = {x[0] - k * l0 * q[0] - S[0], x[1] - k * l0 * q[1] - S[1], x[2] - k * l0 * q[2] - S[2]};
    double T = sqrt(dot3(P, P));
    if (!(T > 0) || !isfinite(T)) return -1;
    double u[3] = {P[0] / T, P[1] / T, P[2] / T}, G[9];
    for (int a = 0; a < 3; a++) res[a] += l0 * (u[a] + P[a] / ln->EA);
    if (!J) continue;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) G[3 * a + b] = ((a == b) - u[a] * u[b]) / T + (a == b) / ln->EA;
    for (int a = 0; a < 3; a++) {
      double Gq = G[3 * a] * q[0] + G[3 * a + 1] * q[1] + G[3 * a + 2] * q[2];
      for (int b = 0; b < 3; b++) J[4 * a + b] += l0 * G[3 * a + b];
      J[4 * a + 3] += u[a] + P[a] / ln->EA - k * l0 * Gq;
    }
  }
  double T0 = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  res[3] = T0 - tau;
  if (J)
    for (int b = 0; b < 3; b++) J[12 + b] = x[b] / T0;
  return 0;
}

static double shoot_merit(const double *res, double chord, double tau) {
  return sqrt(res[0] * res[0] + res[1] * res[1] + res[2] * res[2]) / chord + fabs(res[3]) / tau;
}

/* Newton on x = (P0, l0) for the node loads Dn; the nodes into r. 0 ok, -1 */
static int shoot_solve(const LumpedLine *ln, const double q[3], const double (*Dn)[3], double tau, double *x,
                       double (*r)[3]) {
  int n = ln->n;
  double D[3] = {r[n][0] - r[0][0], r[n][1] - r[0][1], r[n][2] - r[0][2]}, chord = sqrt(dot3(D, D));
  double res[4], J[16], xt[4], rt[4];
  if (shoot(ln, D, q, Dn, tau, x, res, NULL)) return -1;
  double m = shoot_merit(res, chord, tau);
  for (int it = 0; it < 50 && m > 1e-14; it++) {
    double dx[4] = {-res[0], -res[1], -res[2], -res[3]};
    if (shoot(ln, D, q, Dn, tau, x, res, J) || solve4(J, dx)) return -1;
    int ok = 0;
    for (double lam = 1.0; lam > 1e-4 && !ok; lam *= 0.5) {
      for (int a = 0; a < 4; a++) xt[a] = x[a] + lam * dx[a];
      if (!(xt[3] > 0) || shoot(ln, D, q, Dn, tau, xt, rt, NULL)) continue;
      double mt = shoot_merit(rt, chord, tau);
      if (mt < m) {
        memcpy(x, xt, 4 * sizeof *x);
        memcpy(res, rt, sizeof res);
        m = mt;
        ok = 1;
      }
    }
    if (!ok) break;
  }
  if (!(m <= 1e-11)) return -1;
  double S[3] = {0, 0, 0}, B[3];
  memcpy(B, r[n], sizeof B);
  for (int k = 0; k < n - 1; k++) {
    if (k > 0)
      for (int a = 0; a < 3; a++) S[a] += Dn[k][a];
    double P[3] = {x[0] - k * x[3] * q[0] - S[0], x[1] - k * x[3] * q[1] - S[1], x[2] - k * x[3] * q[2] - S[2]};
    double T = sqrt(dot3(P, P));
    for (int a = 0; a < 3; a++) r[k + 1][a] = r[k][a] + x[3] * (P[a] / T + P[a] / ln->EA);
  }
  memcpy(r[n], B, sizeof B);
  return 0;
}

/* the shooting method on the lumped line's own statics (MoorDyn's static solve without its
 * dynamic relaxation), the drag loads of the last shape held while Newton closes the line */
int lumped_rest(const LumpedLine *ln, double (*r)[3], const double (*U)[3], double tau, const double P0[3],
                double l0, double ftol, int *iters) {
  int n = ln->n;
  double x[4] = {P0[0], P0[1], P0[2], l0}, q[3], Dn[LUMPED_MAX_SEG + 1][3], f[LUMPED_MAX_SEG + 1][3];
  double fw[LUMPED_MAX_SEG + 1][3], last = INFINITY;
  if (iters) *iters = 0;
  if (n < LUMPED_MIN_SEG || n > LUMPED_MAX_SEG || !(tau > 0) || !(l0 > 0)) return -1;
  for (int a = 0; a < 3; a++) q[a] = ln->rho * ln->g[a];
  for (int it = 0; it < 100; it++) {
    memset(Dn, 0, sizeof(double) * 3 * (size_t)(n + 1));
    if (U) {   /* the drag of the wind at rest on the nodes as they are */
      lumped_forces_l0(ln, (const double (*)[3])r, NULL, U, x[3], 0.0, fw, NULL);
      lumped_forces_l0(ln, (const double (*)[3])r, NULL, NULL, x[3], 0.0, f, NULL);
      for (int k = 1; k < n; k++)
        for (int a = 0; a < 3; a++) Dn[k][a] = fw[k][a] - f[k][a];
    }
    if (shoot_solve(ln, q, (const double (*)[3])Dn, tau, x, r)) return -1;
    lumped_forces(ln, (const double (*)[3])r, NULL, U, tau, f, NULL, NULL);
    if (iters) *iters = it + 1;
    double m = fmax_interior(n, (const double (*)[3])f);
    if (m <= ftol) return 0;
    /* without wind the first pass is exact, and a pass that gains less than half is at the
     * shooting's rounding (EA / l0 times the nodes' last bits, summed along the line): the
     * Newton on the nodes finishes from there */
    if (!U || !(m < 0.5 * last)) return lumped_relax(ln, r, U, tau, ftol, NULL);
    last = m;
  }
  return -1;
}

double lumped_rk_step(double w, double zeta, int order) {
  double z = zeta;
  double complex lam = z >= 1.0 ? -w * (z + sqrt(z * z - 1.0)) : w * (-z + I * sqrt(1.0 - z * z));
  double lo = 0.0, hi = 4.0 / w;
  for (int it = 0; it < 80; it++) {
    double hm = 0.5 * (lo + hi);
    if (cabs(rk_stab_poly(hm * lam, order)) <= 1.0) lo = hm;
    else hi = hm;
  }
  return lo;
}

double lumped_step_bound_rk(const LumpedLine *ln, double l0, int order, double *cfl) {
  double c = sqrt(ln->EA / ln->rho);
  if (cfl) *cfl = M_PI * l0 / c;
  return lumped_rk_step(2.0 * c / l0, ln->zeta, order);
}

double lumped_step_bound(const LumpedLine *ln, double l0, double *cfl) { return lumped_step_bound_rk(ln, l0, 2, cfl); }

double lumped_sag(int n, const double (*r)[3]) {
  double c[3] = {r[n][0] - r[0][0], r[n][1] - r[0][1], r[n][2] - r[0][2]}, L = sqrt(dot3(c, c)), s = 0.0;
  for (int k = 1; k < n; k++) {
    double d[3] = {r[k][0] - r[0][0], r[k][1] - r[0][1], r[k][2] - r[0][2]};
    double along = L > 0 ? dot3(d, c) / L : 0.0;
    s = fmax(s, sqrt(fmax(0.0, dot3(d, d) - along * along)));
  }
  return s;
}
