/* The maps of `mmsim workspace`, workspace_<column>.svg (cli/workspace.h): over a sky a polar
 * map (zenith as radius, azimuth as the angle from +x toward +y, the world seen from above),
 * over a box one x-y panel per z; each point a cell in the viridis scale of cli/sweep.h, a
 * colour bar, infeasible points crossed out, failed ones grey. Plain SVG 1.1. */
#include "cli/sweep.h"
#include "cli/workspace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define PI 3.14159265358979323846
#define W 820.0
#define H 640.0
#define BAR_X 700.0
#define TOP 80.0
#define BOTTOM 580.0

typedef SweepScale Scale;

/* the scale of column k over the ok points */
static Scale scale_of(const WorkspaceSpec *s, const WsRow *rows, int k, double *tmp) {
  for (long i = 0; i < s->n_points; i++) tmp[i] = strcmp(rows[i].status, "ok") == 0 ? rows[i].v[k] : NAN;
  return sweep_scale_of(tmp, s->n_points);
}

/* a cell's fill: grey for a failed point or no value */
static void fill_of(const Scale *sc, const WsRow *r, int k, char out[8]) {
  if (strcmp(r->status, "ok") != 0 || !isfinite(r->v[k])) snprintf(out, 8, "#bbbbbb");
  else sweep_colour(sweep_scale_frac(sc, r->v[k]), out);
}

static int crossed(const WsRow *r) { return isfinite(r->v[WS_FEASIBLE]) && r->v[WS_FEASIBLE] < 0.5; }

static void colour_bar(FILE *f, const Scale *sc) {
  for (int k = 0; k < 50; k++) {
    char c[8];
    double h = (BOTTOM - TOP) / 50;
    sweep_colour((k + 0.5) / 50, c);
    fprintf(f, "<rect x=\"%g\" y=\"%.2f\" width=\"20\" height=\"%.2f\" fill=\"%s\"/>\n", BAR_X, BOTTOM - (k + 1) * h, h + 0.5, c);
  }
  for (int k = 0; k <= 5; k++) {
    double fr = k / 5.0, y = BOTTOM - fr * (BOTTOM - TOP);
    fprintf(f, "<text x=\"%g\" y=\"%.1f\">%.3g</text>\n", BAR_X + 26, y + 4, sweep_scale_value(sc, fr));
  }
  if (sc->log) fprintf(f, "<text x=\"%g\" y=\"%g\">log scale</text>\n", BAR_X, BOTTOM + 20);
}

/* the annular sector between zenith radii r0, r1 (px) and azimuths a0, a1 (rad) */
static void sector(FILE *f, double cx, double cy, double r0, double r1, double a0, double a1, const char *fill) {
  int large = a1 - a0 > PI;
  fprintf(f, "<path d=\"M%.2f %.2f A%.2f %.2f 0 %d 0 %.2f %.2f L%.2f %.2f", cx + r1 * cos(a0), cy - r1 * sin(a0), r1, r1, large,
          cx + r1 * cos(a1), cy - r1 * sin(a1), cx + r0 * cos(a1), cy - r0 * sin(a1));
  if (r0 > 0) fprintf(f, " A%.2f %.2f 0 %d 1 %.2f %.2f", r0, r0, large, cx + r0 * cos(a0), cy - r0 * sin(a0));
  fprintf(f, " Z\" fill=\"%s\" stroke=\"white\" stroke-width=\"0.5\"/>\n", fill);
}

/* an x, black on a white halo so that it shows on any colour */
static void cross_at(FILE *f, double x, double y) {
  fprintf(f, "<path d=\"M%.1f %.1f l6 6 m0 -6 l-6 6\" stroke=\"white\" stroke-width=\"3\"/>"
             "<path d=\"M%.1f %.1f l6 6 m0 -6 l-6 6\" stroke=\"black\" stroke-width=\"1.3\"/>\n", x - 3, y - 3, x - 3, y - 3);
}

static void sky_map(FILE *f, const WorkspaceSpec *s, const WsRow *rows, int k, const Scale *sc) {
  const double cx = 340, cy = 345, R = 235;
  const WorkspaceAxis *za = &s->zenith, *aa = &s->azimuth;
  double zmax = za->to > 0 ? za->to : 1;
  double dz = za->count > 1 ? (za->to - za->from) / (double)(za->count - 1) : zmax;
  double da = aa->count > 1 ? (aa->to - aa->from) / (double)(aa->count - 1) : 360;
  double rim = (zmax + 0.5 * dz) / zmax * R;
  for (long i = 0; i < s->n_points; i++) {
    const WsRow *r = &rows[i];
    char c[8];
    double z0 = fmax(0, r->coord[0] - 0.5 * dz), z1 = r->coord[0] + 0.5 * dz;
    double a0 = (r->coord[1] - 0.5 * da) * PI / 180, a1 = (r->coord[1] + 0.5 * da) * PI / 180;
    fill_of(sc, r, k, c);
    sector(f, cx, cy, z0 / zmax * R, z1 / zmax * R, a0, a1, c);
  }
  for (long i = 0; i < s->n_points; i++)
    if (crossed(&rows[i])) {
      double rr = rows[i].coord[0] / zmax * R, a = rows[i].coord[1] * PI / 180;
      cross_at(f, cx + rr * cos(a), cy - rr * sin(a));
    }
  /* rings every 15 deg (or the nicest step under four rings), spokes every 45 deg */
  double step = zmax > 45 ? 15 : (zmax > 15 ? 5 : 1);
  for (double z = step; z <= zmax + 1e-9; z += step)
    fprintf(f, "<circle cx=\"%g\" cy=\"%g\" r=\"%.2f\" fill=\"none\" stroke=\"#555\" stroke-dasharray=\"3 3\"/>"
               "<text x=\"%.1f\" y=\"%g\" font-size=\"10\">%g&#176;</text>\n", cx, cy, z / zmax * R, cx + z / zmax * R + 2, cy - 2, z);
  for (int a = 0; a < 360; a += 45) {
    double t = a * PI / 180;
    fprintf(f, "<line x1=\"%g\" y1=\"%g\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#555\" stroke-width=\"0.5\"/>"
               "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">%d&#176;</text>\n",
            cx, cy, cx + rim * cos(t), cy - rim * sin(t), cx + (rim + 18) * cos(t), cy - (rim + 18) * sin(t) + 4, a);
  }
  fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">zenith angle as radius, azimuth from +x toward +y (seen from above)</text>\n",
          cx, H - 20);
}

static void box_map(FILE *f, const WorkspaceSpec *s, const WsRow *rows, int k, const Scale *sc) {
  long nx = s->axis[0].count, ny = s->axis[1].count, nz = s->axis[2].count;
  int cols = nz < 3 ? (int)nz : 3, lines = (int)((nz + cols - 1) / cols);
  double pw = 560.0 / cols, ph = (BOTTOM - TOP - 30.0 * lines) / lines, side = fmin(pw - 50, ph);
  for (long iz = 0; iz < nz; iz++) {
    double x0 = 80 + (double)(iz % cols) * pw, y0 = TOP + 20 + (double)(iz / cols) * (ph + 30);
    double cw = side / (double)nx, chh = side / (double)ny;
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"middle\">z = %.4g m</text>\n", x0 + side / 2, y0 - 6,
            ws_axis_value(&s->axis[2], iz));
    for (long iy = 0; iy < ny; iy++)
      for (long ix = 0; ix < nx; ix++) {
        const WsRow *r = &rows[(iz * ny + iy) * nx + ix];
        char c[8];
        double x = x0 + (double)ix * cw, y = y0 + side - (double)(iy + 1) * chh;
        fill_of(sc, r, k, c);
        fprintf(f, "<rect x=\"%.2f\" y=\"%.2f\" width=\"%.2f\" height=\"%.2f\" fill=\"%s\"/>\n", x, y, cw + 0.3, chh + 0.3, c);
        if (crossed(r)) cross_at(f, x + cw / 2, y + chh / 2);
      }
    fprintf(f, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"none\" stroke=\"black\"/>\n", x0, y0, side, side);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\">%.4g</text><text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"end\">%.4g</text>\n",
            x0, y0 + side + 12, s->axis[0].from, x0 + side, y0 + side + 12, s->axis[0].to);
    fprintf(f, "<text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"end\">%.4g</text><text x=\"%.1f\" y=\"%.1f\" font-size=\"10\" text-anchor=\"end\">%.4g</text>\n",
            x0 - 3, y0 + side, s->axis[1].from, x0 - 3, y0 + 10, s->axis[1].to);
  }
  fprintf(f, "<text x=\"%g\" y=\"%g\" text-anchor=\"middle\">x (m) across, y (m) up; one panel per z</text>\n", 340.0, H - 20);
}

int ws_write_maps(const WorkspaceSpec *s, const WsRow *rows, const char *dir, char *err, size_t errlen) {
  double *tmp = malloc((size_t)s->n_points * sizeof *tmp);
  if (!tmp) return snprintf(err, errlen, "out of memory"), -1;
  for (int k = 0; k < WS_N_VALUES; k++) {
    int any = 0;
    for (long i = 0; i < s->n_points && !any; i++) any = isfinite(rows[i].v[k]);
    if (!any) continue;
    char path[4200];
    snprintf(path, sizeof path, "%s/workspace_%s.svg", dir, ws_value_names[k]);
    FILE *f = fopen(path, "w");
    if (!f) return free(tmp), snprintf(err, errlen, "cannot write '%.4000s'", path), -1;
    Scale sc = scale_of(s, rows, k, tmp);
    fprintf(f, "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" viewBox=\"0 0 %g %g\" "
               "font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n", W, H, W, H);
    fprintf(f, "<text x=\"%g\" y=\"30\" text-anchor=\"middle\" font-size=\"15\">%s of %s over the %s</text>\n", W / 2,
            ws_value_names[k], s->def->robot.body[s->body].name, s->grid == WS_SKY ? "sky" : "box");
    fprintf(f, "<text x=\"%g\" y=\"50\" text-anchor=\"middle\">&#215; no tensions within the limits hold the robot; grey: failed</text>\n", W / 2);
    if (s->grid == WS_SKY) sky_map(f, s, rows, k, &sc);
    else box_map(f, s, rows, k, &sc);
    colour_bar(f, &sc);
    fputs("</svg>\n", f);
    if (fclose(f) != 0) return free(tmp), snprintf(err, errlen, "cannot write '%.4000s'", path), -1;
  }
  free(tmp);
  return 0;
}
