/* set_trajectory (protocol/README.md) in both forms: the planar one {t, macro: {x, y, phi_deg},
 * micro} of the paper's stages, and the body-named one {t, bodies: {NAME: {p, rotation_deg}}} of
 * any robot (also a scenario's trajectory.waypoints), whose names are read against the robot
 * when it is applied (codec_body_traj_resolve): the codec does not know the robot. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/command.h"
#include "codec/command_internal.h"

#define DEG (3.14159265358979323846 / 180.0)
#define POSE_MAX_M 1000.0               /* |x|, |y| of a planar waypoint (R_A is 900 m) */
#define BODY_MAX_M 1e5                  /* |p| components of a body-named waypoint */
#define ANGLE_MAX_DEG 360.0             /* |phi|, |psi| of a planar waypoint */
#define TIME_MAX_S 1e6                  /* |t| of a waypoint */

static int fail(CommandError *e, CommandErrorCode code, const char *field, const char *text) {
  return codec_command_error(e, code, field, text);
}

static int parse_pose(const cJSON *it, const char *path, const char *angle_key, double X[3], CommandError *e) {
  const char *const keys[] = {"x", "y", angle_key, NULL};
  char field[160], text[80];
  if (!cJSON_IsObject(it)) {
    snprintf(text, sizeof text, "expected an object {x, y, %s}", angle_key);
    return fail(e, CERR_BAD_FIELD, path, text);
  }
  if (codec_command_check_keys(it, path, keys, "a pose", e)) return -1;
  for (int j = 0; j < 3; j++) {
    double lim = j < 2 ? POSE_MAX_M : ANGLE_MAX_DEG;
    snprintf(field, sizeof field, "%s.%s", path, keys[j]);
    if (codec_command_read_range(cJSON_GetObjectItemCaseSensitive(it, keys[j]), field, -lim, lim, e, &X[j])) return -1;
  }
  X[2] *= DEG;
  return 0;
}

/* the waypoints' t: present, in range, increasing */
static int read_t(const cJSON *c, const char *path, int i, const double *prev, double *t, CommandError *e) {
  char field[96], text[160];
  snprintf(field, sizeof field, "%s.t", path);
  if (codec_command_read_range(cJSON_GetObjectItemCaseSensitive(c, "t"), field, -TIME_MAX_S, TIME_MAX_S, e, t)) return -1;
  if (i > 0 && !(*t > *prev)) {
    snprintf(text, sizeof text, "must be greater than the previous waypoint's t = %g (got %s)", *prev, sim_num(*t).s);
    return fail(e, CERR_OUT_OF_RANGE, field, text);
  }
  return 0;
}

static int parse_planar(const cJSON *w, Trajectory *tr, CommandError *e) {
  static const char *const wkeys[] = {"t", "macro", "micro", NULL};
  int i = 0;
  char path[64], field[96];
  memset(tr, 0, sizeof *tr);
  tr->n = cJSON_GetArraySize(w);
  for (const cJSON *c = w->child; c; c = c->next, i++) {
    Waypoint *wp = &tr->w[i];
    snprintf(path, sizeof path, "waypoints[%d]", i);
    if (!cJSON_IsObject(c)) return fail(e, CERR_BAD_FIELD, path, "expected an object {t, macro, micro}");
    if (codec_command_check_keys(c, path, wkeys, "a waypoint", e)) return -1;
    if (read_t(c, path, i, i ? &tr->w[i - 1].t : NULL, &wp->t, e)) return -1;
    const cJSON *mac = cJSON_GetObjectItemCaseSensitive(c, "macro");
    const cJSON *mic = cJSON_GetObjectItemCaseSensitive(c, "micro");
    snprintf(field, sizeof field, "%s.macro", path);
    if (!mac) return fail(e, CERR_BAD_FIELD, field, "missing (expected {x, y, phi_deg})");
    if (parse_pose(mac, field, "phi_deg", wp->X, e)) return -1;
    if (mic) {
      snprintf(field, sizeof field, "%s.micro", path);
      if (parse_pose(mic, field, "psi_deg", wp->x, e)) return -1;
    } else {
      memcpy(wp->x, wp->X, sizeof wp->x);
    }
  }
  char err[200];
  if (traj_check(tr, err, sizeof err)) return fail(e, CERR_OUT_OF_RANGE, "waypoints", err);
  return 0;
}

/* an array of lo..hi numbers in [-lim, lim] (or, with one_ok, a lone number): the count */
static int read_nums(const cJSON *it, const char *field, int lo, int hi, int one_ok, double lim, double *v, CommandError *e) {
  char f[192], text[96];
  if (one_ok && cJSON_IsNumber(it)) return codec_command_read_range(it, field, -lim, lim, e, v) ? -1 : 1;
  int n = cJSON_IsArray(it) ? cJSON_GetArraySize(it) : -1;
  if (n < lo || n > hi) {
    if (lo == hi) snprintf(text, sizeof text, "expected %s%d numbers", one_ok ? "a number or " : "", lo);
    else snprintf(text, sizeof text, "expected %d to %d numbers", lo, hi);
    return fail(e, CERR_BAD_FIELD, field, text);
  }
  int k = 0;
  for (const cJSON *c = it->child; c; c = c->next, k++) {
    snprintf(f, sizeof f, "%s[%d]", field, k);
    if (codec_command_read_range(c, f, -lim, lim, e, &v[k])) return -1;
  }
  return n;
}

int codec_body_traj_read(const cJSON *w, BodyTraj *bt, CommandError *e) {
  static const char *const wkeys[] = {"t", "bodies", NULL}, *const bkeys[] = {"p", "rotation_deg", NULL};
  char path[64], field[128], text[160];
  memset(bt, 0, sizeof *bt);
  if (!cJSON_IsArray(w)) return fail(e, CERR_BAD_FIELD, "waypoints", "expected an array of waypoints");
  bt->n = cJSON_GetArraySize(w);
  if (bt->n < 1 || bt->n > TRAJ_MAX_WAYPOINTS) {
    snprintf(text, sizeof text, "must hold 1..%d waypoints (got %d)", TRAJ_MAX_WAYPOINTS, bt->n);
    return fail(e, CERR_OUT_OF_RANGE, "waypoints", text);
  }
  int i = 0;
  for (const cJSON *c = w->child; c; c = c->next, i++) {
    snprintf(path, sizeof path, "waypoints[%d]", i);
    if (!cJSON_IsObject(c)) return fail(e, CERR_BAD_FIELD, path, "expected an object {t, bodies}");
    if (codec_command_check_keys(c, path, wkeys, "a body-named waypoint", e)) return -1;
    if (read_t(c, path, i, i ? &bt->t[i - 1] : NULL, &bt->t[i], e)) return -1;
    const cJSON *bodies = cJSON_GetObjectItemCaseSensitive(c, "bodies");
    snprintf(field, sizeof field, "%s.bodies", path);
    if (!cJSON_IsObject(bodies)) return fail(e, CERR_BAD_FIELD, field, "expected an object keyed by body names");
    for (const cJSON *b = bodies->child; b; b = b->next) {
      snprintf(field, sizeof field, "%s.bodies.%.40s", path, b->string);
      if (strlen(b->string) >= sizeof bt->names[0] || !b->string[0]) return fail(e, CERR_BAD_FIELD, field, "not a body name");
      if (!cJSON_IsObject(b)) return fail(e, CERR_BAD_FIELD, field, "expected an object {p, rotation_deg}");
      if (codec_command_check_keys(b, field, bkeys, "a body's pose", e)) return -1;
      if (bt->n_poses >= CMD_TRAJ_MAX_POSES) {
        snprintf(text, sizeof text, "at most %d body poses in all the waypoints", CMD_TRAJ_MAX_POSES);
        return fail(e, CERR_OUT_OF_RANGE, "waypoints", text);
      }
      BodyPose *ps = &bt->pose[bt->n_poses];
      int k = 0;
      while (k < bt->n_names && strcmp(bt->names[k], b->string)) k++;
      if (k == bt->n_names) {
        if (k >= ROBOT_MAX_BODIES) {
          snprintf(text, sizeof text, "names more than %d bodies", ROBOT_MAX_BODIES);
          return fail(e, CERR_BAD_FIELD, field, text);
        }
        snprintf(bt->names[bt->n_names++], sizeof bt->names[0], "%s", b->string);
      }
      ps->wp = i;
      ps->name = k;
      char f[160];
      const cJSON *p = cJSON_GetObjectItemCaseSensitive(b, "p"), *r = cJSON_GetObjectItemCaseSensitive(b, "rotation_deg");
      snprintf(f, sizeof f, "%s.p", field);
      if (p && (ps->np = read_nums(p, f, 2, 3, 0, BODY_MAX_M, ps->p, e)) < 0) return -1;
      snprintf(f, sizeof f, "%s.rotation_deg", field);
      if (r && (ps->nrot = read_nums(r, f, 3, 3, 1, 180.0, ps->rot_deg, e)) < 0) return -1;
      bt->n_poses++;
    }
  }
  return 0;
}

/* the field of ssim_move_check's "field: text" */
static int move_fail(CommandError *e, const char *msg) {
  char field[128];
  const char *colon = strchr(msg, ':');
  size_t n = colon ? (size_t)(colon - msg) : 0;
  if (n >= sizeof field) n = 0;
  memcpy(field, msg, n);
  field[n] = '\0';
  return fail(e, CERR_OUT_OF_RANGE, field, colon ? colon + 2 : msg);
}

int codec_body_traj_resolve(const BodyTraj *bt, const Robot *r, const double (*hold_p)[3], const double (*hold_rot)[3],
                            double t0, SpatialMove *out, CommandError *e) {
  int body[ROBOT_MAX_BODIES];
  char field[160], text[200];
  for (int k = 0; k < bt->n_names; k++) {
    body[k] = -1;
    for (int j = 0; j < r->n_bodies; j++)
      if (!strcmp(r->body[j].name, bt->names[k])) body[k] = j;
    if (body[k] < 0) {
      int at = 0;
      while (at < bt->n_poses && bt->pose[at].name != k) at++;
      snprintf(field, sizeof field, "waypoints[%d].bodies.%s", bt->pose[at].wp, bt->names[k]);
      int len = snprintf(text, sizeof text, "the robot has no body of that name (bodies:");
      for (int j = 0; j < r->n_bodies && len > 0 && (size_t)len < sizeof text; j++)
        len += snprintf(text + len, sizeof text - (size_t)len, " %s", r->body[j].name);
      if (len > 0 && (size_t)len < sizeof text) snprintf(text + len, sizeof text - (size_t)len, ")");
      return fail(e, CERR_BAD_FIELD, field, text);
    }
  }
  out->n = bt->n;
  int at = 0;
  for (int i = 0; i < bt->n; i++) {
    out->t[i] = bt->t[i] + t0;
    for (int j = 0; j < r->n_bodies; j++) {
      memcpy(out->p[i][j], i ? out->p[i - 1][j] : hold_p[j], sizeof out->p[i][j]);
      memcpy(out->rot[i][j], i ? out->rot[i - 1][j] : hold_rot[j], sizeof out->rot[i][j]);
    }
    for (; at < bt->n_poses && bt->pose[at].wp == i; at++) {
      const BodyPose *ps = &bt->pose[at];
      int j = body[ps->name];
      /* 3 numbers in 3-D; in 2-D, [x, y] (z = 0) and one angle about z, as in scenarios */
      if (ps->np && ps->np != r->dim) {
        snprintf(field, sizeof field, "waypoints[%d].bodies.%s.p", i, bt->names[ps->name]);
        snprintf(text, sizeof text, "a dim-%d robot takes %s", r->dim, r->dim == 2 ? "[x, y]" : "[x, y, z]");
        return fail(e, CERR_BAD_FIELD, field, text);
      }
      if (ps->nrot && ps->nrot != (r->dim == 2 ? 1 : 3)) {
        snprintf(field, sizeof field, "waypoints[%d].bodies.%s.rotation_deg", i, bt->names[ps->name]);
        snprintf(text, sizeof text, "a dim-%d robot takes %s", r->dim,
                 r->dim == 2 ? "one angle about z (a number)" : "a rotation vector [rx, ry, rz]");
        return fail(e, CERR_BAD_FIELD, field, text);
      }
      for (int k = 0; k < ps->np; k++) out->p[i][j][k] = ps->p[k];
      if (ps->nrot == 1) out->rot[i][j][2] = ps->rot_deg[0] * DEG;
      for (int k = 0; ps->nrot == 3 && k < 3; k++) out->rot[i][j][k] = ps->rot_deg[k] * DEG;
    }
  }
  if (ssim_move_check(r, out, "", text, sizeof text)) return move_fail(e, text);
  return 0;
}

int codec_parse_trajectory_command(const cJSON *m, Command *out, CommandError *e) {
  static const char *const keys[] = {"type", "id", "waypoints", "relative", NULL};
  if (codec_command_check_keys(m, "", keys, "set_trajectory", e)) return -1;
  const cJSON *r = cJSON_GetObjectItemCaseSensitive(m, "relative");
  out->u.traj.relative = 0;
  if (r) {
    if (!cJSON_IsBool(r)) return fail(e, CERR_BAD_FIELD, "relative", "expected true or false");
    out->u.traj.relative = cJSON_IsTrue(r);
  }
  const cJSON *w = cJSON_GetObjectItemCaseSensitive(m, "waypoints");
  if (!w) return fail(e, CERR_BAD_FIELD, "waypoints", "missing (expected an array of waypoints)");
  if (!cJSON_IsArray(w)) return fail(e, CERR_BAD_FIELD, "waypoints", "expected an array of waypoints");
  int n = cJSON_GetArraySize(w);
  if (n < 1 || n > TRAJ_MAX_WAYPOINTS) {
    char text[80];
    snprintf(text, sizeof text, "must hold 1..%d waypoints (got %d)", TRAJ_MAX_WAYPOINTS, n);
    return fail(e, CERR_OUT_OF_RANGE, "waypoints", text);
  }
  /* the first waypoint's members say the form */
  out->u.traj.bodies = cJSON_IsObject(w->child) && cJSON_GetObjectItemCaseSensitive(w->child, "bodies") != NULL;
  return out->u.traj.bodies ? codec_body_traj_read(w, &out->u.traj.bt, e) : parse_planar(w, &out->u.traj.tr, e);
}
