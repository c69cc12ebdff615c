/* Load client for the fan-out bench (bench/run-bench.sh): N websocket clients of protocol
 * mmsim.v1 on one lws context, each reading every state frame at the server's default rate,
 * plus M commanding clients that each send RATE commands a second (set_time_scale, flipping
 * between 1 and 0.9999: applied at the server's next tick like every command that changes the
 * simulation, without disturbing the run). Measures frames received, each frame's age
 * (receipt time minus the frame's wall_time: same host, same clock), the real-time factor the
 * frames report, and each command's round trip (sent to its ack). Prints one JSON line.
 * With SETS > 0 each watcher first subscribes at HZ to one of SETS distinct field sets
 * (watcher i: every field but the bits of i % SETS), so the server encodes SETS frames a tick.
 * Loopback only; bounded in time.
 *   usage: fanout_client PORT N SECONDS [M RATE [SETS HZ]]   (default M = 5, RATE = 10, SETS = 0) */
#include <libwebsockets.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define AGE_BUCKET_US 100
#define AGE_BUCKETS 20000             /* 2 s */
#define MSG_MAX 16384
#define INFLIGHT 256                  /* commands of one commander awaiting their ack */

typedef struct Client {
  struct lws *wsi;
  int idx;
  int up, gone;
  long frames;                        /* inside the measurement window */
  long skipped;                       /* last "skipped" it was told */
  int due;                            /* commander: a command waits for WRITEABLE */
  long next_id;
  double sent[INFLIGHT];              /* commander: send time by id % INFLIGHT, 0 = none */
  size_t len;
  char buf[MSG_MAX];
} Client;

typedef struct Hist {
  long b[AGE_BUCKETS + 1];
  long n;
  double max;
} Hist;

static struct {
  struct lws_context *ctx;
  int port, n, m, seconds, connected, failed, done;
  double rate;                        /* commands per second and commander */
  int sets;                           /* distinct subscriptions of the watchers, 0 = none */
  double sub_hz;                      /* their rate */
  Client *c;                          /* n watchers, then m commanders */
  double t_start, t_end;              /* measurement window, CLOCK_REALTIME s */
  Hist age, rtt;
  double sim0, wall0, sim1, wall1;    /* client 0: last t, first and last wall_time, sim s elapsed */
  double rtf_min;
  int next_connect;
  long commands, acks, errors;
  lws_sorted_usec_list_t sul_connect, sul_command, sul_end;
} B;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double num_after(const char *buf, const char *key, double dflt) {
  const char *p = strstr(buf, key);
  return p ? strtod(p + strlen(key), NULL) : dflt;
}

static void hist_add(Hist *h, double s) {
  int b = (int)(s * 1e6 / AGE_BUCKET_US);
  h->b[b < 0 ? 0 : b > AGE_BUCKETS ? AGE_BUCKETS : b]++;
  h->n++;
  if (s > h->max) h->max = s;
}

static void on_message(Client *c) {
  c->buf[c->len] = '\0';
  double now = now_s();
  if (c->idx >= B.n) {
    /* a commander: the round trip of its command */
    int ack = strncmp(c->buf, "{\"type\":\"ack\"", 13) == 0;
    if (!ack && strncmp(c->buf, "{\"type\":\"error\"", 15) != 0) return;
    long id = (long)num_after(c->buf, "\"id\":", -1);
    if (id < 0) return;
    double *sent = &c->sent[id % INFLIGHT];
    if (*sent > 0 && *sent >= B.t_start && now <= B.t_end) {
      hist_add(&B.rtt, now - *sent);
      if (ack) B.acks++;
      else B.errors++;
    }
    *sent = 0;
    return;
  }
  if (strncmp(c->buf, "{\"type\":\"state\"", 15) != 0) return;
  if (now < B.t_start || now > B.t_end) return;
  double wall = num_after(c->buf, "\"wall_time\":", now);
  hist_add(&B.age, now - wall);
  c->frames++;
  c->skipped = (long)num_after(c->buf, "\"skipped\":", 0);
  if (c->idx == 0) {
    double t = num_after(c->buf, "\"t\":", 0), rtf = num_after(c->buf, "\"rtf\":", 0);
    double scale = num_after(c->buf, "\"time_scale\":", 0);
    /* simulated time elapsed, across restarts of the run (t jumps back to ~0) */
    if (B.wall0 == 0) B.wall0 = wall;
    else B.sim1 += t >= B.sim0 ? t - B.sim0 : t;
    B.sim0 = t;
    B.wall1 = wall;
    if (rtf < B.rtf_min) B.rtf_min = rtf;
    (void)scale;
  }
}

static int callback(struct lws *wsi, enum lws_callback_reasons reason, void *user, void *in,
                    size_t len) {
  Client *c = user;
  switch (reason) {
    case LWS_CALLBACK_CLIENT_ESTABLISHED:
      c->up = 1;
      B.connected++;
      if (c->idx < B.n && B.sets > 0) {
        c->due = 1;
        lws_callback_on_writable(wsi);
      }
      break;
    case LWS_CALLBACK_CLIENT_CONNECTION_ERROR:
      fprintf(stderr, "fanout_client: client %d: %s\n", c ? c->idx : -1, in ? (const char *)in : "error");
      B.failed++;
      if (c) c->gone = 1;
      break;
    case LWS_CALLBACK_CLIENT_CLOSED:
      if (c) c->gone = 1;
      break;
    case LWS_CALLBACK_CLIENT_RECEIVE:
      if (c->len + len >= MSG_MAX) c->len = 0;   /* not ours to judge; drop it */
      memcpy(c->buf + c->len, in, len);
      c->len += len;
      if (lws_is_final_fragment(wsi) && lws_remaining_packet_payload(wsi) == 0) {
        on_message(c);
        c->len = 0;
      }
      break;
    case LWS_CALLBACK_CLIENT_WRITEABLE:
      if (c->idx < B.n && c->due) {
        static const char *const names[] = {"macro", "micro", "desired", "error", "cables",
                                            "disturbance", "solver"};
        char msg[LWS_PRE + 256], *p = msg + LWS_PRE;
        unsigned fields = 127u - (unsigned)(c->idx % B.sets);
        int n = snprintf(p, 256, "{\"type\":\"subscribe\",\"rate_hz\":%g,\"fields\":[", B.sub_hz);
        for (int b = 0, first = 1; b < 7; b++)
          if (fields & (1u << b)) {
            n += snprintf(p + n, 256 - (size_t)n, "%s\"%s\"", first ? "" : ",", names[b]);
            first = 0;
          }
        n += snprintf(p + n, 256 - (size_t)n, "]}");
        c->due = 0;
        if (lws_write(wsi, (unsigned char *)p, (size_t)n, LWS_WRITE_TEXT) < n) return -1;
      } else if (c->idx >= B.n && c->due) {
        unsigned char msg[LWS_PRE + 128];
        long id = c->next_id++;
        int n = snprintf((char *)msg + LWS_PRE, 128,
                         "{\"type\":\"set_time_scale\",\"id\":%ld,\"time_scale\":%s}", id,
                         id % 2 ? "0.9999" : "1");
        c->due = 0;
        c->sent[id % INFLIGHT] = now_s();
        if (lws_write(wsi, msg + LWS_PRE, (size_t)n, LWS_WRITE_TEXT) < n) return -1;
        B.commands++;
      }
      break;
    default:
      break;
  }
  return 0;
}

static const struct lws_protocols protocols[] = {
  {"mmsim.v1", callback, 0, MSG_MAX, 0, NULL, 0},
  {NULL, NULL, 0, 0, 0, NULL, 0}
};

static void connect_one(int i) {
  struct lws_client_connect_info ci;
  memset(&ci, 0, sizeof ci);
  ci.context = B.ctx;
  ci.address = "127.0.0.1";
  ci.port = B.port;
  ci.path = "/ws";
  ci.host = "127.0.0.1";
  ci.origin = "127.0.0.1";
  ci.protocol = "mmsim.v1";
  ci.userdata = &B.c[i];
  ci.pwsi = &B.c[i].wsi;
  B.c[i].idx = i;
  if (!lws_client_connect_via_info(&ci)) B.failed++;
}

/* 50 connections every 20 ms, so the listen backlog never overflows */
static void connect_some(lws_sorted_usec_list_t *sul) {
  (void)sul;
  int total = B.n + B.m;
  for (int k = 0; k < 50 && B.next_connect < total; k++) connect_one(B.next_connect++);
  if (B.next_connect < total) lws_sul_schedule(B.ctx, 0, &B.sul_connect, connect_some, 20000);
}

/* RATE times a second: every commander sends one command (spread over the period) */
static void command(lws_sorted_usec_list_t *sul) {
  (void)sul;
  static long round;
  double now = now_s();
  if (now > B.t_start - 0.5 && now < B.t_end - 0.5) {
    Client *cmd = &B.c[B.n + round % B.m];
    if (cmd->up && !cmd->gone) {
      cmd->due = 1;
      lws_callback_on_writable(cmd->wsi);
    }
  }
  round++;
  lws_sul_schedule(B.ctx, 0, &B.sul_command, command, (lws_usec_t)(1e6 / (B.rate * B.m)));
}

static void end_run(lws_sorted_usec_list_t *sul) {
  (void)sul;
  B.done = 1;
}

static double pct(const Hist *h, double p) {
  long want = (long)ceil(p * (double)h->n), acc = 0;
  for (int b = 0; b <= AGE_BUCKETS; b++) {
    acc += h->b[b];
    if (acc >= want && want > 0) return (b + 0.5) * AGE_BUCKET_US * 1e-6;
  }
  return 0;
}

int main(int argc, char **argv) {
  if (argc != 4 && argc != 6 && argc != 8) {
    fprintf(stderr, "usage: fanout_client PORT N SECONDS [M RATE [SETS HZ]]\n");
    return 2;
  }
  B.port = atoi(argv[1]);
  B.n = atoi(argv[2]);
  B.seconds = atoi(argv[3]);
  B.m = argc >= 6 ? atoi(argv[4]) : 5;
  B.rate = argc >= 6 ? atof(argv[5]) : 10.0;
  B.sets = argc == 8 ? atoi(argv[6]) : 0;
  B.sub_hz = argc == 8 ? atof(argv[7]) : 30.0;
  if (B.port <= 0 || B.n <= 0 || B.seconds < 3 || B.m < 1 || B.m > 1000 || !(B.rate > 0 && B.rate <= 1000) ||
      B.sets < 0 || B.sets > 127 || !(B.sub_hz >= 1 && B.sub_hz <= 120)) {
    fprintf(stderr, "fanout_client: bad arguments\n");
    return 2;
  }
  B.c = calloc((size_t)B.n + (size_t)B.m, sizeof *B.c);
  if (!B.c) return 1;
  B.rtf_min = 1e9;

  struct lws_context_creation_info info;
  memset(&info, 0, sizeof info);
  info.port = CONTEXT_PORT_NO_LISTEN;
  info.protocols = protocols;
  info.fd_limit_per_thread = (unsigned)(B.n + B.m + 64);
  lws_set_log_level(LLL_ERR, NULL);
  B.ctx = lws_create_context(&info);
  if (!B.ctx) return 1;

  double t0 = now_s();
  lws_sul_schedule(B.ctx, 0, &B.sul_connect, connect_some, 1);
  /* wait for everyone (at most 10 s), then 1 s of warm-up, then measure */
  while (B.connected + B.failed < B.n + B.m && now_s() - t0 < 10.0)
    if (lws_service(B.ctx, 0) < 0) break;
  B.t_start = now_s() + 1.0;
  B.t_end = B.t_start + B.seconds;
  lws_sul_schedule(B.ctx, 0, &B.sul_command, command, 1);
  lws_sul_schedule(B.ctx, 0, &B.sul_end, end_run, (lws_usec_t)((B.t_end - now_s() + 0.2) * 1e6));
  while (!B.done)
    if (lws_service(B.ctx, 0) < 0) break;

  long total = 0, fmin = -1, fmax = 0, skipped = 0;
  int gone = 0, up = 0;
  for (int i = 0; i < B.n; i++) {
    total += B.c[i].frames;
    if (fmin < 0 || B.c[i].frames < fmin) fmin = B.c[i].frames;
    if (B.c[i].frames > fmax) fmax = B.c[i].frames;
    skipped += B.c[i].skipped;
    gone += B.c[i].gone;
    up += B.c[i].up;
  }
  double span = B.t_end - B.t_start;
  double sim_rate = B.wall1 > B.wall0 ? B.sim1 / (B.wall1 - B.wall0) : 0;
  printf("{\"clients\":%d,\"connected\":%d,\"failed\":%d,\"closed\":%d,\"seconds\":%.1f,"
         "\"frames\":%ld,\"frames_per_s\":%.1f,\"client_hz_min\":%.2f,\"client_hz_max\":%.2f,"
         "\"skipped\":%ld,\"age_p50_ms\":%.2f,\"age_p99_ms\":%.2f,\"age_max_ms\":%.2f,"
         "\"sim_s_per_wall_s\":%.4f,\"rtf_min\":%.3f,\"commanders\":%d,\"command_rate\":%g,"
         "\"commands\":%ld,\"acks\":%ld,\"errors\":%ld,\"rtt_p50_ms\":%.2f,\"rtt_p99_ms\":%.2f,"
         "\"rtt_max_ms\":%.2f}\n",
         B.n, up, B.failed, gone, span, total, (double)total / span, (double)fmin / span,
         (double)fmax / span, skipped, 1e3 * pct(&B.age, 0.5), 1e3 * pct(&B.age, 0.99), 1e3 * B.age.max,
         sim_rate, B.rtf_min > 1e8 ? 0 : B.rtf_min, B.m, B.rate, B.commands, B.acks, B.errors,
         1e3 * pct(&B.rtt, 0.5), 1e3 * pct(&B.rtt, 0.99), 1e3 * B.rtt.max);
  lws_context_destroy(B.ctx);
  free(B.c);
  return B.failed ? 1 : 0;
}
