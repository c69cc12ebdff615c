/* mmsim health [--url http://127.0.0.1:8080/healthz] [--timeout S]: GET a health endpoint over
 * plain HTTP/1.0 and exit 0 on a 200 reply — the container's HEALTHCHECK, with no curl needed. */
#include <errno.h>
#include <netdb.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "cli/cli.h"

static const char *usage_text =
    "usage: mmsim health [--url http://HOST:PORT/PATH] [--timeout S]\n"
    "GET the URL (default http://127.0.0.1:8080/healthz); exit 0 on HTTP 200, 1 otherwise.\n";

/* split http://host:port/path; 0 ok */
static int parse_url(const char *url, char *host, size_t hl, char *port, size_t pl, char *path, size_t pal) {
  if (strncmp(url, "http://", 7) != 0) return -1;
  const char *h = url + 7, *slash = strchr(h, '/'), *colon = strchr(h, ':');
  const char *hend = slash ? slash : h + strlen(h);
  if (colon && colon < hend) {
    snprintf(port, pl, "%.*s", (int)(hend - colon - 1), colon + 1);
    hend = colon;
  } else {
    snprintf(port, pl, "80");
  }
  if (hend == h || (size_t)(hend - h) >= hl) return -1;
  snprintf(host, hl, "%.*s", (int)(hend - h), h);
  snprintf(path, pal, "%s", slash ? slash : "/");
  return 0;
}

int cli_health(int argc, char **argv) {
  const char *url = "http://127.0.0.1:8080/healthz";
  double timeout = 3;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--help")) { fputs(usage_text, stdout); return 0; }
    if (!strcmp(argv[i], "--url") && i + 1 < argc) { url = argv[++i]; continue; }
    if (!strcmp(argv[i], "--timeout") && i + 1 < argc) {
      char *end;
      timeout = strtod(argv[++i], &end);
      if (*end || !(timeout > 0 && timeout < 3600)) { fprintf(stderr, "mmsim health: --timeout: expected seconds in (0, 3600)\n"); return 2; }
      continue;
    }
    fprintf(stderr, "mmsim health: unknown option '%s'\n%s", argv[i], usage_text);
    return 2;
  }
  char host[256], port[16], path[1024];
  if (parse_url(url, host, sizeof host, port, sizeof port, path, sizeof path) != 0) {
    fprintf(stderr, "mmsim health: --url: expected http://HOST[:PORT]/PATH\n");
    return 2;
  }
  struct addrinfo hints = {0}, *ai = NULL;
  hints.ai_socktype = SOCK_STREAM;
  if (getaddrinfo(host, port, &hints, &ai) != 0 || !ai) { fprintf(stderr, "mmsim health: cannot resolve %s\n", host); return 1; }
  int fd = socket(ai->ai_family, ai->ai_socktype, ai->ai_protocol);
  int ok = fd >= 0 && connect(fd, ai->ai_addr, ai->ai_addrlen) == 0;
  freeaddrinfo(ai);
  if (!ok) { fprintf(stderr, "mmsim health: cannot connect to %s:%s: %s\n", host, port, strerror(errno)); if (fd >= 0) close(fd); return 1; }
  char req[1400];
  int n = snprintf(req, sizeof req, "GET %s HTTP/1.0\r\nHost: %s\r\n\r\n", path, host);
  if (write(fd, req, (size_t)n) != n) { close(fd); fprintf(stderr, "mmsim health: write failed\n"); return 1; }
  char buf[4096];
  size_t got = 0;
  struct pollfd pfd = {.fd = fd, .events = POLLIN};
  while (got < sizeof buf - 1 && poll(&pfd, 1, (int)(timeout * 1000)) == 1) {
    ssize_t r = read(fd, buf + got, sizeof buf - 1 - got);
    if (r <= 0) break;
    got += (size_t)r;
  }
  close(fd);
  buf[got] = '\0';
  int status = 0;
  if (sscanf(buf, "HTTP/%*d.%*d %d", &status) != 1) { fprintf(stderr, "mmsim health: no HTTP reply\n"); return 1; }
  char *body = strstr(buf, "\r\n\r\n");
  printf("%d %s\n", status, body ? body + 4 : "");
  return status == 200 ? 0 : 1;
}
