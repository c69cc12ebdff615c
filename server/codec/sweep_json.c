/* Sweep specs: parse, expand grid axes and Monte-Carlo draws into runs, and build each run's
 * scenario from the base document through codec_path_set and the scenario reader. */
#include "codec/sweep.h"
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/schema.h"
#include "sim/splitmix.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SEED 9007199254740992.0  /* 2^53: seeds are exact JSON integers */

/* a JSON value in a message, at most ~60 characters */
static void shown(const cJSON *v, char *buf, size_t n) {
  char *text = cJSON_PrintUnformatted(v);
  codec_errorf(buf, n, "%.60s%s", text ? text : "?", text && strlen(text) > 60 ? "..." : "");
  free(text);
}

/* base document with value at path, loaded: 0 ok; -1 with err (a message after the field) */
static int try_value(const SweepSpec *s, const char *path, const cJSON *value, char *err,
                     size_t errlen) {
  char msg[768];
  int created;
  cJSON *doc = cJSON_Duplicate(s->sc.doc, 1);
  if (!doc) return codec_errorf(err, errlen, "out of memory");
  if (codec_path_set(doc, s->sc.full, path, value, &created, msg, sizeof msg)) {
    cJSON_Delete(doc);
    return codec_errorf(err, errlen, "%s", msg);
  }
  if (codec_spec_read(&s->sc, doc, NULL, NULL, msg, sizeof msg) == 0) return 0;
  if (created && strstr(msg, "unknown key")) return codec_errorf(err, errlen, "no such scenario field");
  char v[80];
  shown(value, v, sizeof v);
  return codec_errorf(err, errlen, "the scenario reader refuses %s: %s", v, msg);
}

/* a grid axis (its table below): the path well formed, a linspace or logspace expanded into its
 * values (both end values exactly), every value taken by the scenario reader */
static int axis_check(const cJSON *obj, const char *where, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  SweepAxis *ax = p;
  const double *abn = ax->span;
  int lin = ax->spacing == SWEEP_LINSPACE, k = 0;
  char msg[1024];
  (void)obj;
  if (codec_path_check(ax->path, msg, sizeof msg)) return codec_errorf(err, errlen, "%s: %s", where, msg);
  if (ax->spacing == SWEEP_LOGSPACE && !(abn[0] > 0 && abn[1] > 0))
    return codec_errorf(err, errlen, "%s.logspace: the end values must be > 0", where);
  if (ax->spacing != SWEEP_LIST && !(ax->values = cJSON_CreateArray())) return codec_errorf(err, errlen, "out of memory");
  for (long i = 0, n = (long)abn[2]; ax->spacing != SWEEP_LIST && i < n; i++) {
    double f = n > 1 ? (double)i / (double)(n - 1) : 0, v;
    if (i == 0) v = abn[0];                        /* both end values exactly */
    else if (i == n - 1) v = abn[1];
    else if (lin) v = abn[0] + (abn[1] - abn[0]) * f;
    else v = pow(10.0, log10(abn[0]) + f * (log10(abn[1]) - log10(abn[0])));
    cJSON *num = cJSON_CreateNumber(v);
    if (!num || !cJSON_AddItemToArray(ax->values, num)) return codec_errorf(err, errlen, "out of memory");
  }
  ax->n = cJSON_GetArraySize(ax->values);
  for (const cJSON *v = ax->values->child; v; v = v->next, k++)
    if (try_value(ctx->root, ax->path, v, msg, sizeof msg))
      return strncmp(msg, "no such scenario field", 22) == 0 ? codec_errorf(err, errlen, "%s: %s", where, msg)
                                                              : codec_errorf(err, errlen, "%s[%d]: %s", where, k, msg);
  return 0;
}

/* a value of v's distribution the reader must accept for the path to be sweepable: its middle */
static double middle(const SweepVar *v) {
  switch (v->dist) {
  case SWEEP_UNIFORM: return 0.5 * (v->a + v->b);
  case SWEEP_NORMAL: return v->truncated ? fmin(v->hi, fmax(v->lo, v->a)) : v->a;
  case SWEEP_LOGUNIFORM: return sqrt(v->a) * sqrt(v->b);
  case SWEEP_INT: return v->a;
  case SWEEP_LOGNORMAL: return v->a;
  }
  return NAN;
}

/* the share of a normal (mean, sd) inside [lo, hi] */
static double normal_mass(double mean, double sd, double lo, double hi) {
  if (sd == 0) return mean >= lo && mean <= hi ? 1.0 : 0.0;
  return 0.5 * (erfc((lo - mean) / (sd * M_SQRT2)) - erfc((hi - mean) / (sd * M_SQRT2)));
}

/* ---- hooks: what the tables cannot say ---------------------------------------------------- */

/* a list of any values: a number finite, each at most SWEEP_MAX_VALUE_TEXT characters as text */
static int list_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  int k = 0, n = cJSON_GetArraySize(it);
  (void)ctx;
  if (n == 0) return codec_errorf(err, errlen, "%s: empty axis", path);
  if (n > SWEEP_MAX_AXIS_VALUES) return codec_errorf(err, errlen, "%s: more than %d values", path, SWEEP_MAX_AXIS_VALUES);
  for (const cJSON *v = it->child; v; v = v->next, k++) {
    if (cJSON_IsNumber(v) && !isfinite(v->valuedouble)) return codec_errorf(err, errlen, "%s[%d]: not a finite number", path, k);
    char *text = cJSON_IsString(v) ? NULL : cJSON_PrintUnformatted(v);
    size_t len = cJSON_IsString(v) ? strlen(v->valuestring) : text ? strlen(text) : 0;
    free(text);
    if (len > SWEEP_MAX_VALUE_TEXT)
      return codec_errorf(err, errlen, "%s[%d]: a value of more than %d characters (it goes into a CSV cell)", path, k,
                          SWEEP_MAX_VALUE_TEXT);
  }
  return (*(cJSON **)slot = cJSON_Duplicate(it, 1)) ? 0 : codec_errorf(err, errlen, "out of memory");
}
static const FieldHook list_hook = {list_read, NULL, "{\"type\": \"array\", \"minItems\": 1, \"maxItems\": 100000}"};

/* ---- the tables ------------------------------------------------------------------------- */

#define PAIR(k, m, text) {.key = k, .type = FT_VEC, .off = offsetof(SweepVar, m), .n = 2, .doc = text}
_Static_assert(offsetof(SweepVar, b) == offsetof(SweepVar, a) + sizeof(double), "[a, b] layout");
_Static_assert(offsetof(SweepVar, hi) == offsetof(SweepVar, lo) + sizeof(double), "[lo, hi] layout");
static const Field var_fields[] = {
  PAIR("uniform", a, "[a, b): uniform"),
  PAIR("normal", a, "[mean, standard deviation]"),
  PAIR("loguniform", a, "[a, b], 0 < a <= b: uniform in log"),
  PAIR("int", a, "[lo, hi]: an integer, both ends included (integers within +-2^53)"),
  PAIR("lognormal", a, "[median > 0, sigma of the log >= 0]: median * exp(sigma * z)"),
  PAIR("truncated", lo, "with normal: [lo, hi], draws outside are drawn again (the interval must hold >= 0.1 % of the normal)"),
};
/* each distribution's rule on its [a, b], in SweepDist's order, and what its message wants */
typedef struct DistRule {
  int a_pos, b_nonneg, ordered, integers;    /* a > 0; b >= 0; a <= b; both integers within +-2^53 */
  const char *want;
} DistRule;
static const DistRule dist_rules[] = {
  {0, 0, 1, 0, "expected a <= b"},
  {0, 1, 0, 0, "the standard deviation must be >= 0"},
  {1, 0, 1, 0, "expected 0 < a <= b"},
  {0, 0, 1, 1, "expected integers lo <= hi within +-2^53"},
  {1, 1, 0, 0, "expected [median > 0, sigma of the log >= 0]"},
};

/* one Monte-Carlo variable (var_fields): exactly one distribution, its numbers in range,
 * "truncated" with a normal only and holding a fair share of it; the path not swept twice and
 * judged by the reader on the distribution's middle (a draw the reader refuses makes that run a
 * setup_failed row, not a refusal of the sweep) */
static int var_check(const cJSON *item, const char *where, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  SweepVar *v = p;
  SweepSpec *s = ctx->root;
  char f[SWEEP_MAX_PATH + 64], msg[1024];
  const cJSON *tr = cJSON_GetObjectItemCaseSensitive(item, "truncated");
  if (cJSON_GetArraySize(item) != (tr ? 2 : 1) || (tr && !cJSON_GetObjectItemCaseSensitive(item, "normal")))
    return codec_errorf(err, errlen, "%s: expected one of {\"uniform\"|\"normal\"|\"loguniform\"|\"lognormal\": [a, b]} "
                        "or {\"int\": [lo, hi]}; \"truncated\": [lo, hi] goes with \"normal\"", where);
  const cJSON *d = item->child == tr ? tr->next : item->child;
  for (int k = 0; k < 5; k++)   /* the distributions: var_fields' first five, in SweepDist's order */
    if (strcmp(d->string, var_fields[k].key) == 0) v->dist = (SweepDist)k;
  const DistRule *r = &dist_rules[v->dist];
  double a = v->a, b = v->b;
  if ((r->a_pos && !(a > 0)) || (r->b_nonneg && !(b >= 0)) || (r->ordered && !(b >= a)) ||
      (r->integers && (a != floor(a) || b != floor(b) || fabs(a) > MAX_SEED || fabs(b) > MAX_SEED)))
    return codec_errorf(err, errlen, "%s.%s: %s", where, d->string, r->want);
  if (tr) {
    codec_errorf(f, sizeof f, "%s.truncated", where);
    if (!(v->hi >= v->lo)) return codec_errorf(err, errlen, "%s: expected lo <= hi", f);
    /* drawn again until inside: the interval must hold a fair share of the normal */
    if (!(normal_mass(v->a, v->b, v->lo, v->hi) >= SWEEP_TRUNC_MASS_MIN))
      return codec_errorf(err, errlen, "%s: [%s, %s] holds less than %g of the normal's draws", f, sim_num(v->lo).s,
                          sim_num(v->hi).s, SWEEP_TRUNC_MASS_MIN);
    v->truncated = 1;
  }
  if (codec_path_check(v->path, msg, sizeof msg)) return codec_errorf(err, errlen, "%s: %s", where, msg);
  for (int k = 0; k < s->n_axes; k++)
    if (strcmp(s->axes[k].path, v->path) == 0) return codec_errorf(err, errlen, "%s: swept twice", where);
  cJSON *num = cJSON_CreateNumber(middle(v));
  if (!num) return codec_errorf(err, errlen, "out of memory");
  int rc = try_value(s, v->path, num, msg, sizeof msg);
  cJSON_Delete(num);
  return rc ? codec_errorf(err, errlen, "%s: %s", where, msg) : 0;
}

static const FieldTable var_table = {
  var_fields, FIELDS_N(var_fields), sizeof(SweepVar), NULL,
  "{\"minProperties\": 1, \"maxProperties\": 2, \"dependencies\": {\"truncated\": [\"normal\"]}, "
  "\"allOf\": [{\"properties\": {\"int\": {\"items\": {\"type\": \"integer\"}}}}]}", var_check, NULL};

static const Field random_fields[] = {
  {.key = "samples", .type = FT_INT, .off = offsetof(SweepSpec, samples), .n = 8, .flags = FIELD_REQ, .lo = 1,
   .hi = SWEEP_MAX_RUNS, .def = 1, .doc = "draws per grid point"},
  {.key = "seed", .type = FT_INT, .off = offsetof(SweepSpec, seed), .n = 8, .flags = FIELD_DEF, .hi = MAX_SEED, .def = 1},
  {.key = "vars", .type = FT_MAP, .off = offsetof(SweepSpec, vars), .n = SWEEP_MAX_VARS, .sub = &var_table,
   .count_off = offsetof(SweepSpec, n_vars), .key_off = offsetof(SweepVar, path), .key_n = SWEEP_MAX_PATH,
   .key_schema = CODEC_PATH_SCHEMA, .doc = "Monte-Carlo variables by scenario path, each one distribution"},
};
static const FieldTable random_table = {random_fields, FIELDS_N(random_fields), sizeof(SweepSpec), NULL, NULL, NULL, NULL};

/* a grid axis: a list of values, {"linspace": [a, b, n]} or {"logspace": [a, b, n]} (SweepSpacing) */
static int axis_pick(const cJSON *it) {
  return cJSON_IsArray(it) ? SWEEP_LIST : cJSON_GetObjectItemCaseSensitive(it, "logspace") ? SWEEP_LOGSPACE : SWEEP_LINSPACE;
}
static const FieldItem span_items[] = {{-INFINITY, INFINITY, 0}, {-INFINITY, INFINITY, 0}, {1, SWEEP_MAX_AXIS_VALUES, 1}};
#define SPAN(k, text) \
  {.key = k, .type = FT_VEC, .off = offsetof(SweepAxis, span), .n = 3, .flags = FIELD_REQ, .items = span_items, .doc = text}
static const Field lin_fields[] = {SPAN("linspace", "[a, b, n]: n values from a to b, equally spaced")};
static const Field log_fields[] = {SPAN("logspace", "[a, b, n]: n values from a to b (both > 0), equally spaced in log10")};
static const FieldTable lin_table = {lin_fields, 1, sizeof(SweepAxis), NULL, NULL, NULL, NULL};
static const FieldTable log_table = {log_fields, 1, sizeof(SweepAxis), NULL, NULL, NULL, NULL};
static const Field axis_alts[] = {
  {.type = FT_HOOK, .off = offsetof(SweepAxis, values), .hook = &list_hook},
  {.type = FT_OBJ, .sub = &lin_table},
  {.type = FT_OBJ, .sub = &log_table},
};
static const Field axis_fields[] = {
  {.key = FIELDS_ITEM, .type = FT_ONEOF, .count_off = offsetof(SweepAxis, spacing), .alts = axis_alts, .n_alts = 3,
   .pick = axis_pick}};
static const FieldTable axis_table = {axis_fields, 1, sizeof(SweepAxis), NULL, NULL, axis_check, NULL};

static const Field figure_fields[] = {{.key = FIELDS_ITEM, .type = FT_STR, .n = 64}};
static const FieldTable figure_table = {figure_fields, 1, sizeof(char[64]), NULL, NULL, NULL, NULL};

static const char *const goal_names[] = {"min", "max", NULL};
static const Field objective_fields[] = {
  {.key = "key", .type = FT_STR, .off = offsetof(SweepSpec, objective_key), .n = 64, .flags = FIELD_REQ,
   .doc = "a summary key of mmsim run (mmsim run --help), or a body's run-key entry (bodies.pos_err_max_mm[2])"},
  {.key = "goal", .type = FT_ENUM, .off = offsetof(SweepSpec, objective_max), .flags = FIELD_REQ, .names = goal_names},
};
static const FieldTable objective_table = {
  objective_fields, FIELDS_N(objective_fields), sizeof(SweepSpec), "the run that is best: its key's min or max", NULL, NULL, NULL};

/* a grid, a random part or both; not too many runs */
static int spec_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  SweepSpec *s = p;
  double points = 1;
  (void)path, (void)ctx;
  if (!cJSON_GetObjectItemCaseSensitive(obj, "grid") && !cJSON_GetObjectItemCaseSensitive(obj, "random"))
    return codec_errorf(err, errlen, "spec: needs a \"grid\", a \"random\" or both");
  for (int a = 0; a < s->n_axes; a++) points *= s->axes[a].n;
  if (points > (double)SWEEP_MAX_RUNS) return codec_errorf(err, errlen, "grid: more than %ld points", SWEEP_MAX_RUNS);
  s->n_grid = (long)points;
  if ((double)s->n_grid * (double)s->samples > (double)SWEEP_MAX_RUNS)
    return codec_errorf(err, errlen, "random.samples: %ld grid points x %ld samples is more than %ld runs", s->n_grid,
                        s->samples, SWEEP_MAX_RUNS);
  s->n_runs = s->n_grid * s->samples;
  return 0;
}

static const Field spec_fields[] = {
  CODEC_SPEC_FIELDS(SweepSpec, sc, "the base scenario: a file path (relative to the spec's folder) or an inline scenario "
                                   "object (docs/scenario.md)"),
  {.key = "run_timeout_s", .type = FT_NUM, .off = offsetof(SweepSpec, run_timeout_s), .flags = FIELD_GT, .hi = INFINITY,
   .doc = "wall-time limit per run: a timeout row past it"},
  {.key = "objective", .type = FT_OBJ, .sub = &objective_table},
  {.key = "figures", .type = FT_LIST, .off = offsetof(SweepSpec, figures), .n = SWEEP_MAX_FIGURES, .sub = &figure_table,
   .count_off = offsetof(SweepSpec, n_figures),
   .doc = "summary keys to draw as sweep_<key>.svg (default: the objective, improvement_ratio, macro.pos_err_max_mm, "
          "micro.pos_err_max_mm)"},
  {.key = "grid", .type = FT_MAP, .off = offsetof(SweepSpec, axes), .n = SWEEP_MAX_AXES, .sub = &axis_table,
   .count_off = offsetof(SweepSpec, n_axes), .key_off = offsetof(SweepAxis, path), .key_n = SWEEP_MAX_PATH,
   .key_schema = CODEC_PATH_SCHEMA,
   .doc = "axes by scenario path; a number given for an array field sets every element"},
  {.key = "random", .type = FT_OBJ, .sub = &random_table},
};
const FieldTable codec_sweep_table = {
  spec_fields, FIELDS_N(spec_fields), sizeof(SweepSpec),
  "A base scenario and the fields to vary: grid axes (Cartesian product, the first axis slowest) and Monte-Carlo "
  "variables (samples per grid point), named by paths into the scenario document. `mmsim sweep` checks more than this "
  "schema can: that every path is a field of the scenario and that the scenario reader accepts every value.",
  "{\"anyOf\": [{\"required\": [\"grid\"]}, {\"required\": [\"random\"]}]}", spec_check, NULL};
_Static_assert(sizeof(long) == 8 && sizeof(uint64_t) == 8, "samples and seed are read as 64-bit integers");

int codec_sweep_parse(const char *text, size_t len, const char *spec_path, SweepSpec *out,
                      char *err, size_t errlen) {
  if (codec_spec_parse(text, len, spec_path, &codec_sweep_table, out, &out->sc, err, errlen) == 0) return 0;
  codec_sweep_free(out);
  return -1;
}

void codec_sweep_free(SweepSpec *s) {
  if (!s) return;
  for (int a = 0; a < s->n_axes; a++) cJSON_Delete(s->axes[a].values);
  if (s->n_axes < SWEEP_MAX_AXES) cJSON_Delete(s->axes[s->n_axes].values);   /* one read half-way */
  codec_spec_free(&s->sc);
  memset(s, 0, sizeof *s);
}

long codec_sweep_grid_point(const SweepSpec *s, long index) { return index / s->samples; }

int codec_sweep_axis_k(const SweepSpec *s, long index, int a) {
  long g = codec_sweep_grid_point(s, index);
  for (int b = s->n_axes - 1; b > a; b--) g /= s->axes[b].n;
  return (int)(g % s->axes[a].n);
}

/* a uniform number in (0, 1) from (seed, index, variable, stream j) */
static double unit(uint64_t seed, long index, int v, int j) {
  /* streams 0..255 keep the key of the first sweeps; later ones (truncated normals) above */
  uint64_t key = (uint64_t)v << 8 | (j < 256 ? (uint64_t)j : (uint64_t)j << 24);
  uint64_t h = splitmix64_mix(splitmix64_mix(splitmix64_mix(seed) ^ (uint64_t)index) ^ key);
  return ((double)(h >> 11) + 0.5) * 0x1.0p-53;
}

/* a standard normal (Box-Muller) from streams 2 try and 2 try + 1 */
static double gauss(const SweepSpec *s, long index, int v, int try) {
  double u = unit(s->seed, index, v, 2 * try);
  return sqrt(-2.0 * log(u)) * cos(2.0 * M_PI * unit(s->seed, index, v, 2 * try + 1));
}

double codec_sweep_draw(const SweepSpec *s, long index, int v) {
  const SweepVar *x = &s->vars[v];
  double u = unit(s->seed, index, v, 0);
  switch (x->dist) {
  case SWEEP_UNIFORM: return x->a + (x->b - x->a) * u;
  case SWEEP_NORMAL:
    /* truncated: drawn again until inside (the interval holds >= SWEEP_TRUNC_MASS_MIN of the
     * draws, so 2e4 tries miss with probability < 1e-8; then NaN, a setup_failed row) */
    for (int k = 0; k < (x->truncated ? 20000 : 1); k++) {
      double g = x->a + x->b * gauss(s, index, v, k);
      if (!x->truncated || (g >= x->lo && g <= x->hi)) return g;
    }
    return NAN;
  case SWEEP_LOGUNIFORM: return exp(log(x->a) + u * (log(x->b) - log(x->a)));
  case SWEEP_INT: return fmin(x->b, x->a + floor(u * (x->b - x->a + 1.0)));
  case SWEEP_LOGNORMAL: return x->a * exp(x->b * gauss(s, index, v, 0));
  }
  return NAN;
}

cJSON *codec_sweep_run_doc(const SweepSpec *s, long index, int draws, char *err, size_t errlen) {
  cJSON *doc = cJSON_Duplicate(s->sc.doc, 1);
  if (!doc) return codec_errorf(err, errlen, "out of memory"), NULL;
  for (int a = 0; a < s->n_axes; a++)
    if (codec_spec_put(doc, &s->sc, s->axes[a].path, cJSON_GetArrayItem(s->axes[a].values, codec_sweep_axis_k(s, index, a)), 0,
                       err, errlen))
      return codec_spec_prefix(err, errlen, "run %ld: grid[\"%s\"]", index, s->axes[a].path), NULL;
  for (int v = 0; v < s->n_vars && draws; v++) {
    double x = codec_sweep_draw(s, index, v);
    if (!isfinite(x)) {
      cJSON_Delete(doc);
      return codec_errorf(err, errlen, "run %ld: random.vars[\"%s\"]: the draw is not a finite number (%.17g)", index,
                          s->vars[v].path, x), NULL;
    }
    if (codec_spec_put(doc, &s->sc, s->vars[v].path, NULL, x, err, errlen))
      return codec_spec_prefix(err, errlen, "run %ld: random.vars[\"%s\"]", index, s->vars[v].path), NULL;
  }
  return doc;
}

int codec_sweep_run_def(const SweepSpec *s, long index, void *def, char *err, size_t errlen) {
  cJSON *doc = codec_sweep_run_doc(s, index, def != NULL, err, errlen);
  if (!doc) return -1;
  if (codec_spec_read(&s->sc, doc, def, NULL, err, errlen) == 0) return 0;
  return codec_spec_prefix(err, errlen, "run %ld: the scenario reader refuses its values", index);
}
