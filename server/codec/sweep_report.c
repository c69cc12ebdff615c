/* Text of a sweep (codec/sweep.h): the spec as run, swept values, a run's scenario, and
 * sweep.json. */
#include "codec/sweep.h"
#include "codec/codec.h"
#include "codec/command_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

char *codec_spec_text(const cJSON *spec, const cJSON *scenario) {
  cJSON *doc = cJSON_Duplicate(spec, 1), *sc = cJSON_Duplicate(scenario, 1);
  char *text = NULL;
  if (doc && sc && cJSON_ReplaceItemInObjectCaseSensitive(doc, "scenario", sc)) {
    sc = NULL;
    text = cJSON_Print(doc);
  }
  cJSON_Delete(sc);
  cJSON_Delete(doc);
  return text;
}

int codec_sweep_axis_text(const SweepSpec *s, int a, int k, char *buf, size_t cap) {
  const cJSON *v = cJSON_GetArrayItem(s->axes[a].values, k);
  SimNum num = sim_num(cJSON_IsNumber(v) ? v->valuedouble : 0);
  char *text = cJSON_IsString(v) || cJSON_IsNumber(v) ? NULL : cJSON_PrintUnformatted(v);
  const char *t = cJSON_IsString(v) ? v->valuestring : cJSON_IsNumber(v) ? num.s : text;
  int n = t ? snprintf(buf, cap, "%s", t) : -1;
  free(text);
  return n >= 0 && (size_t)n < cap ? n : -1;
}

int codec_sweep_axis_number(const SweepSpec *s, int a, int k, double *v) {
  const cJSON *n = cJSON_GetArrayItem(s->axes[a].values, k);
  if (!cJSON_IsNumber(n)) return -1;
  *v = n->valuedouble;
  return 0;
}

char *codec_sweep_run_scenario_text(const SweepSpec *s, long index, char *err, size_t errlen) {
  cJSON *full = NULL, *doc = codec_sweep_run_doc(s, index, 1, err, errlen);
  if (!doc) return NULL;
  if (codec_spec_read(&s->sc, doc, NULL, &full, err, errlen))
    return codec_spec_prefix(err, errlen, "run %ld: the scenario reader refuses its values", index), NULL;
  /* every number exact (cJSON's 15 digits read back only within an epsilon): `mmsim run` on the
   * printed scenario runs exactly the sweep's run */
  char *text = codec_exact_numbers(full->child) == 0 ? cJSON_Print(full) : NULL;
  if (!text) codec_errorf(err, errlen, "out of memory");
  cJSON_Delete(full);
  return text;
}

int codec_sweep_axis_base(const SweepSpec *s, int a, double *v) {
  const cJSON *n = codec_path_get(s->sc.doc, s->axes[a].path);
  if (!n) n = codec_path_get(s->sc.full, s->axes[a].path);
  if (cJSON_IsArray(n) && n->child) {
    for (const cJSON *e = n->child; e; e = e->next)
      if (!cJSON_IsNumber(e) || e->valuedouble != n->child->valuedouble) return -1;
    n = n->child;
  }
  if (!cJSON_IsNumber(n)) return -1;
  *v = n->valuedouble;
  return 0;
}

int codec_sweep_body_name(const SweepSpec *s, int j, char *buf, size_t n) {
  char path[64];
  snprintf(path, sizeof path, "robot.bodies[%d].name", j);
  const cJSON *name = s->sc.spatial ? codec_path_get(s->sc.full, path) : NULL;
  if (!cJSON_IsString(name)) return -1;
  snprintf(buf, n, "%s", name->valuestring);
  return 0;
}

/* the swept values of run index: {path: value} */
static cJSON *run_values(const SweepSpec *s, long index) {
  cJSON *o = cJSON_CreateObject();
  for (int a = 0; o && a < s->n_axes; a++) {
    const cJSON *v = cJSON_GetArrayItem(s->axes[a].values, codec_sweep_axis_k(s, index, a));
    cJSON_AddItemToObject(o, s->axes[a].path, cJSON_Duplicate(v, 1));
  }
  for (int v = 0; o && v < s->n_vars; v++)
    cJSON_AddItemToObject(o, s->vars[v].path, cJSON_CreateNumber(codec_sweep_draw(s, index, v)));
  return o;
}

int codec_sweep_write_report(const SweepSpec *s, const SweepReport *r, const char *path,
                             char *err, size_t errlen) {
  char *spec_text = codec_spec_text(s->sc.spec, s->sc.doc);
  cJSON *root = cJSON_CreateObject(), *spec = spec_text ? cJSON_Parse(spec_text) : NULL;
  free(spec_text);
  if (!root || !spec) {
    cJSON_Delete(root);
    cJSON_Delete(spec);
    return codec_errorf(err, errlen, "out of memory");
  }
  cJSON_AddItemToObject(root, "spec", spec);
  cJSON_AddNumberToObject(root, "runs", (double)s->n_runs);
  cJSON_AddNumberToObject(root, "grid_points", (double)s->n_grid);
  cJSON_AddNumberToObject(root, "samples", (double)s->samples);
  cJSON_AddNumberToObject(root, "processes", r->processes);
  cJSON_AddNumberToObject(root, "wall_s", r->wall_s);
  cJSON *ranks = cJSON_AddArrayToObject(root, "ranks");
  for (int k = 0; ranks && k < r->processes; k++) {
    cJSON *o = cJSON_CreateObject();
    if (!cJSON_AddItemToArray(ranks, o)) break;   /* o is NULL: out of memory */
    cJSON_AddNumberToObject(o, "rank", k);
    cJSON_AddNumberToObject(o, "runs", (double)r->rank_runs[k]);
    cJSON_AddNumberToObject(o, "busy_s", r->rank_busy_s[k]);
    cJSON_AddNumberToObject(o, "busy_fraction", r->wall_s > 0 ? r->rank_busy_s[k] / r->wall_s : NAN);
  }
  cJSON *counts = cJSON_AddObjectToObject(root, "counts");
  for (int k = 0; counts && k < r->n_status; k++) cJSON_AddNumberToObject(counts, r->status[k], (double)r->count[k]);
  cJSON *keys = cJSON_AddObjectToObject(root, "keys");
  for (int k = 0; keys && k < r->n_keys; k++) {
    cJSON *o = cJSON_AddObjectToObject(keys, r->keys[k].key);
    if (!o) break;
    cJSON_AddNumberToObject(o, "n", (double)r->keys[k].n);
    cJSON_AddNumberToObject(o, "min", r->keys[k].min);
    cJSON_AddNumberToObject(o, "median", r->keys[k].median);
    cJSON_AddNumberToObject(o, "max", r->keys[k].max);
  }
  if (r->best_index >= 0) {
    cJSON *b = cJSON_AddObjectToObject(root, "best");
    if (b) {
      cJSON_AddNumberToObject(b, "index", (double)r->best_index);
      cJSON_AddStringToObject(b, "key", s->objective_key);
      cJSON_AddStringToObject(b, "goal", s->objective_max ? "max" : "min");
      cJSON_AddNumberToObject(b, "value", r->best_value);
      cJSON_AddItemToObject(b, "values", run_values(s, r->best_index));
    }
  } else {
    cJSON_AddNullToObject(root, "best");
  }
  return codec_write_new_file(path, root, err, errlen);
}
