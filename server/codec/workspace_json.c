/* The spec of `mmsim workspace` (codec/workspace.h, docs/workspace.md): read and checked whole
 * before anything runs, every message naming its field. */
#include "codec/workspace.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/fields.h"
#include "codec/json_build.h"
#include "codec/schema.h"
#include "model/spatial.h"

#define MAX_AXIS 100000

/* the spec's scenario (probed by codec_spec_scenario_hook) in the robot-file form the statics and
 * the spatial runner take: a planar scenario (the paper's robot) through ssim_def_from_planar, held
 * at home for 1 s (a closed-loop hold sets its own move) */
static int read_def(WorkspaceSpec *s, char *err, size_t errlen) {
  SimDef p;
  if (!(s->def = calloc(1, sizeof *s->def))) return codec_errorf(err, errlen, "out of memory");
  if (s->sc.spatial) return codec_spec_read(&s->sc, cJSON_Duplicate(s->sc.doc, 1), s->def, NULL, err, errlen);
  if (codec_spec_read(&s->sc, cJSON_Duplicate(s->sc.doc, 1), &p, NULL, err, errlen)) return -1;
  int rc = ssim_def_from_planar(&p, s->def, err, errlen);
  codec_scenario_free(&p);
  double p0[2][3], rot[2][3] = {{0, 0, 0}, {0, 0, 0}};
  for (int j = 0; j < 2; j++) memcpy(p0[j], s->def->robot.body[j].p0, sizeof p0[j]);
  memset(&s->def->move, 0, sizeof s->def->move);
  ssim_move_segment(&s->def->move, 2, 1.0, (const double(*)[3])p0, (const double(*)[3])p0, (const double(*)[3])rot);
  return rc;
}

/* ---- the tables: the sky's and the box's fields live in WorkspaceSpec itself --------------- */

/* [from, to, count]: from and to in a range, count in [1, MAX_AXIS] */
static const FieldItem zenith_items[] = {{0, 180, 0}, {0, 180, 0}, {1, MAX_AXIS, 1}};
static const FieldItem azimuth_items[] = {{-360, 360, 0}, {-360, 360, 0}, {1, MAX_AXIS, 1}};
static const FieldItem box_items[] = {{-1e7, 1e7, 0}, {-1e7, 1e7, 0}, {1, MAX_AXIS, 1}};
_Static_assert(offsetof(WorkspaceAxis, n) == offsetof(WorkspaceAxis, from) + 2 * sizeof(double), "[from, to, count] layout");

static const char *const orientations[] = {"home", "radial", NULL};
static const Field sky_fields[] = {
  {.key = "radius", .type = FT_NUM, .off = offsetof(WorkspaceSpec, radius), .flags = FIELD_REQ | FIELD_GT, .hi = INFINITY,
   .unit = "m", .doc = "m"},
  {.key = "centre", .type = FT_VEC, .off = offsetof(WorkspaceSpec, centre), .n = 3, .doc = "m, world frame; default [0, 0, 0]"},
  {.key = "zenith_deg", .type = FT_VEC, .off = offsetof(WorkspaceSpec, zenith), .n = 3, .flags = FIELD_REQ, .items = zenith_items,
   .doc = "[from, to, count] deg, in [0, 180]: count evenly spaced values, from < to (count 1: from = to)"},
  {.key = "azimuth_deg", .type = FT_VEC, .off = offsetof(WorkspaceSpec, azimuth), .n = 3, .flags = FIELD_REQ, .items = azimuth_items,
   .doc = "[from, to, count] deg, in [-360, 360]: count evenly spaced values, from < to (count 1: from = to)"},
  {.key = "orientation", .type = FT_ENUM, .off = offsetof(WorkspaceSpec, radial), .flags = FIELD_DEF, .names = orientations,
   .doc = "the body's orientation: held at home (default), or home turned so that its z axis lies along the radius"},
};
static const FieldTable sky_table = {
  sky_fields, FIELDS_N(sky_fields), sizeof(WorkspaceSpec),
  "the body's CoM at centre + radius (sin z cos a, sin z sin a, cos z): zenith z from +z, azimuth a from +x toward +y; "
  "dim-3 robots only",
  NULL, NULL, NULL};

#define BOX_AXIS(k, i, fl) \
  {.key = k, .type = FT_VEC, .off = offsetof(WorkspaceSpec, axis) + (i) * sizeof(WorkspaceAxis), .n = 3, .flags = fl, .items = box_items}
static const Field box_fields[] = {BOX_AXIS("x", 0, FIELD_REQ), BOX_AXIS("y", 1, FIELD_REQ), BOX_AXIS("z", 2, 0)};
static const FieldTable box_table = {
  box_fields, FIELDS_N(box_fields), sizeof(WorkspaceSpec),
  "the body's CoM over a grid of x, y, z (m, world; each [from, to, count] within +-1e7), orientation at home; z is "
  "required for dim-3 robots and absent for dim-2 ones",
  NULL, NULL, NULL};

/* the mapped body by name (and the first body hung on it); one grid: a sky for a dim-3 robot, or
 * a box whose z is required in 3-D and absent in 2-D (the home height); its axes from < to (count
 * 1: from = to); not too many points, and an EA on every cable for "stiffness" */
static int spec_check(const cJSON *obj, const char *path, void *p, FieldsCtx *ctx, char *err, size_t errlen) {
  static const char *const names[5] = {"sky.zenith_deg", "sky.azimuth_deg", "box.x", "box.y", "box.z"};
  WorkspaceSpec *s = p;
  WorkspaceAxis *ax[5] = {&s->zenith, &s->azimuth, &s->axis[0], &s->axis[1], &s->axis[2]};
  const cJSON *sky = cJSON_GetObjectItemCaseSensitive(obj, "sky"), *box = cJSON_GetObjectItemCaseSensitive(obj, "box");
  (void)path, (void)ctx;
  if (read_def(s, err, errlen)) return -1;
  const Robot *r = &s->def->robot;
  int dim = r->dim, has_z = cJSON_GetObjectItemCaseSensitive(box, "z") != NULL;
  s->below = -1;
  if ((s->body = codec_body_index(r, s->body_name)) < 0) return codec_errorf(err, errlen, "body: the robot has no body named '%s'", s->body_name);
  for (int c = 0; c < r->n_cables && s->below < 0; c++)
    if (r->cable[c].anchor == s->body) s->below = r->cable[c].body;
  if (!sky == !box) return codec_errorf(err, errlen, "%s", sky ? "box: give a \"sky\" or a \"box\", not both" : "sky: missing (a \"sky\" or a \"box\" grid)");
  if (sky && dim != 3) return codec_errorf(err, errlen, "sky: for dim-3 robots (a dim-2 robot maps a \"box\")");
  if (box && dim == 2 && has_z) return codec_errorf(err, errlen, "box.z: a dim-2 robot moves in the plane z = 0 (leave z out)");
  if (box && dim == 3 && !has_z) return codec_errorf(err, errlen, "box.z: missing ([from, to, count])");
  if (box && dim == 2) {
    double home = r->body[s->body].p0[2];
    s->axis[2] = (WorkspaceAxis){home, home, 1, 1};
  }
  for (int k = sky ? 0 : 2; k < (sky ? 2 : 5); k++) {
    WorkspaceAxis *a = ax[k];
    if (a->n == 1 && a->to != a->from)
      return codec_errorf(err, errlen, "%s: one point (count 1) needs from = to (got %g, %g)", names[k], a->from, a->to);
    if (a->n > 1 && !(a->to > a->from)) return codec_errorf(err, errlen, "%s: expected from < to (got %g, %g)", names[k], a->from, a->to);
    a->count = (long)a->n;
  }
  s->grid = sky ? WS_SKY : WS_BOX;
  s->n_points = sky ? s->zenith.count * s->azimuth.count : s->axis[0].count * s->axis[1].count * s->axis[2].count;
  if (s->n_points > WS_MAX_POINTS)
    return codec_errorf(err, errlen, "%s: %ld points, at most %d", sky ? "sky" : "box", s->n_points, WS_MAX_POINTS);
  if (s->checks & WS_CHECK_STIFFNESS)
    for (int c = 0; c < r->n_cables; c++)
      if (!(r->cable[c].EA > 0))
        return codec_errorf(err, errlen, "checks: \"stiffness\" needs the axial stiffness \"EA\" of every cable in the robot file "
                                         "(robot cables[%d] has none; docs/robot.md)", c);
  return 0;
}

static const char *const check_names[] = {"static", "stiffness", "closed_loop", NULL};   /* WS_CHECK_* bits */
static const Field spec_fields[] = {
  CODEC_SPEC_FIELDS(WorkspaceSpec, sc,
                    "the scenario (its robot, gains, resolver, pretensions, disturbances, solver): a file path relative to "
                    "the spec's folder, or an inline scenario object (docs/scenario.md); a planar scenario of the paper's "
                    "robot is read into its robot-file form"),
  {.key = "body", .type = FT_STR, .off = offsetof(WorkspaceSpec, body_name), .n = 32, .flags = FIELD_REQ,
   .doc = "the name of the body whose pose is mapped (e.g. LCM); every other body keeps its home offset from it"},
  {.key = "sky", .type = FT_OBJ, .sub = &sky_table},
  {.key = "box", .type = FT_OBJ, .sub = &box_table},
  {.key = "checks", .type = FT_FLAGS, .off = offsetof(WorkspaceSpec, checks), .flags = FIELD_REQ, .lo = 1, .names = check_names,
   .doc = "what to compute at each pose (docs/workspace.md)"},
  {.key = "hold_s", .type = FT_NUM, .off = offsetof(WorkspaceSpec, hold_s), .flags = FIELD_GT | FIELD_DEF, .hi = 1e5,
   .def = 30, .unit = "s", .doc = "s, the closed-loop hold"},
  {.key = "run_timeout_s", .type = FT_NUM, .off = offsetof(WorkspaceSpec, run_timeout_s), .flags = FIELD_GT, .hi = 1e9,
   .unit = "s",
   .doc = "wall seconds one closed-loop hold may take; a slower point is a row with status timeout (wall-clock: which "
          "points time out depends on the machine)"},
};
const FieldTable codec_workspace_table = {
  spec_fields, FIELDS_N(spec_fields), sizeof(WorkspaceSpec),
  "A scenario, the body whose pose is mapped, a grid of poses (a sky or a box) and the checks to run at each. `mmsim "
  "workspace` checks more than this schema can: that the body exists, that a sky is for a dim-3 robot and a dim-2 "
  "robot's box has no z, that \"stiffness\" has an EA for every cable, that the scenario loads.",
  "{\"oneOf\": [{\"required\": [\"sky\"]}, {\"required\": [\"box\"]}]}", spec_check, NULL};

int codec_workspace_parse(const char *text, size_t len, const char *spec_path, WorkspaceSpec *out, char *err,
                          size_t errlen) {
  cJSON *full = NULL;
  WorkspaceSpec s;
  int rc = codec_spec_parse(text, len, spec_path, &codec_workspace_table, &s, &s.sc, err, errlen);
  /* the spec as run: the scenario written whole, the rest as given */
  if (rc == 0 && (!(full = codec_spatial_scenario_to_json(s.def)) || !(s.text = codec_spec_text(s.sc.spec, full))))
    rc = codec_errorf(err, errlen, "out of memory");
  cJSON_Delete(full);
  if (rc) codec_workspace_free(&s);
  else *out = s;
  return rc;
}

void codec_workspace_free(WorkspaceSpec *s) {
  if (!s) return;
  codec_spec_free(&s->sc);
  if (s->def) codec_spatial_scenario_free(s->def);
  free(s->def);
  free(s->text);
  s->def = NULL;
  s->text = NULL;
}
