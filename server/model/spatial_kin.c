/* Spatial kinematics: rotations from quaternions, cable end points, lengths, unit vectors, their
 * rates and the cables' angular velocities (the 3-D form of eqs 1–39), and the wrench matrix W
 * (the 3-D J_t^T of eq 37). docs/model.md, "The spatial model". */
#include "model/spatial.h"

#include <math.h>
#include <string.h>
#include "model/vec3.h"


void spatial_quat_to_rot(const double q[4], double R[9]) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n;
  R[0] = 1 - 2 * (y * y + z * z); R[1] = 2 * (x * y - w * z);     R[2] = 2 * (x * z + w * y);
  R[3] = 2 * (x * y + w * z);     R[4] = 1 - 2 * (x * x + z * z); R[5] = 2 * (y * z - w * x);
  R[6] = 2 * (x * z - w * y);     R[7] = 2 * (y * z + w * x);     R[8] = 1 - 2 * (x * x + y * y);
}

void spatial_quat_to_rotvec(const double q[4], double rv[3]) {
  /* q and -q are the same rotation: take w >= 0, so that the angle is in [0, pi] */
  double sg = q[0] < 0 ? -1.0 : 1.0;
  double w = sg * q[0], s = sqrt(q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double angle = 2.0 * atan2(s, w);
  double k = s > 1e-300 ? angle / s : 2.0;   /* angle / sin(angle / 2), limit 2 at zero */
  for (int i = 0; i < 3; i++) rv[i] = sg * k * q[1 + i];
}

void spatial_quat_to_euler(const double q[4], double e[3]) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  double w = q[0] / n, x = q[1] / n, y = q[2] / n, z = q[3] / n, sp = 2 * (w * y - z * x);
  e[0] = atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  e[1] = asin(sp > 1 ? 1 : (sp < -1 ? -1 : sp));
  e[2] = atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

void spatial_quat_from_rotvec(const double rv[3], double q[4]) {
  double angle = sqrt(dot3(rv, rv));
  double k = angle > 1e-300 ? sin(0.5 * angle) / angle : 0.5;
  q[0] = cos(0.5 * angle);
  for (int i = 0; i < 3; i++) q[1 + i] = k * rv[i];
}

int spatial_ndof(const Robot *r) { return 6 * r->n_bodies; }

int spatial_dof_rows(const Robot *r, int *rows) {
  static const int plane[3] = {0, 1, 5};
  int n = 0;
  for (int j = 0; j < r->n_bodies; j++)
    for (int k = 0; k < (r->dim == 2 ? 3 : 6); k++) rows[n++] = 6 * j + (r->dim == 2 ? plane[k] : k);
  return n;
}

void spatial_home(const Robot *r, SpatialData *d) {
  memset(d, 0, sizeof *d);
  for (int j = 0; j < r->n_bodies; j++) {
    memcpy(d->p[j], r->body[j].p0, sizeof d->p[j]);
    memcpy(d->q[j], r->body[j].q0, sizeof d->q[j]);
  }
}

int spatial_in_plane(const Robot *r, const SpatialData *d) {
  if (r->dim != 2) return 0;
  for (int j = 0; j < r->n_bodies; j++)
    if (d->p[j][2] != 0 || d->q[j][1] != 0 || d->q[j][2] != 0 || d->v[j][2] != 0 || d->w[j][0] != 0 ||
        d->w[j][1] != 0 || d->a[j][2] != 0 || d->alpha[j][0] != 0 || d->alpha[j][1] != 0)
      return 0;
  return 1;
}

/* eqs (1)–(14) in the plane: the cable loop of spatial_kinematics for a state in z = 0 */
static void kinematics_2d(const Robot *r, SpatialData *d) {
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    double *rA = d->rA[i], *rB = d->rB[i], *A = d->A[i], *B = d->B[i], u[2];
    if (c->anchor == ROBOT_GROUND) {
      rA[0] = rA[1] = 0;
      A[0] = c->A0[0];
      A[1] = c->A0[1];
    } else {
      const double *R = d->R[c->anchor], *p = d->p[c->anchor];
      rA[0] = R[0] * c->A0[0] + R[1] * c->A0[1];
      rA[1] = R[3] * c->A0[0] + R[4] * c->A0[1];
      A[0] = p[0] + rA[0];
      A[1] = p[1] + rA[1];
    }
    const double *R = d->R[c->body], *p = d->p[c->body];
    rB[0] = R[0] * c->B0[0] + R[1] * c->B0[1];
    rB[1] = R[3] * c->B0[0] + R[4] * c->B0[1];
    B[0] = p[0] + rB[0];
    B[1] = p[1] + rB[1];
    rA[2] = rB[2] = A[2] = B[2] = d->S[i][2] = 0;
    u[0] = B[0] - A[0];
    u[1] = B[1] - A[1];
    d->L[i] = sqrt(u[0] * u[0] + u[1] * u[1]);
    d->S[i][0] = u[0] / d->L[i];
    d->S[i][1] = u[1] / d->L[i];
  }
}

/* 3-D eqs (1)–(14), (17)–(18): A = p_a + R_a A0, B = p_b + R_b B0, L S = B - A */
void spatial_kinematics(const Robot *r, SpatialData *d) {
  for (int j = 0; j < r->n_bodies; j++) {
    double *R = d->R[j], RI[9];
    const double *I = r->body[j].inertia;
    spatial_quat_to_rot(d->q[j], R);
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++) RI[3 * i + k] = R[3 * i] * I[k] + R[3 * i + 1] * I[3 + k] + R[3 * i + 2] * I[6 + k];
    for (int i = 0; i < 3; i++)
      for (int k = 0; k < 3; k++)
        d->Iw[j][3 * i + k] = RI[3 * i] * R[3 * k] + RI[3 * i + 1] * R[3 * k + 1] + RI[3 * i + 2] * R[3 * k + 2];
  }
  if (spatial_in_plane(r, d)) {
    kinematics_2d(r, d);
    return;
  }
  for (int i = 0; i < r->n_cables; i++) {   /* in locals, stored once (no store read back) */
    const RobotCable *c = &r->cable[i];
    double rA[3] = {0, 0, 0}, A[3], rB[3], B[3], u[3], S[3];
    if (c->anchor == ROBOT_GROUND) {
      for (int k = 0; k < 3; k++) A[k] = c->A0[k];
    } else {
      mat_vec3(d->R[c->anchor], c->A0, rA);
      for (int k = 0; k < 3; k++) A[k] = d->p[c->anchor][k] + rA[k];
    }
    mat_vec3(d->R[c->body], c->B0, rB);
    for (int k = 0; k < 3; k++) {
      B[k] = d->p[c->body][k] + rB[k];
      u[k] = B[k] - A[k];
    }
    double L = sqrt(dot3(u, u));
    for (int k = 0; k < 3; k++) S[k] = u[k] / L;
    memcpy(d->rA[i], rA, sizeof rA);
    memcpy(d->A[i], A, sizeof A);
    memcpy(d->rB[i], rB, sizeof rB);
    memcpy(d->B[i], B, sizeof B);
    memcpy(d->S[i], S, sizeof S);
    d->L[i] = L;
  }
}

/* eqs (15)–(39) in the plane: w = wz e_z, so w x r = wz (-r_y, r_x) and Om = Om_z e_z */
static void velocity_2d(const Robot *r, SpatialData *d) {
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    double *vA = d->vA[i], *vB = d->vB[i], dv[2];
    if (c->anchor == ROBOT_GROUND) {
      vA[0] = vA[1] = 0;
    } else {
      const double *v = d->v[c->anchor], wz = d->w[c->anchor][2], *rA = d->rA[i];
      vA[0] = v[0] + -(wz * rA[1]);
      vA[1] = v[1] + wz * rA[0];
    }
    const double *v = d->v[c->body], wz = d->w[c->body][2], *rB = d->rB[i], *S = d->S[i];
    vB[0] = v[0] + -(wz * rB[1]);
    vB[1] = v[1] + wz * rB[0];
    vA[2] = vB[2] = d->Om[i][0] = d->Om[i][1] = 0;
    dv[0] = vB[0] - vA[0];
    dv[1] = vB[1] - vA[1];
    d->Ld[i] = S[0] * dv[0] + S[1] * dv[1];
    d->Om[i][2] = (S[0] * dv[1] - S[1] * dv[0]) / d->L[i];
  }
}

/* 3-D eqs (15)–(39): v_X = v + w x r_X, Ld = S.(vB - vA), Om = S x (vB - vA) / L (the rate of
 * S is Om x S; the cable has no inertia about its own axis, so only Om across it counts) */
void spatial_velocity(const Robot *r, SpatialData *d) {
  if (spatial_in_plane(r, d)) {
    velocity_2d(r, d);
    return;
  }
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    double wx[3], dv[3];
    if (c->anchor == ROBOT_GROUND) {
      memset(d->vA[i], 0, sizeof d->vA[i]);
    } else {
      cross3(d->w[c->anchor], d->rA[i], wx);
      for (int k = 0; k < 3; k++) d->vA[i][k] = d->v[c->anchor][k] + wx[k];
    }
    cross3(d->w[c->body], d->rB[i], wx);
    for (int k = 0; k < 3; k++) {
      d->vB[i][k] = d->v[c->body][k] + wx[k];
      dv[k] = d->vB[i][k] - d->vA[i][k];
    }
    d->Ld[i] = dot3(d->S[i], dv);
    cross3(d->S[i], dv, d->Om[i]);
    for (int k = 0; k < 3; k++) d->Om[i][k] /= d->L[i];
  }
}

/* eq (37) in 3-D: column i = [S; rB x S] on the attached body, [-S; -rA x S] on the anchor;
 * entry (row a, cable i) at W[a * rs + i * cs] */
static void wrench_fill(const Robot *r, const SpatialData *d, double *W, size_t rs, size_t cs) {
  int n = spatial_ndof(r), nc = r->n_cables;
  memset(W, 0, sizeof(double) * (size_t)n * (size_t)nc);
  if (spatial_in_plane(r, d)) {   /* rows x, y and the moment about z */
    for (int i = 0; i < nc; i++) {
      const RobotCable *c = &r->cable[i];
      const double *S = d->S[i], *rB = d->rB[i], *rA = d->rA[i];
      double *col = W + (size_t)i * cs, *b = col + (size_t)(6 * c->body) * rs;
      b[0] = S[0];
      b[rs] = S[1];
      b[5 * rs] = rB[0] * S[1] - rB[1] * S[0];
      if (c->anchor == ROBOT_GROUND) continue;
      double *a = col + (size_t)(6 * c->anchor) * rs;
      a[0] -= S[0];
      a[rs] -= S[1];
      a[5 * rs] -= rA[0] * S[1] - rA[1] * S[0];
    }
    return;
  }
  for (int i = 0; i < nc; i++) {
    const RobotCable *c = &r->cable[i];
    double m[3], *col = W + (size_t)i * cs, *b = col + (size_t)(6 * c->body) * rs;
    cross3(d->rB[i], d->S[i], m);
    for (int k = 0; k < 3; k++) {
      b[k * rs] = d->S[i][k];
      b[(3 + k) * rs] = m[k];
    }
    if (c->anchor == ROBOT_GROUND) continue;
    double *a = col + (size_t)(6 * c->anchor) * rs;
    cross3(d->rA[i], d->S[i], m);
    for (int k = 0; k < 3; k++) {
      a[k * rs] -= d->S[i][k];
      a[(3 + k) * rs] -= m[k];
    }
  }
}

void spatial_wrench_matrix(const Robot *r, const SpatialData *d, double *W) { wrench_fill(r, d, W, (size_t)r->n_cables, 1); }

void spatial_wrench_columns(const Robot *r, const SpatialData *d, double *Wt) {
  wrench_fill(r, d, Wt, 1, (size_t)spatial_ndof(r));
}
