/* Builders of scenario JSON (json_build.h). */
#include "codec/json_build.h"

cJSON *codec_add(cJSON *obj, const char *key, cJSON *item, int *ok) {
  if (!item || !obj || !cJSON_AddItemToObject(obj, key, item)) {
    cJSON_Delete(item);
    *ok = 0;
    return NULL;
  }
  return item;
}

void codec_add_num(cJSON *obj, const char *key, double v, int *ok) { codec_add(obj, key, cJSON_CreateNumber(v), ok); }

void codec_add_nums(cJSON *obj, const char *key, const double *v, int n, int *ok) {
  codec_add(obj, key, cJSON_CreateDoubleArray(v, n), ok);
}

void codec_push(cJSON *arr, cJSON *item, int *ok) {
  if (!item || !arr || !cJSON_AddItemToArray(arr, item)) {
    cJSON_Delete(item);
    *ok = 0;
  }
}

void codec_add_run_keys(cJSON *o, const CodecRunKeys *k, int *ok) {
  cJSON *solver = codec_add(o, "solver", cJSON_CreateObject(), ok);
  codec_add_num(solver, "rtol", k->rtol, ok);
  codec_add_num(solver, "atol", k->atol, ok);
  codec_add_num(solver, "max_step", k->max_step, ok);
  codec_add_num(solver, "max_steps", (double)k->max_steps, ok);
  codec_add_num(o, "duration", k->duration, ok);
  codec_add_num(o, "output_rate", k->output_rate, ok);
  codec_add(o, "end", cJSON_CreateString(k->end_mode == SIM_END_RESTART ? "restart" : "hold"), ok);
  codec_add_num(o, "force_limit", k->force_limit, ok);
}
