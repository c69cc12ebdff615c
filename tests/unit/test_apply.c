/* Tests of server/room/apply_spatial.c on a room of the short form (the paper's scenario on the
 * generic model, room_apply_short): the rows a sampler hands over depend only on the commands
 * and their times, not on how the advance was chopped (the server's ticks vs a replay's straight
 * runs), bit for bit; rows come at k / rate, before the commands of that time, and start over at
 * t = 0 after a reset; refused commands change nothing. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "codec/command.h"
#include "room/apply.h"
#include "sim/spatial_sim.h"
#include "room_fixture.h"

#define MAX_ROWS 4000

typedef struct Rows {
  int n;
  double t[MAX_ROWS], q[MAX_ROWS][6], tau[MAX_ROWS][MODEL_NT];
} Rows;

/* x, y and q's z of bodies 0 and 1, and the tensions */
static int take(void *user, const SpatialFrame *f) {
  Rows *r = user;
  if (r->n == MAX_ROWS) return -1;
  r->t[r->n] = f->t;
  for (int j = 0; j < 2; j++) {
    r->q[r->n][3 * j] = f->p[j][0];
    r->q[r->n][3 * j + 1] = f->p[j][1];
    r->q[r->n][3 * j + 2] = f->q[j][3];
  }
  memcpy(r->tau[r->n], f->tau, sizeof r->tau[0]);
  r->n++;
  return 0;
}

/* the paper's default scenario as a room of the short form runs it */
static SpatialSim *create(void) {
  static SpatialDef sd;
  char err[256];
  SimDef def = sim_default_def();
  if (ssim_def_from_planar(&def, &sd, err, sizeof err)) fail_msg("%s", err);
  SpatialSim *s = ssim_create(&sd, err, sizeof err);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
  if (!s) fail_msg("%s", err);
  return s;
}

static int advance(SpatialSampler *smp, SpatialSim *s, double t) { return room_ssampler_advance_until(smp, s, t, INFINITY); }

/* a session: commands at fixed times; chunked = advance in uneven pieces like server ticks */
static void session(Rows *rows, int chunked) {
  static const struct { double t; const char *cmd; } script[] = {
    {0.0, "{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[2e5,2e5,2e5],\"kd\":[1e4,1e4,1e4]}"},
    {0.4137, "{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\",\"F\":[20,0,0],\"duration\":0.3}"},
    {0.9, "{\"type\":\"step\",\"dt\":0.0123}"},
    {1.2345678, "{\"type\":\"set_resolver\",\"resolver\":\"feasible\"}"},
    {1.5, "{\"type\":\"set_trajectory\",\"relative\":true,\"waypoints\":[{\"t\":0,\"macro\":{\"x\":0.1,\"y\":0,\"phi_deg\":0}},"
          "{\"t\":0.5,\"macro\":{\"x\":0.2,\"y\":0.1,\"phi_deg\":1}}]}"},
    {2.0, "{\"type\":\"reset\"}"},
    {0.25, "{\"type\":\"clear_disturbances\"}"},
    {0.61, "{\"type\":\"pause\"}"},
  };
  static const double end_t = 1.0;
  uint64_t rng = 42;
  SpatialSim *sim = create();
  SpatialSampler smp = {.rate_hz = 100.0, .row = take, .user = rows};
  CommandLimits lim = codec_command_limits(1e5);
  rows->n = 0;
  room_ssampler_restart(&smp, sim);
  for (size_t i = 0; i <= sizeof script / sizeof script[0]; i++) {
    double t = i < sizeof script / sizeof script[0] ? script[i].t : end_t;
    const SpatialFrame *f = ssim_frame(sim);
    if (chunked)
      while (f->t < t) assert_int_equal(advance(&smp, sim, fmin(t, f->t + test_uniform(&rng, 1e-4, 0.07))), 0);
    assert_int_equal(advance(&smp, sim, t), 0);
    if (i == sizeof script / sizeof script[0]) break;
    Command c = parse(script[i].cmd);
    CommandApplied a;
    CommandError e;
    assert_int_equal(room_apply_short(sim, &smp, &c, 30.0, &lim, &a, &e), 0);
    assert_true(a.t == t);
  }
  assert_false(smp.failed);
  ssim_destroy(sim);
}

static void rows_do_not_depend_on_the_chunks(void **state) {
  (void)state;
  static Rows a, b;
  session(&a, 1);
  session(&b, 0);
  /* 0..2 s (the step of 0.0123 s shifts no grid time), a reset, 0..1 s again */
  assert_int_equal(a.n, b.n);
  assert_int_equal(a.n, 201 + 101);
  assert_memory_equal(a.t, b.t, sizeof(double) * (size_t)a.n);
  assert_memory_equal(a.q, b.q, sizeof a.q[0] * (size_t)a.n);
  assert_memory_equal(a.tau, b.tau, sizeof a.tau[0] * (size_t)a.n);
  /* on the grid, and back to 0 after the reset */
  for (int i = 0; i < a.n; i++) {
    int k = i <= 200 ? i : i - 201;
    assert_true(a.t[i] == (double)k / 100.0);
  }
  assert_true(a.q[201][0] == a.q[0][0] && a.q[201][3] == a.q[0][3]);
}

static void row_comes_before_the_commands_of_its_time(void **state) {
  (void)state;
  static Rows r;
  SpatialSim *sim = create();
  SpatialSampler smp = {.rate_hz = 10.0, .row = take, .user = &r};
  CommandLimits lim = codec_command_limits(1e5);
  CommandApplied a;
  CommandError e;
  r.n = 0;
  room_ssampler_restart(&smp, sim);
  assert_int_equal(r.n, 1);
  assert_int_equal(advance(&smp, sim, 0.2), 0);
  assert_int_equal(r.n, 3);                         /* 0, 0.1, 0.2 */
  double tau_before = r.tau[2][4];
  Command c = parse("{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[9e5,9e5,9e5],\"kd\":[1e7,1e7,1e7]}");
  assert_int_equal(room_apply_short(sim, &smp, &c, 30.0, &lim, &a, &e), 0);
  assert_int_equal(advance(&smp, sim, 0.2), 0);    /* no row twice */
  assert_int_equal(r.n, 3);
  assert_true(r.tau[2][4] == tau_before);
  /* a step through sample times hands them over */
  c = parse("{\"type\":\"step\",\"n\":9}");
  assert_int_equal(room_apply_short(sim, &smp, &c, 30.0, &lim, &a, &e), 0);
  assert_close(a.step_dt, 0.3, 1e-12);
  assert_int_equal(r.n, 6);                         /* 0.3, 0.4, 0.5 */
  /* reset: row 0 again, now */
  c = parse("{\"type\":\"reset\"}");
  assert_int_equal(room_apply_short(sim, &smp, &c, 30.0, &lim, &a, &e), 0);
  assert_false(a.reset_failed);
  assert_int_equal(r.n, 7);
  assert_true(r.t[6] == 0.0);
  /* no sampler: a plain advance */
  assert_int_equal(advance(NULL, sim, 0.05), 0);
  assert_true(ssim_frame(sim)->t == 0.05);
  ssim_destroy(sim);
}

static void refused_commands_change_nothing(void **state) {
  (void)state;
  SpatialSim *sim = create();
  CommandLimits lim = codec_command_limits(1e5);
  CommandApplied a;
  CommandError e;
  assert_int_equal(ssim_advance(sim, 0.1), 0);
  int n0 = ssim_def(sim)->n_dist;
  Command c = parse("{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\",\"F\":[1,0,0]}");
  for (int i = n0; i < SIM_MAX_DIST; i++) assert_int_equal(room_apply_short(sim, NULL, &c, 30, &lim, &a, &e), 0);
  assert_int_equal(room_apply_short(sim, NULL, &c, 30, &lim, &a, &e), -1);
  assert_int_equal(e.code, CERR_OUT_OF_RANGE);
  assert_non_null(strstr(e.message, "at most"));
  assert_int_equal(ssim_def(sim)->n_dist, SIM_MAX_DIST);
  c = parse("{\"type\":\"ping\"}");
  assert_int_equal(room_apply_short(sim, NULL, &c, 30, &lim, &a, &e), -1);
  assert_int_equal(e.code, CERR_INTERNAL);
  /* pause, resume and time scale are the caller's clock: nothing changes */
  double t = ssim_frame(sim)->t;
  c = parse("{\"type\":\"set_time_scale\",\"time_scale\":3}");
  assert_int_equal(room_apply_short(sim, NULL, &c, 30, &lim, &a, &e), 0);
  assert_true(ssim_frame(sim)->t == t);
  /* step lengths */
  c = parse("{\"type\":\"step\",\"n\":3}");
  assert_close(room_step_dt(&c, 30.0, &lim), 0.1, 1e-15);
  c = parse("{\"type\":\"step\",\"n\":10000}");
  assert_true(room_step_dt(&c, 1.0, &lim) == lim.step_dt_max);
  ssim_destroy(sim);
}

static void a_failing_writer_stops_the_rows_not_the_sim(void **state) {
  (void)state;
  static Rows r;
  SpatialSim *sim = create();
  SpatialSampler smp = {.rate_hz = 1000.0, .row = take, .user = &r};
  r.n = MAX_ROWS - 5;
  room_ssampler_restart(&smp, sim);
  assert_int_equal(advance(&smp, sim, 0.05), 0);
  assert_true(smp.failed);
  assert_int_equal(r.n, MAX_ROWS);
  assert_true(ssim_frame(sim)->t == 0.05);
  assert_int_equal(smp.next_k, 51);
  ssim_destroy(sim);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(rows_do_not_depend_on_the_chunks),
    cmocka_unit_test(row_comes_before_the_commands_of_its_time),
    cmocka_unit_test(refused_commands_change_nothing),
    cmocka_unit_test(a_failing_writer_stops_the_rows_not_the_sim),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
