/* libFuzzer target: a sweep spec (docs/sweep.md) through the spec parser, which reads its base
 * scenario (planar or spatial) and tries every grid value and the first draw on it; then, for
 * what parses, the texts of the first and last runs and their scenarios. Scenario files named
 * by the input are looked up in a directory that does not exist, so nothing is read. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "codec/codec.h"
#include "codec/sweep.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static SweepSpec s;
  char err[1024], text[SWEEP_MAX_VALUE_TEXT + 8];
  if (codec_sweep_parse((const char *)data, size, "/nonexistent-mmsim-fuzz/spec.json", &s, err, sizeof err) != 0) return 0;
  free(codec_sweep_spec_text(&s));
  long last = s.n_runs - 1;
  for (long i = 0; i <= last; i += last > 0 ? last : 1) {
    for (int a = 0; a < s.n_axes; a++) (void)codec_sweep_value_text(&s, i, a, text, sizeof text);
    for (int v = 0; v < s.n_vars; v++) (void)codec_sweep_number_text(codec_sweep_draw(&s, i, v), text, sizeof text);
    if (codec_sweep_check_run(&s, i, err, sizeof err) == 0) free(codec_sweep_run_scenario_text(&s, i, err, sizeof err));
  }
  for (int a = 0; a < s.n_axes; a++) {
    double v;
    (void)codec_sweep_axis_base(&s, a, &v);
  }
  codec_sweep_free(&s);
  return 0;
}
