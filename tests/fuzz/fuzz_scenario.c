/* libFuzzer target: a scenario file through the JSON parser and the scenario loader, and for what
 * loads the writer, whose promise is checked: what codec_scenario_to_json writes reads back to a
 * def that writes the same tree. csv files named by the input are looked up in a directory that
 * does not exist, so nothing is read. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cjson/cJSON.h>

#include "codec/codec.h"

#define NO_DIR "/nonexistent-mmsim-fuzz"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char err[512];
  cJSON *root = NULL;
  if (codec_parse((const char *)data, size, "scenario", &root, err, sizeof err) != 0) return 0;
  SimDef def, back;
  if (codec_scenario_from_json(root, &def, NO_DIR, err, sizeof err) == 0) {
    cJSON *first = codec_scenario_to_json(&def), *again = NULL;
    if (first && codec_scenario_from_json(first, &back, NO_DIR, err, sizeof err) != 0) {
      fprintf(stderr, "the written scenario does not read back: %s\n", err);
      abort();
    }
    if (first) {
      again = codec_scenario_to_json(&back);
      if (again && !cJSON_Compare(first, again, 1)) {
        fprintf(stderr, "the scenario read back writes another tree\n");
        abort();
      }
      codec_scenario_free(&back);
    }
    cJSON_Delete(again);
    cJSON_Delete(first);
    codec_scenario_free(&def);
  }
  cJSON_Delete(root);
  return 0;
}
