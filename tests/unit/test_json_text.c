/* Tests of server/codec/json_text.c: what cJSON would let through (leading zeros, "1.", a
 * byte order mark, trailing NULs, \u0000 in a string, a NUL byte after '\\', lone surrogates)
 * is refused with bad_json naming the member, through codec_parse_command as a client would
 * send it; valid JSON of every shape still passes. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "codec/command.h"

/* a message of exactly len bytes, from a heap copy without a terminating NUL */
static int parse_n(const char *text, size_t len, Command *c, CommandError *e) {
  char *buf = malloc(len ? len : 1);
  assert_non_null(buf);
  memcpy(buf, text, len);
  CommandLimits lim = codec_command_limits(1e5);
  int rc = codec_parse_command(buf, len, &lim, c, e);
  free(buf);
  return rc;
}

typedef struct Bad {
  const char *text;
  size_t len;                   /* 0: strlen(text) */
  CommandErrorCode code;
  const char *field;
  const char *says;             /* a piece of the message */
} Bad;

#define N(s) s, sizeof s - 1
static const Bad bad[] = {
  {"{\"type\":\"subscribe\",\"rate_hz\":030}", 0, CERR_BAD_JSON, "rate_hz", "leading zero"},
  {"{\"type\":\"subscribe\",\"rate_hz\":-01}", 0, CERR_BAD_JSON, "rate_hz", "leading zero"},
  {"{\"type\":\"subscribe\",\"rate_hz\":1.}", 0, CERR_BAD_JSON, "rate_hz", "decimal point"},
  {"{\"type\":\"subscribe\",\"rate_hz\":.5}", 0, CERR_BAD_JSON, "rate_hz", "value expected"},
  {"{\"type\":\"subscribe\",\"rate_hz\":1e}", 0, CERR_BAD_JSON, "rate_hz", "exponent"},
  {"{\"type\":\"subscribe\",\"rate_hz\":+1}", 0, CERR_BAD_JSON, "rate_hz", "value expected"},
  {"{\"type\":\"subscribe\",\"rate_hz\":0x1e}", 0, CERR_BAD_JSON, "rate_hz", "','"},
  {N("\xEF\xBB\xBF{\"type\":\"ping\"}"), CERR_BAD_JSON, "", "byte order mark"},
  {N("{\"type\":\"ping\"}\0\0"), CERR_BAD_JSON, "", "NUL"},
  {N("{\"type\":\"ping\"}\0"), CERR_BAD_JSON, "", "NUL"},
  {N("{\"type\":\"ping\"\0}"), CERR_BAD_JSON, "type", "expected"},
  {"{\"type\":\"ping\\u0000x\"}", 0, CERR_BAD_JSON, "type", "\\u0000"},
  {"{\"type\":\"ping\",\"id\":\"a\\u0000b\"}", 0, CERR_BAD_JSON, "id", "\\u0000"},
  {"{\"type\":\"ping\",\"id\":\"a\\ud800\"}", 0, CERR_BAD_JSON, "id", "surrogate"},
  {"{\"type\":\"ping\",\"id\":\"a\\udc00\"}", 0, CERR_BAD_JSON, "id", "surrogate"},
  {"{\"type\":\"ping\",\"id\":\"a\\x\"}", 0, CERR_BAD_JSON, "id", "escape"},
  {N("{\"type\":\"ping\",\"id\":\"a\\\0b\"}"), CERR_BAD_JSON, "id", "a NUL byte after '\\'"},
  {N("{\"type\":\"ping\",\"id\":\"a\\\0\"}"), CERR_BAD_JSON, "id", "a NUL byte after '\\'"},
  {N("{\"type\":\"ping\",\"i\\\0d\":1}"), CERR_BAD_JSON, "", "NUL byte after '\\' in a key"},
  {N("{\"type\":\"ping\",\"id\":\"a\\\001b\"}"), CERR_BAD_JSON, "id", "the byte 0x01 is not an escape"},
  {"{\"type\":\"ping\",\"id\":\"a\\\xc3\xa9\"}", 0, CERR_BAD_JSON, "id", "the byte 0xc3 is not an escape"},
  {"{\"type\":\"ping\",\"id\":\"a\\u12\"}", 0, CERR_BAD_JSON, "id", "hex"},
  {"{\"type\":\"ping\",\"id\":\"a\tb\"}", 0, CERR_BAD_JSON, "id", "control character"},
  {"{\"type\":\"ping\",\"i\\u0000d\":1}", 0, CERR_BAD_JSON, "", "key"},
  {"{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":0},{\"t\":01}]}", 0, CERR_BAD_JSON,
   "waypoints[1].t", "leading zero"},
  {"{\"type\":\"set_gains\",\"kp\":[1,2,-Infinity]}", 0, CERR_NOT_FINITE, "kp[2]", "Infinity"},
  {"{\"type\":\"ping\",}", 0, CERR_BAD_JSON, "", "key"},
  {"{\"type\":\"ping\"  \"id\":1}", 0, CERR_BAD_JSON, "type", "','"},
  {"{\"type\" \"ping\"}", 0, CERR_BAD_JSON, "type", "':'"},
  {"[1,2,]", 0, CERR_BAD_JSON, "[2]", "value expected"},
  {"{\"type\":\"ping\",\"id\":tru}", 0, CERR_BAD_JSON, "id", "value expected"},
  {"{\"type\":\"ping\"", 0, CERR_BAD_JSON, "type", "ended inside an object"},
  {"{\"type\":\"ping", 0, CERR_BAD_JSON, "type", "unterminated string"},
  {"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]", 0, CERR_BAD_JSON,
   "[0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0][0]",
   "nested deeper"},
};

static void test_lenient_json_refused(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    Command c;
    CommandError e;
    size_t len = bad[i].len ? bad[i].len : strlen(bad[i].text);
    int rc = parse_n(bad[i].text, len, &c, &e);
    if (rc != -1 || e.code != bad[i].code || strcmp(e.field, bad[i].field) != 0 ||
        !strstr(e.message, bad[i].says))
      fail_msg("case %zu %s: rc %d code %s field '%s' message '%s' (want %s '%s' saying '%s')", i,
               bad[i].text, rc, codec_error_name(e.code), e.field, e.message,
               codec_error_name(bad[i].code), bad[i].field, bad[i].says);
    /* the message starts with the member it names */
    if (bad[i].field[0]) assert_int_equal(strncmp(e.message, bad[i].field, strlen(bad[i].field)), 0);
  }
}

static void test_strict_json_still_reads_json(void **state) {
  (void)state;
  static const char *const good[] = {
    " \t\r\n{ \"type\" : \"subscribe\" , \"rate_hz\" : 0.5e1 , \"fields\" : [ ] } \n",
    "{\"type\":\"subscribe\",\"rate_hz\":1E+1}",
    "{\"type\":\"subscribe\",\"rate_hz\":10.0e-0}",
    "{\"type\":\"ping\",\"id\":\"\\\"\\\\\\/\\b\\f\\n\\r\\t\\u00e9\\ud83d\\ude00 \xc3\xa9\"}",
    "{\"type\":\"ping\",\"id\":-0}",
    "{\"type\":\"set_time_scale\",\"time_scale\":0}",
  };
  for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
    Command c;
    CommandError e;
    if (parse_n(good[i], strlen(good[i]), &c, &e) != 0)
      fail_msg("case %zu %s: %s %s", i, good[i], codec_error_name(e.code), e.message);
  }
  /* the scalars and containers themselves pass the grammar (the message check refuses them) */
  static const char *const values[] = {"true", "false", "null", "-0.0e0", "\"\"", "[]", "{}",
                                       "[{\"a\":[1,{\"b\":null}]},\"x\"]"};
  for (size_t i = 0; i < sizeof values / sizeof values[0]; i++) {
    CommandError e;
    if (codec_json_check(values[i], strlen(values[i]), &e) != 0)
      fail_msg("value %zu %s: %s", i, values[i], e.message);
  }
}

static void test_utf8(void **state) {
  (void)state;
  assert_true(codec_utf8_valid((const unsigned char *)"a\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80", 10));
  assert_false(codec_utf8_valid((const unsigned char *)"\xc0\xaf", 2));           /* overlong / */
  assert_false(codec_utf8_valid((const unsigned char *)"\xe0\x80\xaf", 3));       /* overlong */
  assert_false(codec_utf8_valid((const unsigned char *)"\xed\xa0\x80", 3));       /* U+D800 */
  assert_false(codec_utf8_valid((const unsigned char *)"\xf4\x90\x80\x80", 4));   /* > U+10FFFF */
  assert_false(codec_utf8_valid((const unsigned char *)"\xe2\x82", 2));           /* cut short */
  assert_false(codec_utf8_valid((const unsigned char *)"\x80", 1));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_lenient_json_refused),
    cmocka_unit_test(test_strict_json_still_reads_json),
    cmocka_unit_test(test_utf8),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
