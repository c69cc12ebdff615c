/* JSON <-> Robot: robot files (docs/robot.md, schema docs/robot.schema.json). Every message
 * names the field ("cables[3].density: must be >= 0 (got -1)"); file loads prefix the path. */
#include "codec/codec.h"
#include "model/lumped.h"
#include "sim/robot_sanity.h"

#include <math.h>
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const robot_keys[] = {"name", "description", "dim", "gravity", "air_density", "bodies", "cables",
                                          "loads", NULL};
static const char *const body_keys[] = {"name", "mass", "inertia", "position", "orientation", "drag", NULL};
static const char *const cable_keys[] = {"name", "anchor", "anchor_point", "body", "point", "density", "tension_limits",
                                          "model", "EA", "winch", "diameter", "drag_coefficients", "segments",
                                          "damping_ratio", NULL};
static const char *const load_keys[] = {"body", "point", "force", NULL};

/* a point of `dim` numbers into x[3] (z = 0 in 2-D) */
static int read_point(const cJSON *item, const char *path, int dim, double x[3], char *err, size_t errlen) {
  double v[3] = {0, 0, 0};
  if (codec_read_numbers(item, path, v, dim, err, errlen)) return -1;
  memcpy(x, v, sizeof v);
  return 0;
}

static int read_string(const cJSON *item, const char *path, char *out, size_t n, char *err, size_t errlen) {
  if (!cJSON_IsString(item)) return codec_errorf(err, errlen, "%s: expected a string", path);
  if (strlen(item->valuestring) == 0 || strlen(item->valuestring) >= n)
    return codec_errorf(err, errlen, "%s: expected 1 to %zu characters", path, n - 1);
  strcpy(out, item->valuestring);
  return 0;
}

static int body_index(const Robot *r, const cJSON *item, const char *path, int ground_ok, int *out, char *err,
                      size_t errlen) {
  if (!cJSON_IsString(item))
    return codec_errorf(err, errlen, "%s: expected %sthe name of a body", path, ground_ok ? "\"ground\" or " : "");
  if (ground_ok && strcmp(item->valuestring, "ground") == 0) {
    *out = ROBOT_GROUND;
    return 0;
  }
  for (int j = 0; j < r->n_bodies; j++)
    if (strcmp(r->body[j].name, item->valuestring) == 0) {
      *out = j;
      return 0;
    }
  return codec_errorf(err, errlen, "%s: no body named '%s'", path, item->valuestring);
}

/* "drag": {"area": m^2, "cd": x} (sim/wind.h), both required when given, both >= 0 */
static int read_drag(const cJSON *o, const char *path, RobotBody *b, char *err, size_t errlen) {
  static const char *const keys[] = {"area", "cd", NULL};
  char f[112];
  if (!o) return 0;
  snprintf(f, sizeof f, "%s.drag", path);
  if (!cJSON_IsObject(o)) return codec_errorf(err, errlen, "%s: expected an object {\"area\", \"cd\"}", f);
  if (codec_check_keys(o, f, keys, err, errlen)) return -1;
  double *dst[2] = {&b->drag_area, &b->drag_cd};
  for (int k = 0; k < 2; k++) {
    char fk[128];
    snprintf(fk, sizeof fk, "%s.%s", f, keys[k]);
    if (codec_read_number(cJSON_GetObjectItemCaseSensitive(o, keys[k]), fk, dst[k], err, errlen)) return -1;
    if (!(*dst[k] >= 0)) return codec_errorf(err, errlen, "%s: must be >= 0 (got %s)", fk, sim_num(*dst[k]).s);
  }
  return 0;
}

static int read_body(const cJSON *o, const char *path, int dim, RobotBody *b, char *err, size_t errlen) {
  char f[96];
  memset(b, 0, sizeof *b);
  b->q0[0] = 1.0;
  if (codec_check_keys(o, path, body_keys, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.name", path);
  if (read_string(cJSON_GetObjectItemCaseSensitive(o, "name"), f, b->name, sizeof b->name, err, errlen)) return -1;
  if (strcmp(b->name, "ground") == 0) return codec_errorf(err, errlen, "%s: \"ground\" is reserved", f);
  snprintf(f, sizeof f, "%s.mass", path);
  if (codec_read_number(cJSON_GetObjectItemCaseSensitive(o, "mass"), f, &b->mass, err, errlen)) return -1;
  if (!(b->mass > 0)) return codec_errorf(err, errlen, "%s: must be > 0 (got %s)", f, sim_num(b->mass).s);
  snprintf(f, sizeof f, "%s.inertia", path);
  const cJSON *in = cJSON_GetObjectItemCaseSensitive(o, "inertia");
  if (dim == 2) {
    double I;
    if (codec_read_number(in, f, &I, err, errlen)) return -1;
    if (!(I > 0)) return codec_errorf(err, errlen, "%s: must be > 0 (got %s)", f, sim_num(I).s);
    b->inertia[0] = b->inertia[4] = b->inertia[8] = I;
  } else {
    if (!cJSON_IsArray(in) || cJSON_GetArraySize(in) != 3)
      return codec_errorf(err, errlen, "%s: %s (a 3x3 tensor as 3 rows)", f, in ? "expected an array of 3 rows" : "missing");
    for (int i = 0; i < 3; i++) {
      char fr[112];
      snprintf(fr, sizeof fr, "%s[%d]", f, i);
      if (codec_read_numbers(cJSON_GetArrayItem(in, i), fr, b->inertia + 3 * i, 3, err, errlen)) return -1;
    }
  }
  const cJSON *pos = cJSON_GetObjectItemCaseSensitive(o, "position");
  snprintf(f, sizeof f, "%s.position", path);
  if (pos && read_point(pos, f, dim, b->p0, err, errlen)) return -1;
  const cJSON *ori = cJSON_GetObjectItemCaseSensitive(o, "orientation");
  snprintf(f, sizeof f, "%s.orientation", path);
  if (ori) {
    if (dim == 2) return codec_errorf(err, errlen, "%s: only for dim 3 (the planar model starts unrotated)", f);
    if (codec_read_numbers(ori, f, b->q0, 4, err, errlen)) return -1;
  }
  return read_drag(cJSON_GetObjectItemCaseSensitive(o, "drag"), path, b, err, errlen);
}

/* {"bandwidth_hz" (required), "rate_max_N_per_s", "power_max_W"}: a limit not given is absent */
static int read_winch(const cJSON *o, const char *path, RobotWinch *w, char *err, size_t errlen) {
  static const char *const keys[] = {"bandwidth_hz", "rate_max_N_per_s", "power_max_W", NULL};
  double *v[3] = {&w->bandwidth_hz, &w->rate_max, &w->power_max};
  char f[128];
  if (!cJSON_IsObject(o)) return codec_errorf(err, errlen, "%s: expected {\"bandwidth_hz\", \"rate_max_N_per_s\", \"power_max_W\"}", path);
  if (codec_check_keys(o, path, keys, err, errlen)) return -1;
  for (int k = 0; k < 3; k++) {
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, keys[k]);
    snprintf(f, sizeof f, "%s.%s", path, keys[k]);
    *v[k] = INFINITY;
    if (!it && k == 0) return codec_errorf(err, errlen, "%s: missing", f);
    if (it && codec_read_number(it, f, v[k], err, errlen)) return -1;
    if (!(*v[k] > 0)) return codec_errorf(err, errlen, "%s: must be > 0 (got %g)", f, *v[k]);
  }
  return 0;
}

/* a lumped cable's "segments" (2..200, default 20) and "damping_ratio" (>= 0, default 1); the
 * keys belong to lumped cables only */
static int read_lumped(const cJSON *o, const char *path, RobotCable *c, char *err, size_t errlen) {
  const cJSON *sg = cJSON_GetObjectItemCaseSensitive(o, "segments"), *z = cJSON_GetObjectItemCaseSensitive(o, "damping_ratio");
  char f[96];
  c->segments = 0;
  c->damping_ratio = 0.0;
  if (c->model != ROBOT_CABLE_LUMPED) {
    if (sg || z) return codec_errorf(err, errlen, "%s.%s: only for a \"lumped\" cable", path, sg ? "segments" : "damping_ratio");
    return 0;
  }
  long n = 20;
  snprintf(f, sizeof f, "%s.segments", path);
  if (sg && codec_read_long(sg, f, LUMPED_MIN_SEG, LUMPED_MAX_SEG, &n, err, errlen)) return -1;
  c->segments = (int)n;
  c->damping_ratio = 1.0;
  snprintf(f, sizeof f, "%s.damping_ratio", path);
  if (z && codec_read_number(z, f, &c->damping_ratio, err, errlen)) return -1;
  if (!(c->damping_ratio >= 0) || !isfinite(c->damping_ratio))
    return codec_errorf(err, errlen, "%s: must be a finite number >= 0 (got %s)", f, sim_num(c->damping_ratio).s);
  return 0;
}

static int read_cable(const cJSON *o, const char *path, Robot *r, RobotCable *c, char *err, size_t errlen) {
  char f[96];
  double lim[2];
  if (codec_check_keys(o, path, cable_keys, err, errlen)) return -1;
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(o, "name");
  snprintf(f, sizeof f, "%s.name", path);
  if (name && read_string(name, f, c->name, sizeof c->name, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.anchor", path);
  if (body_index(r, cJSON_GetObjectItemCaseSensitive(o, "anchor"), f, 1, &c->anchor, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.anchor_point", path);
  if (read_point(cJSON_GetObjectItemCaseSensitive(o, "anchor_point"), f, r->dim, c->A0, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.body", path);
  if (body_index(r, cJSON_GetObjectItemCaseSensitive(o, "body"), f, 0, &c->body, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.point", path);
  if (read_point(cJSON_GetObjectItemCaseSensitive(o, "point"), f, r->dim, c->B0, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.density", path);
  if (codec_read_number(cJSON_GetObjectItemCaseSensitive(o, "density"), f, &c->rho, err, errlen)) return -1;
  if (!(c->rho >= 0)) return codec_errorf(err, errlen, "%s: must be >= 0 (got %s)", f, sim_num(c->rho).s);
  snprintf(f, sizeof f, "%s.tension_limits", path);
  if (codec_read_numbers(cJSON_GetObjectItemCaseSensitive(o, "tension_limits"), f, lim, 2, err, errlen)) return -1;
  if (!(lim[0] < lim[1])) return codec_errorf(err, errlen, "%s: expected [min, max] with min < max (got [%g, %g])", f, lim[0], lim[1]);
  c->tau_min = lim[0];
  c->tau_max = lim[1];
  const cJSON *m = cJSON_GetObjectItemCaseSensitive(o, "model"), *ea = cJSON_GetObjectItemCaseSensitive(o, "EA");
  snprintf(f, sizeof f, "%s.model", path);
  c->model = ROBOT_CABLE_RIGID;
  if (m) {
    if (!cJSON_IsString(m)) return codec_errorf(err, errlen, "%s: expected \"rigid\", \"catenary\" or \"lumped\"", f);
    if (strcmp(m->valuestring, "catenary") == 0) c->model = ROBOT_CABLE_CATENARY;
    else if (strcmp(m->valuestring, "lumped") == 0) c->model = ROBOT_CABLE_LUMPED;
    else if (strcmp(m->valuestring, "rigid") != 0)
      return codec_errorf(err, errlen, "%s: expected \"rigid\", \"catenary\" or \"lumped\" (got '%s')", f, m->valuestring);
  }
  if (read_lumped(o, path, c, err, errlen)) return -1;
  snprintf(f, sizeof f, "%s.EA", path);
  c->EA = 0.0;
  if (ea) {
    if (codec_read_number(ea, f, &c->EA, err, errlen)) return -1;
    if (!(c->EA > 0)) return codec_errorf(err, errlen, "%s: must be > 0 N (got %.17g)", f, c->EA);
  } else if (c->model != ROBOT_CABLE_RIGID) {
    return codec_errorf(err, errlen, "%s: missing (a %s cable needs its axial stiffness, N)", f,
                        c->model == ROBOT_CABLE_LUMPED ? "lumped" : "catenary");
  }
  const cJSON *dia = cJSON_GetObjectItemCaseSensitive(o, "diameter"), *cd = cJSON_GetObjectItemCaseSensitive(o, "drag_coefficients");
  c->cd[0] = 1.2;     /* MoorDyn's usual C_dn and C_dt (issue 22) */
  c->cd[1] = 0.008;
  snprintf(f, sizeof f, "%s.diameter", path);
  if (dia && codec_read_number(dia, f, &c->diameter, err, errlen)) return -1;
  if (!(c->diameter >= 0)) return codec_errorf(err, errlen, "%s: must be >= 0 m (got %s)", f, sim_num(c->diameter).s);
  snprintf(f, sizeof f, "%s.drag_coefficients", path);
  if (cd && codec_read_numbers(cd, f, c->cd, 2, err, errlen)) return -1;
  if (!(c->cd[0] >= 0 && c->cd[1] >= 0))
    return codec_errorf(err, errlen, "%s: expected [C_dn, C_dt], both >= 0 (got [%s, %s])", f, sim_num(c->cd[0]).s, sim_num(c->cd[1]).s);
  const cJSON *w = cJSON_GetObjectItemCaseSensitive(o, "winch");
  snprintf(f, sizeof f, "%s.winch", path);
  return w ? read_winch(w, f, &c->winch, err, errlen) : 0;
}

static int read_list(const cJSON *root, const char *key, int required, int max, int *n, char *err, size_t errlen) {
  const cJSON *a = cJSON_GetObjectItemCaseSensitive(root, key);
  *n = 0;
  if (!a) return required ? codec_errorf(err, errlen, "%s: missing (a list)", key) : 0;
  if (!cJSON_IsArray(a)) return codec_errorf(err, errlen, "%s: expected a list", key);
  *n = cJSON_GetArraySize(a);
  if (*n > max) return codec_errorf(err, errlen, "%s: at most %d (got %d)", key, max, *n);
  return 0;
}

/* Cables without a name get their stage's tag and a count per stage, as the dashboard names
 * them: the attached body's initial (upper case, lower case for the second body with that
 * initial: L1..L8 and C1..C8 on the LAR, M1.. and m1.. for macro and micro), the body's name
 * when three share an initial. Names must differ. */
static int name_cables(Robot *r, char *err, size_t errlen) {
  char tag[ROBOT_MAX_BODIES][32];
  int count[ROBOT_MAX_BODIES] = {0}, unique = 1;
  for (int j = 0; j < r->n_bodies; j++) {
    char up = (char)toupper((unsigned char)r->body[j].name[0]);
    int seen = 0;
    for (int k = 0; k < j; k++) seen |= tag[k][0] == up && tag[k][1] == '\0';
    snprintf(tag[j], sizeof tag[j], "%c", seen ? (char)tolower((unsigned char)up) : up);
    for (int k = 0; k < j; k++) unique &= strcmp(tag[k], tag[j]) != 0;
  }
  for (int i = 0; i < r->n_cables; i++) {
    RobotCable *c = &r->cable[i];
    int n = ++count[c->body];
    if (!c->name[0]) {
      char buf[48];
      size_t len = (size_t)snprintf(buf, sizeof buf, "%.12s%d", unique ? tag[c->body] : r->body[c->body].name, n);
      len = len < sizeof c->name ? len : sizeof c->name - 1;
      memcpy(c->name, buf, len);
      c->name[len] = '\0';
    }
    for (int k = 0; k < i; k++)
      if (strcmp(r->cable[k].name, c->name) == 0)
        return codec_errorf(err, errlen, "cables[%d].name: '%s' is already the name of cables[%d]", i, c->name, k);
  }
  return 0;
}

int codec_robot_from_json(const cJSON *obj, Robot *out, char *err, size_t errlen) {
  Robot *r = calloc(1, sizeof *r);
  char f[64], msg[512];
  long dim;
  int rc = -1, n;
  if (!r) return codec_errorf(err, errlen, "robot: out of memory");
  if (codec_check_keys(obj, "", robot_keys, err, errlen)) goto done;
  const cJSON *name = cJSON_GetObjectItemCaseSensitive(obj, "name");
  if (name && read_string(name, "name", r->name, sizeof r->name, err, errlen)) goto done;
  const cJSON *desc = cJSON_GetObjectItemCaseSensitive(obj, "description");
  if (desc && !cJSON_IsString(desc)) { codec_errorf(err, errlen, "description: expected a string"); goto done; }
  if (codec_read_long(cJSON_GetObjectItemCaseSensitive(obj, "dim"), "dim", 2, 3, &dim, err, errlen)) goto done;
  r->dim = (int)dim;
  const cJSON *g = cJSON_GetObjectItemCaseSensitive(obj, "gravity");
  if (g && read_point(g, "gravity", r->dim, r->gravity, err, errlen)) goto done;
  const cJSON *rho = cJSON_GetObjectItemCaseSensitive(obj, "air_density");
  r->air_density = 1.225;   /* ISA sea level */
  if (rho && codec_read_number(rho, "air_density", &r->air_density, err, errlen)) goto done;
  if (!(r->air_density >= 0)) { codec_errorf(err, errlen, "air_density: must be >= 0 (got %s)", sim_num(r->air_density).s); goto done; }

  if (read_list(obj, "bodies", 1, ROBOT_MAX_BODIES, &n, err, errlen)) goto done;
  if (n == 0) { codec_errorf(err, errlen, "bodies: need at least one body"); goto done; }
  for (int j = 0; j < n; j++) {
    snprintf(f, sizeof f, "bodies[%d]", j);
    if (read_body(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(obj, "bodies"), j), f, r->dim, &r->body[j], err, errlen)) goto done;
    for (int k = 0; k < j; k++)
      if (strcmp(r->body[k].name, r->body[j].name) == 0) { codec_errorf(err, errlen, "%s.name: '%s' is already bodies[%d]", f, r->body[j].name, k); goto done; }
    r->n_bodies = j + 1;
  }
  if (read_list(obj, "cables", 1, ROBOT_MAX_CABLES, &r->n_cables, err, errlen)) goto done;
  for (int i = 0; i < r->n_cables; i++) {
    snprintf(f, sizeof f, "cables[%d]", i);
    if (read_cable(cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(obj, "cables"), i), f, r, &r->cable[i], err, errlen)) goto done;
  }
  if (name_cables(r, err, errlen)) goto done;
  if (read_list(obj, "loads", 0, ROBOT_MAX_LOADS, &r->n_loads, err, errlen)) goto done;
  for (int l = 0; l < r->n_loads; l++) {
    const cJSON *o = cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(obj, "loads"), l);
    char fk[96];
    snprintf(f, sizeof f, "loads[%d]", l);
    if (codec_check_keys(o, f, load_keys, err, errlen)) goto done;
    snprintf(fk, sizeof fk, "%s.body", f);
    if (body_index(r, cJSON_GetObjectItemCaseSensitive(o, "body"), fk, 0, &r->load[l].body, err, errlen)) goto done;
    snprintf(fk, sizeof fk, "%s.point", f);
    if (read_point(cJSON_GetObjectItemCaseSensitive(o, "point"), fk, r->dim, r->load[l].point, err, errlen)) goto done;
    snprintf(fk, sizeof fk, "%s.force", f);
    if (read_point(cJSON_GetObjectItemCaseSensitive(o, "force"), fk, r->dim, r->load[l].force, err, errlen)) goto done;
  }
  if (robot_check(r, msg, sizeof msg) || ssim_robot_bounds(r, msg, sizeof msg)) { codec_errorf(err, errlen, "%s", msg); goto done; }
  *out = *r;
  rc = 0;
done:
  free(r);
  return rc;
}

/* hypot and atan2 of the file's points give Table 1 back up to an ulp; round them to the
 * decimals a person would write (15 digits, and degrees), so that a dim-2 file of the paper's
 * robot gives exactly the numbers of scenarios/paper.json */
static double tidy_length(double x) {
  char buf[40];
  snprintf(buf, sizeof buf, "%.15g", x);
  return strtod(buf, NULL);
}

int codec_robot_params(const Robot *r, ModelParams *p, char *err, size_t errlen) {
  ModelParams q;
  if (robot_to_params(r, &q, err, errlen)) return -1;
  q.R_A = tidy_length(q.R_A);
  q.R_B = tidy_length(q.R_B);
  q.R_a = tidy_length(q.R_a);
  q.R_b = tidy_length(q.R_b);
  for (int i = 0; i < MODEL_NC; i++) {
    q.theta_A[i] = codec_rad_from_deg(codec_deg_from_rad(q.theta_A[i]));
    q.theta_B[i] = codec_rad_from_deg(codec_deg_from_rad(q.theta_B[i]));
    q.theta_a[i] = codec_rad_from_deg(codec_deg_from_rad(q.theta_a[i]));
    q.theta_b[i] = codec_rad_from_deg(codec_deg_from_rad(q.theta_b[i]));
  }
  *p = q;
  return 0;
}

int codec_load_robot_file(const char *path, Robot *out, char *err, size_t errlen) {
  cJSON *root;
  char msg[768];
  if (codec_read_json_file(path, &root, err, errlen)) return -1;
  int rc = codec_robot_from_json(root, out, msg, sizeof msg);
  cJSON_Delete(root);
  if (rc) return codec_errorf(err, errlen, "%s: %s", path, msg);
  return 0;
}

int codec_scenario_robot(const cJSON *it, const char *base_dir, Robot *out, char *err, size_t errlen) {
  char path[4096], msg[768];
  if (cJSON_IsObject(it)) {
    if (codec_robot_from_json(it, out, msg, sizeof msg)) return codec_errorf(err, errlen, "robot.%s", msg);
    return 0;
  }
  if (!cJSON_IsString(it)) return codec_errorf(err, errlen, "robot: expected a file name or a robot object");
  codec_robot_path(it->valuestring, base_dir, path, sizeof path);
  if (codec_load_robot_file(path, out, msg, sizeof msg)) return codec_errorf(err, errlen, "robot: %s", msg);
  return 0;
}

static cJSON *vec(const double *x, int n) { return cJSON_CreateDoubleArray(x, n); }

cJSON *codec_robot_to_json(const Robot *r) {
  cJSON *o = cJSON_CreateObject(), *bodies, *cables, *loads;
  int d = r->dim;
  if (!o) return NULL;
  if (r->name[0]) cJSON_AddStringToObject(o, "name", r->name);
  cJSON_AddNumberToObject(o, "dim", d);
  cJSON_AddItemToObject(o, "gravity", vec(r->gravity, d));
  if (r->air_density != 1.225) cJSON_AddNumberToObject(o, "air_density", r->air_density);   /* the default */
  cJSON_AddItemToObject(o, "bodies", bodies = cJSON_CreateArray());
  for (int j = 0; j < r->n_bodies; j++) {
    const RobotBody *b = &r->body[j];
    cJSON *bo = cJSON_CreateObject();
    cJSON_AddItemToArray(bodies, bo);
    cJSON_AddStringToObject(bo, "name", b->name);
    cJSON_AddNumberToObject(bo, "mass", b->mass);
    if (d == 2) {
      cJSON_AddNumberToObject(bo, "inertia", b->inertia[8]);
    } else {
      cJSON *in = cJSON_CreateArray();
      for (int i = 0; i < 3; i++) cJSON_AddItemToArray(in, vec(b->inertia + 3 * i, 3));
      cJSON_AddItemToObject(bo, "inertia", in);
    }
    cJSON_AddItemToObject(bo, "position", vec(b->p0, d));
    if (d == 3) cJSON_AddItemToObject(bo, "orientation", vec(b->q0, 4));
    if (b->drag_area > 0 || b->drag_cd > 0) {
      cJSON *dr = cJSON_CreateObject();
      cJSON_AddNumberToObject(dr, "area", b->drag_area);
      cJSON_AddNumberToObject(dr, "cd", b->drag_cd);
      cJSON_AddItemToObject(bo, "drag", dr);
    }
  }
  cJSON_AddItemToObject(o, "cables", cables = cJSON_CreateArray());
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    cJSON *co = cJSON_CreateObject();
    double lim[2] = {c->tau_min, c->tau_max};
    cJSON_AddItemToArray(cables, co);
    cJSON_AddStringToObject(co, "name", c->name);
    cJSON_AddStringToObject(co, "anchor", c->anchor == ROBOT_GROUND ? "ground" : r->body[c->anchor].name);
    cJSON_AddItemToObject(co, "anchor_point", vec(c->A0, d));
    cJSON_AddStringToObject(co, "body", r->body[c->body].name);
    cJSON_AddItemToObject(co, "point", vec(c->B0, d));
    cJSON_AddNumberToObject(co, "density", c->rho);
    cJSON_AddItemToObject(co, "tension_limits", vec(lim, 2));
    if (c->model == ROBOT_CABLE_CATENARY) cJSON_AddStringToObject(co, "model", "catenary");
    if (c->model == ROBOT_CABLE_LUMPED) {
      cJSON_AddStringToObject(co, "model", "lumped");
      cJSON_AddNumberToObject(co, "segments", c->segments);
      cJSON_AddNumberToObject(co, "damping_ratio", c->damping_ratio);
    }
    if (c->EA > 0) cJSON_AddNumberToObject(co, "EA", c->EA);
    if (c->diameter > 0) {
      cJSON_AddNumberToObject(co, "diameter", c->diameter);
      cJSON_AddItemToObject(co, "drag_coefficients", vec(c->cd, 2));
    }
    if (c->winch.bandwidth_hz > 0) {
      cJSON *w = cJSON_AddObjectToObject(co, "winch");
      cJSON_AddNumberToObject(w, "bandwidth_hz", c->winch.bandwidth_hz);
      if (isfinite(c->winch.rate_max)) cJSON_AddNumberToObject(w, "rate_max_N_per_s", c->winch.rate_max);
      if (isfinite(c->winch.power_max)) cJSON_AddNumberToObject(w, "power_max_W", c->winch.power_max);
    }
  }
  cJSON_AddItemToObject(o, "loads", loads = cJSON_CreateArray());
  for (int l = 0; l < r->n_loads; l++) {
    const RobotLoad *ld = &r->load[l];
    cJSON *lo = cJSON_CreateObject();
    cJSON_AddItemToArray(loads, lo);
    cJSON_AddStringToObject(lo, "body", r->body[ld->body].name);
    cJSON_AddItemToObject(lo, "point", vec(ld->point, d));
    cJSON_AddItemToObject(lo, "force", vec(ld->force, d));
  }
  return o;
}
