/* Tests of the wind (server/sim/wind.c, the hook in spatial_sim.c, codec/dist_json.c; issue 22):
 * the drag on a body equals 1/2 rho cd A |u| u computed by hand (mean, gust, shear, time
 * window, the body's own velocity); a body without drag and a scenario without wind run exactly
 * as before, bit for bit; in the LAR's design wind the frame's external force is the drag of
 * the frame's own state and the LCM is pushed downwind; bad robot fields are named. */
#include "testutil.h"

#include "codec/codec.h"
#include "sim/spatial_sim.h"
#include "model/spatial_cat.h"
#include "sim/wind.h"

/* the drag and the cable load at time t (wind_at of the same disturbances) */
static void drag_at(const Robot *r, const Disturbance *dist, int n, double t, const SpatialData *d, double *F) {
  WindAt w;
  wind_at(dist, n, t, &w);
  wind_body_drag(r, dist, n, &w, d, F);
}

static void load_at(const Robot *r, const Disturbance *dist, int n, double t, const SpatialData *d, int i, double q[3]) {
  WindAt w;
  wind_at(dist, n, t, &w);
  wind_cable_load(r, dist, n, &w, d, i, q);
}

#define TWO_PI 6.28318530717958647692

static double norm3(const double x[3]) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

static void drag_matches_the_hand_computation(void **state) {
  (void)state;
  static Robot r;
  static SpatialData d;
  memset(&r, 0, sizeof r);
  memset(&d, 0, sizeof d);
  r.n_bodies = 2;
  r.air_density = 1.225;
  r.body[0].drag_area = 311.0;
  r.body[0].drag_cd = 0.5;   /* body 1: no drag */
  Disturbance w;
  memset(&w, 0, sizeof w);
  w.kind = DIST_WIND;
  w.start = 1.0;
  w.duration = 10.0;
  w.gust.mean[0] = 10.0;
  w.gust.mean[1] = -2.0;
  w.gust.n[0] = 1;
  w.gust.f[0][0] = 0.1;
  w.gust.amp[0][0] = 2.5;
  w.gust.phase[0][0] = 0.3;
  w.shear_z_ref = 10.0;
  w.shear_alpha = 0.14;
  char err[256];
  assert_int_equal(dist_check(&w, err, sizeof err), 0);
  double p[3] = {3, 4, 500}, v[3] = {1.0, 2.0, -0.5};
  memcpy(d.p[0], p, sizeof p);
  memcpy(d.v[0], v, sizeof v);
  memcpy(d.p[1], p, sizeof p);
  memcpy(d.v[1], v, sizeof v);
  const double times[3] = {4.0, 0.5, 11.5};   /* inside the window, before it, after it */
  for (int k = 0; k < 3; k++) {
    double t = times[k], F[12] = {0}, u[3], U[3] = {0, 0, 0};
    if (t >= 1.0 && t < 11.0) {
      double sh = pow(500.0 / 10.0, 0.14);
      U[0] = sh * (10.0 + 2.5 * sin(TWO_PI * 0.1 * (t - 1.0) + 0.3));
      U[1] = sh * -2.0;
    }
    for (int i = 0; i < 3; i++) u[i] = U[i] - v[i];
    double c = 0.5 * 1.225 * 0.5 * 311.0 * norm3(u);
    drag_at(&r, &w, 1, t, &d, F);
    for (int i = 0; i < 3; i++) assert_close(F[i], c * u[i], 1e-13);
    for (int i = 3; i < 12; i++) assert_true(F[i] == 0.0);   /* no moment; body 1 has no drag */
  }
  /* at t = 4 the hand numbers: |F| = 0.5 rho cd A |u|^2 */
  double F[12] = {0};
  drag_at(&r, &w, 1, 4.0, &d, F);
  assert_true(norm3(F) > 0.5 * 1.225 * 0.5 * 311.0 * 100.0);   /* sheared 10 m/s at 500 m, the body moving upwind-ish */
  /* no shear below the ground */
  double U[3], low[3] = {0, 0, -1};
  wind_velocity(&w, 1, 4.0, low, U);
  assert_true(U[0] == 0.0 && U[1] == 0.0 && U[2] == 0.0);
  w.shear_z_ref = -1.0;
  assert_int_equal(dist_check(&w, err, sizeof err), -1);
  assert_non_null(strstr(err, "shear.z_ref"));
}

static SpatialDef *load(const char *path) {
  static SpatialDef defs[4];
  static int n;
  char err[2048];
  SpatialDef *d = &defs[n++ % 4];
  if (codec_load_spatial_scenario_file(path, d, err, sizeof err)) fail_msg("%s", err);
  return d;
}

/* the frames of def at 10 Hz to T, into out (n = 10 T) */
static void frames(const SpatialDef *def, double T, SpatialFrame *out) {
  char err[1024];
  SpatialSim *s = ssim_create(def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  for (int k = 1; k <= (int)(T * 10 + 0.5); k++) {
    if (ssim_advance(s, k / 10.0)) fail_msg("%s", ssim_error(s));
    out[k - 1] = *ssim_frame(s);
  }
  ssim_destroy(s);
}

static int same_motion(const SpatialFrame *a, const SpatialFrame *b, int n) {
  for (int k = 0; k < n; k++)
    if (memcmp(a[k].p, b[k].p, sizeof a[k].p) || memcmp(a[k].v, b[k].v, sizeof a[k].v) ||
        memcmp(a[k].tau, b[k].tau, sizeof a[k].tau) || memcmp(a[k].F_ext, b[k].F_ext, sizeof a[k].F_ext))
      return 0;
  return 1;
}

static void no_wind_is_the_run_of_before_bit_for_bit(void **state) {
  (void)state;
  static SpatialFrame a[30], b[30], c[30];
  SpatialDef *lar = load("scenarios/lar-spatial.json"), *wind = load("scenarios/lar-wind.json");
  assert_true(lar->robot.body[0].drag_area > 0);   /* the aerostat's drag is in the file */
  frames(lar, 3.0, a);
  static SpatialDef bare;
  bare = *lar;
  for (int j = 0; j < bare.robot.n_bodies; j++) bare.robot.body[j].drag_area = bare.robot.body[j].drag_cd = 0;
  frames(&bare, 3.0, b);
  assert_true(same_motion(a, b, 30));   /* drag without wind: nothing */
  /* the gust scenario plus a wind on a robot without drag: the gust alone */
  bare.dist[bare.n_dist++] = wind->dist[0];
  frames(&bare, 3.0, c);
  assert_true(same_motion(b, c, 30));
  /* and the same wind on the robot with drag changes the motion (the test can fail) */
  static SpatialDef dragged;
  dragged = *lar;
  dragged.dist[dragged.n_dist++] = wind->dist[0];
  frames(&dragged, 3.0, c);
  assert_false(same_motion(a, c, 30));
}

static void the_lar_in_its_design_wind(void **state) {
  (void)state;
  static SpatialFrame f[100];
  SpatialDef *wind = load("scenarios/lar-wind.json");
  assert_int_equal(wind->dist[0].kind, DIST_WIND);
  frames(wind, 10.0, f);
  const Robot *r = &wind->robot;
  for (int k = 0; k < 100; k += 7) {   /* the frame's force is the drag of its own state */
    static SpatialData d;
    double F[6 * ROBOT_MAX_BODIES] = {0};
    memcpy(d.p, f[k].p, sizeof d.p);
    memcpy(d.v, f[k].v, sizeof d.v);
    drag_at(r, wind->dist, wind->n_dist, f[k].t, &d, F);
    for (int i = 0; i < 6 * r->n_bodies; i++) assert_close(f[k].F_ext[i / 6][i % 6], F[i], 1e-12);
  }
  /* 10 m/s on 311 m^2 at cd 0.5: 1/2 rho cd A U^2 = 9.52 kN downwind, the gusts (2.5 m/s RMS) and the
   * LCM's own motion around it: within a factor 2; the LCM gives way along +x */
  double mean = 0.0, ahead = 0.0, q = 0.5 * 1.225 * 0.5 * 311.0 * 100.0;
  for (int k = 0; k < 100; k++) mean += f[k].F_ext[0][0] / 100.0, ahead += (f[k].p[0][0] - f[k].p_des[0][0]) / 100.0;
  printf("  LAR in the design wind, 0-10 s: mean drag on the LCM %.0f N (1/2 rho cd A U^2 = %.0f N), mean LCM offset "
         "downwind %.3f m\n", mean, q, ahead);
  assert_true(mean > 0.5 * q && mean < 2.0 * q);
  assert_true(ahead > 0.0);
}

/* robots/lar-spatial.json with one field set (NULL body: at the top) */
static int robot_with(const char *key, const char *value, int on_body, Robot *r, char *err, size_t errlen) {
  cJSON *root;
  if (codec_read_json_file("robots/lar-spatial.json", &root, err, errlen)) fail_msg("%s", err);
  cJSON *at = on_body ? cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(root, "bodies"), 0) : root;
  cJSON_DeleteItemFromObjectCaseSensitive(at, key);
  cJSON_AddItemToObject(at, key, cJSON_Parse(value));
  int rc = codec_robot_from_json(root, r, err, errlen);
  cJSON_Delete(root);
  return rc;
}

static void bad_robot_fields_are_named(void **state) {
  (void)state;
  static const struct { const char *key, *value; int on_body; const char *msg; } bad[] = {
    {"drag", "{\"area\": 1, \"cd\": -1}", 1, "bodies[0].drag.cd: must be >= 0 (got -1)"},
    {"drag", "{\"area\": -2, \"cd\": 1}", 1, "bodies[0].drag.area: must be >= 0 (got -2)"},
    {"drag", "{\"area\": 1}", 1, "bodies[0].drag.cd: missing"},
    {"drag", "{\"area\": 1, \"cd\": 1, \"cl\": 0}", 1, "bodies[0].drag.cl: unknown key"},
    {"drag", "3", 1, "bodies[0].drag: expected an object"},
    {"air_density", "-1", 0, "air_density: must be >= 0 (got -1)"},
    {"air_density", "\"thin\"", 0, "air_density: expected a number"},
  };
  static Robot r;
  char err[1024];
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    err[0] = '\0';
    if (robot_with(bad[i].key, bad[i].value, bad[i].on_body, &r, err, sizeof err) == 0)
      fail_msg("accepted %s = %s", bad[i].key, bad[i].value);
    if (!strstr(err, bad[i].msg)) fail_msg("%s = %s: message '%s' lacks '%s'", bad[i].key, bad[i].value, err, bad[i].msg);
  }
  /* the file's aerostat and the default air */
  if (robot_with("drag", "{\"area\": 311, \"cd\": 0.5}", 1, &r, err, sizeof err)) fail_msg("%s", err);
  assert_true(r.air_density == 1.225 && r.body[0].drag_area == 311 && r.body[0].drag_cd == 0.5);
  if (robot_with("air_density", "0.9", 0, &r, err, sizeof err)) fail_msg("%s", err);
  assert_true(r.air_density == 0.9);
}


/* the catenary's load in a wind, by hand; the vector catenary under a sideways load is the
 * catenary of the same cable turned so that the load is its weight (FRyDoM's form, issue 22) */
static void catenary_in_the_wind(void **state) {
  (void)state;
  static Robot r;
  static SpatialData d;
  memset(&r, 0, sizeof r);
  memset(&d, 0, sizeof d);
  r.n_bodies = 1;
  r.n_cables = 1;
  r.gravity[2] = -9.81;
  r.air_density = 1.225;
  RobotCable *c = &r.cable[0];
  c->model = ROBOT_CABLE_CATENARY;
  c->rho = 0.215;
  c->EA = 1e7;
  c->diameter = 0.014;
  c->cd[0] = 1.2;
  c->cd[1] = 0.008;
  double B[3] = {800, 0, 500};
  memcpy(d.B[0], B, sizeof B);
  Disturbance w;
  memset(&w, 0, sizeof w);
  w.kind = DIST_WIND;
  w.gust.mean[0] = 10.0;
  w.gust.mean[1] = 4.0;
  double q[3];
  load_at(&r, &w, 1, 0.0, &d, 0, q);
  /* u_n: the wind less its part along the chord (800, 0, 500) / |.|; k = 1/2 rho_air d C_dn */
  double L = sqrt(800.0 * 800 + 500 * 500), s[3] = {800 / L, 0, 500 / L}, us = 10.0 * s[0];
  double un[3] = {10.0 - us * s[0], 4.0, -us * s[2]}, nn = norm3(un), k = 0.5 * 1.225 * 0.014 * 1.2;
  double want[3] = {k * nn * un[0], k * nn * un[1], -0.215 * 9.81 + k * nn * un[2]};
  for (int i = 0; i < 3; i++) assert_close(q[i], want[i], 1e-14);
  c->diameter = 0;   /* no diameter: the weight alone */
  load_at(&r, &w, 1, 0.0, &d, 0, q);
  assert_true(q[0] == 0 && q[1] == 0 && q[2] == -0.215 * 9.81);

  /* gravity on chord (80, 0, 60) = a load (-w, 0, 0) on the chord turned about y, (60, 0, -80) */
  double tau[1] = {5000}, B1[3] = {80, 0, 60}, B2[3] = {60, 0, -80}, load[1][3] = {{-0.215 * 9.81, 0, 0}};
  CatenarySol s1[1], s2[1];
  int bad, it;
  memcpy(d.B[0], B1, sizeof B1);
  assert_int_equal(spatial_cat_solve(&r, &d, tau, NULL, s1, &bad, &it), 0);
  memcpy(d.B[0], B2, sizeof B2);
  assert_int_equal(spatial_cat_solve_q(&r, &d, (const double (*)[3])load, tau, NULL, s2, &bad, &it), 0);
  assert_close(s1[0].H, s2[0].H, 1e-9);
  assert_close(s1[0].V_B, s2[0].V_B, 1e-9);
  assert_close(s1[0].L0, s2[0].L0, 1e-12);
  assert_close(s1[0].T_B, s2[0].T_B, 1e-9);
  /* and the end force at B turns with it */
  double F1[6] = {0}, F2[6] = {0};
  r.cable[0].body = 0;
  memcpy(d.B[0], B1, sizeof B1);
  spatial_cat_wrench(&r, &d, s1, F1);
  memcpy(d.B[0], B2, sizeof B2);
  spatial_cat_wrench_q(&r, &d, (const double (*)[3])load, s2, F2);
  assert_close(F2[0], F1[2], 1e-9);    /* R (x, y, z) = (z, y, -x) */
  assert_close(F2[2], -F1[0], 1e-9);
  printf("  wind-loaded catenary: T_B %.3f N in both frames, L0 %.9f m\n", s2[0].T_B, s2[0].L0);
}

/* lar-wind on lar-catenary: the frames give each tether's load, the wind's on the frame's chord */
static void catenary_frames_carry_the_wind_load(void **state) {
  (void)state;
  static SpatialDef def;
  static SpatialData d;
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-wind.json", &def, err, sizeof err)) fail_msg("%s", err);
  if (codec_load_robot_file("robots/lar-catenary.json", &def.robot, err, sizeof err)) fail_msg("%s", err);
  SpatialSim *s = ssim_create(&def, err, sizeof err);
  if (!s) fail_msg("%s", err);
  if (ssim_advance(s, 0.5)) fail_msg("%s", ssim_error(s));
  const SpatialFrame *f = ssim_frame(s);
  memcpy(d.A, f->A, sizeof d.A);
  memcpy(d.B, f->B, sizeof d.B);
  for (int i = 0; i < def.robot.n_cables; i++) {
    double q[3];
    if (def.robot.cable[i].model != ROBOT_CABLE_CATENARY) continue;
    load_at(&def.robot, def.dist, def.n_dist, f->t, &d, i, q);
    for (int k = 0; k < 3; k++) assert_true(f->cat_load[i][k] == q[k]);
    /* the drag, q less the weight: downwind, ~0.5-1 N/m, normal to the chord */
    double dq[3], ch[3], L = 0, along = 0;
    for (int k = 0; k < 3; k++) dq[k] = q[k] - def.robot.cable[i].rho * def.robot.gravity[k], ch[k] = d.B[i][k] - d.A[i][k], L += ch[k] * ch[k];
    for (int k = 0; k < 3; k++) along += dq[k] * ch[k] / sqrt(L);
    assert_true(dq[0] > 0.3 && norm3(dq) < 1.5);
    assert_true(fabs(along) < 1e-12 * norm3(dq) + 1e-15);
  }
  ssim_destroy(s);
  codec_spatial_scenario_free(&def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(drag_matches_the_hand_computation),
    cmocka_unit_test(no_wind_is_the_run_of_before_bit_for_bit),
    cmocka_unit_test(the_lar_in_its_design_wind),
    cmocka_unit_test(bad_robot_fields_are_named),
    cmocka_unit_test(catenary_in_the_wind),
    cmocka_unit_test(catenary_frames_carry_the_wind_load),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
