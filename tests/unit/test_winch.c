/* Tests of the winches (server/sim/winch.c, RobotWinch in robot files, issue 23): the law of
 * one winch (lag, rate limit, power limit); robots/lar-winches.json is lar-spatial with 50 kW,
 * 2 Hz winches on the 8 tethers and round-trips through JSON; bad winch fields are named; in a
 * run, a fast unlimited winch gives the run without winches (to 1 %), the 2 Hz winch lags the
 * command, and a power limit keeps every sample's |tau L'| within it while counting the samples
 * it acted at; without winches a run is the same bit for bit as before (test_control). */
#include "testutil.h"

#include <stdlib.h>

#include "codec/codec.h"
#include "sim/spatial_sim.h"
#include "sim/winch.h"

static void one_winch_lags_and_limits(void **state) {
  (void)state;
  RobotWinch w = {2.0, INFINITY, INFINITY};
  double rate;
  int lim;
  assert_true(winch_step(&w, 1000, 400, 0.5, &rate, &lim) == 400);
  assert_close(rate, 2 * M_PI * 2.0 * 600, 1e-9);
  assert_int_equal(lim, 0);
  w.rate_max = 100;
  winch_step(&w, 1000, 400, 0.5, &rate, &lim);
  assert_true(rate == 100 && lim == 1);
  winch_step(&w, -1000, 400, 0.5, &rate, &lim);
  assert_true(rate == -100 && lim == 1);
  /* 50 kW at 2 m/s: at most 25 kN delivered, and the target is cut to it */
  w = (RobotWinch){2.0, INFINITY, 5e4};
  double out = winch_step(&w, 4e4, 3e4, -2.0, &rate, &lim);
  assert_true(out == 2.5e4 && lim == 1);
  assert_close(rate, 2 * M_PI * 2.0 * (2.5e4 - 3e4), 1e-6);
  out = winch_step(&w, 1e4, 1e4, 0.0, &rate, &lim);   /* at rest: no power drawn, no limit */
  assert_true(out == 1e4 && rate == 0 && lim == 0);
  /* a winch cannot push: a negative command is held at 0 (the state falls to 0, no further),
   * and a state below 0 (never reached from a start >= 0) delivers 0 */
  w = (RobotWinch){2.0, INFINITY, INFINITY};
  out = winch_step(&w, -3e3, 1e3, 0.5, &rate, &lim);
  assert_true(out == 1e3 && lim == 1);
  assert_close(rate, 2 * M_PI * 2.0 * (0 - 1e3), 1e-9);
  out = winch_step(&w, -3e3, 0.0, 0.5, &rate, &lim);
  assert_true(out == 0 && rate == 0 && lim == 1);
  out = winch_step(&w, 5e2, -1e2, 0.5, &rate, &lim);
  assert_true(out == 0 && rate > 0 && lim == 1);
}

static void lar_winches_file(void **state) {
  (void)state;
  Robot r, back;
  char err[1024];
  int cab[ROBOT_MAX_CABLES];
  if (codec_load_robot_file("robots/lar-winches.json", &r, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(winch_list(&r, cab), 8);
  for (int k = 0; k < 8; k++) {
    const RobotCable *c = &r.cable[cab[k]];
    assert_int_equal(c->anchor, ROBOT_GROUND);
    assert_true(c->winch.bandwidth_hz == 2 && c->winch.power_max == 5e4 && isinf(c->winch.rate_max));
  }
  cJSON *j = codec_robot_to_json(&r);
  assert_int_equal(codec_robot_from_json(j, &back, err, sizeof err), 0);
  for (int i = 0; i < r.n_cables; i++) assert_memory_equal(&r.cable[i].winch, &back.cable[i].winch, sizeof(RobotWinch));
  static const struct {
    const char *winch, *field;
  } bad[] = {
    {"{\"power_max_W\": 5e4}", "cables[0].winch.bandwidth_hz: missing"},
    {"{\"bandwidth_hz\": 2, \"power_max_W\": -1}", "cables[0].winch.power_max_W"},
    {"{\"bandwidth_hz\": 0}", "cables[0].winch.bandwidth_hz"},
    {"{\"bandwidth_hz\": 2, \"torque\": 1}", "cables[0].winch.torque"},
    {"3", "cables[0].winch: expected"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cJSON *o = cJSON_Duplicate(j, 1), *c0 = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, "cables"), 0);
    cJSON_ReplaceItemInObjectCaseSensitive(c0, "winch", cJSON_Parse(bad[i].winch));
    assert_int_equal(codec_robot_from_json(o, &back, err, sizeof err), -1);
    if (!strstr(err, bad[i].field)) fail_msg("%s: '%s' does not name '%s'", bad[i].winch, err, bad[i].field);
    cJSON_Delete(o);
  }
  cJSON_Delete(j);
}

typedef struct Seen {
  double pos, power, lag;
  long limited, n;
} Seen;

static void run(const SpatialDef *def, double T, Seen *s) {
  char err[1024];
  SpatialSim *sim = ssim_create(def, err, sizeof err);
  if (!sim) fail_msg("%s", err);
  memset(s, 0, sizeof *s);
  for (int k = 1; k <= (int)(T * 50); k++) {
    if (ssim_advance(sim, k / 50.0)) fail_msg("%s", ssim_error(sim));
    const SpatialFrame *f = ssim_frame(sim);
    double e = sqrt(f->err_pos[0][0] * f->err_pos[0][0] + f->err_pos[0][1] * f->err_pos[0][1] + f->err_pos[0][2] * f->err_pos[0][2]);
    s->pos = fmax(s->pos, e);
    s->power = fmax(s->power, f->winch_power_W);
    for (int i = 0; i < 8; i++) s->lag = fmax(s->lag, fabs(f->tau[i] - f->tau_cmd[i]));
    s->limited += f->winch_limited;
    s->n++;
  }
  ssim_destroy(sim);
}

static void winches_in_a_run(void **state) {
  (void)state;
  SpatialDef plain, w;
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &plain, err, sizeof err) ||
      codec_load_spatial_scenario_file("scenarios/lar-winches.json", &w, err, sizeof err))
    fail_msg("%s", err);
  Seen a, b, c, d;
  run(&plain, 6, &a);
  run(&w, 6, &b);
  for (int i = 0; i < 8; i++) w.robot.cable[i].winch.bandwidth_hz = 1000, w.robot.cable[i].winch.power_max = INFINITY;
  run(&w, 6, &c);
  for (int i = 0; i < 8; i++) w.robot.cable[i].winch.bandwidth_hz = 2, w.robot.cable[i].winch.power_max = 1500;
  run(&w, 6, &d);
  printf("  LCM error max: no winches %.2f mm, 2 Hz 50 kW %.2f mm (lag up to %.0f N, power %.0f W, limited %ld/%ld), "
         "1 kHz unlimited %.2f mm (lag %.2f N); 1.5 kW: power %.1f W, limited at %ld/%ld samples\n",
         a.pos * 1e3, b.pos * 1e3, b.lag, b.power, b.limited, b.n, c.pos * 1e3, c.lag, d.power, d.limited, d.n);
  assert_true(a.power == 0 && a.lag == 0 && a.limited == 0);
  assert_true(fabs(c.pos / a.pos - 1) < 0.01);
  assert_true(b.lag > 10 * c.lag);
  assert_true(d.limited > 0 && d.power <= 1500 * (1 + 1e-9));
  assert_true(b.power > 1500);
  codec_spatial_scenario_free(&plain);
  codec_spatial_scenario_free(&w);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(one_winch_lags_and_limits),
    cmocka_unit_test(lar_winches_file),
    cmocka_unit_test(winches_in_a_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
