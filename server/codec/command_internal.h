/* Private to server/codec: the command parser on an already parsed JSON object, shared by
 * command_json.c (websocket messages) and command_record.c (the command lines of a
 * recording, whose numbers must be read once from their text to stay exact); the error
 * filler shared with json_text.c (the text checks before cJSON). */
#ifndef MMSIM_COMMAND_INTERNAL_H
#define MMSIM_COMMAND_INTERNAL_H

#include <cjson/cJSON.h>
#include "codec/command.h"

/* codec_parse_command after the JSON text has been parsed: root is the message. */
int codec_command_from_json(const cJSON *root, const CommandLimits *lim, Command *out,
                            CommandError *e);

/* create_room, join_room, close_room (room_json.c): the members after type and id. */
int codec_parse_room_command(const cJSON *root, const CommandLimits *lim, Command *out, CommandError *e);

/* set_controller (command_controller.c): the members after type and id. */
int codec_parse_controller_command(const cJSON *root, Command *out, CommandError *e);

/* fill e: code, field (may be "" or NULL) and the message "field: text"; returns -1 */
int codec_command_error(CommandError *e, CommandErrorCode code, const char *field, const char *text);

/* every number under item (siblings and children) as the shortest text that reads back to the
 * same double, as cJSON raw items; 0 ok, -1 out of memory (command_record.c) */
int codec_exact_numbers(cJSON *item);

#endif
