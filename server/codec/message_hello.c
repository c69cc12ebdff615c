/* hello, the first message on every connection, declared for its JSON Schema (message_fields.h):
 * a oneOf of a room of a short-form scenario (its planar params, the stages' waypoints and 3
 * gains) and a room of a body-named one (its trajectory by body and 6 gains per body), both with
 * the room's robot as its robot file describes it. frame_json.c's codec_encode_hello writes it. */
#include "codec/message_fields.h"

/* ---- the robot (docs/robot.md) ------------------------------------------------------------ */

#define DIM_VEC(k, fl, d) {.key = k, .type = FT_VEC, .flags = fl, .n = FIELD_DIM, .doc = d}   /* 2 or 3 numbers */
static const Field tensor_rows_f[] = {{.type = FT_NUM}, {.type = FT_LIST, .lo = 3, .n = 3, .sub = &codec_msg_vec3_item}};
static const Field body_f[] = {
  M_STR("name", MR, 32, NULL), M_GT0("mass", MR, "kg"),
  M_ONEOF("inertia", MR, tensor_rows_f, "kg m^2 about z (dim 2), or the 3x3 tensor about the CoM in the body frame as 3 rows"),
  DIM_VEC("position", MR, "home position of the CoM (m, world)"),
  M_VEC("orientation", 0, 4, "dim 3: home orientation, unit quaternion [w, x, y, z] body -> world"),
  M_OBJ("drag", 0, codec_robot_drag_table, "present when the robot file gives it: aerodynamic drag in a wind disturbance, "
                                           "1/2 air_density cd area |u| u at the CoM")};
static const FieldTable body = M_TABLE(body_f, NULL);
static const char *const models[] = {"catenary", "lumped", NULL};
static const Field cd_f[] = {{.key = FIELDS_ITEM, .type = FT_NUM, .hi = INFINITY}};
static const FieldTable cd_item = M_TABLE(cd_f, NULL);
static const Field cable_f[] = {
  M_STR("name", MR, 16, "the cable's name (robot file's, or the default: its body's initial and a count per body)"),
  M_STR("anchor", MR, 32, "\"ground\" or the name of an earlier body: where the winch is"),
  DIM_VEC("anchor_point", MR, "winch point A in the anchor's frame (the world for the ground), m"),
  M_STR("body", MR, 32, "the body the cable is attached to"), DIM_VEC("point", MR, "attachment point B in that body's frame, m"),
  M_POS("density", MR, "kg/m"), M_VEC("tension_limits", MR, 2, "[min, max] N"),
  M_ENUM("model", 0, models, "present for Irvine's elastic catenary cables and MoorDyn's lumped-mass lines only "
                             "(docs/robot.md); absent: a rigid rod"),
  {.key = "segments", .type = FT_INT, .lo = 2, .hi = 200, .doc = "a lumped cable's N"},
  M_POS("damping_ratio", 0, "a lumped cable's zeta"),
  M_GT0("EA", 0, "axial stiffness, N: of a catenary or lumped cable"),
  M_GT0("diameter", 0, "m, for a wind's drag (present when > 0)"),
  M_LIST("drag_coefficients", 0, 2, 2, cd_item, "[C_dn, C_dt], with a diameter"),
  M_OBJ("winch", 0, codec_robot_winch_table, "present when the robot file gives it: the winch that delivers this cable's "
                                             "tension (issue 23, docs/robot.md)")};
static const FieldTable cable = M_TABLE(cable_f, NULL);
static const Field load_f[] = {M_STR("body", MR, 32, NULL), DIM_VEC("point", MR, "m, body frame"),
                               DIM_VEC("force", MR, "N, world frame, constant")};
static const FieldTable load = M_TABLE(load_f, NULL);
static const Field robot_f[] = {
  M_TEXT("name", MR, NULL), {.key = "dim", .type = FT_INT, .flags = MR, .lo = 2, .hi = 3},
  DIM_VEC("gravity", MR, "m/s^2, world frame"),
  M_BOOL("workspace", 0, "present (true) when the robot keeps the paper's section 2 workspace bound (docs/robot.md)"),
  M_POS("air_density", 0, "kg/m^3, the air for drag in a wind: present when a body or a cable has drag"),
  M_LIST("bodies", MR, 1, 8, body, NULL), M_LIST("cables", MR, 0, 64, cable, NULL), M_LIST("loads", MR, 0, 16, load, NULL)};
static const FieldTable robot = M_TABLE(robot_f, "the room's robot as its robot file describes it (docs/robot.md)");

/* a short-form room's robot: the paper's, from its params (2 bodies, 8 rigid cables, no loads) */
static const Field paper_body_f[] = {M_STR("name", MR, 32, NULL), M_GT0("mass", MR, "kg"), M_GT0("inertia", MR, "kg m^2 about z"),
                                     M_VEC("position", MR, 2, "home position of the CoM (m, world)")};
static const Field paper_cable_f[] = {
  M_STR("name", MR, 16, "the paper's A1..A4 (macro), a1..a4 (micro)"), M_STR("anchor", MR, 32, "\"ground\" or macro"),
  M_VEC("anchor_point", MR, 2, "winch point A in the anchor's frame, m"), M_STR("body", MR, 32, NULL),
  M_VEC("point", MR, 2, "attachment point B in that body's frame, m"), M_POS("density", MR, "kg/m"),
  M_VEC("tension_limits", MR, 2, "[min, max] N")};
static const FieldTable paper_body = M_TABLE(paper_body_f, NULL), paper_cable = M_TABLE(paper_cable_f, NULL),
                        no_load = {NULL, 0, 0, NULL, NULL, NULL, NULL};
static const Field paper_f[] = {
  M_TEXT("name", MR, NULL), {.key = "dim", .type = FT_INT, .flags = MR, .lo = 2, .hi = 2},
  M_VEC("gravity", MR, 2, "m/s^2, world frame"),
  M_BOOL("workspace", MR, "true: the paper's section 2 workspace bound (docs/robot.md)"),
  M_LIST("bodies", MR, 2, 2, paper_body, "macro and micro"),
  M_LIST("cables", MR, 8, 8, paper_cable, NULL), M_LIST("loads", MR, 0, 0, no_load, "none")};
static const FieldTable paper = M_TABLE(paper_f, "the room's robot as a robot file describes it (docs/robot.md): the paper's "
                                                 "2x4RPR of the scenario's params, dim 2");

/* ---- the two forms' scenario, gains and limits -------------------------------------------- */

static const Field params_f[] = {
  M_NUM("R_A", MR, NULL), M_NUM("R_B", MR, NULL), M_NUM("R_a", MR, NULL), M_NUM("R_b", MR, NULL),
  M_VEC("theta_A_deg", MR, 4, NULL), M_VEC("theta_B_deg", MR, 4, NULL), M_VEC("theta_a_deg", MR, 4, NULL),
  M_VEC("theta_b_deg", MR, 4, NULL), M_NUM("M", MR, NULL), M_NUM("I_M", MR, NULL), M_NUM("rho_M", MR, NULL),
  M_NUM("m", MR, NULL), M_NUM("I_m", MR, NULL), M_NUM("rho_m", MR, NULL), M_NUM("tau_A_max", MR, NULL),
  M_NUM("tau_a_max", MR, NULL)};
static const FieldTable params = M_TABLE(params_f, "Table 1 (SI, angles in degrees); the scenario file's params");

static const char *const ends[] = {"hold", "restart", NULL}, *const stages[] = {"macro", "micro", NULL};
static const char *const kinds[] = {"step", "pulse", "ramp", "sine", "gust", "csv", "wind", NULL};
#define DIST_TAIL M_ENUM("kind", MR, kinds, NULL), M_NUM("start", MR, "s"), M_NUM("duration", MR, "s, 0 = forever")
static const Field planar_dist_f[] = {M_ENUM("target", MR, stages, NULL), DIST_TAIL};
static const Field body_dist_f[] = {M_STR("target", MR, 32, "macro, micro, or the name of a body past them"), DIST_TAIL};
static const FieldTable planar_dist = M_TABLE(planar_dist_f, NULL), body_dist = M_TABLE(body_dist_f, NULL);
static const Field planar_wp_f[] = {M_NUM("t", MR, "s"), M_OBJ("macro", MR, codec_msg_macro_pose, NULL),
                                    M_OBJ("micro", MR, codec_msg_micro_pose, NULL)};
static const FieldTable planar_wp = M_TABLE(planar_wp_f, NULL);
static const Field move_f[] = {M_VEC("from", MR, 3, "m, world, at the start"), M_VEC("to", MR, 3, "m, world, at the end"),
                               M_VEC("rotation_deg", MR, 3, "deg, the rotation vector from the home orientation at the end")};
static const FieldTable move = M_TABLE(move_f, NULL);
static const Field traj_f[] = {M_NUM("duration", MR, "s"), M_MAP("bodies", MR, 8, move, NULL, "by body name")};
static const FieldTable traj = M_TABLE(traj_f, "spatial rooms: the scenario's motion (docs/scenario.md, Spatial scenarios)");
#define SCENARIO_HEAD M_TEXT("name", MR, NULL), M_NUM("duration", MR, "s"), M_ENUM("end_mode", MR, ends, NULL)
static const Field planar_scenario_f[] = {SCENARIO_HEAD, M_LIST("waypoints", MR, 1, 64, planar_wp, NULL),
                                          M_LIST("disturbances", MR, 0, 16, planar_dist, NULL)};
static const Field body_scenario_f[] = {SCENARIO_HEAD, M_OBJ("trajectory", MR, traj, NULL),
                                        M_LIST("disturbances", MR, 0, 16, body_dist, NULL)};
static const FieldTable planar_scenario = M_TABLE(planar_scenario_f, NULL), body_scenario = M_TABLE(body_scenario_f, NULL);

static const Field gains3_f[] = {M_VEC("kp", MR, 3, M_GAIN3_DOC), M_VEC("kd", MR, 3, M_GAIN3_DOC)};
static const Field gains6_f[] = {M_VEC("kp", MR, 6, M_GAIN6_DOC), M_VEC("kd", MR, 6, M_GAIN6_DOC)};
static const FieldTable gains3 = M_TABLE(gains3_f, NULL), gains6 = M_TABLE(gains6_f, NULL);
static const Field stage_gains_f[] = {M_OBJ("macro", MR, gains3, NULL), M_OBJ("micro", MR, gains3, NULL)};
static const FieldTable stage_gains = M_TABLE(stage_gains_f, NULL);
static const char *const first_body[] = {"macro", NULL};

#define LIMITS_HEAD                                                                                                       \
  M_INT("max_message_bytes", MR, NULL), M_NUM("gain_max", MR, NULL), M_NUM("force_limit", MR, NULL),                      \
  M_NUM("time_scale_max", MR, NULL), M_INT("step_n_max", MR, NULL), M_NUM("step_dt_max", MR, NULL),                       \
  M_INT("max_waypoints", MR, NULL), M_INT("max_disturbances", MR, NULL), M_INT("gust_max_components", MR, NULL)
#define TAU_DOC "N per stage (planar: macro, micro); spatial rooms: per body"
static const Field planar_limits_f[] = {LIMITS_HEAD, M_VEC("tau_max", MR, 2, TAU_DOC), M_VEC("tau_min", MR, 2, TAU_DOC)};
static const Field body_limits_f[] = {LIMITS_HEAD, M_VECS("tau_max", MR, 1, 8, TAU_DOC), M_VECS("tau_min", MR, 1, 8, TAU_DOC)};
static const FieldTable planar_limits = M_TABLE(planar_limits_f, NULL), body_limits = M_TABLE(body_limits_f, NULL);

/* ---- hello -------------------------------------------------------------------------------- */

static const char *const hello_t[] = {"hello", NULL}, *const protocols[] = {CMD_PROTOCOL, NULL};
static const Field rates_f[] = {M_NUM("default_hz", MR, NULL), M_NUM("min_hz", MR, NULL), M_NUM("max_hz", MR, NULL)};
static const Field room_f[] = {M_ROOM("id", MR, "a room id: main, r1, r2, ..."), M_TEXT("name", MR, NULL),
                               M_ENUM("clock", MR, codec_msg_clocks, NULL)};
static const FieldTable rates = M_TABLE(rates_f, NULL), room = M_TABLE(room_f, "the room this client is in");
#define HELLO_HEAD(robot_)                                                                                                  \
  M_TYPE(hello_t), M_ENUM("protocol", MR, protocols, NULL), M_TEXT("server", MR, NULL), M_NAT("client_id", MR, 1, NULL),    \
  M_NUM("t", MR, "s"), M_BOOL("paused", MR, NULL), M_BOOL("failed", MR, NULL), M_POS("time_scale", MR, NULL),              \
  M_ENUM("resolver", MR, codec_msg_resolvers, NULL), M_OBJ("robot", MR, robot_, NULL)
#define HELLO_TAIL                                                                                                          \
  M_OBJ("rates", MR, rates, NULL),                                                                                          \
  {.key = "state_fields", .type = FT_FLAGS, .flags = MR, .lo = 7, .names = codec_frame_fields,                               \
   .doc = "the groups a client may subscribe to"},                                                                         \
  M_OBJ("room", 0, room, NULL), M_ENUM("run_state", 0, codec_msg_run_states, M_RUN_STATE_DOC),                              \
  {.key = "pause_reason", .type = FT_ENUM, .flags = FIELD_NULL, .names = codec_msg_pause_reasons,                           \
   .doc = "why it is paused, null while not"},                                                                             \
  {.key = "failure", .type = FT_HOOK, .flags = FIELD_NULL, .hook = &fields_text_hook,                                       \
   .doc = "the solver's message while failed, else null"},                                                                 \
  M_NAT("lap", 0, 0, "runs completed in this room (end_of_run events)")
static const Field planar_f[] = {HELLO_HEAD(paper), M_OBJ("params", MR, params, NULL),
                                 M_OBJ("scenario", MR, planar_scenario, NULL), M_OBJ("gains", MR, stage_gains, NULL),
                                 M_OBJ("limits", MR, planar_limits, NULL), HELLO_TAIL};
static const Field body_named_f[] = {
  HELLO_HEAD(robot), M_OBJ("scenario", MR, body_scenario, NULL),
  M_MAP("gains", MR, 8, gains6, first_body, "by body: macro, micro, then the bodies past the second by name"),
  M_OBJ("limits", MR, body_limits, NULL), HELLO_TAIL};
static const FieldTable planar = M_TABLE(planar_f, "a room of a short-form scenario (it sends params): the stages' waypoints "
                                                   "and gains of 3"),
                        body_named = M_TABLE(body_named_f, "a room of a body-named scenario (no params): gains of 6 per "
                                                           "body, the scenario's trajectory instead of waypoints");
static const Field forms[] = {{.type = FT_OBJ, .sub = &planar}, {.type = FT_OBJ, .sub = &body_named}};
static const Field hello_f[] = {M_ONEOF(FIELDS_ITEM, 0, forms, NULL)};
const FieldTable codec_hello_msg = M_TABLE(hello_f, NULL);
