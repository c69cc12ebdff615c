/* Linearized closed loop and its eigenvalues (`mmsim run --eigen`): the generic simulator's
 * linearization (ssim_linearize: winch states included) at the start state, LAPACK dgeev on the
 * state matrix; a planar short-form scenario is read into the body-named one first (cli_run.c). */
#include "cli/eigen.h"
#include "cli/summary.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>


/* roots of a s^2 + b s + c, the one of smaller modulus first */
static void quadratic_roots(double a, double b, double c, double re[2], double im[2]) {
  double disc = b * b - 4 * a * c;
  if (disc >= 0) {
    /* the stable form: no cancellation in the small root when b^2 >> 4ac */
    double qv = -0.5 * (b + copysign(sqrt(disc), b));
    double r1 = qv / a, r2 = qv != 0 ? c / qv : 0;
    re[0] = fabs(r1) < fabs(r2) ? r1 : r2;
    re[1] = fabs(r1) < fabs(r2) ? r2 : r1;
    im[0] = im[1] = 0;
  } else {
    re[0] = re[1] = -b / (2 * a);
    im[0] = sqrt(-disc) / (2 * a);
    im[1] = -im[0];
  }
}

/* the eigenvalues of out->A (2 n_axes square), sorted, the stiffness ratio, and the per-axis
 * damping and roots from mass, kp, kd */
static int finish(EigenReport *out, char *err, size_t errlen) {
  int m = out->n_states;
  double *Acm = malloc(sizeof(double) * (size_t)m * (size_t)m), vl[1], vr[1];
  if (!Acm) return snprintf(err, errlen, "eigen: out of memory"), -1;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) Acm[i + m * j] = out->A[m * i + j];
  int info = LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', m, Acm, m, out->re, out->im, vl, 1, vr, 1);
  free(Acm);
  if (info != 0) return snprintf(err, errlen, "eigen: dgeev failed"), -1;
  /* sort by modulus (insertion sort), then by imaginary part for determinism */
  for (int i = 1; i < m; i++) {
    double r = out->re[i], im = out->im[i], mod = hypot(r, im);
    int k = i - 1;
    while (k >= 0 && (hypot(out->re[k], out->im[k]) > mod ||
                      (hypot(out->re[k], out->im[k]) == mod && out->im[k] < im))) {
      out->re[k + 1] = out->re[k];
      out->im[k + 1] = out->im[k];
      k--;
    }
    out->re[k + 1] = r;
    out->im[k + 1] = im;
  }
  double lo = hypot(out->re[0], out->im[0]), hi = hypot(out->re[m - 1], out->im[m - 1]);
  out->stiffness_ratio = lo > 0 ? hi / lo : INFINITY;
  for (int k = 0; k < out->n_axes; k++) {
    out->zeta[k] = out->kp[k] > 0 ? out->kd[k] / (2 * sqrt(out->kp[k] * out->mass[k])) : INFINITY;
    quadratic_roots(out->mass[k], out->kd[k], out->kp[k], out->root_re[k], out->root_im[k]);
  }
  return 0;
}

int eigen_closed_loop_spatial(const SpatialDef *def, EigenReport *out, char *err, size_t errlen) {
  static const char *const axis3[6] = {"x", "y", "z", "rx", "ry", "rz"}, *const axis2[3] = {"x", "y", "angle"};
  const Robot *r = &def->robot;
  int rows[ROBOT_MAX_DOF], dof = r->dim == 2 ? 3 : 6;
  SsimLinear *lin = malloc(sizeof *lin);
  memset(out, 0, sizeof *out);
  if (!lin) return snprintf(err, errlen, "out of memory"), -1;
  out->n_axes = spatial_dof_rows(r, rows);
  if (ssim_linearize(def, lin, err, errlen)) return free(lin), -1;
  out->n_winch = lin->n_winch;
  out->n_states = 2 * out->n_axes + lin->n_winch;
  memcpy(out->A, lin->A, sizeof(double) * (size_t)out->n_states * (size_t)out->n_states);
  for (int k = 0; k < lin->n_winch; k++) out->winch_cable[k] = lin->winch_cable[k], out->winch_tau[k] = lin->winch_tau[k];
  for (int k = 0; k < out->n_axes; k++) {
    int j = k / dof, c = rows[k] - 6 * j;
    snprintf(out->axis[k], sizeof out->axis[k], "%s.%s", r->body[j].name, dof == 3 ? axis2[k % 3] : axis3[c]);
    out->q[k] = lin->pose[k];
    out->mass[k] = lin->mass[k];
    out->kp[k] = def->gains[j].kp[c];
    out->kd[k] = def->gains[j].kd[c];
  }
  free(lin);
  return finish(out, err, errlen);
}

int eigen_write_json(const EigenReport *r, const char *scenario, FILE *f) {
  int m = r->n_states;
  fputs("{\n  \"scenario\": ", f);
  summary_put_string(f, scenario);
  fputs(",\n  \"pose\": [", f);
  for (int k = 0; k < r->n_axes; k++) {
    if (k) fputs(", ", f);
    summary_put_number(f, r->q[k]);
  }
  fputs("],\n  \"eigenvalues\": [", f);
  for (int i = 0; i < m; i++) {
    fprintf(f, "%s\n    {\"re\": ", i ? "," : "");
    summary_put_number(f, r->re[i]);
    fputs(", \"im\": ", f);
    summary_put_number(f, r->im[i]);
    fputs("}", f);
  }
  fputs("\n  ],\n  \"winches\": [", f);
  for (int k = 0; k < r->n_winch; k++) {
    fprintf(f, "%s{\"cable\": %d, \"tau_N\": ", k ? ", " : "", r->winch_cable[k]);
    summary_put_number(f, r->winch_tau[k]);
    fputs("}", f);
  }
  fputs("],\n  \"stiffness_ratio\": ", f);
  summary_put_number(f, r->stiffness_ratio);
  fputs(",\n  \"axes\": [", f);
  for (int k = 0; k < r->n_axes; k++) {
    fprintf(f, "%s\n    {\"axis\": ", k ? "," : "");
    summary_put_string(f, r->axis[k]);
    fputs(", \"mass\": ", f);
    summary_put_number(f, r->mass[k]);
    fputs(", \"kp\": ", f);
    summary_put_number(f, r->kp[k]);
    fputs(", \"kd\": ", f);
    summary_put_number(f, r->kd[k]);
    fputs(", \"zeta\": ", f);
    summary_put_number(f, r->zeta[k]);
    fputs(", \"roots\": [", f);
    for (int j = 0; j < 2; j++) {
      fputs(j ? ", {\"re\": " : "{\"re\": ", f);
      summary_put_number(f, r->root_re[k][j]);
      fputs(", \"im\": ", f);
      summary_put_number(f, r->root_im[k][j]);
      fputs("}", f);
    }
    fputs("]}", f);
  }
  fputs("\n  ]\n}\n", f);
  return ferror(f) ? -1 : 0;
}
