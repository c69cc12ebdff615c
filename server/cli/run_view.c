/* The outputs of a run in the short form's view or the body-named one (run_view.h). */
#include "cli/run_view.h"

#include "cli/cli.h"
#include "cli/cli_catenary.h"
#include "cli/runcsv.h"
#include "cli/runfig.h"
#include "cli/spatial_csv.h"
#include "cli/svg.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

static FILE *open_out(const char *dir, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "mmsim run: cannot write '%s': %s\n", path, strerror(errno));
  return f;
}

int run_view_open(RunView *v, int short_form, const Robot *r, const char *dir, long keep) {
  size_t n = (size_t)keep, nb = (size_t)r->n_bodies, nc = (size_t)r->n_cables;
  memset(v, 0, sizeof *v);
  v->short_form = short_form;
  v->r = r;
  v->n = keep;
  /* the kept rows in one block: the short form's rows, or the body-named arrays */
  size_t per_row = short_form ? RUNCSV_NCOL : 1 + 2 * nb + 2 * nc;
  if (keep > 0 && !(v->rows = malloc(sizeof *v->rows * n * per_row))) {
    fprintf(stderr, "mmsim run: out of memory for %ld samples\n", keep);
    return -1;
  }
  if (keep > 0 && !short_form) {
    v->t = v->rows;
    v->pe = v->t + n;
    v->re = v->pe + n * nb;
    v->tau = v->re + n * nb;
    v->tb = v->tau + n * nc;
  }
  return (v->csv = open_out(dir, "run.csv")) ? 0 : -1;
}

int run_view_row(void *user, const SpatialFrame *f) {
  RunView *v = user;
  const Robot *r = v->r;
  int keep = v->n > 0;
  if (keep && v->k >= v->n) return -1;
  if (v->acc) srunner_acc_sample(v->acc, r, f);
  if (v->short_form) {
    double row[RUNCSV_NCOL];
    runcsv_row_spatial(r, f, row);
    if (v->written == 0) fputs(runcsv_header, v->csv);
    if (keep) memcpy(v->rows + (size_t)v->k * RUNCSV_NCOL, row, sizeof row);
    if (runcsv_write_row(v->csv, row)) return -1;
  } else {
    if (v->written == 0) cli_spatial_csv_header(v->csv, r);
    size_t nb = (size_t)v->k * (size_t)r->n_bodies, nc = (size_t)v->k * (size_t)r->n_cables;
    cli_spatial_csv_write(v->csv, r, f, keep ? v->pe + nb : NULL, keep ? v->re + nb : NULL);
    if (keep) {
      v->t[v->k] = f->t;
      memcpy(v->tau + nc, f->tau, sizeof(double) * (size_t)r->n_cables);
      for (int i = 0; i < r->n_cables; i++)
        v->tb[nc + i] = r->cable[i].model == ROBOT_CABLE_LUMPED ? f->lump_TB[i] : f->cat[i].T_B;
    }
  }
  v->k += keep;
  v->written++;
  return ferror(v->csv) ? -1 : 0;
}

int run_view_close_csv(RunView *v) {
  int bad = ferror(v->csv);
  bad |= fclose(v->csv) != 0;
  v->csv = NULL;
  return bad ? -1 : 0;
}

/* the body-named figures: errors per body, tensions per body's cables (T_B dashed beside T_A for
 * cables that sag) */
static int spatial_figures(const RunView *v, const char *dir) {
  const Robot *r = v->r;
  size_t n = (size_t)v->k, nb = (size_t)r->n_bodies, nc = (size_t)r->n_cables;
  char path[4200], label[48];
  int rc = 0;
  SvgPlot *p = svg_plot_begin("Spatial tracking errors (3-D distance and rotation angle)", 2);
  if (!p) return -1;
  svg_panel(p, "position error (mm)");
  for (int j = 0; j < r->n_bodies; j++) rc |= svg_series_stride(p, r->body[j].name, v->t, v->pe + j, n, nb, SVG_SOLID);
  svg_panel(p, "rotation error (deg)");
  for (int j = 0; j < r->n_bodies; j++) rc |= svg_series_stride(p, r->body[j].name, v->t, v->re + j, n, nb, SVG_SOLID);
  snprintf(path, sizeof path, "%s/spatial_errors.svg", dir);
  rc |= svg_plot_save(p, "t (s)", path);
  if (!(p = svg_plot_begin("Spatial cable tensions", r->n_bodies))) return -1;
  for (int j = 0; j < r->n_bodies; j++) {
    snprintf(label, sizeof label, "cables of %s (N)", r->body[j].name);
    svg_panel(p, label);
    for (int i = 0; i < r->n_cables; i++)
      if (r->cable[i].body == j) {
        snprintf(label, sizeof label, "tau%d", i);
        rc |= svg_series_stride(p, label, v->t, v->tau + i, n, nc, SVG_SOLID);
        if (r->cable[i].model == ROBOT_CABLE_RIGID) continue;
        snprintf(label, sizeof label, "T_B%d", i);
        rc |= svg_series_stride(p, label, v->t, v->tb + i, n, nc, SVG_DASHED);
      }
  }
  snprintf(path, sizeof path, "%s/spatial_tensions.svg", dir);
  rc |= svg_plot_save(p, "t (s)", path);
  return rc ? -1 : 0;
}

int run_view_figures(const RunView *v, const char *dir) {
  return v->short_form ? runfig_write(dir, v->rows, v->k) : spatial_figures(v, dir);
}

int run_view_summary(const RunView *v, const char *dir, const Summary *s) {
  FILE *js = open_out(dir, "summary.json");
  if (!js) return -1;
  int bad = v->short_form ? summary_write_json(s, js) : catsum_write(js, s, v->r);
  return (fclose(js) != 0 || bad) ? -1 : 0;
}

void run_view_print(const RunView *v, const Summary *s, const char *name) {
  printf("%s: %.9g s simulated in %.3g s (%.0fx real time), %ld steps\n", name, summary_get(s, "duration_s"),
         summary_get(s, "solver.wall_s"), summary_get(s, "solver.realtime_factor"), (long)summary_get(s, "solver.steps"));
  if (v->short_form) {
    printf("  macro error max %.4g mm, %.4g deg; micro %.4g mm, %.4g deg; ratio %.4g\n", summary_get(s, "macro.pos_err_max_mm"),
           summary_get(s, "macro.rot_err_max_deg"), summary_get(s, "micro.pos_err_max_mm"),
           summary_get(s, "micro.rot_err_max_deg"), summary_get(s, "improvement_ratio"));
    printf("  tension peak macro %.5g N, micro %.5g N; saturated %.3g, push %.3g of the samples\n",
           summary_get(s, "macro.tau_peak_N"), summary_get(s, "micro.tau_peak_N"), summary_get(s, "saturated_fraction"),
           summary_get(s, "push_fraction"));
  } else {   /* every body by name (the run keys bodies.*), then the ratio of bodies 0 and 1 */
    const char *keys[4] = {"bodies.pos_err_max_mm", "bodies.rot_err_max_deg", "bodies.tau_min_N", "bodies.tau_peak_N"};
    double x[4];
    for (int j = 0; j < v->r->n_bodies; j++) {
      for (int k = 0; k < 4; k++) x[k] = summary_run_get(s, keys[k], j);
      printf("  %s error max %.4g mm, %.4g deg; tension min %.5g N, peak %.5g N\n", v->r->body[j].name, x[0], x[1], x[2], x[3]);
    }
    printf("  ratio %.4g; |q| drift %.3g\n", summary_get(s, "improvement_ratio"), summary_get(s, "solver.quat_norm_drift_max"));
  }
  summary_print_warnings(s, stdout);
}

void run_view_free(RunView *v) {
  if (v->csv) fclose(v->csv);
  free(v->rows);
  memset(v, 0, sizeof *v);
}
