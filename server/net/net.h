/* The simulation server: one libwebsockets context, one service thread. Serves the viewer
 * (a directory, over HTTP at /) and the websocket protocol mmsim.v1 at /ws
 * (protocol/README.md); a self-rescheduling timer advances the simulator to the wall clock,
 * applies the clients' commands and fans the state out to every client at its own rate.
 * The only layer that uses libwebsockets; it drives the simulator through sim/sim.h and
 * speaks JSON through codec/command.h and codec/frame.h. */
#ifndef MMSIM_NET_H
#define MMSIM_NET_H

#include <stddef.h>
#include <stdint.h>
#include "sim/sim.h"

typedef struct NetConfig {
  const char *bind;                 /* address to listen on: "127.0.0.1" */
  int port;                         /* 0 = any free port (net_port() tells which) */
  const char *web_dir;              /* directory served at /: "web" */
  double rate_hz;                   /* default frame rate of a new client, 1..120: 30 */
  double time_scale;                /* sim s per wall s, 0 = as fast as possible: 1 */
  const char *server_name;          /* sent in hello: "mmsim 0.1.0" */
} NetConfig;

/* Counters since the server started (the future /metrics). */
typedef struct NetStats {
  uint64_t clients_total;           /* connections accepted */
  uint64_t frames_sent, frames_skipped;
  uint64_t messages_sent;           /* hello, event, ack, error, get_state replies */
  uint64_t commands_accepted;
  uint64_t commands_rejected[16];   /* by CommandErrorCode */
  uint64_t ticks, overruns;         /* heartbeats; ticks that dropped lag */
  uint64_t solver_failures;
} NetStats;

typedef struct NetServer NetServer;

NetConfig net_default_config(void);

/* Listen and get ready to serve. sim is borrowed (the caller destroys it after
 * net_destroy). NULL on error (bad option, port in use, web dir missing) with the reason in
 * err naming the option. */
NetServer *net_create(const NetConfig *cfg, Sim *sim, char *err, size_t errlen);

/* The port actually listened on. */
int net_port(const NetServer *n);

/* Serve until net_stop(); 0 on a clean stop, -1 on a service error. */
int net_run(NetServer *n);

/* Ask net_run to return. Safe from a signal handler and from other threads. */
void net_stop(NetServer *n);

/* Clients connected now, and the counters; borrowed, valid until net_destroy. */
int net_clients(const NetServer *n);
const NetStats *net_stats(const NetServer *n);

void net_destroy(NetServer *n);     /* NULL-safe */

#endif
