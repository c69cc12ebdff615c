/* The definition side of the spatial closed loop (spatial_sim.h): the disturbance wrenches at a
 * time, the checks of a SpatialDef, and the body-named
 * definition of a planar one. */
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void ssim_disturbances(const SpatialDef *def, double t, double *F_ext) {
  memset(F_ext, 0, sizeof(double) * (size_t)spatial_ndof(&def->robot));
  /* [fx, fy, tau] on rows x, y, about z; a full wrench on all six */
  static const int planar_rows[3] = {0, 1, 5}, full_rows[6] = {0, 1, 2, 3, 4, 5};
  for (int i = 0; i < def->n_dist; i++) {
    double F[DIST_MAX_AXES];
    const Disturbance *d = &def->dist[i];
    const int *rows = d->six ? full_rows : planar_rows;
    dist_eval(d, t, F);
    for (int k = 0; k < dist_axes(d); k++) F_ext[6 * d->target + rows[k]] += F[k];
  }
}

int ssim_check_def(const SpatialDef *def, char *err, size_t errlen) {
  const Robot *r = &def->robot;
  char msg[256];
  if (robot_check(r, msg, sizeof msg)) return snprintf(err, errlen, "robot: %s", msg), -1;
  if (ssim_move_check(r, &def->move, "trajectory.", err, errlen)) return -1;
  for (int j = 0; j < r->n_bodies; j++) {
    for (int k = 0; k < 6; k++)
      if (!(def->gains[j].kp[k] >= 0) || !(def->gains[j].kd[k] >= 0) || !isfinite(def->gains[j].kp[k]) ||
          !isfinite(def->gains[j].kd[k]))
        return snprintf(err, errlen, "gains.%s: kp and kd must be finite and >= 0", r->body[j].name), -1;
    if (!isfinite(def->tau_pre[j])) return snprintf(err, errlen, "tau_min.%s: not finite", r->body[j].name), -1;
  }
  for (int i = 0; i < r->n_cables; i++)
    if (def->resolver == SIM_RESOLVER_FEASIBLE && !(fmax(r->cable[i].tau_min, def->tau_pre[r->cable[i].body]) < r->cable[i].tau_max))
      return snprintf(err, errlen, "tau_min.%s: must be below the tension limit of cables[%d]", r->body[r->cable[i].body].name, i), -1;
  for (int i = 0; i < def->n_dist; i++) {
    if (dist_check(&def->dist[i], msg, sizeof msg)) return snprintf(err, errlen, "disturbances[%d].%s", i, msg), -1;
    if (def->dist[i].target >= r->n_bodies)
      return snprintf(err, errlen, "disturbances[%d].target: body %d, the robot has %d", i, def->dist[i].target, r->n_bodies), -1;
    if (def->dist[i].kind != DIST_WIND && def->dist[i].six != (r->dim == 3))   /* a wind is a velocity */
      return snprintf(err, errlen, "disturbances[%d].F: a dim-%d robot takes %s", i, r->dim,
                      r->dim == 3 ? "[fx, fy, fz, mx, my, mz]" : "[fx, fy, tau]"), -1;
  }
  SimRunLimits run = {def->duration, def->output_rate, def->rtol, def->atol, def->max_step, def->max_steps, def->method, def->dt};
  if (sim_check_run(&run, msg, sizeof msg)) {
    /* the solver's fields are under "solver" in a scenario */
    int solver = strncmp(msg, "duration", 8) != 0 && strncmp(msg, "output_rate", 11) != 0;
    return snprintf(err, errlen, "%s%s", solver ? "solver." : "", msg), -1;
  }
  if (!(def->force_limit > 0) || !isfinite(def->force_limit)) return snprintf(err, errlen, "force_limit: must be > 0"), -1;
  if (def->end_mode != SIM_END_HOLD && def->end_mode != SIM_END_RESTART) return snprintf(err, errlen, "end: must be hold or restart"), -1;
  return ssim_check_controller(r, &def->ctrl, err, errlen);
}

int ssim_check_controller(const Robot *r, const SpatialController *c, char *err, size_t errlen) {
  if (c->law != SPATIAL_LAW_PD && c->law != SPATIAL_LAW_PD_FF && c->law != SPATIAL_LAW_CTC)
    return snprintf(err, errlen, "controller.law: must be pd, pd_ff or ctc"), -1;
  if (c->law != SPATIAL_LAW_CTC) return 0;
  int rows[ROBOT_MAX_DOF], n = spatial_dof_rows(r, rows);
  for (int a = 0; a < n; a++) {
    int j = rows[a] / 6, k = rows[a] % 6;
    if (!(c->omega_n[j][k] > 0) || !isfinite(c->omega_n[j][k]))
      return snprintf(err, errlen, "controller.omega_n.%s: must be finite and > 0", r->body[j].name), -1;
    if (!(c->zeta[j][k] >= 0) || !isfinite(c->zeta[j][k]))
      return snprintf(err, errlen, "controller.zeta.%s: must be finite and >= 0", r->body[j].name), -1;
  }
  return 0;
}

/* the planar short form's fields to the body-named ones (docs/scenario.md) */
int ssim_def_from_planar(const SimDef *p, SpatialDef *out, char *err, size_t errlen) {
  const Trajectory *tr = &p->traj;
  memset(out, 0, sizeof *out);
  snprintf(out->name, sizeof out->name, "%s", p->name);
  robot_from_params(&p->params, &out->robot);
  /* the waypoints of bodies 0 and 1: [x, y] in z = 0, the angle about z */
  out->move.n = tr->n;
  for (int i = 0; i < tr->n; i++) {
    out->move.t[i] = tr->w[i].t;
    for (int j = 0; j < 2; j++) {
      const double *X = j ? tr->w[i].x : tr->w[i].X;
      out->move.p[i][j][0] = X[0];
      out->move.p[i][j][1] = X[1];
      out->move.rot[i][j][2] = X[2];
    }
  }
  for (int j = 0; j < 2; j++) {
    for (int k = 0; k < 3; k++) {
      out->gains[j].kp[k < 2 ? k : 5] = p->gains[j].kp[k];
      out->gains[j].kd[k < 2 ? k : 5] = p->gains[j].kd[k];
    }
    out->tau_pre[j] = p->tau_min[j];
  }
  for (int i = 0; i < p->n_dist; i++) {
    if (dist_copy(&out->dist[i], &p->dist[i])) {
      for (int k = 0; k < i; k++) dist_free(&out->dist[k]);
      return snprintf(err, errlen, "out of memory"), -1;
    }
  }
  out->n_dist = p->n_dist;
  out->resolver = p->resolver;
  /* the solver keys */
  out->rtol = p->rtol, out->atol = p->atol, out->max_step = p->max_step, out->max_steps = p->max_steps;
  out->method = p->method, out->dt = p->dt;
  out->duration = p->duration;
  out->output_rate = p->output_rate;
  out->end_mode = p->end_mode;
  out->force_limit = p->force_limit;
  return 0;
}

/* the inverse of ssim_def_from_planar for what a run changes (docs/scenario.md, "Short form") */
void ssim_def_to_planar(const SpatialDef *d, SimDef *view) {
  Trajectory *tr = &view->traj;
  tr->n = d->move.n;
  for (int i = 0; i < d->move.n; i++) {
    tr->w[i].t = d->move.t[i];
    for (int j = 0; j < 2; j++) {
      double *X = j ? tr->w[i].x : tr->w[i].X;
      X[0] = d->move.p[i][j][0];
      X[1] = d->move.p[i][j][1];
      X[2] = d->move.rot[i][j][2];
    }
  }
  for (int j = 0; j < 2; j++) {
    for (int k = 0; k < 3; k++) {
      view->gains[j].kp[k] = d->gains[j].kp[k < 2 ? k : 5];
      view->gains[j].kd[k] = d->gains[j].kd[k < 2 ? k : 5];
    }
    view->tau_min[j] = d->tau_pre[j];
  }
  view->n_dist = d->n_dist;
  memcpy(view->dist, d->dist, sizeof d->dist[0] * (size_t)d->n_dist);
  view->resolver = d->resolver;
}
