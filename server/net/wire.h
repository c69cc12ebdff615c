/* What a client sends, checked without a socket: the websocket upgrade request (RFC 6455
 * section 4.2.1, HTTP/1.1 only), the routes of plain HTTP requests, the pieces of incoming
 * messages put back together and checked (UTF-8 of text, size), and the payload of a close
 * frame (section 5.5.1, 7.4). No libwebsockets here: server.c and http.c feed these from the
 * lws callbacks, and tests/fuzz/fuzz_net.c feeds them arbitrary bytes. */
#ifndef MMSIM_NET_WIRE_H
#define MMSIM_NET_WIRE_H

#include <stddef.h>

/* The header values of an upgrade request, each NUL-terminated; NULL = header absent. */
typedef struct NetWireUpgrade {
  const char *upgrade;              /* Upgrade */
  const char *connection;           /* Connection */
  const char *version;              /* Sec-WebSocket-Version */
  const char *key;                  /* Sec-WebSocket-Key */
  const char *protocols;            /* Sec-WebSocket-Protocol */
  const char *host;                 /* Host */
} NetWireUpgrade;

/* 0 if u is a websocket upgrade mmsim accepts (Upgrade: websocket, Connection: upgrade,
 * version 13, a key of 16 bytes in base64, mmsim.v1 among the subprotocols, a Host);
 * else 400 with *why saying what is wrong. h2c and every other upgrade are refused. */
int net_wire_upgrade_check(const NetWireUpgrade *u, const char **why);

/* Where a plain HTTP request goes. */
typedef enum NetRoute {
  NET_ROUTE_FILES,                  /* the web/ mount */
  NET_ROUTE_HEALTHZ,                /* GET or HEAD /healthz */
  NET_ROUTE_METRICS,                /* GET or HEAD /metrics */
  NET_ROUTE_ROOMS,                  /* GET or HEAD /rooms */
  NET_ROUTE_BAD_PATH,               /* 400: a control byte in the path (NUL, CR, LF, DEL...,
                                       raw or %-encoded), or no path */
  NET_ROUTE_BAD_METHOD              /* 405 on /healthz, /metrics, /rooms: neither GET nor HEAD */
} NetRoute;

/* The route of a request: method "GET", "HEAD", "POST"...; the path as lws decoded it (len
 * bytes, may hold NULs), without the query. */
NetRoute net_wire_route(const char *method, const char *path, size_t len);

/* 0 if the len bytes are a valid close payload (empty, or a code a peer may send followed by
 * UTF-8); else 1002 (protocol error) with *why. */
int net_wire_close_check(const unsigned char *p, size_t len, const char **why);

/* Reassembly of one client's incoming message from the pieces lws hands over (frames, and
 * buffer-sized parts of a frame). Holds no memory between messages. */
typedef struct NetInbox {
  char *buf;
  size_t len, cap;
} NetInbox;

typedef enum NetTake {
  NET_TAKE_MORE,                    /* the message goes on */
  NET_TAKE_MESSAGE,                 /* a whole message: msg, len, binary */
  NET_TAKE_CLOSE                    /* close the connection with code, why (and size) */
} NetTake;

typedef struct NetTaken {
  NetTake what;
  const char *msg;                  /* NET_TAKE_MESSAGE: valid until net_inbox_clear, which
                                       the caller calls once it has handled the message */
  size_t len;
  int binary;
  int code;                         /* NET_TAKE_CLOSE: 1007 text not UTF-8, 1009 too large,
                                       1011 out of memory */
  const char *why;
  size_t size;                      /* 1009: bytes the message had when it became too large */
} NetTaken;

/* Take a piece of len bytes (in may be NULL when len is 0); last: it ends the message;
 * binary: the message is binary (its first frame's opcode); messages over max bytes are
 * refused. After NET_TAKE_CLOSE the inbox is empty. */
NetTaken net_inbox_take(NetInbox *b, const char *in, size_t len, int last, int binary, size_t max);

/* Free what the inbox holds. */
void net_inbox_clear(NetInbox *b);

#endif
