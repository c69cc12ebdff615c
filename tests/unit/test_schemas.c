/* The shipped JSON Schemas (docs/ *.schema.json, protocol/schema/) equal what the codec's field
 * tables generate (issue 20): byte-equal after a canonical dump (keys sorted, no blanks). A
 * shipped file edited by hand, or a table changed without `mmsim schema NAME > FILE`, fails;
 * so does a client or server message without a table. */
#include "testutil.h"

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/command.h"
#include "codec/schema.h"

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
    cmocka_unit_test(canonical_sorts_keys),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
