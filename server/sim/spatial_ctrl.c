/* Stage-wise PD with the static-load feedforward and redundancy resolution for spatial robots
 * (spatial_ctrl.h): the paper's Fig. 15 scheme in 3-D. */
#include "sim/spatial_ctrl.h"

#include <math.h>
#include <string.h>

int sctl_init(SctlWork *w, const Robot *r) {
  memset(w, 0, sizeof *w);
  w->n_rows = spatial_dof_rows(r, w->rows);
  /* each cable weighted by the span of its own limits, not of the bounds a tau_min raises */
  for (int i = 0; i < r->n_cables; i++) w->weight[i] = 1.0 / (r->cable[i].tau_max - r->cable[i].tau_min);
  w->lp = tlp_create(w->n_rows, r->n_cables);
  return w->lp ? 0 : -1;
}

void sctl_free(SctlWork *w) {
  tlp_destroy(w->lp);
  w->lp = NULL;
}

/* A = L L^T in place for symmetric positive definite A (n x n, column-major, lower triangle
 * read and overwritten by L); -1 if A is not positive definite. Written out rather than
 * LAPACK's dpotrf: for n <= 48 the call overhead of the threaded BLAS costs more than the
 * arithmetic. */
static int cholesky(double *A, int n) {
  for (int j = 0; j < n; j++) {
    double d = A[j + n * j];
    for (int k = 0; k < j; k++) d -= A[j + n * k] * A[j + n * k];
    if (!(d > 0)) return -1;
    d = sqrt(d);
    A[j + n * j] = d;
    for (int i = j + 1; i < n; i++) {
      double v = A[i + n * j];
      for (int k = 0; k < j; k++) v -= A[i + n * k] * A[j + n * k];
      A[i + n * j] = v / d;
    }
  }
  return 0;
}

/* b = (L L^T)^-1 b with L from cholesky */
static void cholesky_solve(const double *L, int n, double *b) {
  for (int i = 0; i < n; i++) {
    double v = b[i];
    for (int k = 0; k < i; k++) v -= L[i + n * k] * b[k];
    b[i] = v / L[i + n * i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double v = b[i];
    for (int k = i + 1; k < n; k++) v -= L[k + n * i] * b[k];
    b[i] = v / L[i + n * i];
  }
}

/* W_r: the rows of w->W the robot moves in (spatial_dof_rows: all of them in 3-D, x, y and the
 * moment about z per body in 2-D, where the other rows of W are zero), packed */
static void pack_rows(SctlWork *w, int nc) {
  for (int a = 0; a < w->n_rows; a++) memcpy(w->Wr + a * nc, w->W + w->rows[a] * nc, sizeof(double) * (size_t)nc);
  w->factored = 0;
}

/* tau = -W_r^T (W_r W_r^T)^-1 wrench_r: the least-norm tensions whose wrench -W tau is the one
 * asked (the paper's pseudo-inverse scheme, Fig. 15, with W for J_t^T); the factor of
 * W_r W_r^T is kept for the next wrench at the same pose */
static int min_norm(SctlWork *w, int nc, const double *wrench, double *tau) {
  int n = w->n_rows;
  if (!w->factored) {
    /* the lower triangle, four entries of a column at a time (each summed in cable order) */
    for (int a = 0; a < n; a++) {
      const double *x = w->Wr + a * nc;
      int b = a;
      for (; b + 3 < n; b += 4) {
        const double *y0 = w->Wr + b * nc, *y1 = y0 + nc, *y2 = y1 + nc, *y3 = y2 + nc;
        double v0 = 0, v1 = 0, v2 = 0, v3 = 0;
        for (int i = 0; i < nc; i++) {
          v0 += x[i] * y0[i];
          v1 += x[i] * y1[i];
          v2 += x[i] * y2[i];
          v3 += x[i] * y3[i];
        }
        w->N[b + n * a] = v0;
        w->N[b + 1 + n * a] = v1;
        w->N[b + 2 + n * a] = v2;
        w->N[b + 3 + n * a] = v3;
      }
      for (; b < n; b++) {
        const double *y = w->Wr + b * nc;
        double v = 0;
        for (int i = 0; i < nc; i++) v += x[i] * y[i];
        w->N[b + n * a] = v;
      }
    }
    if (cholesky(w->N, n)) return -1;
    w->factored = 1;
  }
  for (int a = 0; a < n; a++) w->y[a] = -wrench[w->rows[a]];
  cholesky_solve(w->N, n, w->y);
  for (int i = 0; i < nc; i++) {
    double v = 0;
    for (int a = 0; a < n; a++) v += w->Wr[a * nc + i] * w->y[a];
    tau[i] = v;
  }
  return 0;
}

int sctl_min_norm(const Robot *r, const SpatialData *d, const double *wrench, SctlWork *w, double *tau) {
  spatial_wrench_matrix(r, d, w->W);
  w->n_rows = spatial_dof_rows(r, w->rows);
  w->pose_ok = 0;
  pack_rows(w, r->n_cables);
  return min_norm(w, r->n_cables, wrench, tau);
}

int sctl_control(const Robot *r, const SpatialData *d, const SpatialGains *gains, SimResolver resolver,
                 const double *tau_pre, const SpatialTarget *des, SctlWork *w, SctlOut *out) {
  int nc = r->n_cables;
  size_t np = sizeof(double) * 3 * (size_t)r->n_bodies, nq = sizeof(double) * 4 * (size_t)r->n_bodies;
  if (!w->pose_ok || memcmp(w->p, d->p, np) || memcmp(w->q, d->q, nq)) {
    spatial_static_load(r, d, w->load);
    spatial_wrench_matrix(r, d, w->W);
    pack_rows(w, nc);
    memcpy(w->p, d->p, np);
    memcpy(w->q, d->q, nq);
    w->pose_ok = 1;
  }
  memcpy(out->wrench, w->load, sizeof(double) * (size_t)spatial_ndof(r));
  for (int j = 0; j < r->n_bodies; j++) {
    const SpatialGains *g = &gains[j];
    const double *q = d->q[j];
    double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double qinv[4] = {q[0] / qn, -q[1] / qn, -q[2] / qn, -q[3] / qn}, dq[4], er[3];
    spatial_quat_mul(des->q[j], qinv, dq);
    spatial_quat_to_rotvec(dq, er);
    for (int k = 0; k < 3; k++) {
      out->wrench[6 * j + k] += g->kp[k] * (des->p[j][k] - d->p[j][k]) + g->kd[k] * (des->v[j][k] - d->v[j][k]);
      out->wrench[6 * j + 3 + k] += g->kp[3 + k] * er[k] + g->kd[3 + k] * (des->w[j][k] - d->w[j][k]);
    }
  }
  out->infeasible = 0;
  if (resolver == SIM_RESOLVER_FEASIBLE) {
    for (int i = 0; i < nc; i++) {
      const RobotCable *c = &r->cable[i];
      w->lo[i] = fmax(c->tau_min, tau_pre[c->body]);
      w->hi[i] = c->tau_max;
    }
    for (int a = 0; a < w->n_rows; a++) w->b[a] = -out->wrench[w->rows[a]];
    int rc = tlp_solve(w->lp, w->Wr, w->b, w->lo, w->hi, w->weight, out->tau_cmd);
    if (rc < 0) return -1;
    out->infeasible = rc == 1;
  } else if (min_norm(w, nc, out->wrench, out->tau_cmd)) {
    return -1;
  }
  for (int i = 0; i < nc; i++) {
    double t = out->tau_cmd[i], lo = r->cable[i].tau_min, hi = r->cable[i].tau_max;
    out->push[i] = t < 0;
    out->saturated[i] = t > hi || t < lo;
    out->tau[i] = t > hi ? hi : (t < lo ? lo : t);
  }
  return 0;
}
