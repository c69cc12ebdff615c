/* Output of one websocket client: its queue of replies and events, and what it writes when
 * lws says it may (hello, then queued messages in order, then the latest state frame). */
#include <stdio.h>
#include <string.h>
#include "net/net_internal.h"

/* ---- the queue: [u32 length][bytes] records in a byte ring ------------------------------- */

static void ring_write(NetSession *s, const void *src, size_t n) {
  size_t pos = (s->ring_head + s->ring_used) % s->ring_cap;
  size_t first = s->ring_cap - pos < n ? s->ring_cap - pos : n;
  memcpy(s->ring + pos, src, first);
  memcpy(s->ring, (const unsigned char *)src + first, n - first);
  s->ring_used += n;
}

static void ring_read(NetSession *s, void *dst, size_t n) {
  size_t first = s->ring_cap - s->ring_head < n ? s->ring_cap - s->ring_head : n;
  memcpy(dst, s->ring + s->ring_head, first);
  memcpy((unsigned char *)dst + first, s->ring, n - first);
  s->ring_head = (s->ring_head + n) % s->ring_cap;
  s->ring_used -= n;
  if (s->ring_used == 0) s->ring_head = 0;   /* reuse the first pages: RSS stays put */
}

/* room for need bytes: the queue doubled, its records moved to the front; -1 out of memory */
static int ring_grow(NetSession *s, size_t need) {
  size_t cap = s->ring_cap;
  while (cap < need) cap *= 2;
  if (cap > NET_QUEUE_HARD) cap = NET_QUEUE_HARD;
  unsigned char *nb = malloc(cap);
  if (!nb) return -1;
  size_t used = s->ring_used;
  ring_read(s, nb, used);
  free(s->ring);
  s->ring = nb;
  s->ring_cap = cap;
  s->ring_head = 0;
  s->ring_used = used;
  return 0;
}

void net_session_close(NetSession *s, int code) {
  if (s->closing) return;
  s->closing = 1;
  s->close_code = code;
  lws_callback_on_writable(s->wsi);
}

/* a client this far behind on its replies and events is not reading: let it go, and kill it
 * outright if it does not take the close frame either */
static void too_slow(NetSession *s, const char *why) {
  fprintf(stderr, "mmsim: client %d too slow (%zu bytes queued, %s), closing\n", s->id, s->ring_used, why);
  s->ring_used = 0;
  s->ring_head = 0;
  s->over_soft_since = 0;
  net_session_close(s, LWS_CLOSE_STATUS_POLICY_VIOLATION);
  lws_set_timeout(s->wsi, PENDING_TIMEOUT_USER_OK, 5);
}

void net_session_check_slow(NetSession *s, double now) {
  if (!s->closing && s->over_soft_since > 0 && now - s->over_soft_since > NET_SLOW_GRACE_S)
    too_slow(s, "above the soft limit for too long");
}

int net_session_send(NetSession *s, const char *text, size_t len) {
  uint32_t n = (uint32_t)len;
  if (!s->ring || s->closing) return -1;
  size_t need = s->ring_used + sizeof n + len;
  if (len > FRAME_MSG_MAX + FRAME_TAIL_MAX || need > NET_QUEUE_HARD) {
    too_slow(s, "hard limit");
    return -1;
  }
  if (need > s->ring_cap && ring_grow(s, need) != 0) {
    too_slow(s, "out of memory");
    return -1;
  }
  ring_write(s, &n, sizeof n);
  ring_write(s, text, len);
  if (s->ring_used > NET_QUEUE_SOFT && s->over_soft_since == 0) s->over_soft_since = room_mono();
  net_session_check_slow(s, room_mono());
  lws_callback_on_writable(s->wsi);
  return s->closing ? -1 : 0;
}

void net_broadcast(NetServer *n, const char *text, size_t len) {
  for (NetSession *s = n->sessions, *next; s; s = next) {
    next = s->next;
    net_session_send(s, text, len);
  }
}

void net_send_error(NetSession *s, CommandErrorCode code, const char *field, const char *message,
                    const char *id_json) {
  NetServer *n = s->srv;
  if (code > 0 && code < (int)(sizeof n->stats.room.commands_rejected / sizeof n->stats.room.commands_rejected[0]))
    n->stats.room.commands_rejected[code]++;
  int len = codec_encode_error(n->scratch, FRAME_MSG_MAX, code, field, message, id_json);
  if (len > 0) net_session_send(s, n->scratch, (size_t)len);
}

/* ---- WRITEABLE ------------------------------------------------------------------------------ */

static int write_text(NetSession *s, size_t len) {
  int w = lws_write(s->wsi, s->srv->tx + LWS_PRE, len, LWS_WRITE_TEXT);
  return w < (int)len ? -1 : 0;
}

int net_session_writeable(NetSession *s) {
  NetServer *n = s->srv;
  char *out = (char *)n->tx + LWS_PRE;
  size_t cap = NET_TX_BYTES - LWS_PRE;

  if (s->hello_pending && s->room) {
    int len = room_hello(s->room, out, cap, n->server_name, s->id);
    s->hello_pending = 0;
    if (len < 0) {
      lwsl_err("mmsim: hello does not fit %zu bytes\n", cap);
      return -1;
    }
    if (write_text(s, (size_t)len)) return -1;
    n->stats.messages_sent++;
  } else if (s->ring_used) {
    uint32_t len;
    ring_read(s, &len, sizeof len);
    ring_read(s, out, len);
    if (s->ring_used <= NET_QUEUE_SOFT) s->over_soft_since = 0;
    if (s->ring_used == 0 && s->ring_cap > NET_RING_BYTES) {
      /* drained: back to the first size (a failure keeps the large one) */
      unsigned char *small = malloc(NET_RING_BYTES);
      if (small) {
        free(s->ring);
        s->ring = small;
        s->ring_cap = NET_RING_BYTES;
      }
    }
    if (write_text(s, len)) return -1;
    n->stats.messages_sent++;
  } else if (s->closing) {
    const char *r = s->close_code == LWS_CLOSE_STATUS_MESSAGE_TOO_LARGE ? "message too large"
                    : s->close_code == LWS_CLOSE_STATUS_GOINGAWAY     ? "server shutting down"
                    : s->close_code == LWS_CLOSE_STATUS_INVALID_PAYLOAD ? "text message is not valid UTF-8"
                    : s->close_code == LWS_CLOSE_STATUS_UNEXPECTED_CONDITION ? "out of memory"
                                                                       : "client too slow";
    lws_close_reason(s->wsi, (enum lws_close_status)s->close_code, (unsigned char *)(uintptr_t)r,
                     strlen(r));
    return -1;
  } else if (s->frame_due && s->room) {
    const RoomFrame *c = room_frame(s->room, s->fields);
    s->frame_due = 0;
    s->last_seq = c->seq;
    if (c->len > 0) {
      memcpy(out, c->buf, (size_t)c->len);
      int tail = codec_encode_state_tail(out + c->len, cap - (size_t)c->len, s->skipped, NULL);
      if (tail < 0 || write_text(s, (size_t)c->len + (size_t)tail)) return -1;
      n->stats.frames_sent++;
    }
  }
  if ((s->hello_pending && s->room) || s->ring_used || s->closing || (s->frame_due && s->room))
    lws_callback_on_writable(s->wsi);
  return 0;
}
