/* libFuzzer target: one websocket client message through the command parser (codec_parse_command). */
#include <stddef.h>
#include <stdint.h>

#include "codec/command.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  CommandLimits lim = codec_command_limits(1e5);
  Command cmd;
  CommandError err;
  if (codec_parse_command((const char *)data, size, &lim, &cmd, &err) != 0) return 0;
  if (cmd.type == CMD_DISTURBANCE) {
    Disturbance d;
    char msg[256];
    if (codec_dist_build(&cmd.u.dist, 1.0, &d, msg, sizeof msg) == 0) dist_free(&d);
  }
  codec_command_release(&cmd);     /* an inline create_room scenario */
  return 0;
}
