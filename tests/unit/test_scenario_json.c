/* Tests of server/codec/scenario_json.c: scenarios/paper.json is sim_default_def(), bad
 * scenarios give messages naming the JSON path, csv records inline and from files, and
 * to_json/from_json round trips. Run from the repository root (make unit does). */
#include "testutil.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "codec/codec.h"

/* |a - b| <= tol * max(|a|, |b|) */
#define assert_rel(a, b, tol) do { \
    double ra_ = (a), rb_ = (b); \
    if (!(fabs(ra_ - rb_) <= (tol) * fmax(fabs(ra_), fabs(rb_)))) \
      fail_msg("%s = %.17g, %s = %.17g (rel tol %g)", #a, ra_, #b, rb_, (double)(tol)); \
  } while (0)

static void assert_gust_equal(const Gust *a, const Gust *b, double tol) {
  for (int j = 0; j < 3; j++) {
    assert_rel(a->mean[j], b->mean[j], tol);
    assert_int_equal(a->n[j], b->n[j]);
    for (int k = 0; k < a->n[j]; k++) {
      assert_rel(a->f[j][k], b->f[j][k], tol);
      assert_rel(a->amp[j][k], b->amp[j][k], tol);
      assert_rel(a->phase[j][k], b->phase[j][k], tol);
    }
  }
}

/* the fields each kind uses (docs/scenario.md) */
static void assert_dist_equal(const Disturbance *a, const Disturbance *b, double tol) {
  assert_int_equal(a->kind, b->kind);
  assert_int_equal(a->target, b->target);
  assert_rel(a->start, b->start, tol);
  assert_rel(a->duration, b->duration, tol);
  switch (a->kind) {
  case DIST_SINE:
    assert_rel(a->freq, b->freq, tol);
    assert_rel(a->phase, b->phase, tol);
    /* fall through */
  case DIST_STEP:
  case DIST_PULSE:
  case DIST_RAMP:
    for (int j = 0; j < 3; j++) assert_rel(a->F[j], b->F[j], tol);
    break;
  case DIST_WIND:
    assert_rel(a->shear_z_ref, b->shear_z_ref, tol);
    assert_rel(a->shear_alpha, b->shear_alpha, tol);
    /* fall through */
  case DIST_GUST:
    assert_gust_equal(&a->gust, &b->gust, tol);
    break;
  case DIST_CSV:
    assert_rel(a->scale, b->scale, tol);
    assert_int_equal(a->csv.n, b->csv.n);
    for (size_t i = 0; i < a->csv.n; i++) {
      assert_rel(a->csv.t[i], b->csv.t[i], tol);
      for (int j = 0; j < 3; j++) assert_rel(a->csv.F[3 * i + j], b->csv.F[3 * i + j], tol);
    }
    break;
  }
}

static void assert_def_equal(const SimDef *a, const SimDef *b, double tol) {
  const ModelParams *p = &a->params, *q = &b->params;
  assert_string_equal(a->name, b->name);
  assert_rel(p->R_A, q->R_A, tol);
  assert_rel(p->R_B, q->R_B, tol);
  assert_rel(p->R_a, q->R_a, tol);
  assert_rel(p->R_b, q->R_b, tol);
  for (int i = 0; i < MODEL_NC; i++) {
    assert_rel(p->theta_A[i], q->theta_A[i], tol);
    assert_rel(p->theta_B[i], q->theta_B[i], tol);
    assert_rel(p->theta_a[i], q->theta_a[i], tol);
    assert_rel(p->theta_b[i], q->theta_b[i], tol);
  }
  assert_rel(p->M, q->M, tol);
  assert_rel(p->I_M, q->I_M, tol);
  assert_rel(p->rho_M, q->rho_M, tol);
  assert_rel(p->m, q->m, tol);
  assert_rel(p->I_m, q->I_m, tol);
  assert_rel(p->rho_m, q->rho_m, tol);
  assert_rel(p->tau_A_max, q->tau_A_max, tol);
  assert_rel(p->tau_a_max, q->tau_a_max, tol);
  assert_int_equal(a->traj.n, b->traj.n);
  for (int i = 0; i < a->traj.n; i++) {
    assert_rel(a->traj.w[i].t, b->traj.w[i].t, tol);
    for (int j = 0; j < 3; j++) {
      assert_rel(a->traj.w[i].X[j], b->traj.w[i].X[j], tol);
      assert_rel(a->traj.w[i].x[j], b->traj.w[i].x[j], tol);
    }
  }
  assert_int_equal(a->n_dist, b->n_dist);
  for (int i = 0; i < a->n_dist; i++) assert_dist_equal(&a->dist[i], &b->dist[i], tol);
  for (int s = 0; s < 2; s++)
    for (int j = 0; j < 3; j++) {
      assert_rel(a->gains[s].kp[j], b->gains[s].kp[j], tol);
      assert_rel(a->gains[s].kd[j], b->gains[s].kd[j], tol);
    }
  assert_int_equal(a->resolver, b->resolver);
  assert_rel(a->tau_min[0], b->tau_min[0], tol);
  assert_rel(a->tau_min[1], b->tau_min[1], tol);
  assert_rel(a->rtol, b->rtol, tol);
  assert_rel(a->atol, b->atol, tol);
  assert_rel(a->max_step, b->max_step, tol);
  assert_int_equal(a->max_steps, b->max_steps);
  assert_rel(a->duration, b->duration, tol);
  assert_rel(a->output_rate, b->output_rate, tol);
  assert_int_equal(a->end_mode, b->end_mode);
  assert_rel(a->force_limit, b->force_limit, tol);
}

/* parse text and read a scenario: 0 ok, -1 with err */
static int scenario_from_text(const char *text, SimDef *def, const char *base_dir, char *err,
                              size_t errlen) {
  cJSON *root = NULL;
  int rc;
  if (codec_parse(text, strlen(text), "scenario", &root, err, errlen)) return -1;
  rc = codec_scenario_from_json(root, def, base_dir, err, errlen);
  cJSON_Delete(root);
  return rc;
}

static void test_paper_json_is_the_default_def(void **state) {
  (void)state;
  SimDef def = sim_default_def(), file;
  char err[512] = "";
  if (codec_load_scenario_file("scenarios/paper.json", &file, err, sizeof err))
    fail_msg("%s", err);
  assert_def_equal(&file, &def, 1e-12);
  codec_scenario_free(&file);
}

static void test_gains_exchanged(void **state) {
  (void)state;
  SimDef def = sim_default_def(), file;
  char err[512] = "";
  if (codec_load_scenario_file("scenarios/paper-gains-exchanged.json", &file, err, sizeof err))
    fail_msg("%s", err);
  for (int s = 0; s < 2; s++) {
    Gains g = def.gains[s];
    for (int j = 0; j < 3; j++) {
      def.gains[s].kp[j] = g.kd[j];
      def.gains[s].kd[j] = g.kp[j];
    }
  }
  assert_rel(file.gains[SIM_MACRO].kp[0], 1e8, 0);
  assert_rel(file.gains[SIM_MICRO].kd[2], 1e5, 0);
  snprintf(def.name, sizeof def.name, "paper-gains-exchanged");
  assert_def_equal(&file, &def, 1e-12);
  codec_scenario_free(&file);
}

static void test_empty_object_gives_default_and_overrides(void **state) {
  (void)state;
  SimDef def = sim_default_def(), s;
  char err[512] = "";
  assert_int_equal(scenario_from_text("{}", &s, NULL, err, sizeof err), 0);
  assert_def_equal(&s, &def, 0);
  assert_int_equal(scenario_from_text("{\"duration\": 3, \"end\": \"hold\", \"resolver\": \"feasible\","
                                      " \"gains\": {\"micro\": {\"kd\": [1, 2, 3]}},"
                                      " \"params\": {\"m\": 400}, \"solver\": {\"max_steps\": 10}}",
                                      &s, NULL, err, sizeof err), 0);
  assert_true(s.duration == 3 && s.end_mode == SIM_END_HOLD && s.resolver == SIM_RESOLVER_FEASIBLE);
  assert_true(s.gains[SIM_MICRO].kd[2] == 3 && s.gains[SIM_MICRO].kp[0] == def.gains[SIM_MICRO].kp[0]);
  assert_true(s.params.m == 400 && s.params.M == def.params.M);
  assert_true(s.max_steps == 10 && s.rtol == def.rtol);
  assert_int_equal(s.n_dist, 1);   /* default gust kept */
  assert_int_equal(scenario_from_text("{\"disturbances\": []}", &s, NULL, err, sizeof err), 0);
  assert_int_equal(s.n_dist, 0);
}

static void test_trajectory_degrees_and_micro_default(void **state) {
  (void)state;
  SimDef s;
  char err[512] = "";
  const char *text = "{\"trajectory\": {\"waypoints\": [{\"t\": 0, \"X\": [0, 0, 0]},"
                     " {\"t\": 2, \"X\": [0.5, -1, 90], \"x\": [0.6, -1.1, 45]},"
                     " {\"t\": 4, \"X\": [1, 1, -5]}]}}";
  assert_int_equal(scenario_from_text(text, &s, NULL, err, sizeof err), 0);
  assert_int_equal(s.traj.n, 3);
  assert_rel(s.traj.w[1].X[2], 3.14159265358979323846 / 2, 1e-15);
  assert_rel(s.traj.w[1].x[2], 3.14159265358979323846 / 4, 1e-15);
  assert_true(s.traj.w[1].x[0] == 0.6);
  assert_memory_equal(s.traj.w[2].x, s.traj.w[2].X, sizeof s.traj.w[2].X);   /* x defaults to X */
}

static const struct BadScenario {
  const char *json, *msg;
} bad_scenarios[] = {
  {"[]", "scenario: expected an object"},
  {"{\"foo\": 1}", "foo: unknown key"},
  {"{\"Duration\": 1}", "Duration: unknown key"},
  {"{\"duration\": 1, \"duration\": 2}", "duration: duplicate key"},
  {"{\"name\": 5}", "name: expected a string"},
  {"{\"name\": \"0123456789012345678901234567890123456789012345678901234567890123\"}", "name: longer than 63 characters"},
  {"{\"duration\": \"long\"}", "duration: expected a number (got a string)"},
  {"{\"duration\": -1}", "duration: must be finite and > 0"},
  {"{\"output_rate\": 1e999}", "output_rate: not a finite number"},
  {"{\"force_limit\": 0}", "force_limit: must be finite and > 0"},
  {"{\"params\": {\"M\": -1}}", "params.M: must be > 0 (got -1)"},
  {"{\"params\": {\"theta_A_deg\": [1]}}", "params.theta_A_deg: expected an array of 4 numbers"},
  {"{\"trajectory\": {\"waypoints\": []}}", "trajectory.waypoints: need at least 1 (got 0)"},
  {"{\"trajectory\": {\"points\": []}}", "trajectory.points: unknown key"},
  {"{\"trajectory\": {\"waypoints\": [{\"t\": 0}]}}", "trajectory.waypoints[0].X: missing (an array of 3 numbers)"},
  {"{\"trajectory\": {\"waypoints\": [{\"X\": [0, 0, 0]}]}}", "trajectory.waypoints[0].t: missing"},
  {"{\"trajectory\": {\"waypoints\": [{\"t\": 1, \"X\": [0, 0, 0]}, {\"t\": 1, \"X\": [1, 0, 0]}]}}", "trajectory.waypoints[1].t: times must increase"},
  {"{\"trajectory\": {\"waypoints\": [{\"t\": 0, \"X\": [0, 0, 0], \"x\": [0, 0]}]}}", "trajectory.waypoints[0].x: expected an array of 3 numbers"},
  {"{\"disturbances\": {}}", "disturbances: expected an array of at most 16 disturbances"},
  {"{\"disturbances\": [{\"kind\": \"step\", \"F\": [1, 2, 3]}, {\"kind\": \"pulse\", \"duration\": 1, \"F\": [1, 2]}]}", "disturbances[1].F: expected an array of 3 numbers"},
  {"{\"disturbances\": [{\"F\": [1, 2, 3]}]}", "disturbances[0].kind: missing"},
  {"{\"disturbances\": [{\"kind\": \"tornado\"}]}", "disturbances[0].kind: expected \"step\", \"pulse\", \"ramp\", \"sine\", \"gust\", \"csv\" or \"wind\" (got 'tornado')"},
  {"{\"disturbances\": [{\"kind\": \"wind\"}]}", "disturbances[0].velocity: missing (an array of 3 numbers)"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0, 0], \"F\": [1, 0, 0]}]}", "disturbances[0].F: unknown key"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0]}]}", "disturbances[0].velocity: expected an array of 3 numbers"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0, 0], \"shear\": {\"z_ref\": -1, \"alpha\": 0.14}}]}", "disturbances[0].shear.z_ref: must be > 0 (got -1)"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0, 0], \"shear\": {\"z_ref\": 10}}]}", "disturbances[0].shear.alpha: missing"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0, 0], \"gust\": {\"tau\": {}}}]}", "disturbances[0].gust.tau: unknown key"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0, 0], \"gust\": {\"z\": {\"f_hz\": [1, 2], \"amp\": [1], \"phase\": [0, 0]}}}]}", "disturbances[0].gust.z.amp: expected 2 numbers, as many as f_hz (got 1)"},
  {"{\"disturbances\": [{\"kind\": \"wind\", \"velocity\": [10, 0, 0], \"gust\": {\"x\": {\"f_hz\": [-1], \"amp\": [1], \"phase\": [0]}}}]}", "disturbances[0].gust.x.f_hz[0]: must be >= 0 (got -1)"},
  {"{\"disturbances\": [{\"kind\": \"step\", \"F\": [1, 2, 3], \"target\": \"base\"}]}", "disturbances[0].target: unknown value 'base' (expected macro or micro)"},
  {"{\"disturbances\": [{\"kind\": \"step\", \"F\": [1, 2, 3], \"freq_hz\": 2}]}", "disturbances[0].freq_hz: unknown key (the keys here: kind, target, start, duration, F)"},
  {"{\"disturbances\": [{\"kind\": \"step\", \"F\": [1, 2, 3], \"force\": 2}]}", "disturbances[0].force: unknown key"},
  {"{\"disturbances\": [{\"kind\": \"step\"}]}", "disturbances[0].F: missing (an array of 3 numbers)"},
  {"{\"disturbances\": [{\"kind\": \"pulse\", \"F\": [1, 2, 3]}]}", "disturbances[0].duration: must be > 0 for a pulse (got 0)"},
  {"{\"disturbances\": [{\"kind\": \"ramp\", \"F\": [1, 2, 3], \"duration\": -2}]}", "disturbances[0].duration: must be > 0 for a ramp (got -2)"},
  {"{\"disturbances\": [{\"kind\": \"sine\", \"F\": [1, 2, 3], \"freq_hz\": 0}]}", "disturbances[0].freq_hz: must be > 0 (got 0)"},
  {"{\"disturbances\": [{\"kind\": \"sine\", \"F\": [1, 2, 3]}]}", "disturbances[0].freq_hz: missing"},
  {"{\"disturbances\": [{\"kind\": \"step\", \"F\": [1, 2, 3], \"start\": true}]}", "disturbances[0].start: expected a number (got a boolean)"},
  {"{\"disturbances\": [{\"kind\": \"gust\"}]}", "disturbances[0]: a gust needs \"components\" or \"sigma\""},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"components\": {}, \"sigma\": [1, 1, 0]}]}", "not both"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"components\": {\"z\": {}}}]}", "disturbances[0].components.z: unknown key"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"components\": {\"x\": {\"f_hz\": [1, 2], \"amp\": [1], \"phase\": [0, 0]}}}]}", "disturbances[0].components.x.amp: expected 2 numbers, as many as f_hz (got 1)"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"components\": {\"y\": {\"f_hz\": [1], \"amp\": [1]}}}]}", "disturbances[0].components.y.phase: missing"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"components\": {\"tau\": {\"f_hz\": [-1], \"amp\": [1], \"phase\": [0]}}}]}", "disturbances[0].components.tau.f_hz[0]: must be >= 0 (got -1)"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"sigma\": [1, 1, 0], \"f_min\": 0.01, \"f_max\": 2, \"n\": 10}]}", "disturbances[0].f_c_hz: missing"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"sigma\": [1, 1, 0], \"f_c\": 0.1, \"f_c_hz\": 0.1, \"f_min\": 0.01, \"f_max\": 2, \"n\": 10}]}", "disturbances[0].f_c: given twice"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"sigma\": [1, 1, 0], \"f_c\": 0.1, \"f_min\": 2, \"f_max\": 1, \"n\": 10}]}", "disturbances[0].f_max: must be finite and >= f_min"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"sigma\": [1, 1, 0], \"f_c\": 0.1, \"f_min\": 0.1, \"f_max\": 1, \"n\": 65}]}", "disturbances[0].n: expected an integer in [1, 64] (got 65)"},
  {"{\"disturbances\": [{\"kind\": \"gust\", \"sigma\": [-1, 1, 0], \"f_c\": 0.1, \"f_min\": 0.1, \"f_max\": 1, \"n\": 5}]}", "disturbances[0].sigma[0]: must be finite and >= 0"},
  {"{\"disturbances\": [{\"kind\": \"csv\"}]}", "disturbances[0]: a csv disturbance takes exactly one of \"file\" or \"rows\""},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"file\": \"a.csv\", \"rows\": [[0, 0, 0, 0]]}]}", "exactly one of"},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"file\": \"no-such-wind.csv\"}]}", "disturbances[0].file: cannot read 'no-such-wind.csv': No such file"},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"file\": 3}]}", "disturbances[0].file: expected a string"},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"rows\": []}]}", "disturbances[0].rows: expected a non-empty array"},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"rows\": [[0, 1, 2, 3], [1, 2, 3]]}]}", "disturbances[0].rows[1]: expected an array of 4 numbers"},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"rows\": [[0, 1, 2, 3], [-1, 0, 0, 0]]}]}", "disturbances[0].rows[1]: time goes backwards (-1 after 0)"},
  {"{\"disturbances\": [{\"kind\": \"csv\", \"rows\": [[0, 1, 2, 3]], \"scale\": \"x\"}]}", "disturbances[0].scale: expected a number"},
  {"{\"gains\": {\"macro\": {\"kp\": [1, 2]}}}", "gains.macro.kp: expected an array of 3 numbers"},
  {"{\"gains\": {\"macro\": {\"kp\": [-1, 0, 0]}}}", "gains.macro.kp[0]: must be finite and >= 0"},
  {"{\"gains\": {\"mini\": {}}}", "gains.mini: unknown key"},
  {"{\"gains\": {\"micro\": {\"ki\": [0, 0, 0]}}}", "gains.micro.ki: unknown key"},
  {"{\"resolver\": \"qp\"}", "resolver: expected \"pinv\" or \"feasible\" (got 'qp')"},
  {"{\"end\": \"loop\"}", "end: expected \"hold\" or \"restart\" (got 'loop')"},
  {"{\"tau_min\": {\"macro\": 6000}}", "tau_min.macro: must be below the macro force limit"},
  {"{\"tau_min\": {\"micro\": -1}}", "tau_min.micro: must be finite and >= 0"},
  {"{\"tau_min\": 1}", "tau_min: expected an object"},
  {"{\"solver\": {\"max_steps\": 1.5}}", "solver.max_steps: expected an integer"},
  {"{\"solver\": {\"rtol\": 0}}", "solver.rtol: must be finite and > 0"},
  {"{\"solver\": {\"max_step\": -1}}", "solver.max_step: must be finite and >= 0"},
  {"{\"solver\": {\"method\": \"bdf\"}}", "solver.method: expected \"ida\", \"rk2\" or \"rk4\" (got 'bdf')"},
  {"{\"solver\": {\"dt\": -0.1}}", "solver.dt: must be in [0, 1] s (got -0.1)"},
  {"{\"solver\": {\"order\": 5}}", "solver.order: unknown key"},
  {"{\"duration\": 1,}", "scenario: malformed JSON"},
};

static void test_bad_scenarios_name_the_field(void **state) {
  (void)state;
  for (size_t i = 0; i < sizeof bad_scenarios / sizeof bad_scenarios[0]; i++) {
    SimDef s, before;
    char err[512] = "";
    memset(&s, 0x5a, sizeof s);
    before = s;
    if (scenario_from_text(bad_scenarios[i].json, &s, "/nonexistent-dir", err, sizeof err) != -1)
      fail_msg("accepted %s", bad_scenarios[i].json);
    if (!strstr(err, bad_scenarios[i].msg))
      fail_msg("%s: message '%s' lacks '%s'", bad_scenarios[i].json, err, bad_scenarios[i].msg);
    assert_memory_equal(&s, &before, sizeof s);   /* untouched on error */
  }
}

static void test_csv_rows_and_file(void **state) {
  (void)state;
  char dir[] = "/tmp/mmsim_scen_XXXXXX", csv[256], scen[256], text[1024], err[512] = "";
  const char *rows = "{\"disturbances\": [{\"kind\": \"csv\", \"target\": \"micro\", \"start\": 1,"
                     " \"scale\": 27, \"rows\": [[0, 1, 2, 3], [0.5, 4, 5, 6], [2, -1, -2, -3]]}]}";
  SimDef a, b, c;
  FILE *f;
  assert_non_null(mkdtemp(dir));
  assert_int_equal(scenario_from_text(rows, &a, NULL, err, sizeof err), 0);
  assert_int_equal(a.n_dist, 1);
  assert_int_equal(a.dist[0].kind, DIST_CSV);
  assert_int_equal(a.dist[0].target, DIST_MICRO);
  assert_true(a.dist[0].scale == 27 && a.dist[0].start == 1);
  assert_int_equal(a.dist[0].csv.n, 3);
  assert_true(a.dist[0].csv.t[1] == 0.5 && a.dist[0].csv.F[3 * 1 + 2] == 6 && a.dist[0].csv.F[3 * 2] == -1);

  /* the same record from a file next to the scenario, found relative to base_dir */
  snprintf(csv, sizeof csv, "%s/wind.csv", dir);
  f = fopen(csv, "w");
  assert_non_null(f);
  fputs("t,fx,fy,tau\n0,1,2,3\n0.5,4,5,6\n2,-1,-2,-3\n", f);
  fclose(f);
  assert_int_equal(scenario_from_text("{\"disturbances\": [{\"kind\": \"csv\", \"target\": \"micro\","
                                      " \"start\": 1, \"scale\": 27, \"file\": \"wind.csv\"}]}",
                                      &b, dir, err, sizeof err), 0);
  assert_dist_equal(&b.dist[0], &a.dist[0], 0);

  /* and through codec_load_scenario_file, which takes the folder of the scenario */
  snprintf(scen, sizeof scen, "%s/s.json", dir);
  f = fopen(scen, "w");
  assert_non_null(f);
  fputs("{\"disturbances\": [{\"kind\": \"csv\", \"target\": \"micro\", \"start\": 1,"
        " \"scale\": 27, \"file\": \"wind.csv\"}]}", f);
  fclose(f);
  if (codec_load_scenario_file(scen, &c, err, sizeof err)) fail_msg("%s", err);
  assert_dist_equal(&c.dist[0], &a.dist[0], 0);
  codec_scenario_free(&c);

  /* an absolute path ignores base_dir */
  snprintf(text, sizeof text, "{\"disturbances\": [{\"kind\": \"csv\", \"file\": \"%s\"}]}", csv);
  assert_int_equal(scenario_from_text(text, &c, "/nonexistent-dir", err, sizeof err), 0);
  assert_int_equal(c.dist[0].csv.n, 3);
  codec_scenario_free(&c);

  /* a malformed record: the field, the file and the line */
  f = fopen(csv, "w");
  fputs("t,fx,fy,tau\n0,1,2,3\n1,2,x,4\n", f);
  fclose(f);
  assert_int_equal(scenario_from_text("{\"disturbances\": [{\"kind\": \"csv\", \"file\": \"wind.csv\"}]}",
                                      &c, dir, err, sizeof err), -1);
  assert_non_null(strstr(err, "disturbances[0].file: 'wind.csv': line 3"));
  if (codec_load_scenario_file(scen, &c, err, sizeof err) != -1) fail_msg("accepted a bad csv");
  assert_non_null(strstr(err, scen));
  assert_non_null(strstr(err, "disturbances[0].file: 'wind.csv': line 3"));

  codec_scenario_free(&a);
  codec_scenario_free(&b);
  unlink(csv);
  unlink(scen);
  rmdir(dir);
}

/* both forms go through one reader (codec_scenario_read): an error after a csv record was read
 * frees its rows (LeakSanitizer would tell) and leaves *out as it was; a free empties the list,
 * so that a second one is harmless */
static void test_one_reader_both_forms(void **state) {
  (void)state;
  const char *rows = "\"disturbances\": [{\"kind\": \"csv\", \"rows\": [[0, 1, 2, 3], [1, 2, 3, 4]]}]";
  char text[512], err[512] = "";
  SimDef s, before;
  SpatialDef *sd = calloc(2, sizeof *sd);
  cJSON *doc;
  assert_non_null(sd);
  memset(&s, 0x5a, sizeof s);
  before = s;
  snprintf(text, sizeof text, "{%s, \"gains\": {\"macro\": {\"kp\": [1]}}}", rows);
  assert_int_equal(scenario_from_text(text, &s, NULL, err, sizeof err), -1);
  assert_string_equal(err, "gains.macro.kp: expected an array of 3 numbers (got 1 element)");
  assert_memory_equal(&s, &before, sizeof s);

  snprintf(text, sizeof text, "{\"robot\": \"robots/planar-2x6.json\", %s, \"gains\": {\"macro\": 1}}", rows);
  assert_int_equal(codec_parse(text, strlen(text), "scenario", &doc, err, sizeof err), 0);
  assert_int_equal(codec_spatial_scenario_from_json(doc, &sd[0], ".", err, sizeof err), -1);
  assert_string_equal(err, "gains.macro: expected an object (got a number)");
  assert_memory_equal(&sd[0], &sd[1], sizeof *sd);
  cJSON_Delete(doc);
  free(sd);

  snprintf(text, sizeof text, "{%s}", rows);
  assert_int_equal(scenario_from_text(text, &s, NULL, err, sizeof err), 0);
  assert_int_equal(s.n_dist, 1);
  assert_int_equal(s.dist[0].csv.n, 2);
  codec_scenario_free(&s);
  assert_int_equal(s.n_dist, 0);
  codec_scenario_free(&s);
}

static void test_gust_synthesis_matches_gust_synthesize(void **state) {
  (void)state;
  const double mean[3] = {800, 400, 0}, sigma[3] = {300, 300, 0};
  SimDef s;
  Gust g;
  char err[512] = "";
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.01, 2.0, 20, 7, &g, err, sizeof err), 0);
  assert_int_equal(scenario_from_text("{\"disturbances\": [{\"kind\": \"gust\", \"mean\": [800, 400, 0],"
                                      " \"sigma\": [300, 300, 0], \"f_c\": 0.1, \"f_min\": 0.01,"
                                      " \"f_max\": 2, \"n\": 20, \"seed\": 7}]}",
                                      &s, NULL, err, sizeof err), 0);
  assert_gust_equal(&s.dist[0].gust, &g, 0);
  assert_int_equal(s.dist[0].gust.n[2], 0);
  /* the websocket's names f_c_hz, f_min_hz, f_max_hz (documented) give the same gust */
  SimDef h;
  assert_int_equal(scenario_from_text("{\"disturbances\": [{\"kind\": \"gust\", \"mean\": [800, 400, 0],"
                                      " \"sigma\": [300, 300, 0], \"f_c_hz\": 0.1, \"f_min_hz\": 0.01,"
                                      " \"f_max_hz\": 2, \"n\": 20, \"seed\": 7}]}",
                                      &h, NULL, err, sizeof err), 0);
  assert_gust_equal(&h.dist[0].gust, &g, 0);
}

static void test_round_trip(void **state) {
  (void)state;
  SimDef def = sim_default_def(), back, rich;
  char err[512] = "", path[] = "/tmp/mmsim_scen_XXXXXX";
  cJSON *o = codec_scenario_to_json(&def);
  int fd;
  assert_non_null(o);
  assert_int_equal(codec_scenario_from_json(o, &back, NULL, err, sizeof err), 0);
  cJSON_Delete(o);
  assert_def_equal(&back, &def, 1e-15);

  /* every kind, a micro pose apart from the macro one, the other enum values */
  assert_int_equal(scenario_from_text(
      "{\"name\": \"rich\", \"resolver\": \"feasible\", \"end\": \"hold\", \"solver\": {\"max_step\": 0.01},"
      " \"trajectory\": {\"waypoints\": [{\"t\": 0, \"X\": [0, 0, 0], \"x\": [0.1, 0, 1]},"
      "  {\"t\": 3, \"X\": [1, 1, -5]}]},"
      " \"disturbances\": ["
      "  {\"kind\": \"step\", \"start\": 1, \"F\": [1, 2, 3]},"
      "  {\"kind\": \"pulse\", \"target\": \"micro\", \"start\": 2, \"duration\": 0.5, \"F\": [-1, 0, 0.25]},"
      "  {\"kind\": \"ramp\", \"duration\": 3, \"F\": [100, 0, 0]},"
      "  {\"kind\": \"sine\", \"F\": [5, 5, 0], \"freq_hz\": 0.3, \"phase_rad\": 1.2, \"duration\": 9},"
      "  {\"kind\": \"gust\", \"sigma\": [10, 0, 3], \"f_c\": 0.2, \"f_min\": 0.05, \"f_max\": 1, \"n\": 6},"
      "  {\"kind\": \"csv\", \"scale\": 0.5, \"rows\": [[0, 1, 2, 3], [1.25, 4, 5, 6]]},"
      "  {\"kind\": \"wind\", \"start\": 2, \"velocity\": [10, -1, 0.5], \"shear\": {\"z_ref\": 10, \"alpha\": 0.14},"
      "   \"gust\": {\"x\": {\"f_hz\": [0.1, 0.3], \"amp\": [2.5, 1], \"phase\": [0, 1.5]}}}]}",
      &rich, NULL, err, sizeof err), 0);
  fd = mkstemp(path);
  assert_true(fd >= 0);
  close(fd);
  if (codec_write_new_file(path, codec_scenario_to_json(&rich), err, sizeof err)) fail_msg("%s", err);
  if (codec_load_scenario_file(path, &back, err, sizeof err)) fail_msg("%s", err);
  assert_def_equal(&back, &rich, 1e-15);
  codec_scenario_free(&back);
  codec_scenario_free(&rich);
  unlink(path);
}

static void test_load_errors_name_the_file(void **state) {
  (void)state;
  SimDef s;
  char err[512] = "";
  assert_int_equal(codec_load_scenario_file("/nonexistent/s.json", &s, err, sizeof err), -1);
  assert_non_null(strstr(err, "cannot read '/nonexistent/s.json'"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_paper_json_is_the_default_def),
    cmocka_unit_test(test_gains_exchanged),
    cmocka_unit_test(test_empty_object_gives_default_and_overrides),
    cmocka_unit_test(test_trajectory_degrees_and_micro_default),
    cmocka_unit_test(test_bad_scenarios_name_the_field),
    cmocka_unit_test(test_csv_rows_and_file),
    cmocka_unit_test(test_one_reader_both_forms),
    cmocka_unit_test(test_gust_synthesis_matches_gust_synthesize),
    cmocka_unit_test(test_round_trip),
    cmocka_unit_test(test_load_errors_name_the_file),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
