/* Commands applied to the simulator (apply.h): the commands' meanings, one code path for every
 * room (engine_spatial.c) and the headless replay of its recordings; a room of the short form
 * translates their planar forms first (room_apply_short).
 * set_gains takes kp, kd of 6 (x, y, z, about x, y, z, world frame) per stage or body,
 * set_resolver pinv or the tension LP, a disturbance is a world wrench at the CoM of the body it
 * names (6 numbers in 3-D, [fx, fy, mz] in 2-D); set_trajectory takes the body-named waypoints
 * (codec_body_traj_resolve). Rows at k / rate_hz. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "codec/codec.h"
#include "codec/frame.h"
#include "room/apply.h"

/* ---- rows ------------------------------------------------------------------------------ */

static double sample_time(const SpatialSampler *smp, long k) { return (double)k / smp->rate_hz; }

static void hand_over(SpatialSampler *smp, const SpatialSim *sim) {
  if (!smp->failed && smp->row && smp->row(smp->user, ssim_frame(sim)) != 0) smp->failed = 1;
  smp->next_k++;
}

void room_ssampler_restart(SpatialSampler *smp, const SpatialSim *sim) {
  if (!smp || !(smp->rate_hz > 0.0)) return;
  smp->next_k = 0;
  if (ssim_frame(sim)->t == 0.0) hand_over(smp, sim);
}

int room_ssampler_advance_until(SpatialSampler *smp, SpatialSim *sim, double t, double deadline) {
  if (!smp || !(smp->rate_hz > 0.0)) return ssim_advance_until(sim, t, deadline);
  const SpatialFrame *f = ssim_frame(sim);
  while (sample_time(smp, smp->next_k) < f->t) smp->next_k++;
  for (double s; (s = sample_time(smp, smp->next_k)) <= t;) {
    int rc = ssim_advance_until(sim, s, deadline);
    if (rc != 0) return rc;
    hand_over(smp, sim);
  }
  return ssim_advance_until(sim, t, deadline);
}

/* ---- commands --------------------------------------------------------------------------- */

double room_step_dt(const Command *c, double rate_hz, const CommandLimits *lim) {
  double dt = c->u.step.n > 0 ? (double)c->u.step.n / rate_hz : c->u.step.dt;
  return dt > lim->step_dt_max ? lim->step_dt_max : dt;
}

int room_traj_fits(const SpatialMove *mv, const Robot *r, CommandError *e) {
  static char buf[FRAME_MSG_MAX];   /* callers are single-threaded */
  Event ev = {.kind = EV_TRAJECTORY_CHANGED, .move = mv, .robot = r};
  if (codec_encode_event(buf, sizeof buf, &ev) >= 0) return 0;
  snprintf(e->message, sizeof e->message,
           "waypoints: %d waypoints of %d bodies do not fit in one trajectory_changed event (%d bytes); send fewer",
           mv->n, r->n_bodies, FRAME_MSG_MAX);
  e->code = CERR_OUT_OF_RANGE;
  snprintf(e->field, sizeof e->field, "waypoints");
  return -1;
}

static int refuse(CommandError *e, CommandErrorCode code, const char *field, const char *msg) {
  e->code = code;
  snprintf(e->field, sizeof e->field, "%s", field);
  snprintf(e->message, sizeof e->message, "%s", msg);
  return -1;
}

/* the body a set_gains names (stage macro = body 0, micro = body 1, or body by name); -1 with e */
/* the body a command names: by name, else the stage's body (macro 0, micro 1); -1 and refused if none */
static int room_spatial_body(const Robot *r, const char *name, int stage, const char *field, CommandErrorCode code,
                             CommandError *e) {
  char msg[512];
  if (name[0]) {
    for (int j = 0; j < r->n_bodies; j++)
      if (strcmp(r->body[j].name, name) == 0) return j;
    int n = snprintf(msg, sizeof msg, "%s: the robot has no body '%s' (its bodies:", field, name);
    for (int j = 0; j < r->n_bodies && n > 0 && (size_t)n < sizeof msg; j++)
      n += snprintf(msg + n, sizeof msg - (size_t)n, "%s %s", j ? "," : "", r->body[j].name);
    if (n > 0 && (size_t)n < sizeof msg) snprintf(msg + n, sizeof msg - (size_t)n, ")");
    return refuse(e, code, field, msg);
  }
  if (stage >= r->n_bodies) {
    snprintf(msg, sizeof msg, "%s: the robot has one body (macro)", field);
    return refuse(e, CERR_BAD_FIELD, field, msg);
  }
  return stage;
}

int room_spatial_gains_body(const Robot *r, const Command *c, CommandError *e) {
  return c->u.gains.body[0] ? room_spatial_body(r, c->u.gains.body, 0, "body", CERR_BAD_FIELD, e)
                            : room_spatial_body(r, "", c->u.gains.stage == SIM_MICRO ? 1 : 0, "stage", CERR_BAD_FIELD, e);
}


int room_apply_spatial(SpatialSim *s, SpatialSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
                       CommandApplied *out, CommandError *e) {
  const SpatialFrame *f = ssim_frame(s);
  char err[512];
  memset(out, 0, sizeof *out);
  out->t = f->t;
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  switch (c->type) {
    case CMD_SET_GAINS: {
      if (!c->u.gains.six)
        return refuse(e, CERR_BAD_FIELD, "kp", "kp: a spatial room takes 6 gains per stage, kp and kd as "
                                               "[x, y, z, about x, about y, about z]");
      int j = room_spatial_gains_body(&ssim_def(s)->robot, c, e);
      if (j < 0) return -1;
      if (ssim_set_gains(s, j, &c->u.gains.sg, err, sizeof err) != 0) return refuse(e, CERR_SOLVER_FAILED, "", err);
      return 0;
    }
    case CMD_DISTURBANCE: {
      Disturbance d;
      if (ssim_def(s)->n_dist >= SIM_MAX_DIST) {
        snprintf(err, sizeof err, "at most %d disturbances at once (send clear_disturbances)", SIM_MAX_DIST);
        return refuse(e, CERR_OUT_OF_RANGE, "", err);
      }
      const Robot *r = &ssim_def(s)->robot;
      DistSpec spec = c->u.dist;
      spec.target = room_spatial_body(r, spec.body, spec.target, "target", CERR_OUT_OF_RANGE, e);
      if (spec.target < 0) return -1;
      if (spec.kind != DIST_WIND && spec.six != (r->dim == 3)) {   /* a wind is a velocity [ux, uy, uz] */
        const char *field = spec.kind == DIST_GUST ? "mean" : "F";
        snprintf(err, sizeof err, "%s: %s", field, r->dim == 3 ? "a 3-D robot takes the full wrench of 6 numbers "
                 "[fx, fy, fz, mx, my, mz] (N, N*m)" : "a dim-2 robot takes 3 numbers [fx, fy, tau]");
        return refuse(e, CERR_BAD_FIELD, field, err);
      }
      if (codec_dist_build(&spec, f->t, &d, err, sizeof err) != 0) return refuse(e, CERR_OUT_OF_RANGE, "", err);
      int rc = ssim_add_disturbance(s, &d, err, sizeof err);
      dist_free(&d);
      if (rc != 0) return refuse(e, CERR_SOLVER_FAILED, "", err);
      out->dist_start = d.start;
      return 0;
    }
    case CMD_CLEAR_DISTURBANCES:
      if (ssim_clear_disturbances(s, err, sizeof err) != 0) return refuse(e, CERR_SOLVER_FAILED, "", err);
      return 0;
    case CMD_RESET:
      out->reset_failed = ssim_reset(s) != 0;
      room_ssampler_restart(smp, s);
      return 0;
    case CMD_STEP: {
      double t0 = f->t;
      int rc = room_ssampler_advance_until(smp, s, t0 + room_step_dt(c, rate_hz, lim), INFINITY);
      out->step_dt = f->t - t0;
      if (rc != 0) {
        out->advance_failed = 1;
        return refuse(e, CERR_SOLVER_FAILED, "", ssim_error(s));
      }
      return 0;
    }
    case CMD_SET_TRAJECTORY: {
      static SpatialMove mv;   /* 24 kB, off the stack; callers are single-threaded */
      double p[ROBOT_MAX_BODIES][3], rot[ROBOT_MAX_BODIES][3];
      const Robot *r = &ssim_def(s)->robot;
      if (!c->u.traj.bodies)
        return refuse(e, CERR_BAD_FIELD, "waypoints[0].bodies",
                      "waypoints[0].bodies: missing; this room's robot takes the body-named waypoints "
                      "{t, bodies: {NAME: {p, rotation_deg}}} (macro/micro poses are for the paper's planar rooms)");
      ssim_move_hold(ssim_def(s), f->t, p, rot);
      if (codec_body_traj_resolve(&c->u.traj.bt, r, (const double(*)[3])p, (const double(*)[3])rot,
                                  c->u.traj.relative ? f->t : 0.0, &mv, e))
        return -1;
      if (room_traj_fits(&mv, r, e)) return -1;
      if (ssim_set_trajectory(s, &mv, err, sizeof err) != 0)
        return refuse(e, CERR_SOLVER_FAILED, "waypoints", err);
      return 0;
    }
    case CMD_SET_RESOLVER: {
      SimResolver was = ssim_def(s)->resolver;
      int rc = ssim_set_resolver(s, c->u.resolver, err, sizeof err);
      if (rc != 0)   /* -2: refused at the restart, the resolver put back */
        return refuse(e, rc == -1 && ssim_def(s)->resolver == was && !ssim_frame(s)->failed ? CERR_OUT_OF_RANGE
                                                                                           : CERR_SOLVER_FAILED,
                      "resolver", err);
      return 0;
    }
    case CMD_SET_CONTROLLER: {
      const Robot *r = &ssim_def(s)->robot;
      SpatialController ctl;
      if (codec_controller_parse(c->u.controller, r, &ctl, err, sizeof err)) {
        /* the field is the path before the first ':' of the message */
        char field[128];
        snprintf(field, sizeof field, "%.*s", (int)strcspn(err, ":"), err);
        return refuse(e, CERR_BAD_FIELD, field, err);
      }
      if (ssim_set_controller(s, &ctl, err, sizeof err) != 0) return refuse(e, CERR_SOLVER_FAILED, "controller", err);
      return 0;
    }
    case CMD_PAUSE:
    case CMD_RESUME:
    case CMD_SET_TIME_SCALE:
      return 0;
    default:
      return refuse(e, CERR_INTERNAL, "type", "not a command that changes the simulation");
  }
}


/* the short form's set_trajectory: the waypoints of bodies 0 and 1 (x, y in z = 0, the angle about z) */
static int short_trajectory(SpatialSim *s, const Command *c, CommandError *e) {
  static SpatialMove mv;   /* 24 kB, off the stack; callers are single-threaded */
  const Trajectory *tr = &c->u.traj.tr;
  const Robot *r = &ssim_def(s)->robot;
  double t0 = c->u.traj.relative ? ssim_frame(s)->t : 0.0;
  char err[512];
  memset(&mv, 0, sizeof mv);
  mv.n = tr->n;
  for (int i = 0; i < tr->n; i++) {
    mv.t[i] = tr->w[i].t + t0;
    for (int j = 0; j < 2 && j < r->n_bodies; j++) {
      const double *X = j ? tr->w[i].x : tr->w[i].X;
      mv.p[i][j][0] = X[0];
      mv.p[i][j][1] = X[1];
      mv.rot[i][j][2] = X[2];
    }
  }
  if (ssim_move_check(r, &mv, "", err, sizeof err)) return refuse(e, CERR_OUT_OF_RANGE, "waypoints", err);
  if (room_traj_fits(&mv, r, e)) return -1;
  if (ssim_set_trajectory(s, &mv, err, sizeof err) != 0) return refuse(e, CERR_SOLVER_FAILED, "waypoints", err);
  return 0;
}

int room_apply_short(SpatialSim *s, SpatialSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
                     CommandApplied *out, CommandError *e) {
  static Command g;   /* 9 kB, off the stack; callers are single-threaded */
  switch (c->type) {
    case CMD_SET_GAINS:
      if (c->u.gains.six) break;
      g = *c;   /* kp, kd of x, y and the angle: the generic rows x, y and about z */
      memset(&g.u.gains.sg, 0, sizeof g.u.gains.sg);
      for (int k = 0; k < 3; k++) {
        g.u.gains.sg.kp[k < 2 ? k : 5] = c->u.gains.sg.kp[k];
        g.u.gains.sg.kd[k < 2 ? k : 5] = c->u.gains.sg.kd[k];
      }
      g.u.gains.six = 1;
      return room_apply_spatial(s, smp, &g, rate_hz, lim, out, e);
    case CMD_SET_TRAJECTORY:
      if (c->u.traj.bodies) break;
      memset(out, 0, sizeof *out);
      out->t = ssim_frame(s)->t;
      e->code = CERR_NONE;
      e->field[0] = e->message[0] = '\0';
      return short_trajectory(s, c, e);
    case CMD_SET_CONTROLLER:
      return refuse(e, CERR_UNSUPPORTED, "controller",
                    "controller: a planar room runs the paper's pd (its scenario is in the short form, which has no "
                    "law); other laws run in rooms of body-named scenarios with a \"controller\"");
    default:
      break;
  }
  return room_apply_spatial(s, smp, c, rate_hz, lim, out, e);
}

int room_replay_line_spatial(SpatialSim *sim, SpatialSampler *smp, const RecordLine *rl, double rate_hz,
                             const CommandLimits *lim, int short_form, CommandError *e) {
  CommandApplied a;
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  room_ssampler_advance_until(smp, sim, rl->t, INFINITY);
  if (rl->kind == REC_RESTART) {
    int rc = ssim_restart(sim);
    room_ssampler_restart(smp, sim);
    if (rc != 0) return refuse(e, CERR_SOLVER_FAILED, "", ssim_error(sim));
    return 0;
  }
  if (rl->kind != REC_COMMAND) return 0;
  if ((short_form ? room_apply_short : room_apply_spatial)(sim, smp, &rl->cmd, rate_hz, lim, &a, e) != 0) return -1;
  if (a.reset_failed) return refuse(e, CERR_SOLVER_FAILED, "", ssim_error(sim));
  return 0;
}
