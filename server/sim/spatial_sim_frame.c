/* The spatial closed loop's frame and solver statistics (spatial_sim.h, ssim_frame). */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <string.h>

/* st += IDA's counters since its last (re)start */
void  ssim_add_counters(const SpatialSim *s, SimStats *st) {
  long v = 0;
  if (IDAGetNumSteps(s->ida, &v) == IDA_SUCCESS) st->steps += v;
  if (IDAGetNumResEvals(s->ida, &v) == IDA_SUCCESS) st->residual_evals += v;
  if (IDAGetNumErrTestFails(s->ida, &v) == IDA_SUCCESS) st->error_test_fails += v;
  if (IDAGetNumNonlinSolvConvFails(s->ida, &v) == IDA_SUCCESS) st->nonlin_conv_fails += v;
  if (IDAGetNumJacEvals(s->ida, &v) == IDA_SUCCESS) st->jacobian_evals += v;
}

/* the frame at the current time and state */
void  ssim_fill_frame(SpatialSim *s) {
  SpatialFrame *f = &s->frame;
  const Robot *r = &s->def.robot;
  double Fbuf[ROBOT_MAX_DOF];
  f->t = s->t;
  /* a look at the state must not change what ctc holds or where the LP starts from (the run
   * would depend on its sampling) */
  SctlLook look;
  sctl_look_begin(&s->cw, &look);
  int ctl = ssim_control_at(s, s->t, s->y_good);
  sctl_look_end(&s->cw, &look);
  const double *F = ssim_external_at(s, s->t, Fbuf);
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
    if (ctl == 0) {   /* the law's own error at this state: the same numbers */
      memcpy(f->err_rot[j], s->co.err_rot[j], sizeof f->err_rot[j]);
    } else {
      spatial_quat_mul(f->q_des[j], qinv, dq);
      spatial_quat_to_rotvec(dq, f->err_rot[j]);
    }
    memcpy(f->F_ext[j], F + 6 * j, sizeof f->F_ext[j]);
    f->quat_drift = fmax(f->quat_drift, fabs(qn - 1.0));
  }
  for (int i = 0; i < r->n_cables; i++) {
    memcpy(f->A[i], s->d.A[i], sizeof f->A[i]);
    memcpy(f->B[i], s->d.B[i], sizeof f->B[i]);
    f->L[i] = s->d.L[i];
    f->tau[i] = s->tau_app[i];
    f->tau_cmd[i] = s->co.tau_cmd[i];
    f->saturated[i] = s->co.saturated[i];
    f->push[i] = s->co.push[i];
  }
  f->infeasible = s->co.infeasible;
  f->n_cat = s->cat.n_cat;
  ssim_cable_loads(s, s->t);
  if (s->cat.n_cat) {   /* the catenaries at this state, for the frame's shapes and tensions */
    const CatenarySol *guess = ctl == 0 && !s->cat.wind ? s->cw.cat_last : NULL;   /* the look's own, at this d */
    if (splant_solve_frame(&s->cat, &s->def.robot, &s->d, s->tau_app, guess, f->cat)) memset(f->cat, 0, sizeof f->cat);
    for (int i = 0; i < r->n_cables; i++) memcpy(f->cat_load[i], s->cat.wind ? s->cat.q[i] : r->gravity, sizeof f->cat_load[i]);
    f->cat_iterations_max = s->cat.iters_max;
    f->cat_solves = s->cat.solves;
  }
  f->n_lump = s->lump.n;
  if (s->lump.n) ssim_lumped_frame(s);
  f->held = s->co.held;
  f->winch_power_W = 0;
  for (int k = 0; k < s->nw; k++) f->winch_power_W = fmax(f->winch_power_W, fabs(s->tau_app[s->wcab[k]] * s->d.Ld[s->wcab[k]]));
  f->winch_limited = (unsigned char)s->wlimited;
  f->failed = s->failed;
  ssim_fill_stats(s);
}

/* the solver statistics of the frame */
void  ssim_fill_stats(SpatialSim *s) {
  SpatialFrame *f = &s->frame;
  f->stats = s->base;
  ssim_add_counters(s, &f->stats);
  f->stats.model_evals = s->f_evals;
  double h = 0;
  if (IDAGetLastStep(s->ida, &h) == IDA_SUCCESS) f->stats.last_step = h;
  if (s->rk.order) f->stats.last_step = s->rk.h_last;
}
