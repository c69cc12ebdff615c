/* Checks of a spatial definition (spatial_sim.h): ssim_check_def and ssim_check_controller,
 * every message naming the scenario field. */
#include "sim/spatial_sim.h"

#include <math.h>
#include <stdio.h>

int ssim_check_def(const SpatialDef *def, char *err, size_t errlen) {
  const Robot *r = &def->robot;
  char msg[256];
  /* a dim-2 robot moves in its plane: its points (robot_check: 2-D in the file) and the move
   * stay in z = 0, rotations about z only */
  for (int j = 0; r->dim == 2 && j < r->n_bodies; j++)
    if (def->move.from[j][2] != 0 || def->move.to[j][2] != 0 || def->move.rot[j][0] != 0 || def->move.rot[j][1] != 0)
      return snprintf(err, errlen, "trajectory.bodies.%s: a dim-2 robot moves in z = 0 about z", r->body[j].name), -1;
  if (robot_check(r, msg, sizeof msg)) return snprintf(err, errlen, "robot: %s", msg), -1;
  if (!(def->move.T > 0) || !isfinite(def->move.T)) return snprintf(err, errlen, "trajectory.duration: must be > 0"), -1;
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
    if (def->dist[i].target == DIST_MICRO && r->n_bodies < 2)
      return snprintf(err, errlen, "disturbances[%d].target: the robot has one body", i), -1;
  }
  if (!(def->rtol > 0) || !(def->atol > 0)) return snprintf(err, errlen, "solver: rtol and atol must be > 0"), -1;
  if (!(def->max_step >= 0)) return snprintf(err, errlen, "solver.max_step: must be >= 0"), -1;
  if (def->max_steps < 1) return snprintf(err, errlen, "solver.max_steps: must be >= 1"), -1;
  if (!(def->duration > 0) || !isfinite(def->duration)) return snprintf(err, errlen, "duration: must be > 0"), -1;
  if (!(def->output_rate > 0) || !isfinite(def->output_rate)) return snprintf(err, errlen, "output_rate: must be > 0"), -1;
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
