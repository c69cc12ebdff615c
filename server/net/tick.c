/* The heartbeat: a self-rescheduling lws_sul timer that gives every room its share of a
 * wall-clock budget (NET_BUDGET of the tick period, at least NET_MIN_SLICE_S each, starting
 * with a different room each tick) and marks each client's frame due on its rate grid. Also
 * the commands: who may send what, the client-local ones, and the rooms' callbacks through
 * which a room reaches its clients. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "net/net_internal.h"

static void tick_cb(lws_sorted_usec_list_t *sul);

/* ---- the rooms' host callbacks ---------------------------------------------------------- */

static void host_broadcast(void *user, Room *r, const char *text, size_t len) {
  NetServer *n = user;
  for (NetSession *s = n->sessions, *next; s; s = next) {
    next = s->next;
    if (s->room == r) net_session_send(s, text, len);
  }
}

static void host_reply(void *user, void *client, const char *text, size_t len) {
  (void)user;
  net_session_send(client, text, len);
}

/* the state frame behind the replies already queued, so it comes after the step's ack */
static void host_state(void *user, Room *r, void *client, const char *id_json) {
  NetServer *n = user;
  NetSession *s = client;
  if (s->room != r) return;
  const RoomFrame *fc = room_frame(r, s->fields);
  if (fc->len < 0) return;
  memcpy(n->scratch, fc->buf, (size_t)fc->len);
  int tail = codec_encode_state_tail(n->scratch + fc->len, FRAME_MSG_MAX - (size_t)fc->len, s->skipped, id_json);
  if (tail > 0 && net_session_send(s, n->scratch, (size_t)fc->len + (size_t)tail) == 0) {
    s->last_seq = fc->seq;
    n->stats.frames_sent++;
  }
}

static void local_command(NetServer *n, NetSession *s, const Command *c);

static void host_local(void *user, Room *r, void *client, const Command *c) {
  (void)r;
  local_command(user, client, c);
}

void net_host_init(NetServer *n) {
  n->host = (RoomHost){n, host_broadcast, host_reply, host_state, host_local};
}

/* ---- commands ------------------------------------------------------------------------------ */

static void ack(NetServer *n, NetSession *s, const Command *c) {
  n->stats.room.commands_accepted++;
  double t = s->room ? room_t(s->room) : 0.0;
  int len = codec_encode_ack(n->scratch, FRAME_MSG_MAX, c->type, c->has_id ? c->id : NULL, t,
                             c->type == CMD_PING ? room_wall() : -1.0);
  if (len > 0) net_session_send(s, n->scratch, (size_t)len);
}

/* constant time in the length of the server's token: no early exit on the first mismatch */
int net_token_ok(const NetServer *n, const char *given) {
  size_t len = strlen(given);
  unsigned diff = len != n->token_len;
  for (size_t i = 0; i < n->token_len; i++)
    diff |= (unsigned)(unsigned char)n->token[i] ^ (unsigned)(unsigned char)(i < len ? given[i] : 0);
  return diff == 0;
}

/* subscribe, ping, auth, get_state: the client's own business */
static void local_command(NetServer *n, NetSession *s, const Command *c) {
  const char *id = c->has_id ? c->id : NULL;
  switch (c->type) {
    case CMD_SUBSCRIBE:
      s->rate_hz = c->u.subscribe.rate_hz;
      s->fields = c->u.subscribe.fields;
      s->slot = (long long)floor((room_mono() - n->mono0) * s->rate_hz);
      net_update_tick_rate(n);
      ack(n, s, c);
      return;
    case CMD_PING:
      ack(n, s, c);
      return;
    case CMD_AUTH:
      if (n->token_len > 0 && !net_token_ok(n, c->u.token)) {
        net_send_error(s, CERR_FORBIDDEN, "token", "token: not the server's token", id);
        return;
      }
      s->authorized = 1;
      ack(n, s, c);
      return;
    case CMD_GET_STATE: {
      if (!s->room) {
        net_send_error(s, CERR_NOT_FOUND, "room", "get_state: not in a room (send join_room)", id);
        return;
      }
      const RoomFrame *fc = room_frame(s->room, FRAME_F_ALL);
      if (fc->len < 0) {
        net_send_error(s, CERR_INTERNAL, "", "state frame too large", id);
        return;
      }
      n->stats.room.commands_accepted++;
      memcpy(n->scratch, fc->buf, (size_t)fc->len);
      int tail = codec_encode_state_tail(n->scratch + fc->len, FRAME_MSG_MAX - (size_t)fc->len,
                                         s->skipped, id);
      if (tail > 0) net_session_send(s, n->scratch, (size_t)fc->len + (size_t)tail);
      return;
    }
    case CMD_GET_SCENARIO: {
      if (!s->room) {
        net_send_error(s, CERR_NOT_FOUND, "room", "get_scenario: not in a room (send join_room)", id);
        return;
      }
      char err[512];
      char *text = room_scenario_reply(s->room, id, err, sizeof err);
      if (!text) {
        net_send_error(s, CERR_INTERNAL, "", err, id);
        return;
      }
      size_t len = strlen(text);
      if (len > FRAME_MSG_MAX + FRAME_TAIL_MAX) {
        snprintf(err, sizeof err, "get_scenario: the scenario takes %zu bytes, more than a message "
                 "may (%d): its csv disturbances are too long to send", len, FRAME_MSG_MAX + FRAME_TAIL_MAX);
        net_send_error(s, CERR_INTERNAL, "", err, id);
      } else {
        n->stats.room.commands_accepted++;
        net_session_send(s, text, len);
      }
      free(text);
      return;
    }
    default:
      return;
  }
}

/* a lock-step room's command, applied as it arrives, out of the time between ticks that the
 * tick's own budget leaves (NET_RX_BUDGET of the period): what exceeds it waits for the tick */
static void to_room(NetServer *n, NetSession *s, const Command *c) {
  double now = room_mono();
  double left = NET_RX_BUDGET / n->tick_hz - n->rx_spent;
  room_command(s->room, s, s->id, s->rate_hz, c, now, now + left);
  n->rx_spent += room_mono() - now;
}

void net_command(NetServer *n, NetSession *s, const Command *c) {
  const char *id = c->has_id ? c->id : NULL;
  int room_request = codec_command_is_room_request(c->type);
  if (!codec_command_changes_sim(c->type) && !room_request) {
    /* behind the client's own commands still waiting in its room: replies stay in order */
    if (s->room && room_busy_for(s->room, s)) to_room(n, s, c);
    else local_command(n, s, c);
    return;
  }
  /* the rest changes a simulation or the rooms: only for clients that presented the token */
  if (codec_command_changes_sim(c->type) && !s->authorized) {
    char msg[160];
    snprintf(msg, sizeof msg, "%s changes the simulation: present the token first "
             "(/ws?token=... or an auth message)", codec_command_name(c->type));
    net_send_error(s, CERR_FORBIDDEN, "", msg, id);
    return;
  }
  if (room_request) {
    net_room_request(n, s, c);
    return;
  }
  if (!s->room) {
    char msg[128];
    snprintf(msg, sizeof msg, "%s: not in a room (send join_room)", codec_command_name(c->type));
    net_send_error(s, CERR_NOT_FOUND, "room", msg, id);
    return;
  }
  to_room(n, s, c);
}

/* ---- the heartbeat ------------------------------------------------------------------------ */

void net_update_tick_rate(NetServer *n) {
  double r = n->cfg.rate_hz;
  for (const NetSession *s = n->sessions; s; s = s->next)
    if (s->rate_hz > r) r = s->rate_hz;
  n->tick_hz = r;
}

static void schedule(NetServer *n) {
  double now = room_mono();
  double k = floor((now - n->mono0) * n->tick_hz) + 1.0;
  double wait = n->mono0 + k / n->tick_hz - now;
  lws_sul_schedule(n->ctx, 0, &n->sul, tick_cb, (lws_usec_t)(wait * 1e6) + 1);
}

/* every room within its share of the tick's budget: what is left of the budget split among
 * the rooms still to go, so a cheap room leaves its share to the next, and a heavy one (a
 * long step) gets at least NET_MIN_SLICE_S and goes on next tick */
static void tick_rooms(NetServer *n, double start) {
  double end = start + NET_BUDGET / n->tick_hz;
  int count = n->n_rooms;
  if (count == 0) return;
  n->rr = (n->rr + 1) % count;
  for (int k = 0; k < count; k++) {
    Room *r = n->rooms[(n->rr + k) % count];
    double now = room_mono();
    double share = (end - now) / (double)(count - k);
    room_set_tick_hz(r, n->tick_hz);
    room_tick(r, now, now + fmax(share, NET_MIN_SLICE_S));
  }
}

static void tick(NetServer *n) {
  double start = room_mono();
  n->stats.ticks++;
  n->rx_spent = 0.0;
  net_rooms_idle(n, start);
  tick_rooms(n, start);
  double now = room_mono();
  if (now - start > n->stats.tick_max_s) n->stats.tick_max_s = now - start;
  for (NetSession *s = n->sessions; s; s = s->next) {
    net_session_check_slow(s, now);
    long long k = (long long)floor((now - n->mono0) * s->rate_hz);
    if (k == s->slot || !s->room) continue;
    s->slot = k;
    /* a lock-step room's frame is due only when its state changed */
    if (room_clock(s->room) == ROOM_LOCKSTEP && room_seq(s->room) == s->last_seq) continue;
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
  n->mono0 = room_mono();
  net_update_tick_rate(n);
  lws_sul_schedule(n->ctx, 0, &n->sul, tick_cb, 1);
}
