/* GET and HEAD /healthz (a small JSON), /rooms and /metrics (Prometheus text exposition format 0.0.4) on
 * the callback mounts of the http protocol; every other path is the web/ file mount's. */
#include <malloc.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include "net/net_internal.h"

typedef struct Text {
  char *p;
  size_t len, cap;
  int full;
} Text;

static void add(Text *t, const char *fmt, ...) {
  if (t->full) return;
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(t->p + t->len, t->cap - t->len, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= t->cap - t->len) t->full = 1;
  else t->len += (size_t)n;
}

/* one metric with its HELP and TYPE lines */
static void metric(Text *t, const char *name, const char *type, const char *help, double v) {
  add(t, "# HELP %s %s\n# TYPE %s %s\n%s %.17g\n", name, help, name, type, name, v);
}

/* /healthz and the gauges speak of main, the room /ws joins */

static const char *status_of(const NetServer *n) {
  if (room_failed(n->rooms[0])) return "failed";
  return room_paused(n->rooms[0]) ? "paused" : "ok";
}

static const char *recording_of(const NetServer *n) {
  int any = 0;
  for (int i = 0; i < n->n_rooms; i++) any |= room_recording(n->rooms[i]) != 0;
  if (!any && !n->stats.room.record_errors[0] && !n->stats.room.record_errors[1]) return "off";
  return n->stats.room.record_errors[0] || n->stats.room.record_errors[1] ? "failed" : "ok";
}

/* VmRSS from /proc/self/statm (pages); 0 if unreadable */
static double rss_bytes(void) {
  long pages_total = 0, pages_rss = 0;
  FILE *f = fopen("/proc/self/statm", "r");
  if (!f) return 0;
  int ok = fscanf(f, "%ld %ld", &pages_total, &pages_rss) == 2;
  fclose(f);
  return ok ? (double)pages_rss * (double)sysconf(_SC_PAGESIZE) : 0;
}

static void healthz(const NetServer *n, Text *t) {
  add(t, "{\"status\":\"%s\",\"t\":%.9g,\"clients\":%d,\"recording\":\"%s\"}\n", status_of(n),
      room_t(n->rooms[0]), n->n_sessions, recording_of(n));
}

static void metrics(NetServer *n, Text *t) {
  const NetStats *st = &n->stats;
  const RoomStats *rs = &st->room;
  metric(t, "mmsim_clients", "gauge", "Websocket clients connected now.", n->n_sessions);
  metric(t, "mmsim_clients_total", "counter", "Websocket connections accepted.", (double)st->clients_total);
  metric(t, "mmsim_clients_refused_total", "counter",
         "Websocket upgrades refused (origin, token, max clients, shutting down).", (double)st->clients_refused);
  metric(t, "mmsim_frames_sent_total", "counter", "State frames sent to clients.", (double)st->frames_sent);
  metric(t, "mmsim_frames_skipped_total", "counter",
         "State frames replaced by a newer one before a slow client could take them.", (double)st->frames_skipped);
  metric(t, "mmsim_messages_sent_total", "counter", "hello, event, ack, error and get_state messages sent.",
         (double)st->messages_sent);
  add(t, "# HELP mmsim_commands_total Client messages by result (accepted: acknowledged).\n"
         "# TYPE mmsim_commands_total counter\n");
  uint64_t rejected = 0;
  for (int c = 1; c < CERR_COUNT; c++) rejected += rs->commands_rejected[c];
  add(t, "mmsim_commands_total{result=\"accepted\"} %llu\n", (unsigned long long)rs->commands_accepted);
  add(t, "mmsim_commands_total{result=\"rejected\"} %llu\n", (unsigned long long)rejected);
  add(t, "# HELP mmsim_commands_rejected_total Client messages rejected, by error code.\n"
         "# TYPE mmsim_commands_rejected_total counter\n");
  for (int c = 1; c < CERR_COUNT; c++)
    add(t, "mmsim_commands_rejected_total{code=\"%s\"} %llu\n", codec_error_name((CommandErrorCode)c),
        (unsigned long long)rs->commands_rejected[c]);
  const Room *m = n->rooms[0];
  metric(t, "mmsim_sim_time_seconds", "gauge", "Simulation time of main.", room_t(n->rooms[0]));
  metric(t, "mmsim_realtime_factor", "gauge", "Measured simulated seconds per wall second of main (0 while paused).",
         room_rtf(m) > 0 ? room_rtf(m) : 0.0);
  metric(t, "mmsim_time_scale", "gauge", "Requested simulated seconds per wall second of main (0: as fast as possible).",
         room_time_scale(m));
  metric(t, "mmsim_paused", "gauge", "1 while main is paused.", room_paused(m));
  metric(t, "mmsim_solver_failed", "gauge", "1 while main's solver is failed (until reset or set_gains).",
         room_failed(n->rooms[0]));
  metric(t, "mmsim_solver_steps_total", "counter", "IDA integration steps, across resets and rooms.",
         (double)rs->solver_steps);
  metric(t, "mmsim_solver_failures_total", "counter", "Solver failures, all rooms.", (double)rs->solver_failures);
  metric(t, "mmsim_ticks_total", "counter", "Heartbeats of the server.", (double)st->ticks);
  metric(t, "mmsim_tick_max_seconds", "gauge", "The longest heartbeat (all rooms' work in one tick), wall s.",
         st->tick_max_s);
  metric(t, "mmsim_overruns_total", "counter", "Heartbeats that could not keep up and dropped lag.",
         (double)rs->overruns);
  metric(t, "mmsim_step_jobs_continued_total", "counter",
         "Ticks on which a step longer than the tick's budget went on.", (double)rs->jobs_continued);
  metric(t, "mmsim_frames_encoded_total", "counter",
         "State frames encoded, at most one per field set and tick in each room.", (double)rs->frames_encoded);
  metric(t, "mmsim_rooms", "gauge", "Rooms open now, main included.", n->n_rooms);
  metric(t, "mmsim_rooms_created_total", "counter", "Rooms created by clients.", (double)st->rooms_created);
  metric(t, "mmsim_rooms_closed_total", "counter", "Rooms closed (close_room or idle).", (double)st->rooms_closed);
  add(t, "# HELP mmsim_record_errors_total Failed writes of the recording (--record) and its rows (--record-csv).\n"
         "# TYPE mmsim_record_errors_total counter\n"
         "mmsim_record_errors_total{file=\"record\"} %llu\n"
         "mmsim_record_errors_total{file=\"csv\"} %llu\n",
      (unsigned long long)rs->record_errors[0], (unsigned long long)rs->record_errors[1]);
  metric(t, "mmsim_http_requests_total", "counter", "Requests to /healthz and /metrics.", (double)st->http_requests);
  metric(t, "process_resident_memory_bytes", "gauge", "Resident memory size in bytes.", rss_bytes());
#ifndef __SANITIZE_ADDRESS__
  /* what is allocated and not freed (RSS also holds what the allocator keeps for reuse);
   * not under ASan, whose allocator glibc's counters do not see */
  struct mallinfo2 mi = mallinfo2();
  metric(t, "mmsim_heap_in_use_bytes", "gauge", "Heap bytes allocated and not freed (glibc mallinfo2).",
         (double)(mi.uordblks + mi.hblkhd));
#endif
}

static int plain_status(struct lws *wsi, unsigned code) {
  lws_return_http_status(wsi, code, NULL);
  return lws_http_transaction_completed(wsi) ? -1 : 0;
}

int net_http_request(NetServer *n, struct lws *wsi, NetHttp *h) {
  static const char *const methods[] = {"GET", "POST", "OPTIONS", "PUT", "PATCH", "DELETE", "CONNECT", "HEAD"};
  char *uri = NULL;
  int uri_len = 0;
  n->stats.http_requests++;
  int m = lws_http_get_uri_and_method(wsi, &uri, &uri_len);
  const char *method = m >= 0 && m < 8 ? methods[m] : "";
  NetRoute route = uri ? net_wire_route(method, uri, (size_t)uri_len) : NET_ROUTE_BAD_PATH;
  if (route == NET_ROUTE_BAD_METHOD) return plain_status(wsi, HTTP_STATUS_METHOD_NOT_ALLOWED);
  if (route == NET_ROUTE_BAD_PATH) return plain_status(wsi, HTTP_STATUS_BAD_REQUEST);
  Text t = {(char *)h->buf + LWS_PRE, 0, NET_HTTP_BODY, 0};
  t.p[0] = '\0';
  const char *what = route == NET_ROUTE_HEALTHZ ? "/healthz" : route == NET_ROUTE_ROOMS ? "/rooms" : "/metrics", *type;
  if (route == NET_ROUTE_HEALTHZ) {
    healthz(n, &t);
    type = "application/json";
  } else if (route == NET_ROUTE_ROOMS) {
    int len = net_rooms_json(n, t.p, t.cap);
    if (len < 0) t.full = 1;
    else t.len = (size_t)len;
    type = "application/json";
  } else if (route == NET_ROUTE_METRICS) {
    metrics(n, &t);
    type = "text/plain; version=0.0.4; charset=utf-8";
  } else {
    return plain_status(wsi, HTTP_STATUS_NOT_FOUND);
  }
  if (t.full) {
    lwsl_err("mmsim: %s does not fit %d bytes\n", what, NET_HTTP_BODY);
    return plain_status(wsi, HTTP_STATUS_INTERNAL_SERVER_ERROR);
  }
  int len = (int)t.len;
  unsigned char head[LWS_PRE + 512], *start = head + LWS_PRE, *p = start, *end = head + sizeof head - 1;
  static const char no_store[] = "no-store";
  if (lws_add_http_common_headers(wsi, HTTP_STATUS_OK, type, (lws_filepos_t)len, &p, end) ||
      lws_add_http_header_by_token(wsi, WSI_TOKEN_HTTP_CACHE_CONTROL, (const unsigned char *)no_store,
                                   (int)sizeof no_store - 1, &p, end) ||
      lws_finalize_write_http_header(wsi, start, &p, end))
    return 1;
  /* the body at once, not in a later WRITEABLE: libwebsockets 4.1 then goes on to the next of
   * pipelined requests (after a deferred body it answers two and drops the rest) */
  if (strcmp(method, "HEAD") != 0 && lws_write(wsi, h->buf + LWS_PRE, (size_t)len, LWS_WRITE_HTTP_FINAL) != len)
    return 1;
  return lws_http_transaction_completed(wsi) ? -1 : 0;
}
