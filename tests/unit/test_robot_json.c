/* Tests of server/codec/robot_json.c and server/model/robot.c: the paper's robot file is Table 1
 * exactly, the LAR file is the issue's robot, bad robot files get messages naming the field, and
 * a robot survives a JSON round trip. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"

static int robot_from_text(const char *text, Robot *r, char *err, size_t errlen) {
  cJSON *root = NULL;
  if (codec_parse(text, strlen(text), "robot", &root, err, errlen)) return -1;
  int rc = codec_robot_from_json(root, r, err, errlen);
  cJSON_Delete(root);
  return rc;
}

static void paper_robot_file_is_table1_exactly(void **state) {
  (void)state;
  Robot r;
  ModelParams p, def = model_default_params();
  char err[512] = "";
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(r.dim, 2);
  if (codec_robot_params(&r, &p, err, sizeof err)) fail_msg("%s", err);
  assert_memory_equal(&p, &def, sizeof p);
}

/* the paper's §2 workspace bound is data: the paper's file sets "workspace" as the short form's robot
 * does; other files default to false; written back only when set; a non-boolean is refused by name */
static void workspace_bound_is_a_robot_key(void **state) {
  (void)state;
  Robot r, q;
  ModelParams def = model_default_params();
  char err[512] = "";
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  robot_from_params(&def, &q);
  assert_int_equal(r.workspace, 1);
  assert_int_equal(q.workspace, 1);
  cJSON *o = codec_robot_to_json(&r);
  assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(o, "workspace")));
  cJSON_Delete(o);
  if (codec_load_robot_file("robots/planar-2x6.json", &r, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(r.workspace, 0);
  o = codec_robot_to_json(&r);
  assert_null(cJSON_GetObjectItemCaseSensitive(o, "workspace"));
  cJSON_Delete(o);
  cJSON *root = NULL;
  if (codec_read_json_file("robots/paper-2x4rpr.json", &root, err, sizeof err)) fail_msg("%s", err);
  cJSON_ReplaceItemInObjectCaseSensitive(root, "workspace", cJSON_CreateNumber(1));
  assert_int_not_equal(codec_robot_from_json(root, &r, err, sizeof err), 0);
  assert_non_null(strstr(err, "workspace"));
  cJSON_Delete(root);
}

static void paper_params_as_robot_come_back(void **state) {
  (void)state;
  Robot r;
  ModelParams p, def = model_default_params();
  char err[512] = "";
  robot_from_params(&def, &r);
  assert_int_equal(robot_check(&r, err, sizeof err), 0);
  assert_true(r.air_density == ROBOT_AIR_DENSITY);   /* as the robot file's default (normalize wrote 0) */
  if (codec_robot_params(&r, &p, err, sizeof err)) fail_msg("%s", err);
  assert_memory_equal(&p, &def, sizeof p);
}

/* issue 14's LAR: 2 bodies, 16 cables in k-major order, the lift is 1.2 x the weight of both
 * platforms and all cables at home */
static void lar_file_is_the_issues_robot(void **state) {
  (void)state;
  Robot r;
  SpatialData d;
  char err[512] = "";
  if (codec_load_robot_file("robots/lar-spatial.json", &r, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(r.dim, 3);
  assert_int_equal(r.n_bodies, 2);
  assert_int_equal(r.n_cables, 16);
  assert_int_equal(r.n_loads, 1);
  for (int i = 0; i < 16; i++) assert_close(r.cable[i].EA, i < 8 ? 1e7 : 1e6, 0);   /* assumed (docs/robot.md) */
  spatial_home(&r, &d);
  spatial_kinematics(&r, &d);
  double weight = r.body[0].mass + r.body[1].mass;
  for (int i = 0; i < 16; i++) weight += r.cable[i].rho * d.L[i];
  assert_close(r.load[0].force[2], 1.2 * 9.81 * weight, 1e-12);
  /* first tether: ground winch at azimuth 50 deg, radius 900; LCM point at azimuth 0, z = +2 */
  assert_close(d.A[0][0], 900 * cos(50 * M_PI / 180), 1e-12);
  assert_close(d.B[0][0], 10.0, 1e-12);
  assert_close(d.B[0][2], 502.0, 1e-12);
  /* second one: s = -1, azimuth 40 deg and 90 deg, z = -2 */
  assert_close(d.A[1][1], 900 * sin(40 * M_PI / 180), 1e-12);
  assert_close(d.B[1][1], 10.0, 1e-12);
  assert_close(d.B[1][2], 498.0, 1e-12);
  for (int i = 8; i < 16; i++) {
    assert_int_equal(r.cable[i].anchor, 0);
    assert_int_equal(r.cable[i].body, 1);
    assert_close(d.A[i][2], 498.0, 1e-12);
    assert_close(d.B[i][2], 485.5, 1e-12);
  }
}

static void robot_round_trips_through_json(void **state) {
  (void)state;
  Robot r, back;
  char err[512] = "";
  if (codec_load_robot_file("robots/lar-spatial.json", &r, err, sizeof err)) fail_msg("%s", err);
  cJSON *o = codec_robot_to_json(&r);
  assert_non_null(o);
  if (codec_robot_from_json(o, &back, err, sizeof err)) fail_msg("%s", err);
  cJSON_Delete(o);
  assert_memory_equal(&r, &back, sizeof r);
}

#define CABLE3(anchor, body) "{\"anchor\": \"" anchor "\", \"anchor_point\": [1, 0, 0], \"body\": \"" body \
  "\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [-10, 10]}"
#define SEVEN(anchor, body) CABLE3(anchor, body) "," CABLE3(anchor, body) "," CABLE3(anchor, body) "," \
  CABLE3(anchor, body) "," CABLE3(anchor, body) "," CABLE3(anchor, body) "," CABLE3(anchor, body)
#define BODY3 "{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}"

#define CABLEC(extra) "{\"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], " \
  "\"density\": 0.1, \"tension_limits\": [-10, 10]" extra "}," CABLE3("ground", "P") "," CABLE3("ground", "P") "," \
  CABLE3("ground", "P") "," CABLE3("ground", "P") "," CABLE3("ground", "P") "," CABLE3("ground", "P")

/* the catenary LAR file is the rigid one with model, EA and diameter on the eight tethers, and they survive
 * the JSON round trip */
static void catenary_file_round_trips(void **state) {
  (void)state;
  Robot r, rigid, back;
  char err[512] = "";
  if (codec_load_robot_file("robots/lar-catenary.json", &r, err, sizeof err)) fail_msg("%s", err);
  if (codec_load_robot_file("robots/lar-spatial.json", &rigid, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(r.n_cables, 16);
  for (int i = 0; i < r.n_cables; i++) {
    int tether = r.cable[i].anchor == ROBOT_GROUND;
    assert_int_equal(r.cable[i].model, tether ? ROBOT_CABLE_CATENARY : ROBOT_CABLE_RIGID);
    assert_true(r.cable[i].EA == (tether ? 1e7 : 1e6));
    assert_int_equal(rigid.cable[i].model, ROBOT_CABLE_RIGID);
    rigid.cable[i].model = r.cable[i].model;
    rigid.cable[i].EA = r.cable[i].EA;
    assert_true(r.cable[i].diameter == (tether ? 0.014 : 0.0));   /* the tethers feel a wind (issue 22) */
    rigid.cable[i].diameter = r.cable[i].diameter;
  }
  memcpy(rigid.name, r.name, sizeof r.name);
  assert_memory_equal(&r, &rigid, sizeof r);
  cJSON *o = codec_robot_to_json(&r);
  assert_non_null(o);
  if (codec_robot_from_json(o, &back, err, sizeof err)) fail_msg("%s", err);
  assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "cables"), 0), "model")->valuestring, "catenary");
  assert_null(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(o, "cables"), 8), "model"));
  cJSON_Delete(o);
  assert_memory_equal(&r, &back, sizeof r);
}

/* each bad robot with the start of the message it must give */
static void bad_robots_name_the_field(void **state) {
  (void)state;
  static const struct { const char *text, *msg; } cases[] = {
    {"[]", "root: expected an object"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" SEVEN("ground", "P") "], \"colour\": 1}", "colour: unknown key"},
    {"{\"bodies\": [" BODY3 "], \"cables\": [" SEVEN("ground", "P") "]}", "dim: missing"},
    {"{\"dim\": 4, \"bodies\": [" BODY3 "], \"cables\": [" SEVEN("ground", "P") "]}", "dim: expected an integer in [2, 3]"},
    {"{\"dim\": 3, \"cables\": [" SEVEN("ground", "P") "]}", "bodies: missing"},
    {"{\"dim\": 3, \"bodies\": [{\"name\": \"P\", \"mass\": -1, \"inertia\": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}], \"cables\": []}", "bodies[0].mass: must be in [1e-06, 1e+09] kg (got -1)"},
    {"{\"dim\": 3, \"bodies\": [{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1, 0, 0], [0, 1, 0]]}], \"cables\": []}", "bodies[0].inertia: expected an array of 3 rows"},
    {"{\"dim\": 3, \"bodies\": [{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1, 0, 0], [0, 1, 0], [0, 0, \"x\"]]}], \"cables\": []}", "bodies[0].inertia[2]: expected a number"},
    {"{\"dim\": 3, \"bodies\": [{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1, 0, 0], [0, -1, 0], [0, 0, 1]]}], \"cables\": [" SEVEN("ground", "P") "]}", "bodies[0].inertia: must be positive definite"},
    {"{\"dim\": 3, \"bodies\": [{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1, 0.5, 0], [0, 1, 0], [0, 0, 1]]}], \"cables\": [" SEVEN("ground", "P") "]}", "bodies[0].inertia: must be symmetric"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "," BODY3 "], \"cables\": []}", "bodies[1].name: 'P' is already bodies[0]"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" SEVEN("ground", "Q") "]}", "cables[0].body: no body named 'Q'"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" SEVEN("P", "P") "]}", "cables[0].anchor: must be the ground or a body listed before"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLE3("ground", "P") "]}", "bodies[0]: needs at least 7 cables"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"anchor\": \"ground\", \"anchor_point\": [1, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [-10, 10]}]}", "cables[0].anchor_point: expected an array of 3 numbers (got 2 elements)"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": -0.1, \"tension_limits\": [-10, 10]}]}", "cables[0].density: must be in [0, 100000] kg/m (got -0.1)"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [10, -10]}]}", "cables[0].tension_limits: expected [min, max] with min < max"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" SEVEN("ground", "P") "], \"loads\": [{\"body\": \"P\", \"point\": [0, 0, 0], \"force\": [0, 0]}]}", "loads[0].force: expected an array of 3 numbers"},
    {"{\"dim\": 3, \"bodies\": [{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1, 0, 0], [0, 1, 0], [0, 0, 1]], \"orientation\": [1, 1, 0, 0]}], \"cables\": [" SEVEN("ground", "P") "]}", "bodies[0].orientation: must be a unit quaternion"},
    {"{\"dim\": 2, \"bodies\": [{\"name\": \"P\", \"mass\": 1, \"inertia\": [[1]]}], \"cables\": []}", "bodies[0].inertia: expected a number"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"catenary\"") "]}", "cables[0].EA: missing"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"catenary\", \"EA\": 0") "]}", "cables[0].EA: must be > 0"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"catenary\", \"EA\": -5") "]}", "cables[0].EA: must be > 0"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"catenary\", \"EA\": 1e999") "]}", "cables[0].EA:"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"catenary\", \"EA\": \"NaN\"") "]}", "cables[0].EA: expected a number"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"rope\", \"EA\": 1") "]}", "cables[0].model: expected \"rigid\", \"catenary\" or \"lumped\" (got 'rope')"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": 1") "]}", "cables[0].model: expected \"rigid\", \"catenary\" or \"lumped\""},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"lumped\"") "]}", "cables[0].EA: missing (a lumped cable"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"lumped\", \"EA\": 1e7, \"segments\": 1") "]}", "cables[0].segments: expected an integer in [2, 200]"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"lumped\", \"EA\": 1e7, \"segments\": 201") "]}", "cables[0].segments: expected an integer in [2, 200]"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"lumped\", \"EA\": 1e7, \"segments\": 2.5") "]}", "cables[0].segments:"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"lumped\", \"EA\": 1e7, \"damping_ratio\": -1") "]}", "cables[0].damping_ratio: must be >= 0 (got -1)"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [" CABLEC(", \"model\": \"catenary\", \"EA\": 1e7, \"segments\": 20") "]}", "cables[0].segments: only for a \"lumped\" cable"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [-10, 10], \"EA\": 0}]}", "cables[0].EA: must be > 0 N"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [-10, 10], \"EA\": \"stiff\"}]}", "cables[0].EA: expected a number"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"name\": \"P2\", \"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [0, 10]}, " SEVEN("ground", "P") "]}", "cables[1].name: 'P2' is already the name of cables[0]"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"name\": \"a-very-long-cable-name\", \"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [0, 10]}]}", "cables[0].name: expected 1 to 15 characters"},
    {"{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"name\": 7, \"anchor\": \"ground\", \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1, \"tension_limits\": [0, 10]}]}", "cables[0].name: expected a string"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Robot r;
    memset(&r, 0x5a, sizeof r);
    Robot before = r;
    char err[512] = "";
    if (robot_from_text(cases[k].text, &r, err, sizeof err) == 0) fail_msg("case %zu accepted", k);
    if (strncmp(err, cases[k].msg, strlen(cases[k].msg)) != 0)
      fail_msg("case %zu: got '%s', want '%s...'", k, err, cases[k].msg);
    assert_memory_equal(&r, &before, sizeof r);   /* nothing changed */
  }
}

/* a dim-2 robot of another shape loads (it is a valid robot) but the planar model refuses it,
 * saying which shape it takes */
/* cables without a name are named per body as the dashboard names them: L1..L8, C1..C8 on the
 * LAR, M1..M6 and m1..m6 on the planar 2x6 (macro, micro); the paper's A1..A4, a1..a4; a name
 * in the file is kept */
static void cables_are_named(void **state) {
  (void)state;
  Robot r, p;
  ModelParams def = model_default_params();
  char err[512] = "", want[16];
  if (codec_load_robot_file("robots/lar-spatial.json", &r, err, sizeof err)) fail_msg("%s", err);
  for (int i = 0; i < 16; i++) {
    snprintf(want, sizeof want, "%c%d", i < 8 ? 'L' : 'C', i % 8 + 1);
    assert_string_equal(r.cable[i].name, want);
  }
  if (codec_load_robot_file("robots/planar-2x6.json", &r, err, sizeof err)) fail_msg("%s", err);
  for (int i = 0; i < 12; i++) {
    snprintf(want, sizeof want, "%c%d", i < 6 ? 'M' : 'm', i % 6 + 1);
    assert_string_equal(r.cable[i].name, want);
  }
  robot_from_params(&def, &p);
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  for (int i = 0; i < 8; i++) {
    snprintf(want, sizeof want, "%c%d", i < 4 ? 'A' : 'a', i % 4 + 1);
    assert_string_equal(r.cable[i].name, want);
    assert_string_equal(p.cable[i].name, want);
  }
  if (robot_from_text("{\"dim\": 3, \"bodies\": [" BODY3 "], \"cables\": [{\"name\": \"north\", \"anchor\": \"ground\","
                      " \"anchor_point\": [1, 0, 0], \"body\": \"P\", \"point\": [0, 0, 0], \"density\": 0.1,"
                      " \"tension_limits\": [0, 10]}, " SEVEN("ground", "P") "]}", &r, err, sizeof err))
    fail_msg("%s", err);
  assert_string_equal(r.cable[0].name, "north");
  assert_string_equal(r.cable[1].name, "P2");
  assert_string_equal(r.cable[7].name, "P8");
}

static void dim2_robot_of_another_shape_is_refused_by_the_planar_model(void **state) {
  (void)state;
  Robot r;
  ModelParams p;
  char err[512] = "";
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  r.cable[2].B0[0] *= 1.5;   /* one macro point off the R_B circle */
  assert_int_equal(codec_robot_params(&r, &p, err, sizeof err), -1);
  assert_non_null(strstr(err, "2x4RPR shape"));
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  r.cable[5].tau_min = -10;   /* asymmetric limits */
  assert_int_equal(codec_robot_params(&r, &p, err, sizeof err), -1);
  assert_non_null(strstr(err, "cables[5].tension_limits"));
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  r.cable[1].model = ROBOT_CABLE_CATENARY;   /* the planar model has rigid cables only */
  r.cable[1].EA = 1e7;
  assert_int_equal(codec_robot_params(&r, &p, err, sizeof err), -1);
  assert_non_null(strstr(err, "cables[1].model"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(paper_robot_file_is_table1_exactly),
    cmocka_unit_test(workspace_bound_is_a_robot_key),
    cmocka_unit_test(paper_params_as_robot_come_back),
    cmocka_unit_test(lar_file_is_the_issues_robot),
    cmocka_unit_test(robot_round_trips_through_json),
    cmocka_unit_test(catenary_file_round_trips),
    cmocka_unit_test(bad_robots_name_the_field),
    cmocka_unit_test(dim2_robot_of_another_shape_is_refused_by_the_planar_model),
    cmocka_unit_test(cables_are_named),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
