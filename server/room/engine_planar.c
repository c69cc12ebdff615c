/* The engine of a planar room (engine.h): the paper's Sim, its commands applied by room_apply,
 * the code path the replay of a recording takes too. */
#include <string.h>
#include "codec/command_record.h"
#include "room/engine.h"

static void destroy(void *s) { sim_destroy(s); }
static const char *error(const void *s) { return sim_error(s); }
static double t(const void *s) { return sim_frame(s)->t; }
static int failed(const void *s) { return sim_frame(s)->failed; }
static long steps(const void *s) { return sim_frame(s)->stats.steps; }
static double duration(const void *s) { return sim_def(s)->duration; }
static double output_rate(const void *s) { return sim_def(s)->output_rate; }
static double force_limit(const void *s) { return sim_def(s)->force_limit; }
static SimEndMode end_mode(const void *s) { return sim_def(s)->end_mode; }
static SimResolver resolver(const void *s) { return sim_def(s)->resolver; }
static int traj_event(const void *s, const EngineSaved *before, Event *ev) {
  ev->traj = &sim_def(s)->traj;
  return !before || memcmp(&before->traj, ev->traj, sizeof *ev->traj) != 0;
}

static const Disturbance *dists(const void *s, int *n) {
  *n = sim_def(s)->n_dist;
  return sim_def(s)->dist;
}

static int advance(void *s, CommandSampler *smp, double to, double deadline) {
  return room_sampler_advance_until(smp, s, to, deadline);
}

static void rows_start(const void *s, CommandSampler *smp) { room_sampler_restart(smp, s); }
static int stage_of(const void *s, const Command *c) { (void)s; return c->u.gains.stage; }

static int restart(void *s, CommandSampler *smp) {
  int rc = sim_restart(s);
  room_sampler_restart(smp, s);
  return rc;
}

static int apply(void *s, CommandSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
                 CommandApplied *out, CommandError *err) {
  return room_apply(s, smp, c, rate_hz, lim, out, err);
}

static void save(const void *s, EngineSaved *out) {
  const SimDef *d = sim_def(s);
  out->gains[0] = d->gains[0];
  out->gains[1] = d->gains[1];
  out->resolver = d->resolver;
  out->traj = d->traj;
}

static void gains_event(const void *s, int stage, Event *ev) {
  ev->stage = stage;
  ev->gains = &sim_def(s)->gains[stage];
}

static unsigned gains_changed(const void *s, const EngineSaved *before) {
  const SimDef *d = sim_def(s);
  unsigned m = 0;
  for (int st = 0; st < 2; st++)
    if (memcmp(&before->gains[st], &d->gains[st], sizeof d->gains[st]) != 0) m |= 1u << st;
  return m;
}

static int encode_head(const void *s, char *buf, size_t cap, const FrameMeta *m, unsigned fields) {
  return codec_encode_state_head(buf, cap, sim_frame(s), m, fields);
}

static void hello(const void *s, HelloInfo *h) { h->def = sim_def(s); }

static char *scenario_reply(const void *s, const char *room, const char *id_json, char *err, size_t errlen) {
  return codec_encode_scenario_reply(sim_def(s), room, sim_frame(s)->t, id_json, err, errlen);
}

static const EngineOps ops = {destroy, error, t, failed, steps, duration, output_rate, force_limit, end_mode,
                              resolver, traj_event, dists, advance, rows_start, restart, apply, save, stage_of, gains_event, gains_changed,
                              encode_head, hello, scenario_reply, 0};

int engine_planar(Engine *e, const SimDef *def, char *err, size_t errlen) {
  Sim *s = sim_create(def, err, errlen);
  if (!s) return -1;
  e->ops = &ops;
  e->sim = s;
  return 0;
}
