/* The spatial closed loop (spatial_sim.h): IDA (variable-order BDF, dense direct solver,
 * difference-quotient Jacobian) on F(t, y, y') = 0 with y = [p, q, v, w] per body:
 *   p' - v = 0
 *   q' - (1/2) [0, w] (x) q + GAMMA (|q|^2 - 1) q = 0      (world-frame w; the last term pulls
 *                                                           the norm back to 1, docs/sim.md)
 *   r(q, v, a = v', alpha = w', tau(t, y), F_ext(t)) = 0   (server/model/spatial.h)
 * The model uses q / |q|, so the drift of |q| never reaches the physics. A dim-2 robot moves in
 * z = 0 about z (docs/model.md, "Other planar robots"): y = [x, y, phi, vx, vy, wz] per body and
 * the rows x, y, m_z of r, so IDA's Jacobian has 6 columns a body, not 13 (with catenary cables and
 * on rigid 3-D robots it is spatial_jac.c's, else IDA's own difference quotients). The state of t = 0,
 * the frame, the commands and the failures are in spatial_sim_start.c, _frame.c, _cmd.c and _fail.c
 * (spatial_sim_impl.h). */
#include "sim/spatial_sim_impl.h"

#include <float.h>
#include <ida/ida.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "sim/nvec_fast.h"
#include "sim/spatial_ctrl.h"
#include "sim/spatial_plant.h"
#include "sim/winch.h"
#include "sim/wind.h"

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ssim_disturbances and the winds' time terms at t, remembered for the next call at the same t */
static const double *disturbances_at(SpatialSim *s, double t) {
  if (t != s->dist_t) {
    ssim_disturbances(&s->def, t, s->dist_F);
    wind_at(s->def.dist, s->def.n_dist, t, &s->wind);
    s->dist_t = t;
  }
  return s->dist_F;
}

const WindAt *ssim_wind_at(SpatialSim *s, double t) {
  disturbances_at(s, t);
  return &s->wind;
}

/* the external wrenches at t on the state in s->d: the disturbances, plus the wind's drag on the
 * bodies when a wind blows (sim/wind.h); out is F itself when none does (the run of a robot
 * without wind stays what it was, bit for bit) */
const double *ssim_external_at(SpatialSim *s, double t, double *buf) {
  const double *F = disturbances_at(s, t);
  if (!wind_any(s->def.dist, s->def.n_dist)) return F;
  memcpy(buf, F, sizeof(double) * (size_t)(6 * s->nb));
  wind_body_drag(&s->def.robot, s->def.dist, s->def.n_dist, &s->wind, &s->d, buf);
  return buf;
}

/* body j of the state yj into d's inputs */
static void load_body(const SpatialSim *s, const double *yj, SpatialData *d, int j) {
  if (s->nyb == NYB3) {
    memcpy(d->p[j], yj, sizeof d->p[j]);
    memcpy(d->q[j], yj + 3, sizeof d->q[j]);
    memcpy(d->v[j], yj + 7, sizeof d->v[j]);
    memcpy(d->w[j], yj + 10, sizeof d->w[j]);
    return;
  }
  double p[3] = {yj[0], yj[1], 0}, q[4] = {cos(0.5 * yj[2]), 0, 0, sin(0.5 * yj[2])};
  double v[3] = {yj[3], yj[4], 0}, w[3] = {0, 0, yj[5]};
  memcpy(d->p[j], p, sizeof p);
  memcpy(d->q[j], q, sizeof q);
  memcpy(d->v[j], v, sizeof v);
  memcpy(d->w[j], w, sizeof w);
}

/* the state of body j at rest at the pose (p, q) */
void  ssim_rest_state(const SpatialSim *s, const double p[3], const double q[4], double *yj) {
  memset(yj, 0, sizeof(double) * (size_t)s->nyb);
  if (s->nyb == NYB3) {
    memcpy(yj, p, sizeof(double) * 3);
    memcpy(yj + 3, q, sizeof(double) * 4);
  } else {
    yj[0] = p[0];
    yj[1] = p[1];
    yj[2] = 2.0 * atan2(q[3], q[0]);
  }
}

/* whether the controller or the plant reads the cables' velocities (d's vA, vB, Ld, Om): ctc's
 * mass matrix and bias, the winches' rates, catenaries and lumped lines; else only the body
 * rows of the residual do, and a frame's look at the controller needs none */
static int velocity_in_control(const SpatialSim *s) {
  return s->def.ctrl.law == SPATIAL_LAW_CTC || s->nw || s->cat.n_cat || s->lump.n;
}

/* kinematics, velocities (when velocity_in_control; else ssim_velocity before the residual) and
 * the controller at (t, y): 0 ok, 1 not finite or a zero-length cable (recoverable), 1 if the
 * resolver failed, -1 outside the workspace (ws_msg) */
int ssim_control_at(SpatialSim *s, double t, const double *y) {
  SpatialData *d = &s->d;
  const Robot *r = &s->def.robot;
  SpatialTarget *g = &s->target;
  for (int k = 0; k < s->ny; k++)
    if (!isfinite(y[k])) return 1;
  /* the pose of the last call again (a Jacobian column that moves a velocity, or a frame):
   * its kinematics, and the controller's pose cache, stand */
  int same = s->kin_ok;
  size_t np = sizeof(double) * (size_t)s->npose;
  for (int j = 0; same && j < s->nb; j++) same = memcmp(s->y_kin + s->nyb * j, y + s->nyb * j, np) == 0;
  for (int j = 0; j < s->nb; j++) load_body(s, y + s->nyb * j, d, j);
  if (!same) {
    s->kin_ok = 0;
    for (int j = 0; j < s->nb; j++)
      if (!(d->q[j][0] * d->q[j][0] + d->q[j][1] * d->q[j][1] + d->q[j][2] * d->q[j][2] + d->q[j][3] * d->q[j][3] > 0.25))
        return 1;
    spatial_kinematics(r, d);
    for (int i = 0; i < r->n_cables; i++)
      if (!(d->L[i] > 1e-9)) return 1;
    if (ssim_ws_outside(r, &s->ws, d, s->ws_msg, sizeof s->ws_msg)) return -1;   /* fatal: IDA would creep */
    memcpy(s->y_kin, y, sizeof(double) * (size_t)s->ny);
    s->kin_ok = 1;
  }
  if (velocity_in_control(s)) spatial_velocity(r, d);
  if (!(t == s->des_t && t == s->dist_t)) {   /* the desired motion of the last call at this t stands */
    ssim_desired(&s->def, t, g);
    s->des_t = t;
  }
  if (sctl_control(r, d, s->def.gains, &s->def.ctrl, s->def.resolver, s->def.tau_pre, g, &s->cw, &s->co))
    return 1;
  /* the winches deliver their states, within their power */
  s->wlimited = winch_deliver(r, s->nw, s->wcab, s->co.tau, y + s->nyb * s->nb, d->Ld, s->tau_app, s->wrate);
  return 0;
}

/* the winch states at the tensions commanded at the current state (a start without a lag
 * transient) */
static int init_winches(SpatialSim *s, double t) {
  if (s->nw == 0) return 0;
  if (ssim_control_at(s, t, s->y_good)) return -1;
  for (int k = 0; k < s->nw; k++) s->y_good[s->nyb * s->nb + k] = s->co.tau[s->wcab[k]];
  return 0;
}

/* the catenaries' loads at t on the state in s->d: their weights, or with a wind the weights plus
 * the wind's drag (sim/wind.h) */
void  ssim_cable_loads(SpatialSim *s, double t) {
  const Robot *r = &s->def.robot;
  s->cat.wind = s->cat.n_cat && wind_any(s->def.dist, s->def.n_dist);
  if (!s->cat.wind) return;
  disturbances_at(s, t);
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].model == ROBOT_CABLE_CATENARY) wind_cable_load(r, s->def.dist, s->def.n_dist, &s->wind, &s->d, i, s->cat.q[i]);
}

/* the body rows: the robot's cable laws, or the plant's rigid cables and the catenaries */
static int body_rows(SpatialSim *s, double t, double *f) {
  double buf[ROBOT_MAX_DOF];
  const double *F = ssim_external_at(s, t, buf);
  ssim_cable_loads(s, t);
  if (s->lump.n) {   /* the rigid cables of the plant, the catenaries, the lumped lines' ends */
    spatial_cat_rigid_tau(&s->lump.plant, s->tau_app, s->cat.tau);
    for (int i = 0; i < s->def.robot.n_cables; i++)
      if (s->def.robot.cable[i].model == ROBOT_CABLE_LUMPED) s->cat.tau[i] = 0.0;
    spatial_residual(&s->lump.plant, &s->d, s->cat.tau, F, f);
    if (s->cat.n_cat && splant_forces(&s->cat, &s->def.robot, &s->d, s->tau_app, f)) {
      s->cat_fail = 1 + s->cat.bad;
      return 1;
    }
    slump_wrench(&s->lump, &s->d, 1, &s->def.robot, f);
    return 0;
  }
  if (!s->cat.n_cat) {
    spatial_residual(&s->def.robot, &s->d, s->tau_app, F, f);
    return 0;
  }
  if (splant_residual(&s->cat, &s->def.robot, &s->d, s->tau_app, F, f)) {
    s->cat_fail = 1 + s->cat.bad;
    return 1;
  }
  return 0;
}

/* the cables' velocities after ssim_control_at, where it left them out */
static void need_velocity(SpatialSim *s) {
  if (!velocity_in_control(s)) spatial_velocity(&s->def.robot, &s->d);
}

int ssim_eval(SpatialSim *s, double t, const double *y, const double *ydot, double *res) {
  double f[ROBOT_MAX_DOF];
  int rc = ssim_control_at(s, t, y);
  if (rc) return rc;
  need_velocity(s);
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + s->nyb * j, *dj = ydot + s->nyb * j;
    double *rj = res + s->nyb * j;
    if (s->nyb == NYB2) {
      double a[3] = {dj[3], dj[4], 0}, alpha[3] = {0, 0, dj[5]};
      for (int k = 0; k < 3; k++) rj[k] = dj[k] - yj[3 + k];
      memcpy(s->d.a[j], a, sizeof a);
      memcpy(s->d.alpha[j], alpha, sizeof alpha);
      continue;
    }
    const double *q = yj + 3, *w = yj + 10;
    double wq[4], wv[4] = {0, w[0], w[1], w[2]}, n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    spatial_quat_mul(wv, q, wq);
    for (int k = 0; k < 3; k++) rj[k] = dj[k] - yj[7 + k];
    for (int k = 0; k < 4; k++) rj[3 + k] = dj[3 + k] - 0.5 * wq[k] + GAMMA * (n2 - 1.0) * q[k];
    memcpy(s->d.a[j], dj + 7, sizeof s->d.a[j]);
    memcpy(s->d.alpha[j], dj + 10, sizeof s->d.alpha[j]);
  }
  if (s->lump.n && slump_rows(&s->lump, &s->d, s->tau_app, s->def.dist, s->def.n_dist, ssim_wind_at(s, t), y, ydot, res))
    return 1;
  if (body_rows(s, t, f)) return 1;
  for (int k = 0; k < s->nw; k++) res[s->nyb * s->nb + k] = ydot[s->nyb * s->nb + k] - s->wrate[k];
  s->f_evals++;
  for (int j = 0; j < s->nb; j++)
    for (int k = 0; k < s->ndof; k++) {
      double v = f[s->rows[s->ndof * j + k]];
      res[s->nyb * j + s->npose + k] = v;
      if (!isfinite(v)) return 1;
    }
  return 0;
}

static int residual(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *user) {
  return ssim_eval(user, t, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), N_VGetArrayPointer(rr));
}

static void error_handler(int code, const char *module, const char *function, char *msg, void *user) {
  (void)module;
  SpatialSim *s = user;
  if (code < 0) snprintf(s->ida_msg, sizeof s->ida_msg, "%s: %s", function, msg);
}

/* y' consistent with y at t: p' = v, q' = (1/2) w (x) q, M [a; alpha] = -(h + W tau - F_ext) */
static int consistent_yp(SpatialSim *s, double t, const double *y, double *ydot) {
  int n = 6 * s->nb;
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], h[ROBOT_MAX_DOF];
  double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], b[ROBOT_MAX_DOF];
  double bf[ROBOT_MAX_DOF];
  const Robot *r = s->lump.n ? &s->lump.plant : s->cat.n_cat ? &s->cat.plant : &s->def.robot;
  const double *tau = s->tau_app;
  if (ssim_control_at(s, t, y)) return -1;
  need_velocity(s);
  if (s->cat.n_cat || s->lump.n) {
    spatial_cat_rigid_tau(r, s->tau_app, s->cat.tau);
    for (int i = 0; i < r->n_cables; i++)
      if (s->def.robot.cable[i].model == ROBOT_CABLE_LUMPED) s->cat.tau[i] = 0.0;
    tau = s->cat.tau;
  }
  spatial_mass_bias(r, &s->d, M, h);
  if (s->lump.n) {   /* the nodes' rates, the lines' end forces and their end nodes' masses */
    if (slump_node_rates(&s->lump, &s->d, s->tau_app, s->def.dist, s->def.n_dist, ssim_wind_at(s, t), y, ydot)) return -1;
    slump_mass_bias(&s->lump, r, &s->d, M, h);
  }
  spatial_wrench_matrix(r, &s->d, W);
  double Fbuf[ROBOT_MAX_DOF];
  const double *F = ssim_external_at(s, t, Fbuf);
  for (int a = 0; a < n; a++) {
    double v = h[a] - F[a];
    for (int i = 0; i < r->n_cables; i++) v += W[a * r->n_cables + i] * tau[i];
    bf[a] = v;
  }
  ssim_cable_loads(s, t);
  if (s->cat.n_cat && splant_forces(&s->cat, &s->def.robot, &s->d, s->tau_app, bf)) {
    s->cat_fail = 1 + s->cat.bad;
    return -1;
  }
  if (s->lump.n) slump_wrench(&s->lump, &s->d, 0, &s->def.robot, bf);
  /* in the rows (and for M the columns) the robot moves in */
  int m = s->ndof * s->nb;
  for (int a = 0; a < m; a++) {
    int ra = s->rows[a];
    b[a] = -bf[ra];
    for (int c = 0; c < m; c++) M[a * m + c] = M[ra * n + s->rows[c]];   /* row a <= ra: read before written */
  }
  if (ssim_lu_solve(M, m, b)) return -1;
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + s->nyb * j;
    double *dj = ydot + s->nyb * j;
    for (int k = 0; k < s->ndof; k++) dj[s->npose + k] = b[s->ndof * j + k];
    if (s->nyb == NYB2) {
      for (int k = 0; k < 3; k++) dj[k] = yj[3 + k];
      continue;
    }
    const double *q = yj + 3, *w = yj + 10;
    double wq[4], wv[4] = {0, w[0], w[1], w[2]};
    spatial_quat_mul(wv, q, wq);
    for (int k = 0; k < 3; k++) dj[k] = yj[7 + k];
    for (int k = 0; k < 4; k++) dj[3 + k] = 0.5 * wq[k];
  }
  for (int k = 0; k < s->nw; k++) ydot[s->nyb * s->nb + k] = s->wrate[k];
  return 0;
}

int ssim_consistent_yp(SpatialSim *s, double t, const double *y, double *ydot) { return consistent_yp(s, t, y, ydot); }

/* (re)start IDA at the current time and state */
int ssim_restart_ida(SpatialSim *s) {
  if (s->rk.order) return ssim_rk_restart(s);
  double *y = N_VGetArrayPointer(s->yy), *yp = N_VGetArrayPointer(s->yp);
  memcpy(y, s->y_good, sizeof(double) * (size_t)s->ny);
  if (consistent_yp(s, s->t, y, yp)) {
    snprintf(s->err, sizeof s->err, "no consistent initial accelerations at t = %.9g s (singular mass matrix or resolver)", s->t);
    return -1;
  }
  if (s->ida) {
    ssim_add_counters(s, &s->base);
    s->base.reinits++;
  }
  if (IDAReInit(s->ida, s->t, s->yy, s->yp) != IDA_SUCCESS || IDASetInitStep(s->ida, INIT_STEP) != IDA_SUCCESS) {
    snprintf(s->err, sizeof s->err, "IDA could not restart at t = %.9g s", s->t);
    return -1;
  }
  return 0;
}

SpatialSim *ssim_create(const SpatialDef *def, char *err, size_t errlen) {
  SpatialSim *s;
  if (ssim_check_def(def, err, errlen)) return NULL;
  if (!(s = calloc(1, sizeof *s))) return snprintf(err, errlen, "out of memory"), NULL;
  s->def = *def;
  s->nb = def->robot.n_bodies;
  s->nyb = def->robot.dim == 2 ? NYB2 : NYB3;
  s->npose = def->robot.dim == 2 ? 3 : 7;
  s->ndof = def->robot.dim == 2 ? 3 : 6;
  spatial_dof_rows(&def->robot, s->rows);
  ssim_ws_init(&def->robot, &s->ws);
  s->nw = winch_list(&def->robot, s->wcab);
  s->ylump = s->nyb * s->nb + s->nw;
  if (slump_init(&s->lump, &def->robot, s->ylump, err, errlen)) {
    free(s);
    return NULL;
  }
  s->ny = s->ylump + s->lump.nstate;
  s->dist_t = NAN;
  s->tout = NAN;
  s->def0 = *def;
  for (int i = 0; i < def->n_dist; i++) {
    memset(&s->def.dist[i].csv, 0, sizeof s->def.dist[i].csv);
    memset(&s->def0.dist[i].csv, 0, sizeof s->def0.dist[i].csv);
  }
  for (int i = 0; i < def->n_dist; i++)
    if (dist_copy(&s->def.dist[i], &def->dist[i]) || dist_copy(&s->def0.dist[i], &def->dist[i])) goto nomem;
  if (sctl_init(&s->cw, &def->robot)) goto nomem;
  if (SUNContext_Create(NULL, &s->ctx)) goto nomem;
  if (!(s->yy = N_VNew_Serial(s->ny, s->ctx)) || !(s->yp = N_VNew_Serial(s->ny, s->ctx))) goto nomem;
  nvf_use(s->yy);   /* the vector kernels built optimized (nvec_fast.h); IDA's vectors clone these */
  nvf_use(s->yp);
  if (s->lump.n) {   /* node states: KLU on the sparse Jacobian (spatial_sim_lumped.c) */
    if (ssim_lumped_linsol(s)) goto nomem;
  } else {
    s->A = SUNDenseMatrix(s->ny, s->ny, s->ctx);
    if (!s->A) goto nomem;
    s->LS = ssim_dense_solver(s->yy, s->A, s->ctx);   /* SUNLinSol_Dense's steps, optimized (spatial_lu.c) */
  }
  s->ida = IDACreate(s->ctx);
  if (!s->LS || !s->ida) goto nomem;
  splant_init(&s->cat, &def->robot);
  if (ssim_start_pose(s, err, errlen)) {
    ssim_destroy(s);
    return NULL;
  }
  if (init_winches(s, 0.0)) {
    snprintf(err, errlen, "no consistent initial tensions for the winches");
    ssim_destroy(s);
    return NULL;
  }
  memcpy(N_VGetArrayPointer(s->yy), s->y_good, sizeof(double) * (size_t)s->ny);
  if (consistent_yp(s, 0.0, s->y_good, N_VGetArrayPointer(s->yp))) {
    snprintf(err, errlen, "no consistent initial accelerations (singular mass matrix or resolver)");
    ssim_destroy(s);
    return NULL;
  }
  if (IDAInit(s->ida, residual, 0.0, s->yy, s->yp) != IDA_SUCCESS || IDASetUserData(s->ida, s) != IDA_SUCCESS ||
      IDASStolerances(s->ida, def->rtol, def->atol) != IDA_SUCCESS ||
      IDASetLinearSolver(s->ida, s->LS, s->A) != IDA_SUCCESS || IDASetMaxNumSteps(s->ida, def->max_steps) != IDA_SUCCESS ||
      IDASetErrHandlerFn(s->ida, error_handler, s) != IDA_SUCCESS || IDASetInitStep(s->ida, INIT_STEP) != IDA_SUCCESS ||
      (def->max_step > 0 && IDASetMaxStep(s->ida, def->max_step) != IDA_SUCCESS) || ssim_use_jacobian(s, 1) ||
      (s->lump.n && ssim_lumped_jacfn(s))) {
    snprintf(err, errlen, "IDA setup failed");
    ssim_destroy(s);
    return NULL;
  }
  if (ssim_rk_init(s, err, errlen) || (s->rk.order && ssim_rk_restart(s))) {
    if (s->rk.order && s->err[0]) snprintf(err, errlen, "%s", s->err);
    ssim_destroy(s);
    return NULL;
  }
  ssim_fill_frame(s);
  return s;
nomem:
  snprintf(err, errlen, "out of memory");
  ssim_destroy(s);
  return NULL;
}

void ssim_destroy(SpatialSim *s) {
  if (!s) return;
  if (s->ida) IDAFree(&s->ida);
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->yp) N_VDestroy(s->yp);
  if (s->yy) N_VDestroy(s->yy);
  if (s->ctx) SUNContext_Free(&s->ctx);
  ssim_lumped_free(s);
  ssim_rk_free(s);
  sctl_free(&s->cw);
  for (int i = 0; i < s->def.n_dist; i++) dist_free(&s->def.dist[i]);
  for (int i = 0; i < s->def0.n_dist; i++) dist_free(&s->def0.dist[i]);
  free(s);
}

/* the first discontinuity after t: a waypoint of the move, a disturbance's start or end */
static double next_break(const SpatialSim *s, double t) {
  double next = INFINITY;
  for (int i = 0; i < s->def.move.n && next == INFINITY; i++)
    if (s->def.move.t[i] > t) next = s->def.move.t[i];
  for (int i = 0; i < s->def.n_dist; i++) {
    double bp[2];
    int n = dist_breakpoints(&s->def.dist[i], bp);
    for (int k = 0; k < n; k++)
      if (bp[k] > t && bp[k] < next) next = bp[k];
  }
  return next;
}

int ssim_advance(SpatialSim *s, double t_target) { return ssim_advance_until(s, t_target, INFINITY); }

/* push, saturation and infeasibility judged at the state of each arrival, as for planar runs */
static void judge(SpatialSim *s) {
  int push = 0, sat = 0;
  for (int i = 0; i < s->def.robot.n_cables; i++) {
    push |= s->co.push[i];
    sat |= s->co.saturated[i];
  }
  double dt = s->t - s->t_judged;
  if (push) s->base.push_time += dt;
  if (sat) s->base.saturated_time += dt;
  if (s->co.infeasible) s->base.infeasible_time += dt;
  s->frame.held_samples += s->co.held;
  s->t_judged = s->t;
}

int ssim_advance_until(SpatialSim *s, double t_target, double deadline) {
  if (s->failed) return -1;
  if (!(t_target >= s->t)) {
    if (isnan(t_target)) return snprintf(s->err, sizeof s->err, "advance: time is not a number"), -1;
    return 0;
  }
  double w0 = wall_now();
  int rc = s->rk.order ? ssim_rk_advance(s, t_target, deadline, next_break) : 0;
  while (!s->rk.order && s->t < t_target) {
    /* the stop time depends only on the breakpoints, never on where the caller samples */
    double brk = next_break(s, s->t), stop = fmin(brk, t_target), tret = s->t;
    if (stop != s->tout) {
      s->tout = stop;
      s->tout_steps = 0;
    }
    /* the def's max_steps bounds the steps toward one output time, as one IDASolve would */
    long slice = s->def.max_steps - s->tout_steps, n0 = 0, n1 = 0;
    if (slice > SSIM_SLICE_STEPS) slice = SSIM_SLICE_STEPS;
    if (IDASetMaxNumSteps(s->ida, slice) != IDA_SUCCESS || IDASetStopTime(s->ida, brk < INFINITY ? brk : 1e300) != IDA_SUCCESS) {
      rc = ssim_fail_at(s, s->t, 0);
      break;
    }
    IDAGetNumSteps(s->ida, &n0);
    s->ida_msg[0] = s->ws_msg[0] = '\0';
    int flag = IDA_SUCCESS;
    /* IDA refuses a first output within 2 u (|t0| + |tout|) of its (re)start (its own test in
     * IDASolve, "tout too close to t0": a sample time 1e-16 s after a command):
     * that time is reached as it stands */
    if (n0 == 0 && stop - s->t < 2 * DBL_EPSILON * (fabs(s->t) + fabs(stop))) tret = stop;
    else flag = IDASolve(s->ida, stop, &tret, s->yy, s->yp, IDA_NORMAL);
    IDAGetNumSteps(s->ida, &n1);
    s->tout_steps += n1 - n0;
    if (flag == IDA_TOO_MUCH_WORK && s->tout_steps < s->def.max_steps) flag = IDA_SUCCESS;
    else if (flag == IDA_TOO_MUCH_WORK)
      snprintf(s->ida_msg, sizeof s->ida_msg, "%ld steps (max_steps) taken before reaching t = %.9g s", s->tout_steps, stop);
    if (flag < 0) {
      rc = ssim_fail_at(s, tret, flag);
      break;
    }
    /* a slice that ended before stop leaves IDA's corrector iterate in yy; a caller that stops
     * here (a tick's deadline) must see what IDASolve returns for an output at this very time
     * (its interpolant at t_n, the sum of the step's differences), or a replay that reaches
     * this time as an output would differ from the live room in the last bits */
    if (tret < stop && ((flag = IDAGetDky(s->ida, tret, 0, s->yy)) < 0 || (flag = IDAGetDky(s->ida, tret, 1, s->yp)) < 0)) {
      rc = ssim_fail_at(s, tret, flag);
      break;
    }
    memcpy(s->y_good, N_VGetArrayPointer(s->yy), sizeof(double) * (size_t)s->ny);
    if (tret >= stop) {
      s->t = stop;
      s->tout = NAN;
      if (stop == brk && ssim_restart_ida(s)) {
        s->failed = 1;
        s->frame.failed = 1;
        rc = -1;
        break;
      }
    } else {
      s->t = tret;     /* the slice's steps ended before stop: go on from IDA's own state */
    }
    if (s->t < t_target && wall_now() > deadline) {
      rc = 1;
      break;
    }
  }
  s->base.wall_s += wall_now() - w0;
  /* after a failure too: the frame holds the last good state the message names, where a change
   * goes on from, so that a recording's failure and the commands after it carry that time (it is
   * past the last call's t when slices of steps went well before the failing one) */
  ssim_fill_frame(s);
  if (rc < 0) return -1;
  if (rc == 0) {
    judge(s);
    ssim_fill_stats(s);
  }
  return rc;
}

/* t = 0, at rest on the trajectory (or at the closed loop's equilibrium near it), statistics
 * from zero */
int ssim_restart(SpatialSim *s) {
  if (ssim_start_pose(s, s->err, sizeof s->err)) {
    s->failed = 1;
    ssim_fill_frame(s);
    return -1;
  }
  s->t = s->t_judged = 0;
  s->tout = NAN;
  s->dist_t = NAN;
  s->failed = 0;
  s->err[0] = '\0';
  s->frame.held_samples = 0;
  sctl_forget(&s->cw);
  if (init_winches(s, 0.0) || ssim_restart_ida(s)) {
    s->failed = 1;
    ssim_fill_frame(s);
    return -1;
  }
  memset(&s->base, 0, sizeof s->base);
  s->f_evals = 0;
  s->cat.solves = 0;
  ssim_fill_frame(s);
  return 0;
}
