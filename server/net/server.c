/* The lws context of mmsim serve: listening socket, the web/ mount at /, /healthz and
 * /metrics, the mmsim.v1 websocket protocol at /ws (who may open it: upgrade.c), its callbacks,
 * the rate limit and reassembly of incoming messages, and the graceful shutdown. */
#define _XOPEN_SOURCE 700   /* realpath */
#include <arpa/inet.h>
#include <errno.h>
#include <math.h>
#include <netinet/in.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include "net/net_internal.h"
#include "codec/codec.h"

NetConfig net_default_config(void) {
  NetConfig c = {.bind = "127.0.0.1", .port = 8080, .web_dir = "web", .rate_hz = 30.0,
                 .time_scale = 1.0, .server_name = "mmsim", .max_clients = 1024,
                 .command_rate = 50.0, .max_rooms = 16, .room_idle_s = 600.0, .room_grace_s = 30.0,
                 .scenario_dir = "scenarios"};
  return c;
}

/* ---- sessions ------------------------------------------------------------------------------- */

static int session_open(NetServer *n, NetSession *s, struct lws *wsi) {
  /* a small kernel send buffer: a client that reads slowly then stalls our writes after a
   * frame or two and gets the latest state (latest wins), instead of the kernel queueing
   * seconds of old frames for it (Linux autotunes this buffer up to megabytes) */
  int fd = (int)lws_get_socket_fd(wsi), sndbuf = NET_SNDBUF_BYTES;
  if (fd >= 0) setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &sndbuf, sizeof sndbuf);
  int authorized = s->authorized || n->token_len == 0;   /* the filter saw the query's token */
  char room_query[CMD_ROOM_ID_MAX];
  memcpy(room_query, s->room_query, sizeof room_query);
  memset(s, 0, sizeof *s);
  s->authorized = authorized;
  s->bucket = fmax(1.0, n->cfg.command_rate);
  s->bucket_mono = room_mono();
  s->ring = malloc(NET_RING_BYTES);
  if (!s->ring) return -1;
  s->ring_cap = NET_RING_BYTES;
  s->wsi = wsi;
  s->srv = n;
  s->id = ++n->next_id;
  s->rate_hz = n->cfg.rate_hz;
  s->fields = FRAME_F_ALL;
  s->slot = (long long)floor((room_mono() - n->mono0) * s->rate_hz);
  s->hello_pending = 1;
  s->next = n->sessions;
  if (n->sessions) n->sessions->prev = s;
  n->sessions = s;
  s->live = 1;
  n->n_sessions++;
  n->stats.clients_total++;
  net_update_tick_rate(n);
  Room *r = room_query[0] ? net_room_find(n, room_query) : n->rooms[0];
  net_session_join(n, s, r ? r : n->rooms[0]);
  return 0;
}

static void session_gone(NetServer *n, NetSession *s) {
  if (!s->live) return;
  if (s->prev) s->prev->next = s->next;
  else n->sessions = s->next;
  if (s->next) s->next->prev = s->prev;
  s->live = 0;
  n->n_sessions--;
  for (int i = 0; i < n->n_rooms; i++) room_forget(n->rooms[i], s);
  net_session_join(n, s, NULL);
  net_rooms_creator_gone(n, s->id, room_mono());
  free(s->ring);
  net_inbox_clear(&s->inbox);
  s->ring = NULL;
  net_update_tick_rate(n);
}

/* ---- receive -------------------------------------------------------------------------------- */

/* token bucket of cfg.command_rate messages per second holding as many (at least 1) */
static int rate_ok(NetServer *n, NetSession *s) {
  double r = n->cfg.command_rate, now = room_mono();
  if (!(r > 0.0)) return 1;
  /* a lock-step room is paced by its replies and bounded by its queue and the budgets */
  if (s->room && room_clock(s->room) == ROOM_LOCKSTEP) return 1;
  s->bucket = fmin(fmax(1.0, r), s->bucket + (now - s->bucket_mono) * r);
  s->bucket_mono = now;
  if (s->bucket < 1.0) return 0;
  s->bucket -= 1.0;
  return 1;
}

/* the robot folder: given, or the scenario folder's (codec_robots_dir: "a/scenarios" -> "a/robots") */
static void robot_dir_of(NetServer *n, const char *given) {
  if (given) snprintf(n->robot_dir, sizeof n->robot_dir, "%s", given);
  else codec_robots_dir(n->scenario_dir, n->robot_dir, sizeof n->robot_dir);
  n->cfg.robot_dir = n->robot_dir;
}

static void handle_message(NetServer *n, NetSession *s, const char *buf, size_t len, int binary) {
  static Command c;           /* 9 kB, off the stack; one service thread */
  CommandError e;
  /* checked against the limits of the room it goes to (force_limit is the scenario's);
   * robots by name come from the server's robot folder */
  CommandLimits lim = *room_limits(s->room ? s->room : n->rooms[0]);
  lim.robot_dir = n->robot_dir;
  int parsed = !binary && codec_parse_command(buf, len, &lim, &c, &e) == 0;
  if (!parsed && !binary && strcmp(e.field, "robot") == 0)
    fprintf(stderr, "mmsim: client %d: robot refused: %s\n", s->id, e.message);
  const char *id = !binary && c.has_id ? c.id : NULL;
  if (!rate_ok(n, s)) {
    char msg[96];
    snprintf(msg, sizeof msg, "more than %g messages per second: slow down", n->cfg.command_rate);
    net_send_error(s, CERR_RATE_LIMITED, "", msg, id);
    if (parsed) codec_command_release(&c);
    return;
  }
  if (binary) {
    net_send_error(s, CERR_BAD_JSON, "", "binary frames are not accepted: send JSON text", NULL);
    return;
  }
  if (!parsed) {
    net_send_error(s, e.code, e.field, e.message, id);
    return;
  }
  net_command(n, s, &c);
  codec_command_release(&c);
}

/* one piece of a message; lws hands a message over in pieces (frames, and buffer-sized
 * parts of a frame) */
static void receive(NetServer *n, NetSession *s, const char *in, size_t len) {
  if (s->closing) return;
  lws_validity_confirmed(s->wsi);      /* a client that talks is alive, pongs or not */
  int last = lws_is_final_fragment(s->wsi) && lws_remaining_packet_payload(s->wsi) == 0;
  NetTaken t = net_inbox_take(&s->inbox, in, len, last, lws_frame_is_binary(s->wsi), CMD_MAX_BYTES);
  if (t.what == NET_TAKE_MESSAGE) {
    handle_message(n, s, t.msg, t.len, t.binary);
    net_inbox_clear(&s->inbox);       /* fragmented messages are rare: hold no memory between them */
  } else if (t.what == NET_TAKE_CLOSE) {
    if (t.code == LWS_CLOSE_STATUS_MESSAGE_TOO_LARGE) {
      char msg[128];
      snprintf(msg, sizeof msg, "message of more than %zu bytes is larger than %d bytes", t.size, CMD_MAX_BYTES);
      net_send_error(s, CERR_TOO_LARGE, "", msg, NULL);
    }
    net_session_close(s, t.code);
  }
}

/* a close frame from the client: a bad payload gets 1002 instead of its echo */
static int peer_close(struct lws *wsi, const unsigned char *in, size_t len) {
  const char *why = "";
  int code = net_wire_close_check(in, len, &why);
  if (code == 0) return 0;
  lws_close_reason(wsi, (enum lws_close_status)code, (unsigned char *)(uintptr_t)why, strlen(why));
  return -1;
}

/* ---- callbacks ---------------------------------------------------------------------------- */

static int callback_http(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in,
                         size_t len) {
  NetServer *n = lws_context_user(lws_get_context(wsi));
  NetHttp *h = user;
  switch (reason) {
    case LWS_CALLBACK_FILTER_NETWORK_CONNECTION:
      return n && n->draining;     /* shutting down: no new connections */
    case LWS_CALLBACK_HTTP_CONFIRM_UPGRADE:
      return net_upgrade_confirm(n, wsi, in ? (const char *)in : "");
    case LWS_CALLBACK_FILTER_HTTP_CONNECTION:
      if (net_request_too_long(wsi)) return net_refuse_too_long(wsi, net_request_too_long(wsi));
      /* a control byte in the path (raw or %-encoded) would cut it short or worse: refuse
       * rather than serve the cut */
      if (net_wire_route("GET", in, len) == NET_ROUTE_BAD_PATH || net_path_cut(wsi, in, len)) {
        lws_return_http_status(wsi, HTTP_STATUS_BAD_REQUEST, "bad path");
        return 1;
      }
      break;
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION:
      return 1;    /* a websocket upgrade that did not ask for mmsim.v1 lands here */
    case LWS_CALLBACK_HTTP:
      if (h) return net_http_request(n, wsi, h);
      break;
    default:
      break;
  }
  return lws_callback_http_dummy(wsi, reason, user, in, len);
}

static int callback_ws(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in,
                       size_t len) {
  NetSession *s = user;
  NetServer *n = lws_context_user(lws_get_context(wsi));
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION:
      return net_upgrade_filter(n, s, wsi);
    case LWS_CALLBACK_ESTABLISHED:
      return session_open(n, s, wsi);
    case LWS_CALLBACK_CLOSED:
      session_gone(n, s);
      return 0;
    case LWS_CALLBACK_RECEIVE:
      if (s->live) receive(n, s, in, len);
      return 0;
    case LWS_CALLBACK_WS_PEER_INITIATED_CLOSE:
      return peer_close(wsi, in, len);
    case LWS_CALLBACK_SERVER_WRITEABLE:
      return s->live ? net_session_writeable(s) : -1;
    default:
      return 0;
  }
}

/* 127.0.0.0/8, ::1, localhost, lo */
static int is_loopback(const char *addr) {
  struct in_addr a4;
  struct in6_addr a6;
  if (strcmp(addr, "localhost") == 0 || strcmp(addr, "lo") == 0) return 1;
  if (inet_pton(AF_INET, addr, &a4) == 1) return (ntohl(a4.s_addr) >> 24) == 127;
  if (inet_pton(AF_INET6, addr, &a6) == 1) return IN6_IS_ADDR_LOOPBACK(&a6);
  return 0;
}

/* "a,b,c" into n->origins; 0 ok */
static int parse_origins(NetServer *n, const char *list, char *err, size_t errlen) {
  if (!list) return 0;
  if (strlen(list) >= sizeof n->origin_buf) {
    snprintf(err, errlen, "--allow-origin: longer than %zu bytes", sizeof n->origin_buf - 1);
    return -1;
  }
  snprintf(n->origin_buf, sizeof n->origin_buf, "%s", list);
  for (char *p = n->origin_buf, *next; p; p = next) {
    next = strchr(p, ',');
    if (next) *next++ = '\0';
    while (*p == ' ') p++;
    size_t k = strlen(p);
    while (k > 0 && p[k - 1] == ' ') p[--k] = '\0';
    if (!*p) {
      snprintf(err, errlen, "--allow-origin: an empty origin in '%s'", list);
      return -1;
    }
    if (n->n_origins == NET_ORIGINS) {
      snprintf(err, errlen, "--allow-origin: at most %d origins", NET_ORIGINS);
      return -1;
    }
    n->origins[n->n_origins++] = p;
  }
  return 0;
}

/* ---- the server ----------------------------------------------------------------------------- */

/* what lws logs while the context is created: held back, so that our own message about a
 * port in use comes first (one service thread, one context at a time) */
static char lws_held[512];
static size_t lws_held_len;

static void hold_lws_log(int level, const char *line) {
  (void)level;
  size_t n = strcspn(line, "\n");
  if (lws_held_len && lws_held_len + 2 < sizeof lws_held) {
    memcpy(lws_held + lws_held_len, "; ", 2);
    lws_held_len += 2;
  }
  if (n > sizeof lws_held - 1 - lws_held_len) n = sizeof lws_held - 1 - lws_held_len;
  memcpy(lws_held + lws_held_len, line, n);
  lws_held_len += n;
  lws_held[lws_held_len] = '\0';
}

NetServer *net_create(const NetConfig *cfg, const SimDef *def, char *err, size_t errlen) {
  struct stat st;
  if (!cfg->web_dir || stat(cfg->web_dir, &st) != 0 || !S_ISDIR(st.st_mode)) {
    snprintf(err, errlen, "--web: '%s' is not a directory", cfg->web_dir ? cfg->web_dir : "");
    return NULL;
  }
  if (!(cfg->rate_hz >= 1.0 && cfg->rate_hz <= 120.0)) {
    snprintf(err, errlen, "--rate: must be in [1, 120] Hz (got %s)", sim_num(cfg->rate_hz).s);
    return NULL;
  }
  if (!(cfg->time_scale >= 0.0 && cfg->time_scale <= 100.0)) {
    snprintf(err, errlen, "--time-scale: must be in [0, 100] (got %s)", sim_num(cfg->time_scale).s);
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
  size_t token_len = cfg->token ? strlen(cfg->token) : 0;
  if (token_len > CMD_TOKEN_MAX) {
    snprintf(err, errlen, "--token: at most %d bytes (got %zu)", CMD_TOKEN_MAX, token_len);
    return NULL;
  }
  if (!is_loopback(cfg->bind) && token_len == 0 && !cfg->insecure) {
    snprintf(err, errlen, "--bind: %s is not a loopback address: anyone who can reach it could "
             "change the simulation. Give --token TOKEN (or MMSIM_TOKEN), or --insecure to "
             "serve it without one", cfg->bind);
    return NULL;
  }
  if (cfg->max_clients < 1 || cfg->max_clients > 100000) {
    snprintf(err, errlen, "--max-clients: must be in 1..100000 (got %d)", cfg->max_clients);
    return NULL;
  }
  if (cfg->max_rooms < 0 || cfg->max_rooms > NET_ROOMS_MAX - 1) {
    snprintf(err, errlen, "--max-rooms: must be in 0..%d (got %d)", NET_ROOMS_MAX - 1, cfg->max_rooms);
    return NULL;
  }
  if (!(cfg->room_idle_s > 0.0 && cfg->room_idle_s <= 1e9)) {
    snprintf(err, errlen, "--room-idle: must be > 0 s (got %s)", sim_num(cfg->room_idle_s).s);
    return NULL;
  }
  if (!(cfg->room_grace_s > 0.0 && cfg->room_grace_s <= 1e9)) {
    snprintf(err, errlen, "--room-grace: must be > 0 s (got %s)", sim_num(cfg->room_grace_s).s);
    return NULL;
  }
  if (!cfg->scenario_dir || strlen(cfg->scenario_dir) >= PATH_MAX - CMD_FILE_MAX - 8) {
    snprintf(err, errlen, "--scenario-dir: missing or too long");
    return NULL;
  }
  if (cfg->robot_dir && strlen(cfg->robot_dir) >= PATH_MAX - CMD_FILE_MAX - 8) {
    snprintf(err, errlen, "--robot-dir: too long");
    return NULL;
  }
  if (!(cfg->command_rate >= 0.0 && cfg->command_rate <= 1e6)) {
    snprintf(err, errlen, "--rate-limit: must be in [0, 1e6] messages per second (got %s)", sim_num(cfg->command_rate).s);
    return NULL;
  }

  NetServer *n = calloc(1, sizeof *n);
  if (!n) { snprintf(err, errlen, "out of memory"); return NULL; }
  n->cfg = *cfg;
  snprintf(n->scenario_dir, sizeof n->scenario_dir, "%s", cfg->scenario_dir);
  n->cfg.scenario_dir = n->scenario_dir;
  robot_dir_of(n, cfg->robot_dir);
  net_host_init(n);
  snprintf(n->bind, sizeof n->bind, "%s", cfg->bind);
  snprintf(n->server_name, sizeof n->server_name, "%s", cfg->server_name ? cfg->server_name : "mmsim");
  if (!realpath(cfg->web_dir, n->web_dir)) {
    snprintf(err, errlen, "--web: '%s': %s", cfg->web_dir, strerror(errno));
    goto fail;
  }
  n->cfg.bind = n->bind;
  n->cfg.web_dir = n->web_dir;
  n->cfg.server_name = n->server_name;
  if (token_len) memcpy(n->token, cfg->token, token_len + 1);
  n->token_len = token_len;
  n->cfg.token = NULL;
  if (parse_origins(n, cfg->allow_origin, err, errlen) != 0) goto fail;
  n->cfg.allow_origin = NULL;
  n->tx = malloc(NET_TX_BYTES);
  n->scratch = malloc(FRAME_MSG_MAX);
  if (!n->tx || !n->scratch) { snprintf(err, errlen, "out of memory"); goto fail; }

  n->protocols[0] = (struct lws_protocols){"http", callback_http, sizeof(NetHttp), 0, 0, NULL, 0};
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
  /* /healthz and /metrics: answered by the http protocol's callback (http.c) */
  n->mount_health.mountpoint = "/healthz";
  n->mount_metrics.mountpoint = "/metrics";
  n->mount_rooms.mountpoint = "/rooms";
  n->mount_health.mount_next = &n->mount_metrics;
  n->mount_metrics.mount_next = &n->mount_rooms;
  n->mount_rooms.mount_next = &n->mount;
  struct lws_http_mount *cb[3] = {&n->mount_health, &n->mount_metrics, &n->mount_rooms};
  for (int i = 0; i < 3; i++) {
    cb[i]->mountpoint_len = (unsigned char)strlen(cb[i]->mountpoint);
    cb[i]->origin = "http";
    cb[i]->origin_protocol = LWSMPRO_CALLBACK;
  }
  n->retry.secs_since_valid_ping = NET_PING_S;
  n->retry.secs_since_valid_hangup = NET_HANGUP_S;

  struct lws_context_creation_info info;
  memset(&info, 0, sizeof info);
  info.port = cfg->port;
  info.iface = strcmp(n->bind, "localhost") == 0 ? "127.0.0.1" : n->bind;   /* lws takes no names */
  info.protocols = n->protocols;
  info.mounts = &n->mount_health;
  info.extensions = NULL;                      /* no permessage-deflate */
  info.retry_and_idle_policy = &n->retry;      /* pings after 10 s idle, hangs up after 20 s */
  info.user = n;
  info.server_string = "mmsim";
  info.options = LWS_SERVER_OPTION_FAIL_UPON_UNABLE_TO_BIND;
  info.max_http_header_data = NET_HEADER_LWS;     /* longer requests are dropped unanswered */
  if (!strchr(n->bind, ':')) info.options |= LWS_SERVER_OPTION_DISABLE_IPV6;
  lws_held_len = 0;
  lws_held[0] = '\0';
  lws_set_log_level(LLL_ERR | LLL_WARN, hold_lws_log);
  n->ctx = lws_create_context(&info);
  lws_set_log_level(LLL_ERR | LLL_WARN, lwsl_emit_stderr);
  if (!n->ctx) {
    snprintf(err, errlen, "--bind/--port: cannot listen on %s:%d (address in use or not local?)%s%s",
             n->bind, cfg->port, lws_held_len ? "\n  libwebsockets: " : "", lws_held);
    goto fail;
  }
  if (lws_held_len) fprintf(stderr, "libwebsockets: %s\n", lws_held);
  n->vh = lws_get_vhost_by_name(n->ctx, "default");
  n->port = n->vh ? lws_get_vhost_listen_port(n->vh) : cfg->port;
  if (net_rooms_start(n, def, err, errlen) != 0) goto fail;
  n->cfg.record_path = NULL;     /* borrowed only until here */
  net_tick_start(n);
  return n;
fail:
  net_destroy(n);
  return NULL;
}

int net_port(const NetServer *n) { return n->port; }
int net_clients(const NetServer *n) { return n->n_sessions; }
const NetStats *net_stats(const NetServer *n) { return &n->stats; }

static void drain_timeout(lws_sorted_usec_list_t *sul) {
  NetServer *n = lws_container_of(sul, NetServer, sul_drain);
  n->drain_timeout = 1;
  lws_cancel_service(n->ctx);     /* else lws_service goes on waiting for a socket event */
}

int net_run(NetServer *n) {
  int rc = 0;
  while (!n->stop)
    if (lws_service(n->ctx, 0) < 0) {
      rc = -1;
      break;
    }
  /* shut down: no new connections, every client gets what was queued for it and a close
   * with 1001, the recording its end line */
  n->draining = 1;
  lws_sul_cancel(&n->sul);
  net_rooms_destroy(n);          /* each ends its recording */
  for (NetSession *s = n->sessions; s; s = s->next) net_session_close(s, LWS_CLOSE_STATUS_GOINGAWAY);
  lws_sul_schedule(n->ctx, 0, &n->sul_drain, drain_timeout, (lws_usec_t)(NET_DRAIN_S * 1e6));
  while (rc == 0 && n->n_sessions > 0 && !n->drain_timeout)
    if (lws_service(n->ctx, 0) < 0) rc = -1;
  lws_sul_cancel(&n->sul_drain);
  /* clients that did not take their close in time (not reading) are cut off now: otherwise
   * the context's destruction would wait for their next timer */
  for (NetSession *s = n->sessions, *next; s; s = next) {
    next = s->next;
    lws_set_timeout(s->wsi, PENDING_TIMEOUT_USER_OK, LWS_TO_KILL_SYNC);
  }
  return rc;
}

void net_stop(NetServer *n) {
  n->stop = 1;
  if (n->ctx) lws_cancel_service(n->ctx);
}

void net_destroy(NetServer *n) {
  if (!n) return;
  if (n->ctx) {
    lws_sul_cancel(&n->sul);
    lws_sul_cancel(&n->sul_drain);
    lws_context_destroy(n->ctx);   /* closes every client: CLOSED frees their buffers */
  }
  net_rooms_destroy(n);
  free(n->scratch);
  free(n->tx);
  free(n);
}
