/* The changes a client makes to a running spatial closed loop: reset, gains, resolver, controller,
 * disturbances; and what it reads. */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void free_dists(SpatialDef *d) {
  for (int i = 0; i < d->n_dist; i++) dist_free(&d->dist[i]);
  d->n_dist = 0;
}

int ssim_reset(SpatialSim *s) {
  free_dists(&s->def);
  s->def = s->def0;
  s->def.n_dist = 0;
  for (int i = 0; i < s->def0.n_dist; i++) {
    memset(&s->def.dist[i], 0, sizeof s->def.dist[i]);
    if (dist_copy(&s->def.dist[i], &s->def0.dist[i])) {
      snprintf(s->err, sizeof s->err, "out of memory");
      s->failed = s->frame.failed = 1;
      return -1;
    }
    s->def.n_dist = i + 1;
  }
  return ssim_restart(s);
}


/* whether the changed def can go on from the last good state at the current time: its consistent
 * y' there (the restart's), found in a look (ssim_fill_frame's) into scratch before IDA's vectors
 * or the rk grid are touched. 0 ok; else -1, the restart's message in err, and s as in keep (the
 * sim before the change: its def, failure and message, and the caches the look wrote, the
 * catenaries' warm start among them). keep is freed either way. */
static int check_change(SpatialSim *s, SpatialSim *keep, char *err, size_t errlen) {
  SctlLook look;
  s->dist_t = NAN;
  sctl_look_begin(&s->cw, &look);
  int rc = ssim_consistent_yp(s, s->t, s->y_good, s->yds);
  sctl_look_end(&s->cw, &look);
  if (rc) {
    snprintf(err, errlen, "no consistent initial accelerations at t = %.9g s (singular mass matrix or resolver)", s->t);
    *s = *keep;
  } else {   /* the restart solves the catenaries from where the integration left them, as without the check */
    s->cat = keep->cat;
    s->lump = keep->lump;
    s->cat_fail = keep->cat_fail;
  }
  free(keep);
  return rc ? -1 : 0;
}

/* a copy of the sim before a change (check_change), or NULL with a message */
static SpatialSim *keep_sim(const SpatialSim *s, char *err, size_t errlen) {
  SpatialSim *keep = malloc(sizeof *keep);
  if (!keep) snprintf(err, errlen, "out of memory");
  else *keep = *s;
  return keep;
}

/* a change at the current time: IDA restarts from the last good state; refused (-2, s as it was)
 * when the changed def cannot start there, so that a refused command changes nothing */
static int apply_change(SpatialSim *s, SpatialSim *keep, char *err, size_t errlen) {
  if (keep && check_change(s, keep, err, errlen)) return -2;
  s->failed = 0;
  s->err[0] = '\0';
  s->dist_t = NAN;
  s->tout = NAN;
  if (ssim_restart_ida(s)) {
    s->failed = s->frame.failed = 1;
    snprintf(err, errlen, "%s", s->err);
    return -1;
  }
  ssim_fill_frame(s);
  return 0;
}

int ssim_set_gains(SpatialSim *s, int body, const SpatialGains *g, char *err, size_t errlen) {
  if (body < 0 || body >= s->nb) return snprintf(err, errlen, "stage: the robot has no body %d", body), -1;
  for (int k = 0; k < 6; k++)
    if (!isfinite(g->kp[k]) || !isfinite(g->kd[k]) || g->kp[k] < 0 || g->kd[k] < 0)
      return snprintf(err, errlen, "%s: gains must be finite and >= 0", !isfinite(g->kp[k]) || g->kp[k] < 0 ? "kp" : "kd"), -1;
  SpatialSim *keep = keep_sim(s, err, errlen);
  if (!keep) return -1;
  s->def.gains[body] = *g;
  return apply_change(s, keep, err, errlen);
}

int ssim_set_resolver(SpatialSim *s, SimResolver r, char *err, size_t errlen) {
  if (r != SIM_RESOLVER_PINV && r != SIM_RESOLVER_FEASIBLE) return snprintf(err, errlen, "resolver: must be pinv or feasible"), -1;
  SimResolver was = s->def.resolver;
  s->def.resolver = r;
  int bad = ssim_check_def(&s->def, err, errlen);
  s->def.resolver = was;
  if (bad) return -1;
  SpatialSim *keep = keep_sim(s, err, errlen);
  if (!keep) return -1;
  s->def.resolver = r;
  return apply_change(s, keep, err, errlen);
}

int ssim_set_controller(SpatialSim *s, const SpatialController *c, char *err, size_t errlen) {
  if (ssim_check_controller(&s->def.robot, c, err, errlen)) return -1;
  SpatialSim *keep = keep_sim(s, err, errlen);
  if (!keep) return -1;
  s->def.ctrl = *c;
  return apply_change(s, keep, err, errlen);
}

int ssim_set_trajectory(SpatialSim *s, const SpatialMove *mv, char *err, size_t errlen) {
  if (ssim_move_check(&s->def.robot, mv, "", err, errlen)) return -1;
  SpatialSim *keep = keep_sim(s, err, errlen);
  if (!keep) return -1;
  s->def.move = *mv;
  return apply_change(s, keep, err, errlen);
}

int ssim_add_disturbance(SpatialSim *s, const Disturbance *d, char *err, size_t errlen) {
  if (s->def.n_dist >= SIM_MAX_DIST) return snprintf(err, errlen, "disturbances: at most %d at once", SIM_MAX_DIST), -1;
  if (dist_check(d, err, errlen)) return -1;
  if (d->target >= s->nb) return snprintf(err, errlen, "target: body %d, the robot has %d", d->target, s->nb), -1;
  if (d->kind != DIST_WIND && d->six != (s->def.robot.dim == 3))
    return snprintf(err, errlen, "F: a dim-%d robot takes %s", s->def.robot.dim, d->six ? "[fx, fy, tau]" : "[fx, fy, fz, mx, my, mz]"), -1;
  for (int k = 0; k < dist_axes(d); k++)
    if (fabs(d->F[k]) > s->def.force_limit)
      return snprintf(err, errlen, "F: |%g| beyond the force limit %g", d->F[k], s->def.force_limit), -1;
  SpatialSim *keep = keep_sim(s, err, errlen);
  if (!keep) return -1;
  Disturbance *slot = &s->def.dist[s->def.n_dist];
  memset(slot, 0, sizeof *slot);
  if (dist_copy(slot, d)) {
    free(keep);
    return snprintf(err, errlen, "out of memory"), -1;
  }
  s->def.n_dist++;
  Disturbance added = *slot;   /* its own copy of the rows, freed when the change is refused */
  int rc = apply_change(s, keep, err, errlen);
  if (rc == -2) dist_free(&added);
  return rc;
}

void ssim_clear_disturbances(SpatialSim *s) {
  char err[sizeof s->err];
  free_dists(&s->def);
  apply_change(s, NULL, err, sizeof err);
}

const SpatialFrame *ssim_frame(const SpatialSim *s) { return &s->frame; }

int ssim_start_state(const SpatialSim *s, double *offset_m, double *tau) {
  if (!s->cat.n_cat && !s->lump.n) return 0;
  memcpy(offset_m, s->start_offset, sizeof(double) * (size_t)s->nb);
  memcpy(tau, s->start_tau, sizeof(double) * (size_t)s->def.robot.n_cables);
  return 1;
}
int ssim_start_residual(const SpatialSim *s, double *bodies, double *nodes) {
  if (!s->cat.n_cat && !s->lump.n) return 0;
  *bodies = s->start_res[0];
  *nodes = s->start_res[1];
  return 1;
}
const SpatialDef *ssim_def(const SpatialSim *s) { return &s->def; }
const char *ssim_error(const SpatialSim *s) { return s->err; }
