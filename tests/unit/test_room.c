/* Tests of server/room/room.c: a state frame is encoded at most once per field set and tick,
 * whatever the number of distinct sets the clients ask for (all 128 of them), and what the
 * cache hands back is the frame of that set at this tick. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "codec/frame.h"
#include "room/room.h"
#include "room_fixture.h"

static double room_mono_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static Room *create(RoomStats *st) {
  char err[256];
  SimDef def = sim_default_def();
  RoomConfig cfg = {.id = "main", .clock = ROOM_REALTIME, .rate_hz = 30.0, .time_scale = 1.0, .stats = st};
  RoomHost host = silent_host();
  Room *r = room_create(&cfg, &def, &host, room_mono_now(), err, sizeof err);
  if (!r) fail_msg("%s", err);
  return r;
}

/* the field set's frame as a fresh encode at this tick would give it */
static void check_frame(Room *r, const RoomFrame *c, unsigned fields) {
  assert_int_equal(c->fields, fields);
  assert_int_equal(c->seq, room_seq(r));
  assert_true(c->len > 0);
  assert_int_equal(strlen(c->buf), (size_t)c->len);
  assert_int_equal(strstr(c->buf, ",\"macro\":") != NULL, (fields & FRAME_F_MACRO) != 0);
  assert_int_equal(strstr(c->buf, "\"cables\":") != NULL, (fields & FRAME_F_CABLES) != 0);
  assert_int_equal(strstr(c->buf, "\"solver\":") != NULL, (fields & FRAME_F_SOLVER) != 0);
}

/* every field set, asked for three times per tick in a scrambled order: one encode each */
static void test_one_encode_per_set_and_tick(void **state) {
  (void)state;
  RoomStats st = {0};
  Room *r = create(&st);
  for (int tick = 0; tick < 4; tick++) {
    double now = room_mono_now();
    room_tick(r, now, now + 0.5);
    uint64_t before = st.frames_encoded;
    for (int rep = 0; rep < 3; rep++)
      for (unsigned k = 0; k < ROOM_CACHE; k++) {
        unsigned fields = (k * 37u + (unsigned)rep * 11u) % ROOM_CACHE;   /* 37 is odd: a permutation */
        check_frame(r, room_frame(r, fields), fields);
      }
    assert_int_equal(st.frames_encoded - before, ROOM_CACHE);
  }
  room_destroy(r);
}

/* 9..32 distinct sets (more than the old 8 slots): still one encode each per tick */
static void test_more_sets_than_clients_share(void **state) {
  (void)state;
  RoomStats st = {0};
  Room *r = create(&st);
  for (unsigned n = 9; n <= 32; n += 23) {
    double now = room_mono_now();
    room_tick(r, now, now + 0.5);
    uint64_t before = st.frames_encoded;
    for (int client = 0; client < 300; client++) {
      unsigned fields = FRAME_F_ALL - (unsigned)client % n;
      check_frame(r, room_frame(r, fields), fields);
    }
    assert_int_equal(st.frames_encoded - before, n);
  }
  room_destroy(r);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_one_encode_per_set_and_tick),
    cmocka_unit_test(test_more_sets_than_clients_share),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
