/* A small JSON Schema (draft-07) validator for the unit tests, of the keywords the codec's
 * schemas use (an unknown keyword fails, so none is skipped silently), with a record of what a
 * valid document used: every property schema it matched and every branch of a oneOf or anyOf
 * that matched (schema_uncovered lists what no document used). Branches that fail, and what an
 * "if" or a "not" looks at, are not recorded. */
#ifndef MMSIM_TEST_SCHEMA_CHECK_H
#define MMSIM_TEST_SCHEMA_CHECK_H

#include <math.h>
#include <regex.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>

#define SCHEMA_SEEN_MAX 65536
typedef struct SchemaCheck {
  const cJSON *seen[SCHEMA_SEEN_MAX];   /* property schemas and branches matched (with repeats) */
  int n_seen;
  char why[512];                        /* the first refusal's path and reason */
} SchemaCheck;

/* printf into dst, cut short when full */
static void sc_print(char *dst, size_t cap, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(dst, cap, fmt, ap);
  va_end(ap);
}

static int sc_fail(SchemaCheck *c, const char *path, const char *what) {
  if (!c->why[0]) sc_print(c->why, sizeof c->why, "%s: %s", path[0] ? path : "root", what);
  return 0;
}

static void sc_see(SchemaCheck *c, const cJSON *s) {
  if (c->n_seen < SCHEMA_SEEN_MAX) c->seen[c->n_seen++] = s;
}

static int sc_type_is(const cJSON *v, const char *t) {
  if (!strcmp(t, "object")) return cJSON_IsObject(v);
  if (!strcmp(t, "array")) return cJSON_IsArray(v);
  if (!strcmp(t, "string")) return cJSON_IsString(v);
  if (!strcmp(t, "boolean")) return cJSON_IsBool(v);
  if (!strcmp(t, "null")) return cJSON_IsNull(v);
  if (!strcmp(t, "number")) return cJSON_IsNumber(v);
  if (!strcmp(t, "integer")) return cJSON_IsNumber(v) && v->valuedouble == floor(v->valuedouble);
  return 0;
}

/* the number of UTF-8 characters of s */
static int sc_chars(const char *s) {
  int n = 0;
  for (; *s; s++) n += ((unsigned char)*s & 0xC0) != 0x80;
  return n;
}

static int sc_valid(SchemaCheck *c, const cJSON *v, const cJSON *s, const char *path);

/* v against each branch of a oneOf (exactly one), anyOf (at least one) or allOf (all) */
static int sc_branches(SchemaCheck *c, const cJSON *v, const cJSON *list, const char *path, const char *how) {
  int ok = 0, n = 0, mark = c->n_seen, all = !strcmp(how, "allOf"), one = !strcmp(how, "oneOf");
  char whys[512] = "";
  for (const cJSON *b = list->child; b; b = b->next, n++) {
    int at = c->n_seen;
    c->why[0] = '\0';
    if (sc_valid(c, v, b, path)) {
      ok++;
      sc_see(c, b);
    } else {
      c->n_seen = at;
      size_t len = strlen(whys);
      sc_print(whys + len, sizeof whys - len, "%s[%d] %s", len ? "; " : "", n, c->why);
    }
  }
  c->why[0] = '\0';
  if (one ? ok == 1 : all ? ok == n : ok >= 1) return 1;
  c->n_seen = mark;
  char t[640];
  sc_print(t, sizeof t, "%s: %d of %d branches match (%s)", how, ok, n, whys);
  return sc_fail(c, path, t);
}

static int sc_valid(SchemaCheck *c, const cJSON *v, const cJSON *s, const char *path) {
  char p[512], t[160];
  if (cJSON_IsBool(s)) return cJSON_IsTrue(s) ? 1 : sc_fail(c, path, "false schema");
  for (const cJSON *k = s->child; k; k = k->next) {
    const char *kw = k->string;
    if (!strcmp(kw, "$schema") || !strcmp(kw, "$id") || !strcmp(kw, "title") || !strcmp(kw, "description") ||
        !strcmp(kw, "default") || !strcmp(kw, "then") || !strcmp(kw, "else") || !strcmp(kw, "additionalProperties"))
      continue;   /* then, else with if; additionalProperties with properties */
    if (!strcmp(kw, "type")) {
      int ok = 0;
      if (cJSON_IsString(k)) ok = sc_type_is(v, k->valuestring);
      for (const cJSON *e = cJSON_IsArray(k) ? k->child : NULL; e; e = e->next) ok |= sc_type_is(v, e->valuestring);
      if (!ok) return snprintf(t, sizeof t, "not of type %s", cJSON_IsString(k) ? k->valuestring : "[...]"), sc_fail(c, path, t);
    } else if (!strcmp(kw, "const") || !strcmp(kw, "enum")) {
      int ok = 0;
      if (kw[0] == 'c') ok = cJSON_Compare(v, k, 1);
      for (const cJSON *e = kw[0] == 'e' ? k->child : NULL; e && !ok; e = e->next) ok = cJSON_Compare(v, e, 1);
      if (!ok) return sc_fail(c, path, kw[0] == 'c' ? "not the const" : "not in the enum");
    } else if (!strcmp(kw, "minimum") || !strcmp(kw, "maximum") || !strcmp(kw, "exclusiveMinimum")) {
      if (!cJSON_IsNumber(v)) continue;
      double x = v->valuedouble, b = k->valuedouble;
      if (kw[1] == 'i' ? x < b : kw[1] == 'a' ? x > b : x <= b) return sc_fail(c, path, kw);
    } else if (!strcmp(kw, "minLength") || !strcmp(kw, "maxLength")) {
      if (!cJSON_IsString(v)) continue;
      int n = sc_chars(v->valuestring);
      if (kw[1] == 'i' ? n < k->valueint : n > k->valueint) return sc_fail(c, path, kw);
    } else if (!strcmp(kw, "pattern")) {
      regex_t re;
      char pat[512];
      if (!cJSON_IsString(v)) continue;
      /* the control characters of FIELD_PRINT, in ECMA escapes that POSIX does not know: [:cntrl:] (0-31, 127) */
      static const char esc[] = "\\u0000-\\u001f\\u007f";
      const char *ctl = strstr(k->valuestring, esc);
      if (ctl) sc_print(pat, sizeof pat, "%.*s[:cntrl:]%s", (int)(ctl - k->valuestring), k->valuestring, ctl + strlen(esc));
      else sc_print(pat, sizeof pat, "%s", k->valuestring);
      if (regcomp(&re, pat, REG_EXTENDED | REG_NOSUB)) return sc_fail(c, path, "a pattern regcomp does not take");
      int no = regexec(&re, v->valuestring, 0, NULL, 0);
      regfree(&re);
      if (no) return sc_fail(c, path, "does not match the pattern");
    } else if (!strcmp(kw, "minItems") || !strcmp(kw, "maxItems") || !strcmp(kw, "minProperties") ||
               !strcmp(kw, "maxProperties")) {
      if (kw[3] == 'I' ? !cJSON_IsArray(v) : !cJSON_IsObject(v)) continue;
      int n = cJSON_GetArraySize(v);
      if (kw[1] == 'i' ? n < k->valueint : n > k->valueint) return sc_fail(c, path, kw);
    } else if (!strcmp(kw, "uniqueItems")) {
      for (const cJSON *a = cJSON_IsArray(v) && cJSON_IsTrue(k) ? v->child : NULL; a; a = a->next)
        for (const cJSON *b = a->next; b; b = b->next)
          if (cJSON_Compare(a, b, 1)) return sc_fail(c, path, "items not unique");
    } else if (!strcmp(kw, "items")) {
      if (!cJSON_IsArray(v)) continue;
      int i = 0;
      for (const cJSON *e = v->child; e; e = e->next, i++) {
        const cJSON *is = cJSON_IsArray(k) ? cJSON_GetArrayItem(k, i) : k;
        snprintf(p, sizeof p, "%s[%d]", path, i);
        if (is && !sc_valid(c, e, is, p)) return 0;
      }
    } else if (!strcmp(kw, "properties")) {
      if (!cJSON_IsObject(v)) continue;
      const cJSON *extra = cJSON_GetObjectItemCaseSensitive(s, "additionalProperties");
      for (const cJSON *e = v->child; e; e = e->next) {
        const cJSON *ps = cJSON_GetObjectItemCaseSensitive(k, e->string);
        snprintf(p, sizeof p, "%s%s%s", path, path[0] ? "." : "", e->string);
        if (!ps && cJSON_IsFalse(extra)) return sc_fail(c, p, "not a declared property");
        if ((ps || extra) && !sc_valid(c, e, ps ? ps : extra, p)) return 0;
        if (ps) sc_see(c, ps);
      }
    } else if (!strcmp(kw, "required")) {
      for (const cJSON *e = cJSON_IsObject(v) ? k->child : NULL; e; e = e->next)
        if (!cJSON_GetObjectItemCaseSensitive(v, e->valuestring))
          return snprintf(t, sizeof t, "missing the required %s", e->valuestring), sc_fail(c, path, t);
    } else if (!strcmp(kw, "propertyNames")) {
      for (const cJSON *e = cJSON_IsObject(v) ? v->child : NULL; e; e = e->next) {
        cJSON *name = cJSON_CreateString(e->string);
        int mark = c->n_seen, ok = sc_valid(c, name, k, path);
        c->n_seen = mark;
        cJSON_Delete(name);
        if (!ok) return 0;
      }
    } else if (!strcmp(kw, "oneOf") || !strcmp(kw, "anyOf") || !strcmp(kw, "allOf")) {
      if (!sc_branches(c, v, k, path, kw)) return 0;
    } else if (!strcmp(kw, "not") || !strcmp(kw, "if")) {
      int mark = c->n_seen;
      char why[512];
      snprintf(why, sizeof why, "%s", c->why);
      int ok = sc_valid(c, v, k, path);
      c->n_seen = mark;
      snprintf(c->why, sizeof c->why, "%s", why);
      if (kw[0] == 'n' && ok) return sc_fail(c, path, "matches the not");
      const cJSON *next = kw[0] == 'i' ? cJSON_GetObjectItemCaseSensitive(s, ok ? "then" : "else") : NULL;
      if (next && !sc_valid(c, v, next, path)) return 0;
    } else return snprintf(t, sizeof t, "the validator does not know the keyword %s", kw), sc_fail(c, path, t);
  }
  if (!cJSON_GetObjectItemCaseSensitive(s, "properties") && cJSON_IsObject(v)) {   /* additionalProperties alone */
    const cJSON *extra = cJSON_GetObjectItemCaseSensitive(s, "additionalProperties");
    for (const cJSON *e = extra ? v->child : NULL; e; e = e->next) {
      snprintf(p, sizeof p, "%s%s%s", path, path[0] ? "." : "", e->string);
      if (cJSON_IsFalse(extra)) return sc_fail(c, p, "not a declared property");
      if (!sc_valid(c, e, extra, p)) return 0;
    }
  }
  return 1;
}

/* v valid against schema; else 0 with c->why. What a valid v used is recorded. */
static int schema_valid(SchemaCheck *c, const cJSON *v, const cJSON *schema) {
  int mark = c->n_seen;
  c->why[0] = '\0';
  if (sc_valid(c, v, schema, "")) return 1;
  c->n_seen = mark;
  return 0;
}

static int sc_was_seen(const SchemaCheck *c, const cJSON *s) {
  for (int i = 0; i < c->n_seen; i++)
    if (c->seen[i] == s) return 1;
  return 0;
}

/* the first property or branch of schema (outside if and not) that no valid document used, its
 * path into out; 0 if every one was used */
static inline int schema_uncovered(const SchemaCheck *c, const cJSON *s, const char *path, char *out, size_t cap) {
  char p[512];
  if (!cJSON_IsObject(s)) return 0;
  for (const cJSON *k = s->child; k; k = k->next) {
    if (!strcmp(k->string, "if") || !strcmp(k->string, "not") || !strcmp(k->string, "propertyNames")) continue;
    int branches = !strcmp(k->string, "oneOf") || !strcmp(k->string, "anyOf"), i = 0;
    if (!strcmp(k->string, "properties") || branches)
      for (const cJSON *e = k->child; e; e = e->next, i++) {
        if (branches) snprintf(p, sizeof p, "%s/%s[%d]", path, k->string, i);
        else snprintf(p, sizeof p, "%s/%s", path, e->string);
        if (!sc_was_seen(c, e)) return snprintf(out, cap, "%s", p), 1;
        if (schema_uncovered(c, e, p, out, cap)) return 1;
      }
    else if (cJSON_IsObject(k)) {
      snprintf(p, sizeof p, "%s/%s", path, k->string);
      if (schema_uncovered(c, k, p, out, cap)) return 1;
    }
  }
  return 0;
}

#endif
