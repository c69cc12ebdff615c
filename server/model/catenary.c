/* Irvine's elastic catenary solved for a force-controlled winch (catenary.h). The closure is
 * solved by a damped Newton on (theta, L0) with (H, V_A) = tau (cos theta, sin theta), i.e. on
 * (H, V_A, L0) with T_A = tau kept exactly; a start from the previous solution or a parabolic
 * guess, and a bracketing fallback on L0 (fixed-length solves, Peyrot–Goulois start) that also
 * finds T_min. The catenary terms are written without the 1/w of the printed form so that
 * w -> 0 is exact: with delta = u_B - u_A = w s / H and D = asinh-difference argument,
 * (H/w) asinh-difference = s (D/delta) asinh(D)/D. */
#include "model/catenary.h"

#include <float.h>
#include <math.h>
#include <string.h>

#define CAT_TOL 1e-12         /* closure tolerance, relative to the chord */
#define CAT_NEWTON_MAX 40
#define CAT_FIXED_MAX 100
#define CAT_BISECT_MAX 200
#define CAT_EDGE 1e-9         /* theta stays this far inside (-pi/2, pi/2) */

/* the arc from A of unstretched length s with horizontal tension H > 0 and V_A at A */
typedef struct Arc {
  double x, z;                /* end point (m) */
  double uA, uB, sA, sB, r;   /* u = V/H, s = sqrt(1 + u^2), r = D/delta */
  double asc;                 /* asinh(D)/D */
} Arc;

static void arc_eval(double H, double VA, double w, double EA, double s, Arc *a) {
  double uA = VA / H, delta = w * s / H, uB = uA + delta, D;
  double sA = sqrt(1.0 + uA * uA), sB = sqrt(1.0 + uB * uB);   /* |u| <= 1e9 (theta is kept off +-pi/2) */
  /* asinh uB - asinh uA = asinh D, D = uB sA - uA sB, written without cancellation */
  if (uA < 0.0 && uB > 0.0) {
    D = uB * sA - uA * sB;
    a->r = D / delta;
  } else {
    double den = uB * sA + uA * sB;
    a->r = den == 0.0 ? 1.0 : (uA + uB) / den;
    D = delta * a->r;
  }
  a->asc = D == 0.0 ? 1.0 : asinh(D) / D;
  a->uA = uA; a->uB = uB; a->sA = sA; a->sB = sB;
  double VB = VA + w * s;
  a->x = s * a->r * a->asc + H * s / EA;
  a->z = s * (uA + uB) / (sA + sB) + s * (VA + VB) / (2.0 * EA);
}

/* flexibility d(x, z)/d(H, V) at fixed length (from the arc at s = L0), and d(x, z)/dL0 */
static void arc_flex(const Arc *a, double H, double VB, double EA, double L0, double F[4], double c[2]) {
  double q = L0 / H, sAB = a->sA * a->sB;
  F[0] = q * a->r * (a->asc - 1.0 / sAB) + L0 / EA;
  F[1] = F[2] = -q * (a->uA + a->uB) / ((a->sA + a->sB) * sAB);
  F[3] = q * a->r / sAB + L0 / EA;
  c[0] = 1.0 / a->sB + H / EA;
  c[1] = a->uB / a->sB + VB / EA;
}

/* dT_A/dL0 at fixed chord: d(H, V_A)/dL0 = -F^-1 c */
static double dT_dL0(const double F[4], const double c[2], double H, double VA) {
  double det = F[0] * F[3] - F[1] * F[2];
  double dH = -(F[3] * c[0] - F[1] * c[1]) / det, dV = -(-F[2] * c[0] + F[0] * c[1]) / det;
  return (H * dH + VA * dV) / sqrt(H * H + VA * VA);
}

/* (H, V_A) on the circle of radius tau, H kept at least tau sin(CAT_EDGE) > 0 */
static void on_circle(double tau, double *H, double *VA) {
  double n = sqrt(*H * *H + *VA * *VA), Hmin = tau * CAT_EDGE;
  *H *= tau / n;
  *VA *= tau / n;
  if (!(*H >= Hmin)) {
    *H = Hmin;
    *VA = copysign(sqrt(tau * tau - Hmin * Hmin), *VA);
  }
}

/* Newton on (theta, L0) at tension tau, (H, V_A) = tau (cos theta, sin theta): the step in theta
 * moves (H, V_A) along the circle's tangent, then back onto it (no trigonometry); 0 when the
 * closure is within tol */
static int newton_tau(double X, double Z, double w, double EA, double tau, double tol, double *Hp,
                      double *VAp, double *L0, int *it) {
  Arc a;
  on_circle(tau, Hp, VAp);
  arc_eval(*Hp, *VAp, w, EA, *L0, &a);
  double f0 = a.x - X, f1 = a.z - Z, nf = sqrt(f0 * f0 + f1 * f1);
  for (int k = 0; k < CAT_NEWTON_MAX; k++) {
    if (nf <= tol) return 0;
    (*it)++;
    double H = *Hp, VA = *VAp, F[4], c[2];
    arc_flex(&a, H, VA + w * *L0, EA, *L0, F, c);
    /* columns: d/dtheta = F (-V_A, H), d/dL0 = c */
    double j00 = -F[0] * VA + F[1] * H, j10 = -F[2] * VA + F[3] * H, j01 = c[0], j11 = c[1];
    double det = j00 * j11 - j01 * j10;
    if (!(fabs(det) > 0.0) || !isfinite(det)) return -1;
    double dth = -(j11 * f0 - j01 * f1) / det, dL = -(-j10 * f0 + j00 * f1) / det;
    double lam = 1.0;
    int ok = 0;
    for (int b = 0; b < 30 && !ok; b++, lam *= 0.5) {
      double H2 = H - lam * dth * VA, V2 = VA + lam * dth * H, L2 = fmax(*L0 + lam * dL, 0.5 * *L0);
      on_circle(tau, &H2, &V2);
      Arc a2;
      arc_eval(H2, V2, w, EA, L2, &a2);
      double g0 = a2.x - X, g1 = a2.z - Z, ng = sqrt(g0 * g0 + g1 * g1);
      if (isfinite(ng) && ng < nf) {
        *Hp = H2; *VAp = V2; *L0 = L2; a = a2; f0 = g0; f1 = g1; nf = ng; ok = 1;
      }
    }
    if (!ok) return -1;
  }
  return nf <= tol ? 0 : -1;
}

/* the closure at fixed L0 for (H, V_A): damped Newton, H kept above a tenth of its last value
 * (FAST's Catenary); a cold start (*H <= 0) from Peyrot & Goulois (1979) */
static int solve_fixed(double X, double Z, double w, double EA, double L0, double tol, double *H,
                       double *VA, int *it) {
  if (!(*H > 0.0)) {
    double chord = hypot(X, Z), lam0 = 0.2;
    if (L0 > chord) lam0 = sqrt(3.0 * ((L0 * L0 - Z * Z) / (X * X) - 1.0));
    lam0 = fmin(fmax(lam0, 1e-6), 50.0);
    *H = fabs(w * X / (2.0 * lam0));
    *VA = 0.5 * w * (Z / tanh(lam0) + L0) - w * L0;
  }
  Arc a;
  arc_eval(*H, *VA, w, EA, L0, &a);
  double f0 = a.x - X, f1 = a.z - Z, nf = hypot(f0, f1);
  for (int k = 0; k < CAT_FIXED_MAX; k++) {
    if (nf <= tol) return 0;
    (*it)++;
    double F[4], c[2];
    arc_flex(&a, *H, *VA + w * L0, EA, L0, F, c);
    double det = F[0] * F[3] - F[1] * F[2];
    if (!(fabs(det) > 0.0) || !isfinite(det)) return -1;
    double dH = -(F[3] * f0 - F[1] * f1) / det, dV = -(-F[2] * f0 + F[0] * f1) / det;
    double lam = 1.0;
    int ok = 0;
    for (int b = 0; b < 40 && !ok; b++, lam *= 0.5) {
      double H2 = fmax(*H + lam * dH, 0.1 * *H), V2 = *VA + lam * dV;
      Arc a2;
      arc_eval(H2, V2, w, EA, L0, &a2);
      double g0 = a2.x - X, g1 = a2.z - Z, ng = hypot(g0, g1);
      if (isfinite(ng) && ng < nf) {
        *H = H2; *VA = V2; a = a2; f0 = g0; f1 = g1; nf = ng; ok = 1;
      }
    }
    if (!ok) return nf <= 1e3 * tol ? 0 : -1;
  }
  return nf <= tol ? 0 : -1;
}

/* one point of the fallback: the fixed-length solution at L0, its T_A and dT_A/dL0 */
typedef struct Probe {
  double L0, H, VA, T, dT;
} Probe;

static int probe(double X, double Z, double w, double EA, double tol, double L0, Probe *p, int *it) {
  double H = p->H, VA = p->VA;
  if (solve_fixed(X, Z, w, EA, L0, tol, &H, &VA, it) != 0) {
    H = 0.0;   /* once more from the cold start */
    if (solve_fixed(X, Z, w, EA, L0, tol, &H, &VA, it) != 0) return -1;
  }
  Arc a;
  double F[4], c[2];
  arc_eval(H, VA, w, EA, L0, &a);
  arc_flex(&a, H, VA + w * L0, EA, L0, F, c);
  p->L0 = L0; p->H = H; p->VA = VA; p->T = hypot(H, VA); p->dT = dT_dL0(F, c, H, VA);
  return 0;
}

static void finish(CatenarySol *o, double H, double VA, double L0) {
  o->H = H; o->V_A = VA; o->L0 = L0;
  o->V_B = VA + o->w * L0;
  o->T_A = sqrt(H * H + VA * VA);
  o->T_B = sqrt(H * H + o->V_B * o->V_B);
  if (H > 0.0) {
    Arc a;
    double c[2];
    arc_eval(H, VA, o->w, o->EA, L0, &a);
    arc_flex(&a, H, o->V_B, o->EA, L0, o->flex, c);
  }
}

/* bracketing on L0: march out from a short length until T_A < tau (a root behind) or dT_A/dL0 > 0
 * (the minimum passed), then bisect; slack when the minimum stays at or above tau */
static int fallback(double X, double Z, double w, double EA, double tau, double tol, CatenarySol *o) {
  double chord = hypot(X, Z);
  int *it = &o->iterations;
  Probe lo = {0}, hi = {0}, m;
  double L = chord / (1.0 + (2.0 * tau + w * chord) / EA);
  for (int k = 0;; k++) {
    if (k > 60 || probe(X, Z, w, EA, tol, L, &lo, it) != 0) return -1;
    if (lo.T > tau && lo.dT < 0.0) break;
    L = chord - 2.0 * (chord - L) - 1e-3 * chord;
    if (L <= 0.0) L = 0.5 * lo.L0;
  }
  double step = fmax(chord - lo.L0, 1e-3 * chord);
  hi = lo;
  int below = 0;
  for (int k = 0;; k++) {
    m = hi;
    if (k > 80 || probe(X, Z, w, EA, tol, lo.L0 + step, &m, it) != 0) return -1;
    if (m.T < tau) { hi = m; below = 1; break; }
    if (m.dT > 0.0) { hi = m; break; }
    lo = m;
    step *= 2.0;
  }
  /* lo: T > tau, dT < 0; hi: T < tau (root between) or dT > 0 (minimum between) */
  for (int k = 0; k < CAT_BISECT_MAX && hi.L0 - lo.L0 > 1e-13 * chord; k++) {
    m = lo;
    if (probe(X, Z, w, EA, tol, 0.5 * (lo.L0 + hi.L0), &m, it) != 0) return -1;
    if (m.T < tau) { hi = m; below = 1; }
    else if (below || m.dT < 0.0) lo = m;
    else hi = m;
  }
  if (!below) {   /* tau <= T_min: the T_min configuration */
    Probe *p = lo.T < hi.T ? &lo : &hi;
    finish(o, p->H, p->VA, p->L0);
    o->T_min = p->T;
    o->slack = 1;
    return 0;
  }
  /* polish at T_A = tau exactly from the bracketed root */
  double H = lo.H, VA = lo.VA, L0 = lo.L0;
  if (newton_tau(X, Z, w, EA, tau, tol, &H, &VA, &L0, it) != 0) return -1;
  finish(o, H, VA, L0);
  return 0;
}

/* a vertical chord (x = 0): H = 0 and the cable straight along e_z */
static int vertical(double Z, double w, double EA, double tau, CatenarySol *o) {
  double az = fabs(Z), a = w / (2.0 * EA), b = 1.0 + tau / EA, L0, VA;
  if (Z > 0.0) {   /* B above A: V_A = tau; z = L0 + (tau L0 + w L0^2 / 2) / EA */
    L0 = 2.0 * az / (b + sqrt(b * b + 4.0 * a * az));
    VA = tau;
    if (!(tau > 0.0)) o->slack = 1;
  } else {         /* B below A: V_A = -tau, V_B = wL0 - tau <= 0 */
    double Lmin = 2.0 * az / (1.0 + sqrt(1.0 + 4.0 * a * az));
    if (tau <= w * Lmin) {
      o->slack = 1;
      o->T_min = w * Lmin;
      L0 = Lmin;
      VA = -w * Lmin;
    } else {
      double disc = b * b - 4.0 * a * az;
      if (disc < 0.0) return -1;
      L0 = 2.0 * az / (b + sqrt(disc));
      VA = -tau;
    }
  }
  o->H = 0.0; o->V_A = VA; o->L0 = L0; o->V_B = VA + w * L0;
  o->T_A = fabs(VA); o->T_B = fabs(o->V_B);
  /* dx/dH at H -> 0: x / H = |ln(V_B / V_A)| / w + L0 / EA */
  double xH = VA == 0.0 ? 1e300 : (w > 0.0 ? fabs(log1p(w * L0 / VA)) / w : L0 / fabs(VA)) + L0 / EA;
  o->flex[0] = fmin(xH, 1e300);
  o->flex[1] = o->flex[2] = 0.0;
  o->flex[3] = L0 / EA;
  return 0;
}

int catenary_solve(double x, double z, double w, double EA, double tau, const CatenarySol *warm,
                   CatenarySol *out) {
  memset(out, 0, sizeof *out);
  out->x = x; out->z = z; out->w = w; out->EA = EA;
  if (!isfinite(x) || !isfinite(z) || !isfinite(w) || !isfinite(tau) || !isfinite(EA) || x < 0.0 ||
      w < 0.0 || tau < 0.0 || !(EA > 0.0))
    return -1;
  double chord = sqrt(x * x + z * z), tol = CAT_TOL * chord;
  if (!(chord > 0.0)) return -1;
  if (w == 0.0) {   /* the straight elastic cable: L0 = chord / (1 + tau / EA) */
    out->L0 = chord / (1.0 + tau / EA);
    out->H = tau * x / chord; out->V_A = out->V_B = tau * z / chord;
    out->T_A = out->T_B = tau;
    out->slack = !(tau > 0.0);
    double T = fmax(tau, 1e-300), v[2] = {out->H / T, out->V_A / T}, k = out->L0 * (1.0 / T + 1.0 / EA);
    out->flex[0] = k - out->L0 * v[0] * v[0] / T;
    out->flex[1] = out->flex[2] = -out->L0 * v[0] * v[1] / T;
    out->flex[3] = k - out->L0 * v[1] * v[1] / T;
    return 0;
  }
  if (x <= 1e-12 * chord) return vertical(z, w, EA, tau, out);
  if (tau > 0.0) {
    double H, VA, L0;
    if (warm && warm->L0 > 0.0 && isfinite(warm->L0) && warm->H >= 0.0 && isfinite(warm->V_A) &&
        (warm->H > 0.0 || warm->V_A != 0.0)) {   /* the previous direction and length */
      H = warm->H;
      VA = warm->V_A;
      L0 = warm->L0;
    } else {   /* parabolic guess: the chord's angle less the sag's end slope */
      double phi = atan2(z, x), wx = w * x / tau;
      L0 = chord * (1.0 + fmin(wx * wx / 24.0, 0.5)) / (1.0 + tau / EA);
      double th = fmin(M_PI / 2 - CAT_EDGE, fmax(-M_PI / 2 + CAT_EDGE, phi - atan(0.5 * w * L0 * cos(phi) / tau)));
      H = tau * cos(th);
      VA = tau * sin(th);
    }
    if (newton_tau(x, z, w, EA, tau, tol, &H, &VA, &L0, &out->iterations) == 0) {
      double F[4], c[2];
      Arc a;
      arc_eval(H, VA, w, EA, L0, &a);
      arc_flex(&a, H, VA + w * L0, EA, L0, F, c);
      if (dT_dL0(F, c, H, VA) < 0.0) {   /* the taut branch */
        finish(out, H, VA, L0);
        return 0;
      }
    }
  }
  int it = out->iterations;
  memset(out, 0, sizeof *out);
  out->x = x; out->z = z; out->w = w; out->EA = EA; out->iterations = it;
  return fallback(x, z, w, EA, tau, tol, out);
}

int catenary_solve_length(double x, double z, double w, double EA, double L0, const CatenarySol *warm,
                          CatenarySol *out) {
  memset(out, 0, sizeof *out);
  out->x = x; out->z = z; out->w = w; out->EA = EA;
  double chord = hypot(x, z), H = warm ? warm->H : 0.0, VA = warm ? warm->V_A : 0.0;
  if (!isfinite(chord) || !isfinite(w) || !isfinite(L0) || !(x > 0.0) || !(w > 0.0) || !(EA > 0.0) ||
      !(L0 > 0.0) || !isfinite(EA))
    return -1;
  if (solve_fixed(x, z, w, EA, L0, CAT_TOL * chord, &H, &VA, &out->iterations) != 0) return -1;
  finish(out, H, VA, L0);
  return 0;
}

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

/* K_B = -[e_x e_z] K2 [e_x e_z]^T - lat e_y e_y^T */
static void assemble(const double K2[4], double lat, const double ex[3], const double ez[3], double K[9]) {
  double ey[3] = {ez[1] * ex[2] - ez[2] * ex[1], ez[2] * ex[0] - ez[0] * ex[2], ez[0] * ex[1] - ez[1] * ex[0]};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      K[3 * i + j] = -(K2[0] * ex[i] * ex[j] + K2[1] * ex[i] * ez[j] + K2[2] * ez[i] * ex[j] +
                       K2[3] * ez[i] * ez[j]) - lat * ey[i] * ey[j];
}

/* the lateral stiffness H / x (the vertical limit 1 / (dx/dH)) */
static double lateral(const CatenarySol *c) {
  if (c->x > 0.0) return c->H / c->x;
  return 1.0 / c->flex[0];
}

void catenary_stiffness(const CatenarySol *c, const double ex[3], const double ez[3], double K[9]) {
  const double *F = c->flex;
  double det = F[0] * F[3] - F[1] * F[2], K2[4];
  if (c->w == 0.0 && c->slack) { memset(K, 0, 9 * sizeof *K); return; }
  K2[0] = F[3] / det; K2[1] = -F[1] / det; K2[2] = -F[2] / det; K2[3] = F[0] / det;
  assemble(K2, lateral(c), ex, ez, K);
}

/* the inverse of the fixed-tension system [F c; (H, V_A)/T 0] (row-major 3x3): d(H, V_A, L0) =
 * inv (dx, dz, dT_A) */
static void tau_system(const CatenarySol *c, double inv[9]) {
  Arc a;
  double F[4], cc[2];
  arc_eval(c->H, c->V_A, c->w, c->EA, c->L0, &a);
  arc_flex(&a, c->H, c->V_B, c->EA, c->L0, F, cc);
  double nH = c->H / c->T_A, nV = c->V_A / c->T_A;
  double M[9] = {F[0], F[1], cc[0], F[2], F[3], cc[1], nH, nV, 0.0};
  double det = M[0] * (M[4] * M[8] - M[5] * M[7]) - M[1] * (M[3] * M[8] - M[5] * M[6]) +
               M[2] * (M[3] * M[7] - M[4] * M[6]);
  inv[0] = (M[4] * M[8] - M[5] * M[7]) / det; inv[1] = (M[2] * M[7] - M[1] * M[8]) / det;
  inv[2] = (M[1] * M[5] - M[2] * M[4]) / det;
  inv[3] = (M[5] * M[6] - M[3] * M[8]) / det; inv[4] = (M[0] * M[8] - M[2] * M[6]) / det;
  inv[5] = (M[2] * M[3] - M[0] * M[5]) / det;
  inv[6] = (M[3] * M[7] - M[4] * M[6]) / det; inv[7] = (M[1] * M[6] - M[0] * M[7]) / det;
  inv[8] = (M[0] * M[4] - M[1] * M[3]) / det;
}

/* at fixed tension: [F c; (H, V_A)/T 0] d(H, V_A, L0) = (dx, dz, 0), dV_B = dV_A + w dL0; for a
 * slack cable the fixed-L0 law of its T_min configuration, an approximation: that configuration
 * moves L0 too (off by ~1e-3 of a LAR Jacobian column; sim/spatial_jac.c solves slack cables) */
void catenary_stiffness_tau(const CatenarySol *c, const double ex[3], const double ez[3], double K[9],
                            double dL0[3]) {
  if (dL0) dL0[0] = dL0[1] = dL0[2] = 0.0;
  if (c->slack || c->H == 0.0 || c->w == 0.0) {
    if (c->w == 0.0 && !c->slack) {   /* straight cable at fixed tension: the string term only */
      double d[3], L = hypot(c->x, c->z);
      for (int k = 0; k < 3; k++) d[k] = (c->x * ex[k] + c->z * ez[k]) / L;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) K[3 * i + j] = -c->T_A / L * ((i == j) - d[i] * d[j]);
      return;
    }
    catenary_stiffness(c, ex, ez, K);
    return;
  }
  double inv[9];
  tau_system(c, inv);
  /* d(H, V_B) = [[inv0 inv1] [inv3 + w inv6, inv4 + w inv7]] d(x, z) */
  double K2[4] = {inv[0], inv[1], inv[3] + c->w * inv[6], inv[4] + c->w * inv[7]};
  assemble(K2, lateral(c), ex, ez, K);
  if (dL0)
    for (int k = 0; k < 3; k++) dL0[k] = inv[6] * ex[k] + inv[7] * ez[k];
}

/* the third column of the fixed-tension system (the chord held); the straight cable L0 = chord /
 * (1 + T/EA); a vertical one z = +-L0 + (V_A L0 + w L0^2/2)/EA with V_A = +-T */
void catenary_tension_rate(const CatenarySol *c, const double ex[3], const double ez[3], double dF_B[3],
                           double dF_A[3], double *dL0) {
  double dH = 0.0, dVA = 0.0, dL = 0.0;
  if (c->w == 0.0) {
    double L = hypot(c->x, c->z), b = 1.0 + c->T_A / c->EA;
    dH = c->x / L;
    dVA = c->z / L;
    dL = -L / (c->EA * b * b);
  } else if (c->slack) {
    dH = dVA = dL = 0.0;
  } else if (c->H == 0.0) {
    double up = c->V_A > 0.0 ? 1.0 : -1.0;
    dVA = up;
    dL = -(c->L0 / c->EA) / (1.0 + (c->T_A + up * c->w * c->L0) / c->EA);
  } else {
    double inv[9];
    tau_system(c, inv);
    dH = inv[2];
    dVA = inv[5];
    dL = inv[8];
  }
  double dVB = dVA + c->w * dL;
  for (int k = 0; k < 3; k++) {
    dF_B[k] = -(dH * ex[k] + dVB * ez[k]);
    dF_A[k] = dH * ex[k] + dVA * ez[k];
  }
  if (dL0) *dL0 = dL;
}

void catenary_point(const CatenarySol *c, double s, double *x, double *z) {
  if (c->H > 0.0) {
    Arc a;
    arc_eval(c->H, c->V_A, c->w, c->EA, s, &a);
    *x = a.x; *z = a.z;
    return;
  }
  /* vertical (or the straight cable with no tension): along e_z, stretched */
  if (c->w == 0.0 && c->L0 > 0.0) { *x = c->x * s / c->L0; *z = c->z * s / c->L0; return; }
  double sgn = c->V_A + 0.5 * c->w * s >= 0.0 ? 1.0 : -1.0;
  *x = 0.0;
  *z = sgn * s + (c->V_A * s + 0.5 * c->w * s * s) / c->EA;
}

/* the point where the tangent is parallel to the chord, V(s) = H z / x, is the farthest */
double catenary_sag(const CatenarySol *c) {
  double chord = hypot(c->x, c->z);
  if (c->w == 0.0 || c->x == 0.0 || !(chord > 0.0)) return 0.0;
  double s = (c->H * c->z / c->x - c->V_A) / c->w, px, pz;
  s = fmin(c->L0, fmax(0.0, s));
  catenary_point(c, s, &px, &pz);
  return fabs(px * c->z - pz * c->x) / chord;
}

void catenary_shape(const CatenarySol *c, const double A[3], const double ex[3], const double ez[3],
                    double pts[][3]) {
  for (int k = 0; k < CATENARY_SHAPE_POINTS; k++) {
    double px, pz;
    catenary_point(c, c->L0 * k / (CATENARY_SHAPE_POINTS - 1), &px, &pz);
    for (int j = 0; j < 3; j++) pts[k][j] = A[j] + px * ex[j] + pz * ez[j];
  }
}
