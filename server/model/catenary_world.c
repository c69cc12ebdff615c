/* The catenary's plane and its end forces in the world (catenary.h): the vertical plane of the
 * chord under the load direction g, and F_A, F_B from (H, V_A, V_B) in it. */
#include "model/catenary.h"

#include <math.h>

void catenary_frame(const double A[3], const double B[3], const double g[3], double ex[3], double ez[3],
                    double *x, double *z) {
  double gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]), d[3], h[3];
  for (int k = 0; k < 3; k++) {
    ez[k] = gn > 0.0 ? -g[k] / gn : (k == 2);
    d[k] = B[k] - A[k];
  }
  *z = d[0] * ez[0] + d[1] * ez[1] + d[2] * ez[2];
  for (int k = 0; k < 3; k++) h[k] = d[k] - *z * ez[k];
  double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
  double chord = sqrt(hn * hn + *z * *z);
  if (hn > 1e-12 * chord) {
    for (int k = 0; k < 3; k++) ex[k] = h[k] / hn;
    *x = hn;
    return;
  }
  /* vertical chord: any horizontal unit vector (the axis least along e_z, made normal to it) */
  int j = fabs(ez[0]) <= fabs(ez[1]) ? (fabs(ez[0]) <= fabs(ez[2]) ? 0 : 2) : (fabs(ez[1]) <= fabs(ez[2]) ? 1 : 2);
  double e[3] = {0, 0, 0}, n;
  e[j] = 1.0;
  for (int k = 0; k < 3; k++) ex[k] = e[k] - ez[j] * ez[k];
  n = sqrt(ex[0] * ex[0] + ex[1] * ex[1] + ex[2] * ex[2]);
  for (int k = 0; k < 3; k++) ex[k] /= n;
  *x = 0.0;
}

void catenary_forces(const CatenarySol *c, const double ex[3], const double ez[3], double F_A[3],
                     double F_B[3]) {
  for (int k = 0; k < 3; k++) {
    F_A[k] = c->H * ex[k] + c->V_A * ez[k];
    F_B[k] = -(c->H * ex[k] + c->V_B * ez[k]);
  }
}
