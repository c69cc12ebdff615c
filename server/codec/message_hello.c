/* hello, the first message on every connection, declared for its JSON Schema (message_fields.h):
 * a oneOf of a room of a short-form scenario (its planar params, the stages' waypoints and 3
 * gains) and a room of a body-named one (its trajectory by body and 6 gains per body), both with
 * the room's robot as its robot file describes it: the robot file's own table (robot_json.c).
 * frame_json.c's codec_encode_hello writes it. */
#include "codec/message_fields.h"

/* ---- the two forms' scenario, gains and limits -------------------------------------------- */

static const FieldTable params = M_FIELDS("Table 1 (SI, angles in degrees); the scenario file's params",
  M_NUM("R_A", MR, NULL), M_NUM("R_B", MR, NULL), M_NUM("R_a", MR, NULL), M_NUM("R_b", MR, NULL),
  M_VEC("theta_A_deg", MR, 4, NULL), M_VEC("theta_B_deg", MR, 4, NULL), M_VEC("theta_a_deg", MR, 4, NULL),
  M_VEC("theta_b_deg", MR, 4, NULL), M_NUM("M", MR, NULL), M_NUM("I_M", MR, NULL), M_NUM("rho_M", MR, NULL),
  M_NUM("m", MR, NULL), M_NUM("I_m", MR, NULL), M_NUM("rho_m", MR, NULL), M_NUM("tau_A_max", MR, NULL),
  M_NUM("tau_a_max", MR, NULL));

#define DIST_TAIL M_ENUM("kind", MR, codec_dist_kinds, NULL), M_NUM("start", MR, "s"), \
                  M_NUM("duration", MR, "s, 0 = forever")
static const FieldTable planar_dist = M_FIELDS(NULL, M_ENUM("target", MR, codec_stage_names, NULL), DIST_TAIL),
                        body_dist = M_FIELDS(NULL, M_STR("target", MR, 32, "macro, micro, or the name of a body past them"),
                                             DIST_TAIL);
static const FieldTable move = M_FIELDS(NULL, M_VEC("from", MR, 3, "m, world, at the start"),
                                        M_VEC("to", MR, 3, "m, world, at the end"),
                                        M_VEC("rotation_deg", MR, 3, "deg, the rotation vector from the home orientation at "
                                                                     "the end"));
static const FieldTable traj = M_FIELDS("spatial rooms: the scenario's motion (docs/scenario.md, Spatial scenarios)",
                                        M_NUM("duration", MR, "s"), M_MAP("bodies", MR, 8, move, NULL, "by body name"));
#define SCENARIO_HEAD M_TEXT("name", MR, NULL), M_NUM("duration", MR, "s"), \
                      M_ENUM("end_mode", MR, M_NAMES("hold", "restart"), NULL)
static const FieldTable planar_scenario = M_FIELDS(NULL, SCENARIO_HEAD, M_LIST("waypoints", MR, 1, 64, codec_msg_planar_wp,
                                                                               NULL),
                                                   M_LIST("disturbances", MR, 0, 16, planar_dist, NULL)),
                        body_scenario = M_FIELDS(NULL, SCENARIO_HEAD, M_OBJ("trajectory", MR, traj, NULL),
                                                 M_LIST("disturbances", MR, 0, 16, body_dist, NULL));

static const FieldTable gains3 = M_FIELDS(NULL, M_VEC("kp", MR, 3, M_GAIN3_DOC), M_VEC("kd", MR, 3, M_GAIN3_DOC)),
                        gains6 = M_FIELDS(NULL, M_VEC("kp", MR, 6, M_GAIN6_DOC), M_VEC("kd", MR, 6, M_GAIN6_DOC));
static const FieldTable stage_gains = M_FIELDS(NULL, M_OBJ("macro", MR, gains3, NULL), M_OBJ("micro", MR, gains3, NULL));

#define LIMITS_HEAD                                                                                                       \
  M_INT("max_message_bytes", MR, NULL), M_NUM("gain_max", MR, NULL), M_NUM("force_limit", MR, NULL),                      \
  M_NUM("time_scale_max", MR, NULL), M_INT("step_n_max", MR, NULL), M_NUM("step_dt_max", MR, NULL),                       \
  M_INT("max_waypoints", MR, NULL), M_INT("max_disturbances", MR, NULL), M_INT("gust_max_components", MR, NULL)
#define TAU_DOC "N per stage (planar: macro, micro); spatial rooms: per body"
static const FieldTable planar_limits = M_FIELDS(NULL, LIMITS_HEAD, M_VEC("tau_max", MR, 2, TAU_DOC),
                                                 M_VEC("tau_min", MR, 2, TAU_DOC)),
                        body_limits = M_FIELDS(NULL, LIMITS_HEAD, M_VECS("tau_max", MR, 1, 8, TAU_DOC),
                                               M_VECS("tau_min", MR, 1, 8, TAU_DOC));

/* ---- hello -------------------------------------------------------------------------------- */

static const FieldTable rates = M_FIELDS(NULL, M_NUM("default_hz", MR, NULL), M_NUM("min_hz", MR, NULL),
                                         M_NUM("max_hz", MR, NULL)),
                        room = {codec_msg_room_f, 3, 0, "the room this client is in", NULL, NULL, NULL};   /* id, name, clock */
#define HELLO_HEAD                                                                                                          \
  M_TYPE("hello"), M_ENUM("protocol", MR, M_NAMES(CMD_PROTOCOL), NULL), M_TEXT("server", MR, NULL),                         \
  M_NAT("client_id", MR, 1, NULL), M_NUM("t", MR, "s"), M_BOOL("paused", MR, NULL), M_BOOL("failed", MR, NULL),             \
  M_POS("time_scale", MR, NULL), M_ENUM("resolver", MR, codec_resolver_names, NULL),                                        \
  M_OBJ("robot", MR, codec_robot_table, "the room's robot as its robot file describes it (docs/robot.md, "                  \
        "docs/robot.schema.json; its description left out); a short-form room's: the paper's 2x4RPR of its params, dim 2")
#define HELLO_TAIL                                                                                                          \
  M_OBJ("rates", MR, rates, NULL),                                                                                          \
  {.key = "state_fields", .type = FT_FLAGS, .flags = MR, .lo = 7, .names = codec_frame_fields,                               \
   .doc = "the groups a client may subscribe to"},                                                                         \
  M_OBJ("room", 0, room, NULL), M_ENUM("run_state", 0, codec_msg_run_states, M_RUN_STATE_DOC),                              \
  {.key = "pause_reason", .type = FT_ENUM, .flags = FIELD_NULL, .names = codec_msg_pause_reasons,                           \
   .doc = "why it is paused, null while not"},                                                                             \
  M_FAILURE("failure", 0),                                                                                                  \
  M_NAT("lap", 0, 0, "runs completed in this room (end_of_run events)")
static const FieldTable planar = M_FIELDS("a room of a short-form scenario (it sends params): the stages' waypoints and gains "
                                          "of 3",
                                          HELLO_HEAD, M_OBJ("params", MR, params, NULL),
                                          M_OBJ("scenario", MR, planar_scenario, NULL), M_OBJ("gains", MR, stage_gains, NULL),
                                          M_OBJ("limits", MR, planar_limits, NULL), HELLO_TAIL),
                        body_named = M_FIELDS("a room of a body-named scenario (no params): gains of 6 per body, the "
                                              "scenario's trajectory instead of waypoints",
                                              HELLO_HEAD, M_OBJ("scenario", MR, body_scenario, NULL),
                                              M_MAP("gains", MR, 8, gains6, M_NAMES("macro"), "by body: macro, micro, then "
                                                    "the bodies past the second by name"),
                                              M_OBJ("limits", MR, body_limits, NULL), HELLO_TAIL);
static const Field forms[] = {{.type = FT_OBJ, .sub = &planar}, {.type = FT_OBJ, .sub = &body_named}};
const FieldTable codec_hello_msg = M_FIELDS(NULL, M_ONEOF(FIELDS_ITEM, 0, forms, NULL));
