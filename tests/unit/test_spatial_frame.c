/* Tests of the spatial messages of server/codec/frame_json.c: a state frame of the LAR carries every
 * body's pose (quaternion and Euler angles) and every cable's end points, consistent with the
 * frame it encodes; hello carries the robot (the planar room's paper robot by default). */
#include "testutil.h"

#include <cjson/cJSON.h>
#include <stdlib.h>

#include "codec/codec.h"
#include "codec/frame.h"

static void spatial_state_carries_poses_and_cable_ends(void **state) {
  (void)state;
  static SpatialDef def;
  static char buf[FRAME_SPATIAL_MAX];
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &def, err, sizeof err)) fail_msg("%s", err);
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  assert_non_null(s);
  assert_int_equal(ssim_advance(s, 5.0), 0);
  const SpatialFrame *f = ssim_frame(s);
  FrameMeta m = {.seq = 7, .wall_time = 1.5, .time_scale = 1, .rtf = 1};
  int n = codec_encode_spatial_state_head(buf, sizeof buf, &def.robot, f, &m, FRAME_F_ALL);
  assert_true(n > 0);
  assert_true(codec_encode_state_tail(buf + n, sizeof buf - (size_t)n, 0, NULL) > 0);
  cJSON *o = cJSON_Parse(buf);
  assert_non_null(o);
  assert_string_equal(cJSON_GetObjectItem(o, "type")->valuestring, "state");
  assert_close(cJSON_GetObjectItem(o, "t")->valuedouble, 5.0, 1e-12);
  cJSON *bodies = cJSON_GetObjectItem(o, "bodies");
  assert_int_equal(cJSON_GetArraySize(bodies), 2);
  cJSON *lcm = cJSON_GetArrayItem(bodies, 0);
  assert_string_equal(cJSON_GetObjectItem(lcm, "name")->valuestring, "LCM");
  for (int k = 0; k < 3; k++) assert_close(cJSON_GetArrayItem(cJSON_GetObjectItem(lcm, "p"), k)->valuedouble, f->p[0][k], 1e-8);
  for (int k = 0; k < 4; k++) assert_close(cJSON_GetArrayItem(cJSON_GetObjectItem(lcm, "q"), k)->valuedouble, f->q[0][k], 1e-8);
  /* the yaw of the Euler angles is the rotation about z the move asks for, at t = 5 half of 2 deg */
  double yaw = cJSON_GetArrayItem(cJSON_GetObjectItem(lcm, "euler_deg"), 2)->valuedouble;
  assert_true(fabs(yaw - 1.0) < 0.01);
  cJSON *cables = cJSON_GetObjectItem(o, "cables");
  cJSON *A = cJSON_GetObjectItem(cables, "A"), *B = cJSON_GetObjectItem(cables, "B");
  assert_int_equal(cJSON_GetArraySize(A), 16);
  assert_int_equal(cJSON_GetArraySize(B), 16);
  for (int i = 0; i < 16; i++) {
    double d2 = 0;
    for (int k = 0; k < 3; k++) {
      double a = cJSON_GetArrayItem(cJSON_GetArrayItem(A, i), k)->valuedouble;
      double b = cJSON_GetArrayItem(cJSON_GetArrayItem(B, i), k)->valuedouble;
      d2 += (b - a) * (b - a);
    }
    assert_close(sqrt(d2), cJSON_GetArrayItem(cJSON_GetObjectItem(cables, "length"), i)->valuedouble, 1e-6);
    assert_close(cJSON_GetArrayItem(cJSON_GetObjectItem(cables, "tension"), i)->valuedouble, f->tau[i], 1e-8);
  }
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(o, "disturbance"), "F_ext")), 2);
  cJSON_Delete(o);
  /* a buffer too small is refused, not overrun */
  assert_int_equal(codec_encode_spatial_state_head(buf, 100, &def.robot, f, &m, FRAME_F_ALL), -1);
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

static void hello_carries_the_robot(void **state) {
  (void)state;
  static char buf[FRAME_MSG_MAX];
  static SimDef def;
  static Robot lar;
  char err[1024];
  def = sim_default_def();
  CommandLimits lim = codec_command_limits(1e5);
  HelloInfo h = {.def = &def, .lim = &lim, .server = "mmsim test", .client_id = 1, .time_scale = 1.0, .default_rate_hz = 30.0};
  assert_true(codec_encode_hello(buf, sizeof buf, &h) > 0);
  cJSON *o = cJSON_Parse(buf), *r = cJSON_GetObjectItem(o, "robot");
  assert_non_null(r);
  assert_int_equal(cJSON_GetObjectItem(r, "dim")->valueint, 2);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(r, "cables")), 8);
  /* the planar robot in hello is Table 1: it reads back as the default parameters */
  Robot back;
  ModelParams p, t1 = model_default_params();
  if (codec_robot_from_json(r, &back, err, sizeof err)) fail_msg("%s", err);
  if (codec_robot_params(&back, &p, err, sizeof err)) fail_msg("%s", err);
  assert_memory_equal(&p, &t1, sizeof p);
  cJSON_Delete(o);
  if (codec_load_robot_file("robots/lar-spatial.json", &lar, err, sizeof err)) fail_msg("%s", err);
  h.robot = &lar;
  assert_true(codec_encode_hello(buf, sizeof buf, &h) > 0);
  o = cJSON_Parse(buf);
  r = cJSON_GetObjectItem(o, "robot");
  assert_int_equal(cJSON_GetObjectItem(r, "dim")->valueint, 3);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(r, "cables")), 16);
  cJSON_Delete(o);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(spatial_state_carries_poses_and_cable_ends),
    cmocka_unit_test(hello_carries_the_robot),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
