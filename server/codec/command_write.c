/* Writing a parsed command back as mmsim.v1 JSON (recordings, command_record.h): the inverse
 * of codec_parse_command, exact to the last bit of every number. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "codec/command.h"
#include "codec/command_internal.h"

/* a command of a table (command_fields.c), its counts from six and planar gains from g (a
 * command the room built may not have them); numbers as the shortest text that reads back */
static int table_json(const FieldTable *t, const Command *c, char *buf, size_t cap) {
  Command *w = malloc(sizeof *w);   /* 9 kB: not on the stack */
  FieldsCtx ctx = {.items = 1};
  if (!w) return -1;
  *w = *c;
  if (w->type == CMD_SET_GAINS) {
    w->u.gains.nkp = w->u.gains.nkd = w->u.gains.six ? 6 : 3;
    if (!w->u.gains.six) {
      memcpy(w->u.gains.sg.kp, w->u.gains.g.kp, sizeof w->u.gains.g.kp);
      memcpy(w->u.gains.sg.kd, w->u.gains.g.kd, sizeof w->u.gains.g.kd);
    }
  }
  if (w->type == CMD_DISTURBANCE) w->u.dist.n_F = w->u.dist.n_sigma = w->u.dist.six ? 6 : 3;
  cJSON *o = fields_write(t, w, &ctx);
  free(w);
  char *text = o && codec_exact_numbers(o) == 0 ? cJSON_PrintUnformatted(o) : NULL;
  cJSON_Delete(o);
  if (!text) return -1;
  size_t n = strlen(text);
  int rc = n < cap ? (memcpy(buf, text, n + 1), (int)n) : -1;
  cJSON_free(text);
  return rc;
}

int codec_command_to_json(const Command *c, char *buf, size_t cap) {
  const char *name = codec_command_name(c->type);
  const FieldTable *t = codec_command_table(c->type);
  if (!name || cap == 0 || c->type == CMD_AUTH) return -1;   /* a token is a secret: never written anywhere */
  if (t) return table_json(t, c, buf, cap);
  int n = snprintf(buf, cap, "{\"type\":\"%s\"}", name);   /* the room requests: never recorded */
  return n < 0 || (size_t)n >= cap ? -1 : n;
}
