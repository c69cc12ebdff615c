/* Linearized closed loop and its eigenvalues (`mmsim run --eigen`): the simulator's
 * linearization (sim_linearize) at the start state, LAPACK dgeev on the 12x12 state matrix. */
#include "cli/eigen.h"

#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "model/model.h"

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

int eigen_closed_loop(const SimDef *def, EigenReport *out, char *err, size_t errlen) {
  double Acm[144], wr[12], wi[12], vl[1], vr[1], Mass[36], bias[6];
  memset(out, 0, sizeof *out);
  /* the simulator's own linearization at its start state (sim_linearize) */
  Sim *s = sim_create(def, err, errlen);
  if (!s) return -1;
  int rc = sim_linearize(s, out->A);
  memcpy(out->q, sim_frame(s)->q, sizeof out->q);
  sim_destroy(s);
  if (rc != 0) {
    snprintf(err, errlen, "eigen: the start pose is outside the workspace");
    return -1;
  }
  Model m;
  ModelData d;
  memset(&d, 0, sizeof d);
  model_init(&m, &def->params);
  memcpy(d.q, out->q, sizeof d.q);
  model_kinematics(&m, &d);
  model_velocity(&m, &d);
  model_mass_bias(&m, &d, Mass, bias);
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) Acm[i + 12 * j] = out->A[12 * i + j];
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', 12, Acm, 12, wr, wi, vl, 1, vr, 1) != 0) {
    snprintf(err, errlen, "eigen: dgeev failed");
    return -1;
  }
  /* sort by modulus (insertion sort on 12 values), then by imaginary part for determinism */
  for (int i = 0; i < 12; i++) {
    out->re[i] = wr[i];
    out->im[i] = wi[i];
  }
  for (int i = 1; i < 12; i++) {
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
  double lo = hypot(out->re[0], out->im[0]), hi = hypot(out->re[11], out->im[11]);
  out->stiffness_ratio = lo > 0 ? hi / lo : INFINITY;

  for (int k = 0; k < 6; k++) {
    const Gains *g = &def->gains[k / 3];
    out->mass[k] = Mass[7 * k];
    out->kp[k] = g->kp[k % 3];
    out->kd[k] = g->kd[k % 3];
    out->zeta[k] = out->kp[k] > 0 ? out->kd[k] / (2 * sqrt(out->kp[k] * out->mass[k])) : INFINITY;
    quadratic_roots(out->mass[k], out->kd[k], out->kp[k], out->root_re[k], out->root_im[k]);
  }
  return 0;
}

/* name as a JSON string: quotes, backslashes and control characters escaped */
static void put_string(FILE *f, const char *name) {
  fputc('"', f);
  for (const unsigned char *c = (const unsigned char *)name; *c; c++) {
    if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
    else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
    else fputc(*c, f);
  }
  fputc('"', f);
}

static void put(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.9g", v);
  else fputs("null", f);
}

int eigen_write_json(const EigenReport *r, const char *scenario, FILE *f) {
  static const char *const axis[6] = {"macro.x", "macro.y", "macro.phi", "micro.x", "micro.y", "micro.psi"};
  fputs("{\n  \"scenario\": ", f);
  put_string(f, scenario);
  fputs(",\n  \"pose\": [", f);
  for (int k = 0; k < 6; k++) {
    if (k) fputs(", ", f);
    put(f, r->q[k]);
  }
  fputs("],\n  \"eigenvalues\": [", f);
  for (int i = 0; i < 12; i++) {
    fprintf(f, "%s\n    {\"re\": ", i ? "," : "");
    put(f, r->re[i]);
    fputs(", \"im\": ", f);
    put(f, r->im[i]);
    fputs("}", f);
  }
  fputs("\n  ],\n  \"stiffness_ratio\": ", f);
  put(f, r->stiffness_ratio);
  fputs(",\n  \"axes\": [", f);
  for (int k = 0; k < 6; k++) {
    fprintf(f, "%s\n    {\"axis\": \"%s\", \"mass\": ", k ? "," : "", axis[k]);
    put(f, r->mass[k]);
    fputs(", \"kp\": ", f);
    put(f, r->kp[k]);
    fputs(", \"kd\": ", f);
    put(f, r->kd[k]);
    fputs(", \"zeta\": ", f);
    put(f, r->zeta[k]);
    fputs(", \"roots\": [", f);
    for (int j = 0; j < 2; j++) {
      fputs(j ? ", {\"re\": " : "{\"re\": ", f);
      put(f, r->root_re[k][j]);
      fputs(", \"im\": ", f);
      put(f, r->root_im[k][j]);
      fputs("}", f);
    }
    fputs("]}", f);
  }
  fputs("\n  ]\n}\n", f);
  return ferror(f) ? -1 : 0;
}
