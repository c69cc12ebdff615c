/* JSON <-> SpatialController: the scenario key `controller` and the command set_controller
 * (docs/scenario.md, "Control laws"): {"law": "pd"}, {"law": "pd_ff"}, {"law": "ctc",
 * "omega_n": X, "zeta": Y} with X, Y a number (every body and axis), an array of the axes of
 * one body (x, y, angle in 2-D; x, y, z, about x, y, z in 3-D; every body) or an object keyed
 * by body names of such numbers or arrays; every law takes "cable_model": "rigid" (the default)
 * or "robot" (the tension distribution on the robot's own cable models). */
#include "codec/codec.h"

#include <stdio.h>
#include <string.h>

int codec_body_axes_read(const cJSON *it, const char *path, int dim, int scalar_ok, double k[6], char *err, size_t errlen) {
  double v[6] = {0, 0, 0, 0, 0, 0};
  int n = dim == 2 ? 3 : 6;
  if (scalar_ok && cJSON_IsNumber(it)) {
    double x;
    if (codec_read_number(it, path, &x, err, errlen)) return -1;
    for (int a = 0; a < n; a++) v[a] = x;
  } else if (codec_read_numbers(it, path, v, n, err, errlen)) {
    return -1;
  }
  if (dim == 2) {
    v[5] = v[2];
    v[2] = 0;
  }
  memcpy(k, v, sizeof v);
  return 0;
}

cJSON *codec_body_axes_json(const double k[6], int dim) {
  double k2[3] = {k[0], k[1], k[5]};
  return cJSON_CreateDoubleArray(dim == 2 ? k2 : k, dim == 2 ? 3 : 6);
}

static int read_gain_set(const cJSON *it, const char *path, const Robot *r, double (*k)[6], char *err, size_t errlen) {
  char p[128];
  if (!it) return codec_errorf(err, errlen, "%s: missing (ctc needs omega_n and zeta)", path);
  if (!cJSON_IsObject(it)) {
    for (int j = 0; j < r->n_bodies; j++)
      if (codec_body_axes_read(it, path, r->dim, 1, k[j], err, errlen)) return -1;
    return 0;
  }
  for (const cJSON *c = it->child; c; c = c->next) {
    int found = 0;
    for (int j = 0; j < r->n_bodies; j++) found |= strcmp(r->body[j].name, c->string) == 0;
    if (!found) return codec_errorf(err, errlen, "%s.%s: no body of that name in the robot", path, c->string);
  }
  for (int j = 0; j < r->n_bodies; j++) {
    snprintf(p, sizeof p, "%s.%s", path, r->body[j].name);
    const cJSON *b = cJSON_GetObjectItemCaseSensitive(it, r->body[j].name);
    if (!b) return codec_errorf(err, errlen, "%s: missing (every body needs its own)", p);
    if (codec_body_axes_read(b, p, r->dim, 1, k[j], err, errlen)) return -1;
  }
  return 0;
}

int codec_controller_from_json(const cJSON *obj, const char *path, const Robot *r, SpatialController *out, char *err,
                               size_t errlen) {
  static const char *const keys[] = {"law", "omega_n", "zeta", "cable_model", NULL};
  SpatialController c;
  char p[128], msg[512];
  memset(&c, 0, sizeof c);
  if (!cJSON_IsObject(obj)) return codec_errorf(err, errlen, "%s: expected an object {\"law\": \"pd\" | \"pd_ff\" | \"ctc\"}", path);
  if (codec_check_keys(obj, path, keys, err, errlen)) return -1;
  const cJSON *law = cJSON_GetObjectItemCaseSensitive(obj, "law");
  snprintf(p, sizeof p, "%s.law", path);
  if (!cJSON_IsString(law)) return codec_errorf(err, errlen, "%s: expected \"pd\", \"pd_ff\" or \"ctc\"", p);
  if (strcmp(law->valuestring, "pd") == 0) c.law = SPATIAL_LAW_PD;
  else if (strcmp(law->valuestring, "pd_ff") == 0) c.law = SPATIAL_LAW_PD_FF;
  else if (strcmp(law->valuestring, "ctc") == 0) c.law = SPATIAL_LAW_CTC;
  else return codec_errorf(err, errlen, "%s: expected \"pd\", \"pd_ff\" or \"ctc\" (got \"%.32s\")", p, law->valuestring);
  const cJSON *cm = cJSON_GetObjectItemCaseSensitive(obj, "cable_model");
  if (cm) {
    snprintf(p, sizeof p, "%s.cable_model", path);
    if (!cJSON_IsString(cm)) return codec_errorf(err, errlen, "%s: expected \"rigid\" or \"robot\"", p);
    if (strcmp(cm->valuestring, "robot") == 0) c.cable_model = SPATIAL_CABLES_ROBOT;
    else if (strcmp(cm->valuestring, "rigid") != 0)
      return codec_errorf(err, errlen, "%s: expected \"rigid\" or \"robot\" (got \"%.32s\")", p, cm->valuestring);
  }
  const cJSON *wn = cJSON_GetObjectItemCaseSensitive(obj, "omega_n"), *z = cJSON_GetObjectItemCaseSensitive(obj, "zeta");
  if (c.law != SPATIAL_LAW_CTC && (wn || z))
    return codec_errorf(err, errlen, "%s.%s: only the ctc law takes omega_n and zeta", path, wn ? "omega_n" : "zeta");
  if (c.law == SPATIAL_LAW_CTC) {
    snprintf(p, sizeof p, "%s.omega_n", path);
    if (read_gain_set(wn, p, r, c.omega_n, err, errlen)) return -1;
    snprintf(p, sizeof p, "%s.zeta", path);
    if (read_gain_set(z, p, r, c.zeta, err, errlen)) return -1;
    if (ssim_check_controller(r, &c, msg, sizeof msg)) {
      /* the sim's message names controller.*; say it with this path */
      const char *rest = strncmp(msg, "controller", 10) == 0 ? msg + 10 : msg;
      return codec_errorf(err, errlen, "%s%s", path, rest);
    }
  }
  *out = c;
  return 0;
}

const char *codec_controller_law_name(SpatialLaw law) {
  return law == SPATIAL_LAW_CTC ? "ctc" : law == SPATIAL_LAW_PD_FF ? "pd_ff" : "pd";
}

cJSON *codec_controller_to_json(const Robot *r, const SpatialController *c) {
  cJSON *o = cJSON_CreateObject();
  int ok = o && cJSON_AddStringToObject(o, "law", codec_controller_law_name(c->law));
  /* the default (rigid) is left out, so that a controller without the key writes as before */
  if (ok && c->cable_model == SPATIAL_CABLES_ROBOT) ok = cJSON_AddStringToObject(o, "cable_model", "robot") != NULL;
  for (int s = 0; ok && c->law == SPATIAL_LAW_CTC && s < 2; s++) {
    cJSON *set = cJSON_AddObjectToObject(o, s ? "zeta" : "omega_n");
    ok = set != NULL;
    for (int j = 0; ok && j < r->n_bodies; j++) {
      const double *k = s ? c->zeta[j] : c->omega_n[j];
      cJSON *a = codec_body_axes_json(k, r->dim);
      ok = a && cJSON_AddItemToObject(set, r->body[j].name, a);
      if (!ok) cJSON_Delete(a);
    }
  }
  if (!ok) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}

int codec_controller_parse(const char *text, const Robot *r, SpatialController *out, char *err, size_t errlen) {
  cJSON *o = cJSON_Parse(text);
  if (!o) return codec_errorf(err, errlen, "controller: not JSON");
  int rc = codec_controller_from_json(o, "controller", r, out, err, errlen);
  cJSON_Delete(o);
  return rc;
}
