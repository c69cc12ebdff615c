/* The spatial closed loop's state of t = 0 (issue 21: the closed loop's equilibrium near the
 * desired start pose when a robot has catenary cables). */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void  ssim_fill_stats(SpatialSim *s);

/* the state of body j at rest at the desired pose of t = 0 moved by dx (its 6 rows: dp, rotation
 * vector) */
static void moved_state(const SpatialSim *s, int j, const double *dx, double *yj) {
  double dq[4], p[3], q[4];
  spatial_quat_from_rotvec(dx + 3, dq);
  for (int k = 0; k < 3; k++) p[k] = s->target.p[j][k] + dx[k];
  spatial_quat_mul(dq, s->target.q[j], q);
  ssim_rest_state(s, p, q, yj);
}

/* the static rows at pose x (per body, the moving rows of [dp, rotation vector] from the desired
 * pose of t = 0), at rest, with the controller's tensions */
static int static_rows(void *user, const double *x, double *fx) {
  SpatialSim *s = user;
  double *y = s->ys, *ydot = s->yds, *res = s->rs;
  memset(y, 0, sizeof(double) * (size_t)s->ny);
  memset(ydot, 0, sizeof(double) * (size_t)s->ny);
  int nr = s->ndof * s->nb;
  double dx[ROBOT_MAX_DOF] = {0};
  for (int k = 0; k < nr; k++) dx[s->rows[k]] = x[k];
  for (int j = 0; j < s->nb; j++) moved_state(s, j, dx + 6 * j, y + s->nyb * j);
  if (s->nw) {   /* the winches at rest deliver what is commanded */
    if (ssim_control_at(s, 0.0, y)) return 1;
    for (int k = 0; k < s->nw; k++) y[s->nyb * s->nb + k] = s->co.tau[s->wcab[k]];
  }
  if (s->lump.n) {   /* the lumped lines at rest for these ends and tensions, from the last ones */
    if (ssim_control_at(s, 0.0, y)) return 1;
    if (slump_relax(&s->lump, &s->def.robot, &s->d, s->tau_app, s->def.dist, s->def.n_dist, 0.0, s->y_good)) return 1;
    memcpy(y + s->ylump, s->y_good + s->ylump, sizeof(double) * (size_t)s->lump.nstate);
  }
  if (ssim_eval(s, 0.0, y, ydot, res)) return 1;
  for (int k = 0; k < nr; k++) fx[k] = res[s->nyb * (k / s->ndof) + s->npose + k % s->ndof];
  return 0;
}

/* the start's Newton on the catenary twin of a robot with lumped cables (each lumped cable the
 * catenary of its EA, weight and wind): the first guess of the lumped lines' own Newton where that
 * one does not converge from the desired pose (issue 22: at rest a lumped line is its catenary to
 * 0.13 % at N = 20) */
static int twin_newton(SpatialSim *s, int nr, double *x, const double *h, double ftol) {
  static const double zero[ROBOT_MAX_DOF];
  Robot *keep = malloc(sizeof *keep);
  SpatialPlant *cat = malloc(sizeof *cat);
  if (!keep || !cat) {
    free(keep);
    free(cat);
    return -1;
  }
  *keep = s->def.robot;
  *cat = s->cat;
  int n_lump = s->lump.n;
  for (int i = 0; i < s->def.robot.n_cables; i++)
    if (s->def.robot.cable[i].model == ROBOT_CABLE_LUMPED) s->def.robot.cable[i].model = ROBOT_CABLE_CATENARY;
  splant_init(&s->cat, &s->def.robot);
  s->lump.n = 0;
  memcpy(x, zero, sizeof(double) * (size_t)nr);
  int rc = splant_newton(nr, x, h, ftol, static_rows, s);
  s->def.robot = *keep;
  s->cat = *cat;
  s->lump.n = n_lump;
  s->kin_ok = 0;
  free(keep);
  free(cat);
  return rc;
}

/* the state of t = 0: at rest on the trajectory; with catenary cables at the pose near it where
 * the controller and the real cables balance the loads of t = 0 (issue 21) */
static int start_pose(SpatialSim *s, char *err, size_t errlen) {
  ssim_desired(&s->def, 0.0, &s->target);
  memset(s->y_good, 0, sizeof(double) * (size_t)s->ny);
  for (int j = 0; j < s->nb; j++) ssim_rest_state(s, s->target.p[j], s->target.q[j], s->y_good + s->nyb * j);
  s->dist_t = NAN;
  s->cat_fail = 0;
  s->cat.warm = 0;
  sctl_warm_start(&s->cw);   /* the controller's cable-model Newton: from its own last answer on */
  s->cat.iters_max = 0;
  s->lump.relax_fail = 0;
  s->lump.starting = 1;
  memset(s->lump.floor, 0, sizeof s->lump.floor);
  for (int k = s->ylump; k < s->ylump + s->lump.nstate; k++) s->y_good[k] = NAN;   /* the catenaries start the relaxation */
  if (!s->cat.n_cat && !s->lump.n) return 0;
  int nr = s->ndof * s->nb;
  double x[ROBOT_MAX_DOF] = {0}, h[ROBOT_MAX_DOF], f[ROBOT_MAX_DOF], scale = 0.0;
  for (int k = 0; k < nr; k++) h[k] = s->rows[k] % 6 < 3 ? 1e-6 : 1e-8;
  if (static_rows(s, x, f)) {
    if (s->cat_fail) return snprintf(err, errlen, "start: the catenary of cables[%d] did not solve", s->cat_fail - 1), -1;
    if (s->lump.relax_fail)
      return snprintf(err, errlen, "start: the lumped line of cables[%d] found no rest", s->lump.relax_fail - 1), -1;
    return snprintf(err, errlen, "start: the controller failed at the desired pose"), -1;
  }
  for (int j = 0; j < s->nb; j++) scale = fmax(scale, s->def.robot.body[j].mass * 10.0);
  int rc = splant_newton(nr, x, h, 1e-9 * scale, static_rows, s);
  if (rc && s->lump.n && !twin_newton(s, nr, x, h, 1e-9 * scale)) rc = splant_newton(nr, x, h, 1e-9 * scale, static_rows, s);
  if (rc) return snprintf(err, errlen, "start: no equilibrium of the closed loop near the desired pose of t = 0 (Newton)"), -1;
  double dx[ROBOT_MAX_DOF] = {0};
  for (int k = 0; k < nr; k++) dx[s->rows[k]] = x[k];
  for (int j = 0; j < s->nb; j++) {
    moved_state(s, j, dx + 6 * j, s->y_good + s->nyb * j);
    s->start_offset[j] = sqrt(dx[6 * j] * dx[6 * j] + dx[6 * j + 1] * dx[6 * j + 1] + dx[6 * j + 2] * dx[6 * j + 2]);
  }
  static_rows(s, x, f);
  memcpy(s->start_tau, s->co.tau, sizeof s->start_tau);
  s->start_res[0] = s->start_res[1] = 0.0;   /* the equilibrium's residual: body rows, node rows */
  for (int k = 0; k < nr; k++) s->start_res[0] = fmax(s->start_res[0], fabs(f[k]));
  for (int k = s->ylump; k < s->ylump + s->lump.nstate; k++) s->start_res[1] = fmax(s->start_res[1], fabs(s->rs[k]));
  return 0;
}

int ssim_start_pose(SpatialSim *s, char *err, size_t errlen) {
  int rc = start_pose(s, err, errlen);
  s->lump.starting = 0;   /* from t = 0 a slack line's winch pays out freely */
  return rc;
}
