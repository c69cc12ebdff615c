/* Winches (winch.h): a first-order lag with a rate limit and a power limit. */
#include "sim/winch.h"

#include <math.h>
#include <string.h>

int winch_list(const Robot *r, int *cables) {
  int n = 0;
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].winch.bandwidth_hz > 0) cables[n++] = i;
  return n;
}

static double clamp(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

double winch_step(const RobotWinch *w, double tau_c, double tau_s, double Ld, double *rate, int *limited) {
  double v = fabs(Ld), cap = v > 0 && isfinite(w->power_max) ? w->power_max / v : INFINITY;
  /* a winch pulls and never pushes: the target and the delivered tension are within [0, cap] */
  double target = clamp(tau_c, 0, cap), want = 2 * M_PI * w->bandwidth_hz * (target - tau_s);
  double out = clamp(tau_s, 0, cap);
  *rate = clamp(want, -w->rate_max, w->rate_max);
  *limited = target != tau_c || *rate != want || out != tau_s;
  return out;
}

int winch_deliver(const Robot *r, int nw, const int *wcab, const double *tau_cmd, const double *x, const double *Ld,
                  double *tau_app, double *rates) {
  int any = 0;
  memcpy(tau_app, tau_cmd, sizeof(double) * (size_t)r->n_cables);
  for (int k = 0; k < nw; k++) {
    int i = wcab[k], lim;
    tau_app[i] = winch_step(&r->cable[i].winch, tau_cmd[i], x[k], Ld[i], &rates[k], &lim);
    any |= lim;
  }
  return any;
}
