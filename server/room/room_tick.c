/* The life of a room between its creation and its end: the clock (real time or lock-step),
 * the commands (who may send what is the host's; here: pause and clock, events, recording,
 * around room_apply, which changes the simulation the same way a replay does), the end of a
 * run, and the bounded jobs: a step longer than the tick's budget goes on over later ticks
 * with the commands after it waiting, so that no command stalls the server. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "room/room_internal.h"

#define CHUNK_S 0.05          /* sim s per advance call at time scale 1 */
#define AFAP_CHUNK_S 0.02     /* sim s per call when running as fast as possible */
/* as fast as possible is bounded per tick by the deadline, by time_scale_max / tick_hz of
 * simulated time and by 1/AFAP_RUN_TICKS of the run (so frames show the run progressing),
 * and by the end of the run (shown in a frame before it restarts) */
#define AFAP_RUN_TICKS 5
#define LAG_MAX_S 0.25        /* wall s of lag dropped rather than caught up */
#define RTF_WINDOW_S 1.0
#define LOCKSTEP_SLICE_S 0.01 /* wall s a lock-step command may take at once */
#define PROGRESS_S 0.5        /* wall s between step_progress events of a long step */
#define JOB_SHARE 0.25        /* share of a tick period a long step may take: the frames, the
                                 other rooms and HTTP keep the rest even on a loaded machine */

/* ---- events and replies ------------------------------------------------------------------ */

static void emit(Room *r, const Event *e) {
  int len = codec_encode_event(r->scratch, FRAME_MSG_MAX, e);
  if (len < 0) {
    fprintf(stderr, "mmsim: event %s does not fit\n", codec_event_name(e->kind));
    return;
  }
  r->host.broadcast(r->host.user, r, r->scratch, (size_t)len);
}

void room_broadcast_event(Room *r, const Event *e) { emit(r, e); }

static void emit_simple(Room *r, EventKind kind, int source, const char *reason) {
  Event e = {.kind = kind, .t = eng_t(r), .source = source, .reason = reason};
  emit(r, &e);
}

static void reply(Room *r, void *client, const char *text, int len) {
  if (client && len > 0) {
    r->st->messages_sent++;
    r->host.reply(r->host.user, client, text, (size_t)len);
  }
}

static void ack(Room *r, const RoomQueued *q) {
  const Command *c = &q->cmd;
  r->st->commands_accepted++;
  reply(r, q->client, r->scratch,
        codec_encode_ack(r->scratch, FRAME_MSG_MAX, c->type, c->has_id ? c->id : NULL,
                         eng_t(r), c->type == CMD_PING ? room_wall() : -1.0));
}

static void reply_error(Room *r, const RoomQueued *q, CommandErrorCode code, const char *field,
                        const char *msg) {
  if (code > 0 && code < (int)(sizeof r->st->commands_rejected / sizeof r->st->commands_rejected[0]))
    r->st->commands_rejected[code]++;
  reply(r, q->client, r->scratch,
        codec_encode_error(r->scratch, FRAME_MSG_MAX, code, field, msg, q->cmd.has_id ? q->cmd.id : NULL));
}

/* ---- clock ---------------------------------------------------------------------------- */

/* the rtf window is left alone: it counts simulated seconds run (sim_run), across resets */
static void anchor(Room *r) {
  r->anchor_mono = room_mono();
  r->anchor_sim = eng_t(r);
}

static void pause_room(Room *r, int source, const char *reason, int cause) {
  if (!r->paused) {
    r->paused = 1;
    r->pause_cause = cause;
    emit_simple(r, EV_PAUSED, source, reason);
  }
}

static void resume_room(Room *r, int source, const char *reason) {
  if (r->paused) {
    r->paused = 0;
    r->pause_cause = ROOM_PAUSE_COMMAND;
    anchor(r);
    emit_simple(r, EV_RESUMED, source, reason);
  }
}

static void on_failure(Room *r) {
  Event e = {.kind = EV_SOLVER_ERROR, .t = eng_t(r), .message = eng_error(r)};
  r->st->solver_failures++;
  fprintf(stderr, "mmsim: room %s: %s\n", r->cfg.id, e.message);
  room_record_failure(r, e.t, e.message);
  emit(r, &e);
  if (r->cfg.clock == ROOM_REALTIME) pause_room(r, 0, "solver_failed", ROOM_PAUSE_FAILURE);
}

/* ---- disturbances starting and ending ------------------------------------------------------ */

static int dist_phase(const Disturbance *d, double t) {
  if (t < d->start) return 0;
  if (d->kind != DIST_RAMP && d->duration > 0.0 && t >= d->start + d->duration) return 2;
  return 1;
}

/* silent: after a reset or clear, what is active now is taken as known */
static void dist_sync(Room *r) {
  int n;
  const Disturbance *dist = r->eng.ops->dists(r->eng.sim, &n);
  double t = eng_t(r);
  r->dist_n = n;
  for (int i = 0; i < n; i++) r->dist_phase[i] = (unsigned char)dist_phase(&dist[i], t);
}

static void dist_events(Room *r) {
  int n;
  const Disturbance *dist = r->eng.ops->dists(r->eng.sim, &n);
  double t = eng_t(r);
  if (n < r->dist_n) dist_sync(r);
  for (int i = 0; i < n; i++) {
    int was = i < r->dist_n ? r->dist_phase[i] : 0;
    int now = dist_phase(&dist[i], t);
    Event e = {.t = t, .index = i, .target = dist[i].target, .dist_kind = dist[i].kind};
    if (dist[i].target > DIST_MICRO && now != was) {   /* a body past micro goes by its name */
      HelloInfo h = {0};
      r->eng.ops->hello(r->eng.sim, &h);
      if (h.robot && dist[i].target < h.robot->n_bodies) e.target_name = h.robot->body[dist[i].target].name;
    }
    if (was == 0 && now >= 1) {
      e.kind = EV_DISTURBANCE_STARTED;
      emit(r, &e);
    }
    if (was <= 1 && now == 2) {
      e.kind = EV_DISTURBANCE_ENDED;
      emit(r, &e);
    }
    r->dist_phase[i] = (unsigned char)now;
  }
  r->dist_n = n;
}

/* ---- advancing ---------------------------------------------------------------------------- */

void room_count_steps(Room *r) {
  long steps = eng_steps(r);
  if (steps > r->steps_seen) r->st->solver_steps += (uint64_t)(steps - r->steps_seen);
  r->steps_seen = steps;
}

/* the sampler's row writer failed in the last advance: say so once */
static void check_rows(Room *r) {
  if (r->sampler.failed && r->st->record_errors[1] == 0) room_record_csv_failed(r);
}

/* advance through the row sample times until t or the deadline, counting simulated time for
 * the rtf; 0 arrived, 1 deadline, -1 failed */
static int advance_to(Room *r, double t, double deadline) {
  double t0 = eng_t(r);
  int rc = r->eng.ops->advance(r->eng.sim, &r->sampler, t, deadline);
  r->sim_run += eng_t(r) - t0;
  r->changed = 1;
  check_rows(r);
  return rc;
}

/* what a reset changed besides time, announced */
static void announce_changes(Room *r, int source, const EngineSaved *before) {
  const EngineOps *op = r->eng.ops;
  unsigned stages = op->gains_changed(r->eng.sim, before);
  for (int s = 0; s < ROBOT_MAX_BODIES; s++)
    if (stages & (1u << s)) {
      Event ev = {.kind = EV_GAINS_CHANGED, .t = 0.0, .source = source};
      op->gains_event(r->eng.sim, s, &ev);
      emit(r, &ev);
    }
  if (before->resolver != op->resolver(r->eng.sim)) {
    Event ev = {.kind = EV_RESOLVER_CHANGED, .source = source, .resolver = op->resolver(r->eng.sim)};
    emit(r, &ev);
  }
  Event ev = {.kind = EV_TRAJECTORY_CHANGED, .source = source};
  if (op->traj_event(r->eng.sim, before, &ev)) emit(r, &ev);
}

/* back to the scenario's start and its own values */
static void do_reset(Room *r, int source) {
  static EngineSaved before;   /* 28 kB of trajectories, kept off the stack; rooms are served by one thread */
  static Command reset;
  CommandApplied a;
  CommandError e;
  r->eng.ops->save(r->eng.sim, &before);
  reset.type = CMD_RESET;
  reset.has_id = 0;
  room_record_command(r, eng_t(r), &reset);
  room_count_steps(r);
  r->eng.ops->apply(r->eng.sim, &r->sampler, &reset, r->cfg.rate_hz, &r->lim, &a, &e);
  check_rows(r);
  r->steps_seen = eng_steps(r);
  r->past_end = r->at_end = r->ended = 0;
  r->changed = 1;
  anchor(r);
  dist_sync(r);
  emit_simple(r, EV_RESET, source, "command");
  if (a.reset_failed) {
    on_failure(r);
    return;
  }
  announce_changes(r, source, &before);
  /* a reset starts over after a failure or the end of a held run; a pause asked for stays */
  if (r->paused && r->pause_cause != ROOM_PAUSE_COMMAND) resume_room(r, source, "reset");
}

/* the end of the scenario in a realtime room: restart from t = 0 keeping everything a user
 * set (gains, resolver, trajectory, disturbances), or hold */
static void end_of_run(Room *r) {
  Event e = {.kind = EV_END_OF_RUN, .t = eng_t(r), .lap = ++r->lap};
  if (eng_end_mode(r) == SIM_END_RESTART) {
    e.reason = "restart";
    emit(r, &e);
    room_record_restart(r, e.t);
    room_count_steps(r);
    int rc = r->eng.ops->restart(r->eng.sim, &r->sampler);
    check_rows(r);
    r->steps_seen = eng_steps(r);
    r->at_end = 0;
    r->changed = 1;
    anchor(r);
    dist_sync(r);
    if (rc != 0) on_failure(r);
  } else {
    e.reason = "hold";
    emit(r, &e);
    pause_room(r, 0, "end_of_run", ROOM_PAUSE_END);
    r->past_end = 1;
  }
}

/* ---- commands --------------------------------------------------------------------------- */

/* the step is done (or failed): record it, announce it, answer its client */
static void finish_step(Room *r, int rc) {
  RoomJob *j = &r->job;
  static Command rec;       /* 4 kB, off the stack */
  j->active = 0;
  r->changed = 1;
  if (rc != 0) {
    on_failure(r);
    reply_error(r, &j->q, CERR_SOLVER_FAILED, "", eng_error(r));
    return;
  }
  /* recorded as the seconds it advanced: a replay knows no client's rate */
  rec = j->q.cmd;
  rec.u.step.n = 0;
  rec.u.step.dt = j->target - j->t0;
  room_record_command(r, j->t0, &rec);
  Event ev = {.kind = EV_STEPPED, .t = eng_t(r), .source = j->q.client_id, .dt = eng_t(r) - j->t0};
  emit(r, &ev);
  double duration = eng_duration(r);
  if (r->cfg.clock == ROOM_LOCKSTEP && duration > 0.0 && eng_t(r) >= duration && !r->ended) {
    Event end = {.kind = EV_END_OF_RUN, .t = eng_t(r), .lap = ++r->lap, .reason = "hold"};
    r->ended = 1;
    emit(r, &end);
  }
  ack(r, &j->q);
  if (r->cfg.clock == ROOM_LOCKSTEP && j->q.client) {
    r->meta.seq++;
    r->meta.wall_time = room_wall();
    r->changed = 0;
    r->host.state(r->host.user, r, j->q.client, j->q.cmd.has_id ? j->q.cmd.id : NULL);
  }
}

/* go on with the step until it arrives or the deadline; 1 while it continues */
static int continue_step(Room *r, double deadline) {
  RoomJob *j = &r->job;
  int rc = advance_to(r, j->target, deadline);
  if (rc == 1) {
    double now = room_mono();
    r->st->jobs_continued++;
    if (now - j->progress_mono >= PROGRESS_S) {
      Event ev = {.kind = EV_STEP_PROGRESS, .t = eng_t(r), .source = j->q.client_id,
                  .step_target = j->target};
      j->progress_mono = now;
      emit(r, &ev);
    }
    return 1;
  }
  finish_step(r, rc);
  return 0;
}

static void start_step(Room *r, const RoomQueued *q, double deadline) {
  RoomJob *j = &r->job;
  double dt = room_step_dt(&q->cmd, q->rate_hz, &r->lim);
  double duration = eng_duration(r);
  j->active = 1;
  j->q = *q;
  j->t0 = eng_t(r);
  j->target = eng_t(r) + dt;
  /* a lock-step room holds at the end of the run: the step that crosses it stops there */
  if (r->cfg.clock == ROOM_LOCKSTEP && duration > 0.0 && j->target > duration) j->target = duration;
  j->progress_mono = room_mono();
  continue_step(r, deadline);
}

/* what the room's own state refuses; 0 = go on */
static int refused(Room *r, const RoomQueued *q) {
  const Command *c = &q->cmd;
  char err[1200];
  if (r->cfg.clock == ROOM_LOCKSTEP) {
    if (c->type == CMD_RESUME || c->type == CMD_SET_TIME_SCALE) {
      snprintf(err, sizeof err, "%s: room '%s' is lock-step: it advances only with step",
               codec_command_name(c->type), r->cfg.id);
      reply_error(r, q, CERR_WRONG_CLOCK, "", err);
      return 1;
    }
    if (c->type == CMD_STEP && r->ended) {
      snprintf(err, sizeof err, "step: the run ended at t = %.9g s (the scenario's duration): send reset",
               eng_t(r));
      reply_error(r, q, CERR_END_OF_RUN, "", err);
      return 1;
    }
  } else if (c->type == CMD_STEP && !r->paused) {
    reply_error(r, q, CERR_NOT_PAUSED, "", "step: only while paused (send pause first)");
    return 1;
  }
  if ((c->type == CMD_STEP || c->type == CMD_RESUME) && eng_failed(r)) {
    snprintf(err, sizeof err, "the solver failed (%s): send reset or set_gains", eng_error(r));
    reply_error(r, q, CERR_SOLVER_FAILED, "", err);
    return 1;
  }
  return 0;
}

static void set_time_scale(Room *r, int src, double scale) {
  if (!r->paused && r->time_scale > 0.0) {
    /* continue from where the clock says the sim is now, not from the last tick's t
     * (that would lose up to a tick per change) */
    double now = room_mono();
    r->anchor_sim = fmax(eng_t(r), r->anchor_sim + r->time_scale * (now - r->anchor_mono));
    r->anchor_mono = now;
  } else {
    anchor(r);
  }
  r->time_scale = scale;
  Event ev = {.kind = EV_TIME_SCALE_CHANGED, .t = eng_t(r), .source = src, .time_scale = scale};
  emit(r, &ev);
}

/* one command; a step may become a job that outlives the call */
static void apply(Room *r, const RoomQueued *q, double deadline) {
  const Command *c = &q->cmd;
  int src = q->client_id;
  if (!codec_command_changes_sim(c->type)) {
    if (q->client) r->host.local(r->host.user, r, q->client, c);
    return;
  }
  if (refused(r, q)) return;
  if (c->type == CMD_STEP) {
    start_step(r, q, deadline);
    return;
  }
  if (c->type == CMD_RESET) {
    do_reset(r, src);
    ack(r, q);
    return;
  }
  /* what it does to the simulation: the code path the replay takes too */
  double t0 = eng_t(r);
  CommandApplied a;
  CommandError e;
  if (r->eng.ops->apply(r->eng.sim, &r->sampler, c, q->rate_hz, &r->lim, &a, &e) != 0) {
    check_rows(r);
    reply_error(r, q, e.code, e.field, e.message);
    return;
  }
  r->changed = 1;
  room_record_command(r, t0, c);
  switch (c->type) {
    case CMD_SET_GAINS: {
      Event ev = {.kind = EV_GAINS_CHANGED, .t = eng_t(r), .source = src};
      r->eng.ops->gains_event(r->eng.sim, r->eng.ops->stage_of(r->eng.sim, c), &ev);
      emit(r, &ev);
      if (r->paused && r->pause_cause == ROOM_PAUSE_FAILURE) resume_room(r, src, "gains_changed");
      break;
    }
    case CMD_DISTURBANCE: {
      Event ev = {.kind = EV_DISTURBANCE_ADDED, .t = eng_t(r), .source = src, .dist = &c->u.dist,
                  .dist_start = a.dist_start};
      emit(r, &ev);
      break;
    }
    case CMD_CLEAR_DISTURBANCES:
      dist_sync(r);
      emit_simple(r, EV_DISTURBANCES_CLEARED, src, NULL);
      break;
    case CMD_PAUSE:
      if (r->paused) r->pause_cause = ROOM_PAUSE_COMMAND;
      else if (r->cfg.clock == ROOM_REALTIME) pause_room(r, src, "command", ROOM_PAUSE_COMMAND);
      break;
    case CMD_RESUME:
      resume_room(r, src, "command");
      break;
    case CMD_SET_TIME_SCALE:
      set_time_scale(r, src, c->u.time_scale);
      break;
    case CMD_SET_TRAJECTORY: {
      Event ev = {.kind = EV_TRAJECTORY_CHANGED, .t = eng_t(r), .source = src};
      r->eng.ops->traj_event(r->eng.sim, NULL, &ev);
      emit(r, &ev);
      break;
    }
    case CMD_SET_RESOLVER: {
      Event ev = {.kind = EV_RESOLVER_CHANGED, .t = eng_t(r), .source = src, .resolver = r->eng.ops->resolver(r->eng.sim)};
      emit(r, &ev);
      break;
    }
    case CMD_SET_CONTROLLER: {
      Event ev = {.kind = EV_CONTROLLER_CHANGED, .t = eng_t(r), .source = src, .controller = c->u.controller};
      emit(r, &ev);
      break;
    }
    default:
      break;
  }
  ack(r, q);
}

/* the waiting commands in order, until one becomes a job or the deadline passes */
static void apply_queue(Room *r, double deadline) {
  while (r->q_len > 0 && !r->job.active) {
    RoomQueued *q = &r->queue[r->q_head];
    r->q_head = (r->q_head + 1) % ROOM_QUEUE;
    r->q_len--;
    apply(r, q, deadline);
    if (room_mono() > deadline) break;
  }
  if (r->q_len == 0) r->q_head = 0;    /* refill from the first slot: its pages stay warm */
}

void room_command(Room *r, void *client, int client_id, double rate_hz, const Command *c, double now,
                  double deadline) {
  RoomQueued q = {.client = client, .client_id = client_id, .rate_hz = rate_hz};
  if (r->q_len == ROOM_QUEUE) {
    char msg[128];
    q.cmd.has_id = c->has_id;
    memcpy(q.cmd.id, c->id, sizeof q.cmd.id);
    snprintf(msg, sizeof msg, "room '%s' has %d commands waiting: retry after their replies",
             r->cfg.id, ROOM_QUEUE);
    reply_error(r, &q, CERR_RATE_LIMITED, "", msg);
    return;
  }
  RoomQueued *slot = &r->queue[(r->q_head + r->q_len) % ROOM_QUEUE];
  *slot = q;
  slot->cmd = *c;
  r->q_len++;
  /* a lock-step room answers now, within a slice; a realtime one at its next tick */
  if (r->cfg.clock == ROOM_LOCKSTEP && !r->job.active && deadline > now) {
    apply_queue(r, fmin(deadline, now + LOCKSTEP_SLICE_S));
    dist_events(r);
  }
}

int room_busy_for(const Room *r, const void *client) {
  if (r->job.active && r->job.q.client == client) return 1;
  for (int i = 0; i < r->q_len; i++)
    if (r->queue[(r->q_head + i) % ROOM_QUEUE].client == client) return 1;
  return 0;
}

void room_forget(Room *r, const void *client) {
  if (r->job.q.client == client) r->job.q.client = NULL;
  for (int i = 0; i < r->q_len; i++) {
    RoomQueued *q = &r->queue[(r->q_head + i) % ROOM_QUEUE];
    if (q->client == client) q->client = NULL;
  }
}

/* ---- the heartbeat ------------------------------------------------------------------------ */

static void advance_realtime(Room *r, double now, double deadline) {
  double duration = eng_duration(r);
  int check_end = duration > 0.0 && !r->past_end;
  if (r->at_end) {
    /* the last tick ended the run and its frame showed it: now restart or hold */
    r->at_end = 0;
    if (check_end && eng_t(r) >= duration) {
      end_of_run(r);
      if (r->paused) return;
      check_end = !r->past_end;
    }
  }
  if (r->time_scale > 0.0) {
    double target = r->anchor_sim + r->time_scale * (now - r->anchor_mono);
    if (check_end && target > duration) target = duration;
    double chunk = CHUNK_S * fmax(1.0, r->time_scale);
    while (eng_t(r) < target) {
      int rc = advance_to(r, fmin(target, eng_t(r) + chunk), deadline);
      if (rc < 0) {
        on_failure(r);
        return;
      }
      if (rc == 1 || room_mono() > deadline) break;
    }
    if (target - eng_t(r) > LAG_MAX_S * r->time_scale) {
      /* cannot keep up: drop the lag instead of queueing it */
      r->anchor_sim = eng_t(r);
      r->anchor_mono = room_mono();
      r->st->overruns++;
    }
  } else {
    double per_tick = r->lim.time_scale_max / r->tick_hz;
    if (duration > 0.0) per_tick = fmin(per_tick, duration / AFAP_RUN_TICKS);
    double cap = eng_t(r) + per_tick;
    if (check_end && cap > duration) cap = duration;
    while (eng_t(r) < cap && room_mono() < deadline) {
      int rc = advance_to(r, fmin(cap, eng_t(r) + AFAP_CHUNK_S), deadline);
      if (rc < 0) {
        on_failure(r);
        return;
      }
    }
  }
  if (check_end && eng_t(r) >= duration) r->at_end = 1;
}

static void measure_rtf(Room *r, double now) {
  if (r->paused || r->cfg.clock == ROOM_LOCKSTEP) {
    r->rtf = 0.0;
    r->rtf_mono = now;
    r->rtf_sim = r->sim_run;
    return;
  }
  double dw = now - r->rtf_mono;
  if (dw >= 0.2) r->rtf = (r->sim_run - r->rtf_sim) / dw;
  if (dw >= RTF_WINDOW_S) {
    r->rtf_mono = now;
    r->rtf_sim = r->sim_run;
  }
}

static void set_meta(Room *r) {
  r->meta.paused = r->paused || r->cfg.clock == ROOM_LOCKSTEP;
  r->meta.time_scale = r->time_scale;
  r->meta.rtf = r->rtf;
}

int room_tick(Room *r, double now, double deadline) {
  room_count_steps(r);
  if (r->job.active) continue_step(r, fmin(deadline, now + JOB_SHARE / r->tick_hz));
  apply_queue(r, deadline);
  if (r->cfg.clock == ROOM_REALTIME && !r->paused && !r->job.active) advance_realtime(r, now, deadline);
  dist_events(r);
  measure_rtf(r, room_mono());
  int fresh = r->cfg.clock == ROOM_REALTIME || r->changed;
  if (fresh) {
    r->meta.seq++;
    r->meta.wall_time = room_wall();
    r->changed = 0;
  }
  set_meta(r);
  return fresh;
}

void room_start_clock(Room *r, double now) {
  (void)now;
  r->paused = 0;
  anchor(r);
  r->rtf_mono = room_mono();
  r->sampler.rate_hz = r->cfg.scsv_row ? r->eng.ops->output_rate(r->eng.sim) : 0.0;
  r->eng.ops->rows_start(r->eng.sim, &r->sampler);
  check_rows(r);
  dist_sync(r);
  r->meta.seq = 1;
  r->meta.wall_time = room_wall();
  set_meta(r);
}
