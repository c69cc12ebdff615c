/* Tests of a recorded room against its replay (server/room/room_tick.c, room_record.c and
 * apply_spatial.c's room_replay_line_spatial, as `mmsim serve --record --record-csv` and
 * `mmsim run --replay` use them): a lock-step room of the paper's scenario with the tension LP
 * fails (a 100 kN push takes the micro out of its workspace), is brought back by new gains and
 * goes on; its rows must be the replay's bit for bit however its ticks were cut, and after each
 * line of the recording the replay must be at the live room's time. The cuts are forced, not left to the machine's load: a tick whose deadline has
 * passed stops every advance after its first slice of solver steps (ssim_advance_until), a tick
 * without one runs a step whole, and the patterns mix both. With IDA and with rk4. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "codec/codec.h"
#include "codec/command.h"
#include "codec/command_record.h"
#include "room/apply.h"
#include "room/room.h"
#include "sim/spatial_sim.h"
#include "room_fixture.h"

#define MAX_ROWS 3000

typedef struct Rows {
  int n;
  double t[MAX_ROWS], p[MAX_ROWS][2][3], q[MAX_ROWS][2][4], v[MAX_ROWS][2][3], tau[MAX_ROWS][MODEL_NT];
} Rows;

static int take(void *user, const SpatialFrame *f) {
  Rows *r = user;
  if (r->n == MAX_ROWS) return -1;
  r->t[r->n] = f->t;
  memcpy(r->p[r->n], f->p, sizeof r->p[0]);
  memcpy(r->q[r->n], f->q, sizeof r->q[0]);
  memcpy(r->v[r->n], f->v, sizeof r->v[0]);
  memcpy(r->tau[r->n], f->tau, sizeof r->tau[0]);
  r->n++;
  return 0;
}

/* the paper's scenario (IDA, or rk4 at dt), rows at 60 Hz: far enough apart that the advance to a
 * row can go well for a few slices of steps before the slice that fails, and one row falls in the
 * few ms that new gains keep the micro inside its workspace */
static SimDef scenario(double rk4_dt) {
  SimDef def = sim_default_def();
  def.output_rate = 60.0;
  if (rk4_dt > 0) {
    def.method = SIM_METHOD_RK4;
    def.dt = rk4_dt;
  }
  return def;
}

/* the tick of pattern at tick number i: 1 = its deadline has passed (every advance stops after
 * one slice of steps), 0 = none (a step runs whole) */
static int cut_at(int pattern, long i) {
  switch (pattern) {
    case 0: return 0;
    case 1: return 1;
    case 2: return i % 3 == 0;
    default: return i % 7 < 2;
  }
}

#define MAX_SENDS 256

/* a live session: its rows, and after each command the lines recorded so far and the room's time */
typedef struct Live {
  const char *path;
  Rows rows;
  int n;
  long lines[MAX_SENDS];
  double t[MAX_SENDS];
} Live;

static long lines_in(const char *path) {
  FILE *f = fopen(path, "r");
  long n = 0;
  assert_non_null(f);
  for (int c; (c = fgetc(f)) != EOF;) n += c == '\n';
  fclose(f);
  return n;
}

/* one command, then ticks until the room has done it (a step is a job over ticks) */
static void send(Room *r, int pattern, long *tick, Live *lv, const char *text) {
  static int client;
  Command c = parse(text);
  room_command(r, &client, 1, 30.0, &c, 0.0, 0.0);   /* a deadline that has passed: only queued */
  do {
    int cut = cut_at(pattern, (*tick)++);
    room_tick(r, cut ? 0.0 : INFINITY, cut ? 0.0 : INFINITY);
  } while (room_busy_for(r, &client));
  assert_true(lv->n < MAX_SENDS);
  lv->lines[lv->n] = lines_in(lv->path);
  lv->t[lv->n++] = room_t(r);
}

/* the live session: the LP, a push out of the workspace, the failure, new gains from the last
 * good state, 5 ms steps until it fails again; a reset; 0.2 s more */
static void live_session(int pattern, double rk4_dt, Live *lv) {
  char err[256];
  SimDef def = scenario(rk4_dt);
  RoomStats st = {0};
  RoomConfig cfg = {.id = "main", .clock = ROOM_LOCKSTEP, .rate_hz = 30.0, .time_scale = 1.0, .stats = &st,
                    .record_path = lv->path, .scsv_row = take, .scsv_user = &lv->rows};
  RoomHost host = silent_host();
  long tick = 0;
  lv->rows.n = lv->n = 0;
  Room *r = room_create(&cfg, &def, &host, 0.0, err, sizeof err);
  if (!r) fail_msg("%s", err);
  send(r, pattern, &tick, lv, "{\"type\":\"set_resolver\",\"resolver\":\"feasible\"}");
  send(r, pattern, &tick, lv, "{\"type\":\"step\",\"dt\":0.3}");
  send(r, pattern, &tick, lv, "{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\",\"F\":[1e5,0,0]}");
  send(r, pattern, &tick, lv, "{\"type\":\"step\",\"dt\":2}");
  assert_true(room_failed(r));
  double t_fail = room_t(r);
  int rows_fail = lv->rows.n;
  send(r, pattern, &tick, lv, "{\"type\":\"clear_disturbances\"}");
  send(r, pattern, &tick, lv, "{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1e5,1e5,1e5],\"kd\":[1e7,1e7,1e7]}");
  assert_false(room_failed(r));
  for (int k = 0; k < 100 && !room_failed(r); k++) send(r, pattern, &tick, lv, "{\"type\":\"step\",\"dt\":0.005}");
  assert_true(room_failed(r));
  print_message("pattern %d: %ld ticks; failed with its last good state at t = %.9g s after %d rows, "
                "again at %.9g s after %d rows\n", pattern, tick, t_fail, rows_fail, room_t(r), lv->rows.n);
  send(r, pattern, &tick, lv, "{\"type\":\"reset\"}");
  send(r, pattern, &tick, lv, "{\"type\":\"step\",\"dt\":0.2}");
  room_destroy(r);
}

/* `mmsim run --replay`'s loop (cli_run.c) on the live session's recording: its rows into out; after
 * each line, the time the live room was at when that line was its last */
static void replay(const Live *lv, Rows *out) {
  static RecordLine rl;
  static SpatialDef sd;
  char err[512], *line = NULL;
  size_t cap = 0;
  SimDef def;
  CommandLimits lim = codec_command_limits(1e300);
  FILE *in = fopen(lv->path, "r");
  assert_non_null(in);
  ssize_t len = getline(&line, &cap, in);
  if (codec_record_parse(line, (size_t)len, &lim, &rl, &def, NULL, err, sizeof err) || rl.kind != REC_SCENARIO)
    fail_msg("line 1: %s", err);
  lim = codec_command_limits(def.force_limit);
  if (ssim_def_from_planar(&def, &sd, err, sizeof err)) fail_msg("%s", err);
  SpatialSim *sim = ssim_create(&sd, err, sizeof err);
  if (!sim) fail_msg("%s", err);
  SpatialSampler smp = {.rate_hz = def.output_rate, .row = take, .user = out};
  out->n = 0;
  room_ssampler_restart(&smp, sim);
  long lineno = 1;
  int ended = 0;
  while (!ended && (len = getline(&line, &cap, in)) > 0) {
    CommandError e;
    lineno++;
    if (codec_record_parse(line, (size_t)len, &lim, &rl, NULL, NULL, err, sizeof err)) fail_msg("line %ld: %s", lineno, err);
    if (rl.t < ssim_frame(sim)->t) fail_msg("line %ld: t = %.17g before the replay's %.17g", lineno, rl.t, ssim_frame(sim)->t);
    ended = rl.kind == REC_END;
    if (room_replay_line_spatial(sim, &smp, &rl, def.output_rate, &lim, 1, &e))
      fail_msg("line %ld failed on replay: %s", lineno, e.message[0] ? e.message : ssim_error(sim));
    for (int k = 0; k < lv->n; k++) {
      if (lv->lines[k] != lineno || (k + 1 < lv->n && lv->lines[k + 1] == lineno)) continue;
      if (ssim_frame(sim)->t != lv->t[k])
        fail_msg("after line %ld (%.60s): the replay at t = %.17g s, the live room at %.17g s", lineno, line,
                 ssim_frame(sim)->t, lv->t[k]);
    }
  }
  assert_true(ended);
  free(line);
  fclose(in);
  ssim_destroy(sim);
  codec_scenario_free(&def);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
}

static void same_rows(const Rows *a, const Rows *b) {
  for (int i = 0; i < a->n && i < b->n; i++)
    if (a->t[i] != b->t[i] || memcmp(a->p[i], b->p[i], sizeof a->p[i]) || memcmp(a->q[i], b->q[i], sizeof a->q[i]) ||
        memcmp(a->v[i], b->v[i], sizeof a->v[i]) || memcmp(a->tau[i], b->tau[i], sizeof a->tau[i]))
      fail_msg("row %d (t = %.17g vs %.17g): micro x %.17g vs %.17g, tau[4] %.17g vs %.17g", i, a->t[i], b->t[i],
               a->p[i][1][0], b->p[i][1][0], a->tau[i][4], b->tau[i][4]);
  assert_int_equal(a->n, b->n);
}

static void check_pattern(int pattern, double rk4_dt) {
  static Live live;
  static Rows again;
  char path[4200];
  const char *dir = getenv("TMPDIR");
  snprintf(path, sizeof path, "%s/mmsim_room_replay_XXXXXX", dir && dir[0] ? dir : "/tmp");
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  live.path = path;
  live_session(pattern, rk4_dt, &live);
  replay(&live, &again);
  unlink(path);
  same_rows(&live.rows, &again);
}

static void whole_steps_replay_bit_for_bit(void **state) {
  (void)state;
  check_pattern(0, 0);
}

static void every_tick_cut_replays_bit_for_bit(void **state) {
  (void)state;
  check_pattern(1, 0);
}

static void mixed_cuts_replay_bit_for_bit(void **state) {
  (void)state;
  check_pattern(2, 0);
  check_pattern(3, 0);
}

/* the paper's gains need rk4 below 79 us (docs/sim.md) */
static void rk4_replays_bit_for_bit(void **state) {
  (void)state;
  for (int pattern = 0; pattern < 4; pattern++) check_pattern(pattern, 5e-5);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(whole_steps_replay_bit_for_bit),
    cmocka_unit_test(every_tick_cut_replays_bit_for_bit),
    cmocka_unit_test(mixed_cuts_replay_bit_for_bit),
    cmocka_unit_test(rk4_replays_bit_for_bit),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
