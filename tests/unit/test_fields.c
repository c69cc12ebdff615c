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

/* case k: text read by t into x; with want it must be refused with exactly that message (1: the
 * caller goes on to its next case), without it read (0: the caller checks x) */
static int read_case(size_t k, const char *text, const char *want, const FieldTable *t, void *x, FieldsCtx *ctx) {
  char err[256] = "";
  cJSON *o = cJSON_Parse(text);
  int rc = fields_read(o, "", t, x, ctx, err, sizeof err);
  cJSON_Delete(o);
  if (want && (rc == 0 || strcmp(err, want) != 0)) fail_msg("case %zu: got '%s'", k, err);
  if (!want && rc) fail_msg("case %zu: %s", k, err);
  return want != NULL;
}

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

/* an object whose numbers are all at their defaults is left out, but not when only its 64-bit
 * integer (a seed) differs from its default */
typedef struct Seeded { double f; int64_t seed; } Seeded;
typedef struct Holder { Seeded s; } Holder;
static void an_int64_off_its_default_keeps_its_object(void **state) {
  (void)state;
  static const Field seeded_fields[] = {
    {.key = "f", .type = FT_NUM, .off = offsetof(Seeded, f), .flags = FIELD_DEF, .def = 0.5},
    {.key = "seed", .type = FT_INT, .off = offsetof(Seeded, seed), .n = 8, .flags = FIELD_DEF, .hi = 1e15, .def = 1},
  };
  static const FieldTable seeded = {seeded_fields, 2, sizeof(Seeded), NULL, NULL, NULL, NULL};
  static const Field holder_fields[] = {
    {.key = "s", .type = FT_OBJ, .off = offsetof(Holder, s), .flags = FIELD_OMIT0, .sub = &seeded}};
  static const FieldTable holder = {holder_fields, 1, sizeof(Holder), NULL, NULL, NULL, NULL};
  FieldsCtx ctx = {.dim = 3};
  Holder h = {{0.5, 1}};
  cJSON *o = fields_write(&holder, &h, &ctx);
  char *t = cJSON_PrintUnformatted(o);
  assert_string_equal(t, "{}");                      /* at its defaults: left out */
  free(t);
  cJSON_Delete(o);
  h.s.seed = 7;
  o = fields_write(&holder, &h, &ctx);
  t = cJSON_PrintUnformatted(o);
  assert_string_equal(t, "{\"s\":{\"seed\":7}}");
  free(t);
  cJSON_Delete(o);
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

/* ---- what the commands need: kinds of refusal, item paths, flags, n or n2 numbers, aliases,
 * ranges known at read time and a oneOf by a discriminator ----------------------------------- */
typedef struct Msg {
  int kind, n_w;
  unsigned flags;
  double w[6], rate, a, b;
} Msg;
static const char *const kinds[] = {"one", "two", "three", NULL};
static const int kind_values[] = {10, 20, 30};
static const char *const flag_names[] = {"x", "y", "z", NULL};
static const Field one_fields[] = {
  {.key = "w", .type = FT_VEC, .off = offsetof(Msg, w), .n = 3, .n2 = 6, .count_off = offsetof(Msg, n_w), .flags = FIELD_REQ,
   .lo = -1, .hi = 1, .range = 1},
};
static const Field two_fields[] = {
  {.key = "a", .type = FT_NUM, .off = offsetof(Msg, a), .flags = FIELD_DEF, .def = 0.5},
  {.key = "b", .type = FT_NUM, .off = offsetof(Msg, a), .flags = FIELD_ALIAS},
};
static const FieldTable one_table = {one_fields, FIELDS_N(one_fields), sizeof(Msg), "kind one", NULL, NULL, NULL};
static const FieldTable two_table = {two_fields, FIELDS_N(two_fields), sizeof(Msg), NULL, NULL, NULL, NULL};
static const FieldTable *const msg_variants[] = {&one_table, &two_table, &two_table};
static const Field msg_fields[] = {
  {.key = "kind", .type = FT_ENUM, .off = offsetof(Msg, kind), .names = kinds, .values = kind_values, .variants = msg_variants},
  {.key = "rate", .type = FT_NUM, .off = offsetof(Msg, rate), .flags = FIELD_DEF, .lo = 1, .hi = 10, .def = 5},
  {.key = "flags", .type = FT_FLAGS, .off = offsetof(Msg, flags), .names = flag_names, .def = 7},
};
static const FieldTable msg_table = {msg_fields, FIELDS_N(msg_fields), sizeof(Msg), NULL, NULL, NULL, NULL};

static int read_msg(const char *text, Msg *m, FieldsCtx *ctx, char *err, size_t n) {
  static const double range[1][2] = {{-2, 2}};
  cJSON *o = cJSON_Parse(text);
  *ctx = (FieldsCtx){.items = 1, .range = range};
  memset(m, 0, sizeof *m);
  int rc = o ? fields_read(o, "", &msg_table, m, ctx, err, n) : -2;
  cJSON_Delete(o);
  return rc;
}

static void commands_kinds_variants_and_items(void **state) {
  (void)state;
  Msg m, back;
  FieldsCtx ctx;
  char err[256] = "";
  if (read_msg("{\"kind\": \"one\", \"w\": [1, 2, -2, 0, 0, 1.5]}", &m, &ctx, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(m.kind, 10);                 /* the value of the name */
  assert_int_equal(m.n_w, 6);
  assert_true(m.w[5] == 1.5 && m.flags == 7);   /* within the range given at read time; flags default */
  cJSON *o = fields_write(&msg_table, &m, &ctx);
  char *s = cJSON_PrintUnformatted(o);
  assert_string_equal(s, "{\"kind\":\"one\",\"flags\":[\"x\",\"y\",\"z\"],\"w\":[1,2,-2,0,0,1.5]}");
  cJSON_Delete(o);
  if (read_msg(s, &back, &ctx, err, sizeof err)) fail_msg("%s", err);
  free(s);
  assert_memory_equal(&m, &back, sizeof m);
  if (read_msg("{\"kind\": \"three\", \"b\": 4, \"flags\": [\"z\", \"x\"]}", &m, &ctx, err, sizeof err)) fail_msg("%s", err);
  assert_true(m.kind == 30 && m.a == 4 && m.flags == 5);   /* the alias reads into its field */
  static const struct { const char *text, *want, *field; FieldsErr code; } cases[] = {
    {"{\"kind\": \"four\"}", "kind: expected \"one\", \"two\" or \"three\" (got 'four')", "kind", FERR_RANGE},
    {"{\"kind\": 1}", "kind: expected", "kind", FERR_BAD},
    {"{\"kind\": \"one\", \"w\": [0, 0, 0], \"a\": 1}", "a: unknown key", "a", FERR_UNKNOWN},   /* another variant's key */
    {"{\"kind\": \"one\", \"w\": [0, 0, 0, 0]}", "w: expected an array of 3 or 6 numbers (got 4 elements)", "w", FERR_BAD},
    {"{\"kind\": \"one\", \"w\": [0, 3, 0]}", "w[1]: must be in [-2, 2] (got 3)", "w[1]", FERR_RANGE},
    {"{\"kind\": \"one\", \"w\": [0, 0, \"NaN\"]}", "w[2]: expected a number", "w[2]", FERR_NOT_FINITE},
    {"{\"kind\": \"one\", \"w\": [0, 0, true]}", "w[2]: expected a number", "w[2]", FERR_BAD},
    {"{\"kind\": \"two\", \"a\": 1, \"b\": 2}", "b: given twice, as a and b", "b", FERR_BAD},
    {"{\"kind\": \"two\", \"flags\": [\"x\", \"x\"]}", "flags[1]: \"x\" given twice", "flags[1]", FERR_BAD},
    {"{\"kind\": \"two\", \"flags\": [\"w\"]}", "flags[0]: expected", "flags[0]", FERR_RANGE},
    {"{\"kind\": \"two\", \"rate\": 0}", "rate: must be in [1, 10] (got 0)", "rate", FERR_RANGE},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    if (read_msg(cases[k].text, &m, &ctx, err, sizeof err) == 0) fail_msg("case %zu accepted", k);
    if (strncmp(err, cases[k].want, strlen(cases[k].want)) != 0) fail_msg("case %zu: got '%s', want '%s...'", k, err, cases[k].want);
    if (strcmp(ctx.field, cases[k].field) != 0 || ctx.code != cases[k].code)
      fail_msg("case %zu: field '%s' code %d (want '%s' %d)", k, ctx.field, ctx.code, cases[k].field, cases[k].code);
  }
  /* the schema: a oneOf of the distinct variants, each naming the kinds that pick it */
  cJSON *sc = fields_schema(&msg_table);
  cJSON *one = cJSON_GetObjectItem(sc, "oneOf");
  assert_int_equal(cJSON_GetArraySize(one), 2);
  cJSON *kind2 = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetArrayItem(one, 1), "properties"), "kind");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(kind2, "enum")), 2);
  cJSON *w = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetArrayItem(one, 0), "properties"), "w");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(w, "anyOf")), 2);   /* 3 or 6, not 4 or 5 */
  cJSON_Delete(sc);
}

/* ---- lists and maps of values (an item table of one field without a key), names at least lo -- */
typedef struct Weight {
  char key[16];
  double w;
} Weight;
typedef struct Bag {
  int n_tags, n_weights;
  char tags[4][8];
  Weight weights[3];
  unsigned flags;
  double span[3];
} Bag;
static const Field tag_fields[] = {{.key = FIELDS_ITEM, .type = FT_STR, .n = 8}};
static const FieldTable tag_table = {tag_fields, 1, sizeof(char[8]), NULL, NULL, NULL, NULL};
static const Field weight_fields[] = {{.key = FIELDS_ITEM, .type = FT_NUM, .off = offsetof(Weight, w), .lo = 0, .hi = 1}};
static const FieldTable weight_table = {weight_fields, 1, sizeof(Weight), NULL, NULL, NULL, NULL};
static const FieldItem span_items[] = {{-1, 1, 0}, {-1, 1, 0}, {1, 9, 1}};
static const Field bag_fields[] = {
  {.key = "tags", .type = FT_LIST, .off = offsetof(Bag, tags), .n = 4, .sub = &tag_table, .count_off = offsetof(Bag, n_tags)},
  {.key = "weights", .type = FT_MAP, .off = offsetof(Bag, weights), .n = 3, .lo = 1, .sub = &weight_table,
   .count_off = offsetof(Bag, n_weights), .key_off = offsetof(Weight, key), .key_n = 16},
  {.key = "flags", .type = FT_FLAGS, .off = offsetof(Bag, flags), .lo = 1, .names = flag_names},
  {.key = "span", .type = FT_VEC, .off = offsetof(Bag, span), .n = 3, .items = span_items},
};
static const FieldTable bag_table = {bag_fields, FIELDS_N(bag_fields), sizeof(Bag), NULL, NULL, NULL, NULL};

static int read_bag(const char *text, Bag *b, FieldsCtx *ctx, char *err, size_t n) {
  cJSON *o = cJSON_Parse(text);
  *ctx = (FieldsCtx){0};
  memset(b, 0, sizeof *b);
  int rc = o ? fields_read(o, "", &bag_table, b, ctx, err, n) : -2;
  cJSON_Delete(o);
  return rc;
}

static void items_can_be_values(void **state) {
  (void)state;
  Bag b;
  FieldsCtx ctx;
  char err[256] = "";
  const char *text = "{\"tags\":[\"a\",\"bc\"],\"weights\":{\"x\":0.25,\"y\":1},\"flags\":[\"y\"],\"span\":[-1,0.5,9]}";
  if (read_bag(text, &b, &ctx, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(b.n_tags, 2);
  assert_string_equal(b.tags[1], "bc");
  assert_int_equal(b.n_weights, 2);
  assert_string_equal(b.weights[1].key, "y");
  assert_true(b.weights[0].w == 0.25 && b.weights[1].w == 1 && b.flags == 2);
  cJSON *o = fields_write(&bag_table, &b, &ctx);
  char *s = cJSON_PrintUnformatted(o);
  assert_string_equal(s, text);                                  /* written back as given */
  free(s);
  cJSON_Delete(o);
  static const struct { const char *text, *want; } cases[] = {
    {"{\"tags\": [\"a\", 1], \"weights\": {\"x\": 0}, \"flags\": [\"x\"]}", "tags[1]: expected a string"},
    {"{\"tags\": [\"toolongtag\"], \"weights\": {\"x\": 0}, \"flags\": [\"x\"]}", "tags[0]: expected 1 to 7 characters"},
    {"{\"weights\": {\"x\": 2}, \"flags\": [\"x\"]}", "weights[\"x\"]: must be in [0, 1] (got 2)"},
    {"{\"weights\": {}, \"flags\": [\"x\"]}", "weights: need at least 1 (got 0)"},
    {"{\"weights\": {\"x\": 0}, \"flags\": []}", "flags: need at least 1 (got 0)"},
    {"{\"weights\": {\"x\": 0}, \"flags\": [\"x\"], \"span\": [0, 0, 2.5]}", "span[2]: expected an integer in [1, 9] (got 2.5)"},
    {"{\"weights\": {\"x\": 0}, \"flags\": [\"x\"], \"span\": [0, 2, 2]}", "span[1]: expected a number in [-1, 1] (got 2)"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    if (read_bag(cases[k].text, &b, &ctx, err, sizeof err) == 0) fail_msg("case %zu accepted", k);
    if (strncmp(err, cases[k].want, strlen(cases[k].want)) != 0)
      fail_msg("case %zu: got '%s', want '%s...'", k, err, cases[k].want);
  }
  /* the schema: the items are the field's, the names at least lo and at most all */
  cJSON *sc = fields_schema(&bag_table), *props = cJSON_GetObjectItem(sc, "properties");
  char *tags = cJSON_PrintUnformatted(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "tags"), "items"));
  char *w = cJSON_PrintUnformatted(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "weights"), "additionalProperties"));
  assert_string_equal(tags, "{\"type\":\"string\",\"minLength\":1,\"maxLength\":7}");
  assert_string_equal(w, "{\"type\":\"number\",\"minimum\":0,\"maximum\":1}");
  assert_int_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "flags"), "minItems")->valueint, 1);
  assert_int_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "flags"), "maxItems")->valueint, 3);
  char *span = cJSON_PrintUnformatted(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "span"), "items"));
  assert_string_equal(span, "[{\"type\":\"number\",\"minimum\":-1,\"maximum\":1},{\"type\":\"number\",\"minimum\":-1,"
                            "\"maximum\":1},{\"type\":\"integer\",\"minimum\":1,\"maximum\":9}]");
  free(span);
  free(tags);
  free(w);
  cJSON_Delete(sc);
}

/* a list of names whose "expected ..." text is longer than the message's buffer: the last name
 * still reads, and a wrong one is refused with the list cut short (no write past the buffer) */
static void long_name_lists_read_and_refuse(void **state) {
  (void)state;
  static const char *const many[] = {
    "name_number_00", "name_number_01", "name_number_02", "name_number_03", "name_number_04", "name_number_05",
    "name_number_06", "name_number_07", "name_number_08", "name_number_09", "name_number_10", "name_number_11",
    "name_number_12", "name_number_13", "name_number_14", "name_number_15", "name_number_16", "name_number_17",
    "name_number_18", "name_number_19", NULL};
  typedef struct One { int k; } One;
  static const Field f[] = {{.key = "k", .type = FT_ENUM, .off = offsetof(One, k), .flags = FIELD_REQ, .names = many}};
  static const FieldTable t = {f, 1, sizeof(One), NULL, NULL, NULL, NULL};
  One one = {0};
  char err[512];
  FieldsCtx ctx = {0};
  cJSON *ok = cJSON_Parse("{\"k\": \"name_number_19\"}"), *bad = cJSON_Parse("{\"k\": \"name_number_20\"}");
  assert_int_equal(fields_read(ok, "", &t, &one, &ctx, err, sizeof err), 0);
  assert_int_equal(one.k, 19);
  memset(&ctx, 0, sizeof ctx);
  assert_int_equal(fields_read(bad, "", &t, &one, &ctx, err, sizeof err), -1);
  assert_int_equal(ctx.code, FERR_RANGE);
  assert_non_null(strstr(err, "k: expected \"name_number_00\", "));
  assert_non_null(strstr(err, "(got 'name_number_20')"));
  assert_null(strstr(err, "name_number_19\""));   /* the list was cut short */
  cJSON_Delete(ok);
  cJSON_Delete(bad);
}

/* the additions for the server messages' declarations: FIELD_UPTO from n to n2 numbers, a map's
 * keys it must have (names), a value that may be null (FIELD_NULL), read and described alike */
static void ranges_of_counts_required_keys_and_null(void **state) {
  (void)state;
  typedef struct W { double w; char key[8]; } W;
  typedef struct Some { double v[4]; int n_v, mode, n_w; W w[3]; } Some;
  static const char *const need[] = {"macro", NULL};
  static const Field w_f[] = {{.key = FIELDS_ITEM, .type = FT_NUM, .off = offsetof(W, w)}};
  static const FieldTable w_t = {w_f, 1, sizeof(W), NULL, NULL, NULL, NULL};
  static const Field f[] = {
    {.key = "v", .type = FT_VEC, .off = offsetof(Some, v), .n = 2, .n2 = 4, .count_off = offsetof(Some, n_v), .flags = FIELD_UPTO},
    {.key = "mode", .type = FT_ENUM, .off = offsetof(Some, mode), .names = modes, .flags = FIELD_NULL, .def = 1},
    {.key = "w", .type = FT_MAP, .off = offsetof(Some, w), .n = 3, .count_off = offsetof(Some, n_w), .key_off = offsetof(W, key),
     .key_n = 8, .sub = &w_t, .names = need}};
  static const FieldTable t = {f, 3, sizeof(Some), NULL, NULL, NULL, NULL};
  static const struct { const char *text, *want; } cases[] = {
    {"{\"v\": [1, 2, 3], \"mode\": null, \"w\": {\"macro\": 1}}", NULL},
    {"{\"v\": [1], \"w\": {\"macro\": 1}}", "v: expected an array of 2 to 4 numbers (got 1 element)"},
    {"{\"v\": [1, 2, 3, 4, 5], \"w\": {\"macro\": 1}}", "v: expected an array of 2 to 4 numbers (got 5 elements)"},
    {"{\"v\": [1, 2], \"w\": {\"micro\": 1}}", "w: missing the key \"macro\""},
    {"{\"v\": [1, 2], \"mode\": 3, \"w\": {\"macro\": 1}}", "mode: expected \"off\", \"on\" or \"auto\""}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Some x = {0};
    FieldsCtx ctx = {0};
    if (!read_case(k, cases[k].text, cases[k].want, &t, &x, &ctx))
      assert_true(x.n_v == 3 && x.mode == 1 && x.n_w == 1);   /* null: as absent, the default */
  }
  cJSON *sc = fields_schema(&t), *props = cJSON_GetObjectItem(sc, "properties");
  char *v = cJSON_PrintUnformatted(cJSON_GetObjectItem(props, "v")), *m = cJSON_PrintUnformatted(cJSON_GetObjectItem(props, "mode"));
  char *w = cJSON_PrintUnformatted(cJSON_GetObjectItem(cJSON_GetObjectItem(props, "w"), "required"));
  assert_string_equal(v, "{\"type\":\"array\",\"minItems\":2,\"maxItems\":4,\"items\":{\"type\":\"number\"}}");
  assert_string_equal(m, "{\"oneOf\":[{\"type\":\"null\"},{\"enum\":[\"off\",\"on\",\"auto\"]}]}");
  assert_string_equal(w, "[\"macro\"]");
  free(v), free(m), free(w);
  cJSON_Delete(sc);
  /* a document of one keyless oneOf field: its schema is the oneOf of whole objects */
  static const Field alts[] = {{.type = FT_OBJ, .sub = &part_table}, {.type = FT_OBJ, .sub = &item_table}};
  static const Field one[] = {{.key = FIELDS_ITEM, .type = FT_ONEOF, .alts = alts, .n_alts = 2}};
  static const FieldTable doc = {one, 1, 0, NULL, NULL, NULL, NULL};
  cJSON *d = fields_document_schema(&doc, "id", "title");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(d, "oneOf")), 2);
  assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(d, "oneOf"), 0), "description")->valuestring,
                      "a part");
  cJSON_Delete(d);
}

/* FT_BODIES: an object keyed by the body names of the context, body j's item at j, read in body
 * order (with need, every body given; FIELD_OVER: over what the item holds), written for every
 * body, described as an object of items; fields_write_value writes one field as the table's writer does */
static void bodies_read_at_their_index(void **state) {
  (void)state;
  typedef struct Pose { double p[2]; } Pose;
  typedef struct Crew { double tau[3]; Pose pose[3]; } Crew;
  static Robot r = {.n_bodies = 3, .body = {{.name = "a"}, {.name = "b"}, {.name = "c"}}};
  static const Field tau_f[] = {{.key = FIELDS_ITEM, .type = FT_NUM, .flags = FIELD_REQ, .lo = 0, .hi = 9}};
  static const FieldTable tau_t = {tau_f, 1, sizeof(double), NULL, NULL, NULL, NULL};
  static const Field pose_f[] = {{.key = "p", .type = FT_VEC, .off = offsetof(Pose, p), .n = 2}};
  static const FieldTable pose_t = {pose_f, 1, sizeof(Pose), NULL, NULL, NULL, NULL};
  static const Field f[] = {
    {.key = "tau", .type = FT_BODIES, .off = offsetof(Crew, tau), .sub = &tau_t, .flags = FIELD_REQ, .need = "all of them"},
    {.key = "pose", .type = FT_BODIES, .off = offsetof(Crew, pose), .sub = &pose_t, .flags = FIELD_OVER}};
  static const FieldTable t = {f, 2, sizeof(Crew), NULL, NULL, NULL, NULL};
  static const struct { const char *text, *want; } cases[] = {
    {"{\"tau\": {\"c\": 3, \"a\": 1, \"b\": 2}, \"pose\": {\"b\": {\"p\": [5, 6]}, \"c\": {}}}", NULL},
    {"{\"pose\": {}}", "tau: missing (an object keyed by body names)"},
    {"{\"tau\": [1, 2, 3]}", "tau: expected an object keyed by body names"},
    {"{\"tau\": {\"a\": 1, \"d\": 2}}", "tau.d: no body of that name in the robot"},
    {"{\"tau\": {\"a\": 1, \"a\": 2}}", "tau.a: duplicate key"},
    {"{\"tau\": {\"c\": 1, \"a\": 2}}", "tau.b: missing (all of them)"},
    {"{\"tau\": {\"c\": 10, \"a\": 1, \"b\": 2}}", "tau.c: must be in [0, 9] (got 10)"},
    {"{\"tau\": {\"c\": 1, \"a\": 1, \"b\": 2}, \"pose\": {\"a\": {\"q\": 1}}}", "pose.a.q: unknown key (the keys here: p)"}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Crew x = {.pose = {{{7, 8}}, {{7, 8}}, {{7, 8}}}};
    FieldsCtx ctx = {.robot = &r};
    if (read_case(k, cases[k].text, cases[k].want, &t, &x, &ctx)) continue;
    assert_true(x.tau[0] == 1 && x.tau[1] == 2 && x.tau[2] == 3);     /* at the body's index, not the key's place */
    assert_true(x.pose[0].p[0] == 7 && x.pose[1].p[0] == 5 && x.pose[1].p[1] == 6 && x.pose[2].p[1] == 8);   /* over */
    cJSON *o = fields_write(&t, &x, &ctx);
    char *s = cJSON_PrintUnformatted(o), *v = cJSON_PrintUnformatted(cJSON_GetObjectItem(o, "tau"));
    assert_string_equal(s, "{\"tau\":{\"a\":1,\"b\":2,\"c\":3},"
                           "\"pose\":{\"a\":{\"p\":[7,8]},\"b\":{\"p\":[5,6]},\"c\":{\"p\":[7,8]}}}");
    cJSON *one = fields_write_value(&f[0], &x, &ctx);   /* the one field, as the table writes it */
    char *w = cJSON_PrintUnformatted(one);
    assert_string_equal(w, v);
    free(s), free(v), free(w);
    cJSON_Delete(one);
    cJSON_Delete(o);
  }
  /* the names are the robot's, known when read: the schema says an object whose values are items */
  cJSON *sc = fields_schema(&t), *props = cJSON_GetObjectItem(sc, "properties");
  char *tau = cJSON_PrintUnformatted(cJSON_GetObjectItem(props, "tau"));
  char *pose = cJSON_PrintUnformatted(cJSON_GetObjectItem(props, "pose"));
  char *req = cJSON_PrintUnformatted(cJSON_GetObjectItem(sc, "required"));
  assert_string_equal(tau, "{\"type\":\"object\",\"additionalProperties\":{\"type\":\"number\",\"minimum\":0,"
                           "\"maximum\":9}}");
  assert_string_equal(pose, "{\"type\":\"object\",\"additionalProperties\":{\"type\":\"object\","
                            "\"additionalProperties\":false,\"properties\":{\"p\":{\"type\":\"array\",\"minItems\":2,"
                            "\"maxItems\":2,\"items\":{\"type\":\"number\"}}}}}");
  assert_string_equal(req, "[\"tau\"]");
  free(tau), free(pose), free(req);
  cJSON_Delete(sc);
}

/* FT_BODY: a body's name read as its index among the robot's bodies, or another name's value
 * ("ground"); the value written back as the name; a string in the schema */
static void body_names_resolve_to_indices(void **state) {
  (void)state;
  typedef struct Link { int at, on; } Link;
  static Robot r = {.n_bodies = 2, .body = {{.name = "a"}, {.name = "b"}}};
  static const char *const ground[] = {"ground", NULL};
  static const int minus1[] = {-1};
  static const Field f[] = {
    {.key = "at", .type = FT_BODY, .off = offsetof(Link, at), .flags = FIELD_REQ, .names = ground, .values = minus1},
    {.key = "on", .type = FT_BODY, .off = offsetof(Link, on)}};
  static const FieldTable t = {f, 2, sizeof(Link), NULL, NULL, NULL, NULL};
  static const struct { const char *text, *want; int at, on; } cases[] = {
    {"{\"at\": \"ground\", \"on\": \"b\"}", NULL, -1, 1},
    {"{\"at\": \"b\"}", NULL, 1, 7},                                   /* on: absent, as it was */
    {"{\"on\": \"a\"}", "at: expected \"ground\" or the name of a body", 0, 0},
    {"{\"at\": 1}", "at: expected \"ground\" or the name of a body", 0, 0},
    {"{\"at\": \"c\"}", "at: no body named 'c'", 0, 0},
    {"{\"at\": \"a\", \"on\": \"ground\"}", "on: no body named 'ground'", 0, 0},
    {"{\"at\": \"a\", \"on\": null}", "on: expected the name of a body", 0, 0}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Link x = {0, 7};
    FieldsCtx ctx = {.robot = &r};
    if (read_case(k, cases[k].text, cases[k].want, &t, &x, &ctx)) continue;
    assert_true(x.at == cases[k].at && x.on == cases[k].on);
  }
  Link x = {-1, 1};
  FieldsCtx ctx = {.robot = &r};
  cJSON *o = fields_write(&t, &x, &ctx), *sc = fields_schema(&t);
  char *s = cJSON_PrintUnformatted(o);
  char *at = cJSON_PrintUnformatted(cJSON_GetObjectItem(cJSON_GetObjectItem(sc, "properties"), "at"));
  assert_string_equal(s, "{\"at\":\"ground\",\"on\":\"b\"}");
  assert_string_equal(at, "{\"type\":\"string\"}");
  free(s), free(at);
  cJSON_Delete(o);
  cJSON_Delete(sc);
}

/* a hook is told its field (FieldsCtx.hook_field): one hook for two keys, one of them required */
static int twice_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  if (!it) return (ctx->hook_field->flags & FIELD_REQ) ? fields_fail(ctx, FERR_BAD, path, err, errlen, "missing (a number)") : 0;
  if (!cJSON_IsNumber(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected a number");
  *(double *)slot = 2 * it->valuedouble;
  return 0;
}
static cJSON *twice_write(const void *slot, const FieldsCtx *ctx) {
  (void)slot;
  return cJSON_CreateString(ctx->hook_field->key);   /* the key it writes, to see that it is told */
}
static void hooks_know_their_field(void **state) {
  (void)state;
  typedef struct Two { double a, b; } Two;
  static const FieldHook twice = {twice_read, twice_write, "{\"type\": \"number\"}"};
  static const Field f[] = {{.key = "a", .type = FT_HOOK, .off = offsetof(Two, a), .hook = &twice, .flags = FIELD_REQ},
                            {.key = "b", .type = FT_HOOK, .off = offsetof(Two, b), .hook = &twice}};
  static const FieldTable t = {f, 2, sizeof(Two), NULL, NULL, NULL, NULL};
  Two x = {0, 5};
  FieldsCtx ctx = {0};
  char err[128] = "";
  cJSON *ok = cJSON_Parse("{\"a\": 1}"), *bad = cJSON_Parse("{\"b\": 1}");
  assert_int_equal(fields_read(ok, "", &t, &x, &ctx, err, sizeof err), 0);
  assert_true(x.a == 2 && x.b == 5);                                 /* b: absent, not required */
  assert_int_equal(fields_read(bad, "", &t, &x, &ctx, err, sizeof err), -1);
  assert_string_equal(err, "a: missing (a number)");
  cJSON *o = fields_write(&t, &x, &ctx);
  char *s = cJSON_PrintUnformatted(o);
  assert_string_equal(s, "{\"a\":\"a\",\"b\":\"b\"}");
  free(s);
  cJSON_Delete(o);
  cJSON_Delete(ok);
  cJSON_Delete(bad);
}

/* FT_ONEOF without pick: the document's dim chooses (a number in 2-D, three in 3-D), for the
 * reader and the writer, the key given or not; the schema is the oneOf of both */
static void oneof_by_dim(void **state) {
  (void)state;
  typedef struct Rot { double v[3]; } Rot;
  static const Field alts[] = {{.type = FT_NUM, .off = offsetof(Rot, v[2])}, {.type = FT_VEC, .off = offsetof(Rot, v), .n = 3}};
  static const Field f[] = {{.key = "r", .type = FT_ONEOF, .alts = alts, .n_alts = 2}};
  static const FieldTable t = {f, 1, sizeof(Rot), NULL, NULL, NULL, NULL};
  static const struct { int dim; const char *text, *want; } cases[] = {
    {2, "{\"r\":5}", NULL}, {3, "{\"r\":[1,2,3]}", NULL},
    {2, "{\"r\":[1,2,3]}", "r: expected a number (got an array)"},
    {3, "{\"r\":5}", "r: expected an array of 3 numbers (got a number)"}};
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    Rot x = {{0}};
    FieldsCtx ctx = {.dim = cases[k].dim};
    if (read_case(k, cases[k].text, cases[k].want, &t, &x, &ctx)) continue;
    assert_true(x.v[2] == (cases[k].dim == 2 ? 5 : 3));
    cJSON *o = fields_write(&t, &x, &ctx);
    char *w = cJSON_PrintUnformatted(o);
    assert_string_equal(w, cases[k].text);   /* written back in its dim's form */
    free(w);
    cJSON_Delete(o);
  }
  cJSON *sc = fields_schema(&t);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(sc, "properties"), "r"), "oneOf")), 2);
  cJSON_Delete(sc);
  /* absent: the alternative of the dim says whether it is missing, and what it should have been */
  static const Field need[] = {{.type = FT_NUM, .off = offsetof(Rot, v[2]), .flags = FIELD_REQ},
                               {.type = FT_VEC, .off = offsetof(Rot, v), .n = 3}};
  static const Field g[] = {{.key = "r", .type = FT_ONEOF, .flags = FIELD_REQ, .alts = need, .n_alts = 2}};
  static const FieldTable u = {g, 1, sizeof(Rot), NULL, NULL, NULL, NULL};
  cJSON *none = cJSON_Parse("{}");
  for (int dim = 2; dim <= 3; dim++) {
    Rot x = {{1, 2, 3}};
    FieldsCtx ctx = {.dim = dim};
    char err[128] = "";
    assert_int_equal(fields_read(none, "", &t, &x, &ctx, err, sizeof err), 0);   /* not required in either dim */
    assert_int_equal(fields_read(none, "", &u, &x, &ctx, err, sizeof err), dim == 2 ? -1 : 0);
    assert_string_equal(err, dim == 2 ? "r: missing (a number)" : "");
    assert_true(x.v[0] == 1 && x.v[2] == 3);
  }
  cJSON_Delete(none);
}

/* FT_VEC scales: an item of a scale is stored as given times it (degrees as radians), its range
 * checked on the number given, and written back as the shortest decimal that gives it again
 * within a few ulps (fields_descale); the others as they are; the schema is the vector's */
static void vector_items_scaled(void **state) {
  (void)state;
  typedef struct Pose { double p[3]; } Pose;
  static const double scales[3] = {0, 0, FIELD_DEG};
  static const Field f[] = {
    {.key = "p", .type = FT_VEC, .off = offsetof(Pose, p), .n = 3, .lo = -360, .hi = 360, .scales = scales}};
  static const FieldTable t = {f, 1, sizeof(Pose), NULL, NULL, NULL, NULL};
  Pose x = {{0}};
  FieldsCtx ctx = {.items = 1};
  char err[128] = "";
  cJSON *ok = cJSON_Parse("{\"p\": [0.5, 2, -135]}"), *bad = cJSON_Parse("{\"p\": [0, 0, 400]}");
  assert_int_equal(fields_read(ok, "", &t, &x, &ctx, err, sizeof err), 0);
  assert_true(x.p[0] == 0.5 && x.p[1] == 2 && x.p[2] == -135 * FIELD_DEG);
  cJSON *o = fields_write(&t, &x, &ctx);
  char *w = cJSON_PrintUnformatted(o);
  assert_string_equal(w, "{\"p\":[0.5,2,-135]}");
  free(w);
  cJSON_Delete(o);
  x.p[2] = nextafter(x.p[2], 0);   /* an ulp off, as a sum of angles may be: still -135 */
  o = fields_write(&t, &x, &ctx);
  w = cJSON_PrintUnformatted(o);
  assert_string_equal(w, "{\"p\":[0.5,2,-135]}");
  free(w);
  cJSON_Delete(o);
  assert_true(fields_descale(0.1 * FIELD_DEG, FIELD_DEG) == 0.1 && fields_descale(0, FIELD_DEG) == 0);
  assert_int_equal(fields_read(bad, "", &t, &x, &ctx, err, sizeof err), -1);
  assert_string_equal(err, "p[2]: must be in [-360, 360] (got 400)");   /* the number given */
  cJSON *sc = fields_schema(&t);
  char *p = cJSON_PrintUnformatted(cJSON_GetObjectItem(cJSON_GetObjectItem(sc, "properties"), "p"));
  assert_string_equal(p, "{\"type\":\"array\",\"minItems\":3,\"maxItems\":3,\"items\":{\"type\":\"number\","
                         "\"minimum\":-360,\"maximum\":360}}");
  free(p);
  cJSON_Delete(sc);
  cJSON_Delete(ok);
  cJSON_Delete(bad);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(reads_defaults_and_writes_back),
    cmocka_unit_test(an_int64_off_its_default_keeps_its_object),
    cmocka_unit_test(errors_name_the_full_path),
    cmocka_unit_test(schema_says_what_the_table_says),
    cmocka_unit_test(commands_kinds_variants_and_items),
    cmocka_unit_test(items_can_be_values),
    cmocka_unit_test(long_name_lists_read_and_refuse),
    cmocka_unit_test(ranges_of_counts_required_keys_and_null),
    cmocka_unit_test(bodies_read_at_their_index),
    cmocka_unit_test(body_names_resolve_to_indices),
    cmocka_unit_test(hooks_know_their_field),
    cmocka_unit_test(oneof_by_dim),
    cmocka_unit_test(vector_items_scaled),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
