/* The planar workspace of the generic sim (sim/spatial_ws.h, issue 20): on the short form's robot
 * it is the paper's §2 bound, |G| < R_A - R_B and |g - G| < R_a - R_b, the micro's disc riding on
 * the macro platform (turned with it); a robot file's robot has none; and a run pushed out of it
 * stops with a message naming the body, as the planar stack's did. */
#include "model/model.h"
#include "model/spatial.h"
#include "sim/spatial_sim.h"
#include "sim/spatial_ws.h"
#include "testutil.h"

static void paper_robot(Robot *r, ModelParams *p) {
  *p = model_default_params();
  robot_from_params(p, r);
}

static void radii_are_the_papers(void **state) {
  (void)state;
  Robot r;
  ModelParams p;
  SsimWorkspace w;
  paper_robot(&r, &p);
  ssim_ws_init(&r, &w);
  assert_int_equal(w.n, 2);
  assert_int_equal(w.body[0], 0);
  assert_int_equal(w.frame[0], ROBOT_GROUND);
  assert_int_equal(w.body[1], 1);
  assert_int_equal(w.frame[1], 0);
  assert_true(fabs(w.radius[0] - (p.R_A - p.R_B)) <= 1e-9 * p.R_A);
  assert_true(fabs(w.radius[1] - (p.R_a - p.R_b)) <= 1e-9 * p.R_a);
  r.workspace = 0;   /* a robot file's robot */
  ssim_ws_init(&r, &w);
  assert_int_equal(w.n, 0);
}

/* macro at (x, 0) turned by phi, micro at the macro's centre plus (dx, dy) */
static int outside_at(const Robot *r, double x, double phi, double dx, double dy, char *msg, size_t n) {
  SsimWorkspace w;
  SpatialData d;
  ssim_ws_init(r, &w);
  spatial_home(r, &d);
  double rv[3] = {0, 0, phi};
  d.p[0][0] = x;
  d.p[0][1] = 0;
  spatial_quat_from_rotvec(rv, d.q[0]);
  d.p[1][0] = x + dx;
  d.p[1][1] = dy;
  spatial_kinematics(r, &d);
  return ssim_ws_outside(r, &w, &d, msg, n);
}

static void inside_and_outside(void **state) {
  (void)state;
  Robot r;
  ModelParams p;
  char msg[256] = "";
  paper_robot(&r, &p);
  double RM = p.R_A - p.R_B, Rm = p.R_a - p.R_b;
  assert_int_equal(outside_at(&r, 0.999 * RM, 0.3, 0, 0, msg, sizeof msg), 0);
  assert_int_equal(outside_at(&r, 1.001 * RM, 0.3, 0, 0, msg, sizeof msg), 1);
  assert_non_null(strstr(msg, "macro left the workspace"));
  /* the micro's disc is centred on the macro platform wherever it is, however it is turned */
  assert_int_equal(outside_at(&r, 100.0, 0.7, 0.0, 0.999 * Rm, msg, sizeof msg), 0);
  assert_int_equal(outside_at(&r, 100.0, 0.7, 0.0, 1.001 * Rm, msg, sizeof msg), 1);
  assert_non_null(strstr(msg, "micro left the workspace"));
}

/* test_cli_run.sh's push: 10 kN on the 50 N micro actuators drives the micro platform out */
static void a_push_out_stops_the_run(void **state) {
  (void)state;
  SimDef p = sim_default_def();
  static SpatialDef d;
  char err[512];
  p.n_dist = 1;
  p.dist[0] = (Disturbance){.kind = DIST_STEP, .target = DIST_MICRO, .start = 1.0, .F = {1e4, 0, 0}};
  assert_int_equal(ssim_def_from_planar(&p, &d, err, sizeof err), 0);
  SpatialSim *s = ssim_create(&d, err, sizeof err);
  if (!s) fail_msg("%s", err);
  int rc = 0;
  for (int k = 1; k <= 50 && rc == 0; k++) rc = ssim_advance(s, 0.1 * k);
  assert_int_equal(rc, -1);
  assert_non_null(strstr(ssim_error(s), "micro left the workspace"));
  assert_true(ssim_frame(s)->t > 1.0);
  ssim_destroy(s);
  for (int i = 0; i < d.n_dist; i++) dist_free(&d.dist[i]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(radii_are_the_papers),
      cmocka_unit_test(inside_and_outside),
      cmocka_unit_test(a_push_out_stops_the_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
