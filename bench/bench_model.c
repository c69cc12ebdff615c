/* make bench: ns per residual evaluation (IK + Jacobians + accelerations + limb forces, all 8
 * cables, eq 89) and per mass-matrix/bias assembly, at varying states. */
#include "model/model.h"

#include <stdio.h>

#include "bench.h"

int main(void) {
  Model m;
  ModelParams p = model_default_params();
  model_init(&m, &p);
  ModelData d = {0};
  double tau[8] = {1000, 1200, 900, 1100, 20, 25, 30, 22}, FD[3] = {800, 400, 0}, r[6], acc = 0;
  double Mass[36], bias[6];
  const int n = 2000000;
  for (int rep = 0; rep < 2; rep++) {
    double t0 = now_s();
    for (int k = 0; k < n; k++) {
      d.q[0] = 1e-6 * (k & 1023);
      d.q[2] = 1e-7 * (k & 511);
      d.qd[1] = 1e-3;
      d.qdd[0] = 1e-3;
      model_residual(&m, &d, tau, FD, NULL, r);
      acc += r[0];
    }
    double t1 = now_s();
    for (int k = 0; k < n; k++) {
      d.q[0] = 1e-6 * (k & 1023);
      d.q[2] = 1e-7 * (k & 511);
      model_kinematics(&m, &d);
      model_velocity(&m, &d);
      model_mass_bias(&m, &d, Mass, bias);
      acc += Mass[0] + bias[0];
    }
    double t2 = now_s();
    if (rep == 1) {
      printf("bench_model: residual eq (89), all 8 cables: %.1f ns/eval (target <= 500)\n", (t1 - t0) / n * 1e9);
      printf("bench_model: kinematics + velocity + mass matrix & bias: %.1f ns/eval\n", (t2 - t1) / n * 1e9);
    }
  }
  return acc == 42.0;   /* keep the work observable */
}
