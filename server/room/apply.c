/* Commands applied to the simulator, and its advance through the row sample times: one code
 * path for the live server and the replay of its recordings (room/apply.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "room/apply.h"

/* ---- rows ------------------------------------------------------------------------------ */

static double sample_time(const CommandSampler *smp, long k) { return (double)k / smp->rate_hz; }

static void hand_over(CommandSampler *smp, const Sim *sim) {
  if (!smp->failed && smp->row && smp->row(smp->user, sim_frame(sim)) != 0) smp->failed = 1;
  smp->next_k++;
}

void room_sampler_restart(CommandSampler *smp, const Sim *sim) {
  if (!smp || !(smp->rate_hz > 0.0)) return;
  smp->next_k = 0;
  if (sim_frame(sim)->t == 0.0) hand_over(smp, sim);
}

int room_sampler_advance(CommandSampler *smp, Sim *sim, double t) {
  return room_sampler_advance_until(smp, sim, t, INFINITY);
}

int room_sampler_advance_until(CommandSampler *smp, Sim *sim, double t, double deadline) {
  if (!smp || !(smp->rate_hz > 0.0)) return sim_advance_until(sim, t, deadline);
  const SimFrame *f = sim_frame(sim);
  /* rows already passed (a sampler started late) are not written: the rows stay on the grid */
  while (sample_time(smp, smp->next_k) < f->t) smp->next_k++;
  for (double s; (s = sample_time(smp, smp->next_k)) <= t;) {
    int rc = sim_advance_until(sim, s, deadline);
    if (rc != 0) return rc;
    hand_over(smp, sim);
  }
  return sim_advance_until(sim, t, deadline);
}

/* ---- commands --------------------------------------------------------------------------- */

static int refuse(CommandError *e, CommandErrorCode code, const char *field, const char *msg) {
  e->code = code;
  snprintf(e->field, sizeof e->field, "%s", field);
  snprintf(e->message, sizeof e->message, "%s", msg);
  return -1;
}

double room_step_dt(const Command *c, double rate_hz, const CommandLimits *lim) {
  double dt = c->u.step.n > 0 ? (double)c->u.step.n / rate_hz : c->u.step.dt;
  return dt > lim->step_dt_max ? lim->step_dt_max : dt;
}

/* the body-named set_trajectory on the paper's robot (robot_from_params: bodies macro and micro,
 * dim 2) as the planar stack's waypoints; a body not named holds its desired pose of now */
static int body_named(const Sim *sim, const Command *c, double now, Trajectory *tr, CommandError *e) {
  static Robot r;          /* off the stack, as tr; callers are single-threaded */
  static SpatialMove mv;
  const SimDef *d = sim_def(sim);
  double q[6], p[2][3] = {{0, 0, 0}, {0, 0, 0}}, rot[2][3] = {{0, 0, 0}, {0, 0, 0}};
  robot_from_params(&d->params, &r);
  traj_eval(&d->traj, now, q, NULL, NULL);
  for (int j = 0; j < 2; j++) {
    p[j][0] = q[3 * j];
    p[j][1] = q[3 * j + 1];
    rot[j][2] = q[3 * j + 2];
  }
  if (codec_body_traj_resolve(&c->u.traj.bt, &r, (const double(*)[3])p, (const double(*)[3])rot,
                              c->u.traj.relative ? now : 0.0, &mv, e))
    return -1;
  memset(tr, 0, sizeof *tr);
  tr->n = mv.n;
  for (int i = 0; i < mv.n; i++) {
    tr->w[i].t = mv.t[i];
    for (int j = 0; j < 2; j++) {
      double *X = j ? tr->w[i].x : tr->w[i].X;
      X[0] = mv.p[i][j][0];
      X[1] = mv.p[i][j][1];
      X[2] = mv.rot[i][j][2];
    }
  }
  return 0;
}

int room_apply(Sim *sim, CommandSampler *smp, const Command *c, double rate_hz,
                        const CommandLimits *lim, CommandApplied *out, CommandError *e) {
  const SimFrame *f = sim_frame(sim);
  char err[512];
  memset(out, 0, sizeof *out);
  out->t = f->t;
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  switch (c->type) {
    case CMD_SET_GAINS:
      if (c->u.gains.body[0])
        return refuse(e, CERR_BAD_FIELD, "body", "body: a planar room's gains go by stage (macro or micro)");
      if (c->u.gains.six)
        return refuse(e, CERR_BAD_FIELD, "kp", "kp: a planar room takes 3 gains per stage (x, y, angle); 6 are for spatial rooms");
      if (sim_set_gains(sim, c->u.gains.stage, &c->u.gains.g, err, sizeof err) != 0)
        return refuse(e, CERR_SOLVER_FAILED, "", err);
      return 0;
    case CMD_DISTURBANCE: {
      Disturbance d;
      if (sim_def(sim)->n_dist >= SIM_MAX_DIST) {
        snprintf(err, sizeof err, "at most %d disturbances at once (send clear_disturbances)", SIM_MAX_DIST);
        return refuse(e, CERR_OUT_OF_RANGE, "", err);
      }
      if (c->u.dist.body[0]) return refuse(e, CERR_OUT_OF_RANGE, "target", "target: a planar room takes macro or micro");
      if (c->u.dist.six) return refuse(e, CERR_BAD_FIELD, "F", "F: a planar room takes [fx, fy, tau]");
      if (codec_dist_build(&c->u.dist, f->t, &d, err, sizeof err) != 0)
        return refuse(e, CERR_OUT_OF_RANGE, "", err);
      int rc = sim_add_disturbance(sim, &d, err, sizeof err);
      dist_free(&d);
      if (rc != 0) return refuse(e, CERR_SOLVER_FAILED, "", err);
      out->dist_start = d.start;
      return 0;
    }
    case CMD_CLEAR_DISTURBANCES:
      sim_clear_disturbances(sim);
      return 0;
    case CMD_RESET:
      out->reset_failed = sim_reset(sim) != 0;
      room_sampler_restart(smp, sim);
      return 0;
    case CMD_STEP: {
      double t0 = f->t;
      int rc = room_sampler_advance(smp, sim, t0 + room_step_dt(c, rate_hz, lim));
      out->step_dt = f->t - t0;
      if (rc != 0) {
        out->advance_failed = 1;
        return refuse(e, CERR_SOLVER_FAILED, "", sim_error(sim));
      }
      return 0;
    }
    case CMD_SET_TRAJECTORY: {
      static Trajectory tr;   /* 3.6 kB, off the stack; callers are single-threaded */
      if (c->u.traj.bodies) {
        if (body_named(sim, c, f->t, &tr, e)) return -1;
      } else {
        tr = c->u.traj.tr;
        if (c->u.traj.relative)
          for (int i = 0; i < tr.n; i++) tr.w[i].t += f->t;
      }
      if (sim_set_trajectory(sim, &tr, err, sizeof err) != 0)
        return refuse(e, CERR_SOLVER_FAILED, "waypoints", err);
      return 0;
    }
    case CMD_SET_RESOLVER:
      if (sim_set_resolver(sim, c->u.resolver, err, sizeof err) != 0)
        return refuse(e, CERR_SOLVER_FAILED, "resolver", err);
      return 0;
    case CMD_SET_CONTROLLER:
      return refuse(e, CERR_UNSUPPORTED, "controller",
                    "controller: a planar room runs the paper's pd; other laws run in rooms of scenarios with a "
                    "\"controller\" (the generic model)");
    case CMD_PAUSE:
    case CMD_RESUME:
    case CMD_SET_TIME_SCALE:
      return 0;
    default:
      return refuse(e, CERR_INTERNAL, "type", "not a command that changes the simulation");
  }
}

int room_replay_line(Sim *sim, CommandSampler *smp, const RecordLine *rl, double rate_hz,
                     const CommandLimits *lim, CommandError *e) {
  CommandApplied a;
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  /* a solver failure stops the advance where the server's did: the failure line says where */
  room_sampler_advance(smp, sim, rl->t);
  if (rl->kind == REC_RESTART) {
    int rc = sim_restart(sim);
    room_sampler_restart(smp, sim);
    if (rc != 0) return refuse(e, CERR_SOLVER_FAILED, "", sim_error(sim));
    return 0;
  }
  if (rl->kind != REC_COMMAND) return 0;
  if (room_apply(sim, smp, &rl->cmd, rate_hz, lim, &a, e) != 0) return -1;
  if (a.reset_failed) return refuse(e, CERR_SOLVER_FAILED, "", sim_error(sim));
  return 0;
}
