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

static int fail(CommandError *e, CommandErrorCode code, const char *field, const char *fmt, ...) {
  char msg[400];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  e->code = code;
  snprintf(e->field, sizeof e->field, "%s", field);
  if (field[0]) snprintf(e->message, sizeof e->message, "%s: %s", field, msg);
  else snprintf(e->message, sizeof e->message, "%s", msg);
  return -1;
}

static int check_keys(const cJSON *obj, const char *const allowed[], const char *type, CommandError *e) {
  for (const cJSON *it = obj->child; it; it = it->next) {
    int ok = 0;
    for (int i = 0; allowed[i] && !ok; i++) ok = strcmp(it->string, allowed[i]) == 0;
    if (!ok) {
      char key[48];
      snprintf(key, sizeof key, "%.40s", it->string);
      return fail(e, CERR_UNKNOWN_FIELD, key, "not a member of %s", type);
    }
  }
  return 0;
}

/* a string of 1..cap-1 bytes whose characters all pass ok() (NULL: any but control chars) */
static int read_name(const cJSON *it, const char *field, char *out, size_t cap, int (*ok)(int),
                     const char *what, CommandError *e) {
  if (!it) return fail(e, CERR_BAD_FIELD, field, "missing (expected %s)", what);
  if (!cJSON_IsString(it)) return fail(e, CERR_BAD_FIELD, field, "expected %s", what);
  size_t n = strlen(it->valuestring);
  if (n < 1 || n >= cap) return fail(e, CERR_OUT_OF_RANGE, field, "must have 1..%zu bytes (got %zu)", cap - 1, n);
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)it->valuestring[i];
    if (ok ? !ok(c) : c < 0x20 || c == 0x7f) {
      if (c >= 0x20 && c < 0x7f) return fail(e, CERR_BAD_FIELD, field, "expected %s ('%c' at offset %zu is not allowed)", what, c, i);
      return fail(e, CERR_BAD_FIELD, field, "expected %s (byte 0x%02x at offset %zu is not allowed)", what, c, i);
    }
  }
  memcpy(out, it->valuestring, n + 1);
  return 0;
}

static int id_char(int c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_';
}

static int file_char(int c) { return id_char(c) || c == '.'; }

/* a scenario object may not reach for the server's files: no "file" in its disturbances */
static int names_a_file(const cJSON *scenario) {
  const cJSON *d = cJSON_GetObjectItemCaseSensitive(scenario, "disturbances");
  const cJSON *one = cJSON_GetObjectItemCaseSensitive(scenario, "disturbance");
  const cJSON *it;
  cJSON_ArrayForEach(it, d) if (cJSON_GetObjectItemCaseSensitive(it, "file")) return 1;
  return one && cJSON_GetObjectItemCaseSensitive(one, "file") != NULL;
}

/* "duration" (s, >= 0; 0 = no end) and "end" ("hold" | "restart") override the scenario's */
static int read_overrides(const cJSON *root, Command *out, CommandError *e) {
  const cJSON *d = cJSON_GetObjectItemCaseSensitive(root, "duration");
  const cJSON *end = cJSON_GetObjectItemCaseSensitive(root, "end");
  out->u.room.duration = -1.0;
  out->u.room.end = -1;
  if (d) {
    if (!cJSON_IsNumber(d)) return fail(e, CERR_BAD_FIELD, "duration", "expected a number of seconds (0 = no end)");
    if (!(d->valuedouble >= 0.0 && d->valuedouble <= 1e9))
      return fail(e, CERR_OUT_OF_RANGE, "duration", "must be in [0, 1e9] s, 0 = no end (got %.17g)", d->valuedouble);
    out->u.room.duration = d->valuedouble;
  }
  if (end) {
    if (!cJSON_IsString(end) || (strcmp(end->valuestring, "hold") != 0 && strcmp(end->valuestring, "restart") != 0))
      return fail(e, CERR_BAD_FIELD, "end", "expected \"hold\" or \"restart\"");
    out->u.room.end = end->valuestring[0] == 'h' ? SIM_END_HOLD : SIM_END_RESTART;
  }
  return 0;
}

static int read_scenario(const cJSON *sc, Command *out, char *err, size_t errlen, CommandError *e);

static int parse_create(const cJSON *root, const CommandLimits *lim, Command *out, CommandError *e) {
  static const char *const keys[] = {"type", "id", "scenario", "clock", "name", "duration", "end", NULL};
  if (check_keys(root, keys, "create_room", e)) return -1;
  if (read_overrides(root, out, e)) return -1;
  const cJSON *clock = cJSON_GetObjectItemCaseSensitive(root, "clock");
  if (clock) {
    if (!cJSON_IsString(clock) || (strcmp(clock->valuestring, "realtime") != 0 &&
                                   strcmp(clock->valuestring, "lockstep") != 0))
      return fail(e, CERR_BAD_FIELD, "clock", "expected \"realtime\" or \"lockstep\"");
    out->u.room.lockstep = clock->valuestring[0] == 'l';
  }
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(root, "name");
  if (name && read_name(name, "name", out->u.room.name, sizeof out->u.room.name, NULL,
                        "a room name without control characters", e))
    return -1;
  const cJSON *sc = cJSON_GetObjectItemCaseSensitive(root, "scenario");
  if (!sc) return fail(e, CERR_BAD_FIELD, "scenario", "missing (expected a scenario object or the name of a file in the server's scenario folder)");
  if (cJSON_IsString(sc)) {
    if (read_name(sc, "scenario", out->u.room.file, sizeof out->u.room.file, file_char,
                  "a file name (letters, digits, '-', '_', '.') in the server's scenario folder", e))
      return -1;
    if (out->u.room.file[0] == '.')
      return fail(e, CERR_BAD_FIELD, "scenario", "a file name may not start with '.'");
    return 0;
  }
  if (!cJSON_IsObject(sc)) return fail(e, CERR_BAD_FIELD, "scenario", "expected a scenario object or a file name");
  if (names_a_file(sc))
    return fail(e, CERR_BAD_FIELD, "scenario.disturbances", "a scenario sent over the network may not name files on the server: give the csv rows inline");
  char err[400];
  cJSON *copy = NULL;
  if (cJSON_IsString(cJSON_GetObjectItemCaseSensitive(sc, "robot"))) {
    /* a robot by name: from the server's robot folder, put inline in a copy */
    if (!(copy = cJSON_Duplicate(sc, 1))) return fail(e, CERR_INTERNAL, "", "out of memory");
    if (codec_served_robot(copy, lim->robot_dir, err, sizeof err) != 0) {
      cJSON_Delete(copy);
      return fail(e, CERR_BAD_FIELD, "robot", "%s", err + strlen("robot: "));
    }
    sc = copy;
  }
  int rc = read_scenario(sc, out, err, sizeof err, e);
  cJSON_Delete(copy);
  return rc;
}

/* an inline scenario (files already refused) into the Command */
static int read_scenario(const cJSON *sc, Command *out, char *err, size_t errlen, CommandError *e) {
  if (codec_scenario_doc_is_spatial(sc, NULL)) {
    SpatialDef *sd = malloc(sizeof *sd);
    if (!sd) return fail(e, CERR_INTERNAL, "", "out of memory");
    if (codec_spatial_scenario_from_json(sc, sd, NULL, err, errlen) != 0) {
      free(sd);
      return fail(e, CERR_OUT_OF_RANGE, "scenario", "%s", err);
    }
    out->u.room.spatial = sd;
    return 0;
  }
  SimDef *def = malloc(sizeof *def);
  if (!def) return fail(e, CERR_INTERNAL, "", "out of memory");
  if (codec_scenario_from_json(sc, def, NULL, err, errlen) != 0) {
    free(def);
    return fail(e, CERR_OUT_OF_RANGE, "scenario", "%s", err);
  }
  out->u.room.scenario = def;
  return 0;
}

int codec_parse_room_command(const cJSON *root, const CommandLimits *lim, Command *out, CommandError *e) {
  memset(&out->u.room, 0, sizeof out->u.room);
  if (out->type == CMD_CREATE_ROOM) return parse_create(root, lim, out, e);
  static const char *const keys[] = {"type", "id", "room", NULL};
  const char *type = out->type == CMD_JOIN_ROOM ? "join_room" : "close_room";
  if (check_keys(root, keys, type, e)) return -1;
  return read_name(cJSON_GetObjectItemCaseSensitive(root, "room"), "room", out->u.room.room,
                   sizeof out->u.room.room, id_char, "a room id (letters, digits, '-', '_')", e);
}

void codec_command_release(Command *c) {
  if (!c || c->type != CMD_CREATE_ROOM) return;
  if (c->u.room.scenario) {
    codec_scenario_free(c->u.room.scenario);
    free(c->u.room.scenario);
    c->u.room.scenario = NULL;
  }
  if (c->u.room.spatial) {
    codec_spatial_scenario_free(c->u.room.spatial);
    free(c->u.room.spatial);
    c->u.room.spatial = NULL;
  }
}

int codec_command_is_room_request(CommandType t) { return t >= CMD_CREATE_ROOM && t <= CMD_CLOSE_ROOM; }
