/* The lws context of mmsim serve: listening socket, the web/ mount at /, the mmsim.v1
 * websocket protocol at /ws, its callbacks and the reassembly of incoming messages. */
#define _XOPEN_SOURCE 700   /* realpath */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include "net/net_internal.h"

NetConfig net_default_config(void) {
  NetConfig c = {"127.0.0.1", 8080, "web", 30.0, 1.0, "mmsim"};
  return c;
}

/* ---- sessions ------------------------------------------------------------------------------- */

static int session_open(NetServer *n, NetSession *s, struct lws *wsi) {
  /* a small kernel send buffer: a client that reads slowly then stalls our writes after a
   * frame or two and gets the latest state (latest wins), instead of the kernel queueing
   * seconds of old frames for it (Linux autotunes this buffer up to megabytes) */
  int fd = (int)lws_get_socket_fd(wsi), sndbuf = NET_SNDBUF_BYTES;
  if (fd >= 0) setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
  memset(s, 0, sizeof *s);
  s->ring = malloc(NET_RING_BYTES);
  if (!s->ring) return -1;
  s->wsi = wsi;
  s->srv = n;
  s->id = ++n->next_id;
  s->rate_hz = n->cfg.rate_hz;
  s->fields = FRAME_F_ALL;
  s->slot = (long long)floor((net_mono() - n->mono0) * s->rate_hz);
  s->hello_pending = 1;
  s->next = n->sessions;
  if (n->sessions) n->sessions->prev = s;
  n->sessions = s;
  s->live = 1;
  n->n_sessions++;
  n->stats.clients_total++;
  net_update_tick_rate(n);
  lws_callback_on_writable(wsi);
  return 0;
}

static void session_gone(NetServer *n, NetSession *s) {
  if (!s->live) return;
  if (s->prev) s->prev->next = s->next;
  else n->sessions = s->next;
  if (s->next) s->next->prev = s->prev;
  s->live = 0;
  n->n_sessions--;
  net_queue_forget(n, s);
  free(s->ring);
  free(s->rx);
  s->ring = NULL;
  s->rx = NULL;
  net_update_tick_rate(n);
}

/* ---- receive -------------------------------------------------------------------------------- */

static void handle_message(NetServer *n, NetSession *s, const char *buf, size_t len, int binary) {
  static Command c;           /* 9 kB, off the stack; one service thread */
  CommandError e;
  if (binary) {
    net_send_error(s, CERR_BAD_JSON, "", "binary frames are not accepted: send JSON text", NULL);
    return;
  }
  if (codec_parse_command(buf, len, &n->lim, &c, &e) != 0) {
    net_send_error(s, e.code, e.field, e.message, c.has_id ? c.id : NULL);
    return;
  }
  net_command(n, s, &c);
}

static void too_large(NetSession *s, size_t len) {
  char msg[128];
  snprintf(msg, sizeof msg, "message of more than %zu bytes is larger than %d bytes", len, CMD_MAX_BYTES);
  net_send_error(s, CERR_TOO_LARGE, "", msg, NULL);
  net_session_close(s, LWS_CLOSE_STATUS_MESSAGE_TOO_LARGE);
  free(s->rx);
  s->rx = NULL;
  s->rx_len = s->rx_cap = 0;
}

/* one piece of a message; lws hands a message over in pieces (frames, and buffer-sized
 * parts of a frame) */
static void receive(NetServer *n, NetSession *s, const char *in, size_t len) {
  if (s->closing) return;
  int complete = lws_is_final_fragment(s->wsi) && lws_remaining_packet_payload(s->wsi) == 0;
  int binary = lws_frame_is_binary(s->wsi);
  if (complete && s->rx_len == 0) {
    if (len > CMD_MAX_BYTES) too_large(s, len);
    else handle_message(n, s, in, len, binary);
    return;
  }
  if (s->rx_len + len > CMD_MAX_BYTES) {
    too_large(s, s->rx_len + len);
    return;
  }
  if (s->rx_len + len > s->rx_cap) {
    size_t cap = s->rx_cap ? s->rx_cap : 4096;
    while (cap < s->rx_len + len) cap *= 2;
    if (cap > CMD_MAX_BYTES) cap = CMD_MAX_BYTES;
    char *p = realloc(s->rx, cap);
    if (!p) {
      net_send_error(s, CERR_INTERNAL, "", "out of memory", NULL);
      net_session_close(s, LWS_CLOSE_STATUS_UNEXPECTED_CONDITION);
      return;
    }
    s->rx = p;
    s->rx_cap = cap;
  }
  memcpy(s->rx + s->rx_len, in, len);
  s->rx_len += len;
  if (complete) {
    handle_message(n, s, s->rx, s->rx_len, binary);
    free(s->rx);     /* fragmented messages are rare: hold no memory between them */
    s->rx = NULL;
    s->rx_len = s->rx_cap = 0;
  }
}

/* ---- callbacks ---------------------------------------------------------------------------- */

static int callback_http(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in,
                         size_t len) {
  /* a websocket upgrade that did not ask for mmsim.v1 lands on this first protocol */
  if (reason == LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION) return 1;
  return lws_callback_http_dummy(wsi, reason, user, in, len);
}

static int callback_ws(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in,
                       size_t len) {
  NetSession *s = user;
  NetServer *n = lws_context_user(lws_get_context(wsi));
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION: {
      char uri[32];
      if (lws_hdr_copy(wsi, uri, sizeof uri, WSI_TOKEN_GET_URI) <= 0 || strcmp(uri, "/ws") != 0)
        return 1;
      return 0;
    }
    case LWS_CALLBACK_ESTABLISHED:
      return session_open(n, s, wsi);
    case LWS_CALLBACK_CLOSED:
      session_gone(n, s);
      return 0;
    case LWS_CALLBACK_RECEIVE:
      if (s->live) receive(n, s, in, len);
      return 0;
    case LWS_CALLBACK_SERVER_WRITEABLE:
      return s->live ? net_session_writeable(s) : -1;
    default:
      return 0;
  }
}

/* ---- the server ----------------------------------------------------------------------------- */

NetServer *net_create(const NetConfig *cfg, Sim *sim, char *err, size_t errlen) {
  struct stat st;
  if (!cfg->web_dir || stat(cfg->web_dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(err, errlen, "--web: '%s' is not a directory", cfg->web_dir ? cfg->web_dir : "");
    return NULL;
  }
  if (!(cfg->rate_hz >= 1.0 && cfg->rate_hz <= 120.0)) {
    snprintf(err, errlen, "--rate: must be in [1, 120] Hz (got %g)", cfg->rate_hz);
    return NULL;
  }
  if (!(cfg->time_scale >= 0.0 && cfg->time_scale <= 100.0)) {
    snprintf(err, errlen, "--time-scale: must be in [0, 100] (got %g)", cfg->time_scale);
    return NULL;
  }
  if (cfg->port < 0 || cfg->port > 65535) {
    snprintf(err, errlen, "--port: must be in 0..65535 (got %d)", cfg->port);
    return NULL;
  }
  if (!cfg->bind || strlen(cfg->bind) >= sizeof ((NetServer *)0)->bind) {
    snprintf(err, errlen, "--bind: missing or too long");
    return NULL;
  }

  NetServer *n = calloc(1, sizeof *n);
  if (!n) { snprintf(err, errlen, "out of memory"); return NULL; }
  n->cfg = *cfg;
  n->sim = sim;
  n->lim = codec_command_limits(sim_def(sim)->force_limit);
  n->time_scale = cfg->time_scale;
  snprintf(n->bind, sizeof n->bind, "%s", cfg->bind);
  snprintf(n->server_name, sizeof n->server_name, "%s", cfg->server_name ? cfg->server_name : "mmsim");
  if (!realpath(cfg->web_dir, n->web_dir)) {
    snprintf(err, errlen, "--web: '%s': %s", cfg->web_dir, strerror(errno));
    goto fail;
  }
  n->cfg.bind = n->bind;
  n->cfg.web_dir = n->web_dir;
  n->cfg.server_name = n->server_name;
  n->queue = calloc(NET_QUEUE, sizeof *n->queue);
  n->tx = malloc(NET_TX_BYTES);
  n->scratch = malloc(FRAME_MSG_MAX);
  if (!n->queue || !n->tx || !n->scratch) { snprintf(err, errlen, "out of memory"); goto fail; }

  n->protocols[0] = (struct lws_protocols){"http", callback_http, 0, 0, 0, NULL, 0};
  n->protocols[1] = (struct lws_protocols){CMD_PROTOCOL, callback_ws, sizeof(NetSession), 4096, 0, NULL, 0};
  n->protocols[2] = (struct lws_protocols){NULL, NULL, 0, 0, 0, NULL, 0};
  /* lws refuses paths with ".." and serves nothing outside origin */
  n->mount.mountpoint = "/";
  n->mount.mountpoint_len = 1;
  n->mount.origin = n->web_dir;
  n->mount.def = "index.html";
  n->mount.origin_protocol = LWSMPRO_FILE;
  static const char *const mime[4][2] = {
    {".mjs", "text/javascript"}, {".map", "application/json"}, {".wasm", "application/wasm"},
    {".csv", "text/csv"}};
  for (int i = 0; i < 4; i++)
    n->mime[i] = (struct lws_protocol_vhost_options){i < 3 ? &n->mime[i + 1] : NULL, NULL,
                                                     mime[i][0], mime[i][1]};
  n->mount.extra_mimetypes = &n->mime[0];
  n->retry.secs_since_valid_ping = NET_PING_S;
  n->retry.secs_since_valid_hangup = NET_HANGUP_S;

  struct lws_context_creation_info info;
  memset(&info, 0, sizeof info);
  info.port = cfg->port;
  info.iface = n->bind;
  info.protocols = n->protocols;
  info.mounts = &n->mount;
  info.extensions = NULL;                      /* no permessage-deflate */
  info.retry_and_idle_policy = &n->retry;      /* pings after 10 s idle, hangs up after 20 s */
  info.user = n;
  info.server_string = "mmsim";
  info.options = LWS_SERVER_OPTION_FAIL_UPON_UNABLE_TO_BIND;
  if (!strchr(n->bind, ':')) info.options |= LWS_SERVER_OPTION_DISABLE_IPV6;
  lws_set_log_level(LLL_ERR | LLL_WARN, NULL);
  n->ctx = lws_create_context(&info);
  if (!n->ctx) {
    snprintf(err, errlen, "--bind/--port: cannot listen on %s:%d (address in use or not local?)",
             n->bind, cfg->port);
    goto fail;
  }
  n->vh = lws_get_vhost_by_name(n->ctx, "default");
  n->port = n->vh ? lws_get_vhost_listen_port(n->vh) : cfg->port;
  net_tick_start(n);
  return n;
fail:
  net_destroy(n);
  return NULL;
}

int net_port(const NetServer *n) { return n->port; }
int net_clients(const NetServer *n) { return n->n_sessions; }
const NetStats *net_stats(const NetServer *n) { return &n->stats; }

int net_run(NetServer *n) {
  while (!n->stop)
    if (lws_service(n->ctx, 0) < 0) return -1;
  return 0;
}

void net_stop(NetServer *n) {
  n->stop = 1;
  if (n->ctx) lws_cancel_service(n->ctx);
}

void net_destroy(NetServer *n) {
  if (!n) return;
  if (n->ctx) {
    lws_sul_cancel(&n->sul);
    lws_context_destroy(n->ctx);   /* closes every client: CLOSED frees their buffers */
  }
  free(n->scratch);
  free(n->tx);
  free(n->queue);
  free(n);
}
