/* The server's room messages (protocol/README.md, "Rooms"): the room list of GET /rooms and
 * list_rooms, and the acks that name a room. Built with cJSON, which escapes the names and
 * messages; rare messages, so the allocation does not matter. */
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/frame.h"

static cJSON *room_json(const RoomSummary *r) {
  cJSON *o = cJSON_CreateObject();
  if (!o) return NULL;
  cJSON_AddStringToObject(o, "id", r->id);
  cJSON_AddStringToObject(o, "name", r->name);
  cJSON_AddStringToObject(o, "clock", r->clock);
  cJSON_AddNumberToObject(o, "t", r->t);
  cJSON_AddNumberToObject(o, "clients", r->clients);
  cJSON_AddBoolToObject(o, "failed", r->failed);
  cJSON_AddStringToObject(o, "run_state", r->run_state);
  if (r->failure && r->failure[0]) cJSON_AddStringToObject(o, "failure", r->failure);
  else cJSON_AddNullToObject(o, "failure");
  cJSON_AddNumberToObject(o, "lap", r->lap);
  if (r->kind) cJSON_AddStringToObject(o, "kind", r->kind);
  return o;
}

/* o printed into buf; the length or -1. Deletes o. */
static int print_into(cJSON *o, char *buf, size_t cap) {
  int ok = o && cJSON_PrintPreallocated(o, buf, (int)(cap > 0x7fffffff ? 0x7fffffff : cap), 0);
  cJSON_Delete(o);
  return ok ? (int)strlen(buf) : -1;
}

/* the id is JSON text already (Command.id): parse it back to put it in place */
static void add_id(cJSON *o, const char *id_json) {
  if (!id_json) return;
  cJSON *id = cJSON_Parse(id_json);
  if (id) cJSON_AddItemToObject(o, "id", id);
}

int codec_encode_rooms(char *buf, size_t cap, const RoomSummary *rooms, int n, int type_rooms,
                       const char *id_json) {
  cJSON *o = cJSON_CreateObject(), *list = cJSON_CreateArray();
  if (!o || !list) {
    cJSON_Delete(o);
    cJSON_Delete(list);
    return -1;
  }
  if (type_rooms) {
    cJSON_AddStringToObject(o, "type", "rooms");
    add_id(o, id_json);
  }
  for (int i = 0; i < n; i++) cJSON_AddItemToArray(list, room_json(&rooms[i]));
  cJSON_AddItemToObject(o, "rooms", list);
  return print_into(o, buf, cap);
}

int codec_encode_room_ack(char *buf, size_t cap, CommandType type, const char *id_json, double t,
                          const RoomSummary *room) {
  cJSON *o = cJSON_CreateObject();
  if (!o) return -1;
  cJSON_AddStringToObject(o, "type", "ack");
  add_id(o, id_json);
  cJSON_AddStringToObject(o, "command", codec_command_name(type));
  cJSON_AddNumberToObject(o, "t", t);
  cJSON_AddStringToObject(o, "room", room->id);
  cJSON_AddStringToObject(o, "name", room->name);
  cJSON_AddStringToObject(o, "clock", room->clock);
  return print_into(o, buf, cap);
}
