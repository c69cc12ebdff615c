/* A room's host that sends nothing (test_room.c, test_room_replay.c), and a command parsed from
 * its text or the test failed (test_room_replay.c, test_apply.c). Static inline: a file that
 * leaves one out gets no warning. */
#ifndef MMSIM_ROOM_FIXTURE_H
#define MMSIM_ROOM_FIXTURE_H

#include <string.h>

#include "codec/command.h"
#include "room/room.h"
#include "testutil.h"

static inline void no_broadcast(void *user, Room *r, const char *text, size_t len) {
  (void)user, (void)r, (void)text, (void)len;
}
static inline void no_reply(void *user, void *client, const char *text, size_t len) {
  (void)user, (void)client, (void)text, (void)len;
}
static inline void no_state(void *user, Room *r, void *client, const char *id_json) {
  (void)user, (void)r, (void)client, (void)id_json;
}
static inline void no_local(void *user, Room *r, void *client, const Command *c) {
  (void)user, (void)r, (void)client, (void)c;
}

static inline RoomHost silent_host(void) { return (RoomHost){NULL, no_broadcast, no_reply, no_state, no_local}; }

static inline Command parse(const char *text) {
  static Command c;
  CommandLimits lim = codec_command_limits(1e5);
  CommandError e;
  if (codec_parse_command(text, strlen(text), &lim, &c, &e) != 0) fail_msg("%s: %s", text, e.message);
  return c;
}

#endif
