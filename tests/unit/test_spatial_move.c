/* Tests of server/sim/spatial_move.c (the waypoint trajectory per body) and of the body-named
 * waypoints of server/codec/command_traj.c on the LAR (scenarios/lar-spatial.json): finite
 * differences of the desired pose give its velocity and acceleration (the angular ones from the
 * quaternion), waypoints are reached at their times, the rotation turns about one fixed world
 * axis per segment and rests at every waypoint, the one-segment form is the law it had, a body a
 * waypoint does not name holds its pose, and bad waypoints are refused naming the field. */
#include "testutil.h"

#include <stdlib.h>

#include "codec/codec.h"
#include "codec/command.h"
#include "sim/spatial_sim.h"
#include "lar_fixture.h"

#define DEG (3.14159265358979323846 / 180.0)

static SpatialDef lar;

static int setup(void **state) { return (void)state, lar_load(&lar); }
static int teardown(void **state) { return (void)state, lar_free(&lar); }

/* three waypoints of both bodies, rotations about different axes (not parallel) */
static void three_waypoints(SpatialDef *d) {
  static const double t[3] = {0.5, 3.0, 7.0};
  static const double dp[3][3] = {{0, 0, 0}, {5, -2, 1}, {1, 3, -0.5}};
  static const double rot[3][3] = {{0, 0, 1}, {2, 0, -1}, {-1, 3, 4}};   /* degrees */
  d->move.n = 3;
  for (int i = 0; i < 3; i++) {
    d->move.t[i] = t[i];
    for (int j = 0; j < d->robot.n_bodies; j++)
      for (int k = 0; k < 3; k++) {
        d->move.p[i][j][k] = d->robot.body[j].p0[k] + dp[i][k] * (j ? 0.01 : 1.0);
        d->move.rot[i][j][k] = rot[i][k] * DEG * (j ? 0.5 : 1.0);
      }
  }
}

/* the world angular velocity of q(t) from q at t -+ h: 2 (dq/dt) q^-1 */
static void omega_fd(const double qm[4], const double qp[4], const double q[4], double h, double w[3]) {
  double dq[4], qi[4] = {q[0], -q[1], -q[2], -q[3]}, o[4];
  for (int k = 0; k < 4; k++) dq[k] = (qp[k] - qm[k]) / (2 * h);
  spatial_quat_mul(dq, qi, o);
  for (int k = 0; k < 3; k++) w[k] = 2 * o[1 + k];
}

static void derivatives_are_consistent(void **state) {
  (void)state;
  static SpatialDef d;
  d = lar;
  three_waypoints(&d);
  const double h = 1e-5;
  int checked = 0;
  for (double t = 0.6; t < 6.95; t += 0.37) {
    SpatialTarget m, g, p;
    ssim_desired(&d, t - h, &m);
    ssim_desired(&d, t, &g);
    ssim_desired(&d, t + h, &p);
    for (int j = 0; j < d.robot.n_bodies; j++) {
      double w[3];
      omega_fd(m.q[j], p.q[j], g.q[j], h, w);
      for (int k = 0; k < 3; k++) {
        assert_close((p.p[j][k] - m.p[j][k]) / (2 * h), g.v[j][k], 1e-7);
        assert_close((p.v[j][k] - m.v[j][k]) / (2 * h), g.a[j][k], 1e-7);
        assert_close(w[k], g.w[j][k], 1e-7);
        assert_close((p.w[j][k] - m.w[j][k]) / (2 * h), g.alpha[j][k], 1e-7);
      }
      checked++;
    }
  }
  assert_true(checked >= 30);
}

static void waypoints_are_reached_at_their_times(void **state) {
  (void)state;
  static SpatialDef d;
  d = lar;
  three_waypoints(&d);
  for (int i = 0; i < d.move.n; i++) {
    SpatialTarget g, after;
    ssim_desired(&d, d.move.t[i], &g);
    ssim_desired(&d, d.move.t[i] + 100, &after);
    for (int j = 0; j < d.robot.n_bodies; j++) {
      double dq[4], q[4];
      spatial_quat_from_rotvec(d.move.rot[i][j], dq);
      spatial_quat_mul(dq, d.robot.body[j].q0, q);
      for (int k = 0; k < 3; k++) {
        assert_close(g.p[j][k], d.move.p[i][j][k], 1e-14);
        assert_true(g.v[j][k] == 0 && g.w[j][k] == 0);   /* rest to rest */
      }
      double dot = 0;
      for (int k = 0; k < 4; k++) dot += q[k] * g.q[j][k];
      assert_true(fabs(fabs(dot) - 1) < 1e-14);
      /* before the first waypoint its pose, after the last the last */
      if (i == 0) {
        SpatialTarget b;
        ssim_desired(&d, d.move.t[0] - 3, &b);
        assert_memory_equal(b.p[j], d.move.p[0][j], sizeof b.p[j]);
      }
      if (i == d.move.n - 1)
        for (int k = 0; k < 3; k++) assert_true(after.p[j][k] == g.p[j][k] && after.v[j][k] == 0);
    }
  }
}

/* between two waypoints the orientation turns about one world axis, monotonically */
static void rotation_turns_about_one_axis(void **state) {
  (void)state;
  static SpatialDef d;
  d = lar;
  three_waypoints(&d);
  for (int seg = 0; seg < 2; seg++) {
    double q0[4], axis[3] = {0, 0, 0}, last = -1;
    SpatialTarget a;
    ssim_desired(&d, d.move.t[seg], &a);
    memcpy(q0, a.q[0], sizeof q0);
    double q0i[4] = {q0[0], -q0[1], -q0[2], -q0[3]};
    for (int s = 1; s <= 20; s++) {
      SpatialTarget g;
      double t = d.move.t[seg] + (d.move.t[seg + 1] - d.move.t[seg]) * s / 20.0, dq[4], rv[3];
      ssim_desired(&d, t - (s == 20 ? 1e-12 : 0), &g);
      spatial_quat_mul(g.q[0], q0i, dq);
      spatial_quat_to_rotvec(dq, rv);
      double n = sqrt(rv[0] * rv[0] + rv[1] * rv[1] + rv[2] * rv[2]);
      assert_true(n > last);   /* the angle grows along the segment */
      last = n;
      if (s == 1) for (int k = 0; k < 3; k++) axis[k] = rv[k] / n;
      for (int k = 0; k < 3; k++) assert_close(rv[k] / n, axis[k], 1e-9);
      /* the angular velocity is along that axis */
      double wn = sqrt(g.w[0][0] * g.w[0][0] + g.w[0][1] * g.w[0][1] + g.w[0][2] * g.w[0][2]);
      if (wn > 1e-9) for (int k = 0; k < 3; k++) assert_close(g.w[0][k] / wn, axis[k], 1e-9);
    }
  }
}

/* the scenario's one segment: p = from + s (to - from), q = exp(s rot) q0, bit for bit */
static void one_segment_is_the_law_it_had(void **state) {
  (void)state;
  const SpatialMove *mv = &lar.move;
  assert_int_equal(mv->n, 2);
  double T = mv->t[1];
  for (double t = -1; t < T + 2; t += 0.77) {
    SpatialTarget g;
    ssim_desired(&lar, t, &g);
    double u = fmin(fmax(t / T, 0), 1), s = u * u * (3 - 2 * u);
    double sd = t >= 0 && t < T ? 6 * u * (1 - u) / T : 0.0;
    for (int j = 0; j < lar.robot.n_bodies; j++) {
      double rv[3], dq[4], q[4];
      for (int k = 0; k < 3; k++) {
        assert_true(g.p[j][k] == mv->p[0][j][k] + s * (mv->p[1][j][k] - mv->p[0][j][k]));
        assert_true(g.v[j][k] == sd * (mv->p[1][j][k] - mv->p[0][j][k]));
        rv[k] = s * mv->rot[1][j][k];
        assert_true(g.w[j][k] == sd * mv->rot[1][j][k]);
      }
      spatial_quat_from_rotvec(rv, dq);
      spatial_quat_mul(dq, lar.robot.body[j].q0, q);
      assert_memory_equal(q, g.q[j], sizeof q);
    }
  }
}

static int read_resolve(const char *json, const Robot *r, SpatialMove *mv, CommandError *e) {
  static BodyTraj bt;
  double p[ROBOT_MAX_BODIES][3] = {{1, 2, 0}, {4, 5, 0}, {7, 8, 0}}, rot[ROBOT_MAX_BODIES][3] = {{0, 0, 0.1}};
  cJSON *w = cJSON_Parse(json);
  assert_non_null(w);
  int rc = codec_body_traj_read(w, &bt, e);
  if (rc == 0) rc = codec_body_traj_resolve(&bt, r, (const double(*)[3])p, (const double(*)[3])rot, 10.0, mv, e);
  cJSON_Delete(w);
  if (rc && getenv("TEST_VERBOSE")) fprintf(stderr, "%s -> %s\n", json, e->message);
  return rc;
}

static void body_waypoints_hold_and_refuse(void **state) {
  (void)state;
  static SpatialMove mv;
  CommandError e;
  const Robot *r = &lar.robot;
  /* LCM named in waypoint 0 only: it holds there; CPM unnamed at 0 holds the given pose */
  assert_int_equal(read_resolve("[{\"t\":0,\"bodies\":{\"LCM\":{\"p\":[0,0,500],\"rotation_deg\":[0,0,2]}}},"
                                "{\"t\":5,\"bodies\":{\"CPM\":{\"p\":[1,1,1]}}}]",
                                r, &mv, &e),
                   0);
  assert_int_equal(mv.n, 2);
  assert_true(mv.t[0] == 10 && mv.t[1] == 15);
  assert_true(mv.p[1][0][2] == 500 && mv.rot[1][0][2] == 2 * DEG);
  assert_true(mv.p[0][1][0] == 4 && mv.p[0][1][1] == 5 && mv.p[1][1][0] == 1);
  assert_true(mv.rot[1][1][2] == 0);   /* CPM keeps its rotation of waypoint 0: the held one (index 1: 0) */
  static const struct { const char *json, *field; } bad[] = {
      {"[{\"t\":0,\"bodies\":{\"XYZ\":{\"p\":[0,0,1]}}}]", "waypoints[0].bodies.XYZ"},
      {"[{\"t\":1,\"bodies\":{}},{\"t\":1,\"bodies\":{}}]", "waypoints[1].t"},
      {"[{\"t\":0,\"bodies\":{\"LCM\":{\"p\":[0,0]}}}]", "waypoints[0].bodies.LCM.p"},
      {"[{\"t\":0,\"bodies\":{\"LCM\":{\"rotation_deg\":5}}}]", "waypoints[0].bodies.LCM.rotation_deg"},
      {"[{\"t\":0,\"bodies\":{\"LCM\":{\"rotation_deg\":[0,0,200]}}}]", "waypoints[0].bodies.LCM.rotation_deg[2]"},
      {"[{\"t\":0,\"bodies\":{\"LCM\":{\"rotation_deg\":[0,130,130]}}}]", "waypoints[0].bodies.LCM.rotation_deg"},
      {"[{\"t\":0,\"bodies\":{\"LCM\":{\"q\":[0,0,1]}}}]", "waypoints[0].bodies.LCM.q"},
      {"[{\"t\":0}]", "waypoints[0].bodies"},
      {"[]", "waypoints"},
  };
  for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
    memset(&e, 0, sizeof e);
    assert_int_equal(read_resolve(bad[i].json, r, &mv, &e), -1);
    if (strcmp(e.field, bad[i].field)) fail_msg("%s: field %s (%s), expected %s", bad[i].json, e.field, e.message, bad[i].field);
  }
  /* too many waypoints */
  char big[8192];
  int n = snprintf(big, sizeof big, "[");
  for (int i = 0; i <= TRAJ_MAX_WAYPOINTS; i++) n += snprintf(big + n, sizeof big - (size_t)n, "%s{\"t\":%d,\"bodies\":{}}", i ? "," : "", i);
  snprintf(big + n, sizeof big - (size_t)n, "]");
  assert_int_equal(read_resolve(big, r, &mv, &e), -1);
  assert_string_equal(e.field, "waypoints");
  assert_int_equal(e.code, CERR_OUT_OF_RANGE);
}

/* a dim-2 robot: [x, y] and one angle; a rotation vector of 3 numbers is refused */
static void planar_robot_takes_one_angle(void **state) {
  (void)state;
  static Robot r;
  static SpatialMove mv;
  CommandError e;
  ModelParams p = model_default_params();
  robot_from_params(&p, &r);
  assert_int_equal(read_resolve("[{\"t\":0,\"bodies\":{\"macro\":{\"p\":[1,0.5],\"rotation_deg\":-5}}}]", &r, &mv, &e), 0);
  assert_true(mv.p[0][0][0] == 1 && mv.p[0][0][1] == 0.5 && mv.p[0][0][2] == 0 && mv.rot[0][0][2] == -5 * DEG);
  assert_int_equal(read_resolve("[{\"t\":0,\"bodies\":{\"macro\":{\"rotation_deg\":[0,0,5]}}}]", &r, &mv, &e), -1);
  assert_string_equal(e.field, "waypoints[0].bodies.macro.rotation_deg");
  assert_non_null(strstr(e.message, "one angle about z"));
  assert_int_equal(read_resolve("[{\"t\":0,\"bodies\":{\"micro\":{\"p\":[0,0,1]}}}]", &r, &mv, &e), -1);
  assert_non_null(strstr(e.message, "[x, y]"));
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(derivatives_are_consistent),
    cmocka_unit_test(waypoints_are_reached_at_their_times),
    cmocka_unit_test(rotation_turns_about_one_axis),
    cmocka_unit_test(one_segment_is_the_law_it_had),
    cmocka_unit_test(body_waypoints_hold_and_refuse),
    cmocka_unit_test(planar_robot_takes_one_angle),
  };
  return cmocka_run_group_tests(tests, setup, teardown);
}
