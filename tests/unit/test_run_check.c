/* Tests of server/sim/run_check.c and num_text.c: the run limits shared by planar and spatial
 * definitions, at their bounds, with the field first in the message; numbers in messages as
 * given. */
#include "testutil.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim.h"

static SimRunLimits base(void) {
  SimRunLimits r = {15, 100, 1e-8, 1e-8, 0, 500000, SIM_METHOD_IDA, 0};
  return r;
}

static void test_limits_name_the_field(void **state) {
  (void)state;
  char err[256];
  struct { SimRunLimits r; const char *starts; } bad[] = {
    {{15, 100, 0, 1e-8, 0, 500000, SIM_METHOD_IDA, 0}, "rtol: must be finite and > 0"},
    {{15, 100, 1e-300, 1e-8, 0, 500000, SIM_METHOD_IDA, 0}, "rtol: must be in [1e-14, 0.5] (got 1e-300)"},
    {{15, 100, 1e-8, 2, 0, 500000, SIM_METHOD_IDA, 0}, "atol: must be in"},
    {{15, 100, 1e-8, 1e-8, -1, 500000, SIM_METHOD_IDA, 0}, "max_step: must be finite and >= 0"},
    {{15, 100, 1e-8, 1e-8, 0, 0, SIM_METHOD_IDA, 0}, "max_steps: must be in 1..1000000000"},
    {{INFINITY, 100, 1e-8, 1e-8, 0, 500000, SIM_METHOD_IDA, 0}, "duration: must be finite and > 0"},
    {{15, 1e9, 1e-8, 1e-8, 0, 500000, SIM_METHOD_IDA, 0}, "output_rate: must be in (0, 10000] Hz (got 1000000000)"},
    {{1e6, 100, 1e-8, 1e-8, 0, 500000, SIM_METHOD_IDA, 0}, "duration: duration x output_rate gives more than 10000000 samples"},
    {{15, 100, 1e-8, 1e-8, 0, 500000, (SimMethod)3, 0}, "method: must be ida, rk2 or rk4"},
    {{15, 100, 1e-8, 1e-8, 0, 500000, SIM_METHOD_RK2, NAN}, "dt: must be finite and in [0, 1] s (got nan)"},
    {{15, 100, 1e-8, 1e-8, 0, 500000, SIM_METHOD_RK4, -1}, "dt: must be finite and in [0, 1] s (got -1)"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    assert_int_equal(sim_check_run(&bad[i].r, err, sizeof err), -1);
    if (strncmp(err, bad[i].starts, strlen(bad[i].starts)) != 0) fail_msg("case %zu: '%s'", i, err);
  }
  SimRunLimits ok = base();
  assert_int_equal(sim_check_run(&ok, err, sizeof err), 0);
  ok.output_rate = SIM_OUTPUT_RATE_MAX;
  ok.duration = (SIM_MAX_SAMPLES - 2) / SIM_OUTPUT_RATE_MAX;      /* the last run that fits */
  assert_int_equal(sim_check_run(&ok, err, sizeof err), 0);
  ok.duration *= 1.001;
  assert_int_equal(sim_check_run(&ok, err, sizeof err), -1);
}

static void test_numbers_as_given(void **state) {
  (void)state;
  assert_string_equal(sim_num(60.000001).s, "60.000001");
  assert_string_equal(sim_num(-0.1).s, "-0.1");
  assert_string_equal(sim_num(60).s, "60");
  assert_string_equal(sim_num(1e308).s, "1e+308");
  double third = 1.0 / 3.0;
  assert_true(strtod(sim_num(third).s, NULL) == third);
  assert_true(strtod(sim_num(0.1 + 0.2).s, NULL) == 0.1 + 0.2);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_limits_name_the_field),
    cmocka_unit_test(test_numbers_as_given),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
