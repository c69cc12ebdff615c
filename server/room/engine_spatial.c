/* The engine of a spatial room (engine.h): the SpatialSim of a dim-3 robot. Commands that have
 * a spatial meaning get it: set_gains with kp, kd of 6 (x, y, z, about x, y, z, world frame) per
 * stage or body, set_resolver (pinv or the tension LP), disturbance [fx, fy, mz] as a world
 * force along x, y and a moment about z at the CoM of body 0 (macro) or 1 (micro); set_trajectory
 * is refused (unsupported). A spatial room hands over no rows (--record-csv is planar). */
#include <stdio.h>
#include <string.h>
#include "codec/command_record.h"
#include "room/engine.h"
#include "room/room.h"

static void destroy(void *s) { ssim_destroy(s); }
static const char *error(const void *s) { return ssim_error(s); }
static double t(const void *s) { return ssim_frame(s)->t; }
static int failed(const void *s) { return ssim_frame(s)->failed; }
static long steps(const void *s) { return ssim_frame(s)->stats.steps; }
static double duration(const void *s) { return ssim_def(s)->duration; }
static double output_rate(const void *s) { return ssim_def(s)->output_rate; }
static double force_limit(const void *s) { return ssim_def(s)->force_limit; }
static SimEndMode end_mode(const void *s) { return ssim_def(s)->end_mode; }
static SimResolver resolver(const void *s) { return ssim_def(s)->resolver; }
static const Trajectory *traj(const void *s) { (void)s; return NULL; }

static const Disturbance *dists(const void *s, int *n) {
  *n = ssim_def(s)->n_dist;
  return ssim_def(s)->dist;
}

static int advance(void *s, CommandSampler *smp, double to, double deadline) {
  (void)smp;
  return ssim_advance_until(s, to, deadline);
}

static void rows_start(const void *s, CommandSampler *smp) { (void)s; (void)smp; }

static int restart(void *s, CommandSampler *smp) {
  (void)smp;
  return ssim_restart(s);
}

static int refuse(CommandError *e, CommandErrorCode code, const char *field, const char *msg) {
  e->code = code;
  snprintf(e->field, sizeof e->field, "%s", field);
  snprintf(e->message, sizeof e->message, "%s", msg);
  return -1;
}

/* the body a set_gains names (stage macro = body 0, micro = body 1, or body by name); -1 with e */
static int gains_body(const Robot *r, const Command *c, CommandError *e) {
  char msg[512];
  if (c->u.gains.body[0]) {
    for (int j = 0; j < r->n_bodies; j++)
      if (strcmp(r->body[j].name, c->u.gains.body) == 0) return j;
    int n = snprintf(msg, sizeof msg, "body: the robot has no body '%s' (its bodies:", c->u.gains.body);
    for (int j = 0; j < r->n_bodies && n > 0 && (size_t)n < sizeof msg; j++)
      n += snprintf(msg + n, sizeof msg - (size_t)n, "%s %s", j ? "," : "", r->body[j].name);
    if (n > 0 && (size_t)n < sizeof msg) snprintf(msg + n, sizeof msg - (size_t)n, ")");
    return refuse(e, CERR_BAD_FIELD, "body", msg);
  }
  int j = c->u.gains.stage == SIM_MICRO ? 1 : 0;
  if (j >= r->n_bodies) return refuse(e, CERR_BAD_FIELD, "stage", "stage: the robot has one body (macro)");
  return j;
}

static int apply(void *sv, CommandSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
                 CommandApplied *out, CommandError *e) {
  SpatialSim *s = sv;
  const SpatialFrame *f = ssim_frame(s);
  char err[512];
  (void)smp;
  memset(out, 0, sizeof *out);
  out->t = f->t;
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  switch (c->type) {
    case CMD_SET_GAINS: {
      if (!c->u.gains.six)
        return refuse(e, CERR_BAD_FIELD, "kp", "kp: a spatial room takes 6 gains per stage, kp and kd as "
                                               "[x, y, z, about x, about y, about z]");
      int j = gains_body(&ssim_def(s)->robot, c, e);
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
      if (c->u.dist.target == DIST_MICRO && ssim_def(s)->robot.n_bodies < 2)
        return refuse(e, CERR_BAD_FIELD, "target", "target: the robot has one body (macro)");
      if (codec_dist_build(&c->u.dist, f->t, &d, err, sizeof err) != 0) return refuse(e, CERR_OUT_OF_RANGE, "", err);
      int rc = ssim_add_disturbance(s, &d, err, sizeof err);
      dist_free(&d);
      if (rc != 0) return refuse(e, CERR_SOLVER_FAILED, "", err);
      out->dist_start = d.start;
      return 0;
    }
    case CMD_CLEAR_DISTURBANCES:
      ssim_clear_disturbances(s);
      return 0;
    case CMD_RESET:
      out->reset_failed = ssim_reset(s) != 0;
      return 0;
    case CMD_STEP: {
      double t0 = f->t;
      int rc = ssim_advance(s, t0 + room_step_dt(c, rate_hz, lim));
      out->step_dt = f->t - t0;
      if (rc != 0) {
        out->advance_failed = 1;
        return refuse(e, CERR_SOLVER_FAILED, "", ssim_error(s));
      }
      return 0;
    }
    case CMD_SET_TRAJECTORY:
      return refuse(e, CERR_UNSUPPORTED, "waypoints",
                    "waypoints: a spatial room follows its scenario's trajectory (per body: from, to, rotation_deg); "
                    "set_trajectory is for planar rooms");
    case CMD_SET_RESOLVER: {
      SimResolver was = ssim_def(s)->resolver;
      if (ssim_set_resolver(s, c->u.resolver, err, sizeof err) != 0)
        return refuse(e, ssim_def(s)->resolver == was && !ssim_frame(s)->failed ? CERR_OUT_OF_RANGE : CERR_SOLVER_FAILED,
                      "resolver", err);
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

static int stage_of(const void *s, const Command *c) {
  CommandError e;
  int j = gains_body(&ssim_def(s)->robot, c, &e);
  return j < 0 ? 0 : j;
}

static void save(const void *s, EngineSaved *out) {
  const SpatialDef *d = ssim_def(s);
  memcpy(out->sgains, d->gains, sizeof out->sgains);
  out->resolver = d->resolver;
}

static void gains_event(const void *s, int stage, Event *ev) {
  const SpatialDef *d = ssim_def(s);
  ev->stage = stage;
  ev->sgains = &d->gains[stage];
  ev->body = d->robot.body[stage].name;
}

static unsigned gains_changed(const void *s, const EngineSaved *before) {
  const SpatialDef *d = ssim_def(s);
  unsigned m = 0;
  for (int j = 0; j < d->robot.n_bodies; j++)
    if (memcmp(&before->sgains[j], &d->gains[j], sizeof d->gains[j]) != 0) m |= 1u << j;
  return m;
}

static int encode_head(const void *s, char *buf, size_t cap, const FrameMeta *m, unsigned fields) {
  return codec_encode_spatial_state_head(buf, cap, &ssim_def(s)->robot, ssim_frame(s), m, fields);
}

static void hello(const void *s, HelloInfo *h) {
  h->def = NULL;
  h->spatial = ssim_def(s);
  h->robot = &ssim_def(s)->robot;
}

static char *scenario_reply(const void *s, const char *room, const char *id_json, char *err, size_t errlen) {
  return codec_encode_spatial_scenario_reply(ssim_def(s), room, ssim_frame(s)->t, id_json, err, errlen);
}

static const EngineOps ops = {destroy, error, t, failed, steps, duration, output_rate, force_limit, end_mode,
                              resolver, traj, dists, advance, rows_start, restart, apply, save, stage_of, gains_event, gains_changed,
                              encode_head, hello, scenario_reply, 1};

int engine_spatial(Engine *e, const SpatialDef *def, char *err, size_t errlen) {
  static char probe[FRAME_MSG_MAX];   /* rooms are created by one thread */
  SpatialSim *s = ssim_create(def, err, errlen);
  if (!s) return -1;
  /* a frame of this robot must fit a RoomFrame with room to spare for longer numbers later */
  FrameMeta m = {.seq = UINT64_MAX, .wall_time = 1e10, .time_scale = 100, .rtf = 100};
  int len = codec_encode_spatial_state_head(probe, sizeof probe, &def->robot, ssim_frame(s), &m, FRAME_F_ALL);
  /* and its hello, with room for the room's names and a failure message */
  CommandLimits lim = codec_command_limits(def->force_limit);
  HelloInfo h = {.lim = &lim, .server = "", .client_id = 1, .spatial = ssim_def(s), .robot = &def->robot};
  int hello_len = codec_encode_hello(probe, sizeof probe, &h);
  if (len < 0 || (size_t)len > ROOM_FRAME_BYTES * 3 / 4 || hello_len < 0 || hello_len > FRAME_MSG_MAX - 2048) {
    snprintf(err, errlen, "robot: %d bodies and %d cables make state frames or hello larger than a room sends "
             "(%d bytes)", def->robot.n_bodies, def->robot.n_cables, ROOM_FRAME_BYTES * 3 / 4);
    ssim_destroy(s);
    return -1;
  }
  e->ops = &ops;
  e->sim = s;
  return 0;
}
