/* The rows of sweep.csv (cli/sweep.h): written from a run's summary, read back for sweep.json,
 * the figures and --resume. */
#include "cli/sweep.h"
#include "cli/runner.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* appends to a buffer, remembering an overflow */
typedef struct Buf {
  char *p;
  size_t cap, len;
  int over;
} Buf;

static void put(Buf *b, const char *fmt, ...) {
  va_list ap;
  if (b->over) return;
  va_start(ap, fmt);
  int n = vsnprintf(b->p + b->len, b->cap - b->len, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= b->cap - b->len) b->over = 1;
  else b->len += (size_t)n;
}

/* text as one CSV cell: quoted when it holds a comma, a quote or a line break */
static void put_cell(Buf *b, const char *text) {
  if (!strpbrk(text, ",\"\r\n")) {
    put(b, "%s", text);
    return;
  }
  put(b, "\"");
  for (const char *c = text; *c; c++) put(b, *c == '"' ? "\"\"" : "%c", *c);
  put(b, "\"");
}

/* run index's value of axis a (a < 0: the draw of variable -a - 1) as a cell */
static void put_value(Buf *b, const SweepSpec *s, long index, int a) {
  static char t[SWEEP_ROW_MAX];
  int n = a >= 0 ? codec_sweep_axis_text(s, a, codec_sweep_axis_k(s, index, a), t, sizeof t)
                 : snprintf(t, sizeof t, "%s", sim_num(codec_sweep_draw(s, index, -a - 1)).s);
  if (n < 0) b->over = 1;
  else put_cell(b, t);
}

int sweep_csv_header(const SweepSpec *s, char *buf, size_t cap) {
  Buf b = {buf, cap, 0, 0};
  SweepColumns cols;
  sweep_columns(s, &cols);
  put(&b, "index");
  for (int a = 0; a < s->n_axes; a++) put(&b, ",%s", s->axes[a].path);
  for (int v = 0; v < s->n_vars; v++) put(&b, ",%s", s->vars[v].path);
  put(&b, ",status,message,warnings");
  for (int c = 0; c < cols.n_csv; c++) {
    char name[96];
    sweep_column_name(&cols, cols.csv[c], name, sizeof name);
    put(&b, ",%s", name);
  }
  put(&b, ",wall_s\n");
  return b.over ? -1 : (int)b.len;
}

int sweep_csv_row(const SweepSpec *s, const SweepColumns *cols, long index, const char *status, const Summary *sum,
                  double wall_s, char *buf, size_t cap) {
  Buf b = {buf, cap, 0, 0};
  int timed_out = strcmp(status, "timeout") == 0;
  put(&b, "%ld", index);
  for (int a = 0; a < s->n_axes; a++) {
    put(&b, ",");
    put_value(&b, s, index, a);
  }
  for (int v = 0; v < s->n_vars; v++) {
    put(&b, ",");
    put_value(&b, s, index, -v - 1);
  }
  put(&b, ",%s,", status);
  put_cell(&b, sum->message);
  put(&b, ",");
  if (!timed_out) {
    static char warn[1200];
    summary_warnings_text(sum, warn, sizeof warn);
    put_cell(&b, warn);
  }
  for (int c = 0; c < cols->n_csv; c++) {
    double v = sweep_column_value(cols, cols->csv[c], sum);
    /* a run cut by the wall clock stopped at a time that depends on the machine */
    if (isfinite(v) && !timed_out) put(&b, ",%.9g", v);
    else put(&b, ",");
  }
  put(&b, ",%.6f\n", wall_s);
  return b.over ? -1 : (int)b.len;
}

long sweep_row_index(const char *row) {
  char *end;
  if (!(row[0] >= '0' && row[0] <= '9')) return -1;
  long i = strtol(row, &end, 10);
  return *end == ',' ? i : -1;
}

/* the next cell of a CSV row at *p (unquoted into cell); 0 ok, -1 at the end of the row */
static int next_cell(const char **p, char *cell, size_t cap) {
  const char *c = *p;
  size_t n = 0;
  if (*c == '\0' || *c == '\n') return -1;
  if (*c == '"') {
    for (c++; *c; c++) {
      if (*c == '"' && *++c != '"') break;   /* "" is a quote, " alone ends the cell */
      if (n + 1 < cap) cell[n++] = *c;
    }
  } else {
    for (; *c && *c != ',' && *c != '\n'; c++)
      if (n + 1 < cap) cell[n++] = *c;
  }
  cell[n] = '\0';
  if (*c == ',') c++;
  *p = c;
  return 0;
}

int sweep_row_parse(const SweepSpec *s, const SweepColumns *cols, const char *row, SweepRowValues *out) {
  static char cell[SWEEP_ROW_MAX];
  const char *p = row;
  int skip = 1 + s->n_axes + s->n_vars;
  for (int i = 0; i < skip; i++)
    if (next_cell(&p, cell, sizeof cell)) return -1;
  if (next_cell(&p, cell, sizeof cell)) return -1;
  snprintf(out->status, sizeof out->status, "%.31s", cell);
  if (next_cell(&p, cell, sizeof cell)) return -1;   /* message */
  if (next_cell(&p, cell, sizeof cell)) return -1;   /* warnings */
  for (int k = 0; k < SWEEP_MAX_COLUMNS; k++) out->value[k] = NAN;
  for (int c = 0; c < cols->n_csv; c++) {
    if (next_cell(&p, cell, sizeof cell)) return -1;
    out->value[cols->csv[c]] = cell[0] ? strtod(cell, NULL) : NAN;
  }
  if (next_cell(&p, cell, sizeof cell)) return -1;
  out->wall_s = strtod(cell, NULL);
  return *p == '\0' || *p == '\n' ? 0 : -1;   /* no cell left: a row of this layout */
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

int sweep_write_json(const SweepSpec *s, char *const *rows, const SweepStart *start, const char *path,
                     char *err, size_t errlen) {
  static SweepReport r;
  static SweepRowValues v;
  long n = s->n_runs;
  static SweepColumns cols;
  sweep_columns(s, &cols);
  int obj = s->objective_key[0] ? sweep_column_find(&cols, s->objective_key) : -1, nc = cols.n;
  static char names[SWEEP_MAX_COLUMNS][96];
  double *vals = malloc((size_t)n * SWEEP_MAX_COLUMNS * sizeof *vals), *col = malloc((size_t)n * sizeof *col);
  unsigned char *ok = malloc((size_t)n);
  int rc = -1;
  memset(&r, 0, sizeof r);
  r.processes = start->processes;
  r.wall_s = start->wall_s;
  r.rank_runs = start->rank_runs;
  r.rank_busy_s = start->rank_busy_s;
  r.best_index = -1;
  if (!vals || !col || !ok) {
    snprintf(err, errlen, "out of memory");
    goto done;
  }
  for (int st = 0; st < RUNNER_N_STATUS; st++) r.status[r.n_status++] = runner_status_name((RunnerStatus)st);
  for (long i = 0; i < n; i++) {
    if (sweep_row_parse(s, &cols, rows[i], &v)) {
      snprintf(err, errlen, "run %ld: malformed row", i);
      goto done;
    }
    int st = 0;
    while (st < r.n_status && strcmp(r.status[st], v.status) != 0) st++;
    if (st == r.n_status) {
      snprintf(err, errlen, "run %ld: unknown status '%s'", i, v.status);
      goto done;
    }
    r.count[st]++;
    ok[i] = st == RUNNER_OK;
    memcpy(vals + (size_t)i * SWEEP_MAX_COLUMNS, v.value, sizeof v.value);
    double x = v.value[obj >= 0 ? obj : 0];
    if (obj >= 0 && ok[i] && isfinite(x) &&
        (r.best_index < 0 || (s->objective_max ? x > r.best_value : x < r.best_value))) {
      r.best_index = i;
      r.best_value = x;
    }
  }
  int kept = 0;                     /* statuses that occurred, and "ok" always */
  for (int st = 0; st < r.n_status; st++)
    if (st == RUNNER_OK || r.count[st]) r.status[kept] = r.status[st], r.count[kept++] = r.count[st];
  r.n_status = kept;
  for (int k = 0; k < nc && r.n_keys < SWEEP_REPORT_MAX_KEYS; k++) {
    if (sweep_column_name(&cols, k, names[k], sizeof names[k])) continue;
    SweepKeyStats *ks = &r.keys[r.n_keys++];
    long m = 0;
    for (long i = 0; i < n; i++) {
      double x = vals[(size_t)i * SWEEP_MAX_COLUMNS + k];
      if (ok[i] && isfinite(x)) col[m++] = x;
    }
    qsort(col, (size_t)m, sizeof *col, cmp_double);
    ks->key = names[k];
    ks->n = m;
    ks->min = m ? col[0] : NAN;
    ks->max = m ? col[m - 1] : NAN;
    ks->median = m ? (m % 2 ? col[m / 2] : 0.5 * (col[m / 2 - 1] + col[m / 2])) : NAN;
  }
  rc = codec_sweep_write_report(s, &r, path, err, errlen);
done:
  free(vals);
  free(col);
  free(ok);
  return rc;
}
