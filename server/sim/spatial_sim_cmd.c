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
  ssim_rk_reset(s);
  return ssim_restart(s);
}


/* what the check below writes that a later result reads: the catenaries' warm start and
 * counters, the lumped lines' last forces, where the last failure was */
typedef struct Kept {
  SpatialPlant cat;
  SpatialLumped lump;
  int cat_fail;
  char ws_msg[sizeof ((SpatialSim *)0)->ws_msg];
} Kept;

/* whether the changed def can go on from the last good state at the current time: its consistent
 * y' there (the restart's), found in a look (ssim_fill_frame's) into scratch before IDA's vectors,
 * the rk grid, the failure or its message are touched, the Kept put back. What it leaves are
 * caches of the pose (kinematics, W) and of the time (disturbances, desired motion: dist_t NaN
 * has them recomputed), which give later results bit for bit as without it. 0 ok; else -1,
 * the restart's message in err. */
static int check_change(SpatialSim *s, char *err, size_t errlen) {
  Kept *k = malloc(sizeof *k);
  if (!k) return snprintf(err, errlen, "out of memory"), -1;
  k->cat = s->cat;
  k->lump = s->lump;
  k->cat_fail = s->cat_fail;
  memcpy(k->ws_msg, s->ws_msg, sizeof k->ws_msg);
  SctlLook look;
  s->dist_t = NAN;
  sctl_look_begin(&s->cw, &look);
  int rc = ssim_consistent_yp(s, s->t, s->y_good, s->yds);
  sctl_look_end(&s->cw, &look);
  s->cat = k->cat;
  s->lump = k->lump;
  s->cat_fail = k->cat_fail;
  memcpy(s->ws_msg, k->ws_msg, sizeof k->ws_msg);
  s->dist_t = NAN;
  free(k);
  if (rc) snprintf(err, errlen, "no consistent initial accelerations at t = %.9g s (singular mass matrix or resolver)", s->t);
  return rc ? -1 : 0;
}

#define CHANGE_LOOP 2   /* apply_change's check: the change moves the closed loop's poles too */

/* a change at the current time: IDA restarts from the last good state; -2 (the caller puts its
 * setting back: then the sim is as it was) when the changed def cannot start there (check), or,
 * under rk2/rk4, when its loop has no stable step (check CHANGE_LOOP: ssim_rk_change), so that a
 * refused command changes nothing */
static int apply_change(SpatialSim *s, int check, char *err, size_t errlen) {
  if (check && check_change(s, err, errlen)) return -2;
  if ((check & CHANGE_LOOP) && ssim_rk_change(s, err, errlen)) return -2;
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
  SpatialGains was = s->def.gains[body];
  s->def.gains[body] = *g;
  int rc = apply_change(s, 1 | CHANGE_LOOP, err, errlen);
  if (rc == -2) s->def.gains[body] = was;
  return rc;
}

int ssim_set_resolver(SpatialSim *s, SimResolver r, char *err, size_t errlen) {
  if (r != SIM_RESOLVER_PINV && r != SIM_RESOLVER_FEASIBLE) return snprintf(err, errlen, "resolver: must be pinv or feasible"), -1;
  SimResolver was = s->def.resolver;
  s->def.resolver = r;
  if (ssim_check_def(&s->def, err, errlen)) {
    s->def.resolver = was;
    return -1;
  }
  int rc = apply_change(s, 1 | CHANGE_LOOP, err, errlen);
  if (rc == -2) s->def.resolver = was;
  return rc;
}

int ssim_set_controller(SpatialSim *s, const SpatialController *c, char *err, size_t errlen) {
  if (ssim_check_controller(&s->def.robot, c, err, errlen)) return -1;
  SpatialController was = s->def.ctrl;
  s->def.ctrl = *c;
  int rc = apply_change(s, 1 | CHANGE_LOOP, err, errlen);
  if (rc == -2) s->def.ctrl = was;
  return rc;
}

int ssim_set_trajectory(SpatialSim *s, const SpatialMove *mv, char *err, size_t errlen) {
  if (ssim_move_check(&s->def.robot, mv, "", err, errlen)) return -1;
  SpatialMove *was = malloc(sizeof *was);   /* 24 kB, off the stack */
  if (!was) return snprintf(err, errlen, "out of memory"), -1;
  *was = s->def.move;
  s->def.move = *mv;
  int rc = apply_change(s, 1 | CHANGE_LOOP, err, errlen);
  if (rc == -2) s->def.move = *was;
  free(was);
  return rc;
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
  Disturbance *slot = &s->def.dist[s->def.n_dist];
  memset(slot, 0, sizeof *slot);
  if (dist_copy(slot, d)) return snprintf(err, errlen, "out of memory"), -1;
  s->def.n_dist++;
  int rc = apply_change(s, 1, err, errlen);
  if (rc == -2) dist_free(&s->def.dist[--s->def.n_dist]);
  return rc;
}

/* checked as the other changes are: without the disturbances the bodies' external wrench is
 * smaller and the lumped nodes' drag explicit, so the check fails only where the state has no
 * consistent y' under any setting, or where a catenary does not solve for its load without the
 * wind's drag (docs/sim.md) */
int ssim_clear_disturbances(SpatialSim *s, char *err, size_t errlen) {
  int n = s->def.n_dist;
  size_t size = sizeof(Disturbance) * (size_t)n;
  Disturbance *was = n ? malloc(size) : NULL;   /* moved aside, their csv rows with them */
  if (n && !was) return snprintf(err, errlen, "out of memory"), -1;
  if (n) memcpy(was, s->def.dist, size);
  memset(s->def.dist, 0, size);
  s->def.n_dist = 0;
  int rc = apply_change(s, 1, err, errlen);
  if (rc == -2) {
    memcpy(s->def.dist, was, size);
    s->def.n_dist = n;
  } else {
    for (int i = 0; i < n; i++) dist_free(&was[i]);
  }
  free(was);
  return rc;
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
