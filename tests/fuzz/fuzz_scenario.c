/* libFuzzer target: a scenario file through the JSON parser and the scenario loader. csv files
 * named by the input are looked up in a directory that does not exist, so nothing is read. */
#include <stddef.h>
#include <stdint.h>

#include <cjson/cJSON.h>

#include "codec/codec.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char err[512];
  cJSON *root = NULL;
  if (codec_parse((const char *)data, size, "scenario", &root, err, sizeof err) != 0) return 0;
  SimDef def;
  if (codec_scenario_from_json(root, &def, "/nonexistent-mmsim-fuzz", err, sizeof err) == 0) {
    cJSON *back = codec_scenario_to_json(&def);
    cJSON_Delete(back);
    codec_scenario_free(&def);
  }
  cJSON_Delete(root);
  return 0;
}
