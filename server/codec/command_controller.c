/* set_controller (protocol/README.md): {"type": "set_controller", "controller": {"law": "pd" |
 * "pd_ff" | "ctc", "omega_n", "zeta", "cable_model": "rigid" | "robot"}}, in field tables. The
 * shape is checked here; the controller is kept as compact JSON (exact numbers) and its numbers
 * per body are read against the room's robot when the command is applied
 * (codec_controller_from_json), since the codec does not know the robot. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/codec.h"
#include "codec/command_internal.h"
#include "codec/schema.h"

/* a number, an array of at most 6 numbers, or an object of at most ROBOT_MAX_BODIES of those */
static int check_set(const cJSON *it, const char *path, int depth, FieldsCtx *ctx, char *err, size_t errlen) {
  char f[160];
  if (cJSON_IsNumber(it)) return 0;
  if (cJSON_IsArray(it)) {
    int i = 0;
    if (cJSON_GetArraySize(it) > 6) return fields_fail(ctx, FERR_BAD, path, err, errlen, "at most 6 numbers per body");
    for (const cJSON *c = it->child; c; c = c->next, i++)
      if (!cJSON_IsNumber(c)) {
        snprintf(f, sizeof f, "%s[%d]", path, i);
        return fields_fail(ctx, FERR_BAD, f, err, errlen, "expected a number");
      }
    return 0;
  }
  if (depth == 0 && cJSON_IsObject(it)) {
    if (cJSON_GetArraySize(it) > ROBOT_MAX_BODIES) return fields_fail(ctx, FERR_BAD, path, err, errlen, "more bodies than a robot has");
    for (const cJSON *c = it->child; c; c = c->next) {
      snprintf(f, sizeof f, "%s.%.31s", path, c->string);
      if (strlen(c->string) >= 32) return fields_fail(ctx, FERR_BAD, f, err, errlen, "not a body name (too long)");
      if (check_set(c, f, 1, ctx, err, errlen)) return -1;
    }
    return 0;
  }
  return fields_fail(ctx, FERR_BAD, path, err, errlen,
                     depth ? "expected a number or an array of numbers"
                           : "expected a number, an array of numbers or an object keyed by body names");
}
static int set_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)slot;
  return it ? check_set(it, path, 0, ctx, err, errlen) : 0;
}
static const FieldHook set_hook = {set_read, NULL, NULL};

/* the controller's members, checked into a scratch struct at parse time; the schema of
 * set_controller and of controller_changed is the table that reads the controller when it is
 * applied (codec_spatial_controller_table) */
typedef struct Shape { int law, cable_model; } Shape;
static const Field shape_fields[] = {
  {.key = "law", .type = FT_ENUM, .off = offsetof(Shape, law), .flags = FIELD_REQ | FIELD_BADNAME,
   .names = codec_controller_laws},
  {.key = "omega_n", .type = FT_HOOK, .hook = &set_hook},
  {.key = "zeta", .type = FT_HOOK, .hook = &set_hook},
  {.key = "cable_model", .type = FT_ENUM, .off = offsetof(Shape, cable_model), .flags = FIELD_BADNAME, .names = codec_cable_models},
};
static const FieldTable shape_table = {shape_fields, FIELDS_N(shape_fields), sizeof(Shape), NULL, NULL, NULL, NULL};

/* the object checked by its shape, then kept as compact JSON text */
static int controller_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  Shape sh = {0};
  if (!it) return fields_fail(ctx, FERR_BAD, path, err, errlen, "missing ({\"law\": \"pd\" | \"pd_ff\" | \"ctc\", ...})");
  if (fields_read(it, path, &shape_table, &sh, ctx, err, errlen)) return -1;
  char *text = cJSON_PrintUnformatted(it);
  if (!text) return fields_fail(ctx, FERR_BAD, path, err, errlen, "out of memory");
  size_t n = strlen(text);
  int rc = 0;
  if (n >= CMD_CONTROLLER_MAX) rc = fields_fail(ctx, FERR_RANGE, path, err, errlen, "longer than %d bytes", CMD_CONTROLLER_MAX - 1);
  else memcpy(slot, text, n + 1);
  cJSON_free(text);
  return rc;
}
static cJSON *controller_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return cJSON_Parse(slot);
}
static const FieldHook controller_hook = {controller_read, controller_write, NULL};

static const Field fields[] = {
  CMD_HEAD,
  /* described by the table that reads it when the command is applied (codec_controller_from_json) */
  {.key = "controller", .type = FT_HOOK, .off = offsetof(Command, u.controller), .flags = FIELD_REQ, .hook = &controller_hook,
   .sub = &codec_spatial_controller_table},
};
const FieldTable codec_controller_table = {fields, FIELDS_N(fields), sizeof(Command), NULL, NULL, NULL, NULL};
