/* Paths into a JSON document ("gains.macro.kp[2]", "disturbances[0].seed"): parse and write a
 * value, the mechanism by which a sweep reaches any scenario field (codec/sweep.h). */
#include "codec/sweep.h"
#include "codec/codec.h"
#include "codec/fields.h"

#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_STEPS 32

/* one step: a key (index < 0) or an array index */
typedef struct Step {
  char key[SWEEP_MAX_PATH];
  long index;
  long end;         /* a slice [index:end] (elements index .. end - 1), else -1 */
} Step;

/* the steps of path; -1 with err when malformed */
static int parse(const char *path, Step *steps, int *n, char *err, size_t errlen) {
  const char *p = path;
  *n = 0;
  if (!*p) return codec_errorf(err, errlen, "empty path");
  while (*p) {
    size_t k = 0;
    if (*n > 0 && *p == '.') p++;
    else if (*n > 0 && *p != '[') return codec_errorf(err, errlen, "'%s': expected '.' or '[' at '%s'", path, p);
    if (*p != '[') {
      if (*n >= MAX_STEPS) return codec_errorf(err, errlen, "'%s': more than %d steps", path, MAX_STEPS);
      while (isalnum((unsigned char)p[k]) || p[k] == '_') k++;
      if (k == 0 || k >= SWEEP_MAX_PATH) return codec_errorf(err, errlen, "'%s': expected a key at '%s'", path, p);
      memcpy(steps[*n].key, p, k);
      steps[*n].key[k] = '\0';
      steps[*n].end = -1;
      steps[(*n)++].index = -1;
      p += k;
    }
    while (*p == '[') {
      char *end;
      if (!isdigit((unsigned char)p[1])) return codec_errorf(err, errlen, "'%s': expected an index at '%s'", path, p);
      long i = strtol(p + 1, &end, 10), j = -1;
      if (*end == ':') {
        const char *b = end + 1;
        if (!isdigit((unsigned char)*b)) return codec_errorf(err, errlen, "'%s': expected a slice [a:b] at '%s'", path, p);
        j = strtol(b, &end, 10);
        if (j <= i || j > 1000000) return codec_errorf(err, errlen, "'%s': a slice [a:b] needs a < b at '%s'", path, p);
      }
      if (*end != ']' || i > 1000000) return codec_errorf(err, errlen, "'%s': expected an index ']' at '%s'", path, p);
      if (*n >= MAX_STEPS) return codec_errorf(err, errlen, "'%s': more than %d steps", path, MAX_STEPS);
      steps[*n].key[0] = '\0';
      steps[*n].end = j;
      steps[(*n)++].index = i;
      p = end + 1;
      if (j >= 0 && *p) return codec_errorf(err, errlen, "'%s': a slice [a:b] must end the path", path);
    }
  }
  return 0;
}

int codec_path_check(const char *path, char *err, size_t errlen) {
  Step steps[MAX_STEPS];
  int n;
  return parse(path, steps, &n, err, errlen);
}

static cJSON *child(const cJSON *node, const Step *s) {
  if (!node) return NULL;
  if (s->index >= 0) return cJSON_IsArray(node) ? cJSON_GetArrayItem(node, (int)s->index) : NULL;
  return cJSON_IsObject(node) ? cJSON_GetObjectItemCaseSensitive(node, s->key) : NULL;
}

/* the path up to and including step k, for messages */
static void prefix(char *buf, size_t n, const Step *steps, int k) {
  size_t used = 0;
  buf[0] = '\0';
  for (int i = 0; i <= k && used < n; i++) {
    int w = steps[i].index >= 0 ? snprintf(buf + used, n - used, "[%ld]", steps[i].index)
                                : snprintf(buf + used, n - used, i ? ".%s" : "%s", steps[i].key);
    if (w < 0) break;
    used += (size_t)w;
  }
}

/* why step k is missing in node */
static int missing(const cJSON *node, const Step *steps, int k, char *err, size_t errlen) {
  char where[512];
  prefix(where, sizeof where, steps, k - 1);
  if (steps[k].index >= 0 && cJSON_IsArray(node))
    return codec_errorf(err, errlen, "no such scenario field (%s has %d elements)", where, cJSON_GetArraySize(node));
  if (steps[k].index >= 0) return codec_errorf(err, errlen, "no such scenario field (%s is not an array)", where);
  if (k > 0 && !cJSON_IsObject(node)) return codec_errorf(err, errlen, "no such scenario field (%s is not an object)", where);
  return codec_errorf(err, errlen, "no such scenario field");
}

/* replace the child of parent at step s with item (taken) */
static int replace(cJSON *parent, const Step *s, cJSON *item) {
  cJSON_bool ok = s->index >= 0 ? cJSON_ReplaceItemInArray(parent, (int)s->index, item)
                                : cJSON_ReplaceItemInObjectCaseSensitive(parent, s->key, item);
  if (!ok) cJSON_Delete(item);
  return ok ? 0 : -1;
}

/* the last step k is a slice [a:b] of the array node: a number sets elements a .. b - 1, an
 * array of b - a numbers sets them one by one */
static int set_slice(cJSON *node, const Step *steps, int k, const cJSON *value, char *err, size_t errlen) {
  long a = steps[k].index, b = steps[k].end;
  if (!cJSON_IsArray(node)) return missing(node, steps, k, err, errlen);
  if (b > cJSON_GetArraySize(node))
    return codec_errorf(err, errlen, "no such scenario field (slice [%ld:%ld] beyond the %d elements)", a, b, cJSON_GetArraySize(node));
  if (cJSON_IsArray(value) && cJSON_GetArraySize(value) != b - a)
    return codec_errorf(err, errlen, "the slice [%ld:%ld] takes a number or %ld numbers", a, b, b - a);
  if (!cJSON_IsNumber(value) && !cJSON_IsArray(value)) return codec_errorf(err, errlen, "a slice takes a number or an array of numbers");
  for (long i = a; i < b; i++) {
    cJSON *e = cJSON_GetArrayItem(node, (int)i);
    const cJSON *v = cJSON_IsArray(value) ? cJSON_GetArrayItem(value, (int)(i - a)) : value;
    if (!cJSON_IsNumber(e) || !cJSON_IsNumber(v)) return codec_errorf(err, errlen, "a slice sets numbers only");
    cJSON_SetNumberValue(e, v->valuedouble);
  }
  return 0;
}

const cJSON *codec_path_get(const cJSON *doc, const char *path) {
  Step steps[MAX_STEPS];
  int n;
  char err[8];
  if (parse(path, steps, &n, err, sizeof err) || steps[n - 1].end >= 0) return NULL;
  for (int k = 0; k < n && doc; k++) doc = child(doc, &steps[k]);
  return doc;
}

int codec_path_set(cJSON *doc, const cJSON *full, const char *path, const cJSON *value,
                   int *created, char *err, size_t errlen) {
  Step steps[MAX_STEPS];
  int n;
  *created = 0;
  if (parse(path, steps, &n, err, errlen)) return -1;
  cJSON *node = doc;
  const cJSON *fnode = full;
  for (int k = 0; k < n; k++) {
    if (steps[k].end >= 0) return set_slice(node, steps, k, value, err, errlen);
    cJSON *c = child(node, &steps[k]);
    const cJSON *fc = child(fnode, &steps[k]);
    if (!c && fc && steps[k].index < 0 && cJSON_IsObject(node)) {
      /* a field the document leaves at its default: copy the explicit default in */
      if (!(c = cJSON_Duplicate(fc, 1)) || !cJSON_AddItemToObject(node, steps[k].key, c)) {
        cJSON_Delete(c);
        return codec_errorf(err, errlen, "out of memory");
      }
    }
    if (!c && k == n - 1 && steps[k].index < 0 && cJSON_IsObject(node)) {
      /* unknown to both documents: created, for the scenario reader to accept or refuse */
      cJSON *v = cJSON_Duplicate(value, 1);
      if (!v || !cJSON_AddItemToObject(node, steps[k].key, v)) {
        cJSON_Delete(v);
        return codec_errorf(err, errlen, "out of memory");
      }
      *created = 1;
      return 0;
    }
    if (!c) return missing(node, steps, k, err, errlen);
    if (k < n - 1 && fc && (cJSON_IsObject(fc) || cJSON_IsArray(fc)) && !cJSON_IsObject(c) && !cJSON_IsArray(c)) {
      /* a field the document gives by reference (a robot file's name) and full inline: a path
       * into it inlines full's copy */
      cJSON *dup = cJSON_Duplicate(fc, 1);
      if (!dup || replace(node, &steps[k], dup)) return codec_errorf(err, errlen, "out of memory");
      c = child(node, &steps[k]);
    }
    if (k < n - 1) {
      node = c;
      fnode = fc;
      continue;
    }
    /* the last step: a number into an array of numbers sets every element */
    cJSON *parent = node;
    if (cJSON_IsNumber(value) && cJSON_IsArray(c)) {
      for (cJSON *e = c->child; e; e = e->next)
        if (!cJSON_IsNumber(e)) return codec_errorf(err, errlen, "a number cannot set an array of non-numbers");
      for (cJSON *e = c->child; e; e = e->next) cJSON_SetNumberValue(e, value->valuedouble);
      return 0;
    }
    cJSON *v = cJSON_Duplicate(value, 1);
    if (!v || replace(parent, &steps[k], v)) return codec_errorf(err, errlen, "out of memory");
    return 0;
  }
  return 0;
}

/* ---- a spec's scenario ------------------------------------------------------------------- */

/* "scenario": a file relative to the spec's folder, or inline; planar or spatial (a dim-3 robot) */
static int scenario_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  SpecScenario *sc = slot;
  const char *dir = ctx->user;
  char msg[1024], file[4200];
  if (!it) return codec_errorf(err, errlen, "%s: missing (a file path or a scenario object)", path);
  if (cJSON_IsString(it)) {
    if (it->valuestring[0] == '/' || strcmp(dir, ".") == 0) snprintf(file, sizeof file, "%s", it->valuestring);
    else snprintf(file, sizeof file, "%s/%s", dir, it->valuestring);
    if (codec_read_json_doc(file, &sc->doc, sc->dir, sizeof sc->dir, msg, sizeof msg))
      return codec_errorf(err, errlen, "%s: %s", path, msg);
  } else if (cJSON_IsObject(it)) {
    if (!(sc->doc = cJSON_Duplicate(it, 1))) return codec_errorf(err, errlen, "out of memory");
    snprintf(sc->dir, sizeof sc->dir, "%s", dir);
  } else {
    return codec_errorf(err, errlen, "%s: expected a file path (a string) or a scenario object", path);
  }
  sc->spatial = codec_scenario_doc_is_spatial(sc->doc, sc->dir);
  if (codec_scenario_probe(sc->doc, sc->dir, sc->spatial, &sc->full, msg, sizeof msg))
    return codec_errorf(err, errlen, "%s: %s", path, msg);
  return 0;
}
const FieldHook codec_spec_scenario_hook = {
  scenario_read, NULL, "{\"oneOf\": [{\"type\": \"string\", \"minLength\": 1}, {\"type\": \"object\"}]}"};

int codec_spec_parse(const char *text, size_t len, const char *spec_path, const FieldTable *t, void *s, SpecScenario *sc,
                     char *err, size_t errlen) {
  char dir[4096];
  FieldsCtx ctx = {.dim = 3, .root = s, .user = dir};
  memset(s, 0, t->size);
  codec_dir_of(spec_path, dir, sizeof dir);
  if (codec_parse(text, len, "spec", &sc->spec, err, errlen)) return -1;
  return fields_read(sc->spec, "", t, s, &ctx, err, errlen);
}

void codec_spec_free(SpecScenario *sc) {
  cJSON_Delete(sc->spec);
  cJSON_Delete(sc->doc);
  cJSON_Delete(sc->full);
  sc->spec = sc->doc = sc->full = NULL;
}

int codec_spec_prefix(char *err, size_t errlen, const char *fmt, ...) {
  char where[512], msg[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(where, sizeof where, fmt, ap);
  va_end(ap);
  snprintf(msg, sizeof msg, "%s", err);
  return codec_errorf(err, errlen, "%s: %s", where, msg);
}

int codec_spec_put(cJSON *doc, const SpecScenario *sc, const char *path, const cJSON *value, double x, char *err,
                   size_t errlen) {
  int created;
  cJSON *num = value ? NULL : cJSON_CreateNumber(x);
  int rc = !value && !num ? codec_errorf(err, errlen, "out of memory")
                          : codec_path_set(doc, sc->full, path, value ? value : num, &created, err, errlen);
  cJSON_Delete(num);
  if (rc) cJSON_Delete(doc);
  return rc;
}

int codec_spec_read(const SpecScenario *sc, cJSON *doc, void *def, cJSON **full, char *err, size_t errlen) {
  int rc = !doc ? codec_errorf(err, errlen, "out of memory")
           : def ? codec_scenario_read(doc, sc->dir, sc->spatial, def, err, errlen)
                 : codec_scenario_probe(doc, sc->dir, sc->spatial, full, err, errlen);
  cJSON_Delete(doc);
  return rc;
}
