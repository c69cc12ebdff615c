/* Tests of server/codec/params_json.c: params JSON (defaults, overrides, every kind of bad
 * input with the message it must give, file round trip), the model state reader, field
 * readers and degree conversion. */
#include "testutil.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "codec/codec.h"
#include "codec/fields.h"

static const double DEG = 3.14159265358979323846 / 180.0;

/* |a - b| <= tol * max(|a|, |b|) */
#define assert_rel(a, b, tol) do { \
    double ra_ = (a), rb_ = (b); \
    if (!(fabs(ra_ - rb_) <= (tol) * fmax(fabs(ra_), fabs(rb_)))) \
      fail_msg("%s = %.17g, %s = %.17g (rel tol %g)", #a, ra_, #b, rb_, (double)(tol)); \
  } while (0)

static void assert_params_equal(const ModelParams *a, const ModelParams *b, double tol) {
  assert_rel(a->R_A, b->R_A, tol);
  assert_rel(a->R_B, b->R_B, tol);
  assert_rel(a->R_a, b->R_a, tol);
  assert_rel(a->R_b, b->R_b, tol);
  for (int i = 0; i < MODEL_NC; i++) {
    assert_rel(a->theta_A[i], b->theta_A[i], tol);
    assert_rel(a->theta_B[i], b->theta_B[i], tol);
    assert_rel(a->theta_a[i], b->theta_a[i], tol);
    assert_rel(a->theta_b[i], b->theta_b[i], tol);
  }
  assert_rel(a->M, b->M, tol);
  assert_rel(a->I_M, b->I_M, tol);
  assert_rel(a->rho_M, b->rho_M, tol);
  assert_rel(a->m, b->m, tol);
  assert_rel(a->I_m, b->I_m, tol);
  assert_rel(a->rho_m, b->rho_m, tol);
  assert_rel(a->tau_A_max, b->tau_A_max, tol);
  assert_rel(a->tau_a_max, b->tau_a_max, tol);
}

/* parse text and read params from it: 0 ok, -1 with err from whichever step failed */
static int params_from_text(const char *text, ModelParams *p, char *err, size_t errlen) {
  cJSON *root = NULL;
  int rc;
  if (codec_parse(text, strlen(text), "params", &root, err, errlen)) return -1;
  *p = model_default_params();
  rc = codec_params_update(root, p, err, errlen);
  cJSON_Delete(root);
  return rc;
}

static void test_empty_object_gives_table1(void **state) {
  (void)state;
  ModelParams p, def = model_default_params();
  char err[256] = "";
  assert_int_equal(params_from_text("{}", &p, err, sizeof err), 0);
  assert_memory_equal(&p, &def, sizeof p);
}

static void test_override_some_keys(void **state) {
  (void)state;
  ModelParams p, def = model_default_params();
  char err[256] = "";
  assert_int_equal(params_from_text("{\"M\": 3000, \"rho_m\": 0, "
                                    "\"theta_A_deg\": [-90, 0, 90, 180]}", &p, err, sizeof err), 0);
  assert_true(p.M == 3000.0);
  assert_true(p.rho_m == 0.0);
  assert_rel(p.theta_A[0], -90 * DEG, 1e-15);
  assert_true(p.theta_A[1] == 0.0);
  assert_rel(p.theta_A[2], 90 * DEG, 1e-15);
  assert_rel(p.theta_A[3], 180 * DEG, 1e-15);
  assert_true(p.R_A == def.R_A && p.m == def.m && p.tau_a_max == def.tau_a_max);
  assert_memory_equal(p.theta_B, def.theta_B, sizeof p.theta_B);
}

static const struct BadParams {
  const char *json, *msg;
} bad_params[] = {
  {"{\"foo\": 1}", "params.foo: unknown key"},
  {"{\"r_a\": 1}", "params.r_a: unknown key"},      /* keys are case-sensitive */
  {"{\"M\": 1, \"M\": 2}", "params.M: duplicate key"},
  {"{\"M\": \"heavy\"}", "params.M: expected a number (got a string)"},
  {"{\"I_M\": true}", "params.I_M: expected a number (got a boolean)"},
  {"{\"m\": null}", "params.m: expected a number (got null)"},
  {"{\"M\": -1}", "params.M: must be > 0 (got -1)"},
  {"{\"m\": 0}", "params.m: must be > 0 (got 0)"},
  {"{\"R_A\": 0}", "params.R_A: must be > 0 (got 0)"},
  {"{\"R_b\": -2}", "params.R_b: must be > 0 (got -2)"},
  {"{\"I_m\": -2000}", "params.I_m: must be > 0 (got -2000)"},
  {"{\"rho_M\": -0.1}", "params.rho_M: must be >= 0 (got -0.1)"},
  {"{\"tau_A_max\": 0}", "params.tau_A_max: must be > 0 (got 0)"},
  {"{\"tau_a_max\": -50}", "params.tau_a_max: must be > 0 (got -50)"},
  {"{\"theta_A_deg\": [1, 2, 3]}", "params.theta_A_deg: expected an array of 4 numbers"},
  {"{\"theta_B_deg\": [1, 2, 3, 4, 5]}", "params.theta_B_deg: expected an array of 4 numbers"},
  {"{\"theta_a_deg\": 45}", "params.theta_a_deg: expected an array of 4 numbers"},
  {"{\"theta_b_deg\": [1, 2, \"x\", 4]}", "params.theta_b_deg[2]: expected a number (got a string)"},
  {"{\"theta_b_deg\": [1, 2, 3, 1e400]}", "params.theta_b_deg[3]: not a finite number"},
  {"{\"R_A\": 1e999}", "params.R_A: not a finite number"},
  {"{\"R_B\": 1000}", "params.R_B: must be smaller than R_A"},   /* from model_check_params */
  {"[1, 2]", "params: expected an object (got an array)"},
  {"\"params\"", "params: expected an object (got a string)"},
  {"{\"M\": 1", "params: malformed JSON at line 1, column 7"},
  {"{\"M\": 1}\n{}", "params: malformed JSON at line 2, column 1"},
  {"", "params: malformed JSON"},
  {"{\"M\": NaN}", "params: malformed JSON"},
};

static void test_bad_params_name_the_field(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof bad_params / sizeof bad_params[0]; i++) {
    ModelParams p = model_default_params(), before = p;
    char err[256] = "";
    if (params_from_text(bad_params[i].json, &p, err, sizeof err) != -1)
      fail_msg("accepted %s", bad_params[i].json);
    if (!strstr(err, bad_params[i].msg))
      fail_msg("%s: message '%s' lacks '%s'", bad_params[i].json, err, bad_params[i].msg);
    assert_memory_equal(&p, &before, sizeof p);   /* untouched on error */
  }
}

static void test_to_json_writes_degrees_and_every_key(void **state) {
  (void)state;
  ModelParams def = model_default_params();
  cJSON *o = codec_params_to_json(&def);
  const cJSON *th = cJSON_GetObjectItemCaseSensitive(o, "theta_A_deg");
  assert_non_null(o);
  assert_int_equal(cJSON_GetArraySize(o), 16);
  assert_int_equal(cJSON_GetArraySize(th), 4);
  assert_true(cJSON_GetArrayItem(th, 0)->valuedouble == -135.0);   /* written clean */
  assert_true(cJSON_GetArrayItem(th, 3)->valuedouble == 135.0);
  assert_true(cJSON_GetObjectItemCaseSensitive(o, "I_M")->valuedouble == 3.5e5);
  cJSON_Delete(o);
}

static void test_file_round_trip(void **state) {
  (void)state;
  char path[] = "/tmp/mmsim_params_XXXXXX";
  char err[512] = "";
  int fd = mkstemp(path);
  ModelParams def = model_default_params(), back, odd = def;
  assert_true(fd >= 0);
  close(fd);
  assert_int_equal(codec_write_new_file(path, codec_params_to_json(&def), err, sizeof err), 0);
  assert_int_equal(codec_load_params_file(path, &back, err, sizeof err), 0);
  assert_params_equal(&back, &def, 1e-15);

  /* values that are not round in degrees survive too */
  odd.theta_b[2] = 0.123456789012345678;
  odd.rho_M = 0.0;
  odd.I_m = 1234.5678901234567;
  assert_int_equal(codec_write_new_file(path, codec_params_to_json(&odd), err, sizeof err), 0);
  assert_int_equal(codec_load_params_file(path, &back, err, sizeof err), 0);
  assert_params_equal(&back, &odd, 1e-15);
  unlink(path);
}

static void test_load_errors_name_the_file(void **state) {
  (void)state;
  char path[] = "/tmp/mmsim_params_XXXXXX";
  char err[512] = "";
  ModelParams p;
  int fd = mkstemp(path);
  assert_true(fd >= 0);
  assert_true(write(fd, "{\n  \"M\": -1\n}\n", 14) == 14);
  close(fd);
  assert_int_equal(codec_load_params_file(path, &p, err, sizeof err), -1);
  assert_non_null(strstr(err, path));
  assert_non_null(strstr(err, "params.M: must be > 0 (got -1)"));
  unlink(path);
  assert_int_equal(codec_load_params_file("/nonexistent/p.json", &p, err, sizeof err), -1);
  assert_non_null(strstr(err, "cannot read '/nonexistent/p.json': No such file"));
}

static void test_model_state(void **state) {
  (void)state;
  const char *ok = "{\"q\": [1, 2, 0.1, 1.5, 2.5, 0.2], \"tau_a\": [1, 2, 3, 4], "
                   "\"F_D\": [10, 20, 30], \"F_d\": [-1, -2, -3]}";
  CodecModelState s;
  char err[256] = "";
  assert_int_equal(codec_model_state_parse(ok, strlen(ok), &s, err, sizeof err), 0);
  assert_true(s.q[2] == 0.1 && s.q[5] == 0.2);
  for (int i = 0; i < MODEL_NQ; i++) assert_true(s.qd[i] == 0.0 && s.qdd[i] == 0.0);
  for (int i = 0; i < MODEL_NC; i++) {
    assert_true(s.tau[i] == 0.0);
    assert_true(s.tau[MODEL_NC + i] == i + 1);
  }
  assert_true(s.F_D[1] == 20 && s.F_d[1] == -2);   /* F_D and F_d are different keys */

  static const struct BadParams bad[] = {
    {"{}", "state.q: missing"},
    {"{\"q\": [0, 0, 0, 0, 0]}", "state.q: expected an array of 6 numbers"},
    {"{\"q\": [0, 0, 0, 0, 0, 0], \"qd\": 0}", "state.qd: expected an array of 6 numbers"},
    {"{\"q\": [0, 0, 0, 0, 0, 0], \"tau_A\": [1, 2, 3, \"4\"]}", "state.tau_A: expected a number (got a string)"},
    {"{\"q\": [0, 0, 0, 0, 0, 0], \"f_d\": [1, 2, 3]}", "state.f_d: unknown key"},
    {"{\"q\": [0, 0, 0, 0, 0, 0], \"F_d\": [1, 2]}", "state.F_d: expected an array of 3 numbers"},
    {"[0, 0, 0, 0, 0, 0]", "state: expected an object"},
    {"{\"q\": [0, 0, 0, 0, 0, 0],", "state: malformed JSON"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    if (codec_model_state_parse(bad[i].json, strlen(bad[i].json), &s, err, sizeof err) != -1)
      fail_msg("accepted %s", bad[i].json);
    if (!strstr(err, bad[i].msg)) fail_msg("%s: '%s' lacks '%s'", bad[i].json, err, bad[i].msg);
  }
}

static void test_model_eval_json_shape(void **state) {
  (void)state;
  ModelData d;
  CodecModelEval ev;
  cJSON *o, *root = NULL;
  char *text, err[128];
  memset(&d, 0, sizeof d);
  memset(&ev, 0, sizeof ev);
  d.L[2] = 900.0555538409837;
  d.J_M[3][2] = -1.0 / 3.0;
  ev.J_t[7 * MODEL_NQ + 5] = 0.1;
  ev.d = &d;
  o = codec_model_eval_to_json(&ev);
  assert_non_null(o);
  assert_int_equal(cJSON_GetArraySize(o), 19);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "J_t")), 8);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(o, "J_t"), 0)), 6);
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(o, "mass_matrix")), 6);
  cJSON_Delete(o);
  /* printed text keeps every bit (as mmsim model prints it) */
  o = codec_model_eval_to_json(&ev);
  text = cJSON_PrintUnformatted(o);
  cJSON_Delete(o);
  assert_non_null(text);
  assert_int_equal(codec_parse(text, strlen(text), "out", &root, err, sizeof err), 0);
  assert_true(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "L"), 2)->valuedouble == d.L[2]);
  assert_true(cJSON_GetArrayItem(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "J_M"), 3), 2)->valuedouble == d.J_M[3][2]);
  assert_true(cJSON_GetArrayItem(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "J_t"), 7), 5)->valuedouble == 0.1);
  cJSON_Delete(root);
  free(text);
}

static void test_readers(void **state) {
  (void)state;
  cJSON *root = NULL;
  const char *text = "{\"n\": 3, \"x\": 2.5, \"big\": 1e20}";
  char err[128] = "";
  int64_t v = 0;
  FieldsCtx ctx = {0};
  const Field f = {.key = "", .type = FT_INT, .n = 8, .flags = FIELD_REQ, .lo = 1, .hi = 5};   /* an integer in [1, 5] */
  assert_int_equal(codec_parse(text, strlen(text), "t", &root, err, sizeof err), 0);
  assert_int_equal(fields_read_value(cJSON_GetObjectItemCaseSensitive(root, "n"), "n", &f, &v, &ctx, err, sizeof err), 0);
  assert_int_equal(v, 3);
  assert_int_equal(fields_read_value(cJSON_GetObjectItemCaseSensitive(root, "x"), "x", &f, &v, &ctx, err, sizeof err), -1);
  assert_non_null(strstr(err, "x: expected an integer in [1, 5] (got 2.5)"));
  assert_int_equal(fields_read_value(cJSON_GetObjectItemCaseSensitive(root, "big"), "big", &f, &v, &ctx, err, sizeof err), -1);
  assert_int_equal(codec_read_number(NULL, "a.b", &(double){0}, err, sizeof err), -1);
  assert_non_null(strstr(err, "a.b: missing"));
  cJSON_Delete(root);
  /* not NUL-terminated input: only len bytes are read */
  assert_int_equal(codec_parse("{}xyz", 2, "t", &root, err, sizeof err), 0);
  cJSON_Delete(root);
}

static void test_degrees(void **state) {
  (void)state;
  assert_true(codec_deg_from_rad(-5.0 * 3.14159265358979323846 / 180.0) == -5.0);
  assert_true(codec_deg_from_rad(codec_rad_from_deg(-135)) == -135.0);
  assert_true(codec_deg_from_rad(0.0) == 0.0);
  assert_rel(codec_rad_from_deg(codec_deg_from_rad(0.3)), 0.3, 1e-15);
  assert_rel(codec_rad_from_deg(180.0), 3.14159265358979323846, 1e-16);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_empty_object_gives_table1),
    cmocka_unit_test(test_override_some_keys),
    cmocka_unit_test(test_bad_params_name_the_field),
    cmocka_unit_test(test_to_json_writes_degrees_and_every_key),
    cmocka_unit_test(test_file_round_trip),
    cmocka_unit_test(test_load_errors_name_the_file),
    cmocka_unit_test(test_model_state),
    cmocka_unit_test(test_model_eval_json_shape),
    cmocka_unit_test(test_readers),
    cmocka_unit_test(test_degrees),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
