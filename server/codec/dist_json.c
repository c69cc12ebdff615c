/* A scenario's disturbance (docs/scenario.md, "Disturbances"; the wind: "Wind") declared once in
 * field tables, a oneOf by kind: the reader, the writer (csv records inline as "rows", a
 * synthesized gust as its components) and the field each error names come from them. What a
 * table cannot say is a hook: the target by body name, a wrench of 3 or 6 numbers, a gust's
 * axes, a csv file, the synthesis of a gust from its spectrum. */
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SEED 9007199254740992.0   /* 2^53: larger integers are not exact in JSON numbers */

/* the document: the disturbance and what a synthesized gust is made from */
typedef struct DistDoc {
  Disturbance d;
  double sigma[DIST_MAX_AXES], f_c, f_min, f_max;
  int n;
  int64_t seed;
} DistDoc;

#define D(m) offsetof(DistDoc, d.m)
#define S(m) offsetof(DistDoc, m)

static const char *const stage_names[] = {"macro", "micro", NULL};

/* sim/ names struct fields; the user wrote JSON keys ("disturbance.freq: ..." -> "freq_hz: ...") */
static const CodecRename renames[] = {
  {"disturbance.freq", "freq_hz"}, {"disturbance.phase", "phase_rad"}, {"disturbance.csv", "rows"},
  {"disturbance.gust.mean", "mean"}, {"disturbance.", ""}, {"gust.N", "n"}, {"gust.", ""}, {NULL, NULL},
};
static int renamed(char *err, size_t errlen, const char *path, const char *msg) {
  char prefix[128];
  snprintf(prefix, sizeof prefix, "%s.", path);
  return codec_renamed(err, errlen, prefix, renames, msg);
}

/* ---- hooks ---------------------------------------------------------------------------------- */

/* macro or micro; with a robot any body's name (macro, micro: bodies 0, 1) */
static int target_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  const Robot *r = ctx->robot;
  int *target = slot;
  if (!it) return 0;
  if (!cJSON_IsString(it)) return codec_errorf(err, errlen, "%s: expected a string", path);
  if (r && (*target = codec_body_index(r, it->valuestring)) >= 0) return 0;
  for (int j = 0; j < 2 && (!r || j < r->n_bodies); j++)
    if (strcmp(stage_names[j], it->valuestring) == 0) return *target = j, 0;
  if (!r) return codec_errorf(err, errlen, "%s: unknown value '%s' (expected macro or micro)", path, it->valuestring);
  return codec_errorf(err, errlen, "%s: the robot has no body '%s' (a body's name; macro, micro: bodies 0, 1)", path,
                      it->valuestring);
}
static cJSON *target_write(const void *slot, const FieldsCtx *ctx) {
  const Robot *r = ctx->robot;
  int j = *(const int *)slot;
  return cJSON_CreateString(r && j < r->n_bodies ? r->body[j].name : stage_names[j == DIST_MICRO]);
}
static const FieldHook target_hook = {target_read, target_write, "{\"type\": \"string\", \"minLength\": 1, \"maxLength\": 31}"};

/* a wrench: [fx, fy, tau], in 3-D the full [fx, fy, fz, mx, my, mz] (a 3-number one refused, not
 * read as [fx, fy, mz]); F is required (FIELD_REQ), mean and sigma are not */
static int wrench_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  const Disturbance *d = &((const DistDoc *)ctx->root)->d;
  int wind = d->kind == DIST_WIND;   /* its velocity: 3 numbers */
  if (!it && !(ctx->hook_field->flags & FIELD_REQ)) return 0;
  if (!wind && d->six && cJSON_IsArray(it) && cJSON_GetArraySize(it) != 6)
    return codec_errorf(err, errlen, "%s: a 3-D robot takes the full wrench of 6 numbers [fx, fy, fz, mx, my, mz] "
                        "(N, N*m; got %d numbers)", path, cJSON_GetArraySize(it));
  return codec_read_numbers(it, path, slot, wind ? 3 : dist_axes(d), err, errlen);
}
static cJSON *wrench_write(const void *slot, const FieldsCtx *ctx) {
  return cJSON_CreateDoubleArray(slot, dist_axes(&((const DistDoc *)ctx->root)->d));
}
#define WRENCH_SCHEMA "{\"type\": \"array\", \"items\": {\"type\": \"number\"}, \"minItems\": 3, \"maxItems\": 6}"
static const FieldHook wrench_hook = {wrench_read, wrench_write, WRENCH_SCHEMA};

/* one axis of a gust: three arrays of one length */
typedef struct GustAxis {
  int nf, na, np;
  double f[GUST_MAX_COMPONENTS], amp[GUST_MAX_COMPONENTS], phase[GUST_MAX_COMPONENTS];
} GustAxis;
static int axis_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  const GustAxis *a = s;
  (void)obj, (void)ctx;
  if (a->na != a->nf) return codec_errorf(err, errlen, "%s.amp: expected %d numbers, as many as f_hz (got %d)", path, a->nf, a->na);
  if (a->np != a->nf) return codec_errorf(err, errlen, "%s.phase: expected %d numbers, as many as f_hz (got %d)", path, a->nf, a->np);
  return 0;
}
#define AXIS(k, m, c, lo_, hi_, u)                                                                                     \
  {.key = k, .type = FT_VEC, .off = offsetof(GustAxis, m), .n2 = GUST_MAX_COMPONENTS, .count_off = offsetof(GustAxis, c), \
   .flags = FIELD_REQ | FIELD_UPTO, .lo = lo_, .hi = hi_, .unit = u}
static const Field axis_fields[] = {
  AXIS("f_hz", f, nf, 0, INFINITY, NULL), AXIS("amp", amp, na, 0, 0, NULL), AXIS("phase", phase, np, 0, 0, "rad")};
static const FieldTable axis_table = {axis_fields, 3, sizeof(GustAxis), "F_j(t) = sum_k amp_k sin(2 pi f_hz_k t + phase_k)",
                                      NULL, axis_check, NULL};

/* {AXIS: {f_hz, amp, phase}, ...}: a gust's components (x, y, tau or x, y, z, mx, my, mz) or a
 * wind's (x, y, z) */
static const char *const *axes_of(const Disturbance *d) {
  static const char *const planar[] = {"x", "y", "tau", NULL}, *const six[] = {"x", "y", "z", "mx", "my", "mz", NULL},
                           *const wind[] = {"x", "y", "z", NULL};
  return d->kind == DIST_WIND ? wind : d->six ? six : planar;
}
static int axes_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  const Disturbance *d = &((const DistDoc *)ctx->root)->d;
  const char *const *axes = axes_of(d);
  Gust *g = slot;
  GustAxis a;
  if (!it) return 0;
  if (codec_check_keys(it, path, axes, err, errlen)) return -1;
  for (int j = 0; axes[j]; j++) {
    const cJSON *ax = cJSON_GetObjectItemCaseSensitive(it, axes[j]);
    char p[192];
    g->n[j] = 0;
    if (!ax) continue;
    snprintf(p, sizeof p, "%s.%s", path, axes[j]);
    if (fields_read(ax, p, &axis_table, &a, ctx, err, errlen)) return -1;
    g->n[j] = a.nf;
    memcpy(g->f[j], a.f, sizeof a.f[0] * (size_t)a.nf);
    memcpy(g->amp[j], a.amp, sizeof a.amp[0] * (size_t)a.nf);
    memcpy(g->phase[j], a.phase, sizeof a.phase[0] * (size_t)a.nf);
  }
  return 0;
}
static cJSON *axes_write(const void *slot, const FieldsCtx *ctx) {
  const char *const *axes = axes_of(&((const DistDoc *)ctx->root)->d);
  const Gust *g = slot;
  cJSON *o = cJSON_CreateObject();
  for (int j = 0; o && axes[j]; j++) {
    GustAxis a = {g->n[j], g->n[j], g->n[j], {0}, {0}, {0}};
    if (g->n[j] <= 0) continue;
    memcpy(a.f, g->f[j], sizeof a.f), memcpy(a.amp, g->amp[j], sizeof a.amp), memcpy(a.phase, g->phase[j], sizeof a.phase);
    FieldsCtx c = *ctx;
    if (!cJSON_AddItemToObject(o, axes[j], fields_write(&axis_table, &a, &c))) cJSON_Delete(o), o = NULL;
  }
  return o;
}
static const FieldHook axes_hook = {axes_read, axes_write, "{\"type\": \"object\"}"};

static int csv_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen);

/* a csv record: a file t, F... next to the scenario, or its rows inline [[t, F...], ...] (not both: read first) */
static int file_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  const CodecScenarioUser *u = ctx->user;   /* its doc: the disturbance */
  char full[4096], msg[512], *text = NULL;
  size_t len = 0;
  if (!it) return 0;
  if (!cJSON_IsString(it)) return codec_errorf(err, errlen, "%s: expected a string", path);
  if (cJSON_GetObjectItemCaseSensitive(u->doc, "rows")) return csv_check(NULL, path, NULL, ctx, err, errlen);
  const char *file = it->valuestring;
  if (file[0] == '/' || !u->base_dir || !u->base_dir[0]) codec_errorf(full, sizeof full, "%s", file);
  else codec_errorf(full, sizeof full, "%s/%s", u->base_dir, file);
  if (codec_read_file(full, file, &text, &len, msg, sizeof msg)) return codec_errorf(err, errlen, "%s: %s", path, msg);
  int rc = forceseries_parse(text, len, dist_axes(&((const DistDoc *)ctx->root)->d), slot, msg, sizeof msg);
  free(text);
  return rc ? codec_errorf(err, errlen, "%s: '%s': %s", path, file, msg) : 0;
}
static const FieldHook file_hook = {file_read, NULL, "{\"type\": \"string\", \"minLength\": 1}"};
static int rows_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  int m = dist_axes(&((const DistDoc *)ctx->root)->d);
  size_t n = (size_t)cJSON_GetArraySize(it), i = 0;
  ForceSeries *fs = slot;
  if (!it) return 0;
  if (!cJSON_IsArray(it) || n < 1)
    return codec_errorf(err, errlen, "%s: expected a non-empty array of %s rows", path,
                        m == 6 ? "[t, fx, fy, fz, mx, my, mz]" : "[t, fx, fy, tau]");
  *fs = (ForceSeries){.t = malloc(n * sizeof *fs->t), .F = malloc((size_t)m * n * sizeof *fs->F), .m = m};
  if (!fs->t || !fs->F) codec_errorf(err, errlen, "%s: out of memory", path);
  for (const cJSON *c = it->child; c && fs->t && fs->F; c = c->next, i++) {
    double v[1 + DIST_MAX_AXES];
    char p[128];
    codec_errorf(p, sizeof p, "%s[%zu]", path, i);
    if (codec_read_numbers(c, p, v, m + 1, err, errlen)) break;
    if (i > 0 && v[0] < fs->t[i - 1]) {
      codec_errorf(err, errlen, "%s: time goes backwards (%g after %g)", p, v[0], fs->t[i - 1]);
      break;
    }
    fs->t[i] = v[0];
    memcpy(&fs->F[(size_t)m * i], &v[1], (size_t)m * sizeof v[1]);
  }
  if (i == n) return fs->n = n, 0;
  forceseries_free(fs);
  return -1;
}
static cJSON *rows_write(const void *slot, const FieldsCtx *ctx) {
  const ForceSeries *fs = slot;
  int m = dist_axes(&((const DistDoc *)ctx->root)->d);
  cJSON *a = cJSON_CreateArray();
  for (size_t i = 0; a && i < fs->n; i++) {
    double v[1 + DIST_MAX_AXES] = {fs->t[i]};
    memcpy(v + 1, fs->F + (size_t)m * i, sizeof v[0] * (size_t)m);
    if (!cJSON_AddItemToArray(a, cJSON_CreateDoubleArray(v, 1 + m))) cJSON_Delete(a), a = NULL;
  }
  return a;
}
static const FieldHook rows_hook = {rows_read, rows_write, "{\"type\": \"array\", \"minItems\": 1}"};

/* ---- the variants ------------------------------------------------------------------------- */

#define TARGET {.key = "target", .type = FT_HOOK, .off = D(target), .hook = &target_hook, .doc = "macro (default), micro or a body's name"}
#define START {.key = "start", .type = FT_NUM, .off = D(start), .unit = "s"}
#define DURATION {.key = "duration", .type = FT_NUM, .off = D(duration), .unit = "s", .doc = "s; <= 0: forever (a pulse's length, a ramp's rise time)"}
#define FORCE {.key = "F", .type = FT_HOOK, .off = D(F), .hook = &wrench_hook, .flags = FIELD_REQ}
#define DIST_TABLE(f, check) {f, FIELDS_N(f), sizeof(DistDoc), NULL, NULL, check, NULL}

static int pulse_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  const Disturbance *d = &((const DistDoc *)s)->d;
  (void)obj, (void)ctx;
  if (d->duration > 0) return 0;
  return codec_errorf(err, errlen, "%s.duration: must be > 0 for a %s (got %s)", path, d->kind == DIST_PULSE ? "pulse" : "ramp",
                      sim_num(d->duration).s);
}

/* a synthesized gust is written as its components */
static int gust_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  (void)s, (void)ctx;
  return f->off >= S(sigma);
}
#define FREQ(k, m, v) {.key = k, .type = FT_NUM, .off = S(m), .unit = "Hz", .doc = "default " #v " (with sigma)"}
#define ALIAS(k, m) {.key = k, .type = FT_NUM, .off = S(m), .flags = FIELD_ALIAS, .unit = "Hz", .doc = "the older name"}

static int csv_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)s, (void)ctx;
  if (!obj || !cJSON_GetObjectItemCaseSensitive(obj, "file") == !cJSON_GetObjectItemCaseSensitive(obj, "rows"))
    return codec_errorf(err, errlen, "%s: a csv disturbance takes exactly one of \"file\" or \"rows\"", path);
  return 0;
}

static const Field force_fields[] = {TARGET, START, DURATION, FORCE};
static const Field sine_fields[] = {
  TARGET, START, DURATION, FORCE,
  {.key = "freq_hz", .type = FT_NUM, .off = D(freq), .flags = FIELD_REQ | FIELD_GT, .hi = INFINITY, .doc = "Hz"},
  {.key = "phase_rad", .type = FT_NUM, .off = D(phase), .unit = "rad"},
};
static const Field gust_fields[] = {
  TARGET, START, DURATION,
  {.key = "mean", .type = FT_HOOK, .off = D(gust.mean), .hook = &wrench_hook, .doc = "as F; default 0"},
  {.key = "components", .type = FT_HOOK, .off = D(gust), .hook = &axes_hook},
  {.key = "sigma", .type = FT_HOOK, .off = S(sigma), .hook = &wrench_hook, .doc = "RMS per axis, as F"},
  FREQ("f_c_hz", f_c, 0.1), ALIAS("f_c", f_c), FREQ("f_min_hz", f_min, 0.01), ALIAS("f_min", f_min),
  FREQ("f_max_hz", f_max, 2), ALIAS("f_max", f_max),
  {.key = "n", .type = FT_INT, .off = S(n), .lo = 1, .hi = GUST_MAX_COMPONENTS, .doc = "components per axis"},
  {.key = "seed", .type = FT_INT, .off = S(seed), .n = 8, .hi = MAX_SEED, .def = 1},
};
static const Field csv_fields[] = {
  TARGET, START, DURATION,
  {.key = "file", .type = FT_HOOK, .off = D(csv), .hook = &file_hook, .doc = "a csv file t, F... next to the scenario"},
  {.key = "rows", .type = FT_HOOK, .off = D(csv), .hook = &rows_hook, .doc = "[[t, F...], ...] inline"},
  {.key = "scale", .type = FT_NUM, .off = D(scale), .def = 1},
};
static const Field shear_fields[] = {
  {.key = "z_ref", .type = FT_NUM, .off = 0, .flags = FIELD_REQ | FIELD_GT, .hi = INFINITY, .doc = "m"},
  {.key = "alpha", .type = FT_NUM, .off = sizeof(double), .flags = FIELD_REQ},
};
_Static_assert(offsetof(Disturbance, shear_alpha) == offsetof(Disturbance, shear_z_ref) + sizeof(double), "shear: z_ref, alpha");
static const FieldTable shear_table = {shear_fields, 2, 2 * sizeof(double), "U(z) = U (z / z_ref)^alpha", NULL, NULL, NULL};
static const Field wind_fields[] = {
  START, DURATION,
  {.key = "velocity", .type = FT_HOOK, .off = D(gust.mean), .hook = &wrench_hook, .flags = FIELD_REQ, .doc = "m/s: the mean, world"},
  {.key = "gust", .type = FT_HOOK, .off = D(gust), .hook = &axes_hook, .doc = "the gusts' components per axis x, y, z (m/s)"},
  {.key = "shear", .type = FT_OBJ, .off = D(shear_z_ref), .flags = FIELD_OMIT0, .sub = &shear_table},
};

/* components, or the spectrum to synthesize them from: gust_fields from sigma on, each but the
 * seed needed (f_c_hz, f_min_hz, f_max_hz or their older names, the alias after each) */
static int gust_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  const Field *end = gust_fields + FIELDS_N(gust_fields);
  DistDoc *doc = s;
  int synth = 0, m = dist_axes(&doc->d);
  char msg[256];
  (void)ctx;
  for (const Field *f = gust_fields; f < end; f++) synth |= f->off >= S(sigma) && cJSON_GetObjectItemCaseSensitive(obj, f->key);
  if (cJSON_GetObjectItemCaseSensitive(obj, "components")) {
    if (synth)
      return codec_errorf(err, errlen, "%s: a gust takes either \"components\" or \"sigma\", \"f_c_hz\", \"f_min_hz\", \"f_max_hz\", "
                          "\"n\", \"seed\", not both", path);
    return 0;
  }
  if (!synth)
    return codec_errorf(err, errlen, "%s: a gust needs \"components\" or \"sigma\", \"f_c_hz\", \"f_min_hz\", \"f_max_hz\", \"n\"", path);
  for (const Field *f = gust_fields; f < end; f++)
    if (f->off >= S(sigma) && f->off != S(seed) && !(f->flags & FIELD_ALIAS) && !cJSON_GetObjectItemCaseSensitive(obj, f->key) &&
        !(f + 1 < end && (f[1].flags & FIELD_ALIAS) && cJSON_GetObjectItemCaseSensitive(obj, f[1].key)))
      return codec_errorf(err, errlen, "%s.%s: missing (needed to synthesize the gust)", path, f->key);
  double mean[DIST_MAX_AXES];
  memcpy(mean, doc->d.gust.mean, sizeof mean);
  if (gust_synthesize(m, mean, doc->sigma, doc->f_c, doc->f_min, doc->f_max, doc->n, (uint64_t)doc->seed, &doc->d.gust, msg, sizeof msg))
    return renamed(err, errlen, path, msg);
  return 0;
}
static const FieldTable force_table = DIST_TABLE(force_fields, NULL), pulse_table = DIST_TABLE(force_fields, pulse_check),
                        sine_table = DIST_TABLE(sine_fields, NULL), wind_table = DIST_TABLE(wind_fields, NULL),
                        csv_table = DIST_TABLE(csv_fields, csv_check);
static const FieldTable gust_table = {gust_fields, FIELDS_N(gust_fields), sizeof(DistDoc), NULL, NULL, gust_check, gust_omit};
const char *const codec_dist_kinds[] = {"step", "pulse", "ramp", "sine", "gust", "csv", "wind", NULL};
static const FieldTable *const kind_tables[] = {&force_table, &pulse_table, &pulse_table, &sine_table, &gust_table, &csv_table, &wind_table};

/* what the simulator would refuse, refused here with its message, the field renamed */
static int dist_rules(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  Disturbance *d = &((DistDoc *)s)->d;
  char msg[256];
  (void)obj, (void)ctx;
  if (d->kind == DIST_WIND) d->six = 0;   /* a wind's axes are x, y, z of the world */
  return dist_check(d, msg, sizeof msg) ? renamed(err, errlen, path, msg) : 0;
}
static const Field dist_fields[] = {
  {.key = "kind", .type = FT_ENUM, .off = D(kind), .flags = FIELD_REQ, .names = codec_dist_kinds, .variants = kind_tables},
};
const FieldTable codec_dist_table = {dist_fields, 1, sizeof(DistDoc), "a force or torque (a wrench) on a body over time, or a wind", NULL, dist_rules, NULL};

/* ---- the list: {n, dist[]} at the same place in SimDef and SpatialDef ---------------------- */

typedef struct DistList {
  int n;
  Disturbance dist[SIM_MAX_DIST];
} DistList;
#define LIST_AT(T) (offsetof(T, dist) - offsetof(T, n_dist) == offsetof(DistList, dist))
_Static_assert(LIST_AT(SimDef) && LIST_AT(SpatialDef), "n_dist, dist[] laid out as a DistList");

void codec_dists_free(void *def, size_t off) {
  DistList *l = def ? (DistList *)((char *)def + off) : NULL;
  for (int k = 0; l && k < l->n && k < SIM_MAX_DIST; k++) dist_free(&l->dist[k]);
  if (l) l->n = 0;
}

static int dists_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  CodecScenarioUser u = *(const CodecScenarioUser *)ctx->user;
  DistList *l = slot;
  int i = 0;
  if (!it) return 0;
  if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) > SIM_MAX_DIST)
    return codec_errorf(err, errlen, "%s: expected an array of at most %d disturbances", path, SIM_MAX_DIST);
  codec_dists_free(l, 0);
  for (const cJSON *c = it->child; c; c = c->next, i++) {
    DistDoc *doc = calloc(1, sizeof *doc);
    FieldsCtx dc = {.items = 1, .user = &u, .robot = ctx->robot};
    char p[64];
    if (!doc) return codec_errorf(err, errlen, "%s: out of memory", path);
    snprintf(p, sizeof p, "%s[%d]", path, i);
    u.doc = c;
    doc->d.six = ctx->robot && ctx->robot->dim == 3;
    doc->d.scale = 1.0;
    int rc = fields_read(c, p, &codec_dist_table, doc, &dc, err, errlen);
    if (rc) dist_free(&doc->d);
    else l->dist[l->n++] = doc->d;
    free(doc);
    if (rc) return -1;
  }
  return 0;
}

static cJSON *dists_write(const void *slot, const FieldsCtx *ctx) {
  const DistList *l = slot;
  DistDoc *doc = calloc(1, sizeof *doc);
  cJSON *a = doc ? cJSON_CreateArray() : NULL;
  for (int i = 0; a && i < l->n; i++) {
    FieldsCtx dc = {.user = ctx->user, .robot = ctx->robot};
    doc->d = l->dist[i];
    if (!cJSON_AddItemToArray(a, fields_write(&codec_dist_table, doc, &dc))) cJSON_Delete(a), a = NULL;
  }
  free(doc);
  return a;
}
const FieldHook codec_dists_hook = {dists_read, dists_write, "{\"type\": \"array\", \"maxItems\": 16}"};
