/* The lines of a session recording (command_record.h): written with snprintf and cJSON's
 * printer, read with cJSON, whose numbers are parsed once from their text (strtod), so the
 * %.17g times and command members come back bit for bit. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/codec.h"
#include "codec/command_internal.h"
#include "codec/command_record.h"

static const char scenario_head[] = "{\"type\":\"scenario\",\"scenario\":";

/* def (spatial: a SpatialDef, the body-named form, its numbers as the shortest text that reads
 * back exactly) as the text of a scenario line; NULL if out of memory */
static char *print_def(const void *def, int spatial) {
  cJSON *j = spatial ? codec_spatial_scenario_to_json(def) : codec_scenario_to_json(def);
  char *text = j && (!spatial || codec_exact_numbers(j) == 0) ? cJSON_PrintUnformatted(j) : NULL;
  cJSON_Delete(j);
  return text;
}
static void release_def(void *def, int spatial) {
  if (spatial) codec_spatial_scenario_free(def);
  else codec_scenario_free(def);
}

char *codec_record_scenario(const void *def, int spatial, void *canon, char *err, size_t errlen) {
  /* cJSON prints 15 digits when they read back within an ulp (and degrees of rotations read
   * back within an ulp): print, read, print again until the text reads back into a definition
   * that prints as the same text (at most one more round) */
  char *text = print_def(def, spatial), *line = NULL;
  int have = 0, stable = 0;
  for (int round = 0; text && round < 4; round++) {
    cJSON *back = NULL;
    if (have) release_def(canon, spatial);
    have = 0;
    if (codec_parse(text, strlen(text), "scenario", &back, err, errlen) != 0) break;
    int rc = codec_scenario_read(back, NULL, spatial, canon, err, errlen);
    cJSON_Delete(back);
    if (rc != 0) break;
    have = 1;
    char *again = print_def(canon, spatial);
    int same = again && strcmp(again, text) == 0;
    free(text);
    text = again;
    if ((stable = same)) break;
  }
  if (!text) snprintf(err, errlen, "out of memory");
  else if (have && !stable) snprintf(err, errlen, "scenario: its numbers do not print stably");
  if (!text || !have || !stable) goto fail;
  size_t n = strlen(text), h = sizeof scenario_head - 1;
  if (!(line = malloc(h + n + 3))) {
    snprintf(err, errlen, "out of memory");
    goto fail;
  }
  memcpy(line, scenario_head, h);
  memcpy(line + h, text, n);
  memcpy(line + h + n, "}\n", 3);
  free(text);
  return line;
fail:
  if (have) release_def(canon, spatial);
  free(text);
  return NULL;
}

/* v as the shortest %.*g text that reads back as v; of the fewest digits that do, the shorter
 * text: 20, not 2e+01 (%.2g against %.1g) — the text of trying every precision from 1 to 17, with
 * two printf calls for most numbers. A normal double whose %.15g reads back has no shorter text
 * of other digits (DBL_DIG: a decimal of at most 15 digits reads back only as itself): that text,
 * or the exponent form of its k significant digits when %.15g wrote them positionally and %.kg
 * would not (the shorter, a tie to the exponent), or its positional twin at 16 or 17 digits (the
 * shorter). Else 16 and 17 digits are tried (a subnormal: every precision). */
static void exact_text(double v, char buf[32]) {
  static const char *const g[18] = {"", "%.1g", "%.2g", "%.3g", "%.4g", "%.5g", "%.6g", "%.7g", "%.8g", "%.9g",
                                    "%.10g", "%.11g", "%.12g", "%.13g", "%.14g", "%.15g", "%.16g", "%.17g"};
  char cand[32];
  snprintf(buf, 32, g[15], v);
  if (fabs(v) < DBL_MIN || strtod(buf, NULL) != v) {
    int prec = fabs(v) < DBL_MIN ? 1 : 16;
    for (; prec <= 17; prec++) {
      snprintf(buf, 32, g[prec], v);
      if (strtod(buf, NULL) == v) break;
    }
    /* an exponent form may have a shorter positional twin with more digits of precision */
    for (int more = prec + 1; strchr(buf, 'e') && more <= 17; more++) {
      snprintf(cand, sizeof cand, g[more], v);
      if (strlen(cand) < strlen(buf) && strtod(cand, NULL) == v) memcpy(buf, cand, sizeof cand);
    }
    return;
  }
  /* x the decimal exponent and k the significant digits where they matter: %.kg writes an
   * exponent form for x >= k, which a positional text allows only as an integer with trailing
   * zeros (any other has x < k: x = -1 here) */
  const char *e = strchr(buf, 'e'), *m = buf + (buf[0] == '-');
  int k = (int)strlen(m), x = e ? atoi(e + 1) : -1;
  if (!e && !strchr(m, '.') && m[0] != '0')
    for (x = k - 1; k > 1 && m[k - 1] == '0'; k--) continue;
  if (e ? x >= 15 && x <= 16 : x >= k) {
    snprintf(cand, sizeof cand, g[e ? x + 1 : k], v);
    if (e ? strlen(cand) < strlen(buf) && strtod(cand, NULL) == v : strlen(cand) <= strlen(buf)) memcpy(buf, cand, sizeof cand);
  }
}

/* numbers as the shortest text that reads back to the same double (cJSON prints 15 digits
 * when they come back within an ulp: an export must run the very bits the room runs) */
int codec_exact_numbers(cJSON *item) {
  for (cJSON *it = item; it; it = it->next) {
    if (cJSON_IsNumber(it) && isfinite(it->valuedouble)) {
      char buf[32];
      exact_text(it->valuedouble, buf);
      char *text = malloc(strlen(buf) + 1);
      if (!text) return -1;
      memcpy(text, buf, strlen(buf) + 1);
      it->type = cJSON_Raw;
      it->valuestring = text;
    }
    if (it->child && codec_exact_numbers(it->child) != 0) return -1;
  }
  return 0;
}

/* the reply around def's scenario; the id as the client wrote it */
char *codec_encode_scenario_reply(const void *def, int spatial, const char *room, double t, const char *id_json, char *err,
                                  size_t errlen) {
  cJSON *msg = cJSON_CreateObject(), *sc = spatial ? codec_spatial_scenario_to_json(def) : codec_scenario_to_json(def);
  char *out = NULL;
  if (msg && sc && cJSON_AddStringToObject(msg, "type", "scenario") && (!id_json || cJSON_AddRawToObject(msg, "id", id_json)) &&
      cJSON_AddStringToObject(msg, "room", room ? room : "") && cJSON_AddNumberToObject(msg, "t", t) &&
      cJSON_AddItemToObject(msg, "scenario", sc)) {
    sc = NULL;
    if (codec_exact_numbers(msg->child) == 0) out = cJSON_PrintUnformatted(msg);
  }
  cJSON_Delete(sc);
  cJSON_Delete(msg);
  if (!out) snprintf(err, errlen, "out of memory");
  return out;
}

/* c by its table (command_fields.c), numbers as the shortest text that reads back; never auth (a
 * token is a secret: never written anywhere) */
int codec_command_to_json(const Command *c, char *buf, size_t cap) {
  const FieldTable *t = codec_command_table(c->type);
  FieldsCtx ctx = {.items = 1};
  cJSON *o = t && c->type != CMD_AUTH ? fields_write(t, c, &ctx) : NULL;
  char *text = o && codec_exact_numbers(o) == 0 ? cJSON_PrintUnformatted(o) : NULL;
  cJSON_Delete(o);
  size_t n = text ? strlen(text) : cap;
  int rc = n < cap ? (memcpy(buf, text, n + 1), (int)n) : -1;
  cJSON_free(text);
  return rc;
}

static int finish(int n, size_t cap) { return n < 0 || (size_t)n >= cap ? -1 : n; }
static const char *const kinds[] = {"scenario", "command", "restart", "failure", "end", NULL};   /* by RecordKind */

int codec_record_command(char *buf, size_t cap, double t, const Command *c, int end_of_run) {
  int head = snprintf(buf, cap, "{\"type\":\"%s\",\"t\":%.17g,\"command\":", kinds[REC_COMMAND], t);
  if (finish(head, cap) < 0) return -1;
  int body = codec_command_to_json(c, buf + head, cap - (size_t)head);
  if (body < 0) return -1;
  size_t at = (size_t)head + (size_t)body;
  int tail = snprintf(buf + at, cap - at, end_of_run ? ",\"source\":\"end_of_run\"}\n" : "}\n");
  return finish(tail, cap - at) < 0 ? -1 : (int)at + tail;
}

int codec_record_failure(char *buf, size_t cap, double t, const char *message) {
  cJSON *s = cJSON_CreateString(message ? message : "");
  char *m = s ? cJSON_PrintUnformatted(s) : NULL;   /* the message, quoted and escaped */
  cJSON_Delete(s);
  if (!m) return -1;
  int n = snprintf(buf, cap, "{\"type\":\"%s\",\"t\":%.17g,\"message\":%s}\n", kinds[REC_FAILURE], t, m);
  free(m);
  return finish(n, cap);
}

/* a line of no members but its type and time: the end of a run, the server's stop */
static int time_line(char *buf, size_t cap, RecordKind k, double t) {
  return finish(snprintf(buf, cap, "{\"type\":\"%s\",\"t\":%.17g}\n", kinds[k], t), cap);
}
int codec_record_end(char *buf, size_t cap, double t) { return time_line(buf, cap, REC_END, t); }
int codec_record_restart(char *buf, size_t cap, double t) { return time_line(buf, cap, REC_RESTART, t); }

/* the scenario of a scenario line into def (the short form) or, when it is the body-named form
 * (or def is NULL), sdef */
static int scenario_line(const cJSON *root, SimDef *def, SpatialDef *sdef, int *spatial, char *err, size_t errlen) {
  static const char *const keys[] = {"type", "scenario", NULL};
  const cJSON *s = cJSON_GetObjectItemCaseSensitive(root, "scenario");
  if (!def && !sdef) return codec_errorf(err, errlen, "scenario: only the first line may be one");
  if (codec_check_keys(root, "", keys, err, errlen)) return -1;
  if (!cJSON_IsObject(s)) return codec_errorf(err, errlen, "scenario: expected an object");
  *spatial = sdef && (!def || codec_scenario_doc_is_spatial(s, NULL));
  return codec_scenario_read(s, NULL, *spatial, *spatial ? (void *)sdef : def, err, errlen);
}

/* "t": a finite number >= 0 */
static const Field t_field = {.key = "t", .type = FT_NUM, .flags = FIELD_REQ, .hi = INFINITY};

int codec_record_parse(const char *line, size_t len, const CommandLimits *lim, RecordLine *out,
                       SimDef *def, SpatialDef *sdef, char *err, size_t errlen) {
  static const char *const keys[][5] = {{NULL}, {"type", "t", "command", "source", NULL}, {"type", "t", NULL},
                                        {"type", "t", "message", NULL}, {"type", "t", NULL}};
  cJSON *root = NULL;
  CommandError e;
  FieldsCtx ctx = {0};
  int rc = -1, k = 0;
  memset(out, 0, offsetof(RecordLine, cmd));
  out->end_of_run = out->spatial = 0;
  if (codec_parse(line, len, "line", &root, err, errlen) != 0) return -1;
  const cJSON *type = cJSON_GetObjectItemCaseSensitive(root, "type"), *src = cJSON_GetObjectItemCaseSensitive(root, "source");
  while (cJSON_IsString(type) && kinds[k] && strcmp(type->valuestring, kinds[k]) != 0) k++;
  out->kind = kinds[k] ? (RecordKind)k : REC_SCENARIO;   /* on error: unspecified, as end_of_run */
  if (!cJSON_IsObject(root) || !cJSON_IsString(type)) snprintf(err, errlen, "type: expected an object with a \"type\" string");
  else if (!kinds[k]) snprintf(err, errlen, "type: unknown line type \"%.40s\"", type->valuestring);
  else if (k == REC_SCENARIO) rc = scenario_line(root, def, sdef, &out->spatial, err, errlen);
  else if (fields_check_keys(root, "", keys[k], &ctx, err, errlen) ||
           fields_read_value(cJSON_GetObjectItemCaseSensitive(root, "t"), "t", &t_field, &out->t, &ctx, err, errlen))
    rc = -1;
  else if (k == REC_FAILURE) {
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(root, "message");
    if (m && !cJSON_IsString(m)) snprintf(err, errlen, "message: expected a string");
    else rc = (snprintf(out->message, sizeof out->message, "%s", m ? m->valuestring : ""), 0);
  } else if (k != REC_COMMAND) rc = 0;
  else if (src && (!cJSON_IsString(src) || strcmp(src->valuestring, "end_of_run") != 0))
    snprintf(err, errlen, "source: expected \"end_of_run\"");
  else if (codec_command_from_json(cJSON_GetObjectItemCaseSensitive(root, "command"), lim, &out->cmd, &e))
    snprintf(err, errlen, "command: %s", e.message);
  else if (!codec_command_changes_sim(out->cmd.type) || codec_command_is_room_request(out->cmd.type)) {
    codec_command_release(&out->cmd);
    snprintf(err, errlen, "command: %s does not change the simulation", codec_command_name(out->cmd.type));
  } else {
    out->end_of_run = src != NULL;
    rc = 0;
  }
  cJSON_Delete(root);
  return rc;
}
