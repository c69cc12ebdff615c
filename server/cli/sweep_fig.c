/* The figures of a sweep, sweep_<key>.svg (cli/sweep.h): a heat map with a colour bar over a
 * 2-D grid, lines over a 1-D grid, a histogram of a Monte-Carlo sweep. Plain SVG 1.1. Cells of
 * a logspace axis are equally wide, so that axis is logarithmic; the base scenario's values
 * are outlined in white, the best run (objective) gets a star. */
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

/* ticks of a value axis along [p0, p1] px; vertical: y axis at x = L, else x axis at y = B */
static void value_ticks(FILE *f, const Scale *sc, int vertical, double p0, double p1, double at) {
  for (int k = 0; k <= 5; k++) {
    double fr = k / 5.0, p = p0 + fr * (p1 - p0);
    if (vertical)
      fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/><text x=\"%g\" y=\"%g\" text-anchor=\"%s\">%.3g</text>\n",
              at, p, at + (at == L ? -5 : 5), p, at + (at == L ? -8 : 8), p + 4, at == L ? "end" : "start", sweep_scale_value(sc, fr));
    else
      fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/><text x=\"%g\" y=\"%g\" text-anchor=\"middle\">%.3g</text>\n",
              p, at, p, at + 5, p, at + 20, sweep_scale_value(sc, fr));
  }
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
        fprintf(f, "<text x=\"%g\" y=\"%g\" fill=\"red\" font-size=\"16\">*</text>\n", x + 4, y + 16);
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
  value_ticks(f, &sc, 1, B, T, R + 50);
  fprintf(f, "<text transform=\"translate(%g %g) rotate(90)\" text-anchor=\"middle\">%s%s</text>\n", R + 110, (T + B) / 2, key,
          sc.log ? " (log colour scale)" : "");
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

static void lines(FILE *f, const SweepSpec *s, const char *key, const double *med, const double *lo, const double *hi) {
  int n = s->axes[0].n;
  double *px = calloc(5 * (size_t)n, sizeof *px);
  char xl[200], text[64];
  if (!px) return;
  double *py = px + n, *all = px + 2 * n;
  for (int i = 0; i < n; i++) all[i] = med[i], all[n + i] = lo[i], all[2 * n + i] = hi[i];
  Scale ys = sweep_scale_of(all, 3L * n);
  for (int i = 0; i < n; i++) px[i] = L + (n > 1 ? (double)i / (n - 1) : 0.5) * (R - L);
  const double *series[3] = {med, lo, hi};
  for (int k = 0; k < (s->samples > 1 ? 3 : 1); k++) {
    for (int i = 0; i < n; i++) py[i] = B - sweep_scale_frac(&ys, series[k][i]) * (B - T);
    polyline(f, px, py, n, k ? "#1f77b4" : "#d62728", k ? " stroke-dasharray=\"6 4\"" : "");
  }
  for (int i = 0; i < n; i++) {
    if ((n > 12 && i % (n / 10 + 1)) || !tick_text(s, 0, i, text, sizeof text)) continue;
    fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%g\" y2=\"%g\" stroke=\"black\"/><text x=\"%g\" y=\"%g\" "
               "text-anchor=\"middle\" font-size=\"10\">%s</text>\n", px[i], B, px[i], B + 5, px[i], B + 18, text);
  }
  value_ticks(f, &ys, 1, B, T, L);
  if (s->samples > 1)
    fprintf(f, "<text x=\"%g\" y=\"%g\">median (solid), min and max (dashed) of %ld samples per point</text>\n", L, T - 8, s->samples);
  axis_label(s, 0, xl, sizeof xl);
  char yl[100];
  snprintf(yl, sizeof yl, "%s%s", key, ys.log ? " (log scale)" : "");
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
  for (int b = 0; b < bins; b++) {
    double h = (B - T) * (double)count[b] / (double)top;
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"#1f77b4\" stroke=\"white\"/>\n", L + b * bw, B - h, bw, h);
  }
  value_ticks(f, &sc, 0, L, R, B);
  Scale ys = {0, (double)top, 0};
  value_ticks(f, &ys, 1, B, T, L);
  char xl[100], yl[100];
  snprintf(xl, sizeof xl, "%s%s", key, sc.log ? " (log scale)" : "");
  snprintf(yl, sizeof yl, "runs (of %ld with a value)", m);
  labels(f, xl, yl);
}

static int figure(const SweepSpec *s, const SweepRowValues *rv, const char *key, long best, const char *dir) {
  int k = summary_find(key), rc = -1;
  long n = s->n_runs, g = s->n_grid;
  char path[4300], title[200];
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
  FILE *f = fopen(path, "w");
  if (f) {
    snprintf(title, sizeof title, "%s: %s over %ld runs", key, summary_key_doc(k), n);
    for (char *c = title; *c; c++)
      if (*c == '<' || *c == '>' || *c == '&') *c = ' ';
    head(f, title);
    if (s->n_axes == 2) heat_map(f, s, key, med, best);
    else if (s->n_axes == 1) lines(f, s, key, med, lo, hi);
    else histogram(f, key, vals, n);
    fprintf(f, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"black\"/>\n</svg>\n", L, T, R - L, B - T);
    rc = ferror(f) ? -1 : 0;
    rc |= fclose(f) != 0 ? -1 : 0;
  }
  free(vals);
  return rc;
}

int sweep_write_figures(const SweepSpec *s, char *const *rows, const char *dir, char *err, size_t errlen) {
  SweepRowValues *rv = malloc((size_t)s->n_runs * sizeof *rv);
  int obj = s->objective_key[0] ? summary_find(s->objective_key) : -1, rc = 0;
  long best = -1;
  if (!rv) return snprintf(err, errlen, "out of memory for the figures"), -1;
  for (long i = 0; i < s->n_runs; i++) {
    if (sweep_row_parse(s, rows[i], &rv[i])) {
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
