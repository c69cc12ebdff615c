/* The list of documents declared in field tables, and their schemas (codec/schema.h). */
#include "codec/schema.h"
#include "codec/command_internal.h"

#include <string.h>

static const CodecSchema schemas[] = {
  {"robot", "docs/robot.schema.json", "https://mmsim/docs/robot.schema.json", "mmsim robot file", &codec_robot_table, 0, 0},
  {"workspace", "docs/workspace.schema.json", "https://mmsim.example/docs/workspace.schema.json",
   "mmsim workspace spec (docs/workspace.md)", &codec_workspace_table, 0, 0},
  {"tune", "docs/tune.schema.json", "https://mmsim.example/docs/tune.schema.json", "mmsim tune spec (docs/tune.md)",
   &codec_tune_table, 0, 0},
  {"sweep", "docs/sweep.schema.json", "https://mmsim.example/docs/sweep.schema.json", "mmsim sweep spec (docs/sweep.md)",
   &codec_sweep_table, 0, 0},
  {"scenario", "docs/scenario.schema.json", "https://mmsim.example/docs/scenario.schema.json",
   "mmsim scenario (docs/scenario.md)", &codec_scenario_table, 0, 0},
  {"scenario-short", "docs/scenario-short.schema.json", "https://mmsim.example/docs/scenario-short.schema.json",
   "mmsim scenario, the short form (docs/scenario.md)", &codec_short_scenario_table, 0, 0},
#define CMD(t, name, title) {name, "protocol/schema/" name ".json", "https://mmsim.example/protocol/mmsim.v1/schema/" name ".json", \
                             name ": " title, NULL, 1 + (t), 0}
  CMD(CMD_SUBSCRIBE, "subscribe", "set this client's frame rate and fields"),
  CMD(CMD_SET_GAINS, "set_gains", "PD gains of one stage or body (SI per radian)"),
  CMD(CMD_DISTURBANCE, "disturbance", "add a force/torque (a wrench) on a body, or a wind"),
  CMD(CMD_CLEAR_DISTURBANCES, "clear_disturbances", "remove every disturbance"),
  CMD(CMD_PAUSE, "pause", "stop the clock"),
  CMD(CMD_RESUME, "resume", "restart the clock"),
  CMD(CMD_RESET, "reset", "back to the scenario's initial state"),
  CMD(CMD_STEP, "step", "advance while paused"),
  CMD(CMD_SET_TIME_SCALE, "set_time_scale", "simulation seconds per wall second"),
  CMD(CMD_SET_TRAJECTORY, "set_trajectory", "new desired motion"),
  CMD(CMD_SET_CONTROLLER, "set_controller", "the control law of a room on the generic model"),
  CMD(CMD_SET_RESOLVER, "set_resolver", "redundancy resolution"),
  CMD(CMD_GET_STATE, "get_state", "ask for the latest state"),
  CMD(CMD_PING, "ping", "round-trip check"),
  CMD(CMD_AUTH, "auth", "present the access token (mmsim serve --token)"),
  CMD(CMD_LEAVE_ROOM, "leave_room", "back to main (a new hello follows the ack)"),
  CMD(CMD_LIST_ROOMS, "list_rooms", "the rooms of the server (reply: rooms)"),
  CMD(CMD_CREATE_ROOM, "create_room", "a new room with its own simulation (needs the token if one is set)"),
  CMD(CMD_JOIN_ROOM, "join_room", "watch and command another room (a new hello follows the ack)"),
  CMD(CMD_CLOSE_ROOM, "close_room", "close a room (not main); its clients go back to main (needs the token if one is set)"),
  CMD(CMD_GET_SCENARIO, "get_scenario", "the room's scenario as it runs now (reply: scenario)"),
/* a server message: NAME its schema's (the reply to get_scenario is "scenario_reply": "scenario" is the
 * document), TYPE its type and file */
#define MSG(table, name, type, title)                                                                          \
  {name, "protocol/schema/" type ".json", "https://mmsim.example/protocol/mmsim.v1/schema/" type ".json", type ": " title, \
   &(table), 0, 1}
  MSG(codec_hello_msg, "hello", "hello", "first message on every connection"),
  MSG(codec_state_msg, "state", "state", "one simulation frame"),
  MSG(codec_event_msg, "event", "event", "a change, broadcast to every client"),
  MSG(codec_ack_msg, "ack", "ack", "reply to an accepted command"),
  MSG(codec_error_msg, "error", "error", "reply to a rejected message"),
  MSG(codec_rooms_msg, "rooms", "rooms", "reply to list_rooms (GET /rooms gives the same list without type and id)"),
  MSG(codec_scenario_msg, "scenario_reply", "scenario", "reply to get_scenario, the room's scenario file as it runs now"),
};

const CodecSchema *codec_schemas(int *n) {
  *n = (int)(sizeof schemas / sizeof schemas[0]);
  return schemas;
}

/* a message's "type" is the one name: {"const": NAME} in every object (each of a oneOf) */
static void type_const(cJSON *o, const char *name) {
  cJSON *props = cJSON_GetObjectItemCaseSensitive(o, "properties"), *c = cJSON_CreateObject();
  if (props && c && cJSON_AddStringToObject(c, "const", name)) cJSON_ReplaceItemInObjectCaseSensitive(props, "type", c);
  else cJSON_Delete(c);
  cJSON *one = cJSON_GetObjectItemCaseSensitive(o, "oneOf");
  for (cJSON *v = one ? one->child : NULL; v; v = v->next) type_const(v, name);
}

cJSON *codec_schema(const char *name) {
  for (size_t i = 0; i < sizeof schemas / sizeof schemas[0]; i++) {
    const CodecSchema *s = &schemas[i];
    if (strcmp(s->name, name) != 0) continue;
    if (!s->command && !s->message) return fields_document_schema(s->table, s->id, s->title);
    const FieldTable *t = s->command ? codec_command_table((CommandType)(s->command - 1)) : s->table;
    cJSON *o = fields_document_schema(t, s->id, s->title);
    if (o && s->command) type_const(o, name);
    if (o && codec_exact_numbers(o)) cJSON_Delete(o), o = NULL;   /* 2^53 - 1 as written */
    return o;
  }
  return NULL;
}
