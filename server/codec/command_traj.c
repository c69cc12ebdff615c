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
#include "codec/json_build.h"

#define DEG (3.14159265358979323846 / 180.0)
#define POSE_MAX_M 1000.0               /* |x|, |y| of a planar waypoint (R_A is 900 m) */
#define BODY_MAX_M 1e5                  /* |p| components of a body-named waypoint */
#define ANGLE_MAX_DEG 360.0             /* |phi|, |psi| of a planar waypoint */
#define TIME_MAX_S 1e6                  /* |t| of a waypoint */

/* ---- the body-named form: {t, bodies: {NAME: {p, rotation_deg}}} ---------------------------- */

/* rotation_deg: one angle about z (2-D) or a rotation vector (3-D) */
static int pick_rotation(const cJSON *it) { return !cJSON_IsNumber(it); }
static const Field rotation_alts[] = {
  {.type = FT_NUM, .off = offsetof(BodyPose, rot_deg), .lo = -180, .hi = 180, .unit = "deg"},
  {.type = FT_VEC, .off = offsetof(BodyPose, rot_deg), .n = 3, .lo = -180, .hi = 180, .unit = "deg"},
};
static int pose_rules(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path, (void)ctx, (void)err, (void)errlen;
  BodyPose *ps = s;   /* the alternative's index: how many numbers */
  ps->nrot = cJSON_GetObjectItemCaseSensitive(obj, "rotation_deg") ? (ps->nrot ? 3 : 1) : 0;
  return 0;
}
static const Field pose_fields[] = {
  {.key = "p", .type = FT_VEC, .off = offsetof(BodyPose, p), .n = 2, .n2 = 3, .count_off = offsetof(BodyPose, np),
   .lo = -BODY_MAX_M, .hi = BODY_MAX_M, .unit = "m", .doc = "m, world frame: [x, y, z] in 3-D, [x, y] in 2-D"},
  {.key = "rotation_deg", .type = FT_ONEOF, .alts = rotation_alts, .n_alts = 2, .pick = pick_rotation,
   .count_off = offsetof(BodyPose, nrot),
   .doc = "deg: the world-frame rotation vector from the home orientation [rx, ry, rz] in 3-D, one angle about z in 2-D"},
};
static const FieldTable pose_table = {pose_fields, 2, sizeof(BodyPose), NULL, NULL, pose_rules, NULL};
/* the schema of a waypoint's bodies: {NAME: pose} of at most a robot's bodies, read by bodies_read */
static const Field poses_fields[] = {{.key = FIELDS_ITEM, .type = FT_BODIES, .n = ROBOT_MAX_BODIES, .sub = &pose_table}};
static const FieldTable poses_table = {poses_fields, 1, sizeof(BodyPose), NULL, NULL, NULL, NULL};

/* a waypoint's t and its bodies' object (the poses are read one by one into the flat list) */
static int bodies_object(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)slot;
  return cJSON_IsObject(it) ? 0 : fields_fail(ctx, FERR_BAD, path, err, errlen, "expected an object keyed by body names");
}
static const FieldHook bodies_object_hook = {bodies_object, NULL, NULL};
static const Field body_wp_fields[] = {
  {.key = "t", .type = FT_NUM, .flags = FIELD_REQ, .lo = -TIME_MAX_S, .hi = TIME_MAX_S, .unit = "s", .doc = "s"},
  /* required: the hook refuses an absent one */
  {.key = "bodies", .type = FT_HOOK, .flags = FIELD_REQ, .hook = &bodies_object_hook, .sub = &poses_table,
   .doc = "poses by body name (the robot's bodies)"},
};
const FieldTable codec_body_waypoint_table = {
  body_wp_fields, 2, sizeof(double),
  "body-named waypoint (any robot): a body not named holds its pose of the waypoint before", NULL, NULL, NULL};

/* waypoint i's t is not greater than the one before it (either form) */
static int t_not_after(int i, double before, double t, FieldsCtx *ctx, char *err, size_t errlen) {
  char p[64];
  snprintf(p, sizeof p, "waypoints[%d].t", i);
  return fields_fail(ctx, FERR_RANGE, p, err, errlen, "must be greater than the previous waypoint's t = %g (got %s)", before,
                     sim_num(t).s);
}

/* a pose that failed to read: when its rotation_deg was neither a number nor an array (one of 3
 * was picked for any array), the message gives both forms, since the codec does not know the
 * robot's dim (codec_body_traj_resolve checks the form against it); -1 */
static int pose_fail(const char *field, FieldsCtx *ctx, char *err, size_t errlen) {
  char rot[160], got[96] = "";
  snprintf(rot, sizeof rot, "%s.rotation_deg", field);
  if (ctx->code != FERR_BAD || strcmp(ctx->field, rot) != 0) return -1;
  const char *g = strstr(err, " (got ");
  if (g) snprintf(got, sizeof got, "%s", g);
  return fields_fail(ctx, FERR_BAD, rot, err, errlen, "expected one number (the angle about z, dim 2) or an array of 3 "
                     "numbers (the rotation vector, dim 3)%s", got);
}

/* the waypoints (path "waypoints") into the BodyTraj at slot */
static int bodies_read(const cJSON *w, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  BodyTraj *bt = slot;
  char wp[64], field[128];
  int i = 0;
  memset(bt, 0, sizeof *bt);
  if (!cJSON_IsArray(w)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected an array of waypoints");
  bt->n = cJSON_GetArraySize(w);
  if (bt->n < 1 || bt->n > TRAJ_MAX_WAYPOINTS)
    return fields_fail(ctx, FERR_RANGE, path, err, errlen, "must hold 1..%d waypoints (got %d)", TRAJ_MAX_WAYPOINTS, bt->n);
  for (const cJSON *c = w->child; c; c = c->next, i++) {
    snprintf(wp, sizeof wp, "%s[%d]", path, i);
    if (fields_read(c, wp, &codec_body_waypoint_table, &bt->t[i], ctx, err, errlen)) return -1;
    if (i > 0 && !(bt->t[i] > bt->t[i - 1])) return t_not_after(i, bt->t[i - 1], bt->t[i], ctx, err, errlen);
    const cJSON *bodies = cJSON_GetObjectItemCaseSensitive(c, "bodies");
    for (const cJSON *b = bodies->child; b; b = b->next) {
      snprintf(field, sizeof field, "%s.bodies.%.40s", wp, b->string);
      if (strlen(b->string) >= sizeof bt->names[0] || !b->string[0]) return fields_fail(ctx, FERR_BAD, field, err, errlen, "not a body name");
      for (const cJSON *d = bodies->child; d != b; d = d->next)
        if (strcmp(d->string, b->string) == 0) return fields_fail(ctx, FERR_BAD, field, err, errlen, "duplicate key");
      if (bt->n_poses >= CMD_TRAJ_MAX_POSES)
        return fields_fail(ctx, FERR_RANGE, path, err, errlen, "at most %d body poses in all the waypoints", CMD_TRAJ_MAX_POSES);
      int k = 0;
      while (k < bt->n_names && strcmp(bt->names[k], b->string)) k++;
      if (k == ROBOT_MAX_BODIES) return fields_fail(ctx, FERR_BAD, field, err, errlen, "names more than %d bodies", ROBOT_MAX_BODIES);
      BodyPose *ps = &bt->pose[bt->n_poses];
      if (fields_read(b, field, &pose_table, ps, ctx, err, errlen)) return pose_fail(field, ctx, err, errlen);
      if (k == bt->n_names) snprintf(bt->names[bt->n_names++], sizeof bt->names[0], "%s", b->string);
      ps->wp = i;
      ps->name = k;
      bt->n_poses++;
    }
  }
  return 0;
}

int codec_body_traj_read(const cJSON *waypoints, BodyTraj *out, CommandError *e) {
  FieldsCtx ctx = {.items = 1};
  char err[400];
  return bodies_read(waypoints, "waypoints", out, &ctx, err, sizeof err) ? codec_command_fields_error(&ctx, err, e) : 0;
}

/* the field of ssim_move_check's "field: text" */
static int move_fail(CommandError *e, const char *msg) {
  char field[128];
  const char *colon = strchr(msg, ':');
  size_t n = colon ? (size_t)(colon - msg) : 0;
  if (n >= sizeof field) n = 0;
  memcpy(field, msg, n);
  field[n] = '\0';
  return codec_command_error(e, CERR_OUT_OF_RANGE, field, colon ? colon + 2 : msg);
}

int codec_body_traj_resolve(const BodyTraj *bt, const Robot *r, const double (*hold_p)[3], const double (*hold_rot)[3],
                            double t0, SpatialMove *out, CommandError *e) {
  int body[ROBOT_MAX_BODIES];
  char field[160], text[200];
  for (int k = 0; k < bt->n_names; k++) {
    if ((body[k] = codec_body_index(r, bt->names[k])) < 0) {
      int at = 0;
      while (at < bt->n_poses && bt->pose[at].name != k) at++;
      snprintf(field, sizeof field, "waypoints[%d].bodies.%s", bt->pose[at].wp, bt->names[k]);
      int len = snprintf(text, sizeof text, "the robot has no body of that name (bodies:");
      for (int j = 0; j < r->n_bodies && len > 0 && (size_t)len < sizeof text; j++)
        len += snprintf(text + len, sizeof text - (size_t)len, " %s", r->body[j].name);
      if (len > 0 && (size_t)len < sizeof text) snprintf(text + len, sizeof text - (size_t)len, ")");
      return codec_command_error(e, CERR_BAD_FIELD, field, text);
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
        return codec_command_error(e, CERR_BAD_FIELD, field, text);
      }
      if (ps->nrot && ps->nrot != (r->dim == 2 ? 1 : 3)) {
        snprintf(field, sizeof field, "waypoints[%d].bodies.%s.rotation_deg", i, bt->names[ps->name]);
        snprintf(text, sizeof text, "a dim-%d robot takes %s", r->dim,
                 r->dim == 2 ? "one angle about z (a number)" : "a rotation vector [rx, ry, rz]");
        return codec_command_error(e, CERR_BAD_FIELD, field, text);
      }
      for (int k = 0; k < ps->np; k++) out->p[i][j][k] = ps->p[k];
      if (ps->nrot == 1) out->rot[i][j][2] = ps->rot_deg[0] * DEG;
      for (int k = 0; ps->nrot == 3 && k < 3; k++) out->rot[i][j][k] = ps->rot_deg[k] * DEG;
    }
  }
  if (ssim_move_check(r, out, "", text, sizeof text)) return move_fail(e, text);
  return 0;
}

/* ---- set_trajectory in field tables -------------------------------------------------------- */

/* the planar form: {t, macro: {x, y, phi_deg}, micro: {x, y, psi_deg}} (micro: macro's when absent) */
#define POSE(angle) \
  {.key = "x", .type = FT_NUM, .off = 0, .flags = FIELD_REQ, .lo = -POSE_MAX_M, .hi = POSE_MAX_M, .unit = "m"}, \
  {.key = "y", .type = FT_NUM, .off = sizeof(double), .flags = FIELD_REQ, .lo = -POSE_MAX_M, .hi = POSE_MAX_M, .unit = "m"}, \
  {.key = angle, .type = FT_NUM, .off = 2 * sizeof(double), .flags = FIELD_REQ, .lo = -ANGLE_MAX_DEG, .hi = ANGLE_MAX_DEG, \
   .unit = "deg", .scale = DEG}
static const Field macro_fields[] = {POSE("phi_deg")}, micro_fields[] = {POSE("psi_deg")};
static const FieldTable macro_table = {macro_fields, 3, 3 * sizeof(double), NULL, NULL, NULL, NULL};
static const FieldTable micro_table = {micro_fields, 3, 3 * sizeof(double), NULL, NULL, NULL, NULL};
static int waypoint_check(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)path, (void)ctx, (void)err, (void)errlen;
  Waypoint *w = s;
  if (!cJSON_GetObjectItemCaseSensitive(obj, "micro")) memcpy(w->x, w->X, sizeof w->x);
  return 0;
}
static const Field waypoint_fields[] = {
  {.key = "t", .type = FT_NUM, .off = offsetof(Waypoint, t), .flags = FIELD_REQ, .lo = -TIME_MAX_S, .hi = TIME_MAX_S,
   .unit = "s", .doc = "s, increasing"},
  {.key = "macro", .type = FT_OBJ, .off = offsetof(Waypoint, X), .flags = FIELD_REQ, .sub = &macro_table},
  {.key = "micro", .type = FT_OBJ, .off = offsetof(Waypoint, x), .sub = &micro_table, .doc = "absent: the macro pose"},
};
static const FieldTable waypoint_table = {waypoint_fields, 3, sizeof(Waypoint), "planar waypoint (the paper's stages)", NULL,
                                          waypoint_check, NULL};

/* the body-named form: a pose's p and rotation_deg written by the fields that read them; NULL if out of memory */
static int member(cJSON *o, const char *key, cJSON *v) {   /* v added to o (an array's item without key), or deleted */
  if (v && (key ? cJSON_AddItemToObject(o, key, v) : cJSON_AddItemToArray(o, v))) return 1;
  cJSON_Delete(v);
  return 0;
}
static cJSON *bodies_write(const void *slot, const FieldsCtx *ctx) {
  const BodyTraj *bt = slot;
  cJSON *a = cJSON_CreateArray(), *b = NULL;
  int ok = a != NULL;
  for (int i = 0, at = 0; ok && i < bt->n; i++) {
    cJSON *w = cJSON_CreateObject();
    ok = member(a, NULL, w) && cJSON_AddNumberToObject(w, "t", bt->t[i]) && (b = cJSON_AddObjectToObject(w, "bodies"));
    for (; ok && at < bt->n_poses && bt->pose[at].wp == i; at++) {
      const BodyPose *ps = &bt->pose[at];
      cJSON *o = cJSON_AddObjectToObject(b, bt->names[ps->name]);
      ok = o && (!ps->np || member(o, "p", fields_write_value(&pose_fields[0], ps, ctx))) &&
           (!ps->nrot || member(o, "rotation_deg", fields_write_value(&rotation_alts[ps->nrot == 3], ps, ctx)));
    }
  }
  if (ok) return a;
  cJSON_Delete(a);
  return NULL;
}
static const FieldHook bodies_hook = {bodies_read, bodies_write, NULL};   /* described by its field's sub */

/* the first waypoint's members say the form */
static int pick_form(const cJSON *w) {
  return cJSON_IsArray(w) && cJSON_IsObject(w->child) && cJSON_GetObjectItemCaseSensitive(w->child, "bodies") != NULL;
}
static const Field form_alts[] = {
  {.type = FT_LIST, .off = offsetof(Command, u.traj.tr.w), .n = TRAJ_MAX_WAYPOINTS, .lo = 1, .sub = &waypoint_table,
   .count_off = offsetof(Command, u.traj.tr.n)},
  {.type = FT_HOOK, .off = offsetof(Command, u.traj.bt), .n = TRAJ_MAX_WAYPOINTS, .lo = 1, .hook = &bodies_hook,
   .sub = &codec_body_waypoint_table},
};

/* the planar waypoints' t increase, and the trajectory is one the simulator takes */
static int traj_rules(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen) {
  (void)obj, (void)path;
  const Trajectory *tr = &((Command *)s)->u.traj.tr;
  char msg[200];
  if (((Command *)s)->u.traj.bodies) return 0;
  for (int i = 1; i < tr->n; i++)
    if (!(tr->w[i].t > tr->w[i - 1].t)) return t_not_after(i, tr->w[i - 1].t, tr->w[i].t, ctx, err, errlen);
  if (traj_check(tr, msg, sizeof msg)) return fields_fail(ctx, FERR_RANGE, "waypoints", err, errlen, "%s", msg);
  return 0;
}
static const Field traj_fields[] = {
  CMD_HEAD,
  {.key = "relative", .type = FT_BOOL, .off = offsetof(Command, u.traj.relative),
   .doc = "true: every t is measured from the time the command takes effect"},
  {.key = "waypoints", .type = FT_ONEOF, .flags = FIELD_REQ, .alts = form_alts, .n_alts = 2, .pick = pick_form,
   .count_off = offsetof(Command, u.traj.bodies),
   .doc = "all planar waypoints (macro, micro; planar rooms) or all body-named ones (every room); at most 128 body poses in all"},
};
const FieldTable codec_traj_table = {traj_fields, FIELDS_N(traj_fields), sizeof(Command), NULL, NULL, traj_rules, NULL};
