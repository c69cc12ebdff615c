/* A small SVG line-plot writer for the mmsim figures: time series in one or more panels
 * stacked vertically with a shared x axis, each with ticks, a y label (with its unit) and a
 * legend (one row above the panel); a title on top. Plain SVG 1.1, no scripts, readable in any browser.
 *
 * Usage:
 *   SvgPlot *p = svg_plot_begin("Fig. 9: Cartesian forces on the macro platform", 3);
 *   svg_panel(p, "F_x (N)");
 *   svg_series(p, "with limb inertia", t, fx, n, SVG_SOLID);
 *   svg_series(p, "rho = 0", t, fx0, n, SVG_DASHED);
 *   svg_panel(p, "F_y (N)");
 *   ...
 *   svg_plot_end(p, "t (s)", file);   // writes the SVG and frees p (also on error)
 *
 * Series data are copied, so the caller's arrays need live only during the svg_series call.
 * Axes are scaled to the data (nice round ticks); NaN and infinite samples break the line. */
#ifndef MMSIM_SVG_H
#define MMSIM_SVG_H

#include <stddef.h>
#include <stdio.h>

typedef enum { SVG_SOLID, SVG_DASHED, SVG_DOTTED } SvgStyle;

typedef struct SvgPlot SvgPlot;

/* Starts a figure of n_panels panels (1..16), 800 px wide and 240 px per panel. The title
 * may be NULL. Returns NULL on allocation failure or a bad n_panels. */
SvgPlot *svg_plot_begin(const char *title, int n_panels);

/* Moves to the next panel (the first call selects panel 0) and names its y axis, e.g.
 * "F_x (N)"; ylabel may be NULL. Returns the panel index, or -1 when all panels are used. */
int svg_panel(SvgPlot *p, const char *ylabel);

/* Fixes the current panel's y range instead of scaling it to the data (ymin < ymax). */
void svg_panel_yrange(SvgPlot *p, double ymin, double ymax);

/* Adds a line to the current panel: the points (x[i], y[i*y_stride]), i < n. Colours cycle
 * per panel; style picks solid, dashed or dotted. label (may be NULL: no legend entry) is
 * copied. svg_series is svg_series_stride with y_stride = 1. Returns 0, or -1 on allocation
 * failure or when no panel has been selected. */
int svg_series(SvgPlot *p, const char *label, const double *x, const double *y, size_t n,
               SvgStyle style);
int svg_series_stride(SvgPlot *p, const char *label, const double *x, const double *y,
                      size_t n, size_t y_stride, SvgStyle style);

/* Writes the figure to f with xlabel (e.g. "t (s)", may be NULL) under the bottom panel, and
 * frees p. Returns 0, or -1 if writing failed. p may be NULL (returns -1). */
int svg_plot_end(SvgPlot *p, const char *xlabel, FILE *f);

/* Frees p without writing it. NULL-safe. */
void svg_plot_free(SvgPlot *p);

/* svg_plot_end to the file at path (created or truncated). Returns 0 or -1 (errno set). */
int svg_plot_save(SvgPlot *p, const char *xlabel, const char *path);

#endif
