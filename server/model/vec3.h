/* 3-vectors and 3x3 row-major matrices for the model's kernels (inline: the hot loops of
 * spatial_kin.c and spatial_dyn.c keep them in registers). */
#ifndef MMSIM_MODEL_VEC3_H
#define MMSIM_MODEL_VEC3_H

static inline void cross3(const double u[3], const double w[3], double out[3]) {
  double x = u[1] * w[2] - u[2] * w[1], y = u[2] * w[0] - u[0] * w[2], z = u[0] * w[1] - u[1] * w[0];
  out[0] = x; out[1] = y; out[2] = z;
}
static inline double dot3(const double u[3], const double w[3]) { return u[0] * w[0] + u[1] * w[1] + u[2] * w[2]; }
static inline void mat_vec3(const double M[9], const double x[3], double out[3]) {
  for (int i = 0; i < 3; i++) out[i] = M[3 * i] * x[0] + M[3 * i + 1] * x[1] + M[3 * i + 2] * x[2];
}

#endif
