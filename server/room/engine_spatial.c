/* The engine of a spatial room (engine.h): the SpatialSim of a dim-3 robot (or a dim-2 robot of
 * another shape than the paper's), its commands applied by room_apply_spatial (apply.h), the
 * code path the replay of its recordings takes too. A spatial room hands over no rows live
 * (--record-csv is planar). */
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

static int apply(void *s, CommandSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
                 CommandApplied *out, CommandError *err) {
  (void)smp;      /* no rows live */
  return room_apply_spatial(s, NULL, c, rate_hz, lim, out, err);
}

static int stage_of(const void *s, const Command *c) {
  CommandError e;
  int j = room_spatial_gains_body(&ssim_def(s)->robot, c, &e);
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
