/* inverse.csv, summary.json and Figs 9-14 of `mmsim inverse` (paper §5.1) from the generic
 * study; the short form's names are the paper's (docs/inverse.md). */
#include "cli/inverse_out.h"
#include "cli/svg.h"
#include "codec/codec.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ROW(field) offsetof(InverseSample, field)

/* ---- csv ---------------------------------------------------------------------------------- */

/* the short form's column groups: the order first, then what Figs 11–14 also need;
 * rows (n 3: x, y, angle of body first / 3) or cables (n 4 from first) */
typedef struct Column {
  const char *name;     /* prefix of the column names */
  size_t field;         /* of the values in InverseSample */
  int first, n;
  const char *angle;    /* name of the third of 3: phi, psi, or tau for a disturbance */
} Column;

static const Column columns[] = {
  {"F_M", ROW(F_t), 0, 3, "phi"},          {"F_M_nolimb", ROW(F_t_rigid), 0, 3, "phi"},
  {"F_m", ROW(F_t), 3, 3, "psi"},          {"tau_A", ROW(tau), 0, 4, NULL},
  {"tau_A_nolimb", ROW(tau_rigid), 0, 4, NULL}, {"tau_a", ROW(tau), 4, 4, NULL},
  {"F_D", ROW(F_ext), 0, 3, "tau"},        {"F_d", ROW(F_ext), 3, 3, "tau"},
  {"F_m_nolimb", ROW(F_t_rigid), 3, 3, "psi"}, {"tau_a_nolimb", ROW(tau_rigid), 4, 4, NULL},
  {"F_M_dist", ROW(F_t_dist), 0, 3, "phi"}, {"F_m_dist", ROW(F_t_dist), 3, 3, "psi"},
  {"tau_A_dist", ROW(tau_dist), 0, 4, NULL}, {"tau_a_dist", ROW(tau_dist), 4, 4, NULL},
};
#define N_COLUMNS ((int)(sizeof columns / sizeof columns[0]))

static const double *field(const InverseSample *s, size_t off) {
  return (const double *)((const char *)s + off);
}

static void csv_short(FILE *f, const InverseOut *o) {
  fputs("t_s", f);
  for (int c = 0; c < N_COLUMNS; c++) {
    const Column *col = &columns[c];
    if (col->n == 3) fprintf(f, ",%s_x_N,%s_y_N,%s_%s_Nm", col->name, col->name, col->name, col->angle);
    else
      for (int i = 0; i < 4; i++) fprintf(f, ",%s%d_N", col->name, i + 1);
  }
  fputc('\n', f);
  for (long k = 0; k < o->n; k++) {
    fprintf(f, "%.9g", o->s[k].t);
    for (int c = 0; c < N_COLUMNS; c++) {
      const double *v = field(&o->s[k], columns[c].field) + columns[c].first;
      for (int i = 0; i < columns[c].n; i++) fprintf(f, ",%.9g", v[i]);
    }
    fputc('\n', f);
  }
}

/* the robot's names: t_s, <body>.F_t<k> per row, tau<i>_N, tau<i>_dist_N */
static void csv_robot(FILE *f, const InverseOut *o) {
  const Robot *r = &o->inv->def->robot;
  int nk = o->inv->per_body, na = o->inv->n_rows, nc = r->n_cables;
  fputs("t_s", f);
  for (int j = 0; j < r->n_bodies; j++)
    for (int k = 0; k < nk; k++) fprintf(f, ",%s.F_t%d", r->body[j].name, k);
  for (int i = 0; i < nc; i++) fprintf(f, ",tau%d_N", i);
  for (int i = 0; i < nc; i++) fprintf(f, ",tau%d_dist_N", i);
  fputc('\n', f);
  for (long k = 0; k < o->n; k++) {
    const InverseSample *s = &o->s[k];
    fprintf(f, "%.15g", s->t);
    for (int a = 0; a < na; a++) fprintf(f, ",%.15g", s->F_t[a]);
    for (int i = 0; i < nc; i++) fprintf(f, ",%.15g", s->tau[i]);
    for (int i = 0; i < nc; i++) fprintf(f, ",%.15g", s->tau_dist[i]);
    fputc('\n', f);
  }
}

int inverse_out_csv(const InverseOut *o, const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/inverse.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f) return fprintf(stderr, "mmsim inverse: cannot write '%s': %s\n", path, strerror(errno)), -1;
  if (o->short_form) csv_short(f, o);
  else csv_robot(f, o);
  if (ferror(f) | fclose(f)) return fprintf(stderr, "mmsim inverse: cannot write '%s'\n", path), -1;
  return 0;
}

/* ---- summary ------------------------------------------------------------------------------ */

/* adds key: [n numbers] (null where not finite) to obj; 0 ok, -1 out of memory */
static int add_numbers(cJSON *obj, const char *key, const double *v, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++) {
    cJSON *x = isfinite(v[i]) ? cJSON_CreateNumber(v[i]) : cJSON_CreateNull();
    if (!x || !cJSON_AddItemToArray(a, x)) {
      cJSON_Delete(x);
      cJSON_Delete(a);
      return -1;
    }
  }
  if (!a || !cJSON_AddItemToObject(obj, key, a)) {
    cJSON_Delete(a);
    return -1;
  }
  return 0;
}

/* adds key: v (null if not finite) to obj; 0 ok, -1 out of memory */
static int add_number(cJSON *obj, const char *key, double v) {
  return (isfinite(v) ? cJSON_AddNumberToObject(obj, key, v) : cJSON_AddNullToObject(obj, key)) ? 0 : -1;
}

/* the cables attached to body j, in the robot's order: their count */
static int body_cables(const Robot *r, int j, int *idx) {
  int m = 0;
  for (int i = 0; i < r->n_cables; i++)
    if (r->cable[i].body == j) idx[m++] = i;
  return m;
}

/* v[idx[k]] for k < m into out */
static const double *pick(const double *v, const int *idx, int m, double *out) {
  for (int k = 0; k < m; k++) out[k] = v[idx[k]];
  return out;
}

/* body j's figures into ob: its rows' peaks and limb share, its cables' peak tensions and names,
 * and under "disturbance" the same with the disturbance; 0 ok, -1 out of memory */
static int body_json(const InverseOut *o, int j, cJSON *ob) {
  const InverseStudy *st = o->st;
  const Robot *r = &o->inv->def->robot;
  int nk = o->inv->per_body, idx[ROBOT_MAX_CABLES], m = body_cables(r, j, idx);
  double buf[ROBOT_MAX_CABLES];
  cJSON *names = cJSON_AddArrayToObject(ob, "cables"), *d;
  for (int k = 0; k < m; k++)
    if (!names || !cJSON_AddItemToArray(names, cJSON_CreateString(r->cable[idx[k]].name))) return -1;
  return add_numbers(ob, "F_peak", st->F_peak + nk * j, nk) || add_numbers(ob, "F_peak_no_limb", st->F_peak_no_limb + nk * j, nk) ||
                 add_numbers(ob, "limb_share", st->limb_share + nk * j, nk) ||
                 add_numbers(ob, "tau_peak", pick(st->tau_peak, idx, m, buf), m) ||
                 add_numbers(ob, "tau_peak_no_limb", pick(st->tau_peak_no_limb, idx, m, buf), m) ||
                 !(d = cJSON_AddObjectToObject(ob, "disturbance")) || add_numbers(d, "F_peak", st->F_peak_dist + nk * j, nk) ||
                 add_numbers(d, "share", st->dist_share + nk * j, nk) ||
                 add_numbers(d, "tau_peak", pick(st->tau_peak_dist, idx, m, buf), m)
             ? -1
             : 0;
}

/* the keys of issue 3 (docs/inverse.md), all without disturbance except under "disturbance";
 * body 0 is "macro", body 1 "micro"; a body-named scenario adds every body's figures under
 * "bodies" by name (a chain's third body too) */
static cJSON *summary_json(const InverseOut *o) {
  static const char *const stage_key[2] = {"macro", "micro"};
  const Inverse *inv = o->inv;
  const InverseStudy *st = o->st;
  const Robot *r = &inv->def->robot;
  int nk = inv->per_body, ns = r->n_bodies < 2 ? 1 : 2, idx[ROBOT_MAX_CABLES], m;
  double buf[ROBOT_MAX_CABLES];
  cJSON *root = cJSON_CreateObject(), *ob;
  if (!root || !cJSON_AddStringToObject(root, "scenario", inv->def->name) ||
      !cJSON_AddNumberToObject(root, "samples", (double)st->n) || !cJSON_AddNumberToObject(root, "rate_hz", o->rate) ||
      !cJSON_AddNumberToObject(root, "duration_s", inv->def->duration))
    goto fail;
  for (int j = 0; j < ns; j++) {
    m = body_cables(r, j, idx);
    if (!(ob = cJSON_AddObjectToObject(root, stage_key[j])) || add_numbers(ob, "F_peak", st->F_peak + nk * j, nk) ||
        add_numbers(ob, "F_peak_no_limb", st->F_peak_no_limb + nk * j, nk) ||
        add_numbers(ob, "limb_share", st->limb_share + nk * j, nk) ||
        add_numbers(ob, "tau_peak", pick(st->tau_peak, idx, m, buf), m) ||
        add_numbers(ob, "tau_peak_no_limb", pick(st->tau_peak_no_limb, idx, m, buf), m))
      goto fail;
    if (!o->short_form) {   // the cables of tau_peak, by name
      cJSON *names = cJSON_AddArrayToObject(ob, "cables");
      for (int k = 0; k < m; k++)
        if (!names || !cJSON_AddItemToArray(names, cJSON_CreateString(r->cable[idx[k]].name))) goto fail;
    }
  }
  // the disturbance acts on the macro platform in the paper: its keys are body 0's figures
  m = body_cables(r, 0, idx);
  if (!(ob = cJSON_AddObjectToObject(root, "disturbance")) || add_numbers(ob, "F_peak", st->F_peak_dist, nk) ||
      add_numbers(ob, "share", st->dist_share, nk) || add_numbers(ob, "tau_peak", pick(st->tau_peak_dist, idx, m, buf), m))
    goto fail;
  if (ns == 2) {
    m = body_cables(r, 1, idx);
    if (add_numbers(ob, "micro_F_peak", st->F_peak_dist + nk, nk) || add_numbers(ob, "micro_share", st->dist_share + nk, nk) ||
        add_numbers(ob, "micro_tau_peak", pick(st->tau_peak_dist, idx, m, buf), m))
      goto fail;
  }
  if (add_number(ob, "push_fraction", st->push_fraction_dist) || add_number(root, "push_fraction", st->push_fraction) ||
      add_number(root, "svd_fallbacks", (double)st->svd_used))
    goto fail;
  if (!o->short_form) {
    cJSON *bodies = cJSON_AddObjectToObject(root, "bodies");
    for (int j = 0; j < r->n_bodies; j++)
      if (!bodies || !(ob = cJSON_AddObjectToObject(bodies, r->body[j].name)) || body_json(o, j, ob)) goto fail;
  }
  return root;
fail:
  cJSON_Delete(root);
  return NULL;
}

int inverse_out_summary(const InverseOut *o, const char *dir) {
  char path[4200], err[4400];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  /* codec_write_new_file takes the object, and reports NULL as out of memory */
  if (codec_write_new_file(path, summary_json(o), err, sizeof err)) return fprintf(stderr, "mmsim inverse: %s\n", err), -1;
  return 0;
}

/* ---- figures ------------------------------------------------------------------------------ */

typedef struct Line {
  size_t field;         /* of the values in InverseSample */
  double sign;          /* +1, or -1 to plot the opposite */
  const char *label;
  SvgStyle style;
} Line;

/* one panel per index idx[0..n_panels-1] of the lines' fields; -1 on failure */
static int figure(const InverseOut *o, const char *dir, int fig, const char *title, const int *idx, int n_panels,
                  char (*ylabels)[64], const Line *lines, int n_lines, double *t, double *buf) {
  char path[4200];
  SvgPlot *p = svg_plot_begin(title, n_panels);
  if (!p) return -1;
  for (int j = 0; j < n_panels; j++) {
    svg_panel(p, ylabels[j]);
    for (int l = 0; l < n_lines; l++) {
      for (long k = 0; k < o->n; k++) buf[k] = lines[l].sign * field(&o->s[k], lines[l].field)[idx[j]];
      if (svg_series(p, lines[l].label, t, buf, (size_t)o->n, lines[l].style)) {
        svg_plot_free(p);
        return -1;
      }
    }
  }
  snprintf(path, sizeof path, "%s/fig%02d.svg", dir, fig);
  return svg_plot_save(p, "t (s)", path);
}

/* body j's rows (*n_rows) and cables (*n_cab) with their panel labels and the figures' titles */
typedef struct BodyPanels {
  int rows[6], n_rows, cab[ROBOT_MAX_CABLES], n_cab;
  char row_label[6][64], cab_label[ROBOT_MAX_CABLES][64];
  char force_title[160], tau_title[160];
} BodyPanels;

static void body_panels(const InverseOut *o, int j, BodyPanels *b) {
  static const char *const paper[2][3] = {{"F_X (N)", "F_Y (N)", "F_phi (N m)"}, {"F_x (N)", "F_y (N)", "F_psi (N m)"}};
  static const char *const plane[3] = {"F_x (N)", "F_y (N)", "M_z (N m)"};
  static const char *const space[6] = {"F_x (N)", "F_y (N)", "F_z (N)", "M_x (N m)", "M_y (N m)", "M_z (N m)"};
  const Robot *r = &o->inv->def->robot;
  int nk = o->inv->per_body;
  b->n_rows = nk;
  for (int k = 0; k < nk; k++) {
    b->rows[k] = nk * j + k;
    snprintf(b->row_label[k], sizeof b->row_label[k], "%s",
             o->short_form ? paper[j][k] : nk == 3 ? plane[k] : space[k]);
  }
  b->n_cab = body_cables(r, j, b->cab);
  for (int k = 0; k < b->n_cab; k++) snprintf(b->cab_label[k], sizeof b->cab_label[k], "tau_%s (N)", r->cable[b->cab[k]].name);
  if (o->short_form) {
    snprintf(b->force_title, sizeof b->force_title, "Cartesian forces of the %s manipulator F_%s", j ? "micro" : "macro", j ? "m" : "M");
    snprintf(b->tau_title, sizeof b->tau_title, "actuator forces of the %s manipulator tau_%s", j ? "micro" : "macro", j ? "a" : "A");
  } else {
    snprintf(b->force_title, sizeof b->force_title, "the wrench the cables apply on %s", r->body[j].name);
    snprintf(b->tau_title, sizeof b->tau_title, "the tensions of the cables of %s", r->body[j].name);
  }
}

int inverse_out_figures(const InverseOut *o, const char *dir) {
  const Line limb[2] = {{ROW(F_t), 1, "total", SVG_SOLID}, {ROW(F_t_rigid), 1, "neglecting limb inertia", SVG_DASHED}};
  const Line limb_tau[2] = {{ROW(tau), 1, "total", SVG_SOLID}, {ROW(tau_rigid), 1, "neglecting limb inertia", SVG_DASHED}};
  const Line gust[3] = {{ROW(F_t_dist), 1, "with disturbance", SVG_SOLID},
                        {ROW(F_t), 1, "without disturbance", SVG_DASHED},
                        {ROW(F_ext), -1, "-F_D (the disturbance, opposed)", SVG_DOTTED}};
  const Line gust_tau[2] = {{ROW(tau_dist), 1, "with disturbance", SVG_SOLID}, {ROW(tau), 1, "without disturbance", SVG_DASHED}};
  int ns = o->inv->def->robot.n_bodies < 2 ? 1 : 2, rc = -1;
  double *t = malloc((size_t)o->n * sizeof *t), *buf = malloc((size_t)o->n * sizeof *buf);
  BodyPanels *b = malloc(2 * sizeof *b);
  char title[200];
  if (!t || !buf || !b) goto done;
  for (long k = 0; k < o->n; k++) t[k] = o->s[k].t;
  for (int j = 0; j < ns; j++) {
    body_panels(o, j, &b[j]);
    snprintf(title, sizeof title, "Fig. %d: %s", 9 + 2 * j, b[j].force_title);
    if (figure(o, dir, 9 + 2 * j, title, b[j].rows, b[j].n_rows, b[j].row_label, limb, 2, t, buf)) goto done;
    snprintf(title, sizeof title, "Fig. %d: %s", 10 + 2 * j, b[j].tau_title);
    if (figure(o, dir, 10 + 2 * j, title, b[j].cab, b[j].n_cab, b[j].cab_label, limb_tau, 2, t, buf)) goto done;
  }
  snprintf(title, sizeof title, "Fig. 13: %s with the disturbance", b[0].force_title);
  if (figure(o, dir, 13, title, b[0].rows, b[0].n_rows, b[0].row_label, gust, 3, t, buf)) goto done;
  snprintf(title, sizeof title, "Fig. 14: %s with the disturbance", b[0].tau_title);
  if (figure(o, dir, 14, title, b[0].cab, b[0].n_cab, b[0].cab_label, gust_tau, 2, t, buf)) goto done;
  rc = 0;
done:
  if (rc) fprintf(stderr, "mmsim inverse: cannot write the figures in '%s': %s\n", dir, strerror(errno));
  free(t);
  free(buf);
  free(b);
  return rc;
}
