/* The JSON Schema emitter of field tables (codec/fields.h): a table's object schema, a oneOf by
 * a discriminator, and the canonical form that compares schemas byte by byte. */
#include "codec/fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int has_range(const Field *f) { return f->lo != 0 || f->hi != 0 || (f->flags & FIELD_GT); }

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

/* {"type": type} */
static cJSON *typed(const char *type) {
  cJSON *o = cJSON_CreateObject();
  cJSON_AddStringToObject(o, "type", type);
  return o;
}

static cJSON *number_schema(const Field *f, const char *type) {
  cJSON *o = typed(type);
  add_range(o, f, type[0] == 'i');
  return o;
}

static cJSON *field_schema(const Field *f);
/* the schema of an item of a list or a map: an object's, or an item table's one field's */
static cJSON *item_schema(const FieldTable *t) { return t->n == 1 && !t->f[0].key ? field_schema(t->f) : fields_schema(t); }

static cJSON *field_schema(const Field *f) {
  cJSON *o = NULL;
  switch (f->type) {
  case FT_NUM:
  case FT_INT:
    o = number_schema(f, f->type == FT_NUM ? "number" : "integer");
    if (f->flags & FIELD_DEF) add_num(o, "default", f->def);
    break;
  case FT_STR:
    o = typed("string");
    cJSON_AddNumberToObject(o, "minLength", 1);
    cJSON_AddNumberToObject(o, "maxLength", f->n - 1);
    if (f->chars) {
      char pat[160];
      snprintf(pat, sizeof pat, "^[%s]*$", f->chars);
      cJSON_AddStringToObject(o, "pattern", pat);
    }
    if (f->flags & FIELD_PRINT) cJSON_AddStringToObject(o, "pattern", "^[^\\u0000-\\u001f\\u007f]*$");
    break;
  case FT_ENUM: {
    o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "enum", cJSON_CreateStringArray(f->names, fields_n_names(f->names)));
    if (f->flags & FIELD_DEF) cJSON_AddStringToObject(o, "default", f->names[(int)f->def]);
    break;
  }
  case FT_VEC:
    o = typed("array");
    cJSON_AddNumberToObject(o, "minItems", f->n == FIELD_DIM ? 2 : f->n);
    cJSON_AddNumberToObject(o, "maxItems", f->n == FIELD_DIM ? 3 : f->n2 ? f->n2 : f->n);
    if (f->n2 > f->n + 1 && !(f->flags & FIELD_UPTO)) {   /* n or n2, none between */
      cJSON *any = cJSON_AddArrayToObject(o, "anyOf");
      for (int k = 0; k < 2; k++) {
        cJSON *c = cJSON_CreateObject();
        cJSON_AddNumberToObject(c, "minItems", k ? f->n2 : f->n);
        cJSON_AddNumberToObject(c, "maxItems", k ? f->n2 : f->n);
        cJSON_AddItemToArray(any, c);
      }
    }
    cJSON *items = f->items ? cJSON_AddArrayToObject(o, "items") : NULL;
    if (!f->items) cJSON_AddItemToObject(o, "items", number_schema(f, "number"));
    for (int k = 0; items && k < f->n; k++) {   /* a tuple: each item its own range (never [0, 0]) */
      const FieldItem *t = &f->items[k];
      cJSON_AddItemToArray(items, number_schema(&(Field){.lo = t->lo, .hi = t->hi}, t->integer ? "integer" : "number"));
    }
    break;
  case FT_BOOL: o = typed("boolean"); break;
  case FT_ONEOF: {
    cJSON *one = cJSON_AddArrayToObject(o = cJSON_CreateObject(), "oneOf");
    for (int k = 0; k < f->n_alts; k++) cJSON_AddItemToArray(one, field_schema(&f->alts[k]));
    break;
  }
  case FT_FLAGS:
    o = typed("array");
    if (f->lo > 0) cJSON_AddNumberToObject(o, "minItems", f->lo);
    if (f->lo > 0) cJSON_AddNumberToObject(o, "maxItems", fields_n_names(f->names));
    cJSON_AddTrueToObject(o, "uniqueItems");
    cJSON_AddItemToObject(cJSON_AddObjectToObject(o, "items"), "enum", cJSON_CreateStringArray(f->names, fields_n_names(f->names)));
    break;
  case FT_OBJ: o = fields_schema(f->sub); break;
  case FT_BODIES:   /* its keys are the robot's body names, known only when read; each value is an item */
    o = typed("object");
    if (f->n > 0) cJSON_AddNumberToObject(o, "maxProperties", f->n);
    cJSON_AddItemToObject(o, "additionalProperties", item_schema(f->sub));
    break;
  case FT_BODY: o = typed("string"); break;
  case FT_HOOK:   /* with sub and n: a list of at most n of sub's objects, as FT_LIST */
    if (!f->sub || !f->n) {
      o = f->sub ? item_schema(f->sub) : cJSON_Parse(f->hook->schema);
      break;
    }
    /* fall through */
  case FT_LIST:
  case FT_MAP: {   /* items, or an object's values */
    int map = f->type == FT_MAP;
    o = typed(map ? "object" : "array");
    if (f->lo > 0) cJSON_AddNumberToObject(o, map ? "minProperties" : "minItems", f->lo);
    cJSON_AddNumberToObject(o, map ? "maxProperties" : "maxItems", f->n);
    if (map && f->key_schema) cJSON_AddItemToObject(o, "propertyNames", cJSON_Parse(f->key_schema));
    if (map && f->names) cJSON_AddItemToObject(o, "required", cJSON_CreateStringArray(f->names, fields_n_names(f->names)));
    cJSON_AddItemToObject(o, map ? "additionalProperties" : "items", item_schema(f->sub));
    break;
  }
  }
  if (o && (f->flags & FIELD_NULL)) {   /* {"oneOf": [{"type": "null"}, the value's]} */
    cJSON *w = cJSON_CreateObject(), *one = cJSON_AddArrayToObject(w, "oneOf");
    cJSON_AddItemToArray(one, typed("null"));
    cJSON_AddItemToArray(one, o);
    o = w;
  }
  if (o && f->doc) {
    cJSON_DeleteItemFromObjectCaseSensitive(o, "description");
    cJSON_AddStringToObject(o, "description", f->doc);
  }
  return o;
}

/* t's fields (and v's) as an object schema; with v, the tag takes only the names of v */
static cJSON *object_schema(const FieldTable *t, const FieldTable *v) {
  cJSON *o = cJSON_CreateObject(), *req = cJSON_CreateArray(), *props = cJSON_CreateObject();
  if (t->doc && !v) cJSON_AddStringToObject(o, "description", t->doc);
  if (v && v->doc) cJSON_AddStringToObject(o, "description", v->doc);
  cJSON_AddStringToObject(o, "type", "object");
  cJSON_AddFalseToObject(o, "additionalProperties");
  for (const FieldTable *u = t; u; u = u == t ? v : NULL)
    for (int i = 0; i < u->n; i++) {
      const Field *f = &u->f[i];
      if ((f->flags & FIELD_REQ) || f->variants)
        cJSON_AddItemToArray(req, cJSON_CreateString(f->key));
      cJSON *fs = field_schema(f);
      if (v && f->variants) {   /* the names that pick v */
        cJSON *e = cJSON_CreateArray();
        for (int k = 0; f->names[k]; k++)
          if (f->variants[k] == v) cJSON_AddItemToArray(e, cJSON_CreateString(f->names[k]));
        cJSON_ReplaceItemInObjectCaseSensitive(fs, "enum", e);
        cJSON_DeleteItemFromObjectCaseSensitive(fs, "default");
      }
      cJSON_AddItemToObject(props, f->key, fs);
    }
  if (cJSON_GetArraySize(req) > 0) cJSON_AddItemToObject(o, "required", req);
  else cJSON_Delete(req);
  cJSON_AddItemToObject(o, "properties", props);
  const char *extra_text = v ? v->schema_extra : t->schema_extra;
  cJSON *extra = extra_text ? cJSON_Parse(extra_text) : NULL;
  for (cJSON *c = extra ? extra->child : NULL; c; c = extra->child)
    cJSON_AddItemToObject(o, c->string, cJSON_DetachItemViaPointer(extra, c));
  cJSON_Delete(extra);
  return o;
}

cJSON *fields_schema(const FieldTable *t) {
  const Field *tf = fields_tag(t);
  if (!tf) return object_schema(t, NULL);
  /* oneOf by the tag: one object schema per distinct variant */
  cJSON *o = cJSON_CreateObject(), *one = cJSON_CreateArray();
  if (t->doc) cJSON_AddStringToObject(o, "description", t->doc);
  for (int k = 0; tf->names[k]; k++) {
    int first = 1;
    for (int j = 0; j < k; j++) first &= tf->variants[j] != tf->variants[k];
    if (first) cJSON_AddItemToArray(one, object_schema(t, tf->variants[k]));
  }
  cJSON_AddItemToObject(o, "oneOf", one);
  return o;
}

cJSON *fields_document_schema(const FieldTable *t, const char *id, const char *title) {
  cJSON *o = cJSON_CreateObject(), *body = item_schema(t);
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
