/* Private to server/net: the server and session structures shared by server.c (lws context,
 * callbacks, receive, access), session.c (per-client output), tick.c (the heartbeat, the
 * commands, the rooms' host callbacks), rooms.c (create, join, leave, list, close, idle) and
 * http.c (/healthz, /metrics, /rooms). */
#ifndef MMSIM_NET_INTERNAL_H
#define MMSIM_NET_INTERNAL_H

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <libwebsockets.h>
#include "net/net.h"
#include "net/wire.h"
#include "codec/command.h"
#include "room/apply.h"
#include "codec/frame.h"

#define NET_RING_BYTES (32 * 1024)   /* per-client queue of replies and events, to start with */
/* A client's queue grows as its socket refuses bytes (Redis' client output buffer limits): a
 * client whose queue stays above the soft limit for NET_SLOW_GRACE_S, or passes the hard limit,
 * is closed as too slow. 64 lock-step replies (an ack and a state each) fit under the hard
 * limit at their largest. */
#define NET_QUEUE_SOFT (64 * 1024)
#define NET_QUEUE_HARD (2 * 1024 * 1024)
#define NET_SLOW_GRACE_S 5.0
#define NET_ROOMS_MAX 65             /* main + --max-rooms (at most 64) */
#define NET_TX_BYTES (LWS_PRE + FRAME_MSG_MAX + FRAME_TAIL_MAX)
#define NET_SNDBUF_BYTES 8192        /* SO_SNDBUF of a client socket (Linux doubles it) */
#define NET_PING_S 10                /* idle seconds before lws pings a client */
#define NET_HANGUP_S 20              /* idle seconds before it hangs up */
#define NET_DRAIN_S 2.0              /* shutdown: wait this long for the clients' closes */
#define NET_HTTP_BODY 16384          /* a /healthz or /metrics reply */
#define NET_HEADER_BYTES 8192        /* HTTP request headers, the request line included: 431 */
#define NET_URI_MAX 8192             /* the request target, path and query: 414 beyond */
#define NET_HEADER_LWS 16384         /* what lws keeps of a request (an lws header table per pending
                                        connection: 2x the 8 kB of the limits); more is closed unanswered */
#define NET_ORIGINS 16               /* --allow-origin entries */
#define NET_BUDGET 0.6               /* share of a tick period the rooms may use together */
#define NET_RX_BUDGET 0.3            /* share of a tick period for lock-step commands on arrival */
#define NET_MIN_SLICE_S 0.002        /* wall s every room gets per tick, however busy the rest */

typedef struct NetSession NetSession;

/* One websocket client; lives in the lws per-session data. */
struct NetSession {
  struct lws *wsi;
  NetServer *srv;
  NetSession *prev, *next;          /* srv->sessions */
  int id;                           /* client_id, >= 1 */
  int live;                         /* linked into srv->sessions */
  Room *room;                       /* the room it watches and commands */
  uint64_t last_seq;                /* room seq of the last state frame sent */
  char room_query[CMD_ROOM_ID_MAX]; /* /ws?room=ID, read at the upgrade */
  int authorized;                   /* presented the token (or there is none) */
  double bucket, bucket_mono;       /* rate limit: messages left, when last refilled */

  double rate_hz;                   /* frames per wall second */
  unsigned fields;                  /* FRAME_F_* */
  long long slot;                   /* last rate grid slot that made a frame due */
  int frame_due;                    /* a state frame waits for WRITEABLE */
  int state_pending;                /* a lock-step state reply is queued in the ring */
  uint64_t skipped;                 /* due frames replaced by a newer one before sent */

  int hello_pending;
  unsigned char *ring;              /* ring_cap bytes: [u32 len][bytes]... */
  size_t ring_head, ring_used, ring_cap;
  double over_soft_since;           /* room_mono() when the queue passed NET_QUEUE_SOFT; 0 below */
  int closing;                      /* send what is queued, then close with close_code */
  int close_code;

  NetInbox inbox;                   /* reassembly of a fragmented message */
};

/* An HTTP request on the callback mounts (/healthz, /metrics, /rooms): its reply. */
typedef struct NetHttp {
  unsigned char buf[LWS_PRE + NET_HTTP_BODY];   /* the body at buf + LWS_PRE */
} NetHttp;

struct NetServer {
  NetConfig cfg;
  char web_dir[PATH_MAX];
  char bind[64];
  char server_name[64];
  struct lws_context *ctx;
  struct lws_vhost *vh;
  int port;
  struct lws_protocols protocols[3];
  struct lws_http_mount mount, mount_health, mount_metrics, mount_rooms;
  struct lws_protocol_vhost_options mime[4];   /* types lws does not know by itself */
  lws_retry_bo_t retry;
  lws_sorted_usec_list_t sul;       /* the heartbeat */
  volatile sig_atomic_t stop;
  int draining;                     /* shutting down: no new connections */
  int drain_timeout;                /* the drain's deadline passed */
  lws_sorted_usec_list_t sul_drain;

  /* access */
  char token[CMD_TOKEN_MAX + 1];    /* "" = none */
  size_t token_len;
  char origin_buf[1024];
  const char *origins[NET_ORIGINS];
  int n_origins;                    /* 0 = any origin */

  /* rooms: rooms[0] is main; the others in creation order */
  Room *rooms[NET_ROOMS_MAX];
  int creator[NET_ROOMS_MAX];       /* client id that created rooms[i] (0 for main) */
  double creator_gone[NET_ROOMS_MAX];   /* room_mono() when that client left; 0 while connected */
  int n_rooms, next_room;
  int rr;                           /* the room the next tick starts with (fairness) */
  RoomHost host;
  char scenario_dir[PATH_MAX];
  char robot_dir[PATH_MAX];
  char record_dir[PATH_MAX];        /* "" = --record names main's file, or no recording */
  double mono0;                     /* s, epoch of the rate grids */
  double tick_hz;                   /* max(cfg.rate_hz, clients' rates) */
  double rx_spent;                  /* s of lock-step work on arrival since the last tick */

  NetSession *sessions;
  int n_sessions, next_id;

  unsigned char *tx;                /* NET_TX_BYTES, shared by every WRITEABLE */
  char *scratch;                    /* FRAME_MSG_MAX, for building messages */
  NetStats stats;
};

/* session.c: queue a message for one client or all; returns 0, or -1 if it did not fit
 * (the client is then closed as too slow: NET_QUEUE_HARD, or above NET_QUEUE_SOFT for
 * NET_SLOW_GRACE_S). Text is copied. */
int net_session_send(NetSession *s, const char *text, size_t len);
/* close s as too slow if its queue has been above NET_QUEUE_SOFT for NET_SLOW_GRACE_S (the tick
 * looks at every client, so one that is sent nothing more is judged too) */
void net_session_check_slow(NetSession *s, double now);
void net_broadcast(NetServer *n, const char *text, size_t len);
/* queue an error reply */
void net_send_error(NetSession *s, CommandErrorCode code, const char *field, const char *message,
                    const char *id_json);
/* write one pending message in LWS_CALLBACK_SERVER_WRITEABLE; returns -1 to close */
int net_session_writeable(NetSession *s);
void net_session_close(NetSession *s, int code);

/* tick.c */
void net_tick_start(NetServer *n);
/* a parsed command from s: handled now (client-local and room requests) or given to its room */
void net_command(NetServer *n, NetSession *s, const Command *c);
/* the server's token equals given (constant time in the token's length) */
int net_token_ok(const NetServer *n, const char *given);
/* recompute the heartbeat rate after a client came, went or subscribed */
void net_update_tick_rate(NetServer *n);
/* the rooms' callbacks into the server (RoomHost) */
void net_host_init(NetServer *n);

/* rooms.c */
/* main on def; -1 with err */
int net_rooms_start(NetServer *n, const SimDef *def, char *err, size_t errlen);
Room *net_room_find(const NetServer *n, const char *id);
/* s into room (NULL: out of any); counts and hello */
void net_session_join(NetServer *n, NetSession *s, Room *room);
/* create_room, join_room, leave_room, list_rooms, close_room from s */
void net_room_request(NetServer *n, NetSession *s, const Command *c);
/* close created rooms idle longer than --room-idle, or without clients for --room-grace
 * after their creator left */
void net_rooms_idle(NetServer *n, double now);
/* client id has gone: the rooms it created start their grace */
void net_rooms_creator_gone(NetServer *n, int id, double now);
/* {"rooms":[...]} into buf; length or -1 */
int net_rooms_json(NetServer *n, char *buf, size_t cap);
void net_rooms_destroy(NetServer *n);
/* the clients in room r */
int net_room_clients(const NetServer *n, const Room *r);

/* upgrade.c: 414 or 431 for a request too long, else 0; answer it with that status (returns 1);
 * 1 if lws cut the decoded path short (a control byte in it); LWS_CALLBACK_HTTP_CONFIRM_UPGRADE
 * (0 lets it on, else an lws return value after a refusal); LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION
 * of a mmsim.v1 client (0 on, 1 refused; sets s->authorized and s->room_query) */
unsigned net_request_too_long(struct lws *wsi);
int net_refuse_too_long(struct lws *wsi, unsigned status);
int net_path_cut(struct lws *wsi, const char *uri, size_t len);
int net_upgrade_confirm(NetServer *n, struct lws *wsi, const char *upgrade);
int net_upgrade_filter(NetServer *n, NetSession *s, struct lws *wsi);

/* http.c: LWS_CALLBACK_HTTP of the callback mounts, answered at once; an lws return value */
int net_http_request(NetServer *n, struct lws *wsi, NetHttp *h);

#endif
