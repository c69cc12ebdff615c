/* Builders of the JSON the scenario writers emit (scenario_write.c, spatial_scenario_json.c):
 * each remembers a failed allocation in *ok, so a writer checks once at the end. */
#ifndef MMSIM_CODEC_JSON_BUILD_H
#define MMSIM_CODEC_JSON_BUILD_H

#include <cjson/cJSON.h>
#include "sim/sim.h"

/* item added to obj under key (item NULL, or a failed add: *ok = 0, item freed, NULL back) */
cJSON *codec_add(cJSON *obj, const char *key, cJSON *item, int *ok);
void codec_add_num(cJSON *obj, const char *key, double v, int *ok);
void codec_add_nums(cJSON *obj, const char *key, const double *v, int n, int *ok);
void codec_push(cJSON *arr, cJSON *item, int *ok);

/* The run keys every scenario form has (docs/scenario.md): solver {rtol, atol, max_step,
 * max_steps}, duration, output_rate, end, force_limit. */
typedef struct CodecRunKeys {
  double rtol, atol, max_step;
  long max_steps;
  double duration, output_rate;
  SimEndMode end_mode;
  double force_limit;
} CodecRunKeys;
void codec_add_run_keys(cJSON *o, const CodecRunKeys *k, int *ok);

#endif
