/* The spatial closed loop (spatial_sim.h): IDA (variable-order BDF, dense direct solver,
 * difference-quotient Jacobian) on F(t, y, y') = 0 with y = [p, q, v, w] per body:
 *   p' - v = 0
 *   q' - (1/2) [0, w] (x) q + GAMMA (|q|^2 - 1) q = 0      (world-frame w; the last term pulls
 *                                                           the norm back to 1, docs/sim.md)
 *   r(q, v, a = v', alpha = w', tau(t, y), F_ext(t)) = 0   (server/model/spatial.h)
 * The model uses q / |q|, so the drift of |q| never reaches the physics. */
#include "sim/spatial_sim.h"

#include <float.h>
#include <ida/ida.h>
#include <lapacke.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <time.h>

#include "sim/spatial_ctrl.h"

#define GAMMA 1.0          /* 1/s: |q|^2 - 1 decays as exp(-2 GAMMA t) on top of the integration error */
#define NYB 13             /* state per body */
#define INIT_STEP 1e-6     /* s, IDA's first step after every (re)start */

struct SpatialSim {
  SpatialDef def;
  SpatialDef def0;            /* as created, for ssim_reset (owns its csv rows too) */
  SpatialData d;
  SctlWork cw;
  SctlOut co;
  SpatialTarget target;       /* of the last control_at */
  double dist_t;              /* cache: disturbances at dist_t (a Jacobian evaluates one t many times) */
  double dist_F[ROBOT_MAX_DOF];
  int nb, ny;

  SUNContext ctx;
  N_Vector yy, yp;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *ida;

  double t;
  double t_judged;            /* push, saturation: judged up to here (the last arrival) */
  double tout;                /* output time IDA is working toward (ssim_advance_until) */
  long tout_steps;            /* IDA steps taken toward tout, across interrupted calls */
  double y_good[NYB * ROBOT_MAX_BODIES];
  SimStats base;
  long f_evals;
  SpatialFrame frame;
  int failed;
  char err[1024], ida_msg[256];
};

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void ssim_desired(const SpatialDef *def, double t, SpatialTarget *o) {
  const SpatialMove *mv = &def->move;
  double u = t / mv->T;
  if (u < 0) u = 0;
  if (u > 1) u = 1;
  int moving = t >= 0 && t < mv->T;   /* the segment from t = 0 on, as the planar trajectory */
  double s = u * u * (3 - 2 * u), sd = moving ? 6 * u * (1 - u) / mv->T : 0.0;
  double sdd = moving ? (6 - 12 * u) / (mv->T * mv->T) : 0.0;
  for (int j = 0; j < def->robot.n_bodies; j++) {
    double rv[3], dq[4];
    for (int k = 0; k < 3; k++) {
      double dx = mv->to[j][k] - mv->from[j][k];
      o->p[j][k] = mv->from[j][k] + s * dx;
      o->v[j][k] = sd * dx;
      o->a[j][k] = sdd * dx;
      rv[k] = s * mv->rot[j][k];
      o->w[j][k] = sd * mv->rot[j][k];   /* rotation about a fixed world axis */
      o->alpha[j][k] = sdd * mv->rot[j][k];
    }
    spatial_quat_from_rotvec(rv, dq);
    spatial_quat_mul(dq, def->robot.body[j].q0, o->q[j]);
  }
}

void ssim_disturbances(const SpatialDef *def, double t, double *F_ext) {
  memset(F_ext, 0, sizeof(double) * (size_t)spatial_ndof(&def->robot));
  for (int i = 0; i < def->n_dist; i++) {
    double F[3];
    int j = def->dist[i].target == DIST_MICRO ? 1 : 0;
    dist_eval(&def->dist[i], t, F);
    F_ext[6 * j] += F[0];
    F_ext[6 * j + 1] += F[1];
    F_ext[6 * j + 5] += F[2];
  }
}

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
  SimRunLimits run = {def->duration, def->output_rate, def->rtol, def->atol, def->max_step, def->max_steps};
  if (sim_check_run(&run, msg, sizeof msg)) {
    /* the solver's fields are under "solver" in a scenario */
    int solver = msg[0] != 'd' && msg[0] != 'o';
    return snprintf(err, errlen, "%s%s", solver ? "solver." : "", msg), -1;
  }
  if (!(def->force_limit > 0) || !isfinite(def->force_limit)) return snprintf(err, errlen, "force_limit: must be > 0"), -1;
  if (def->end_mode != SIM_END_HOLD && def->end_mode != SIM_END_RESTART) return snprintf(err, errlen, "end: must be hold or restart"), -1;
  return 0;
}

/* ssim_disturbances at t, remembered for the next call at the same t */
static const double *disturbances_at(SpatialSim *s, double t) {
  if (t != s->dist_t) {
    ssim_disturbances(&s->def, t, s->dist_F);
    s->dist_t = t;
  }
  return s->dist_F;
}

/* kinematics, velocities and the controller at (t, y): 0 ok, 1 not finite or a zero-length
 * cable (recoverable), 1 if the resolver failed */
static int control_at(SpatialSim *s, double t, const double *y) {
  SpatialData *d = &s->d;
  const Robot *r = &s->def.robot;
  SpatialTarget *g = &s->target;
  for (int k = 0; k < s->ny; k++)
    if (!isfinite(y[k])) return 1;
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + NYB * j;
    memcpy(d->p[j], yj, sizeof d->p[j]);
    memcpy(d->q[j], yj + 3, sizeof d->q[j]);
    memcpy(d->v[j], yj + 7, sizeof d->v[j]);
    memcpy(d->w[j], yj + 10, sizeof d->w[j]);
    if (!(d->q[j][0] * d->q[j][0] + d->q[j][1] * d->q[j][1] + d->q[j][2] * d->q[j][2] + d->q[j][3] * d->q[j][3] > 0.25))
      return 1;
  }
  spatial_kinematics(r, d);
  for (int i = 0; i < r->n_cables; i++)
    if (!(d->L[i] > 1e-9)) return 1;
  spatial_velocity(r, d);
  ssim_desired(&s->def, t, g);
  if (sctl_control(r, d, s->def.gains, s->def.resolver, s->def.tau_pre, g, &s->cw, &s->co))
    return 1;
  return 0;
}

static int residual(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *user) {
  SpatialSim *s = user;
  const double *y = N_VGetArrayPointer(yy), *ydot = N_VGetArrayPointer(yp);
  double *res = N_VGetArrayPointer(rr), f[ROBOT_MAX_DOF];
  int rc = control_at(s, t, y);
  if (rc) return rc;
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + NYB * j, *q = yj + 3, *w = yj + 10, *dj = ydot + NYB * j;
    double *rj = res + NYB * j, wq[4], wv[4] = {0, w[0], w[1], w[2]};
    double n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
    spatial_quat_mul(wv, q, wq);
    for (int k = 0; k < 3; k++) rj[k] = dj[k] - yj[7 + k];
    for (int k = 0; k < 4; k++) rj[3 + k] = dj[3 + k] - 0.5 * wq[k] + GAMMA * (n2 - 1.0) * q[k];
    memcpy(s->d.a[j], dj + 7, sizeof s->d.a[j]);
    memcpy(s->d.alpha[j], dj + 10, sizeof s->d.alpha[j]);
  }
  spatial_residual(&s->def.robot, &s->d, s->co.tau, disturbances_at(s, t), f);
  s->f_evals++;
  for (int j = 0; j < s->nb; j++)
    for (int k = 0; k < 6; k++) {
      res[NYB * j + 7 + k] = f[6 * j + k];
      if (!isfinite(f[6 * j + k])) return 1;
    }
  return 0;
}

static void error_handler(int code, const char *module, const char *function, char *msg, void *user) {
  (void)module;
  SpatialSim *s = user;
  if (code < 0) snprintf(s->ida_msg, sizeof s->ida_msg, "%s: %s", function, msg);
}

/* y' consistent with y at t: p' = v, q' = (1/2) w (x) q, M [a; alpha] = -(h + W tau - F_ext) */
static int consistent_yp(SpatialSim *s, double t, const double *y, double *ydot) {
  int n = 6 * s->nb;
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], Mc[ROBOT_MAX_DOF * ROBOT_MAX_DOF], h[ROBOT_MAX_DOF];
  double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], b[ROBOT_MAX_DOF];
  lapack_int ipiv[ROBOT_MAX_DOF];
  const Robot *r = &s->def.robot;
  if (control_at(s, t, y)) return -1;
  spatial_mass_bias(r, &s->d, M, h);
  spatial_wrench_matrix(r, &s->d, W);
  const double *F = disturbances_at(s, t);
  for (int a = 0; a < n; a++) {
    double v = h[a] - F[a];
    for (int i = 0; i < r->n_cables; i++) v += W[a * r->n_cables + i] * s->co.tau[i];
    b[a] = -v;
    for (int c = 0; c < n; c++) Mc[a + n * c] = M[a * n + c];
  }
  if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, n, 1, Mc, n, ipiv, b, n) != 0) return -1;
  for (int j = 0; j < s->nb; j++) {
    const double *yj = y + NYB * j, *q = yj + 3, *w = yj + 10;
    double *dj = ydot + NYB * j, wq[4], wv[4] = {0, w[0], w[1], w[2]};
    spatial_quat_mul(wv, q, wq);
    for (int k = 0; k < 3; k++) {
      dj[k] = yj[7 + k];
      dj[7 + k] = b[6 * j + k];
      dj[10 + k] = b[6 * j + 3 + k];
    }
    for (int k = 0; k < 4; k++) dj[3 + k] = 0.5 * wq[k];
  }
  return 0;
}

static void accumulate_counters(SpatialSim *s) {
  long v = 0;
  if (IDAGetNumSteps(s->ida, &v) == IDA_SUCCESS) s->base.steps += v;
  if (IDAGetNumResEvals(s->ida, &v) == IDA_SUCCESS) s->base.residual_evals += v;
  if (IDAGetNumErrTestFails(s->ida, &v) == IDA_SUCCESS) s->base.error_test_fails += v;
  if (IDAGetNumNonlinSolvConvFails(s->ida, &v) == IDA_SUCCESS) s->base.nonlin_conv_fails += v;
  if (IDAGetNumJacEvals(s->ida, &v) == IDA_SUCCESS) s->base.jacobian_evals += v;
}

/* (re)start IDA at the current time and state */
static int restart(SpatialSim *s) {
  double *y = N_VGetArrayPointer(s->yy), *yp = N_VGetArrayPointer(s->yp);
  memcpy(y, s->y_good, sizeof(double) * (size_t)s->ny);
  if (consistent_yp(s, s->t, y, yp)) {
    snprintf(s->err, sizeof s->err, "no consistent initial accelerations at t = %.9g s (singular mass matrix or resolver)", s->t);
    return -1;
  }
  if (s->ida) {
    accumulate_counters(s);
    s->base.reinits++;
    if (IDAReInit(s->ida, s->t, s->yy, s->yp) != IDA_SUCCESS) return -1;
  }
  return IDASetInitStep(s->ida, INIT_STEP) == IDA_SUCCESS ? 0 : -1;
}

static void fill_stats(SpatialSim *s);

/* the frame at the current time and state */
static void fill_frame(SpatialSim *s) {
  SpatialFrame *f = &s->frame;
  const Robot *r = &s->def.robot;
  const double *F = disturbances_at(s, s->t);
  f->t = s->t;
  control_at(s, s->t, s->y_good);
  memcpy(f->p_des, s->target.p, sizeof f->p_des);
  memcpy(f->q_des, s->target.q, sizeof f->q_des);
  f->quat_drift = 0;
  for (int j = 0; j < s->nb; j++) {
    const double *q = s->d.q[j];
    double qn = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    double qinv[4] = {q[0] / qn, -q[1] / qn, -q[2] / qn, -q[3] / qn}, dq[4];
    memcpy(f->p[j], s->d.p[j], sizeof f->p[j]);
    memcpy(f->q[j], q, sizeof f->q[j]);
    memcpy(f->v[j], s->d.v[j], sizeof f->v[j]);
    memcpy(f->w[j], s->d.w[j], sizeof f->w[j]);
    for (int k = 0; k < 3; k++) f->err_pos[j][k] = f->p_des[j][k] - s->d.p[j][k];
    spatial_quat_mul(f->q_des[j], qinv, dq);
    spatial_quat_to_rotvec(dq, f->err_rot[j]);
    memcpy(f->F_ext[j], F + 6 * j, sizeof f->F_ext[j]);
    f->quat_drift = fmax(f->quat_drift, fabs(qn - 1.0));
  }
  for (int i = 0; i < r->n_cables; i++) {
    memcpy(f->A[i], s->d.A[i], sizeof f->A[i]);
    memcpy(f->B[i], s->d.B[i], sizeof f->B[i]);
    f->L[i] = s->d.L[i];
    f->tau[i] = s->co.tau[i];
    f->tau_cmd[i] = s->co.tau_cmd[i];
    f->saturated[i] = s->co.saturated[i];
    f->push[i] = s->co.push[i];
  }
  f->infeasible = s->co.infeasible;
  f->failed = s->failed;
  fill_stats(s);
}

/* the solver statistics of the frame */
static void fill_stats(SpatialSim *s) {
  SpatialFrame *f = &s->frame;
  f->stats = s->base;
  long v = 0;
  if (IDAGetNumSteps(s->ida, &v) == IDA_SUCCESS) f->stats.steps += v;
  if (IDAGetNumResEvals(s->ida, &v) == IDA_SUCCESS) f->stats.residual_evals += v;
  if (IDAGetNumErrTestFails(s->ida, &v) == IDA_SUCCESS) f->stats.error_test_fails += v;
  if (IDAGetNumNonlinSolvConvFails(s->ida, &v) == IDA_SUCCESS) f->stats.nonlin_conv_fails += v;
  if (IDAGetNumJacEvals(s->ida, &v) == IDA_SUCCESS) f->stats.jacobian_evals += v;
  f->stats.model_evals = s->f_evals;
  double h = 0;
  if (IDAGetLastStep(s->ida, &h) == IDA_SUCCESS) f->stats.last_step = h;
}

SpatialSim *ssim_create(const SpatialDef *def, char *err, size_t errlen) {
  SpatialSim *s;
  if (ssim_check_def(def, err, errlen)) return NULL;
  if (!(s = calloc(1, sizeof *s))) return snprintf(err, errlen, "out of memory"), NULL;
  s->def = *def;
  s->nb = def->robot.n_bodies;
  s->ny = NYB * s->nb;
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
  s->yy = N_VNew_Serial(s->ny, s->ctx);
  s->yp = N_VNew_Serial(s->ny, s->ctx);
  s->A = SUNDenseMatrix(s->ny, s->ny, s->ctx);
  if (!s->yy || !s->yp || !s->A) goto nomem;
  s->LS = SUNLinSol_Dense(s->yy, s->A, s->ctx);
  s->ida = IDACreate(s->ctx);
  if (!s->LS || !s->ida) goto nomem;
  /* start at rest on the trajectory */
  {
    ssim_desired(def, 0.0, &s->target);
    for (int j = 0; j < s->nb; j++) {
      memcpy(s->y_good + NYB * j, s->target.p[j], sizeof s->target.p[j]);
      memcpy(s->y_good + NYB * j + 3, s->target.q[j], sizeof s->target.q[j]);
    }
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
      (def->max_step > 0 && IDASetMaxStep(s->ida, def->max_step) != IDA_SUCCESS)) {
    snprintf(err, errlen, "IDA setup failed");
    ssim_destroy(s);
    return NULL;
  }
  fill_frame(s);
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
  sctl_free(&s->cw);
  for (int i = 0; i < s->def.n_dist; i++) dist_free(&s->def.dist[i]);
  for (int i = 0; i < s->def0.n_dist; i++) dist_free(&s->def0.dist[i]);
  free(s);
}

/* the first discontinuity after t: the end of the move, a disturbance's start or end */
static double next_break(const SpatialSim *s, double t) {
  double next = INFINITY;
  if (s->def.move.T > t) next = s->def.move.T;
  for (int i = 0; i < s->def.n_dist; i++) {
    double bp[2];
    int n = dist_breakpoints(&s->def.dist[i], bp);
    for (int k = 0; k < n; k++)
      if (bp[k] > t && bp[k] < next) next = bp[k];
  }
  return next;
}

int ssim_advance(SpatialSim *s, double t_target) { return ssim_advance_until(s, t_target, INFINITY); }

/* where it failed: the last good state (positions) and the largest row of the residual at IDA's
 * last state, as body and axis */
static void diagnose(SpatialSim *s, double t, char *out, size_t n) {
  static const char *const axis[NYB] = {"x'", "y'", "z'", "qw'", "qx'", "qy'", "qz'", "fx", "fy", "fz", "mx", "my", "mz"};
  const Robot *r = &s->def.robot;
  size_t len = (size_t)snprintf(out, n, "; last good state at t = %.9g s:", s->t);
  for (int j = 0; j < s->nb && len < n; j++)
    len += (size_t)snprintf(out + len, n - len, " %s p = [%.6g, %.6g, %.6g]", r->body[j].name, s->y_good[NYB * j],
                            s->y_good[NYB * j + 1], s->y_good[NYB * j + 2]);
  N_Vector rr = N_VClone(s->yy);
  if (!rr || len >= n) {
    if (rr) N_VDestroy(rr);
    return;
  }
  long evals = s->f_evals;          /* a look, not a step: the counters stay IDA's */
  int rc = residual(t, s->yy, s->yp, rr, s);
  s->f_evals = evals;
  const double *v = N_VGetArrayPointer(rr);
  int worst = -1;
  for (int i = 0; i < s->ny && rc >= 0; i++)
    if (worst < 0 || !(fabs(v[i]) <= fabs(v[worst]))) worst = i;
  if (worst >= 0 && rc == 0)
    snprintf(out + len, n - len, "; largest residual row: %s %s (%.3g)", r->body[worst / NYB].name, axis[worst % NYB], v[worst]);
  else if (rc != 0)
    snprintf(out + len, n - len, "; the residual cannot be evaluated at IDA's last state (a cable of zero length, "
                                 "a pose the controller refuses or a value that is not finite)");
  N_VDestroy(rr);
}

static int fail_at(SpatialSim *s, double t) {
  char where[400];
  s->failed = 1;
  s->frame.failed = 1;
  diagnose(s, t, where, sizeof where);
  snprintf(s->err, sizeof s->err, "IDA failed at t = %.9g s: %s%s", t, s->ida_msg[0] ? s->ida_msg : "solver error", where);
  return -1;
}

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
  s->t_judged = s->t;
}

int ssim_advance_until(SpatialSim *s, double t_target, double deadline) {
  if (s->failed) return -1;
  if (!(t_target >= s->t)) {
    if (isnan(t_target)) return snprintf(s->err, sizeof s->err, "advance: time is not a number"), -1;
    return 0;
  }
  double w0 = wall_now();
  int rc = 0;
  while (s->t < t_target) {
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
      rc = fail_at(s, s->t);
      break;
    }
    IDAGetNumSteps(s->ida, &n0);
    s->ida_msg[0] = '\0';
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
      rc = fail_at(s, tret);
      break;
    }
    memcpy(s->y_good, N_VGetArrayPointer(s->yy), sizeof(double) * (size_t)s->ny);
    if (tret >= stop) {
      s->t = stop;
      s->tout = NAN;
      if (stop == brk && restart(s)) {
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
  if (rc < 0) return -1;
  fill_frame(s);
  if (rc == 0) {
    judge(s);
    fill_stats(s);
  }
  return rc;
}

/* t = 0, at rest on the trajectory, statistics from zero */
static int start(SpatialSim *s) {
  ssim_desired(&s->def, 0.0, &s->target);
  memset(s->y_good, 0, sizeof s->y_good);
  for (int j = 0; j < s->nb; j++) {
    memcpy(s->y_good + NYB * j, s->target.p[j], sizeof s->target.p[j]);
    memcpy(s->y_good + NYB * j + 3, s->target.q[j], sizeof s->target.q[j]);
  }
  s->t = s->t_judged = 0;
  s->tout = NAN;
  s->dist_t = NAN;
  s->failed = 0;
  s->err[0] = '\0';
  if (restart(s)) {
    s->failed = 1;
    fill_frame(s);
    return -1;
  }
  memset(&s->base, 0, sizeof s->base);
  s->f_evals = 0;
  fill_frame(s);
  return 0;
}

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
  return start(s);
}

int ssim_restart(SpatialSim *s) { return start(s); }

/* a change at the current time: IDA restarts from the last good state */
static int apply_change(SpatialSim *s, char *err, size_t errlen) {
  s->failed = 0;
  s->err[0] = '\0';
  s->dist_t = NAN;
  s->tout = NAN;
  if (restart(s)) {
    s->failed = s->frame.failed = 1;
    snprintf(err, errlen, "%s", s->err);
    return -1;
  }
  fill_frame(s);
  return 0;
}

int ssim_set_gains(SpatialSim *s, int body, const SpatialGains *g, char *err, size_t errlen) {
  if (body < 0 || body >= s->nb) return snprintf(err, errlen, "stage: the robot has no body %d", body), -1;
  for (int k = 0; k < 6; k++)
    if (!isfinite(g->kp[k]) || !isfinite(g->kd[k]) || g->kp[k] < 0 || g->kd[k] < 0)
      return snprintf(err, errlen, "%s: gains must be finite and >= 0", !isfinite(g->kp[k]) || g->kp[k] < 0 ? "kp" : "kd"), -1;
  s->def.gains[body] = *g;
  return apply_change(s, err, errlen);
}

int ssim_set_resolver(SpatialSim *s, SimResolver r, char *err, size_t errlen) {
  if (r != SIM_RESOLVER_PINV && r != SIM_RESOLVER_FEASIBLE) return snprintf(err, errlen, "resolver: must be pinv or feasible"), -1;
  SimResolver was = s->def.resolver;
  s->def.resolver = r;
  if (ssim_check_def(&s->def, err, errlen)) {
    s->def.resolver = was;
    return -1;
  }
  return apply_change(s, err, errlen);
}

int ssim_add_disturbance(SpatialSim *s, const Disturbance *d, char *err, size_t errlen) {
  if (s->def.n_dist >= SIM_MAX_DIST) return snprintf(err, errlen, "disturbances: at most %d at once", SIM_MAX_DIST), -1;
  if (dist_check(d, err, errlen)) return -1;
  if (d->target == DIST_MICRO && s->nb < 2) return snprintf(err, errlen, "target: the robot has one body"), -1;
  for (int k = 0; k < 3; k++)
    if (fabs(d->F[k]) > s->def.force_limit)
      return snprintf(err, errlen, "F: |%g| beyond the force limit %g", d->F[k], s->def.force_limit), -1;
  Disturbance *slot = &s->def.dist[s->def.n_dist];
  memset(slot, 0, sizeof *slot);
  if (dist_copy(slot, d)) return snprintf(err, errlen, "out of memory"), -1;
  s->def.n_dist++;
  return apply_change(s, err, errlen);
}

void ssim_clear_disturbances(SpatialSim *s) {
  char err[sizeof s->err];
  free_dists(&s->def);
  apply_change(s, err, sizeof err);
}

const SpatialFrame *ssim_frame(const SpatialSim *s) { return &s->frame; }
const SpatialDef *ssim_def(const SpatialSim *s) { return &s->def; }
const char *ssim_error(const SpatialSim *s) { return s->err; }
