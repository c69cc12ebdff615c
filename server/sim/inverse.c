/* Open-loop inverse dynamics (paper §5.1, Fig. 8) on the generic model: F_t from the residual
 * with the cables off, tau_t = -W^+ F_t by the pseudo-inverse (its SVD at a singular pose); with
 * and without the cables' inertia. */
#include "sim/inverse.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

int inverse_init(Inverse *inv, const SpatialDef *def, char *err, size_t errlen) {
  memset(inv, 0, sizeof *inv);
  if (ssim_check_def(def, err, errlen)) return -1;
  inv->def = def;
  inv->rigid = def->robot;
  for (int i = 0; i < inv->rigid.n_cables; i++) inv->rigid.cable[i].rho = 0.0;
  inv->n_rows = spatial_dof_rows(&def->robot, inv->rows);
  inv->per_body = inv->n_rows / def->robot.n_bodies;
  return 0;
}

int inverse_min_norm_svd(Inverse *inv, const SpatialData *d, const double *F, double *tau) {
  const Robot *r = &inv->def->robot;
  int n = inv->n_rows, nc = r->n_cables, ld = n > nc ? n : nc;
  double *Wfull = inv->Wfull;
  lapack_int rank = 0;
  spatial_wrench_matrix(r, d, Wfull);
  for (int a = 0; a < n; a++) {
    for (int i = 0; i < nc; i++) inv->W[a + n * i] = Wfull[nc * inv->rows[a] + i];
    inv->rhs[a] = -F[inv->rows[a]];
  }
  for (int i = n; i < ld; i++) inv->rhs[i] = 0.0;
  if (LAPACKE_dgelsd(LAPACK_COL_MAJOR, n, nc, 1, inv->W, n, inv->rhs, ld, inv->sv, 1e-12, &rank) != 0) return -1;
  memcpy(tau, inv->rhs, sizeof(double) * (size_t)nc);
  return 0;
}

int inverse_min_norm(Inverse *inv, const SpatialData *d, const double *F, double *tau) {
  if (sctl_min_norm(&inv->def->robot, d, F, &inv->w, tau) == 0) return 0;
  return inverse_min_norm_svd(inv, d, F, tau) == 0 ? 1 : -1;
}

/* counts the SVD fallbacks of one resolve; -1 stays -1 */
static int tally(int rc, int *svd) {
  if (rc == 1) (*svd)++;
  return rc < 0 ? -1 : 0;
}

int inverse_sample(Inverse *inv, double t, InverseSample *out) {
  const Robot *r = &inv->def->robot;
  SpatialData *d = &inv->d;
  SpatialTarget g;
  double F_ext[ROBOT_MAX_DOF], F[ROBOT_MAX_DOF], Fr[ROBOT_MAX_DOF], Fd[ROBOT_MAX_DOF];
  int n = spatial_ndof(r);
  out->t = t;
  out->svd_used = 0;
  ssim_desired(inv->def, t, &g);
  ssim_disturbances(inv->def, t, F_ext);
  memset(d, 0, sizeof *d);
  memcpy(d->p, g.p, sizeof d->p);
  memcpy(d->q, g.q, sizeof d->q);
  memcpy(d->v, g.v, sizeof d->v);
  memcpy(d->w, g.w, sizeof d->w);
  memcpy(d->a, g.a, sizeof d->a);
  memcpy(d->alpha, g.alpha, sizeof d->alpha);
  /* Kinematics and velocities depend on the geometry only, which both robots share: one pass
   * serves both. The rigid robot goes first so d ends with the full one's cable forces. */
  spatial_kinematics(r, d);
  spatial_velocity(r, d);
  spatial_residual(&inv->rigid, d, NULL, NULL, Fr);
  spatial_residual(r, d, NULL, NULL, F);
  // r is affine in F_ext with slope -1, eq (89)
  for (int a = 0; a < n; a++) Fd[a] = F[a] - F_ext[a];
  if (tally(inverse_min_norm(inv, d, F, out->tau), &out->svd_used) ||
      tally(inverse_min_norm(inv, d, Fr, out->tau_rigid), &out->svd_used) ||
      tally(inverse_min_norm(inv, d, Fd, out->tau_dist), &out->svd_used))
    return -1;
  for (int a = 0; a < inv->n_rows; a++) {
    int k = inv->rows[a];
    out->F_ext[a] = F_ext[k];
    out->F_t[a] = F[k];
    out->F_t_rigid[a] = Fr[k];
    out->F_t_dist[a] = Fd[k];
  }
  return 0;
}

void inverse_study_init(InverseStudy *st) {
  memset(st, 0, sizeof *st);
}

static void peak(double *p, double v) {
  if (fabs(v) > *p) *p = fabs(v);
}

static int pushes(const double *tau, int nc) {
  for (int i = 0; i < nc; i++)
    if (tau[i] < -INVERSE_PUSH_TOL) return 1;
  return 0;
}

void inverse_study_add(const Inverse *inv, InverseStudy *st, const InverseSample *s) {
  int nc = inv->def->robot.n_cables;
  for (int a = 0; a < inv->n_rows; a++) {
    peak(&st->F_peak[a], s->F_t[a]);
    peak(&st->F_peak_no_limb[a], s->F_t_rigid[a]);
    peak(&st->limb_diff_peak[a], s->F_t[a] - s->F_t_rigid[a]);
    peak(&st->F_peak_dist[a], s->F_t_dist[a]);
  }
  for (int i = 0; i < nc; i++) {
    peak(&st->tau_peak[i], s->tau[i]);
    peak(&st->tau_peak_no_limb[i], s->tau_rigid[i]);
    peak(&st->tau_peak_dist[i], s->tau_dist[i]);
  }
  st->push += pushes(s->tau, nc);
  st->push_dist += pushes(s->tau_dist, nc);
  st->svd_used += s->svd_used;
  st->n++;
}

/* a / b, NaN when b is zero */
static double ratio(double a, double b) {
  return b > 0.0 ? a / b : NAN;
}

void inverse_study_finish(const Inverse *inv, InverseStudy *st) {
  for (int a = 0; a < inv->n_rows; a++) {
    st->limb_share[a] = ratio(st->limb_diff_peak[a], st->F_peak[a]);
    st->dist_share[a] = ratio(st->F_peak[a], st->F_peak_dist[a]);
  }
  st->push_fraction = ratio((double)st->push, (double)st->n);
  st->push_fraction_dist = ratio((double)st->push_dist, (double)st->n);
}

long inverse_n_samples(double duration, double rate) {
  if (!isfinite(duration) || !isfinite(rate) || duration < 0 || rate <= 0) return 0;
  return (long)floor(duration * rate + 1e-9) + 1;
}

int inverse_run(Inverse *inv, double rate, long n, InverseSample *samples, InverseStudy *st, long *failed_k) {
  InverseSample local;
  if (st) inverse_study_init(st);
  for (long k = 0; k < n; k++) {
    InverseSample *s = samples ? &samples[k] : &local;
    if (inverse_sample(inv, (double)k / rate, s)) {
      if (failed_k) *failed_k = k;
      return -1;
    }
    if (st) inverse_study_add(inv, st, s);
  }
  if (st) inverse_study_finish(inv, st);
  return 0;
}
