/* The recording of a room (`mmsim serve --record`): the scenario, every accepted command that
 * changes the simulation at the sim time it took effect, restarts at the end of a run, solver
 * failures and the end (lines of codec/command_record.h), each flushed as it is written. A
 * write that fails (a full disk) is reported on stderr and in /metrics, and the recording
 * stops; the room goes on. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include "codec/codec.h"
#include "codec/command_record.h"
#include "room/room_internal.h"

#define LINE_MAX_BYTES (2 * FRAME_MSG_MAX)

static void failed(Room *r, int which, const char *what, int err) {
  r->st->record_errors[which]++;
  if (which == 0) r->rec_failed = 1;
  fprintf(stderr, "mmsim: room %s: %s: %s; recording stopped, the simulation goes on\n", r->cfg.id,
          what, err ? strerror(err) : "write failed");
  fflush(stderr);
}

static void put_line(Room *r, const char *line, size_t len) {
  if (!r->rec || r->rec_failed) return;
  errno = 0;
  if (fwrite(line, 1, len, r->rec) != len || fflush(r->rec) != 0) {
    char what[PATH_MAX + 32];
    snprintf(what, sizeof what, "--record '%s': writing failed", r->rec_path);
    failed(r, 0, what, errno);
  }
}

int room_record_open(Room *r, const char *path, const char *scenario_line, char *err, size_t errlen) {
  snprintf(r->rec_path, sizeof r->rec_path, "%s", path);
  if (!(r->rec = fopen(path, "w"))) {
    snprintf(err, errlen, "--record '%s': cannot open: %s", path, strerror(errno));
    return -1;
  }
  put_line(r, scenario_line, strlen(scenario_line));    /* a write failure is reported, and the room goes on */
  return 0;
}

void room_record_command(Room *r, double t, const Command *c) {
  static char line[LINE_MAX_BYTES];    /* off the stack; rooms are served by one thread */
  if (!r->rec || r->rec_failed) return;
  int len = codec_record_command(line, sizeof line, t, c, 0);
  if (len < 0) {
    failed(r, 0, "--record: a command does not fit a line", 0);
    return;
  }
  put_line(r, line, (size_t)len);
}

void room_record_restart(Room *r, double t) {
  char line[128];
  if (!r->rec || r->rec_failed) return;
  int len = codec_record_restart(line, sizeof line, t);
  if (len > 0) put_line(r, line, (size_t)len);
}

void room_record_failure(Room *r, double t, const char *message) {
  static char line[LINE_MAX_BYTES];
  if (!r->rec || r->rec_failed) return;
  int len = codec_record_failure(line, sizeof line, t, message);
  if (len > 0) put_line(r, line, (size_t)len);
}

void room_record_close(Room *r, double t) {
  char line[128];
  if (!r->rec) return;
  int len = codec_record_end(line, sizeof line, t);
  if (len > 0) put_line(r, line, (size_t)len);
  if (fclose(r->rec) != 0 && !r->rec_failed) {
    char what[PATH_MAX + 32];
    snprintf(what, sizeof what, "--record '%s': closing failed", r->rec_path);
    failed(r, 0, what, errno);
  }
  r->rec = NULL;
}

void room_record_csv_failed(Room *r) {
  failed(r, 1, "--record-csv: writing a row failed", errno);
}
