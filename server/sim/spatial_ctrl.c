/* Stage-wise PD with the static-load feedforward and redundancy resolution for spatial robots
 * (spatial_ctrl.h): the paper's Fig. 15 scheme in 3-D. */
#include "sim/spatial_ctrl.h"

#include "model/spatial_cat.h"

#include <math.h>
#include <string.h>

/* the rows, and the range of cables that reaches each pair of bodies (SctlWork.pair_lo) */
static void cable_pairs(SctlWork *w, const Robot *r) {
  w->n_rows = spatial_dof_rows(r, w->rows);
  w->nb = r->n_bodies;
  for (int j = 0; j < w->nb; j++)
    for (int k = 0; k < w->nb; k++) w->pair_lo[j][k] = w->pair_hi[j][k] = 0;
  for (int i = 0; i < r->n_cables; i++) {
    int jb = r->cable[i].body, ja = r->cable[i].anchor == ROBOT_GROUND ? jb : r->cable[i].anchor;
    int pj[4][2] = {{jb, jb}, {ja, ja}, {ja, jb}, {jb, ja}};
    w->blk[i][0] = ja < jb ? ja : jb;
    w->blk[i][1] = ja < jb ? jb : ja;
    for (int k = 0; k < 4; k++) {
      int *lo = &w->pair_lo[pj[k][0]][pj[k][1]], *hi = &w->pair_hi[pj[k][0]][pj[k][1]];
      if (*lo == *hi) *lo = i;
      *hi = i + 1;
    }
  }
}

int sctl_init(SctlWork *w, const Robot *r) {
  memset(w, 0, sizeof *w);
  cable_pairs(w, r);
  /* each cable weighted by the span of its own limits, not of the bounds a tau_min raises */
  for (int i = 0; i < r->n_cables; i++) w->weight[i] = 1.0 / (r->cable[i].tau_max - r->cable[i].tau_min);
  w->n_cat = spatial_cat_count(r);
  w->lp = tlp_create(w->n_rows, r->n_cables);
  if (!w->lp) return -1;
  /* the stages of the LP's fallback: a body's rows, the cables that carry it (tension_lp.h) */
  int row_stage[ROBOT_MAX_DOF], col_stage[ROBOT_MAX_CABLES];
  for (int a = 0; a < w->n_rows; a++) row_stage[a] = w->rows[a] / 6;
  for (int i = 0; i < r->n_cables; i++) col_stage[i] = r->cable[i].body;
  w->stages = tlp_stages_create(w->n_rows, r->n_cables, row_stage, col_stage);
  return w->stages || r->n_bodies < 2 ? 0 : -1;
}

/* tau_last is read only while have_last: a look saves and restores it only then */
void sctl_look_begin(SctlWork *w, SctlLook *k) {
  w->looking = 1;
  k->have_last = w->have_last;
  if (k->have_last) memcpy(k->tau_last, w->tau_last, sizeof k->tau_last);
  if (w->lp) tlp_save_basis(w->lp);
  if (w->stages) tlp_stages_save_basis(w->stages);
}

void sctl_look_end(SctlWork *w, const SctlLook *k) {
  w->looking = 0;
  w->have_last = k->have_last;
  if (k->have_last) memcpy(w->tau_last, k->tau_last, sizeof k->tau_last);
  if (w->lp) tlp_restore_basis(w->lp);
  if (w->stages) tlp_stages_restore_basis(w->stages);
}

void sctl_free(SctlWork *w) {
  tlp_destroy(w->lp);
  tlp_stages_destroy(w->stages);
  w->lp = NULL;
  w->stages = NULL;
}

/* A = L L^T in place for symmetric positive definite A (n x n, column-major, lower triangle
 * read and overwritten by L); -1 if A is not positive definite. Written out rather than
 * LAPACK's dpotrf: for n <= 48 the call overhead costs more than the arithmetic. Each entry
 * (i, j), i >= j, subtracts L_ik L_jk in k order, then column j takes the root of its diagonal
 * and the divisions by it. Two columns j, j + 1 go side by side (their sums over k < j read each
 * L_ik once, four rows at a time), column j + 1's term k = j after column j's divisions: each
 * entry's operations in the same order as one column at a time. */
static inline int cholesky_finish(double *restrict c, int j, int n) {
  double d = c[j];
  if (!(d > 0)) return -1;
  d = sqrt(d);
  c[j] = d;
  for (int i = j + 1; i < n; i++) c[i] /= d;
  return 0;
}

static int cholesky(double *A, int n) {
  int j = 0;
  for (; j + 1 < n; j += 2) {
    double *restrict c0 = A + n * j, *restrict c1 = A + n * (j + 1);
    double d0 = c0[j], e0 = c0[j + 1], d1 = c1[j + 1];
    for (int k = 0; k < j; k++) {
      double a = A[j + n * k], b = A[j + 1 + n * k];
      d0 -= a * a;
      e0 -= b * a;
      d1 -= b * b;
    }
    c0[j] = d0;
    c0[j + 1] = e0;
    int i = j + 2;
    for (; i + 3 < n; i += 4) {
      double u0 = c0[i], u1 = c0[i + 1], u2 = c0[i + 2], u3 = c0[i + 3];
      double v0 = c1[i], v1 = c1[i + 1], v2 = c1[i + 2], v3 = c1[i + 3];
      for (int k = 0; k < j; k++) {
        const double *ck = A + n * k + i;
        double a = A[j + n * k], b = A[j + 1 + n * k];
        u0 -= ck[0] * a;
        u1 -= ck[1] * a;
        u2 -= ck[2] * a;
        u3 -= ck[3] * a;
        v0 -= ck[0] * b;
        v1 -= ck[1] * b;
        v2 -= ck[2] * b;
        v3 -= ck[3] * b;
      }
      c0[i] = u0;
      c0[i + 1] = u1;
      c0[i + 2] = u2;
      c0[i + 3] = u3;
      c1[i] = v0;
      c1[i + 1] = v1;
      c1[i + 2] = v2;
      c1[i + 3] = v3;
    }
    for (; i < n; i++) {
      double u = c0[i], v = c1[i];
      for (int k = 0; k < j; k++) {
        double l = A[i + n * k];
        u -= l * A[j + n * k];
        v -= l * A[j + 1 + n * k];
      }
      c0[i] = u;
      c1[i] = v;
    }
    if (cholesky_finish(c0, j, n)) return -1;
    double b = c0[j + 1];   /* L_{j+1, j}: the term k = j of column j + 1 */
    c1[j + 1] = d1 - b * b;
    for (i = j + 2; i < n; i++) c1[i] -= c0[i] * b;
    if (cholesky_finish(c1, j + 1, n)) return -1;
  }
  if (j < n) {   /* the last column alone */
    double *restrict c = A + n * j;
    for (int i = j; i < n; i++) {
      double v = c[i];
      for (int k = 0; k < j; k++) v -= A[i + n * k] * A[j + n * k];
      c[i] = v;
    }
    if (cholesky_finish(c, j, n)) return -1;
  }
  return 0;
}

/* b = (L L^T)^-1 b with L from cholesky, by rows: forward b_i subtracts L_ik b_k for k < i (two
 * rows side by side, each in k order), back b_i subtracts L_ki b_k for k = i + 1, ..., n - 1, each
 * in k order, then divides */
static void cholesky_solve(const double *restrict L, int n, double *restrict b) {
  int i = 0;
  for (; i + 1 < n; i += 2) {
    double v0 = b[i], v1 = b[i + 1];
    for (int k = 0; k < i; k++) {
      v0 -= L[i + n * k] * b[k];
      v1 -= L[i + 1 + n * k] * b[k];
    }
    b[i] = v0 / L[i + n * i];
    v1 -= L[i + 1 + n * i] * b[i];
    b[i + 1] = v1 / L[i + 1 + n * (i + 1)];
  }
  for (; i < n; i++) {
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
 * moment about z per body in 2-D, where the other rows of W are zero), packed in 2-D */
static void pack_rows(SctlWork *w, int nc) {
  w->Wr = w->W;
  if (w->n_rows < 6 * w->nb) {
    for (int a = 0; a < w->n_rows; a++) memcpy(w->Wpack + a * nc, w->W + w->rows[a] * nc, sizeof(double) * (size_t)nc);
    w->Wr = w->Wpack;
  }
}

/* Wt = Wr transposed (n rows x nc cables in, column i at Wt + n i out) */
static void transpose(const double *Wr, int n, int nc, double *Wt) {
  for (int a = 0; a < n; a++)
    for (int i = 0; i < nc; i++) Wt[n * i + a] = Wr[a * nc + i];
}

/* the pose's W (row-major) and W_r: the tension LP's, and the cable-model Newton's */
static void need_rows(SctlWork *w, const Robot *r, const SpatialData *d) {
  if (w->rows_ok) return;
  spatial_wrench_matrix(r, d, w->W);
  pack_rows(w, r->n_cables);
  w->rows_ok = 1;
}

/* the pose's W_r by columns: the pseudo-inverse's (in 3-D straight from the model) */
static void need_cols(SctlWork *w, const Robot *r, const SpatialData *d) {
  if (w->cols_ok) return;
  if (w->n_rows == 6 * w->nb) {
    spatial_wrench_columns(r, d, w->Wt);
  } else {
    need_rows(w, r, d);
    transpose(w->Wr, w->n_rows, r->n_cables, w->Wt);
  }
  w->cols_ok = 1;
}

/* rows a (and a + 1 if two) of N's block column jb, b = b0 .. per - 1 of it: entry (a, b)
 * sums x_a y_b in cable order over the cables [lo, hi) (per, two and b0 constants where it is
 * called, so the loops unroll) */
static inline void gram_rows(const double *Wt, int n, int lo, int hi, int a, int jb, const int two, const int b0,
                             const int per, double *N) {
  double v0[6] = {0, 0, 0, 0, 0, 0}, v1[6] = {0, 0, 0, 0, 0, 0};
  for (int i = lo; i < hi; i++) {
    const double *x = Wt + n * i, *y = x + per * jb;
    double x0 = x[a], x1 = two ? x[a + 1] : 0.0;
    for (int b = b0; b < per; b++) {
      v0[b] += x0 * y[b];
      if (two) v1[b] += x1 * y[b];
    }
  }
  for (int b = b0; b < per; b++) {
    N[per * jb + b + n * a] = v0[b];
    if (two) N[per * jb + b + n * (a + 1)] = v1[b];
  }
}

/* N = W_r W_r^T (its lower triangle, column-major; in a diagonal block an odd row's entry above
 * the diagonal as scratch) from the columns Wt: entry (a, b) sums x_i y_i in cable order over
 * the range of cables that reaches the bodies of both rows (outside it one entry is zero, and
 * adding a zero product changes no sum), a body block's per rows (6 in 3-D, 3 in 2-D: a
 * constant below, so the loops unroll) two at a time, in a diagonal block from the diagonal on */
static inline void gram_blocks(const SctlWork *w, const double *Wt, double *N, const int per) {
  int n = w->n_rows;
  for (int ja = 0; ja < w->nb; ja++)
    for (int jb = ja; jb < w->nb; jb++) {
      int lo = w->pair_lo[ja][jb], hi = w->pair_hi[ja][jb], a = per * ja;
      if (ja != jb) {
        for (int m = 0; m + 1 < per; m += 2) gram_rows(Wt, n, lo, hi, a + m, jb, 1, 0, per, N);
        if (per == 3) gram_rows(Wt, n, lo, hi, a + 2, jb, 0, 0, 3, N);
      } else if (per == 6) {   /* the pairs of rows from their diagonal on */
        gram_rows(Wt, n, lo, hi, a, jb, 1, 0, 6, N);
        gram_rows(Wt, n, lo, hi, a + 2, jb, 1, 2, 6, N);
        gram_rows(Wt, n, lo, hi, a + 4, jb, 1, 4, 6, N);
      } else {
        gram_rows(Wt, n, lo, hi, a, jb, 1, 0, 3, N);
        gram_rows(Wt, n, lo, hi, a + 2, jb, 0, 2, 3, N);
      }
    }
}

static void gram(const SctlWork *w, const double *Wt, double *N) {
  if (w->n_rows == 6 * w->nb) gram_blocks(w, Wt, N, 6);
  else gram_blocks(w, Wt, N, 3);
}

/* tau = Wt^T y: tau_i sums over the rows of cable i's anchor and body only (per rows a body, a
 * constant where it is called), in row order */
static inline void tensions(const SctlWork *w, const double *Wt, int nc, double *tau, const int per) {
  int n = w->n_rows;
  for (int i = 0; i < nc; i++) {
    const double *x = Wt + n * i + per * w->blk[i][0], *y = w->y + per * w->blk[i][0];
    double v = 0;
    for (int a = 0; a < per; a++) v += x[a] * y[a];
    if (w->blk[i][1] != w->blk[i][0]) {
      x = Wt + n * i + per * w->blk[i][1];
      y = w->y + per * w->blk[i][1];
      for (int a = 0; a < per; a++) v += x[a] * y[a];
    }
    tau[i] = v;
  }
}

/* tau = -W_r^T (W_r W_r^T)^-1 wrench_r: the least-norm tensions whose wrench -W tau is the one
 * asked (the paper's pseudo-inverse scheme, Fig. 15, with W for J_t^T), from W_r's columns Wt;
 * the factor of W_r W_r^T is kept for the next wrench at the same pose. */
static int min_norm_on(SctlWork *w, const double *Wt, double *N, int *factored, int nc, const double *wrench,
                       double *tau) {
  int n = w->n_rows, per = n / w->nb;
  if (!*factored) {
    gram(w, Wt, N);
    if (cholesky(N, n)) return -1;
    *factored = 1;
  }
  for (int a = 0; a < n; a++) w->y[a] = -wrench[w->rows[a]];
  cholesky_solve(N, n, w->y);
  if (per == 6) tensions(w, Wt, nc, tau, 6);
  else tensions(w, Wt, nc, tau, 3);
  return 0;
}

int sctl_min_norm(const Robot *r, const SpatialData *d, const double *wrench, SctlWork *w, double *tau) {
  cable_pairs(w, r);
  w->pose_ok = w->rows_ok = w->cols_ok = w->factored = 0;
  need_cols(w, r, d);
  return min_norm_on(w, w->Wt, w->N, &w->factored, r->n_cables, wrench, tau);
}

int sctl_min_norm_again(SctlWork *w, int nc, const double *wrench, double *tau) {
  if (!w->factored || !w->cols_ok) return -1;
  return min_norm_on(w, w->Wt, w->N, &w->factored, nc, wrench, tau);
}

void sctl_forget(SctlWork *w) { w->have_last = 0; }

void sctl_warm_start(SctlWork *w) {
  w->warm_on = 1;
  w->mem_ok = w->pred_ok = 0;
}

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
 * add the PD terms to the static load at q (pd, Fig. 15; w->load of the pose cache) or to the
 * inverse dynamics of the desired motion (pd_ff); ctc is the computed torque of CASPR's
 * ComputedTorqueController. */
static void law_wrench(const Robot *r, const SpatialData *d, const SpatialGains *gains, const SpatialController *ctl,
                       const SpatialTarget *des, SctlWork *w, double *wrench, double (*er_out)[3]) {
  int n = spatial_ndof(r);
  if (ctl->law == SPATIAL_LAW_CTC) {
    for (int j = 0; j < r->n_bodies; j++) {
      double er[3];
      rot_error(d, des, j, er);
      memcpy(er_out[j], er, sizeof er_out[j]);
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
    memcpy(wrench, w->load, sizeof(double) * (size_t)n);
  }
  for (int j = 0; j < r->n_bodies; j++) {
    const SpatialGains *g = &gains[j];
    double er[3];
    rot_error(d, des, j, er);
    memcpy(er_out[j], er, sizeof er_out[j]);
    for (int k = 0; k < 3; k++) {
      wrench[6 * j + k] += g->kp[k] * (des->p[j][k] - d->p[j][k]) + g->kd[k] * (des->v[j][k] - d->v[j][k]);
      wrench[6 * j + 3 + k] += g->kp[3 + k] * er[k] + g->kd[3 + k] * (des->w[j][k] - d->w[j][k]);
    }
  }
}

/* tau for the asked wrench with the resolver on the map Wr (row-major for the LP, by columns Wt
 * for the pseudo-inverse, its Gram factor N): the tension LP within w->lo, w->hi, or the
 * least-norm tensions; 1 if the resolver failed. When the one LP
 * finds no tensions for the whole wrench, the LP stage by stage (tension_lp.h, docs/sim.md): a
 * stage whose own wrench is feasible then gets it exactly. */
static int resolve(SctlWork *w, const Robot *r, const double *Wr, const double *Wt, double *N, int *factored,
                   SimResolver resolver, const double *wrench, double *tau, unsigned char *infeasible) {
  int nc = r->n_cables;
  if (resolver != SIM_RESOLVER_FEASIBLE) return min_norm_on(w, Wt, N, factored, nc, wrench, tau) != 0;
  for (int a = 0; a < w->n_rows; a++) w->b[a] = -wrench[w->rows[a]];
  int rc = tlp_solve(w->lp, Wr, w->b, w->lo, w->hi, w->weight, tau);
  if (rc != 0 && w->stages) rc = tlp_stages_solve(w->stages, Wr, w->b, w->lo, w->hi, w->weight, tau);
  *infeasible = rc == 1;
  /* a basic column comes back within GLPK's bound tolerance (1e-7 relative) of its bound, on
   * either side: the box is the resolver's promise, so its nearest point */
  for (int i = 0; rc == 0 && i < nc; i++) tau[i] = fmin(fmax(tau[i], w->lo[i]), w->hi[i]);
  return rc < 0;
}

#define SCTL_NEWTON_MAX 8        /* Newton steps of cable_model robot */
#define SCTL_NEWTON_TOL 1e-10    /* converged: max row error <= this times the largest asked row */
#define SCTL_NEWTON_LAST 1e-7    /* a pseudo-inverse step from within this is the last (below) */
#define SCTL_NEWTON_ACCEPT 1e-6  /* else held to the tension LP's own accuracy (tension_lp.h) */

/* the answer tau of a converged Newton, where the integration's next one starts (outside a look,
 * sctl_warm_start): its catenaries cat, c_mem and wt_mem with D and W of its last evaluation,
 * D^+ of its last step (stepped) */
static void remember(SctlWork *w, int n, int nc, const double *wrench, const double *tau, const CatenarySol *cat,
                     int stepped) {
  w->converged = 1;
  w->cat_last = cat;
  if (!w->warm_on || w->looking) return;
  memcpy(w->tau_mem, tau, sizeof(double) * (size_t)nc);
  memcpy(w->cat_mem, cat, sizeof(CatenarySol) * (size_t)nc);
  w->mem_ok = 1;
  for (int a = 0; a < n; a++) {
    double v = -wrench[a];
    for (int i = 0; i < nc; i++) v += w->D[a * nc + i] * tau[i];
    w->c_mem[a] = v;
    v = 0.0;
    for (int i = 0; i < nc; i++) v += w->W[a * nc + i] * tau[i];
    w->wt_mem[a] = v;
  }
  if (stepped) {
    memcpy(w->Dt_mem, w->Dt, sizeof(double) * (size_t)(nc * w->n_rows));
    memcpy(w->Nd_mem, w->Nd, sizeof(double) * (size_t)(w->n_rows * w->n_rows));
    w->pred_ok = 1;
  }
}

/* cable_model robot: the tensions whose cables, each by its own model, deliver the asked wrench
 * (model/cable_deliver.h), by Newton from the straight-cable solution in tau: each step is the
 * resolver on the linearized map delivered(tau_k) + D (tau - tau_k) = wrench, so the LP keeps its
 * bounds and the pseudo-inverse its least-norm choice. A Newton that does not reach the wrench
 * (slack catenaries, a singular linearized map, the LP out of bounds) keeps its last tensions
 * and sets *infeasible. tau comes in as the start, warm (NULL: cold) its catenaries; an answer
 * within SCTL_NEWTON_TOL sets w->converged and, in a run outside a look, is where the next call
 * starts (sctl_warm_start). A pseudo-inverse step from an iterate within SCTL_NEWTON_LAST is
 * taken as converged without another evaluation (docs/findings.md: on the LAR's catenaries a
 * step leaves at most 5.8e-4 of the error it starts from, so under 5.8e-11). 0 ok; -1 when a
 * catenary did not solve. */
static int robot_cables(const Robot *r, const SpatialData *d, SimResolver resolver, const double *wrench, SctlWork *w,
                        const CatenarySol *warm, double *tau, unsigned char *infeasible) {
  int n = spatial_ndof(r), nc = r->n_cables, bad, cur = 0, pinv = resolver != SIM_RESOLVER_FEASIBLE;
  double scale = 0.0, err = INFINITY;
  w->converged = 0;
  w->cat_last = NULL;
  for (int a = 0; a < w->n_rows; a++) scale = fmax(scale, fabs(wrench[w->rows[a]]));
  for (int k = 0;; k++) {
    if (cdeliver_wrench(r, d, w->W, tau, k ? w->cat[1 - cur] : warm, w->cat[cur], w->dw, w->D, &bad)) return -1;
    w->newton_evals++;
    err = 0.0;
    for (int a = 0; a < w->n_rows; a++) err = fmax(err, fabs(wrench[w->rows[a]] - w->dw[w->rows[a]]));
    if (err <= SCTL_NEWTON_TOL * scale) {
      remember(w, n, nc, wrench, tau, w->cat[cur], k > 0 && pinv);
      return 0;
    }
    if (k == SCTL_NEWTON_MAX || *infeasible) break;
    for (int a = 0; a < n; a++) {
      double v = wrench[a] - w->dw[a];
      for (int i = 0; i < nc; i++) v += w->D[a * nc + i] * tau[i];
      w->rhs[a] = v;
    }
    for (int a = 0; a < w->n_rows; a++)
      for (int i = 0; i < nc; i++) w->Dr[a * nc + i] = -w->D[w->rows[a] * nc + i];
    int factored = 0;
    if (pinv) transpose(w->Dr, w->n_rows, nc, w->Dt);
    if (resolve(w, r, w->Dr, w->Dt, w->Nd, &factored, resolver, w->rhs, tau, infeasible)) break;   /* tau untouched */
    w->newton_steps = k + 1;
    if (pinv && err <= SCTL_NEWTON_LAST * scale) {   /* the last step: its catenaries those before it */
      remember(w, n, nc, wrench, tau, w->cat[cur], 1);
      return 0;
    }
    cur = 1 - cur;
  }
  if (!(err <= SCTL_NEWTON_ACCEPT * scale)) *infeasible = 1;
  return 0;
}

#define SCTL_TAUT 1.25   /* a catenary's least tension under the LP, in T_min of its chord */

/* cable_model robot, the tension LP: a catenary's lower bound at least SCTL_TAUT T_min (the
 * least tension that holds it at this chord): below T_min a winch tension is a slack cable whose
 * end forces no tension moves, and at T_min they move with an infinite slope (dL0/dtau, the
 * fold), so Newton needs the LP's bounds a little above it. 0 ok, -1 if a catenary did not solve. */
static int taut_bounds(const Robot *r, const SpatialData *d, SctlWork *w) {
  int bad;
  if (cdeliver_tmin(r, d, w->dw, &bad)) return -1;
  for (int i = 0; i < r->n_cables; i++) w->lo[i] = fmax(w->lo[i], SCTL_TAUT * w->dw[i]);
  return 0;
}

int sctl_control(const Robot *r, const SpatialData *d, const SpatialGains *gains, const SpatialController *ctl,
                 SimResolver resolver, const double *tau_pre, const SpatialTarget *des, SctlWork *w, SctlOut *out) {
  int nc = r->n_cables, failed = 0;
  size_t np = sizeof(double) * 3 * (size_t)r->n_bodies, nq = sizeof(double) * 4 * (size_t)r->n_bodies;
  if (!w->pose_ok || memcmp(w->p, d->p, np) || memcmp(w->q, d->q, nq)) {
    spatial_static_load(r, d, w->load);
    memcpy(w->p, d->p, np);
    memcpy(w->q, d->q, nq);
    w->pose_ok = 1;
    w->rows_ok = w->cols_ok = w->factored = 0;
  }
  law_wrench(r, d, gains, ctl, des, w, out->wrench, out->err_rot);
  out->infeasible = 0;
  out->held = 0;
  w->newton_steps = w->newton_evals = 0;
  w->converged = 0;
  w->cat_last = NULL;
  int robot = ctl->cable_model == SPATIAL_CABLES_ROBOT && w->n_cat;
  if (resolver == SIM_RESOLVER_FEASIBLE) {
    for (int i = 0; i < nc; i++) {
      const RobotCable *c = &r->cable[i];
      w->lo[i] = fmax(c->tau_min, tau_pre[c->body]);
      w->hi[i] = c->tau_max;
    }
    if (robot && taut_bounds(r, d, w)) return -1;
  }
  if (resolver == SIM_RESOLVER_FEASIBLE || robot) need_rows(w, r, d);
  if (resolver != SIM_RESOLVER_FEASIBLE) need_cols(w, r, d);
  int warm = robot && w->mem_ok;
  if (warm) {   /* from the integration's last answer; where that does not reach the tolerance, cold */
    memcpy(out->tau_cmd, w->tau_mem, sizeof(double) * (size_t)nc);
    if (w->pred_ok && resolver != SIM_RESOLVER_FEASIBLE) {   /* moved by its D^+ to this wrench and pose */
      int factored = 1;
      for (int a = 0; a < spatial_ndof(r); a++) {
        double v = out->wrench[a] + w->c_mem[a] - w->wt_mem[a];
        for (int i = 0; i < nc; i++) v += w->W[a * nc + i] * w->tau_mem[i];
        w->rhs[a] = v;
      }
      min_norm_on(w, w->Dt_mem, w->Nd_mem, &factored, nc, w->rhs, out->tau_cmd);   /* factored: no failure */
    }
    warm = robot_cables(r, d, resolver, out->wrench, w, w->cat_mem, out->tau_cmd, &out->infeasible) == 0 &&
           w->converged;
    out->infeasible = 0;
  }
  if (!warm) {
    failed = resolve(w, r, w->Wr, w->Wt, w->N, &w->factored, resolver, out->wrench, out->tau_cmd, &out->infeasible);
    if (!failed && robot)
      failed = robot_cables(r, d, resolver, out->wrench, w, NULL, out->tau_cmd, &out->infeasible) != 0;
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
