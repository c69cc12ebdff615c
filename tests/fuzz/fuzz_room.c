/* libFuzzer target: what a client sends a room, past the parser: a lock-step room of one of
 * three shipped scenarios (the first byte picks the paper's short form, the LAR or the 3-body
 * chain), then the rest, line by line, each line one message through codec_parse_command and
 * room_command, as the server hands them over; then ticks until they are done, the state frame
 * of every field set, hello and the get_scenario reply. Nothing a client sends may crash the
 * room, whatever the order (steps are capped at 0.2 s and 10 frames so that an input stays
 * fast). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/command.h"
#include "room/room.h"

#ifndef MMSIM_TREE
#define MMSIM_TREE "."
#endif
#define MAX_LINES 8

static int verbose;   /* MMSIM_FUZZ_VERBOSE set: the replies and parse errors on stderr (to read an input) */

static void no_broadcast(void *user, Room *r, const char *text, size_t len) { (void)user, (void)r, (void)text, (void)len; }
static void reply(void *user, void *client, const char *text, size_t len) {
  (void)user, (void)client;
  if (verbose) fprintf(stderr, "reply: %.*s\n", (int)(len > 300 ? 300 : len), text);
}
static void no_state(void *user, Room *r, void *client, const char *id) { (void)user, (void)r, (void)client, (void)id; }
static void no_local(void *user, Room *r, void *client, const Command *c) { (void)user, (void)r, (void)client, (void)c; }

static SimDef paper;
static SpatialDef lar, chain;

static void load(void) {
  char err[1024];
  if (codec_load_scenario_file(MMSIM_TREE "/scenarios/paper.json", &paper, err, sizeof err) ||
      codec_load_spatial_scenario_file(MMSIM_TREE "/scenarios/lar-spatial.json", &lar, err, sizeof err) ||
      codec_load_spatial_scenario_file(MMSIM_TREE "/scenarios/chain-3.json", &chain, err, sizeof err)) {
    fprintf(stderr, "fuzz_room: %s\n", err);
    abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static int loaded;
  static Command cmd;
  static RoomStats stats;
  char err[1024];
  if (!loaded) load(), loaded = 1, verbose = getenv("MMSIM_FUZZ_VERBOSE") != NULL;
  if (size < 1) return 0;
  RoomHost host = {NULL, no_broadcast, reply, no_state, no_local};
  RoomConfig cfg = {.id = "main", .clock = ROOM_LOCKSTEP, .rate_hz = 30, .time_scale = 1, .stats = &stats};
  int pick = data[0] % 3, client = 0;
  Room *r = pick == 0 ? room_create(&cfg, &paper, &host, room_mono(), err, sizeof err)
                      : room_create_spatial(&cfg, pick == 1 ? &lar : &chain, &host, room_mono(), err, sizeof err);
  if (!r) {
    fprintf(stderr, "fuzz_room: %s\n", err);
    abort();
  }
  CommandLimits lim = *room_limits(r);
  lim.step_dt_max = 0.2;
  lim.step_n_max = 10;
  const char *p = (const char *)data + 1, *end = (const char *)data + size;
  for (int k = 0; k < MAX_LINES && p < end; k++) {
    const char *nl = memchr(p, '\n', (size_t)(end - p));
    size_t len = (size_t)((nl ? nl : end) - p);
    CommandError e;
    if (codec_parse_command(p, len, &lim, &cmd, &e) == 0) {
      if (!codec_command_is_room_request(cmd.type)) room_command(r, &client, 1, 30.0, &cmd, room_mono(), room_mono() + 1);
      codec_command_release(&cmd);
    } else if (verbose) {
      fprintf(stderr, "parse: %s\n", e.message);
    }
    p += len + (nl != NULL);
  }
  for (int k = 0; k < 1000 && (k == 0 || room_busy_for(r, &client)); k++) room_tick(r, room_mono(), room_mono() + 1);
  for (unsigned f = 0; f <= FRAME_F_ALL; f++) (void)room_frame(r, f);
  static char hello[FRAME_MSG_MAX];
  (void)room_hello(r, hello, sizeof hello, "mmsim", 1);
  free(room_scenario_reply(r, "1", err, sizeof err));
  room_destroy(r);
  return 0;
}
