/* The spec of `mmsim workspace` (codec/workspace.h, docs/workspace.md): read and checked whole
 * before anything runs, every message naming its field. */
#include "codec/workspace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "model/spatial.h"
#include "sim/statics.h"

#define DEG2RAD (3.14159265358979323846 / 180.0)
#define MAX_AXIS 100000

static void dir_of(const char *path, char *dir, size_t n) {
  const char *slash = path ? strrchr(path, '/') : NULL;
  if (!slash) codec_errorf(dir, n, ".");
  else if (slash == path) codec_errorf(dir, n, "/");
  else codec_errorf(dir, n, "%.*s", (int)(slash - path), path);
}

/* a planar scenario (the paper's robot) in the robot-file form the statics and the spatial
 * runner take: its robot (robot_from_params), gains x, y, angle on rows 0, 1, 5, its
 * disturbances (owned by def now), resolver, pretensions, solver and run settings */
static void spatial_of_planar(const SimDef *p, SpatialDef *def) {
  memset(def, 0, sizeof *def);
  snprintf(def->name, sizeof def->name, "%s", p->name);
  robot_from_params(&p->params, &def->robot);
  double p0[2][3], rot[2][3] = {{0, 0, 0}, {0, 0, 0}};
  for (int j = 0; j < 2; j++) memcpy(p0[j], def->robot.body[j].p0, sizeof p0[j]);
  ssim_move_segment(&def->move, 2, 1.0, (const double(*)[3])p0, (const double(*)[3])p0, (const double(*)[3])rot);
  for (int j = 0; j < 2; j++) {
    static const int row[3] = {0, 1, 5};
    for (int k = 0; k < 3; k++) {
      def->gains[j].kp[row[k]] = p->gains[j].kp[k];
      def->gains[j].kd[row[k]] = p->gains[j].kd[k];
    }
    def->tau_pre[j] = p->tau_min[j];
  }
  def->n_dist = p->n_dist;
  memcpy(def->dist, p->dist, sizeof def->dist);
  def->resolver = p->resolver;
  def->rtol = p->rtol, def->atol = p->atol, def->max_step = p->max_step, def->max_steps = p->max_steps;
  def->duration = p->duration, def->output_rate = p->output_rate;
  def->end_mode = p->end_mode, def->force_limit = p->force_limit;
}

/* "scenario": a file relative to the spec, or inline; *doc_out is the scenario written whole */
static int read_scenario(WorkspaceSpec *s, const cJSON *sc, const char *spec_dir, cJSON **doc_out, char *err, size_t errlen) {
  char msg[1024], path[4200], dir[4096];
  cJSON *doc = NULL;
  int rc = -1;
  if (cJSON_IsString(sc)) {
    if (sc->valuestring[0] == '/' || strcmp(spec_dir, ".") == 0) snprintf(path, sizeof path, "%s", sc->valuestring);
    else snprintf(path, sizeof path, "%s/%s", spec_dir, sc->valuestring);
    if (codec_read_json_file(path, &doc, msg, sizeof msg)) return codec_errorf(err, errlen, "scenario: %s", msg);
    dir_of(path, dir, sizeof dir);
  } else if (cJSON_IsObject(sc)) {
    if (!(doc = cJSON_Duplicate(sc, 1))) return codec_errorf(err, errlen, "out of memory");
    snprintf(dir, sizeof dir, "%s", spec_dir);
  } else {
    return codec_errorf(err, errlen, "scenario: %s", sc ? "expected a file path (a string) or a scenario object"
                                                        : "missing (a scenario file or object)");
  }
  if (!(s->def = calloc(1, sizeof *s->def))) goto oom;
  if (codec_scenario_doc_is_spatial(doc, dir)) {
    if (codec_spatial_scenario_from_json(doc, s->def, dir, msg, sizeof msg)) {
      codec_errorf(err, errlen, "scenario: %s", msg);
      goto fail;
    }
  } else {
    SimDef p;
    if (codec_scenario_from_json(doc, &p, dir, msg, sizeof msg)) {
      codec_errorf(err, errlen, "scenario: %s", msg);
      goto fail;
    }
    spatial_of_planar(&p, s->def);
  }
  if (!(*doc_out = codec_spatial_scenario_to_json(s->def))) goto oom;
  rc = 0;
  goto done;
oom:
  codec_errorf(err, errlen, "out of memory");
fail:
  if (s->def) codec_spatial_scenario_free(s->def);
  free(s->def);
  s->def = NULL;
done:
  cJSON_Delete(doc);
  return rc;
}

/* [from, to, count] */
static int read_axis(const cJSON *it, const char *path, double lo, double hi, WorkspaceAxis *a, char *err, size_t errlen) {
  double v[3];
  if (!it) return codec_errorf(err, errlen, "%s: missing ([from, to, count])", path);
  if (codec_read_numbers(it, path, v, 3, err, errlen)) return -1;
  if (!(v[2] >= 1 && v[2] <= MAX_AXIS && v[2] == floor(v[2])))
    return codec_errorf(err, errlen, "%s: count (the third number) must be an integer in [1, %d] (got %g)", path, MAX_AXIS, v[2]);
  for (int k = 0; k < 2; k++)
    if (!(v[k] >= lo && v[k] <= hi)) return codec_errorf(err, errlen, "%s: values must be in [%g, %g] (got %g)", path, lo, hi, v[k]);
  if (v[2] == 1 && v[1] != v[0]) return codec_errorf(err, errlen, "%s: one point (count 1) needs from = to (got %g, %g)", path, v[0], v[1]);
  if (v[2] > 1 && !(v[1] > v[0])) return codec_errorf(err, errlen, "%s: expected from < to (got %g, %g)", path, v[0], v[1]);
  *a = (WorkspaceAxis){v[0], v[1], (long)v[2]};
  return 0;
}

static int read_sky(WorkspaceSpec *s, const cJSON *o, char *err, size_t errlen) {
  static const char *const keys[] = {"radius", "centre", "zenith_deg", "azimuth_deg", "orientation", NULL};
  const cJSON *it;
  if (!cJSON_IsObject(o)) return codec_errorf(err, errlen, "sky: expected an object");
  if (codec_check_keys(o, "sky", keys, err, errlen)) return -1;
  if (s->def->robot.dim != 3) return codec_errorf(err, errlen, "sky: for dim-3 robots (a dim-2 robot maps a \"box\")");
  if (!(it = cJSON_GetObjectItemCaseSensitive(o, "radius"))) return codec_errorf(err, errlen, "sky.radius: missing (m)");
  if (codec_read_number(it, "sky.radius", &s->radius, err, errlen)) return -1;
  if (!(s->radius > 0)) return codec_errorf(err, errlen, "sky.radius: must be > 0 m (got %g)", s->radius);
  if ((it = cJSON_GetObjectItemCaseSensitive(o, "centre")) && codec_read_numbers(it, "sky.centre", s->centre, 3, err, errlen)) return -1;
  if (read_axis(cJSON_GetObjectItemCaseSensitive(o, "zenith_deg"), "sky.zenith_deg", 0, 180, &s->zenith, err, errlen) ||
      read_axis(cJSON_GetObjectItemCaseSensitive(o, "azimuth_deg"), "sky.azimuth_deg", -360, 360, &s->azimuth, err, errlen))
    return -1;
  if ((it = cJSON_GetObjectItemCaseSensitive(o, "orientation"))) {
    if (cJSON_IsString(it) && strcmp(it->valuestring, "radial") == 0) s->radial = 1;
    else if (!cJSON_IsString(it) || strcmp(it->valuestring, "home") != 0)
      return codec_errorf(err, errlen, "sky.orientation: expected \"home\" or \"radial\"");
  }
  s->n_points = s->zenith.count * s->azimuth.count;
  return 0;
}

static int read_box(WorkspaceSpec *s, const cJSON *o, char *err, size_t errlen) {
  static const char *const keys[] = {"x", "y", "z", NULL};
  static const char *const names[3] = {"box.x", "box.y", "box.z"};
  if (!cJSON_IsObject(o)) return codec_errorf(err, errlen, "box: expected an object");
  if (codec_check_keys(o, "box", keys, err, errlen)) return -1;
  s->n_points = 1;
  for (int k = 0; k < 3; k++) {
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, names[k] + 4);
    double home = s->def->robot.body[s->body].p0[k];
    if (k == 2 && s->def->robot.dim == 2) {
      if (it) return codec_errorf(err, errlen, "box.z: a dim-2 robot moves in the plane z = 0 (leave z out)");
      s->axis[2] = (WorkspaceAxis){home, home, 1};
      continue;
    }
    if (read_axis(it, names[k], -1e7, 1e7, &s->axis[k], err, errlen)) return -1;
    s->n_points *= s->axis[k].count;
  }
  return 0;
}

static int read_checks(WorkspaceSpec *s, const cJSON *a, char *err, size_t errlen) {
  static const char *const names[3] = {"static", "stiffness", "closed_loop"};
  if (!a) return codec_errorf(err, errlen, "checks: missing (a list of \"static\", \"stiffness\", \"closed_loop\")");
  if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) < 1)
    return codec_errorf(err, errlen, "checks: expected a non-empty list of \"static\", \"stiffness\", \"closed_loop\"");
  int i = 0;
  for (const cJSON *e = a->child; e; e = e->next, i++) {
    int bit = 0;
    for (int k = 0; k < 3 && cJSON_IsString(e); k++)
      if (strcmp(e->valuestring, names[k]) == 0) bit = 1 << k;
    if (!bit) return codec_errorf(err, errlen, "checks[%d]: expected \"static\", \"stiffness\" or \"closed_loop\"", i);
    if (s->checks & bit) return codec_errorf(err, errlen, "checks[%d]: \"%s\" is listed twice", i, e->valuestring);
    s->checks |= bit;
  }
  if (s->checks & WS_CHECK_STIFFNESS)
    for (int c = 0; c < s->def->robot.n_cables; c++)
      if (!(s->def->robot.cable[c].EA > 0))
        return codec_errorf(err, errlen, "checks: \"stiffness\" needs the axial stiffness \"EA\" of every cable in the robot file "
                                         "(robot cables[%d] has none; docs/robot.md)", c);
  return 0;
}

int codec_workspace_parse(const char *text, size_t len, const char *spec_path, WorkspaceSpec *out, char *err,
                          size_t errlen) {
  static const char *const keys[] = {"description", "scenario", "body", "sky", "box", "checks", "hold_s", "run_timeout_s", NULL};
  char dir[4096];
  cJSON *root = NULL, *full = NULL, *norm = NULL;
  const cJSON *it;
  WorkspaceSpec s;
  memset(&s, 0, sizeof s);
  s.hold_s = 30;
  s.below = -1;
  dir_of(spec_path, dir, sizeof dir);
  if (codec_parse(text, len, "spec", &root, err, errlen)) return -1;
  if (!cJSON_IsObject(root)) {
    codec_errorf(err, errlen, "root: expected an object");
    goto fail;
  }
  if (codec_check_keys(root, "", keys, err, errlen)) goto fail;
  if ((it = cJSON_GetObjectItemCaseSensitive(root, "description")) && !cJSON_IsString(it)) {
    codec_errorf(err, errlen, "description: expected a string");
    goto fail;
  }
  if (read_scenario(&s, cJSON_GetObjectItemCaseSensitive(root, "scenario"), dir, &full, err, errlen)) goto fail;
  const Robot *r = &s.def->robot;
  it = cJSON_GetObjectItemCaseSensitive(root, "body");
  if (!cJSON_IsString(it)) {
    codec_errorf(err, errlen, "body: %s", it ? "expected a body's name (a string)" : "missing (the body whose pose is mapped)");
    goto fail;
  }
  s.body = -1;
  for (int j = 0; j < r->n_bodies; j++)
    if (strcmp(r->body[j].name, it->valuestring) == 0) s.body = j;
  if (s.body < 0) {
    codec_errorf(err, errlen, "body: the robot has no body named '%.64s'", it->valuestring);
    goto fail;
  }
  for (int c = 0; c < r->n_cables && s.below < 0; c++)
    if (r->cable[c].anchor == s.body) s.below = r->cable[c].body;
  const cJSON *sky = cJSON_GetObjectItemCaseSensitive(root, "sky"), *box = cJSON_GetObjectItemCaseSensitive(root, "box");
  if (!sky == !box) {
    codec_errorf(err, errlen, "%s", sky ? "box: give a \"sky\" or a \"box\", not both" : "sky: missing (a \"sky\" or a \"box\" grid)");
    goto fail;
  }
  s.grid = sky ? WS_SKY : WS_BOX;
  if (sky ? read_sky(&s, sky, err, errlen) : read_box(&s, box, err, errlen)) goto fail;
  if (s.n_points > WS_MAX_POINTS) {
    codec_errorf(err, errlen, "%s: %ld points, at most %d", sky ? "sky" : "box", s.n_points, WS_MAX_POINTS);
    goto fail;
  }
  if (read_checks(&s, cJSON_GetObjectItemCaseSensitive(root, "checks"), err, errlen)) goto fail;
  if ((it = cJSON_GetObjectItemCaseSensitive(root, "hold_s"))) {
    if (codec_read_number(it, "hold_s", &s.hold_s, err, errlen)) goto fail;
    if (!(s.hold_s > 0 && s.hold_s <= 1e5)) {
      codec_errorf(err, errlen, "hold_s: must be in (0, 1e5] s (got %.17g)", s.hold_s);
      goto fail;
    }
  }
  if ((it = cJSON_GetObjectItemCaseSensitive(root, "run_timeout_s"))) {
    if (codec_read_number(it, "run_timeout_s", &s.run_timeout_s, err, errlen)) goto fail;
    if (!(s.run_timeout_s > 0 && s.run_timeout_s <= 1e9)) {
      codec_errorf(err, errlen, "run_timeout_s: must be in (0, 1e9] s (got %.17g)", s.run_timeout_s);
      goto fail;
    }
  }
  /* the spec as run: the scenario written whole, the rest as given */
  if (!(norm = cJSON_Duplicate(root, 1))) goto oom;
  cJSON_ReplaceItemInObjectCaseSensitive(norm, "scenario", full);
  full = NULL;
  if (!(s.text = cJSON_Print(norm))) goto oom;
  cJSON_Delete(norm);
  cJSON_Delete(root);
  *out = s;
  return 0;
oom:
  codec_errorf(err, errlen, "out of memory");
fail:
  cJSON_Delete(full);
  cJSON_Delete(norm);
  cJSON_Delete(root);
  s.text = NULL;
  codec_workspace_free(&s);
  return -1;
}

void codec_workspace_free(WorkspaceSpec *s) {
  if (!s) return;
  if (s->def) codec_spatial_scenario_free(s->def);
  free(s->def);
  free(s->text);
  s->def = NULL;
  s->text = NULL;
}

double codec_workspace_axis_value(const WorkspaceAxis *a, long k) {
  return a->count > 1 ? a->from + (a->to - a->from) * (double)k / (double)(a->count - 1) : a->from;
}

void codec_workspace_point(const WorkspaceSpec *s, long index, double p[3], double q[4], double coord[3], double los[3]) {
  const RobotBody *b = &s->def->robot.body[s->body];
  if (s->grid == WS_SKY) {
    double z = codec_workspace_axis_value(&s->zenith, index / s->azimuth.count);
    double a = codec_workspace_axis_value(&s->azimuth, index % s->azimuth.count);
    statics_sky_pose(s->centre, s->radius, z * DEG2RAD, a * DEG2RAD, s->radial, b->q0, p, q);
    coord[0] = z, coord[1] = a, coord[2] = NAN;
    for (int k = 0; k < 3; k++) los[k] = (p[k] - s->centre[k]) / s->radius;
    return;
  }
  long nx = s->axis[0].count, ny = s->axis[1].count;
  coord[0] = codec_workspace_axis_value(&s->axis[0], index % nx);
  coord[1] = codec_workspace_axis_value(&s->axis[1], (index / nx) % ny);
  coord[2] = codec_workspace_axis_value(&s->axis[2], index / (nx * ny));
  memcpy(p, coord, 3 * sizeof *p);
  memcpy(q, b->q0, 4 * sizeof *q);
  los[0] = los[1] = los[2] = NAN;
}
