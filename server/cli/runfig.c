/* The figures of `mmsim run` from its run.csv rows: Figs 16-18 of the paper (tracking, tracking
 * errors, actuator forces and disturbances) as SVG, at most PLOT_POINTS points per line. */
#include "cli/runfig.h"
#include "cli/svg.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PLOT_POINTS 4000            /* at most this many points per figure line */

/* CSV columns, in order (runcsv.h) */
enum {
  C_T = RUNCSV_T, C_X = RUNCSV_X, C_XD = RUNCSV_XD, C_MX = RUNCSV_MX, C_MXD = RUNCSV_MXD,
  C_TAU_A = RUNCSV_TAU_A, C_TAU_a = RUNCSV_TAU_a, C_FD = RUNCSV_FD, C_Fd = RUNCSV_Fd,
  N_COL = RUNCSV_NCOL
};

/* extra plot columns after the CSV ones: errors macro x, y (mm), phi (deg), micro the same */
enum { P_ERR = N_COL, P_COL = N_COL + 6 };

static int add(SvgPlot *p, const char *label, const double *t, const double *P, size_t m, int col,
               SvgStyle style) {
  return svg_series_stride(p, label, t, P + col, m, P_COL, style);
}

/* write the figure p to dir/name and free p; 0 ok */
static int save(SvgPlot *p, const char *dir, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return svg_plot_save(p, "t (s)", path);
}

int runfig_write(const char *dir, const double *rows, long n) {
  long stride = (n + PLOT_POINTS - 1) / PLOT_POINTS;
  size_t m = (size_t)((n + stride - 1) / stride);
  double *t = malloc(m * sizeof *t), *P = malloc(m * P_COL * sizeof *P);
  int rc = 0;
  if (!t || !P) goto fail;
  for (size_t i = 0; i < m; i++) {
    const double *r = rows + (size_t)stride * i * N_COL;
    double *q = P + i * P_COL;
    memcpy(q, r, N_COL * sizeof *q);
    t[i] = r[C_T];
    for (int k = 0; k < 3; k++) {
      double s = k == 2 ? 1.0 : 1e3;   /* m -> mm; angles are already in degrees */
      q[P_ERR + k] = s * (r[C_XD + k] - r[C_X + k]);
      q[P_ERR + 3 + k] = s * (r[C_MXD + k] - r[C_MX + k]);
    }
  }

  static const char *const pos_label[3] = {"x (m)", "y (m)", "orientation (deg)"};
  static const char *const err_label[3] = {"x error (mm)", "y error (mm)", "orientation error (deg)"};
  static const char *const tau_A_label[4] = {"tau_A1", "tau_A2", "tau_A3", "tau_A4"};
  static const char *const tau_a_label[4] = {"tau_a1", "tau_a2", "tau_a3", "tau_a4"};
  SvgPlot *p = svg_plot_begin("Fig. 16: closed-loop tracking", 3);
  if (!p) goto fail;
  for (int k = 0; k < 3; k++) {
    svg_panel(p, pos_label[k]);
    rc |= add(p, k == 2 ? "desired (phi_d = psi_d)" : "desired", t, P, m, C_XD + k, SVG_SOLID);
    rc |= add(p, "macro X", t, P, m, C_X + k, SVG_DASHED);
    rc |= add(p, "micro x", t, P, m, C_MX + k, SVG_DOTTED);
  }
  rc |= save(p, dir, "fig16_tracking.svg");

  if (!(p = svg_plot_begin("Fig. 17: tracking errors, macro (solid) and micro (dashed)", 3))) goto fail;
  for (int k = 0; k < 3; k++) {
    svg_panel(p, err_label[k]);
    rc |= add(p, "macro", t, P, m, P_ERR + k, SVG_SOLID);
    rc |= add(p, "micro", t, P, m, P_ERR + 3 + k, SVG_DASHED);
  }
  rc |= save(p, dir, "fig17_errors.svg");

  if (!(p = svg_plot_begin("Fig. 18: closed-loop actuator forces", 3))) goto fail;
  svg_panel(p, "tau_A (N)");
  for (int i = 0; i < 4; i++) rc |= add(p, tau_A_label[i], t, P, m, C_TAU_A + i, SVG_SOLID);
  svg_panel(p, "tau_a (N)");
  for (int i = 0; i < 4; i++) rc |= add(p, tau_a_label[i], t, P, m, C_TAU_a + i, SVG_SOLID);
  svg_panel(p, "disturbance (N)");
  rc |= add(p, "F_Dx (macro)", t, P, m, C_FD, SVG_SOLID);
  rc |= add(p, "F_Dy (macro)", t, P, m, C_FD + 1, SVG_SOLID);
  rc |= add(p, "F_dx (micro)", t, P, m, C_Fd, SVG_DASHED);
  rc |= add(p, "F_dy (micro)", t, P, m, C_Fd + 1, SVG_DASHED);
  rc |= save(p, dir, "fig18_actuator_forces.svg");
  free(t);
  free(P);
  return rc ? -1 : 0;
fail:
  free(t);
  free(P);
  return -1;
}
