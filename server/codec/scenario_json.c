/* Scenario files <-> SimDef (format: docs/scenario.md): reading on top of sim_default_def()
 * with messages that name the JSON field path, writing every field back explicitly. */
#include "codec/codec.h"
#include "codec/json_build.h"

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

/* ---- trajectory: waypoints {t, X, x} with the angles in degrees ---------------------------- */

/* [x, y, angle_deg], kept with the angle in radians */
static int pose_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  double *X = slot;
  (void)ctx;
  if (!it) return 0;
  if (codec_read_numbers(it, path, X, 3, err, errlen)) return -1;
  X[2] = codec_rad_from_deg(X[2]);
  return 0;
}
static cJSON *pose_write(const void *slot, const FieldsCtx *ctx) {
  const double *X = slot;
  double v[3] = {X[0], X[1], codec_deg_from_rad(X[2])};
  (void)ctx;
  return cJSON_CreateDoubleArray(v, 3);
}
static const FieldHook pose_hook = {pose_read, pose_write, "{\"type\": \"array\", \"items\": {\"type\": \"number\"}, "
                                    "\"minItems\": 3, \"maxItems\": 3}"};
/* X is required; x defaults to X */
static int waypoint_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  Waypoint *w = s;
  char p[160];
  codec_errorf(p, sizeof p, "%s.X", path);
  if (!item_of(obj, "X")) return fields_fail(ctx, FERR_BAD, p, err, errlen, "missing (an array of 3 numbers)");
  if (!item_of(obj, "x")) memcpy(w->x, w->X, sizeof w->x);
  return 0;
}
static int waypoint_omit(const void *s, const Field *f, const FieldsCtx *ctx) {
  const Waypoint *w = s;
  (void)ctx;
  return strcmp(f->key, "x") == 0 && memcmp(w->X, w->x, sizeof w->X) == 0;
}
static const Field waypoint_fields[] = {
  {.key = "t", .type = FT_NUM, .off = offsetof(Waypoint, t), .flags = FIELD_REQ, .unit = "s"},
  {.key = "X", .type = FT_HOOK, .off = offsetof(Waypoint, X), .hook = &pose_hook, .doc = "macro [x, y (m), phi (deg)]"},
  {.key = "x", .type = FT_HOOK, .off = offsetof(Waypoint, x), .hook = &pose_hook, .doc = "micro [x, y (m), psi (deg)]; absent: X"},
};
static const FieldTable waypoint_table = {waypoint_fields, FIELDS_N(waypoint_fields), sizeof(Waypoint), NULL, NULL,
                                          waypoint_check, waypoint_omit};
/* the waypoints after the last zeroed, as a trajectory read whole */
static int traj_tail(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  Trajectory *tr = s;
  (void)obj, (void)path, (void)ctx, (void)err, (void)errlen;
  memset(tr->w + tr->n, 0, sizeof tr->w[0] * (size_t)(TRAJ_MAX_WAYPOINTS - tr->n));
  return 0;
}
static const Field traj_fields[] = {
  {.key = "waypoints", .type = FT_LIST, .off = offsetof(Trajectory, w), .n = TRAJ_MAX_WAYPOINTS, .lo = 1,
   .flags = FIELD_REQ, .sub = &waypoint_table, .count_off = offsetof(Trajectory, n)},
};
static const FieldTable traj_table = {traj_fields, 1, sizeof(Trajectory), NULL, NULL, traj_tail, NULL};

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
static int planar_robot_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  const CodecScenarioUser *u = ctx->user;
  Robot *r;
  char msg[768];
  int rc = -1;
  (void)path;
  if (!it) return 0;
  if (!(r = malloc(sizeof *r))) return codec_errorf(err, errlen, "robot: out of memory");
  if (item_of(u->doc, "params")) codec_errorf(err, errlen, "robot: a scenario gives \"robot\" or \"params\", not both");
  else if (codec_scenario_robot(it, u->base_dir, r, err, errlen)) rc = -1;
  else if (r->dim != 2) codec_errorf(err, errlen, "robot: a dim-3 robot (a spatial scenario)");
  else if (codec_robot_params(r, slot, msg, sizeof msg)) codec_errorf(err, errlen, "robot: %s", msg);
  else rc = 0;
  free(r);
  return rc;
}
static const FieldHook planar_robot_hook = {planar_robot_read, NULL, "{\"type\": [\"string\", \"object\"]}"};

static int params_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path, (void)ctx;
  return it ? codec_params_update(it, slot, err, errlen) : 0;
}
static cJSON *params_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return codec_params_to_json(slot);
}
static const FieldHook params_hook = {params_read, params_write, "{\"type\": \"object\"}"};

static int dists_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path, (void)slot;
  return it ? read_disturbances(it, ((const CodecScenarioUser *)ctx->user)->base_dir, ctx->root, err, errlen) : 0;
}
static cJSON *dists_write(const void *slot, const FieldsCtx *ctx) {
  const SimDef *def = ctx->root;
  cJSON *a = cJSON_CreateArray();
  (void)slot;
  for (int i = 0; a && i < def->n_dist; i++) {
    cJSON *d = codec_body_disturbance_to_json(&def->dist[i], NULL);
    if (!d || !cJSON_AddItemToArray(a, d)) cJSON_Delete(d), cJSON_Delete(a), a = NULL;
  }
  return a;
}
static const FieldHook dists_hook = {dists_read, dists_write, "{\"type\": \"array\", \"maxItems\": 16}"};

#define GAIN(k, m, v) {.key = k, .type = FT_VEC, .off = offsetof(Gains, m), .n = 3, .def = v}
static const Field macro_gains[] = {GAIN("kp", kp, 1e6), GAIN("kd", kd, 1e8)}, micro_gains[] = {GAIN("kp", kp, 1e5), GAIN("kd", kd, 1e7)};
static const FieldTable macro_gain_table = {macro_gains, 2, sizeof(Gains), NULL, NULL, NULL, NULL};
static const FieldTable micro_gain_table = {micro_gains, 2, sizeof(Gains), NULL, NULL, NULL, NULL};
static const Field gains_fields[] = {
  {.key = "macro", .type = FT_OBJ, .off = 0, .sub = &macro_gain_table},
  {.key = "micro", .type = FT_OBJ, .off = sizeof(Gains), .sub = &micro_gain_table},
};
static const FieldTable gains_table = {gains_fields, 2, 2 * sizeof(Gains), NULL, NULL, NULL, NULL};
static const Field tau_fields[] = {
  {.key = "macro", .type = FT_NUM, .off = 0, .def = 100, .unit = "N"},
  {.key = "micro", .type = FT_NUM, .off = sizeof(double), .def = 1, .unit = "N"},
};
static const FieldTable tau_table = {tau_fields, 2, 2 * sizeof(double), NULL, NULL, NULL, NULL};

/* the short form (docs/scenario.md), read over sim_default_def(): what is absent stays the paper's */
static const Field scenario_fields[] = {
  {.key = "name", .type = FT_HOOK, .off = offsetof(SimDef, name), .hook = &codec_name_hook},
  {.key = "description", .type = FT_HOOK, .hook = &fields_text_hook},
  {.key = "params", .type = FT_HOOK, .off = offsetof(SimDef, params), .hook = &params_hook},
  {.key = "robot", .type = FT_HOOK, .off = offsetof(SimDef, params), .hook = &planar_robot_hook},
  {.key = "trajectory", .type = FT_OBJ, .off = offsetof(SimDef, traj), .sub = &traj_table},
  {.key = "disturbances", .type = FT_HOOK, .off = offsetof(SimDef, n_dist), .hook = &dists_hook},
  {.key = "gains", .type = FT_OBJ, .off = offsetof(SimDef, gains), .sub = &gains_table},
  CODEC_RESOLVER_FIELD(SimDef),
  {.key = "tau_min", .type = FT_OBJ, .off = offsetof(SimDef, tau_min), .sub = &tau_table},
  CODEC_RUN_FIELDS(SimDef),
};
static const FieldTable scenario_table = {scenario_fields, FIELDS_N(scenario_fields), sizeof(SimDef), NULL, NULL, NULL, NULL};

int codec_scenario_from_json(const cJSON *obj, SimDef *out, const char *base_dir, char *err,
                             size_t errlen) {
  SimDef def = sim_default_def();
  CodecScenarioUser u = {base_dir, obj};
  FieldsCtx ctx = {.keep = 1, .user = &u};
  char msg[512];

  if (!cJSON_IsObject(obj)) return codec_errorf(err, errlen, "scenario: expected an object");
  if (fields_read(obj, "", &scenario_table, &def, &ctx, err, errlen)) goto fail;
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

cJSON *codec_scenario_to_json(const SimDef *def) {
  FieldsCtx ctx = {0};
  return fields_write(&scenario_table, def, &ctx);
}

void codec_scenario_free(SimDef *def) {
  if (!def) return;
  for (int i = 0; i < def->n_dist && i < SIM_MAX_DIST; i++) dist_free(&def->dist[i]);
}

int codec_load_scenario_file(const char *path, SimDef *out, char *err, size_t errlen) {
  char msg[768], dir[4096];
  cJSON *root;
  if (codec_read_json_doc(path, &root, dir, sizeof dir, err, errlen)) return -1;
  int rc = codec_scenario_from_json(root, out, dir, msg, sizeof msg);
  if (rc) codec_errorf(err, errlen, "%s: %s", path, msg);
  cJSON_Delete(root);
  return rc;
}
