/* The figures of a sweep, sweep_<key>.svg (cli/sweep.h): a heat map with a colour bar over a
 * 2-D grid, lines over a 1-D grid, a histogram of a Monte-Carlo sweep or of more than two axes,
 * and then one line plot per axis, sweep_<key>_by_<axis>.svg (median and range of the key
 * against that axis's values). Plain SVG 1.1. Cells of a logspace axis are equally wide, so that
 * axis is logarithmic; the base scenario's values are outlined in white, the best run
 * (objective) gets a red ring at its cell's centre. */
#include "cli/sweep.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define W 820.0
#define H 600.0
#define L 110.0               /* px: plot area left, right, top, bottom edges */
#define R 680.0
#define T 60.0
#define B 500.0
#define MAX_BINS 40

/* the default figures when the spec names none */
static const char *const default_keys[] = {"improvement_ratio", "macro.pos_err_max_mm", "micro.pos_err_max_mm", NULL};

/* a unit for the last key of a scenario path, for axis labels */
static const char *unit_of(const char *path) {
  static const struct { const char *key, *unit; } units[] = {
    {"kp", "N/m"}, {"kd", "N s/m"}, {"M", "kg"}, {"m", "kg"}, {"I_M", "kg m^2"}, {"I_m", "kg m^2"},
    {"rho_M", "kg/m"}, {"rho_m", "kg/m"}, {"R_A", "m"}, {"R_B", "m"}, {"R_a", "m"}, {"R_b", "m"},
    {"tau_A_max", "N"}, {"tau_a_max", "N"}, {"duration", "s"}, {"start", "s"}, {"sigma", "N"},
    {"mean", "N"}, {"F", "N"}, {"f_c", "Hz"}, {"scale", "x"}, {"output_rate", "Hz"},
  };
  const char *last = strrchr(path, '.');
  char key[64];
  snprintf(key, sizeof key, "%s", last ? last + 1 : path);
  char *br = strchr(key, '[');
  if (br) *br = '\0';
  for (size_t i = 0; i < sizeof units / sizeof units[0]; i++)
    if (strcmp(units[i].key, key) == 0) return units[i].unit;
  return NULL;
}

static void axis_label(const SweepSpec *s, int a, char *buf, size_t n) {
  const char *u = unit_of(s->axes[a].path);
  snprintf(buf, n, "%s%s%s%s%s", s->axes[a].path, u ? " (" : "", u ? u : "", u ? ")" : "",
           s->axes[a].spacing == SWEEP_LOGSPACE ? ", log scale" : "");
}

void sweep_colour(double f, char out[8]) {
  static const int stops[5][3] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  f = isfinite(f) ? fmin(1, fmax(0, f)) * 4 : 0;
  int i = f >= 4 ? 3 : (int)f;
  double u = f - i;
  snprintf(out, 8, "#%02x%02x%02x", (int)lround(stops[i][0] + u * (stops[i + 1][0] - stops[i][0])),
           (int)lround(stops[i][1] + u * (stops[i + 1][1] - stops[i][1])),
           (int)lround(stops[i][2] + u * (stops[i + 1][2] - stops[i][2])));
}

static void head(FILE *f, const char *title) {
  fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" viewBox=\"0 0 %g %g\" "
             "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n"
             "<text x=\"%g\" y=\"30\" text-anchor=\"middle\" font-size=\"15\">%s</text>\n", W, H, W, H, W / 2, title);
}

static void labels(FILE *f, const char *xlabel, const char *ylabel) {
  fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%s</text>\n", (L + R) / 2, B + 50, xlabel);
  fprintf(f, "<text transform=\"translate(24 %g) rotate(-90)\" text-anchor=\"middle\">%s</text>\n", (T + B) / 2, ylabel);
}

typedef SweepScale Scale;

SweepScale sweep_scale_of(const double *v, long n) {
  Scale sc = {INFINITY, -INFINITY, 0};
  for (long i = 0; i < n; i++)
    if (isfinite(v[i])) sc.lo = fmin(sc.lo, v[i]), sc.hi = fmax(sc.hi, v[i]);
  if (!(sc.lo <= sc.hi)) sc.lo = 0, sc.hi = 1;
  sc.log = sc.lo > 0 && sc.hi / sc.lo > 100;
  if (sc.log) sc.lo = log10(sc.lo), sc.hi = log10(sc.hi);
  if (sc.hi - sc.lo < 1e-12 * (1 + fabs(sc.lo))) sc.lo -= 0.5, sc.hi += 0.5;
  return sc;
}

double sweep_scale_frac(const SweepScale *sc, double v) {
  double x = sc->log ? (v > 0 ? log10(v) : NAN) : v;
  return (x - sc->lo) / (sc->hi - sc->lo);
}

double sweep_scale_value(const SweepScale *sc, double f) {
  double x = sc->lo + f * (sc->hi - sc->lo);
  return sc->log ? pow(10, x) : x;
}

/* ticks of a value axis along [p0, p1] px; vertical: y axis at x = L, else x axis at y = B;
 * `steps` ticks after the first (5; a count axis: its integer steps). Labels get the digits it
 * takes for neighbours to differ; past 6 significant digits (a narrow range far from zero) they
 * are offsets from the axis's first value, which goes to `offset` (else "") for the axis title.
 * Returns the widest label's length in characters. */
static int value_ticks(FILE *f, const Scale *sc, int vertical, double p0, double p1, double at, int steps,
                       char *offset, size_t olen) {
  char t[7][32];
  int widest = 0, distinct = 0, n = steps < 6 ? steps : 6;
  double base = 0;
  for (int pass = 0; pass < 2 && !distinct; pass++) {
    base = pass ? sweep_scale_value(sc, 0) : 0;
    for (int prec = 3; prec <= (pass ? 12 : 6) && !distinct; prec++) {
      distinct = 1;
      for (int k = 0; k <= n; k++) {
        snprintf(t[k], sizeof t[k], pass ? "%+.*g" : "%.*g", prec, sweep_scale_value(sc, (double)k / steps) - base);
        if (k && strcmp(t[k], t[k - 1]) == 0) distinct = 0;
      }
    }
  }
  if (offset) snprintf(offset, olen, base != 0 ? "%.12g" : "", base);
  if (base != 0) snprintf(t[0], sizeof t[0], "0");
  for (int k = 0; k <= n; k++) {
    double fr = (double)k / steps, p = p0 + fr * (p1 - p0);
    int len = (int)strlen(t[k]);
    widest = len > widest ? len : widest;
    if (vertical)
      fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/><text x=\"%g\" y=\"%g\" text-anchor=\"%s\">%s</text>\n",
              at, p, at + (at == L ? -5 : 5), p, at + (at == L ? -8 : 8), p + 4, at == L ? "end" : "start", t[k]);
    else
      fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/><text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%s</text>\n",
              p, at, p, at + 5, p, at + 20, t[k]);
  }
  return widest;
}

/* "key" or "key - OFFSET" (ticks as offsets) with a suffix */
static void value_title(char *buf, size_t n, const char *key, const char *offset, const char *suffix) {
  snprintf(buf, n, "%s%s%s%s", key, offset[0] ? " - " : "", offset, suffix);
}

/* the median of the ok values of key over the samples of grid point g; NaN if none */
static double point_median(const SweepSpec *s, const double *vals, long g, double *tmp) {
  long m = 0;
  for (long j = 0; j < s->samples; j++) {
    double x = vals[g * s->samples + j];
    if (isfinite(x)) tmp[m++] = x;
  }
  if (!m) return NAN;
  for (long i = 1; i < m; i++)          /* insertion sort: few samples per point */
    for (long k = i; k > 0 && tmp[k - 1] > tmp[k]; k--) {
      double t = tmp[k];
      tmp[k] = tmp[k - 1], tmp[k - 1] = t;
    }
  return m % 2 ? tmp[m / 2] : 0.5 * (tmp[m / 2 - 1] + tmp[m / 2]);
}

static int matches_base(const SweepSpec *s, int a, int k) {
  double b, v;
  return codec_sweep_axis_base(s, a, &b) == 0 && codec_sweep_axis_number(s, a, k, &v) == 0 &&
         fabs(v - b) <= 1e-9 * fabs(b);
}

/* the label of value k of axis a: 3 digits for a number, else its text (at most 16 characters);
 * 0 if there is none */
static int tick_text(const SweepSpec *s, int a, int k, char *buf, size_t n) {
  char t[256];
  double v;
  if (codec_sweep_axis_number(s, a, k, &v) == 0) return snprintf(buf, n, "%.3g", v) > 0;
  if (codec_sweep_axis_text(s, a, k, t, sizeof t) < 0) return 0;
  for (char *c = t; *c; c++)
    if (*c == '<' || *c == '>' || *c == '&') *c = ' ';
  return snprintf(buf, n, "%.16s", t) > 0;
}

static void heat_map(FILE *f, const SweepSpec *s, const char *key, const double *med, long best) {
  int nx = s->axes[1].n, ny = s->axes[0].n;
  double cw = (R - L) / nx, ch = (B - T) / ny;
  char c[8], text[64], xl[200], yl[200];
  Scale sc = sweep_scale_of(med, s->n_grid);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      double v = med[(long)j * nx + i], x = L + i * cw, y = B - (j + 1) * ch;
      sweep_colour(sweep_scale_frac(&sc, v), c);
      fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"%s\"/>\n", x, y, cw, ch, isfinite(v) ? c : "#cccccc");
      if (nx <= 12 && ny <= 12)
        fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\" fill=\"%s\" font-size=\"11\">%.3g</text>\n", x + cw / 2,
                y + ch / 2 + 4, sweep_scale_frac(&sc, v) > 0.6 ? "black" : "white", v);
      if (matches_base(s, 0, j) && matches_base(s, 1, i))
        fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"white\" stroke-width=\"3\"/>\n",
                x + 2, y + 2, cw - 4, ch - 4);
      if (best >= 0 && best / s->samples == (long)j * nx + i)
        fprintf(f, "<circle class=\"best\" cx=\"%g\" cy=\"%g\" r=\"%g\" fill=\"none\" stroke=\"red\" stroke-width=\"3\"/>\n",
                x + cw / 2, y + ch / 2, 0.42 * fmin(cw, ch));
    }
  for (int i = 0; i < nx; i++)
    if (tick_text(s, 1, i, text, sizeof text) && (nx <= 12 || i % (nx / 10 + 1) == 0))
      fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\" font-size=\"10\">%s</text>\n", L + (i + 0.5) * cw, B + 18, text);
  for (int j = 0; j < ny; j++)
    if (tick_text(s, 0, j, text, sizeof text) && (ny <= 12 || j % (ny / 10 + 1) == 0))
      fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"end\" font-size=\"10\">%s</text>\n", L - 6, B - (j + 0.5) * ch + 4, text);
  /* the colour bar */
  for (int k = 0; k < 50; k++) {
    sweep_colour((k + 0.5) / 50, c);
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"20\" height=\"%g\" fill=\"%s\"/>\n", R + 30, B - (k + 1) * (B - T) / 50, (B - T) / 50 + 0.5, c);
  }
  char off[32], ct[160];
  int widest = value_ticks(f, &sc, 1, B, T, R + 50, 5, off, sizeof off);
  value_title(ct, sizeof ct, key, off, sc.log ? " (log colour scale)" : "");
  /* the title right of the widest tick label (12 px sans-serif: at most 7 px a character); its
   * glyphs rise to the right of its baseline, rotated by 90 degrees */
  fprintf(f, "<text class=\"cbar-title\" transform=\"translate(%g %g) rotate(90)\" text-anchor=\"middle\">%s</text>\n",
          fmin(W - 16, R + 58 + 7.0 * widest + 6), (T + B) / 2, ct);
  axis_label(s, 1, xl, sizeof xl);
  axis_label(s, 0, yl, sizeof yl);
  labels(f, xl, yl);
}

/* a polyline of n points; NaN breaks it */
static void polyline(FILE *f, const double *px, const double *py, int n, const char *stroke, const char *dash) {
  int open = 0;
  for (int i = 0; i < n; i++) {
    if (!isfinite(py[i])) {
      if (open) fputs("\"/>\n", f);
      open = 0;
      continue;
    }
    if (!open) fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"2\"%s points=\"", stroke, dash);
    fprintf(f, "%.1f,%.1f ", px[i], py[i]);
    open = 1;
  }
  if (open) fputs("\"/>\n", f);
}

/* med, lo, hi of key against the n values of axis a, `per` runs or samples behind each point */
static void lines(FILE *f, const SweepSpec *s, int a, const char *key, const double *med, const double *lo, const double *hi,
                  long per) {
  int n = s->axes[a].n;
  double *px = calloc(5 * (size_t)n, sizeof *px);
  char xl[200], text[64];
  if (!px) return;
  double *py = px + n, *all = px + 2 * n;
  for (int i = 0; i < n; i++) all[i] = med[i], all[n + i] = lo[i], all[2 * n + i] = hi[i];
  Scale ys = sweep_scale_of(all, 3L * n);
  for (int i = 0; i < n; i++) px[i] = L + (n > 1 ? (double)i / (n - 1) : 0.5) * (R - L);
  const double *series[3] = {med, lo, hi};
  for (int k = 0; k < (per > 1 ? 3 : 1); k++) {
    for (int i = 0; i < n; i++) py[i] = B - sweep_scale_frac(&ys, series[k][i]) * (B - T);
    polyline(f, px, py, n, k ? "#1f77b4" : "#d62728", k ? " stroke-dasharray=\"6 4\"" : "");
  }
  for (int i = 0; i < n; i++) {
    if ((n > 12 && i % (n / 10 + 1)) || !tick_text(s, a, i, text, sizeof text)) continue;
    fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/><text x=\"%g\" y=\"%g\" "
               "text-anchor=\"middle\" font-size=\"10\">%s</text>\n", px[i], B, px[i], B + 5, px[i], B + 18, text);
  }
  char off[32];
  value_ticks(f, &ys, 1, B, T, L, 5, off, sizeof off);
  if (per > 1)
    fprintf(f, "<text x=\"%g\" y=\"%g\">median (solid), min and max (dashed) of the %ld %s per point</text>\n", L, T - 8, per,
            s->n_axes == 1 ? "samples" : "runs");
  axis_label(s, a, xl, sizeof xl);
  char yl[160];
  value_title(yl, sizeof yl, key, off, ys.log ? " (log scale)" : "");
  labels(f, xl, yl);
  free(px);
}

static void histogram(FILE *f, const char *key, const double *vals, long n) {
  long count[MAX_BINS] = {0}, m = 0, top = 1;
  Scale sc = sweep_scale_of(vals, n);
  for (long i = 0; i < n; i++) m += isfinite(vals[i]) != 0;
  int bins = (int)fmin(MAX_BINS, fmax(5, ceil(sqrt((double)m))));
  for (long i = 0; i < n; i++) {
    double fr = sweep_scale_frac(&sc, vals[i]);
    if (!isfinite(fr)) continue;
    int b = (int)fmin(bins - 1, fmax(0, floor(fr * bins)));
    top = ++count[b] > top ? count[b] : top;
  }
  double bw = (R - L) / bins;
  char off[32];
  value_ticks(f, &sc, 0, L, R, B, 5, off, sizeof off);
  /* counts: integer ticks, at most 6 */
  long step = (top + 4) / 5;
  int steps = (int)((top + step - 1) / step);
  Scale ys = {0, (double)(step * steps), 0};
  for (int b = 0; b < bins; b++) {
    double h = (B - T) * (double)count[b] / ys.hi;
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"#1f77b4\" stroke=\"white\"/>\n", L + b * bw, B - h, bw, h);
  }
  value_ticks(f, &ys, 1, B, T, L, steps, NULL, 0);
  char xl[160], yl[100];
  value_title(xl, sizeof xl, key, off, sc.log ? " (log scale)" : "");
  snprintf(yl, sizeof yl, "runs (of %ld with a value)", m);
  labels(f, xl, yl);
}

/* the title of key's figures (column k): its meaning, in 3-D with the body names for a spatial sweep */
static void title_of(const SweepSpec *s, int k, const char *key, const char *what, char *title, size_t n) {
  char doc[240];
  SweepColumns c;
  sweep_columns(s, &c);
  sweep_column_title(s, &c, k, doc, sizeof doc);
  snprintf(title, n, "%s: %s%s", key, doc, what);
  for (char *t = title; *t; t++)
    if (*t == '<' || *t == '>' || *t == '&') *t = ' ';
}

/* one SVG file: head, the plot drawn by the caller between, the frame */
static FILE *open_figure(const char *path, const char *title) {
  FILE *f = fopen(path, "w");
  if (f) head(f, title);
  return f;
}

static int close_figure(FILE *f) {
  fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n</svg>\n", L, T, R - L, B - T);
  int rc = ferror(f) ? -1 : 0;
  return fclose(f) != 0 ? -1 : rc;
}

static int cmp_double(const void *x, const void *y) {
  double p = *(const double *)x, q = *(const double *)y;
  return p < q ? -1 : p > q;
}

/* with more than two axes: key's median, min and max over the runs at each value of axis a */
static int axis_figure(const SweepSpec *s, int k, const char *key, int a, const double *vals, const char *dir) {
  int n = s->axes[a].n, rc = -1;
  long stride = 1, runs = s->n_runs;
  for (int b = a + 1; b < s->n_axes; b++) stride *= s->axes[b].n;
  double *med = malloc((size_t)(3 * n + runs) * sizeof *med);
  if (!med) return -1;
  double *lo = med + n, *hi = lo + n, *tmp = hi + n;
  for (int v = 0; v < n; v++) {
    long m = 0;
    for (long i = 0; i < runs; i++)
      if ((i / s->samples / stride) % n == v && isfinite(vals[i])) tmp[m++] = vals[i];
    lo[v] = INFINITY, hi[v] = -INFINITY;
    for (long j = 0; j < m; j++) lo[v] = fmin(lo[v], tmp[j]), hi[v] = fmax(hi[v], tmp[j]);
    qsort(tmp, (size_t)m, sizeof *tmp, cmp_double);
    med[v] = !m ? NAN : m % 2 ? tmp[m / 2] : 0.5 * (tmp[m / 2 - 1] + tmp[m / 2]);
    if (!m) lo[v] = hi[v] = NAN;
  }
  char path[4400], title[400], name[200], what[260];
  snprintf(name, sizeof name, "%s", s->axes[a].path);
  for (char *c = name; *c; c++)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') || (*c >= '0' && *c <= '9') || *c == '.' || *c == '_' || *c == '-'))
      *c = '_';
  snprintf(path, sizeof path, "%s/sweep_%s_by_%s.svg", dir, key, name);
  snprintf(what, sizeof what, ", against %s (%ld runs)", s->axes[a].path, runs);
  title_of(s, k, key, what, title, sizeof title);
  FILE *f = open_figure(path, title);
  if (f) {
    lines(f, s, a, key, med, lo, hi, runs / n);
    rc = close_figure(f);
  }
  free(med);
  return rc;
}

static int figure(const SweepSpec *s, const SweepRowValues *rv, const char *key, long best, const char *dir) {
  SweepColumns c;
  sweep_columns(s, &c);
  int k = sweep_column_find(&c, key), rc = -1;
  long n = s->n_runs, g = s->n_grid;
  char path[4300], title[400], what[64];
  double *vals = malloc((size_t)(n + 4 * g + s->samples) * sizeof *vals);
  if (!vals) return -1;
  double *med = vals + n, *lo = med + g, *hi = lo + g, *tmp = hi + g;
  for (long i = 0; i < n; i++) vals[i] = strcmp(rv[i].status, "ok") == 0 ? rv[i].value[k] : NAN;
  for (long p = 0; p < g; p++) {
    med[p] = point_median(s, vals, p, tmp);
    lo[p] = INFINITY, hi[p] = -INFINITY;
    for (long j = 0; j < s->samples; j++) {
      double x = vals[p * s->samples + j];
      if (isfinite(x)) lo[p] = fmin(lo[p], x), hi[p] = fmax(hi[p], x);
    }
    if (!isfinite(lo[p])) lo[p] = hi[p] = NAN;
  }
  snprintf(path, sizeof path, "%s/sweep_%s.svg", dir, key);
  snprintf(what, sizeof what, " over %ld runs", n);
  title_of(s, k, key, what, title, sizeof title);
  FILE *f = open_figure(path, title);
  if (f) {
    if (s->n_axes == 2) heat_map(f, s, key, med, best);
    else if (s->n_axes == 1) lines(f, s, 0, key, med, lo, hi, s->samples);
    else histogram(f, key, vals, n);
    rc = close_figure(f);
  }
  for (int a = 0; s->n_axes > 2 && a < s->n_axes && rc == 0; a++) rc = axis_figure(s, k, key, a, vals, dir);
  free(vals);
  return rc;
}

int sweep_write_figures(const SweepSpec *s, char *const *rows, const char *dir, char *err, size_t errlen) {
  SweepRowValues *rv = malloc((size_t)s->n_runs * sizeof *rv);
  SweepColumns c;
  sweep_columns(s, &c);
  int obj = s->objective_key[0] ? sweep_column_find(&c, s->objective_key) : -1, rc = 0;
  long best = -1;
  if (!rv) return snprintf(err, errlen, "out of memory for the figures"), -1;
  for (long i = 0; i < s->n_runs; i++) {
    if (sweep_row_parse(s, &c, rows[i], &rv[i])) {
      free(rv);
      return snprintf(err, errlen, "run %ld: malformed row", i), -1;
    }
    double x = obj >= 0 ? rv[i].value[obj] : NAN;
    if (strcmp(rv[i].status, "ok") == 0 && isfinite(x) &&
        (best < 0 || (s->objective_max ? x > rv[best].value[obj] : x < rv[best].value[obj])))
      best = i;
  }
  const char *keys[SWEEP_MAX_FIGURES + 4];
  int nk = 0;
  if (s->n_figures)
    for (int f = 0; f < s->n_figures; f++) keys[nk++] = s->figures[f];
  else {
    if (obj >= 0) keys[nk++] = s->objective_key;
    for (int d = 0; default_keys[d]; d++)
      if (obj < 0 || strcmp(default_keys[d], s->objective_key) != 0) keys[nk++] = default_keys[d];
  }
  for (int f = 0; f < nk; f++)
    if (figure(s, rv, keys[f], best, dir)) {
      snprintf(err, errlen, "cannot write '%s/sweep_%s.svg'", dir, keys[f]);
      rc = -1;
    }
  free(rv);
  return rc;
}
