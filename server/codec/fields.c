/* The generic reader of field tables (codec/fields.h): defaults, keys, values, errors that name the
 * field; the writer is fields_write.c, the JSON Schema emitter fields_schema.c. */
#include "codec/fields.h"
#include "codec/codec.h"
#include "codec/fields_internal.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KEYS 64

static int has_range(const Field *f) { return f->lo != 0 || f->hi != 0 || (f->flags & FIELD_GT); }
static int *count_of(void *s, const Field *f) { return (int *)((char *)s + f->count_off); }
int fields_n_names(const char *const *names) {
  int n = 0;
  while (names[n]) n++;
  return n;
}

/* v into the slot of a field of one number (FT_ENUM: v the index of the name, its value stored); the other
 * types are left alone */
static void set_scalar(const Field *f, void *s, double v) {
  void *p = slot_of(s, f);
  if (f->type == FT_NUM) *(double *)p = v;
  else if (f->type == FT_INT && f->n == 8) *(int64_t *)p = (int64_t)v;
  else if (f->type == FT_INT) *(int *)p = (int)v;
  else if (f->type == FT_ENUM) *(int *)p = f->values ? f->values[(int)v] : (int)v;
  else if (f->type == FT_FLAGS) *(unsigned *)p = (unsigned)v;
  else if (f->type == FT_BOOL) *(int *)p = v != 0;
}

int fields_fail(FieldsCtx *ctx, FieldsErr code, const char *path, char *err, size_t errlen, const char *fmt, ...) {
  char text[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  ctx->code = code;
  snprintf(ctx->field, sizeof ctx->field, "%s", path);
  return codec_errorf(err, errlen, "%s: %s", path[0] ? path : "root", text);
}

void fields_defaults(const FieldTable *t, void *s) {
  for (int i = 0; i < t->n; i++) {
    const Field *f = &t->f[i];
    void *p = slot_of(s, f);
    if (f->flags & FIELD_ALIAS) continue;
    if (f->type == FT_STR) *(char *)p = '\0';
    else if (f->type == FT_LIST || f->type == FT_MAP || (f->type == FT_VEC && f->n2)) *count_of(s, f) = 0;
    set_scalar(f, s, f->def);
    if (f->type == FT_VEC)
      for (int k = 0; k < (f->n == FIELD_DIM ? 3 : f->n2 ? f->n2 : f->n); k++) ((double *)p)[k] = f->defv ? f->defv[k] : f->def;
    else if (f->type == FT_OBJ) fields_defaults(f->sub, p);
  }
}

static const char *type_name(const cJSON *it) {
  return cJSON_IsString(it) ? "a string" : cJSON_IsBool(it) ? "a boolean" : cJSON_IsNull(it) ? "null"
         : cJSON_IsArray(it) ? "an array" : cJSON_IsObject(it) ? "an object" : "a number";
}

/* a string that spells a non-finite number: NaN, Inf, Infinity with an optional sign */
static int spells_nonfinite(const char *s) {
  static const char *const words[] = {"nan", "inf", "infinity"};
  if (*s == '+' || *s == '-') s++;
  for (int w = 0; w < 3; w++) {
    size_t n = strlen(words[w]), i = 0;
    while (i < n && s[i] && (s[i] | 0x20) == words[w][i]) i++;
    if (i == n && s[n] == '\0') return 1;
  }
  return 0;
}

/* a finite number */
static int read_num(const cJSON *it, const char *path, double *out, FieldsCtx *ctx, char *err, size_t errlen) {
  if (!it) return fields_fail(ctx, FERR_BAD, path, err, errlen, "missing (a number)");
  if (cJSON_IsString(it) && spells_nonfinite(it->valuestring))
    return fields_fail(ctx, FERR_NOT_FINITE, path, err, errlen, "expected a number (got the string \"%s\": not finite)",
                       it->valuestring);
  if (!cJSON_IsNumber(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected a number (got %s)", type_name(it));
  if (!isfinite(it->valuedouble)) return fields_fail(ctx, FERR_NOT_FINITE, path, err, errlen, "not a finite number");
  *out = it->valuedouble;
  return 0;
}

static void range_of(const Field *f, const FieldsCtx *ctx, double *lo, double *hi) {
  *lo = f->lo, *hi = f->hi;
  if (f->range && ctx->range) *lo = ctx->range[f->range - 1][0], *hi = ctx->range[f->range - 1][1];
}

/* v within f's range, else "PATH: must be in [lo, hi] UNIT (got v)" ("every number must be" for
 * an item of a vector named by the vector's path, as the sanity bounds do) */
static int check_range(const Field *f, const char *path, double v, int item, FieldsCtx *ctx, char *err, size_t errlen) {
  int gt = (f->flags & FIELD_GT) != 0;
  double lo, hi;
  range_of(f, ctx, &lo, &hi);
  if (!has_range(f) || ((gt ? v > lo : v >= lo) && v <= hi)) return 0;
  const char *sp = f->unit ? " " : "", *u = f->unit ? f->unit : "", *what = item ? "every number must be" : "must be";
  if (isinf(hi))
    return fields_fail(ctx, FERR_RANGE, path, err, errlen, "%s %s %g%s%s (got %s)", what, gt ? ">" : ">=", lo, sp, u, sim_num(v).s);
  return fields_fail(ctx, FERR_RANGE, path, err, errlen, "%s in %c%g, %g]%s%s (got %s)", what, gt ? '(' : '[', lo, hi, sp, u,
                     sim_num(v).s);
}

/* an integral number in [lo, hi] */
static int read_int(const cJSON *it, const char *path, const Field *f, double *out, FieldsCtx *ctx, char *err, size_t errlen) {
  double v, lo, hi;
  range_of(f, ctx, &lo, &hi);
  if (read_num(it, path, &v, ctx, err, errlen)) return -1;
  if (v != floor(v) || v < lo || v > hi)
    return fields_fail(ctx, v != floor(v) ? FERR_BAD : FERR_RANGE, path, err, errlen, "expected an integer in [%.0f, %.0f] (got %s)",
                       lo, hi, sim_num(v).s);
  *out = v;
  return 0;
}

/* "\"a\", \"b\" or \"c\"" into want (cut short when full) */
static void names_text(const char *const *names, char *want, size_t cap) {
  size_t len = 0;
  int n = fields_n_names(names);
  want[0] = '\0';
  for (int k = 0; k < n && len < cap; k++)
    len += (size_t)snprintf(want + len, cap - len, "%s\"%s\"", k == 0 ? "" : k == n - 1 ? " or " : ", ", names[k]);
}

/* the index of the string it in names */
static int read_name(const cJSON *it, const char *path, const char *const *names, FieldsErr bad, int *out, FieldsCtx *ctx,
                     char *err, size_t errlen) {
  char want[256];
  if (cJSON_IsString(it))
    for (int k = 0; names[k]; k++)
      if (strcmp(it->valuestring, names[k]) == 0) return *out = k, 0;
  names_text(names, want, sizeof want);
  if (!it) return fields_fail(ctx, FERR_BAD, path, err, errlen, "missing (expected %s)", want);
  if (!cJSON_IsString(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected %s", want);
  return fields_fail(ctx, bad, path, err, errlen, "expected %s (got '%.32s')", want, it->valuestring);
}

/* c allowed in f's string: one of f->chars (single characters and ranges a-z), no control
 * character with FIELD_PRINT */
static int str_char_ok(const Field *f, unsigned char c) {
  if ((f->flags & FIELD_PRINT) && (c < 0x20 || c == 0x7f)) return 0;
  if (!f->chars) return 1;
  for (const char *k = f->chars; *k; k++) {
    if (k[1] == '-' && k[2]) {
      if (c >= (unsigned char)k[0] && c <= (unsigned char)k[2]) return 1;
      k += 2;
    } else if (c == (unsigned char)*k) return 1;
  }
  return 0;
}

/* a list of distinct names: a bit mask */
static int read_flags(const cJSON *it, const char *path, const Field *f, unsigned *out, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  char p[256];
  int k = 0, bit;
  if (!cJSON_IsArray(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected an array of names");
  *out = 0;
  for (const cJSON *c = it->child; c; c = c->next, k++) {
    codec_errorf(p, sizeof p, "%s[%d]", path, k);
    if (read_name(c, p, f->names, FERR_RANGE, &bit, ctx, err, errlen)) return -1;
    if (*out & (1u << bit)) return fields_fail(ctx, FERR_BAD, p, err, errlen, "\"%s\" given twice", f->names[bit]);
    *out |= 1u << bit;
  }
  if (k < (int)f->lo) return fields_fail(ctx, FERR_RANGE, path, err, errlen, "need at least %d (got %d)", (int)f->lo, k);
  return 0;
}

/* n (or n2) finite numbers, each in range (then scaled); an item's error names the item with ctx->items */
static int read_vec(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  int n = vec_n(f, ctx), got = cJSON_IsArray(it) ? cJSON_GetArraySize(it) : -1, k = 0;
  char want[64], p[256];
  int upto = (f->flags & FIELD_UPTO) != 0;
  if (upto && f->n > 0) snprintf(want, sizeof want, "an array of %d to %d numbers", f->n, f->n2);
  else if (upto) snprintf(want, sizeof want, "an array of at most %d numbers", f->n2);
  else if (f->n2) snprintf(want, sizeof want, "an array of %d or %d numbers", n, f->n2);
  else snprintf(want, sizeof want, "an array of %d numbers", n);
  if (!it) return fields_fail(ctx, FERR_BAD, path, err, errlen, "missing (%s)", want);
  if (got < 0) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected %s (got %s)", want, type_name(it));
  if (upto ? got > f->n2 || got < f->n : got != n && !(f->n2 && got == f->n2))
    return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected %s (got %d element%s)", want, got, got == 1 ? "" : "s");
  double v[64];
  for (const cJSON *c = it->child; c && k < 64; c = c->next, k++) {
    codec_errorf(p, sizeof p, "%s[%d]", path, k);
    const char *at = ctx->items || f->items ? p : path;
    const FieldItem *t = f->items ? &f->items[k] : NULL;
    if (read_num(c, at, &v[k], ctx, err, errlen)) return -1;
    if (t && (!(v[k] >= t->lo && v[k] <= t->hi) || (t->integer && v[k] != floor(v[k]))))
      return fields_fail(ctx, FERR_RANGE, p, err, errlen, "expected %s in [%g, %g] (got %s)",
                         t->integer ? "an integer" : "a number", t->lo, t->hi, sim_num(v[k]).s);
    if (!t && check_range(f, at, v[k], !ctx->items, ctx, err, errlen)) return -1;
  }
  for (k = 0; f->scales && k < got; k++)
    if (f->scales[k]) v[k] *= f->scales[k];
  memcpy(slot_of(s, f), v, sizeof v[0] * (size_t)got);
  if (f->n2) *count_of(s, f) = got;
  return 0;
}

static void join(char *p, size_t cap, const char *path, const char *key) {
  if (path[0]) codec_errorf(p, cap, "%s.%s", path, key);
  else snprintf(p, cap, "%s", key);
}

/* obj's keys are t's (and, with a variant, the variant's), each once */
static int check_keys(const cJSON *obj, const char *path, const FieldTable *t, const FieldTable *v, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  if (!cJSON_IsObject(obj))
    return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected an object (got %s)", obj ? type_name(obj) : "nothing");
  for (const cJSON *c = obj->child; c; c = c->next) {
    char p[256];
    int known = 0;
    join(p, sizeof p, path, c->string);
    for (int i = 0; i < t->n && !known; i++) known = strcmp(c->string, t->f[i].key) == 0;
    for (int i = 0; v && i < v->n && !known; i++) known = strcmp(c->string, v->f[i].key) == 0;
    if (!known) {   /* name the keys that are */
      char keys[200] = "";
      size_t len = 0;
      for (const FieldTable *u = t; u; u = u == t ? v : NULL)
        for (int i = 0; i < u->n && len < sizeof keys; i++)
          len += (size_t)snprintf(keys + len, sizeof keys - len, "%s%s", len ? ", " : "", u->f[i].key);
      return fields_fail(ctx, FERR_UNKNOWN, p, err, errlen, "unknown key (the keys here: %s)", keys);
    }
    for (const cJSON *d = obj->child; d != c; d = d->next)
      if (strcmp(d->string, c->string) == 0) return fields_fail(ctx, FERR_BAD, p, err, errlen, "duplicate key");
  }
  return 0;
}

int fields_check_keys(const cJSON *obj, const char *path, const char *const keys[], FieldsCtx *ctx, char *err, size_t errlen) {
  Field f[32] = {{0}};
  int n = 0;
  for (; keys[n] && n < 32; n++) f[n].key = keys[n];
  const FieldTable t = {f, n, 0, NULL, NULL, NULL, NULL};
  return check_keys(obj, path, &t, NULL, ctx, err, errlen);
}

/* what a missing field should have been, for its message */
static const char *wanted(const Field *f) {
  static const char *const text[] = {
    [FT_NUM] = " (a number)", [FT_INT] = " (an integer)", [FT_STR] = " (a string)", [FT_BOOL] = " (true or false)",
    [FT_VEC] = " (an array of numbers)", [FT_OBJ] = " (an object)", [FT_MAP] = " (an object)", [FT_LIST] = " (a list)",
    [FT_BODIES] = " (an object keyed by body names)"};
  return (int)f->type < FIELDS_N(text) && text[f->type] ? text[f->type] : "";
}

static int read_field(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen);
static int read_object(const cJSON *obj, const char *path, const FieldTable *t, void *s, int over, FieldsCtx *ctx, char *err,
                       size_t errlen);

/* an item of a list or a map: an object (over: read over what it holds), or the value of an item
 * table's one field, then the table's check */
static int read_item(const cJSON *c, const char *path, const FieldTable *t, void *item, int over, FieldsCtx *ctx, char *err,
                     size_t errlen) {
  if (t->n != 1 || t->f[0].key) return read_object(c, path, t, item, over, ctx, err, errlen);
  return read_field(c, path, t->f, item, ctx, err, errlen) || (t->check && t->check(c, path, item, ctx, err, errlen)) ? -1 : 0;
}

/* a list [item, ...] or a map {KEY: item, ...} of f->sub structs (or values); a map's keys are kept in the items */
static int read_items(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  int map = f->type == FT_MAP, n = cJSON_GetArraySize(it), k = 0;
  if (map ? !cJSON_IsObject(it) : !cJSON_IsArray(it))
    return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected %s", map ? "an object" : "a list");
  if (n > f->n) return fields_fail(ctx, FERR_RANGE, path, err, errlen, "at most %d (got %d)", f->n, n);
  if (n < (int)f->lo) return fields_fail(ctx, FERR_RANGE, path, err, errlen, "need at least %d (got %d)", (int)f->lo, n);
  for (const cJSON *c = it->child; c; c = c->next, k++) {
    char p[256];
    char *item = (char *)slot_of(s, f) + (size_t)k * f->sub->size;
    if (!map) codec_errorf(p, sizeof p, "%s[%d]", path, k);   /* a path, truncated if ever that long */
    else if (strlen(c->string) >= (size_t)f->key_n)
      return fields_fail(ctx, FERR_BAD, path, err, errlen, "a key longer than %d characters", f->key_n - 1);
    if (map) {
      codec_errorf(p, sizeof p, "%s[\"%s\"]", path, c->string);
      for (const cJSON *d = it->child; d != c; d = d->next)
        if (strcmp(d->string, c->string) == 0) return fields_fail(ctx, FERR_BAD, p, err, errlen, "given twice");
      memcpy(item + f->key_off, c->string, strlen(c->string) + 1);
    }
    if (read_item(c, p, f->sub, item, 0, ctx, err, errlen)) return -1;
    *count_of(s, f) = k + 1;   /* the items read so far resolve (names of bodies) */
  }
  for (int j = 0; map && f->names && f->names[j]; j++)   /* the keys a map must have */
    if (!cJSON_GetObjectItemCaseSensitive(it, f->names[j]))
      return fields_fail(ctx, FERR_BAD, path, err, errlen, "missing the key \"%s\"", f->names[j]);
  return 0;
}

/* an object keyed by the robot's body names (each key a body, at most once), body j's item at j,
 * read in body order */
static int read_bodies(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  char p[256];
  if (!cJSON_IsObject(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected an object keyed by body names");
  for (const cJSON *c = it->child; c; c = c->next) {
    int j = 0;
    join(p, sizeof p, path, c->string);
    while (j < n_bodies(ctx) && strcmp(body_name(ctx, j), c->string) != 0) j++;
    if (j == n_bodies(ctx)) return fields_fail(ctx, FERR_RANGE, p, err, errlen, "no body of that name in the robot");
    for (const cJSON *d = it->child; d != c; d = d->next)
      if (strcmp(d->string, c->string) == 0) return fields_fail(ctx, FERR_BAD, p, err, errlen, "duplicate key");
  }
  for (int j = 0; j < n_bodies(ctx); j++) {
    const cJSON *c = cJSON_GetObjectItemCaseSensitive(it, body_name(ctx, j));
    char *item = (char *)slot_of(s, f) + (size_t)j * f->sub->size;
    join(p, sizeof p, path, body_name(ctx, j));
    if (!c && f->need) return fields_fail(ctx, FERR_BAD, p, err, errlen, "missing (%s)", f->need);
    if (c && read_item(c, p, f->sub, item, (f->flags & FIELD_OVER) != 0, ctx, err, errlen)) return -1;
  }
  return 0;
}

/* a body's name into its index (or another name's value); a missing required one says what it expects */
static int read_body(const cJSON *it, const char *path, const Field *f, int *out, FieldsCtx *ctx, char *err, size_t errlen) {
  char also[128] = "";
  size_t len = 0;
  if (!it && !(f->flags & FIELD_REQ)) return 0;
  for (int k = 0; f->names && f->names[k] && len < sizeof also; k++)
    len += (size_t)snprintf(also + len, sizeof also - len, "\"%s\" or ", f->names[k]);
  if (!cJSON_IsString(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected %sthe name of a body", also);
  for (int k = 0; f->names && f->names[k]; k++)
    if (strcmp(it->valuestring, f->names[k]) == 0) return *out = f->values ? f->values[k] : k, 0;
  for (int j = 0; j < n_bodies(ctx); j++)
    if (strcmp(it->valuestring, body_name(ctx, j)) == 0) return *out = j, 0;
  return fields_fail(ctx, FERR_RANGE, path, err, errlen, "no body named '%.32s'", it->valuestring);
}

static int read_field(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  void *p = slot_of(s, f);
  if (f->type == FT_HOOK) return ctx->hook_field = f, f->hook->read(it, path, p, ctx, err, errlen);
  if (f->type == FT_BODY) return read_body(it, path, f, p, ctx, err, errlen);
  if (f->type == FT_ONEOF && (it || !f->pick)) {   /* by dim, the alternative says what a missing one should be */
    int k = f->pick ? f->pick(it) : ctx->dim == 3;
    if (f->pick) *count_of(s, f) = k;
    return read_field(it, path, &f->alts[k], s, ctx, err, errlen);
  }
  if (!it) return (f->flags & FIELD_REQ) ? fields_fail(ctx, FERR_BAD, path, err, errlen, "missing%s", wanted(f)) : 0;
  if ((f->flags & FIELD_NULL) && cJSON_IsNull(it)) return 0;   /* null: as absent */
  if ((f->flags & FIELD_DIM3) && ctx->dim != 3) return fields_fail(ctx, FERR_BAD, path, err, errlen, "only for dim 3");
  double v = 0;
  switch (f->type) {
  case FT_NUM:
    if (read_num(it, path, &v, ctx, err, errlen) || check_range(f, path, v, 0, ctx, err, errlen)) return -1;
    set_scalar(f, s, f->scale ? v * f->scale : v);
    return 0;
  case FT_BOOL:
    if (!cJSON_IsBool(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected true or false");
    set_scalar(f, s, cJSON_IsTrue(it));
    return 0;
  case FT_INT:
    if (read_int(it, path, f, &v, ctx, err, errlen)) return -1;
    set_scalar(f, s, v);
    if (strcmp(f->key, "dim") == 0) ctx->dim = (int)v;
    return 0;
  case FT_STR: {
    unsigned char c;
    if (!cJSON_IsString(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected a string");
    size_t len = strlen(it->valuestring);
    if (len == 0 || len >= (size_t)f->n)
      return fields_fail(ctx, (f->flags & FIELD_BADNAME) ? FERR_BAD : FERR_RANGE, path, err, errlen, "expected 1 to %d characters",
                         f->n - 1);
    for (size_t i = 0; i < len; i++)
      if (!str_char_ok(f, c = (unsigned char)it->valuestring[i]))
        return fields_fail(ctx, FERR_BAD, path, err, errlen, "%s%c%s at offset %zu is not allowed%s%s%s",
                           c < 0x20 || c >= 0x7f ? "byte " : "'", c < 0x20 || c >= 0x7f ? '?' : c,
                           c < 0x20 || c >= 0x7f ? "" : "'", i, f->chars ? " (only [" : "", f->chars ? f->chars : "",
                           f->chars ? "])" : "");
    memcpy(p, it->valuestring, len + 1);
    return 0;
  }
  case FT_ENUM: {
    int k;
    if (read_name(it, path, f->names, (f->flags & FIELD_BADNAME) ? FERR_BAD : FERR_RANGE, &k, ctx, err, errlen)) return -1;
    set_scalar(f, s, k);
    return 0;
  }
  case FT_FLAGS: return read_flags(it, path, f, p, ctx, err, errlen);
  case FT_ONEOF: break;
  case FT_VEC: return read_vec(it, path, f, s, ctx, err, errlen);
  case FT_OBJ: return fields_read(it, path, f->sub, p, ctx, err, errlen);
  case FT_LIST:
  case FT_MAP: return read_items(it, path, f, s, ctx, err, errlen);
  case FT_BODIES: return read_bodies(it, path, f, s, ctx, err, errlen);
  case FT_BODY:
  case FT_HOOK: break;
  }
  return 0;
}

int fields_read_value(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  /* a vector says how many numbers it misses */
  return f->type == FT_VEC ? read_vec(it, path, f, s, ctx, err, errlen) : read_field(it, path, f, s, ctx, err, errlen);
}

/* every field of t from obj (an alias after the field it names) */
static int read_fields(const cJSON *obj, const char *path, const FieldTable *t, void *s, FieldsCtx *ctx, char *err,
                       size_t errlen) {
  for (int i = 0; i < t->n; i++) {
    const Field *f = &t->f[i];
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(obj, f->key);
    char p[256];
    join(p, sizeof p, path, f->key);
    if ((f->flags & FIELD_ALIAS) && it && cJSON_GetObjectItemCaseSensitive(obj, f[-1].key))
      return fields_fail(ctx, FERR_BAD, p, err, errlen, "given twice, as %s and %s (one is enough)", f[-1].key, f->key);
    if ((f->flags & FIELD_ALIAS) && !it) continue;
    if (f->variants) continue;   /* read first */
    if (read_field(it, p, f, s, ctx, err, errlen)) return -1;
  }
  return 0;
}

const Field *fields_tag(const FieldTable *t) {
  for (int i = 0; i < t->n; i++)
    if (t->f[i].variants) return &t->f[i];
  return NULL;
}


/* obj into s, over what s holds or (over 0) over its fields' defaults */
static int read_object(const cJSON *obj, const char *path, const FieldTable *t, void *s, int over, FieldsCtx *ctx, char *err,
                       size_t errlen) {
  const FieldTable *v = NULL;
  const Field *tf = fields_tag(t);
  int tag = 0;
  if (tf && cJSON_IsObject(obj)) {   /* the discriminator first: it says which keys belong */
    char p[256];
    join(p, sizeof p, path, tf->key);
    if (read_field(cJSON_GetObjectItemCaseSensitive(obj, tf->key), p, tf, s, ctx, err, errlen)) return -1;
    tag = *(int *)slot_of(s, tf);
    v = tf->variants[tag_index(tf, s)];
  }
  if (check_keys(obj, path, t, v, ctx, err, errlen)) return -1;
  if (!over) fields_defaults(t, s);
  if (v) {
    fields_defaults(v, s);
    *(int *)slot_of(s, tf) = tag;
  }
  if (read_fields(obj, path, t, s, ctx, err, errlen)) return -1;
  if (v && (read_fields(obj, path, v, s, ctx, err, errlen) || (v->check && v->check(obj, path, s, ctx, err, errlen))))
    return -1;
  return t->check ? t->check(obj, path, s, ctx, err, errlen) : 0;
}

int fields_read(const cJSON *obj, const char *path, const FieldTable *t, void *s, FieldsCtx *ctx, char *err,
                size_t errlen) {
  if (!ctx->root) ctx->root = s;
  return read_object(obj, path, t, s, ctx->keep && s == ctx->root, ctx, err, errlen);
}

/* "description" and the like: a string, not kept (the writer leaves it out) */
static int text_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)slot;
  return it && !cJSON_IsString(it) ? fields_fail(ctx, FERR_BAD, path, err, errlen, "expected a string") : 0;
}
const FieldHook fields_text_hook = {text_read, NULL, "{\"type\": \"string\"}"};
