/* The generic reader, writer and JSON Schema emitter of field tables (codec/fields.h). */
#include "codec/fields.h"
#include "codec/codec.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_KEYS 64

static void *slot_of(void *s, const Field *f) { return (char *)s + f->off; }
static const void *cslot_of(const void *s, const Field *f) { return (const char *)s + f->off; }
static int has_range(const Field *f) { return f->lo != 0 || f->hi != 0 || (f->flags & FIELD_GT); }
static int vec_n(const Field *f, const FieldsCtx *ctx) { return f->n == FIELD_DIM ? ctx->dim : f->n; }

void fields_defaults(const FieldTable *t, void *s) {
  for (int i = 0; i < t->n; i++) {
    const Field *f = &t->f[i];
    void *p = slot_of(s, f);
    if (f->type == FT_NUM) *(double *)p = f->def;
    else if (f->type == FT_STR) *(char *)p = '\0';
    else if (f->type == FT_LIST || f->type == FT_MAP) *(int *)((char *)s + f->count_off) = 0;
    else if (f->type == FT_INT && f->n == 8) *(int64_t *)p = (int64_t)f->def;
    else if ((f->type == FT_INT && f->n != 8) || f->type == FT_ENUM) *(int *)p = (int)f->def;
    else if (f->type == FT_VEC)
      for (int k = 0; k < (f->n == FIELD_DIM ? 3 : f->n); k++) ((double *)p)[k] = f->defv ? f->defv[k] : f->def;
    else if (f->type == FT_OBJ) fields_defaults(f->sub, p);
  }
}

/* v within f's range, else "PATH: must be in [lo, hi] UNIT (got v)" ("every number must be" for
 * an item of a vector: the message names the vector's path, as the sanity bounds do) */
static int check_range(const Field *f, const char *path, double v, int item, char *err, size_t errlen) {
  int gt = (f->flags & FIELD_GT) != 0;
  if (!has_range(f) || ((gt ? v > f->lo : v >= f->lo) && v <= f->hi)) return 0;
  const char *sp = f->unit ? " " : "", *u = f->unit ? f->unit : "", *what = item ? "every number must be" : "must be";
  if (isinf(f->hi))
    return codec_errorf(err, errlen, "%s: %s %s %g%s%s (got %s)", path, what, gt ? ">" : ">=", f->lo, sp, u, sim_num(v).s);
  return codec_errorf(err, errlen, "%s: %s in %c%g, %g]%s%s (got %s)", path, what, gt ? '(' : '[', f->lo, f->hi, sp, u,
                      sim_num(v).s);
}

static int read_enum(const cJSON *it, const char *path, const Field *f, int *out, char *err, size_t errlen) {
  char want[256] = "";
  size_t len = 0;
  int n = 0;
  while (f->names[n]) n++;
  for (int k = 0; k < n; k++)
    len += (size_t)snprintf(want + len, len < sizeof want ? sizeof want - len : 0, "%s\"%s\"",
                            k == 0 ? "" : k == n - 1 ? " or " : ", ", f->names[k]);
  if (!cJSON_IsString(it)) return codec_errorf(err, errlen, "%s: expected %s", path, want);
  for (int k = 0; k < n; k++)
    if (strcmp(it->valuestring, f->names[k]) == 0) return *out = k, 0;
  return codec_errorf(err, errlen, "%s: expected %s (got '%.32s')", path, want, it->valuestring);
}

/* a list [item, ...] or a map {KEY: item, ...} of f->sub structs; a map's keys are kept in the items */
static int read_items(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  int map = f->type == FT_MAP, n = cJSON_GetArraySize(it), k = 0;
  if (map ? !cJSON_IsObject(it) : !cJSON_IsArray(it))
    return codec_errorf(err, errlen, "%s: expected %s", path, map ? "an object" : "a list");
  if (n > f->n) return codec_errorf(err, errlen, "%s: at most %d (got %d)", path, f->n, n);
  if (n < (int)f->lo) return codec_errorf(err, errlen, "%s: need at least %d (got %d)", path, (int)f->lo, n);
  for (const cJSON *c = it->child; c; c = c->next, k++) {
    char p[256];
    char *item = (char *)slot_of(s, f) + (size_t)k * f->sub->size;
    if (!map) codec_errorf(p, sizeof p, "%s[%d]", path, k);   /* a path, truncated if ever that long */
    else if (strlen(c->string) >= (size_t)f->key_n)
      return codec_errorf(err, errlen, "%s: a key longer than %d characters", path, f->key_n - 1);
    if (map) {
      codec_errorf(p, sizeof p, "%s[\"%s\"]", path, c->string);
      for (const cJSON *d = it->child; d != c; d = d->next)
        if (strcmp(d->string, c->string) == 0) return codec_errorf(err, errlen, "%s: given twice", p);
      memcpy(item + f->key_off, c->string, strlen(c->string) + 1);
    }
    if (fields_read(c, p, f->sub, item, ctx, err, errlen)) return -1;
    *(int *)((char *)s + f->count_off) = k + 1;   /* the items read so far resolve (names of bodies) */
  }
  return 0;
}

static int read_field(const cJSON *it, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen) {
  void *p = slot_of(s, f);
  if (f->type == FT_HOOK) return f->hook->read(it, path, p, ctx, err, errlen);
  if (!it) return (f->flags & FIELD_REQ) ? codec_errorf(err, errlen, "%s: missing", path) : 0;
  if ((f->flags & FIELD_DIM3) && ctx->dim != 3) return codec_errorf(err, errlen, "%s: only for dim 3", path);
  switch (f->type) {
  case FT_NUM:
    if (codec_read_number(it, path, p, err, errlen)) return -1;
    return check_range(f, path, *(double *)p, 0, err, errlen);
  case FT_INT: {
    long v;
    if (codec_read_long(it, path, (long)f->lo, (long)f->hi, &v, err, errlen)) return -1;
    if (f->n == 8) *(int64_t *)p = v;
    else *(int *)p = (int)v;
    if (strcmp(f->key, "dim") == 0) ctx->dim = (int)v;
    return 0;
  }
  case FT_STR: {
    if (!cJSON_IsString(it)) return codec_errorf(err, errlen, "%s: expected a string", path);
    size_t len = strlen(it->valuestring);
    if (len == 0 || len >= (size_t)f->n) return codec_errorf(err, errlen, "%s: expected 1 to %d characters", path, f->n - 1);
    memcpy(p, it->valuestring, len + 1);
    return 0;
  }
  case FT_ENUM: return read_enum(it, path, f, p, err, errlen);
  case FT_VEC: {
    int n = vec_n(f, ctx);
    if (codec_read_numbers(it, path, p, n, err, errlen)) return -1;
    for (int k = 0; k < n; k++)
      if (check_range(f, path, ((double *)p)[k], 1, err, errlen)) return -1;
    return 0;
  }
  case FT_OBJ: return fields_read(it, path, f->sub, p, ctx, err, errlen);
  case FT_LIST:
  case FT_MAP: return read_items(it, path, f, s, ctx, err, errlen);
  case FT_HOOK: break;
  }
  return 0;
}

int fields_read(const cJSON *obj, const char *path, const FieldTable *t, void *s, FieldsCtx *ctx, char *err,
                size_t errlen) {
  const char *keys[MAX_KEYS + 1];
  for (int i = 0; i < t->n && i < MAX_KEYS; i++) keys[i] = t->f[i].key;
  keys[t->n < MAX_KEYS ? t->n : MAX_KEYS] = NULL;
  if (codec_check_keys(obj, path, keys, err, errlen)) return -1;
  fields_defaults(t, s);
  if (!ctx->root) ctx->root = s;
  for (int i = 0; i < t->n; i++) {
    char p[256];
    if (path[0]) codec_errorf(p, sizeof p, "%s.%s", path, t->f[i].key);
    else snprintf(p, sizeof p, "%s", t->f[i].key);
    if (read_field(cJSON_GetObjectItemCaseSensitive(obj, t->f[i].key), p, &t->f[i], s, ctx, err, errlen)) return -1;
  }
  return t->check ? t->check(obj, path, s, ctx, err, errlen) : 0;
}

/* "description" and the like: a string, not kept (the writer leaves it out) */
static int text_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)slot, (void)ctx;
  return it && !cJSON_IsString(it) ? codec_errorf(err, errlen, "%s: expected a string", path) : 0;
}
const FieldHook fields_text_hook = {text_read, NULL, "{\"type\": \"string\"}"};

/* ---- the writer ------------------------------------------------------------------------ */

static int all_zero(const void *p, size_t n) {
  const unsigned char *b = p;
  for (size_t i = 0; i < n; i++)
    if (b[i]) return 0;
  return 1;
}

/* every number, integer and name of the struct at its table's default (what an absent object reads as) */
static int at_defaults(const FieldTable *t, const void *s) {
  for (int i = 0; i < t->n; i++) {
    const Field *f = &t->f[i];
    const void *p = cslot_of(s, f);
    if (f->type == FT_NUM && !(*(const double *)p == f->def)) return 0;
    if ((f->type == FT_ENUM || (f->type == FT_INT && f->n != 8)) && *(const int *)p != (int)f->def) return 0;
    if (f->type != FT_NUM && f->type != FT_ENUM && f->type != FT_INT) return 0;
  }
  return 1;
}

static cJSON *write_field(const Field *f, const void *s, FieldsCtx *ctx) {
  const void *p = cslot_of(s, f);
  switch (f->type) {
  case FT_NUM: return cJSON_CreateNumber(*(const double *)p);
  case FT_INT: return cJSON_CreateNumber(f->n == 8 ? (double)*(const int64_t *)p : *(const int *)p);
  case FT_STR: return cJSON_CreateString(p);
  case FT_ENUM: return cJSON_CreateString(f->names[*(const int *)p]);
  case FT_VEC: return cJSON_CreateDoubleArray(p, vec_n(f, ctx));
  case FT_OBJ: return fields_write(f->sub, p, ctx);
  case FT_LIST: {
    cJSON *a = cJSON_CreateArray();
    int n = *(const int *)((const char *)s + f->count_off);
    for (int k = 0; a && k < n; k++)
      if (!cJSON_AddItemToArray(a, fields_write(f->sub, (const char *)p + (size_t)k * f->sub->size, ctx))) {
        cJSON_Delete(a);
        return NULL;
      }
    return a;
  }
  case FT_MAP: {
    cJSON *o = cJSON_CreateObject();
    int n = *(const int *)((const char *)s + f->count_off);
    for (int k = 0; o && k < n; k++) {
      const char *item = (const char *)p + (size_t)k * f->sub->size;
      if (!cJSON_AddItemToObject(o, item + f->key_off, fields_write(f->sub, item, ctx))) {
        cJSON_Delete(o);
        return NULL;
      }
    }
    return o;
  }
  case FT_HOOK: return f->hook->write(p, ctx);
  }
  return NULL;
}

static int omitted(const FieldTable *t, const Field *f, const void *s, const FieldsCtx *ctx) {
  const void *p = cslot_of(s, f);
  if ((f->flags & FIELD_DIM3) && ctx->dim != 3) return 1;
  if (f->hook == &fields_text_hook) return 1;
  if (t->omit && t->omit(s, f, ctx)) return 1;
  double v = f->type == FT_NUM                 ? *(const double *)p
             : f->type == FT_INT && f->n == 8 ? (double)*(const int64_t *)p
             : (f->type == FT_INT || f->type == FT_ENUM) ? *(const int *)p
                                                          : NAN;
  if ((f->flags & FIELD_DEF) && !(f->flags & FIELD_KEEP) && v == f->def) return 1;
  if (!(f->flags & FIELD_OMIT0)) return 0;
  if (f->type == FT_STR) return ((const char *)p)[0] == '\0';
  if (f->type == FT_OBJ) return all_zero(p, f->sub->size) || at_defaults(f->sub, p);
  return v == 0;
}

cJSON *fields_write(const FieldTable *t, const void *s, FieldsCtx *ctx) {
  cJSON *o = cJSON_CreateObject();
  if (!ctx->root) ctx->root = (void *)s;
  for (int i = 0; o && i < t->n; i++) {
    if (omitted(t, &t->f[i], s, ctx)) continue;
    cJSON *v = write_field(&t->f[i], s, ctx);
    if (!v || !cJSON_AddItemToObject(o, t->f[i].key, v)) {
      cJSON_Delete(v);
      cJSON_Delete(o);
      return NULL;
    }
  }
  return o;
}

/* ---- the JSON Schema ------------------------------------------------------------------- */

/* x as the shortest decimal that reads back exactly (cJSON's own printer may drop the last
 * digit of a large integer such as 2^53 - 1) */
static void add_num(cJSON *o, const char *key, double x) {
  char buf[40];
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(buf, sizeof buf, "%.*g", digits, x);
    if (strtod(buf, NULL) == x) break;
  }
  cJSON_AddRawToObject(o, key, buf);
}

static void add_range(cJSON *o, const Field *f, int integer) {
  if (!has_range(f)) return;
  if (isfinite(f->lo)) add_num(o, (f->flags & FIELD_GT) && !integer ? "exclusiveMinimum" : "minimum", f->lo);
  if (isfinite(f->hi)) add_num(o, "maximum", f->hi);
}

static cJSON *number_schema(const Field *f, const char *type) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "type", type);
  add_range(o, f, type[0] == 'i');
  return o;
}

static cJSON *field_schema(const Field *f) {
  cJSON *o = NULL;
  switch (f->type) {
  case FT_NUM:
  case FT_INT:
    o = number_schema(f, f->type == FT_NUM ? "number" : "integer");
    if (f->flags & FIELD_DEF) add_num(o, "default", f->def);
    break;
  case FT_STR:
    o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", "string");
    cJSON_AddNumberToObject(o, "minLength", 1);
    cJSON_AddNumberToObject(o, "maxLength", f->n - 1);
    break;
  case FT_ENUM: {
    int n = 0;
    while (f->names[n]) n++;
    o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "enum", cJSON_CreateStringArray(f->names, n));
    if (f->flags & FIELD_DEF) cJSON_AddStringToObject(o, "default", f->names[(int)f->def]);
    break;
  }
  case FT_VEC:
    o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", "array");
    cJSON_AddNumberToObject(o, "minItems", f->n == FIELD_DIM ? 2 : f->n);
    cJSON_AddNumberToObject(o, "maxItems", f->n == FIELD_DIM ? 3 : f->n);
    cJSON_AddItemToObject(o, "items", number_schema(f, "number"));
    break;
  case FT_OBJ: o = fields_schema(f->sub); break;
  case FT_LIST:
    o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", "array");
    if (f->lo > 0) cJSON_AddNumberToObject(o, "minItems", f->lo);
    cJSON_AddNumberToObject(o, "maxItems", f->n);
    cJSON_AddItemToObject(o, "items", fields_schema(f->sub));
    break;
  case FT_MAP:
    o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "type", "object");
    if (f->lo > 0) cJSON_AddNumberToObject(o, "minProperties", f->lo);
    cJSON_AddNumberToObject(o, "maxProperties", f->n);
    if (f->key_schema) cJSON_AddItemToObject(o, "propertyNames", cJSON_Parse(f->key_schema));
    cJSON_AddItemToObject(o, "additionalProperties", fields_schema(f->sub));
    break;
  case FT_HOOK: o = cJSON_Parse(f->hook->schema); break;
  }
  if (o && f->doc) {
    cJSON_DeleteItemFromObjectCaseSensitive(o, "description");
    cJSON_AddStringToObject(o, "description", f->doc);
  }
  return o;
}

cJSON *fields_schema(const FieldTable *t) {
  cJSON *o = cJSON_CreateObject(), *req = cJSON_CreateArray(), *props = cJSON_CreateObject();
  if (t->doc) cJSON_AddStringToObject(o, "description", t->doc);
  cJSON_AddStringToObject(o, "type", "object");
  cJSON_AddFalseToObject(o, "additionalProperties");
  for (int i = 0; i < t->n; i++) {
    if (t->f[i].flags & FIELD_REQ) cJSON_AddItemToArray(req, cJSON_CreateString(t->f[i].key));
    cJSON_AddItemToObject(props, t->f[i].key, field_schema(&t->f[i]));
  }
  if (cJSON_GetArraySize(req) > 0) cJSON_AddItemToObject(o, "required", req);
  else cJSON_Delete(req);
  cJSON_AddItemToObject(o, "properties", props);
  cJSON *extra = t->schema_extra ? cJSON_Parse(t->schema_extra) : NULL;
  for (cJSON *c = extra ? extra->child : NULL; c; c = extra->child)
    cJSON_AddItemToObject(o, c->string, cJSON_DetachItemViaPointer(extra, c));
  cJSON_Delete(extra);
  return o;
}

cJSON *fields_document_schema(const FieldTable *t, const char *id, const char *title) {
  cJSON *o = cJSON_CreateObject(), *body = fields_schema(t);
  cJSON_AddStringToObject(o, "$schema", "http://json-schema.org/draft-07/schema#");
  cJSON_AddStringToObject(o, "$id", id);
  cJSON_AddStringToObject(o, "title", title);
  for (cJSON *c = body ? body->child : NULL; c; c = body->child)
    cJSON_AddItemToObject(o, c->string, cJSON_DetachItemViaPointer(body, c));
  cJSON_Delete(body);
  return o;
}

static int by_key(const void *a, const void *b) {
  return strcmp((*(cJSON *const *)a)->string, (*(cJSON *const *)b)->string);
}

/* sort every object's members by key, in place */
static void sort_keys(cJSON *o) {
  int n = 0, k = 0;
  for (cJSON *c = o->child; c; c = c->next) {
    sort_keys(c);
    n++;
  }
  if (!cJSON_IsObject(o) || n < 2) return;
  cJSON **v = malloc(sizeof *v * (size_t)n);
  if (!v) return;
  for (cJSON *c = o->child; c; c = c->next) v[k++] = c;
  qsort(v, (size_t)n, sizeof *v, by_key);
  for (k = 0; k < n; k++) {
    v[k]->prev = k ? v[k - 1] : v[n - 1];   /* cJSON: the head's prev is the tail */
    v[k]->next = k + 1 < n ? v[k + 1] : NULL;
  }
  o->child = v[0];
  free(v);
}

char *fields_canonical(const cJSON *obj) {
  char *text = cJSON_PrintUnformatted(obj);   /* printed and read again: raw numbers become numbers */
  cJSON *d = text ? cJSON_Parse(text) : NULL;
  free(text);
  if (!d) return NULL;
  sort_keys(d);
  char *s = cJSON_PrintUnformatted(d);
  cJSON_Delete(d);
  return s;
}
