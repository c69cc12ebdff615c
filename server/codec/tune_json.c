/* Tune specs (codec/tune.h): parse and check, and build each evaluation's scenario. */
#include "codec/tune.h"
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/schema.h"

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

/* ---- hooks: what the tables cannot say ---------------------------------------------------- */

/* a summary key, or {KEY: weight} */
static int minimize_read(const cJSON *m, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  TuneSpec *s = ctx->root;
  (void)slot;
  if (cJSON_IsString(m)) {
    snprintf(s->terms[0].key, sizeof s->terms[0].key, "%.63s", m->valuestring);
    s->terms[0].weight = 1;
    s->n_terms = 1;
    return 0;
  }
  if (!cJSON_IsObject(m) || !m->child) return codec_errorf(err, errlen, "%s: expected a summary key or an object {KEY: weight}", path);
  for (const cJSON *t = m->child; t; t = t->next) {
    char f[160];
    if (s->n_terms >= TUNE_MAX_TERMS) return codec_errorf(err, errlen, "%s: at most %d keys", path, TUNE_MAX_TERMS);
    codec_errorf(f, sizeof f, "%s[\"%.63s\"]", path, t->string);
    if (strlen(t->string) >= sizeof s->terms[0].key) return codec_errorf(err, errlen, "%s: not a summary key", f);
    if (codec_read_number(t, f, &s->terms[s->n_terms].weight, err, errlen)) return -1;
    snprintf(s->terms[s->n_terms++].key, sizeof s->terms[0].key, "%s", t->string);
  }
  return 0;
}
static const FieldHook minimize_hook = {
  minimize_read, NULL,
  "{\"oneOf\": [{\"type\": \"string\"}, {\"type\": \"object\", \"minProperties\": 1, \"maxProperties\": 16, "
  "\"additionalProperties\": {\"type\": \"number\"}}]}"};

/* 1 to TUNE_MAX_CASES objects {PATH: value}, kept as the spec's own array */
static int each_read(const cJSON *each, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  TuneSpec *s = ctx->root;
  int i = 0;
  (void)slot;
  if (!cJSON_IsArray(each) || cJSON_GetArraySize(each) < 1 || cJSON_GetArraySize(each) > TUNE_MAX_CASES)
    return codec_errorf(err, errlen, "%s: expected an array of 1 to %d objects {PATH: value}", path, TUNE_MAX_CASES);
  for (const cJSON *e = each->child; e; e = e->next, i++) {
    if (!cJSON_IsObject(e)) return codec_errorf(err, errlen, "%s[%d]: expected an object {PATH: value}", path, i);
    for (const cJSON *v = e->child; v; v = v->next) {
      char msg[512];
      if (codec_path_check(v->string, msg, sizeof msg)) return codec_errorf(err, errlen, "%s[%d]: %s", path, i, msg);
    }
  }
  s->cases = (cJSON *)each;
  s->n_cases = i;
  return 0;
}
static const FieldHook each_hook = {
  each_read, NULL,
  "{\"type\": \"array\", \"minItems\": 1, \"maxItems\": 64, \"items\": {\"type\": \"object\", \"propertyNames\": " CODEC_PATH_SCHEMA "}}"};

/* at most TUNE_MAX_CONSTRAINTS strings 'KEY OP NUMBER' (checked against the summary keys by the cli) */
static int constraints_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  TuneSpec *s = ctx->root;
  (void)slot;
  if (!it) return 0;
  if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) > TUNE_MAX_CONSTRAINTS)
    return codec_errorf(err, errlen, "%s: expected an array of at most %d strings 'KEY OP NUMBER'", path, TUNE_MAX_CONSTRAINTS);
  for (const cJSON *c = it->child; c; c = c->next, s->n_constraints++) {
    if (!cJSON_IsString(c) || strlen(c->valuestring) >= sizeof s->constraints[0])
      return codec_errorf(err, errlen, "%s[%d]: expected a string 'KEY OP NUMBER' (at most %zu characters)", path,
                          s->n_constraints, sizeof s->constraints[0] - 1);
    snprintf(s->constraints[s->n_constraints], sizeof s->constraints[0], "%s", c->valuestring);
  }
  return 0;
}
static const FieldHook constraints_hook = {
  constraints_read, NULL,
  "{\"type\": \"array\", \"maxItems\": 16, \"items\": {\"type\": \"string\", \"maxLength\": 159, \"description\": "
  "\"'KEY OP NUMBER' (OP one of < <= > >= ==) as mmsim run --assert, or 'status == ok'\"}}"};

/* ---- the tables ------------------------------------------------------------------------- */

static const char *const scale_names[] = {"lin", "log", NULL};

/* a parameter: a scenario path, max above min, a log scale above 0 */
static int param_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  TuneParam *t = p;
  char msg[512];
  (void)obj, (void)ctx;
  if (codec_path_check(t->path, msg, sizeof msg)) return codec_errorf(err, errlen, "%s: %s", path, msg);
  if (!(t->max > t->min)) return codec_errorf(err, errlen, "%s.max: must be above min (%g)", path, t->min);
  if (t->scale == TUNE_LOG && !(t->min > 0)) return codec_errorf(err, errlen, "%s.min: a log scale needs min > 0", path);
  return 0;
}

static const Field param_fields[] = {
  {.key = "min", .type = FT_NUM, .off = offsetof(TuneParam, min), .flags = FIELD_REQ},
  {.key = "max", .type = FT_NUM, .off = offsetof(TuneParam, max), .flags = FIELD_REQ},
  {.key = "scale", .type = FT_ENUM, .off = offsetof(TuneParam, scale), .names = scale_names,
   .doc = "lin (default) or log (min > 0): the optimizer moves in log(value)"},
};
static const FieldTable param_table = {param_fields, FIELDS_N(param_fields), sizeof(TuneParam), NULL, NULL, param_check, NULL};

static const Field objective_fields[] = {
  {.key = "minimize", .type = FT_HOOK, .flags = FIELD_REQ, .hook = &minimize_hook,
   .doc = "a summary key, or {key: weight}: the weighted sum is minimized"},
};
static const FieldTable objective_table = {objective_fields, FIELDS_N(objective_fields), sizeof(TuneSpec), NULL, NULL, NULL, NULL};

static const char *const combine_names[] = {"mean", "worst", NULL};
static const Field cases_fields[] = {
  {.key = "combine", .type = FT_ENUM, .off = offsetof(TuneSpec, cases_worst), .names = combine_names},
  {.key = "each", .type = FT_HOOK, .flags = FIELD_REQ, .hook = &each_hook},
};
static const FieldTable cases_table = {
  cases_fields, FIELDS_N(cases_fields), sizeof(TuneSpec),
  "the same parameters judged over several variants of the scenario (each a set of {path: value}, e.g. wind seeds): "
  "the mean or the worst objective; a constraint must hold in every case",
  NULL, NULL, NULL};

static int spec_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen);

static const Field spec_fields[] = {
  {.key = "description", .type = FT_HOOK, .hook = &fields_text_hook},
  {.key = "scenario", .type = FT_HOOK, .off = offsetof(TuneSpec, sc), .flags = FIELD_REQ, .hook = &codec_spec_scenario_hook,
   .doc = "a file path (relative to the spec's folder) or an inline scenario object (docs/scenario.md)"},
  {.key = "parameters", .type = FT_MAP, .off = offsetof(TuneSpec, params), .n = TUNE_MAX_PARAMS, .flags = FIELD_REQ,
   .lo = 1, .sub = &param_table, .count_off = offsetof(TuneSpec, n_params), .key_off = offsetof(TuneParam, path),
   .key_n = SWEEP_MAX_PATH, .key_schema = CODEC_PATH_SCHEMA,
   .doc = "fields by scenario path; a number set at an array (or a slice [a:b]) sets every element"},
  {.key = "objective", .type = FT_OBJ, .flags = FIELD_REQ, .sub = &objective_table},
  {.key = "cases", .type = FT_OBJ, .sub = &cases_table},
  {.key = "constraints", .type = FT_HOOK, .hook = &constraints_hook},
  {.key = "algorithm", .type = FT_ENUM, .off = offsetof(TuneSpec, algorithm), .flags = FIELD_DEF, .names = algorithm_names},
  {.key = "max_evals", .type = FT_INT, .off = offsetof(TuneSpec, max_evals), .n = 8, .flags = FIELD_DEF, .lo = 1,
   .hi = TUNE_MAX_EVALS, .def = 100, .doc = "evaluations in all, split evenly over the starts (the baseline is one more)"},
  {.key = "starts", .type = FT_INT, .off = offsetof(TuneSpec, starts), .flags = FIELD_DEF, .lo = 1, .hi = TUNE_MAX_STARTS,
   .def = 1},
  {.key = "seed", .type = FT_INT, .off = offsetof(TuneSpec, seed), .n = 8, .flags = FIELD_DEF, .hi = 9007199254740991.0},
  {.key = "run_timeout_s", .type = FT_NUM, .off = offsetof(TuneSpec, run_timeout_s), .flags = FIELD_GT, .hi = INFINITY,
   .doc = "wall-time limit of one run: a run past it is a penalized timeout"},
};
_Static_assert(sizeof(long) == 8 && sizeof(uint64_t) == 8, "max_evals and seed are read as 64-bit integers");
const FieldTable codec_tune_table = {
  spec_fields, FIELDS_N(spec_fields), sizeof(TuneSpec),
  "A scenario, the fields to tune (named by sweep paths, slices too) with their bounds, an objective to minimize and "
  "constraints, judged over optional cases; NLopt's algorithm, the evaluation budget and the multi-start. `mmsim tune` "
  "checks more than this schema can: that every path is a field of the scenario and that the scenario reader accepts "
  "both bounds in every case, and that every key is a summary key.",
  NULL, spec_check, NULL};

/* enough evaluations for the starts; every path, at both bounds and in every case, through the
 * scenario reader: errors before any run */
static int spec_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  TuneSpec *s = p;
  char msg[1024];
  (void)obj, (void)path, (void)ctx;
  if (s->max_evals < s->starts) return codec_errorf(err, errlen, "max_evals: at least one evaluation per start (%d starts)", s->starts);
  for (int c = s->n_cases ? 0 : -1; c < s->n_cases; c++)
    for (int end = 0; end < 2; end++) {
      double v[TUNE_MAX_PARAMS];
      for (int k = 0; k < s->n_params; k++) v[k] = end ? s->params[k].max : s->params[k].min;
      cJSON *doc = codec_tune_doc(s, v, c, msg, sizeof msg);
      int rc = doc ? codec_spec_read(&s->sc, doc, NULL, NULL, msg, sizeof msg) : -1;
      if (rc) {
        if (c >= 0) return codec_errorf(err, errlen, "cases.each[%d] (every parameter at its %s): %s", c, end ? "max" : "min", msg);
        return codec_errorf(err, errlen, "%s (every parameter at its %s)", msg, end ? "max" : "min");
      }
    }
  return 0;
}

int codec_tune_parse(const char *text, size_t len, const char *spec_path, TuneSpec *out, char *err, size_t errlen) {
  TuneSpec *s = out;
  char dir[4096];
  FieldsCtx ctx = {.dim = 3, .root = s, .user = dir};
  memset(s, 0, sizeof *s);
  codec_dir_of(spec_path, dir, sizeof dir);
  if (codec_parse(text, len, "spec", &s->spec, err, errlen)) return -1;
  if (fields_read(s->spec, "", &codec_tune_table, s, &ctx, err, errlen) == 0) return 0;
  codec_tune_free(s);
  return -1;
}

void codec_tune_free(TuneSpec *s) {
  if (!s) return;
  codec_spec_free(&s->sc);
  cJSON_Delete(s->spec);
  memset(s, 0, sizeof *s);
}

cJSON *codec_tune_doc(const TuneSpec *s, const double *values, int c, char *err, size_t errlen) {
  char msg[768];
  cJSON *doc = cJSON_Duplicate(s->sc.doc, 1);
  if (!doc) return codec_errorf(err, errlen, "out of memory"), NULL;
  const cJSON *cs = c >= 0 ? cJSON_GetArrayItem(s->cases, c) : NULL;
  for (const cJSON *v = cs ? cs->child : NULL; v; v = v->next)
    if (codec_spec_put(doc, &s->sc, v->string, v, 0, msg, sizeof msg)) {
      codec_errorf(err, errlen, "cases.each[%d][\"%s\"]: %s", c, v->string, msg);
      goto fail;
    }
  for (int p = 0; values && p < s->n_params; p++)
    if (codec_spec_put(doc, &s->sc, s->params[p].path, NULL, values[p], msg, sizeof msg)) {
      codec_errorf(err, errlen, "parameters[\"%s\"]: %s", s->params[p].path, msg);
      goto fail;
    }
  return doc;
fail:
  cJSON_Delete(doc);
  return NULL;
}

int codec_tune_def(const TuneSpec *s, const double *values, int c, void *def, char *err, size_t errlen) {
  char msg[768];
  cJSON *doc = codec_tune_doc(s, values, c, err, errlen);
  if (!doc) return -1;
  if (codec_spec_read(&s->sc, doc, def, NULL, msg, sizeof msg) == 0) return 0;
  return codec_errorf(err, errlen, "the scenario reader refuses the values: %s", msg);
}

char *codec_tune_spec_text(const TuneSpec *s) { return codec_spec_text(s->spec, s->sc.doc); }
