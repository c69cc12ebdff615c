/* External disturbances on either platform: evaluation, breakpoints and validation of each kind,
 * synthesis of gust components, and the CSV force record (parse, copy, release). */
#include "sim/disturbance.h"
#include "sim/splitmix.h"
#include "sim/wind.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TWO_PI 6.28318530717958647692

static const char *const column_name[2][7] = {{"t", "fx", "fy", "tau"}, {"t", "fx", "fy", "fz", "mx", "my", "mz"}};

/* end of an open-ended kind (duration <= 0 means forever) */
static double dist_end(const Disturbance *d) {
  return d->duration > 0.0 ? d->start + d->duration : INFINITY;
}

/* record value at time s since start: first row held before it, last row held after it */
static void csv_interp(const ForceSeries *fs, double s, double *out) {
  size_t n = fs->n, m = (size_t)fs->m;
  if (n == 0 || !fs->t || !fs->F) {
    for (size_t j = 0; j < m; j++) out[j] = 0.0;
    return;
  }
  if (s <= fs->t[0]) {
    memcpy(out, &fs->F[0], m * sizeof out[0]);
    return;
  }
  if (s >= fs->t[n - 1]) {
    memcpy(out, &fs->F[m * (n - 1)], m * sizeof out[0]);
    return;
  }
  /* last row lo with t[lo] <= s; then t[lo + 1] > s >= t[lo] */
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    size_t mid = lo + (hi - lo) / 2;
    if (fs->t[mid] <= s) lo = mid;
    else hi = mid;
  }
  double w = (s - fs->t[lo]) / (fs->t[lo + 1] - fs->t[lo]);
  for (size_t j = 0; j < m; j++)
    out[j] = (1.0 - w) * fs->F[m * lo + j] + w * fs->F[m * (lo + 1) + j];
}

/* §5.1: F_D, F_d of eq (89); the paper applies a measured wind record scaled by 27. */
int dist_axes(const Disturbance *d) {
  return d->six ? 6 : 3;
}

void dist_eval(const Disturbance *d, double t, double *F) {
  int m = dist_axes(d);
  for (int j = 0; j < m; j++) F[j] = 0.0;
  if (!(t >= d->start)) return;
  double s = t - d->start;
  switch (d->kind) {
  case DIST_STEP:
  case DIST_PULSE:
    if (t >= dist_end(d)) return;
    memcpy(F, d->F, (size_t)m * sizeof F[0]);
    return;
  case DIST_RAMP: {
    double w = (d->duration > 0.0 && s < d->duration) ? s / d->duration : 1.0;
    for (int j = 0; j < m; j++) F[j] = w * d->F[j];
    return;
  }
  case DIST_SINE: {
    if (t >= dist_end(d)) return;
    double v = sin(TWO_PI * d->freq * s + d->phase);
    for (int j = 0; j < m; j++) F[j] = d->F[j] * v;
    return;
  }
  case DIST_GUST:
    if (t >= dist_end(d)) return;
    for (int j = 0; j < m; j++) {
      double v = d->gust.mean[j];
      for (int k = 0; k < d->gust.n[j]; k++)
        v += d->gust.amp[j][k] * sin(TWO_PI * d->gust.f[j][k] * s + d->gust.phase[j][k]);
      F[j] = v;
    }
    return;
  case DIST_CSV:
    if (t >= dist_end(d)) return;
    csv_interp(&d->csv, s, F);
    for (int j = 0; j < m; j++) F[j] *= d->scale;
    return;
  case DIST_WIND:   /* its drag depends on the state: sim/wind.h */
    return;
  }
}

int dist_breakpoints(const Disturbance *d, double t_out[2]) {
  int n = 0;
  t_out[n++] = d->start;
  /* a ramp's end is a slope break even though it holds its value; the others stop there */
  if (d->duration > 0.0) t_out[n++] = d->start + d->duration;
  return n;
}

static int check_finite(double v, const char *field, char *err, size_t errlen) {
  if (isfinite(v)) return 0;
  snprintf(err, errlen, "disturbance.%s: must be finite", field);
  return -1;
}

static int check_gust(const Gust *g, int m, char *err, size_t errlen) {
  char field[64];
  for (int j = 0; j < m; j++) {
    snprintf(field, sizeof field, "gust.mean[%d]", j);
    if (check_finite(g->mean[j], field, err, errlen)) return -1;
    if (g->n[j] < 0 || g->n[j] > GUST_MAX_COMPONENTS) {
      snprintf(err, errlen, "disturbance.gust.n[%d]: must be in 0..%d (got %d)", j,
               GUST_MAX_COMPONENTS, g->n[j]);
      return -1;
    }
    for (int k = 0; k < g->n[j]; k++) {
      snprintf(field, sizeof field, "gust.f[%d][%d]", j, k);
      if (!(isfinite(g->f[j][k]) && g->f[j][k] >= 0.0)) {
        snprintf(err, errlen, "disturbance.%s: must be finite and >= 0", field);
        return -1;
      }
      snprintf(field, sizeof field, "gust.amp[%d][%d]", j, k);
      if (check_finite(g->amp[j][k], field, err, errlen)) return -1;
      snprintf(field, sizeof field, "gust.phase[%d][%d]", j, k);
      if (check_finite(g->phase[j][k], field, err, errlen)) return -1;
    }
  }
  return 0;
}

static int check_csv(const Disturbance *d, char *err, size_t errlen) {
  const ForceSeries *fs = &d->csv;
  int m = dist_axes(d);
  if (fs->n < 1 || !fs->t || !fs->F) {
    snprintf(err, errlen, "disturbance.csv: the record has no rows");
    return -1;
  }
  if (fs->m != m) {
    snprintf(err, errlen, "disturbance.csv: the record has %d components per row, the disturbance %d", fs->m, m);
    return -1;
  }
  for (size_t i = 0; i < fs->n; i++) {
    if (!isfinite(fs->t[i])) {
      snprintf(err, errlen, "disturbance.csv: row %zu: time must be finite", i);
      return -1;
    }
    if (i > 0 && fs->t[i] < fs->t[i - 1]) {
      snprintf(err, errlen, "disturbance.csv: row %zu: time goes backwards", i);
      return -1;
    }
    for (int j = 0; j < m; j++) {
      if (!isfinite(fs->F[(size_t)m * i + j])) {
        snprintf(err, errlen, "disturbance.csv: row %zu: %s must be finite", i, column_name[d->six][1 + j]);
        return -1;
      }
    }
  }
  return check_finite(d->scale, "scale", err, errlen);
}

int dist_check(const Disturbance *d, char *err, size_t errlen) {
  char field[16];
  if (d->kind < DIST_STEP || d->kind > DIST_WIND) {
    snprintf(err, errlen, "disturbance.kind: unknown kind %d", (int)d->kind);
    return -1;
  }
  if (d->target < 0) {
    snprintf(err, errlen, "disturbance.target: must be a body index >= 0, got %d", d->target);
    return -1;
  }
  if (check_finite(d->start, "start", err, errlen)) return -1;
  if (check_finite(d->duration, "duration", err, errlen)) return -1;
  if ((d->kind == DIST_PULSE || d->kind == DIST_RAMP) && !(d->duration > 0.0)) {
    snprintf(err, errlen, "disturbance.duration: must be > 0 for a %s",
             d->kind == DIST_PULSE ? "pulse" : "ramp");
    return -1;
  }
  switch (d->kind) {
  case DIST_STEP:
  case DIST_PULSE:
  case DIST_RAMP:
  case DIST_SINE:
    for (int j = 0; j < dist_axes(d); j++) {
      snprintf(field, sizeof field, "F[%d]", j);
      if (check_finite(d->F[j], field, err, errlen)) return -1;
    }
    if (d->kind != DIST_SINE) return 0;
    if (!(isfinite(d->freq) && d->freq > 0.0)) {
      snprintf(err, errlen, "disturbance.freq: must be finite and > 0 for a sine");
      return -1;
    }
    return check_finite(d->phase, "phase", err, errlen);
  case DIST_GUST:
    return check_gust(&d->gust, dist_axes(d), err, errlen);
  case DIST_CSV:
    return check_csv(d, err, errlen);
  case DIST_WIND:
    return check_gust(&d->gust, 3, err, errlen) || wind_check(d, err, errlen) ? -1 : 0;
  }
  return 0;
}

/* Wind turbulence of §5.1 as a sum of sines: von Karman-like spectrum S(f) = (1 + (f/f_c)^2)^(-5/6).
 * Phases are drawn N per axis in the order x, y, torque (x, y, z, mx, my, mz), also for an axis with sigma = 0, so
 * the phases of one axis do not depend on the sigma of another. */
int gust_synthesize(int m, const double *mean, const double *sigma, double f_c, double f_min,
                    double f_max, int N, uint64_t seed, Gust *out, char *err, size_t errlen) {
  for (int j = 0; j < m; j++) {
    if (!isfinite(mean[j])) {
      snprintf(err, errlen, "gust.mean[%d]: must be finite", j);
      return -1;
    }
    if (!(isfinite(sigma[j]) && sigma[j] >= 0.0)) {
      snprintf(err, errlen, "gust.sigma[%d]: must be finite and >= 0", j);
      return -1;
    }
  }
  if (!(isfinite(f_c) && f_c > 0.0)) {
    snprintf(err, errlen, "gust.f_c: must be finite and > 0");
    return -1;
  }
  if (!(isfinite(f_min) && f_min > 0.0)) {
    snprintf(err, errlen, "gust.f_min: must be finite and > 0");
    return -1;
  }
  if (!(isfinite(f_max) && f_max >= f_min)) {
    snprintf(err, errlen, "gust.f_max: must be finite and >= f_min");
    return -1;
  }
  if (N < 1 || N > GUST_MAX_COMPONENTS) {
    snprintf(err, errlen, "gust.N: must be in 1..%d (got %d)", GUST_MAX_COMPONENTS, N);
    return -1;
  }
  if (N > 1 && !(f_max > f_min)) {
    snprintf(err, errlen, "gust.f_max: must be > f_min for more than one component");
    return -1;
  }

  memset(out, 0, sizeof *out);
  double f[GUST_MAX_COMPONENTS], shape[GUST_MAX_COMPONENTS], sum2 = 0.0;
  for (int k = 0; k < N; k++) {
    f[k] = N == 1 ? f_min : f_min * pow(f_max / f_min, (double)k / (double)(N - 1));
    double r = f[k] / f_c;
    shape[k] = sqrt(pow(1.0 + r * r, -5.0 / 6.0) * f[k]);
    sum2 += shape[k] * shape[k];
  }
  uint64_t state = seed;
  for (int j = 0; j < m; j++) {
    out->mean[j] = mean[j];
    out->n[j] = sigma[j] > 0.0 ? N : 0;
    double c = sigma[j] * sqrt(2.0 / sum2);   /* sum amp^2 / 2 = sigma^2 */
    for (int k = 0; k < N; k++) {
      double u = (double)(splitmix64_next(&state) >> 11) * (1.0 / 9007199254740992.0);
      if (sigma[j] > 0.0) {
        out->f[j][k] = f[k];
        out->amp[j][k] = c * shape[k];
        out->phase[j][k] = TWO_PI * u;
      }
    }
  }
  return 0;
}

int dist_copy(Disturbance *dst, const Disturbance *src) {
  *dst = *src;
  dst->csv.n = 0;
  dst->csv.t = NULL;
  dst->csv.F = NULL;
  if (src->csv.n == 0 || !src->csv.t || !src->csv.F) return 0;
  size_t n = src->csv.n;
  double *t = malloc(n * sizeof *t);
  size_t m = (size_t)src->csv.m;
  double *F = malloc(m * n * sizeof *F);
  if (!t || !F) {
    free(t);
    free(F);
    return -1;
  }
  memcpy(t, src->csv.t, n * sizeof *t);
  memcpy(F, src->csv.F, m * n * sizeof *F);
  dst->csv.n = n;
  dst->csv.t = t;
  dst->csv.F = F;
  return 0;
}

void dist_free(Disturbance *d) {
  forceseries_free(&d->csv);
}

void forceseries_free(ForceSeries *fs) {
  free(fs->t);
  free(fs->F);
  fs->n = 0;
  fs->t = NULL;
  fs->F = NULL;
}

static int is_blank(const char *s) {
  for (; *s; s++)
    if (!isspace((unsigned char)*s)) return 0;
  return 1;
}

/* Parse "a,b,c,..." of k numbers (spaces allowed around them) into v. 0 ok, -1 malformed. Sets
 * *no_number if the first field is not a number at all (a header). */
static int parse_row(const char *s, int k, double *v, int *no_number) {
  char *end;
  *no_number = 0;
  for (int i = 0; i < k; i++) {
    while (*s == ' ' || *s == '\t') s++;
    v[i] = strtod(s, &end);
    if (end == s) {
      if (i == 0) *no_number = 1;
      return -1;
    }
    s = end;
    while (*s == ' ' || *s == '\t' || *s == '\r') s++;
    if (i < k - 1) {
      if (*s != ',') return -1;
      s++;
    }
  }
  return *s == '\0' ? 0 : -1;
}

int forceseries_parse(const char *text, size_t len, int m, ForceSeries *out, char *err, size_t errlen) {
  const char *const *col = column_name[m == 6];
  const char *cols = m == 6 ? "7 numbers t,fx,fy,fz,mx,my,mz" : "4 numbers t,fx,fy,tau";
  memset(out, 0, sizeof *out);
  out->m = m == 6 ? 6 : 3;
  m = out->m;
  /* rows <= lines; one NUL-terminated copy of the longest line is enough scratch */
  size_t lines = 1, longest = 0, cur = 0;
  for (size_t i = 0; i < len; i++) {
    if (text[i] == '\n') {
      lines++;
      cur = 0;
    } else if (++cur > longest) {
      longest = cur;
    }
  }
  char *buf = malloc(longest + 1);
  out->t = malloc(lines * sizeof *out->t);
  out->F = malloc((size_t)m * lines * sizeof *out->F);
  if (!buf || !out->t || !out->F) {
    snprintf(err, errlen, "csv: out of memory");
    goto fail;
  }

  int seen_content = 0;
  size_t lineno = 0, pos = 0;
  while (pos < len) {
    const char *nl = memchr(text + pos, '\n', len - pos);
    size_t n = nl ? (size_t)(nl - (text + pos)) : len - pos;
    lineno++;
    if (memchr(text + pos, '\0', n)) {
      snprintf(err, errlen, "line %zu: contains a NUL byte", lineno);
      goto fail;
    }
    memcpy(buf, text + pos, n);
    buf[n] = '\0';
    pos += n + 1;
    if (is_blank(buf)) continue;

    double v[1 + DIST_MAX_AXES];
    int no_number;
    int rc = parse_row(buf, m + 1, v, &no_number);
    if (rc != 0 && no_number && !seen_content) {   /* header */
      seen_content = 1;
      continue;
    }
    seen_content = 1;
    if (rc != 0) {
      snprintf(err, errlen, "line %zu: expected %s", lineno, cols);
      goto fail;
    }
    for (int i = 0; i <= m; i++) {
      if (!isfinite(v[i])) {
        snprintf(err, errlen, "line %zu: %s is not finite", lineno, col[i]);
        goto fail;
      }
    }
    if (out->n > 0 && v[0] < out->t[out->n - 1]) {
      snprintf(err, errlen, "line %zu: time goes backwards (%g after %g)", lineno, v[0],
               out->t[out->n - 1]);
      goto fail;
    }
    out->t[out->n] = v[0];
    memcpy(&out->F[(size_t)m * out->n], &v[1], (size_t)m * sizeof v[1]);
    out->n++;
  }
  if (out->n == 0) {
    snprintf(err, errlen, "csv: no data rows (expected lines of %s)", cols);
    goto fail;
  }
  free(buf);
  return 0;

fail:
  free(buf);
  forceseries_free(out);
  return -1;
}
