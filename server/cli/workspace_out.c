/* The rows of `mmsim workspace` (journal lines and workspace.csv) and summary.json
 * (cli/workspace.h, docs/workspace.md). Numbers as %.9g, empty for NaN; the rows are the same
 * whatever the number of processes. */
#include "cli/workspace.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const ws_value_names[WS_N_VALUES] = {
  "feasible", "tau_min_N", "tau_max_N", "margin_N", "margin_frac", "k_trans_min_N_per_m", "k_rot_min_Nm_per_rad",
  "compliance_los_m_per_kN", "pos_err_max_mm", "pos_err_rms_mm", "below_pos_err_max_mm", "below_pos_err_rms_mm",
};

static const char *const sky_coords[3] = {"zenith_deg", "azimuth_deg", NULL};
static const char *const box_coords[3] = {"x_m", "y_m", "z_m"};

static int n_coords(const WorkspaceSpec *s) { return s->grid == WS_SKY ? 2 : 3; }
static const char *coord_name(const WorkspaceSpec *s, int k) { return s->grid == WS_SKY ? sky_coords[k] : box_coords[k]; }

/* appends to buf at *len; -1 once it does not fit */
static int put(char *buf, size_t cap, size_t *len, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = *len < cap ? vsnprintf(buf + *len, cap - *len, fmt, ap) : -1;
  va_end(ap);
  if (n < 0 || (size_t)n >= cap - *len) return -1;
  *len += (size_t)n;
  return 0;
}

static int put_num(char *buf, size_t cap, size_t *len, double v) {
  return isfinite(v) ? put(buf, cap, len, ",%.9g", v) : put(buf, cap, len, ",");
}

/* the csv cells after the index: coordinates, status, values */
static int put_cells(const WorkspaceSpec *s, const WsRow *row, char *buf, size_t cap, size_t *len) {
  for (int k = 0; k < n_coords(s); k++)
    if (put(buf, cap, len, k ? ",%.9g" : "%.9g", row->coord[k])) return -1;
  if (put(buf, cap, len, ",%s", row->status)) return -1;
  for (int k = 0; k < WS_N_VALUES; k++)
    if (put_num(buf, cap, len, row->v[k])) return -1;
  return 0;
}

int ws_row_format(const WorkspaceSpec *s, const WsRow *row, char *buf, size_t cap) {
  size_t len = 0;
  char msg[sizeof row->message];
  snprintf(msg, sizeof msg, "%s", row->message);
  for (char *c = msg; *c; c++)
    if (*c == ',' || *c == '"' || *c == '\n' || *c == '\r') *c = *c == ',' ? ';' : (*c == '"' ? '\'' : ' ');
  if (put(buf, cap, &len, "%ld,", row->index) || put_cells(s, row, buf, cap, &len) || put(buf, cap, &len, ",%s\n", msg))
    return -1;
  return (int)len;
}

/* the next cell at *p into cell; 0 ok, -1 at the end of the line */
static int next_cell(const char **p, char *cell, size_t cap) {
  const char *c = *p;
  size_t n = 0;
  if (*c == '\0' || *c == '\n') return -1;
  while (*c && *c != ',' && *c != '\n') {
    if (n + 1 < cap) cell[n++] = *c;
    c++;
  }
  cell[n] = '\0';
  *p = *c == ',' ? c + 1 : c;
  return 0;
}

static int cell_number(const char *cell, double *v) {
  char *end;
  if (!*cell) return *v = NAN, 0;
  errno = 0;
  *v = strtod(cell, &end);
  return *end || errno ? -1 : 0;
}

int ws_row_parse(const WorkspaceSpec *s, const char *line, WsRow *row) {
  char cell[WS_ROW_MAX];
  const char *p = line;
  memset(row, 0, sizeof *row);
  if (next_cell(&p, cell, sizeof cell)) return -1;
  char *end;
  row->index = strtol(cell, &end, 10);
  if (*end || row->index < 0 || row->index >= s->n_points) return -1;
  row->coord[2] = NAN;
  for (int k = 0; k < n_coords(s); k++)
    if (next_cell(&p, cell, sizeof cell) || cell_number(cell, &row->coord[k])) return -1;
  if (next_cell(&p, cell, sizeof cell)) return -1;
  snprintf(row->status, sizeof row->status, "%.31s", cell);
  for (int k = 0; k < WS_N_VALUES; k++) {
    if (*p == '\n' || *p == '\0') return -1;
    if (*p == ',') {               /* an empty cell */
      row->v[k] = NAN;
      p++;
      continue;
    }
    if (next_cell(&p, cell, sizeof cell) || cell_number(cell, &row->v[k])) return -1;
  }
  if (*p != '\n' && next_cell(&p, cell, sizeof cell) == 0) snprintf(row->message, sizeof row->message, "%.255s", cell);
  return 0;
}

static int write_csv(const WorkspaceSpec *s, const WsRow *rows, const char *dir, char *err, size_t errlen) {
  char path[4200], tmp[4300], line[WS_ROW_MAX];
  snprintf(path, sizeof path, "%s/workspace.csv", dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  int bad = !f;
  for (int k = 0; f && k < n_coords(s); k++) bad |= fprintf(f, "%s,", coord_name(s, k)) < 0;
  if (f) bad |= fprintf(f, "status") < 0;
  for (int k = 0; f && k < WS_N_VALUES; k++) bad |= fprintf(f, ",%s", ws_value_names[k]) < 0;
  if (f) bad |= fputc('\n', f) == EOF;
  for (long i = 0; f && !bad && i < s->n_points; i++) {
    size_t len = 0;
    bad |= put_cells(s, &rows[i], line, sizeof line, &len) != 0 || fprintf(f, "%s\n", line) < 0;
  }
  if (f && fclose(f) != 0) bad = 1;
  if (bad || rename(tmp, path) != 0) return snprintf(err, errlen, "cannot write '%.4000s'", path), -1;
  return 0;
}

/* a JSON number or null */
static void jnum(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.9g", v);
  else fputs("null", f);
}

/* "where": the point's coordinates */
static void jwhere(FILE *f, const WorkspaceSpec *s, const WsRow *r) {
  fputs("{", f);
  for (int k = 0; k < n_coords(s); k++) {
    fprintf(f, "%s\"%s\": ", k ? ", " : "", coord_name(s, k));
    jnum(f, r->coord[k]);
  }
  fputs("}", f);
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

/* "key": {"min"/"max" (worst), "median", "worst_at"} over the ok points with a value; worst is
 * the largest if worst_high, else the smallest */
static void jstat(FILE *f, const WorkspaceSpec *s, const WsRow *rows, int k, int worst_high, double *tmp, int last) {
  long n = 0, at = -1;
  for (long i = 0; i < s->n_points; i++) {
    double v = rows[i].v[k];
    if (strcmp(rows[i].status, "ok") != 0 || !isfinite(v)) continue;
    tmp[n++] = v;
    if (at < 0 || (worst_high ? v > rows[at].v[k] : v < rows[at].v[k])) at = i;
  }
  fprintf(f, "  \"%s\": {\"points\": %ld, \"median\": ", ws_value_names[k], n);
  qsort(tmp, (size_t)n, sizeof *tmp, cmp_double);
  jnum(f, n ? (n % 2 ? tmp[n / 2] : 0.5 * (tmp[n / 2 - 1] + tmp[n / 2])) : NAN);
  fprintf(f, ", \"worst\": ");
  jnum(f, at >= 0 ? rows[at].v[k] : NAN);
  fprintf(f, ", \"worst_at\": ");
  if (at >= 0) jwhere(f, s, &rows[at]);
  else fputs("null", f);
  fprintf(f, "}%s\n", last ? "" : ",");
}

static int write_summary(const WorkspaceSpec *s, const WsRow *rows, const char *dir, char *err, size_t errlen) {
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  double *tmp = malloc((size_t)s->n_points * sizeof *tmp);
  FILE *f = tmp ? fopen(path, "w") : NULL;
  if (!f) {
    free(tmp);
    return snprintf(err, errlen, "cannot write '%.4000s'", path), -1;
  }
  long ok = 0, with = 0, feasible = 0, failed = 0;
  for (long i = 0; i < s->n_points; i++) {
    int is_ok = strcmp(rows[i].status, "ok") == 0;
    ok += is_ok;
    failed += !is_ok;
    if (is_ok && isfinite(rows[i].v[WS_FEASIBLE])) with++, feasible += rows[i].v[WS_FEASIBLE] > 0.5;
  }
  fprintf(f, "{\n  \"grid\": \"%s\",\n  \"body\": \"%s\",\n  \"points\": %ld,\n  \"ok\": %ld,\n  \"failed\": %ld,\n",
          s->grid == WS_SKY ? "sky" : "box", s->def->robot.body[s->body].name, s->n_points, ok, failed);
  fprintf(f, "  \"feasible_fraction\": ");
  jnum(f, with ? (double)feasible / (double)with : NAN);
  fprintf(f, ",\n");
  /* margins and stiffness are worst when low, compliance and errors when high */
  static const int keys[] = {WS_MARGIN, WS_MARGIN_FRAC, WS_TAU_MAX, WS_K_TRANS, WS_K_ROT, WS_COMPLIANCE,
                             WS_ERR_MAX, WS_ERR_RMS, WS_BELOW_ERR_MAX, WS_BELOW_ERR_RMS};
  static const int high[] = {0, 0, 1, 0, 0, 1, 1, 1, 1, 1};
  int nk = (int)(sizeof keys / sizeof keys[0]);
  for (int k = 0; k < nk; k++) jstat(f, s, rows, keys[k], high[k], tmp, 0);
  fprintf(f, "  \"failures\": [");
  long shown = 0;
  for (long i = 0; i < s->n_points && shown < 100; i++) {
    if (strcmp(rows[i].status, "ok") == 0) continue;
    fprintf(f, "%s\n    {\"index\": %ld, \"at\": ", shown++ ? "," : "", i);
    jwhere(f, s, &rows[i]);
    fprintf(f, ", \"status\": \"%s\", \"message\": \"", rows[i].status);
    for (const char *c = rows[i].message; *c; c++)
      if (*c == '\\' || (unsigned char)*c < 0x20) fputc(' ', f);
      else fputc(*c, f);
    fputs("\"}", f);
  }
  fprintf(f, "%s]\n}\n", shown ? "\n  " : "");
  free(tmp);
  if (fclose(f) != 0) return snprintf(err, errlen, "cannot write '%.4000s'", path), -1;
  return 0;
}

int ws_write_outputs(const WorkspaceSpec *s, const WsRow *rows, const char *dir, char *err, size_t errlen) {
  if (write_csv(s, rows, dir, err, errlen) || write_summary(s, rows, dir, err, errlen)) return -1;
  return ws_write_maps(s, rows, dir, err, errlen);
}
