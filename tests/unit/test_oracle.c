/* The oracle (issue 20): the generic model (server/model/spatial_*.c) with the paper's robot as a
 * robot file (robots/paper-2x4rpr.json, dim 2) equals the paper's closed-form planar equations
 * (tests/oracle/kinematics.c, dynamics.c, mass.c) to 1e-12, stage by stage: lengths, angles,
 * Jacobians, accelerations, limb forces, residual, mass matrix and bias. At random states of the
 * paper's robot and of perturbed ones (an anchor moved, masses, inertias and densities changed).
 * Each stage is compared as a vector, relative to its largest entry (the scale its round-off
 * lives on). The planar model is given the robot's own points (Model.A, E0, D0, e0), so a robot
 * whose anchors are off Table 1's circles is still a planar model. The short form's view of
 * `mmsim model --params` (sim/short_eval.c) is checked against them the same way. */
#include "codec/codec.h"
#include "oracle/planar.h"
#include "model/spatial.h"
#include "sim/short_eval.h"
#include "testutil.h"

#define TOL 1e-12
#define TRIALS 300

/* |a_k - b_k| <= tol * max(1, max_k |a_k|, max_k |b_k|) for every k, naming the stage */
static void assert_vec(const char *stage, const double *a, const double *b, int n, int trial) {
  double s = 1.0;
  for (int k = 0; k < n; k++) s = fmax(s, fmax(fabs(a[k]), fabs(b[k])));
  for (int k = 0; k < n; k++)
    if (!(fabs(a[k] - b[k]) <= TOL * s))
      fail_msg("trial %d, %s[%d]: generic %.17g, planar %.17g, differ by %.3g of scale %.3g", trial, stage, k, a[k], b[k],
               fabs(a[k] - b[k]), s);
}

/* the planar model of a dim-2 robot of the paper's topology, with the robot's own points */
static void planar_of(const Robot *r, Model *m) {
  ModelParams p = model_default_params();
  p.M = r->body[0].mass;
  p.I_M = r->body[0].inertia[8];
  p.m = r->body[1].mass;
  p.I_m = r->body[1].inertia[8];
  p.rho_M = r->cable[0].rho;
  p.rho_m = r->cable[MODEL_NC].rho;
  model_init(m, &p);
  for (int i = 0; i < MODEL_NC; i++)
    for (int k = 0; k < 2; k++) {
      m->A[i][k] = r->cable[i].A0[k];
      m->E0[i][k] = r->cable[i].B0[k];
      m->D0[i][k] = r->cable[MODEL_NC + i].A0[k];
      m->e0[i][k] = r->cable[MODEL_NC + i].B0[k];
    }
}

static Robot paper_robot(void) {
  Robot r;
  char err[512] = "";
  if (codec_load_robot_file("robots/paper-2x4rpr.json", &r, err, sizeof err)) fail_msg("%s", err);
  assert_int_equal(r.dim, 2);
  assert_int_equal(r.n_bodies, 2);
  assert_int_equal(r.n_cables, 8);
  return r;
}

/* the paper's robot with anchor 0 moved by 1 mm (and a micro anchor by 0.5 mm), heavier cables
 * (their inertia terms then matter), other platform masses and inertias */
static Robot perturbed_robot(uint64_t *rng) {
  Robot r = paper_robot();
  r.cable[0].A0[0] += 1e-3;
  r.cable[0].A0[1] -= 0.4e-3;
  r.cable[5].A0[1] += 0.5e-3;
  r.cable[2].B0[0] += test_uniform(rng, -0.1, 0.1);
  r.body[0].mass *= test_uniform(rng, 0.5, 2);
  r.body[1].mass *= test_uniform(rng, 0.5, 2);
  r.body[0].inertia[8] *= test_uniform(rng, 0.5, 2);
  r.body[1].inertia[8] *= test_uniform(rng, 0.5, 2);
  double kM = test_uniform(rng, 1, 200), km = test_uniform(rng, 1, 200);
  for (int i = 0; i < 8; i++) r.cable[i].rho *= i < MODEL_NC ? kM : km;
  char err[512] = "";
  if (robot_check(&r, err, sizeof err)) fail_msg("%s", err);
  return r;
}

/* the planar state q, qd, qdd as the generic one (yaw quaternions, world-frame rates) */
static void to_generic(const ModelData *md, SpatialData *sd) {
  memset(sd, 0, sizeof *sd);
  for (int j = 0; j < 2; j++) {
    const double *q = md->q + 3 * j, *qd = md->qd + 3 * j, *qdd = md->qdd + 3 * j;
    sd->p[j][0] = q[0]; sd->p[j][1] = q[1];
    sd->q[j][0] = cos(0.5 * q[2]); sd->q[j][3] = sin(0.5 * q[2]);
    sd->v[j][0] = qd[0]; sd->v[j][1] = qd[1]; sd->w[j][2] = qd[2];
    sd->a[j][0] = qdd[0]; sd->a[j][1] = qdd[1]; sd->alpha[j][2] = qdd[2];
  }
}

/* the generic velocity stage at the unit planar velocity e_k: column k of Ld = J qd and of the
 * cables' angular rates (z of Om) = J_ang qd, both linear in qd */
static void generic_rate_columns(const Robot *r, const SpatialData *at, double J[8][6], double Jang[8][6]) {
  for (int k = 0; k < 6; k++) {
    SpatialData d = *at;
    memset(d.v, 0, sizeof d.v);
    memset(d.w, 0, sizeof d.w);
    int j = k / 3, c = k % 3;
    if (c < 2) d.v[j][c] = 1.0;
    else d.w[j][2] = 1.0;
    spatial_velocity(r, &d);
    for (int i = 0; i < 8; i++) {
      J[i][k] = d.Ld[i];
      Jang[i][k] = d.Om[i][2];
    }
  }
}

static void random_state(uint64_t *rng, ModelData *md) {
  memset(md, 0, sizeof *md);
  for (int j = 0; j < 2; j++) {
    for (int k = 0; k < 2; k++) {
      md->q[3 * j + k] = test_uniform(rng, -3, 3);
      md->qd[3 * j + k] = test_uniform(rng, -1, 1);
      md->qdd[3 * j + k] = test_uniform(rng, -1, 1);
    }
    md->q[3 * j + 2] = test_uniform(rng, -0.3, 0.3);
    md->qd[3 * j + 2] = test_uniform(rng, -0.1, 0.1);
    md->qdd[3 * j + 2] = test_uniform(rng, -0.1, 0.1);
  }
  /* the micro platform within its frame of short cables */
  for (int k = 0; k < 2; k++) md->q[3 + k] = md->q[k] + test_uniform(rng, -1, 1);
}

static const int plane[6] = {0, 1, 5, 6, 7, 11};   /* rows x, y, moment z of bodies 0, 1 */

static void compare_at(const Robot *r, const Model *m, ModelData *md, uint64_t *rng, int trial) {
  SpatialData sd;
  double tau[8], FD[3], Fd[3], F[12] = {0}, rp[6], rs[12], g[64], p[64];
  for (int i = 0; i < 8; i++) tau[i] = test_uniform(rng, -1000, 5000);
  for (int k = 0; k < 3; k++) {
    FD[k] = test_uniform(rng, -500, 500);
    Fd[k] = test_uniform(rng, -50, 50);
    F[plane[k]] = FD[k];
    F[plane[3 + k]] = Fd[k];
  }
  model_residual(m, md, tau, FD, Fd, rp);
  to_generic(md, &sd);
  spatial_kinematics(r, &sd);
  spatial_velocity(r, &sd);

  /* lengths and cable end points: the generic cables 0-3 are the macro ones, 4-7 the micro ones */
  for (int i = 0; i < 4; i++) {
    g[i] = sd.L[i]; p[i] = md->L[i];
    g[4 + i] = sd.L[4 + i]; p[4 + i] = md->l[i];
  }
  assert_vec("lengths", g, p, 8, trial);
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 2; k++) {
      g[8 * k + i] = sd.B[i][k]; p[8 * k + i] = md->B[i][k];
      g[8 * k + 4 + i] = sd.A[4 + i][k]; p[8 * k + 4 + i] = md->a[i][k];
      g[16 + 8 * k + i] = sd.B[4 + i][k]; p[16 + 8 * k + i] = md->b[i][k];
      g[16 + 8 * k + 4 + i] = m->A[i][k]; p[16 + 8 * k + 4 + i] = sd.A[i][k];
    }
  assert_vec("points", g, p, 32, trial);

  /* angles (9), (14) */
  double alpha[4], beta[4];
  model_limb_angles(md, alpha, beta);
  for (int i = 0; i < 4; i++) {
    g[i] = atan2(sd.S[i][1], sd.S[i][0]); p[i] = alpha[i];
    g[4 + i] = atan2(sd.S[4 + i][1], sd.S[4 + i][0]); p[4 + i] = beta[i];
  }
  assert_vec("angles", g, p, 8, trial);

  /* Jacobians: (21), (33)-(35) of the length rates, (25), (39) of the angular rates, (37) */
  double J[8][6], Jang[8][6], Jt[48], W[12 * 8];
  generic_rate_columns(r, &sd, J, Jang);
  model_total_jacobian(md, Jt);
  for (int i = 0; i < 8; i++)
    for (int k = 0; k < 6; k++) { g[6 * i + k] = J[i][k]; p[6 * i + k] = Jt[6 * i + k]; }
  assert_vec("J_t (length rates)", g, p, 48, trial);
  for (int i = 0; i < 4; i++)
    for (int k = 0; k < 3; k++) {
      g[6 * i + k] = Jang[i][k]; p[6 * i + k] = md->J_alpha[i][k];
      g[6 * i + 3 + k] = Jang[i][3 + k]; p[6 * i + 3 + k] = 0.0;
      g[24 + 6 * i + k] = Jang[4 + i][k]; p[24 + 6 * i + k] = -md->J_betaM[i][k];
      g[24 + 6 * i + 3 + k] = Jang[4 + i][3 + k]; p[24 + 6 * i + 3 + k] = md->J_beta[i][k];
    }
  assert_vec("J_alpha, J_beta (angular rates)", g, p, 48, trial);
  spatial_wrench_matrix(r, &sd, W);
  for (int row = 0; row < 6; row++)
    for (int i = 0; i < 8; i++) { g[8 * row + i] = W[8 * plane[row] + i]; p[8 * row + i] = Jt[6 * i + row]; }
  assert_vec("W = J_t^T (37)", g, p, 48, trial);
  for (int i = 0; i < 4; i++) {
    g[i] = sd.Ld[i]; p[i] = md->Ld[i];
    g[4 + i] = sd.Ld[4 + i]; p[4 + i] = md->ld[i];
    g[8 + i] = sd.Om[i][2]; p[8 + i] = md->alphad[i];
    g[12 + i] = sd.Om[4 + i][2]; p[12 + i] = md->betad[i];
  }
  assert_vec("rates", g, p, 16, trial);

  /* residual (89), with the accelerations (41), (47) and limb forces (57)-(62), (78)-(82) */
  spatial_residual(r, &sd, tau, F, rs);
  for (int i = 0; i < 4; i++) { g[i] = sd.Ldd[i]; p[i] = md->Ldd[i]; g[4 + i] = sd.Ldd[4 + i]; p[4 + i] = md->ldd[i]; }
  assert_vec("length accelerations", g, p, 8, trial);
  for (int i = 0; i < 4; i++) {
    const double *S = sd.S[i], *s = sd.S[4 + i];
    double N[2] = {-S[1], S[0]}, n[2] = {-s[1], s[0]};
    g[i] = sd.fB[i][0] * S[0] + sd.fB[i][1] * S[1]; p[i] = md->F_BS[i];
    g[4 + i] = sd.fB[i][0] * N[0] + sd.fB[i][1] * N[1]; p[4 + i] = md->F_BN[i];
    g[8 + i] = sd.fA[i][0] * N[0] + sd.fA[i][1] * N[1]; p[8 + i] = md->F_AN[i];
    g[12 + i] = sd.fB[4 + i][0] * s[0] + sd.fB[4 + i][1] * s[1]; p[12 + i] = md->F_bs[i];
    g[16 + i] = sd.fB[4 + i][0] * n[0] + sd.fB[4 + i][1] * n[1]; p[16 + i] = md->F_bn[i];
    g[20 + i] = sd.fA[4 + i][0] * n[0] + sd.fA[4 + i][1] * n[1]; p[20 + i] = md->F_an[i];
    g[24 + i] = sd.fA[4 + i][0] * s[0] + sd.fA[4 + i][1] * s[1]; p[24 + i] = -tau[4 + i];
  }
  assert_vec("limb forces", g, p, 28, trial);
  for (int k = 0; k < 6; k++) { g[k] = rs[plane[k]]; p[k] = rp[k]; }
  assert_vec("residual", g, p, 6, trial);
  /* out of the plane: z force and moments about x, y vanish (relative to the in-plane scale) */
  double zero[6] = {0}, out[6] = {rs[2], rs[3], rs[4], rs[8], rs[9], rs[10]}, sc = 0;
  for (int k = 0; k < 6; k++) sc = fmax(sc, fabs(rp[k]));
  for (int k = 0; k < 6; k++) out[k] /= fmax(1.0, sc);
  assert_vec("out-of-plane residual / in-plane scale", out, zero, 6, trial);

  /* mass matrix and bias */
  double Mp[36], bp[6], Ms[144], hs[12];
  model_mass_bias(m, md, Mp, bp);
  spatial_mass_bias(r, &sd, Ms, hs);
  for (int a = 0; a < 6; a++)
    for (int c = 0; c < 6; c++) { g[6 * a + c] = Ms[12 * plane[a] + plane[c]]; p[6 * a + c] = Mp[6 * a + c]; }
  assert_vec("mass matrix", g, p, 36, trial);
  for (int k = 0; k < 6; k++) { g[k] = hs[plane[k]]; p[k] = bp[k]; }
  assert_vec("bias", g, p, 6, trial);
}

/* `mmsim model --params`'s view (sim/short_eval.c): every output of the short form, computed by
 * the generic model, equals the closed forms to 1e-12, the angular accelerations (43), (48) too */
static void compare_view(const Robot *r, const Model *m, ModelData *md, uint64_t *rng, int trial) {
  SpatialData sd;
  ShortEval e;
  double tau[8], FD[3], Fd[3], rp[6], alpha[4], beta[4], Mp[36], bp[6], Jt[48];
  for (int i = 0; i < 8; i++) tau[i] = test_uniform(rng, -1000, 5000);
  for (int k = 0; k < 3; k++) {
    FD[k] = test_uniform(rng, -500, 500);
    Fd[k] = test_uniform(rng, -50, 50);
  }
  model_residual(m, md, tau, FD, Fd, rp);
  model_limb_angles(md, alpha, beta);
  model_mass_bias(m, md, Mp, bp);
  model_total_jacobian(md, Jt);
  short_eval(r, md->q, md->qd, md->qdd, tau, FD, Fd, &sd, &e);
  const ModelData *g = &e.d;
  assert_vec("L", g->L, md->L, 4, trial);
  assert_vec("l", g->l, md->l, 4, trial);
  assert_vec("alpha", e.alpha, alpha, 4, trial);
  assert_vec("beta", e.beta, beta, 4, trial);
  assert_vec("Ld", g->Ld, md->Ld, 4, trial);
  assert_vec("ld", g->ld, md->ld, 4, trial);
  assert_vec("alphad", g->alphad, md->alphad, 4, trial);
  assert_vec("betad", g->betad, md->betad, 4, trial);
  assert_vec("Ldd", g->Ldd, md->Ldd, 4, trial);
  assert_vec("ldd", g->ldd, md->ldd, 4, trial);
  assert_vec("alphadd", g->alphadd, md->alphadd, 4, trial);
  assert_vec("betadd", g->betadd, md->betadd, 4, trial);
  assert_vec("J_M", &g->J_M[0][0], &md->J_M[0][0], 12, trial);
  assert_vec("J_m", &g->J_m[0][0], &md->J_m[0][0], 12, trial);
  assert_vec("J_Mm", &g->J_Mm[0][0], &md->J_Mm[0][0], 12, trial);
  assert_vec("J_t", e.J_t, Jt, 48, trial);
  assert_vec("residual", e.residual, rp, 6, trial);
  assert_vec("mass matrix", e.mass, Mp, 36, trial);
  assert_vec("bias", e.bias, bp, 6, trial);
  assert_vec("q", g->q, md->q, 6, trial);
}

static void short_view_equals_planar(void **state) {
  (void)state;
  uint64_t rng = 89;
  Robot paper = paper_robot();
  Model table1;
  ModelParams def = model_default_params();
  model_init(&table1, &def);
  for (int trial = 0; trial < TRIALS; trial++) {
    int perturbed = trial % 2;
    Robot r = perturbed ? perturbed_robot(&rng) : paper;
    Model pm;
    ModelData md;
    if (perturbed) planar_of(&r, &pm);
    random_state(&rng, &md);
    compare_view(&r, perturbed ? &pm : &table1, &md, &rng, trial);
  }
}

/* the file gives the planar model of Table 1 (model_init of the default params) to 1e-12 */
static void paper_file_equals_table1_geometry(void **state) {
  (void)state;
  Robot r = paper_robot();
  Model from_file, table1;
  ModelParams def = model_default_params();
  planar_of(&r, &from_file);
  model_init(&table1, &def);
  assert_vec("A", &from_file.A[0][0], &table1.A[0][0], 8, 0);
  assert_vec("E0", &from_file.E0[0][0], &table1.E0[0][0], 8, 0);
  assert_vec("D0", &from_file.D0[0][0], &table1.D0[0][0], 8, 0);
  assert_vec("e0", &from_file.e0[0][0], &table1.e0[0][0], 8, 0);
  assert_memory_equal(&from_file.p, &table1.p, sizeof table1.p);
}

static void generic_equals_planar_on_the_paper_robot(void **state) {
  (void)state;
  uint64_t rng = 2008;
  Robot r = paper_robot();
  Model m;
  ModelParams def = model_default_params();
  model_init(&m, &def);   /* Table 1 itself, not the file's points */
  for (int trial = 0; trial < TRIALS; trial++) {
    ModelData md;
    random_state(&rng, &md);
    compare_at(&r, &m, &md, &rng, trial);
  }
}

static void generic_equals_planar_on_perturbed_robots(void **state) {
  (void)state;
  uint64_t rng = 20;
  for (int trial = 0; trial < TRIALS; trial++) {
    Robot r = perturbed_robot(&rng);
    Model m;
    ModelData md;
    planar_of(&r, &m);
    random_state(&rng, &md);
    compare_at(&r, &m, &md, &rng, trial);
  }
}

/* the oracle can fail: a 1e-9 relative change of one micro density is seen by the residual */
static void oracle_sees_a_small_change(void **state) {
  (void)state;
  uint64_t rng = 3;
  Robot r = paper_robot();
  Model m;
  planar_of(&r, &m);
  r.cable[6].rho *= 1.0 + 1e-6;
  r.body[1].mass *= 1.0 + 1e-9;
  ModelData md;
  SpatialData sd;
  double rp[6], rs[12];
  random_state(&rng, &md);
  model_residual(&m, &md, NULL, NULL, NULL, rp);
  to_generic(&md, &sd);
  spatial_kinematics(&r, &sd);
  spatial_velocity(&r, &sd);
  spatial_residual(&r, &sd, NULL, NULL, rs);
  double worst = 0, s = 1;
  for (int k = 0; k < 6; k++) s = fmax(s, fabs(rp[k]));
  for (int k = 0; k < 6; k++) worst = fmax(worst, fabs(rs[plane[k]] - rp[k]) / s);
  assert_true(worst > TOL);
}

int main(void) {
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(paper_file_equals_table1_geometry),
      cmocka_unit_test(generic_equals_planar_on_the_paper_robot),
      cmocka_unit_test(generic_equals_planar_on_perturbed_robots),
      cmocka_unit_test(oracle_sees_a_small_change),
      cmocka_unit_test(short_view_equals_planar),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
