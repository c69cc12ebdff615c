/* The short form's view of the generic model at one state: the paper's stage results (eqs 9-50,
 * 89) read off the generic model's rows x, y, moment about z of bodies 0 and 1. */
#include "sim/short_eval.h"

#include <math.h>
#include <string.h>

static const int plane[MODEL_NQ] = {0, 1, 5, 6, 7, 11};   /* rows x, y, moment z of bodies 0, 1 */

void short_eval_state(const double q[MODEL_NQ], const double qd[MODEL_NQ], const double qdd[MODEL_NQ], SpatialData *d) {
  memset(d, 0, sizeof *d);
  for (int j = 0; j < 2; j++) {
    const double *x = q + 3 * j, *v = qd + 3 * j, *a = qdd + 3 * j;
    d->p[j][0] = x[0];
    d->p[j][1] = x[1];
    d->q[j][0] = cos(0.5 * x[2]);
    d->q[j][3] = sin(0.5 * x[2]);
    d->v[j][0] = v[0];
    d->v[j][1] = v[1];
    d->w[j][2] = v[2];
    d->a[j][0] = a[0];
    d->a[j][1] = a[1];
    d->alpha[j][2] = a[2];
  }
}

/* cable i's angular acceleration about z: d/dt of Om = S x (vB - vA) / L is
 * S x (aB - aA) / L - 2 Ld Om / L (eqs 43, 48 in vector form) */
static double angular_acc(const SpatialData *d, int i) {
  const double *S = d->S[i];
  double dx = d->aB[i][0] - d->aA[i][0], dy = d->aB[i][1] - d->aA[i][1];
  return ((S[0] * dy - S[1] * dx) - 2.0 * d->Ld[i] * d->Om[i][2]) / d->L[i];
}

void short_eval(const Robot *r, const double q[MODEL_NQ], const double qd[MODEL_NQ], const double qdd[MODEL_NQ],
                const double tau[MODEL_NT], const double F_D[3], const double F_d[3], SpatialData *sd, ShortEval *out) {
  double F[12] = {0}, res[12], M[144], h[12], W[12 * MODEL_NT];
  ModelData *md = &out->d;
  memset(out, 0, sizeof *out);
  memcpy(md->q, q, sizeof md->q);
  memcpy(md->qd, qd, sizeof md->qd);
  memcpy(md->qdd, qdd, sizeof md->qdd);
  for (int k = 0; k < 3; k++) {
    F[plane[k]] = F_D ? F_D[k] : 0.0;
    F[plane[3 + k]] = F_d ? F_d[k] : 0.0;
  }
  short_eval_state(q, qd, qdd, sd);
  spatial_kinematics(r, sd);
  spatial_velocity(r, sd);
  spatial_residual(r, sd, tau, F, res);
  spatial_mass_bias(r, sd, M, h);
  spatial_wrench_matrix(r, sd, W);
  for (int i = 0; i < MODEL_NC; i++) {
    int c = MODEL_NC + i;   /* the micro cable of the same index */
    for (int k = 0; k < 2; k++) {
      md->B[i][k] = sd->B[i][k];
      md->a[i][k] = sd->A[c][k];
      md->b[i][k] = sd->B[c][k];
      md->S[i][k] = sd->S[i][k];
      md->s[i][k] = sd->S[c][k];
    }
    md->L[i] = sd->L[i];
    md->l[i] = sd->L[c];
    out->alpha[i] = atan2(sd->S[i][1], sd->S[i][0]);
    out->beta[i] = atan2(sd->S[c][1], sd->S[c][0]);
    md->Ld[i] = sd->Ld[i];
    md->ld[i] = sd->Ld[c];
    md->alphad[i] = sd->Om[i][2];
    md->betad[i] = sd->Om[c][2];
    md->Ldd[i] = sd->Ldd[i];
    md->ldd[i] = sd->Ldd[c];
    md->alphadd[i] = angular_acc(sd, i);
    md->betadd[i] = angular_acc(sd, c);
  }
  /* J_t = W^T on the plane's rows; eq (37): J_t = [J_M 0; -J_Mm J_m] */
  for (int i = 0; i < MODEL_NT; i++)
    for (int a = 0; a < MODEL_NQ; a++) out->J_t[MODEL_NQ * i + a] = W[MODEL_NT * plane[a] + i];
  for (int i = 0; i < MODEL_NC; i++)
    for (int k = 0; k < 3; k++) {
      md->J_M[i][k] = out->J_t[MODEL_NQ * i + k];
      md->J_m[i][k] = out->J_t[MODEL_NQ * (MODEL_NC + i) + 3 + k];
      md->J_Mm[i][k] = 0.0 - out->J_t[MODEL_NQ * (MODEL_NC + i) + k];   /* no -0 */
    }
  for (int a = 0; a < MODEL_NQ; a++) {
    out->residual[a] = res[plane[a]];
    out->bias[a] = h[plane[a]];
    for (int b = 0; b < MODEL_NQ; b++) out->mass[MODEL_NQ * a + b] = M[12 * plane[a] + plane[b]];
  }
}
