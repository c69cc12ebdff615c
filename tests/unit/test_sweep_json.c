/* Tests of server/codec/sweep_json.c and sweep_path.c: grid expansion and its order, exact
 * linspace/logspace end points, paths into the scenario document (a number sets every element
 * of an array, [i] one, defaults are reachable), Monte-Carlo draws that depend only on (seed,
 * run index), and spec errors that name the spec field. Run from the repository root. */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/sweep.h"

static int parse(const char *text, SweepSpec *s, char *err, size_t errlen) {
  return codec_sweep_parse(text, strlen(text), "tests/unit/spec.json", s, err, errlen);
}

static SweepSpec *parse_ok(const char *text) {
  static SweepSpec s;
  char err[1024] = "";
  if (parse(text, &s, err, sizeof err)) fail_msg("spec refused: %s", err);
  return &s;
}

static double axis_num(const SweepSpec *s, long index, int a) {
  char t[64];
  assert_true(codec_sweep_axis_text(s, a, codec_sweep_axis_k(s, index, a), t, sizeof t) > 0);
  return strtod(t, NULL);
}

/* pow(10, log10(5000)) is 4999.999999999999: the first value is the one given, too */
static void test_logspace_both_ends_exact(void **state) {
  (void)state;
  SweepSpec *s = parse_ok("{\"scenario\": {}, \"grid\": {\"disturbances[0].mean[0]\": {\"logspace\": [5000, 50000, 3]}}}");
  assert_int_equal(s->n_runs, 3);
  assert_true(axis_num(s, 0, 0) == 5000.0);
  assert_true(axis_num(s, 2, 0) == 50000.0);
  codec_sweep_free(s);
}

static void test_grid_is_the_cartesian_product_axis_0_slowest(void **state) {
  (void)state;
  SweepSpec *s = parse_ok("{\"scenario\": {}, \"grid\": {\"gains.macro.kp\": {\"logspace\": [1e5, 1e7, 3]},"
                          " \"duration\": {\"linspace\": [0.5, 1.5, 2]}}}");
  assert_int_equal(s->n_runs, 6);
  assert_int_equal(s->n_grid, 6);
  const double kp[3] = {1e5, 1e6, 1e7}, T[2] = {0.5, 1.5};
  for (long i = 0; i < 6; i++) {
    /* the end points and the paper's 1e6 in the middle are exact, not 999999.9999 */
    assert_true(axis_num(s, i, 0) == kp[i / 2]);
    assert_true(axis_num(s, i, 1) == T[i % 2]);
    SimDef def;
    char err[1024];
    assert_int_equal(codec_sweep_run_def(s, i, &def, err, sizeof err), 0);
    for (int k = 0; k < 3; k++) assert_true(def.gains[SIM_MACRO].kp[k] == kp[i / 2]);   /* every element */
    assert_true(def.duration == T[i % 2]);
    codec_scenario_free(&def);
  }
  codec_sweep_free(s);
}

static void test_an_index_sets_one_element_and_defaults_are_reachable(void **state) {
  (void)state;
  /* the inline scenario gives no gains and no params: the paths reach the defaults */
  SweepSpec *s = parse_ok("{\"scenario\": {\"duration\": 1}, \"grid\": {\"gains.macro.kd[2]\": [7],"
                          " \"params.rho_M\": [0, 0.5]}}");
  SimDef def, base = sim_default_def();
  char err[1024];
  assert_int_equal(codec_sweep_run_def(s, 1, &def, err, sizeof err), 0);
  assert_true(def.gains[SIM_MACRO].kd[2] == 7);
  assert_true(def.gains[SIM_MACRO].kd[0] == base.gains[SIM_MACRO].kd[0]);
  assert_true(def.gains[SIM_MACRO].kd[1] == base.gains[SIM_MACRO].kd[1]);
  assert_true(def.params.rho_M == 0.5);
  assert_true(def.params.M == base.params.M);
  assert_true(def.duration == 1);
  codec_scenario_free(&def);
  codec_sweep_free(s);
}

static void test_strings_are_values_too(void **state) {
  (void)state;
  SweepSpec *s = parse_ok("{\"scenario\": {\"duration\": 1}, \"grid\": {\"resolver\": [\"pinv\", \"feasible\"]}}");
  SimDef def;
  char err[1024], t[32];
  assert_int_equal(codec_sweep_run_def(s, 1, &def, err, sizeof err), 0);
  assert_int_equal(def.resolver, SIM_RESOLVER_FEASIBLE);
  assert_true(codec_sweep_axis_text(s, 0, codec_sweep_axis_k(s, 0, 0), t, sizeof t) > 0);
  assert_string_equal(t, "pinv");
  codec_scenario_free(&def);
  codec_sweep_free(s);
}

static const char gust_spec[] =
  "{\"scenario\": {\"duration\": 1, \"disturbances\": [{\"kind\": \"gust\", \"mean\": [800, 400, 0],"
  " \"sigma\": [300, 300, 0], \"f_c\": 0.1, \"f_min\": 0.01, \"f_max\": 2, \"n\": 20}]},"
  " \"random\": {\"samples\": %d, \"seed\": %d, \"vars\": {\"disturbances[0].seed\": {\"int\": [1, 6]},"
  " \"disturbances[0].sigma\": {\"uniform\": [100, 400]}, \"params.M\": {\"normal\": [2500, 10]},"
  " \"params.rho_M\": {\"loguniform\": [0.01, 1]}}}}";

static void test_draws_depend_only_on_seed_and_index(void **state) {
  (void)state;
  static SweepSpec a, b, c;
  char text[1024], err[1024];
  snprintf(text, sizeof text, gust_spec, 400, 7);
  assert_int_equal(parse(text, &a, err, sizeof err), 0);
  snprintf(text, sizeof text, gust_spec, 50, 7);
  assert_int_equal(parse(text, &b, err, sizeof err), 0);
  snprintf(text, sizeof text, gust_spec, 50, 8);
  assert_int_equal(parse(text, &c, err, sizeof err), 0);
  int seen[7] = {0}, differs = 0;
  double sum = 0, sq = 0;
  for (long i = 0; i < a.n_runs; i++) {
    double seed = codec_sweep_draw(&a, i, 0), sigma = codec_sweep_draw(&a, i, 1), M = codec_sweep_draw(&a, i, 2);
    double rho = codec_sweep_draw(&a, i, 3);
    assert_true(seed == floor(seed) && seed >= 1 && seed <= 6);      /* int: both ends included */
    seen[(int)seed]++;
    assert_true(sigma >= 100 && sigma < 400);
    assert_true(rho >= 0.01 && rho <= 1);
    sum += M, sq += M * M;
    assert_true(codec_sweep_draw(&a, i, 1) == sigma);                /* the same draw every time */
    if (i < b.n_runs)
      for (int v = 0; v < 4; v++) assert_true(codec_sweep_draw(&b, i, v) == codec_sweep_draw(&a, i, v));
    if (i < c.n_runs) differs += codec_sweep_draw(&c, i, 1) != codec_sweep_draw(&b, i, 1);
  }
  for (int k = 1; k <= 6; k++) assert_true(seen[k] > 30);            /* 400 draws, ~67 each */
  double mean = sum / (double)a.n_runs, sd = sqrt(sq / (double)a.n_runs - mean * mean);
  assert_true(fabs(mean - 2500) < 2.0);                              /* 5 standard errors */
  assert_true(sd > 8.5 && sd < 11.5);
  assert_int_equal(differs, 50);                                      /* another seed, other draws */
  /* the draws reach the run's scenario, a synthesized gust with its seed and sigma */
  SimDef def;
  assert_int_equal(codec_sweep_run_def(&a, 3, &def, err, sizeof err), 0);
  assert_true(def.params.M == codec_sweep_draw(&a, 3, 2));
  codec_scenario_free(&def);
  codec_sweep_free(&a);
  codec_sweep_free(&b);
  codec_sweep_free(&c);
}

static void test_grid_and_random_give_samples_per_point(void **state) {
  (void)state;
  SweepSpec *s = parse_ok("{\"scenario\": {}, \"grid\": {\"duration\": [1, 2, 3]},"
                          " \"random\": {\"samples\": 4, \"vars\": {\"params.m\": {\"uniform\": [400, 600]}}}}");
  assert_int_equal(s->n_runs, 12);
  for (long i = 0; i < 12; i++) {
    assert_int_equal(codec_sweep_grid_point(s, i), i / 4);
    assert_true(axis_num(s, i, 0) == (double)(i / 4 + 1));
  }
  codec_sweep_free(s);
}

static void test_spec_errors_name_the_field(void **state) {
  (void)state;
  static const struct { const char *spec, *want; } cases[] = {
    {"{\"scenario\": {}, \"grid\": {\"gains.macro.kq\": [1, 2]}}", "grid[\"gains.macro.kq\"]: no such scenario field"},
    {"{\"scenario\": {}, \"grid\": {\"gains.macro.kp[3]\": [1]}}", "grid[\"gains.macro.kp[3]\"]: no such scenario field (gains.macro.kp has 3 elements)"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": []}}", "grid[\"duration\"]: empty axis"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": {\"linspace\": [1, 2, 0]}}}", "grid[\"duration\"].linspace[2]: expected an integer in [1, 100000] (got 0)"},
    {"{\"scenario\": {}, \"grid\": {\"params.M\": [100, -1]}}", "grid[\"params.M\"][1]: the scenario reader refuses -1: params.M: must be > 0"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": [\"long\"]}}", "grid[\"duration\"][0]: the scenario reader refuses \"long\": duration: expected a number"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": {\"logspace\": [0, 1, 3]}}}", "grid[\"duration\"].logspace: the end values must be > 0"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": [1]}, \"extra\": 1}", "extra: unknown key"},
    {"{\"grid\": {\"duration\": [1]}}", "scenario: missing"},
    {"{\"scenario\": {}}", "spec: needs a \"grid\", a \"random\" or both"},
    {"{\"scenario\": {}, \"grid\": {\"gains..kp\": [1]}}", "grid[\"gains..kp\"]: 'gains..kp': expected a key"},
    {"{\"scenario\": {}, \"random\": {\"samples\": 0}}", "random.samples: expected an integer in [1,"},
    {"{\"scenario\": {}, \"random\": {\"samples\": 2, \"vars\": {\"params.m\": {\"uniform\": [2, 1]}}}}", "random.vars[\"params.m\"].uniform: expected a <= b"},
    {"{\"scenario\": {}, \"random\": {\"samples\": 2, \"vars\": {\"params.m\": {\"gauss\": [2, 1]}}}}", "random.vars[\"params.m\"].gauss: unknown key"},
    {"{\"scenario\": {}, \"random\": {\"samples\": 2, \"vars\": {\"params.mm\": {\"uniform\": [1, 2]}}}}", "random.vars[\"params.mm\"]: no such scenario field"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": [1]}, \"random\": {\"samples\": 1, \"vars\": {\"duration\": {\"uniform\": [1, 2]}}}}", "random.vars[\"duration\"]: swept twice"},
    {"{\"scenario\": {}, \"grid\": {\"duration\": [1]}, \"objective\": {\"key\": \"x\", \"goal\": \"most\"}}", "objective.goal: expected \"min\" or \"max\""},
    {"{\"scenario\": {}, \"grid\": {\"duration\": [1]}, \"run_timeout_s\": 0}", "run_timeout_s: must be > 0"},
    {"{\"scenario\": \"nothere.json\", \"grid\": {\"duration\": [1]}}", "scenario: cannot read 'tests/unit/nothere.json'"},
    {"{\"scenario\": {\"duration\": -1}, \"grid\": {\"duration\": [1]}}", "scenario: duration: must be finite and > 0"},
  };
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    SweepSpec s;
    char err[1024] = "";
    if (parse(cases[k].spec, &s, err, sizeof err) == 0) fail_msg("accepted: %s", cases[k].spec);
    if (strncmp(err, cases[k].want, strlen(cases[k].want)) != 0)
      fail_msg("spec %s\n  message: %s\n  want:    %s...", cases[k].spec, err, cases[k].want);
  }
}

static void test_a_value_too_long_for_a_cell_is_refused(void **state) {
  (void)state;
  static char spec[2048], err[1024];
  char v[1100];
  memset(v, 'x', sizeof v - 1);
  v[sizeof v - 1] = '\0';
  snprintf(spec, sizeof spec, "{\"scenario\": {}, \"grid\": {\"name\": [\"a\", \"%s\"]}}", v);
  SweepSpec s;
  assert_int_equal(parse(spec, &s, err, sizeof err), -1);
  assert_string_equal(err, "grid[\"name\"][1]: a value of more than 1024 characters (it goes into a CSV cell)");
}

static void test_path_set_on_a_document(void **state) {
  (void)state;
  char err[256];
  int created;
  cJSON *doc = cJSON_Parse("{\"a\": {\"b\": [1, 2, 3], \"s\": [\"x\"]}}"), *v = cJSON_CreateNumber(9);
  assert_int_equal(codec_path_set(doc, NULL, "a.b[1]", v, &created, err, sizeof err), 0);
  assert_true(cJSON_GetArrayItem(cJSON_GetObjectItem(cJSON_GetObjectItem(doc, "a"), "b"), 1)->valuedouble == 9);
  assert_int_equal(created, 0);
  assert_int_equal(codec_path_set(doc, NULL, "a.c", v, &created, err, sizeof err), 0);
  assert_int_equal(created, 1);                                      /* for the reader to judge */
  assert_int_equal(codec_path_set(doc, NULL, "a.s", v, &created, err, sizeof err), -1);
  assert_string_equal(err, "a number cannot set an array of non-numbers");
  assert_int_equal(codec_path_set(doc, NULL, "a.b.c", v, &created, err, sizeof err), -1);
  assert_string_equal(err, "no such scenario field (a.b is not an object)");
  assert_int_equal(codec_path_set(doc, NULL, "x.y", v, &created, err, sizeof err), -1);
  assert_string_equal(err, "no such scenario field");
  assert_true(codec_path_get(doc, "a.c")->valuedouble == 9);
  cJSON_Delete(v);
  cJSON_Delete(doc);
}

/* the spatial scenario with every field written reads back as the same definition, bit for bit */
static void test_spatial_scenario_round_trips(void **state) {
  (void)state;
  char err[1024];
  SpatialDef *a = calloc(1, sizeof *a), *b = calloc(1, sizeof *b);
  assert_non_null(a);
  assert_non_null(b);
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", a, err, sizeof err)) fail_msg("%s", err);
  cJSON *doc = codec_spatial_scenario_to_json(a);
  assert_non_null(doc);
  if (codec_spatial_scenario_from_json(doc, b, ".", err, sizeof err)) fail_msg("%s", err);
  assert_memory_equal(&a->robot, &b->robot, sizeof a->robot);
  assert_memory_equal(&a->move, &b->move, sizeof a->move);
  assert_memory_equal(a->gains, b->gains, sizeof a->gains);
  assert_memory_equal(a->tau_pre, b->tau_pre, sizeof a->tau_pre);
  assert_int_equal(a->n_dist, b->n_dist);
  for (int i = 0; i < a->n_dist; i++) {
    assert_int_equal(a->dist[i].kind, b->dist[i].kind);
    assert_memory_equal(&a->dist[i].gust, &b->dist[i].gust, sizeof a->dist[i].gust);
  }
  assert_true(a->rtol == b->rtol && a->atol == b->atol && a->max_step == b->max_step && a->max_steps == b->max_steps);
  assert_true(a->duration == b->duration && a->output_rate == b->output_rate && a->resolver == b->resolver);
  assert_string_equal(a->name, b->name);
  cJSON_Delete(doc);
  codec_spatial_scenario_free(a);
  codec_spatial_scenario_free(b);
  free(a);
  free(b);
}

/* a spatial sweep: robot fields by path through the robot file (inlined on the way) */
static void test_spatial_sweep_reaches_robot_fields(void **state) {
  (void)state;
  char err[1024];
  SweepSpec *s = parse_ok("{\"scenario\": \"../../scenarios/lar-spatial.json\", \"grid\": {\"robot.bodies[0].mass\": [2400, 2600],"
                          " \"robot.cables[3].density\": [0.3], \"gains.CPM.kd[5]\": [9]}}");
  SpatialDef *d = calloc(1, sizeof *d);
  assert_non_null(d);
  assert_int_equal(s->sc.spatial, 1);
  assert_int_equal(s->n_runs, 2);
  assert_int_equal(codec_sweep_run_def(s, 1, d, err, sizeof err), 0);
  assert_true(d->robot.body[0].mass == 2600 && d->robot.body[1].mass == 500);
  assert_true(d->robot.cable[3].rho == 0.3 && d->robot.cable[2].rho == 0.215);
  assert_true(d->gains[1].kd[5] == 9 && d->gains[1].kd[4] == 4e4);
  codec_spatial_scenario_free(d);
  assert_int_equal(codec_sweep_run_def(s, 0, NULL, err, sizeof err), 0);
  /* the run's document: the robot file inlined on the way to its field */
  cJSON *doc = codec_sweep_run_doc(s, 0, 1, err, sizeof err);
  assert_true(cJSON_IsObject(cJSON_GetObjectItem(doc, "robot")));
  assert_true(codec_path_get(doc, "robot.bodies[0].mass")->valuedouble == 2400);
  cJSON_Delete(doc);
  char *text = codec_sweep_run_scenario_text(s, 0, err, sizeof err);
  assert_non_null(text);
  assert_non_null(strstr(text, "\"mass\":\t2400"));
  free(text);
  free(d);
  codec_sweep_free(s);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_grid_is_the_cartesian_product_axis_0_slowest),
    cmocka_unit_test(test_logspace_both_ends_exact),
    cmocka_unit_test(test_an_index_sets_one_element_and_defaults_are_reachable),
    cmocka_unit_test(test_strings_are_values_too),
    cmocka_unit_test(test_draws_depend_only_on_seed_and_index),
    cmocka_unit_test(test_grid_and_random_give_samples_per_point),
    cmocka_unit_test(test_spec_errors_name_the_field),
    cmocka_unit_test(test_a_value_too_long_for_a_cell_is_refused),
    cmocka_unit_test(test_path_set_on_a_document),
    cmocka_unit_test(test_spatial_scenario_round_trips),
    cmocka_unit_test(test_spatial_sweep_reaches_robot_fields),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
