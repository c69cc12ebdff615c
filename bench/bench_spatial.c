/* make bench: ns per residual of the 16-cable spatial LAR robot (robots/lar-spatial.json):
 * kinematics + velocities + the Newton–Euler residual, and per M, h, W assembly, at varying
 * states, best of 7 rounds (the machine is shared). Target (issue 14): residual <= 2 us. */
#include "codec/codec.h"
#include "model/spatial.h"

#include <stdio.h>

#include "bench.h"

int main(void) {
  static Robot r;
  static SpatialData d;
  static double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
  char err[1024];
  if (codec_load_robot_file("robots/lar-spatial.json", &r, err, sizeof err)) {
    fprintf(stderr, "bench_spatial: %s\n", err);
    return 1;
  }
  double tau[16], F[12] = {800, 400, 0, 0, 0, 0}, res[12], h[12], acc = 0;
  for (int i = 0; i < 16; i++) tau[i] = i < 8 ? 3000 : 600;
  spatial_home(&r, &d);
  d.v[0][0] = 0.1;
  d.w[1][2] = 1e-3;
  d.a[0][1] = 1e-2;
  const int n = 200000;
  double best_r = 1e300, best_m = 1e300;
  for (int rep = 0; rep < 7; rep++) {
    double t0 = now_s();
    for (int k = 0; k < n; k++) {
      d.p[0][0] = 1e-6 * (k & 1023);
      d.q[1][3] = 1e-7 * (k & 511);
      spatial_kinematics(&r, &d);
      spatial_velocity(&r, &d);
      spatial_residual(&r, &d, tau, F, res);
      acc += res[0];
    }
    double t1 = now_s();
    for (int k = 0; k < n; k++) {
      d.p[0][0] = 1e-6 * (k & 1023);
      spatial_kinematics(&r, &d);
      spatial_velocity(&r, &d);
      spatial_mass_bias(&r, &d, M, h);
      spatial_wrench_matrix(&r, &d, W);
      acc += M[0] + h[0] + W[0];
    }
    double t2 = now_s();
    if (t1 - t0 < best_r) best_r = t1 - t0;
    if (t2 - t1 < best_m) best_m = t2 - t1;
  }
  printf("bench_spatial: LAR residual, 2 bodies, 16 cables: %.1f ns/eval (target <= 2000)\n", best_r / n * 1e9);
  printf("bench_spatial: kinematics + velocity + M, h and W: %.1f ns/eval\n", best_m / n * 1e9);
  return acc == 42.0;   /* keep the work observable */
}
