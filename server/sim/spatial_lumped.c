/* Lumped-mass cables in the spatial closed loop (spatial_lumped.h). */
#include "sim/spatial_lumped.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/catenary.h"
#include "sim/wind.h"

int slump_init(SpatialLumped *s, const Robot *r, int y0, char *err, size_t errlen) {
  memset(s, 0, sizeof *s);
  s->plant = *r;
  int nodes = 0;
  for (int i = 0; i < r->n_cables; i++) {
    if (r->cable[i].model != ROBOT_CABLE_RIGID) s->plant.cable[i].rho = 0.0;
    if (r->cable[i].model != ROBOT_CABLE_LUMPED) continue;
    int c = s->n++;
    s->cab[c] = i;
    s->off[c] = y0 + s->nstate;
    lumped_line(r, i, &s->line[c]);
    nodes += s->line[c].n - 1;
    s->nstate += 6 * (s->line[c].n - 1);
    if (nodes > SLUMP_MAX_NODES) {
      snprintf(err, errlen, "cables[%d].segments: the lumped cables have more than %d interior nodes in all", i, SLUMP_MAX_NODES);
      return -1;
    }
  }
  return 0;
}

/* line c's nodes and velocities: the ends from d, the interior from y */
static void gather(const SpatialLumped *s, const SpatialData *d, int c, const double *y, double (*r)[3], double (*v)[3]) {
  int i = s->cab[c], n = s->line[c].n;
  memcpy(r[0], d->A[i], sizeof r[0]);
  memcpy(r[n], d->B[i], sizeof r[n]);
  if (v) {
    memcpy(v[0], d->vA[i], sizeof v[0]);
    memcpy(v[n], d->vB[i], sizeof v[n]);
  }
  for (int k = 1; k < n; k++) {
    const double *yk = y + s->off[c] + 6 * (k - 1);
    memcpy(r[k], yk, sizeof r[k]);
    if (v) memcpy(v[k], yk + 3, sizeof v[k]);
  }
}

/* the wind w (wind_at, NULL: none) at the nodes r[0..n], or NULL when none blows (evaluated once
 * when it is uniform: its sines were 64 % of a lumped run in the design wind, and w carries them
 * computed once per time) */
static const double (*winds(const Disturbance *dist, int n_dist, const WindAt *w, int n, const double (*r)[3],
                            double (*U)[3]))[3] {
  if (!w || !wind_any(dist, n_dist)) return NULL;
  int uniform = wind_uniform(dist, n_dist);
  for (int k = 0; k <= n; k++)
    if (uniform && k > 0) memcpy(U[k], U[0], sizeof U[k]);
    else wind_at_velocity(dist, n_dist, w, r[k], U[k]);
  return (const double (*)[3])U;
}

/* the winch tension line c holds (at least its floor while starting) */
static double line_tau(const SpatialLumped *s, int c, const double *tau) {
  double t = tau[s->cab[c]];
  return s->starting && s->floor[c] > t ? s->floor[c] : t;
}

/* line c's forces at (y, ydot): the node rows when res is not NULL (with s->ends_only those of
 * nodes 1 and N - 1 alone) */
static int line_rows(SpatialLumped *s, const SpatialData *d, int c, const double *tau, const Disturbance *dist,
                     int n_dist, const WindAt *w, const double *y, const double *ydot, double *res, double (*f)[3]) {
  const LumpedLine *ln = &s->line[c];
  int n = ln->n, ends = s->ends_only && res && n > 3;
  double r[LUMPED_MAX_SEG + 1][3], v[LUMPED_MAX_SEG + 1][3], U[LUMPED_MAX_SEG + 1][3], T[LUMPED_MAX_SEG];
  gather(s, d, c, y, r, v);
  const double (*u)[3] = winds(dist, n_dist, w, n, (const double (*)[3])r, U);
  double l0, l0d;
  lumped_winch(ln, r[0], r[1], v[0], v[1], line_tau(s, c, tau), &l0, &l0d);
  if (ends) {
    lumped_forces_range(ln, (const double (*)[3])r, (const double (*)[3])v, u, l0, l0d, 0, 1, f, T);
    lumped_forces_range(ln, (const double (*)[3])r, (const double (*)[3])v, u, l0, l0d, n - 1, n, f, T);
  } else {
    lumped_forces_l0(ln, (const double (*)[3])r, (const double (*)[3])v, u, l0, l0d, f, T);
  }
  s->l0[c] = l0;
  memcpy(s->FA[c], f[0], sizeof s->FA[c]);
  memcpy(s->FB[c], f[n], sizeof s->FB[c]);
  s->TA[c] = T[0];
  s->TB[c] = T[n - 1];
  if (!(isfinite(l0) && l0 > 0)) return 1;
  for (int a = 0; a < 3; a++)
    if (!isfinite(f[0][a]) || !isfinite(f[n][a])) return 1;
  if (!res) return 0;
  for (int k = 1; k < n; k++) {
    if (ends && k == 2) k = n - 1;
    int o = s->off[c] + 6 * (k - 1);
    double m = lumped_node_mass(ln, l0, k);
    for (int a = 0; a < 3; a++) {
      res[o + a] = ydot[o + a] - y[o + 3 + a];
      res[o + 3 + a] = m * ydot[o + 3 + a] - f[k][a];
      if (!isfinite(res[o + 3 + a])) return 1;
    }
  }
  return 0;
}

int slump_rows(SpatialLumped *s, const SpatialData *d, const double *tau, const Disturbance *dist, int n_dist,
               const WindAt *w, const double *y, const double *ydot, double *res) {
  double f[LUMPED_MAX_SEG + 1][3];
  for (int c = 0; c < s->n; c++)
    if (line_rows(s, d, c, tau, dist, n_dist, w, y, ydot, res, f)) return 1;
  return 0;
}

void slump_ends(SpatialLumped *s, const SpatialData *d, const double *tau, const Disturbance *dist, int n_dist,
                const WindAt *w, const double *y) {
  for (int c = 0; c < s->n; c++) {
    int n = s->line[c].n;
    double r[LUMPED_MAX_SEG + 1][3], v[LUMPED_MAX_SEG + 1][3], U[2][3], ends[2][3];
    gather(s, d, c, y, r, v);
    memcpy(ends[0], r[0], sizeof ends[0]);
    memcpy(ends[1], r[n], sizeof ends[1]);
    const double (*u)[3] = winds(dist, n_dist, w, 1, (const double (*)[3])ends, U);
    s->l0[c] = lumped_ends(&s->line[c], (const double (*)[3])r, (const double (*)[3])v, u, line_tau(s, c, tau), s->FA[c],
                           s->FB[c], &s->TA[c], &s->TB[c]);
  }
}

/* res -= the wrench about body j's CoM of F at the point p_j + rp */
static void sub_wrench(double *res, int j, const double rp[3], const double F[3]) {
  double *rj = res + 6 * j;
  for (int a = 0; a < 3; a++) rj[a] -= F[a];
  rj[3] -= rp[1] * F[2] - rp[2] * F[1];
  rj[4] -= rp[2] * F[0] - rp[0] * F[2];
  rj[5] -= rp[0] * F[1] - rp[1] * F[0];
}

void slump_wrench(const SpatialLumped *s, const SpatialData *d, int inertia, const Robot *r, double *res) {
  for (int c = 0; c < s->n; c++) {
    int i = s->cab[c], n = s->line[c].n;
    double mA = lumped_node_mass(&s->line[c], s->l0[c], 0), mB = lumped_node_mass(&s->line[c], s->l0[c], n);
    double FA[3], FB[3];
    for (int a = 0; a < 3; a++) {
      FA[a] = s->FA[c][a] - (inertia ? mA * d->aA[i][a] : 0.0);
      FB[a] = s->FB[c][a] - (inertia ? mB * d->aB[i][a] : 0.0);
    }
    sub_wrench(res, r->cable[i].body, d->rB[i], FB);
    if (r->cable[i].anchor != ROBOT_GROUND) sub_wrench(res, r->cable[i].anchor, d->rA[i], FA);
  }
}

/* a point mass m at rp of body j: M += m [I, -[rp]x; [rp]x, -[rp]x [rp]x], h += m [c; rp x c],
 * c = w x (w x rp) (eq. of a point's acceleration a + alpha x rp + w x (w x rp)) */
static void point_mass(int n, int j, double m, const double rp[3], const double w[3], double *M, double *h) {
  double X[9] = {0, -rp[2], rp[1], rp[2], 0, -rp[0], -rp[1], rp[0], 0}, XX[9];
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) XX[3 * a + b] = X[3 * a] * X[b] + X[3 * a + 1] * X[3 + b] + X[3 * a + 2] * X[6 + b];
  int o = 6 * j;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      M[(o + a) * n + o + b] += a == b ? m : 0.0;
      M[(o + a) * n + o + 3 + b] -= m * X[3 * a + b];
      M[(o + 3 + a) * n + o + b] += m * X[3 * a + b];
      M[(o + 3 + a) * n + o + 3 + b] -= m * XX[3 * a + b];
    }
  double wr[3] = {w[1] * rp[2] - w[2] * rp[1], w[2] * rp[0] - w[0] * rp[2], w[0] * rp[1] - w[1] * rp[0]};
  double c[3] = {w[1] * wr[2] - w[2] * wr[1], w[2] * wr[0] - w[0] * wr[2], w[0] * wr[1] - w[1] * wr[0]};
  for (int a = 0; a < 3; a++) h[o + a] += m * c[a];
  h[o + 3] += m * (rp[1] * c[2] - rp[2] * c[1]);
  h[o + 4] += m * (rp[2] * c[0] - rp[0] * c[2]);
  h[o + 5] += m * (rp[0] * c[1] - rp[1] * c[0]);
}

void slump_mass_bias(const SpatialLumped *s, const Robot *r, const SpatialData *d, double *M, double *h) {
  int n = 6 * r->n_bodies;
  for (int c = 0; c < s->n; c++) {
    int i = s->cab[c], b = r->cable[i].body, a = r->cable[i].anchor;
    point_mass(n, b, lumped_node_mass(&s->line[c], s->l0[c], s->line[c].n), d->rB[i], d->w[b], M, h);
    if (a != ROBOT_GROUND) point_mass(n, a, lumped_node_mass(&s->line[c], s->l0[c], 0), d->rA[i], d->w[a], M, h);
  }
}

int slump_node_rates(SpatialLumped *s, const SpatialData *d, const double *tau, const Disturbance *dist, int n_dist,
                     const WindAt *w, const double *y, double *ydot) {
  double f[LUMPED_MAX_SEG + 1][3];
  for (int c = 0; c < s->n; c++) {
    if (line_rows(s, d, c, tau, dist, n_dist, w, y, NULL, NULL, f)) return 1;
    for (int k = 1; k < s->line[c].n; k++) {
      int o = s->off[c] + 6 * (k - 1);
      double m = lumped_node_mass(&s->line[c], s->l0[c], k);
      for (int a = 0; a < 3; a++) {
        ydot[o + a] = y[o + 3 + a];
        ydot[o + 3 + a] = f[k][a] / m;
      }
    }
  }
  return 0;
}

/* line c at rest (lumped_rest) for tension tau from the guess p, P0, l0, in the winds at its
 * nodes: those of the nodes found, again until they hold (one pass when the wind is uniform) */
static int rest(const SpatialLumped *s, int c, const Disturbance *dist, int n_dist, double t, double tau,
                const double P0[3], double l0, double (*p)[3]) {
  const LumpedLine *ln = &s->line[c];
  double U[LUMPED_MAX_SEG + 1][3], f[LUMPED_MAX_SEG + 1][3], P[3];
  WindAt w;
  wind_at(dist, n_dist, t, &w);
  memcpy(P, P0, sizeof P);
  for (int pass = 0; pass < 10; pass++) {
    const double (*u)[3] = winds(dist, n_dist, &w, ln->n, (const double (*)[3])p, U);
    if (pass > 0) {   /* the line as found, in the winds at its nodes */
      l0 = lumped_forces(ln, (const double (*)[3])p, NULL, u, tau, f, NULL, NULL);
      double m = 0.0;
      for (int k = 1; k < ln->n; k++)
        for (int a = 0; a < 3; a++) m = fmax(m, fabs(f[k][a]));
      if (m <= 1e-9 * tau) return 0;
      for (int a = 0; a < 3; a++) P[a] = f[0][a] - lumped_node_mass(ln, l0, 0) * ln->g[a];
    }
    if (lumped_rest(ln, p, u, tau, P, l0, 1e-9 * tau, NULL)) return -1;
    if (!u || wind_uniform(dist, n_dist)) return 0;
  }
  return -1;
}

int slump_relax(SpatialLumped *s, const Robot *r, const SpatialData *d, const double *tau, const Disturbance *dist,
                int n_dist, double t, double *y) {
  for (int c = 0; c < s->n; c++) {
    const LumpedLine *ln = &s->line[c];
    int i = s->cab[c], n = ln->n;
    double p[LUMPED_MAX_SEG + 1][3];
    gather(s, d, c, y, p, NULL);
    /* the catenary of the weight and the wind's normal load (wind_cable_load): its least tension
     * T_min (the fold of tension against length, where the lumped line's lies too, within 4 % on
     * the LAR in the design wind) and its shape at the tension held, the first guess */
    double q[3], ex[3], ez[3], x, z, FA[3], FB[3];
    CatenarySol cs, fold;
    WindAt wa;
    wind_at(dist, n_dist, t, &wa);
    wind_cable_load(r, dist, n_dist, &wa, d, i, q);
    catenary_frame(d->A[i], d->B[i], q, ex, ez, &x, &z);
    double w = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
    if (catenary_solve(x, z, w, ln->EA, 0.0, NULL, &fold)) {
      s->relax_fail = 1 + i;
      return -1;
    }
    s->floor[c] = tau[i] < 1.5 * fold.T_min ? 1.5 * fold.T_min : 0.0;
    double tr = fmax(tau[i], s->floor[c]);
    if (catenary_solve(x, z, w, ln->EA, tr, NULL, &cs)) {
      s->relax_fail = 1 + i;
      return -1;
    }
    for (int k = 1; k < n; k++) {
      double px, pz;
      catenary_point(&cs, cs.L0 * k / n, &px, &pz);
      for (int a = 0; a < 3; a++) p[k][a] = d->A[i][a] + px * ex[a] + pz * ez[a];
    }
    catenary_forces(&cs, ex, ez, FA, FB);
    if (rest(s, c, dist, n_dist, t, tr, FA, cs.L0 / n, p)) {
      s->relax_fail = 1 + i;
      return -1;
    }
    for (int k = 1; k < n; k++) {
      double *yk = y + s->off[c] + 6 * (k - 1);
      memcpy(yk, p[k], sizeof p[k]);
      memset(yk + 3, 0, sizeof(double) * 3);
    }
  }
  return 0;
}

void slump_nodes(const SpatialLumped *s, const SpatialData *d, int c, const double *y, double (*pts)[3]) {
  gather(s, d, c, y, pts, NULL);
}
