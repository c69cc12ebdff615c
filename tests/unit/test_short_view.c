/* Tests of the short form's planar view on the generic model (issue 20): a room of a short-form
 * scenario runs the SpatialSim of ssim_def_from_planar, and
 * - its state frames (codec_encode_short_state_head) carry every key of the planar frames of
 *   before (protocol/README.md, "state"), in the same shape, the cables' lengths and angles those
 *   of the paper's closed-form kinematics at the frame's pose, and the generic groups too;
 * - ssim_def_to_planar gives back the short form's trajectory, gains, tau_min and resolver;
 * - room_apply_short translates the planar set_gains and set_trajectory into the generic ones. */
#include "testutil.h"

#include <cjson/cJSON.h>
#include <string.h>

#include "codec/codec.h"
#include "codec/frame.h"
#include "oracle/planar.h"
#include "room/apply.h"

#define RAD2DEG (180.0 / 3.14159265358979323846)

static cJSON *nums(const double *v, int n, double scale) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; i < n; i++) cJSON_AddItemToArray(a, cJSON_CreateNumber(v[i] * scale));
  return a;
}

static cJSON *pose(const double X[3], const double *Xd, const char *ang) {
  char key[16];
  cJSON *o = cJSON_CreateObject();
  cJSON_AddNumberToObject(o, "x", X[0]);
  cJSON_AddNumberToObject(o, "y", X[1]);
  snprintf(key, sizeof key, "%s_deg", ang);
  cJSON_AddNumberToObject(o, key, X[2] * RAD2DEG);
  if (Xd) {
    cJSON_AddNumberToObject(o, "xd", Xd[0]);
    cJSON_AddNumberToObject(o, "yd", Xd[1]);
    snprintf(key, sizeof key, "%sd_deg", ang);
    cJSON_AddNumberToObject(o, key, Xd[2] * RAD2DEG);
  }
  return o;
}

/* the planar frame of before, every group, from the generic state g of the short form's robot
 * (params p): the poses of bodies 0 and 1 in the plane, the cables' lengths and angles from the
 * paper's closed-form kinematics at that pose (eqs 1-14, tests/oracle/kinematics.c), the rest as the
 * frame has it */
static cJSON *planar_frame(const SpatialSim *g, const ModelParams *p) {
  const SpatialFrame *f = ssim_frame(g);
  cJSON *o = cJSON_CreateObject(), *grp;
  double q[6], qd[6], q_des[6], err[6], len[MODEL_NT], ang[MODEL_NT], F[2][3];
  for (int j = 0; j < 2; j++) {
    double *X = q + 3 * j, *V = qd + 3 * j, *D = q_des + 3 * j, *E = err + 3 * j;
    X[0] = f->p[j][0], X[1] = f->p[j][1], X[2] = 2.0 * atan2(f->q[j][3], f->q[j][0]);
    V[0] = f->v[j][0], V[1] = f->v[j][1], V[2] = f->w[j][2];
    D[0] = f->p_des[j][0], D[1] = f->p_des[j][1], D[2] = 2.0 * atan2(f->q_des[j][3], f->q_des[j][0]);
    E[0] = f->err_pos[j][0], E[1] = f->err_pos[j][1], E[2] = f->err_rot[j][2];
    F[j][0] = f->F_ext[j][0], F[j][1] = f->F_ext[j][1], F[j][2] = f->F_ext[j][5];
  }
  Model m;
  static ModelData d;
  double alpha[MODEL_NC], beta[MODEL_NC];
  model_init(&m, p);
  memset(&d, 0, sizeof d);
  memcpy(d.q, q, sizeof d.q);
  model_kinematics(&m, &d);
  model_limb_angles(&d, alpha, beta);
  for (int i = 0; i < MODEL_NC; i++) {
    len[i] = d.L[i];
    len[MODEL_NC + i] = d.l[i];
    ang[i] = alpha[i];
    ang[MODEL_NC + i] = beta[i];
  }
  cJSON_AddNumberToObject(o, "t", f->t);
  cJSON_AddItemToObject(o, "macro", pose(q, qd, "phi"));
  cJSON_AddItemToObject(o, "micro", pose(q + 3, qd + 3, "psi"));
  cJSON_AddItemToObject(o, "desired", grp = cJSON_CreateObject());
  cJSON_AddItemToObject(grp, "macro", pose(q_des, NULL, "phi"));
  cJSON_AddItemToObject(grp, "micro", pose(q_des + 3, NULL, "psi"));
  cJSON_AddItemToObject(o, "error", grp = cJSON_CreateObject());
  cJSON_AddItemToObject(grp, "macro", pose(err, NULL, "phi"));
  cJSON_AddItemToObject(grp, "micro", pose(err + 3, NULL, "psi"));
  cJSON_AddItemToObject(o, "cables", grp = cJSON_CreateObject());
  cJSON_AddItemToObject(grp, "length", nums(len, MODEL_NT, 1));
  cJSON_AddItemToObject(grp, "angle_deg", nums(ang, MODEL_NT, RAD2DEG));
  cJSON_AddItemToObject(grp, "tension", nums(f->tau, MODEL_NT, 1));
  cJSON_AddItemToObject(grp, "tension_cmd", nums(f->tau_cmd, MODEL_NT, 1));
  cJSON *sat = cJSON_AddArrayToObject(grp, "saturated"), *push = cJSON_AddArrayToObject(grp, "push");
  for (int i = 0; i < MODEL_NT; i++) {
    cJSON_AddItemToArray(sat, cJSON_CreateBool(f->saturated[i]));
    cJSON_AddItemToArray(push, cJSON_CreateBool(f->push[i]));
  }
  cJSON_AddBoolToObject(grp, "infeasible", f->infeasible);
  cJSON_AddItemToObject(o, "disturbance", grp = cJSON_CreateObject());
  cJSON_AddItemToObject(grp, "F_D", nums(F[0], 3, 1));
  cJSON_AddItemToObject(grp, "F_d", nums(F[1], 3, 1));
  return o;
}

/* every member of want (recursively) is in got with the same type; numbers within tol relative
 * to max(|a|, floor); returns how many numbers were compared */
static int same_shape(const cJSON *want, const cJSON *got, const char *path, double tol, double floor) {
  if (!got) fail_msg("%s: missing in the short form's frame", path);
  if (cJSON_IsNumber(want)) {
    assert_true(cJSON_IsNumber(got));
    double a = want->valuedouble, b = got->valuedouble;
    if (fabs(a - b) > tol * fmax(fabs(a), floor)) fail_msg("%s: %.9g (planar) against %.9g (generic)", path, a, b);
    return 1;
  }
  assert_int_equal(want->type & 0xff, got->type & 0xff);
  if (cJSON_IsArray(want)) assert_int_equal(cJSON_GetArraySize(want), cJSON_GetArraySize(got));
  int n = 0, i = 0;
  for (const cJSON *c = want->child; c; c = c->next, i++) {
    char sub[256];
    if (cJSON_IsArray(want)) {
      snprintf(sub, sizeof sub, "%s[%d]", path, i);
      n += same_shape(c, cJSON_GetArrayItem(got, i), sub, tol, floor);
    } else {
      snprintf(sub, sizeof sub, "%s.%s", path, c->string);
      if (!strcmp(c->string, "wall_s")) continue;   /* CPU time */
      n += same_shape(c, cJSON_GetObjectItemCaseSensitive(got, c->string), sub, tol, floor);
    }
  }
  return n;
}

static void short_frames_have_the_planar_keys(void **state) {
  (void)state;
  static SimDef def;
  static SpatialDef sd;
  static char b[FRAME_SPATIAL_MAX];
  char err[1024];
  def = sim_default_def();
  assert_int_equal(ssim_def_from_planar(&def, &sd, err, sizeof err), 0);
  SpatialSim *g = ssim_create(&sd, err, sizeof err);
  assert_non_null(g);
  assert_int_equal(ssim_advance(g, 2.0), 0);
  FrameMeta m = {.seq = 3, .wall_time = 1.5, .time_scale = 1, .rtf = 1};
  int len = codec_encode_short_state_head(b, sizeof b, &sd.robot, ssim_frame(g), &m, FRAME_F_ALL);
  assert_true(len > 0);
  assert_int_equal(codec_encode_state_tail(b + len, sizeof b - (size_t)len, 0, NULL), (int)strlen(",\"skipped\":0}"));
  cJSON *pa = planar_frame(g, &def.params), *gb = cJSON_Parse(b);
  assert_non_null(gb);
  /* the header and the solver's statistics, by key (the counts are the integrations' own) */
  static const char *const head[] = {"type", "seq", "t", "wall_time", "paused", "failed", "time_scale", "rtf", "skipped"};
  static const char *const solver[] = {"steps", "residual_evals", "jacobian_evals", "error_test_fails", "nonlin_conv_fails",
                                       "reinits", "last_step", "wall_s", "push_time", "saturated_time", "infeasible_time"};
  for (size_t i = 0; i < sizeof head / sizeof head[0]; i++) assert_non_null(cJSON_GetObjectItem(gb, head[i]));
  for (size_t i = 0; i < sizeof solver / sizeof solver[0]; i++)
    assert_non_null(cJSON_GetObjectItem(cJSON_GetObjectItem(gb, "solver"), solver[i]));
  /* the same state: equal but for the cables' geometry, the generic model's against the closed
   * form's (1e-8 of the larger of the value and 1 mm or 1 mdeg: the frame's 9 digits) */
  int n = same_shape(pa, gb, "state", 1e-8, 1e-3);
  print_message("%d numbers of the planar frame at t = 2 s equal in the short form's\n", n);
  assert_int_equal(n, 1 + 4 * 6 + 4 * 8 + 2 * 3);   /* t, poses, the cables' four arrays, disturbances */
  /* and the generic groups */
  cJSON *bodies = cJSON_GetObjectItem(gb, "bodies"), *cables = cJSON_GetObjectItem(gb, "cables");
  assert_int_equal(cJSON_GetArraySize(bodies), 2);
  assert_string_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(bodies, 1), "name")->valuestring, "micro");
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cables, "A")), 8);
  assert_null(cJSON_GetObjectItem(cables, "name"));   /* cables go by position in a planar room */
  assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(gb, "disturbance"), "F_ext")), 2);
  cJSON_Delete(pa);
  cJSON_Delete(gb);
  ssim_destroy(g);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
}

static void to_planar_inverts_from_planar(void **state) {
  (void)state;
  static SimDef def, back;
  static SpatialDef sd;
  char err[256];
  def = sim_default_def();
  def.traj.n = 3;
  def.traj.w[2].t = def.traj.w[1].t + 4;
  def.traj.w[2].X[0] = -0.5;
  def.traj.w[2].x[2] = 0.02;
  def.gains[1].kp[2] = 123;
  def.tau_min[1] = 2;
  def.resolver = SIM_RESOLVER_FEASIBLE;
  assert_int_equal(ssim_def_from_planar(&def, &sd, err, sizeof err), 0);
  back = def;
  memset(&back.traj, 0, sizeof back.traj);
  memset(back.gains, 0, sizeof back.gains);
  back.tau_min[0] = back.tau_min[1] = 0;
  back.resolver = SIM_RESOLVER_PINV;
  ssim_def_to_planar(&sd, &back);
  assert_memory_equal(&back.traj, &def.traj, sizeof def.traj);
  assert_memory_equal(back.gains, def.gains, sizeof def.gains);
  assert_memory_equal(back.tau_min, def.tau_min, sizeof def.tau_min);
  assert_int_equal(back.resolver, SIM_RESOLVER_FEASIBLE);
  assert_int_equal(back.n_dist, def.n_dist);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
}

/* the command of text, parsed as a client's */
static const Command *parse(const char *text) {
  static Command c;
  CommandError e;
  CommandLimits lim = codec_command_limits(1e5);
  if (codec_parse_command(text, strlen(text), &lim, &c, &e)) fail_msg("%s: %s", text, e.message);
  return &c;
}

static void planar_commands_are_translated(void **state) {
  (void)state;
  static SimDef def;
  static SpatialDef sd;
  char err[256];
  CommandApplied out;
  CommandError e;
  CommandLimits lim = codec_command_limits(1e5);
  def = sim_default_def();
  assert_int_equal(ssim_def_from_planar(&def, &sd, err, sizeof err), 0);
  SpatialSim *s = ssim_create(&sd, err, sizeof err);
  assert_non_null(s);
  assert_int_equal(ssim_advance(s, 0.5), 0);
  const Command *c = parse("{\"type\":\"set_gains\",\"stage\":\"micro\",\"kp\":[1,2,3],\"kd\":[4,5,6]}");
  assert_int_equal(room_apply_short(s, NULL, c, 30, &lim, &out, &e), 0);
  const SpatialGains *g = &ssim_def(s)->gains[1];
  assert_true(g->kp[0] == 1 && g->kp[1] == 2 && g->kp[5] == 3 && g->kd[0] == 4 && g->kd[1] == 5 && g->kd[5] == 6);
  assert_true(g->kp[2] == 0 && g->kp[3] == 0 && g->kp[4] == 0);
  /* the same command in a body-named room is refused: 3 gains are the short form's */
  assert_int_equal(room_apply_spatial(s, NULL, c, 30, &lim, &out, &e), -1);
  assert_string_equal(e.field, "kp");
  c = parse("{\"type\":\"set_trajectory\",\"relative\":true,\"waypoints\":[{\"t\":0,\"macro\":{\"x\":0,\"y\":0,"
            "\"phi_deg\":0}},{\"t\":2,\"macro\":{\"x\":0.1,\"y\":-0.05,\"phi_deg\":1},\"micro\":{\"x\":0.2,\"y\":0,"
            "\"psi_deg\":-2}}]}");
  assert_int_equal(room_apply_short(s, NULL, c, 30, &lim, &out, &e), 0);
  const SpatialMove *mv = &ssim_def(s)->move;
  assert_int_equal(mv->n, 2);
  assert_true(mv->t[0] == 0.5 && mv->t[1] == 2.5);
  assert_true(mv->p[1][0][0] == 0.1 && mv->p[1][0][1] == -0.05 && mv->p[1][1][0] == 0.2);
  assert_true(mv->rot[1][0][2] == c->u.traj.tr.w[1].X[2] && mv->rot[1][1][2] == c->u.traj.tr.w[1].x[2]);
  /* an angle the generic move cannot hold (|rot| >= 180 deg) is refused naming the waypoints */
  c = parse("{\"type\":\"set_trajectory\",\"waypoints\":[{\"t\":1,\"macro\":{\"x\":0,\"y\":0,\"phi_deg\":200}}]}");
  assert_int_equal(room_apply_short(s, NULL, c, 30, &lim, &out, &e), -1);
  assert_int_equal(e.code, CERR_OUT_OF_RANGE);
  assert_string_equal(e.field, "waypoints");
  assert_int_equal(ssim_def(s)->move.n, 2);   /* unchanged */
  /* a planar room has no law but the paper's pd */
  c = parse("{\"type\":\"set_controller\",\"controller\":{\"law\":\"pd_ff\"}}");
  assert_int_equal(room_apply_short(s, NULL, c, 30, &lim, &out, &e), -1);
  assert_int_equal(e.code, CERR_UNSUPPORTED);
  ssim_destroy(s);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
}

int main(void) {
  const struct CMUnitTest tests[] = {
    cmocka_unit_test(short_frames_have_the_planar_keys),
    cmocka_unit_test(to_planar_inverts_from_planar),
    cmocka_unit_test(planar_commands_are_translated),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
