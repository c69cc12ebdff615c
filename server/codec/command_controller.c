/* set_controller (protocol/README.md): {"type": "set_controller", "controller": {"law": "pd" |
 * "pd_ff" | "ctc", "omega_n", "zeta", "cable_model": "rigid" | "robot"}}. The shape is checked here; the numbers per body are
 * read against the room's robot when the command is applied (codec_controller_from_json), since
 * the codec does not know the robot. */
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/command.h"
#include "codec/command_internal.h"

/* a number, an array of at most 6 numbers, or an object of at most ROBOT_MAX_BODIES of those */
static int check_set(const cJSON *it, const char *path, int depth, CommandError *e) {
  char f[160];
  if (cJSON_IsNumber(it)) return 0;
  if (cJSON_IsArray(it)) {
    int i = 0;
    if (cJSON_GetArraySize(it) > 6) return codec_command_error(e, CERR_BAD_FIELD, path, "at most 6 numbers per body");
    for (const cJSON *c = it->child; c; c = c->next, i++)
      if (!cJSON_IsNumber(c)) {
        snprintf(f, sizeof f, "%s[%d]", path, i);
        return codec_command_error(e, CERR_BAD_FIELD, f, "expected a number");
      }
    return 0;
  }
  if (depth == 0 && cJSON_IsObject(it)) {
    if (cJSON_GetArraySize(it) > ROBOT_MAX_BODIES)
      return codec_command_error(e, CERR_BAD_FIELD, path, "more bodies than a robot has");
    for (const cJSON *c = it->child; c; c = c->next) {
      snprintf(f, sizeof f, "%s.%.31s", path, c->string);
      if (strlen(c->string) >= 32) return codec_command_error(e, CERR_BAD_FIELD, f, "not a body name (too long)");
      if (check_set(c, f, 1, e)) return -1;
    }
    return 0;
  }
  return codec_command_error(e, CERR_BAD_FIELD, path,
                             depth ? "expected a number or an array of numbers"
                                   : "expected a number, an array of numbers or an object keyed by body names");
}

int codec_parse_controller_command(const cJSON *root, Command *out, CommandError *e) {
  static const char *const laws[] = {"pd", "pd_ff", "ctc", NULL};
  const cJSON *ctl = cJSON_GetObjectItemCaseSensitive(root, "controller");
  for (const cJSON *c = root->child; c; c = c->next)
    if (strcmp(c->string, "type") && strcmp(c->string, "id") && strcmp(c->string, "controller")) {
      char got[40];
      snprintf(got, sizeof got, "%.32s", c->string);
      return codec_command_error(e, CERR_UNKNOWN_FIELD, got, "not a field of set_controller (type, id, controller)");
    }
  if (!ctl) return codec_command_error(e, CERR_BAD_FIELD, "controller", "missing ({\"law\": \"pd\" | \"pd_ff\" | \"ctc\", ...})");
  if (!cJSON_IsObject(ctl)) return codec_command_error(e, CERR_BAD_FIELD, "controller", "expected an object");
  for (const cJSON *c = ctl->child; c; c = c->next)
    if (strcmp(c->string, "law") && strcmp(c->string, "omega_n") && strcmp(c->string, "zeta") &&
        strcmp(c->string, "cable_model")) {
      char got[48];
      snprintf(got, sizeof got, "controller.%.32s", c->string);
      return codec_command_error(e, CERR_UNKNOWN_FIELD, got, "not a field of a controller (law, omega_n, zeta, cable_model)");
    }
  const cJSON *cm = cJSON_GetObjectItemCaseSensitive(ctl, "cable_model");
  if (cm && !(cJSON_IsString(cm) && (strcmp(cm->valuestring, "rigid") == 0 || strcmp(cm->valuestring, "robot") == 0)))
    return codec_command_error(e, CERR_BAD_FIELD, "controller.cable_model", "expected \"rigid\" or \"robot\"");
  const cJSON *law = cJSON_GetObjectItemCaseSensitive(ctl, "law");
  int known = 0;
  for (int i = 0; cJSON_IsString(law) && laws[i]; i++) known |= strcmp(law->valuestring, laws[i]) == 0;
  if (!known) return codec_command_error(e, CERR_BAD_FIELD, "controller.law", "expected \"pd\", \"pd_ff\" or \"ctc\"");
  const cJSON *wn = cJSON_GetObjectItemCaseSensitive(ctl, "omega_n"), *z = cJSON_GetObjectItemCaseSensitive(ctl, "zeta");
  if (wn && check_set(wn, "controller.omega_n", 0, e)) return -1;
  if (z && check_set(z, "controller.zeta", 0, e)) return -1;
  cJSON *copy = cJSON_Duplicate(ctl, 1);
  char *text = copy ? cJSON_PrintUnformatted(copy) : NULL;
  cJSON_Delete(copy);
  if (!text) return codec_command_error(e, CERR_INTERNAL, "", "out of memory");
  size_t n = strlen(text);
  int rc = 0;
  if (n >= sizeof out->u.controller) rc = codec_command_error(e, CERR_TOO_LARGE, "controller", "too long");
  else memcpy(out->u.controller, text, n + 1);
  cJSON_free(text);
  return rc;
}
