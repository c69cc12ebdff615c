/* libFuzzer target: a measured force record through the CSV loader (forceseries_parse). */
#include <stddef.h>
#include <stdint.h>

#include "sim/disturbance.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  ForceSeries fs;
  char err[256];
  if (forceseries_parse((const char *)data, size, 3, &fs, err, sizeof err) == 0) {
    Disturbance d = {0};
    d.kind = DIST_CSV;
    d.scale = 27;
    d.csv = fs;
    double F[3];
    dist_eval(&d, fs.t[0] + 0.5, F);
    forceseries_free(&fs);
  }
  return 0;
}
