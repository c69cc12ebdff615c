/* Who may open the mmsim.v1 websocket and which requests are refused before they are served
 * (net_internal.h, "upgrade.c"): requests too long or with a cut path, the upgrade's RFC 6455
 * checks, its path, the shutdown, the origin, the client limit, the token and the room. */
#include <string.h>
#include "net/net_internal.h"

/* refuse a websocket upgrade with an HTTP status: the client sees a failed handshake */
static int refuse(NetServer *n, struct lws *wsi, unsigned code, const char *why) {
  n->stats.clients_refused++;
  lwsl_notice("mmsim: websocket upgrade refused: %s\n", why);
  return lws_return_http_status(wsi, code, why) ? -1 : 1;
}

static int origin_allowed(const NetServer *n, const char *origin) {
  for (int i = 0; i < n->n_origins; i++)
    if (strcmp(origin, n->origins[i]) == 0) return 1;
  return 0;
}

/* one header or query part at a time (one service thread) */
static char header_buf[NET_HEADER_BYTES + 1];

/* a header's value into buf (NULL when absent or longer than cap - 1) */
static const char *header(struct lws *wsi, enum lws_token_indexes h, char *buf, int cap) {
  if (lws_hdr_total_length(wsi, h) <= 0) return NULL;
  return lws_hdr_copy(wsi, buf, cap, h) < 0 ? NULL : buf;
}

/* the query's token= into buf (CMD_TOKEN_MAX + 1 bytes): 1 given, 0 none, -1 given but longer
 * than any token (so it cannot be the right one) */
static int query_token(struct lws *wsi, char *buf) {
  char *arg = header_buf;
  for (int i = 0;; i++) {
    int len = lws_hdr_copy_fragment(wsi, arg, sizeof header_buf, WSI_TOKEN_HTTP_URI_ARGS, i);
    if (len < 0) return 0;
    if (len < 6 || strncmp(arg, "token=", 6) != 0) continue;
    if (len - 6 > CMD_TOKEN_MAX) return -1;
    memcpy(buf, arg + 6, (size_t)len - 5);
    return 1;
  }
}

/* 1 if lws cut the path short while decoding it. libwebsockets 4.1 decodes %XX in place: a
 * decoded NUL right after a slash is stored but not counted ("/%00" reads as "/"), and a
 * decoded CR or LF ends the request line ("/%0a" reads as "/", with no HTTP version). What it
 * stored gives it away: after the path, its NUL, then each query part after a NUL and one
 * skipped byte, then the HTTP version; a NUL it did not count moves the version on. */
int net_path_cut(struct lws *wsi, const char *uri, size_t len) {
  char version[16];
  int vlen = lws_hdr_copy(wsi, version, sizeof version, WSI_TOKEN_HTTP);
  if (vlen <= 0) return 1;
  size_t at = len + 1;
  for (int i = 0, q; (q = lws_hdr_copy_fragment(wsi, header_buf, sizeof header_buf, WSI_TOKEN_HTTP_URI_ARGS, i)) >= 0; i++)
    at += 1 + (size_t)q + 1;
  return memcmp(uri + at, version, (size_t)vlen) != 0;
}

/* 414 when the request line's target (path and query) is longer than NET_URI_MAX, 431 when the
 * headers lws knows add up to more than NET_HEADER_BYTES; 0 for a request of a fair size. lws
 * keeps NET_HEADER_LWS bytes of a request: beyond that it closes the connection unanswered. */
unsigned net_request_too_long(struct lws *wsi) {
  int uri = 0, all = 0;
  for (int t = 0; t < (int)WSI_TOKEN_COUNT; t++) {
    int len = lws_hdr_total_length(wsi, (enum lws_token_indexes)t);
    if (len <= 0) continue;
    all += len;
    if (t == WSI_TOKEN_GET_URI || t == WSI_TOKEN_POST_URI || t == WSI_TOKEN_OPTIONS_URI || t == WSI_TOKEN_HTTP_URI_ARGS)
      uri += len;
  }
  if (uri > NET_URI_MAX) return HTTP_STATUS_REQ_URI_TOO_LONG;
  if (all > NET_HEADER_BYTES) return 431;
  return 0;
}

int net_refuse_too_long(struct lws *wsi, unsigned status) {
  lws_return_http_status(wsi, status, status == 431 ? "request header fields too large" : "URI too long");
  return 1;
}

/* who may upgrade to a websocket (LWS_CALLBACK_HTTP_CONFIRM_UPGRADE): a well-formed RFC 6455
 * upgrade (never h2c), at /ws only, not while shutting down, from an allowed origin, while
 * there is room, with the right token if any */
int net_upgrade_confirm(NetServer *n, struct lws *wsi, const char *upgrade) {
  char uri[32], buf[CMD_TOKEN_MAX + 16];
  char conn[128], version[16], key[64], protocols[256], host[256];
  NetWireUpgrade u = {upgrade, header(wsi, WSI_TOKEN_CONNECTION, conn, sizeof conn),
                      header(wsi, WSI_TOKEN_VERSION, version, sizeof version),
                      header(wsi, WSI_TOKEN_KEY, key, sizeof key),
                      header(wsi, WSI_TOKEN_PROTOCOL, protocols, sizeof protocols),
                      header(wsi, WSI_TOKEN_HOST, host, sizeof host)};
  const char *why = "";
  unsigned status = net_request_too_long(wsi);
  if (status) return refuse(n, wsi, status, status == 431 ? "request header fields too large" : "URI too long");
  status = (unsigned)net_wire_upgrade_check(&u, &why);
  if (status) return refuse(n, wsi, status, why);
  char *path = NULL;
  int path_len = 0;
  if (lws_http_get_uri_and_method(wsi, &path, &path_len) < 0 ||
      net_wire_route("GET", path, (size_t)path_len) == NET_ROUTE_BAD_PATH || net_path_cut(wsi, path, (size_t)path_len))
    return refuse(n, wsi, HTTP_STATUS_BAD_REQUEST, "bad path");
  if (lws_hdr_copy(wsi, uri, sizeof uri, WSI_TOKEN_GET_URI) <= 0 || strcmp(uri, "/ws") != 0)
    return refuse(n, wsi, HTTP_STATUS_NOT_FOUND, "websockets are at /ws");
  if (n->draining) return refuse(n, wsi, HTTP_STATUS_SERVICE_UNAVAILABLE, "the server is shutting down");
  if (n->n_origins > 0 && lws_hdr_total_length(wsi, WSI_TOKEN_ORIGIN) > 0) {
    /* browsers always send Origin; a client that sends none is not a web page */
    if (lws_hdr_copy(wsi, buf, sizeof buf, WSI_TOKEN_ORIGIN) <= 0 || !origin_allowed(n, buf))
      return refuse(n, wsi, HTTP_STATUS_FORBIDDEN, "origin not allowed (--allow-origin)");
  }
  if (n->n_sessions >= n->cfg.max_clients)
    return refuse(n, wsi, HTTP_STATUS_SERVICE_UNAVAILABLE, "too many clients (--max-clients)");
  int given = query_token(wsi, buf);
  if (given && n->token_len > 0 && (given < 0 || !net_token_ok(n, buf)))
    return refuse(n, wsi, HTTP_STATUS_FORBIDDEN, "wrong token");
  const char *room = lws_get_urlarg_by_name(wsi, "room=", buf, sizeof buf);
  if (room && !net_room_find(n, room)) return refuse(n, wsi, HTTP_STATUS_NOT_FOUND, "no such room (GET /rooms)");
  return 0;
}

/* the upgrade of a mmsim.v1 client, after net_upgrade_confirm: whether its query carried the
 * token (the session's memory exists from here on); the refusals are checked again, cheaply */
int net_upgrade_filter(NetServer *n, NetSession *s, struct lws *wsi) {
  char uri[32], buf[CMD_TOKEN_MAX + 16];
  if (lws_hdr_copy(wsi, uri, sizeof uri, WSI_TOKEN_GET_URI) <= 0 || strcmp(uri, "/ws") != 0) return 1;
  if (n->draining || n->n_sessions >= n->cfg.max_clients) return 1;
  int given = query_token(wsi, buf);
  if (given && n->token_len > 0) {
    if (given < 0 || !net_token_ok(n, buf)) return 1;
    s->authorized = 1;
  }
  const char *room = lws_get_urlarg_by_name(wsi, "room=", buf, sizeof buf);
  s->room_query[0] = '\0';
  if (room) {
    if (strlen(room) >= sizeof s->room_query || !net_room_find(n, room)) return 1;
    memcpy(s->room_query, room, strlen(room) + 1);
  }
  return 0;
}
