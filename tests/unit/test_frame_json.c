/* Tests of server/codec/frame_json.c and the short form's state frames
 * (codec_encode_short_state_head): a planar room's frames carry the generic frame's numbers in the
 * protocol's planar units and layout, field subsets drop whole groups, every writer refuses a
 * buffer that is too small, and the text is valid JSON and UTF-8 (checked by parsing it with
 * cJSON). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <cjson/cJSON.h>

#include "codec/frame.h"

static const double RAD2DEG = 180.0 / 3.14159265358979323846;

/* the short form's robot (robot_from_params) and a generic frame of it: bodies 0 and 1 at angles
 * about z, each cable from A at the origin to B at its length and angle in the plane */
static const Robot *paper(void) {
  static Robot r;
  ModelParams p = model_default_params();
  robot_from_params(&p, &r);
  return &r;
}

static double ang[2], ang_d[2], ang_err[2], cable_ang[MODEL_NT];

static SpatialFrame sample_frame(void) {
  static SpatialFrame f;
  memset(&f, 0, sizeof f);
  uint64_t seed = 7;
  f.t = 4.25;
  for (int j = 0; j < 2; j++) {
    ang[j] = test_uniform(&seed, -1, 1);
    ang_d[j] = test_uniform(&seed, -1, 1);
    ang_err[j] = ang_d[j] - ang[j];
    for (int k = 0; k < 2; k++) {
      f.p[j][k] = test_uniform(&seed, -1, 1);
      f.v[j][k] = test_uniform(&seed, -1, 1);
      f.p_des[j][k] = test_uniform(&seed, -1, 1);
      f.err_pos[j][k] = f.p_des[j][k] - f.p[j][k];
    }
    f.w[j][2] = test_uniform(&seed, -1, 1);
    f.q[j][0] = cos(ang[j] / 2);
    f.q[j][3] = sin(ang[j] / 2);
    f.q_des[j][0] = cos(ang_d[j] / 2);
    f.q_des[j][3] = sin(ang_d[j] / 2);
    f.err_rot[j][2] = ang_err[j];
  }
  for (int i = 0; i < MODEL_NT; i++) {
    f.L[i] = i < MODEL_NC ? 1270 + i : 8 + 0.01 * (i - MODEL_NC);
    cable_ang[i] = test_uniform(&seed, -3, 3);
    f.B[i][0] = f.L[i] * cos(cable_ang[i]);
    f.B[i][1] = f.L[i] * sin(cable_ang[i]);
    f.tau[i] = 100.0 * i;
    f.tau_cmd[i] = 100.0 * i - 50.0;
    f.saturated[i] = i == 3;
    f.push[i] = i == 0;
  }
  f.F_ext[0][0] = 812.5;
  f.F_ext[1][5] = -1.5;
  f.stats.steps = 5120;
  f.stats.last_step = 0.0021;
  return f;
}

static cJSON *parse_ok(const char *buf, int len) {
  assert_true(len > 0);
  assert_int_equal((size_t)len, strlen(buf));
  cJSON *j = cJSON_ParseWithLength(buf, (size_t)len);
  if (!j) fail_msg("not JSON: %s", buf);
  return j;
}

static double num(const cJSON *o, const char *path) {
  /* "a.b.c" or "a.b[3]" */
  char tmp[128];
  snprintf(tmp, sizeof tmp, "%s", path);
  const cJSON *it = o;
  for (char *tok = strtok(tmp, "."); tok; tok = strtok(NULL, ".")) {
    char *br = strchr(tok, '[');
    int idx = -1;
    if (br) { idx = atoi(br + 1); *br = '\0'; }
    it = cJSON_GetObjectItemCaseSensitive(it, tok);
    if (it && idx >= 0) it = cJSON_GetArrayItem(it, idx);
    if (!it) fail_msg("no member %s", path);
  }
  if (cJSON_IsBool(it)) return cJSON_IsTrue(it);
  if (!cJSON_IsNumber(it)) fail_msg("%s is not a number", path);
  return it->valuedouble;
}

static void test_state_values(void **state) {
  (void)state;
  SpatialFrame f = sample_frame();
  FrameMeta m = {1024, 1718000000.125, 1, 1.0, 0.98};
  char buf[FRAME_STATE_MAX + FRAME_TAIL_MAX];
  int n = codec_encode_short_state_head(buf, FRAME_STATE_MAX, paper(), &f, &m, FRAME_F_ALL);
  assert_true(n > 0);
  int k = codec_encode_state_tail(buf + n, sizeof buf - (size_t)n, 3, "\"q\"");
  assert_true(k > 0);
  cJSON *j = parse_ok(buf, n + k);
  assert_string_equal(cJSON_GetObjectItem(j, "type")->valuestring, "state");
  assert_string_equal(cJSON_GetObjectItem(j, "id")->valuestring, "q");
  assert_close(num(j, "seq"), 1024, 0);
  assert_close(num(j, "skipped"), 3, 0);
  assert_close(num(j, "t"), 4.25, 0);
  assert_close(num(j, "wall_time"), 1718000000.125, 1e-15);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "paused")));
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "failed")));
  assert_close(num(j, "macro.x"), f.p[0][0], 1e-8);
  assert_close(num(j, "macro.phi_deg"), ang[0] * RAD2DEG, 1e-8);
  assert_close(num(j, "macro.phid_deg"), f.w[0][2] * RAD2DEG, 1e-8);
  assert_close(num(j, "micro.y"), f.p[1][1], 1e-8);
  assert_close(num(j, "micro.psi_deg"), ang[1] * RAD2DEG, 1e-8);
  assert_close(num(j, "micro.yd"), f.v[1][1], 1e-8);
  assert_close(num(j, "desired.micro.x"), f.p_des[1][0], 1e-8);
  assert_close(num(j, "desired.macro.phi_deg"), ang_d[0] * RAD2DEG, 1e-8);
  assert_close(num(j, "error.macro.phi_deg"), ang_err[0] * RAD2DEG, 1e-8);
  assert_close(num(j, "error.micro.y"), f.err_pos[1][1], 1e-8);
  assert_close(num(j, "cables.length[1]"), 1271, 1e-8);
  assert_close(num(j, "cables.length[6]"), 8.02, 1e-8);
  assert_close(num(j, "cables.angle_deg[5]"), cable_ang[5] * RAD2DEG, 1e-8);
  assert_close(num(j, "cables.tension[7]"), 700, 1e-8);
  assert_close(num(j, "cables.tension_cmd[0]"), -50, 1e-8);
  assert_close(num(j, "cables.saturated[3]"), 1, 0);
  assert_close(num(j, "cables.saturated[2]"), 0, 0);
  assert_close(num(j, "cables.push[0]"), 1, 0);
  assert_close(num(j, "disturbance.F_D[0]"), 812.5, 0);
  assert_close(num(j, "disturbance.F_d[2]"), -1.5, 0);
  assert_close(num(j, "solver.steps"), 5120, 0);
  assert_close(num(j, "solver.last_step"), 0.0021, 1e-12);
  /* and the generic groups of every room */
  const cJSON *F1 = cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "disturbance"), "F_ext"), 1);
  assert_close(cJSON_GetArrayItem(F1, 5)->valuedouble, -1.5, 0);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "bodies")), 2);
  cJSON_Delete(j);
}

static void test_field_subset(void **state) {
  (void)state;
  SpatialFrame f = sample_frame();
  FrameMeta m = {1, 1.0, 0, 0.0, 0.0};
  char buf[FRAME_STATE_MAX];
  int n = codec_encode_short_state_head(buf, sizeof buf, paper(), &f, &m, FRAME_F_MICRO | FRAME_F_ERROR);
  int k = codec_encode_state_tail(buf + n, sizeof buf - (size_t)n, 0, NULL);
  cJSON *j = parse_ok(buf, n + k);
  assert_non_null(cJSON_GetObjectItem(j, "micro"));
  assert_non_null(cJSON_GetObjectItem(j, "error"));
  assert_null(cJSON_GetObjectItem(j, "macro"));
  assert_null(cJSON_GetObjectItem(j, "cables"));
  assert_null(cJSON_GetObjectItem(j, "id"));
  cJSON_Delete(j);
  /* nothing but the header */
  n = codec_encode_short_state_head(buf, sizeof buf, paper(), &f, &m, 0);
  k = codec_encode_state_tail(buf + n, sizeof buf - (size_t)n, 0, NULL);
  j = parse_ok(buf, n + k);
  assert_int_equal(cJSON_GetArraySize(j), 9);
  cJSON_Delete(j);
}

static void test_too_small_buffers(void **state) {
  (void)state;
  SpatialFrame f = sample_frame();
  FrameMeta m = {1, 1.0, 0, 1.0, 1.0};
  char full[FRAME_MSG_MAX], buf[FRAME_MSG_MAX];
  int n = codec_encode_short_state_head(full, sizeof full, paper(), &f, &m, FRAME_F_ALL);
  assert_true(n > 0 && n < FRAME_STATE_MAX - 200);
  for (size_t cap = 0; cap <= (size_t)n; cap++) {
    memset(buf, 'x', sizeof buf);
    assert_int_equal(codec_encode_short_state_head(buf, cap, paper(), &f, &m, FRAME_F_ALL), -1);
    if (cap) assert_true(memchr(buf, '\0', cap) != NULL);
  }
  Gains g = {{1, 2, 3}, {4, 5, 6}};
  Event e = {.kind = EV_GAINS_CHANGED, .t = 1, .source = 2, .stage = SIM_MICRO, .gains = &g};
  n = codec_encode_event(full, sizeof full, &e);
  assert_true(n > 0);
  for (size_t cap = 0; cap <= (size_t)n; cap++) assert_int_equal(codec_encode_event(buf, cap, &e), -1);
  n = codec_encode_error(full, sizeof full, CERR_BAD_FIELD, "kp[1]", "kp[1]: expected a number", "7");
  for (size_t cap = 0; cap <= (size_t)n; cap++)
    assert_int_equal(codec_encode_error(buf, cap, CERR_BAD_FIELD, "kp[1]", "kp[1]: expected a number", "7"), -1);
}

static void test_hello(void **state) {
  (void)state;
  SimDef def;
  memset(&def, 0, sizeof def);
  snprintf(def.name, sizeof def.name, "paper \"quoted\"");
  def.params.R_A = 900;
  def.params.theta_A[0] = -135.0 / RAD2DEG;
  def.params.tau_A_max = 5000;
  def.params.tau_a_max = 50;
  def.traj.n = 2;
  def.traj.w[1].t = 10;
  def.traj.w[1].X[0] = 1;
  def.traj.w[1].X[2] = -5.0 / RAD2DEG;
  def.traj.w[1].x[2] = -5.0 / RAD2DEG;
  def.n_dist = 1;
  def.dist[0].kind = DIST_GUST;
  def.gains[SIM_MACRO].kp[0] = 1e6;
  def.gains[SIM_MICRO].kd[2] = 1e7;
  def.duration = 15;
  def.end_mode = SIM_END_HOLD;
  CommandLimits lim = codec_command_limits(1e5);
  HelloInfo h = {&def, &lim, "mmsim 0.1", 3, 1.5, 0, 0, 1.0, 30.0, NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL, NULL, NULL};
  static char buf[FRAME_MSG_MAX], kept[FRAME_MSG_MAX];
  int n = codec_encode_hello(buf, sizeof buf, &h);
  /* the robot's text a room keeps (robot_json) gives the same hello as the robot written for it */
  Robot rb;
  robot_from_params(&def.params, &rb);
  h.robot = &rb;
  assert_int_equal(codec_encode_hello(kept, sizeof kept, &h), n);
  assert_string_equal(kept, buf);
  char *text = codec_robot_text(&rb);
  assert_non_null(text);
  h.robot_json = text;
  assert_int_equal(codec_encode_hello(kept, sizeof kept, &h), n);
  assert_string_equal(kept, buf);
  free(text);
  cJSON *j = parse_ok(buf, n);
  assert_string_equal(cJSON_GetObjectItem(j, "protocol")->valuestring, "mmsim.v1");
  assert_close(num(j, "client_id"), 3, 0);
  assert_close(num(j, "params.theta_A_deg[0]"), -135, 0);    /* exact in the text */
  assert_close(num(j, "scenario.waypoints[1].macro.phi_deg"), -5, 1e-12);
  assert_close(num(j, "gains.macro.kp[0]"), 1e6, 0);
  assert_close(num(j, "gains.micro.kd[2]"), 1e7, 0);
  assert_close(num(j, "limits.force_limit"), 1e5, 0);
  assert_close(num(j, "rates.default_hz"), 30, 0);
  cJSON *sc = cJSON_GetObjectItem(j, "scenario");
  assert_string_equal(cJSON_GetObjectItem(sc, "name")->valuestring, "paper \"quoted\"");
  assert_string_equal(cJSON_GetObjectItem(sc, "end_mode")->valuestring, "hold");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "state_fields")), FRAME_F_COUNT);
  cJSON_Delete(j);
}

static void test_events_and_replies(void **state) {
  (void)state;
  char buf[FRAME_MSG_MAX];
  DistSpec d = {.target = DIST_MICRO, .kind = DIST_STEP, .F = {20, 0, 0}};
  Event e = {.kind = EV_DISTURBANCE_ADDED, .t = 5.1, .source = 7, .dist = &d, .dist_start = 5.1};
  cJSON *j = parse_ok(buf, codec_encode_event(buf, sizeof buf, &e));
  assert_string_equal(cJSON_GetObjectItem(j, "event")->valuestring, "disturbance_added");
  assert_close(num(j, "disturbance.F[0]"), 20, 0);
  assert_close(num(j, "disturbance.start"), 5.1, 0);
  cJSON_Delete(j);
  /* a disturbance on a body by name (a spatial room's) names that body */
  DistSpec named = {.target = -1, .body = "CPM", .kind = DIST_STEP, .F = {20, 0, 0}};
  e.dist = &named;
  j = parse_ok(buf, codec_encode_event(buf, sizeof buf, &e));
  assert_string_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "disturbance"), "target")->valuestring, "CPM");
  cJSON_Delete(j);
  /* a 3-D room's wrench is echoed whole: 6 numbers of F, and of a gust's mean and sigma */
  DistSpec wrench = {.target = -1, .body = "LCM", .kind = DIST_STEP, .six = 1, .F = {1, 2, 3, 4, 5, 6}};
  e.dist = &wrench;
  j = parse_ok(buf, codec_encode_event(buf, sizeof buf, &e));
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "disturbance"), "F")), 6);
  assert_close(num(j, "disturbance.F[5]"), 6, 0);
  cJSON_Delete(j);
  DistSpec gust = {.target = 0, .kind = DIST_GUST, .six = 1, .mean = {0, 0, 0, 0, 0, 7}, .sigma = {0, 0, 0, 0, 8, 0}, .n = 4};
  e.dist = &gust;
  j = parse_ok(buf, codec_encode_event(buf, sizeof buf, &e));
  assert_close(num(j, "disturbance.mean[5]"), 7, 0);
  assert_close(num(j, "disturbance.sigma[4]"), 8, 0);
  cJSON_Delete(j);

  /* invalid UTF-8 in a solver message becomes U+FFFD */
  Event s = {.kind = EV_SOLVER_ERROR, .t = 1, .message = "bad \xff\xfe byte \xe2\x82"};
  j = parse_ok(buf, codec_encode_event(buf, sizeof buf, &s));
  assert_non_null(strstr(buf, "\\ufffd"));
  cJSON_Delete(j);

  Event p = {.kind = EV_PAUSED, .t = 2, .reason = "solver_failed"};
  j = parse_ok(buf, codec_encode_event(buf, sizeof buf, &p));
  assert_string_equal(cJSON_GetObjectItem(j, "reason")->valuestring, "solver_failed");
  cJSON_Delete(j);

  j = parse_ok(buf, codec_encode_ack(buf, sizeof buf, CMD_PING, "\"p-1\"", 5.1, 1718000000.5));
  assert_string_equal(cJSON_GetObjectItem(j, "command")->valuestring, "ping");
  assert_close(num(j, "wall_time"), 1718000000.5, 1e-15);
  cJSON_Delete(j);
  j = parse_ok(buf, codec_encode_ack(buf, sizeof buf, CMD_RESET, NULL, 0, -1));
  assert_null(cJSON_GetObjectItem(j, "wall_time"));
  assert_null(cJSON_GetObjectItem(j, "id"));
  cJSON_Delete(j);

  j = parse_ok(buf, codec_encode_error(buf, sizeof buf, CERR_OUT_OF_RANGE, "kp[0]", "kp[0]: must be in [0, 1e+10] (got -5)", "12"));
  assert_string_equal(cJSON_GetObjectItem(j, "code")->valuestring, "out_of_range");
  assert_string_equal(cJSON_GetObjectItem(j, "field")->valuestring, "kp[0]");
  assert_close(num(j, "id"), 12, 0);
  cJSON_Delete(j);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_state_values),
    cmocka_unit_test(test_field_subset),
    cmocka_unit_test(test_too_small_buffers),
    cmocka_unit_test(test_hello),
    cmocka_unit_test(test_events_and_replies),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
