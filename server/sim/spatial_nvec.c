/* The serial vector operations IDA spends its own time in (spatial_sim_impl.h, ssim_new_vector),
 * built with this project's flags: Debian's libsundials_nvecserial is compiled without
 * optimization, and IDA's linear sums, scalings and weighted norms on the closed loop's states
 * took a sixth of a LAR run (callgrind, issue 20). Each gives what N_VLinearSum_Serial,
 * N_VScale_Serial and N_VWrmsNorm_Serial give, bit for bit: their special cases (y += a x, a = +-1,
 * a = b, a = -b, copies and negations) round as the general formulas below do. */
#include "sim/spatial_sim_impl.h"

#include <math.h>

/* z = a x + b y; c (x + y) when a = b = c and c (x - y) when a = -b = c, as SUNDIALS' VScaleSum
 * and VScaleDiff */
static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const realtype *xd = NV_DATA_S(x), *yd = NV_DATA_S(y);
  realtype *zd = NV_DATA_S(z);
  if (a == b)
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]);
  else if (a == -b)
    for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]);
  else
    for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
}

static void scale(realtype c, N_Vector x, N_Vector z) {
  sunindextype n = NV_LENGTH_S(x);
  const realtype *xd = NV_DATA_S(x);
  realtype *zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c * xd[i];
}

static realtype wsqr_sum(N_Vector x, N_Vector w) {
  sunindextype n = NV_LENGTH_S(x);
  const realtype *xd = NV_DATA_S(x), *wd = NV_DATA_S(w);
  realtype sum = 0;
  for (sunindextype i = 0; i < n; i++) {
    realtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

static realtype wrms_norm(N_Vector x, N_Vector w) {
  realtype v = wsqr_sum(x, w) / (realtype)NV_LENGTH_S(x);
  return v <= 0 ? 0 : sqrt(v);
}

N_Vector ssim_new_vector(sunindextype n, SUNContext ctx) {
  N_Vector v = N_VNew_Serial(n, ctx);
  if (!v) return NULL;
  v->ops->nvlinearsum = linear_sum;
  v->ops->nvscale = scale;
  v->ops->nvwsqrsumlocal = wsqr_sum;
  v->ops->nvwrmsnorm = wrms_norm;
  return v;
}
