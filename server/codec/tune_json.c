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

/* ---- hooks: what the tables cannot say ---------------------------------------------------- */

/* a case: an object {PATH: value}, kept as the spec's own */
static int case_read(const cJSON *e, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  char msg[512];
  (void)ctx;
  if (!cJSON_IsObject(e)) return codec_errorf(err, errlen, "%s: expected an object {PATH: value}", path);
  for (const cJSON *v = e->child; v; v = v->next)
    if (codec_path_check(v->string, msg, sizeof msg)) return codec_errorf(err, errlen, "%s: %s", path, msg);
  *(const cJSON **)slot = e;
  return 0;
}
static const FieldHook case_hook = {case_read, NULL, "{\"type\": \"object\", \"propertyNames\": " CODEC_PATH_SCHEMA "}"};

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

/* minimize a key: its weight 1 */
static int objective_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  TuneSpec *s = p;
  (void)obj, (void)path, (void)ctx, (void)err, (void)errlen;
  if (!s->minimize_map) {
    s->terms[0].weight = 1;
    s->n_terms = 1;
  }
  return 0;
}

static const Field term_fields[] = {{.key = FIELDS_ITEM, .type = FT_NUM, .off = offsetof(TuneTerm, weight)}};
static const FieldTable term_table = {term_fields, 1, sizeof(TuneTerm), NULL, NULL, NULL, NULL};
_Static_assert(offsetof(TuneTerm, key) == 0, "a key alone is terms[0].key");
static const Field minimize_alts[] = {
  {.type = FT_STR, .off = offsetof(TuneSpec, terms), .n = 64},
  {.type = FT_MAP, .off = offsetof(TuneSpec, terms), .n = TUNE_MAX_TERMS, .lo = 1, .sub = &term_table,
   .count_off = offsetof(TuneSpec, n_terms), .key_off = offsetof(TuneTerm, key), .key_n = 64},
};
static int minimize_pick(const cJSON *it) { return !cJSON_IsString(it); }
static const Field objective_fields[] = {
  {.key = "minimize", .type = FT_ONEOF, .flags = FIELD_REQ, .count_off = offsetof(TuneSpec, minimize_map), .alts = minimize_alts,
   .n_alts = 2, .pick = minimize_pick, .doc = "a summary key, or {key: weight}: the weighted sum is minimized"},
};
static const FieldTable objective_table = {
  objective_fields, FIELDS_N(objective_fields), sizeof(TuneSpec), NULL, NULL, objective_check, NULL};

static const Field case_fields[] = {{.key = FIELDS_ITEM, .type = FT_HOOK, .hook = &case_hook}};
static const FieldTable case_table = {case_fields, 1, sizeof(cJSON *), NULL, NULL, NULL, NULL};
static const Field constraint_fields[] = {
  {.key = FIELDS_ITEM, .type = FT_STR, .n = 160,
   .doc = "'KEY OP NUMBER' (OP one of < <= > >= ==) as mmsim run --assert, or 'status == ok'"}};
static const FieldTable constraint_table = {constraint_fields, 1, sizeof(char[160]), NULL, NULL, NULL, NULL};

static const char *const combine_names[] = {"mean", "worst", NULL};
static const Field cases_fields[] = {
  {.key = "combine", .type = FT_ENUM, .off = offsetof(TuneSpec, cases_worst), .names = combine_names},
  {.key = "each", .type = FT_LIST, .off = offsetof(TuneSpec, cases), .n = TUNE_MAX_CASES, .flags = FIELD_REQ, .lo = 1,
   .sub = &case_table, .count_off = offsetof(TuneSpec, n_cases)},
};
static const FieldTable cases_table = {
  cases_fields, FIELDS_N(cases_fields), sizeof(TuneSpec),
  "the same parameters judged over several variants of the scenario (each a set of {path: value}, e.g. wind seeds): "
  "the mean or the worst objective; a constraint must hold in every case",
  NULL, NULL, NULL};

static int spec_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen);

static const Field spec_fields[] = {
  CODEC_SPEC_FIELDS(TuneSpec, sc,
                    "a file path (relative to the spec's folder) or an inline scenario object (docs/scenario.md)"),
  {.key = "parameters", .type = FT_MAP, .off = offsetof(TuneSpec, params), .n = TUNE_MAX_PARAMS, .flags = FIELD_REQ,
   .lo = 1, .sub = &param_table, .count_off = offsetof(TuneSpec, n_params), .key_off = offsetof(TuneParam, path),
   .key_n = SWEEP_MAX_PATH, .key_schema = CODEC_PATH_SCHEMA,
   .doc = "fields by scenario path; a number set at an array (or a slice [a:b]) sets every element"},
  {.key = "objective", .type = FT_OBJ, .flags = FIELD_REQ, .sub = &objective_table},
  {.key = "cases", .type = FT_OBJ, .sub = &cases_table},
  {.key = "constraints", .type = FT_LIST, .off = offsetof(TuneSpec, constraints), .n = TUNE_MAX_CONSTRAINTS,
   .sub = &constraint_table, .count_off = offsetof(TuneSpec, n_constraints)},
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
  if (codec_spec_parse(text, len, spec_path, &codec_tune_table, out, &out->sc, err, errlen) == 0) return 0;
  codec_tune_free(out);
  return -1;
}

void codec_tune_free(TuneSpec *s) {
  if (!s) return;
  codec_spec_free(&s->sc);
  memset(s, 0, sizeof *s);
}

cJSON *codec_tune_doc(const TuneSpec *s, const double *values, int c, char *err, size_t errlen) {
  cJSON *doc = cJSON_Duplicate(s->sc.doc, 1);
  if (!doc) return codec_errorf(err, errlen, "out of memory"), NULL;
  const cJSON *cs = c >= 0 ? s->cases[c] : NULL;
  for (const cJSON *v = cs ? cs->child : NULL; v; v = v->next)
    if (codec_spec_put(doc, &s->sc, v->string, v, 0, err, errlen))
      return codec_spec_prefix(err, errlen, "cases.each[%d][\"%s\"]", c, v->string), NULL;
  for (int p = 0; values && p < s->n_params; p++)
    if (codec_spec_put(doc, &s->sc, s->params[p].path, NULL, values[p], err, errlen))
      return codec_spec_prefix(err, errlen, "parameters[\"%s\"]", s->params[p].path), NULL;
  return doc;
}

int codec_tune_def(const TuneSpec *s, const double *values, int c, void *def, char *err, size_t errlen) {
  cJSON *doc = codec_tune_doc(s, values, c, err, errlen);
  if (!doc) return -1;
  if (codec_spec_read(&s->sc, doc, def, NULL, err, errlen) == 0) return 0;
  return codec_spec_prefix(err, errlen, "the scenario reader refuses the values");
}
