/* Private to server/net: the server and session structures shared by server.c (lws context,
 * callbacks, receive, access), session.c (per-client output), tick.c (the heartbeat and the
 * commands), http.c (/healthz, /metrics) and record.c (the session recording). */
#ifndef MMSIM_NET_INTERNAL_H
#define MMSIM_NET_INTERNAL_H

#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <libwebsockets.h>
#include "net/net.h"
#include "codec/command.h"
#include "codec/command_apply.h"
#include "codec/frame.h"

#define NET_RING_BYTES (32 * 1024)   /* per-client queue of replies and events */
#define NET_QUEUE 64                 /* commands waiting for the next tick */
#define NET_CACHE 8                  /* encoded state frames kept, one per field set */
#define NET_TX_BYTES (LWS_PRE + FRAME_MSG_MAX + FRAME_TAIL_MAX)
#define NET_SNDBUF_BYTES 8192        /* SO_SNDBUF of a client socket (Linux doubles it) */
#define NET_PING_S 10                /* idle seconds before lws pings a client */
#define NET_HANGUP_S 20              /* idle seconds before it hangs up */
#define NET_DRAIN_S 2.0              /* shutdown: wait this long for the clients' closes */
#define NET_HTTP_BODY 8192           /* a /healthz or /metrics reply */
#define NET_HEADER_BYTES 8192        /* HTTP request headers, the request line included */
#define NET_ORIGINS 16               /* --allow-origin entries */

typedef struct NetSession NetSession;

enum { NET_PAUSE_COMMAND = 0, NET_PAUSE_FAILURE = 1, NET_PAUSE_END = 2 };

/* One websocket client; lives in the lws per-session data. */
struct NetSession {
  struct lws *wsi;
  NetServer *srv;
  NetSession *prev, *next;          /* srv->sessions */
  int id;                           /* client_id, >= 1 */
  int live;                         /* linked into srv->sessions */
  int authorized;                   /* presented the token (or there is none) */
  double bucket, bucket_mono;       /* rate limit: messages left, when last refilled */

  double rate_hz;                   /* frames per wall second */
  unsigned fields;                  /* FRAME_F_* */
  long long slot;                   /* last rate grid slot that made a frame due */
  int frame_due;                    /* a state frame waits for WRITEABLE */
  uint64_t skipped;                 /* due frames replaced by a newer one before sent */

  int hello_pending;
  unsigned char *ring;              /* NET_RING_BYTES: [u32 len][bytes]... */
  size_t ring_head, ring_used;
  int closing;                      /* send what is queued, then close with close_code */
  int close_code;

  char *rx;                         /* reassembly of a fragmented message (heap) */
  size_t rx_len, rx_cap;
  int rx_discard;                   /* oversize: drop the rest of this message */
};

/* An HTTP request on the callback mounts (/healthz, /metrics): its reply. */
typedef struct NetHttp {
  int len, status;                  /* status 0: not one of ours */
  const char *type;                 /* content type */
  unsigned char buf[LWS_PRE + NET_HTTP_BODY];   /* the body at buf + LWS_PRE */
} NetHttp;

/* A command waiting for the next tick. */
typedef struct NetQueued {
  Command cmd;
  NetSession *from;                 /* NULL once that client has gone */
  int from_id;
} NetQueued;

/* The state frame encoded once per field set and tick. */
typedef struct NetFrameCache {
  unsigned fields;
  uint64_t seq;                     /* 0 = empty */
  int len;
  char buf[FRAME_STATE_MAX];
} NetFrameCache;

struct NetServer {
  NetConfig cfg;
  char web_dir[PATH_MAX];
  char bind[64];
  char server_name[64];
  struct lws_context *ctx;
  struct lws_vhost *vh;
  int port;
  struct lws_protocols protocols[3];
  struct lws_http_mount mount, mount_health, mount_metrics;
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

  Sim *sim;
  CommandLimits lim;

  /* clock: sim time = anchor_sim + time_scale * (mono - anchor_mono) while running */
  double mono0;                     /* s, epoch of the rate grids */
  double anchor_mono, anchor_sim;
  double time_scale;
  int paused;
  int pause_cause;                  /* why paused: NET_PAUSE_* (reset and new gains resume some) */
  int past_end;                     /* held at the end and resumed: no end check until reset */
  int at_end;                       /* reached the end: restart or hold at the next tick, so a
                                       frame shows the end first */
  double tick_hz;                   /* max(cfg.rate_hz, clients' rates) */
  double rtf, rtf_mono, rtf_sim;    /* measured real-time factor and its window start */
  double sim_run;                   /* s of simulated time advanced while running, ever */
  long steps_seen;                  /* sim_frame()->stats.steps already in stats.solver_steps */

  FrameMeta meta;                   /* of the latest tick */
  NetFrameCache cache[NET_CACHE];
  int cache_next;

  NetSession *sessions;
  int n_sessions, next_id;

  NetQueued *queue;                 /* NET_QUEUE, ring */
  int q_head, q_len;

  unsigned char dist_phase[SIM_MAX_DIST];   /* 0 not started, 1 active, 2 ended */
  int dist_n;

  /* recording: the JSON Lines file, and the rows through the sampler */
  FILE *rec;
  char rec_path[PATH_MAX];
  int rec_failed;
  CommandSampler sampler;

  unsigned char *tx;                /* NET_TX_BYTES, shared by every WRITEABLE */
  char *scratch;                    /* FRAME_MSG_MAX, for building messages */
  NetStats stats;
};

/* clocks (s) */
double net_mono(void);
double net_wall(void);

/* session.c: queue a message for one client or all; returns 0, or -1 if it did not fit
 * (the client is then closed as too slow). Text is copied. */
int net_session_send(NetSession *s, const char *text, size_t len);
void net_broadcast(NetServer *n, const char *text, size_t len);
/* queue an error reply */
void net_send_error(NetSession *s, CommandErrorCode code, const char *field, const char *message,
                    const char *id_json);
/* write one pending message in LWS_CALLBACK_SERVER_WRITEABLE; returns -1 to close */
int net_session_writeable(NetSession *s);
/* the latest state encoded for fields, from the cache or encoded now */
const NetFrameCache *net_frame_for(NetServer *n, unsigned fields);
void net_session_close(NetSession *s, int code);

/* tick.c */
void net_tick_start(NetServer *n);
/* fold the simulator's step count into stats.solver_steps (before a reset, and for /metrics) */
void net_count_steps(NetServer *n);
/* a parsed command from s: applied now (client-local ones) or queued for the next tick */
void net_command(NetServer *n, NetSession *s, const Command *c);
/* the server's token equals given (constant time in the token's length) */
int net_token_ok(const NetServer *n, const char *given);
/* forget s in the command queue (it has gone) */
void net_queue_forget(NetServer *n, const NetSession *s);
/* recompute the heartbeat rate after a client came, went or subscribed */
void net_update_tick_rate(NetServer *n);

/* http.c: LWS_CALLBACK_HTTP and _HTTP_WRITEABLE of the callback mounts; lws return values */
int net_http_request(NetServer *n, struct lws *wsi, NetHttp *h);
int net_http_writeable(struct lws *wsi, NetHttp *h);

/* record.c: the session recording (codec/command_record.h); each is a no-op without one and
 * after a write failed (which is reported once on stderr and counted in stats) */
/* open and write the scenario line; -1 with err if the file cannot be opened */
int net_record_open(NetServer *n, const char *path, char *err, size_t errlen);
void net_record_command(NetServer *n, double t, const Command *c, int end_of_run);
void net_record_failure(NetServer *n, double t, const char *message);
void net_record_close(NetServer *n, double t);          /* the end line; closes */
/* the sampler's row callback failed: report it once */
void net_record_csv_failed(NetServer *n);

#endif
