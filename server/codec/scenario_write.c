/* SimDef -> scenario JSON (docs/scenario.md), every field written explicitly:
 * codec_scenario_from_json(codec_scenario_to_json(def)) gives def back. */
#include "codec/codec.h"
#include "codec/json_build.h"

#include <stdio.h>
#include <string.h>

static const char *const kind_names[] = {"step", "pulse", "ramp", "sine", "gust", "csv"};
static const char *const stage_names[2] = {"macro", "micro"};
static const char *const axis_names[2][6] = {{"x", "y", "tau"}, {"x", "y", "z", "mx", "my", "mz"}};





static cJSON *disturbance_json(const Disturbance *d, const Robot *r, int *ok) {
  cJSON *o = cJSON_CreateObject();
  int kind = (int)d->kind, m = dist_axes(d);
  if (!o) {
    *ok = 0;
    return NULL;
  }
  if (d->kind == DIST_WIND) {
    if (codec_wind_to_json(d, o)) *ok = 0;
    return o;
  }
  codec_add(o, "kind", cJSON_CreateString(kind >= 0 && kind < 6 ? kind_names[kind] : "?"), ok);
  codec_add(o, "target", cJSON_CreateString(r && d->target < r->n_bodies ? r->body[d->target].name : stage_names[d->target == DIST_MICRO]), ok);
  codec_add_num(o, "start", d->start, ok);
  codec_add_num(o, "duration", d->duration, ok);
  switch (d->kind) {
  case DIST_STEP:
  case DIST_PULSE:
  case DIST_RAMP:
  case DIST_SINE:
    codec_add_nums(o, "F", d->F, m, ok);
    if (d->kind != DIST_SINE) break;
    codec_add_num(o, "freq_hz", d->freq, ok);
    codec_add_num(o, "phase_rad", d->phase, ok);
    break;
  case DIST_GUST: {
    cJSON *comp;
    codec_add_nums(o, "mean", d->gust.mean, m, ok);
    comp = codec_add(o, "components", cJSON_CreateObject(), ok);
    for (int j = 0; j < m && comp; j++) {
      cJSON *ax;
      if (d->gust.n[j] <= 0) continue;
      ax = codec_add(comp, axis_names[d->six][j], cJSON_CreateObject(), ok);
      codec_add_nums(ax, "f_hz", d->gust.f[j], d->gust.n[j], ok);
      codec_add_nums(ax, "amp", d->gust.amp[j], d->gust.n[j], ok);
      codec_add_nums(ax, "phase", d->gust.phase[j], d->gust.n[j], ok);
    }
    break;
  }
  case DIST_WIND:   /* written above */
    break;
  case DIST_CSV: {
    cJSON *rows = codec_add(o, "rows", cJSON_CreateArray(), ok);
    for (size_t i = 0; i < d->csv.n && rows; i++) {
      double v[1 + DIST_MAX_AXES] = {d->csv.t[i]};
      for (int j = 0; j < m; j++) v[1 + j] = d->csv.F[(size_t)m * i + (size_t)j];
      codec_push(rows, cJSON_CreateDoubleArray(v, 1 + m), ok);
    }
    codec_add_num(o, "scale", d->scale, ok);
    break;
  }
  }
  return o;
}

cJSON *codec_body_disturbance_to_json(const Disturbance *d, const Robot *r) {
  int ok = 1;
  cJSON *o = disturbance_json(d, r, &ok);
  if (!ok) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}

int codec_save_scenario_file(const char *path, const SimDef *def, char *err, size_t errlen) {
  return codec_write_new_file(path, codec_scenario_to_json(def), err, errlen);
}
