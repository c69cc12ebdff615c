/* libFuzzer target: a measured force record through the CSV loader (forceseries_parse), as a
 * record of 3 components (t,fx,fy,tau) and of 6 (t,fx,fy,fz,mx,my,mz). */
#include <stddef.h>
#include <stdint.h>

#include "sim/disturbance.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  for (int m = 3; m <= 6; m += 3) {
    ForceSeries fs;
    char err[256];
    if (forceseries_parse((const char *)data, size, m, &fs, err, sizeof err) == 0) {
      Disturbance d = {0};
      d.kind = DIST_CSV;
      d.six = m == 6;
      d.scale = 27;
      d.csv = fs;
      double F[DIST_MAX_AXES];
      dist_eval(&d, fs.t[0] + 0.5, F);
      forceseries_free(&fs);
    }
  }
  return 0;
}
