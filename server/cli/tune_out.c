/* The outputs of `mmsim tune` (tune_run.h): tune.csv (every evaluation in order), summary.json
 * (the best evaluation, the baseline, counts per start), best.json (the scenario at the best
 * parameters, every field written, its robot inline: runnable from anywhere) and
 * convergence.svg (the best feasible objective so far against evaluations, one line per start). */
#include "cli/tune_run.h"
#include "cli/svg.h"
#include "codec/codec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* the best row: the lowest score of the feasible ok rows, else of all; the first on a tie */
static long best_row(const TuneRow *r, long n) {
  long best = -1;
  for (int pass = 0; pass < 2 && best < 0; pass++)
    for (long i = 0; i < n; i++)
      if ((pass || (r[i].feasible && strcmp(r[i].status, "ok") == 0)) && (best < 0 || r[i].score < r[best].score)) best = i;
  return best;
}

static int write_csv(const TuneJudge *j, const char *dir, char **rows, long n, char *err, size_t errlen) {
  char path[4200], head[TUNE_ROW_MAX];
  snprintf(path, sizeof path, "%s/tune.csv", dir);
  FILE *f = fopen(path, "w");
  if (!f || tune_csv_header(j, head, sizeof head) < 0 || fputs(head, f) < 0) goto fail;
  for (long i = 0; i < n; i++)
    if (fputs(rows[i], f) < 0) goto fail;
  if (fclose(f) == 0) return 0;
  f = NULL;
fail:
  if (f) fclose(f);
  return snprintf(err, errlen, "cannot write '%.1000s'", path), -1;
}

static int write_best(const TuneSpec *s, const char *dir, const TuneRow *b, char *err, size_t errlen) {
  char path[4200], msg[1024];
  const double *v = b->start < 0 ? NULL : b->values;
  cJSON *o = NULL, *doc = codec_tune_doc(s, v, -1, msg, sizeof msg);
  if (doc) codec_spec_read(&s->sc, doc, NULL, &o, msg, sizeof msg);
  snprintf(path, sizeof path, "%s/best.json", dir);
  int rc = o ? codec_write_file(path, o, msg, sizeof msg) : -1;
  cJSON_Delete(o);
  return rc ? snprintf(err, errlen, "best.json: %s", o ? msg : "cannot build the scenario"), -1 : 0;
}

static cJSON *num_or_null(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static int write_summary(const TuneSpec *s, const char *dir, const TuneRow *r, long n, long best, char *err, size_t errlen) {
  char path[4200], msg[512];
  cJSON *o = cJSON_CreateObject(), *b = cJSON_AddObjectToObject(o, "best"), *ps = cJSON_AddObjectToObject(b, "parameters");
  cJSON *base = cJSON_AddObjectToObject(o, "baseline"), *starts = cJSON_AddArrayToObject(o, "starts");
  const TuneRow *x = &r[best];
  cJSON_AddItemToObject(b, "objective", num_or_null(x->objective));
  cJSON_AddNumberToObject(b, "score", x->score);
  cJSON_AddBoolToObject(b, "feasible", x->feasible);
  cJSON_AddNumberToObject(b, "start", x->start);
  cJSON_AddNumberToObject(b, "evaluation", (double)x->eval);
  for (int p = 0; p < s->n_params; p++) cJSON_AddItemToObject(ps, s->params[p].path, num_or_null(x->values[p]));
  cJSON_AddNumberToObject(o, "evaluations", (double)(n - 1));
  cJSON_AddItemToObject(base, "objective", num_or_null(r[0].objective));
  cJSON_AddBoolToObject(base, "feasible", r[0].feasible);
  cJSON_AddStringToObject(base, "status", r[0].status);
  cJSON_AddStringToObject(o, "algorithm", codec_tune_algorithm_name(s->algorithm));
  for (int st = 0; st < s->starts; st++) {
    long k = 0, ok = 0;
    double bo = INFINITY;
    for (long i = 1; i < n; i++)
      if (r[i].start == st) {
        k++;
        ok += strcmp(r[i].status, "ok") == 0;
        if (r[i].feasible && r[i].objective < bo) bo = r[i].objective;
      }
    cJSON *e = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "start", st);
    cJSON_AddNumberToObject(e, "evaluations", (double)k);
    cJSON_AddNumberToObject(e, "ok", (double)ok);
    cJSON_AddItemToObject(e, "best_objective", num_or_null(bo));
    cJSON_AddItemToArray(starts, e);
  }
  snprintf(path, sizeof path, "%s/summary.json", dir);
  int rc = codec_write_file(path, o, msg, sizeof msg);
  cJSON_Delete(o);
  return rc ? snprintf(err, errlen, "summary.json: %s", msg), -1 : 0;
}

static int write_svg(const TuneSpec *s, const char *dir, const TuneRow *r, long n, char *err, size_t errlen) {
  char path[4200], label[32];
  double *x = malloc(sizeof(double) * (size_t)n), *y = malloc(sizeof(double) * (size_t)n);
  SvgPlot *p = x && y ? svg_plot_begin("mmsim tune: the best feasible objective so far, per start", 1) : NULL;
  if (p) svg_panel(p, "objective");
  for (int st = 0; p && st < s->starts; st++) {
    size_t m = 0;
    double best = NAN;
    for (long i = 1; i < n; i++)
      if (r[i].start == st) {
        if (r[i].feasible && !(r[i].objective >= best)) best = r[i].objective;
        x[m] = (double)(r[i].eval + 1);
        y[m++] = best;
      }
    snprintf(label, sizeof label, "start %d", st);
    svg_series(p, label, x, y, m, st % 3 == 0 ? SVG_SOLID : st % 3 == 1 ? SVG_DASHED : SVG_DOTTED);
  }
  free(x);
  free(y);
  snprintf(path, sizeof path, "%s/convergence.svg", dir);
  if (!p || svg_plot_save(p, "evaluation of the start", path)) return snprintf(err, errlen, "cannot write '%.1000s'", path), -1;
  return 0;
}

int tune_write_outputs(const TuneJudge *j, const char *dir, char **rows, long n, char *err, size_t errlen) {
  TuneRow *r = calloc((size_t)n, sizeof *r);
  int rc = -1;
  if (!r) return snprintf(err, errlen, "out of memory"), -1;
  for (long i = 0; i < n; i++)
    if (tune_row_parse(j->s, rows[i], &r[i])) {
      snprintf(err, errlen, "a malformed row: %.80s", rows[i]);
      goto done;
    }
  long best = best_row(r, n);
  if (write_csv(j, dir, rows, n, err, errlen) || write_summary(j->s, dir, r, n, best, err, errlen) ||
      write_best(j->s, dir, &r[best], err, errlen) || write_svg(j->s, dir, r, n, err, errlen))
    goto done;
  printf("mmsim tune: %ld evaluations; best objective %.6g (score %.6g, %s, start %d, evaluation %ld); baseline %.6g (%s)\n",
         n - 1, r[best].objective, r[best].score, r[best].feasible ? "feasible" : "INFEASIBLE", r[best].start, r[best].eval,
         r[0].objective, r[0].feasible ? "feasible" : "infeasible");
  for (int p = 0; p < j->s->n_params; p++) printf("  %s = %.9g\n", j->s->params[p].path, r[best].values[p]);
  rc = 0;
done:
  free(r);
  return rc;
}
