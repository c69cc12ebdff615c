/* libFuzzer target: a sweep spec (docs/sweep.md) through the spec parser, which reads its base
 * scenario (planar or spatial) and tries every grid value and the first draw on it; then, for
 * what parses, the texts of the first and last runs and their scenarios. Scenario files named
 * by the input are looked up in a directory that does not exist, so nothing is read. Grids of
 * more than MAX_VALUES values in all are skipped (their cost is linear, not a bug). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include <cjson/cJSON.h>

#include "codec/codec.h"
#include "codec/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

#define MAX_VALUES 256   /* grid values per input: the parser reads the scenario once per value */

/* 1 if the spec's grid asks for more than MAX_VALUES values in all: the parser tries each on the
 * base scenario (a spatial one costs ~0.3 ms under the sanitizers), so a 3 kB input of 100000
 * values would take the fuzzer past its 5 s per input without being a bug */
static int too_many_values(const uint8_t *data, size_t size) {
  cJSON *root = cJSON_ParseWithLength((const char *)data, size);
  const cJSON *grid = cJSON_GetObjectItemCaseSensitive(root, "grid");
  double n = 0;
  for (const cJSON *a = cJSON_IsObject(grid) ? grid->child : NULL; a; a = a->next) {
    const cJSON *sp = cJSON_GetObjectItemCaseSensitive(a, "linspace");
    if (!sp) sp = cJSON_GetObjectItemCaseSensitive(a, "logspace");
    const cJSON *cnt = cJSON_GetArrayItem(sp, 2);
    n += cJSON_IsArray(a) ? cJSON_GetArraySize(a) : cJSON_IsNumber(cnt) ? cnt->valuedouble : 0;
  }
  cJSON_Delete(root);
  return !(n <= MAX_VALUES);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static SweepSpec s;
  char err[1024], text[SWEEP_MAX_VALUE_TEXT + 8];
  if (too_many_values(data, size)) return 0;
  if (codec_sweep_parse((const char *)data, size, "/nonexistent-mmsim-fuzz/spec.json", &s, err, sizeof err) != 0) return 0;
  free(codec_spec_text(s.sc.spec, s.sc.doc));
  long last = s.n_runs - 1;
  for (long i = 0; i <= last; i += last > 0 ? last : 1) {
    for (int a = 0; a < s.n_axes; a++) (void)codec_sweep_axis_text(&s, a, codec_sweep_axis_k(&s, i, a), text, sizeof text);
    for (int v = 0; v < s.n_vars; v++) (void)snprintf(text, sizeof text, "%s", sim_num(codec_sweep_draw(&s, i, v)).s);
    if (codec_sweep_run_def(&s, i, NULL, err, sizeof err) == 0) free(codec_sweep_run_scenario_text(&s, i, err, sizeof err));
  }
  for (int a = 0; a < s.n_axes; a++) {
    double v;
    (void)codec_sweep_axis_base(&s, a, &v);
  }
  codec_sweep_free(&s);
  return 0;
}
