/* Tests of server/codec/command_json.c: every client example of protocol/examples parses, each
 * message type's members land in the Command, and a table of bad inputs gets the expected
 * error code and names the field; input is not NUL-terminated. */
#include "testutil.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>

#include "codec/command.h"

static const double DEG = 3.14159265358979323846 / 180.0;

/* parse text from a heap copy without a terminating NUL, so reading past len is caught by ASan */
static int parse(const char *text, Command *c, CommandError *e) {
  size_t n = strlen(text);
  char *buf = malloc(n ? n : 1);
  assert_non_null(buf);
  memcpy(buf, text, n);
  CommandLimits lim = codec_command_limits(1e5);
  int rc = codec_parse_command(buf, n, &lim, c, e);
  free(buf);
  return rc;
}

static char *read_text(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)n + 1);
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = NULL; }
  fclose(f);
  if (buf) { buf[n] = '\0'; *len = (size_t)n; }
  return buf;
}

/* a gust's frequencies by the scenario files' names f_c, f_min, f_max as well; both is an error */
static void test_gust_frequency_names(void **state) {
  (void)state;
  Command a, b;
  CommandError e;
  assert_int_equal(parse("{\"type\": \"disturbance\", \"target\": \"macro\", \"kind\": \"gust\", \"mean\": [1, 0, 0],"
                         " \"sigma\": [1, 1, 0], \"f_c_hz\": 0.2, \"f_min_hz\": 0.02, \"f_max_hz\": 3}", &a, &e), 0);
  assert_int_equal(parse("{\"type\": \"disturbance\", \"target\": \"macro\", \"kind\": \"gust\", \"mean\": [1, 0, 0],"
                         " \"sigma\": [1, 1, 0], \"f_c\": 0.2, \"f_min\": 0.02, \"f_max\": 3}", &b, &e), 0);
  assert_true(a.u.dist.f_c_hz == 0.2 && b.u.dist.f_c_hz == 0.2);
  assert_true(a.u.dist.f_min_hz == b.u.dist.f_min_hz && a.u.dist.f_max_hz == b.u.dist.f_max_hz);
  assert_true(b.u.dist.f_max_hz == 3.0);
  assert_int_equal(parse("{\"type\": \"disturbance\", \"target\": \"macro\", \"kind\": \"gust\", \"mean\": [1, 0, 0],"
                         " \"sigma\": [1, 1, 0], \"f_c\": 0.2, \"f_c_hz\": 0.2}", &b, &e), -1);
  assert_string_equal(e.field, "f_c");
}

static void test_examples_parse(void **state) {
  (void)state;
  static const char *const server_types[] = {"\"hello\"", "\"state\"", "\"event\"", "\"ack\"", "\"error\"",
                                             "\"rooms\"", "\"scenario\""};
  DIR *d = opendir("protocol/examples");
  assert_non_null(d);
  int parsed = 0;
  struct dirent *ent;
  while ((ent = readdir(d))) {
    size_t n = strlen(ent->d_name);
    if (n < 6 || strcmp(ent->d_name + n - 5, ".json") != 0) continue;
    char path[512], *text;
    size_t len = 0;
    snprintf(path, sizeof path, "protocol/examples/%s", ent->d_name);
    assert_non_null(text = read_text(path, &len));
    /* server messages are not commands: they must be refused as bad_type */
    int is_server = 0;
    const char *ty = strstr(text, "\"type\": ");
    assert_non_null(ty);
    for (size_t i = 0; i < sizeof server_types / sizeof server_types[0]; i++)
      if (strncmp(ty + 8, server_types[i], strlen(server_types[i])) == 0) is_server = 1;
    Command c;
    CommandError e;
    CommandLimits lim = codec_command_limits(1e5);
    int rc = codec_parse_command(text, len, &lim, &c, &e);
    if (is_server) {
      assert_int_equal(rc, -1);
      assert_int_equal(e.code, CERR_BAD_TYPE);
    } else {
      if (rc != 0) fail_msg("%s: %s", path, e.message);
      codec_command_release(&c);
      parsed++;
    }
    free(text);
  }
  closedir(d);
  assert_true(parsed >= 13);
}

static void test_members_land(void **state) {
  (void)state;
  Command c;
  CommandError e;
  assert_int_equal(parse("{\"type\":\"set_gains\",\"id\":\"a\\\"b\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kd\":[4,5,6e7]}", &c, &e), 0);
  assert_int_equal(c.type, CMD_SET_GAINS);
  assert_int_equal(c.has_id, 1);
  assert_string_equal(c.id, "\"a\\\"b\"");
  assert_int_equal(c.u.gains.stage, SIM_MICRO);
  assert_close(c.u.gains.sg.kp[1], 2.0, 0);
  assert_close(c.u.gains.sg.kd[2], 6e7, 0);

  assert_int_equal(parse("{\"type\":\"subscribe\",\"rate_hz\":60,\"fields\":[\"cables\",\"macro\"],\"id\":-12}", &c, &e), 0);
  assert_string_equal(c.id, "-12");
  assert_close(c.u.subscribe.rate_hz, 60.0, 0);
  assert_int_equal(c.u.subscribe.fields, FRAME_F_CABLES | FRAME_F_MACRO);
  assert_int_equal(parse("{\"type\":\"subscribe\",\"rate_hz\":1}", &c, &e), 0);
  assert_int_equal(c.has_id, 0);
  assert_int_equal(c.u.subscribe.fields, FRAME_F_ALL);
  assert_int_equal(parse("{\"type\":\"subscribe\",\"rate_hz\":120,\"fields\":[]}", &c, &e), 0);
  assert_int_equal(c.u.subscribe.fields, 0);

  assert_int_equal(parse("{\"type\":\"disturbance\",\"target\":\"macro\",\"kind\":\"sine\",\"F\":[1,0,0],\"freq_hz\":0.5,\"phase_deg\":90,\"delay\":2}", &c, &e), 0);
  assert_int_equal(c.u.dist.kind, DIST_SINE);
  assert_int_equal(c.u.dist.target, DIST_MACRO);
  Disturbance d;
  char err[200];
  assert_int_equal(codec_dist_build(&c.u.dist, 3.0, &d, err, sizeof err), 0);
  assert_close(d.start, 5.0, 1e-15);
  assert_close(d.phase, 90.0 * DEG, 1e-15);
  assert_close(d.freq, 0.5, 0);

  /* a body by name and the full wrench: the name kept for the room to resolve, six components */
  assert_int_equal(parse("{\"type\":\"disturbance\",\"target\":\"LCM\",\"kind\":\"step\",\"F\":[1,2,3,4,5,6]}", &c, &e), 0);
  assert_string_equal(c.u.dist.body, "LCM");
  assert_int_equal(c.u.dist.six, 1);
  assert_close(c.u.dist.F[5], 6.0, 0);
  assert_int_equal(parse("{\"type\":\"disturbance\",\"target\":\"tip\",\"kind\":\"gust\",\"mean\":[1,2,3,4,5,6],\"sigma\":[1,1,1,1,1,2],\"n\":4}", &c, &e), 0);
  assert_int_equal(codec_dist_build(&(DistSpec){.kind = DIST_GUST, .six = 1, .target = 2, .sigma = {0, 0, 0, 0, 0, 2},
                                                .f_c_hz = 0.1, .f_min_hz = 0.01, .f_max_hz = 2, .n = 4, .seed = 1},
                                    0.0, &d, err, sizeof err), 0);
  assert_int_equal(d.gust.n[5], 4);
  assert_int_equal(d.gust.n[2], 0);
  assert_int_equal(parse("{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"gust\",\"mean\":[1,2,0],\"sigma\":[3,3,0],\"n\":8,\"seed\":7}", &c, &e), 0);
  assert_int_equal(codec_dist_build(&c.u.dist, 0.0, &d, err, sizeof err), 0);
  assert_int_equal(d.gust.n[0], 8);
  assert_close(d.gust.mean[1], 2.0, 0);

  /* a live wind: velocity, a synthesized gust, shear; the recording writes it back the same */
  assert_int_equal(parse("{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[10,0,0],\"sigma\":[2.5,0,0],\"n\":20,\"seed\":22,"
                         "\"shear\":{\"z_ref\":10,\"alpha\":0.14},\"delay\":1}", &c, &e), 0);
  assert_int_equal(codec_dist_build(&c.u.dist, 2.0, &d, err, sizeof err), 0);
  assert_int_equal(d.kind, DIST_WIND);
  assert_close(d.start, 3.0, 0);
  assert_close(d.gust.mean[0], 10.0, 0);
  assert_int_equal(d.gust.n[0], 20);
  assert_int_equal(d.gust.n[1], 0);
  assert_close(d.shear_z_ref, 10.0, 0);
  assert_close(d.shear_alpha, 0.14, 0);
  char line[2048];
  Command back;
  assert_true(codec_command_to_json(&c, line, sizeof line) > 0);
  assert_int_equal(parse(line, &back, &e), 0);
  assert_memory_equal(&back.u.dist, &c.u.dist, sizeof c.u.dist);
  assert_int_equal(parse("{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[0,5,0]}", &c, &e), 0);   /* no gust */
  assert_int_equal(codec_dist_build(&c.u.dist, 0.0, &d, err, sizeof err), 0);
  assert_int_equal(d.gust.n[0] + d.gust.n[1] + d.gust.n[2], 0);
  /* a set_gains parsed into the same Command after a disturbance goes by its stage, not by stale bytes */
  memset(&c, 0x41, sizeof c);
  assert_int_equal(parse("{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kd\":[4,5,6]}", &c, &e), 0);
  assert_int_equal(c.u.gains.body[0], '\0');

  assert_int_equal(parse("{\"type\":\"step\",\"n\":3}", &c, &e), 0);
  assert_int_equal(c.u.step.n, 3);
  assert_int_equal(parse("{\"type\":\"step\",\"dt\":0.25}", &c, &e), 0);
  assert_close(c.u.step.dt, 0.25, 0);

  assert_int_equal(parse("{\"type\":\"set_trajectory\",\"relative\":true,\"waypoints\":[{\"t\":0,\"macro\":{\"x\":1,\"y\":2,\"phi_deg\":-5}},"
                         "{\"t\":5,\"macro\":{\"x\":0,\"y\":0,\"phi_deg\":0},\"micro\":{\"x\":0.1,\"y\":0,\"psi_deg\":1}}]}", &c, &e), 0);
  assert_int_equal(c.u.traj.relative, 1);
  assert_int_equal(c.u.traj.tr.n, 2);
  assert_close(c.u.traj.tr.w[0].x[2], -5.0 * DEG, 1e-15);   /* micro defaults to macro */
  assert_close(c.u.traj.tr.w[1].x[0], 0.1, 0);

  assert_int_equal(parse(" {\"type\":\"set_resolver\",\"resolver\":\"feasible\"}\n", &c, &e), 0);
  assert_int_equal(c.u.resolver, SIM_RESOLVER_FEASIBLE);
  assert_int_equal(parse("{\"type\":\"set_controller\",\"controller\":{\"law\":\"ctc\",\"omega_n\":{\"LCM\":[1,2,3,4,5,6]},\"zeta\":0.5}}", &c, &e), 0);
  assert_int_equal(c.type, CMD_SET_CONTROLLER);
  assert_string_equal(c.u.controller, "{\"law\":\"ctc\",\"omega_n\":{\"LCM\":[1,2,3,4,5,6]},\"zeta\":0.5}");
  assert_int_equal(parse("{\"type\":\"set_controller\",\"controller\":{\"law\":\"pd\",\"cable_model\":\"robot\"}}", &c, &e), 0);
  assert_string_equal(c.u.controller, "{\"law\":\"pd\",\"cable_model\":\"robot\"}");
  assert_int_equal(parse("{\"type\":\"set_time_scale\",\"time_scale\":0}", &c, &e), 0);
  assert_close(c.u.time_scale, 0.0, 0);
  assert_int_equal(parse("{\"type\":\"create_room\",\"scenario\":\"paper.json\",\"clock\":\"lockstep\",\"name\":\"x\"}", &c, &e), 0);
  assert_true(c.u.room.lockstep == 1 && c.u.room.duration == -1.0 && c.u.room.end == -1);   /* not given: the scenario's */
  assert_string_equal(c.u.room.file, "paper.json");
  assert_int_equal(parse("{\"type\":\"create_room\",\"scenario\":\"p\",\"duration\":0,\"end\":\"restart\"}", &c, &e), 0);
  assert_true(c.u.room.lockstep == 0 && c.u.room.duration == 0.0 && c.u.room.end == SIM_END_RESTART);
  assert_int_equal(parse("{\"type\":\"join_room\",\"room\":\"r-1_b\"}", &c, &e), 0);
  assert_string_equal(c.u.room.room, "r-1_b");
  assert_int_equal(parse("{\"type\":\"ping\",\"id\":9007199254740991}", &c, &e), 0);
  assert_string_equal(c.id, "9007199254740991");
}

typedef struct Bad {
  const char *text;
  CommandErrorCode code;
  const char *field;         /* expected e.field */
} Bad;

static const Bad bad[] = {
  {"{\"type\":", CERR_BAD_JSON, "type"},
  {"", CERR_BAD_JSON, ""},
  {"[1,2]", CERR_BAD_JSON, ""},
  {"{\"type\":\"ping\"} x", CERR_BAD_JSON, ""},
  {"{\"type\":\"ping\",\"id\":\"\xff\"}", CERR_BAD_JSON, ""},
  {"{}", CERR_BAD_TYPE, "type"},
  {"{\"type\":5}", CERR_BAD_TYPE, "type"},
  {"{\"type\":\"state\"}", CERR_BAD_TYPE, "type"},
  {"{\"type\":\"fly\",\"id\":1}", CERR_BAD_TYPE, "type"},
  {"{\"type\":\"ping\",\"x\":1}", CERR_UNKNOWN_FIELD, "x"},
  {"{\"type\":\"ping\",\"id\":1.5}", CERR_BAD_FIELD, "id"},
  {"{\"type\":\"ping\",\"id\":[1]}", CERR_BAD_FIELD, "id"},
  {"{\"type\":\"ping\",\"id\":\"0123456789012345678901234567890123456789012345678901234567890123456789\"}", CERR_BAD_FIELD, "id"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "kp"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,\"2\",3],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "kp[1]"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,-2,3],\"kd\":[1,2,3]}", CERR_OUT_OF_RANGE, "kp[1]"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kd\":[1,2,1e300]}", CERR_OUT_OF_RANGE, "kd[2]"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,1e999],\"kd\":[1,2,3]}", CERR_NOT_FINITE, "kp[2]"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,\"NaN\"],\"kd\":[1,2,3]}", CERR_NOT_FINITE, "kp[2]"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,NaN],\"kd\":[1,2,3]}", CERR_NOT_FINITE, "kp[2]"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kd\":-Infinity}", CERR_NOT_FINITE, "kd"},
  {"{\"type\":\"set_gains\",\"stage\":\"nano\",\"kp\":[1,2,3],\"kd\":[1,2,3]}", CERR_OUT_OF_RANGE, "stage"},
  {"{\"type\":\"set_gains\",\"stage\":1,\"kp\":[1,2,3],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "stage"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3]}", CERR_BAD_FIELD, "kd"},
  {"{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kp\":[1,2,3],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "kp"},
  {"{\"type\":\"subscribe\",\"rate_hz\":0}", CERR_OUT_OF_RANGE, "rate_hz"},
  {"{\"type\":\"subscribe\",\"rate_hz\":121}", CERR_OUT_OF_RANGE, "rate_hz"},
  {"{\"type\":\"subscribe\",\"rate_hz\":\"30\"}", CERR_BAD_FIELD, "rate_hz"},
  {"{\"type\":\"subscribe\"}", CERR_BAD_FIELD, "rate_hz"},
  {"{\"type\":\"subscribe\",\"rate_hz\":30,\"fields\":[\"macro\",\"wind\"]}", CERR_OUT_OF_RANGE, "fields[1]"},
  {"{\"type\":\"subscribe\",\"rate_hz\":30,\"fields\":[\"macro\",\"macro\"]}", CERR_BAD_FIELD, "fields[1]"},
  {"{\"type\":\"subscribe\",\"rate_hz\":30,\"fields\":\"macro\"}", CERR_BAD_FIELD, "fields"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\",\"F\":[1e6,0,0]}", CERR_OUT_OF_RANGE, "F[0]"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\"}", CERR_BAD_FIELD, "F"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"csv\",\"F\":[1,0,0]}", CERR_OUT_OF_RANGE, "kind"},
  {"{\"type\":\"disturbance\",\"target\":\"a-body-name-longer-than-31-characters\",\"kind\":\"step\",\"F\":[1,0,0]}", CERR_OUT_OF_RANGE, "target"},
  {"{\"type\":\"disturbance\",\"target\":\"LCM\",\"kind\":\"step\",\"F\":[1,0,0,0]}", CERR_BAD_FIELD, "F"},
  {"{\"type\":\"disturbance\",\"target\":\"LCM\",\"kind\":\"gust\",\"mean\":[1,0,0,0,0,0],\"sigma\":[1,0,0]}", CERR_BAD_FIELD, "sigma"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\",\"F\":[1,0,0],\"freq_hz\":1}", CERR_UNKNOWN_FIELD, "freq_hz"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"pulse\",\"F\":[1,0,0]}", CERR_BAD_FIELD, "duration"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"pulse\",\"F\":[1,0,0],\"duration\":0}", CERR_OUT_OF_RANGE, "duration"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"step\",\"F\":[1,0,0],\"delay\":-1}", CERR_OUT_OF_RANGE, "delay"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"sine\",\"F\":[1,0,0]}", CERR_BAD_FIELD, "freq_hz"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"gust\",\"mean\":[1,0,0],\"sigma\":[5e4,0,0]}", CERR_OUT_OF_RANGE, "sigma[0]"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"gust\",\"mean\":[1,0,0],\"sigma\":[1,0,0],\"n\":65}", CERR_OUT_OF_RANGE, "n"},
  {"{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"gust\",\"mean\":[1,0,0],\"sigma\":[1,0,0],\"f_min_hz\":3}", CERR_OUT_OF_RANGE, "f_max_hz"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\"}", CERR_BAD_FIELD, "velocity"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\",\"target\":\"macro\",\"velocity\":[1,0,0]}", CERR_UNKNOWN_FIELD, "target"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[200,0,0]}", CERR_OUT_OF_RANGE, "velocity[0]"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[100,0,0],\"sigma\":[20,0,0]}", CERR_OUT_OF_RANGE, "sigma[0]"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[1,0,0],\"shear\":{\"z_ref\":0,\"alpha\":0.1}}", CERR_OUT_OF_RANGE, "shear.z_ref"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[1,0,0],\"shear\":{\"z_ref\":10,\"beta\":0.1}}", CERR_UNKNOWN_FIELD, "shear.beta"},
  {"{\"type\":\"disturbance\",\"kind\":\"wind\",\"velocity\":[1,0,0],\"F\":[1,0,0]}", CERR_UNKNOWN_FIELD, "F"},
  {"{\"type\":\"step\"}", CERR_BAD_FIELD, "n"},
  {"{\"type\":\"step\",\"n\":1,\"dt\":1}", CERR_BAD_FIELD, "dt"},
  {"{\"type\":\"step\",\"n\":0}", CERR_OUT_OF_RANGE, "n"},
  {"{\"type\":\"step\",\"n\":2.5}", CERR_BAD_FIELD, "n"},
  {"{\"type\":\"step\",\"dt\":0}", CERR_OUT_OF_RANGE, "dt"},
  {"{\"type\":\"set_time_scale\",\"time_scale\":-1}", CERR_OUT_OF_RANGE, "time_scale"},
  {"{\"type\":\"set_time_scale\",\"time_scale\":null}", CERR_BAD_FIELD, "time_scale"},
  {"{\"type\":\"set_resolver\",\"resolver\":\"lsq\"}", CERR_OUT_OF_RANGE, "resolver"},
  {"{\"type\":\"set_controller\"}", CERR_BAD_FIELD, "controller"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"lqr\"}}", CERR_BAD_FIELD, "controller.law"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"ctc\",\"omega_n\":[1,2,3,4,5,6,7],\"zeta\":1}}", CERR_BAD_FIELD, "controller.omega_n"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"pd\",\"cable_model\":\"sagging\"}}", CERR_BAD_FIELD, "controller.cable_model"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"pd\",\"cable_model\":1}}", CERR_BAD_FIELD, "controller.cable_model"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"ctc\",\"omega_n\":{\"A\":[1,\"x\"]},\"zeta\":1}}", CERR_BAD_FIELD, "controller.omega_n.A[1]"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"pd\",\"kp\":1}}", CERR_UNKNOWN_FIELD, "controller.kp"},
  {"{\"type\":\"set_controller\",\"controller\":{\"law\":\"pd\"},\"x\":1}", CERR_UNKNOWN_FIELD, "x"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[]}", CERR_OUT_OF_RANGE, "waypoints"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":{\"p\":[1]}}}]}", CERR_BAD_FIELD, "waypoints[0].bodies.LCM.p"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":{\"rotation_deg\":[1,2]}}}]}", CERR_BAD_FIELD, "waypoints[0].bodies.LCM.rotation_deg"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":{\"p\":[0,\"a\",0]}}}]}", CERR_BAD_FIELD, "waypoints[0].bodies.LCM.p[1]"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":[0,0,1]}}]}", CERR_BAD_FIELD, "waypoints[0].bodies.LCM"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":{\"p\":[0,0,1]},\"LCM\":{\"p\":[0,0,2]}}}]}", CERR_BAD_FIELD, "waypoints[0].bodies.LCM"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{}},{\"t\":1,\"macro\":{\"x\":0,\"y\":0,\"phi_deg\":0}}]}", CERR_UNKNOWN_FIELD, "waypoints[1].macro"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"a\":{},\"b\":{},\"c\":{},\"d\":{},\"e\":{},\"f\":{},\"g\":{},\"h\":{},\"i\":{}}}]}", CERR_BAD_FIELD, "waypoints[0].bodies.i"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":{}}", CERR_BAD_FIELD, "waypoints"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"macro\":{\"x\":0,\"y\":0,\"phi_deg\":0}},{\"t\":0,\"macro\":{\"x\":0,\"y\":0,\"phi_deg\":0}}]}", CERR_OUT_OF_RANGE, "waypoints[1].t"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"macro\":{\"x\":0,\"y\":\"a\",\"phi_deg\":0}}]}", CERR_BAD_FIELD, "waypoints[0].macro.y"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"macro\":{\"x\":0,\"y\":0,\"psi_deg\":0}}]}", CERR_UNKNOWN_FIELD, "waypoints[0].macro.psi_deg"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0}]}", CERR_BAD_FIELD, "waypoints[0].macro"},
  {"{\"type\":\"set_trajectory\",\"relative\":1,\"waypoints\":[{\"t\":0,\"macro\":{\"x\":0,\"y\":0,\"phi_deg\":0}}]}", CERR_BAD_FIELD, "relative"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"macro\":{\"x\":5000,\"y\":0,\"phi_deg\":0}}]}", CERR_OUT_OF_RANGE, "waypoints[0].macro.x"},
  /* the tables of the other commands: the codes the hand readers gave */
  {"{\"type\":\"set_gains\",\"body\":\"\",\"kp\":[1,2,3],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "body"},
  {"{\"type\":\"set_gains\",\"stage\":\"macro\",\"body\":\"LCM\",\"kp\":[1,2,3],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "body"},
  {"{\"type\":\"set_gains\",\"body\":\"LCM\",\"kp\":[1,2,3,4,5,6],\"kd\":[1,2,3]}", CERR_BAD_FIELD, "kd"},
  {"{\"type\":\"auth\",\"token\":\"\"}", CERR_OUT_OF_RANGE, "token"},
  {"{\"type\":\"join_room\",\"room\":\"../x\"}", CERR_BAD_FIELD, "room"},
  {"{\"type\":\"close_room\",\"room\":\"0123456789012345678901234567890123\"}", CERR_OUT_OF_RANGE, "room"},
  {"{\"type\":\"create_room\",\"scenario\":\"paper.json\",\"clock\":\"fast\"}", CERR_BAD_FIELD, "clock"},
  {"{\"type\":\"create_room\",\"scenario\":\"paper.json\",\"end\":\"stop\"}", CERR_BAD_FIELD, "end"},
  {"{\"type\":\"create_room\",\"scenario\":\"paper.json\",\"name\":\"a\\u0001\"}", CERR_BAD_FIELD, "name"},
  {"{\"type\":\"create_room\",\"scenario\":\"paper.json\",\"duration\":-1}", CERR_OUT_OF_RANGE, "duration"},
  {"{\"type\":\"create_room\",\"scenario\":\".x\"}", CERR_BAD_FIELD, "scenario"},
  {"{\"type\":\"create_room\"}", CERR_BAD_FIELD, "scenario"},
};

static void test_bad_inputs(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    Command c;
    CommandError e;
    int rc = parse(bad[i].text, &c, &e);
    if (rc != -1 || e.code != bad[i].code || strcmp(e.field, bad[i].field) != 0)
      fail_msg("case %zu %s: rc %d code %s field '%s' message '%s' (want %s '%s')", i, bad[i].text,
               rc, codec_error_name(e.code), e.field, e.message, codec_error_name(bad[i].code),
               bad[i].field);
    /* the message names the field */
    if (bad[i].field[0]) assert_non_null(strstr(e.message, bad[i].field));
  }
}

static void test_id_echoed_on_error(void **state) {
  (void)state;
  Command c;
  CommandError e;
  assert_int_equal(parse("{\"id\":\"x-1\",\"type\":\"set_time_scale\",\"time_scale\":\"fast\"}", &c, &e), -1);
  assert_int_equal(e.code, CERR_BAD_FIELD);
  assert_int_equal(c.has_id, 1);
  assert_string_equal(c.id, "\"x-1\"");
}

static void test_too_large_and_fragments(void **state) {
  (void)state;
  Command c;
  CommandError e;
  size_t n = CMD_MAX_BYTES + 1;
  char *buf = malloc(n);
  memset(buf, ' ', n);
  CommandLimits lim = codec_command_limits(1e5);
  assert_int_equal(codec_parse_command(buf, n, &lim, &c, &e), -1);
  assert_int_equal(e.code, CERR_TOO_LARGE);
  /* the same bytes as the first len of a longer message must not read beyond len */
  const char *text = "{\"type\":\"ping\"}{\"type\":";
  assert_int_equal(codec_parse_command(text, 15, &lim, &c, &e), 0);
  assert_int_equal(c.type, CMD_PING);
  free(buf);
}

/* a body's rotation_deg that is neither a number nor an array of 3: the message gives both forms
 * (the parser does not know the robot's dim), with what it got */
static void test_rotation_forms_named(void **state) {
  (void)state;
  static const char *const bad[][2] = {
    {"[5]", "(got 1 element)"}, {"\"x\"", "(got a string)"}, {"[1,2,3,4]", "(got 4 elements)"}};
  for (int i = 0; i < 3; i++) {
    char text[256];
    snprintf(text, sizeof text, "{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"macro\":"
             "{\"rotation_deg\":%s}}}]}", bad[i][0]);
    Command c;
    CommandError e;
    assert_int_equal(parse(text, &c, &e), -1);
    assert_int_equal(e.code, CERR_BAD_FIELD);
    assert_string_equal(e.field, "waypoints[0].bodies.macro.rotation_deg");
    assert_non_null(strstr(e.message, "one number (the angle about z, dim 2) or an array of 3 numbers"));
    assert_non_null(strstr(e.message, bad[i][1]));
  }
  /* an entry out of range still names the entry, and says its unit as the 2-D angle does */
  Command c;
  CommandError e;
  assert_int_equal(parse("{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":{\"rotation_deg\":[0,500,0]}}}]}",
                         &c, &e), -1);
  assert_string_equal(e.field, "waypoints[0].bodies.LCM.rotation_deg[1]");
  assert_string_equal(e.message, "waypoints[0].bodies.LCM.rotation_deg[1]: must be in [-180, 180] deg (got 500)");
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_rotation_forms_named),
    cmocka_unit_test(test_examples_parse),
    cmocka_unit_test(test_gust_frequency_names),
    cmocka_unit_test(test_members_land),
    cmocka_unit_test(test_bad_inputs),
    cmocka_unit_test(test_id_echoed_on_error),
    cmocka_unit_test(test_too_large_and_fragments),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
