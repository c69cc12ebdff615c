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
#define CAT_LOCAL_MAX 12       /* Newton steps on L0 from a warm start */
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

/* d flex/d(H, V_A, L0) and d c/d(H, V_A, L0) at the arc's end: the third derivatives of Irvine's
 * closure (Irvine 1981, Eqs. 2.23-2.24 differentiated twice; d asinh u = du/s, d(1/s) = -u du/s^3,
 * d(u/s) = du/s^3, with du_A = (dV_A - u_A dH)/H, du_B = (dV_A + w dL0 - u_B dH)/H) */
static void arc_hess(const Arc *a, double H, double w, double EA, double dF[3][4], double dc[3][2]) {
  double iA = 1.0 / (a->sA * a->sA * a->sA), iB = 1.0 / (a->sB * a->sB * a->sB), k = 1.0 / (w * H);
  double uA = a->uA, uB = a->uB;
  double p0 = (uA * uA * uA * iA - uB * uB * uB * iB) * k, p1 = (uB * uB * iB - uA * uA * iA) * k;
  double p2 = (uA * iA - uB * iB) * k, p3 = (iB - iA) * k;
  double l0 = uB * uB * iB / H + 1.0 / EA, l1 = -uB * iB / H, l3 = iB / H + 1.0 / EA;
  double F0[4] = {p0, p1, p1, p2}, F1[4] = {p1, p2, p2, p3}, F2[4] = {l0, l1, l1, l3};
  memcpy(dF[0], F0, sizeof F0);
  memcpy(dF[1], F1, sizeof F1);
  memcpy(dF[2], F2, sizeof F2);
  dc[0][0] = l0; dc[0][1] = l1;
  dc[1][0] = l1; dc[1][1] = l3;
  dc[2][0] = -w * uB * iB / H; dc[2][1] = w * iB / H + w / EA;
}

/* the fixed-chord family through (H, V_A, L0): u = d(H, V_A)/dL0 = -F^-1 c, T_A and its rate
 * g = dT_A/dL0, grad = d g/d(H, V_A, L0) (g as a function of three free unknowns: the third row of
 * the system whose root is the T_min configuration, g = 0) and d2 = d^2 T_A/dL0^2 along the family */
typedef struct Path {
  double u[2], T, g, grad[3], d2;
} Path;

static void path_eval(const Arc *a, double H, double VA, double w, double EA, const double F[4], const double c[2],
                      int second, Path *p) {
  double det = F[0] * F[3] - F[1] * F[2];
  p->u[0] = -(F[3] * c[0] - F[1] * c[1]) / det;
  p->u[1] = -(-F[2] * c[0] + F[0] * c[1]) / det;
  p->T = sqrt(H * H + VA * VA);
  p->g = (H * p->u[0] + VA * p->u[1]) / p->T;
  if (!second) return;
  double dF[3][4], dc[3][2];
  arc_hess(a, H, w, EA, dF, dc);
  for (int k = 0; k < 3; k++) {   /* du = -F^-1 (dc + dF u) */
    double r0 = -(dc[k][0] + dF[k][0] * p->u[0] + dF[k][1] * p->u[1]);
    double r1 = -(dc[k][1] + dF[k][2] * p->u[0] + dF[k][3] * p->u[1]);
    double du0 = (F[3] * r0 - F[1] * r1) / det, du1 = (-F[2] * r0 + F[0] * r1) / det;
    double dp0 = k == 0, dp1 = k == 1;
    p->grad[k] = (dp0 * p->u[0] + dp1 * p->u[1] + H * du0 + VA * du1 - p->g * (H * dp0 + VA * dp1) / p->T) / p->T;
  }
  p->d2 = p->grad[0] * p->u[0] + p->grad[1] * p->u[1] + p->grad[2];
}

/* dT_A/dL0 at fixed chord */
static double dT_dL0(const double F[4], const double c[2], double H, double VA) {
  Path p;
  path_eval(NULL, H, VA, 0.0, 0.0, F, c, 0, &p);
  return p.g;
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
                      double *VAp, double *L0, int *it, Arc *end) {
  Arc a;
  on_circle(tau, Hp, VAp);
  arc_eval(*Hp, *VAp, w, EA, *L0, &a);
  double f0 = a.x - X, f1 = a.z - Z, nf = sqrt(f0 * f0 + f1 * f1);
  for (int k = 0; k < CAT_NEWTON_MAX; k++) {
    if (nf <= tol) {
      if (end) *end = a;
      return 0;
    }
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
  if (!(nf <= tol)) return -1;
  if (end) *end = a;
  return 0;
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

/* one point of the family at fixed chord: the fixed-length solution at L0, T_A, its first and
 * second derivatives in L0 and the tangent u = d(H, V_A)/dL0 */
typedef struct Probe {
  double L0, H, VA, T, dT, d2, u[2];
} Probe;

/* the fixed-length solve at L0 started from `from` moved along its tangent (a cold start when it
 * has no length yet) */
static int probe(double X, double Z, double w, double EA, double tol, double L0, const Probe *from, Probe *p,
                 int *it) {
  double H = from->H, VA = from->VA;
  if (from->L0 > 0.0 && H > 0.0) {
    H = fmax(H + from->u[0] * (L0 - from->L0), 0.1 * H);
    VA += from->u[1] * (L0 - from->L0);
  }
  if (solve_fixed(X, Z, w, EA, L0, tol, &H, &VA, it) != 0) {
    H = 0.0;   /* once more from the cold start */
    if (solve_fixed(X, Z, w, EA, L0, tol, &H, &VA, it) != 0) return -1;
  }
  Arc a;
  Path q;
  double F[4], c[2];
  arc_eval(H, VA, w, EA, L0, &a);
  arc_flex(&a, H, VA + w * L0, EA, L0, F, c);
  path_eval(&a, H, VA, w, EA, F, c, 1, &q);
  p->L0 = L0; p->H = H; p->VA = VA; p->T = q.T; p->dT = q.g; p->d2 = q.d2;
  p->u[0] = q.u[0]; p->u[1] = q.u[1];
  return 0;
}

/* the T_min configuration (dT_A/dL0 = 0) by Newton on L0 from p, no bracket: -1 when it is not
 * converging (d2 <= 0, a step beyond 5 % of the chord, CAT_LOCAL_MAX steps); p the minimum on 0 */
static int tmin_newton(double X, double Z, double w, double EA, double tol, Probe *p, int *it) {
  double chord = hypot(X, Z);
  for (int k = 0; k < CAT_LOCAL_MAX; k++) {
    double dL = -p->dT / p->d2;
    if (!(p->d2 > 0.0) || !(fabs(dL) <= 0.05 * chord)) return -1;
    Probe m;
    if (probe(X, Z, w, EA, tol, p->L0 + dL, p, &m, it) != 0) return -1;
    *p = m;
    if (fabs(dL) <= 1e-9 * chord) return 0;   /* quadratic: the error is now ~1e-18 of the chord */
  }
  return -1;
}

/* lo (T_A > tau, dT < 0) and hi (T_A < tau when *below, else dT > 0) bracket the root of T_A = tau
 * or the minimum of T_A: Newton on L0 (with dT, d2) kept inside the bracket, bisecting where a
 * step leaves it or does not halve it (rtsafe, Press et al., Numerical Recipes 2nd ed., §9.4);
 * *below turns 1 when a probe falls under tau. cur gets the last point. */
static int refine(double X, double Z, double w, double EA, double tau, double tol, Probe *lo, Probe *hi, int *below,
                  Probe *cur, int *it) {
  double chord = hypot(X, Z), dx = hi->L0 - lo->L0, dxold = dx;
  *cur = fabs(*below ? lo->T - tau : lo->dT) < fabs(*below ? hi->T - tau : hi->dT) ? *lo : *hi;
  for (int k = 0; k < CAT_BISECT_MAX && hi->L0 - lo->L0 > 1e-13 * chord; k++) {
    double f = *below ? cur->T - tau : cur->dT, fp = *below ? cur->dT : cur->d2, L = cur->L0 - f / fp;
    if (fabs(L - cur->L0) <= 1e-13 * chord) break;   /* Newton's step: converged at cur */
    dxold = dx;
    if (!(L > lo->L0 && L < hi->L0) || fabs(2.0 * f) > fabs(dxold * fp)) {
      dx = 0.5 * (hi->L0 - lo->L0);
      L = lo->L0 + dx;
    } else {
      dx = L - cur->L0;
    }
    Probe m;
    if (probe(X, Z, w, EA, tol, L, cur, &m, it) != 0) return -1;
    if (m.T < tau) { *hi = m; *below = 1; }
    else if (*below || m.dT < 0.0) *lo = m;
    else *hi = m;
    *cur = m;
  }
  return 0;
}

/* the solution (H, V_A, L0) into o; F its flexibility when known (NULL: evaluated here) */
static void finish(CatenarySol *o, double H, double VA, double L0, const double *F) {
  o->H = H; o->V_A = VA; o->L0 = L0;
  o->V_B = VA + o->w * L0;
  o->T_A = sqrt(H * H + VA * VA);
  o->T_B = sqrt(H * H + o->V_B * o->V_B);
  if (F) memcpy(o->flex, F, sizeof o->flex);
  else if (H > 0.0) {
    Arc a;
    double c[2];
    arc_eval(H, VA, o->w, o->EA, L0, &a);
    arc_flex(&a, H, o->V_B, o->EA, L0, o->flex, c);
  }
}

/* bracketing on L0: march out from a short length until T_A < tau (a root behind) or dT_A/dL0 > 0
 * (the minimum passed; each step doubles, or is half again Newton's step to the minimum when that
 * is longer), then refine; slack when the minimum stays at or above tau */
static int fallback(double X, double Z, double w, double EA, double tau, double tol, CatenarySol *o) {
  double chord = hypot(X, Z);
  int *it = &o->iterations;
  Probe lo = {0}, hi = {0}, m;
  double L = chord / (1.0 + (2.0 * tau + w * chord) / EA);
  for (int k = 0;; k++) {
    if (k > 60 || probe(X, Z, w, EA, tol, L, &lo, &lo, it) != 0) return -1;
    if (lo.T > tau && lo.dT < 0.0) break;
    L = chord - 2.0 * (chord - L) - 1e-3 * chord;
    if (L <= 0.0) L = 0.5 * lo.L0;
  }
  double step = fmax(chord - lo.L0, 1e-3 * chord);
  hi = lo;
  int below = 0;
  for (int k = 0;; k++) {
    double dL = lo.d2 > 0.0 ? fmax(step, -1.5 * lo.dT / lo.d2) : step;
    if (k > 80 || probe(X, Z, w, EA, tol, lo.L0 + dL, &lo, &m, it) != 0) return -1;
    if (m.T < tau) { hi = m; below = 1; break; }
    if (m.dT > 0.0) { hi = m; break; }
    lo = m;
    step *= 2.0;
  }
  /* lo: T > tau, dT < 0; hi: T < tau (root between) or dT > 0 (minimum between) */
  if (refine(X, Z, w, EA, tau, tol, &lo, &hi, &below, &m, it) != 0) return -1;
  if (!below) {   /* tau <= T_min: the T_min configuration */
    Probe *p = m.T < lo.T && m.T < hi.T ? &m : lo.T < hi.T ? &lo : &hi;
    finish(o, p->H, p->VA, p->L0, NULL);
    o->T_min = p->T;
    o->slack = 1;
    return 0;
  }
  /* polish at T_A = tau exactly from the bracketed root */
  double H = m.H, VA = m.VA, L0 = m.L0;
  if (newton_tau(X, Z, w, EA, tau, tol, &H, &VA, &L0, it, NULL) != 0) return -1;
  finish(o, H, VA, L0, NULL);
  return 0;
}

/* on the taut branch: dT_A/dL0 < 0 at fixed chord; F gets the flexibility at the arc a's end */
static int taut(const Arc *a, double H, double VA, double w, double EA, double L0, double F[4]) {
  double c[2];
  arc_flex(a, H, VA + w * L0, EA, L0, F, c);
  return dT_dL0(F, c, H, VA) < 0.0;
}

/* from a warm start at or near the fold (a slack cable, or one whose taut Newton failed): the
 * T_min configuration by Newton on L0; slack when tau <= T_min, else the taut root from the fold's
 * parabola T_A ~ T_min + d2 (L0 - L_min)^2 / 2, polished by newton_tau. -1: not found this way
 * (the caller brackets) */
static int near_fold(double X, double Z, double w, double EA, double tau, double tol, const CatenarySol *warm,
                     CatenarySol *o) {
  int *it = &o->iterations;
  Probe p = {.L0 = warm->L0, .H = warm->H, .VA = warm->V_A}, q;
  if (probe(X, Z, w, EA, tol, warm->L0, &p, &q, it) != 0 || tmin_newton(X, Z, w, EA, tol, &q, it) != 0) return -1;
  if (tau <= q.T) {
    finish(o, q.H, q.VA, q.L0, NULL);
    o->T_min = q.T;
    o->slack = 1;
    return 0;
  }
  double dL = -sqrt(2.0 * (tau - q.T) / q.d2), H = q.H + q.u[0] * dL, VA = q.VA + q.u[1] * dL, L0 = q.L0 + dL;
  Arc a;
  double F[4];
  if (newton_tau(X, Z, w, EA, tau, tol, &H, &VA, &L0, it, &a) != 0 || !taut(&a, H, VA, w, EA, L0, F)) return -1;
  finish(o, H, VA, L0, F);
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
  int warm_ok = warm && warm->L0 > 0.0 && isfinite(warm->L0) && warm->H >= 0.0 && isfinite(warm->V_A) &&
                (warm->H > 0.0 || warm->V_A != 0.0);
  if (tau > 0.0 && !(warm_ok && warm->slack)) {
    double H, VA, L0;
    if (warm_ok) {   /* the previous direction and length */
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
    Arc a;
    double F[4];
    if (newton_tau(x, z, w, EA, tau, tol, &H, &VA, &L0, &out->iterations, &a) == 0 && taut(&a, H, VA, w, EA, L0, F)) {
      finish(out, H, VA, L0, F);
      return 0;
    }
  }
  if (warm_ok && warm->H > 0.0 && near_fold(x, z, w, EA, tau, tol, warm, out) == 0) return 0;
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
  finish(out, H, VA, L0, NULL);
  return 0;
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
 * inv (dx, dz, dT_A); for a slack cable the third row is d(dT_A/dL0)/d(H, V_A, L0), the T_min
 * configuration's condition dT_A/dL0 = 0, so inv's first two columns are that configuration's
 * rates with the chord */
static void tau_system(const CatenarySol *c, double inv[9]) {
  Arc a;
  Path p;
  double F[4], cc[2];
  arc_eval(c->H, c->V_A, c->w, c->EA, c->L0, &a);
  arc_flex(&a, c->H, c->V_B, c->EA, c->L0, F, cc);
  double row[3] = {c->H / c->T_A, c->V_A / c->T_A, 0.0};
  if (c->slack) {
    path_eval(&a, c->H, c->V_A, c->w, c->EA, F, cc, 1, &p);
    memcpy(row, p.grad, sizeof row);
  }
  double M[9] = {F[0], F[1], cc[0], F[2], F[3], cc[1], row[0], row[1], row[2]};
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
 * slack cable the rates of its T_min configuration (tau_system), which no tension moves */
void catenary_stiffness_tau(const CatenarySol *c, const double ex[3], const double ez[3], double K[9],
                            double dL0[3]) {
  if (dL0) dL0[0] = dL0[1] = dL0[2] = 0.0;
  if (c->H == 0.0 || c->w == 0.0) {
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
