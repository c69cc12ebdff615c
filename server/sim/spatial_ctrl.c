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

void sctl_forget(SctlWork *w) { w->have_last = 0; }

/* the rotation-vector error of q_d (x) q^-1 (world frame) of body j */
static void rot_error(const SpatialData *d, const SpatialTarget *des, int j, double er[3]) {
  const double *q = d->q[j];
  double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double qinv[4] = {q[0] / qn, -q[1] / qn, -q[2] / qn, -q[3] / qn}, dq[4];
  spatial_quat_mul(des->q[j], qinv, dq);
  spatial_quat_to_rotvec(dq, er);
}

/* out = M acc + h, M row-major n x n */
static void mass_times(const double *M, const double *h, const double *acc, int n, double *out) {
  for (int a = 0; a < n; a++) {
    double v = h[a];
    for (int c = 0; c < n; c++) v += M[a * n + c] * acc[c];
    out[a] = v;
  }
}

/* The wrench asked of the cables by the law (spatial_sim.h, SpatialController): pd and pd_ff
 * add the PD terms to the static load at q (pd, Fig. 15) or to the inverse dynamics of the
 * desired motion (pd_ff); ctc is the computed torque of CASPR's ComputedTorqueController. */
static void law_wrench(const Robot *r, const SpatialData *d, const SpatialGains *gains, const SpatialController *ctl,
                       const SpatialTarget *des, SctlWork *w, double *wrench) {
  int n = spatial_ndof(r);
  if (ctl->law == SPATIAL_LAW_CTC) {
    for (int j = 0; j < r->n_bodies; j++) {
      double er[3];
      rot_error(d, des, j, er);
      for (int k = 0; k < 6; k++) {
        double wn = ctl->omega_n[j][k], kp = wn * wn, kd = 2 * ctl->zeta[j][k] * wn;
        double e = k < 3 ? des->p[j][k] - d->p[j][k] : er[k - 3];
        double ed = k < 3 ? des->v[j][k] - d->v[j][k] : des->w[j][k - 3] - d->w[j][k - 3];
        double ad = k < 3 ? des->a[j][k] : des->alpha[j][k - 3];
        w->acc[6 * j + k] = ad + kd * ed + kp * e;
      }
    }
    spatial_mass_bias(r, d, w->M, w->h);
    mass_times(w->M, w->h, w->acc, n, wrench);
    return;
  }
  if (ctl->law == SPATIAL_LAW_PD_FF) {
    SpatialData *dd = &w->dd;
    for (int j = 0; j < r->n_bodies; j++) {
      memcpy(dd->p[j], des->p[j], sizeof dd->p[j]);
      memcpy(dd->q[j], des->q[j], sizeof dd->q[j]);
      memcpy(dd->v[j], des->v[j], sizeof dd->v[j]);
      memcpy(dd->w[j], des->w[j], sizeof dd->w[j]);
      memcpy(w->acc + 6 * j, des->a[j], sizeof des->a[j]);
      memcpy(w->acc + 6 * j + 3, des->alpha[j], sizeof des->alpha[j]);
    }
    spatial_kinematics(r, dd);
    spatial_velocity(r, dd);
    spatial_mass_bias(r, dd, w->M, w->h);
    mass_times(w->M, w->h, w->acc, n, wrench);
  } else {
    spatial_static_load(r, d, wrench);
  }
  for (int j = 0; j < r->n_bodies; j++) {
    const SpatialGains *g = &gains[j];
    double er[3];
    rot_error(d, des, j, er);
    for (int k = 0; k < 3; k++) {
      wrench[6 * j + k] += g->kp[k] * (des->p[j][k] - d->p[j][k]) + g->kd[k] * (des->v[j][k] - d->v[j][k]);
      wrench[6 * j + 3 + k] += g->kp[3 + k] * er[k] + g->kd[3 + k] * (des->w[j][k] - d->w[j][k]);
    }
  }
}

int sctl_control(const Robot *r, const SpatialData *d, const SpatialGains *gains, const SpatialController *ctl,
                 SimResolver resolver, const double *tau_pre, const SpatialTarget *des, SctlWork *w, SctlOut *out) {
  int nc = r->n_cables, failed = 0;
  law_wrench(r, d, gains, ctl, des, w, out->wrench);
  spatial_wrench_matrix(r, d, w->W);
  out->infeasible = 0;
  out->held = 0;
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
    failed = rc < 0;
    out->infeasible = rc == 1;
  } else {
    failed = min_norm(r, w, nc, out->wrench, out->tau_cmd) != 0;
  }
  if (ctl->law == SPATIAL_LAW_CTC) {
    /* a tension-distribution failure keeps the last feasible tensions (counted by the sim) */
    if (failed || out->infeasible) {
      if (!w->have_last) return -1;
      memcpy(out->tau_cmd, w->tau_last, sizeof(double) * (size_t)nc);
      out->held = 1;
    } else {
      memcpy(w->tau_last, out->tau_cmd, sizeof(double) * (size_t)nc);
      w->have_last = 1;
    }
  } else if (failed) {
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
