/* Stage-wise PD with the static-load feedforward and redundancy resolution for spatial robots
 * (spatial_ctrl.h): the paper's Fig. 15 scheme in 3-D. */
#include "sim/spatial_ctrl.h"

#include <math.h>
#include <string.h>

int sctl_init(SctlWork *w, const Robot *r) {
  memset(w, 0, sizeof *w);
  w->n_rows = spatial_dof_rows(r, w->rows);
  w->lp = tlp_create(w->n_rows, r->n_cables);
  return w->lp ? 0 : -1;
}

void sctl_free(SctlWork *w) {
  tlp_destroy(w->lp);
  w->lp = NULL;
}

/* solve A x = b in place for symmetric positive definite A (n x n, column-major, overwritten by
 * its Cholesky factor); -1 if A is not positive definite. Written out rather than LAPACK's
 * dposv: for n <= 48 the call overhead of the threaded BLAS costs more than the arithmetic. */
static int cholesky_solve(double *A, int n, double *b) {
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
  for (int i = 0; i < n; i++) {
    double v = b[i];
    for (int k = 0; k < i; k++) v -= A[i + n * k] * b[k];
    b[i] = v / A[i + n * i];
  }
  for (int i = n - 1; i >= 0; i--) {
    double v = b[i];
    for (int k = i + 1; k < n; k++) v -= A[k + n * i] * b[k];
    b[i] = v / A[i + n * i];
  }
  return 0;
}

/* tau = -W^T (W W^T)^-1 wrench: the least-norm tensions whose wrench -W tau is the one asked,
 * over the rows the robot moves in (spatial_dof_rows: all of them in 3-D, x, y and the moment
 * about z per body in 2-D, where the other rows of W are zero) */
static int min_norm(const Robot *r, SctlWork *w, int nc, const double *wrench, double *tau) {
  /* (the paper's pseudo-inverse scheme, Fig. 15, with W for J_t^T). W W^T cable by cable: a
   * column is nonzero only in the rows of its two bodies */
  int n = w->n_rows, at[ROBOT_MAX_DOF];
  for (int a = 0; a < spatial_ndof(r); a++) at[a] = -1;
  for (int a = 0; a < n; a++) at[w->rows[a]] = a;
  memset(w->N, 0, sizeof(double) * (size_t)n * (size_t)n);
  for (int i = 0; i < nc; i++) {
    int rows[12], m = 0;
    for (int k = 0; k < 6; k++)
      if (at[6 * r->cable[i].body + k] >= 0) rows[m++] = 6 * r->cable[i].body + k;
    if (r->cable[i].anchor != ROBOT_GROUND)
      for (int k = 0; k < 6; k++)
        if (at[6 * r->cable[i].anchor + k] >= 0) rows[m++] = 6 * r->cable[i].anchor + k;
    for (int x = 0; x < m; x++) {
      double wa = w->W[rows[x] * nc + i];
      for (int y = 0; y < m; y++) w->N[at[rows[x]] + n * at[rows[y]]] += wa * w->W[rows[y] * nc + i];
    }
  }
  for (int a = 0; a < n; a++) w->y[a] = -wrench[w->rows[a]];
  if (cholesky_solve(w->N, n, w->y)) return -1;
  for (int i = 0; i < nc; i++) {
    double v = 0;
    for (int a = 0; a < n; a++) v += w->W[w->rows[a] * nc + i] * w->y[a];
    tau[i] = v;
  }
  return 0;
}

int sctl_min_norm(const Robot *r, const SpatialData *d, const double *wrench, SctlWork *w, double *tau) {
  spatial_wrench_matrix(r, d, w->W);
  w->n_rows = spatial_dof_rows(r, w->rows);
  return min_norm(r, w, r->n_cables, wrench, tau);
}

int sctl_control(const Robot *r, const SpatialData *d, const SpatialGains *gains, SimResolver resolver,
                 const double *tau_pre, const SpatialTarget *des, SctlWork *w, SctlOut *out) {
  int nc = r->n_cables;
  spatial_static_load(r, d, out->wrench);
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
  spatial_wrench_matrix(r, d, w->W);
  out->infeasible = 0;
  if (resolver == SIM_RESOLVER_FEASIBLE) {
    for (int i = 0; i < nc; i++) {
      const RobotCable *c = &r->cable[i];
      w->lo[i] = fmax(c->tau_min, tau_pre[c->body]);
      w->hi[i] = c->tau_max;
    }
    /* the rows the robot moves in, packed (the same W for a spatial robot) */
    for (int a = 0; a < w->n_rows; a++) {
      w->b[a] = -out->wrench[w->rows[a]];
      memcpy(w->Wr + a * nc, w->W + w->rows[a] * nc, sizeof(double) * (size_t)nc);
    }
    int rc = tlp_solve(w->lp, w->Wr, w->b, w->lo, w->hi, out->tau_cmd);
    if (rc < 0) return -1;
    out->infeasible = rc == 1;
  } else if (min_norm(r, w, nc, out->wrench, out->tau_cmd)) {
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
