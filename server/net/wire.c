/* The checks of net/wire.h: upgrade requests, HTTP routes, close payloads, and the
 * reassembly of incoming messages. */
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include "codec/command.h"
#include "net/wire.h"

/* ---- the upgrade request ------------------------------------------------------------------ */

/* 1 if the comma-separated list holds token (compared ignoring case, spaces trimmed) */
static int list_has(const char *list, const char *token) {
  size_t n = strlen(token);
  for (const char *p = list; p && *p;) {
    while (*p == ' ' || *p == '\t' || *p == ',') p++;
    const char *q = p;
    while (*q && *q != ',') q++;
    const char *e = q;
    while (e > p && (e[-1] == ' ' || e[-1] == '\t')) e--;
    if ((size_t)(e - p) == n && strncasecmp(p, token, n) == 0) return 1;
    p = q;
  }
  return 0;
}

static int is_b64(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '+' ||
         c == '/';
}

/* 16 bytes in base64: 22 characters and "==" */
static int key_ok(const char *key) {
  if (strlen(key) != 24 || key[22] != '=' || key[23] != '=') return 0;
  for (int i = 0; i < 22; i++)
    if (!is_b64(key[i])) return 0;
  return 1;
}

int net_wire_upgrade_check(const NetWireUpgrade *u, const char **why) {
  if (!u->upgrade || strcasecmp(u->upgrade, "websocket") != 0)
    *why = "only the websocket upgrade is served (HTTP/1.1; no h2c)";
  else if (!u->connection || !list_has(u->connection, "upgrade"))
    *why = "a websocket upgrade needs Connection: Upgrade";
  else if (!u->version || strcmp(u->version, "13") != 0)
    *why = "Sec-WebSocket-Version must be 13";
  else if (!u->key || !key_ok(u->key))
    *why = "Sec-WebSocket-Key must be 16 bytes in base64";
  else if (!u->protocols || !list_has(u->protocols, CMD_PROTOCOL))
    *why = "Sec-WebSocket-Protocol must offer " CMD_PROTOCOL;
  else if (!u->host || !u->host[0])
    *why = "a request needs a Host";
  else
    return 0;
  return 400;
}

/* ---- HTTP routes ----------------------------------------------------------------------------- */

NetRoute net_wire_route(const char *method, const char *path, size_t len) {
  if (len == 0) return NET_ROUTE_BAD_PATH;
  for (size_t i = 0; i < len; i++)
    if ((unsigned char)path[i] < 0x20 || path[i] == 0x7f) return NET_ROUTE_BAD_PATH;
  NetRoute r;
  if (len == 8 && memcmp(path, "/healthz", 8) == 0) r = NET_ROUTE_HEALTHZ;
  else if (len == 8 && memcmp(path, "/metrics", 8) == 0) r = NET_ROUTE_METRICS;
  else if (len == 6 && memcmp(path, "/rooms", 6) == 0) r = NET_ROUTE_ROOMS;
  else return NET_ROUTE_FILES;
  if (!method || (strcmp(method, "GET") != 0 && strcmp(method, "HEAD") != 0)) return NET_ROUTE_BAD_METHOD;
  return r;
}

/* ---- close payloads ------------------------------------------------------------------------ */

/* codes a peer may send (RFC 6455 7.4.1, 7.4.2; 1012..1014 are later registrations that
 * libwebsockets 4.1 counts as invalid too, so the echo stays consistent) */
static int code_ok(unsigned c) {
  return (c >= 1000 && c <= 1003) || (c >= 1007 && c <= 1011) || (c >= 3000 && c <= 4999);
}

int net_wire_close_check(const unsigned char *p, size_t len, const char **why) {
  if (len == 0) return 0;
  if (len == 1) *why = "a close payload of one byte";
  else if (!code_ok((unsigned)p[0] << 8 | p[1])) *why = "a close code a peer may not send";
  else if (!codec_utf8_valid(p + 2, len - 2)) *why = "a close reason that is not UTF-8";
  else return 0;
  return 1002;
}

/* ---- reassembly ---------------------------------------------------------------------------- */

void net_inbox_clear(NetInbox *b) {
  free(b->buf);
  b->buf = NULL;
  b->len = b->cap = 0;
}

static NetTaken closing(NetInbox *b, int code, const char *why, size_t size) {
  net_inbox_clear(b);
  NetTaken t = {NET_TAKE_CLOSE, NULL, 0, 0, code, why, size};
  return t;
}

static NetTaken message(const char *msg, size_t len, int binary) {
  if (!binary && !codec_utf8_valid((const unsigned char *)msg, len)) {
    NetTaken t = {NET_TAKE_CLOSE, NULL, 0, 0, 1007, "text message is not valid UTF-8", 0};
    return t;
  }
  NetTaken t = {NET_TAKE_MESSAGE, msg ? msg : "", len, binary, 0, NULL, 0};
  return t;
}

NetTaken net_inbox_take(NetInbox *b, const char *in, size_t len, int last, int binary, size_t max) {
  NetTaken more = {NET_TAKE_MORE, NULL, 0, 0, 0, NULL, 0};
  if (b->len + len > max) return closing(b, 1009, "message too large", b->len + len);
  if (last && b->len == 0) return message(in, len, binary);    /* the usual case: no copy */
  if (b->len + len > b->cap) {
    size_t cap = b->cap ? b->cap : 4096;
    while (cap < b->len + len) cap *= 2;
    if (cap > max) cap = max;
    char *p = realloc(b->buf, cap);
    if (!p) return closing(b, 1011, "out of memory", 0);
    b->buf = p;
    b->cap = cap;
  }
  if (len) memcpy(b->buf + b->len, in, len);    /* an empty first fragment: buf may be NULL */
  b->len += len;
  if (!last) return more;
  NetTaken t = message(b->buf, b->len, binary);
  if (t.what == NET_TAKE_CLOSE) net_inbox_clear(b);
  return t;
}
