/* Statics of one pose (statics.h): placement, tensions at rest with the scenario's resolver
 * and the tension LP, and the condensed stiffness of one body (docs/workspace.md). */
#include "sim/statics.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void rot_apply(const double R[9], const double x[3], double out[3]) {
  for (int i = 0; i < 3; i++) out[i] = R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2];
}

void statics_place(const Robot *r, int body, const double p[3], const double q[4], SpatialData *d) {
  const RobotBody *b = &r->body[body];
  double qinv[4] = {b->q0[0], -b->q0[1], -b->q0[2], -b->q0[3]}, dq[4], R[9];
  spatial_home(r, d);
  /* the rigid motion taking the body's home pose to (p, q): x -> p + dR (x - p0), q -> dq q0 */
  spatial_quat_mul(q, qinv, dq);
  spatial_quat_to_rot(dq, R);
  for (int j = 0; j < r->n_bodies; j++) {
    double off[3], roff[3];
    for (int k = 0; k < 3; k++) off[k] = r->body[j].p0[k] - b->p0[k];
    rot_apply(R, off, roff);
    for (int k = 0; k < 3; k++) d->p[j][k] = p[k] + roff[k];
    if (j == body) memcpy(d->q[j], q, sizeof d->q[j]);
    else spatial_quat_mul(dq, r->body[j].q0, d->q[j]);
  }
  spatial_kinematics(r, d);
}

void statics_sky_pose(const double centre[3], double radius, double zenith, double azimuth, int radial,
                      const double q0[4], double p[3], double q[4]) {
  double n[3] = {sin(zenith) * cos(azimuth), sin(zenith) * sin(azimuth), cos(zenith)};
  for (int k = 0; k < 3; k++) p[k] = centre[k] + radius * n[k];
  if (!radial) {
    memcpy(q, q0, 4 * sizeof *q);
    return;
  }
  double rv[3] = {-zenith * sin(azimuth), zenith * cos(azimuth), 0}, dq[4];
  spatial_quat_from_rotvec(rv, dq);
  spatial_quat_mul(dq, q0, q);
}

int statics_tensions(const SpatialDef *def, const SpatialData *d, SctlWork *w, StaticsTensions *out,
                     char *err, size_t errlen) {
  const Robot *r = &def->robot;
  SpatialTarget g;
  SctlOut o;
  int rc = -1;
  memset(&g, 0, sizeof g);
  memcpy(g.p, d->p, sizeof g.p);
  memcpy(g.q, d->q, sizeof g.q);
  if (sctl_init(w, r)) {
    snprintf(err, errlen, "out of memory for the tension LP");
    return -1;
  }
  /* at zero error and velocity the pd law asks the static load alone (sctl_control); the cables
   * by their own models (catenaries: Newton from the straight-cable tensions, issue 24) */
  const SpatialController pd = {.law = SPATIAL_LAW_PD, .cable_model = SPATIAL_CABLES_ROBOT};
  if (sctl_control(r, d, def->gains, &pd, def->resolver, def->tau_pre, &g, w, &o)) {
    snprintf(err, errlen, "the %s resolver failed (a singular pose)", def->resolver == SIM_RESOLVER_FEASIBLE ? "feasible" : "pinv");
    goto done;
  }
  memcpy(out->tau, o.tau_cmd, sizeof(double) * (size_t)r->n_cables);
  out->feasible = !o.infeasible;
  if (def->resolver != SIM_RESOLVER_FEASIBLE) {
    SctlOut lp;
    if (sctl_control(r, d, def->gains, &pd, SIM_RESOLVER_FEASIBLE, def->tau_pre, &g, w, &lp)) {
      snprintf(err, errlen, "the tension LP failed");
      goto done;
    }
    out->feasible = !lp.infeasible;
  }
  out->tau_min = INFINITY, out->tau_max = -INFINITY, out->margin = INFINITY, out->margin_frac = INFINITY;
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    double lo = fmax(c->tau_min, def->tau_pre[c->body]), hi = c->tau_max, t = out->tau[i];
    double m = fmin(t - lo, hi - t);
    out->tau_min = fmin(out->tau_min, t);
    out->tau_max = fmax(out->tau_max, t);
    out->margin = fmin(out->margin, m);
    out->margin_frac = fmin(out->margin_frac, m / (hi - lo));
  }
  rc = 0;
done:
  sctl_free(w);
  return rc;
}

/* A X = B for n x n A (column-major, overwritten by its LU factors) and m right-hand sides, by
 * Gaussian elimination with partial pivoting; -1 if A is singular. Written out rather than
 * LAPACK's dgesv, as sctl's Cholesky: for n <= 48 the threaded OpenBLAS costs more than the
 * arithmetic, and its threads spin after each call, taking a core from the closed loop that a
 * point runs next (measured: 3.5 s of system time over the LAR's 312-point map) */
static int solve(double *A, int n, double *B, int m) {
  for (int k = 0; k < n; k++) {
    int p = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i + n * k]) > fabs(A[p + n * k])) p = i;
    if (!(fabs(A[p + n * k]) > 0)) return -1;
    if (p != k) {
      for (int j = 0; j < n; j++) { double t = A[k + n * j]; A[k + n * j] = A[p + n * j]; A[p + n * j] = t; }
      for (int j = 0; j < m; j++) { double t = B[k + n * j]; B[k + n * j] = B[p + n * j]; B[p + n * j] = t; }
    }
    for (int i = k + 1; i < n; i++) {
      double f = A[i + n * k] / A[k + n * k];
      for (int j = k + 1; j < n; j++) A[i + n * j] -= f * A[k + n * j];
      for (int j = 0; j < m; j++) B[i + n * j] -= f * B[k + n * j];
    }
  }
  for (int j = 0; j < m; j++)
    for (int i = n - 1; i >= 0; i--) {
      double v = B[i + n * j];
      for (int k = i + 1; k < n; k++) v -= A[i + n * k] * B[k + n * j];
      B[i + n * j] = v / A[i + n * i];
    }
  return 0;
}

/* the smallest eigenvalue of the symmetric m x m A (m <= 3, column-major, destroyed): cyclic
 * Jacobi rotations (Numerical Recipes' jacobi) until the off-diagonal part is below round-off */
static double sym_min_eigenvalue(double *A, int m) {
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = 0, diag = 0;
    for (int p = 0; p < m; p++) {
      diag += A[p + m * p] * A[p + m * p];
      for (int q = p + 1; q < m; q++) off += A[p + m * q] * A[p + m * q];
    }
    if (!(off > 1e-32 * diag)) break;
    for (int p = 0; p < m; p++)
      for (int q = p + 1; q < m; q++) {
        double apq = A[p + m * q];
        if (apq == 0) continue;
        double th = (A[q + m * q] - A[p + m * p]) / (2 * apq);
        double t = (th >= 0 ? 1.0 : -1.0) / (fabs(th) + sqrt(th * th + 1)), c = 1 / sqrt(t * t + 1), sn = t * c;
        A[p + m * p] -= t * apq;
        A[q + m * q] += t * apq;
        A[p + m * q] = A[q + m * p] = 0;
        for (int r = 0; r < m; r++) {
          if (r == p || r == q) continue;
          double arp = A[r + m * p], arq = A[r + m * q];
          A[r + m * p] = A[p + m * r] = c * arp - sn * arq;
          A[r + m * q] = A[q + m * r] = sn * arp + c * arq;
        }
      }
  }
  double lo = A[0];
  for (int p = 1; p < m; p++) lo = fmin(lo, A[p + m * p]);
  return lo;
}

/* the smallest eigenvalue of the symmetric part of the inverse of the m x m block of C (n x n,
 * column-major) at rows and columns idx; 0 ok */
static int block_stiffness_min(const double *C, int n, const int *idx, int m, double *out) {
  double A[9], Ki[9] = {0};
  for (int a = 0; a < m; a++) {
    Ki[a + m * a] = 1.0;
    for (int b = 0; b < m; b++) A[a + m * b] = C[idx[a] + n * idx[b]];
  }
  if (solve(A, m, Ki, m)) return -1;
  for (int a = 0; a < m; a++)
    for (int b = 0; b < a; b++) Ki[a + m * b] = Ki[b + m * a] = 0.5 * (Ki[a + m * b] + Ki[b + m * a]);
  *out = sym_min_eigenvalue(Ki, m);
  return 0;
}

int statics_stiffness(const Robot *r, const SpatialData *d, const double *tau, int body, const double *los,
                      StaticsStiffness *out, char *err, size_t errlen) {
  static const char *const fail = "the stiffness is singular at this pose";
  int n = spatial_ndof(r), rows[ROBOT_MAX_DOF], nr = spatial_dof_rows(r, rows);
  int J[6], O[ROBOT_MAX_DOF], nj = 0, no = 0, tr[3], ro[3], nt = 0, nrot = 0;
  double K[ROBOT_MAX_DOF * ROBOT_MAX_DOF], Koo[ROBOT_MAX_DOF * ROBOT_MAX_DOF], X[ROBOT_MAX_DOF * 6];
  double Kc[36], C[36];
  spatial_stiffness(r, d, tau, K);
  for (int a = 0; a < nr; a++) {
    if (rows[a] / 6 != body) {
      O[no++] = rows[a];
      continue;
    }
    if (rows[a] % 6 < 3) tr[nt++] = nj;
    else ro[nrot++] = nj;
    J[nj++] = rows[a];
  }
  /* Kc = K_JJ - K_JO K_OO^-1 K_OJ: the other bodies settle at rest */
  for (int a = 0; a < no; a++) {
    for (int b = 0; b < no; b++) Koo[a + no * b] = K[O[a] * n + O[b]];
    for (int b = 0; b < nj; b++) X[a + no * b] = K[O[a] * n + J[b]];
  }
  if (no > 0 && solve(Koo, no, X, nj)) return snprintf(err, errlen, "%s (the other bodies')", fail), -1;
  for (int a = 0; a < nj; a++)
    for (int b = 0; b < nj; b++) {
      double v = K[J[a] * n + J[b]];
      for (int k = 0; k < no; k++) v -= K[J[a] * n + O[k]] * X[k + no * b];
      Kc[a + nj * b] = v;
      C[a + nj * b] = a == b;
    }
  if (solve(Kc, nj, C, nj)) return snprintf(err, errlen, "%s", fail), -1;
  if (block_stiffness_min(C, nj, tr, nt, &out->k_trans_min) || block_stiffness_min(C, nj, ro, nrot, &out->k_rot_min))
    return snprintf(err, errlen, "%s (a block of the compliance)", fail), -1;
  out->compliance_los = NAN;
  if (los && nt == 3) {
    double c = 0;
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) c += los[a] * C[tr[a] + nj * tr[b]] * los[b];
    out->compliance_los = c;
  }
  return 0;
}
