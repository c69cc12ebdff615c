/* SVG line plots for the mmsim figures (see svg.h): panels with nice ticks, legends, styles. */
#include "cli/svg.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SVG_MAX_PANELS 16
#define SVG_WIDTH 800.0     // px
#define SVG_PANEL_H 240.0   // px, legend strip, plot area and the gap below it
#define SVG_PLOT_H 180.0    // px, plot area of one panel
#define SVG_LEGEND_H 22.0   // px, legend strip above each plot area
#define SVG_LEFT 80.0       // px, room for y ticks and label
#define SVG_RIGHT 20.0      // px
#define SVG_TOP 36.0        // px, room for the title
#define SVG_BOTTOM 50.0     // px, room for x ticks and label

typedef struct {
  char *label;
  double *x, *y;
  size_t n;
  SvgStyle style;
} Series;

typedef struct {
  char *ylabel;
  Series *series;
  int n_series, cap_series;
  int fixed_range;
  double ymin, ymax;
} Panel;

struct SvgPlot {
  char *title;
  int n_panels, current;
  Panel panels[SVG_MAX_PANELS];
};

static const char *const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                      "#9467bd", "#8c564b", "#e377c2", "#17becf"};
#define N_COLOURS ((int)(sizeof colours / sizeof colours[0]))

static char *dup_or_null(const char *s) {
  char *d;
  size_t n;
  if (!s) return NULL;
  n = strlen(s) + 1;
  if ((d = malloc(n))) memcpy(d, s, n);
  return d;
}

SvgPlot *svg_plot_begin(const char *title, int n_panels) {
  SvgPlot *p;
  if (n_panels < 1 || n_panels > SVG_MAX_PANELS) return NULL;
  if (!(p = calloc(1, sizeof *p))) return NULL;
  p->n_panels = n_panels;
  p->current = -1;
  if (title && !(p->title = dup_or_null(title))) {
    free(p);
    return NULL;
  }
  return p;
}

int svg_panel(SvgPlot *p, const char *ylabel) {
  Panel *pa;
  if (!p || p->current + 1 >= p->n_panels) return -1;
  pa = &p->panels[++p->current];
  free(pa->ylabel);
  pa->ylabel = dup_or_null(ylabel);
  return p->current;
}

void svg_panel_yrange(SvgPlot *p, double ymin, double ymax) {
  if (!p || p->current < 0 || !(ymin < ymax)) return;
  p->panels[p->current].fixed_range = 1;
  p->panels[p->current].ymin = ymin;
  p->panels[p->current].ymax = ymax;
}

int svg_series_stride(SvgPlot *p, const char *label, const double *x, const double *y,
                      size_t n, size_t y_stride, SvgStyle style) {
  Panel *pa;
  Series *s;
  if (!p || p->current < 0) return -1;
  pa = &p->panels[p->current];
  if (pa->n_series == pa->cap_series) {
    int cap = pa->cap_series ? 2 * pa->cap_series : 4;
    Series *ns = realloc(pa->series, (size_t)cap * sizeof *ns);
    if (!ns) return -1;
    pa->series = ns;
    pa->cap_series = cap;
  }
  s = &pa->series[pa->n_series];
  memset(s, 0, sizeof *s);
  s->n = n;
  s->style = style;
  s->x = malloc((n ? n : 1) * sizeof *s->x);
  s->y = malloc((n ? n : 1) * sizeof *s->y);
  if (!s->x || !s->y || (label && !(s->label = dup_or_null(label)))) {
    free(s->x);
    free(s->y);
    free(s->label);
    return -1;
  }
  for (size_t i = 0; i < n; i++) {
    s->x[i] = x[i];
    s->y[i] = y[i * y_stride];
  }
  pa->n_series++;
  return 0;
}

int svg_series(SvgPlot *p, const char *label, const double *x, const double *y, size_t n,
               SvgStyle style) {
  return svg_series_stride(p, label, x, y, n, 1, style);
}

void svg_plot_free(SvgPlot *p) {
  if (!p) return;
  for (int i = 0; i < SVG_MAX_PANELS; i++) {
    Panel *pa = &p->panels[i];
    for (int k = 0; k < pa->n_series; k++) {
      free(pa->series[k].label);
      free(pa->series[k].x);
      free(pa->series[k].y);
    }
    free(pa->series);
    free(pa->ylabel);
  }
  free(p->title);
  free(p);
}

/* writes s with &, <, >, " escaped */
static void put_escaped(FILE *f, const char *s) {
  for (; s && *s; s++) {
    switch (*s) {
    case '&': fputs("&amp;", f); break;
    case '<': fputs("&lt;", f); break;
    case '>': fputs("&gt;", f); break;
    case '"': fputs("&quot;", f); break;
    default: fputc(*s, f);
    }
  }
}

/* a round tick step (1, 2 or 5 times a power of ten) giving about five ticks over span */
static double nice_step(double span) {
  double raw = span / 5.0, mag = pow(10.0, floor(log10(raw))), r = raw / mag;
  return (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0) * mag;
}

/* widens [*lo, *hi] to whole tick steps; a degenerate range gets a margin */
static double nice_range(double *lo, double *hi) {
  double step;
  if (!(*lo <= *hi)) {
    *lo = 0.0;
    *hi = 1.0;
  }
  if (*hi - *lo < 1e-12 * fmax(1.0, fmax(fabs(*lo), fabs(*hi)))) {
    double d = fabs(*lo) > 0 ? 0.1 * fabs(*lo) : 1.0;
    *lo -= d;
    *hi += d;
  }
  step = nice_step(*hi - *lo);
  *lo = floor(*lo / step + 1e-9) * step;
  *hi = ceil(*hi / step - 1e-9) * step;
  return step;
}

static void data_range(const SvgPlot *p, int axis_x, int panel, double *lo, double *hi) {
  *lo = INFINITY;
  *hi = -INFINITY;
  for (int i = 0; i < p->n_panels; i++) {
    const Panel *pa = &p->panels[i];
    if (panel >= 0 && i != panel) continue;
    for (int k = 0; k < pa->n_series; k++) {
      const double *v = axis_x ? pa->series[k].x : pa->series[k].y;
      for (size_t j = 0; j < pa->series[k].n; j++) {
        if (!isfinite(v[j])) continue;
        if (v[j] < *lo) *lo = v[j];
        if (v[j] > *hi) *hi = v[j];
      }
    }
  }
}

/* a tick label without trailing noise: %g with enough digits for the step */
static void tick_label(char *buf, size_t len, double v, double step) {
  if (fabs(v) < 1e-9 * step) v = 0.0;
  snprintf(buf, len, "%.6g", v);
}

static const char *dash(SvgStyle s) {
  switch (s) {
  case SVG_DASHED: return " stroke-dasharray=\"8,4\"";
  case SVG_DOTTED: return " stroke-dasharray=\"2,3\"";
  default: return "";
  }
}

static void write_series(FILE *f, const Series *s, const char *colour, double x0, double xs,
                         double xlo, double y0, double ys, double ylo) {
  int open = 0;
  double last_px = -1e300;
  for (size_t j = 0; j < s->n; j++) {
    double px, py;
    if (!isfinite(s->x[j]) || !isfinite(s->y[j])) {
      if (open) fputs("\"/>\n", f);
      open = 0;
      continue;
    }
    px = x0 + (s->x[j] - xlo) * xs;
    py = y0 - (s->y[j] - ylo) * ys;
    if (!open) {
      fprintf(f, "<polyline fill=\"none\" stroke=\"%s\" stroke-width=\"1.5\"%s points=\"", colour,
              dash(s->style));
      open = 1;
    } else if (px - last_px < 0.25 && j + 1 < s->n) {
      continue; // sub-pixel steps add bytes, not detail
    }
    fprintf(f, "%.2f,%.2f ", px, py);
    last_px = px;
  }
  if (open) fputs("\"/>\n", f);
}

static void write_panel(FILE *f, const SvgPlot *p, int i, double xlo, double xhi, double xstep) {
  const Panel *pa = &p->panels[i];
  double top = SVG_TOP + SVG_LEGEND_H + i * SVG_PANEL_H, x0 = SVG_LEFT, w = SVG_WIDTH - SVG_LEFT - SVG_RIGHT;
  double ylo, yhi, ystep, y0 = top + SVG_PLOT_H, xs, ys;
  char buf[64];
  if (pa->fixed_range) {
    ylo = pa->ymin;
    yhi = pa->ymax;
    ystep = nice_step(yhi - ylo);
  } else {
    data_range(p, 0, i, &ylo, &yhi);
    ystep = nice_range(&ylo, &yhi);
  }
  xs = w / (xhi - xlo);
  ys = SVG_PLOT_H / (yhi - ylo);
  fprintf(f, "<g>\n<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"white\" "
             "stroke=\"black\"/>\n", x0, top, w, SVG_PLOT_H);
  // y ticks and grid
  for (double v = ceil(ylo / ystep - 1e-9) * ystep; v <= yhi + 1e-9 * ystep; v += ystep) {
    double py = y0 - (v - ylo) * ys;
    tick_label(buf, sizeof buf, v, ystep);
    fprintf(f, "<line x1=\"%.1f\" y1=\"%.2f\" x2=\"%.1f\" y2=\"%.2f\" stroke=\"#ddd\"/>\n", x0, py,
            x0 + w, py);
    fprintf(f, "<text x=\"%.1f\" y=\"%.2f\" font-size=\"11\" text-anchor=\"end\">%s</text>\n",
            x0 - 5, py + 4, buf);
  }
  // x ticks and grid
  for (double v = ceil(xlo / xstep - 1e-9) * xstep; v <= xhi + 1e-9 * xstep; v += xstep) {
    double px = x0 + (v - xlo) * xs;
    fprintf(f, "<line x1=\"%.2f\" y1=\"%.1f\" x2=\"%.2f\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", px, top,
            px, y0);
    tick_label(buf, sizeof buf, v, xstep); // on every panel: each reads on its own
    fprintf(f, "<text x=\"%.2f\" y=\"%.1f\" font-size=\"11\" text-anchor=\"middle\">%s</text>\n",
            px, y0 + 14, buf);
  }
  if (pa->ylabel) {
    fprintf(f, "<text transform=\"translate(%.1f,%.1f) rotate(-90)\" font-size=\"13\" "
               "text-anchor=\"middle\">", 18.0, top + SVG_PLOT_H / 2);
    put_escaped(f, pa->ylabel);
    fputs("</text>\n", f);
  }
  // lines, clipped to the plot area
  fprintf(f, "<clipPath id=\"clip%d\"><rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\"/>"
             "</clipPath>\n<g clip-path=\"url(#clip%d)\">\n", i, x0, top, w, SVG_PLOT_H, i);
  for (int k = 0; k < pa->n_series; k++)
    write_series(f, &pa->series[k], colours[k % N_COLOURS], x0, xs, xlo, y0, ys, ylo);
  fputs("</g>\n", f);
  // legend: one row above the plot area, so it never hides a line
  {
    double lx = x0, ly = top - 8;
    for (int k = 0; k < pa->n_series; k++) {
      if (!pa->series[k].label) continue;
      fprintf(f, "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"%s\" "
                 "stroke-width=\"1.5\"%s/>\n", lx, ly - 4, lx + 28, ly - 4,
              colours[k % N_COLOURS], dash(pa->series[k].style));
      fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"11\">", lx + 33, ly);
      put_escaped(f, pa->series[k].label);
      fputs("</text>\n", f);
      lx += 33 + 6.5 * (double)strlen(pa->series[k].label) + 18; // about 6.5 px per character
    }
  }
  fputs("</g>\n", f);
}

int svg_plot_end(SvgPlot *p, const char *xlabel, FILE *f) {
  double xlo, xhi, xstep, height;
  int rc;
  if (!p) return -1;
  if (!f) {
    svg_plot_free(p);
    return -1;
  }
  data_range(p, 1, -1, &xlo, &xhi);
  if (!(xlo < xhi)) {
    if (!(xlo <= xhi)) xlo = 0.0;
    xhi = xlo + 1.0;
  }
  xstep = nice_step(xhi - xlo); // the x axis spans the data exactly, ticks inside
  height = SVG_TOP + p->n_panels * SVG_PANEL_H - (SVG_PANEL_H - SVG_LEGEND_H - SVG_PLOT_H) + SVG_BOTTOM;
  fprintf(f, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"%.0f\" "
             "height=\"%.0f\" viewBox=\"0 0 %.0f %.0f\" font-family=\"sans-serif\">\n"
             "<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
          SVG_WIDTH, height, SVG_WIDTH, height);
  if (p->title) {
    fprintf(f, "<text x=\"%.1f\" y=\"24\" font-size=\"15\" font-weight=\"bold\" "
               "text-anchor=\"middle\">", SVG_WIDTH / 2);
    put_escaped(f, p->title);
    fputs("</text>\n", f);
  }
  for (int i = 0; i < p->n_panels; i++) write_panel(f, p, i, xlo, xhi, xstep);
  if (xlabel) {
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"13\" text-anchor=\"middle\">",
            SVG_LEFT + (SVG_WIDTH - SVG_LEFT - SVG_RIGHT) / 2, height - 12);
    put_escaped(f, xlabel);
    fputs("</text>\n", f);
  }
  fputs("</svg>\n", f);
  rc = ferror(f) ? -1 : 0;
  svg_plot_free(p);
  return rc;
}

int svg_plot_save(SvgPlot *p, const char *xlabel, const char *path) {
  FILE *f = fopen(path, "w");
  int rc, saved;
  if (!f) {
    saved = errno;
    svg_plot_free(p);
    errno = saved;
    return -1;
  }
  rc = svg_plot_end(p, xlabel, f);
  saved = errno;
  if (fclose(f) != 0) rc = -1;
  else errno = saved;
  return rc;
}
