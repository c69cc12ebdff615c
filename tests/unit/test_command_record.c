/* Tests of server/codec/command_record.c and codec_command_to_json: every command that
 * changes the simulation, the protocol's examples and randomized ones, is written back and
 * read again into the same members bit for bit (times at %.17g, angles through degrees);
 * record lines round-trip; the scenario line reads back into the definition it hands out as
 * canonical, and that prints as the same text; get_scenario's reply reads back bit for bit. */
#include "testutil.h"

#include <dirent.h>
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/command.h"
#include "codec/command_internal.h"
#include "codec/command_record.h"

#define FRAME_BUF 16384

static CommandLimits lim(void) { return codec_command_limits(1e5); }

static int parse_text(const char *text, Command *c) {
  CommandLimits l = lim();
  CommandError e;
  int rc = codec_parse_command(text, strlen(text), &l, c, &e);
  if (rc) print_error("%s: %s\n", text, e.message);
  return rc;
}

static void same_doubles(const double *a, const double *b, int n, const char *what) {
  if (memcmp(a, b, sizeof(double) * (size_t)n) != 0)
    fail_msg("%s differs: %.17g vs %.17g ...", what, a[0], b[0]);
}

/* the members a command of its type has, compared bit for bit */
static void same_command(const Command *a, const Command *b) {
  assert_int_equal(a->type, b->type);
  switch (a->type) {
    case CMD_SET_GAINS:
      assert_int_equal(a->u.gains.stage, b->u.gains.stage);
      same_doubles(a->u.gains.sg.kp, b->u.gains.sg.kp, 3, "kp");
      same_doubles(a->u.gains.sg.kd, b->u.gains.sg.kd, 3, "kd");
      break;
    case CMD_DISTURBANCE: {
      const DistSpec *x = &a->u.dist, *y = &b->u.dist;
      assert_int_equal(x->target, y->target);
      assert_int_equal(x->kind, y->kind);
      same_doubles(&x->delay, &y->delay, 1, "delay");
      same_doubles(&x->duration, &y->duration, 1, "duration");
      same_doubles(x->F, y->F, 3, "F");
      same_doubles(&x->freq_hz, &y->freq_hz, 1, "freq_hz");
      same_doubles(&x->phase_deg, &y->phase_deg, 1, "phase_deg");
      same_doubles(x->mean, y->mean, 3, "mean");
      same_doubles(x->sigma, y->sigma, 3, "sigma");
      same_doubles(&x->f_c_hz, &y->f_c_hz, 1, "f_c_hz");
      same_doubles(&x->f_min_hz, &y->f_min_hz, 1, "f_min_hz");
      same_doubles(&x->f_max_hz, &y->f_max_hz, 1, "f_max_hz");
      assert_int_equal(x->n, y->n);
      assert_true(x->seed == y->seed);
      break;
    }
    case CMD_STEP:
      assert_int_equal(a->u.step.n, b->u.step.n);
      same_doubles(&a->u.step.dt, &b->u.step.dt, 1, "dt");
      break;
    case CMD_SET_TIME_SCALE:
      same_doubles(&a->u.time_scale, &b->u.time_scale, 1, "time_scale");
      break;
    case CMD_SET_TRAJECTORY:
      assert_int_equal(a->u.traj.relative, b->u.traj.relative);
      assert_int_equal(a->u.traj.tr.n, b->u.traj.tr.n);
      for (int i = 0; i < a->u.traj.tr.n; i++) {
        same_doubles(&a->u.traj.tr.w[i].t, &b->u.traj.tr.w[i].t, 1, "waypoint t");
        same_doubles(a->u.traj.tr.w[i].X, b->u.traj.tr.w[i].X, 3, "waypoint macro");
        same_doubles(a->u.traj.tr.w[i].x, b->u.traj.tr.w[i].x, 3, "waypoint micro");
      }
      break;
    case CMD_SET_RESOLVER:
      assert_int_equal(a->u.resolver, b->u.resolver);
      break;
    default:
      break;
  }
}

/* c -> JSON -> Command again */
static void round_trip(const Command *c) {
  static Command back;
  char buf[FRAME_BUF];
  int n = codec_command_to_json(c, buf, sizeof buf);
  assert_true(n > 0);
  assert_int_equal((size_t)n, strlen(buf));
  assert_null(strchr(buf, '\n'));
  assert_int_equal(parse_text(buf, &back), 0);
  assert_false(back.has_id);
  same_command(c, &back);
}

static char *read_text(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)n + 1);
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) { free(buf); buf = NULL; }
  fclose(f);
  if (buf) buf[n] = '\0';
  return buf;
}

static void examples_round_trip(void **state) {
  (void)state;
  static Command c;
  DIR *d = opendir("protocol/examples");
  assert_non_null(d);
  int n = 0;
  struct dirent *ent;
  while ((ent = readdir(d))) {
    char path[512], *text;
    size_t len = strlen(ent->d_name);
    if (len < 6 || strcmp(ent->d_name + len - 5, ".json") != 0) continue;
    snprintf(path, sizeof path, "protocol/examples/%s", ent->d_name);
    assert_non_null(text = read_text(path));
    CommandLimits l = lim();
    CommandError e;
    if (codec_parse_command(text, strlen(text), &l, &c, &e) == 0 && codec_command_changes_sim(c.type) &&
        !codec_command_is_room_request(c.type)) {
      round_trip(&c);
      n++;
    }
    codec_command_release(&c);
    free(text);
  }
  closedir(d);
  assert_true(n >= 15);   /* every changing command type, every disturbance kind */
}

static void random_commands_round_trip(void **state) {
  (void)state;
  static Command c;
  uint64_t rng = 7;
  char text[4096];
  for (int k = 0; k < 300; k++) {
    double a = test_uniform(&rng, -360, 360), b = test_uniform(&rng, -1000, 1000);
    double t0 = test_uniform(&rng, 0, 100), g = test_uniform(&rng, 0, 1e10);
    snprintf(text, sizeof text,
             "{\"type\":\"set_trajectory\",\"relative\":%s,\"waypoints\":[{\"t\":%.17g,\"macro\":"
             "{\"x\":%.17g,\"y\":0.1,\"phi_deg\":%.17g}},{\"t\":%.17g,\"macro\":{\"x\":0.3,\"y\":-0.7,"
             "\"phi_deg\":%.3f},\"micro\":{\"x\":1e-3,\"y\":0.2,\"psi_deg\":%.17g}}]}",
             k % 2 ? "true" : "false", t0, b, a, t0 + 1.5, a / 7, -a / 3);
    assert_int_equal(parse_text(text, &c), 0);
    round_trip(&c);
    /* the body-named form: a lone angle (2-D), a rotation vector, a pose without p, a name to escape */
    snprintf(text, sizeof text,
             "{\"type\":\"set_trajectory\",\"relative\":%s,\"waypoints\":[{\"t\":%.17g,\"bodies\":{\"macro\":"
             "{\"p\":[%.17g,0.1],\"rotation_deg\":%.17g},\"mi\\\"cro\":{}}},{\"t\":%.17g,\"bodies\":{\"LCM\":{\"p\":"
             "[0.3,-0.7,%.17g],\"rotation_deg\":[%.17g,0,%.3f]},\"CPM\":{\"rotation_deg\":[1,2,3]}}}]}",
             k % 2 ? "true" : "false", t0, b, a / 2, t0 + 1.5, b / 3, a / 7, -a / 3);
    assert_int_equal(parse_text(text, &c), 0);
    assert_true(c.u.traj.bodies && c.u.traj.bt.n == 2 && c.u.traj.bt.n_poses == 4 && c.u.traj.bt.n_names == 4);
    round_trip(&c);
    snprintf(text, sizeof text, "{\"type\":\"set_gains\",\"stage\":\"%s\",\"kp\":[%.17g,1e5,0.1],\"kd\":[3,%.17g,0]}",
             k % 2 ? "macro" : "micro", g, g / 3);
    assert_int_equal(parse_text(text, &c), 0);
    round_trip(&c);
    snprintf(text, sizeof text, "{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"sine\",\"F\":[%.17g,0,1],"
             "\"freq_hz\":%.17g,\"phase_deg\":%.17g,\"delay\":%.17g}", b / 100, 0.01 + t0 / 2, a, t0);
    assert_int_equal(parse_text(text, &c), 0);
    round_trip(&c);
    snprintf(text, sizeof text, "{\"type\":\"step\",\"dt\":%.17g}", 0.001 + t0 / 2);
    assert_int_equal(parse_text(text, &c), 0);
    round_trip(&c);
  }
}

static void auth_is_never_written(void **state) {
  (void)state;
  static Command c;
  char buf[512];
  assert_int_equal(parse_text("{\"type\":\"auth\",\"token\":\"abc\"}", &c), 0);
  assert_int_equal(c.type, CMD_AUTH);
  assert_string_equal(c.u.token, "abc");
  assert_false(codec_command_changes_sim(CMD_AUTH));
  assert_int_equal(codec_command_to_json(&c, buf, sizeof buf), -1);
  assert_int_equal(codec_record_command(buf, sizeof buf, 1.0, &c, 0), -1);
  /* a buffer too small is refused, not overrun */
  assert_int_equal(parse_text("{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kd\":[4,5,6]}", &c), 0);
  assert_int_equal(codec_command_to_json(&c, buf, 20), -1);
  assert_int_equal(codec_record_command(buf, 40, 1.0, &c, 0), -1);
}

/* cJSON's allocations, the k-th of which fails (0: none) */
static long alloc_count, alloc_fail_at;
static void *failing_malloc(size_t n) { return ++alloc_count == alloc_fail_at ? NULL : malloc(n); }

/* out of memory anywhere in the writer: the command is refused (-1), never written in part (a
 * recording that lost a waypoint or a pose would replay another motion) */
static void out_of_memory_is_refused(void **state) {
  (void)state;
  static Command c;
  static char full[4096], buf[4096];
  static const char *const texts[] = {
    "{\"type\":\"set_trajectory\",\"relative\":true,\"waypoints\":[{\"t\":0,\"bodies\":{\"LCM\":{\"p\":[0,0,500],"
    "\"rotation_deg\":[0,0,1]},\"CPM\":{\"rotation_deg\":2}}},{\"t\":5,\"bodies\":{}},{\"t\":6,\"bodies\":{\"LCM\":"
    "{\"p\":[5,0]}}}]}",
    "{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0,\"macro\":{\"x\":1,\"y\":2,\"phi_deg\":-5}}]}",
    "{\"type\":\"set_gains\",\"body\":\"LCM\",\"kp\":[1,2,3,4,5,6],\"kd\":[1,2,3,4,5,6]}",
    "{\"type\":\"set_controller\",\"controller\":{\"law\":\"ctc\",\"omega_n\":{\"LCM\":[1,2,3,4,5,6]},\"zeta\":0.5}}",
    "{\"type\":\"disturbance\",\"target\":\"micro\",\"kind\":\"gust\",\"mean\":[1,2,3],\"sigma\":[1,1,1]}",
  };
  cJSON_Hooks hooks = {failing_malloc, free}, plain = {malloc, free};
  for (size_t i = 0; i < sizeof texts / sizeof texts[0]; i++) {
    assert_int_equal(parse_text(texts[i], &c), 0);
    int n = codec_command_to_json(&c, full, sizeof full), refused = 0;
    assert_true(n > 0);
    for (long k = 1; k < 100000; k++) {
      alloc_count = 0, alloc_fail_at = k;
      cJSON_InitHooks(&hooks);
      int m = codec_command_to_json(&c, buf, sizeof buf);
      cJSON_InitHooks(&plain);
      if (alloc_count < k) break;   /* every allocation has failed once */
      refused += m < 0;
      if (m >= 0) assert_string_equal(buf, full);
    }
    assert_true(refused > 0);
  }
}

static void record_lines_round_trip(void **state) {
  (void)state;
  static Command c;
  static RecordLine rl;
  char line[FRAME_BUF];
  CommandLimits l = lim();
  char err[256];
  const double t = 4.6670041400029731;
  assert_int_equal(parse_text("{\"type\":\"disturbance\",\"id\":5,\"target\":\"macro\",\"kind\":\"gust\","
                              "\"mean\":[800,400,0],\"sigma\":[300,300,0],\"n\":8,\"seed\":42}", &c), 0);
  int n = codec_record_command(line, sizeof line, t, &c, 0);
  assert_true(n > 0 && line[n - 1] == '\n');
  assert_null(strstr(line, "\"id\""));
  assert_int_equal(codec_record_parse(line, (size_t)n, &l, &rl, NULL, NULL, err, sizeof err), 0);
  assert_int_equal(rl.kind, REC_COMMAND);
  assert_true(rl.t == t);
  assert_false(rl.end_of_run);
  same_command(&c, &rl.cmd);

  assert_int_equal(parse_text("{\"type\":\"reset\"}", &c), 0);
  n = codec_record_command(line, sizeof line, 15.0, &c, 1);
  assert_string_equal(line, "{\"type\":\"command\",\"t\":15,\"command\":{\"type\":\"reset\"},\"source\":\"end_of_run\"}\n");
  assert_int_equal(codec_record_parse(line, (size_t)n, &l, &rl, NULL, NULL, err, sizeof err), 0);
  assert_true(rl.end_of_run && rl.cmd.type == CMD_RESET && rl.t == 15.0);

  n = codec_record_failure(line, sizeof line, 0.1 + 0.2, "IDA \"failed\"\n at t");
  assert_int_equal(codec_record_parse(line, (size_t)n, &l, &rl, NULL, NULL, err, sizeof err), 0);
  assert_true(rl.kind == REC_FAILURE && rl.t == 0.1 + 0.2);
  assert_string_equal(rl.message, "IDA \"failed\"\n at t");   /* the message back, for the replay's summary */
  n = codec_record_end(line, sizeof line, 1.0 / 3.0);
  assert_int_equal(codec_record_parse(line, (size_t)n, &l, &rl, NULL, NULL, err, sizeof err), 0);
  assert_true(rl.kind == REC_END && rl.t == 1.0 / 3.0);
  n = codec_record_restart(line, sizeof line, 0.1);
  assert_string_equal(line, "{\"type\":\"restart\",\"t\":0.10000000000000001}\n");
  assert_int_equal(codec_record_parse(line, (size_t)n, &l, &rl, NULL, NULL, err, sizeof err), 0);
  assert_true(rl.kind == REC_RESTART && rl.t == 0.1);
  assert_int_equal(codec_record_end(line, 10, 0.1), -1);   /* cap too small */

  /* what a replay must refuse, with the member named */
  static const char *const bad[][2] = {
    {"{\"type\":\"command\",\"t\":1,\"command\":{\"type\":\"ping\"}}", "command"},
    {"{\"type\":\"command\",\"t\":-1,\"command\":{\"type\":\"reset\"}}", "t"},
    {"{\"type\":\"command\",\"command\":{\"type\":\"reset\"}}", "t"},
    {"{\"type\":\"command\",\"t\":1,\"command\":{\"type\":\"set_gains\"}}", "command"},
    {"{\"type\":\"command\",\"t\":1,\"command\":{\"type\":\"reset\"},\"source\":\"me\"}", "source"},
    {"{\"type\":\"end\",\"t\":1,\"x\":2}", "x"},
    {"{\"type\":\"failure\",\"t\":1,\"message\":3}", "message"},
    {"{\"type\":\"film\",\"t\":1}", "type"},
    {"{\"type\":\"scenario\",\"scenario\":{}}", "scenario"},
    {"[1]", "type"},
    {"{\"type\":\"end\",\"t\":1", "line"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    if (codec_record_parse(bad[i][0], strlen(bad[i][0]), &l, &rl, NULL, NULL, err, sizeof err) == 0)
      fail_msg("accepted %s", bad[i][0]);
    if (!strstr(err, bad[i][1])) fail_msg("%s: message '%s' does not name %s", bad[i][0], err, bad[i][1]);
  }
}

static void scenario_line_is_canonical(void **state) {
  (void)state;
  static SimDef def, canon, back;
  char err[512];
  CommandLimits l = lim();
  static RecordLine rl;
  assert_int_equal(codec_load_scenario_file("scenarios/paper.json", &def, err, sizeof err), 0);
  /* angles that do not survive 15 digits */
  def.traj.w[1].X[2] = -5.0 * (3.14159265358979323846 / 180.0) * (1 + 3e-16);
  def.traj.w[1].x[2] = def.traj.w[1].X[2];
  def.params.theta_A[0] *= 1 + 2e-16;
  char *line = codec_record_scenario(&def, 0, &canon, err, sizeof err);
  assert_non_null(line);
  size_t n = strlen(line);
  assert_true(n > 100 && line[n - 1] == '\n');
  assert_int_equal(strncmp(line, "{\"type\":\"scenario\",\"scenario\":{", 31), 0);
  assert_int_equal(codec_record_parse(line, n, &l, &rl, &back, NULL, err, sizeof err), 0);
  assert_int_equal(rl.kind, REC_SCENARIO);
  assert_memory_equal(&back.params, &canon.params, sizeof back.params);
  assert_int_equal(back.traj.n, canon.traj.n);
  for (int i = 0; i < back.traj.n; i++) {
    same_doubles(back.traj.w[i].X, canon.traj.w[i].X, 3, "X");
    same_doubles(back.traj.w[i].x, canon.traj.w[i].x, 3, "x");
  }
  assert_int_equal(back.n_dist, canon.n_dist);
  same_doubles(back.dist[0].gust.mean, canon.dist[0].gust.mean, 3, "gust mean");
  same_doubles(back.dist[0].gust.amp[0], canon.dist[0].gust.amp[0], GUST_MAX_COMPONENTS, "gust amp");
  same_doubles(back.dist[0].gust.phase[1], canon.dist[0].gust.phase[1], GUST_MAX_COMPONENTS, "gust phase");
  same_doubles(&back.duration, &canon.duration, 1, "duration");
  /* and the canonical definition writes the same line again */
  static SimDef canon2;
  char *again = codec_record_scenario(&canon, 0, &canon2, err, sizeof err);
  assert_non_null(again);
  assert_string_equal(again, line);
  free(again);
  codec_scenario_free(&canon2);
  /* given both forms' definitions, a short-form line fills the SimDef */
  static SpatialDef sdef, scanon, sback;
  assert_int_equal(codec_record_parse(line, n, &l, &rl, &canon2, &sback, err, sizeof err), 0);
  assert_int_equal(rl.spatial, 0);
  codec_scenario_free(&canon2);
  free(line);
  /* and a body-named one the SpatialDef, read back as its canonical definition */
  assert_int_equal(codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &sdef, err, sizeof err), 0);
  sdef.robot.body[0].mass = nextafter(sdef.robot.body[0].mass, 0);
  assert_non_null(line = codec_record_scenario(&sdef, 1, &scanon, err, sizeof err));
  assert_int_equal(codec_record_parse(line, strlen(line), &l, &rl, &canon2, &sback, err, sizeof err), 0);
  assert_int_equal(rl.spatial, 1);
  same_doubles(&sback.robot.body[0].mass, &scanon.robot.body[0].mass, 1, "LCM mass");
  free(line);
  codec_spatial_scenario_free(&sback);
  codec_spatial_scenario_free(&scanon);
  codec_spatial_scenario_free(&sdef);
  codec_scenario_free(&back);
  codec_scenario_free(&canon);
  codec_scenario_free(&def);
}

/* the reply's "scenario" object (and checks its other members) */
static cJSON *reply_scenario(const char *text, const char *room) {
  cJSON *msg = cJSON_Parse(text);
  assert_non_null(msg);
  assert_string_equal(cJSON_GetObjectItem(msg, "type")->valuestring, "scenario");
  assert_string_equal(cJSON_GetObjectItem(msg, "id")->valuestring, "gs-1");
  assert_string_equal(cJSON_GetObjectItem(msg, "room")->valuestring, room);
  assert_true(cJSON_GetObjectItem(msg, "t")->valuedouble == 2.5);
  cJSON *sc = cJSON_DetachItemFromObject(msg, "scenario");
  cJSON_Delete(msg);
  assert_non_null(sc);
  return sc;
}

static void scenario_reply_is_exact(void **state) {
  (void)state;
  static SimDef def, back;
  static SpatialDef sdef, sback;
  char err[512];
  /* numbers whose last bit cJSON's 15 digits would lose */
  assert_int_equal(codec_load_scenario_file("scenarios/paper.json", &def, err, sizeof err), 0);
  def.dist[0].gust.amp[0][3] = nextafter(def.dist[0].gust.amp[0][3], 1e9);
  def.gains[SIM_MICRO].kp[1] *= 1 + 3e-16;
  char *text = codec_encode_scenario_reply(&def, 0, "r7", 2.5, "\"gs-1\"", err, sizeof err);
  assert_non_null(text);
  cJSON *sc = reply_scenario(text, "r7");
  assert_int_equal(codec_scenario_from_json(sc, &back, NULL, err, sizeof err), 0);
  same_doubles(back.dist[0].gust.amp[0], def.dist[0].gust.amp[0], GUST_MAX_COMPONENTS, "gust amp");
  same_doubles(back.gains[SIM_MICRO].kp, def.gains[SIM_MICRO].kp, 3, "micro kp");
  assert_memory_equal(&back.params, &def.params, sizeof back.params);
  cJSON_Delete(sc);
  free(text);
  /* the same for a spatial room's definition */
  assert_int_equal(codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &sdef, err, sizeof err), 0);
  sdef.gains[1].kd[4] *= 1 + 3e-16;
  sdef.robot.body[0].mass = nextafter(sdef.robot.body[0].mass, 0);
  text = codec_encode_scenario_reply(&sdef, 1, "main", 2.5, "\"gs-1\"", err, sizeof err);
  assert_non_null(text);
  sc = reply_scenario(text, "main");
  assert_int_equal(codec_spatial_scenario_from_json(sc, &sback, NULL, err, sizeof err), 0);
  same_doubles(sback.gains[1].kd, sdef.gains[1].kd, 6, "CPM kd");
  same_doubles(&sback.robot.body[0].mass, &sdef.robot.body[0].mass, 1, "LCM mass");
  same_doubles(sback.dist[0].gust.amp[1], sdef.dist[0].gust.amp[1], GUST_MAX_COMPONENTS, "gust amp");
  cJSON_Delete(sc);
  free(text);
  codec_spatial_scenario_free(&sback);
  codec_spatial_scenario_free(&sdef);
  codec_scenario_free(&back);
  codec_scenario_free(&def);
}

/* the oracle: every precision from 1 to 17 until one reads back, then a shorter positional twin */
static void shortest_by_every_precision(double v, char buf[32]) {
  char cand[32];
  int prec = 1;
  for (; prec <= 17; prec++) {
    snprintf(buf, 32, "%.*g", prec, v);
    if (strtod(buf, NULL) == v) break;
  }
  for (int more = prec + 1; strchr(buf, 'e') && more <= 17; more++) {
    snprintf(cand, sizeof cand, "%.*g", more, v);
    if (strlen(cand) < strlen(buf) && strtod(cand, NULL) == v) memcpy(buf, cand, sizeof cand);
  }
}

/* codec_exact_numbers writes the oracle's text for any bits, integers, short decimals at every
 * scale, subnormals and the edges */
static void exact_numbers_are_the_shortest(void **state) {
  (void)state;
  enum { N = 200000 };
  static const double edges[] = {0.0, -0.0, 5e-324, DBL_MIN, DBL_MAX, 1e5, 5e4, 20, 120, 1e16, 1.2345678901234567e16,
                                 9007199254740993.0, 0.1, 1e-5, 1e21, 1e22, -636.3961030678928};
  uint64_t x = 88172645463325252u;
  cJSON *a = cJSON_CreateArray();
  double *v = malloc(N * sizeof *v);
  assert_non_null(v);
  for (int i = 0; i < N; i++) {
    x ^= x << 13, x ^= x >> 7, x ^= x << 17;
    uint64_t r = x >> 11;
    switch (i % 5) {
    case 0: memcpy(&v[i], &x, sizeof x); break;                                          /* any bits */
    case 1: v[i] = (double)(r % 2000001) - 1e6; break;                                  /* integers */
    case 2: v[i] = (double)(r % 100000) * pow(10, (int)(r % 41) - 20); break;           /* short decimals */
    case 3: v[i] = ldexp((double)(r % 4096 + 1), (int)(r % 2200) - 1100); break;        /* subnormals to huge */
    default: v[i] = i / 5 < (int)(sizeof edges / sizeof edges[0]) ? edges[i / 5] : (double)r * 1e-7;
    }
    if (!isfinite(v[i])) v[i] = (double)i;
    cJSON_AddItemToArray(a, cJSON_CreateNumber(v[i]));
  }
  assert_int_equal(codec_exact_numbers(a), 0);
  int i = 0;
  for (const cJSON *e = a->child; e; e = e->next, i++) {
    char want[32];
    shortest_by_every_precision(v[i], want);
    assert_true(cJSON_IsRaw(e));
    if (strcmp(e->valuestring, want) != 0) fail_msg("%.17g: written %s, the shortest %s", v[i], e->valuestring, want);
  }
  assert_int_equal(i, N);
  cJSON_Delete(a);
  free(v);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(examples_round_trip),
    cmocka_unit_test(random_commands_round_trip),
    cmocka_unit_test(auth_is_never_written),
    cmocka_unit_test(out_of_memory_is_refused),
    cmocka_unit_test(record_lines_round_trip),
    cmocka_unit_test(scenario_line_is_canonical),
    cmocka_unit_test(scenario_reply_is_exact),
    cmocka_unit_test(exact_numbers_are_the_shortest),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
