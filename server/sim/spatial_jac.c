/* IDA's Jacobian J = dF/dy + cj dF/dy' (spatial_sim.h, ssim_jacobian), by difference quotients
 * of the residual with the increments of IDA's own dense DQ Jacobian (idaLsDenseDQJac: inc =
 * max(sqrt(u) max(|y_j|, |h y'_j|), 1/ewt_j), signed as h y'_j, y'_j moved by cj inc).
 * - Robots with catenary cables (issue 21): the controller, the rigid cables and the mass matrix
 *   enter as before; but each catenary enters through its end forces linearised about the state
 *   (model/spatial_cat.h: K_B = dF_B/dB from Irvine's 2x2 flexibility and the lateral H/x, at
 *   the winch's fixed tension, dF/dT_A at a fixed chord, and the same at A on a body anchor)
 *   instead of a Newton solve per column.
 * - Rigid 3-D robots (issue 20, speed): IDA's own columns, inc^-1 (F(y + inc e_j) - F(y)), except
 *   one quaternion column per body. The model reads q / |q| only, so every row but the body's own
 *   q' rows is unchanged along q itself: sum_c q_c dF/dq_c = 0 gives the column of the largest
 *   |q_m| from the other three, without a residual; its q' rows are exact (docs/sim.md,
 *   "IDA's Jacobian"). 2-D robots and lumped cables keep IDA's own (or their sparse) Jacobian. */
#include "sim/spatial_sim_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

static int rigid_jacobian(SpatialSim *s, double t, const double *y, const double *yp, const double *rr, double cj,
                          double h, const double *ewt, double *J);

static int rigid_3d(const SpatialSim *s) { return !s->cat.n_cat && !s->lump.n && s->nyb == NYB3; }

int ssim_jacobian(SpatialSim *s, double t, const double *y, const double *yp, double cj, double h,
                  const double *ewt, double *J) {
  if (rigid_3d(s)) {   /* the residual at the state itself, as IDA's last one */
    double rr[SSIM_MAX_Y];
    int rc = ssim_eval(s, t, y, yp, rr);
    return rc ? rc : rigid_jacobian(s, t, y, yp, rr, cj, h, ewt, J);
  }
  double yl[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES], ypl[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES];
  double r0[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES], rj[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES];
  int n = s->ny, rc = ssim_eval(s, t, y, yp, r0);   /* solves the catenaries at the state itself */
  if (rc) return rc;
  memcpy(yl, y, sizeof(double) * (size_t)n);
  memcpy(ypl, yp, sizeof(double) * (size_t)n);
  if (s->cat.n_cat) {
    splant_linearize(&s->cat, &s->def.robot, &s->d, s->tau_app);
    s->cat.lin = 1;
  }
  double srur = sqrt(DBL_EPSILON);
  for (int j = 0; j < n && rc == 0; j++) {
    double inc = fmax(srur * fmax(fabs(y[j]), fabs(h * yp[j])), 1.0 / ewt[j]);
    if (h * yp[j] < 0.0) inc = -inc;
    inc = (y[j] + inc) - y[j];
    yl[j] = y[j] + inc;
    ypl[j] = yp[j] + cj * inc;
    rc = ssim_eval(s, t, yl, ypl, rj);
    yl[j] = y[j];
    ypl[j] = yp[j];
    for (int i = 0; i < n && rc == 0; i++) J[(size_t)j * (size_t)n + (size_t)i] = (rj[i] - r0[i]) / inc;
  }
  s->cat.lin = 0;
  return rc;
}

static int jac_fn(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix Jac, void *user,
                  N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)rr;
  (void)t2;
  (void)t3;
  SpatialSim *s = user;
  realtype h = 0.0;
  if (IDAGetCurrentStep(s->ida, &h) != IDA_SUCCESS || IDAGetErrWeights(s->ida, t1) != IDA_SUCCESS) return -1;
  return ssim_jacobian(s, t, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), cj, h, N_VGetArrayPointer(t1),
                       SUNDenseMatrix_Data(Jac));
}

/* the quaternion component of body j whose column follows from the others (its largest) */
static int derived_q(const double *q) {
  int m = 0;
  for (int c = 1; c < 4; c++)
    if (fabs(q[c]) > fabs(q[m])) m = c;
  return m;
}

/* column m of J from the body's other quaternion columns (every row) and, in its own q' rows,
 * d/dq_m of q' - (1/2) [0, w] (x) q + GAMMA (|q|^2 - 1) q plus cj e_m */
static void quat_column(const SpatialSim *s, int j, int m, const double *y, double cj, double *J) {
  int n = s->ny, c0 = s->nyb * j + 3;
  const double *q = y + c0, *w = y + s->nyb * j + 10;
  double *col = J + (size_t)(c0 + m) * (size_t)n;
  for (int i = 0; i < n; i++) {
    double v = 0.0;
    for (int c = 0; c < 4; c++)
      if (c != m) v += q[c] * J[(size_t)(c0 + c) * (size_t)n + (size_t)i];
    col[i] = -v / q[m];
  }
  double e[4] = {0, 0, 0, 0}, wv[4] = {0, w[0], w[1], w[2]}, we[4];
  e[m] = 1.0;
  spatial_quat_mul(wv, e, we);
  double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  for (int k = 0; k < 4; k++) col[c0 + k] = cj * e[k] - 0.5 * we[k] + GAMMA * (2.0 * q[m] * q[k] + (n2 - 1.0) * e[k]);
}

/* column j of a rigid 3-D robot's Jacobian by IDA's difference quotient; yl, ypl are y, y' */
static int dq_column(SpatialSim *s, double t, double *yl, double *ypl, const double *rr, double cj, double h,
                     const double *ewt, int j, double *J) {
  double rj[SSIM_MAX_Y], y = yl[j], yp = ypl[j];
  int n = s->ny;
  double inc = fmax(sqrt(DBL_EPSILON) * fmax(fabs(y), fabs(h * yp)), 1.0 / ewt[j]);
  if (h * yp < 0.0) inc = -inc;
  inc = (y + inc) - y;
  yl[j] = y + inc;
  ypl[j] = yp + cj * inc;
  int rc = ssim_eval(s, t, yl, ypl, rj);
  yl[j] = y;
  ypl[j] = yp;
  double inv = 1.0 / inc, *col = J + (size_t)j * (size_t)n;
  for (int i = 0; i < n && rc == 0; i++) col[i] = inv * (rj[i] - rr[i]);
  return rc;
}

/* whether the velocity columns are exact derivatives (rate_columns): the tensions read the
 * velocities only through the law's kd terms (pd or pd_ff, the pseudo-inverse, no winches) and
 * no wind drags a body (wind_body_drag: a wind, and a body with 1/2 rho cd A > 0) */
static int exact_rates(const SpatialSim *s) {
  const Robot *r = &s->def.robot;
  int drag = 0;
  for (int j = 0; j < r->n_bodies && wind_any(s->def.dist, s->def.n_dist); j++)
    drag |= 0.5 * r->air_density * r->body[j].drag_cd * r->body[j].drag_area > 0.0;
  return s->def.ctrl.law != SPATIAL_LAW_CTC && s->def.resolver != SIM_RESOLVER_FEASIBLE && !s->nw && !drag;
}

/* whether s->d, s->co and the controller's factor are those of (t, y, y'): the last evaluation's
 * (IDA's residual before its Jacobian) */
static int state_is(const SpatialSim *s, double t, const double *y, const double *yp) {
  size_t np = sizeof(double) * (size_t)s->npose;
  if (!s->kin_ok || t != s->des_t) return 0;
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + s->nyb * j, *dj = yp + s->nyb * j;
    if (memcmp(s->y_kin + s->nyb * j, yj, np) || memcmp(s->d.v[j], yj + 7, sizeof s->d.v[j]) ||
        memcmp(s->d.w[j], yj + 10, sizeof s->d.w[j]) || memcmp(s->d.a[j], dj + 7, sizeof s->d.a[j]) ||
        memcmp(s->d.alpha[j], dj + 10, sizeof s->d.alpha[j]))
      return 0;
  }
  return 1;
}

/* the columns of body b's velocity k (v then w) with its rate (cj), exact: d(p' - v) = -e_k,
 * d(q' - (1/2) [0, w] (x) q) = -(1/2) [0, e_k] (x) q, and the body rows spatial_residual_dir at
 * the tensions held plus W dtau, dtau = -W_r^+ dw the tensions' change (the law's dw = -kd_k
 * e_k; none on a clipped cable): W_r W_r^+ = I, so W dtau = -dw less the clipped cables' part */
static int rate_columns(SpatialSim *s, double t, const double *y, const double *yp, double cj, double *J) {
  double rr[SSIM_MAX_Y];
  int n = s->ny, nc = s->def.robot.n_cables, rc = state_is(s, t, y, yp) ? 0 : ssim_eval(s, t, y, yp, rr), clip = 0;
  for (int i = 0; i < nc; i++) clip |= s->co.saturated[i];
  for (int b = 0; b < s->nb && rc == 0; b++)
    for (int k = 0; k < 6 && rc == 0; k++) {
      double dw[ROBOT_MAX_DOF] = {0}, dtau[ROBOT_MAX_CABLES], f[ROBOT_MAX_DOF];
      double *col = J + (size_t)(s->nyb * b + s->npose + k) * (size_t)n;
      SpatialRate u;
      memset(&u, 0, sizeof u);
      dw[6 * b + k] = -s->def.gains[b].kd[k];
      if (clip && sctl_min_norm_again(&s->cw, nc, dw, dtau)) return 1;
      for (int i = 0; clip && i < nc; i++) u.tau[i] = s->co.saturated[i] ? -dtau[i] : 0.0;
      memset(col, 0, sizeof(double) * (size_t)n);
      if (k < 3) {
        u.v[b][k] = 1.0;
        u.a[b][k] = cj;
        col[s->nyb * b + k] = -1.0;
      } else {
        double e[4] = {0, 0, 0, 0}, eq[4];
        e[k - 2] = 1.0;
        u.w[b][k - 3] = 1.0;
        u.alpha[b][k - 3] = cj;
        spatial_quat_mul(e, y + s->nyb * b + 3, eq);
        for (int c = 0; c < 4; c++) col[s->nyb * b + 3 + c] = -0.5 * eq[c];
      }
      spatial_residual_dir(&s->def.robot, &s->d, &u, f);
      f[6 * b + k] -= dw[6 * b + k];
      for (int jb = 0; jb < s->nb; jb++)
        for (int m = 0; m < s->ndof; m++) col[s->nyb * jb + s->npose + m] = f[s->rows[s->ndof * jb + m]];
    }
  return rc;
}

/* F at (t, y, y') in dq when no cable is clipped (pose_columns): the pseudo-inverse's tensions
 * give W_r tau = -wrench_r, so the body rows are spatial_residual's at no tension less the law's
 * wrench, and the tensions need no Gram, factor or solve; the p' and q' rows as in ssim_eval.
 * With pd the wrench's static load is the residual's part in gravity and loads (it is affine in
 * them): r is then the robot without them (free, below) and the wrench the PD terms alone, which
 * leaves the weights' 1e5 N out of the differences. 1 if a cable has no length. */
static int unclipped_eval(SpatialSim *s, const Robot *r, SpatialData *dq, double t, const double *y, const double *yp,
                          double *res) {
  double f[ROBOT_MAX_DOF], wrench[ROBOT_MAX_DOF], buf[ROBOT_MAX_DOF];
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + s->nyb * j, *dj = yp + s->nyb * j, *q = yj + 3, *w = yj + 10;
    double *rj = res + s->nyb * j, wq[4], wv[4] = {0, w[0], w[1], w[2]};
    double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    memcpy(dq->p[j], yj, sizeof dq->p[j]);
    memcpy(dq->q[j], q, sizeof dq->q[j]);
    memcpy(dq->v[j], yj + 7, sizeof dq->v[j]);
    memcpy(dq->w[j], w, sizeof dq->w[j]);
    memcpy(dq->a[j], dj + 7, sizeof dq->a[j]);
    memcpy(dq->alpha[j], dj + 10, sizeof dq->alpha[j]);
    spatial_quat_mul(wv, q, wq);
    for (int k = 0; k < 3; k++) rj[k] = dj[k] - yj[7 + k];
    for (int k = 0; k < 4; k++) rj[3 + k] = dj[3 + k] - 0.5 * wq[k] + GAMMA * (n2 - 1.0) * q[k];
  }
  spatial_kinematics(r, dq);
  for (int i = 0; i < r->n_cables; i++)
    if (!(dq->L[i] > 1e-9)) return 1;
  spatial_velocity(r, dq);
  sctl_law_wrench(r, dq, s->def.gains, &s->def.ctrl, &s->target, r == &s->def.robot, &s->cw, wrench);
  spatial_residual(r, dq, NULL, ssim_external_at(s, t, buf), f);
  s->f_evals++;
  for (int j = 0; j < s->nb; j++)
    for (int k = 0; k < s->ndof; k++) {
      int a = s->rows[s->ndof * j + k];
      res[s->nyb * j + s->npose + k] = f[a] - wrench[a];
    }
  return 0;
}

/* the pose columns of unclipped_eval, when no cable is clipped at (y, y') (the clip then holds
 * none within an increment but where a tension is within ~1e-8 of its limit): the positions'
 * exact (spatial_residual_shift less the law's -kp_k, and cj in the p' row), the quaternions' by
 * IDA's difference quotients from unclipped_eval at (y, y') itself; 0 ok, 1 a residual failed,
 * -1 a cable is clipped (the columns are left to dq_column) */
static int pose_columns(SpatialSim *s, double t, double *yl, double *ypl, double cj, double h, const double *ewt,
                        const int *skip, double *J) {
  int n = s->ny;
  for (int i = 0; i < s->def.robot.n_cables; i++)
    if (s->co.saturated[i]) return -1;
  SpatialData dq;   /* unclipped_eval writes every field it reads */
  Robot free = s->def.robot;
  const Robot *r = &s->def.robot;
  double r0[SSIM_MAX_Y], rj[SSIM_MAX_Y];
  if (s->def.ctrl.law == SPATIAL_LAW_PD) {
    memset(free.gravity, 0, sizeof free.gravity);
    free.n_loads = 0;
    r = &free;
  }
  if (unclipped_eval(s, r, &dq, t, yl, ypl, r0)) return 1;
  for (int b = 0; b < s->nb; b++)   /* the positions: exact, at dq's state of (y, y') */
    for (int k = 0; k < 3; k++) {
      double f[ROBOT_MAX_DOF], *col = J + (size_t)(s->nyb * b + k) * (size_t)n;
      spatial_residual_shift(r, &dq, NULL, b, k, f);
      f[6 * b + k] += s->def.gains[b].kp[k];   /* less the law's kp (p_d - p) */
      memset(col, 0, sizeof(double) * (size_t)n);
      col[s->nyb * b + k] = cj;
      for (int jb = 0; jb < s->nb; jb++)
        for (int m = 0; m < s->ndof; m++) col[s->nyb * jb + s->npose + m] = f[s->rows[s->ndof * jb + m]];
    }
  for (int j = 0; j < n; j++) {
    int body = j / s->nyb;
    if (body >= s->nb || j % s->nyb >= s->npose || j % s->nyb < 3 || j == skip[body]) continue;
    double y = yl[j], yp = ypl[j];
    double inc = fmax(sqrt(DBL_EPSILON) * fmax(fabs(y), fabs(h * yp)), 1.0 / ewt[j]);
    if (h * yp < 0.0) inc = -inc;
    inc = (y + inc) - y;
    yl[j] = y + inc;
    ypl[j] = yp + cj * inc;
    int rc = unclipped_eval(s, r, &dq, t, yl, ypl, rj);
    yl[j] = y;
    ypl[j] = yp;
    if (rc) return 1;
    double inv = 1.0 / inc, *col = J + (size_t)j * (size_t)n;
    for (int i = 0; i < n; i++) col[i] = inv * (rj[i] - r0[i]);
  }
  return 0;
}

/* a rigid 3-D robot's Jacobian (above): rr is F(t, y, y'), IDA's last residual, so the columns
 * that leave the pose (velocities, winches) come first, on the kinematics and the pseudo-inverse's
 * factor of y's pose the residual left (ssim_control_at's and sctl_control's pose caches), exact
 * where they can be (exact_rates) */
static int rigid_jacobian(SpatialSim *s, double t, const double *y, const double *yp, const double *rr, double cj,
                          double h, const double *ewt, double *J) {
  double yl[SSIM_MAX_Y], ypl[SSIM_MAX_Y];
  int n = s->ny, rc = 0, skip[ROBOT_MAX_BODIES], exact = exact_rates(s);
  memcpy(yl, y, sizeof(double) * (size_t)n);
  memcpy(ypl, yp, sizeof(double) * (size_t)n);
  for (int b = 0; b < s->nb; b++) skip[b] = s->nyb * b + 3 + derived_q(y + s->nyb * b + 3);
  int from = 0;
  if (exact) {
    rc = rate_columns(s, t, y, yp, cj, J);
    from = 1;
    if (rc == 0 && (rc = pose_columns(s, t, yl, ypl, cj, h, ewt, skip, J)) >= 0) from = 2;
    else rc = 0;
  }
  for (int pass = from; pass < 2; pass++)
    for (int j = 0; j < n && rc == 0; j++) {
      int body = j / s->nyb, pose = body < s->nb && j % s->nyb < s->npose;
      if (pose != pass || (pose && j == skip[body])) continue;
      rc = dq_column(s, t, yl, ypl, rr, cj, h, ewt, j, J);
    }
  for (int b = 0; b < s->nb && rc == 0; b++) quat_column(s, b, skip[b] - s->nyb * b - 3, y, cj, J);
  return rc;
}

static int rigid_jac_fn(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix Jac, void *user,
                        N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)t2;
  (void)t3;
  SpatialSim *s = user;
  realtype h = 0.0;
  if (IDAGetCurrentStep(s->ida, &h) != IDA_SUCCESS || IDAGetErrWeights(s->ida, t1) != IDA_SUCCESS) return -1;
  return rigid_jacobian(s, t, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), N_VGetArrayPointer(rr), cj, h,
                        N_VGetArrayPointer(t1), SUNDenseMatrix_Data(Jac));
}

int ssim_state(const SpatialSim *s, double *y, double *yp) {
  if (s->rk.order) return ssim_rk_state(s, y, yp);
  if (y) memcpy(y, N_VGetArrayPointer(s->yy), sizeof(double) * (size_t)s->ny);
  if (yp) memcpy(yp, N_VGetArrayPointer(s->yp), sizeof(double) * (size_t)s->ny);
  return s->ny;
}

int ssim_residual(SpatialSim *s, double t, const double *y, const double *yp, double *res) {
  return ssim_eval(s, t, y, yp, res);
}

int ssim_use_jacobian(SpatialSim *s, int structured) {
  if (!s->cat.n_cat && !rigid_3d(s)) return 0;   /* lumped cables: their sparse Jacobian (spatial_sim_lumped.c) */
  IDALsJacFn fn = s->cat.n_cat ? jac_fn : rigid_jac_fn;
  return IDASetJacFn(s->ida, structured ? fn : NULL) == IDA_SUCCESS ? 0 : -1;
}
