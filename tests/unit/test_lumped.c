/* MoorDyn's lumped-mass line (server/model/lumped.c) against MoorDyn's own tests (issue 22):
 * at rest it equals the elastic catenary (and converges with N, the order printed), the taut
 * string's first transverse mode, the pendulum, the undamped energy, the steady crossflow
 * against the wind-loaded catenary, slack segments, the winch law. The dynamic tests integrate
 * the line alone with classical RK4 here (the simulator integrates it in IDA: test_spatial_lumped). */
#include "testutil.h"

#include "model/catenary.h"
#include "model/lumped.h"

#define NMAX (LUMPED_MAX_SEG + 1)

typedef struct Line {
  LumpedLine ln;
  double l0;
  double r[NMAX][3], v[NMAX][3];
  double bob;                      /* extra mass at node N when it is free (kg) */
  int free_end;                    /* 1: node N moves (a pendulum's bob) */
  void (*ends)(double t, double rA[3], double rB[3], double vB[3]);   /* prescribed ends, or NULL: fixed */
} Line;

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* accelerations of the free nodes (others 0) */
static void accel(const Line *L, double (*r)[3], double (*v)[3], double (*acc)[3]) {
  int n = L->ln.n;
  double f[NMAX][3];
  lumped_forces_l0(&L->ln, (const double (*)[3])r, (const double (*)[3])v, NULL, L->l0, 0.0, f, NULL);
  memset(acc, 0, sizeof(double) * 3 * (size_t)(n + 1));
  for (int k = 1; k <= n; k++) {
    if (k == n && !L->free_end) break;
    double m = lumped_node_mass(&L->ln, L->l0, k) + (k == n ? L->bob : 0.0);
    for (int a = 0; a < 3; a++) acc[k][a] = (f[k][a] + (k == n ? L->bob * L->ln.g[a] : 0.0)) / m;
  }
}

static void rk4(Line *L, double t, double h) {
  int n = L->ln.n;
  size_t sz = sizeof(double) * 3 * (size_t)(n + 1);
  double r1[NMAX][3], v1[NMAX][3], ka[4][NMAX][3], kv[4][NMAX][3];
  static const double c[4] = {0.0, 0.5, 0.5, 1.0}, wgt[4] = {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6};
  for (int s = 0; s < 4; s++) {
    memcpy(r1, L->r, sz);
    memcpy(v1, L->v, sz);
    if (s > 0)
      for (int k = 0; k <= n; k++)
        for (int a = 0; a < 3; a++) {
          r1[k][a] += c[s] * h * kv[s - 1][k][a];
          v1[k][a] += c[s] * h * ka[s - 1][k][a];
        }
    if (L->ends) L->ends(t + c[s] * h, r1[0], r1[n], v1[n]);
    accel(L, r1, v1, ka[s]);
    memcpy(kv[s], v1, sz);
  }
  for (int k = 0; k <= n; k++)
    for (int a = 0; a < 3; a++)
      for (int s = 0; s < 4; s++) {
        L->r[k][a] += wgt[s] * h * kv[s][k][a];
        L->v[k][a] += wgt[s] * h * ka[s][k][a];
      }
  if (L->ends) L->ends(t + h, L->r[0], L->r[n], L->v[n]);
}

/* LAR tether (TETHERS.md §1.4): ground anchor to the LCM's attachment point */
static const double LAR_A[3] = {578.5088487178854, 689.4399988070802, 0.0}, LAR_B[3] = {10.0, 0.0, 502.0};

static void lar_line(LumpedLine *ln, int n) {
  memset(ln, 0, sizeof *ln);
  ln->n = n;
  ln->EA = 1e7;
  ln->rho = 0.215;
  ln->zeta = 1.0;
  ln->dia = 0.014;
  ln->cdn = 1.2;
  ln->cdt = 0.008;
  ln->rho_air = 1.225;
  ln->g[2] = -9.81;
}

/* nodes on the catenary of load q (N/m, world) for tension tau at A */
static double catenary_nodes(const LumpedLine *ln, const double A[3], const double B[3], const double q[3], double tau,
                             double (*r)[3]) {
  double ex[3], ez[3], x, z;
  CatenarySol s;
  catenary_frame(A, B, q, ex, ez, &x, &z);
  assert_int_equal(catenary_solve(x, z, sqrt(dot3(q, q)), ln->EA, tau, NULL, &s), 0);
  for (int k = 0; k <= ln->n; k++) {
    double px, pz;
    catenary_point(&s, s.L0 * k / ln->n, &px, &pz);
    for (int a = 0; a < 3; a++) r[k][a] = A[a] + px * ex[a] + pz * ez[a];
  }
  memcpy(r[0], A, sizeof(double) * 3);
  memcpy(r[ln->n], B, sizeof(double) * 3);
  return s.L0;
}

/* the relaxed line's end forces against the catenary of the same unstretched length and load:
 * the largest relative magnitude error and angle (deg) of the two ends */
static void rest_vs_catenary(const LumpedLine *ln, const double A[3], const double B[3], const double (*U)[3],
                             const double q[3], double tau, double *emag, double *eang) {
  int n = ln->n;
  double r[NMAX][3], f[NMAX][3], ex[3], ez[3], x, z, FA[3], FB[3];
  catenary_nodes(ln, A, B, q, tau, r);
  int it = 0;
  int rc = lumped_relax(ln, r, U, tau, 1e-9 * tau, &it);
  if (rc) printf("  N = %d: no relaxation after %d Newton steps\n", n, it);
  assert_int_equal(rc, 0);
  double l0 = lumped_forces(ln, (const double (*)[3])r, NULL, U, tau, f, NULL, NULL);
  CatenarySol s;
  catenary_frame(A, B, q, ex, ez, &x, &z);
  assert_int_equal(catenary_solve_length(x, z, sqrt(dot3(q, q)), ln->EA, n * l0, NULL, &s), 0);
  catenary_forces(&s, ex, ez, FA, FB);
  *emag = *eang = 0.0;
  const double *Fl[2] = {f[0], f[n]}, *Fc[2] = {FA, FB};
  for (int e = 0; e < 2; e++) {
    double ml = sqrt(dot3(Fl[e], Fl[e])), mc = sqrt(dot3(Fc[e], Fc[e]));
    double cosang = dot3(Fl[e], Fc[e]) / (ml * mc);
    *emag = fmax(*emag, fabs(ml - mc) / mc);
    *eang = fmax(*eang, acos(fmin(1.0, cosang)) * 180.0 / M_PI);
  }
  printf("  N = %3d, tau = %6.0f N: |F| error %.3e, angle %.3e deg, Newton %d, L0 %.4f m\n", n, tau, *emag, *eang, it, n * l0);
}

static void test_rest_equals_catenary(void **state) {
  (void)state;
  double q[3] = {0, 0, -0.215 * 9.81}, taus[] = {5e3, 2e4};
  for (int t = 0; t < 2; t++) {
    double prev = 0.0;
    for (int n = 10; n <= 160; n *= 2) {
      LumpedLine ln;
      double em, ea;
      lar_line(&ln, n);
      rest_vs_catenary(&ln, LAR_A, LAR_B, NULL, q, taus[t], &em, &ea);
      if (n == 20) {
        assert_true(em < 0.005);
        assert_true(ea < 0.1);
      }
      if (prev > 0) {
        printf("    order log2(e_N/2 / e_N) = %.2f\n", log2(prev / em));
        assert_true(em < prev);   /* converges as N grows */
      }
      prev = em;
    }
  }
}

/* the wind-loaded catenary (q = weight + the chord-normal drag): the wind across the chord */
static void test_steady_crossflow(void **state) {
  (void)state;
  LumpedLine ln;
  lar_line(&ln, 20);
  double A[3] = {0, 0, 0}, B[3] = {100, 0, 0}, U[NMAX][3] = {{0}}, u = 10.0;
  for (int k = 0; k <= ln.n; k++) U[k][1] = u;
  double dn = 0.5 * ln.rho_air * ln.dia * ln.cdn * u * u;
  double q[3] = {0, dn, -ln.rho * 9.81}, em, ea;
  rest_vs_catenary(&ln, A, B, (const double (*)[3])U, q, 2e3, &em, &ea);
  printf("  crossflow 10 m/s: drag %.3f N/m against weight %.3f N/m\n", dn, ln.rho * 9.81);
  assert_true(em < 0.01);
  assert_true(ea < 0.6);   /* 1 % of the 57 deg between q and the weight */
}

/* a LAR tether in the 10 m/s design wind along x (the slack case of lar-wind: the first guess
 * from the wind-loaded catenary), from 8 times down to 1.03 times the catenary's least tension:
 * the shooting finds the lumped line's rest (every node force <= 1e-9 tau, the first segment at
 * tau) where the Newton on the nodes from the catenary's points does not. Printed: how far its
 * force on B is from the wind-loaded catenary's, whose uniform chord-normal drag is an
 * approximation that grows with the sag (0.2 % at 8 T_min) */
static void test_rest_near_the_fold(void **state) {
  (void)state;
  LumpedLine ln;
  lar_line(&ln, 20);
  const double A[3] = {689.44, 578.509, 0.0}, B[3] = {1.40783, 10.2311, 497.61};
  double U[NMAX][3] = {{0}}, c[3] = {B[0] - A[0], B[1] - A[1], B[2] - A[2]}, L = sqrt(dot3(c, c));
  for (int k = 0; k <= ln.n; k++) U[k][0] = 10.0;
  double e[3] = {c[0] / L, c[1] / L, c[2] / L}, un[3] = {10.0 - 10.0 * e[0] * e[0], -10.0 * e[0] * e[1], -10.0 * e[0] * e[2]};
  double kn = 0.5 * ln.rho_air * ln.dia * ln.cdn * sqrt(dot3(un, un)), q[3], ex[3], ez[3], x, z;
  for (int a = 0; a < 3; a++) q[a] = ln.rho * ln.g[a] + kn * un[a];
  catenary_frame(A, B, q, ex, ez, &x, &z);
  CatenarySol fold;
  assert_int_equal(catenary_solve(x, z, sqrt(dot3(q, q)), ln.EA, 0.0, NULL, &fold), 0);
  static const double ks[] = {8.0, 4.0, 2.0, 1.5, 1.3, 1.2, 1.1, 1.05, 1.03};
  int node_newton = 0, tried = 0;
  for (int t = 0; t < 9; t++) {
    double k = ks[t], tau = k * fold.T_min, r[NMAX][3], r2[NMAX][3], f[NMAX][3], T[LUMPED_MAX_SEG], FA[3], FB[3];
    CatenarySol cs;
    assert_int_equal(catenary_solve(x, z, sqrt(dot3(q, q)), ln.EA, tau, NULL, &cs), 0);
    catenary_nodes(&ln, A, B, q, tau, r);
    memcpy(r2, r, sizeof r2);
    catenary_forces(&cs, ex, ez, FA, FB);
    int passes = 0;
    assert_int_equal(lumped_rest(&ln, r, (const double (*)[3])U, tau, FA, cs.L0 / ln.n, 1e-9 * tau, &passes), 0);
    lumped_forces(&ln, (const double (*)[3])r, NULL, (const double (*)[3])U, tau, f, T, NULL);
    double m = 0.0, d[3] = {f[ln.n][0] - FB[0], f[ln.n][1] - FB[1], f[ln.n][2] - FB[2]};
    for (int j = 1; j < ln.n; j++)
      for (int a = 0; a < 3; a++) m = fmax(m, fabs(f[j][a]));
    int nn = lumped_relax(&ln, r2, (const double (*)[3])U, tau, 1e-9 * tau, NULL) == 0;
    node_newton += nn;
    tried++;
    printf("  tau %.2f T_min (%.0f N): %d passes, node forces <= %.1e N, F_B off the catenary's by %.3f %%; "
           "Newton on the nodes: %s\n", k, tau, passes, m, 100 * sqrt(dot3(d, d) / dot3(FB, FB)), nn ? "ok" : "failed");
    assert_true(m <= 1e-9 * tau);
    assert_close(T[0], tau, 1e-9 * tau);
  }
  printf("  the Newton on the nodes from the catenary's points converged in %d of %d\n", node_newton, tried);
}

static void test_winch_law(void **state) {
  (void)state;
  LumpedLine ln;
  lar_line(&ln, 20);
  double r[NMAX][3], f[NMAX][3], T[LUMPED_MAX_SEG], q[3] = {0, 0, -0.215 * 9.81};
  catenary_nodes(&ln, LAR_A, LAR_B, q, 5e3, r);
  lumped_forces(&ln, (const double (*)[3])r, NULL, NULL, 5e3, f, T, NULL);
  assert_close(T[0], 5e3, 1e-9);   /* the first segment's tension is the winch's */
  lumped_forces(&ln, (const double (*)[3])r, NULL, NULL, -10.0, f, T, NULL);
  assert_true(T[0] == 0.0);        /* tau <= 0 pays out freely */
}

static void test_slack_never_pushes(void **state) {
  (void)state;
  LumpedLine ln;
  lar_line(&ln, 10);
  double r[NMAX][3] = {{0}}, v[NMAX][3] = {{0}}, f[NMAX][3], T[LUMPED_MAX_SEG];
  for (int k = 0; k <= 10; k++) {
    r[k][0] = 0.5 * k;             /* 5 m of chord for 10 m of line */
    v[k][0] = -0.3 * k;            /* closing: the damping alone would push */
  }
  lumped_forces_l0(&ln, (const double (*)[3])r, (const double (*)[3])v, NULL, 1.0, 0.0, f, T);
  for (int k = 0; k < 10; k++) assert_true(T[k] == 0.0);
  for (int k = 1; k < 10; k++) assert_close(f[k][2], -0.215 * 9.81, 1e-12);
}

/* B drawn away and back: slack, taut, slack; the line stays finite and never pushes */
static void slack_ends(double t, double rA[3], double rB[3], double vB[3]) {
  memset(rA, 0, sizeof(double) * 3);
  rB[0] = 9.0 + 1.5 * sin(2.0 * t);
  rB[1] = rB[2] = 0.0;
  vB[0] = 3.0 * cos(2.0 * t);
  vB[1] = vB[2] = 0.0;
}

static void test_slack_then_taut(void **state) {
  (void)state;
  static Line L;
  memset(&L, 0, sizeof L);
  lar_line(&L.ln, 10);
  L.ln.EA = 1e5;
  L.l0 = 1.0;
  L.ends = slack_ends;
  for (int k = 0; k <= 10; k++) L.r[k][0] = 0.9 * k;
  double tmax = 0.0, T[LUMPED_MAX_SEG], f[NMAX][3];
  int slack_seen = 0, taut_seen = 0;
  for (int s = 0; s < 40000; s++) {
    rk4(&L, s * 2.5e-4, 2.5e-4);
    lumped_forces_l0(&L.ln, (const double (*)[3])L.r, (const double (*)[3])L.v, NULL, L.l0, 0.0, f, T);
    for (int k = 0; k < 10; k++) {
      assert_true(isfinite(T[k]) && T[k] >= 0.0);
      tmax = fmax(tmax, T[k]);
    }
    slack_seen |= T[5] == 0.0;
    taut_seen |= T[5] > 100.0;
  }
  printf("  slack and taut: largest tension %.1f N\n", tmax);
  assert_true(slack_seen && taut_seen);
}

/* a taut 100 m line, 0.2 kg/m, 5 kN, no gravity, zeta 0: f1 = sqrt(T / rho) / 2L */
static void test_transverse_mode(void **state) {
  (void)state;
  static Line L;
  memset(&L, 0, sizeof L);
  int n = 20;
  L.ln.n = n;
  L.ln.EA = 1e7;
  L.ln.rho = 0.2;
  double len = 100.0, T0 = 5e3;
  L.l0 = len / n / (1.0 + T0 / L.ln.EA);
  for (int k = 0; k <= n; k++) {
    L.r[k][0] = len * k / n;
    L.r[k][1] = 0.01 * sin(M_PI * k / n);
  }
  double h = 2e-4, prev = L.r[n / 2][1], t_first = -1, t_last = -1;
  int crossings = 0;
  for (int s = 1; s <= 50000; s++) {
    rk4(&L, (s - 1) * h, h);
    double y = L.r[n / 2][1];
    if ((prev > 0) != (y > 0)) {
      double tc = (s - 1) * h + h * prev / (prev - y);
      if (t_first < 0) t_first = tc;
      t_last = tc;
      crossings++;
    }
    prev = y;
  }
  double f = 0.5 * (crossings - 1) / (t_last - t_first), f_ref = sqrt(T0 / L.ln.rho) / (2 * len);
  printf("  first transverse mode %.5f Hz against %.5f Hz (%+.3f %%)\n", f, f_ref, 100 * (f / f_ref - 1));
  assert_true(crossings > 10);
  assert_true(fabs(f / f_ref - 1) < 0.02);
}

/* MoorDyn's pendulum: 100 m line, 20 segments, EA 1e9, a 1e5 kg bob released at 10 deg */
static void test_pendulum(void **state) {
  (void)state;
  static Line L;
  memset(&L, 0, sizeof L);
  int n = 20;
  L.ln.n = n;
  L.ln.EA = 1e9;
  L.ln.rho = 1.0;
  L.ln.zeta = 1.0;
  L.ln.g[2] = -9.81;
  L.bob = 1e5;
  L.free_end = 1;
  double len = 100.0, th = 10.0 * M_PI / 180.0;
  L.l0 = len / n;
  for (int k = 0; k <= n; k++) {
    L.r[k][0] = len * k / n * sin(th);
    L.r[k][2] = -len * k / n * cos(th);
  }
  double h = 1e-4, prev = 0.0, peaks[8];
  int np = 0;
  double lmin = 1e9, lmax = 0;
  for (int s = 1; s <= 520000 && np < 5; s++) {
    rk4(&L, (s - 1) * h, h);
    double vx = L.v[n][0];
    if (s > 1 && (prev > 0) != (vx > 0)) peaks[np++] = (s - 1) * h + h * prev / (prev - vx);
    prev = vx;
    if (s % 100 == 0) {
      double l = 0;
      for (int k = 0; k < n; k++) {
        double d[3] = {L.r[k + 1][0] - L.r[k][0], L.r[k + 1][1] - L.r[k][1], L.r[k + 1][2] - L.r[k][2]};
        l += sqrt(dot3(d, d));
      }
      lmin = fmin(lmin, l);
      lmax = fmax(lmax, l);
    }
  }
  double half = M_PI * sqrt(len / 9.81);
  assert_true(np >= 4);
  for (int k = 1; k < np; k++) {
    printf("  half-period %d: %.4f s against %.4f s (%+.3f %%)\n", k, peaks[k] - peaks[k - 1], half,
           100 * ((peaks[k] - peaks[k - 1]) / half - 1));
    assert_true(fabs((peaks[k] - peaks[k - 1]) - half) < 0.025 * half);
  }
  printf("  line length %.4f..%.4f m\n", lmin, lmax);
  assert_true(fabs(lmin - len) < 0.01 * len && fabs(lmax - len) < 0.01 * len);
}

static double energy(const Line *L) {
  int n = L->ln.n;
  double e = 0.0;
  for (int k = 0; k <= n; k++) {
    double m = lumped_node_mass(&L->ln, L->l0, k);
    e += 0.5 * m * dot3(L->v[k], L->v[k]) - m * dot3(L->ln.g, L->r[k]);
  }
  for (int k = 0; k < n; k++) {
    double d[3] = {L->r[k + 1][0] - L->r[k][0], L->r[k + 1][1] - L->r[k][1], L->r[k + 1][2] - L->r[k][2]};
    double s = sqrt(dot3(d, d)) - L->l0;
    if (s > 0) e += 0.5 * L->ln.EA * s * s / L->l0;
  }
  return e;
}

/* zeta 0, no drag: a hanging line swinging for 60 s keeps its energy */
static void test_undamped_energy(void **state) {
  (void)state;
  static Line L;
  memset(&L, 0, sizeof L);
  int n = 20;
  L.ln.n = n;
  L.ln.EA = 1e6;
  L.ln.rho = 0.215;
  L.ln.g[2] = -9.81;
  double r[NMAX][3], q[3] = {0, 0, -0.215 * 9.81};
  double A[3] = {0, 0, 0}, B[3] = {100, 0, 0};
  L.l0 = catenary_nodes(&L.ln, A, B, q, 500.0, r) / n;
  memcpy(L.r, r, sizeof r);
  for (int k = 1; k < n; k++) L.v[k][1] = 2.0 * sin(M_PI * k / n);   /* a sideways push */
  double e0 = energy(&L), emax = 0.0, h = 5e-4;
  for (int s = 1; s <= 120000; s++) {
    rk4(&L, (s - 1) * h, h);
    if (s % 200 == 0) emax = fmax(emax, fabs(energy(&L) - e0));
  }
  double ke0 = 0;
  for (int k = 1; k < n; k++) ke0 += 0.5 * lumped_node_mass(&L.ln, L.l0, k) * 4.0 * pow(sin(M_PI * k / n), 2);
  printf("  undamped, 60 s: energy drift %.3e J of %.3f J kinetic at the start (%.2e)\n", emax, ke0, emax / ke0);
  assert_true(emax < 1e-4 * ke0);
}

static void test_step_bound(void **state) {
  (void)state;
  LumpedLine ln;
  lar_line(&ln, 20);
  double cfl, l0 = 51.25, c = sqrt(1e7 / 0.215);
  double h = lumped_step_bound(&ln, l0, &cfl);
  printf("  LAR tether, l0 %.2f m: MoorDyn's pi l0 / c = %.5f s, stable RK2 with zeta 1: %.5f s\n", l0, cfl, h);
  assert_close(cfl, M_PI * l0 / c, 1e-12);
  assert_close(h, l0 / c, 1e-6);   /* critically damped: h |lambda| = 2 */
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_rest_equals_catenary), cmocka_unit_test(test_steady_crossflow),
      cmocka_unit_test(test_rest_near_the_fold),
      cmocka_unit_test(test_winch_law),            cmocka_unit_test(test_slack_never_pushes),
      cmocka_unit_test(test_slack_then_taut),      cmocka_unit_test(test_transverse_mode),
      cmocka_unit_test(test_pendulum),             cmocka_unit_test(test_undamped_energy),
      cmocka_unit_test(test_step_bound),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
