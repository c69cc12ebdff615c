/* JSON <-> the wind disturbance (sim/wind.h, docs/scenario.md "Wind"):
 * {"kind": "wind", "velocity": [ux, uy, uz], "gust": {"x": {"f_hz": [], "amp": [], "phase": []},
 *  "y": ..., "z": ...}, "shear": {"z_ref": m, "alpha": x}, "start": s, "duration": s}. */
#include "codec/codec.h"
#include "sim/wind.h"

#include <stdio.h>
#include <string.h>

static const char *const axis_names[3] = {"x", "y", "z"};

/* one axis of the gust: three arrays of one length (at most GUST_MAX_COMPONENTS) */
static int read_axis(const cJSON *ax, const char *path, Gust *g, int j, char *err, size_t errlen) {
  static const char *const keys[] = {"f_hz", "amp", "phase", NULL};
  double *dst[3] = {g->f[j], g->amp[j], g->phase[j]};
  int n = -1;
  if (codec_check_keys(ax, path, keys, err, errlen)) return -1;
  for (int k = 0; k < 3; k++) {
    char p[192];
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(ax, keys[k]);
    snprintf(p, sizeof p, "%s.%s", path, keys[k]);
    if (!cJSON_IsArray(it) || cJSON_GetArraySize(it) > GUST_MAX_COMPONENTS)
      return codec_errorf(err, errlen, "%s: %s (an array of at most %d numbers)", p, it ? "expected an array" : "missing",
                          GUST_MAX_COMPONENTS);
    int m = cJSON_GetArraySize(it);
    if (n >= 0 && m != n) return codec_errorf(err, errlen, "%s: expected %d numbers, as many as f_hz (got %d)", p, n, m);
    n = m;
    if (m > 0 && codec_read_numbers(it, p, dst[k], m, err, errlen)) return -1;
  }
  for (int c = 0; c < n; c++)
    if (!(g->f[j][c] >= 0)) return codec_errorf(err, errlen, "%s.f_hz[%d]: must be >= 0 (got %s)", path, c, sim_num(g->f[j][c]).s);
  g->n[j] = n;
  return 0;
}

int codec_wind_from_json(const cJSON *obj, const char *path, Disturbance *d, char *err, size_t errlen) {
  static const char *const keys[] = {"kind", "start", "duration", "velocity", "gust", "shear", NULL};
  static const char *const gust_keys[] = {"x", "y", "z", NULL};
  static const char *const shear_keys[] = {"z_ref", "alpha", NULL};
  char p[160];
  if (codec_check_keys(obj, path, keys, err, errlen)) return -1;
  d->kind = DIST_WIND;
  const cJSON *it;
  if ((it = cJSON_GetObjectItemCaseSensitive(obj, "start"))) {
    snprintf(p, sizeof p, "%s.start", path);
    if (codec_read_number(it, p, &d->start, err, errlen)) return -1;
  }
  if ((it = cJSON_GetObjectItemCaseSensitive(obj, "duration"))) {
    snprintf(p, sizeof p, "%s.duration", path);
    if (codec_read_number(it, p, &d->duration, err, errlen)) return -1;
  }
  snprintf(p, sizeof p, "%s.velocity", path);
  if (codec_read_numbers(cJSON_GetObjectItemCaseSensitive(obj, "velocity"), p, d->gust.mean, 3, err, errlen)) return -1;
  const cJSON *g = cJSON_GetObjectItemCaseSensitive(obj, "gust");
  if (g) {
    snprintf(p, sizeof p, "%s.gust", path);
    if (!cJSON_IsObject(g)) return codec_errorf(err, errlen, "%s: expected an object {\"x\", \"y\", \"z\"}", p);
    if (codec_check_keys(g, p, gust_keys, err, errlen)) return -1;
    for (int j = 0; j < 3; j++) {
      const cJSON *ax = cJSON_GetObjectItemCaseSensitive(g, axis_names[j]);
      char ap[176];
      snprintf(ap, sizeof ap, "%s.%s", p, axis_names[j]);
      if (ax && read_axis(ax, ap, &d->gust, j, err, errlen)) return -1;
    }
  }
  const cJSON *sh = cJSON_GetObjectItemCaseSensitive(obj, "shear");
  if (sh) {
    snprintf(p, sizeof p, "%s.shear", path);
    if (!cJSON_IsObject(sh)) return codec_errorf(err, errlen, "%s: expected an object {\"z_ref\", \"alpha\"}", p);
    if (codec_check_keys(sh, p, shear_keys, err, errlen)) return -1;
    double *dst[2] = {&d->shear_z_ref, &d->shear_alpha};
    for (int k = 0; k < 2; k++) {
      char kp[176];
      snprintf(kp, sizeof kp, "%s.%s", p, shear_keys[k]);
      if (codec_read_number(cJSON_GetObjectItemCaseSensitive(sh, shear_keys[k]), kp, dst[k], err, errlen)) return -1;
    }
    if (!(d->shear_z_ref > 0)) return codec_errorf(err, errlen, "%s.z_ref: must be > 0 (got %s)", p, sim_num(d->shear_z_ref).s);
  }
  char msg[256];
  if (dist_check(d, msg, sizeof msg)) {   /* "disturbance.gust.amp[0][1]: ..." -> "PATH.gust.amp[0][1]: ..." */
    const char *m = strncmp(msg, "disturbance.", 12) == 0 ? msg + 12 : msg;
    return codec_errorf(err, errlen, "%s.%s", path, m);
  }
  return 0;
}

int codec_wind_to_json(const Disturbance *d, cJSON *o) {
  int ok = 1;
  ok &= cJSON_AddStringToObject(o, "kind", "wind") != NULL;
  ok &= cJSON_AddNumberToObject(o, "start", d->start) != NULL;
  ok &= cJSON_AddNumberToObject(o, "duration", d->duration) != NULL;
  ok &= cJSON_AddItemToObject(o, "velocity", cJSON_CreateDoubleArray(d->gust.mean, 3));
  cJSON *g = cJSON_CreateObject();
  ok &= cJSON_AddItemToObject(o, "gust", g);
  for (int j = 0; j < 3 && g; j++) {
    if (d->gust.n[j] <= 0) continue;
    cJSON *ax = cJSON_CreateObject();
    ok &= cJSON_AddItemToObject(g, axis_names[j], ax);
    ok &= cJSON_AddItemToObject(ax, "f_hz", cJSON_CreateDoubleArray(d->gust.f[j], d->gust.n[j]));
    ok &= cJSON_AddItemToObject(ax, "amp", cJSON_CreateDoubleArray(d->gust.amp[j], d->gust.n[j]));
    ok &= cJSON_AddItemToObject(ax, "phase", cJSON_CreateDoubleArray(d->gust.phase[j], d->gust.n[j]));
  }
  if (d->shear_z_ref > 0) {
    cJSON *sh = cJSON_CreateObject();
    ok &= cJSON_AddItemToObject(o, "shear", sh);
    ok &= cJSON_AddNumberToObject(sh, "z_ref", d->shear_z_ref) != NULL;
    ok &= cJSON_AddNumberToObject(sh, "alpha", d->shear_alpha) != NULL;
  }
  return ok ? 0 : -1;
}
