/* Lock-step bench client (issue 12): one websocket client on loopback creates a lock-step room
 * on the paper scenario, joins it and steps it with dt = 10 ms as fast as the replies come
 * (send step, read until the state carrying the step's id; a reset every 14 s of simulated
 * time, not counted, as the run holds at its 15 s), for SECONDS of wall time. Prints
 * one JSON line: round trips, round trips per second, p50/p99 round trip (ms), final t.
 * A plain blocking socket and a hand-made RFC 6455 client: nothing between the bench and the
 * server's own latency. SCENARIO (default paper) names another file of the server's scenario
 * folder, e.g. lar-spatial for a spatial room.
 *   usage: lockstep_client PORT SECONDS [SCENARIO] */
#define _GNU_SOURCE   /* memmem */
#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

static int fd;
static char rx[1 << 20];
static size_t rx_len;

static double mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what) {
  fprintf(stderr, "lockstep_client: %s\n", what);
  exit(1);
}

static void send_all(const void *p, size_t n) {
  const char *c = p;
  while (n > 0) {
    ssize_t w = write(fd, c, n);
    if (w <= 0) die("write failed");
    c += w;
    n -= (size_t)w;
  }
}

/* one masked text frame */
static void send_text(const char *text) {
  size_t n = strlen(text);
  unsigned char head[8], mask[4] = {0x12, 0x34, 0x56, 0x78};
  size_t h = 0;
  head[h++] = 0x81;
  if (n < 126) {
    head[h++] = (unsigned char)(0x80 | n);
  } else {
    head[h++] = 0x80 | 126;
    head[h++] = (unsigned char)(n >> 8);
    head[h++] = (unsigned char)n;
  }
  char buf[1024];
  if (n > sizeof buf) die("message too long");
  for (size_t i = 0; i < n; i++) buf[i] = (char)(text[i] ^ mask[i % 4]);
  send_all(head, h);
  send_all(mask, 4);
  send_all(buf, n);
}

static void fill(void) {
  if (rx_len == sizeof rx) die("message too large");
  ssize_t r = read(fd, rx + rx_len, sizeof rx - rx_len);
  if (r <= 0) die("connection closed");
  rx_len += (size_t)r;
}

/* the next text message (unfragmented, unmasked from the server), NUL-terminated in msg */
static void recv_text(char *msg, size_t cap) {
  for (;;) {
    while (rx_len < 2) fill();
    size_t len = rx[1] & 0x7f, h = 2;
    if (len == 126) {
      while (rx_len < 4) fill();
      len = ((size_t)(unsigned char)rx[2] << 8) | (unsigned char)rx[3];
      h = 4;
    } else if (len == 127) {
      die("frame too long");
    }
    while (rx_len < h + len) fill();
    int op = rx[0] & 0x0f;
    if (op == 1 && len < cap) {
      memcpy(msg, rx + h, len);
      msg[len] = '\0';
    }
    memmove(rx, rx + h + len, rx_len - h - len);
    rx_len -= h + len;
    if (op == 1) return;
  }
}

/* read until a message containing all of the needles */
static void wait_for(char *msg, size_t cap, const char *a, const char *b) {
  do recv_text(msg, cap);
  while (!strstr(msg, a) || (b && !strstr(msg, b)));
}

static int cmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int main(int argc, char **argv) {
  const char *scenario = argc == 4 ? argv[3] : "paper";
  if (argc != 3 && argc != 4) {
    fprintf(stderr, "usage: lockstep_client PORT SECONDS [SCENARIO]\n");
    return 2;
  }
  for (const char *c = scenario; *c; c++)
    if (!(*c == '-' || *c == '_' || (*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9'))) die("bad scenario name");
  int port = atoi(argv[1]);
  double seconds = atof(argv[2]);
  struct sockaddr_in a = {.sin_family = AF_INET, .sin_port = htons((uint16_t)port)};
  inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
  fd = socket(AF_INET, SOCK_STREAM, 0);
  int one = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  if (connect(fd, (struct sockaddr *)&a, sizeof a) != 0) die("cannot connect");
  char req[512];
  snprintf(req, sizeof req,
           "GET /ws HTTP/1.1\r\nHost: 127.0.0.1:%d\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
           "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
           "Sec-WebSocket-Protocol: mmsim.v1\r\n\r\n", port);
  send_all(req, strlen(req));
  char *end;
  while (!(end = memmem(rx, rx_len, "\r\n\r\n", 4))) fill();
  if (strncmp(rx, "HTTP/1.1 101", 12) != 0) die("handshake refused");
  size_t hl = (size_t)(end + 4 - rx);
  memmove(rx, rx + hl, rx_len - hl);
  rx_len -= hl;

  static char msg[1 << 16];
  wait_for(msg, sizeof msg, "\"hello\"", NULL);
  snprintf(req, sizeof req, "{\"type\":\"create_room\",\"id\":\"c\",\"scenario\":\"%s\",\"clock\":\"lockstep\"}",
           scenario);
  send_text(req);
  wait_for(msg, sizeof msg, "\"id\":\"c\"", NULL);
  char *room = strstr(msg, "\"room\":\"");
  if (!room) die(msg);
  char rid[40];
  sscanf(room + 8, "%39[^\"]", rid);
  snprintf(req, sizeof req, "{\"type\":\"join_room\",\"id\":\"j\",\"room\":\"%s\"}", rid);
  send_text(req);
  wait_for(msg, sizeof msg, "\"hello\"", "lockstep");
  send_text("{\"type\":\"subscribe\",\"id\":\"s\",\"rate_hz\":1,\"fields\":[\"macro\",\"micro\"]}");
  wait_for(msg, sizeof msg, "\"id\":\"s\"", NULL);

  size_t cap = 1 << 22, n = 0;
  double *rtt = malloc(cap * sizeof *rtt);
  double t0 = mono(), t_end = t0 + seconds, last_t = 0;
  while (mono() < t_end && n < cap) {
    char id[32], cmd[96];
    if (n > 0 && n % 1400 == 0) {
      /* the run holds at its 15 s: back to t = 0 (not counted) */
      send_text("{\"type\":\"reset\",\"id\":\"r\"}");
      wait_for(msg, sizeof msg, "\"id\":\"r\"", NULL);
    }
    snprintf(id, sizeof id, "\"id\":%zu}", n + 1);
    snprintf(cmd, sizeof cmd, "{\"type\":\"step\",\"id\":%zu,\"dt\":0.01}", n + 1);
    double s = mono();
    send_text(cmd);
    wait_for(msg, sizeof msg, "\"type\":\"state\"", id);
    rtt[n++] = mono() - s;
    char *t = strstr(msg, "\"t\":");
    if (t) last_t = atof(t + 4);
    if (strstr(msg, "\"type\":\"error\"")) die(msg);
  }
  double wall = mono() - t0;
  snprintf(req, sizeof req, "{\"type\":\"close_room\",\"id\":\"x\",\"room\":\"%s\"}", rid);
  send_text(req);
  wait_for(msg, sizeof msg, "\"id\":\"x\"", NULL);
  qsort(rtt, n, sizeof *rtt, cmp);
  printf("{\"round_trips\":%zu,\"per_s\":%.0f,\"rtt_p50_ms\":%.3f,\"rtt_p99_ms\":%.3f,\"t\":%.4f}\n", n,
         (double)n / wall, 1e3 * rtt[n / 2], 1e3 * rtt[(size_t)(0.99 * (double)n)], last_t);
  free(rtt);
  close(fd);
  return 0;
}
