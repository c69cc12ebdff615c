/* libFuzzer target: the receive path of the server without a socket (net/wire.h). The first
 * byte picks what the rest is:
 *   even: websocket pieces, each [flags][length][bytes]: flags bit 0 ends the message, bit 1
 *         makes it binary, bit 2 shrinks the size limit to 64 bytes; each whole message goes
 *         to the command parser as the server's handler sends it, each piece is also read as
 *         a close payload;
 *   odd:  an HTTP request, "METHOD PATH ..." and "Name: value" lines, to the router and the
 *         upgrade check. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <strings.h>

#include "codec/command.h"
#include "net/wire.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void pieces(const uint8_t *p, const uint8_t *end) {
  NetInbox box = {NULL, 0, 0};
  CommandLimits lim = codec_command_limits(1e5);
  static Command cmd;
  CommandError err;
  while (end - p >= 2) {
    int flags = p[0];
    size_t len = p[1];
    p += 2;
    if (len > (size_t)(end - p)) len = (size_t)(end - p);
    const char *why = "";
    int code = net_wire_close_check(p, len, &why);
    if (code != 0 && code != 1002) __builtin_trap();
    NetTaken t = net_inbox_take(&box, len ? (const char *)p : NULL, len, flags & 1, flags & 2,
                                flags & 4 ? 64 : CMD_MAX_BYTES);
    if (t.what == NET_TAKE_MESSAGE) {
      if (!t.binary) codec_parse_command(t.msg, t.len, &lim, &cmd, &err);
      net_inbox_clear(&box);
    } else if (t.what == NET_TAKE_CLOSE && box.buf) {
      __builtin_trap();           /* a close leaves the inbox empty */
    }
    p += len;
  }
  net_inbox_clear(&box);
}

/* the value of header name in the "Name: value" lines of text (copied into out) or NULL */
static const char *header(const char *text, const char *name, char *out, size_t cap) {
  size_t n = strlen(name);
  for (const char *line = text; line && *line; line = strchr(line, '\n'), line = line ? line + 1 : NULL) {
    if (strncasecmp(line, name, n) != 0 || line[n] != ':') continue;
    const char *v = line + n + 1;
    while (*v == ' ') v++;
    size_t k = strcspn(v, "\r\n");
    if (k >= cap) k = cap - 1;
    memcpy(out, v, k);
    out[k] = '\0';
    return out;
  }
  return NULL;
}

static void request(const uint8_t *p, size_t size) {
  static char text[4096];
  if (size >= sizeof text) size = sizeof text - 1;
  memcpy(text, p, size);
  text[size] = '\0';          /* the path keeps its NULs: it is passed by length */
  const char *sp = memchr(p, ' ', size);
  char method[16] = "";
  const char *path = "";
  size_t path_len = 0;
  if (sp) {
    size_t m = (size_t)(sp - (const char *)p);
    if (m < sizeof method) { memcpy(method, p, m); method[m] = '\0'; }
    path = sp + 1;
    const char *stop = memchr(path, ' ', size - m - 1);
    path_len = stop ? (size_t)(stop - path) : size - m - 1;
  }
  NetRoute r = net_wire_route(method, path, path_len);
  int control = 0;           /* 400 exactly for an empty path or a control byte in it */
  for (size_t i = 0; i < path_len; i++)
    if ((unsigned char)path[i] < 0x20 || path[i] == 0x7f) control = 1;
  if ((r == NET_ROUTE_BAD_PATH) != (path_len == 0 || control)) __builtin_trap();
  char up[64], conn[64], ver[16], key[64], prot[128], host[64];
  NetWireUpgrade u = {header(text, "Upgrade", up, sizeof up), header(text, "Connection", conn, sizeof conn),
                      header(text, "Sec-WebSocket-Version", ver, sizeof ver),
                      header(text, "Sec-WebSocket-Key", key, sizeof key),
                      header(text, "Sec-WebSocket-Protocol", prot, sizeof prot),
                      header(text, "Host", host, sizeof host)};
  const char *why = "";
  int status = net_wire_upgrade_check(&u, &why);
  if (status != 0 && status != 400) __builtin_trap();
  if (status == 0 && strcasecmp(u.upgrade, "websocket") != 0) __builtin_trap();   /* never h2c */
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size == 0) return 0;
  if (data[0] & 1) request(data + 1, size - 1);
  else pieces(data + 1, data + size);
  return 0;
}
