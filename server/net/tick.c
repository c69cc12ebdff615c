/* The heartbeat: a self-rescheduling lws_sul timer that applies the queued commands, advances
 * the simulator to the wall clock, reports what changed as events, and marks each client's
 * frame due on its rate grid. Also the commands themselves: the server's side of them (who may
 * send what, pause and clock, events, recording) around codec_command_apply, which changes
 * the simulation the same way a replay does. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "net/net_internal.h"

#define CHUNK_S 0.05          /* sim s per sim_advance call at time scale 1 */
#define AFAP_CHUNK_S 0.02     /* sim s per call when running as fast as possible */
/* as fast as possible is bounded per tick by BUDGET of the tick's wall time, by
 * time_scale_max / tick_hz of simulated time and by 1/AFAP_RUN_TICKS of the run (so frames
 * show the run progressing), and by the end of the run (shown in a frame before it restarts) */
#define AFAP_RUN_TICKS 5
#define BUDGET 0.6            /* share of a tick period the simulator may use */
#define LAG_MAX_S 0.25        /* wall s of lag dropped rather than caught up */
#define RTF_WINDOW_S 1.0

static void tick_cb(lws_sorted_usec_list_t *sul);

/* ---- events ------------------------------------------------------------------------------- */

static void emit(NetServer *n, const Event *e) {
  int len = codec_encode_event(n->scratch, FRAME_MSG_MAX, e);
  if (len < 0) {
    lwsl_err("mmsim: event %s does not fit\n", codec_event_name(e->kind));
    return;
  }
  net_broadcast(n, n->scratch, (size_t)len);
}

static void emit_simple(NetServer *n, EventKind kind, int source, const char *reason) {
  Event e = {.kind = kind, .t = sim_frame(n->sim)->t, .source = source, .reason = reason};
  emit(n, &e);
}

static void ack(NetServer *n, NetSession *s, const Command *c) {
  n->stats.commands_accepted++;
  if (!s) return;
  int len = codec_encode_ack(n->scratch, FRAME_MSG_MAX, c->type, c->has_id ? c->id : NULL,
                             sim_frame(n->sim)->t, c->type == CMD_PING ? net_wall() : -1.0);
  if (len > 0) net_session_send(s, n->scratch, (size_t)len);
}

static void reply_error(NetSession *s, const Command *c, CommandErrorCode code, const char *field,
                        const char *msg) {
  if (s) net_send_error(s, code, field, msg, c->has_id ? c->id : NULL);   /* else: gone */
}

/* ---- clock -------------------------------------------------------------------------------- */

/* the rtf window is left alone: it counts simulated seconds run (sim_run), across resets */
static void anchor(NetServer *n) {
  n->anchor_mono = net_mono();
  n->anchor_sim = sim_frame(n->sim)->t;
}

static void pause_sim(NetServer *n, int source, const char *reason, int cause) {
  if (!n->paused) {
    n->paused = 1;
    n->pause_cause = cause;
    emit_simple(n, EV_PAUSED, source, reason);
  }
}

static void resume_sim(NetServer *n, int source, const char *reason) {
  if (n->paused) {
    n->paused = 0;
    n->pause_cause = NET_PAUSE_COMMAND;
    anchor(n);
    emit_simple(n, EV_RESUMED, source, reason);
  }
}

static void on_failure(NetServer *n) {
  Event e = {.kind = EV_SOLVER_ERROR, .t = sim_frame(n->sim)->t, .message = sim_error(n->sim)};
  n->stats.solver_failures++;
  lwsl_warn("mmsim: %s\n", e.message);
  net_record_failure(n, e.t, e.message);
  emit(n, &e);
  pause_sim(n, 0, "solver_failed", NET_PAUSE_FAILURE);
}

/* ---- disturbances starting and ending ------------------------------------------------------ */

static int dist_phase(const Disturbance *d, double t) {
  if (t < d->start) return 0;
  if (d->kind != DIST_RAMP && d->duration > 0.0 && t >= d->start + d->duration) return 2;
  return 1;
}

/* silent: after a reset or clear, what is active now is taken as known */
static void dist_sync(NetServer *n) {
  const SimDef *def = sim_def(n->sim);
  double t = sim_frame(n->sim)->t;
  n->dist_n = def->n_dist;
  for (int i = 0; i < def->n_dist; i++) n->dist_phase[i] = (unsigned char)dist_phase(&def->dist[i], t);
}

static void dist_events(NetServer *n) {
  const SimDef *def = sim_def(n->sim);
  double t = sim_frame(n->sim)->t;
  if (def->n_dist < n->dist_n) dist_sync(n);
  for (int i = 0; i < def->n_dist; i++) {
    int was = i < n->dist_n ? n->dist_phase[i] : 0;
    int now = dist_phase(&def->dist[i], t);
    Event e = {.t = t, .index = i, .target = def->dist[i].target, .dist_kind = def->dist[i].kind};
    if (was == 0 && now >= 1) {
      e.kind = EV_DISTURBANCE_STARTED;
      emit(n, &e);
    }
    if (was <= 1 && now == 2) {
      e.kind = EV_DISTURBANCE_ENDED;
      emit(n, &e);
    }
    n->dist_phase[i] = (unsigned char)now;
  }
  n->dist_n = def->n_dist;
}

/* ---- commands --------------------------------------------------------------------------- */

void net_count_steps(NetServer *n) {
  long steps = sim_frame(n->sim)->stats.steps;
  if (steps > n->steps_seen) n->stats.solver_steps += (uint64_t)(steps - n->steps_seen);
  n->steps_seen = steps;
}

/* the sampler's row writer failed in the last advance: say so once */
static void check_rows(NetServer *n) {
  if (n->sampler.failed && n->stats.record_errors[1] == 0) net_record_csv_failed(n);
}

/* advance through the row sample times, counting simulated time for the rtf */
static int advance_to(NetServer *n, double t) {
  double t0 = sim_frame(n->sim)->t;
  int rc = codec_sampler_advance(&n->sampler, n->sim, t);
  n->sim_run += sim_frame(n->sim)->t - t0;
  check_rows(n);
  return rc;
}

/* back to the scenario's start; tell what the reset changed besides time */
static void do_reset(NetServer *n, int source, const char *reason, int end_of_run) {
  const SimDef *def = sim_def(n->sim);
  Gains g[2] = {def->gains[0], def->gains[1]};
  SimResolver r = def->resolver;
  static Trajectory tr;     /* 3.6 kB, kept off the stack; single service thread */
  static Command reset;     /* 9 kB, likewise */
  CommandApplied a;
  CommandError e;
  tr = def->traj;
  reset.type = CMD_RESET;
  reset.has_id = 0;
  net_record_command(n, sim_frame(n->sim)->t, &reset, end_of_run);
  net_count_steps(n);
  codec_command_apply(n->sim, &n->sampler, &reset, n->cfg.rate_hz, &n->lim, &a, &e);
  check_rows(n);
  n->steps_seen = sim_frame(n->sim)->stats.steps;
  n->past_end = 0;
  n->at_end = 0;
  anchor(n);
  dist_sync(n);
  emit_simple(n, EV_RESET, source, reason);
  if (a.reset_failed) {
    on_failure(n);
    return;
  }
  def = sim_def(n->sim);
  for (int s = 0; s < 2; s++)
    if (memcmp(&g[s], &def->gains[s], sizeof g[s]) != 0) {
      Event ev = {.kind = EV_GAINS_CHANGED, .t = 0.0, .source = source, .stage = s, .gains = &def->gains[s]};
      emit(n, &ev);
    }
  if (r != def->resolver) {
    Event ev = {.kind = EV_RESOLVER_CHANGED, .source = source, .resolver = def->resolver};
    emit(n, &ev);
  }
  if (memcmp(&tr, &def->traj, sizeof tr) != 0) {
    Event ev = {.kind = EV_TRAJECTORY_CHANGED, .source = source, .traj = &def->traj};
    emit(n, &ev);
  }
  /* a reset starts over after a failure or the end of a held run; a pause asked for stays */
  if (n->paused && n->pause_cause != NET_PAUSE_COMMAND) resume_sim(n, source, "reset");
}

static void apply(NetServer *n, NetSession *s, int src, const Command *c) {
  static Command rec;       /* 9 kB, off the stack; single service thread */
  Sim *sim = n->sim;
  const SimFrame *f = sim_frame(sim);
  double rate = s ? s->rate_hz : n->cfg.rate_hz;
  char err[512];
  /* what the server's own state refuses */
  if (c->type == CMD_STEP && !n->paused) {
    reply_error(s, c, CERR_NOT_PAUSED, "", "step: only while paused (send pause first)");
    return;
  }
  if ((c->type == CMD_STEP || c->type == CMD_RESUME) && f->failed) {
    snprintf(err, sizeof err, "the solver failed (%s): send reset or set_gains", sim_error(sim));
    reply_error(s, c, CERR_SOLVER_FAILED, "", err);
    return;
  }
  if (c->type == CMD_RESET) {
    do_reset(n, src, "command", 0);
    ack(n, s, c);
    return;
  }
  /* what it does to the simulation: the code path the replay takes too */
  double t0 = f->t;
  CommandApplied a;
  CommandError e;
  if (codec_command_apply(sim, &n->sampler, c, rate, &n->lim, &a, &e) != 0) {
    check_rows(n);
    if (a.advance_failed) on_failure(n);
    reply_error(s, c, e.code, e.field, e.message);
    return;
  }
  check_rows(n);
  rec = *c;
  if (c->type == CMD_STEP) {
    /* recorded as the seconds it advanced: a replay knows no client's rate */
    rec.u.step.n = 0;
    rec.u.step.dt = codec_step_dt(c, rate, &n->lim);
  }
  net_record_command(n, t0, &rec, 0);

  switch (c->type) {
    case CMD_SET_GAINS: {
      Event ev = {.kind = EV_GAINS_CHANGED, .t = f->t, .source = src, .stage = c->u.gains.stage,
                  .gains = &sim_def(sim)->gains[c->u.gains.stage]};
      emit(n, &ev);
      if (n->paused && n->pause_cause == NET_PAUSE_FAILURE) resume_sim(n, src, "gains_changed");
      break;
    }
    case CMD_DISTURBANCE: {
      Event ev = {.kind = EV_DISTURBANCE_ADDED, .t = f->t, .source = src, .dist = &c->u.dist,
                  .dist_start = a.dist_start};
      emit(n, &ev);
      break;
    }
    case CMD_CLEAR_DISTURBANCES:
      dist_sync(n);
      emit_simple(n, EV_DISTURBANCES_CLEARED, src, NULL);
      break;
    case CMD_PAUSE:
      if (n->paused) n->pause_cause = NET_PAUSE_COMMAND;
      else pause_sim(n, src, "command", NET_PAUSE_COMMAND);
      break;
    case CMD_RESUME:
      resume_sim(n, src, "command");
      break;
    case CMD_STEP: {
      Event ev = {.kind = EV_STEPPED, .t = f->t, .source = src, .dt = a.step_dt};
      emit(n, &ev);
      break;
    }
    case CMD_SET_TIME_SCALE: {
      if (!n->paused && n->time_scale > 0.0) {
        /* continue from where the clock says the sim is now, not from the last tick's t
         * (that would lose up to a tick per change) */
        double now = net_mono();
        n->anchor_sim = fmax(f->t, n->anchor_sim + n->time_scale * (now - n->anchor_mono));
        n->anchor_mono = now;
      } else {
        anchor(n);
      }
      n->time_scale = c->u.time_scale;
      Event ev = {.kind = EV_TIME_SCALE_CHANGED, .t = f->t, .source = src, .time_scale = n->time_scale};
      emit(n, &ev);
      break;
    }
    case CMD_SET_TRAJECTORY: {
      Event ev = {.kind = EV_TRAJECTORY_CHANGED, .t = f->t, .source = src, .traj = &sim_def(sim)->traj};
      emit(n, &ev);
      break;
    }
    case CMD_SET_RESOLVER: {
      Event ev = {.kind = EV_RESOLVER_CHANGED, .t = f->t, .source = src, .resolver = sim_def(sim)->resolver};
      emit(n, &ev);
      break;
    }
    default:
      break;
  }
  ack(n, s, c);
}

static void apply_queue(NetServer *n) {
  while (n->q_len > 0) {
    NetQueued *q = &n->queue[n->q_head];
    n->q_head = (n->q_head + 1) % NET_QUEUE;
    n->q_len--;
    apply(n, q->from, q->from_id, &q->cmd);
  }
  n->q_head = 0;    /* refill from the first slot: its pages are the only ones touched */
  dist_events(n);
}

void net_queue_forget(NetServer *n, const NetSession *s) {
  for (int i = 0; i < n->q_len; i++) {
    NetQueued *q = &n->queue[(n->q_head + i) % NET_QUEUE];
    if (q->from == s) q->from = NULL;
  }
}

/* constant time in the length of the server's token: no early exit on the first mismatch */
static int token_ok(const NetServer *n, const char *given) {
  size_t len = strlen(given);
  unsigned diff = len != n->token_len;
  for (size_t i = 0; i < n->token_len; i++)
    diff |= (unsigned)(unsigned char)n->token[i] ^ (unsigned)(unsigned char)(i < len ? given[i] : 0);
  return diff == 0;
}

int net_token_ok(const NetServer *n, const char *given) { return token_ok(n, given); }

void net_command(NetServer *n, NetSession *s, const Command *c) {
  const char *id = c->has_id ? c->id : NULL;
  switch (c->type) {
    case CMD_SUBSCRIBE:
      s->rate_hz = c->u.subscribe.rate_hz;
      s->fields = c->u.subscribe.fields;
      s->slot = (long long)floor((net_mono() - n->mono0) * s->rate_hz);
      net_update_tick_rate(n);
      ack(n, s, c);
      return;
    case CMD_PING:
      ack(n, s, c);
      return;
    case CMD_AUTH:
      if (n->token_len > 0 && !token_ok(n, c->u.token)) {
        net_send_error(s, CERR_FORBIDDEN, "token", "token: not the server's token", id);
        return;
      }
      s->authorized = 1;
      ack(n, s, c);
      return;
    case CMD_GET_STATE: {
      const NetFrameCache *fc = net_frame_for(n, FRAME_F_ALL);
      if (fc->len < 0) {
        net_send_error(s, CERR_INTERNAL, "", "state frame too large", id);
        return;
      }
      n->stats.commands_accepted++;
      memcpy(n->scratch, fc->buf, (size_t)fc->len);
      int tail = codec_encode_state_tail(n->scratch + fc->len, FRAME_MSG_MAX - (size_t)fc->len,
                                         s->skipped, id);
      if (tail > 0) net_session_send(s, n->scratch, (size_t)fc->len + (size_t)tail);
      return;
    }
    default:
      break;
  }
  /* the rest changes the simulation: only for clients that presented the token */
  if (!s->authorized) {
    char msg[128];
    snprintf(msg, sizeof msg, "%s changes the simulation: present the token first "
             "(/ws?token=... or an auth message)", codec_command_name(c->type));
    net_send_error(s, CERR_FORBIDDEN, "", msg, id);
    return;
  }
  /* at the next tick, in arrival order */
  if (n->q_len == NET_QUEUE) apply_queue(n);
  NetQueued *q = &n->queue[(n->q_head + n->q_len) % NET_QUEUE];
  n->q_len++;
  q->cmd = *c;
  q->from = s;
  q->from_id = s->id;
}

/* ---- the heartbeat ------------------------------------------------------------------------ */

void net_update_tick_rate(NetServer *n) {
  double r = n->cfg.rate_hz;
  for (const NetSession *s = n->sessions; s; s = s->next)
    if (s->rate_hz > r) r = s->rate_hz;
  n->tick_hz = r;
}

/* the end of the scenario: restart or hold */
static void end_of_run(NetServer *n) {
  if (sim_def(n->sim)->end_mode == SIM_END_RESTART) {
    do_reset(n, 0, "end_of_run", 1);
  } else {
    pause_sim(n, 0, "end_of_run", NET_PAUSE_END);
    n->past_end = 1;
  }
}

static void advance(NetServer *n, double now) {
  const SimFrame *f = sim_frame(n->sim);
  double duration = sim_def(n->sim)->duration;
  int check_end = duration > 0.0 && !n->past_end;
  if (n->at_end) {
    /* the last tick ended the run and its frame showed it: now restart or hold */
    n->at_end = 0;
    if (check_end && f->t >= duration) {
      end_of_run(n);
      if (n->paused) return;
      check_end = !n->past_end;
    }
  }
  double deadline = now + BUDGET / n->tick_hz;
  if (n->time_scale > 0.0) {
    double target = n->anchor_sim + n->time_scale * (now - n->anchor_mono);
    if (check_end && target > duration) target = duration;
    double chunk = CHUNK_S * fmax(1.0, n->time_scale);
    while (f->t < target) {
      if (advance_to(n, fmin(target, f->t + chunk)) != 0) {
        on_failure(n);
        return;
      }
      if (net_mono() > deadline) break;
    }
    if (target - f->t > LAG_MAX_S * n->time_scale) {
      /* cannot keep up: drop the lag instead of queueing it */
      n->anchor_sim = f->t;
      n->anchor_mono = net_mono();
      n->stats.overruns++;
    }
  } else {
    double per_tick = n->lim.time_scale_max / n->tick_hz;
    if (duration > 0.0) per_tick = fmin(per_tick, duration / AFAP_RUN_TICKS);
    double cap = f->t + per_tick;
    if (check_end && cap > duration) cap = duration;
    while (f->t < cap && net_mono() < deadline) {
      if (advance_to(n, fmin(cap, f->t + AFAP_CHUNK_S)) != 0) {
        on_failure(n);
        return;
      }
    }
  }
  if (check_end && f->t >= duration) n->at_end = 1;
}

static void measure_rtf(NetServer *n, double now) {
  if (n->paused) {
    n->rtf = 0.0;
    n->rtf_mono = now;
    n->rtf_sim = n->sim_run;
    return;
  }
  double dw = now - n->rtf_mono;
  if (dw >= 0.2) n->rtf = (n->sim_run - n->rtf_sim) / dw;
  if (dw >= RTF_WINDOW_S) {
    n->rtf_mono = now;
    n->rtf_sim = n->sim_run;
  }
}

static void schedule(NetServer *n) {
  double now = net_mono();
  double k = floor((now - n->mono0) * n->tick_hz) + 1.0;
  double wait = n->mono0 + k / n->tick_hz - now;
  lws_sul_schedule(n->ctx, 0, &n->sul, tick_cb, (lws_usec_t)(wait * 1e6) + 1);
}

static void tick(NetServer *n) {
  double now = net_mono();
  n->stats.ticks++;
  net_count_steps(n);
  apply_queue(n);
  if (!n->paused) advance(n, now);
  dist_events(n);
  now = net_mono();
  measure_rtf(n, now);
  n->meta.seq++;
  n->meta.wall_time = net_wall();
  n->meta.paused = n->paused;
  n->meta.time_scale = n->time_scale;
  n->meta.rtf = n->rtf;
  for (NetSession *s = n->sessions; s; s = s->next) {
    long long k = (long long)floor((now - n->mono0) * s->rate_hz);
    if (k == s->slot) continue;
    s->slot = k;
    if (s->frame_due) {
      s->skipped++;
      n->stats.frames_skipped++;
    }
    s->frame_due = 1;
    lws_callback_on_writable(s->wsi);
  }
}

static void tick_cb(lws_sorted_usec_list_t *sul) {
  NetServer *n = lws_container_of(sul, NetServer, sul);
  if (n->stop) return;
  tick(n);
  schedule(n);
}

void net_tick_start(NetServer *n) {
  n->mono0 = net_mono();
  n->paused = 0;
  anchor(n);
  n->rtf_mono = n->mono0;
  n->sampler.rate_hz = n->cfg.csv_row ? sim_def(n->sim)->output_rate : 0.0;
  n->sampler.row = n->cfg.csv_row;
  n->sampler.user = n->cfg.csv_user;
  codec_sampler_restart(&n->sampler, n->sim);
  check_rows(n);
  dist_sync(n);
  net_update_tick_rate(n);
  n->meta.seq = 0;
  lws_sul_schedule(n->ctx, 0, &n->sul, tick_cb, 1);
}
