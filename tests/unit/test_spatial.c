/* Claims about the spatial model (server/model/spatial_*.c): it reproduces the planar model in
 * z = 0, its kinematic rates are the derivatives of its positions, dr/dtau = W, the residual's
 * derivatives along a body's rates, shift and turn (spatial_residual_rates, _shift, _turn) are its difference
 * quotients, the two routes to
 * the residual agree, rotating the world rotates the residual, and the whole machine's linear
 * and angular momentum balance the external forces (this proves the signs). */
#include "oracle/planar.h"
#include "model/spatial.h"
#include "spatial_fixture.h"
#include "testutil.h"

#define N 12   /* 6 per body, two bodies */

static void eval(const Robot *r, SpatialData *d, const double *tau, const double *F, double *res) {
  spatial_kinematics(r, d);
  spatial_velocity(r, d);
  spatial_residual(r, d, tau, F, res);
}

static void yaw_quat(double psi, double q[4]) {
  q[0] = cos(0.5 * psi); q[1] = 0; q[2] = 0; q[3] = sin(0.5 * psi);
}

/* the paper's robot written as a spatial robot in z = 0, moving in the plane: rows x, y and the
 * moment about z of each body equal the planar rows (86)-(88), (83)-(85); the others vanish */
static void planar_robot_in_z0_reproduces_planar_rows(void **state) {
  (void)state;
  uint64_t rng = 11;
  ModelParams p = model_default_params();
  p.rho_M *= 100;
  p.rho_m *= 100;
  Model m;
  model_init(&m, &p);
  Robot r;
  robot_from_params(&p, &r);
  for (int trial = 0; trial < 100; trial++) {
    ModelData md;
    SpatialData sd;
    double tau[8], rp[6], rs[N], FD[3], Fd[3], F[N] = {0};
    memset(&md, 0, sizeof md);
    for (int k = 0; k < 6; k++) {
      md.q[k] = test_uniform(&rng, -1, 1) * (k % 3 == 2 ? 0.1 : 3);
      md.qd[k] = test_uniform(&rng, -1, 1);
      md.qdd[k] = test_uniform(&rng, -1, 1);
    }
    for (int i = 0; i < 8; i++) tau[i] = test_uniform(&rng, -1000, 3000);
    for (int k = 0; k < 3; k++) {
      FD[k] = test_uniform(&rng, -500, 500);
      Fd[k] = test_uniform(&rng, -50, 50);
    }
    model_residual(&m, &md, tau, FD, Fd, rp);
    memset(&sd, 0, sizeof sd);
    for (int j = 0; j < 2; j++) {
      const double *q = md.q + 3 * j, *qd = md.qd + 3 * j, *qdd = md.qdd + 3 * j, *Fp = j ? Fd : FD;
      sd.p[j][0] = q[0]; sd.p[j][1] = q[1];
      yaw_quat(q[2], sd.q[j]);
      sd.v[j][0] = qd[0]; sd.v[j][1] = qd[1]; sd.w[j][2] = qd[2];
      sd.a[j][0] = qdd[0]; sd.a[j][1] = qdd[1]; sd.alpha[j][2] = qdd[2];
      F[6 * j] = Fp[0]; F[6 * j + 1] = Fp[1]; F[6 * j + 5] = Fp[2];
    }
    eval(&r, &sd, tau, F, rs);
    for (int j = 0; j < 2; j++) {
      assert_close(rs[6 * j + 0], rp[3 * j + 0], 1e-9);
      assert_close(rs[6 * j + 1], rp[3 * j + 1], 1e-9);
      assert_close(rs[6 * j + 5], rp[3 * j + 2], 1e-9);
      assert_close(rs[6 * j + 2], 0.0, 1e-9);
      assert_close(rs[6 * j + 3], 0.0, 1e-9);
      assert_close(rs[6 * j + 4], 0.0, 1e-9);
    }
    for (int i = 0; i < 4; i++) {
      assert_close(sd.L[i], md.L[i], 1e-12);
      assert_close(sd.Ld[i], md.Ld[i], 1e-9);
      assert_close(sd.Ldd[i], md.Ldd[i], 1e-9);
      assert_close(sd.L[4 + i], md.l[i], 1e-12);
      assert_close(sd.Ldd[4 + i], md.ldd[i], 1e-9);
    }
  }
}

/* the state at time t along a motion with constant a and alpha about a fixed world axis per body */
typedef struct Motion {
  SpatialData d0;
} Motion;

static void motion_at(const Robot *r, const Motion *mo, double t, SpatialData *d) {
  *d = mo->d0;
  for (int j = 0; j < r->n_bodies; j++) {
    const double *al = mo->d0.alpha[j], *w0 = mo->d0.w[j];
    /* angular motion about the fixed axis n = w0 / |w0|: alpha is made parallel to w0 */
    double rv[3], dq[4];
    for (int k = 0; k < 3; k++) {
      d->p[j][k] = mo->d0.p[j][k] + mo->d0.v[j][k] * t + 0.5 * mo->d0.a[j][k] * t * t;
      d->v[j][k] = mo->d0.v[j][k] + mo->d0.a[j][k] * t;
      rv[k] = w0[k] * t + 0.5 * al[k] * t * t;
      d->w[j][k] = w0[k] + al[k] * t;
    }
    spatial_quat_from_rotvec(rv, dq);
    spatial_quat_mul(dq, mo->d0.q[j], d->q[j]);
  }
}

static void random_motion(const Robot *r, Motion *mo, uint64_t *rng) {
  fixture_state(r, &mo->d0, rng);
  for (int j = 0; j < r->n_bodies; j++) {
    double s = test_uniform(rng, -1, 1);
    for (int k = 0; k < 3; k++) mo->d0.alpha[j][k] = s * mo->d0.w[j][k];
  }
}

/* 4th-order central difference of f along the motion */
#define FD4(fm2, fm1, fp1, fp2, h) (((fm2) - 8.0 * (fm1) + 8.0 * (fp1) - (fp2)) / (12.0 * (h)))

/* Ld, Om (through dS/dt = Om x S), Ldd and vA, vB are the time derivatives of the positions */
static void rates_are_derivatives_of_positions(void **state) {
  (void)state;
  uint64_t rng = 5;
  Robot r;
  fixture_robot(&r, &rng);
  const double h = 1e-3;
  for (int trial = 0; trial < 50; trial++) {
    Motion mo;
    SpatialData d[5];
    double res[N];
    random_motion(&r, &mo, &rng);
    for (int s = 0; s < 5; s++) {
      motion_at(&r, &mo, (s - 2) * h, &d[s]);
      eval(&r, &d[s], NULL, NULL, res);
    }
    for (int i = 0; i < r.n_cables; i++) {
      assert_close(FD4(d[0].L[i], d[1].L[i], d[3].L[i], d[4].L[i], h), d[2].Ld[i], 1e-7);
      assert_close(FD4(d[0].Ld[i], d[1].Ld[i], d[3].Ld[i], d[4].Ld[i], h), d[2].Ldd[i], 1e-7);
      const double *S = d[2].S[i], *Om = d[2].Om[i];
      double OmxS[3] = {Om[1] * S[2] - Om[2] * S[1], Om[2] * S[0] - Om[0] * S[2], Om[0] * S[1] - Om[1] * S[0]};
      for (int k = 0; k < 3; k++) {
        assert_close(FD4(d[0].S[i][k], d[1].S[i][k], d[3].S[i][k], d[4].S[i][k], h), OmxS[k], 1e-8);
        assert_close(FD4(d[0].B[i][k], d[1].B[i][k], d[3].B[i][k], d[4].B[i][k], h), d[2].vB[i][k], 1e-8);
        assert_close(FD4(d[0].A[i][k], d[1].A[i][k], d[3].A[i][k], d[4].A[i][k], h), d[2].vA[i][k], 1e-8);
        assert_close(FD4(d[0].vB[i][k], d[1].vB[i][k], d[3].vB[i][k], d[4].vB[i][k], h), d[2].aB[i][k], 1e-7);
      }
    }
  }
}

/* the residual is affine in tau with slope W (central differences, exact up to rounding) */
static void residual_slope_in_tau_is_W(void **state) {
  (void)state;
  uint64_t rng = 7;
  Robot r;
  fixture_robot(&r, &rng);
  for (int trial = 0; trial < 50; trial++) {
    SpatialData d;
    double tau[16], W[N * 16], rp[N], rm[N];
    fixture_state(&r, &d, &rng);
    for (int i = 0; i < 16; i++) tau[i] = test_uniform(&rng, 0, 5000);
    eval(&r, &d, tau, NULL, rp);
    spatial_wrench_matrix(&r, &d, W);
    for (int i = 0; i < 16; i++) {
      double t0 = tau[i], h = 10.0;
      tau[i] = t0 + h;
      eval(&r, &d, tau, NULL, rp);
      tau[i] = t0 - h;
      eval(&r, &d, tau, NULL, rm);
      tau[i] = t0;
      for (int k = 0; k < N; k++) assert_close((rp[k] - rm[k]) / (2 * h), W[k * 16 + i], 1e-9);
    }
  }
}

/* spatial_residual_rates are the derivatives of the residual along a body's velocity e_c with
 * its rate cj e_c, the pose and the tensions held (central differences: the residual is quadratic
 * in the velocities and affine in the accelerations, so exact up to rounding) */
static void residual_rates_are_the_derivatives(void **state) {
  (void)state;
  uint64_t rng = 13;
  Robot r;
  fixture_robot(&r, &rng);
  for (int trial = 0; trial < 60; trial++) {
    SpatialData d;
    double tau[16], rp[N], rm[N], cols[6 * N], h = 1e-3, cj = test_uniform(&rng, 10, 1000);
    int b = trial % 2;
    fixture_state(&r, &d, &rng);
    for (int i = 0; i < 16; i++) tau[i] = test_uniform(&rng, 0, 5000);
    eval(&r, &d, tau, NULL, rp);
    spatial_residual_rates(&r, &d, b, cj, cols);
    for (int c = 0; c < 6; c++) {
      SpatialData dp = d, dm = d;
      double *vp = c < 3 ? dp.v[b] : dp.w[b], *vm = c < 3 ? dm.v[b] : dm.w[b];
      double *ap = c < 3 ? dp.a[b] : dp.alpha[b], *am = c < 3 ? dm.a[b] : dm.alpha[b];
      vp[c % 3] += h, vm[c % 3] -= h, ap[c % 3] += cj * h, am[c % 3] -= cj * h;
      eval(&r, &dp, tau, NULL, rp);
      eval(&r, &dm, tau, NULL, rm);
      for (int k = 0; k < N; k++) assert_close((rp[k] - rm[k]) / (2 * h), cols[N * c + k], 1e-7);
    }
  }
}

/* spatial_residual_shift and _turn are the derivatives of the residual along a shift of one
 * body's position and along a turn of it about its CoM in the world frame (q -> exp(eps e_k) (x)
 * q): 4th-order central differences of the residual with the kinematics redone */
static void residual_shift_and_turn_are_the_derivatives(void **state) {
  (void)state;
  uint64_t rng = 17;
  Robot r;
  fixture_robot(&r, &rng);
  for (int trial = 0; trial < 120; trial++) {
    SpatialData d, e[4];
    int b = trial % 2, k = (trial / 2) % 3, turn = (trial / 6) % 2;
    double tau[16], res[N], dres[N], rs[4][N], h = turn ? 1e-4 : 1e-3;
    fixture_state(&r, &d, &rng);
    for (int i = 0; i < 16; i++) tau[i] = trial % 4 < 2 ? test_uniform(&rng, 0, 5000) : 0.0;
    for (int s = 0; s < 4; s++) {
      double rv[3] = {0, 0, 0}, dq[4], step = (s < 2 ? s - 2 : s - 1) * h;
      e[s] = d;
      rv[k] = step;
      spatial_quat_from_rotvec(rv, dq);
      if (turn) spatial_quat_mul(dq, d.q[b], e[s].q[b]);
      else e[s].p[b][k] += step;
      eval(&r, &e[s], tau, NULL, rs[s]);
    }
    eval(&r, &d, tau, NULL, res);
    if (turn) spatial_residual_turn(&r, &d, tau, b, k, dres);
    else spatial_residual_shift(&r, &d, tau, b, k, dres);
    for (int a = 0; a < N; a++) assert_close(FD4(rs[0][a], rs[1][a], rs[2][a], rs[3][a], h), dres[a], 1e-6);
  }
}

/* M [a; alpha] + h + W tau - F_ext (mass_bias) equals the Newton–Euler residual */
static void mass_matrix_route_equals_direct_residual(void **state) {
  (void)state;
  uint64_t rng = 9;
  Robot r;
  fixture_robot(&r, &rng);
  for (int trial = 0; trial < 200; trial++) {
    SpatialData d;
    double tau[16], F[N], W[N * 16], M[N * N], hb[N], res[N];
    fixture_state(&r, &d, &rng);
    for (int i = 0; i < 16; i++) tau[i] = test_uniform(&rng, -2000, 5000);
    for (int k = 0; k < N; k++) F[k] = test_uniform(&rng, -1000, 1000);
    eval(&r, &d, tau, F, res);
    spatial_mass_bias(&r, &d, M, hb);
    spatial_wrench_matrix(&r, &d, W);
    for (int k = 0; k < N; k++) {
      double acc[N], sum = hb[k] - F[k];
      for (int j = 0; j < 2; j++)
        for (int c = 0; c < 3; c++) {
          acc[6 * j + c] = d.a[j][c];
          acc[6 * j + 3 + c] = d.alpha[j][c];
        }
      for (int c = 0; c < N; c++) sum += M[k * N + c] * acc[c];
      for (int i = 0; i < 16; i++) sum += W[k * 16 + i] * tau[i];
      assert_close(sum, res[k], 1e-9);
    }
  }
}

static void rot_apply(const double R[9], const double x[3], double out[3]) {
  for (int i = 0; i < 3; i++) out[i] = R[3 * i] * x[0] + R[3 * i + 1] * x[1] + R[3 * i + 2] * x[2];
}

/* rotating the whole world (ground points, gravity, loads' forces, poses, rates, F_ext) by Q
 * rotates each body's force and moment rows by Q */
static void rotating_the_world_rotates_the_residual(void **state) {
  (void)state;
  uint64_t rng = 13;
  for (int trial = 0; trial < 50; trial++) {
    Robot r, rr;
    SpatialData d, dr;
    double tau[16], F[N], Fr[N], res[N], resr[N], Q[9], qQ[4], rv[3];
    fixture_robot(&r, &rng);
    fixture_state(&r, &d, &rng);
    for (int k = 0; k < 3; k++) rv[k] = test_uniform(&rng, -2, 2);
    spatial_quat_from_rotvec(rv, qQ);
    spatial_quat_to_rot(qQ, Q);
    for (int i = 0; i < 16; i++) tau[i] = test_uniform(&rng, 0, 5000);
    for (int k = 0; k < N; k++) F[k] = test_uniform(&rng, -1000, 1000);
    rr = r;
    dr = d;
    rot_apply(Q, r.gravity, rr.gravity);
    rot_apply(Q, r.load[0].force, rr.load[0].force);
    for (int i = 0; i < 16; i++)
      if (r.cable[i].anchor == ROBOT_GROUND) rot_apply(Q, r.cable[i].A0, rr.cable[i].A0);
    for (int j = 0; j < 2; j++) {
      rot_apply(Q, d.p[j], dr.p[j]);
      spatial_quat_mul(qQ, d.q[j], dr.q[j]);
      rot_apply(Q, d.v[j], dr.v[j]);
      rot_apply(Q, d.w[j], dr.w[j]);
      rot_apply(Q, d.a[j], dr.a[j]);
      rot_apply(Q, d.alpha[j], dr.alpha[j]);
      rot_apply(Q, F + 6 * j, Fr + 6 * j);
      rot_apply(Q, F + 6 * j + 3, Fr + 6 * j + 3);
    }
    eval(&r, &d, tau, F, res);
    eval(&rr, &dr, tau, Fr, resr);
    for (int j = 0; j < 4; j++) {
      double want[3];
      rot_apply(Q, res + 3 * j, want);
      for (int k = 0; k < 3; k++) assert_close(resr[3 * j + k], want[k], 1e-9);
    }
  }
}

static void cross(const double u[3], const double w[3], double o[3]) {
  o[0] = u[1] * w[2] - u[2] * w[1]; o[1] = u[2] * w[0] - u[0] * w[2]; o[2] = u[0] * w[1] - u[1] * w[0];
}

/* linear momentum P and angular momentum H about the origin of bodies and cables (rods with the
 * uniform-stretch velocity field: P = rho L vC, H_C = rho L^3 / 12 Om) */
static void momentum(const Robot *r, SpatialData *d, double P[3], double H[3]) {
  double res[N];
  eval(r, d, NULL, NULL, res);
  memset(P, 0, 3 * sizeof *P);
  memset(H, 0, 3 * sizeof *H);
  for (int j = 0; j < r->n_bodies; j++) {
    double mv[3], pxmv[3], Iw[3];
    for (int k = 0; k < 3; k++) mv[k] = r->body[j].mass * d->v[j][k];
    cross(d->p[j], mv, pxmv);
    rot_apply(d->Iw[j], d->w[j], Iw);
    for (int k = 0; k < 3; k++) {
      P[k] += mv[k];
      H[k] += pxmv[k] + Iw[k];
    }
  }
  for (int i = 0; i < r->n_cables; i++) {
    double m = r->cable[i].rho * d->L[i], C[3], mv[3], cxmv[3];
    for (int k = 0; k < 3; k++) {
      C[k] = 0.5 * (d->A[i][k] + d->B[i][k]);
      mv[k] = m * 0.5 * (d->vA[i][k] + d->vB[i][k]);
    }
    cross(C, mv, cxmv);
    for (int k = 0; k < 3; k++) {
      P[k] += mv[k];
      H[k] += cxmv[k] + m * d->L[i] * d->L[i] / 12.0 * d->Om[i][k];
    }
  }
}

/* d/dt of the whole machine's momenta (finite differences along a motion) equals the external
 * forces and moments: gravity on bodies and cables, the loads, the wrench F_ext = r that makes
 * the motion a solution, and the ground's pull on the cables at their ground winches */
static void whole_machine_obeys_momentum_balance(void **state) {
  (void)state;
  uint64_t rng = 17;
  Robot r;
  fixture_robot(&r, &rng);
  const double h = 1e-3;
  for (int trial = 0; trial < 50; trial++) {
    Motion mo;
    SpatialData d, ds;
    double tau[16], res[N], P[5][3], H[5][3], Fx[3] = {0}, Mx[3] = {0};
    random_motion(&r, &mo, &rng);
    for (int i = 0; i < 16; i++) tau[i] = test_uniform(&rng, 0, 5000);
    for (int s = 0; s < 5; s++) {
      motion_at(&r, &mo, (s - 2) * h, &ds);
      momentum(&r, &ds, P[s], H[s]);
    }
    motion_at(&r, &mo, 0.0, &d);
    eval(&r, &d, tau, NULL, res);
    for (int j = 0; j < r.n_bodies; j++) {
      double f[3], m[3];
      for (int k = 0; k < 3; k++) f[k] = r.body[j].mass * r.gravity[k] + res[6 * j + k];
      cross(d.p[j], f, m);
      for (int k = 0; k < 3; k++) {
        Fx[k] += f[k];
        Mx[k] += m[k] + res[6 * j + 3 + k];
      }
    }
    for (int l = 0; l < r.n_loads; l++) {
      const RobotLoad *ld = &r.load[l];
      double x[3], m[3];
      rot_apply(d.R[ld->body], ld->point, x);
      for (int k = 0; k < 3; k++) x[k] += d.p[ld->body][k];
      cross(x, ld->force, m);
      for (int k = 0; k < 3; k++) {
        Fx[k] += ld->force[k];
        Mx[k] += m[k];
      }
    }
    for (int i = 0; i < r.n_cables; i++) {
      double mg[3], C[3], m[3];
      for (int k = 0; k < 3; k++) {
        mg[k] = r.cable[i].rho * d.L[i] * r.gravity[k];
        C[k] = 0.5 * (d.A[i][k] + d.B[i][k]);
      }
      cross(C, mg, m);
      for (int k = 0; k < 3; k++) {
        Fx[k] += mg[k];
        Mx[k] += m[k];
      }
      if (r.cable[i].anchor != ROBOT_GROUND) continue;
      cross(d.A[i], d.fA[i], m);
      for (int k = 0; k < 3; k++) {
        Fx[k] += d.fA[i][k];
        Mx[k] += m[k];
      }
    }
    for (int k = 0; k < 3; k++) {
      assert_close(FD4(P[0][k], P[1][k], P[3][k], P[4][k], h), Fx[k], 1e-7);
      assert_close(FD4(H[0][k], H[1][k], H[3][k], H[4][k], h), Mx[k], 1e-7);
    }
  }
}

/* massless cables and no gravity: each body is a rigid body under -W tau and F_ext */
static void massless_cables_leave_rigid_bodies(void **state) {
  (void)state;
  uint64_t rng = 19;
  Robot r;
  fixture_robot(&r, &rng);
  for (int i = 0; i < r.n_cables; i++) r.cable[i].rho = 0;
  SpatialData d;
  double tau[16], W[N * 16], res[N];
  fixture_state(&r, &d, &rng);
  for (int i = 0; i < 16; i++) tau[i] = test_uniform(&rng, 0, 5000);
  eval(&r, &d, tau, NULL, res);
  spatial_wrench_matrix(&r, &d, W);
  for (int j = 0; j < 2; j++) {
    double Iw_a[3], Iw_w[3], gyro[3];
    rot_apply(d.Iw[j], d.alpha[j], Iw_a);
    rot_apply(d.Iw[j], d.w[j], Iw_w);
    cross(d.w[j], Iw_w, gyro);
    for (int k = 0; k < 3; k++) {
      double wt = 0, wm = 0, load = j == 0 ? r.load[0].force[k] : 0, lm[3] = {0, 0, 0}, x[3];
      for (int i = 0; i < 16; i++) {
        wt += W[(6 * j + k) * 16 + i] * tau[i];
        wm += W[(6 * j + 3 + k) * 16 + i] * tau[i];
      }
      if (j == 0) {
        rot_apply(d.R[0], r.load[0].point, x);
        cross(x, r.load[0].force, lm);
      }
      assert_close(res[6 * j + k], r.body[j].mass * (d.a[j][k] - r.gravity[k]) - load + wt, 1e-9);
      assert_close(res[6 * j + 3 + k], Iw_a[k] + gyro[k] - lm[k] + wm, 1e-9);
    }
  }
}

static void rotation_vector_round_trips(void **state) {
  (void)state;
  uint64_t rng = 23;
  for (int trial = 0; trial < 1000; trial++) {
    double rv[3], q[4], back[3], nq[4];
    for (int k = 0; k < 3; k++) rv[k] = test_uniform(&rng, -1.8, 1.8);
    spatial_quat_from_rotvec(rv, q);
    spatial_quat_to_rotvec(q, back);
    for (int k = 0; k < 3; k++) assert_close(back[k], rv[k], 1e-12);
    for (int k = 0; k < 4; k++) nq[k] = -q[k];   /* -q is the same rotation */
    spatial_quat_to_rotvec(nq, back);
    for (int k = 0; k < 3; k++) assert_close(back[k], rv[k], 1e-12);
  }
}

/* docs/model.md, "Other planar robots": for dim-2 robots of other shapes (2 x 6 cables, a chain
 * of three bodies on 5, 4 and 4 cables), at poses in the plane the rows out of it (fz, mx, my)
 * of W, of the static load and of the residual are zero, spatial_dof_rows picks x, y and the
 * moment about z of each body, and in those rows dr/dtau = W by central differences */
static void other_planar_robots_move_in_their_plane_rows(void **state) {
  (void)state;
  static const int shapes[2][3] = {{6, 6, 0}, {5, 4, 4}};
  uint64_t rng = 21;
  for (int sh = 0; sh < 2; sh++) {
    Robot r;
    int nb = sh ? 3 : 2, rows[ROBOT_MAX_DOF];
    char err[256];
    fixture_planar_chain(&r, nb, shapes[sh], &rng);
    if (robot_check(&r, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(spatial_dof_rows(&r, rows), 3 * nb);
    for (int j = 0; j < nb; j++) {
      assert_int_equal(rows[3 * j], 6 * j);
      assert_int_equal(rows[3 * j + 1], 6 * j + 1);
      assert_int_equal(rows[3 * j + 2], 6 * j + 5);
    }
    for (int trial = 0; trial < 30; trial++) {
      SpatialData d;
      double tau[ROBOT_MAX_CABLES], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], rp[ROBOT_MAX_DOF], rm[ROBOT_MAX_DOF], st[ROBOT_MAX_DOF];
      int nc = r.n_cables;
      fixture_planar_state(&r, &d, &rng);
      for (int i = 0; i < nc; i++) tau[i] = test_uniform(&rng, 0, 5000);
      eval(&r, &d, tau, NULL, rp);
      spatial_wrench_matrix(&r, &d, W);
      spatial_static_load(&r, &d, st);
      for (int j = 0; j < nb; j++)
        for (int k = 2; k < 5; k++) {
          assert_true(rp[6 * j + k] == 0.0 && st[6 * j + k] == 0.0);
          for (int i = 0; i < nc; i++) assert_true(W[(6 * j + k) * nc + i] == 0.0);
        }
      for (int i = 0; i < nc; i++) {
        double t0 = tau[i], h = 10.0;
        tau[i] = t0 + h;
        eval(&r, &d, tau, NULL, rp);
        tau[i] = t0 - h;
        eval(&r, &d, tau, NULL, rm);
        tau[i] = t0;
        for (int a = 0; a < 3 * nb; a++) assert_close((rp[rows[a]] - rm[rows[a]]) / (2 * h), W[rows[a] * nc + i], 1e-9);
      }
    }
  }
}

/* The in-plane stages (spatial_in_plane) give what the 3-D stages give for the same robot and
 * state (the robot declared dim 3 takes the 3-D route), value for value, on planar chains with
 * moving, accelerating bodies and heavy cables; a state off the plane takes the 3-D route. */
static void in_plane_stages_equal_the_3d_ones(void **state) {
  (void)state;
  static const int shapes[2][3] = {{6, 6, 0}, {5, 4, 4}};
  uint64_t rng = 33;
  for (int sh = 0; sh < 2; sh++) {
    Robot r, r3;
    int nb = sh ? 3 : 2;
    fixture_planar_chain(&r, nb, shapes[sh], &rng);
    r3 = r;
    r3.dim = 3;
    for (int trial = 0; trial < 30; trial++) {
      static SpatialData d, d3;
      double tau[ROBOT_MAX_CABLES], F[ROBOT_MAX_DOF] = {0}, res[ROBOT_MAX_DOF], res3[ROBOT_MAX_DOF];
      double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], W3[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
      double st[ROBOT_MAX_DOF], st3[ROBOT_MAX_DOF];
      int nc = r.n_cables, n = 6 * nb;
      fixture_planar_state(&r, &d, &rng);
      for (int i = 0; i < nc; i++) tau[i] = test_uniform(&rng, 0, 5000);
      for (int j = 0; j < nb; j++) F[6 * j] = F[6 * j + 1] = F[6 * j + 5] = test_uniform(&rng, -500, 500);
      assert_true(spatial_in_plane(&r, &d));
      assert_false(spatial_in_plane(&r3, &d));
      d3 = d;
      spatial_kinematics(&r, &d);
      spatial_velocity(&r, &d);
      spatial_residual(&r, &d, tau, F, res);
      spatial_wrench_matrix(&r, &d, W);
      spatial_static_load(&r, &d, st);
      spatial_kinematics(&r3, &d3);
      spatial_velocity(&r3, &d3);
      spatial_residual(&r3, &d3, tau, F, res3);
      spatial_wrench_matrix(&r3, &d3, W3);
      spatial_static_load(&r3, &d3, st3);
      for (int i = 0; i < nc; i++) {
        assert_true(d.L[i] == d3.L[i] && d.Ld[i] == d3.Ld[i] && d.Ldd[i] == d3.Ldd[i]);
        for (int k = 0; k < 3; k++)
          assert_true(d.A[i][k] == d3.A[i][k] && d.B[i][k] == d3.B[i][k] && d.S[i][k] == d3.S[i][k] &&
                      d.vB[i][k] == d3.vB[i][k] && d.Om[i][k] == d3.Om[i][k] && d.fA[i][k] == d3.fA[i][k] &&
                      d.fB[i][k] == d3.fB[i][k]);
      }
      for (int a = 0; a < n; a++) {
        assert_true(res[a] == res3[a] && st[a] == st3[a]);
        for (int i = 0; i < nc; i++) assert_true(W[a * nc + i] == W3[a * nc + i]);
      }
      d.w[0][0] = 1e-3;   /* off the plane: the 3-D route */
      assert_false(spatial_in_plane(&r, &d));
    }
    /* a dim-2 robot off its plane is refused, naming the field */
    char err[256];
    if (robot_check(&r, err, sizeof err)) fail_msg("%s", err);
    r.cable[1].B0[2] = 0.1;
    assert_int_not_equal(robot_check(&r, err, sizeof err), 0);
    assert_non_null(strstr(err, "cables[1].point"));
    r.cable[1].B0[2] = 0;
    r.gravity[2] = -1;
    assert_int_not_equal(robot_check(&r, err, sizeof err), 0);
    assert_non_null(strstr(err, "gravity"));
  }
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(planar_robot_in_z0_reproduces_planar_rows),
    cmocka_unit_test(rates_are_derivatives_of_positions),
    cmocka_unit_test(residual_slope_in_tau_is_W),
    cmocka_unit_test(residual_rates_are_the_derivatives),
    cmocka_unit_test(residual_shift_and_turn_are_the_derivatives),
    cmocka_unit_test(mass_matrix_route_equals_direct_residual),
    cmocka_unit_test(rotating_the_world_rotates_the_residual),
    cmocka_unit_test(whole_machine_obeys_momentum_balance),
    cmocka_unit_test(massless_cables_leave_rigid_bodies),
    cmocka_unit_test(rotation_vector_round_trips),
    cmocka_unit_test(other_planar_robots_move_in_their_plane_rows),
    cmocka_unit_test(in_plane_stages_equal_the_3d_ones),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
