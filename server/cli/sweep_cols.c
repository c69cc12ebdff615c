/* The value columns of a sweep (cli/sweep.h): the summary keys, and a body-named sweep's run
 * keys "bodies.*" entry by entry over the bodies of its base scenario's robot. */
#include "cli/sweep.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void sweep_columns(const SweepSpec *s, SweepColumns *c) {
  char name[64];
  int wall = summary_find("solver.wall_s"), rt = summary_find("solver.realtime_factor"), k = 0;
  memset(c, 0, sizeof *c);
  while (c->nb < SUMMARY_LIST_MAX && codec_sweep_body_name(s, c->nb, name, sizeof name) == 0) c->nb++;
  c->n = SUMMARY_N_KEYS;
  for (int r = 0; c->nb && summary_run_key(r); r++)   /* the per-body lists "bodies.*", key-major */
    if (strncmp(summary_run_key(r), "bodies.", 7) == 0 && summary_run_key_is_list(r))
      for (int j = 0; j < c->nb && c->n < SWEEP_MAX_COLUMNS; j++, c->n++)
        c->run_key[c->n - SUMMARY_N_KEYS] = r, c->item[c->n - SUMMARY_N_KEYS] = j;
  for (int id = 0; id < c->n; id++)   /* ids past the summary's keys name nothing */
    if (id != wall && id != rt && (id >= SUMMARY_N_KEYS || summary_key(id))) c->csv[k++] = id;
  c->csv[k++] = wall;
  c->csv[k++] = rt;
  c->n_csv = k;
}

int sweep_column_name(const SweepColumns *c, int id, char *buf, size_t n) {
  if (id < 0 || id >= c->n || (id < SUMMARY_N_KEYS && !summary_key(id))) return -1;
  if (id < SUMMARY_N_KEYS) snprintf(buf, n, "%s", summary_key(id));
  else snprintf(buf, n, "%s[%d]", summary_run_key(c->run_key[id - SUMMARY_N_KEYS]), c->item[id - SUMMARY_N_KEYS]);
  return 0;
}

int sweep_column_find(const SweepColumns *c, const char *name) {
  char t[96];
  int k = summary_find(name);
  for (int id = SUMMARY_N_KEYS; k < 0 && id < c->n; id++)
    if (sweep_column_name(c, id, t, sizeof t) == 0 && strcmp(t, name) == 0) k = id;
  return k;
}

double sweep_column_value(const SweepColumns *c, int id, const Summary *sum) {
  if (id >= 0 && id < SUMMARY_N_KEYS) return sum->value[id];
  if (id < 0 || id >= c->n) return NAN;
  return summary_run_get(sum, summary_run_key(c->run_key[id - SUMMARY_N_KEYS]), c->item[id - SUMMARY_N_KEYS]);
}

void sweep_column_title(const SweepSpec *s, const SweepColumns *c, int id, char *buf, size_t n) {
  char b0[64], b1[64];
  const char *const body[2] = {b0, b1};
  if (id < SUMMARY_N_KEYS) {
    int spatial = codec_sweep_body_name(s, 0, b0, sizeof b0) == 0;
    if (spatial && codec_sweep_body_name(s, 1, b1, sizeof b1)) snprintf(b1, sizeof b1, "body 1");
    summary_key_title(id, spatial ? body : NULL, buf, n);
    return;
  }
  /* the run key's meaning for one body: "body-named runs: per body, the largest position error
   * |p_des - p| (mm; [j], body_names)" becomes "tip: the largest position error |p_des - p| (mm)" */
  const char *doc = summary_run_key_doc(c->run_key[id - SUMMARY_N_KEYS]), *per = strstr(doc, "per body, ");
  if (codec_sweep_body_name(s, c->item[id - SUMMARY_N_KEYS], b0, sizeof b0)) snprintf(b0, sizeof b0, "?");
  snprintf(buf, n, "%s: %s", b0, per ? per + 10 : doc);
  char *unit = strstr(buf, "; [j]"), *close = unit ? strchr(unit, ')') : NULL;
  if (close) memmove(unit, close, strlen(close) + 1);
}
