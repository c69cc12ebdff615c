/* The wind field and its drag on bodies (wind.h). */
#include "sim/wind.h"

#include <math.h>
#include <stdio.h>

#define TWO_PI 6.28318530717958647692

int wind_check(const Disturbance *d, char *err, size_t errlen) {
  if (d->shear_z_ref == 0.0 && d->shear_alpha == 0.0) return 0;
  if (!(isfinite(d->shear_z_ref) && d->shear_z_ref > 0.0)) {
    snprintf(err, errlen, "disturbance.shear.z_ref: must be finite and > 0");
    return -1;
  }
  if (!isfinite(d->shear_alpha)) {
    snprintf(err, errlen, "disturbance.shear.alpha: must be finite");
    return -1;
  }
  return 0;
}

int wind_any(const Disturbance *dist, int n) {
  for (int i = 0; i < n; i++)
    if (dist[i].kind == DIST_WIND) return 1;
  return 0;
}

int wind_uniform(const Disturbance *dist, int n) {
  for (int i = 0; i < n; i++)
    if (dist[i].kind == DIST_WIND && dist[i].shear_z_ref > 0.0) return 0;
  return 1;
}

/* each wind's (mean + sum amp sin(2 pi f (t - start) + phase)) at t */
void wind_at(const Disturbance *dist, int n, double t, WindAt *w) {
  for (int i = 0; i < n && i < SIM_MAX_DIST; i++) {
    const Disturbance *d = &dist[i];
    w->on[i] = d->kind == DIST_WIND && t >= d->start && !(d->duration > 0.0 && t >= d->start + d->duration);
    if (!w->on[i]) continue;
    double s = t - d->start;
    for (int j = 0; j < 3; j++) {
      double v = d->gust.mean[j];
      for (int c = 0; c < d->gust.n[j]; c++)
        v += d->gust.amp[j][c] * sin(TWO_PI * d->gust.f[j][c] * s + d->gust.phase[j][c]);
      w->v[i][j] = v;
    }
  }
}

/* U = sum of the winds' terms, each times (z / z_ref)^alpha under shear */
void wind_at_velocity(const Disturbance *dist, int n, const WindAt *w, const double x[3], double U[3]) {
  U[0] = U[1] = U[2] = 0.0;
  for (int i = 0; i < n && i < SIM_MAX_DIST; i++) {
    if (!w->on[i]) continue;
    const Disturbance *d = &dist[i];
    double k = 1.0;
    if (d->shear_z_ref > 0.0) k = x[2] > 0.0 ? pow(x[2] / d->shear_z_ref, d->shear_alpha) : 0.0;
    for (int j = 0; j < 3; j++) U[j] += k * w->v[i][j];
  }
}

void wind_velocity(const Disturbance *dist, int n, double t, const double x[3], double U[3]) {
  WindAt w;
  wind_at(dist, n, t, &w);
  wind_at_velocity(dist, n, &w, x, U);
}

/* quadratic drag 1/2 rho cd A |u| u, u = U(p) - v (issue 22; MoorDyn's node drag law, Line.cpp) */
void wind_body_drag(const Robot *r, const Disturbance *dist, int n, const WindAt *w, const SpatialData *d,
                    double *F_ext) {
  for (int j = 0; j < r->n_bodies; j++) {
    const RobotBody *b = &r->body[j];
    double c = 0.5 * r->air_density * b->drag_cd * b->drag_area, U[3], u[3];
    if (!(c > 0.0)) continue;
    wind_at_velocity(dist, n, w, d->p[j], U);
    for (int k = 0; k < 3; k++) u[k] = U[k] - d->v[j][k];
    double un = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (int k = 0; k < 3; k++) F_ext[6 * j + k] += c * un * u[k];
  }
}

/* q = w(-e_g) + 1/2 rho_air d C_dn |u_n| u_n (issue 22; MoorDyn's normal drag, Line.cpp) */
void wind_cable_load(const Robot *r, const Disturbance *dist, int n, const WindAt *w, const SpatialData *d, int i,
                     double q[3]) {
  const RobotCable *c = &r->cable[i];
  double mid[3], s[3], U[3], L = 0.0, us = 0.0;
  for (int k = 0; k < 3; k++) {
    q[k] = c->rho * r->gravity[k];
    mid[k] = 0.5 * (d->A[i][k] + d->B[i][k]);
    s[k] = d->B[i][k] - d->A[i][k];
    L += s[k] * s[k];
  }
  double k_n = 0.5 * r->air_density * c->diameter * c->cd[0];
  if (!(k_n > 0.0) || !(L > 0.0)) return;
  L = sqrt(L);
  wind_at_velocity(dist, n, w, mid, U);
  for (int k = 0; k < 3; k++) us += U[k] * s[k] / L;
  double un[3], nn = 0.0;
  for (int k = 0; k < 3; k++) {
    un[k] = U[k] - us * s[k] / L;
    nn += un[k] * un[k];
  }
  nn = sqrt(nn);
  for (int k = 0; k < 3; k++) q[k] += k_n * nn * un[k];
}
