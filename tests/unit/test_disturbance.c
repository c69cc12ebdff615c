/* Tests of server/sim/disturbance.c: each kind's value and breakpoints, the paper gust,
 * gust synthesis statistics and determinism, CSV parsing and replay, copy/free, dist_check. */
#include "testutil.h"

#include <string.h>

#include "sim/disturbance.h"
#include "sim/sim.h"

#define TWO_PI 6.28318530717958647692

static Disturbance make(DistKind kind, double start, double duration) {
  Disturbance d;
  memset(&d, 0, sizeof d);
  d.kind = kind;
  d.start = start;
  d.duration = duration;
  d.F[0] = 10.0;
  d.F[1] = -20.0;
  d.F[2] = 3.0;
  d.scale = 1.0;
  return d;
}

/* F(t) == expect exactly, component by component */
static void expect_F(const Disturbance *d, double t, double e0, double e1, double e2, double tol) {
  double F[3] = {NAN, NAN, NAN};
  dist_eval(d, t, F);
  if (!(fabs(F[0] - e0) <= tol && fabs(F[1] - e1) <= tol && fabs(F[2] - e2) <= tol))
    fail_msg("t = %.17g: F = [%.17g, %.17g, %.17g], want [%.17g, %.17g, %.17g]", t, F[0], F[1], F[2],
             e0, e1, e2);
}

static void expect_breakpoints(const Disturbance *d, int n, double b0, double b1) {
  double b[2] = {NAN, NAN};
  assert_int_equal(dist_breakpoints(d, b), n);
  assert_true(b[0] == b0);
  if (n > 1) assert_true(b[1] == b1);
}

static void test_step(void **state) {
  (void)state;
  Disturbance d = make(DIST_STEP, 1.0, 0.0);
  expect_F(&d, 0.0, 0, 0, 0, 0);
  expect_F(&d, 0.999999, 0, 0, 0, 0);
  expect_F(&d, 1.0, 10, -20, 3, 0);
  expect_F(&d, 1e6, 10, -20, 3, 0);
  expect_breakpoints(&d, 1, 1.0, 0);
  d.duration = 2.0;
  expect_F(&d, 2.999, 10, -20, 3, 0);
  expect_F(&d, 3.0, 0, 0, 0, 0);
  expect_F(&d, 50.0, 0, 0, 0, 0);
  expect_breakpoints(&d, 2, 1.0, 3.0);
}

static void test_pulse(void **state) {
  (void)state;
  Disturbance d = make(DIST_PULSE, 2.0, 0.5);
  expect_F(&d, 1.9, 0, 0, 0, 0);
  expect_F(&d, 2.0, 10, -20, 3, 0);
  expect_F(&d, 2.49, 10, -20, 3, 0);
  expect_F(&d, 2.5, 0, 0, 0, 0);
  expect_F(&d, 9.0, 0, 0, 0, 0);
  expect_breakpoints(&d, 2, 2.0, 2.5);
}

static void test_ramp(void **state) {
  (void)state;
  Disturbance d = make(DIST_RAMP, 1.0, 4.0);
  expect_F(&d, 0.5, 0, 0, 0, 0);
  expect_F(&d, 1.0, 0, 0, 0, 0);
  expect_F(&d, 2.0, 2.5, -5, 0.75, 1e-15);
  expect_F(&d, 4.0, 7.5, -15, 2.25, 1e-14);
  expect_F(&d, 5.0, 10, -20, 3, 0);
  expect_F(&d, 1e4, 10, -20, 3, 0);
  expect_breakpoints(&d, 2, 1.0, 5.0);
}

static void test_sine(void **state) {
  (void)state;
  Disturbance d = make(DIST_SINE, 1.0, 0.0);
  d.F[0] = 2.0;
  d.F[1] = 0.0;
  d.F[2] = -1.0;
  d.freq = 0.5;
  d.phase = 0.3;
  expect_F(&d, 0.9, 0, 0, 0, 0);
  double v = sin(TWO_PI * 0.5 * 0.7 + 0.3);
  expect_F(&d, 1.7, 2 * v, 0, -v, 1e-14);
  expect_F(&d, 1.0, 2 * sin(0.3), 0, -sin(0.3), 1e-15);
  v = sin(TWO_PI * 0.5 * 100.25 + 0.3);
  expect_F(&d, 101.25, 2 * v, 0, -v, 1e-12);
  expect_breakpoints(&d, 1, 1.0, 0);
  d.duration = 3.0;
  expect_F(&d, 3.9, 2 * sin(TWO_PI * 0.5 * 2.9 + 0.3), 0, -sin(TWO_PI * 0.5 * 2.9 + 0.3), 1e-14);
  expect_F(&d, 4.0, 0, 0, 0, 0);
  expect_breakpoints(&d, 2, 1.0, 4.0);
}

static void test_explicit_gust(void **state) {
  (void)state;
  Disturbance d = make(DIST_GUST, 2.0, 0.0);
  d.gust.mean[0] = 5.0;
  d.gust.mean[2] = -1.0;
  d.gust.n[0] = 2;
  d.gust.f[0][0] = 0.1;
  d.gust.amp[0][0] = 3.0;
  d.gust.phase[0][0] = 0.5;
  d.gust.f[0][1] = 1.0;
  d.gust.amp[0][1] = 0.5;
  d.gust.phase[0][1] = -1.0;
  d.gust.n[1] = 1;
  d.gust.f[1][0] = 0.25;
  d.gust.amp[1][0] = 7.0;
  expect_F(&d, 1.99, 0, 0, 0, 0);
  double s = 3.3 - 2.0;
  expect_F(&d, 3.3, 5.0 + 3.0 * sin(TWO_PI * 0.1 * s + 0.5) + 0.5 * sin(TWO_PI * s - 1.0),
           7.0 * sin(TWO_PI * 0.25 * s), -1.0, 1e-13);
  expect_breakpoints(&d, 1, 2.0, 0);
}

static void test_paper_gust_check_values(void **state) {
  (void)state;
  SimDef def = sim_default_def();
  assert_int_equal(def.n_dist, 1);
  const Disturbance *d = &def.dist[0];
  assert_int_equal(d->kind, DIST_GUST);
  assert_int_equal(d->target, DIST_MACRO);
  /* paper_gust.json "check" */
  const double t[2] = {1.0, 7.3};
  const double want[2][3] = {{1036.5222580054751, 1004.7356542931892, 0.0},
                             {147.34180782464932, 300.7827365238538, 0.0}};
  for (int i = 0; i < 2; i++) {
    double F[3];
    dist_eval(d, t[i], F);
    for (int j = 0; j < 3; j++) assert_close(F[j], want[i][j], 1e-9);
  }
}

static void test_gust_synthesize_reproduces_paper_spectrum(void **state) {
  (void)state;
  /* paper_gust.json was made with f_c = 0.1 Hz, 20 components in 0.01..2 Hz, sigma 300 N */
  const double mean[3] = {800, 400, 0}, sigma[3] = {300, 300, 0};
  Gust g;
  char err[128];
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.01, 2.0, 20, 1, &g, err, sizeof err), 0);
  SimDef def = sim_default_def();
  const Gust *p = &def.dist[0].gust;
  assert_int_equal(g.n[0], 20);
  assert_int_equal(g.n[1], 20);
  assert_int_equal(g.n[2], 0);
  for (int j = 0; j < 2; j++) {
    assert_true(g.mean[j] == p->mean[j]);
    for (int k = 0; k < 20; k++) {
      assert_close(g.f[j][k], p->f[j][k], 1e-14);
      assert_close(g.amp[j][k], p->amp[j][k], 1e-12);
    }
  }
}

static void test_gust_synthesize_amplitudes_and_phases(void **state) {
  (void)state;
  const double mean[3] = {800, -400, 5}, sigma[3] = {300, 150, 20};
  const uint64_t seed = 0x5eedull;
  Gust g;
  char err[128];
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.2, 0.02, 3.0, 24, seed, &g, err, sizeof err), 0);
  uint64_t rng = seed;
  for (int j = 0; j < 3; j++) {
    assert_int_equal(g.n[j], 24);
    double sum = 0;
    for (int k = 0; k < g.n[j]; k++) {
      sum += g.amp[j][k] * g.amp[j][k] / 2;
      assert_true(g.amp[j][k] > 0);
      /* splitmix64 order: x components, then y, then torque */
      assert_close(g.phase[j][k], test_uniform(&rng, 0, TWO_PI), 1e-15);
      assert_true(g.phase[j][k] >= 0 && g.phase[j][k] < TWO_PI);
    }
    assert_close(sum, sigma[j] * sigma[j], 1e-12);
    assert_close(g.f[j][0], 0.02, 1e-15);
    assert_close(g.f[j][23], 3.0, 1e-14);
    assert_close(g.f[j][12] / g.f[j][11], pow(150.0, 1.0 / 23.0), 1e-13);
  }
}

static void test_gust_synthesize_statistics(void **state) {
  (void)state;
  const double mean[3] = {800, -400, 60}, sigma[3] = {300, 150, 20};
  Disturbance d = make(DIST_GUST, 0.0, 0.0);
  char err[128];
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.01, 2.0, 20, 42, &d.gust, err, sizeof err), 0);
  /* 20000 s at 10 Hz */
  const long n = 200000;
  double s1[3] = {0}, s2[3] = {0};
  for (long i = 0; i < n; i++) {
    double F[3];
    dist_eval(&d, 0.1 * (double)i, F);
    for (int j = 0; j < 3; j++) {
      s1[j] += F[j];
      s2[j] += F[j] * F[j];
    }
  }
  for (int j = 0; j < 3; j++) {
    double m = s1[j] / n, sd = sqrt(s2[j] / n - m * m);
    if (fabs(m - mean[j]) > 0.05 * fabs(mean[j])) fail_msg("axis %d: mean %g, want %g", j, m, mean[j]);
    if (fabs(sd - sigma[j]) > 0.05 * sigma[j]) fail_msg("axis %d: std %g, want %g", j, sd, sigma[j]);
  }
}

static void test_gust_synthesize_seeds(void **state) {
  (void)state;
  const double mean[3] = {0, 0, 0}, sigma[3] = {1, 2, 0};
  Gust a, b, c;
  char err[128];
  memset(&a, 0x55, sizeof a);
  memset(&b, 0xaa, sizeof b);
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.01, 2.0, 16, 99, &a, err, sizeof err), 0);
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.01, 2.0, 16, 99, &b, err, sizeof err), 0);
  assert_memory_equal(&a, &b, sizeof a);
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.01, 2.0, 16, 100, &c, err, sizeof err), 0);
  int differ = 0;
  for (int j = 0; j < 2; j++)
    for (int k = 0; k < 16; k++) {
      assert_true(a.amp[j][k] == c.amp[j][k]);
      if (a.phase[j][k] != c.phase[j][k]) differ++;
    }
  assert_int_equal(differ, 32);
  /* sigma 0: no components on that axis */
  assert_int_equal(a.n[2], 0);
  for (int k = 0; k < GUST_MAX_COMPONENTS; k++) assert_true(a.amp[2][k] == 0.0);
  /* a silent x axis leaves the y phases where they were */
  const double sigma_y[3] = {0, 2, 0};
  assert_int_equal(gust_synthesize(3, mean, sigma_y, 0.1, 0.01, 2.0, 16, 99, &c, err, sizeof err), 0);
  assert_int_equal(c.n[0], 0);
  for (int k = 0; k < 16; k++) assert_true(c.phase[1][k] == a.phase[1][k]);
}

static void test_gust_synthesize_rejects_bad_input(void **state) {
  (void)state;
  const double mean[3] = {0, 0, 0}, sigma[3] = {1, 1, 1};
  const double neg[3] = {1, -1, 1}, nanmean[3] = {0, NAN, 0};
  Gust g;
  char err[128];
  struct { const double *m, *s; double fc, fmin, fmax; int N; const char *expect; } cases[] = {
    {mean, sigma, 0.1, 0.01, 2.0, 0, "gust.N"},
    {mean, sigma, 0.1, 0.01, 2.0, GUST_MAX_COMPONENTS + 1, "gust.N"},
    {mean, sigma, 0.0, 0.01, 2.0, 8, "gust.f_c"},
    {mean, sigma, 0.1, -0.01, 2.0, 8, "gust.f_min"},
    {mean, sigma, 0.1, 0.5, 0.2, 8, "gust.f_max"},
    {mean, sigma, 0.1, 0.5, 0.5, 8, "gust.f_max"},
    {mean, sigma, 0.1, 0.01, INFINITY, 8, "gust.f_max"},
    {mean, neg, 0.1, 0.01, 2.0, 8, "gust.sigma[1]"},
    {nanmean, sigma, 0.1, 0.01, 2.0, 8, "gust.mean[1]"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    err[0] = '\0';
    assert_int_equal(gust_synthesize(3, cases[c].m, cases[c].s, cases[c].fc, cases[c].fmin, cases[c].fmax,
                                     cases[c].N, 1, &g, err, sizeof err), -1);
    if (!strstr(err, cases[c].expect)) fail_msg("case %zu: got \"%s\", want \"%s\"", c, err, cases[c].expect);
  }
  /* one component at f_min is fine */
  assert_int_equal(gust_synthesize(3, mean, sigma, 0.1, 0.5, 0.5, 1, 1, &g, err, sizeof err), 0);
  assert_close(g.amp[0][0], sqrt(2.0), 1e-15);
}

static void test_csv_parse_good(void **state) {
  (void)state;
  /* header, CRLF, blank lines, spaces; the bytes after len must be ignored */
  const char text[] = "t,fx,fy,tau\r\n0, 1, 2, 3\r\n\r\n  \n0.5,4,5,6\n0.5,7,8,9\n2,-1e1,0,1.5\nGARBAGE";
  size_t len = strlen(text) - strlen("GARBAGE");
  ForceSeries fs;
  char err[128];
  if (forceseries_parse(text, len, 3, &fs, err, sizeof err) != 0) fail_msg("%s", err);
  assert_int_equal(fs.n, 4);
  const double t[4] = {0, 0.5, 0.5, 2};
  const double F[12] = {1, 2, 3, 4, 5, 6, 7, 8, 9, -10, 0, 1.5};
  for (size_t i = 0; i < 4; i++) assert_true(fs.t[i] == t[i]);
  for (size_t i = 0; i < 12; i++) assert_true(fs.F[i] == F[i]);
  forceseries_free(&fs);
  assert_int_equal(fs.n, 0);
  assert_null(fs.t);
  assert_null(fs.F);
  /* no header, no final newline */
  if (forceseries_parse("1,2,3,4", 7, 3, &fs, err, sizeof err) != 0) fail_msg("%s", err);
  assert_int_equal(fs.n, 1);
  assert_true(fs.t[0] == 1.0 && fs.F[2] == 4.0);
  forceseries_free(&fs);
}

static void test_csv_parse_errors(void **state) {
  (void)state;
  struct { const char *text; const char *expect; } cases[] = {
    {"t,fx,fy,tau\n0,1,2,3\n1,2,3\n", "line 3: expected 4 numbers t,fx,fy,tau"},
    {"0,1,2,3\n\n1,2,3,4,5\n", "line 3: expected 4 numbers"},
    {"0,1,2,3\n2,1,1,1\n\n\n1,0,0,0\n", "line 5: time goes backwards"},
    {"0,1,2,3\n1,nan,0,0\n", "line 2: fx is not finite"},
    {"0,1,2,3\n1,abc,0,0\n", "line 2: expected 4 numbers"},
    {"t,fx,fy,tau\nx,y,z,w\n", "line 2: expected 4 numbers"},
    {"0,1,2,3\n1,2,3,4x\n", "line 2: expected 4 numbers"},
    {"0;1;2;3\n", "line 1: expected 4 numbers"},
    {"\n\n1,2,3,inf\n", "line 3: tau is not finite"},
    {"0,1,2,3\n1,2,,4\n", "line 2: expected 4 numbers"},
    {"t,fx,fy,tau\n\n", "no data rows"},
    {"", "no data rows"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    ForceSeries fs;
    char err[128] = "";
    assert_int_equal(forceseries_parse(cases[c].text, strlen(cases[c].text), 3, &fs, err, sizeof err), -1);
    if (!strstr(err, cases[c].expect)) fail_msg("case %zu: got \"%s\", want \"%s\"", c, err, cases[c].expect);
    assert_int_equal(fs.n, 0);
    assert_null(fs.t);
  }
  /* an embedded NUL */
  static const char nul[] = "0,1,2,3\n1,2\0,3,4\n";
  ForceSeries fs;
  char err[128] = "";
  assert_int_equal(forceseries_parse(nul, sizeof nul - 1, 3, &fs, err, sizeof err), -1);
  assert_non_null(strstr(err, "line 2"));
}

static void test_csv_replay(void **state) {
  (void)state;
  const char text[] = "t,fx,fy,tau\n1,10,0,-2\n3,30,-4,2\n4,0,0,0\n";
  Disturbance d = make(DIST_CSV, 5.0, 0.0);
  char err[128];
  assert_int_equal(forceseries_parse(text, strlen(text), 3, &d.csv, err, sizeof err), 0);
  d.scale = 27.0;
  assert_int_equal(dist_check(&d, err, sizeof err), 0);
  expect_F(&d, 4.99, 0, 0, 0, 0);                       /* zero before start */
  expect_F(&d, 5.0, 270, 0, -54, 0);                    /* first row held before its time */
  expect_F(&d, 6.0, 270, 0, -54, 0);
  expect_F(&d, 7.0, 27 * 20, 27 * -2, 0, 1e-12);         /* halfway 1..3 */
  expect_F(&d, 7.5, 27 * 25, 27 * -3, 27 * 1, 1e-12);
  expect_F(&d, 8.75, 27 * 7.5, 27 * -1, 27 * 0.5, 1e-12);
  expect_F(&d, 9.0, 0, 0, 0, 0);
  expect_F(&d, 1e5, 0, 0, 0, 0);                        /* last row held */
  expect_breakpoints(&d, 1, 5.0, 0);
  d.duration = 2.5;
  expect_F(&d, 7.4, 27 * 24, 27 * -2.8, 27 * 0.8, 1e-11);
  expect_F(&d, 7.5, 0, 0, 0, 0);
  expect_breakpoints(&d, 2, 5.0, 7.5);

  /* deep copy, then free both */
  Disturbance e;
  assert_int_equal(dist_copy(&e, &d), 0);
  assert_ptr_not_equal(e.csv.t, d.csv.t);
  assert_ptr_not_equal(e.csv.F, d.csv.F);
  assert_int_equal(e.csv.n, 3);
  dist_free(&d);
  assert_int_equal(d.csv.n, 0);
  assert_null(d.csv.t);
  expect_F(&e, 7.0, 27 * 20, 27 * -2, 0, 1e-12);
  dist_free(&e);
  /* copying a disturbance without a record */
  Disturbance s = make(DIST_STEP, 0, 0);
  assert_int_equal(dist_copy(&e, &s), 0);
  assert_null(e.csv.t);
  assert_true(e.F[1] == -20.0);
}

static void test_dist_check(void **state) {
  (void)state;
  char err[160];
  double rec_t[2] = {0, 1};
  double rec_F[6] = {0, 0, 0, 1, 1, 1};
  double bad_t[2] = {1, 0};
  for (int k = DIST_STEP; k <= DIST_CSV; k++) {
    Disturbance d = make((DistKind)k, 0.0, 1.0);
    d.freq = 1.0;
    d.csv.n = 2;
    d.csv.t = rec_t;
    d.csv.F = rec_F;
    d.csv.m = 3;
    if (dist_check(&d, err, sizeof err) != 0) fail_msg("kind %d: %s", k, err);
  }
  struct { DistKind kind; int which; const char *expect; } cases[] = {
    {DIST_PULSE, 0, "disturbance.duration: must be > 0 for a pulse"},
    {DIST_RAMP, 1, "disturbance.duration: must be > 0 for a ramp"},
    {DIST_STEP, 2, "disturbance.F[1]"},
    {DIST_STEP, 3, "disturbance.start"},
    {DIST_STEP, 4, "disturbance.kind"},
    {DIST_STEP, 5, "disturbance.target"},
    {DIST_SINE, 6, "disturbance.freq"},
    {DIST_SINE, 7, "disturbance.phase"},
    {DIST_GUST, 8, "disturbance.gust.n[1]"},
    {DIST_GUST, 9, "disturbance.gust.amp[0][2]"},
    {DIST_GUST, 10, "disturbance.gust.mean[2]"},
    {DIST_CSV, 11, "disturbance.csv"},
    {DIST_CSV, 12, "disturbance.csv: row 1: time goes backwards"},
    {DIST_CSV, 13, "disturbance.scale"},
    {DIST_CSV, 14, "disturbance.csv: row 1: fy"},
    {DIST_STEP, 15, "disturbance.duration"},
  };
  for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
    Disturbance d = make(cases[c].kind, 0.0, 1.0);
    d.freq = 1.0;
    d.gust.n[0] = 3;
    d.csv.n = 2;
    d.csv.t = rec_t;
    d.csv.F = rec_F;
    d.csv.m = 3;
    rec_F[4] = 1;
    switch (cases[c].which) {
    case 0: d.duration = 0.0; break;
    case 1: d.duration = -1.0; break;
    case 2: d.F[1] = NAN; break;
    case 3: d.start = INFINITY; break;
    case 4: d.kind = (DistKind)42; break;
    case 5: d.target = -1; break;
    case 6: d.freq = 0.0; break;
    case 7: d.phase = NAN; break;
    case 8: d.gust.n[1] = GUST_MAX_COMPONENTS + 1; break;
    case 9: d.gust.amp[0][2] = INFINITY; break;
    case 10: d.gust.mean[2] = NAN; break;
    case 11: d.csv.n = 0; break;
    case 12: d.csv.t = bad_t; break;
    case 13: d.scale = NAN; break;
    case 14: rec_F[4] = NAN; break;
    case 15: d.duration = NAN; break;
    }
    err[0] = '\0';
    assert_int_equal(dist_check(&d, err, sizeof err), -1);
    if (!strstr(err, cases[c].expect)) fail_msg("case %zu: got \"%s\", want \"%s\"", c, err, cases[c].expect);
  }
}

/* the full wrench: a record of 6 components, a step of 6, a gust of 6 axes in x, y, z, mx, my, mz order */
static void test_full_wrench(void **state) {
  (void)state;
  ForceSeries fs;
  char err[256];
  const char *text = "t,fx,fy,fz,mx,my,mz\n0,0,0,0,0,0,0\n2,2,4,6,8,10,12\n";
  if (forceseries_parse(text, strlen(text), 6, &fs, err, sizeof err) != 0) fail_msg("%s", err);
  assert_int_equal(fs.n, 2);
  assert_int_equal(fs.m, 6);
  Disturbance d = {.kind = DIST_CSV, .six = 1, .scale = 2, .csv = fs};
  double F[DIST_MAX_AXES];
  assert_int_equal(dist_check(&d, err, sizeof err), 0);
  dist_eval(&d, 1.0, F);
  for (int j = 0; j < 6; j++) assert_true(F[j] == 2.0 * (j + 1));
  d.six = 0;   /* a 6-component record on a 3-component disturbance */
  assert_int_equal(dist_check(&d, err, sizeof err), -1);
  assert_non_null(strstr(err, "6 components per row"));
  forceseries_free(&fs);
  assert_int_equal(forceseries_parse("0,1,2,3\n", 8, 6, &fs, err, sizeof err), -1);
  assert_non_null(strstr(err, "expected 7 numbers t,fx,fy,fz,mx,my,mz"));
  Disturbance s = {.kind = DIST_STEP, .six = 1, .start = 1, .F = {1, 2, 3, 4, 5, 6}};
  dist_eval(&s, 2.0, F);
  for (int j = 0; j < 6; j++) assert_true(F[j] == j + 1);
  s.F[4] = NAN;
  assert_int_equal(dist_check(&s, err, sizeof err), -1);
  assert_non_null(strstr(err, "F[4]"));
  double mean[6] = {0}, sigma[6] = {0, 0, 0, 0, 0, 3};
  Gust g;
  assert_int_equal(gust_synthesize(6, mean, sigma, 0.1, 0.01, 2.0, 8, 1, &g, err, sizeof err), 0);
  assert_int_equal(g.n[5], 8);
  assert_int_equal(g.n[2], 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_step),
    cmocka_unit_test(test_pulse),
    cmocka_unit_test(test_ramp),
    cmocka_unit_test(test_sine),
    cmocka_unit_test(test_explicit_gust),
    cmocka_unit_test(test_paper_gust_check_values),
    cmocka_unit_test(test_full_wrench),
    cmocka_unit_test(test_gust_synthesize_reproduces_paper_spectrum),
    cmocka_unit_test(test_gust_synthesize_amplitudes_and_phases),
    cmocka_unit_test(test_gust_synthesize_statistics),
    cmocka_unit_test(test_gust_synthesize_seeds),
    cmocka_unit_test(test_gust_synthesize_rejects_bad_input),
    cmocka_unit_test(test_csv_parse_good),
    cmocka_unit_test(test_csv_parse_errors),
    cmocka_unit_test(test_csv_replay),
    cmocka_unit_test(test_dist_check),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
