/* Tests of server/codec/fields.c, the generic reader, writer and schema emitter of field
 * tables, on a small table of their own: every kind of field read, defaulted, range-checked
 * and written back; the errors name the full path; the schema says what the table says. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/fields.h"

typedef struct Item { char key[8]; double w; } Item;
typedef struct Part { double x; int k; } Part;
typedef struct Doc {
  char name[8];
  int dim, mode, n_parts, n_items;
  double gain, v[3], pair[2];
  int64_t big;
  Part part[2];
  Item item[2];
  Part sub;
} Doc;

static const char *const modes[] = {"off", "on", "auto", NULL};
static const Field part_fields[] = {
  {.key = "x", .type = FT_NUM, .off = offsetof(Part, x), .flags = FIELD_REQ | FIELD_GT, .hi = 10, .unit = "m"},
  {.key = "k", .type = FT_INT, .off = offsetof(Part, k), .flags = FIELD_DEF, .lo = 1, .hi = 5, .def = 2},
};
static const FieldTable part_table = {part_fields, 2, sizeof(Part), "a part", NULL, NULL, NULL};
static const Field item_fields[] = {{.key = "w", .type = FT_NUM, .off = offsetof(Item, w), .flags = FIELD_REQ}};
static const FieldTable item_table = {item_fields, 1, sizeof(Item), NULL, NULL, NULL, NULL};
static const Field doc_fields[] = {
  {.key = "name", .type = FT_STR, .off = offsetof(Doc, name), .n = 8, .flags = FIELD_OMIT0},
  {.key = "dim", .type = FT_INT, .off = offsetof(Doc, dim), .flags = FIELD_REQ, .lo = 2, .hi = 3},
  {.key = "mode", .type = FT_ENUM, .off = offsetof(Doc, mode), .flags = FIELD_DEF, .names = modes, .def = 2},
  {.key = "gain", .type = FT_NUM, .off = offsetof(Doc, gain), .flags = FIELD_DEF, .hi = INFINITY, .def = 1.5,
   .doc = "a gain"},
  {.key = "v", .type = FT_VEC, .off = offsetof(Doc, v), .n = FIELD_DIM, .lo = -1, .hi = 1},
  {.key = "pair", .type = FT_VEC, .off = offsetof(Doc, pair), .n = 2, .flags = FIELD_DIM3},
  {.key = "big", .type = FT_INT, .off = offsetof(Doc, big), .n = 8, .hi = 9007199254740991.0},
  {.key = "parts", .type = FT_LIST, .off = offsetof(Doc, part), .n = 2, .lo = 1, .sub = &part_table,
   .count_off = offsetof(Doc, n_parts)},
  {.key = "items", .type = FT_MAP, .off = offsetof(Doc, item), .n = 2, .sub = &item_table,
   .count_off = offsetof(Doc, n_items), .key_off = offsetof(Item, key), .key_n = 8},
  {.key = "sub", .type = FT_OBJ, .off = offsetof(Doc, sub), .flags = FIELD_OMIT0, .sub = &part_table},
};
static const FieldTable doc_table = {doc_fields, FIELDS_N(doc_fields), sizeof(Doc), "a doc", NULL, NULL, NULL};

static int read_text(const char *text, Doc *d, char *err, size_t n) {
  cJSON *o = cJSON_Parse(text);
  FieldsCtx ctx = {.dim = 3};
  memset(d, 0, sizeof *d);
  int rc = o ? fields_read(o, "", &doc_table, d, &ctx, err, n) : -2;
  cJSON_Delete(o);
  return rc;
}

static void reads_defaults_and_writes_back(void **state) {
  (void)state;
  Doc d, back;
  char err[256] = "";
  if (read_text("{\"dim\": 2, \"v\": [0.5, -1], \"big\": 123456789012, \"parts\": [{\"x\": 3}],"
                " \"items\": {\"a\": {\"w\": 1}, \"b\": {\"w\": 2}}}", &d, err, sizeof err))
    fail_msg("%s", err);
  assert_int_equal(d.dim, 2);
  assert_int_equal(d.mode, 2);                 /* the defaults */
  assert_true(d.gain == 1.5 && d.part[0].k == 2);
  assert_true(d.v[0] == 0.5 && d.v[1] == -1 && d.v[2] == 0);
  assert_true(d.big == 123456789012LL);
  assert_int_equal(d.n_parts, 1);
  assert_int_equal(d.n_items, 2);
  assert_string_equal(d.item[1].key, "b");
  assert_true(d.item[1].w == 2);
  FieldsCtx ctx = {.dim = 2};
  cJSON *o = fields_write(&doc_table, &d, &ctx);
  char *s = cJSON_PrintUnformatted(o);
  /* defaults, zero "absent" fields and the dim-3 pair are left out; the rest in table order */
  assert_string_equal(s, "{\"dim\":2,\"v\":[0.5,-1],\"big\":123456789012,\"parts\":[{\"x\":3}],"
                         "\"items\":{\"a\":{\"w\":1},\"b\":{\"w\":2}}}");
  free(s);
  s = cJSON_PrintUnformatted(o);
  if (read_text(s, &back, err, sizeof err)) fail_msg("%s", err);
  free(s);
  cJSON_Delete(o);
  assert_memory_equal(&d, &back, sizeof d);
}

static void errors_name_the_full_path(void **state) {
  (void)state;
  static const struct { const char *text, *want; } cases[] = {
    {"[1]", "root: expected an object"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"colour\": 1}", "colour: unknown key"},
    {"{\"parts\": [{\"x\": 1}]}", "dim: missing"},
    {"{\"dim\": 4, \"parts\": [{\"x\": 1}]}", "dim: expected an integer in [2, 3] (got 4)"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"mode\": \"up\"}", "mode: expected \"off\", \"on\" or \"auto\" (got 'up')"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"gain\": -1}", "gain: must be >= 0 (got -1)"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"gain\": 1e999}", "gain: not a finite number"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"v\": [0, 0]}", "v: expected an array of 3 numbers (got 2 elements)"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"v\": [0, 2, 0]}", "v: every number must be in [-1, 1] (got 2)"},
    {"{\"dim\": 2, \"parts\": [{\"x\": 1}], \"pair\": [0, 0]}", "pair: only for dim 3"},
    {"{\"dim\": 3, \"parts\": []}", "parts: need at least 1 (got 0)"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}, {\"x\": 0}]}", "parts[1].x: must be in (0, 10] m (got 0)"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1, \"k\": 9}]}", "parts[0].k: expected an integer in [1, 5] (got 9)"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"items\": {\"a\": {}}}", "items[\"a\"].w: missing"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"items\": {\"a\": {\"w\": 1}, \"a\": {\"w\": 1}}}", "items[\"a\"]: given twice"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"items\": {\"toolongkey\": {\"w\": 1}}}", "items: a key longer than 7 characters"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"sub\": {\"x\": 1, \"y\": 2}}", "sub.y: unknown key"},
    {"{\"dim\": 3, \"parts\": [{\"x\": 1}], \"name\": \"eightchr\"}", "name: expected 1 to 7 characters"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Doc d;
    char err[256] = "";
    if (read_text(cases[k].text, &d, err, sizeof err) == 0) fail_msg("case %zu accepted", k);
    if (strncmp(err, cases[k].want, strlen(cases[k].want)) != 0) fail_msg("case %zu: got '%s', want '%s...'", k, err, cases[k].want);
  }
}

static void schema_says_what_the_table_says(void **state) {
  (void)state;
  cJSON *s = fields_document_schema(&doc_table, "id:doc", "a title");
  char *c = fields_canonical(s);
  cJSON_Delete(s);
  cJSON *p = cJSON_Parse(c);
  free(c);
  cJSON *props = cJSON_GetObjectItem(p, "properties");
  assert_string_equal(cJSON_GetObjectItem(p, "$id")->valuestring, "id:doc");
  char *req = cJSON_PrintUnformatted(cJSON_GetObjectItem(p, "required"));
  assert_string_equal(req, "[\"dim\"]");
  free(req);
  cJSON *gain = cJSON_GetObjectItem(props, "gain");
  assert_true(cJSON_GetObjectItem(gain, "minimum")->valuedouble == 0 && cJSON_GetObjectItem(gain, "default")->valuedouble == 1.5);
  assert_null(cJSON_GetObjectItem(gain, "maximum"));
  assert_string_equal(cJSON_GetObjectItem(gain, "description")->valuestring, "a gain");
  cJSON *x = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "parts"), "items"), "properties"), "x");
  assert_true(cJSON_GetObjectItem(x, "exclusiveMinimum")->valuedouble == 0 && cJSON_GetObjectItem(x, "maximum")->valuedouble == 10);
  cJSON *mode = cJSON_GetObjectItem(props, "mode");
  assert_string_equal(cJSON_GetObjectItem(mode, "default")->valuestring, "auto");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(mode, "enum")), 3);
  cJSON *v = cJSON_GetObjectItem(props, "v");
  assert_true(cJSON_GetObjectItem(v, "minItems")->valueint == 2 && cJSON_GetObjectItem(v, "maxItems")->valueint == 3);
  cJSON *items = cJSON_GetObjectItem(props, "items");
  assert_string_equal(cJSON_GetObjectItem(items, "type")->valuestring, "object");
  assert_non_null(cJSON_GetObjectItem(cJSON_GetObjectItem(items, "additionalProperties"), "properties"));
  assert_true(cJSON_IsFalse(cJSON_GetObjectItem(p, "additionalProperties")));
  cJSON_Delete(p);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(reads_defaults_and_writes_back),
    cmocka_unit_test(errors_name_the_full_path),
    cmocka_unit_test(schema_says_what_the_table_says),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
