/* The heartbeat: a self-rescheduling lws_sul timer that applies the queued commands, advances
 * the simulator to the wall clock, reports what changed as events, and marks each client's
 * frame due on its rate grid. Also the commands themselves. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "net/net_internal.h"

#define CHUNK_S 0.05          /* sim s per sim_advance call at time scale 1 */
#define AFAP_CHUNK_S 0.02     /* sim s per call when running as fast as possible */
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

static void anchor(NetServer *n) {
  n->anchor_mono = net_mono();
  n->anchor_sim = sim_frame(n->sim)->t;
  n->rtf_mono = n->anchor_mono;
  n->rtf_sim = n->anchor_sim;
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

/* back to the scenario's start; tell what the reset changed besides time */
static void do_reset(NetServer *n, int source, const char *reason) {
  const SimDef *def = sim_def(n->sim);
  Gains g[2] = {def->gains[0], def->gains[1]};
  SimResolver r = def->resolver;
  static Trajectory tr;     /* 3.6 kB, kept off the stack; single service thread */
  tr = def->traj;
  int rc = sim_reset(n->sim);
  n->past_end = 0;
  anchor(n);
  dist_sync(n);
  emit_simple(n, EV_RESET, source, reason);
  if (rc != 0) {
    on_failure(n);
    return;
  }
  def = sim_def(n->sim);
  for (int s = 0; s < 2; s++)
    if (memcmp(&g[s], &def->gains[s], sizeof g[s]) != 0) {
      Event e = {.kind = EV_GAINS_CHANGED, .t = 0.0, .source = source, .stage = s, .gains = &def->gains[s]};
      emit(n, &e);
    }
  if (r != def->resolver) {
    Event e = {.kind = EV_RESOLVER_CHANGED, .source = source, .resolver = def->resolver};
    emit(n, &e);
  }
  if (memcmp(&tr, &def->traj, sizeof tr) != 0) {
    Event e = {.kind = EV_TRAJECTORY_CHANGED, .source = source, .traj = &def->traj};
    emit(n, &e);
  }
  /* a reset starts over after a failure or the end of a held run; a pause asked for stays */
  if (n->paused && n->pause_cause != NET_PAUSE_COMMAND) resume_sim(n, source, "reset");
}

static void apply(NetServer *n, NetSession *s, int src, const Command *c) {
  Sim *sim = n->sim;
  const SimFrame *f = sim_frame(sim);
  char err[512];
  switch (c->type) {
    case CMD_SET_GAINS: {
      if (sim_set_gains(sim, c->u.gains.stage, &c->u.gains.g, err, sizeof err) != 0) {
        reply_error(s, c, CERR_SOLVER_FAILED, "", err);
        return;
      }
      Event e = {.kind = EV_GAINS_CHANGED, .t = f->t, .source = src, .stage = c->u.gains.stage,
                 .gains = &sim_def(sim)->gains[c->u.gains.stage]};
      emit(n, &e);
      if (n->paused && n->pause_cause == NET_PAUSE_FAILURE) resume_sim(n, src, "gains_changed");
      break;
    }
    case CMD_DISTURBANCE: {
      Disturbance d;
      if (sim_def(sim)->n_dist >= SIM_MAX_DIST) {
        snprintf(err, sizeof err, "at most %d disturbances at once (send clear_disturbances)", SIM_MAX_DIST);
        reply_error(s, c, CERR_OUT_OF_RANGE, "", err);
        return;
      }
      if (codec_dist_build(&c->u.dist, f->t, &d, err, sizeof err) != 0) {
        reply_error(s, c, CERR_OUT_OF_RANGE, "", err);
        return;
      }
      if (sim_add_disturbance(sim, &d, err, sizeof err) != 0) {
        reply_error(s, c, CERR_SOLVER_FAILED, "", err);
        return;
      }
      Event e = {.kind = EV_DISTURBANCE_ADDED, .t = f->t, .source = src, .dist = &c->u.dist,
                 .dist_start = d.start};
      emit(n, &e);
      break;
    }
    case CMD_CLEAR_DISTURBANCES:
      sim_clear_disturbances(sim);
      dist_sync(n);
      emit_simple(n, EV_DISTURBANCES_CLEARED, src, NULL);
      break;
    case CMD_PAUSE:
      if (n->paused) n->pause_cause = NET_PAUSE_COMMAND;
      else pause_sim(n, src, "command", NET_PAUSE_COMMAND);
      break;
    case CMD_RESUME:
      if (f->failed) {
        snprintf(err, sizeof err, "the solver failed (%s): send reset or set_gains", sim_error(sim));
        reply_error(s, c, CERR_SOLVER_FAILED, "", err);
        return;
      }
      resume_sim(n, src, "command");
      break;
    case CMD_RESET:
      do_reset(n, src, "command");
      break;
    case CMD_STEP: {
      if (!n->paused) {
        reply_error(s, c, CERR_NOT_PAUSED, "", "step: only while paused (send pause first)");
        return;
      }
      if (f->failed) {
        snprintf(err, sizeof err, "the solver failed (%s): send reset or set_gains", sim_error(sim));
        reply_error(s, c, CERR_SOLVER_FAILED, "", err);
        return;
      }
      double rate = s ? s->rate_hz : n->cfg.rate_hz;
      double dt = c->u.step.n > 0 ? (double)c->u.step.n / rate : c->u.step.dt;
      if (dt > n->lim.step_dt_max) dt = n->lim.step_dt_max;
      double t0 = f->t;
      if (sim_advance(sim, t0 + dt) != 0) {
        on_failure(n);
        reply_error(s, c, CERR_SOLVER_FAILED, "", sim_error(sim));
        return;
      }
      Event e = {.kind = EV_STEPPED, .t = f->t, .source = src, .dt = f->t - t0};
      emit(n, &e);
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
      Event e = {.kind = EV_TIME_SCALE_CHANGED, .t = f->t, .source = src, .time_scale = n->time_scale};
      emit(n, &e);
      break;
    }
    case CMD_SET_TRAJECTORY: {
      static Trajectory tr;   /* off the stack; single service thread */
      tr = c->u.traj.tr;
      if (c->u.traj.relative)
        for (int i = 0; i < tr.n; i++) tr.w[i].t += f->t;
      if (sim_set_trajectory(sim, &tr, err, sizeof err) != 0) {
        reply_error(s, c, CERR_SOLVER_FAILED, "waypoints", err);
        return;
      }
      Event e = {.kind = EV_TRAJECTORY_CHANGED, .t = f->t, .source = src, .traj = &sim_def(sim)->traj};
      emit(n, &e);
      break;
    }
    case CMD_SET_RESOLVER: {
      if (sim_set_resolver(sim, c->u.resolver, err, sizeof err) != 0) {
        reply_error(s, c, CERR_SOLVER_FAILED, "resolver", err);
        return;
      }
      Event e = {.kind = EV_RESOLVER_CHANGED, .t = f->t, .source = src, .resolver = sim_def(sim)->resolver};
      emit(n, &e);
      break;
    }
    default:
      reply_error(s, c, CERR_INTERNAL, "type", "command not handled by the tick");
      return;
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

void net_command(NetServer *n, NetSession *s, const Command *c) {
  n->stats.commands_accepted++;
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
    case CMD_GET_STATE: {
      const NetFrameCache *fc = net_frame_for(n, FRAME_F_ALL);
      if (fc->len < 0) {
        net_send_error(s, CERR_INTERNAL, "", "state frame too large", c->has_id ? c->id : NULL);
        return;
      }
      memcpy(n->scratch, fc->buf, (size_t)fc->len);
      int tail = codec_encode_state_tail(n->scratch + fc->len, FRAME_MSG_MAX - (size_t)fc->len,
                                         s->skipped, c->has_id ? c->id : NULL);
      if (tail > 0) net_session_send(s, n->scratch, (size_t)fc->len + (size_t)tail);
      return;
    }
    default:
      break;
  }
  /* the rest changes the simulation: at the next tick, in arrival order */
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
    do_reset(n, 0, "end_of_run");
  } else {
    pause_sim(n, 0, "end_of_run", NET_PAUSE_END);
    n->past_end = 1;
  }
}

static void advance(NetServer *n, double now) {
  const SimFrame *f = sim_frame(n->sim);
  double duration = sim_def(n->sim)->duration;
  int check_end = duration > 0.0 && !n->past_end;
  double deadline = now + BUDGET / n->tick_hz;
  if (n->time_scale > 0.0) {
    double target = n->anchor_sim + n->time_scale * (now - n->anchor_mono);
    if (check_end && target > duration) target = duration;
    double chunk = CHUNK_S * fmax(1.0, n->time_scale);
    while (f->t < target) {
      if (sim_advance(n->sim, fmin(target, f->t + chunk)) != 0) {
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
    while (net_mono() < deadline) {
      double next = f->t + AFAP_CHUNK_S;
      if (check_end && next > duration) next = duration;
      if (!(next > f->t)) break;
      if (sim_advance(n->sim, next) != 0) {
        on_failure(n);
        return;
      }
    }
  }
  if (check_end && f->t >= duration) end_of_run(n);
}

static void measure_rtf(NetServer *n, double now) {
  if (n->paused) {
    n->rtf = 0.0;
    n->rtf_mono = now;
    n->rtf_sim = sim_frame(n->sim)->t;
    return;
  }
  double dw = now - n->rtf_mono;
  if (dw >= 0.2) n->rtf = (sim_frame(n->sim)->t - n->rtf_sim) / dw;
  if (dw >= RTF_WINDOW_S) {
    n->rtf_mono = now;
    n->rtf_sim = sim_frame(n->sim)->t;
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
  dist_sync(n);
  net_update_tick_rate(n);
  n->meta.seq = 0;
  lws_sul_schedule(n->ctx, 0, &n->sul, tick_cb, 1);
}
