/* IDA's Jacobian for robots with catenary cables (issue 21; spatial_sim.h, ssim_jacobian).
 * J = dF/dy + cj dF/dy' by difference quotients of the residual with the increments of IDA's own
 * dense DQ Jacobian (idaLsDenseDQJac: inc = max(sqrt(u) max(|y_j|, |h y'_j|), 1/ewt_j), signed
 * as h y'_j, y'_j moved by cj inc), so the controller, the rigid cables and the mass matrix enter
 * as before; but each catenary enters through its end forces linearised about the state
 * (model/spatial_cat.h: K_B = dF_B/dB from Irvine's 2x2 flexibility and the lateral H/x, at the
 * winch's fixed tension, dF/dT_A at a fixed chord, and the same at A on a body anchor) instead
 * of a Newton solve per column. Rigid robots keep IDA's own DQ Jacobian (no IDASetJacFn). */
#include "sim/spatial_sim_impl.h"

#include <float.h>
#include <math.h>
#include <string.h>

int ssim_jacobian(SpatialSim *s, double t, const double *y, const double *yp, double cj, double h,
                  const double *ewt, double *J) {
  double yl[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES], ypl[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES];
  double r0[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES], rj[NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES];
  int n = s->ny, rc = ssim_eval(s, t, y, yp, r0);   /* solves the catenaries at the state itself */
  if (rc) return rc;
  memcpy(yl, y, sizeof(double) * (size_t)n);
  memcpy(ypl, yp, sizeof(double) * (size_t)n);
  if (s->cat.n_cat) {
    splant_linearize(&s->cat, &s->def.robot, &s->d, s->tau_app);
    s->cat.lin = 1;
  }
  double srur = sqrt(DBL_EPSILON);
  for (int j = 0; j < n && rc == 0; j++) {
    double inc = fmax(srur * fmax(fabs(y[j]), fabs(h * yp[j])), 1.0 / ewt[j]);
    if (h * yp[j] < 0.0) inc = -inc;
    inc = (y[j] + inc) - y[j];
    yl[j] = y[j] + inc;
    ypl[j] = yp[j] + cj * inc;
    rc = ssim_eval(s, t, yl, ypl, rj);
    yl[j] = y[j];
    ypl[j] = yp[j];
    for (int i = 0; i < n && rc == 0; i++) J[(size_t)j * (size_t)n + (size_t)i] = (rj[i] - r0[i]) / inc;
  }
  s->cat.lin = 0;
  return rc;
}

static int jac_fn(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix Jac, void *user,
                  N_Vector t1, N_Vector t2, N_Vector t3) {
  (void)rr;
  (void)t2;
  (void)t3;
  SpatialSim *s = user;
  realtype h = 0.0;
  if (IDAGetCurrentStep(s->ida, &h) != IDA_SUCCESS || IDAGetErrWeights(s->ida, t1) != IDA_SUCCESS) return -1;
  return ssim_jacobian(s, t, N_VGetArrayPointer(yy), N_VGetArrayPointer(yp), cj, h, N_VGetArrayPointer(t1),
                       SUNDenseMatrix_Data(Jac));
}

int ssim_state(const SpatialSim *s, double *y, double *yp) {
  if (y) memcpy(y, N_VGetArrayPointer(s->yy), sizeof(double) * (size_t)s->ny);
  if (yp) memcpy(yp, N_VGetArrayPointer(s->yp), sizeof(double) * (size_t)s->ny);
  return s->ny;
}

int ssim_residual(SpatialSim *s, double t, const double *y, const double *yp, double *res) {
  return ssim_eval(s, t, y, yp, res);
}

int ssim_use_jacobian(SpatialSim *s, int structured) {
  if (!s->cat.n_cat || s->lump.n) return 0;   /* lumped cables: their sparse Jacobian (spatial_sim_lumped.c) */
  return IDASetJacFn(s->ida, structured ? jac_fn : NULL) == IDA_SUCCESS ? 0 : -1;
}
