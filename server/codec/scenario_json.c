/* Scenario files <-> SimDef (format: docs/scenario.md): reading on top of sim_default_def()
 * with messages that name the JSON field path, writing every field back explicitly. */
#include "codec/codec.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_SEED 9007199254740992L   /* 2^53: larger integers are not exact in JSON numbers */

static const char *const kind_names[] = {"step", "pulse", "ramp", "sine", "gust", "csv", "wind"};
static const char *const stage_names[2] = {"macro", "micro"};
/* a wrench's components: [fx, fy, tau] (planar) and [fx, fy, fz, mx, my, mz] (3-D) */
static const char *const axis_names[2][7] = {{"x", "y", "tau", NULL}, {"x", "y", "z", "mx", "my", "mz", NULL}};


/* sim/ names struct fields; the user wrote JSON paths. Prefixes of sim_check_def's messages
 * mapped to the path in the file ("rtol: ..." -> "solver.rtol: ..."). */
static const struct Rename {
  const char *from, *to;
} sim_renames[] = {
  {"traj.n", "trajectory.waypoints"}, {"traj.", "trajectory."},
  {"tau_min[0]", "tau_min.macro"},    {"tau_min[1]", "tau_min.micro"},
  {"rtol", "solver.rtol"},            {"atol", "solver.atol"},
  {"max_steps", "solver.max_steps"},  {"max_step", "solver.max_step"},
  {"end_mode", "end"},                {"n_dist", "disturbances"},
  {NULL, NULL},
}, dist_renames[] = {
  {"disturbance.freq", "freq_hz"}, {"disturbance.phase", "phase_rad"},
  {"disturbance.csv", "rows"},     {"disturbance.gust.mean", "mean"},
  {"disturbance.", ""},
  {"gust.N", "n"},                 {"gust.", ""},
  {NULL, NULL},
};

/* prefix (a path or "") + msg with its leading field renamed by table */
static void renamed(char *err, size_t errlen, const char *prefix, const struct Rename *table,
                    const char *msg) {
  for (int i = 0; table[i].from; i++) {
    size_t n = strlen(table[i].from);
    char next = msg[n];
    if (strncmp(msg, table[i].from, n) != 0) continue;
    if (table[i].from[n - 1] != '.' && next != ':' && next != '.' && next != '[') continue;
    codec_errorf(err, errlen, "%s%s%s", prefix, table[i].to, msg + n);
    return;
  }
  codec_errorf(err, errlen, "%s%s", prefix, msg);
}

/* ---- small readers: absent keys leave *out as it is ------------------------------------- */

static const cJSON *item_of(const cJSON *obj, const char *key) {
  return cJSON_GetObjectItemCaseSensitive(obj, key);
}

static void path_join(char *buf, size_t n, const char *path, const char *key) {
  if (path[0]) codec_errorf(buf, n, "%s.%s", path, key);
  else codec_errorf(buf, n, "%s", key);
}

static int opt_number(const cJSON *obj, const char *path, const char *key, double *out,
                      char *err, size_t errlen) {
  const cJSON *it = item_of(obj, key);
  char p[128];
  if (!it) return 0;
  path_join(p, sizeof p, path, key);
  return codec_read_number(it, p, out, err, errlen);
}

static int opt_numbers(const cJSON *obj, const char *path, const char *key, double *out, int n,
                       char *err, size_t errlen) {
  const cJSON *it = item_of(obj, key);
  char p[128];
  if (!it) return 0;
  path_join(p, sizeof p, path, key);
  return codec_read_numbers(it, p, out, n, err, errlen);
}

/* a string key: *out = NULL when absent */
static int opt_string(const cJSON *obj, const char *path, const char *key, const char **out,
                      char *err, size_t errlen) {
  const cJSON *it = item_of(obj, key);
  char p[128];
  *out = NULL;
  if (!it) return 0;
  path_join(p, sizeof p, path, key);
  if (!cJSON_IsString(it)) {
    codec_errorf(err, errlen, "%s: expected a string", p);
    return -1;
  }
  *out = it->valuestring;
  return 0;
}

/* a string that must be one of names[0..n); *out untouched when absent */
static int opt_choice(const cJSON *obj, const char *path, const char *key,
                      const char *const names[], int n, int *out, char *err, size_t errlen) {
  const char *s;
  char p[128], list[128] = "";
  if (opt_string(obj, path, key, &s, err, errlen)) return -1;
  if (!s) return 0;
  for (int i = 0; i < n; i++)
    if (strcmp(s, names[i]) == 0) {
      *out = i;
      return 0;
    }
  for (int i = 0; i < n; i++) {
    strncat(list, names[i], sizeof list - strlen(list) - 1);
    if (i < n - 1) strncat(list, i == n - 2 ? " or " : ", ", sizeof list - strlen(list) - 1);
  }
  path_join(p, sizeof p, path, key);
  codec_errorf(err, errlen, "%s: unknown value '%s' (expected %s)", p, s, list);
  return -1;
}

/* an array of 0..max numbers */
static int read_list(const cJSON *it, const char *path, double *out, int max, int *n,
                     char *err, size_t errlen) {
  int size;
  if (!cJSON_IsArray(it) || (size = cJSON_GetArraySize(it)) > max) {
    codec_errorf(err, errlen, "%s: expected an array of at most %d numbers", path, max);
    return -1;
  }
  if (codec_read_numbers(it, path, out, size, err, errlen)) return -1;
  *n = size;
  return 0;
}

/* ---- trajectory ------------------------------------------------------------------------- */

static int read_waypoint(const cJSON *obj, const char *path, Waypoint *w, char *err,
                         size_t errlen) {
  static const char *const keys[] = {"t", "X", "x", NULL};
  char p[128];
  if (codec_check_keys(obj, path, keys, err, errlen)) return -1;
  codec_errorf(p, sizeof p, "%s.t", path);
  if (codec_read_number(item_of(obj, "t"), p, &w->t, err, errlen)) return -1;
  codec_errorf(p, sizeof p, "%s.X", path);
  if (codec_read_numbers(item_of(obj, "X"), p, w->X, 3, err, errlen)) return -1;
  w->X[2] = codec_rad_from_deg(w->X[2]);
  memcpy(w->x, w->X, sizeof w->x);
  if (item_of(obj, "x")) {
    if (opt_numbers(obj, path, "x", w->x, 3, err, errlen)) return -1;
    w->x[2] = codec_rad_from_deg(w->x[2]);
  }
  return 0;
}

static int read_trajectory(const cJSON *obj, Trajectory *tr, char *err, size_t errlen) {
  static const char *const keys[] = {"waypoints", NULL};
  const cJSON *wps;
  int i = 0;
  if (codec_check_keys(obj, "trajectory", keys, err, errlen)) return -1;
  wps = item_of(obj, "waypoints");
  if (!cJSON_IsArray(wps) || cJSON_GetArraySize(wps) < 1 ||
      cJSON_GetArraySize(wps) > TRAJ_MAX_WAYPOINTS) {
    codec_errorf(err, errlen, "trajectory.waypoints: expected an array of 1 to %d waypoints",
            TRAJ_MAX_WAYPOINTS);
    return -1;
  }
  memset(tr, 0, sizeof *tr);
  for (const cJSON *c = wps->child; c; c = c->next, i++) {
    char p[64];
    codec_errorf(p, sizeof p, "trajectory.waypoints[%d]", i);
    if (read_waypoint(c, p, &tr->w[i], err, errlen)) return -1;
  }
  tr->n = i;
  return 0;
}

/* ---- disturbances ----------------------------------------------------------------------- */

static const char *const dist_all_keys[] = {
  "kind", "target", "start", "duration", "F", "freq_hz", "phase_rad", "mean", "components",
  "sigma", "f_c", "f_min", "f_max", "f_c_hz", "f_min_hz", "f_max_hz", "n", "seed", "file", "rows",
  "scale", "velocity", "gust", "shear", NULL};
static const char *const keys_force[] = {"kind", "target", "start", "duration", "F", NULL};
static const char *const keys_sine[] = {"kind", "target", "start", "duration", "F", "freq_hz",
                                        "phase_rad", NULL};
static const char *const keys_gust[] = {"kind", "target", "start", "duration", "mean",
                                        "components", "sigma", "f_c", "f_min", "f_max", "f_c_hz",
                                        "f_min_hz", "f_max_hz", "n", "seed", NULL};
static const char *const keys_csv[] = {"kind", "target", "start", "duration", "file", "rows",
                                       "scale", NULL};
/* the keys each kind takes, in the order of DistKind */
static const char *const *const dist_kind_keys[] = {keys_force, keys_force, keys_force,
                                                    keys_sine, keys_gust, keys_csv};

static int in_list(const char *s, const char *const list[]) {
  for (int i = 0; list[i]; i++)
    if (strcmp(s, list[i]) == 0) return 1;
  return 0;
}

/* "components": {"x": {"f_hz": [], "amp": [], "phase": []}, "y": ..., "tau": ...} (m = 3) or keyed
 * x, y, z, mx, my, mz (m = 6) */
static int read_components(const cJSON *obj, const char *path, int m, Gust *g, char *err,
                           size_t errlen) {
  const char *const *axes = axis_names[m == 6];
  static const char *const keys[] = {"f_hz", "amp", "phase", NULL};
  char cpath[128];
  codec_errorf(cpath, sizeof cpath, "%s.components", path);
  if (codec_check_keys(obj, cpath, axes, err, errlen)) return -1;
  for (int j = 0; j < m; j++) {
    const cJSON *ax = item_of(obj, axes[j]);
    double *dst[3] = {g->f[j], g->amp[j], g->phase[j]};
    int n[3] = {0, 0, 0};
    char apath[160];
    g->n[j] = 0;
    if (!ax) continue;
    codec_errorf(apath, sizeof apath, "%s.%s", cpath, axes[j]);
    if (codec_check_keys(ax, apath, keys, err, errlen)) return -1;
    for (int k = 0; k < 3; k++) {
      char p[192];
      codec_errorf(p, sizeof p, "%s.%s", apath, keys[k]);
      if (!item_of(ax, keys[k])) {
        codec_errorf(err, errlen, "%s: missing (an array of at most %d numbers)", p,
                GUST_MAX_COMPONENTS);
        return -1;
      }
      if (read_list(item_of(ax, keys[k]), p, dst[k], GUST_MAX_COMPONENTS, &n[k], err, errlen))
        return -1;
      if (k > 0 && n[k] != n[0]) {
        codec_errorf(err, errlen, "%s: expected %d numbers, as many as f_hz (got %d)", p, n[0], n[k]);
        return -1;
      }
    }
    for (int k = 0; k < n[0]; k++)
      if (!(g->f[j][k] >= 0)) {
        codec_errorf(err, errlen, "%s.f_hz[%d]: must be >= 0 (got %s)", apath, k, sim_num(g->f[j][k]).s);
        return -1;
      }
    g->n[j] = n[0];
  }
  return 0;
}

/* the gust's frequencies are f_c_hz, f_min_hz, f_max_hz (documented) or f_c, f_min, f_max
 * (the older scenario names), as on the websocket; both forms of one is an error */
static const char *const synth_keys[] = {"sigma", "f_c_hz", "f_min_hz", "f_max_hz", "n", "seed", NULL};
static const char *const synth_alias[] = {NULL, "f_c", "f_min", "f_max", NULL, NULL};

static const cJSON *synth_item(const cJSON *obj, int i, const char **name) {
  const cJSON *it = item_of(obj, synth_keys[i]);
  *name = synth_keys[i];
  if (!it && synth_alias[i] && (it = item_of(obj, synth_alias[i]))) *name = synth_alias[i];
  return it;
}

static int read_gust(const cJSON *obj, const char *path, Disturbance *d, char *err,
                     size_t errlen) {
  const cJSON *comp = item_of(obj, "components");
  int m = dist_axes(d);
  double mean[DIST_MAX_AXES] = {0}, sigma[DIST_MAX_AXES], f[3];
  long n, seed = 1;
  int synth = 0;
  const char *name;
  char p[128], msg[256];
  for (int i = 0; synth_keys[i]; i++) {
    synth |= synth_item(obj, i, &name) != NULL;
    if (synth_alias[i] && item_of(obj, synth_keys[i]) && item_of(obj, synth_alias[i])) {
      codec_errorf(err, errlen, "%s.%s: given twice, as \"%s\" and \"%s\" (one name, %s, is enough)", path,
                   synth_alias[i], synth_keys[i], synth_alias[i], synth_keys[i]);
      return -1;
    }
  }
  if (opt_numbers(obj, path, "mean", mean, m, err, errlen)) return -1;
  if (comp && synth) {
    codec_errorf(err, errlen, "%s: a gust takes either \"components\" or \"sigma\", \"f_c_hz\", "
            "\"f_min_hz\", \"f_max_hz\", \"n\", \"seed\", not both", path);
    return -1;
  }
  if (comp) {
    if (read_components(comp, path, m, &d->gust, err, errlen)) return -1;
    memcpy(d->gust.mean, mean, sizeof mean);
    return 0;
  }
  if (!synth) {
    codec_errorf(err, errlen, "%s: a gust needs \"components\" or \"sigma\", \"f_c_hz\", \"f_min_hz\", "
            "\"f_max_hz\", \"n\"", path);
    return -1;
  }
  for (int i = 0; i < 5; i++)
    if (!synth_item(obj, i, &name)) {
      codec_errorf(err, errlen, "%s.%s: missing (needed to synthesize the gust)", path, synth_keys[i]);
      return -1;
    }
  codec_errorf(p, sizeof p, "%s.sigma", path);
  if (codec_read_numbers(item_of(obj, "sigma"), p, sigma, m, err, errlen)) return -1;
  for (int i = 1; i < 4; i++) {
    synth_item(obj, i, &name);
    if (opt_number(obj, path, name, &f[i - 1], err, errlen)) return -1;
  }
  codec_errorf(p, sizeof p, "%s.n", path);
  if (codec_read_long(item_of(obj, "n"), p, 1, GUST_MAX_COMPONENTS, &n, err, errlen)) return -1;
  codec_errorf(p, sizeof p, "%s.seed", path);
  if (item_of(obj, "seed") &&
      codec_read_long(item_of(obj, "seed"), p, 0, MAX_SEED, &seed, err, errlen))
    return -1;
  if (gust_synthesize(m, mean, sigma, f[0], f[1], f[2], (int)n, (uint64_t)seed, &d->gust, msg,
                      sizeof msg)) {
    char prefix[128];
    codec_errorf(prefix, sizeof prefix, "%s.", path);
    renamed(err, errlen, prefix, dist_renames, msg);
    return -1;
  }
  return 0;
}

/* the target: macro or micro; with a robot any body's name (macro, micro: bodies 0, 1) */
static int read_target(const cJSON *obj, const char *path, const Robot *r, int *target, char *err, size_t errlen) {
  const char *name;
  if (!r) return opt_choice(obj, path, "target", stage_names, 2, target, err, errlen);
  if (opt_string(obj, path, "target", &name, err, errlen)) return -1;
  if (!name) return 0;
  for (int j = 0; j < r->n_bodies; j++)
    if (strcmp(r->body[j].name, name) == 0) return *target = j, 0;
  for (int j = 0; j < 2 && j < r->n_bodies; j++)
    if (strcmp(stage_names[j], name) == 0) return *target = j, 0;
  codec_errorf(err, errlen, "%s.target: the robot has no body '%s' (a body's name; macro, micro: bodies 0, 1)", path, name);
  return -1;
}

/* a 3-D wrench is 6 numbers: a 3-number F, mean or sigma is refused, not read as [fx, fy, mz] */
static int check_six(const cJSON *obj, const char *path, char *err, size_t errlen) {
  static const char *const keys[] = {"F", "mean", "sigma"};
  for (int i = 0; i < 3; i++) {
    const cJSON *it = item_of(obj, keys[i]);
    if (it && cJSON_IsArray(it) && cJSON_GetArraySize(it) != 6)
      return codec_errorf(err, errlen, "%s.%s: a 3-D robot takes the full wrench of 6 numbers [fx, fy, fz, mx, my, mz] "
                          "(N, N*m; got %d numbers)", path, keys[i], cJSON_GetArraySize(it)), -1;
  }
  return 0;
}

int codec_disturbance_from_json(const cJSON *obj, const char *path, const char *base_dir,
                                Disturbance *d, char *err, size_t errlen) {
  return codec_body_disturbance_from_json(obj, path, base_dir, NULL, d, err, errlen);
}

int codec_body_disturbance_from_json(const cJSON *obj, const char *path, const char *base_dir, const Robot *r,
                                     Disturbance *d, char *err, size_t errlen) {
  int kind = -1, target = DIST_MACRO;
  char p[128], msg[256];
  memset(d, 0, sizeof *d);
  d->scale = 1.0;
  if (codec_check_keys(obj, path, dist_all_keys, err, errlen)) return -1;
  if (!item_of(obj, "kind")) {
    codec_errorf(err, errlen, "%s.kind: missing (step, pulse, ramp, sine, gust, csv or wind)", path);
    return -1;
  }
  if (opt_choice(obj, path, "kind", kind_names, 7, &kind, err, errlen)) return -1;
  if (kind == DIST_WIND) return codec_wind_from_json(obj, path, d, err, errlen);
  for (const cJSON *c = obj->child; c; c = c->next)
    if (!in_list(c->string, dist_kind_keys[kind])) {
      codec_errorf(err, errlen, "%s.%s: not used by a %s disturbance", path, c->string,
              kind_names[kind]);
      return -1;
    }
  d->kind = (DistKind)kind;
  if (read_target(obj, path, r, &target, err, errlen)) return -1;
  d->target = target;
  d->six = r && r->dim == 3;
  if (d->six && check_six(obj, path, err, errlen)) return -1;
  if (opt_number(obj, path, "start", &d->start, err, errlen) ||
      opt_number(obj, path, "duration", &d->duration, err, errlen))
    return -1;

  switch (d->kind) {
  case DIST_PULSE:
  case DIST_RAMP:
    if (!(d->duration > 0)) {
      codec_errorf(err, errlen, "%s.duration: must be > 0 for a %s (got %s)", path, kind_names[kind],
              sim_num(d->duration).s);
      return -1;
    }
    /* fall through */
  case DIST_STEP:
  case DIST_SINE:
    codec_errorf(p, sizeof p, "%s.F", path);
    if (codec_read_numbers(item_of(obj, "F"), p, d->F, dist_axes(d), err, errlen)) return -1;
    if (d->kind != DIST_SINE) break;
    codec_errorf(p, sizeof p, "%s.freq_hz", path);
    if (codec_read_number(item_of(obj, "freq_hz"), p, &d->freq, err, errlen)) return -1;
    if (!(d->freq > 0)) {
      codec_errorf(err, errlen, "%s: must be > 0 (got %s)", p, sim_num(d->freq).s);
      return -1;
    }
    if (opt_number(obj, path, "phase_rad", &d->phase, err, errlen)) return -1;
    break;
  case DIST_GUST:
    if (read_gust(obj, path, d, err, errlen)) return -1;
    break;
  case DIST_WIND:   /* read above */
    break;
  case DIST_CSV: {
    const cJSON *rows = item_of(obj, "rows");
    const char *file;
    if (opt_number(obj, path, "scale", &d->scale, err, errlen)) return -1;
    if (opt_string(obj, path, "file", &file, err, errlen)) return -1;
    if ((file != NULL) == (rows != NULL)) {
      codec_errorf(err, errlen, "%s: a csv disturbance takes exactly one of \"file\" or \"rows\"",
              path);
      return -1;
    }
    if (rows) {
      codec_errorf(p, sizeof p, "%s.rows", path);
      if (codec_force_rows_from_json(rows, p, dist_axes(d), &d->csv, err, errlen)) return -1;
    } else {
      codec_errorf(p, sizeof p, "%s.file", path);
      if (codec_force_file_read(file, p, base_dir, dist_axes(d), &d->csv, err, errlen)) return -1;
    }
    break;
  }
  }
  if (dist_check(d, msg, sizeof msg)) {
    char prefix[128];
    codec_errorf(prefix, sizeof prefix, "%s.", path);
    renamed(err, errlen, prefix, dist_renames, msg);
    dist_free(d);
    return -1;
  }
  return 0;
}

static int read_disturbances(const cJSON *arr, const char *base_dir, SimDef *def, char *err,
                             size_t errlen) {
  int i = 0;
  if (!cJSON_IsArray(arr) || cJSON_GetArraySize(arr) > SIM_MAX_DIST) {
    codec_errorf(err, errlen, "disturbances: expected an array of at most %d disturbances",
            SIM_MAX_DIST);
    return -1;
  }
  codec_scenario_free(def);
  def->n_dist = 0;
  for (const cJSON *c = arr->child; c; c = c->next, i++) {
    char p[64];
    codec_errorf(p, sizeof p, "disturbances[%d]", i);
    if (codec_disturbance_from_json(c, p, base_dir, &def->dist[i], err, errlen)) return -1;
    def->n_dist = i + 1;
  }
  return 0;
}

/* ---- the rest --------------------------------------------------------------------------- */

/* "robot": a dim-2 robot file of the paper's shape instead of "params" (docs/robot.md) */
static int read_planar_robot(const cJSON *obj, const cJSON *it, const char *base_dir, ModelParams *p,
                             char *err, size_t errlen) {
  Robot *r = malloc(sizeof *r);
  char msg[768];
  int rc = -1;
  if (!r) return codec_errorf(err, errlen, "robot: out of memory");
  if (item_of(obj, "params")) codec_errorf(err, errlen, "robot: a scenario gives \"robot\" or \"params\", not both");
  else if (codec_scenario_robot(it, base_dir, r, err, errlen)) rc = -1;
  else if (r->dim != 2) codec_errorf(err, errlen, "robot: a dim-3 robot (a spatial scenario)");
  else if (codec_robot_params(r, p, msg, sizeof msg)) codec_errorf(err, errlen, "robot: %s", msg);
  else rc = 0;
  free(r);
  return rc;
}

static int read_gains(const cJSON *obj, Gains g[2], char *err, size_t errlen) {
  static const char *const keys[] = {"macro", "micro", NULL};
  static const char *const gain_keys[] = {"kp", "kd", NULL};
  if (codec_check_keys(obj, "gains", keys, err, errlen)) return -1;
  for (int s = 0; s < 2; s++) {
    const cJSON *st = item_of(obj, stage_names[s]);
    char p[32];
    if (!st) continue;
    codec_errorf(p, sizeof p, "gains.%s", stage_names[s]);
    if (codec_check_keys(st, p, gain_keys, err, errlen) ||
        opt_numbers(st, p, "kp", g[s].kp, 3, err, errlen) ||
        opt_numbers(st, p, "kd", g[s].kd, 3, err, errlen))
      return -1;
  }
  return 0;
}

static int read_solver(const cJSON *obj, SimDef *def, char *err, size_t errlen) {
  static const char *const keys[] = {"rtol", "atol", "max_step", "max_steps", NULL};
  if (codec_check_keys(obj, "solver", keys, err, errlen) ||
      opt_number(obj, "solver", "rtol", &def->rtol, err, errlen) ||
      opt_number(obj, "solver", "atol", &def->atol, err, errlen) ||
      opt_number(obj, "solver", "max_step", &def->max_step, err, errlen))
    return -1;
  if (item_of(obj, "max_steps") &&
      codec_read_long(item_of(obj, "max_steps"), "solver.max_steps", 1, 1000000000000L,
                      &def->max_steps, err, errlen))
    return -1;
  return 0;
}

int codec_scenario_from_json(const cJSON *obj, SimDef *out, const char *base_dir, char *err,
                             size_t errlen) {
  static const char *const keys[] = {
    "name", "description", "params", "robot", "trajectory", "disturbances", "gains", "resolver",
    "tau_min", "solver", "duration", "output_rate", "end", "force_limit", NULL};
  static const char *const tau_keys[] = {"macro", "micro", NULL};
  static const char *const resolver_names[] = {"pinv", "feasible"};
  static const char *const end_names[] = {"hold", "restart"};
  SimDef def = sim_default_def();
  const cJSON *it;
  const char *s;
  int choice;
  char msg[512];

  if (!cJSON_IsObject(obj)) {
    codec_errorf(err, errlen, "scenario: expected an object");
    return -1;
  }
  if (codec_check_keys(obj, "", keys, err, errlen)) goto fail;
  if (opt_string(obj, "", "name", &s, err, errlen)) goto fail;
  if (s) {
    if (strlen(s) >= sizeof def.name) {
      codec_errorf(err, errlen, "name: longer than %zu characters", sizeof def.name - 1);
      goto fail;
    }
    codec_errorf(def.name, sizeof def.name, "%s", s);
  }
  if (opt_string(obj, "", "description", &s, err, errlen)) goto fail;
  if ((it = item_of(obj, "params")) && codec_params_update(it, &def.params, err, errlen))
    goto fail;
  if ((it = item_of(obj, "robot")) && read_planar_robot(obj, it, base_dir, &def.params, err, errlen))
    goto fail;
  if ((it = item_of(obj, "trajectory")) && read_trajectory(it, &def.traj, err, errlen))
    goto fail;
  if ((it = item_of(obj, "disturbances")) && read_disturbances(it, base_dir, &def, err, errlen))
    goto fail;
  if ((it = item_of(obj, "gains")) && read_gains(it, def.gains, err, errlen)) goto fail;
  choice = (int)def.resolver;
  if (opt_choice(obj, "", "resolver", resolver_names, 2, &choice, err, errlen)) goto fail;
  def.resolver = (SimResolver)choice;
  if ((it = item_of(obj, "tau_min")) &&
      (codec_check_keys(it, "tau_min", tau_keys, err, errlen) ||
       opt_number(it, "tau_min", "macro", &def.tau_min[SIM_MACRO], err, errlen) ||
       opt_number(it, "tau_min", "micro", &def.tau_min[SIM_MICRO], err, errlen)))
    goto fail;
  if ((it = item_of(obj, "solver")) && read_solver(it, &def, err, errlen)) goto fail;
  if (opt_number(obj, "", "duration", &def.duration, err, errlen) ||
      opt_number(obj, "", "output_rate", &def.output_rate, err, errlen) ||
      opt_number(obj, "", "force_limit", &def.force_limit, err, errlen))
    goto fail;
  choice = (int)def.end_mode;
  if (opt_choice(obj, "", "end", end_names, 2, &choice, err, errlen)) goto fail;
  def.end_mode = (SimEndMode)choice;

  if (sim_check_def(&def, msg, sizeof msg)) {
    renamed(err, errlen, "", sim_renames, msg);
    goto fail;
  }
  *out = def;
  return 0;
fail:
  codec_scenario_free(&def);
  return -1;
}

void codec_scenario_free(SimDef *def) {
  if (!def) return;
  for (int i = 0; i < def->n_dist && i < SIM_MAX_DIST; i++) dist_free(&def->dist[i]);
}

int codec_load_scenario_file(const char *path, SimDef *out, char *err, size_t errlen) {
  char msg[768], dir[4096];
  const char *slash = strrchr(path, '/');
  cJSON *root;
  if (!slash) codec_errorf(dir, sizeof dir, ".");
  else if (slash == path) codec_errorf(dir, sizeof dir, "/");
  else codec_errorf(dir, sizeof dir, "%.*s", (int)(slash - path), path);
  if (codec_read_json_file(path, &root, err, errlen)) return -1;
  int rc = codec_scenario_from_json(root, out, dir, msg, sizeof msg);
  if (rc) codec_errorf(err, errlen, "%s: %s", path, msg);
  cJSON_Delete(root);
  return rc;
}
