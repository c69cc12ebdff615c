/* Tests of server/codec/served_file.c: the plain-name rule, the reader that checks a file by
 * fstat before reading (a device, a FIFO, a file over the cap refused at once), and a served
 * scenario's robot by name (refused paths open nothing; the file's robot put inline). */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "codec/codec.h"

static void test_plain_names(void **state) {
  (void)state;
  const char *ok[] = {"lar-spatial", "lar-spatial.json", "a", "A_b-9.x"};
  const char *bad[] = {"", ".hidden", "..", "a/b", "/etc/passwd", "robots/../x", "a b", "a\\b", "\xc3\xa9"};
  for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) assert_true(codec_plain_name_ok(ok[i]));
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) assert_false(codec_plain_name_ok(bad[i]));
  char longest[CODEC_NAME_MAX + 1];
  memset(longest, 'a', sizeof longest);
  longest[CODEC_NAME_MAX - 1] = '\0';
  assert_true(codec_plain_name_ok(longest));
  longest[CODEC_NAME_MAX - 1] = 'a';
  longest[CODEC_NAME_MAX] = '\0';
  assert_false(codec_plain_name_ok(longest));
}

/* a plain name's file in a folder: ".json" added unless the name ends with it */
static void test_json_in_dir(void **state) {
  (void)state;
  const char *in[][2] = {{"lar-spatial", "d/lar-spatial.json"}, {"lar-spatial.json", "d/lar-spatial.json"},
                         {"a.jsonx", "d/a.jsonx.json"}, {"x.json.json", "d/x.json.json"}};
  char out[64];
  for (size_t i = 0; i < sizeof in / sizeof in[0]; i++) {
    codec_json_in_dir(out, sizeof out, "d", in[i][0]);
    assert_string_equal(out, in[i][1]);
  }
  codec_json_in_dir(out, 8, "robots", "lar");   /* cut short, terminated */
  assert_string_equal(out, "robots/");
}

static void test_reader_checks_before_reading(void **state) {
  (void)state;
  char dir[] = "/tmp/mmsim-served-XXXXXX", path[256], err[256], *text = NULL;
  size_t len = 0;
  assert_non_null(mkdtemp(dir));
  /* /dev/zero would give bytes forever: refused by fstat, at once */
  assert_int_equal(codec_read_file_max("/dev/zero", NULL, 65536, &text, &len, err, sizeof err), -1);
  assert_non_null(strstr(err, "not a regular file"));
  /* a FIFO without a writer: the open does not wait */
  snprintf(path, sizeof path, "%s/fifo", dir);
  assert_int_equal(mkfifo(path, 0600), 0);
  assert_int_equal(codec_read_file_max(path, "fifo", 65536, &text, &len, err, sizeof err), -1);
  assert_non_null(strstr(err, "'fifo': not a regular file"));
  unlink(path);
  /* one byte over the cap: refused; at the cap: read whole */
  snprintf(path, sizeof path, "%s/big", dir);
  FILE *f = fopen(path, "w");
  assert_non_null(f);
  for (int i = 0; i < 101; i++) fputc('x', f);
  fclose(f);
  assert_int_equal(codec_read_file_max(path, NULL, 100, &text, &len, err, sizeof err), -1);
  assert_non_null(strstr(err, "larger than 100 bytes"));
  assert_int_equal(codec_read_file_max(path, NULL, 101, &text, &len, err, sizeof err), 0);
  assert_int_equal(len, 101);
  assert_int_equal(text[101], '\0');
  free(text);
  unlink(path);
  rmdir(dir);
}

static void test_served_robot(void **state) {
  (void)state;
  char err[512];
  const char *paths[] = {"/etc/passwd", "robots/../../../etc/shadow", "/proc/self/environ", "/dev/zero", "../robots/lar-spatial.json"};
  for (size_t i = 0; i < sizeof paths / sizeof paths[0]; i++) {
    cJSON *doc = cJSON_CreateObject();
    cJSON_AddStringToObject(doc, "robot", paths[i]);
    assert_int_equal(codec_served_robot(doc, "robots", err, sizeof err), -1);
    assert_string_equal(err, CODEC_SERVED_ROBOT_RULE);
    cJSON_Delete(doc);
  }
  /* no robot folder: no name at all */
  cJSON *doc = cJSON_CreateObject();
  cJSON_AddStringToObject(doc, "robot", "lar-spatial");
  assert_int_equal(codec_served_robot(doc, NULL, err, sizeof err), -1);
  /* by name, with or without .json: the file's robot inline */
  const char *names[] = {"lar-spatial", "lar-spatial.json"};
  for (int i = 0; i < 2; i++) {
    cJSON_ReplaceItemInObjectCaseSensitive(doc, "robot", cJSON_CreateString(names[i]));
    assert_int_equal(codec_served_robot(doc, "robots", err, sizeof err), 0);
    const cJSON *r = cJSON_GetObjectItemCaseSensitive(doc, "robot");
    assert_true(cJSON_IsObject(r));
    assert_int_equal(cJSON_GetObjectItemCaseSensitive(r, "dim")->valueint, 3);
  }
  cJSON_ReplaceItemInObjectCaseSensitive(doc, "robot", cJSON_CreateString("absent"));
  assert_int_equal(codec_served_robot(doc, "robots", err, sizeof err), -1);
  assert_non_null(strstr(err, "no robot 'absent' in the server's robot folder"));
  cJSON_Delete(doc);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_plain_names),
    cmocka_unit_test(test_json_in_dir),
    cmocka_unit_test(test_reader_checks_before_reading),
    cmocka_unit_test(test_served_robot),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
