/* The session recording of `mmsim serve --record FILE`: the scenario, every accepted command
 * that changes the simulation at the sim time it took effect, solver failures and the end
 * (lines of codec/command_record.h), each flushed as it is written. A write that fails (a full
 * disk) is reported on stderr and in /metrics, and the recording stops; the server goes on. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "codec/codec.h"
#include "codec/command_record.h"
#include "net/net_internal.h"

#define LINE_MAX_BYTES (2 * FRAME_MSG_MAX)

static void failed(NetServer *n, int which, const char *what, int err) {
  n->stats.record_errors[which]++;
  if (which == 0) n->rec_failed = 1;
  fprintf(stderr, "mmsim: %s: %s; recording stopped, the simulation goes on\n", what,
          err ? strerror(err) : "write failed");
  fflush(stderr);
}

static void put_line(NetServer *n, const char *line, size_t len) {
  if (!n->rec || n->rec_failed) return;
  errno = 0;
  if (fwrite(line, 1, len, n->rec) != len || fflush(n->rec) != 0) {
    char what[PATH_MAX + 32];
    snprintf(what, sizeof what, "--record '%s': writing failed", n->rec_path);
    failed(n, 0, what, errno);
  }
}

int net_record_open(NetServer *n, const char *path, char *err, size_t errlen) {
  snprintf(n->rec_path, sizeof n->rec_path, "%s", path);
  if (!(n->rec = fopen(path, "w"))) {
    snprintf(err, errlen, "--record '%s': cannot open: %s", path, strerror(errno));
    return -1;
  }
  /* the scenario line from the running definition: the caller made it canonical */
  SimDef canon;
  char msg[512];
  char *line = codec_record_scenario(sim_def(n->sim), &canon, msg, sizeof msg);
  if (!line) {
    snprintf(err, errlen, "--record: %s", msg);
    return -1;
  }
  codec_scenario_free(&canon);
  put_line(n, line, strlen(line));    /* a write failure is reported, and the server serves on */
  free(line);
  return 0;
}

void net_record_command(NetServer *n, double t, const Command *c, int end_of_run) {
  static char line[LINE_MAX_BYTES];    /* off the stack; one service thread */
  if (!n->rec || n->rec_failed) return;
  int len = codec_record_command(line, sizeof line, t, c, end_of_run);
  if (len < 0) {
    failed(n, 0, "--record: a command does not fit a line", 0);
    return;
  }
  put_line(n, line, (size_t)len);
}

void net_record_failure(NetServer *n, double t, const char *message) {
  static char line[LINE_MAX_BYTES];
  if (!n->rec || n->rec_failed) return;
  int len = codec_record_failure(line, sizeof line, t, message);
  if (len > 0) put_line(n, line, (size_t)len);
}

void net_record_close(NetServer *n, double t) {
  char line[128];
  if (!n->rec) return;
  int len = codec_record_end(line, sizeof line, t);
  if (len > 0) put_line(n, line, (size_t)len);
  if (fclose(n->rec) != 0 && !n->rec_failed) {
    char what[PATH_MAX + 32];
    snprintf(what, sizeof what, "--record '%s': closing failed", n->rec_path);
    failed(n, 0, what, errno);
  }
  n->rec = NULL;
}

void net_record_csv_failed(NetServer *n) {
  failed(n, 1, "--record-csv: writing a row failed", errno);
}
