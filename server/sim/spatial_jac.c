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
 *   "IDA's Jacobian"). Where the tensions read the velocities only through the law's kd terms
 *   (exact_rates), the velocity columns are exact derivatives, and when no cable is clipped at y
 *   the pose columns too (W_r tau = -wrench_r of the pseudo-inverse: one residual-free evaluation
 *   a Jacobian). 2-D robots and lumped cables keep IDA's own (or their sparse) Jacobian. */
#include "sim/spatial_sim_impl.h"

#include "model/vec3.h"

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

/* whether s->d's pose, velocities and accelerations, s->co and the controller's factor are those
 * of (t, y, y'): the last evaluation's (IDA's residual before its Jacobian); the cables'
 * velocities are redone by the caller (a frame's look in between leaves them as they were) */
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
 * d(q' - (1/2) [0, w] (x) q) = -(1/2) [0, e_k] (x) q, and the body rows spatial_residual_rates at
 * the tensions held plus W dtau, dtau = -W_r^+ dw the tensions' change (the law's dw = -kd_k
 * e_k; none on a clipped cable): W_r W_r^+ = I, so W dtau = -dw less the clipped cables' part
 * (their columns of W_r, sctl's Wt at the pose) */
static int rate_columns(SpatialSim *s, double t, const double *y, const double *yp, double cj, double *J) {
  double rr[SSIM_MAX_Y], f[6 * ROBOT_MAX_DOF];
  int n = s->ny, nr = 6 * s->nb, nc = s->def.robot.n_cables, clip = 0;
  int rc = state_is(s, t, y, yp) ? 0 : ssim_eval(s, t, y, yp, rr);
  if (rc == 0) spatial_velocity(&s->def.robot, &s->d);
  for (int i = 0; i < nc; i++) clip |= s->co.saturated[i];
  for (int b = 0; b < s->nb && rc == 0; b++) {
    spatial_residual_rates(&s->def.robot, &s->d, b, cj, f);
    for (int k = 0; k < 6; k++) {
      double dw[ROBOT_MAX_DOF] = {0}, dtau[ROBOT_MAX_CABLES], *fk = f + nr * k;
      double *col = J + (size_t)(s->nyb * b + s->npose + k) * (size_t)n;
      dw[6 * b + k] = -s->def.gains[b].kd[k];
      fk[6 * b + k] -= dw[6 * b + k];
      if (clip && sctl_min_norm_again(&s->cw, nc, dw, dtau)) return 1;
      for (int i = 0; clip && i < nc; i++)
        for (int a = 0; s->co.saturated[i] && a < nr; a++) fk[a] -= s->cw.Wt[nr * i + a] * dtau[i];
      memset(col, 0, sizeof(double) * (size_t)n);
      if (k < 3) {
        col[s->nyb * b + k] = -1.0;
      } else {
        double e[4] = {0, 0, 0, 0}, eq[4];
        e[k - 2] = 1.0;
        spatial_quat_mul(e, y + s->nyb * b + 3, eq);
        for (int c = 0; c < 4; c++) col[s->nyb * b + 3 + c] = -0.5 * eq[c];
      }
      for (int jb = 0; jb < s->nb; jb++)
        for (int m = 0; m < s->ndof; m++) col[s->nyb * jb + s->npose + m] = fk[s->rows[s->ndof * jb + m]];
    }
  }
  return rc;
}

/* the state of (y, y') in dq for the pose columns, on the robot r they differentiate: its
 * kinematics, velocities and, at no tension, spatial_residual's point accelerations and end
 * forces (aA, aB, fA, fB); 1 if a cable has no length */
static int base_state(SpatialSim *s, const Robot *r, SpatialData *dq, const double *y, const double *yp) {
  double f[ROBOT_MAX_DOF];
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + s->nyb * j, *dj = yp + s->nyb * j;
    memcpy(dq->p[j], yj, sizeof dq->p[j]);
    memcpy(dq->q[j], yj + 3, sizeof dq->q[j]);
    memcpy(dq->v[j], yj + 7, sizeof dq->v[j]);
    memcpy(dq->w[j], yj + 10, sizeof dq->w[j]);
    memcpy(dq->a[j], dj + 7, sizeof dq->a[j]);
    memcpy(dq->alpha[j], dj + 10, sizeof dq->alpha[j]);
  }
  spatial_kinematics(r, dq);
  for (int i = 0; i < r->n_cables; i++)
    if (!(dq->L[i] > 1e-9)) return 1;
  spatial_velocity(r, dq);
  spatial_residual(r, dq, NULL, NULL, f);
  s->f_evals++;
  return 0;
}

/* J_r^-1(phi) e: the inverse right Jacobian of SO(3), I + [phi]x / 2 + c [phi]x^2 with
 * c = 1 / th^2 - (1 + cos th) / (2 th sin th) (1/12 + th^2 / 720 near 0) */
static void right_jac_inv(const double phi[3], const double e[3], double out[3]) {
  double th2 = phi[0] * phi[0] + phi[1] * phi[1] + phi[2] * phi[2], th = sqrt(th2), c1[3], c2[3];
  double c = th < 1e-4 ? 1.0 / 12.0 + th2 / 720.0 : 1.0 / th2 - (1.0 + cos(th)) / (2.0 * th * sin(th));
  cross3(phi, e, c1);
  cross3(phi, c1, c2);
  for (int k = 0; k < 3; k++) out[k] = e[k] + 0.5 * c1[k] + c * c2[k];
}

/* the quaternion columns of body b but its derived one (skip), exact at dq's state of (y, y'):
 * a change e_c of q turns the body by dth = 2 vec(dqn (x) qn^-1), dqn = (e_c - qn qn_c) / |q| (the
 * model reads qn = q / |q|), so the body rows are sum_m dth_m (spatial_residual_turn m less the
 * law's d(kp er)/dth_m = -kp J_r^-1(er) e_m, er = rotvec(q_d (x) qn^-1)); the q' rows as in
 * quat_column */
static void turn_columns(SpatialSim *s, const Robot *r, const SpatialData *dq, int b, const double *q, double cj,
                         int skip, double *J) {
  int n = s->ny;
  double qn2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3], qn = sqrt(qn2), u[4], uinv[4], qe[4], er[3];
  double turn[3][ROBOT_MAX_DOF];
  const double *w = dq->w[b];
  for (int c = 0; c < 4; c++) u[c] = q[c] / qn;
  uinv[0] = u[0], uinv[1] = -u[1], uinv[2] = -u[2], uinv[3] = -u[3];
  spatial_quat_mul(s->target.q[b], uinv, qe);
  spatial_quat_to_rotvec(qe, er);
  for (int m = 0; m < 3; m++) {
    double e[3] = {0, 0, 0}, je[3];
    e[m] = 1.0;
    spatial_residual_turn(r, dq, NULL, b, m, turn[m]);
    right_jac_inv(er, e, je);
    for (int k = 0; k < 3; k++) turn[m][6 * b + 3 + k] += s->def.gains[b].kp[3 + k] * je[k];
  }
  for (int c = 0; c < 4; c++) {
    int j = s->nyb * b + 3 + c;
    if (j == skip) continue;
    double dqn[4], dth[4], ec[4] = {0, 0, 0, 0}, wv[4] = {0, w[0], w[1], w[2]}, we[4], *col = J + (size_t)j * (size_t)n;
    ec[c] = 1.0;
    for (int k = 0; k < 4; k++) dqn[k] = (ec[k] - u[k] * u[c]) / qn;
    spatial_quat_mul(dqn, uinv, dth);
    memset(col, 0, sizeof(double) * (size_t)n);
    spatial_quat_mul(wv, ec, we);
    for (int k = 0; k < 4; k++) col[s->nyb * b + 3 + k] = cj * ec[k] - 0.5 * we[k] + GAMMA * (2.0 * q[c] * q[k] + (qn2 - 1.0) * ec[k]);
    for (int jb = 0; jb < s->nb; jb++)
      for (int m = 0; m < s->ndof; m++) {
        int a = s->rows[s->ndof * jb + m];
        col[s->nyb * jb + s->npose + m] = 2.0 * (dth[1] * turn[0][a] + dth[2] * turn[1][a] + dth[3] * turn[2][a]);
      }
  }
}

/* the pose columns, exact, when no cable is clipped at (y, y'): the pseudo-inverse's tensions
 * give W_r tau = -wrench_r, so F's body rows are spatial_residual's at no tension less the law's
 * wrench, and with pd the wrench's static load is the residual's part in gravity and loads (it is
 * affine in them): the robot without them (free) less the PD terms. The positions by
 * spatial_residual_shift less the law's -kp_k (and cj in the p' row), the quaternions by
 * turn_columns. A clip that would start within an increment (a tension within ~1e-8 of its
 * limit) is not seen, as IDA's own differences would. 0 ok, 1 a residual failed, -1 a cable is
 * clipped (the columns are left to dq_column) */
static int pose_columns(SpatialSim *s, const double *yl, const double *ypl, double cj, const int *skip, double *J) {
  int n = s->ny;
  for (int i = 0; i < s->def.robot.n_cables; i++)
    if (s->co.saturated[i]) return -1;
  SpatialData dq;   /* base_state writes every field the columns read */
  Robot free = s->def.robot;
  const Robot *r = &s->def.robot;
  if (s->def.ctrl.law == SPATIAL_LAW_PD) {
    memset(free.gravity, 0, sizeof free.gravity);
    free.n_loads = 0;
    r = &free;
  }
  if (base_state(s, r, &dq, yl, ypl)) return 1;
  for (int b = 0; b < s->nb; b++)   /* the positions */
    for (int k = 0; k < 3; k++) {
      double f[ROBOT_MAX_DOF], *col = J + (size_t)(s->nyb * b + k) * (size_t)n;
      spatial_residual_shift(r, &dq, NULL, b, k, f);
      f[6 * b + k] += s->def.gains[b].kp[k];   /* less the law's kp (p_d - p) */
      memset(col, 0, sizeof(double) * (size_t)n);
      col[s->nyb * b + k] = cj;
      for (int jb = 0; jb < s->nb; jb++)
        for (int m = 0; m < s->ndof; m++) col[s->nyb * jb + s->npose + m] = f[s->rows[s->ndof * jb + m]];
    }
  for (int b = 0; b < s->nb; b++) turn_columns(s, r, &dq, b, yl + s->nyb * b + 3, cj, skip[b], J);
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
    if (rc == 0 && (rc = pose_columns(s, yl, ypl, cj, skip, J)) >= 0) from = 2;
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
