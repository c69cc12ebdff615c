/* Irvine's elastic catenary (server/model/catenary.c): the limits, the symmetry of the
 * flexibility, stiffness against finite differences, the end-force balance, shooting, the
 * LAR table of /work/shared/TETHERS.md §1.4 against an independent bisection solve, the rates
 * with the tension. */
#include "testutil.h"

#include "model/catenary.h"

#define G0 9.81
#define LAR_X 893.6
#define LAR_CHORD 1025.0
#define LAR_W (0.215 * G0)
#define LAR_EA 1e7

static double lar_z(void) { return sqrt(LAR_CHORD * LAR_CHORD - LAR_X * LAR_X); }

static void test_straight_limit(void **state) {
  (void)state;
  double xs[] = {3.0, 800.0, 0.5}, zs[] = {4.0, -300.0, 2.0}, taus[] = {10.0, 5e3, 1e6};
  for (int i = 0; i < 3; i++) {
    double c = hypot(xs[i], zs[i]);
    for (int e = 0; e < 2; e++) {   /* w = 0 exactly, and a weight too small to matter */
      CatenarySol s;
      double w = e ? 1e-12 : 0.0;
      assert_int_equal(catenary_solve(xs[i], zs[i], w, 1e7, taus[i], NULL, &s), 0);
      assert_close(s.L0, c / (1.0 + taus[i] / 1e7), 1e-9);
      assert_close(s.H, taus[i] * xs[i] / c, 1e-9);
      assert_close(s.V_A, taus[i] * zs[i] / c, 1e-9);
      assert_close(s.T_B, taus[i], 1e-9);
      assert_int_equal(s.slack, 0);
    }
  }
}

/* inextensible: L0^2 - z^2 = (2H/w sinh(w x / 2H))^2 */
static void test_inextensible_limit(void **state) {
  (void)state;
  double z = lar_z(), taus[] = {3e3, 5e3, 2e4};
  for (int i = 0; i < 3; i++) {
    CatenarySol s;
    assert_int_equal(catenary_solve(LAR_X, z, LAR_W, 1e15, taus[i], NULL, &s), 0);
    double rhs = 2.0 * s.H / LAR_W * sinh(LAR_W * LAR_X / (2.0 * s.H));
    assert_close(sqrt(s.L0 * s.L0 - z * z), rhs, 1e-9);
    assert_close(hypot(s.H, s.V_A), taus[i], 1e-12);
  }
}

/* the end point of the arc by the textbook formulas, for finite differences */
static void closure(const CatenarySol *base, double H, double VA, double *x, double *z) {
  CatenarySol c = *base;
  c.H = H; c.V_A = VA; c.V_B = VA + c.w * c.L0;
  catenary_point(&c, c.L0, x, z);
}

static void test_flexibility(void **state) {
  (void)state;
  double z = lar_z(), taus[] = {3e3, 5e3, 5e4};
  for (int i = 0; i < 3; i++) {
    CatenarySol s;
    assert_int_equal(catenary_solve(LAR_X, z, LAR_W, LAR_EA, taus[i], NULL, &s), 0);
    assert_close(s.flex[1], s.flex[2], 1e-14);
    double h = 1e-4 * s.T_A, xp, zp, xm, zm;
    closure(&s, s.H + h, s.V_A, &xp, &zp);
    closure(&s, s.H - h, s.V_A, &xm, &zm);
    assert_close((xp - xm) / (2 * h) * 1e3, s.flex[0] * 1e3, 1e-6);
    assert_close((zp - zm) / (2 * h) * 1e3, s.flex[2] * 1e3, 1e-6);
    closure(&s, s.H, s.V_A + h, &xp, &zp);
    closure(&s, s.H, s.V_A - h, &xm, &zm);
    assert_close((xp - xm) / (2 * h) * 1e3, s.flex[1] * 1e3, 1e-6);
    assert_close((zp - zm) / (2 * h) * 1e3, s.flex[3] * 1e3, 1e-6);
  }
}

static void world_force(const double A[3], const double B[3], const double g[3], int fixed_L0, double L0,
                        double tau, double F_B[3]) {
  double ex[3], ez[3], x, z, gn = sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]), F_A[3];
  CatenarySol s;
  catenary_frame(A, B, g, ex, ez, &x, &z);
  if (fixed_L0) assert_int_equal(catenary_solve_length(x, z, 0.215 * gn, LAR_EA, L0, NULL, &s), 0);
  else assert_int_equal(catenary_solve(x, z, 0.215 * gn, LAR_EA, tau, NULL, &s), 0);
  catenary_forces(&s, ex, ez, F_A, F_B);
}

static void test_stiffness_fd(void **state) {
  (void)state;
  double A[3] = {900.0, 0.0, 0.0}, g[3] = {0.0, 0.0, -G0};
  double Bs[][3] = {{7.66, 6.43, 502.0}, {100.0, -200.0, 300.0}, {890.0, 3.0, 800.0}};
  double taus[] = {5e3, 12e3, 4e3};
  for (int c = 0; c < 3; c++) {
    double ex[3], ez[3], x, z, K[9], Kt[9];
    CatenarySol s;
    catenary_frame(A, Bs[c], g, ex, ez, &x, &z);
    assert_int_equal(catenary_solve(x, z, 0.215 * G0, LAR_EA, taus[c], NULL, &s), 0);
    catenary_stiffness(&s, ex, ez, K);
    catenary_stiffness_tau(&s, ex, ez, Kt, NULL);
    for (int j = 0; j < 3; j++) {
      double Bp[3], Bm[3], Fp[3], Fm[3], h = 1e-3;
      memcpy(Bp, Bs[c], sizeof Bp);
      memcpy(Bm, Bs[c], sizeof Bm);
      Bp[j] += h; Bm[j] -= h;
      world_force(A, Bp, g, 1, s.L0, 0.0, Fp);
      world_force(A, Bm, g, 1, s.L0, 0.0, Fm);
      for (int i = 0; i < 3; i++) {
        assert_close((Fp[i] - Fm[i]) / (2 * h), K[3 * i + j], 1e-5 * fabs(K[0] + K[4] + K[8]));
        assert_close(K[3 * i + j], K[3 * j + i], 1e-9 * fabs(K[0] + K[4] + K[8]));
      }
      world_force(A, Bp, g, 0, 0.0, taus[c], Fp);
      world_force(A, Bm, g, 0, 0.0, taus[c], Fm);
      for (int i = 0; i < 3; i++)
        assert_close((Fp[i] - Fm[i]) / (2 * h), Kt[3 * i + j], 1e-5 * fabs(Kt[0] + Kt[4] + Kt[8]));
    }
  }
}

/* F_A + F_B + w L0 e_z = 0, and shooting: RK4 on dx/ds = H (1/T + 1/EA), dz/ds = V (1/T + 1/EA) */
static void test_balance_and_shooting(void **state) {
  (void)state;
  double A[3] = {-900.0, 0.0, 0.0}, g[3] = {0.0, 0.0, -G0};
  double Bs[][3] = {{-7.66, 6.43, 502.0}, {0.0, 0.0, -20.0}, {-300.0, 10.0, -200.0}};
  double taus[] = {5e3, 3e4, 2e3};
  for (int c = 0; c < 3; c++) {
    double ex[3], ez[3], x, z, F_A[3], F_B[3], w = 0.215 * G0;
    CatenarySol s;
    catenary_frame(A, Bs[c], g, ex, ez, &x, &z);
    assert_int_equal(catenary_solve(x, z, w, LAR_EA, taus[c], NULL, &s), 0);
    catenary_forces(&s, ex, ez, F_A, F_B);
    for (int k = 0; k < 3; k++) assert_true(fabs(F_A[k] + F_B[k] + w * s.L0 * ez[k]) <= 1e-9 * s.T_A);
    int n = 4000;
    double hs = s.L0 / n, px = 0.0, pz = 0.0;
    for (int i = 0; i < n; i++) {
      double kx[4], kz[4];
      for (int st = 0; st < 4; st++) {
        double sa = i * hs + (st == 0 ? 0.0 : st == 3 ? hs : 0.5 * hs);
        double V = s.V_A + w * sa, T = hypot(s.H, V), f = 1.0 / T + 1.0 / LAR_EA;
        kx[st] = s.H * f; kz[st] = V * f;
      }
      px += hs / 6.0 * (kx[0] + 2 * kx[1] + 2 * kx[2] + kx[3]);
      pz += hs / 6.0 * (kz[0] + 2 * kz[1] + 2 * kz[2] + kz[3]);
    }
    double chord = hypot(x, z);
    assert_true(hypot(px - x, pz - z) <= 1e-9 * chord);
    double pts[CATENARY_SHAPE_POINTS][3];
    catenary_shape(&s, A, ex, ez, pts);
    for (int k = 0; k < 3; k++) {
      assert_true(fabs(pts[0][k] - A[k]) <= 1e-12 * chord);
      assert_true(fabs(pts[CATENARY_SHAPE_POINTS - 1][k] - Bs[c][k]) <= 1e-9 * chord);
    }
  }
}

/* independent LAR solve: given the top tension T_B, shoot from B down the curve with textbook
 * formulas, bisecting the length that reaches x = 0 and then the top angle on the taut branch */
static void from_top(double T, double thB, double *x, double *z, double *L) {
  double H = T * cos(thB), VB = T * sin(thB), w = LAR_W, EA = LAR_EA;
  double lo = 0.0, hi = 3.0 * LAR_CHORD;
  for (int i = 0; i < 200; i++) {   /* x of the arc from B back over length s: x(s) = LAR_X */
    double s = 0.5 * (lo + hi), VA = VB - w * s;
    double xs = H / w * (asinh(VB / H) - asinh(VA / H)) + H * s / EA;
    if (xs < LAR_X) lo = s; else hi = s;
  }
  *L = 0.5 * (lo + hi);
  double VA = VB - w * *L;
  *x = H / w * (asinh(VB / H) - asinh(VA / H)) + H * *L / EA;
  *z = H / w * (sqrt(1 + VB * VB / (H * H)) - sqrt(1 + VA * VA / (H * H))) + (VA * *L + w * *L * *L / 2) / EA;
}

static void lar_independent(double T, double *H, double *VA, double *L0, double *sag) {
  double zt = lar_z(), phi = atan2(zt, LAR_X), lo = phi, hi = phi + 0.6, x, z, L;
  for (int i = 0; i < 200; i++) {   /* the top tangent lies above the chord; z rises with the angle */
    double m = 0.5 * (lo + hi);
    from_top(T, m, &x, &z, &L);
    if (z < zt) lo = m; else hi = m;
  }
  double th = 0.5 * (lo + hi);
  from_top(T, th, &x, &z, &L);
  *H = T * cos(th); *L0 = L; *VA = T * sin(th) - LAR_W * L;
  /* sag: golden-section on the distance from the chord along the arc from A */
  double a = 0.0, b = L, gr = 0.5 * (sqrt(5.0) - 1.0);
  double best = 0.0;
  for (int i = 0; i < 200; i++) {
    double s1 = b - gr * (b - a), s2 = a + gr * (b - a), d[2];
    for (int k = 0; k < 2; k++) {
      double s = k ? s2 : s1, V = *VA + LAR_W * s;
      double px = *H / LAR_W * (asinh(V / *H) - asinh(*VA / *H)) + *H * s / LAR_EA;
      double pz = *H / LAR_W * (sqrt(1 + V * V / (*H * *H)) - sqrt(1 + *VA * *VA / (*H * *H))) +
                  (*VA * s + LAR_W * s * s / 2) / LAR_EA;
      d[k] = (LAR_X * pz - zt * px) / LAR_CHORD;   /* below the chord: negative */
    }
    if (d[0] < d[1]) b = s2; else a = s1;
    best = fmin(d[0], d[1]);
  }
  *sag = -best;
}

static void test_lar_table(void **state) {
  (void)state;
  double tops[] = {5e3, 10e3, 20e3, 50e3}, Hs[] = {3.79e3, 8.21e3, 16.95e3, 43.1e3}, sags[] = {55.7, 25.6, 12.4, 4.9};
  double Hr[] = {5.0, 5.0, 5.0, 50.0}, sr[] = {0.05, 0.05, 0.05, 0.05};
  for (int i = 0; i < 4; i++) {
    double H, VA, L0, sag;
    lar_independent(tops[i], &H, &VA, &L0, &sag);
    CatenarySol s;
    assert_int_equal(catenary_solve(LAR_X, lar_z(), LAR_W, LAR_EA, hypot(H, VA), NULL, &s), 0);
    assert_close(s.H, H, 1e-6);
    assert_close(s.V_A, VA, 1e-6);
    assert_close(s.L0, L0, 1e-6);
    assert_close(s.T_B, tops[i], 1e-6);
    assert_close(catenary_sag(&s), sag, 1e-6);
    /* the table's rounded figures */
    assert_true(fabs(s.H - Hs[i]) <= Hr[i]);
    assert_true(fabs(catenary_sag(&s) - sags[i]) <= sr[i]);
    assert_int_equal(s.slack, 0);
    /* the axial stiffness along the chord at fixed L0: 266, 2153, 6976, 9572 N/m */
    double ex[3] = {1, 0, 0}, ez[3] = {0, 0, 1}, K[9], d[3] = {LAR_X / LAR_CHORD, 0, lar_z() / LAR_CHORD}, k = 0;
    double kax[] = {266.0, 2153.0, 6976.0, 9572.0};
    catenary_stiffness(&s, ex, ez, K);
    for (int a = 0; a < 3; a++)
      for (int b = 0; b < 3; b++) k -= d[a] * K[3 * a + b] * d[b];
    assert_true(fabs(k - kax[i]) <= 1.0);
  }
}

static void test_slack_and_branch(void **state) {
  (void)state;
  double z = lar_z(), prevL = 0.0;
  CatenarySol s, t;
  /* far below the least tension: slack, the T_min configuration, finite */
  assert_int_equal(catenary_solve(LAR_X, z, LAR_W, LAR_EA, 100.0, NULL, &s), 0);
  assert_int_equal(s.slack, 1);
  assert_true(s.T_min > 100.0 && isfinite(s.H) && isfinite(s.L0));
  assert_close(s.T_A, s.T_min, 1e-12);
  /* just above T_min: taut, the length close to the slack one (no jump) */
  assert_int_equal(catenary_solve(LAR_X, z, LAR_W, LAR_EA, s.T_min * (1 + 1e-6), NULL, &t), 0);
  assert_int_equal(t.slack, 0);
  assert_true(t.L0 < s.L0 && s.L0 - t.L0 < 1e-2 * LAR_CHORD);
  /* the taut branch: L0 falls as the tension rises */
  for (double tau = s.T_min * 1.01; tau < 1e6; tau *= 1.7) {
    assert_int_equal(catenary_solve(LAR_X, z, LAR_W, LAR_EA, tau, NULL, &t), 0);
    if (prevL > 0.0) assert_true(t.L0 < prevL);
    prevL = t.L0;
  }
}

/* the least T_A over L0 at a fixed chord by golden-section search on fixed-length solves (an
 * independent route to T_min and its L0) */
static double golden_tmin(double x, double z, double lo, double hi, double *L_min) {
  const double r = 0.5 * (sqrt(5.0) - 1.0);
  CatenarySol s;
  for (int i = 0; i < 120; i++) {
    double a = hi - r * (hi - lo), b = lo + r * (hi - lo), Ta, Tb;
    assert_int_equal(catenary_solve_length(x, z, LAR_W, LAR_EA, a, NULL, &s), 0);
    Ta = s.T_A;
    assert_int_equal(catenary_solve_length(x, z, LAR_W, LAR_EA, b, NULL, &s), 0);
    Tb = s.T_A;
    if (Ta < Tb) hi = b; else lo = a;
  }
  *L_min = 0.5 * (lo + hi);
  assert_int_equal(catenary_solve_length(x, z, LAR_W, LAR_EA, *L_min, NULL, &s), 0);
  return s.T_A;
}

/* At the fold: the T_min configuration, cold (bracketing) and warm from a nearby chord (Newton on
 * L0 with d2 T_A/dL0^2), equals the golden-section minimum; a warm solve just above T_min is the
 * taut branch's cold solve; both warm solves take a handful of Newton iterations; the slack
 * stiffness is the T_min configuration's own rate with B (central differences of slack solves). */
static void test_fold(void **state) {
  (void)state;
  double z = lar_z(), Lg;
  CatenarySol cold, warm, prev, taut;
  assert_int_equal(catenary_solve(LAR_X, z, LAR_W, LAR_EA, 100.0, NULL, &prev), 0);
  double Tg = golden_tmin(LAR_X, z, prev.L0 - 50.0, prev.L0 + 50.0, &Lg);
  assert_close(prev.T_min, Tg, 1e-11);
  assert_close(prev.L0, Lg, 1e-6);
  for (int k = 1; k <= 3; k++) {   /* moves of 1 mm to 1 m */
    double x = LAR_X + pow(10.0, k - 4), zz = z - 0.5 * pow(10.0, k - 4);
    assert_int_equal(catenary_solve(x, zz, LAR_W, LAR_EA, 100.0, &prev, &warm), 0);
    assert_int_equal(catenary_solve(x, zz, LAR_W, LAR_EA, 100.0, NULL, &cold), 0);
    assert_int_equal(warm.slack, 1);
    assert_close(warm.T_min, cold.T_min, 1e-12);
    assert_close(warm.L0, cold.L0, 1e-9);
    assert_close(warm.H, cold.H, 1e-9);
    print_message("fold, a move of %g m: slack warm %d Newton iterations (cold %d)\n", pow(10.0, k - 4),
                  warm.iterations, cold.iterations);
    assert_true(warm.iterations <= 8 && warm.iterations < cold.iterations);
    double tau = warm.T_min * 1.001;
    assert_int_equal(catenary_solve(x, zz, LAR_W, LAR_EA, tau, &prev, &taut), 0);
    assert_int_equal(catenary_solve(x, zz, LAR_W, LAR_EA, tau, NULL, &cold), 0);
    assert_int_equal(taut.slack, 0);
    assert_close(taut.L0, cold.L0, 1e-9);
    assert_close(taut.V_A, cold.V_A, 1e-9);
    assert_close(taut.T_A, tau, 1e-12);
    print_message("fold, a move of %g m: taut 1e-3 above T_min warm %d iterations (cold %d)\n", pow(10.0, k - 4),
                  taut.iterations, cold.iterations);
    assert_true(taut.iterations <= 12 && taut.iterations < cold.iterations);
  }
  double A[3] = {900.0, 0.0, 0.0}, g[3] = {0.0, 0.0, -G0}, B[3] = {7.66, 6.43, 502.0}, ex[3], ez[3], x, zz, K[9];
  catenary_frame(A, B, g, ex, ez, &x, &zz);
  assert_int_equal(catenary_solve(x, zz, LAR_W, LAR_EA, 100.0, NULL, &cold), 0);
  assert_int_equal(cold.slack, 1);
  catenary_stiffness_tau(&cold, ex, ez, K, NULL);
  double big = fabs(K[0] + K[4] + K[8]);
  for (int j = 0; j < 3; j++) {
    double Bp[3], Bm[3], Fp[3], Fm[3], h = 1e-2;
    memcpy(Bp, B, sizeof Bp);
    memcpy(Bm, B, sizeof Bm);
    Bp[j] += h; Bm[j] -= h;
    world_force(A, Bp, g, 0, 0.0, 100.0, Fp);
    world_force(A, Bm, g, 0, 0.0, 100.0, Fm);
    for (int i = 0; i < 3; i++) assert_close((Fp[i] - Fm[i]) / (2 * h), K[3 * i + j], 1e-5 * big);
  }
}

static void test_warm_start(void **state) {
  (void)state;
  double z = lar_z();
  CatenarySol cold, warm, prev;
  assert_int_equal(catenary_solve(LAR_X, z, LAR_W, LAR_EA, 5e3, NULL, &prev), 0);
  assert_int_equal(catenary_solve(LAR_X + 0.01, z - 0.01, LAR_W, LAR_EA, 5.001e3, &prev, &warm), 0);
  assert_int_equal(catenary_solve(LAR_X + 0.01, z - 0.01, LAR_W, LAR_EA, 5.001e3, NULL, &cold), 0);
  assert_close(warm.L0, cold.L0, 1e-10);
  assert_close(warm.H, cold.H, 1e-8);
  assert_true(warm.iterations <= 3);
}

static void test_vertical(void **state) {
  (void)state;
  double w = LAR_W, EA = LAR_EA, Z = 500.0, tau = 4e3;
  CatenarySol s, n;
  assert_int_equal(catenary_solve(0.0, Z, w, EA, tau, NULL, &s), 0);
  assert_close(s.L0 + (tau * s.L0 + w * s.L0 * s.L0 / 2) / EA, Z, 1e-12);
  assert_close(s.T_B, tau + w * s.L0, 1e-12);
  /* a nearly vertical chord solves to nearly the same */
  assert_int_equal(catenary_solve(1e-3, Z, w, EA, tau, NULL, &n), 0);
  assert_close(n.L0, s.L0, 1e-8);
  assert_close(n.V_B, s.V_B, 1e-6);
  /* hanging below A: slack below the weight */
  assert_int_equal(catenary_solve(0.0, -Z, w, EA, 100.0, NULL, &s), 0);
  assert_int_equal(s.slack, 1);
  assert_close(s.T_A, w * s.L0, 1e-12);
  assert_close(s.V_B, 0.0, 1e-9);
}

/* the end forces' and L0's rates with the winch's tension at a fixed chord against central
 * differences of the solve: the LAR tether, a chord below A, a weightless cable, a vertical chord
 * (above and below A); a slack cable's are zero */
static void test_tension_rate(void **state) {
  (void)state;
  struct { double x, z, w, tau; } c[] = {{LAR_X, 0.0, LAR_W, 5e3}, {300.0, -200.0, LAR_W, 2e3},
                                         {300.0, 120.0, 0.0, 2e3}, {0.0, 500.0, LAR_W, 4e3},
                                         {0.0, -500.0, LAR_W, 4e3}};
  c[0].z = lar_z();
  double ex[3] = {0.6, 0.8, 0.0}, ez[3] = {0.0, 0.0, 1.0};
  for (int k = 0; k < 5; k++) {
    CatenarySol s, p, m;
    double dFB[3], dFA[3], dL, h = 1e-4 * c[k].tau, FAp[3], FBp[3], FAm[3], FBm[3];
    assert_int_equal(catenary_solve(c[k].x, c[k].z, c[k].w, LAR_EA, c[k].tau, NULL, &s), 0);
    assert_int_equal(s.slack, 0);
    catenary_tension_rate(&s, ex, ez, dFB, dFA, &dL);
    assert_int_equal(catenary_solve(c[k].x, c[k].z, c[k].w, LAR_EA, c[k].tau + h, NULL, &p), 0);
    assert_int_equal(catenary_solve(c[k].x, c[k].z, c[k].w, LAR_EA, c[k].tau - h, NULL, &m), 0);
    catenary_forces(&p, ex, ez, FAp, FBp);
    catenary_forces(&m, ex, ez, FAm, FBm);
    for (int i = 0; i < 3; i++) {
      assert_close((FBp[i] - FBm[i]) / (2 * h), dFB[i], 1e-6);
      assert_close((FAp[i] - FAm[i]) / (2 * h), dFA[i], 1e-6);
    }
    assert_close((p.L0 - m.L0) / (2 * h) * 1e6, dL * 1e6, 1e-6);
    assert_true(fabs(dFB[0]) + fabs(dFB[2]) > 0.5);   /* a tension moves the end force */
  }
  CatenarySol s;
  double dFB[3], dFA[3], dL;
  assert_int_equal(catenary_solve(0.0, -500.0, LAR_W, LAR_EA, 100.0, NULL, &s), 0);
  assert_int_equal(s.slack, 1);
  catenary_tension_rate(&s, ex, ez, dFB, dFA, &dL);
  for (int i = 0; i < 3; i++) assert_true(dFB[i] == 0.0 && dFA[i] == 0.0);
  assert_true(dL == 0.0);
}

static void test_bad_input(void **state) {
  (void)state;
  CatenarySol s;
  assert_int_equal(catenary_solve(NAN, 1.0, 1.0, 1e7, 1.0, NULL, &s), -1);
  assert_int_equal(catenary_solve(1.0, 1.0, 1.0, 0.0, 1.0, NULL, &s), -1);
  assert_int_equal(catenary_solve(1.0, 1.0, 1.0, 1e7, INFINITY, NULL, &s), -1);
  assert_int_equal(catenary_solve(0.0, 0.0, 1.0, 1e7, 1.0, NULL, &s), -1);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_straight_limit),     cmocka_unit_test(test_inextensible_limit),
      cmocka_unit_test(test_flexibility),        cmocka_unit_test(test_stiffness_fd),
      cmocka_unit_test(test_balance_and_shooting), cmocka_unit_test(test_lar_table),
      cmocka_unit_test(test_slack_and_branch),   cmocka_unit_test(test_warm_start),
      cmocka_unit_test(test_vertical),           cmocka_unit_test(test_bad_input),
      cmocka_unit_test(test_tension_rate),       cmocka_unit_test(test_fold),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
