/* The spatial closed loop linearized at rest at its start state (spatial_sim.h, ssim_linearize),
 * by central differences of the run's own equations: the simulator of the scenario without
 * disturbances, its start state y0 (on catenary tethers the closed loop's own equilibrium near
 * the desired pose), and at each perturbed state the rates y' that its residual F(t, y, y') = 0
 * gives (ssim_consistent_yp: the body accelerations from M [a; alpha] = -(h + cable forces),
 * the cable forces those of the robot's own cable models, the winch states' rates from their
 * lag). The minimal state is z = [x, x', tau_s]: the degrees of freedom (per body dp and the
 * world rotation vector of q = exp(dtheta) q_0 in 3-D; dx, dy, dphi in 2-D), their rates, and
 * the winches' delivered tensions; so every law, resolver, cable model and winch of the run is
 * in A. The 3-D form of eqs (89) with the paper's control law (Fig. 15). */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* y of z around y0 */
static void state_of(const SpatialSim *s, const double *y0, const double *z, double *y) {
  int n = s->ndof * s->nb;
  memcpy(y, y0, sizeof(double) * (size_t)s->ny);
  for (int j = 0; j < s->nb; j++) {
    const double *x = z + s->ndof * j, *xd = z + n + s->ndof * j;
    double *yj = y + s->nyb * j;
    if (s->nyb == NYB2) {
      for (int k = 0; k < 3; k++) yj[k] += x[k], yj[3 + k] += xd[k];
      continue;
    }
    double dq[4];
    spatial_quat_from_rotvec(x + 3, dq);
    spatial_quat_mul(dq, y0 + s->nyb * j + 3, yj + 3);
    for (int k = 0; k < 3; k++) yj[k] += x[k], yj[7 + k] += xd[k], yj[10 + k] += xd[3 + k];
  }
  for (int k = 0; k < s->nw; k++) y[s->nyb * s->nb + k] += z[2 * n + k];
}

/* z' at y: x' (the velocities; d(dtheta)/dt = w to first order at rest), x'' (y''s
 * accelerations), tau_s' */
static void rates_of(const SpatialSim *s, const double *y, const double *yd, double *zd) {
  int n = s->ndof * s->nb;
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + s->nyb * j, *dj = yd + s->nyb * j;
    int v0 = s->nyb == NYB2 ? 3 : 7;
    for (int k = 0; k < s->ndof; k++) {
      zd[s->ndof * j + k] = yj[v0 + k];
      zd[n + s->ndof * j + k] = dj[v0 + k];
    }
  }
  for (int k = 0; k < s->nw; k++) zd[2 * n + k] = yd[s->nyb * s->nb + k];
}

int ssim_linearize(const SpatialDef *def, SsimLinear *out, char *err, size_t errlen) {
  SpatialDef *quiet = malloc(sizeof *quiet);
  double *y0 = malloc(sizeof(double) * 4 * (NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES));
  int rc = -1;
  if (!quiet || !y0) {
    snprintf(err, errlen, "out of memory");
    goto done;
  }
  *quiet = *def;
  quiet->n_dist = 0;   /* no disturbance (and no wind): the loop alone */
  quiet->method = SIM_METHOD_IDA;   /* the rates alone are used: any integrator's loop is this one */
  SpatialSim *s = ssim_create(quiet, err, errlen);
  if (!s) goto done;
  double *y = y0 + s->ny, *yd = y + s->ny, *zp = yd + s->ny, zm[2 * ROBOT_MAX_DOF + ROBOT_MAX_CABLES];
  double z[2 * ROBOT_MAX_DOF + ROBOT_MAX_CABLES] = {0};
  int n = s->ndof * s->nb, m = 2 * n + s->nw;
  memcpy(y0, s->y_good, sizeof(double) * (size_t)s->ny);
  out->n_dof = n;
  out->n_winch = s->nw;
  for (int c = 0; c < m; c++) {
    /* m, rad, m/s, rad/s; N relative to the winch's tension */
    double h = c < 2 * n ? 1e-6 : 1e-9 * fmax(1.0, fabs(y0[s->nyb * s->nb + c - 2 * n]));
    int bad = 0;
    for (int sgn = 1; sgn >= -1; sgn -= 2) {
      z[c] = sgn * h;
      state_of(s, y0, z, y);
      bad |= ssim_consistent_yp(s, 0.0, y, yd) != 0;
      rates_of(s, y, yd, sgn > 0 ? zp : zm);
    }
    z[c] = 0;
    if (bad) {
      snprintf(err, errlen, "eigen: the loop has no rates near its start state (a pose outside the workspace, a resolver or catenary that failed)");
      goto destroy;
    }
    for (int k = 0; k < m; k++) out->A[k * m + c] = (zp[k] - zm[k]) / (2 * h);
  }
  /* the mass matrix's diagonal and the pose at y0 (the robot the rates use: on catenaries the
   * plant with massless catenaries) */
  if (ssim_consistent_yp(s, 0.0, y0, yd)) {
    snprintf(err, errlen, "eigen: the loop has no rates at its start state");
    goto destroy;
  }
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], hb[ROBOT_MAX_DOF];
  spatial_mass_bias(s->cat.n_cat ? &s->cat.plant : &s->def.robot, &s->d, M, hb);
  for (int a = 0; a < n; a++) {
    int j = a / s->ndof, k = a % s->ndof;
    out->mass[a] = M[s->rows[a] * 6 * s->nb + s->rows[a]];
    out->pose[a] = k < (s->ndof == 3 ? 2 : 3) ? y0[s->nyb * j + k] : 0.0;
  }
  for (int k = 0; k < s->nw; k++) {
    out->winch_cable[k] = s->wcab[k];
    out->winch_tau[k] = y0[s->nyb * s->nb + k];
  }
  rc = 0;
destroy:
  ssim_destroy(s);
done:
  free(quiet);
  free(y0);
  return rc;
}
