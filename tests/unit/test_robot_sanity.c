/* Tests of server/sim/robot_sanity.c: the physical bounds name the field and value; the suspect
 * is the number largest relative to its bound; the start-state evaluation passes a sane robot
 * (the fixture, a dim-2 chain) and refuses an ill-conditioned one naming the figure and the
 * field. */
#include "spatial_fixture.h"

#include <stdlib.h>

#include "sim/robot_sanity.h"

static void test_bounds(void **state) {
  (void)state;
  uint64_t rng = 7;
  Robot *r = malloc(sizeof *r);
  char err[256];
  fixture_robot(r, &rng);
  assert_int_equal(ssim_robot_bounds(r, err, sizeof err), 0);
  r->body[1].mass = 1e308;
  assert_int_equal(ssim_robot_bounds(r, err, sizeof err), -1);
  assert_string_equal(err, "bodies[1].mass: must be in [1e-06, 1e+09] kg (got 1e+308)");
  r->body[1].mass = 1e-7;
  assert_int_equal(ssim_robot_bounds(r, err, sizeof err), -1);
  r->body[1].mass = 500;
  r->cable[9].A0[2] = -2e5;
  assert_int_equal(ssim_robot_bounds(r, err, sizeof err), -1);
  assert_non_null(strstr(err, "cables[9].anchor_point: a component is beyond the physical bound |x| <= 100000 m (got -200000)"));
  r->cable[9].A0[2] = -2;
  r->gravity[2] = -1e4;
  assert_int_equal(ssim_robot_bounds(r, err, sizeof err), -1);
  assert_non_null(strstr(err, "gravity:"));
  r->gravity[2] = -9.81;
  r->load[0].force[2] = 2e12;
  assert_int_equal(ssim_robot_bounds(r, err, sizeof err), -1);
  assert_non_null(strstr(err, "loads[0].force:"));
  r->load[0].force[2] = 3e4;
  /* the suspect: the number nearest its bound */
  char path[64];
  double v;
  r->cable[3].rho = 9e4;
  ssim_robot_suspect(r, path, sizeof path, &v);
  assert_string_equal(path, "cables[3].density");
  assert_true(v == 9e4);
  free(r);
}

static void test_start_state(void **state) {
  (void)state;
  uint64_t rng = 11;
  SpatialDef *def = calloc(1, sizeof *def);
  char err[512];
  fixture_robot(&def->robot, &rng);
  for (int j = 0; j < def->robot.n_bodies; j++) memcpy(def->move.p[0][j], def->robot.body[j].p0, sizeof def->move.p[0][j]);
  assert_int_equal(ssim_check_start(def, err, sizeof err), 0);
  /* a feather with a huge inertia: the mass matrix spans > 1e14 */
  def->robot.body[1].mass = 1e-6;
  for (int k = 0; k < 9; k++) def->robot.body[1].inertia[k] = k % 4 == 0 ? 1e15 : 0;
  for (int i = 8; i < 16; i++) def->robot.cable[i].rho = 0;
  assert_int_equal(ssim_check_start(def, err, sizeof err), -1);
  assert_non_null(strstr(err, "robot.bodies[1].inertia: the model at the start state gives a mass matrix of condition number"));
  /* a planar chain passes */
  int cables[2] = {6, 6};
  memset(def, 0, sizeof *def);
  fixture_planar_chain(&def->robot, 2, cables, &rng);
  for (int j = 0; j < def->robot.n_bodies; j++) memcpy(def->move.p[0][j], def->robot.body[j].p0, sizeof def->move.p[0][j]);
  assert_int_equal(ssim_check_start(def, err, sizeof err), 0);
  free(def);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(test_bounds),
    cmocka_unit_test(test_start_state),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
