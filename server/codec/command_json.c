/* Parsing and validation of the client messages of mmsim.v1 (protocol/README.md): JSON text
 * in, a Command or an error code with a message naming the field out. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/command.h"
#include "codec/command_internal.h"

#define SAFE_INT 9007199254740992.0     /* 2^53 */

static const char *const command_names[CMD_COUNT] = {
  "subscribe", "set_gains", "disturbance", "clear_disturbances", "pause", "resume", "reset",
  "step", "set_time_scale", "set_trajectory", "set_resolver", "get_state", "ping", "auth",
  "create_room", "join_room", "leave_room", "list_rooms", "close_room", "get_scenario", "set_controller"};
const char *const codec_error_names[CERR_COUNT + 1] = {
  "none", "bad_json", "bad_type", "unknown_field", "bad_field", "not_finite", "out_of_range",
  "too_large", "not_paused", "solver_failed", "internal", "forbidden", "rate_limited",
  "not_found", "limit_reached", "wrong_clock", "end_of_run", "unsupported", NULL};

/* names[i] of a list of n, or NULL */
static const char *name_of(const char *const *names, int n, int i) { return i >= 0 && i < n ? names[i] : NULL; }
const char *codec_command_name(CommandType t) { return name_of(command_names, CMD_COUNT, (int)t); }
const char *codec_error_name(CommandErrorCode c) { return name_of(codec_error_names, CERR_COUNT, (int)c); }
const char *codec_dist_kind_name(DistKind k) { return name_of(codec_dist_kinds, DIST_WIND + 1, (int)k); }
const char *codec_field_name(int bit) { return name_of(codec_frame_fields, FRAME_F_COUNT, bit); }

CommandLimits codec_command_limits(double force_limit) {
  CommandLimits l = {1.0, 120.0, 1e10, force_limit, 100.0, 10000, 60.0, NULL};
  return l;
}

/* ---- errors ------------------------------------------------------------------------------ */

/* copy at most cap-1 bytes of s without cutting a UTF-8 sequence */
static void copy_utf8(char *dst, size_t cap, const char *s) {
  size_t n = strlen(s);
  if (n >= cap) {
    n = cap - 1;
    while (n > 0 && ((unsigned char)s[n] & 0xC0) == 0x80) n--;
  }
  memcpy(dst, s, n);
  dst[n] = '\0';
}

int codec_command_error(CommandError *e, CommandErrorCode code, const char *field, const char *text) {
  char all[sizeof e->field + 2 + sizeof e->message];   /* "field: text", cut once at the end */
  e->code = code;
  copy_utf8(e->field, sizeof e->field, field ? field : "");
  snprintf(all, sizeof all, "%s%s%s", e->field, e->field[0] ? ": " : "", text);
  copy_utf8(e->message, sizeof e->message, all);
  return -1;
}

/* always returns -1; the message is "field: text" (or text alone without a field) */
static int fail(CommandError *e, CommandErrorCode code, const char *field, const char *fmt, ...) {
  char text[200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  return codec_command_error(e, code, field, text);
}

/* the request id as JSON text */
static int read_id(const cJSON *it, Command *out, CommandError *e) {
  if (cJSON_IsString(it)) {
    const unsigned char *s = (const unsigned char *)it->valuestring;
    size_t chars = 0;
    for (const unsigned char *p = s; *p; p++) chars += (*p & 0xC0) != 0x80;
    if (chars > CMD_ID_MAX)
      return fail(e, CERR_BAD_FIELD, "id", "a string id has at most %d characters (got %zu)",
                  CMD_ID_MAX, chars);
    char *o = out->id;
    *o++ = '"';
    for (const unsigned char *p = s; *p; p++) {
      if (*p == '"' || *p == '\\') { *o++ = '\\'; *o++ = (char)*p; }
      else if (*p < 0x20) o += sprintf(o, "\\u%04x", *p);
      else *o++ = (char)*p;
    }
    *o++ = '"';
    *o = '\0';
  } else if (cJSON_IsNumber(it)) {
    double v = it->valuedouble;
    if (!(isfinite(v) && v == floor(v) && fabs(v) < SAFE_INT))
      return fail(e, CERR_BAD_FIELD, "id", "a numeric id must be an integer within +-2^53");
    snprintf(out->id, sizeof out->id, "%.0f", v);
  } else {
    return fail(e, CERR_BAD_FIELD, "id", "expected a string or an integer");
  }
  out->has_id = 1;
  return 0;
}

/* ---- the commands of a table (command_fields.c) ------------------------------------------ */

int codec_command_fields_error(const FieldsCtx *ctx, const char *err, CommandError *e) {
  static const CommandErrorCode codes[] = {CERR_BAD_FIELD, CERR_BAD_FIELD, CERR_UNKNOWN_FIELD, CERR_NOT_FINITE,
                                           CERR_OUT_OF_RANGE};
  size_t skip = ctx->field[0] ? strlen(ctx->field) + 2 : strncmp(err, "root: ", 6) == 0 ? 6 : 0;
  return codec_command_error(e, codes[ctx->code], ctx->field, strlen(err) >= skip ? err + skip : err);
}

/* ---- entry points -------------------------------------------------------------------------- */

int codec_parse_command(const char *buf, size_t len, const CommandLimits *lim, Command *out,
                        CommandError *e) {
  memset(out, 0, offsetof(Command, u));
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  if (len > CMD_MAX_BYTES)
    return fail(e, CERR_TOO_LARGE, "", "message of %zu bytes is larger than %d bytes", len, CMD_MAX_BYTES);
  if (!codec_utf8_valid((const unsigned char *)buf, len))
    return fail(e, CERR_BAD_JSON, "", "message is not valid UTF-8");
  if (codec_json_check(buf, len, e)) return -1;
  cJSON *root = cJSON_ParseWithLength(buf, len);
  if (!root) return fail(e, CERR_INTERNAL, "", "out of memory reading the message");
  int rc = codec_command_from_json(root, lim, out, e);
  cJSON_Delete(root);
  return rc;
}

int codec_command_from_json(const cJSON *root, const CommandLimits *lim, Command *out,
                            CommandError *e) {
  double range[CMD_R_COUNT][2];
  char err[512];
  int t = 0;
  memset(out, 0, offsetof(Command, u));
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  if (!cJSON_IsObject(root)) return fail(e, CERR_BAD_JSON, "", "a message must be a JSON object");
  const cJSON *id = cJSON_GetObjectItemCaseSensitive(root, "id"), *type = cJSON_GetObjectItemCaseSensitive(root, "type");
  if (id && read_id(id, out, e)) return -1;
  if (!type) return fail(e, CERR_BAD_TYPE, "type", "missing (every message has a \"type\")");
  if (!cJSON_IsString(type)) return fail(e, CERR_BAD_TYPE, "type", "expected a string");
  while (t < CMD_COUNT && strcmp(type->valuestring, command_names[t]) != 0) t++;
  if (t == CMD_COUNT) {
    char got[64];
    copy_utf8(got, sizeof got, type->valuestring);
    return fail(e, CERR_BAD_TYPE, "type", "unknown message type \"%s\"", got);
  }
  out->type = (CommandType)t;
  codec_command_ranges(lim, range);
  FieldsCtx ctx = {.items = 1, .range = (const double (*)[2])range, .user = (void *)lim};
  memset(&out->u, 0, sizeof out->u);
  if (fields_read(root, "", codec_command_table(out->type), out, &ctx, err, sizeof err))
    return codec_command_fields_error(&ctx, err, e);
  return 0;
}

int codec_command_changes_sim(CommandType t) {
  return t != CMD_SUBSCRIBE && t != CMD_GET_STATE && t != CMD_PING && t != CMD_AUTH &&
         t != CMD_JOIN_ROOM && t != CMD_LEAVE_ROOM && t != CMD_LIST_ROOMS && t != CMD_GET_SCENARIO &&
         t >= 0 && t < CMD_COUNT;
}
