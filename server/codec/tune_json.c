/* Tune specs (codec/tune.h): parse and check, and build each evaluation's scenario. */
#include "codec/tune.h"
#include "codec/codec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const algorithm_names[] = {"bobyqa", "sbplx", "cobyla", "direct_l", "crs2", NULL};

const char *codec_tune_algorithm_name(TuneAlgorithm a) {
  return a >= TUNE_BOBYQA && a <= TUNE_CRS2 ? algorithm_names[a] : NULL;
}

double codec_tune_value(const TuneParam *p, double u) {
  if (u <= 0) return p->min;
  if (u >= 1) return p->max;
  if (p->scale == TUNE_LOG) return exp(log(p->min) + u * (log(p->max) - log(p->min)));
  return p->min + u * (p->max - p->min);
}

static int read_param(TuneSpec *s, const cJSON *it, char *err, size_t errlen) {
  static const char *const keys[] = {"min", "max", "scale", NULL};
  TuneParam *p = &s->params[s->n_params];
  char where[SWEEP_MAX_PATH + 32], msg[512];
  if (strlen(it->string) >= sizeof p->path) return codec_errorf(err, errlen, "parameters: a path longer than %d characters", SWEEP_MAX_PATH - 1);
  snprintf(p->path, sizeof p->path, "%s", it->string);
  snprintf(where, sizeof where, "parameters[\"%s\"]", p->path);
  if (codec_path_check(p->path, msg, sizeof msg)) return codec_errorf(err, errlen, "%s: %s", where, msg);
  for (int q = 0; q < s->n_params; q++)
    if (strcmp(s->params[q].path, p->path) == 0) return codec_errorf(err, errlen, "%s: given twice", where);
  if (!cJSON_IsObject(it)) return codec_errorf(err, errlen, "%s: expected {\"min\", \"max\", \"scale\"}", where);
  if (codec_check_keys(it, where, keys, err, errlen)) return -1;
  char f[SWEEP_MAX_PATH + 48];
  snprintf(f, sizeof f, "%s.min", where);
  const cJSON *mn = cJSON_GetObjectItemCaseSensitive(it, "min"), *mx = cJSON_GetObjectItemCaseSensitive(it, "max");
  if (!mn) return codec_errorf(err, errlen, "%s: missing", f);
  if (codec_read_number(mn, f, &p->min, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.max", where);
  if (!mx) return codec_errorf(err, errlen, "%s: missing", f);
  if (codec_read_number(mx, f, &p->max, err, errlen)) return -1;
  if (!(p->max > p->min)) return codec_errorf(err, errlen, "%s: must be above min (%g)", f, p->min);
  const cJSON *sc = cJSON_GetObjectItemCaseSensitive(it, "scale");
  p->scale = TUNE_LIN;
  if (sc && cJSON_IsString(sc) && strcmp(sc->valuestring, "log") == 0) p->scale = TUNE_LOG;
  else if (sc && !(cJSON_IsString(sc) && strcmp(sc->valuestring, "lin") == 0))
    return codec_errorf(err, errlen, "%s.scale: expected \"lin\" or \"log\"", where);
  if (p->scale == TUNE_LOG && !(p->min > 0)) return codec_errorf(err, errlen, "%s.min: a log scale needs min > 0", where);
  s->n_params++;
  return 0;
}

static int read_objective(TuneSpec *s, const cJSON *o, char *err, size_t errlen) {
  static const char *const keys[] = {"minimize", NULL};
  if (!cJSON_IsObject(o)) return codec_errorf(err, errlen, "objective: expected {\"minimize\": {KEY: weight}}");
  if (codec_check_keys(o, "objective", keys, err, errlen)) return -1;
  const cJSON *m = cJSON_GetObjectItemCaseSensitive(o, "minimize");
  if (cJSON_IsString(m)) {
    snprintf(s->terms[0].key, sizeof s->terms[0].key, "%.63s", m->valuestring);
    s->terms[0].weight = 1;
    s->n_terms = 1;
    return 0;
  }
  if (!cJSON_IsObject(m) || !m->child)
    return codec_errorf(err, errlen, "objective.minimize: expected a summary key or an object {KEY: weight}");
  for (const cJSON *t = m->child; t; t = t->next) {
    char f[128];
    if (s->n_terms >= TUNE_MAX_TERMS) return codec_errorf(err, errlen, "objective.minimize: at most %d keys", TUNE_MAX_TERMS);
    snprintf(f, sizeof f, "objective.minimize[\"%.63s\"]", t->string);
    if (strlen(t->string) >= sizeof s->terms[0].key) return codec_errorf(err, errlen, "%s: not a summary key", f);
    if (codec_read_number(t, f, &s->terms[s->n_terms].weight, err, errlen)) return -1;
    snprintf(s->terms[s->n_terms++].key, sizeof s->terms[0].key, "%s", t->string);
  }
  return 0;
}

static int read_cases(TuneSpec *s, const cJSON *c, char *err, size_t errlen) {
  static const char *const keys[] = {"combine", "each", NULL};
  if (!cJSON_IsObject(c)) return codec_errorf(err, errlen, "cases: expected {\"combine\": \"mean\" | \"worst\", \"each\": [{PATH: value}]}");
  if (codec_check_keys(c, "cases", keys, err, errlen)) return -1;
  const cJSON *comb = cJSON_GetObjectItemCaseSensitive(c, "combine"), *each = cJSON_GetObjectItemCaseSensitive(c, "each");
  if (comb && cJSON_IsString(comb) && strcmp(comb->valuestring, "worst") == 0) s->cases_worst = 1;
  else if (comb && !(cJSON_IsString(comb) && strcmp(comb->valuestring, "mean") == 0))
    return codec_errorf(err, errlen, "cases.combine: expected \"mean\" or \"worst\"");
  if (!cJSON_IsArray(each) || cJSON_GetArraySize(each) < 1 || cJSON_GetArraySize(each) > TUNE_MAX_CASES)
    return codec_errorf(err, errlen, "cases.each: expected an array of 1 to %d objects {PATH: value}", TUNE_MAX_CASES);
  int i = 0;
  for (const cJSON *e = each->child; e; e = e->next, i++) {
    if (!cJSON_IsObject(e)) return codec_errorf(err, errlen, "cases.each[%d]: expected an object {PATH: value}", i);
    for (const cJSON *v = e->child; v; v = v->next) {
      char msg[512];
      if (codec_path_check(v->string, msg, sizeof msg)) return codec_errorf(err, errlen, "cases.each[%d]: %s", i, msg);
    }
  }
  s->cases = (cJSON *)each;
  s->n_cases = i;
  return 0;
}

/* the settings: algorithm, max_evals, starts, seed, run_timeout_s */
static int read_settings(TuneSpec *s, const cJSON *spec, char *err, size_t errlen) {
  const cJSON *it;
  long v;
  s->algorithm = TUNE_BOBYQA;
  if ((it = cJSON_GetObjectItemCaseSensitive(spec, "algorithm"))) {
    int found = -1;
    for (int a = 0; cJSON_IsString(it) && algorithm_names[a]; a++)
      if (strcmp(it->valuestring, algorithm_names[a]) == 0) found = a;
    if (found < 0) return codec_errorf(err, errlen, "algorithm: expected bobyqa, sbplx, cobyla, direct_l or crs2");
    s->algorithm = (TuneAlgorithm)found;
  }
  s->max_evals = 100;
  if ((it = cJSON_GetObjectItemCaseSensitive(spec, "max_evals")) &&
      codec_read_long(it, "max_evals", 1, TUNE_MAX_EVALS, &s->max_evals, err, errlen))
    return -1;
  s->starts = 1;
  if ((it = cJSON_GetObjectItemCaseSensitive(spec, "starts"))) {
    if (codec_read_long(it, "starts", 1, TUNE_MAX_STARTS, &v, err, errlen)) return -1;
    s->starts = (int)v;
  }
  if (s->max_evals < s->starts) return codec_errorf(err, errlen, "max_evals: at least one evaluation per start (%d starts)", s->starts);
  if ((it = cJSON_GetObjectItemCaseSensitive(spec, "seed"))) {
    if (codec_read_long(it, "seed", 0, 9007199254740991L, &v, err, errlen)) return -1;
    s->seed = (uint64_t)v;
  }
  if ((it = cJSON_GetObjectItemCaseSensitive(spec, "run_timeout_s"))) {
    if (codec_read_number(it, "run_timeout_s", &s->run_timeout_s, err, errlen)) return -1;
    if (!(s->run_timeout_s > 0)) return codec_errorf(err, errlen, "run_timeout_s: must be > 0");
  }
  return 0;
}

/* the scenario through the sweep machinery: a sweep of one run, {"scenario": ..., "grid": {}} */
static int read_scenario(TuneSpec *s, const cJSON *sc, const char *spec_path, char *err, size_t errlen) {
  cJSON *sw = cJSON_CreateObject(), *dup = cJSON_Duplicate(sc, 1);
  char *text = NULL;
  int ok = sw && dup && cJSON_AddItemToObject(sw, "scenario", dup) && cJSON_AddObjectToObject(sw, "grid");
  if (!ok && !cJSON_GetObjectItemCaseSensitive(sw, "scenario")) cJSON_Delete(dup);
  if (ok) text = cJSON_PrintUnformatted(sw);
  cJSON_Delete(sw);
  if (!text) return codec_errorf(err, errlen, "scenario: out of memory");
  int rc = codec_sweep_parse(text, strlen(text), spec_path, &s->base, err, errlen);
  cJSON_free(text);
  return rc;
}

int codec_tune_parse(const char *text, size_t len, const char *spec_path, TuneSpec *out, char *err, size_t errlen) {
  static const char *const keys[] = {"description", "scenario", "parameters", "objective", "cases", "constraints",
                                     "algorithm", "max_evals", "starts", "seed", "run_timeout_s", NULL};
  TuneSpec *s = out;
  const cJSON *it;
  char msg[1024];
  memset(s, 0, sizeof *s);
  if (codec_parse(text, len, "spec", &s->spec, err, errlen)) return -1;
  if (!cJSON_IsObject(s->spec)) {
    codec_errorf(err, errlen, "spec: expected a JSON object");
    goto fail;
  }
  if (codec_check_keys(s->spec, "", keys, err, errlen)) goto fail;
  if (!(it = cJSON_GetObjectItemCaseSensitive(s->spec, "scenario"))) {
    codec_errorf(err, errlen, "scenario: missing (a file path or a scenario object)");
    goto fail;
  }
  if (read_scenario(s, it, spec_path, err, errlen)) goto fail;
  it = cJSON_GetObjectItemCaseSensitive(s->spec, "parameters");
  if (!cJSON_IsObject(it) || !it->child) {
    codec_errorf(err, errlen, "parameters: expected an object {PATH: {\"min\", \"max\", \"scale\"}} of at least one");
    goto fail;
  }
  for (const cJSON *p = it->child; p; p = p->next) {
    if (s->n_params >= TUNE_MAX_PARAMS) {
      codec_errorf(err, errlen, "parameters: at most %d", TUNE_MAX_PARAMS);
      goto fail;
    }
    if (read_param(s, p, err, errlen)) goto fail;
  }
  if (!(it = cJSON_GetObjectItemCaseSensitive(s->spec, "objective"))) {
    codec_errorf(err, errlen, "objective: missing ({\"minimize\": {KEY: weight}})");
    goto fail;
  }
  if (read_objective(s, it, err, errlen)) goto fail;
  if ((it = cJSON_GetObjectItemCaseSensitive(s->spec, "cases")) && read_cases(s, it, err, errlen)) goto fail;
  if ((it = cJSON_GetObjectItemCaseSensitive(s->spec, "constraints"))) {
    if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) > TUNE_MAX_CONSTRAINTS) {
      codec_errorf(err, errlen, "constraints: expected an array of at most %d strings 'KEY OP NUMBER'", TUNE_MAX_CONSTRAINTS);
      goto fail;
    }
    for (const cJSON *c = it->child; c; c = c->next, s->n_constraints++) {
      if (!cJSON_IsString(c) || strlen(c->valuestring) >= sizeof s->constraints[0]) {
        codec_errorf(err, errlen, "constraints[%d]: expected a string 'KEY OP NUMBER' (at most %zu characters)",
                     s->n_constraints, sizeof s->constraints[0] - 1);
        goto fail;
      }
      snprintf(s->constraints[s->n_constraints], sizeof s->constraints[0], "%s", c->valuestring);
    }
  }
  if (read_settings(s, s->spec, err, errlen)) goto fail;
  /* every path, at both bounds and in every case, through the reader: errors before any run */
  for (int c = s->n_cases ? 0 : -1; c < s->n_cases; c++)
    for (int end = 0; end < 2; end++) {
      double v[TUNE_MAX_PARAMS];
      for (int p = 0; p < s->n_params; p++) v[p] = end ? s->params[p].max : s->params[p].min;
      cJSON *doc = codec_tune_doc(s, v, c, msg, sizeof msg);
      int rc = -1;
      if (doc) {
        SpatialDef *sd = s->base.spatial ? calloc(1, sizeof *sd) : NULL;
        SimDef pd;
        if (s->base.spatial) {
          rc = sd ? codec_spatial_scenario_from_json(doc, sd, s->base.scenario_dir, msg, sizeof msg) : -1;
          if (rc == 0) codec_spatial_scenario_free(sd);
        } else if ((rc = codec_scenario_from_json(doc, &pd, s->base.scenario_dir, msg, sizeof msg)) == 0) {
          codec_scenario_free(&pd);
        }
        free(sd);
        cJSON_Delete(doc);
      }
      if (rc) {
        if (c >= 0) codec_errorf(err, errlen, "cases.each[%d] (every parameter at its %s): %s", c, end ? "max" : "min", msg);
        else codec_errorf(err, errlen, "%s (every parameter at its %s)", msg, end ? "max" : "min");
        goto fail;
      }
    }
  return 0;
fail:
  codec_tune_free(s);
  return -1;
}

void codec_tune_free(TuneSpec *s) {
  if (!s) return;
  codec_sweep_free(&s->base);
  cJSON_Delete(s->spec);
  memset(s, 0, sizeof *s);
}

cJSON *codec_tune_doc(const TuneSpec *s, const double *values, int c, char *err, size_t errlen) {
  char msg[768];
  int created;
  cJSON *doc = cJSON_Duplicate(s->base.scenario, 1);
  if (!doc) return codec_errorf(err, errlen, "out of memory"), NULL;
  const cJSON *cs = c >= 0 ? cJSON_GetArrayItem(s->cases, c) : NULL;
  for (const cJSON *v = cs ? cs->child : NULL; v; v = v->next)
    if (codec_path_set(doc, s->base.full, v->string, v, &created, msg, sizeof msg)) {
      codec_errorf(err, errlen, "cases.each[%d][\"%s\"]: %s", c, v->string, msg);
      goto fail;
    }
  for (int p = 0; values && p < s->n_params; p++) {
    cJSON *num = cJSON_CreateNumber(values[p]);
    int rc = num ? codec_path_set(doc, s->base.full, s->params[p].path, num, &created, msg, sizeof msg) : -1;
    cJSON_Delete(num);
    if (rc) {
      codec_errorf(err, errlen, "parameters[\"%s\"]: %s", s->params[p].path, num ? msg : "out of memory");
      goto fail;
    }
  }
  return doc;
fail:
  cJSON_Delete(doc);
  return NULL;
}

int codec_tune_spatial_def(const TuneSpec *s, const double *values, int c, SpatialDef *def, char *err, size_t errlen) {
  char msg[768];
  cJSON *doc = codec_tune_doc(s, values, c, err, errlen);
  if (!doc) return -1;
  int rc = codec_spatial_scenario_from_json(doc, def, s->base.scenario_dir, msg, sizeof msg);
  cJSON_Delete(doc);
  if (rc) codec_errorf(err, errlen, "the scenario reader refuses the values: %s", msg);
  return rc;
}

int codec_tune_planar_def(const TuneSpec *s, const double *values, int c, SimDef *def, char *err, size_t errlen) {
  char msg[768];
  cJSON *doc = codec_tune_doc(s, values, c, err, errlen);
  if (!doc) return -1;
  int rc = codec_scenario_from_json(doc, def, s->base.scenario_dir, msg, sizeof msg);
  cJSON_Delete(doc);
  if (rc) codec_errorf(err, errlen, "the scenario reader refuses the values: %s", msg);
  return rc;
}

char *codec_tune_spec_text(const TuneSpec *s) {
  cJSON *o = cJSON_Duplicate(s->spec, 1), *sc = cJSON_Duplicate(s->base.scenario, 1);
  char *text = NULL;
  if (o && sc && cJSON_ReplaceItemInObjectCaseSensitive(o, "scenario", sc)) {
    sc = NULL;
    text = cJSON_Print(o);
  }
  cJSON_Delete(sc);
  cJSON_Delete(o);
  return text;
}
