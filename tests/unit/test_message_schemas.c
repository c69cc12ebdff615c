/* The server messages' writer (codec/frame_json.c, codec_encode_*) and their declarations
 * (codec/message_schema.c, message_hello.c: `mmsim schema NAME`) agree, both ways (issue 20):
 * messages of every kind, written by the real writer for the paper (the short view), planar-2x6,
 * paper-bodies, the LAR, chain-3, lar-catenary, lar-lumped, lar-winches and lar-wind, each validate against
 * the declared schema (tests/unit/schema_check.h, a draft-07 validator), and every declared property
 * and every branch of a oneOf or anyOf appears in at least one of them: a key the writer drops, or
 * one declared but never written, fails. Hello's robot is written and declared by the robot
 * file's table: read back as a robot file it is the room's robot, and it carries the file's drag,
 * cable diameters and winches only when it has them. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/command_record.h"
#include "codec/frame.h"
#include "codec/schema.h"
#include "schema_check.h"

static SchemaCheck chk;
static char buf[FRAME_SPATIAL_MAX];

static const char *const names[] = {"state", "hello", "event", "ack", "error", "rooms", "scenario_reply"};
static cJSON *schemas[7];

/* `mmsim schema name`, read once (its numbers as numbers: the codec writes them raw, exact) */
static const cJSON *schema_of(const char *name) {
  int k = 0;
  while (k < 7 && strcmp(names[k], name) != 0) k++;
  assert_true(k < 7);
  if (!schemas[k]) {
    cJSON *s = codec_schema(name);
    char *text = cJSON_PrintUnformatted(s);
    schemas[k] = cJSON_Parse(text);
    free(text);
    cJSON_Delete(s);
    /* hello's robot is the robot file's document less its description, which the robot reader
     * checks and drops (fields_text_hook): no hello may carry one */
    for (cJSON *f = cJSON_GetObjectItem(schemas[k], "oneOf") ? cJSON_GetObjectItem(schemas[k], "oneOf")->child : NULL;
         k == 1 && f; f = f->next)
      cJSON_DeleteItemFromObject(cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(f, "properties"), "robot"),
                                                     "properties"), "description");
  }
  assert_non_null(schemas[k]);
  return schemas[k];
}

/* the message in buf (n its length) is valid against `mmsim schema name` */
static void valid(const char *name, int n) {
  if (n <= 0) fail_msg("%s: the writer gave %d", name, n);
  cJSON *v = cJSON_Parse(buf);
  if (!v) fail_msg("%s: not JSON: %.200s", name, buf);
  if (!schema_valid(&chk, v, schema_of(name))) fail_msg("%s: %s\n%.600s", name, chk.why, buf);
  cJSON_Delete(v);
}

typedef struct Room {
  SpatialDef def;
  SimDef view;       /* the short form's, when short_view */
  int short_view;
} Room;

#define N_ROOMS 9
static Room rooms[N_ROOMS];
static const char *const files[N_ROOMS] = {
  "scenarios/paper.json",        "scenarios/planar-2x6.json", "scenarios/paper-bodies.json",
  "scenarios/lar-spatial.json",  "scenarios/chain-3.json",    "scenarios/lar-catenary.json",
  "scenarios/lar-lumped.json",   "scenarios/lar-winches.json", "scenarios/lar-wind.json"};   /* a wind in hello's disturbances */

static int setup(void **state) {
  (void)state;
  char err[2048];
  for (int i = 0; i < N_ROOMS; i++) {
    Room *r = &rooms[i];
    if (codec_load_spatial_scenario_file(files[i], &r->def, err, sizeof err) == 0) continue;
    if (codec_load_scenario_file(files[i], &r->view, err, sizeof err)) fail_msg("%s: %s", files[i], err);
    if (ssim_def_from_planar(&r->view, &r->def, err, sizeof err)) fail_msg("%s: %s", files[i], err);
    r->short_view = 1;
  }
  assert_true(rooms[0].short_view && !rooms[3].short_view);
  rooms[7].def.robot.cable[0].winch.rate_max = 2e4;   /* lar-winches limits power only: one winch limits its rate too */
  rooms[5].def.robot.air_density = 1.0;               /* every robot breathes the default air: one does not */
  return 0;
}

/* state frames of every robot, all groups (and a subset), with and without an id */
static void state_frames(void) {
  char err[1024];
  for (int i = 0; i < N_ROOMS; i++) {
    Room *r = &rooms[i];
    SpatialSim *s = ssim_create(&r->def, err, sizeof err);
    if (!s) fail_msg("%s: %s", files[i], err);
    assert_int_equal(ssim_advance(s, 0.3), 0);
    FrameMeta m = {.seq = 12, .wall_time = 1.7e9, .paused = i % 2, .time_scale = 1, .rtf = 2.5};
    for (int k = 0; k < 2; k++) {
      unsigned fields = k ? FRAME_F_CABLES : FRAME_F_ALL;
      int n = (r->short_view ? codec_encode_short_state_head : codec_encode_spatial_state_head)(buf, sizeof buf, &r->def.robot,
                                                                                               ssim_frame(s), &m, fields);
      assert_true(n > 0);
      valid("state", n + codec_encode_state_tail(buf + n, sizeof buf - (size_t)n, 3, k ? "\"s-1\"" : (i ? "42" : NULL)));
    }
    ssim_destroy(s);
  }
}

static cJSON *hello_robot(int i) {
  CommandLimits lim = codec_command_limits(rooms[i].def.force_limit);
  HelloInfo h = {.lim = &lim, .server = "mmsim test", .client_id = 2, .time_scale = 1, .default_rate_hz = 30,
                 .robot = &rooms[i].def.robot};
  if (rooms[i].short_view) h.def = &rooms[i].view;
  else h.spatial = &rooms[i].def;
  int n = codec_encode_hello(buf, sizeof buf, &h);
  assert_true(n > 0 && n < FRAME_MSG_MAX - 2048);   /* as a room checks */
  cJSON *o = cJSON_Parse(buf), *r = cJSON_DetachItemFromObject(o, "robot");
  cJSON_Delete(o);
  return r;
}

/* hello of every room: without the room's members, with them (paused, and failed with a message) */
static void hellos(void) {
  for (int i = 0; i < N_ROOMS; i++) {
    Room *r = &rooms[i];
    CommandLimits lim = codec_command_limits(r->def.force_limit);
    HelloInfo h = {.lim = &lim, .server = "mmsim test", .client_id = 2, .t = 0.5, .time_scale = 1, .default_rate_hz = 30,
                   .robot = &r->def.robot};
    if (r->short_view) h.def = &r->view;
    else h.spatial = &r->def;
    valid("hello", codec_encode_hello(buf, sizeof buf, &h));
    h.room_id = "r1", h.room_name = "the LAR", h.clock = "lockstep", h.run_state = "ready", h.lap = 2;
    valid("hello", codec_encode_hello(buf, sizeof buf, &h));
    h.paused = h.failed = 1, h.run_state = "failed", h.pause_reason = "solver_failed", h.failure = "IDA: too much work";
    valid("hello", codec_encode_hello(buf, sizeof buf, &h));
  }
  /* a short-form room's robot is declared as a robot file too (the paper's from its params is one):
   * the one writer with every robot under the short form's members, so each of its keys is seen */
  for (int i = 0; i < N_ROOMS; i++) {
    CommandLimits lim = codec_command_limits(rooms[0].def.force_limit);
    HelloInfo h = {.lim = &lim, .server = "mmsim test", .client_id = 2, .time_scale = 1, .default_rate_hz = 30,
                   .def = &rooms[0].view, .robot = &rooms[i].def.robot};
    valid("hello", codec_encode_hello(buf, sizeof buf, &h));
  }
}

/* the robot's workspace bound, drag, cable diameters and winches in hello only when the robot file has them */
static void hello_robot_extras(void **state) {
  (void)state;
  cJSON *paper = hello_robot(0), *lar = hello_robot(3), *cat = hello_robot(5), *win = hello_robot(7);
  char *text = cJSON_PrintUnformatted(paper);
  const char *keys[] = {"air_density", "drag", "diameter", "drag_coefficients", "winch"};
  for (int k = 0; k < 5; k++) assert_null(strstr(text, keys[k]));
  free(text);
  /* the paper's workspace bound: the short form's robot and the paper's file keep it, the LAR's has none */
  cJSON *bodies = hello_robot(2);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(paper, "workspace")));
  assert_true(cJSON_IsTrue(cJSON_GetObjectItem(bodies, "workspace")));
  assert_null(cJSON_GetObjectItem(lar, "workspace"));
  cJSON_Delete(bodies);
  cJSON *lcm = cJSON_GetArrayItem(cJSON_GetObjectItem(lar, "bodies"), 0), *drag = cJSON_GetObjectItem(lcm, "drag");
  assert_true(cJSON_GetObjectItem(drag, "area")->valuedouble == rooms[3].def.robot.body[0].drag_area);
  assert_true(cJSON_GetObjectItem(drag, "cd")->valuedouble == rooms[3].def.robot.body[0].drag_cd);
  /* the air's density as the robot file's writer writes it: only when not the default 1.225 */
  assert_true(rooms[3].def.robot.air_density == ROBOT_AIR_DENSITY);
  assert_null(cJSON_GetObjectItem(lar, "air_density"));
  assert_true(cJSON_GetObjectItem(cat, "air_density")->valuedouble == 1.0);
  assert_null(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(lar, "cables"), 0), "winch"));
  int diam = 0, winches = 0;
  for (int i = 0; i < rooms[5].def.robot.n_cables; i++) {
    const RobotCable *c = &rooms[5].def.robot.cable[i];
    cJSON *o = cJSON_GetArrayItem(cJSON_GetObjectItem(cat, "cables"), i), *d = cJSON_GetObjectItem(o, "diameter");
    assert_true((d != NULL) == (c->diameter > 0));
    if (!d) continue;
    diam++;
    assert_true(d->valuedouble == c->diameter);
    assert_true(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "drag_coefficients"), 1)->valuedouble == c->cd[1]);
  }
  for (int i = 0; i < rooms[7].def.robot.n_cables; i++) {
    const RobotWinch *w = &rooms[7].def.robot.cable[i].winch;
    cJSON *o = cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(win, "cables"), i), "winch");
    assert_true((o != NULL) == (w->bandwidth_hz > 0));
    if (!o) continue;
    winches++;
    assert_true(cJSON_GetObjectItem(o, "bandwidth_hz")->valuedouble == w->bandwidth_hz);
    cJSON *rate = cJSON_GetObjectItem(o, "rate_max_N_per_s"), *power = cJSON_GetObjectItem(o, "power_max_W");
    assert_true((rate != NULL) == (isfinite(w->rate_max) != 0));
    assert_true((power != NULL) == (isfinite(w->power_max) != 0));
    if (rate) assert_true(rate->valuedouble == w->rate_max);
  }
  assert_true(diam > 0 && winches > 0);
  cJSON_Delete(paper), cJSON_Delete(lar), cJSON_Delete(cat), cJSON_Delete(win);
}

/* hello's robot is a robot file: the robot reader gives the room's robot back, every byte of it (but
 * a short-form robot's drag coefficients of cables without a diameter, unused: robot_from_params
 * leaves them 0, the reader gives the file's default) */
static void hello_robot_is_a_robot_file(void **state) {
  (void)state;
  char err[1024];
  Robot *back = calloc(1, sizeof *back);
  assert_non_null(back);
  for (int i = 0; i < N_ROOMS; i++) {
    const Robot *r = &rooms[i].def.robot;
    cJSON *j = hello_robot(i);
    memset(back, 0, sizeof *back);
    if (codec_robot_from_json(j, back, err, sizeof err)) fail_msg("%s: hello's robot refused: %s", files[i], err);
    cJSON_Delete(j);
    for (int c = 0; c < r->n_cables; c++)
      if (r->cable[c].diameter == 0 && back->cable[c].diameter == 0) memcpy(back->cable[c].cd, r->cable[c].cd, sizeof r->cable[c].cd);
    if (memcmp(back, r, sizeof *r) != 0) fail_msg("%s: hello's robot read as a robot file is not the room's robot", files[i]);
  }
  free(back);
}

static void event(const Event *e) { valid("event", codec_encode_event(buf, sizeof buf, e)); }

/* every event kind, in the forms of both kinds of room */
static void events(void) {
  DistSpec d[] = {
    {.target = DIST_MICRO, .kind = DIST_STEP, .F = {20, 0, 1}},
    {.target = -1, .body = "CPM", .six = 1, .kind = DIST_PULSE, .duration = 0.5, .F = {1, 2, 3, 4, 5, 6}},
    {.target = DIST_MACRO, .kind = DIST_RAMP, .duration = 1, .F = {5, 0, 0}},
    {.target = DIST_MACRO, .kind = DIST_SINE, .F = {5, 0, 0}, .freq_hz = 0.5, .phase_deg = 30},
    {.target = -1, .body = "LCM", .six = 1, .kind = DIST_SINE, .F = {0, 0, 5, 0, 0, 1}, .freq_hz = 0.1},
    {.target = DIST_MACRO, .kind = DIST_GUST, .mean = {1, 2, 3}, .sigma = {1, 1, 1}, .f_c_hz = 1, .f_max_hz = 2, .n = 8,
     .seed = 3},
    {.target = -1, .body = "LCM", .six = 1, .kind = DIST_GUST, .mean = {1, 2, 3, 4, 5, 6}, .sigma = {1}, .n = 8},
    {.kind = DIST_WIND, .mean = {5, 0, 0}, .sigma = {1, 1, 0}, .shear_z_ref = 10, .shear_alpha = 0.14, .n = 16, .seed = 1},
    {.kind = DIST_WIND, .mean = {5, 0, 0}, .n = 16}};
  for (int i = 0; i < (int)(sizeof d / sizeof d[0]); i++)
    event(&(Event){.kind = EV_DISTURBANCE_ADDED, .t = 1, .source = 3, .dist = &d[i], .dist_start = 1.5});
  for (int k = DIST_STEP; k <= DIST_WIND; k++) {
    event(&(Event){.kind = EV_DISTURBANCE_STARTED, .t = 2, .index = 1, .target = k % 3, .target_name = "CPM2", .dist_kind = k});
    event(&(Event){.kind = EV_DISTURBANCE_ENDED, .t = 3, .index = 0, .target = DIST_MACRO, .dist_kind = k});
  }
  event(&(Event){.kind = EV_DISTURBANCES_CLEARED, .t = 3});
  event(&(Event){.kind = EV_GAINS_CHANGED, .stage = SIM_MICRO, .gains = &rooms[0].view.gains[1]});
  event(&(Event){.kind = EV_GAINS_CHANGED, .stage = 0, .sgains = &rooms[3].def.gains[0], .body = "LCM"});
  event(&(Event){.kind = EV_GAINS_CHANGED, .stage = 2, .sgains = &rooms[4].def.gains[2],
                 .body = rooms[4].def.robot.body[2].name});
  const char *paused[] = {"command", "solver_failed", "end_of_run"}, *resumed[] = {"command", "reset", "gains_changed"};
  for (int k = 0; k < 3; k++) {
    event(&(Event){.kind = EV_PAUSED, .reason = paused[k]});
    event(&(Event){.kind = EV_RESUMED, .reason = resumed[k]});
    event(&(Event){.kind = EV_RESET, .reason = k ? "end_of_run" : NULL});
  }
  event(&(Event){.kind = EV_STEPPED, .dt = 0.1});
  event(&(Event){.kind = EV_TIME_SCALE_CHANGED, .time_scale = 2});
  event(&(Event){.kind = EV_TRAJECTORY_CHANGED, .traj = &rooms[0].view.traj});
  for (int i = 1; i < N_ROOMS; i++)   /* a dim-2 robot's rotation is one angle, a dim-3 one's a vector */
    if (!rooms[i].short_view)
      event(&(Event){.kind = EV_TRAJECTORY_CHANGED, .move = &rooms[i].def.move, .robot = &rooms[i].def.robot});
  event(&(Event){.kind = EV_RESOLVER_CHANGED, .resolver = SIM_RESOLVER_FEASIBLE});
  event(&(Event){.kind = EV_SOLVER_ERROR, .message = "IDASolve failed"});
  event(&(Event){.kind = EV_END_OF_RUN, .reason = "restart", .lap = 1});
  event(&(Event){.kind = EV_END_OF_RUN, .reason = "hold", .lap = 2});
  event(&(Event){.kind = EV_STEP_PROGRESS, .step_target = 4});
  event(&(Event){.kind = EV_ROOM_CLOSING, .room = "r2", .reason = "idle"});
  const char *laws[] = {"{\"law\":\"pd\"}", "{\"law\":\"pd_ff\",\"cable_model\":\"robot\"}",
                        "{\"law\":\"ctc\",\"omega_n\":2,\"zeta\":[1,1,1]}",
                        "{\"law\":\"ctc\",\"omega_n\":{\"LCM\":3,\"CPM\":[4,4,4,4,4,4]},\"zeta\":1}",
                        "{\"law\":\"ctc\",\"omega_n\":[2,2,2],\"zeta\":{\"LCM\":[1,1,1,1,1,1],\"CPM\":0.9}}",
                        "{\"law\":\"ctc\",\"omega_n\":[2,2,2,2,2,2],\"zeta\":[1,1,1,1,1,1],\"cable_model\":\"robot\"}",
                        "{\"law\":\"ctc\",\"omega_n\":{\"macro\":[3,3,3],\"micro\":4},\"zeta\":{\"macro\":[1,1,1],\"micro\":1}}"};
  for (int k = 0; k < 7; k++) event(&(Event){.kind = EV_CONTROLLER_CHANGED, .controller = laws[k]});
}

/* acks of every command that has one, room acks, errors of every code, the room list, get_scenario's reply */
static void replies(void) {
  static const CommandType room_cmds[] = {CMD_CREATE_ROOM, CMD_JOIN_ROOM, CMD_LEAVE_ROOM, CMD_CLOSE_ROOM};
  RoomSummary list[] = {{"main", "main", "realtime", "running", "", 1.25, 3, 0, 0, "planar"},
                        {"r1", "LAR \"one\"", "lockstep", "failed", "IDA: too much work", 0.5, 0, 1, 2, NULL}};
  char err[512];
  for (int t = 0; t < CMD_COUNT; t++) {
    int room = 0;
    for (int k = 0; k < 4; k++) room |= room_cmds[k] == (CommandType)t;
    if (t == CMD_GET_STATE || t == CMD_GET_SCENARIO) continue;   /* answered by a state, a scenario */
    for (int k = 0; k < 3; k++) {   /* no id, a number, a string */
      const char *id = k == 0 ? NULL : k == 1 ? "7" : "\"x\"";
      if (room) valid("ack", codec_encode_room_ack(buf, sizeof buf, (CommandType)t, id, 1.5, &list[1]));
      else valid("ack", codec_encode_ack(buf, sizeof buf, (CommandType)t, id, 1.5, t == CMD_PING ? 1.7e9 : -1));
    }
  }
  for (int c = CERR_NONE + 1; c < CERR_COUNT; c++)
    valid("error", codec_encode_error(buf, sizeof buf, (CommandErrorCode)c, c % 2 ? "gains.macro.kp[0]" : NULL, "a message",
                                      c % 2 ? "9" : "\"e\""));
  valid("rooms", codec_encode_rooms(buf, sizeof buf, list, 2, 1, "\"l\""));
  valid("rooms", codec_encode_rooms(buf, sizeof buf, list, 1, 1, "8"));
  for (int i = 0; i < 8; i += 3) {
    char *text = rooms[i].short_view ? codec_encode_scenario_reply(&rooms[i].view, 0, "main", 2.5, "5", err, sizeof err)
                                     : codec_encode_scenario_reply(&rooms[i].def, 1, "r1", 2.5, i == 6 ? "\"g\"" : NULL, err,
                                                                   sizeof err);
    if (!text) fail_msg("%s", err);
    size_t n = strlen(text);
    assert_true(n < sizeof buf);
    memcpy(buf, text, n + 1);
    valid("scenario_reply", (int)n);
    free(text);
  }
}

/* every message kind validates, and every declared property and branch was written */
static void writer_and_declarations_agree(void **state) {
  (void)state;
  state_frames();
  hellos();
  events();
  replies();
  for (int i = 0; i < 7; i++) {
    char where[512];
    if (schema_uncovered(&chk, schema_of(names[i]), "", where, sizeof where))
      fail_msg("%s: %s is declared but no message wrote it", names[i], where);
  }
}

/* the validator refuses what the schemas refuse: a key not declared, one missing, a wrong type */
static void validator_refuses(void **state) {
  (void)state;
  const char *bad[] = {"{\"type\":\"error\",\"code\":\"internal\",\"message\":\"m\",\"extra\":1}",
                       "{\"type\":\"error\",\"code\":\"internal\"}", "{\"type\":\"error\",\"code\":\"nope\",\"message\":\"m\"}",
                       "{\"type\":\"error\",\"code\":\"internal\",\"message\":5}"};
  const cJSON *s = schema_of("error");
  SchemaCheck *c = calloc(1, sizeof *c);
  for (int k = 0; k < 4; k++) {
    cJSON *v = cJSON_Parse(bad[k]);
    assert_false(schema_valid(c, v, s));
    cJSON_Delete(v);
  }
  cJSON *ok = cJSON_Parse("{\"type\":\"error\",\"code\":\"internal\",\"message\":\"m\",\"id\":3}");
  assert_true(schema_valid(c, ok, s));
  cJSON_Delete(ok);
  free(c);
}

static int teardown(void **state) {
  (void)state;
  for (int i = 0; i < N_ROOMS; i++) {
    codec_spatial_scenario_free(&rooms[i].def);
    if (rooms[i].short_view) codec_scenario_free(&rooms[i].view);
  }
  for (int k = 0; k < 7; k++) cJSON_Delete(schemas[k]);
  return 0;
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(writer_and_declarations_agree),
    cmocka_unit_test(hello_robot_extras),
    cmocka_unit_test(hello_robot_is_a_robot_file),
    cmocka_unit_test(validator_refuses),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
