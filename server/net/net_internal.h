/* Private to server/net: the server and session structures shared by server.c (lws context,
 * callbacks, receive), session.c (per-client output) and tick.c (the heartbeat). */
#ifndef MMSIM_NET_INTERNAL_H
#define MMSIM_NET_INTERNAL_H

#include <limits.h>
#include <signal.h>
#include <libwebsockets.h>
#include "net/net.h"
#include "codec/command.h"
#include "codec/frame.h"

#define NET_RING_BYTES (32 * 1024)   /* per-client queue of replies and events */
#define NET_QUEUE 64                 /* commands waiting for the next tick */
#define NET_CACHE 8                  /* encoded state frames kept, one per field set */
#define NET_TX_BYTES (LWS_PRE + FRAME_MSG_MAX + FRAME_TAIL_MAX)
#define NET_SNDBUF_BYTES 8192        /* SO_SNDBUF of a client socket (Linux doubles it) */
#define NET_PING_S 10                /* idle seconds before lws pings a client */
#define NET_HANGUP_S 20              /* idle seconds before it hangs up */

typedef struct NetSession NetSession;

enum { NET_PAUSE_COMMAND = 0, NET_PAUSE_FAILURE = 1, NET_PAUSE_END = 2 };

/* One websocket client; lives in the lws per-session data. */
struct NetSession {
  struct lws *wsi;
  NetServer *srv;
  NetSession *prev, *next;          /* srv->sessions */
  int id;                           /* client_id, >= 1 */
  int live;                         /* linked into srv->sessions */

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
  struct lws_http_mount mount;
  struct lws_protocol_vhost_options mime[4];   /* types lws does not know by itself */
  lws_retry_bo_t retry;
  lws_sorted_usec_list_t sul;       /* the heartbeat */
  volatile sig_atomic_t stop;

  Sim *sim;
  CommandLimits lim;

  /* clock: sim time = anchor_sim + time_scale * (mono - anchor_mono) while running */
  double mono0;                     /* s, epoch of the rate grids */
  double anchor_mono, anchor_sim;
  double time_scale;
  int paused;
  int pause_cause;                  /* why paused: NET_PAUSE_* (reset and new gains resume some) */
  int past_end;                     /* held at the end and resumed: no end check until reset */
  double tick_hz;                   /* max(cfg.rate_hz, clients' rates) */
  double rtf, rtf_mono, rtf_sim;    /* measured real-time factor and its window start */

  FrameMeta meta;                   /* of the latest tick */
  NetFrameCache cache[NET_CACHE];
  int cache_next;

  NetSession *sessions;
  int n_sessions, next_id;

  NetQueued *queue;                 /* NET_QUEUE, ring */
  int q_head, q_len;

  unsigned char dist_phase[SIM_MAX_DIST];   /* 0 not started, 1 active, 2 ended */
  int dist_n;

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
/* a parsed command from s: applied now (client-local ones) or queued for the next tick */
void net_command(NetServer *n, NetSession *s, const Command *c);
/* forget s in the command queue (it has gone) */
void net_queue_forget(NetServer *n, const NetSession *s);
/* recompute the heartbeat rate after a client came, went or subscribed */
void net_update_tick_rate(NetServer *n);

#endif
