/* The pose caches of the spatial closed loop (issue 20's speed work): sctl_control reuses the
 * static load, W and the factor of W_r W_r^T while the pose stays, and recomputes them when it
 * moves; the tensions equal those of a workspace that recomputes them every call, bit for bit, for both resolvers, along a
 * sequence that changes only velocities, then the pose, then the pose back. */
#include "codec/codec.h"
#include "sim/spatial_ctrl.h"
#include "spatial_fixture.h"
#include "testutil.h"

static void control(const Robot *r, SpatialData *d, SimResolver res, SctlWork *w, SctlOut *out) {
  SpatialGains g[ROBOT_MAX_BODIES];
  SpatialTarget des;
  double tau_pre[ROBOT_MAX_BODIES] = {100, 10, 5};
  memset(&des, 0, sizeof des);
  for (int j = 0; j < r->n_bodies; j++) {
    for (int k = 0; k < 6; k++) g[j].kp[k] = g[j].kd[k] = 1e4;
    memcpy(des.p[j], r->body[j].p0, sizeof des.p[j]);
    memcpy(des.q[j], r->body[j].q0, sizeof des.q[j]);
  }
  spatial_velocity(r, d);
  assert_int_equal(sctl_control(r, d, g, &(SpatialController){.law = SPATIAL_LAW_PD}, res, tau_pre, &des, w, out), 0);
}

static void cached_tensions_equal_fresh_ones(void **state) {
  (void)state;
  static const char *const files[] = {"robots/lar-spatial.json", "robots/chain-3.json"};
  static Robot r;
  static SctlWork cached, fresh;
  static SctlOut a, b;
  uint64_t rng = 77;
  char err[512];
  for (int f = 0; f < 2; f++) {
    if (codec_load_robot_file(files[f], &r, err, sizeof err)) fail_msg("%s", err);
    for (int res = 0; res < 2; res++) {
      SimResolver which = res ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
      assert_int_equal(sctl_init(&cached, &r), 0);
      assert_int_equal(sctl_init(&fresh, &r), 0);
      SpatialData d0, d;
      fixture_state(&r, &d0, &rng);
      for (int j = 0; j < r.n_bodies; j++)
        for (int k = 0; k < 3; k++) d0.p[j][k] = r.body[j].p0[k] + 0.01 * (d0.p[j][k] - r.body[j].p0[k]);
      for (int step = 0; step < 6; step++) {
        d = d0;
        if (step >= 1 && step <= 3)
          for (int j = 0; j < r.n_bodies; j++) d.v[j][step - 1] += 0.1 * step;   /* velocities only */
        if (step == 4) d.p[r.n_bodies - 1][0] += 1e-3;                          /* the pose moves */
        spatial_kinematics(&r, &d);
        control(&r, &d, which, &cached, &a);
        fresh.pose_ok = 0;   /* recomputed, with the same LP history (its warm start) */
        control(&r, &d, which, &fresh, &b);
        if (memcmp(a.tau_cmd, b.tau_cmd, sizeof(double) * (size_t)r.n_cables)) fail_msg("%s, %s, step %d: tensions differ", files[f], res ? "feasible" : "pinv", step);
        assert_memory_equal(a.wrench, b.wrench, sizeof(double) * (size_t)spatial_ndof(&r));
      }
      sctl_free(&cached);
      sctl_free(&fresh);
    }
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(cached_tensions_equal_fresh_ones)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
