/* The fixed-step explicit integrators of the spatial closed loop (spatial_sim_impl.h, docs/sim.md
 * "Fixed-step explicit integration"): the explicit midpoint rule (rk2, MoorDyn's) or the classical
 * Runge-Kutta method (rk4) on y' = f(t, y), f the residual solved for the rates
 * (ssim_consistent_yp), on the grid t_k = t0 + k dt from the last restart t0. A step is shortened
 * only to land on a breakpoint, where the grid starts again; an output between two grid points
 * is the cubic Hermite interpolant of (y, y') at both, so the trajectory never depends on where
 * the caller samples nor on a tick's deadline (checked between whole steps only). */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "model/lumped.h"

#define RK_SAFETY 0.9   /* the automatic step: this times the smallest stability bound */
#define TEXT_OF(x) TEXT_OF_(x)
#define TEXT_OF_(x) #x
#define RK_DT_MIN 1e-7  /* s, the smallest automatic step (1e7 steps a second: an explicit method is no use) */

static double wall_now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static const char *method_name(int order) { return order == 4 ? "rk4" : "rk2"; }

/* the largest stable step of each lumped line's stiffest segment mode (its node mass rho l0,
 * stiffness EA / l0 and damping BA / l0: lambda^2 + 2 zeta w lambda + w^2 = 0, w = 2 c / l0,
 * lumped_step_bound_rk) at the unstretched lengths of the last rates, and of each winch's lag
 * (lambda = -2 pi f): the smallest into rk->bound, its cable into rk->bound_cable (-1: none) */
static void stability_bound(SpatialSim *s, SsimRk *rk) {
  const Robot *r = &s->def.robot;
  rk->bound = INFINITY;
  rk->bound_cable = -1;
  rk->bound_winch = 0;
  rk->bound_loop = 0;
  for (int c = 0; c < s->lump.n; c++) {
    double h = lumped_step_bound_rk(&s->lump.line[c], s->lump.l0[c], rk->order, NULL);
    if (h < rk->bound) {
      rk->bound = h;
      rk->bound_cable = s->lump.cab[c];
    }
  }
  for (int k = 0; k < s->nw && s->lump.n; k++) {
    double h = lumped_rk_step(2.0 * M_PI * r->cable[s->wcab[k]].winch.bandwidth_hz, 1.0, rk->order);
    if (h < rk->bound) {
      rk->bound = h;
      rk->bound_cable = s->wcab[k];
      rk->bound_winch = 1;
    }
  }
}

/* without lumped cables, the closed loop's bound with the def as it is (`when`: at the start, or
 * with a change) by ssim_rk_loop_bound: an automatic step (dt 0) is RK_SAFETY x the bound and at
 * most the output interval (the bound is stability, not accuracy: a quarter second on the LAR,
 * 0.1 m off IDA's track), refused when no step of the method is stable, when the bound allows
 * more than SIM_DT_MAX, or when its step is below RK_DT_MIN; a given step above the bound is
 * refused; into rk->dt, -1 with a message naming solver.dt */
static int loop_step(SpatialSim *s, SsimRk *rk, const char *when, char *err, size_t errlen) {
  const SpatialDef *def = &s->def;
  const char *m = method_name(rk->order);
  double lam[2];
  if (def->dt > 0) {
    double bound;
    char msg[256];
    if (ssim_rk_loop_bound(def, rk->order, &bound, lam, msg, sizeof msg) == 0 && lam[0] <= 0 && bound > 0 &&
        def->dt > bound)
      return snprintf(err, errlen, "solver.dt: %s s is above %s's stability bound %.6g s of the closed loop %s "
                      "(eigenvalue %.6g%+.6gi 1/s); take at most that, or 0 (automatic)", sim_num(def->dt).s, m, bound,
                      when, lam[0], lam[1]), -1;
    rk->dt = def->dt;
    return 0;
  }
  if (ssim_rk_loop_bound(def, rk->order, &rk->bound, lam, err, errlen)) return -1;
  rk->bound_loop = 1;
  if (lam[0] > 0)
    return snprintf(err, errlen, "solver.dt: 0 (automatic): the closed loop %s is unstable (eigenvalue %.6g%+.6gi "
                    "1/s, mmsim run --eigen), so no step of %s is stable; give %s a step (s), or check the gains",
                    when, lam[0], lam[1], m, m), -1;
  if (!(rk->bound > 0))
    return snprintf(err, errlen, "solver.dt: 0 (automatic): %s has no stable step on the closed loop's undamped mode "
                    "(eigenvalue %.6g%+.6gi 1/s: |R| > 1 on the imaginary axis); use rk4, or give %s a step (s)",
                    m, lam[0], lam[1], m), -1;
  if (rk->bound > SIM_DT_MAX)
    return snprintf(err, errlen, "solver.dt: 0 (automatic): the closed loop's stability bound %.6g s is above the largest "
                    "step %g s (a stable step is no accurate one); give %s a step (s)", rk->bound, SIM_DT_MAX, m), -1;
  if (RK_SAFETY * rk->bound < RK_DT_MIN)
    return snprintf(err, errlen, "solver.dt: 0 (automatic): the closed loop's stability bound %.6g s (eigenvalue "
                    "%.6g%+.6gi 1/s) makes a step below %g s: too stiff for %s; use ida, or give %s a step (s)",
                    rk->bound, lam[0], lam[1], RK_DT_MIN, m, m), -1;
  rk->dt = fmin(RK_SAFETY * rk->bound, 1.0 / def->output_rate);
  return 0;
}

int ssim_rk_init(SpatialSim *s, char *err, size_t errlen) {
  SsimRk *rk = &s->rk;
  const SpatialDef *def = &s->def;
  rk->order = def->method == SIM_METHOD_RK4 ? 4 : def->method == SIM_METHOD_RK2 ? 2 : 0;
  if (!rk->order) return 0;
  stability_bound(s, rk);
  if (rk->bound_cable >= 0 && !(rk->bound > 0)) {
    const LumpedLine *ln = &s->lump.line[0];
    for (int c = 0; c < s->lump.n; c++)
      if (s->lump.cab[c] == rk->bound_cable) ln = &s->lump.line[c];
    return snprintf(err, errlen, "solver.method: %s is unstable at every step on the lumped line of cables[%d] "
                                 "(damping_ratio %g): use rk4, or damp the line", method_name(rk->order), rk->bound_cable, ln->zeta), -1;
  }
  if (rk->bound_cable < 0) {
    if (loop_step(s, rk, "at the start", err, errlen)) return -1;
  } else if (def->dt > rk->bound) {
    int c = rk->bound_cable;
    return snprintf(err, errlen, "solver.dt: %s s is above %s's stability bound %.6g s of cables[%d]'s %s (%s); take at "
                    "most that, or 0 (automatic: %g x the bound)", sim_num(def->dt).s, method_name(rk->order), rk->bound,
                    c, rk->bound_winch ? "winch" : "lumped line", def->robot.cable[c].name, RK_SAFETY), -1;
  }
  if (rk->bound_cable >= 0) rk->dt = def->dt > 0 ? def->dt : RK_SAFETY * rk->bound;
  rk->dt0 = rk->dt;
  rk->bound0 = rk->bound;
  rk->loop_t = NAN;
  if (!(rk->work = malloc(sizeof(double) * 8 * (size_t)s->ny))) return snprintf(err, errlen, "out of memory"), -1;
  return 0;
}

int ssim_rk_change(SpatialSim *s, char *err, size_t errlen) {
  SsimRk next = s->rk;
  if (!next.order || next.bound_cable >= 0) return 0;
  if (loop_step(s, &next, "with this change", err, errlen)) return -1;
  s->rk.dt = next.dt;
  s->rk.bound = next.bound;
  s->rk.loop_t = s->t;
  return 0;
}

void ssim_rk_reset(SpatialSim *s) {
  s->rk.dt = s->rk.dt0;
  s->rk.bound = s->rk.bound0;
  s->rk.loop_t = NAN;
}

void ssim_rk_free(SpatialSim *s) {
  free(s->rk.work);
  s->rk.work = NULL;
}

/* the work arrays: the grid points a and b (state and rate), a stage's state and three rates */
#define YA(rk, n) ((rk)->work)
#define FA(rk, n) ((rk)->work + (n))
#define YB(rk, n) ((rk)->work + 2 * (n))
#define FB(rk, n) ((rk)->work + 3 * (n))
#define YS(rk, n) ((rk)->work + 4 * (n))
#define K2(rk, n) ((rk)->work + 5 * (n))
#define K3(rk, n) ((rk)->work + 6 * (n))
#define K4(rk, n) ((rk)->work + 7 * (n))

static int rates(SpatialSim *s, double t, const double *y, double *f) {
  s->base.residual_evals++;
  s->f_evals++;
  return ssim_consistent_yp(s, t, y, f);
}

int ssim_rk_restart(SpatialSim *s) {
  SsimRk *rk = &s->rk;
  int n = s->ny;
  memcpy(YA(rk, n), s->y_good, sizeof(double) * (size_t)n);
  s->base.reinits += rk->started;   /* as IDA counts its restarts: all but the first */
  rk->started = 1;
  rk->t0 = rk->ta = s->t;
  rk->k = 0;
  rk->have_b = 0;
  if (rates(s, s->t, YA(rk, n), FA(rk, n))) {
    snprintf(s->err, sizeof s->err, "no consistent initial accelerations at t = %.9g s (singular mass matrix or resolver)", s->t);
    return -1;
  }
  return 0;
}

/* ys = y + h k */
static void axpy(int n, const double *y, double h, const double *k, double *ys) {
  for (int i = 0; i < n; i++) ys[i] = y[i] + h * k[i];
}

/* each body's quaternion back to norm 1 after a step (IDA's rows pull it back with GAMMA) */
static void renormalize(const SpatialSim *s, double *y) {
  if (s->nyb != NYB3) return;
  for (int j = 0; j < s->nb; j++) {
    double *q = y + s->nyb * j + 3, n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    if (n > 0)
      for (int k = 0; k < 4; k++) q[k] /= n;
  }
}

/* the lumped line whose last forces (slump_node_rates, in the rates that failed) are not finite,
 * or -1 */
static int bad_line(const SpatialSim *s) {
  for (int c = 0; c < s->lump.n; c++) {
    int ok = isfinite(s->lump.l0[c]);
    for (int a = 0; a < 3; a++) ok = ok && isfinite(s->lump.FA[c][a]) && isfinite(s->lump.FB[c][a]);
    if (!ok) return c;
  }
  return -1;
}

/* the failed run's message: where the state went bad (a body, a winch, a lumped line) or why
 * the rates could not be found; -1 */
static int fail(SpatialSim *s, double t, const double *y) {
  const Robot *r = &s->def.robot;
  int bad = -1;
  for (int i = 0; i < s->ny && bad < 0; i++)
    if (!isfinite(y[i])) bad = i;
  char what[384] = "";
  int c = 0;
  if (bad >= s->ylump) {
    while (c + 1 < s->lump.n && bad >= s->lump.off[c + 1]) c++;
    snprintf(what, sizeof what, "the nodes of cables[%d]'s lumped line (%s) are not finite", s->lump.cab[c],
             r->cable[s->lump.cab[c]].name);
  } else if (bad >= s->nyb * s->nb) {
    snprintf(what, sizeof what, "the winch state of cables[%d] is not finite", s->wcab[bad - s->nyb * s->nb]);
  } else if (bad >= 0) {
    snprintf(what, sizeof what, "the state of body %s is not finite", r->body[bad / s->nyb].name);
  } else if ((c = bad_line(s)) >= 0) {
    snprintf(what, sizeof what, "the forces of cables[%d]'s lumped line (%s) are not finite", s->lump.cab[c],
             r->cable[s->lump.cab[c]].name);
  } else {
    snprintf(what, sizeof what, "no rates at the state (%.300s)",
             s->ws_msg[0] ? s->ws_msg : "a cable of zero length, a singular mass matrix or a resolver failure");
  }
  /* a state that blew up: the fixed step was unstable at this motion (its bound was found at the start) */
  char hint[200] = "";
  if (strncmp(what, "no rates", 8) != 0)
    snprintf(hint, sizeof hint, "; %s has no margin once the motion grows violent: %s solver.dt, or solver.method \"ida\"",
             s->def.dt > 0 ? "a fixed step" : "the automatic step (" TEXT_OF(RK_SAFETY) " x the stability bound at the start)",
             s->def.dt > 0 ? "a smaller" : "give a smaller");
  s->failed = s->frame.failed = 1;
  snprintf(s->err, sizeof s->err, "%s failed at t = %.9g s (dt %.6g s): %s; last good state at t = %.9g s%s",
           method_name(s->rk.order), t, s->rk.dt, what, s->rk.ta, hint);
  return -1;
}

/* one step from a (ta) to b (tb): Hairer, Norsett & Wanner I, II.1, the midpoint rule (1.6) and
 * the classical method (1.9); then the rate at b */
static int step(SpatialSim *s, double tb) {
  SsimRk *rk = &s->rk;
  int n = s->ny;
  double ta = rk->ta, h = tb - ta;
  double *ya = YA(rk, n), *fa = FA(rk, n), *yb = YB(rk, n), *ys = YS(rk, n);
  double *k2 = K2(rk, n), *k3 = K3(rk, n), *k4 = K4(rk, n);
  axpy(n, ya, 0.5 * h, fa, ys);
  if (rates(s, ta + 0.5 * h, ys, k2)) return fail(s, ta + 0.5 * h, ys);
  if (rk->order == 2) {
    axpy(n, ya, h, k2, yb);
  } else {
    axpy(n, ya, 0.5 * h, k2, ys);
    if (rates(s, ta + 0.5 * h, ys, k3)) return fail(s, ta + 0.5 * h, ys);
    axpy(n, ya, h, k3, ys);
    if (rates(s, tb, ys, k4)) return fail(s, tb, ys);
    for (int i = 0; i < n; i++) yb[i] = ya[i] + h / 6.0 * (fa[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
  }
  renormalize(s, yb);
  for (int i = 0; i < n; i++)
    if (!isfinite(yb[i])) return fail(s, tb, yb);
  if (rates(s, tb, yb, FB(rk, n))) return fail(s, tb, yb);
  rk->tb = tb;
  rk->have_b = 1;
  rk->h_last = h;
  s->base.steps++;
  return 0;
}

/* y_good at t in [ta, tb]: the cubic Hermite interpolant of (y, y') at a and b */
static void interpolate(SpatialSim *s, double t) {
  SsimRk *rk = &s->rk;
  int n = s->ny;
  double h = rk->tb - rk->ta, u = (t - rk->ta) / h, u2 = u * u, u3 = u2 * u;
  double h00 = 2 * u3 - 3 * u2 + 1, h10 = (u3 - 2 * u2 + u) * h, h01 = 3 * u2 - 2 * u3, h11 = (u3 - u2) * h;
  const double *ya = YA(rk, n), *fa = FA(rk, n), *yb = YB(rk, n), *fb = FB(rk, n);
  for (int i = 0; i < n; i++) s->y_good[i] = h00 * ya[i] + h10 * fa[i] + h01 * yb[i] + h11 * fb[i];
}

int ssim_rk_state(const SpatialSim *s, double *y, double *yp) {
  const SsimRk *rk = &s->rk;
  int n = s->ny;
  if (y) memcpy(y, s->y_good, sizeof(double) * (size_t)n);
  if (!yp) return n;
  if (!rk->have_b || s->t == rk->ta) {   /* on the grid point a: its rate */
    memcpy(yp, FA(rk, n), sizeof(double) * (size_t)n);
    return n;
  }
  /* between a and b: the derivative of interpolate's cubic */
  double h = rk->tb - rk->ta, u = (s->t - rk->ta) / h, u2 = u * u;
  double d00 = (6 * u2 - 6 * u) / h, d10 = 3 * u2 - 4 * u + 1, d01 = (6 * u - 6 * u2) / h, d11 = 3 * u2 - 2 * u;
  const double *ya = YA(rk, n), *fa = FA(rk, n), *yb = YB(rk, n), *fb = FB(rk, n);
  for (int i = 0; i < n; i++) yp[i] = d00 * ya[i] + d10 * fa[i] + d01 * yb[i] + d11 * fb[i];
  return n;
}

int ssim_rk_advance(SpatialSim *s, double t_target, double deadline, double (*next_break)(const SpatialSim *, double)) {
  SsimRk *rk = &s->rk;
  int n = s->ny;
  while (s->t < t_target) {
    double brk = next_break(s, rk->ta);
    if (!rk->have_b) {
      /* the grid's next point, or the breakpoint when that is beyond it or less than a millionth
       * of a step after it (no sliver of a step) */
      double tb = rk->t0 + (double)(rk->k + 1) * rk->dt;
      if (tb >= brk - 1e-6 * rk->dt) tb = brk;
      if (step(s, tb)) return -1;
    }
    if (rk->tb > t_target) {   /* an output between grid points */
      interpolate(s, t_target);
      s->t = t_target;
      return 0;
    }
    /* b becomes the grid point a */
    memcpy(YA(rk, n), YB(rk, n), sizeof(double) * (size_t)n);
    memcpy(FA(rk, n), FB(rk, n), sizeof(double) * (size_t)n);
    rk->ta = rk->tb;
    rk->k++;
    rk->have_b = 0;
    memcpy(s->y_good, YA(rk, n), sizeof(double) * (size_t)n);
    s->t = rk->ta;
    if (rk->ta == brk) {   /* a breakpoint: the grid starts again here, with the rates after it */
      if (ssim_rk_restart(s)) return s->failed = s->frame.failed = 1, -1;
    }
    if (s->t < t_target && deadline < INFINITY && wall_now() > deadline) return 1;
  }
  return 0;
}

void ssim_step_info(const SpatialSim *s, SsimStepInfo *out) {
  out->method = s->def.method;
  out->dt = s->rk.order ? s->rk.dt : 0.0;
  out->bound = s->rk.order && (s->rk.bound_cable >= 0 || s->rk.bound_loop) ? s->rk.bound : 0.0;
  out->bound_cable = s->rk.order ? s->rk.bound_cable : -1;
  out->bound_winch = s->rk.order ? s->rk.bound_winch : 0;
  out->bound_loop = s->rk.order ? s->rk.bound_loop : 0;
  out->loop_t = s->rk.order ? s->rk.loop_t : NAN;
}
