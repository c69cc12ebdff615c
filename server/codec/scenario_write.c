/* SimDef -> scenario JSON (docs/scenario.md), every field written explicitly:
 * codec_scenario_from_json(codec_scenario_to_json(def)) gives def back. */
#include "codec/codec.h"

#include <stdio.h>
#include <string.h>

static const char *const kind_names[] = {"step", "pulse", "ramp", "sine", "gust", "csv"};
static const char *const stage_names[2] = {"macro", "micro"};
static const char *const axis_names[2][6] = {{"x", "y", "tau"}, {"x", "y", "z", "mx", "my", "mz"}};

/* builders that remember a failed allocation in *ok */
static cJSON *add(cJSON *obj, const char *key, cJSON *item, int *ok) {
  if (!item || !obj || !cJSON_AddItemToObject(obj, key, item)) {
    cJSON_Delete(item);
    *ok = 0;
    return NULL;
  }
  return item;
}

static void add_num(cJSON *obj, const char *key, double v, int *ok) {
  add(obj, key, cJSON_CreateNumber(v), ok);
}

static void add_nums(cJSON *obj, const char *key, const double *v, int n, int *ok) {
  add(obj, key, cJSON_CreateDoubleArray(v, n), ok);
}

static void push(cJSON *arr, cJSON *item, int *ok) {
  if (!item || !arr || !cJSON_AddItemToArray(arr, item)) {
    cJSON_Delete(item);
    *ok = 0;
  }
}

static cJSON *pose_json(const double X[3]) {
  double v[3] = {X[0], X[1], codec_deg_from_rad(X[2])};
  return cJSON_CreateDoubleArray(v, 3);
}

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
  add(o, "kind", cJSON_CreateString(kind >= 0 && kind < 6 ? kind_names[kind] : "?"), ok);
  add(o, "target", cJSON_CreateString(r && d->target < r->n_bodies ? r->body[d->target].name : stage_names[d->target == DIST_MICRO]), ok);
  add_num(o, "start", d->start, ok);
  add_num(o, "duration", d->duration, ok);
  switch (d->kind) {
  case DIST_STEP:
  case DIST_PULSE:
  case DIST_RAMP:
  case DIST_SINE:
    add_nums(o, "F", d->F, m, ok);
    if (d->kind != DIST_SINE) break;
    add_num(o, "freq_hz", d->freq, ok);
    add_num(o, "phase_rad", d->phase, ok);
    break;
  case DIST_GUST: {
    cJSON *comp;
    add_nums(o, "mean", d->gust.mean, m, ok);
    comp = add(o, "components", cJSON_CreateObject(), ok);
    for (int j = 0; j < m && comp; j++) {
      cJSON *ax;
      if (d->gust.n[j] <= 0) continue;
      ax = add(comp, axis_names[d->six][j], cJSON_CreateObject(), ok);
      add_nums(ax, "f_hz", d->gust.f[j], d->gust.n[j], ok);
      add_nums(ax, "amp", d->gust.amp[j], d->gust.n[j], ok);
      add_nums(ax, "phase", d->gust.phase[j], d->gust.n[j], ok);
    }
    break;
  }
  case DIST_WIND:   /* written above */
    break;
  case DIST_CSV: {
    cJSON *rows = add(o, "rows", cJSON_CreateArray(), ok);
    for (size_t i = 0; i < d->csv.n && rows; i++) {
      double v[1 + DIST_MAX_AXES] = {d->csv.t[i]};
      for (int j = 0; j < m; j++) v[1 + j] = d->csv.F[(size_t)m * i + (size_t)j];
      push(rows, cJSON_CreateDoubleArray(v, 1 + m), ok);
    }
    add_num(o, "scale", d->scale, ok);
    break;
  }
  }
  return o;
}

cJSON *codec_disturbance_to_json(const Disturbance *d) {
  return codec_body_disturbance_to_json(d, NULL);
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

cJSON *codec_scenario_to_json(const SimDef *def) {
  static const char *const resolver_names[] = {"pinv", "feasible"};
  static const char *const end_names[] = {"hold", "restart"};
  cJSON *o = cJSON_CreateObject(), *traj, *wps, *dists, *gains, *tau, *solver;
  int ok = o != NULL;
  add(o, "name", cJSON_CreateString(def->name), &ok);
  add(o, "params", codec_params_to_json(&def->params), &ok);
  traj = add(o, "trajectory", cJSON_CreateObject(), &ok);
  wps = add(traj, "waypoints", cJSON_CreateArray(), &ok);
  for (int i = 0; i < def->traj.n && wps; i++) {
    const Waypoint *w = &def->traj.w[i];
    cJSON *wj = cJSON_CreateObject();
    add_num(wj, "t", w->t, &ok);
    add(wj, "X", pose_json(w->X), &ok);
    if (memcmp(w->X, w->x, sizeof w->X) != 0) add(wj, "x", pose_json(w->x), &ok);
    push(wps, wj, &ok);
  }
  dists = add(o, "disturbances", cJSON_CreateArray(), &ok);
  for (int i = 0; i < def->n_dist && dists; i++) push(dists, disturbance_json(&def->dist[i], NULL, &ok), &ok);
  gains = add(o, "gains", cJSON_CreateObject(), &ok);
  for (int s = 0; s < 2 && gains; s++) {
    cJSON *g = add(gains, stage_names[s], cJSON_CreateObject(), &ok);
    add_nums(g, "kp", def->gains[s].kp, 3, &ok);
    add_nums(g, "kd", def->gains[s].kd, 3, &ok);
  }
  add(o, "resolver", cJSON_CreateString(resolver_names[def->resolver == SIM_RESOLVER_FEASIBLE]),
      &ok);
  tau = add(o, "tau_min", cJSON_CreateObject(), &ok);
  add_num(tau, "macro", def->tau_min[SIM_MACRO], &ok);
  add_num(tau, "micro", def->tau_min[SIM_MICRO], &ok);
  solver = add(o, "solver", cJSON_CreateObject(), &ok);
  add_num(solver, "rtol", def->rtol, &ok);
  add_num(solver, "atol", def->atol, &ok);
  add_num(solver, "max_step", def->max_step, &ok);
  add_num(solver, "max_steps", (double)def->max_steps, &ok);
  add_num(o, "duration", def->duration, &ok);
  add_num(o, "output_rate", def->output_rate, &ok);
  add(o, "end", cJSON_CreateString(end_names[def->end_mode == SIM_END_RESTART]), &ok);
  add_num(o, "force_limit", def->force_limit, &ok);
  if (!ok) {
    cJSON_Delete(o);
    return NULL;
  }
  return o;
}

int codec_save_scenario_file(const char *path, const SimDef *def, char *err, size_t errlen) {
  return codec_write_new_file(path, codec_scenario_to_json(def), err, errlen);
}
