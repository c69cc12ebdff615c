/* The simulation server: one libwebsockets context, one service thread. Serves the viewer
 * (a directory, over HTTP at /), GET /healthz and /metrics, and the websocket protocol
 * mmsim.v1 at /ws (protocol/README.md); a self-rescheduling timer advances the simulator to
 * the wall clock, applies the clients' commands and fans the state out to every client at its
 * own rate. Optionally records the session (JSON Lines, codec/command_record.h) and hands the
 * states at the scenario's output rate to a row writer. The only layer that uses
 * libwebsockets; it drives the simulator through sim/sim.h and room/apply.h and
 * speaks JSON through codec/command.h and codec/frame.h. */
#ifndef MMSIM_NET_H
#define MMSIM_NET_H

#include <stddef.h>
#include <stdint.h>
#include "sim/sim.h"
#include "codec/command.h"
#include "room/room.h"

typedef struct NetConfig {
  const char *bind;                 /* address to listen on: "127.0.0.1" */
  int port;                         /* 0 = any free port (net_port() tells which) */
  const char *web_dir;              /* directory served at /: "web" */
  double rate_hz;                   /* default frame rate of a new client, 1..120: 30 */
  double time_scale;                /* sim s per wall s, 0 = as fast as possible: 1 */
  const char *server_name;          /* sent in hello: "mmsim 0.1.0" */

  /* access */
  const char *token;                /* commands that change the simulation need it; NULL = open */
  int insecure;                     /* allow a non-loopback bind without a token: 0 */
  const char *allow_origin;         /* "ORIGIN[,ORIGIN...]" allowed to open /ws; NULL = any */
  int max_clients;                  /* websocket clients at once, 1..100000: 1024 */
  double command_rate;              /* messages per second and client (token bucket holding as
                                       many), 0 = no limit: 50 */

  /* rooms */
  int max_rooms;                    /* rooms clients may create besides main, 0..64: 16 */
  double room_idle_s;               /* a created room without clients this long is closed: 600 */
  double room_grace_s;              /* ... or this long once its creator has disconnected: 30 */
  const char *scenario_dir;         /* where create_room finds scenario files: "scenarios" */
  const char *robot_dir;            /* where a served scenario's robot by name is: NULL = the
                                       folder robots beside scenario_dir */
  const SpatialDef *spatial;        /* main's scenario when it is spatial (net_create's def is
                                       then not used); NULL = planar */

  /* recording */
  const char *record_path;          /* JSON Lines of main; NULL = none. A directory: every room
                                       records into DIR/ROOM_ID.jsonl. */
  /* a row of main's states at k / output_rate (room/apply.h); NULL = none. Returns 0,
   * or -1 when writing failed (reported, and no more rows are handed over). */
  int (*scsv_row)(void *user, const SpatialFrame *f);
  void *scsv_user;
} NetConfig;

/* Counters since the server started (GET /metrics). */
typedef struct NetStats {
  uint64_t clients_total;           /* connections accepted */
  uint64_t clients_refused;         /* upgrades refused: origin, max clients, shutting down */
  uint64_t frames_sent, frames_skipped;
  uint64_t messages_sent;           /* hello, event, ack, error, get_state replies */
  uint64_t ticks;                   /* heartbeats */
  uint64_t http_requests;           /* /healthz, /metrics and /rooms */
  uint64_t rooms_created, rooms_closed;
  double tick_max_s;                /* the longest heartbeat, wall s */
  RoomStats room;                   /* commands, solver, recording: all rooms together */
} NetStats;

typedef struct NetServer NetServer;

NetConfig net_default_config(void);

/* Listen and get ready to serve, with the room main on def (copied). NULL on error (bad
 * option, port in use, web dir missing, a non-loopback bind without a token, a bad scenario,
 * a --record file that cannot be opened) with the reason in err naming the option
 * ("--bind: ..."). Writing a recording failing later (a full disk) is not an error: it is
 * reported (stderr, /metrics, /healthz) and the server serves on. */
NetServer *net_create(const NetConfig *cfg, const SimDef *def, char *err, size_t errlen);

/* The port actually listened on. */
int net_port(const NetServer *n);

/* Serve until net_stop(), then shut down gracefully: refuse new connections, close every
 * websocket with status 1001 (going away) after what was queued for it (waiting up to 2 s for
 * the closes), write the end of the recording and close it. 0 on a clean stop, -1 on a
 * service error. */
int net_run(NetServer *n);

/* Ask net_run to return. Safe from a signal handler and from other threads. */
void net_stop(NetServer *n);

/* Clients connected now, and the counters; borrowed, valid until net_destroy. */
int net_clients(const NetServer *n);
const NetStats *net_stats(const NetServer *n);

void net_destroy(NetServer *n);     /* NULL-safe */

#endif
