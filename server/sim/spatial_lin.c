/* The spatial closed loop linearized at rest at its start pose (spatial_sim.h, ssim_linearize):
 * the robot's degrees of freedom x (per body dp and the world rotation vector dtheta of
 * q = exp(dtheta) q_0 in 3-D; dx, dy, dphi in 2-D) and their rates, y' = A y with A by central
 * differences of [x'; M_r^-1 (-(h + W tau(x, x')))_r], the scenario's gains, control law and resolver, no
 * disturbance. The 3-D form of eqs (89) with the paper's control law (Fig. 15). */
#include "sim/spatial_sim.h"

#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/spatial_ctrl.h"

typedef struct Lin {
  const SpatialDef *def;
  SpatialTarget g;
  SpatialData d;
  SctlWork w;
  SctlOut o;
  int n, ndof, rows[ROBOT_MAX_DOF];
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], h[ROBOT_MAX_DOF], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
} Lin;

/* y' at y = [x, x'] (2n); 0 ok, -1 if the pose is outside the workspace */
static int rates(Lin *l, const double *y, double *out) {
  const Robot *r = &l->def->robot;
  int n = l->n, N = spatial_ndof(r);
  memset(&l->d, 0, sizeof l->d);
  for (int j = 0; j < r->n_bodies; j++) {
    const double *x = y + l->ndof * j, *xd = y + n + l->ndof * j;
    double dth[3] = {0, 0, 0}, dq[4];
    for (int k = 0; k < 3; k++) l->d.p[j][k] = l->g.p[j][k];
    if (l->ndof == 3) {
      l->d.p[j][0] += x[0];
      l->d.p[j][1] += x[1];
      dth[2] = x[2];
      l->d.v[j][0] = xd[0];
      l->d.v[j][1] = xd[1];
      l->d.w[j][2] = xd[2];
    } else {
      for (int k = 0; k < 3; k++) {
        l->d.p[j][k] += x[k];
        dth[k] = x[3 + k];
        l->d.v[j][k] = xd[k];
        l->d.w[j][k] = xd[3 + k];
      }
    }
    spatial_quat_from_rotvec(dth, dq);
    spatial_quat_mul(dq, l->g.q[j], l->d.q[j]);
  }
  spatial_kinematics(r, &l->d);
  for (int i = 0; i < r->n_cables; i++)
    if (!(l->d.L[i] > 1e-9)) return -1;
  spatial_velocity(r, &l->d);
  if (sctl_control(r, &l->d, l->def->gains, &l->def->ctrl, l->def->resolver, l->def->tau_pre, &l->g, &l->w, &l->o)) return -1;
  spatial_mass_bias(r, &l->d, l->M, l->h);
  spatial_wrench_matrix(r, &l->d, l->W);
  double Mc[ROBOT_MAX_DOF * ROBOT_MAX_DOF], b[ROBOT_MAX_DOF];
  lapack_int ipiv[ROBOT_MAX_DOF];
  for (int a = 0; a < n; a++) {
    int ra = l->rows[a];
    double v = l->h[ra];
    for (int i = 0; i < r->n_cables; i++) v += l->W[ra * r->n_cables + i] * l->o.tau[i];
    b[a] = -v;
    for (int c = 0; c < n; c++) Mc[a + n * c] = l->M[ra * N + l->rows[c]];
  }
  if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, Mc, n, ipiv, b, n) != 0) return -1;
  memcpy(out, y + n, sizeof(double) * (size_t)n);
  memcpy(out + n, b, sizeof(double) * (size_t)n);
  return 0;
}

int ssim_linearize(const SpatialDef *def, double *A, double *mass, char *err, size_t errlen) {
  Lin *l = calloc(1, sizeof *l);
  double y[2 * ROBOT_MAX_DOF] = {0}, fp[2 * ROBOT_MAX_DOF], fm[2 * ROBOT_MAX_DOF];
  int rc = -1;
  if (!l || ssim_check_def(def, err, errlen)) goto done;
  if (sctl_init(&l->w, &def->robot)) {
    snprintf(err, errlen, "out of memory");
    goto done;
  }
  l->def = def;
  l->n = spatial_dof_rows(&def->robot, l->rows);
  l->ndof = def->robot.dim == 2 ? 3 : 6;
  ssim_desired(def, 0.0, &l->g);
  int m = 2 * l->n;
  for (int c = 0; c < m; c++) {
    const double h = 1e-6;   /* m, rad, m/s, rad/s */
    y[c] = h;
    int bad = rates(l, y, fp);
    y[c] = -h;
    bad |= rates(l, y, fm);
    y[c] = 0;
    if (bad) {
      snprintf(err, errlen, "eigen: the start pose is outside the workspace (or the resolver failed there)");
      goto free_lp;
    }
    for (int k = 0; k < m; k++) A[k * m + c] = (fp[k] - fm[k]) / (2 * h);
  }
  if (rates(l, y, fp)) {
    snprintf(err, errlen, "eigen: the start pose is outside the workspace");
    goto free_lp;
  }
  for (int a = 0; a < l->n; a++) mass[a] = l->M[l->rows[a] * spatial_ndof(&def->robot) + l->rows[a]];
  rc = 0;
free_lp:
  sctl_free(&l->w);
done:
  free(l);
  return rc;
}
