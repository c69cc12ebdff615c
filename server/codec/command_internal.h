/* Private to server/codec: the command parser on an already parsed JSON object, shared by
 * command_json.c (websocket messages) and command_record.c (the command lines of a
 * recording, whose numbers must be read once from their text to stay exact); the error
 * filler shared with json_text.c (the text checks before cJSON). */
#ifndef MMSIM_COMMAND_INTERNAL_H
#define MMSIM_COMMAND_INTERNAL_H

#include <cjson/cJSON.h>
#include "codec/command.h"
#include "codec/fields.h"

/* The field table of a command type (command_fields.c). */
const FieldTable *codec_command_table(CommandType t);

/* Every command's first fields: type and id (read by codec_command_from_json before the table). */
extern const FieldHook codec_type_hook, codec_id_hook;
#define CMD_HEAD                                                                                                  \
  {.key = "type", .type = FT_HOOK, .off = offsetof(Command, type), .flags = FIELD_REQ, .hook = &codec_type_hook}, \
  {.key = "id", .type = FT_HOOK, .off = offsetof(Command, id), .hook = &codec_id_hook, .doc = "request id, echoed by the reply"}
/* set_trajectory, either form (command_traj.c); set_controller (command_controller.c). */
extern const FieldTable codec_traj_table, codec_controller_table;
/* create_room; join_room and close_room (room_json.c); their hooks read ctx->user as the CommandLimits. */
extern const FieldTable codec_create_room_table, codec_room_table;

/* The ranges the tables' fields take from lim, by their .range (FieldsCtx.range). */
enum { CMD_R_RATE = 1, CMD_R_GAIN, CMD_R_FORCE, CMD_R_FORCE_RMS, CMD_R_TIME_SCALE, CMD_R_STEP_N, CMD_R_STEP_DT };
#define CMD_R_COUNT 7

/* The wire names (NULL-terminated): the state's groups by bit, the resolvers, the stages (bodies 0
 * and 1) and the disturbance kinds a client may send (DistKind order, then "wind"); the message
 * tables use them too. */
extern const char *const codec_frame_fields[], *const codec_resolver_names[], *const codec_stage_names[],
    *const codec_kind_names[];
/* the error codes by CommandErrorCode, "none" first (the error message's codes: + 1) */
extern const char *const codec_error_names[];
void codec_command_ranges(const CommandLimits *lim, double range[CMD_R_COUNT][2]);

/* codec_parse_command after the JSON text has been parsed: root is the message. */
int codec_command_from_json(const cJSON *root, const CommandLimits *lim, Command *out,
                            CommandError *e);

/* e from a field table's refusal (ctx->code, ctx->field and err "field: text"); returns -1 */
int codec_command_fields_error(const FieldsCtx *ctx, const char *err, CommandError *e);

/* fill e: code, field (may be "" or NULL) and the message "field: text"; returns -1 */
int codec_command_error(CommandError *e, CommandErrorCode code, const char *field, const char *text);

/* every number under item (siblings and children) as the shortest text that reads back to the
 * same double, as cJSON raw items; 0 ok, -1 out of memory (command_record.c) */
int codec_exact_numbers(cJSON *item);

#endif
