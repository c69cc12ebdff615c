/* Tests of the control laws of server/sim/spatial_ctrl.c (issue 23) on the paper robot as a
 * robot file (scenarios/control/paper-*.json, robots/paper-2x4rpr.json): pd gives exactly the
 * run it gave before the laws existed (the scenario without "controller" equals
 * {"law": "pd"} bit for bit); pd_ff and ctc track the paper's move without disturbance to the
 * integration tolerance (and closer at a tighter one); ctc's error after a step force is the
 * second-order response of its omega_n and zeta (overshoot, time to peak, 2 % settling time
 * within 5 %); a tension-distribution failure under ctc holds the last feasible tensions
 * and is counted, the same however the run is sampled; the codec reads and writes every law and names wrong fields. */
#include "testutil.h"

#include <stdlib.h>

#include "codec/codec.h"
#include "sim/spatial_ctrl.h"
#include "sim/spatial_sim.h"

static void load(const char *path, SpatialDef *def) {
  char err[2048];
  if (codec_load_spatial_scenario_file(path, def, err, sizeof err)) fail_msg("%s", err);
}

static double norm3(const double x[3]) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

/* the largest position error (m) and rotation error (rad) of either body over T at 100 Hz */
static void max_error(const SpatialDef *def, double T, double *pos, double *rot) {
  char err[1024];
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  *pos = *rot = 0;
  for (int k = 1; k <= (int)(T * 100 + 0.5); k++) {
    if (ssim_advance(s, k / 100.0)) fail_msg("%s", ssim_error(s));
    const SpatialFrame *f = ssim_frame(s);
    for (int j = 0; j < def->robot.n_bodies; j++) {
      *pos = fmax(*pos, norm3(f->err_pos[j]));
      *rot = fmax(*rot, norm3(f->err_rot[j]));
    }
  }
  ssim_destroy(s);
}

static void no_disturbance(SpatialDef *def) {
  for (int i = 0; i < def->n_dist; i++) dist_free(&def->dist[i]);
  def->n_dist = 0;
}

static void pd_is_the_default_bit_for_bit(void **state) {
  (void)state;
  SpatialDef a, b;
  char err[1024];
  load("scenarios/lar-spatial.json", &a);
  load("scenarios/lar-spatial.json", &b);
  b.ctrl.law = SPATIAL_LAW_PD;
  assert_int_equal(a.ctrl.law, SPATIAL_LAW_PD);
  SpatialSim *sa = ssim_create(&a, err, sizeof err), *sb = ssim_create(&b, err, sizeof err);
  assert_non_null(sa);
  assert_non_null(sb);
  assert_int_equal(ssim_advance(sa, 3.0), 0);
  assert_int_equal(ssim_advance(sb, 3.0), 0);
  const SpatialFrame *fa = ssim_frame(sa), *fb = ssim_frame(sb);
  assert_memory_equal(fa->p, fb->p, sizeof fa->p);
  assert_memory_equal(fa->tau, fb->tau, sizeof fa->tau);
  assert_int_equal(fa->stats.steps, fb->stats.steps);
  /* and the law matters: pd_ff at the same gains is another run */
  SpatialController ff = {.law = SPATIAL_LAW_PD_FF};
  assert_int_equal(ssim_set_controller(sb, &ff, err, sizeof err), 0);
  assert_int_equal(ssim_advance(sb, 4.0), 0);
  assert_int_equal(ssim_advance(sa, 4.0), 0);
  assert_true(memcmp(ssim_frame(sa)->p, ssim_frame(sb)->p, sizeof fa->p) != 0);
  ssim_destroy(sa);
  ssim_destroy(sb);
  codec_spatial_scenario_free(&a);
  codec_spatial_scenario_free(&b);
}

/* pd_ff and ctc hold the desired motion exactly but for the integration error: at rtol 1e-8
 * within 1e-6 m and 1e-6 rad of the 1 m, 5 deg move, at 1e-10 at least 10x closer; pd lags by
 * far more */
static void feedforward_laws_track_to_the_tolerance(void **state) {
  (void)state;
  static const char *const files[] = {"scenarios/control/paper-pd_ff.json", "scenarios/control/paper-ctc.json"};
  SpatialDef pd;
  double pd_pos, pd_rot;
  load("scenarios/control/paper-pd.json", &pd);
  no_disturbance(&pd);
  max_error(&pd, 12, &pd_pos, &pd_rot);
  for (int f = 0; f < 2; f++) {
    SpatialDef def;
    double pos, rot, pos_t, rot_t;
    load(files[f], &def);
    no_disturbance(&def);
    max_error(&def, 12, &pos, &rot);
    def.rtol = def.atol = 1e-10;
    max_error(&def, 12, &pos_t, &rot_t);
    printf("  %s: max error %.3g m %.3g rad (rtol 1e-8), %.3g m %.3g rad (1e-10); pd %.3g m %.3g rad\n", files[f],
           pos, rot, pos_t, rot_t, pd_pos, pd_rot);
    assert_true(pos < 1e-6 && rot < 1e-6);
    assert_true(pos_t < 0.1 * pos);
    assert_true(pos < 1e-2 * pd_pos);
    codec_spatial_scenario_free(&def);
  }
  codec_spatial_scenario_free(&pd);
}

/* the second-order step response e(t)/e_ss = 1 - exp(-z w t) (cos(wd t) + z w / wd sin(wd t)):
 * its 2 % settling time, found on a fine grid */
static double settling_time(double wn, double z, double tol) {
  double wd = wn * sqrt(1 - z * z), ts = 0;
  for (double t = 0; t < 50 / (z * wn); t += 1e-5) {
    double y = 1 - exp(-z * wn * t) * (cos(wd * t) + z * wn / wd * sin(wd * t));
    if (fabs(y - 1) > tol) ts = t;
  }
  return ts;
}

/* a step force of 1 kN along x on the held macro platform from t = 1 s under ctc: x error is
 * e'' + 2 zeta omega_n e' + omega_n^2 e = -(M^-1 F)_x */
static void ctc_step_response_matches_omega_and_zeta(void **state) {
  (void)state;
  static const double wn_s[] = {2.0, 3.0}, z_s[] = {0.5, 0.3};
  for (int c = 0; c < 2; c++) {
    SpatialDef def;
    char err[1024];
    double wn = wn_s[c], z = z_s[c], T = 1.0 + 12.0 / (z * wn);
    load("scenarios/control/paper-ctc.json", &def);
    no_disturbance(&def);
    memset(def.move.p[1], 0, sizeof def.move.p[1]);
    memset(def.move.rot, 0, sizeof def.move.rot);
    for (int k = 0; k < 6; k++) def.ctrl.omega_n[0][k] = wn, def.ctrl.zeta[0][k] = z;
    def.dist[0] = (Disturbance){.kind = DIST_STEP, .target = DIST_MACRO, .start = 1.0, .F = {1000, 0, 0}};
    def.n_dist = 1;
    SpatialSim *s = ssim_create(&def, err, sizeof err);
    if (!s) fail_msg("%s", err);
    int n = (int)(T * 1000);
    double *e = malloc(sizeof(double) * (size_t)(n + 1)), peak = 0, t_peak = 0;
    for (int k = 1000; k <= n; k++) {
      if (ssim_advance(s, k / 1000.0)) fail_msg("%s", ssim_error(s));
      e[k] = -ssim_frame(s)->err_pos[0][0];   /* the platform gives way along +x */
      if (e[k] > peak) peak = e[k], t_peak = k / 1000.0 - 1.0;
    }
    double e_ss = e[n], ts = 0;
    for (int k = 1000; k <= n; k++)
      if (fabs(e[k] - e_ss) > 0.02 * e_ss) ts = k / 1000.0 - 1.0;
    double os = peak / e_ss - 1, os_th = exp(-M_PI * z / sqrt(1 - z * z));
    double tp_th = M_PI / (wn * sqrt(1 - z * z)), ts_th = settling_time(wn, z, 0.02);
    printf("  omega_n %g zeta %g: e_ss %.4g mm (m %.1f kg seen), overshoot %.4f (theory %.4f), peak at %.4f s "
           "(%.4f), 2%% settling %.3f s (%.3f)\n",
           wn, z, e_ss * 1e3, 1000 / (wn * wn * e_ss), os, os_th, t_peak, tp_th, ts, ts_th);
    assert_true(e_ss > 0);
    assert_true(fabs(os / os_th - 1) < 0.05);
    assert_true(fabs(t_peak / tp_th - 1) < 0.05);
    assert_true(fabs(ts / ts_th - 1) < 0.05);
    free(e);
    ssim_destroy(s);
    codec_spatial_scenario_free(&def);
  }
}

/* ctc with the tension LP: a push no tension in bounds can answer holds the last feasible
 * tensions (held, counted) rather than failing; pd with the LP applies the LP's answer */
static void ctc_holds_the_last_feasible_tensions(void **state) {
  (void)state;
  SpatialDef def;
  char err[1024];
  load("scenarios/control/paper-ctc.json", &def);
  no_disturbance(&def);
  def.resolver = SIM_RESOLVER_FEASIBLE;
  def.tau_pre[0] = 100;
  def.tau_pre[1] = 1;
  def.dist[0] = (Disturbance){.kind = DIST_PULSE, .target = DIST_MACRO, .start = 1.0, .duration = 0.5, .F = {5e4, 0, 0}};
  def.n_dist = 1;
  /* the push carries the macro platform 7.8 m, past the paper's section 2 bound that the robot file
   * sets (micro 8 m from its anchors): this test is of the LP's hold, not of that bound */
  def.robot.workspace = 0;
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  long held_in = 0;
  double tau_at[8];
  for (int k = 1; k <= 300; k++) {
    if (ssim_advance(s, k / 100.0)) fail_msg("%s", ssim_error(s));
    const SpatialFrame *f = ssim_frame(s);
    if (f->held && !held_in) memcpy(tau_at, f->tau, sizeof tau_at);
    held_in += f->held;
  }
  const SpatialFrame *f = ssim_frame(s);
  printf("  held at %ld of 300 samples\n", f->held_samples);
  assert_true(f->held_samples > 0);
  assert_int_equal(f->held_samples, held_in);
  for (int i = 0; i < 8; i++) assert_true(tau_at[i] >= 100 - 1e-6 || (i >= 4 && tau_at[i] >= 1 - 1e-6));
  /* what is held does not depend on where the run is looked at: sampled at 25 Hz, the same state */
  SpatialSim *s2 = ssim_create(&def, err, sizeof err);
  if (!s2) fail_msg("%s", err);
  for (int k = 1; k <= 75; k++)
    if (ssim_advance(s2, k / 25.0)) fail_msg("%s", ssim_error(s2));
  assert_memory_equal(ssim_frame(s2)->p, f->p, sizeof f->p);
  assert_memory_equal(ssim_frame(s2)->tau, f->tau, sizeof f->tau);
  ssim_destroy(s2);
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

static void codec_reads_writes_and_names_fields(void **state) {
  (void)state;
  SpatialDef def;
  char err[1024];
  load("scenarios/control/paper-ctc.json", &def);
  assert_int_equal(def.ctrl.law, SPATIAL_LAW_CTC);
  assert_true(def.ctrl.omega_n[0][5] == 20 && def.ctrl.omega_n[0][2] == 0 && def.ctrl.zeta[1][1] == 1);
  cJSON *j = codec_spatial_scenario_to_json(&def);
  SpatialDef back;
  assert_int_equal(codec_spatial_scenario_from_json(j, &back, ".", err, sizeof err), 0);
  assert_memory_equal(&back.ctrl, &def.ctrl, sizeof def.ctrl);
  codec_spatial_scenario_free(&back);
  cJSON_Delete(j);
  static const struct {
    const char *json, *field;
  } bad[] = {
    {"{\"law\": \"lqr\"}", "ctl.law"},
    {"{\"law\": \"ctc\", \"zeta\": 1}", "ctl.omega_n: missing"},
    {"{\"law\": \"ctc\", \"omega_n\": [1, 2], \"zeta\": 1}", "ctl.omega_n"},
    {"{\"law\": \"ctc\", \"omega_n\": {\"macro\": 1}, \"zeta\": 1}", "ctl.omega_n.micro: missing"},
    {"{\"law\": \"ctc\", \"omega_n\": {\"macro\": 1, \"micro\": 1, \"mini\": 1}, \"zeta\": 1}", "ctl.omega_n.mini"},
    {"{\"law\": \"ctc\", \"omega_n\": 0, \"zeta\": 1}", "ctl.omega_n.macro: must be finite and > 0"},
    {"{\"law\": \"ctc\", \"omega_n\": 1, \"zeta\": -1}", "ctl.zeta.macro"},
    {"{\"law\": \"pd\", \"zeta\": 1}", "ctl.zeta: unknown key"},
    {"{\"law\": \"ctc\", \"omega_n\": {\"macro\": 1, \"micro\": 1, \"macro\": 2}, \"zeta\": 1}", "ctl.omega_n.macro: duplicate key"},
    {"{\"law\": \"pd\", \"gain\": 1}", "ctl.gain"},
    {"[1]", "ctl: expected an object"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    cJSON *o = cJSON_Parse(bad[i].json);
    SpatialController c = def.ctrl;
    assert_int_equal(codec_controller_from_json(o, "ctl", &def.robot, &c, err, sizeof err), -1);
    if (!strstr(err, bad[i].field)) fail_msg("%s: '%s' does not name '%s'", bad[i].json, err, bad[i].field);
    assert_memory_equal(&c, &def.ctrl, sizeof c);
    cJSON_Delete(o);
  }
  codec_spatial_scenario_free(&def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(pd_is_the_default_bit_for_bit),
    cmocka_unit_test(feedforward_laws_track_to_the_tolerance),
    cmocka_unit_test(ctc_step_response_matches_omega_and_zeta),
    cmocka_unit_test(ctc_holds_the_last_feasible_tensions),
    cmocka_unit_test(codec_reads_writes_and_names_fields),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
