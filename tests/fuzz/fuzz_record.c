/* libFuzzer target: one line of a session recording (mmsim serve --record) through the replay's
 * reader (codec_record_parse), and a command read back written out again. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>

#include "codec/codec.h"
#include "codec/command_record.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  CommandLimits lim = codec_command_limits(1e5);
  RecordLine line;
  SimDef def;
  char err[512];
  if (codec_record_parse((const char *)data, size, &lim, &line, &def, NULL, err, sizeof err) != 0) return 0;
  if (line.kind == REC_SCENARIO) {
    codec_scenario_free(&def);
  } else if (line.kind == REC_COMMAND) {
    char buf[CMD_MAX_BYTES];
    codec_record_command(buf, sizeof buf, line.t, &line.cmd, line.end_of_run);
  }
  return 0;
}
