/* The closed-loop simulator: SUNDIALS IDA (variable-order BDF, dense direct solver) on
 * F(t, y, y') = [q' - v; f(q, v, v', tau(t, q, v), F_D(t), F_d(t))] = 0, y = [q, v], the
 * implicit equations of motion (89) closed by the PD controller of Fig. 15. */
#include "sim/sim.h"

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

#include "sim/controller.h"

#define NY 12
#define SIM_INIT_STEP 1e-6   /* s, IDA's first step after every (re)start */

struct Sim {
  SimDef def;                 /* current definition (gains, disturbances, trajectory change) */
  SimDef def0;                /* as created, for sim_reset */
  Model model;
  ModelData md;               /* scratch for residual evaluations */
  ResolverWork rw;
  ControlOut co;

  SUNContext ctx;
  N_Vector yy, yp;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *ida;

  double t;                   /* time of the current frame */
  double t_judged;            /* end of the last completed advance: push/saturation time */
  double bp_done;             /* the last breakpoint (or change) IDA was restarted at, s */
  double tout;                /* output time IDA is working toward (sim_advance_until) */
  long tout_steps;            /* IDA steps taken toward tout, across interrupted calls */
  double y_good[NY];          /* state of the current frame, the last good one */
  SimStats base;              /* counters of IDA runs before the last IDAReInit */
  long f_evals;               /* evaluations of f (residual and Jacobian columns) */
  long jac_evals;
  SimFrame frame;

  double dist_t;              /* cache: disturbances at dist_t */
  double dist_FD[3], dist_Fd[3];

  int failed;
  char err[1024];
  char ida_msg[256];
  char ws_msg[160];           /* why the last rejected state was outside the workspace */
};

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void disturbances_at(Sim *s, double t, double FD[3], double Fd[3]) {
  if (t != s->dist_t) {
    double F[3];
    memset(s->dist_FD, 0, sizeof s->dist_FD);
    memset(s->dist_Fd, 0, sizeof s->dist_Fd);
    for (int i = 0; i < s->def.n_dist; i++) {
      dist_eval(&s->def.dist[i], t, F);
      double *acc = s->def.dist[i].target == DIST_MICRO ? s->dist_Fd : s->dist_FD;
      for (int k = 0; k < 3; k++) acc[k] += F[k];
    }
    s->dist_t = t;
  }
  memcpy(FD, s->dist_FD, sizeof s->dist_FD);
  memcpy(Fd, s->dist_Fd, sizeof s->dist_Fd);
}

/* The workspace: each platform centre inside the circle its cables leave it (|G| < R_A - R_B,
 * |g - G| < R_a - R_b) and every cable longer than zero. -1 (and ws_msg) outside: fatal for
 * IDA, since a recoverable error would only make it creep towards the boundary in ever smaller
 * steps; 1 for a state that is not finite (recoverable: IDA retries with a smaller step). */
static int outside_workspace(Sim *s, const double *y) {
  const ModelParams *p = &s->model.p;
  for (int k = 0; k < NY; k++)
    if (!isfinite(y[k])) return 1;
  double rM = hypot(y[0], y[1]), rm = hypot(y[3] - y[0], y[4] - y[1]);
  if (rM >= p->R_A - p->R_B) {
    snprintf(s->ws_msg, sizeof s->ws_msg, "macro platform left the workspace (|G| = %.6g m >= R_A - R_B)", rM);
    return -1;
  }
  if (rm >= p->R_a - p->R_b) {
    snprintf(s->ws_msg, sizeof s->ws_msg, "micro platform left the workspace (|g - G| = %.6g m >= R_a - R_b)", rm);
    return -1;
  }
  return 0;
}

/* kinematics, velocity and the controller at state y and time t; nonzero as
 * outside_workspace, or 1 if the resolver failed */
static int control_at(Sim *s, double t, const double *y) {
  ModelData *d = &s->md;
  memcpy(d->q, y, sizeof d->q);
  memcpy(d->qd, y + 6, sizeof d->qd);
  int ws = outside_workspace(s, y);
  if (ws) return ws;
  model_kinematics(&s->model, d);
  for (int i = 0; i < MODEL_NC; i++)
    if (!(d->L[i] > 1e-9) || !(d->l[i] > 1e-9)) return 1;
  model_velocity(&s->model, d);
  double q_des[6], qd_des[6];
  traj_eval(&s->def.traj, t, q_des, qd_des, NULL);
  int rc = s->def.resolver == SIM_RESOLVER_FEASIBLE
               ? sim_control_feasible(&s->model, d, s->def.gains, s->def.tau_min, q_des, qd_des, &s->rw, &s->co)
               : sim_control(&s->model, d, s->def.gains, q_des, qd_des, &s->rw, &s->co);
  if (rc != 0) return 1;
  return 0;
}

/* f(q, v, v') of eq (89) with the controller's tensions; 0 ok, 1 recoverable, -1 fatal */
static int eval_f(Sim *s, double t, const double *y, const double *vdot, double f[6]) {
  int rc = control_at(s, t, y);
  if (rc) return rc;
  double FD[3], Fd[3];
  disturbances_at(s, t, FD, Fd);
  memcpy(s->md.qdd, vdot, sizeof s->md.qdd);
  model_dynamics(&s->model, &s->md, s->co.tau, FD, Fd, f);
  s->f_evals++;
  for (int k = 0; k < 6; k++)
    if (!isfinite(f[k])) return 1;
  return 0;
}

static int residual(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *user) {
  Sim *s = user;
  const double *y = N_VGetArrayPointer(yy), *ydot = N_VGetArrayPointer(yp);
  double *r = N_VGetArrayPointer(rr);
  for (int k = 0; k < 6; k++) r[k] = ydot[k] - y[6 + k];
  return eval_f(s, t, y, ydot + 6, r + 6);
}

/* dF/dy + cj dF/dy': the kinematic rows exactly, df/dv' = Mass(q) from model_mass_bias, and
 * df/dy by forward differences of f (controller and saturation included) */
static int jacobian(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix J,
                    void *user, N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)rr; (void)t1; (void)t2; (void)t3;
  Sim *s = user;
  const double *y = N_VGetArrayPointer(yy), *ydot = N_VGetArrayPointer(yp);
  double f0[6], f1[6], yt[NY], Mass[36], bias[6];
  s->jac_evals++;
  SUNMatZero(J);
  for (int k = 0; k < 6; k++) {
    SM_ELEMENT_D(J, k, k) = cj;
    SM_ELEMENT_D(J, k, 6 + k) = -1.0;
  }
  int rc = eval_f(s, t, y, ydot + 6, f0);
  if (rc) return rc;
  model_mass_bias(&s->model, &s->md, Mass, bias);
  memcpy(yt, y, sizeof yt);
  for (int j = 0; j < NY; j++) {
    double h = sqrt(DBL_EPSILON) * fmax(fabs(y[j]), j % 6 < 2 || j % 6 == 3 || j % 6 == 4 ? 1.0 : 0.1);
    yt[j] = y[j] + h;
    h = yt[j] - y[j];
    if ((rc = eval_f(s, t, yt, ydot + 6, f1)) != 0) return rc;
    for (int i = 0; i < 6; i++) SM_ELEMENT_D(J, 6 + i, j) = (f1[i] - f0[i]) / h;
    yt[j] = y[j];
  }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) SM_ELEMENT_D(J, 6 + i, 6 + j) += cj * Mass[6 * i + j];
  return 0;
}

static void error_handler(int code, const char *module, const char *function, char *msg, void *user) {
  (void)module;
  Sim *s = user;
  if (code < 0) snprintf(s->ida_msg, sizeof s->ida_msg, "%s: %s", function, msg);
}

/* y' consistent with y at t: q' = v and Mass v' = -f(q, v, 0) (f is affine in v') */
static int consistent_yp(Sim *s, double t, const double *y, double *ydot) {
  double f0[6], zero[6] = {0}, Mass[36], bias[6];
  lapack_int ipiv[6];
  if (eval_f(s, t, y, zero, f0)) return -1;
  model_mass_bias(&s->model, &s->md, Mass, bias);
  /* Mass is row-major: solve Mass^T^T, i.e. pass it as column-major transpose with 'T'-free
   * trick: transpose in place into column-major */
  double Acm[36];
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) Acm[i + 6 * j] = Mass[6 * i + j];
  double b[6];
  for (int i = 0; i < 6; i++) b[i] = -f0[i];
  if (LAPACKE_dgesv_work(LAPACK_COL_MAJOR, 6, 1, Acm, 6, ipiv, b, 6) != 0) return -1;
  for (int k = 0; k < 6; k++) {
    ydot[k] = y[6 + k];
    ydot[6 + k] = b[k];
  }
  return 0;
}

static void accumulate_counters(Sim *s) {
  long v = 0;
  if (IDAGetNumSteps(s->ida, &v) == IDA_SUCCESS) s->base.steps += v;
  if (IDAGetNumResEvals(s->ida, &v) == IDA_SUCCESS) s->base.residual_evals += v;
  if (IDAGetNumErrTestFails(s->ida, &v) == IDA_SUCCESS) s->base.error_test_fails += v;
  if (IDAGetNumNonlinSolvConvFails(s->ida, &v) == IDA_SUCCESS) s->base.nonlin_conv_fails += v;
}

/* (re)start IDA at time t from state y */
static int restart_at(Sim *s, double t, const double *y) {
  double *yv = N_VGetArrayPointer(s->yy), *ypv = N_VGetArrayPointer(s->yp);
  memcpy(yv, y, sizeof(double) * NY);
  s->dist_t = NAN;
  if (consistent_yp(s, t, yv, ypv) != 0) {
    snprintf(s->err, sizeof s->err, "no consistent initial derivative at t = %.6g s (pose outside the workspace?)", t);
    return -1;
  }
  accumulate_counters(s);
  s->base.reinits++;
  /* a fixed first step: IDA would otherwise guess it from the next output time, and the
   * solution would depend on how often the caller samples it (live vs replayed runs) */
  if (IDAReInit(s->ida, t, s->yy, s->yp) != IDA_SUCCESS || IDASetInitStep(s->ida, SIM_INIT_STEP) != IDA_SUCCESS) {
    snprintf(s->err, sizeof s->err, "IDAReInit failed at t = %.6g s", t);
    return -1;
  }
  return 0;
}

static void fill_frame(Sim *s) {
  SimFrame *fr = &s->frame;
  const double *y = s->y_good;
  fr->t = s->t;
  memcpy(fr->q, y, sizeof fr->q);
  memcpy(fr->qd, y + 6, sizeof fr->qd);
  traj_eval(&s->def.traj, s->t, fr->q_des, fr->qd_des, NULL);
  for (int k = 0; k < 6; k++) fr->err[k] = fr->q_des[k] - fr->q[k];
  if (control_at(s, s->t, y) == 0) {
    memcpy(fr->L, s->md.L, sizeof fr->L);
    memcpy(fr->l, s->md.l, sizeof fr->l);
    model_limb_angles(&s->md, fr->alpha, fr->beta);
    memcpy(fr->tau, s->co.tau, sizeof fr->tau);
    memcpy(fr->tau_cmd, s->co.tau_cmd, sizeof fr->tau_cmd);
    memcpy(fr->saturated, s->co.saturated, sizeof fr->saturated);
    memcpy(fr->push, s->co.push, sizeof fr->push);
    fr->infeasible = s->co.infeasible != 0;
  }
  disturbances_at(s, s->t, fr->F_D, fr->F_d);
  fr->stats = s->base;
  long v = 0;
  if (IDAGetNumSteps(s->ida, &v) == IDA_SUCCESS) fr->stats.steps += v;
  if (IDAGetNumResEvals(s->ida, &v) == IDA_SUCCESS) fr->stats.residual_evals += v;
  if (IDAGetNumErrTestFails(s->ida, &v) == IDA_SUCCESS) fr->stats.error_test_fails += v;
  if (IDAGetNumNonlinSolvConvFails(s->ida, &v) == IDA_SUCCESS) fr->stats.nonlin_conv_fails += v;
  fr->stats.jacobian_evals = s->jac_evals;
  fr->stats.model_evals = s->f_evals;
  double h = 0;
  if (IDAGetLastStep(s->ida, &h) == IDA_SUCCESS) fr->stats.last_step = h;
  fr->failed = s->failed;
}

/* earliest discontinuity strictly after t: trajectory knots and disturbance start/end */
/* the first discontinuity after the last one IDA was restarted at (or the last change): by
 * that rather than by the current time, so that an advance ending a hair before a
 * breakpoint (steps of 0.01 s added up to 9.99999999999983) still stops and restarts there,
 * as an advance straight across it does */
static double next_breakpoint(const Sim *s) {
  double best = INFINITY, done = s->bp_done;
  for (int k = 0; k < s->def.traj.n; k++)
    if (s->def.traj.w[k].t > done && s->def.traj.w[k].t < best) best = s->def.traj.w[k].t;
  for (int i = 0; i < s->def.n_dist; i++) {
    double bp[2];
    int n = dist_breakpoints(&s->def.dist[i], bp);
    for (int j = 0; j < n; j++)
      if (bp[j] > done && bp[j] < best) best = bp[j];
  }
  return best;
}

static void free_def(SimDef *def) {
  for (int i = 0; i < def->n_dist; i++) dist_free(&def->dist[i]);
  def->n_dist = 0;
}

static int copy_def(SimDef *dst, const SimDef *src) {
  *dst = *src;
  for (int i = 0; i < src->n_dist; i++) {
    memset(&dst->dist[i].csv, 0, sizeof dst->dist[i].csv);
    if (dist_copy(&dst->dist[i], &src->dist[i]) != 0) {
      dst->n_dist = i;
      free_def(dst);
      return -1;
    }
  }
  return 0;
}

/* the initial state of the definition: on the trajectory at t = 0 */
static int start(Sim *s) {
  double q[6], qd[6];
  traj_eval(&s->def.traj, 0.0, q, qd, NULL);
  memcpy(s->y_good, q, sizeof q);
  memcpy(s->y_good + 6, qd, sizeof qd);
  s->t = 0;
  s->t_judged = 0;
  s->bp_done = 0;
  s->tout = NAN;
  memset(&s->base, 0, sizeof s->base);
  s->base.reinits = -1;
  s->jac_evals = 0;
  s->f_evals = 0;
  s->failed = 0;
  s->err[0] = '\0';
  if (restart_at(s, 0.0, s->y_good) != 0) return -1;
  memset(&s->base, 0, sizeof s->base);
  fill_frame(s);
  return 0;
}

Sim *sim_create(const SimDef *def, char *err, size_t errlen) {
  if (sim_check_def(def, err, errlen) != 0) return NULL;
  Sim *s = calloc(1, sizeof *s);
  if (!s) { snprintf(err, errlen, "out of memory"); return NULL; }
  if (copy_def(&s->def, def) != 0 || copy_def(&s->def0, def) != 0) {
    snprintf(err, errlen, "out of memory");
    goto fail;
  }
  model_init(&s->model, &def->params);
  if (resolver_init(&s->rw) != 0) { snprintf(err, errlen, "LAPACK workspace query failed"); goto fail; }
  if (SUNContext_Create(NULL, &s->ctx) != 0) { snprintf(err, errlen, "SUNContext_Create failed"); goto fail; }
  s->yy = N_VNew_Serial(NY, s->ctx);
  s->yp = N_VNew_Serial(NY, s->ctx);
  s->A = SUNDenseMatrix(NY, NY, s->ctx);
  if (!s->yy || !s->yp || !s->A) { snprintf(err, errlen, "SUNDIALS allocation failed"); goto fail; }
  s->LS = SUNLinSol_Dense(s->yy, s->A, s->ctx);
  s->ida = IDACreate(s->ctx);
  if (!s->LS || !s->ida) { snprintf(err, errlen, "IDACreate failed"); goto fail; }
  N_VConst(0.0, s->yy);
  N_VConst(0.0, s->yp);
  if (IDAInit(s->ida, residual, 0.0, s->yy, s->yp) != IDA_SUCCESS ||
      IDASetUserData(s->ida, s) != IDA_SUCCESS ||
      IDASetErrHandlerFn(s->ida, error_handler, s) != IDA_SUCCESS ||
      IDASStolerances(s->ida, def->rtol, def->atol) != IDA_SUCCESS ||
      IDASetLinearSolver(s->ida, s->LS, s->A) != IDA_SUCCESS ||
      IDASetJacFn(s->ida, jacobian) != IDA_SUCCESS ||
      IDASetMaxNumSteps(s->ida, def->max_steps) != IDA_SUCCESS ||
      (def->max_step > 0 && IDASetMaxStep(s->ida, def->max_step) != IDA_SUCCESS)) {
    snprintf(err, errlen, "IDA setup failed: %s", s->ida_msg);
    goto fail;
  }
  if (start(s) != 0) { snprintf(err, errlen, "%s", s->err); goto fail; }
  return s;
fail:
  sim_destroy(s);
  return NULL;
}

void sim_destroy(Sim *s) {
  if (!s) return;
  if (s->ida) IDAFree(&s->ida);
  if (s->LS) SUNLinSolFree(s->LS);
  if (s->A) SUNMatDestroy(s->A);
  if (s->yp) N_VDestroy(s->yp);
  if (s->yy) N_VDestroy(s->yy);
  if (s->ctx) SUNContext_Free(&s->ctx);
  free_def(&s->def);
  free_def(&s->def0);
  free(s);
}

/* the largest row of the residual at IDA's last state, as stage and axis */
static void worst_row(Sim *s, double t, char *out, size_t n) {
  static const char *const row[NY] = {"macro x'", "macro y'", "macro phi'", "micro x'", "micro y'", "micro psi'",
                                      "macro fx", "macro fy", "macro mz", "micro fx", "micro fy", "micro mz"};
  N_Vector rr = N_VClone(s->yy);
  out[0] = '\0';
  if (!rr) return;
  long evals = s->f_evals;          /* a look, not a step: the counters stay IDA's */
  int rc = residual(t, s->yy, s->yp, rr, s);
  s->f_evals = evals;
  const double *v = N_VGetArrayPointer(rr);
  int worst = 0;
  for (int i = 1; i < NY; i++)
    if (!(fabs(v[i]) <= fabs(v[worst]))) worst = i;
  if (rc == 0) snprintf(out, n, "; largest residual row: %s (%.3g)", row[worst], v[worst]);
  else snprintf(out, n, "; the residual cannot be evaluated at IDA's last state (outside the workspace or not finite)");
  N_VDestroy(rr);
}

static void fail_with(Sim *s, int flag, double t) {
  char *name = IDAGetReturnFlagName(flag), worst[160];
  const double *y = s->y_good;
  worst_row(s, t, worst, sizeof worst);
  snprintf(s->err, sizeof s->err, "solver failed with %s at t = %.9g s%s%s%s%s; last good state kept at t = %.9g s: "
           "macro [%.6g m, %.6g m, %.6g rad], micro [%.6g m, %.6g m, %.6g rad]%s",
           name ? name : "an unknown flag", t, s->ida_msg[0] ? ": " : "", s->ida_msg,
           s->ws_msg[0] ? "; " : "", s->ws_msg, s->t, y[0], y[1], y[2], y[3], y[4], y[5], worst);
  free(name);
  s->failed = 1;
  s->frame.failed = 1;
}

/* IDA steps per IDASolve call: between calls the wall clock is looked at. IDA returns
 * IDA_TOO_MUCH_WORK after that many steps with its state untouched, so calling it again goes
 * on exactly as one longer call would (SUNDIALS IDA guide, IDASetMaxNumSteps). */
#define SIM_SLICE_STEPS 20

int sim_advance(Sim *s, double t_end) { return sim_advance_until(s, t_end, INFINITY); }

int sim_advance_until(Sim *s, double t_end, double deadline) {
  if (s->failed) return -1;
  if (!(t_end >= s->t)) {
    if (isnan(t_end)) { snprintf(s->err, sizeof s->err, "advance: time is not a number"); return -1; }
    return 0;
  }
  double w0 = wall_now();
  int interrupted = 0;
  while (s->t < t_end) {
    double stop = next_breakpoint(s);
    double tout = fmin(stop, t_end);
    if (tout != s->tout) {
      s->tout = tout;
      s->tout_steps = 0;
    }
    /* the def's max_steps bounds the steps toward one output time, as one IDASolve would */
    long slice = s->def.max_steps - s->tout_steps;
    if (slice > SIM_SLICE_STEPS) slice = SIM_SLICE_STEPS;
    IDASetMaxNumSteps(s->ida, slice);
    IDASetStopTime(s->ida, isfinite(stop) ? stop : 1e300);
    double tret = s->t;
    long nst0 = 0, nst1 = 0;
    IDAGetNumSteps(s->ida, &nst0);
    s->ida_msg[0] = '\0';
    s->ws_msg[0] = '\0';
    int flag = IDA_SUCCESS;
    /* IDA refuses a first output within 2 u (|t0| + |tout|) of its (re)start (its own test in
     * IDASolve, "tout too close to t0": a row's sample time 1e-16 s after a command):
     * that time is reached as it stands */
    if (nst0 == 0 && tout - s->t < 2 * DBL_EPSILON * (fabs(s->t) + fabs(tout))) tret = tout;
    else flag = IDASolve(s->ida, tout, &tret, s->yy, s->yp, IDA_NORMAL);
    IDAGetNumSteps(s->ida, &nst1);
    s->tout_steps += nst1 - nst0;
    if (flag == IDA_TOO_MUCH_WORK && s->tout_steps < s->def.max_steps) flag = IDA_SUCCESS;
    else if (flag == IDA_TOO_MUCH_WORK)
      snprintf(s->ida_msg, sizeof s->ida_msg, "%ld steps (max_steps) taken before reaching t = %.9g s",
               s->tout_steps, tout);
    if (flag < 0) {
      fail_with(s, flag, tret);
      break;
    }
    /* a slice that ended before tout: what IDASolve returns for an output at this step's time
     * (its interpolant at t_n), so that a change made here when a deadline cuts is the one a
     * replay makes (as in spatial_sim.c) */
    if (tret < tout && (IDAGetDky(s->ida, tret, 0, s->yy) != IDA_SUCCESS || IDAGetDky(s->ida, tret, 1, s->yp) != IDA_SUCCESS)) {
      fail_with(s, IDA_ILL_INPUT, tret);
      break;
    }
    const double *y = N_VGetArrayPointer(s->yy);
    for (int k = 0; k < NY; k++)
      if (!isfinite(y[k])) { fail_with(s, IDA_RES_FAIL, tret); break; }
    if (s->failed) break;
    memcpy(s->y_good, y, sizeof s->y_good);
    s->t = tret;
    if (flag == IDA_TSTOP_RETURN || tret >= stop) {
      s->t = s->bp_done = stop;
      s->tout = NAN;
      if (restart_at(s, s->t, s->y_good) != 0) { s->failed = 1; break; }
    } else if (tret >= tout) {
      s->tout = NAN;
    }
    if (s->t < t_end && wall_now() > deadline) {
      interrupted = 1;
      break;
    }
  }
  s->base.wall_s += wall_now() - w0;
  fill_frame(s);
  s->frame.stats.wall_s = s->base.wall_s;
  if (interrupted) return 1;
  /* judged once per completed advance, so an interrupted one counts as the uninterrupted */
  double dt = s->t - s->t_judged;
  s->t_judged = s->t;
  int push = 0, sat = 0, infeasible = s->frame.infeasible;
  for (int i = 0; i < MODEL_NT; i++) {
    push |= s->frame.push[i];
    sat |= s->frame.saturated[i];
  }
  if (push) s->base.push_time += dt;
  if (sat) s->base.saturated_time += dt;
  if (infeasible) s->base.infeasible_time += dt;
  s->frame.stats.push_time = s->base.push_time;
  s->frame.stats.saturated_time = s->base.saturated_time;
  s->frame.stats.infeasible_time = s->base.infeasible_time;
  return s->failed ? -1 : 0;
}

int sim_reset(Sim *s) {
  free_def(&s->def);
  if (copy_def(&s->def, &s->def0) != 0) {
    snprintf(s->err, sizeof s->err, "out of memory");
    s->failed = 1;
    return -1;
  }
  model_init(&s->model, &s->def.params);
  return start(s);
}

int sim_restart(Sim *s) { return start(s); }

const SimFrame *sim_frame(const Sim *s) { return &s->frame; }
const SimDef *sim_def(const Sim *s) { return &s->def; }
const char *sim_error(const Sim *s) { return s->err; }

/* apply a change at the current time: restart IDA from the last good state */
static int apply_change(Sim *s) {
  s->bp_done = s->t;
  s->failed = 0;
  s->err[0] = '\0';
  if (restart_at(s, s->t, s->y_good) != 0) {
    s->failed = 1;
    return -1;
  }
  fill_frame(s);
  return 0;
}

int sim_set_gains(Sim *s, SimStage stage, const Gains *g, char *err, size_t errlen) {
  if (stage != SIM_MACRO && stage != SIM_MICRO) { snprintf(err, errlen, "stage: must be macro or micro"); return -1; }
  for (int k = 0; k < 3; k++)
    if (!isfinite(g->kp[k]) || !isfinite(g->kd[k]) || g->kp[k] < 0 || g->kd[k] < 0) {
      snprintf(err, errlen, "%s: gains must be finite and >= 0", !isfinite(g->kp[k]) || g->kp[k] < 0 ? "kp" : "kd");
      return -1;
    }
  s->def.gains[stage] = *g;
  if (apply_change(s) != 0) { snprintf(err, errlen, "%s", s->err); return -1; }
  return 0;
}

int sim_add_disturbance(Sim *s, const Disturbance *d, char *err, size_t errlen) {
  if (s->def.n_dist >= SIM_MAX_DIST) { snprintf(err, errlen, "disturbances: at most %d at once", SIM_MAX_DIST); return -1; }
  if (dist_check(d, err, errlen) != 0) return -1;
  if (d->target > DIST_MICRO || d->six) { snprintf(err, errlen, "target: [fx, fy, tau] on macro or micro"); return -1; }
  for (int k = 0; k < 3; k++)
    if (fabs(d->F[k]) > s->def.force_limit) {
      snprintf(err, errlen, "F: |%g| beyond the force limit %g", d->F[k], s->def.force_limit);
      return -1;
    }
  Disturbance *slot = &s->def.dist[s->def.n_dist];
  memset(slot, 0, sizeof *slot);
  if (dist_copy(slot, d) != 0) { snprintf(err, errlen, "out of memory"); return -1; }
  s->def.n_dist++;
  if (apply_change(s) != 0) { snprintf(err, errlen, "%s", s->err); return -1; }
  return 0;
}

void sim_clear_disturbances(Sim *s) {
  free_def(&s->def);
  apply_change(s);
}

int sim_set_trajectory(Sim *s, const Trajectory *tr, char *err, size_t errlen) {
  if (traj_check(tr, err, errlen) != 0) return -1;
  s->def.traj = *tr;
  if (apply_change(s) != 0) { snprintf(err, errlen, "%s", s->err); return -1; }
  return 0;
}

int sim_linearize(Sim *s, double A[144]) {
  /* dF/dy from the IDA Jacobian with cj = 0, then A = -(dF/dy')^-1 dF/dy, dF/dy' = [I 0; 0 Mass] */
  double ydot[NY], Mass[36], bias[6];
  if (consistent_yp(s, s->t, s->y_good, ydot) != 0) return -1;
  N_Vector y = N_VMake_Serial(NY, s->y_good, s->ctx), yp = N_VMake_Serial(NY, ydot, s->ctx);
  SUNMatrix J = SUNDenseMatrix(NY, NY, s->ctx);
  int rc = (y && yp && J) ? jacobian(s->t, 0.0, y, yp, NULL, J, s, NULL, NULL, NULL) : -1;
  if (rc == 0) model_mass_bias(&s->model, &s->md, Mass, bias);
  double Mcm[36], B[6 * NY];
  lapack_int ipiv[6];
  for (int i = 0; i < 6 && rc == 0; i++)
    for (int j = 0; j < 6; j++) Mcm[i + 6 * j] = Mass[6 * i + j];
  for (int i = 0; i < 6 && rc == 0; i++)
    for (int j = 0; j < NY; j++) B[i + 6 * j] = -SM_ELEMENT_D(J, 6 + i, j);
  if (rc == 0 && LAPACKE_dgesv_work(LAPACK_COL_MAJOR, 6, NY, Mcm, 6, ipiv, B, 6) != 0) rc = -1;
  for (int i = 0; i < 6 && rc == 0; i++)
    for (int j = 0; j < NY; j++) {
      A[NY * i + j] = -SM_ELEMENT_D(J, i, j);   /* q' = v */
      A[NY * (6 + i) + j] = B[i + 6 * j];
    }
  if (J) SUNMatDestroy(J);
  if (y) N_VDestroy(y);
  if (yp) N_VDestroy(yp);
  return rc == 0 ? 0 : -1;
}

int sim_set_resolver(Sim *s, SimResolver r, char *err, size_t errlen) {
  if (r != SIM_RESOLVER_PINV && r != SIM_RESOLVER_FEASIBLE) {
    snprintf(err, errlen, "resolver: must be pinv or feasible");
    return -1;
  }
  s->def.resolver = r;
  return apply_change(s) == 0 ? 0 : (snprintf(err, errlen, "%s", s->err), -1);
}
