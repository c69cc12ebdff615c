/* An integrator failure of the spatial closed loop (spatial_sim_impl.h): the run is marked failed
 * and its message names where IDA stopped, the last good state, the largest row of the residual
 * (a body's axis, a winch or a lumped line's node) and a catenary that did not solve. */
#include "sim/spatial_sim_impl.h"

#include <ida/ida.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* where it failed: the last good state (positions) and the largest row of the residual at IDA's
 * last state, as body and axis */
static void diagnose(SpatialSim *s, double t, char *out, size_t n) {
  static const char *const axis3[NYB3] = {"x'", "y'", "z'", "qw'", "qx'", "qy'", "qz'", "fx", "fy", "fz", "mx", "my", "mz"};
  static const char *const axis2[NYB2] = {"x'", "y'", "phi'", "fx", "fy", "mz"};
  const Robot *r = &s->def.robot;
  size_t len = (size_t)snprintf(out, n, "; last good state at t = %.9g s:", s->t);
  for (int j = 0; j < s->nb && len < n; j++) {
    const double *yj = s->y_good + s->nyb * j;
    len += (size_t)snprintf(out + len, n - len, " %s p = [%.6g, %.6g, %.6g]", r->body[j].name, yj[0], yj[1],
                            s->nyb == NYB3 ? yj[2] : 0.0);
  }
  N_Vector rr = N_VClone(s->yy);
  if (!rr || len >= n) {
    if (rr) N_VDestroy(rr);
    return;
  }
  long evals = s->f_evals;          /* a look, not a step: the counters stay IDA's */
  int rc = ssim_eval(s, t, N_VGetArrayPointer(s->yy), N_VGetArrayPointer(s->yp), N_VGetArrayPointer(rr));
  s->f_evals = evals;
  const double *v = N_VGetArrayPointer(rr);
  int worst = -1;
  for (int i = 0; i < s->ny && rc >= 0; i++)
    if (worst < 0 || !(fabs(v[i]) <= fabs(v[worst]))) worst = i;
  if (worst >= s->ylump && rc == 0)
    snprintf(out + len, n - len, "; largest residual row: a lumped line's");
  else if (worst >= s->nyb * s->nb && rc == 0)
    snprintf(out + len, n - len, "; largest residual row: the winch of cables[%d] (%.3g)", s->wcab[worst - s->nyb * s->nb],
             v[worst]);
  else if (worst >= 0 && rc == 0)
    snprintf(out + len, n - len, "; largest residual row: %s %s (%.3g)", r->body[worst / s->nyb].name,
             (s->nyb == NYB3 ? axis3 : axis2)[worst % s->nyb], v[worst]);
  else if (rc != 0)
    snprintf(out + len, n - len, "; the residual cannot be evaluated at IDA's last state (a cable of zero length, "
                                 "a pose the controller refuses or a value that is not finite)");
  int wl = -1;   /* the lumped lines' largest row, named even when a body's is larger */
  for (int i = s->ylump; i < s->ny && rc == 0; i++)
    if (wl < 0 || !(fabs(v[i]) <= fabs(v[wl]))) wl = i;
  len = strlen(out);
  if (wl >= 0 && len < n) {
    int c = 0;
    while (c + 1 < s->lump.n && wl >= s->lump.off[c + 1]) c++;
    snprintf(out + len, n - len, "; largest lumped-line row: node %d of cables[%d] (%.3g)", 1 + (wl - s->lump.off[c]) / 6,
             s->lump.cab[c], v[wl]);
  }
  N_VDestroy(rr);
}

int ssim_fail_at(SpatialSim *s, double t, int flag) {
  char where[600], *name = flag < 0 ? IDAGetReturnFlagName(flag) : NULL;
  s->failed = 1;
  s->frame.failed = 1;
  diagnose(s, t, where, sizeof where);
  snprintf(s->err, sizeof s->err, "IDA failed at t = %.9g s%s%.40s: %.200s%s%.200s%.500s", t, name ? " with " : "",
           name ? name : "", s->ida_msg[0] ? s->ida_msg : "solver error", s->ws_msg[0] ? "; " : "", s->ws_msg, where);
  free(name);
  if (s->cat_fail) {
    size_t n = strlen(s->err);
    snprintf(s->err + n, sizeof s->err - n, " (the catenary of cables[%d] did not solve)", s->cat_fail - 1);
  }
  return -1;
}
