/* Open-loop inverse dynamics (paper §5.1, Fig. 8): F_t from the residual with the actuators
 * off, tau_t = -(J_t^T)^+ F_t through the LAPACK resolver; with and without limb inertia. */
#include "sim/inverse.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int inverse_init(Inverse *inv, const SimDef *def, char *err, size_t errlen) {
  ModelParams rigid;
  memset(inv, 0, sizeof *inv);
  if (sim_check_def(def, err, errlen)) return -1;
  if (resolver_init(&inv->rw)) {
    snprintf(err, errlen, "resolver: LAPACK workspace query failed");
    return -1;
  }
  inv->def = def;
  model_init(&inv->model, &def->params);
  rigid = def->params;
  rigid.rho_M = 0.0;
  rigid.rho_m = 0.0;
  model_init(&inv->rigid, &rigid);
  return 0;
}

void inverse_disturbance(const SimDef *def, double t, double F_ext[MODEL_NQ]) {
  memset(F_ext, 0, sizeof(double) * MODEL_NQ);
  for (int i = 0; i < def->n_dist; i++) {
    const Disturbance *dist = &def->dist[i];
    double F[3];
    int off = dist->target == DIST_MICRO ? 3 : 0;
    dist_eval(dist, t, F);
    for (int k = 0; k < 3; k++) F_ext[off + k] += F[k];
  }
}

int inverse_state(const Model *m, ModelData *d, const double F_ext[MODEL_NQ], ResolverWork *w,
                  double F_t[MODEL_NQ], double tau[MODEL_NT], double J_t[MODEL_NT * MODEL_NQ]) {
  double J_local[MODEL_NT * MODEL_NQ], *J = J_t ? J_t : J_local;
  // eq (89) with the actuators off: every inertial and external term of (83)-(88)
  model_residual(m, d, NULL, F_ext, F_ext ? F_ext + 3 : NULL, F_t);
  model_total_jacobian(d, J);
  return resolver_min_norm(w, J, F_t, tau);
}

/* counts the SVD fallbacks of one resolve; -1 stays -1 */
static int tally(int rc, int *svd) {
  if (rc == 1) (*svd)++;
  return rc < 0 ? -1 : 0;
}

int inverse_sample(Inverse *inv, double t, InverseSample *out) {
  ModelData *d = &inv->d;
  const double *F_ext = out->F_ext;
  out->t = t;
  out->svd_used = 0;
  traj_eval(&inv->def->traj, t, out->q, out->qd, out->qdd);
  inverse_disturbance(inv->def, t, out->F_ext);
  memcpy(d->q, out->q, sizeof d->q);
  memcpy(d->qd, out->qd, sizeof d->qd);
  memcpy(d->qdd, out->qdd, sizeof d->qdd);

  /* Kinematics, velocities and accelerations depend on the geometry only, which both models
   * share: one pass serves both. The rigid model goes first so d ends with the full model's
   * limb forces. */
  model_kinematics(&inv->model, d);
  model_velocity(&inv->model, d);
  model_dynamics(&inv->rigid, d, NULL, NULL, NULL, out->F_t_rigid);
  model_dynamics(&inv->model, d, NULL, NULL, NULL, out->F_t);
  // r is affine in F_ext with slope -1, eq (89)
  for (int k = 0; k < MODEL_NQ; k++) out->F_t_dist[k] = out->F_t[k] - F_ext[k];
  model_total_jacobian(d, inv->J_t);

  if (tally(resolver_min_norm(&inv->rw, inv->J_t, out->F_t, out->tau), &out->svd_used) ||
      tally(resolver_min_norm(&inv->rw, inv->J_t, out->F_t_rigid, out->tau_rigid), &out->svd_used) ||
      tally(resolver_min_norm(&inv->rw, inv->J_t, out->F_t_dist, out->tau_dist), &out->svd_used))
    return -1;
  return 0;
}

void inverse_study_init(InverseStudy *st) {
  memset(st, 0, sizeof *st);
}

static void peak(double *p, double v) {
  if (fabs(v) > *p) *p = fabs(v);
}

static int pushes(const double tau[MODEL_NT]) {
  for (int i = 0; i < MODEL_NT; i++)
    if (tau[i] < -INVERSE_PUSH_TOL) return 1;
  return 0;
}

void inverse_study_add(InverseStudy *st, const InverseSample *s) {
  for (int stage = 0; stage < 2; stage++) {
    for (int j = 0; j < 3; j++) {
      int k = 3 * stage + j;
      peak(&st->F_peak[stage][j], s->F_t[k]);
      peak(&st->F_peak_no_limb[stage][j], s->F_t_rigid[k]);
      peak(&st->limb_diff_peak[stage][j], s->F_t[k] - s->F_t_rigid[k]);
      peak(&st->F_peak_dist[stage][j], s->F_t_dist[k]);
    }
    for (int i = 0; i < MODEL_NC; i++) {
      int k = MODEL_NC * stage + i;
      peak(&st->tau_peak[stage][i], s->tau[k]);
      peak(&st->tau_peak_no_limb[stage][i], s->tau_rigid[k]);
      peak(&st->tau_peak_dist[stage][i], s->tau_dist[k]);
    }
  }
  st->push += pushes(s->tau);
  st->push_dist += pushes(s->tau_dist);
  st->svd_used += s->svd_used;
  st->n++;
}

/* a / b, NaN when b is zero */
static double ratio(double a, double b) {
  return b > 0.0 ? a / b : NAN;
}

void inverse_study_finish(InverseStudy *st) {
  for (int stage = 0; stage < 2; stage++)
    for (int j = 0; j < 3; j++) {
      st->limb_share[stage][j] = ratio(st->limb_diff_peak[stage][j], st->F_peak[stage][j]);
      st->dist_share[stage][j] = ratio(st->F_peak[stage][j], st->F_peak_dist[stage][j]);
    }
  st->push_fraction = ratio((double)st->push, (double)st->n);
  st->push_fraction_dist = ratio((double)st->push_dist, (double)st->n);
}

long inverse_n_samples(double duration, double rate) {
  if (!isfinite(duration) || !isfinite(rate) || duration < 0 || rate <= 0) return 0;
  return (long)floor(duration * rate + 1e-9) + 1;
}

int inverse_run(Inverse *inv, double rate, long n, InverseSample *samples, InverseStudy *st,
                long *failed_k) {
  InverseSample local;
  if (st) inverse_study_init(st);
  for (long k = 0; k < n; k++) {
    InverseSample *s = samples ? &samples[k] : &local;
    if (inverse_sample(inv, (double)k / rate, s)) {
      if (failed_k) *failed_k = k;
      return -1;
    }
    if (st) inverse_study_add(st, s);
  }
  if (st) inverse_study_finish(st);
  return 0;
}
