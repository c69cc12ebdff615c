/* JSON for the model layer: ModelParams (Table 1), a model state and its stage results for
 * `mmsim model`, and the field readers, file helpers and degree conversion every codec file
 * shares. */
#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_FILE_BYTES (64L * 1024 * 1024)

int codec_errorf(char *buf, size_t n, const char *format, ...) {
  va_list ap;
  if (!buf || n == 0) return -1;
  va_start(ap, format);
  vsnprintf(buf, n, format, ap);
  va_end(ap);
  return -1;
}

/* ---- field readers ---------------------------------------------------------------------- */

int codec_check_keys(const cJSON *obj, const char *path, const char *const allowed[], char *err, size_t errlen) {
  FieldsCtx ctx = {0};
  return fields_check_keys(obj, path ? path : "", allowed, &ctx, err, errlen);
}

/* the numbers through the field tables' reader (an element's error names it: "F[2]") */
int codec_read_number(const cJSON *item, const char *path, double *out, char *err, size_t errlen) {
  FieldsCtx ctx = {0};
  return fields_read_value(item, path, &(Field){.key = "", .type = FT_NUM, .flags = FIELD_REQ}, out, &ctx, err, errlen);
}

int codec_read_numbers(const cJSON *item, const char *path, double *out, int n, char *err, size_t errlen) {
  FieldsCtx ctx = {.items = 1};
  if (n > 64) return codec_errorf(err, errlen, "%s: too many numbers", path);
  return fields_read_value(item, path, &(Field){.key = "", .type = FT_VEC, .n = n}, out, &ctx, err, errlen);
}

/* ---- files ------------------------------------------------------------------------------ */

int codec_read_file(const char *path, const char *shown, char **text, size_t *len, char *err,
                    size_t errlen) {
  return codec_read_file_max(path, shown, (size_t)MAX_FILE_BYTES, text, len, err, errlen);
}

int codec_parse(const char *text, size_t len, const char *what, cJSON **out, char *err,
                size_t errlen) {
  const char *end = NULL;
  cJSON *root = cJSON_ParseWithLengthOpts(text, len, &end, 0);
  if (root) {
    /* cJSON stops after the first value: anything but whitespace after it is an error */
    while (end < text + len && (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r'))
      end++;
    if (end < text + len) {
      cJSON_Delete(root);
      root = NULL;
    }
  }
  if (!root) {
    int line = 1, col = 1;
    if (!end || end < text || end > text + len) end = text + len;
    for (const char *c = text; c < end; c++) {
      if (*c == '\n') line++, col = 1;
      else col++;
    }
    codec_errorf(err, errlen, "%s: malformed JSON at line %d, column %d", what, line, col);
    return -1;
  }
  *out = root;
  return 0;
}

int codec_write_file(const char *path, const cJSON *obj, char *err, size_t errlen) {
  char *text = cJSON_Print(obj);
  FILE *f;
  int bad;
  if (!text) {
    codec_errorf(err, errlen, "cannot write '%s': out of memory", path);
    return -1;
  }
  f = fopen(path, "w");
  if (!f) {
    codec_errorf(err, errlen, "cannot write '%s': %s", path, strerror(errno));
    free(text);
    return -1;
  }
  bad = fputs(text, f) == EOF || fputc('\n', f) == EOF;
  bad = fclose(f) != 0 || bad;
  free(text);
  if (bad) {
    codec_errorf(err, errlen, "cannot write '%s': %s", path, strerror(errno));
    return -1;
  }
  return 0;
}

/* ---- angles ----------------------------------------------------------------------------- */

double codec_rad_from_deg(double deg) { return deg * FIELD_DEG; }

double codec_deg_from_rad(double rad) { return fields_descale(rad, FIELD_DEG); }

/* ---- model parameters: a field table (fields.h) read over the values the struct holds ---- */

_Static_assert(MODEL_NC == 4, "a scale per cable");
static const double DEG[MODEL_NC] = {FIELD_DEG, FIELD_DEG, FIELD_DEG, FIELD_DEG};   /* theta_*_deg, kept in radians */

#define P(k, m, fl) {.key = k, .type = FT_NUM, .off = offsetof(ModelParams, m), .flags = fl, .hi = INFINITY}
#define POS(k, m) P(k, m, FIELD_GT)
#define ANG(k, m) \
  {.key = k, .type = FT_VEC, .off = offsetof(ModelParams, m), .n = MODEL_NC, .scales = DEG, .doc = "deg, one per cable"}
static const Field param_fields[] = {
  POS("R_A", R_A), POS("R_B", R_B), POS("R_a", R_a), POS("R_b", R_b),
  ANG("theta_A_deg", theta_A), ANG("theta_B_deg", theta_B), ANG("theta_a_deg", theta_a), ANG("theta_b_deg", theta_b),
  POS("M", M), POS("I_M", I_M), P("rho_M", rho_M, 0), POS("m", m), POS("I_m", I_m), P("rho_m", rho_m, 0),
  POS("tau_A_max", tau_A_max), POS("tau_a_max", tau_a_max),
};
static const FieldTable param_table = {param_fields, FIELDS_N(param_fields), sizeof(ModelParams), NULL, NULL, NULL, NULL};

int codec_params_update(const cJSON *obj, ModelParams *p, char *err, size_t errlen) {
  ModelParams tmp = *p;
  FieldsCtx ctx = {.keep = 1, .items = 1};   /* an angle's error names the angle: theta_A_deg[2] */
  char msg[256];
  if (fields_read(obj, "params", &param_table, &tmp, &ctx, err, errlen)) return -1;
  /* model_check_params names the field without the "params." of the JSON path */
  if (model_check_params(&tmp, msg, sizeof msg)) return codec_errorf(err, errlen, "params.%s", msg);
  *p = tmp;
  return 0;
}

cJSON *codec_params_to_json(const ModelParams *p) {
  FieldsCtx ctx = {0};
  return fields_write(&param_table, p, &ctx);
}

int codec_read_json_file(const char *path, cJSON **root, char *err, size_t errlen) {
  return codec_read_json_file_max(path, path, (size_t)MAX_FILE_BYTES, root, err, errlen);
}

void codec_dir_of(const char *path, char *dir, size_t n) {
  const char *slash = path ? strrchr(path, '/') : NULL;
  if (!slash) codec_errorf(dir, n, ".");
  else if (slash == path) codec_errorf(dir, n, "/");
  else codec_errorf(dir, n, "%.*s", (int)(slash - path), path);
}

int codec_read_json_doc(const char *path, cJSON **root, char *dir, size_t n, char *err, size_t errlen) {
  codec_dir_of(path, dir, n);
  return codec_read_json_file(path, root, err, errlen);
}

int codec_load_params_file(const char *path, ModelParams *out, char *err, size_t errlen) {
  char msg[512];
  cJSON *root;
  ModelParams p = model_default_params();
  if (codec_read_json_file(path, &root, err, errlen)) return -1;
  int rc = codec_params_update(root, &p, msg, sizeof msg);
  if (rc) codec_errorf(err, errlen, "%s: %s", path, msg);
  else *out = p;
  cJSON_Delete(root);
  return rc;
}

int codec_write_new_file(const char *path, cJSON *obj, char *err, size_t errlen) {
  if (!obj) return codec_errorf(err, errlen, "cannot write '%s': out of memory", path);
  int rc = codec_write_file(path, obj, err, errlen);
  cJSON_Delete(obj);
  return rc;
}

/* ---- a model state and its stage results ------------------------------------------------ */

#define STATE(k, m, n_, fl) {.key = k, .type = FT_VEC, .off = offsetof(CodecModelState, m), .n = n_, .flags = fl}
static const Field state_fields[] = {
  STATE("q", q, MODEL_NQ, FIELD_REQ), STATE("qd", qd, MODEL_NQ, 0), STATE("qdd", qdd, MODEL_NQ, 0),
  STATE("tau_A", tau, MODEL_NC, 0), STATE("tau_a", tau[MODEL_NC], MODEL_NC, 0), STATE("F_D", F_D, 3, 0), STATE("F_d", F_d, 3, 0),
};
static const FieldTable state_table = {state_fields, FIELDS_N(state_fields), sizeof(CodecModelState), NULL, NULL, NULL, NULL};

int codec_model_state_parse(const char *text, size_t len, CodecModelState *out, char *err,
                            size_t errlen) {
  cJSON *root = NULL;
  CodecModelState s = {0};
  FieldsCtx ctx = {0};
  if (codec_parse(text, len, "state", &root, err, errlen)) return -1;
  int rc = fields_read(root, "state", &state_table, &s, &ctx, err, errlen);
  if (rc == 0) *out = s;
  cJSON_Delete(root);
  return rc;
}

cJSON *codec_model_eval_to_json(const CodecModelEval *ev) {
  const ModelData *d = ev->d;
  const CodecArray a[] = {
    {"L", d->L, MODEL_NC, 0}, {"alpha", ev->alpha, MODEL_NC, 0}, {"l", d->l, MODEL_NC, 0}, {"beta", ev->beta, MODEL_NC, 0},
    {"Ld", d->Ld, MODEL_NC, 0}, {"alphad", d->alphad, MODEL_NC, 0}, {"ld", d->ld, MODEL_NC, 0}, {"betad", d->betad, MODEL_NC, 0},
    {"Ldd", d->Ldd, MODEL_NC, 0}, {"alphadd", d->alphadd, MODEL_NC, 0}, {"ldd", d->ldd, MODEL_NC, 0},
    {"betadd", d->betadd, MODEL_NC, 0}, {"J_M", &d->J_M[0][0], MODEL_NC, 3}, {"J_m", &d->J_m[0][0], MODEL_NC, 3},
    {"J_Mm", &d->J_Mm[0][0], MODEL_NC, 3}, {"J_t", ev->J_t, MODEL_NT, MODEL_NQ}, {"residual", ev->residual, MODEL_NQ, 0},
    {"mass_matrix", ev->mass, MODEL_NQ, MODEL_NQ}, {"bias", ev->bias, MODEL_NQ, 0},
  };
  return codec_arrays(cJSON_CreateObject(), a, FIELDS_N(a));
}
