/* The generic writer of field tables (codec/fields.h): a struct to cJSON, exact doubles, the
 * fields at their defaults left out as the table says. */
#include "codec/fields.h"
#include "codec/fields_internal.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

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
    if (f->type != FT_NUM && f->type != FT_ENUM && f->type != FT_INT) return 0;
    if (!(scalar_of(f, s) == f->def)) return 0;
  }
  return 1;
}

/* the number that, times scale, is x exactly (the degrees of an angle read as radians) */
static double unscale(double x, double scale) {
  double d = x / scale, up = d, down = d;
  for (int k = 0; k < 16 && d * scale != x; k++) {
    up = nextafter(up, INFINITY);
    down = nextafter(down, -INFINITY);
    if (up * scale == x) return up;
    if (down * scale == x) return down;
  }
  return d;   /* not reached for numbers that came through the reader */
}

double fields_descale(double x, double scale) {
  double d = x * (1.0 / scale);
  /* a few ulps of slack: the defaults may have been converted in another order */
  for (int prec = 1; prec <= 15; prec++) {
    char buf[40];
    snprintf(buf, sizeof buf, "%.*g", prec, d);
    double v = strtod(buf, NULL);
    if (fabs(v * scale - x) <= 4 * DBL_EPSILON * fabs(x)) return v;
  }
  return d;
}

/* a vector's n numbers, each item of a scale given back as fields_descale's */
static cJSON *write_vec(const Field *f, const double *p, int n) {
  double v[64];
  if (!f->scales) return cJSON_CreateDoubleArray(p, n);
  for (int k = 0; k < n && k < 64; k++) v[k] = f->scales[k] ? fields_descale(p[k], f->scales[k]) : p[k];
  return cJSON_CreateDoubleArray(v, n < 64 ? n : 64);
}

static cJSON *write_field(const Field *f, const void *s, FieldsCtx *ctx);
/* an item of a list or a map: an object, or the value of an item table's one field */
static cJSON *write_item(const FieldTable *t, const void *item, FieldsCtx *ctx) {
  return t->n == 1 && !t->f[0].key ? write_field(t->f, item, ctx) : fields_write(t, item, ctx);
}

static cJSON *write_field(const Field *f, const void *s, FieldsCtx *ctx) {
  const void *p = cslot_of(s, f);
  switch (f->type) {
  case FT_NUM: return cJSON_CreateNumber(f->scale ? unscale(*(const double *)p, f->scale) : *(const double *)p);
  case FT_BOOL: return cJSON_CreateBool(*(const int *)p);
  case FT_ONEOF: return write_field(&f->alts[f->pick ? ccount_of(s, f) : ctx->dim == 3], s, ctx);
  case FT_INT: return cJSON_CreateNumber(scalar_of(f, s));
  case FT_STR: return cJSON_CreateString(p);
  case FT_ENUM: return cJSON_CreateString(f->names[tag_index(f, s)]);
  case FT_FLAGS: {
    cJSON *a = cJSON_CreateArray();
    for (int k = 0; a && f->names[k]; k++)
      if ((*(const unsigned *)p & (1u << k)) && !cJSON_AddItemToArray(a, cJSON_CreateString(f->names[k]))) {
        cJSON_Delete(a);
        return NULL;
      }
    return a;
  }
  case FT_VEC: return write_vec(f, p, f->n2 ? ccount_of(s, f) : vec_n(f, ctx));
  case FT_OBJ: return fields_write(f->sub, p, ctx);
  case FT_LIST:
  case FT_MAP:
  case FT_BODIES: {   /* a map's items under their keys, every body's under its name */
    int list = f->type == FT_LIST, n = f->type == FT_BODIES ? n_bodies(ctx) : ccount_of(s, f);
    cJSON *o = list ? cJSON_CreateArray() : cJSON_CreateObject();
    for (int k = 0; o && k < n; k++) {
      const char *item = (const char *)p + (size_t)k * f->sub->size;
      const char *key = f->type == FT_BODIES ? body_name(ctx, k) : item + f->key_off;
      cJSON *v = write_item(f->sub, item, ctx);
      if (!(list ? cJSON_AddItemToArray(o, v) : cJSON_AddItemToObject(o, key, v))) {
        cJSON_Delete(v);   /* not added: still the caller's */
        cJSON_Delete(o);
        return NULL;
      }
    }
    return o;
  }
  case FT_BODY:
    for (int k = 0; f->names && f->names[k]; k++)
      if ((f->values ? f->values[k] : k) == *(const int *)p) return cJSON_CreateString(f->names[k]);
    return cJSON_CreateString(body_name(ctx, *(const int *)p));
  case FT_HOOK: return ctx->hook_field = f, f->hook->write(p, ctx);
  }
  return NULL;
}

cJSON *fields_write_value(const Field *f, const void *s, const FieldsCtx *ctx) {
  FieldsCtx c = *ctx;   /* a hook's context is const; the writer's may take a root */
  return write_field(f, s, &c);
}

static int omitted(const FieldTable *t, const Field *f, const void *s, const FieldsCtx *ctx) {
  const void *p = cslot_of(s, f);
  if ((f->flags & FIELD_DIM3) && ctx->dim != 3) return 1;
  if ((f->type == FT_HOOK && !f->hook->write) || (f->flags & FIELD_ALIAS)) return 1;
  if (t->omit && t->omit(s, f, ctx)) return 1;
  double v = scalar_of(f, s);
  if ((f->flags & FIELD_DEF) && !(f->flags & FIELD_KEEP) && v == f->def) return 1;
  if (!(f->flags & FIELD_OMIT0)) return 0;
  if (f->type == FT_STR) return ((const char *)p)[0] == '\0';
  if (f->type == FT_OBJ) return all_zero(p, f->sub->size) || at_defaults(f->sub, p);
  return v == 0;
}

/* t's fields of s into o; 0 ok, -1 out of memory */
static int write_fields(cJSON *o, const FieldTable *t, const void *s, FieldsCtx *ctx) {
  for (int i = 0; i < t->n; i++) {
    if (omitted(t, &t->f[i], s, ctx)) continue;
    cJSON *v = write_field(&t->f[i], s, ctx);
    if (!v || !cJSON_AddItemToObject(o, t->f[i].key, v)) {
      cJSON_Delete(v);
      return -1;
    }
  }
  return 0;
}

cJSON *fields_write(const FieldTable *t, const void *s, FieldsCtx *ctx) {
  cJSON *o = cJSON_CreateObject();
  const Field *tf = fields_tag(t);
  const FieldTable *v = tf ? tf->variants[tag_index(tf, s)] : NULL;
  if (!ctx->root) ctx->root = (void *)s;
  if (o && (write_fields(o, t, s, ctx) || (v && write_fields(o, v, s, ctx)))) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}
