/* The engine of every room (engine.h): the SpatialSim of a robot file, its commands applied by
 * room_apply_spatial (apply.h), the code path the replay of its recordings takes too. A room of a
 * short-form scenario (engine_short) runs the same SpatialSim with a planar view: its commands'
 * planar forms translated (room_apply_short), and its hello, events, get_scenario reply and state
 * frames in the short form's shape, written from the generic definition and state
 * (ssim_def_to_planar, codec_encode_short_state_head). The rows of --record-csv come from its own
 * SpatialSampler at the rate the room's sampler sets (rows_start), handed to the row function
 * given to engine_spatial or engine_short. */
#include <stdio.h>
#include <string.h>
#include "codec/command_record.h"
#include <stdlib.h>
#include "room/engine.h"
#include "room/room.h"

typedef struct SpatialEngine {
  SpatialSim *s;
  SpatialSampler smp;
  SimDef *view;           /* a short-form room's definition as written, its changes from the sim's
                             (view_of); NULL in a room of a body-named scenario */
  char *robot_json;       /* hello's robot (codec_robot_text), written once: the robot never changes */
} SpatialEngine;

#define SIM(e) (((const SpatialEngine *)(e))->s)

static void destroy(void *e) {
  if (!e) return;
  ssim_destroy(((SpatialEngine *)e)->s);
  free(((SpatialEngine *)e)->view);
  free(((SpatialEngine *)e)->robot_json);
  free(e);
}

/* the short form of the definition in force now */
static SimDef *view_of(const void *e) {
  const SpatialEngine *x = e;
  ssim_def_to_planar(ssim_def(x->s), x->view);
  return x->view;
}
static const char *error(const void *s) { return ssim_error(SIM(s)); }
static double t(const void *s) { return ssim_frame(SIM(s))->t; }
static int failed(const void *s) { return ssim_frame(SIM(s))->failed; }
static long steps(const void *s) { return ssim_frame(SIM(s))->stats.steps; }
static double duration(const void *s) { return ssim_def(SIM(s))->duration; }
static double output_rate(const void *s) { return ssim_def(SIM(s))->output_rate; }
static double force_limit(const void *s) { return ssim_def(SIM(s))->force_limit; }
static SimEndMode end_mode(const void *s) { return ssim_def(SIM(s))->end_mode; }
static SimResolver resolver(const void *s) { return ssim_def(SIM(s))->resolver; }
static int traj_event(const void *s, const EngineSaved *before, Event *ev) {
  const SpatialDef *d = ssim_def(SIM(s));
  ev->move = &d->move;
  ev->robot = &d->robot;
  return !before || memcmp(&before->move, &d->move, sizeof d->move) != 0;
}

static const Disturbance *dists(const void *s, int *n) {
  *n = ssim_def(SIM(s))->n_dist;
  return ssim_def(SIM(s))->dist;
}

/* the room's sampler says whether rows are written and sees a failed row writer */
static int advance(void *e, CommandSampler *smp, double to, double deadline) {
  SpatialEngine *x = e;
  int rc = room_ssampler_advance_until(&x->smp, x->s, to, deadline);
  smp->failed |= x->smp.failed;
  return rc;
}

static void rows_start(const void *e, CommandSampler *smp) {
  SpatialEngine *x = (SpatialEngine *)e;
  x->smp.rate_hz = x->smp.row ? smp->rate_hz : 0.0;
  room_ssampler_restart(&x->smp, x->s);
}

static int restart(void *e, CommandSampler *smp) {
  SpatialEngine *x = e;
  (void)smp;
  int rc = ssim_restart(x->s);
  room_ssampler_restart(&x->smp, x->s);
  return rc;
}

static int apply(void *e, CommandSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
                 CommandApplied *out, CommandError *err) {
  SpatialEngine *x = e;
  int rc = (x->view ? room_apply_short : room_apply_spatial)(x->s, &x->smp, c, rate_hz, lim, out, err);
  smp->failed |= x->smp.failed;
  return rc;
}

static int stage_of(const void *s, const Command *c) {
  CommandError e;
  int j = room_spatial_gains_body(&ssim_def(SIM(s))->robot, c, &e);
  return j < 0 ? 0 : j;
}

static void save(const void *s, EngineSaved *out) {
  const SpatialDef *d = ssim_def(SIM(s));
  memcpy(out->sgains, d->gains, sizeof out->sgains);
  out->resolver = d->resolver;
  out->move = d->move;
}

static void gains_event(const void *s, int stage, Event *ev) {
  const SpatialDef *d = ssim_def(SIM(s));
  ev->stage = stage;
  ev->sgains = &d->gains[stage];
  ev->body = d->robot.body[stage].name;
}

static unsigned gains_changed(const void *s, const EngineSaved *before) {
  const SpatialDef *d = ssim_def(SIM(s));
  unsigned m = 0;
  for (int j = 0; j < d->robot.n_bodies; j++)
    if (memcmp(&before->sgains[j], &d->gains[j], sizeof d->gains[j]) != 0) m |= 1u << j;
  return m;
}

static int encode_head(const void *s, char *buf, size_t cap, const FrameMeta *m, unsigned fields) {
  return codec_encode_spatial_state_head(buf, cap, &ssim_def(SIM(s))->robot, ssim_frame(SIM(s)), m, fields);
}

static void hello(const void *s, HelloInfo *h) {
  h->def = NULL;
  h->spatial = ssim_def(SIM(s));
  h->robot = &ssim_def(SIM(s))->robot;
  h->robot_json = ((const SpatialEngine *)s)->robot_json;
}

static char *scenario_reply(const void *s, const char *room, const char *id_json, char *err, size_t errlen) {
  return codec_encode_scenario_reply(ssim_def(SIM(s)), 1, room, ssim_frame(SIM(s))->t, id_json, err, errlen);
}

static const EngineOps ops = {destroy, error, t, failed, steps, duration, output_rate, force_limit, end_mode,
                              resolver, traj_event, dists, advance, rows_start, restart, apply, save, stage_of, gains_event, gains_changed,
                              encode_head, hello, scenario_reply, 1};

/* ---- the planar view of a short-form room ---------------------------------------------- */

static int view_traj_event(const void *s, const EngineSaved *before, Event *ev) {
  int changed = traj_event(s, before, ev);
  ev->move = NULL;
  ev->robot = NULL;
  ev->traj = &view_of(s)->traj;
  return changed;
}

static void view_gains_event(const void *s, int stage, Event *ev) {
  ev->stage = stage;
  ev->gains = &view_of(s)->gains[stage];
}

static int view_encode_head(const void *s, char *buf, size_t cap, const FrameMeta *m, unsigned fields) {
  return codec_encode_short_state_head(buf, cap, &ssim_def(SIM(s))->robot, ssim_frame(SIM(s)), m, fields);
}

static void view_hello(const void *s, HelloInfo *h) {
  h->def = view_of(s);
  h->spatial = NULL;
  h->robot = &ssim_def(SIM(s))->robot;
  h->robot_json = ((const SpatialEngine *)s)->robot_json;
}

static char *view_scenario_reply(const void *s, const char *room, const char *id_json, char *err, size_t errlen) {
  return codec_encode_scenario_reply(view_of(s), 0, room, ssim_frame(SIM(s))->t, id_json, err, errlen);
}

static const EngineOps view_ops = {destroy, error, t, failed, steps, duration, output_rate, force_limit, end_mode,
                                   resolver, view_traj_event, dists, advance, rows_start, restart, apply, save, stage_of,
                                   view_gains_event, gains_changed, view_encode_head, view_hello, view_scenario_reply, 0};

/* the engine of def, with the short form view when view is not NULL (taken over) */
static int make(Engine *e, const SpatialDef *def, SimDef *view, int (*row)(void *user, const SpatialFrame *f),
                void *user, char *err, size_t errlen) {
  static char probe[FRAME_MSG_MAX];   /* rooms are created by one thread */
  SpatialEngine *x = calloc(1, sizeof *x);
  if (!x) return free(view), snprintf(err, errlen, "out of memory"), -1;
  x->view = view;
  SpatialSim *s = x->s = ssim_create(def, err, errlen);
  if (!s) return destroy(x), -1;
  x->smp.row = row;
  x->smp.user = user;
  e->ops = view ? &view_ops : &ops;
  e->sim = x;
  if (!(x->robot_json = codec_robot_text(&ssim_def(s)->robot)))
    return destroy(x), e->sim = NULL, snprintf(err, errlen, "out of memory"), -1;
  /* a frame of this robot must fit a RoomFrame with room to spare for longer numbers later */
  FrameMeta m = {.seq = UINT64_MAX, .wall_time = 1e10, .time_scale = 100, .rtf = 100};
  int len = e->ops->encode_head(x, probe, sizeof probe, &m, FRAME_F_ALL);
  /* and its hello, with room for the room's names and a failure message */
  CommandLimits lim = codec_command_limits(def->force_limit);
  HelloInfo h = {.lim = &lim, .server = "", .client_id = 1};
  e->ops->hello(x, &h);
  int hello_len = codec_encode_hello(probe, sizeof probe, &h);
  if (len < 0 || (size_t)len > ROOM_FRAME_BYTES * 3 / 4 || hello_len < 0 || hello_len > FRAME_MSG_MAX - 2048) {
    snprintf(err, errlen, "robot: %d bodies and %d cables make state frames or hello larger than a room sends "
             "(%d bytes)", def->robot.n_bodies, def->robot.n_cables, ROOM_FRAME_BYTES * 3 / 4);
    destroy(x);
    e->sim = NULL;
    return -1;
  }
  return 0;
}

int engine_spatial(Engine *e, const SpatialDef *def, int (*row)(void *user, const SpatialFrame *f), void *user,
                   char *err, size_t errlen) {
  return make(e, def, NULL, row, user, err, errlen);
}

int engine_short(Engine *e, const SimDef *def, int (*row)(void *user, const SpatialFrame *f), void *user,
                 char *err, size_t errlen) {
  SpatialDef *sd = malloc(sizeof *sd);
  SimDef *view = malloc(sizeof *view);
  int rc = -1;
  if (!sd || !view) {
    snprintf(err, errlen, "out of memory");
    free(view);
  } else if (ssim_def_from_planar(def, sd, err, errlen) == 0) {
    *view = *def;                       /* its disturbances come from the sim's own (view_of) */
    memset(view->dist, 0, sizeof view->dist);
    view->n_dist = 0;
    rc = make(e, sd, view, row, user, err, errlen);
    for (int i = 0; i < sd->n_dist; i++) dist_free(&sd->dist[i]);
  } else {
    free(view);
  }
  free(sd);
  return rc;
}
