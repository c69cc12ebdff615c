/* One evaluation of `mmsim tune` (tune_run.h): the scenario at the parameters in every case,
 * through srunner_run (the code path of `mmsim run`), judged by the objective and
 * the constraints into a score; and the CSV row that records it. */
#include "cli/tune_run.h"
#include "cli/runner.h"
#include "cli/spatial_runner.h"
#include "codec/codec.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

double tune_now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* case c (-1: no case) of values (NULL: the scenario's own) read into d, a short-form scenario
 * translated at load */
static int case_def(const TuneSpec *s, const double *values, int c, SpatialDef *d, char *err, size_t errlen) {
  SimDef def;
  return s->sc.spatial ? codec_tune_def(s, values, c, d, err, errlen)
                       : codec_tune_def(s, values, c, &def, err, errlen) || srunner_def_of_short(&def, d, err, errlen);
}

/* 0 if a run of d reports a value for a (field names it in messages), else -1 with err: a key no
 * run reports would make every evaluation infeasible */
static int key_reported(const Assertion *a, const SpatialDef *d, const char *field, const char *in, char *err,
                        size_t errlen) {
  if (a->key == ASSERT_STATUS) return 0;
  int n = srunner_key_len(d, 0, a->key, a->run_key);
  if (a->key >= 0 && !n)
    return snprintf(err, errlen, "%s: a run of this scenario%s has no %s (null without winches)", field, in, a->name), -1;
  if (a->key >= 0 || a->item < n) return 0;
  const char *rk = summary_run_key(a->run_key);
  if (!n)
    return snprintf(err, errlen, "%s: a run of this scenario%s has no %s (only robots with catenary or lumped cables "
                    "have cables.* and start.*)", field, in, rk), -1;
  return snprintf(err, errlen, "%s: %s has %d value%s in a run of this scenario%s (one per %s: [0] .. [%d])", field, rk, n,
                  n == 1 ? "" : "s", in, strcmp(rk, "start.tau_N") == 0 ? "cable" : "body", n - 1), -1;
}

int tune_judge_init(TuneJudge *j, const TuneSpec *s, char *err, size_t errlen) {
  char msg[512];
  memset(j, 0, sizeof *j);
  j->s = s;
  for (int t = 0; t < s->n_terms; t++) {   /* the key read as an assertion's (its bound unused) */
    char expr[160];
    snprintf(expr, sizeof expr, "%s > 0", s->terms[t].key);
    if (strcmp(s->terms[t].key, "status") == 0 || assertion_parse(expr, &j->term[t], msg, sizeof msg))
      return snprintf(err, errlen, "objective.minimize[\"%s\"]: not a summary key, nor a run key's entry KEY[I] (see mmsim "
                      "run --help)", s->terms[t].key), -1;
  }
  for (int c = 0; c < s->n_constraints; c++)
    if (assertion_parse(s->constraints[c], &j->cons[c], msg, sizeof msg))
      return snprintf(err, errlen, "constraints[%d]: %s", c, strncmp(msg, "--assert ", 9) == 0 ? msg + 9 : msg), -1;
  /* every key is reported by a run of each case at the scenario's own values (a case whose
   * scenario cannot be read is left to its evaluations' setup_failed) */
  SpatialDef *d = calloc(1, sizeof *d);
  int rc = d ? 0 : -1;
  if (!d) snprintf(err, errlen, "out of memory");
  for (int c = 0; !rc && c < (s->n_cases ? s->n_cases : 1); c++) {
    char in[32] = "";
    if (s->n_cases) snprintf(in, sizeof in, " (cases[%d])", c);
    if (case_def(s, NULL, s->n_cases ? c : -1, d, msg, sizeof msg)) {
      codec_spatial_scenario_free(d);
      memset(d, 0, sizeof *d);
      continue;
    }
    for (int t = 0; !rc && t < s->n_terms; t++) {
      char field[96];
      snprintf(field, sizeof field, "objective.minimize[\"%s\"]", s->terms[t].key);
      rc = key_reported(&j->term[t], d, field, in, err, errlen);
    }
    for (int q = 0; !rc && q < s->n_constraints; q++) {
      char field[32];
      snprintf(field, sizeof field, "constraints[%d]", q);
      rc = key_reported(&j->cons[q], d, field, in, err, errlen);
    }
    codec_spatial_scenario_free(d);
    memset(d, 0, sizeof *d);
  }
  free(d);
  return rc;
}

/* case c of values through srunner_run (a short-form scenario translated at load); its status */
static RunnerStatus run_case(const TuneSpec *s, const double *values, int c, Summary *sum) {
  char err[1024];
  SpatialDef *d = calloc(1, sizeof *d);
  if (!d || case_def(s, values, c, d, err, sizeof err)) {
    summary_init(sum, "");
    snprintf(sum->status, sizeof sum->status, "failed");
    snprintf(sum->message, sizeof sum->message, "%.500s", d ? err : "out of memory");
    codec_spatial_scenario_free(d);
    free(d);
    return RUNNER_SETUP_FAILED;
  }
  SrunnerHooks h = {.wall_limit_s = s->run_timeout_s};
  RunnerStatus st = srunner_run(d, &h, sum);
  codec_spatial_scenario_free(d);
  free(d);
  return st;
}

void tune_case(const TuneJudge *j, const double *values, int c, TuneCase *out) {
  const TuneSpec *s = j->s;
  Summary sum;
  memset(out, 0, sizeof *out);
  out->status = (double)run_case(s, values, s->n_cases ? c : -1, &sum);
  if (out->status != RUNNER_OK) return;
  for (int t = 0; t < s->n_terms; t++) out->objective += s->terms[t].weight * assertion_value(&j->term[t], &sum);
  for (int q = 0; q < s->n_constraints; q++) {
    const Assertion *a = &j->cons[q];
    out->holds[q] = assertion_holds(a, &sum);
    out->value[q] = a->key == ASSERT_STATUS ? out->holds[q] : assertion_value(a, &sum);
  }
}

typedef struct Buf {
  char *p;
  size_t cap, len;
  int full;
} Buf;

static void put(Buf *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = b->full ? -1 : vsnprintf(b->p + b->len, b->cap - b->len, fmt, ap);
  va_end(ap);
  if (n < 0 || (size_t)n >= b->cap - b->len) b->full = 1;
  else b->len += (size_t)n;
}

static void put_num(Buf *b, double v) {
  if (isfinite(v)) put(b, ",%.17g", v);
  else put(b, ",");
}

double tune_evaluate(const TuneJudge *j, int st, long k, const double *values, const TuneCase *given, double t0,
                     char *row, size_t cap) {
  const TuneSpec *s = j->s;
  int n_cases = s->n_cases ? s->n_cases : 1, failed = 0, feasible = 1;
  double objective = s->cases_worst ? -INFINITY : 0, viol = 0;
  double cval[TUNE_MAX_CONSTRAINTS];
  const char *status = "ok";
  for (int c = 0; c < s->n_constraints; c++) cval[c] = NAN;
  for (int c = 0; c < n_cases && !failed; c++) {
    TuneCase mine;
    const TuneCase *r = given ? &given[c] : (tune_case(j, values, c, &mine), &mine);
    if (r->status != RUNNER_OK) {
      status = runner_status_name((RunnerStatus)r->status);
      failed = 1;
      break;
    }
    double o = r->objective;
    if (!isfinite(o)) {
      status = "no_objective";   /* a key the run does not have (null), or an overflow */
      failed = 1;
      break;
    }
    objective = s->cases_worst ? fmax(objective, o) : objective + o / n_cases;
    /* a constraint holds when it holds in every case; its column is the worst value seen */
    for (int q = 0; q < s->n_constraints; q++) {
      const Assertion *a = &j->cons[q];
      int holds = r->holds[q] != 0, status = a->key == ASSERT_STATUS;
      double v = r->value[q];
      int upper = a->op == ASSERT_LT || a->op == ASSERT_LE;
      if (isnan(cval[q]) || (!status && (upper ? v > cval[q] : v < cval[q])) || (status && !holds)) cval[q] = v;
      if (!holds) {
        feasible = 0;
        viol += status || !isfinite(v) ? 1.0 : fabs(v - a->bound) / fmax(fabs(a->bound), 1.0);
      }
    }
  }
  double score = failed ? TUNE_PENALTY_FAILED : objective + (feasible ? 0 : TUNE_PENALTY_VIOLATED * (1 + viol));
  if (failed) objective = NAN, feasible = 0;
  Buf b = {row, cap, 0, 0};
  put(&b, "%d,%ld", st, k);
  for (int p = 0; p < s->n_params; p++) put_num(&b, values ? values[p] : NAN);
  put_num(&b, objective);
  put_num(&b, score);
  put(&b, ",%d", feasible);
  for (int q = 0; q < s->n_constraints; q++) put_num(&b, cval[q]);
  put(&b, ",%s,%.6f\n", status, tune_now_s() - t0);
  if (b.full) snprintf(row, cap, "%d,%ld,row_too_long\n", st, k);
  return score;
}

/* the next comma-separated field of *p as a number (empty: NaN); -1 at the end of the line */
static int field(const char **p, double *v) {
  const char *q = *p;
  char *end;
  if (!*q || *q == '\n') return -1;
  if (*q == ',' || *q == '\n' || !*q) *v = NAN, end = (char *)q;
  else *v = strtod(q, &end);
  if (*end != ',' && *end != '\n' && *end) return -1;
  *p = *end == ',' ? end + 1 : end;
  return 0;
}

int tune_row_parse(const TuneSpec *s, const char *line, TuneRow *out) {
  const char *p = line;
  double v, skip;
  memset(out, 0, sizeof *out);
  if (field(&p, &v) || v != floor(v)) return -1;
  out->start = (int)v;
  if (field(&p, &v) || v != floor(v) || v < 0) return -1;
  out->eval = (long)v;
  for (int q = 0; q < s->n_params; q++)
    if (field(&p, &out->values[q])) return -1;
  if (field(&p, &out->objective) || field(&p, &out->score) || field(&p, &v) || !isfinite(out->score)) return -1;
  out->feasible = v == 1;
  for (int q = 0; q < s->n_constraints; q++)
    if (field(&p, &skip)) return -1;
  size_t n = strcspn(p, ",\n");
  if (n == 0 || n >= sizeof out->status || p[n] != ',') return -1;
  memcpy(out->status, p, n);
  out->status[n] = '\0';
  return 0;
}

int tune_csv_header(const TuneJudge *j, char *buf, size_t cap) {
  Buf b = {buf, cap, 0, 0};
  put(&b, "start,evaluation");
  for (int p = 0; p < j->s->n_params; p++) put(&b, ",\"%s\"", j->s->params[p].path);
  put(&b, ",objective,score,feasible");
  for (int q = 0; q < j->s->n_constraints; q++) put(&b, ",\"%s\"", j->s->constraints[q]);
  put(&b, ",status,wall_s\n");
  return b.full ? -1 : (int)b.len;
}
