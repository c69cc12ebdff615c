/* The shipped JSON Schemas (docs/ *.schema.json, protocol/schema/) equal what the codec's field
 * tables generate (issue 20): byte-equal after a canonical dump (keys sorted, no blanks). A
 * shipped file edited by hand, or a table changed without `mmsim schema NAME > FILE`, fails;
 * so does a client or server message without a table. Every shipped scenario validates against
 * the schema of the form its reader reads it in, and every example of protocol/examples against
 * its type's (tests/unit/schema_check.h): a schema that says more than its reader takes fails. */
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/command.h"
#include "codec/schema.h"
#include "schema_check.h"

static void shipped_schemas_equal_the_tables(void **state) {
  (void)state;
  int n;
  const CodecSchema *s = codec_schemas(&n);
  assert_true(n >= 1);
  for (int i = 0; i < n; i++) {
    cJSON *shipped = NULL, *gen = codec_schema(s[i].name);
    char err[512] = "";
    assert_non_null(gen);
    if (codec_read_json_file(s[i].file, &shipped, err, sizeof err)) fail_msg("%s", err);
    char *a = fields_canonical(shipped), *b = fields_canonical(gen);
    assert_non_null(a);
    assert_non_null(b);
    if (strcmp(a, b) != 0) fail_msg("%s differs from `mmsim schema %s`", s[i].file, s[i].name);
    free(a);
    free(b);
    cJSON_Delete(shipped);
    cJSON_Delete(gen);
  }
}

/* every client message of the protocol has its table and its shipped schema among them */
static void every_client_message_is_declared(void **state) {
  (void)state;
  int n, found = 0;
  const CodecSchema *s = codec_schemas(&n);
  for (int t = 0; t < CMD_COUNT; t++) {
    const char *name = codec_command_name((CommandType)t);
    char file[128];
    snprintf(file, sizeof file, "protocol/schema/%s.json", name);
    int k = 0;
    while (k < n && strcmp(s[k].name, name) != 0) k++;
    if (k == n) fail_msg("no schema for the client message %s", name);
    assert_int_equal(s[k].command, t + 1);
    assert_string_equal(s[k].file, file);
    found++;
  }
  assert_int_equal(found, CMD_COUNT);
}

/* every server message has its table and shipped schema too (the get_scenario reply is
 * "scenario_reply": "scenario" names the document), and every file in protocol/schema/ is one of the
 * list's: none is written by hand */
static void every_server_message_is_declared(void **state) {
  (void)state;
  static const char *const msgs[][2] = {{"hello", "hello"}, {"state", "state"}, {"event", "event"}, {"ack", "ack"},
                                        {"error", "error"}, {"rooms", "rooms"}, {"scenario_reply", "scenario"}};
  int n, files = 0;
  const CodecSchema *s = codec_schemas(&n);
  for (int m = 0; m < 7; m++) {
    char file[128];
    snprintf(file, sizeof file, "protocol/schema/%s.json", msgs[m][1]);
    int k = 0;
    while (k < n && strcmp(s[k].name, msgs[m][0]) != 0) k++;
    if (k == n) fail_msg("no schema for the server message %s", msgs[m][0]);
    assert_int_equal(s[k].message, 1);
    assert_non_null(s[k].table);
    assert_string_equal(s[k].file, file);
  }
  DIR *d = opendir("protocol/schema");
  assert_non_null(d);
  for (struct dirent *e; (e = readdir(d));) {
    char file[300];
    if (!strstr(e->d_name, ".json")) continue;
    snprintf(file, sizeof file, "protocol/schema/%s", e->d_name);
    int k = 0;
    while (k < n && strcmp(s[k].file, file) != 0) k++;
    if (k == n) fail_msg("%s is not generated from a table", file);
    files++;
  }
  closedir(d);
  assert_int_equal(files, CMD_COUNT + 7);
}

static SchemaCheck chk;

/* `mmsim schema name` with its numbers as numbers (the codec writes them raw, exact) */
static cJSON *schema_doc(const char *name) {
  cJSON *s = codec_schema(name);
  char *text = cJSON_PrintUnformatted(s);
  cJSON *o = text ? cJSON_Parse(text) : NULL;
  free(text);
  cJSON_Delete(s);
  if (!o) fail_msg("no schema %s", name);
  return o;
}

/* the file at path (read as the readers read it) is valid against `mmsim schema name` */
static void file_valid(const char *path, const char *name) {
  cJSON *doc = NULL, *schema = schema_doc(name);
  char err[512] = "";
  if (codec_read_json_file(path, &doc, err, sizeof err)) fail_msg("%s", err);
  if (!schema_valid(&chk, doc, schema)) fail_msg("%s: not valid against `mmsim schema %s`: %s", path, name, chk.why);
  cJSON_Delete(doc);
  cJSON_Delete(schema);
}

/* the scenarios under dir (its folders too), less the sweep, tune and workspace specs; their count */
static int scenarios_valid(const char *dir) {
  DIR *d = opendir(dir);
  int n = 0;
  assert_non_null(d);
  for (struct dirent *e; (e = readdir(d));) {
    char path[600];
    if (e->d_name[0] == '.') continue;
    snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
    size_t len = strlen(e->d_name);
    if (len < 5 || strcmp(e->d_name + len - 5, ".json") != 0) {
      DIR *sub = opendir(path);
      if (sub) closedir(sub), n += scenarios_valid(path);
      continue;
    }
    cJSON *doc = NULL;
    char err[512] = "";
    if (codec_read_json_file(path, &doc, err, sizeof err)) fail_msg("%s", err);
#define HAS(k) (cJSON_GetObjectItemCaseSensitive(doc, k) != NULL)
    int spec = HAS("grid") || HAS("random") || (HAS("parameters") && HAS("objective")) ||
               (HAS("checks") && (HAS("sky") || HAS("box")));
#undef HAS
    cJSON_Delete(doc);
    if (spec) continue;
    file_valid(path, codec_scenario_is_spatial(path) ? "scenario" : "scenario-short");
    n++;
  }
  closedir(d);
  return n;
}

/* every shipped scenario, of either form, validates against its form's schema */
static void shipped_scenarios_validate(void **state) {
  (void)state;
  assert_true(scenarios_valid("scenarios") >= 15);
}

/* every example message validates against its type's schema (the get_scenario reply's is "scenario_reply") */
static void protocol_examples_validate(void **state) {
  (void)state;
  DIR *d = opendir("protocol/examples");
  int n = 0;
  assert_non_null(d);
  for (struct dirent *e; (e = readdir(d));) {
    char path[600];
    size_t len = strlen(e->d_name);
    if (len < 5 || strcmp(e->d_name + len - 5, ".json") != 0) continue;
    snprintf(path, sizeof path, "protocol/examples/%s", e->d_name);
    cJSON *doc = NULL;
    char err[512] = "", type[64];
    if (codec_read_json_file(path, &doc, err, sizeof err)) fail_msg("%s", err);
    const cJSON *t = cJSON_GetObjectItemCaseSensitive(doc, "type");
    if (!cJSON_IsString(t)) fail_msg("%s: no type", path);
    snprintf(type, sizeof type, "%s", strcmp(t->valuestring, "scenario") ? t->valuestring : "scenario_reply");
    cJSON_Delete(doc);
    file_valid(path, type);
    n++;
  }
  closedir(d);
  assert_true(n >= CMD_COUNT + 7);
}

/* what a reader refuses, the schema refuses, and what it takes the schema takes: a body-named set_trajectory
 * (codec_parse_command), a controller (codec_controller_parse, as set_controller's is applied on the LAR)
 * and the LAR's scenario with another trajectory or controller (codec_spatial_scenario_from_json) */
static int command_read(const char *text) {
  static Command c;
  CommandError e;
  CommandLimits lim = codec_command_limits(1e5);
  return codec_parse_command(text, strlen(text), &lim, &c, &e) == 0;
}
static SpatialDef lar;
static int controller_read(const char *text) {
  SpatialController c;
  char err[512];
  return codec_controller_parse(text, &lar.robot, &c, err, sizeof err) == 0;
}
/* the LAR's scenario with its member key set to text */
static cJSON *lar_with(const char *key, const char *text) {
  cJSON *doc = NULL, *v = cJSON_Parse(text);
  char err[512] = "";
  if (codec_read_json_file("scenarios/lar-spatial.json", &doc, err, sizeof err)) fail_msg("%s", err);
  assert_non_null(v);
  cJSON_DeleteItemFromObjectCaseSensitive(doc, key);
  cJSON_AddItemToObject(doc, key, v);
  return doc;
}
static int scenario_read(const cJSON *doc) {
  static SpatialDef def;
  char err[1024];
  if (codec_spatial_scenario_from_json(doc, &def, "scenarios", err, sizeof err)) return 0;
  codec_spatial_scenario_free(&def);
  return 1;
}
/* text read by read and validated against schema (the controller's: the set_controller's member) agree on ok */
static void agree(const char *schema, const char *text, int ok) {
  cJSON *s = schema_doc(schema), *doc = cJSON_Parse(text);
  const cJSON *sub = s;
  assert_non_null(doc);
  if (!strcmp(schema, "set_controller"))
    sub = cJSON_GetObjectItemCaseSensitive(cJSON_GetObjectItemCaseSensitive(s, "properties"), "controller");
  int read = !strcmp(schema, "set_controller") ? controller_read(text) : command_read(text);
  if (read != ok) fail_msg("%s: the reader %s %s", schema, read ? "takes" : "refuses", text);
  if (schema_valid(&chk, doc, sub) != ok)
    fail_msg("%s: the schema %s %s (%s)", schema, ok ? "refuses" : "takes", text, chk.why);
  cJSON_Delete(doc);
  cJSON_Delete(s);
}
static void scenario_agrees(const char *key, const char *text, int ok) {
  cJSON *s = schema_doc("scenario"), *doc = lar_with(key, text);
  if (scenario_read(doc) != ok) fail_msg("%s %s: the reader %s it", key, text, ok ? "refuses" : "takes");
  if (schema_valid(&chk, doc, s) != ok)
    fail_msg("%s %s: the schema %s it (%s)", key, text, ok ? "refuses" : "takes", chk.why);
  cJSON_Delete(doc);
  cJSON_Delete(s);
}

static void schemas_refuse_what_the_readers_refuse(void **state) {
  (void)state;
  char err[1024];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", &lar, err, sizeof err)) fail_msg("%s", err);
#define WP(t, pose) "{\"type\": \"set_trajectory\", \"waypoints\": [{\"t\": " t ", \"bodies\": {\"LCM\": " pose "}}]}"
  agree("set_trajectory", WP("1e6", "{\"p\": [0, 0, 1e5], \"rotation_deg\": [0, -180, 180]}"), 1);
  agree("set_trajectory", WP("-1e6", "{\"p\": [-1e5, 0], \"rotation_deg\": -180}"), 1);
  agree("set_trajectory", WP("1.5e6", "{\"p\": [0, 0, 1]}"), 0);
  agree("set_trajectory", WP("0", "{\"p\": [0, 0, 1.5e5]}"), 0);
  agree("set_trajectory", WP("0", "{\"p\": [0, 0, 1, 2]}"), 0);
  agree("set_trajectory", WP("0", "{\"rotation_deg\": 181}"), 0);
  agree("set_trajectory", WP("0", "{\"rotation_deg\": [0, 0, -181]}"), 0);
  agree("set_trajectory", WP("0", "{\"rotation_deg\": [0, 0]}"), 0);
  agree("set_trajectory", WP("0", "{\"q\": [0, 0, 1]}"), 0);
  agree("set_trajectory", "{\"type\": \"set_trajectory\", \"waypoints\": [{\"t\": 0}]}", 0);
  agree("set_trajectory", "{\"type\": \"set_trajectory\", \"waypoints\": [{\"t\": 0, \"bodies\": {\"a\": {}, \"b\": {}, "
        "\"c\": {}, \"d\": {}, \"e\": {}, \"f\": {}, \"g\": {}, \"h\": {}, \"i\": {}}}]}", 0);
#undef WP
  agree("set_controller", "{\"law\": \"pd\", \"cable_model\": \"robot\"}", 1);
  agree("set_controller", "{\"law\": \"ctc\", \"omega_n\": {\"LCM\": [1, 1, 1, 2, 2, 2], \"CPM\": 4}, \"zeta\": 0}", 1);
  agree("set_controller", "{\"law\": \"pd_ff\", \"zeta\": 1}", 0);
  agree("set_controller", "{\"law\": \"ctc\", \"omega_n\": 1}", 0);
  agree("set_controller", "{\"law\": \"ctc\", \"omega_n\": 0, \"zeta\": 1}", 0);
  agree("set_controller", "{\"law\": \"ctc\", \"omega_n\": 1, \"zeta\": [1, 1, 1, 1, 1, -1]}", 0);
  agree("set_controller", "{\"law\": \"ctc\", \"omega_n\": [1, 1, 1, 1], \"zeta\": 1}", 0);
  agree("set_controller", "{\"law\": \"ctc\", \"omega_n\": 1, \"zeta\": {\"LCM\": \"1\", \"CPM\": 1}}", 0);
  agree("set_controller", "{\"law\": \"pd\", \"cable_model\": \"elastic\"}", 0);
  agree("set_controller", "{\"law\": \"lqr\"}", 0);
  scenario_agrees("controller", "{\"law\": \"ctc\", \"omega_n\": 2, \"zeta\": 1}", 1);
  scenario_agrees("controller", "{\"law\": \"ctc\", \"omega_n\": -2, \"zeta\": 1}", 0);
  scenario_agrees("trajectory", "{}", 1);
  scenario_agrees("trajectory", "{\"duration\": 5}", 1);
  scenario_agrees("trajectory", "{\"waypoints\": [{\"t\": 0, \"bodies\": {}}, {\"t\": 5, \"bodies\": {\"LCM\": "
                                "{\"p\": [1, 0, 500], \"rotation_deg\": [0, 0, 2]}}}]}", 1);
  scenario_agrees("trajectory", "{\"duration\": 0}", 0);
  scenario_agrees("trajectory", "{\"duration\": 5, \"speed\": 1}", 0);
  scenario_agrees("trajectory", "{\"duration\": 5, \"waypoints\": [{\"t\": 0, \"bodies\": {}}]}", 0);
  scenario_agrees("trajectory", "{\"bodies\": {}, \"waypoints\": [{\"t\": 0, \"bodies\": {}}]}", 0);
  scenario_agrees("trajectory", "{\"waypoints\": []}", 0);
  scenario_agrees("trajectory", "{\"waypoints\": [{\"t\": 2e6, \"bodies\": {}}]}", 0);
  scenario_agrees("trajectory", "{\"bodies\": {\"LCM\": {\"from\": [0, 0, 500], \"speed\": 1}}}", 0);
  codec_spatial_scenario_free(&lar);
}

/* the canonical form sorts keys at every depth and keeps array order */
static void canonical_sorts_keys(void **state) {
  (void)state;
  cJSON *x = cJSON_Parse("{\"b\": {\"z\": 1, \"a\": [3, {\"y\": 0, \"c\": 1}]}, \"a\": true}");
  char *s = fields_canonical(x);
  assert_string_equal(s, "{\"a\":true,\"b\":{\"a\":[3,{\"c\":1,\"y\":0}],\"z\":1}}");
  free(s);
  cJSON_Delete(x);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(shipped_schemas_equal_the_tables),
    cmocka_unit_test(every_client_message_is_declared),
    cmocka_unit_test(every_server_message_is_declared),
    cmocka_unit_test(shipped_scenarios_validate),
    cmocka_unit_test(protocol_examples_validate),
    cmocka_unit_test(schemas_refuse_what_the_readers_refuse),
    cmocka_unit_test(canonical_sorts_keys),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
