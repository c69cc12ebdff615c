/* The room requests of mmsim.v1 (protocol/README.md, "Rooms"): create_room, join_room and
 * close_room into a Command. A scenario sent inline is read like a scenario file, except that
 * it may not name files on the server (csv disturbances give their rows). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/codec.h"
#include "codec/command.h"
#include "codec/command_internal.h"
#include "codec/fields.h"
#include "codec/json_build.h"

/* a scenario object may not reach for the server's files: no "file" in its disturbances */
static int names_a_file(const cJSON *scenario) {
  const cJSON *d = cJSON_GetObjectItemCaseSensitive(scenario, "disturbances");
  const cJSON *one = cJSON_GetObjectItemCaseSensitive(scenario, "disturbance");
  const cJSON *it;
  cJSON_ArrayForEach(it, d) if (cJSON_GetObjectItemCaseSensitive(it, "file")) return 1;
  return one && cJSON_GetObjectItemCaseSensitive(one, "file") != NULL;
}

static int fail(FieldsCtx *ctx, const char *path, char *err, size_t errlen, const char *text) {
  return fields_fail(ctx, FERR_BAD, path, err, errlen, "%s", text);
}

/* "scenario": a scenario object, or the name of a file in the server's scenario folder */
static int file_char(int c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' || c == '.';
}
static int scenario_read(const cJSON *sc, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  Command *out = (Command *)((char *)slot - offsetof(Command, u.room));
  const CommandLimits *lim = ctx->user;
  if (!sc) return fail(ctx, path, err, errlen, "missing (expected a scenario object or the name of a file in the server's scenario folder)");
  if (cJSON_IsString(sc)) {
    if (!sc->valuestring[0] || strlen(sc->valuestring) >= CMD_FILE_MAX)
      return fields_fail(ctx, FERR_RANGE, path, err, errlen, "must have 1..%d bytes", CMD_FILE_MAX - 1);
    for (const char *c = sc->valuestring; *c; c++)
      if (!file_char(*c))
        return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected a file name (letters, digits, '-', '_', '.') in the "
                           "server's scenario folder ('%c' at offset %zu is not allowed)", *c, (size_t)(c - sc->valuestring));
    if (sc->valuestring[0] == '.') return fail(ctx, path, err, errlen, "a file name may not start with '.'");
    memcpy(out->u.room.file, sc->valuestring, strlen(sc->valuestring) + 1);
    return 0;
  }
  if (!cJSON_IsObject(sc)) return fail(ctx, path, err, errlen, "expected a scenario object or a file name");
  if (names_a_file(sc))
    return fail(ctx, "scenario.disturbances", err, errlen,
                "a scenario sent over the network may not name files on the server: give the csv rows inline");
  char msg[400];
  cJSON *copy = NULL;
  if (cJSON_IsString(cJSON_GetObjectItemCaseSensitive(sc, "robot"))) {
    /* a robot by name: from the server's robot folder, put inline in a copy */
    if (!(copy = cJSON_Duplicate(sc, 1))) return fail(ctx, "", err, errlen, "out of memory");
    if (codec_served_robot(copy, lim->robot_dir, msg, sizeof msg) != 0) {
      cJSON_Delete(copy);
      return fail(ctx, "robot", err, errlen, msg + strlen("robot: "));
    }
    sc = copy;
  }
  int spatial = codec_scenario_doc_is_spatial(sc, NULL), rc = -1;
  void *def = malloc(spatial ? sizeof(SpatialDef) : sizeof(SimDef));
  if (!def) fail(ctx, "", err, errlen, "out of memory");
  else if (codec_scenario_read(sc, NULL, spatial, def, msg, sizeof msg) != 0) {
    free(def);
    fields_fail(ctx, FERR_RANGE, "scenario", err, errlen, "%s", msg);
  } else {
    if (spatial) out->u.room.spatial = def;
    else out->u.room.scenario = def;
    rc = 0;
  }
  cJSON_Delete(copy);
  return rc;
}
static const FieldHook scenario_hook = {
  scenario_read, NULL,
  "{\"oneOf\": [{\"type\": \"object\", \"description\": \"a scenario (docs/scenario.md); csv disturbances give their rows, "
  "no files\"}, {\"type\": \"string\", \"pattern\": \"^[A-Za-z0-9_-][A-Za-z0-9_.-]{0,126}$\", \"description\": \"a file in "
  "the server's scenario folder (--scenario-dir), .json optional\"}]}"};

/* "end" absent: -1, the scenario's (as "duration", whose default says so) */
static int create_rules(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path, (void)ctx, (void)err, (void)errlen;
  if (!cJSON_GetObjectItemCaseSensitive(obj, "end")) ((Command *)s)->u.room.end = -1;
  return 0;
}
static const char *const clocks[] = {"realtime", "lockstep", NULL};
static const int end_values[] = {SIM_END_HOLD, SIM_END_RESTART};   /* of codec_run_ends, the scenario's "end" */
#define R(m) offsetof(Command, u.room.m)
static const Field create_fields[] = {
  CMD_HEAD,
  {.key = "duration", .type = FT_NUM, .off = R(duration), .hi = 1e9, .def = -1, .unit = "s",   /* absent: the scenario's */
   .doc = "replaces the scenario's duration (s); 0 = the run never ends (a lock-step room steps on past the scenario's end)"},
  {.key = "end", .type = FT_ENUM, .off = R(end), .flags = FIELD_BADNAME, .names = codec_run_ends, .values = end_values,
   .doc = "replaces the scenario's end: what happens at the end of the run"},
  {.key = "clock", .type = FT_ENUM, .off = R(lockstep), .flags = FIELD_BADNAME | FIELD_DEF, .names = clocks},
  {.key = "name", .type = FT_STR, .off = R(name), .n = CMD_ROOM_NAME_MAX, .flags = FIELD_PRINT},
  {.key = "scenario", .type = FT_HOOK, .off = R(room), .flags = FIELD_REQ, .hook = &scenario_hook},
};
const FieldTable codec_create_room_table = {create_fields, FIELDS_N(create_fields), sizeof(Command), NULL, NULL, create_rules, NULL};

static const Field room_fields[] = {
  CMD_HEAD,
  {.key = "room", .type = FT_STR, .off = R(room), .n = CMD_ROOM_ID_MAX, .flags = FIELD_REQ, .chars = "A-Za-z0-9_-",
   .doc = "a room id: main, r1, r2, ..."},
};
const FieldTable codec_room_table = {room_fields, FIELDS_N(room_fields), sizeof(Command), NULL, NULL, NULL, NULL};

void codec_command_release(Command *c) {
  if (!c || c->type != CMD_CREATE_ROOM) return;
  codec_scenario_free(c->u.room.scenario);
  if (c->u.room.spatial) codec_spatial_scenario_free(c->u.room.spatial);
  free(c->u.room.scenario);
  free(c->u.room.spatial);
  c->u.room.scenario = NULL;
  c->u.room.spatial = NULL;
}

int codec_command_is_room_request(CommandType t) { return t >= CMD_CREATE_ROOM && t <= CMD_CLOSE_ROOM; }
