/* The server's messages of mmsim.v1 declared once for their JSON Schemas (protocol/schema/): the
 * state frame, the event (a oneOf by "event"), the ack (by "command"), the error, the room list
 * and get_scenario's reply; hello is in message_hello.c. frame_json.c writes them with its
 * templates, and from these tables the events' members that are one member of the Event each and
 * the rooms of the list (M_AT); tests/unit/test_message_schemas.c proves the writer and these
 * tables agree. */
#include "codec/message_fields.h"
#include "codec/schema.h"
#include "codec/frame.h"

#define EV(m) offsetof(Event, m)
#define R(m) offsetof(RoomSummary, m)

/* ---- shared pieces ------------------------------------------------------------------------ */

const FieldTable codec_msg_bool_item = M_FIELDS(NULL, {.key = FIELDS_ITEM, .type = FT_BOOL}),
                 codec_msg_vec3_item = M_FIELDS(NULL, {.key = FIELDS_ITEM, .type = FT_VEC, .n = 3}),
                 codec_msg_vec6_item = M_FIELDS(NULL, {.key = FIELDS_ITEM, .type = FT_VEC, .n = 6});
/* a short-form stage's pose and rates: x, y and the angle A (phi of macro, psi of micro) */
#define POSE(A) M_NUM("x", MR, "m"), M_NUM("y", MR, "m"), M_NUM(A "_deg", MR, "deg")
#define RATES(A) M_NUM("xd", MR, "m/s"), M_NUM("yd", MR, "m/s"), M_NUM(A "d_deg", MR, "deg/s")
const FieldTable codec_msg_macro_pose = M_FIELDS(NULL, POSE("phi")), codec_msg_micro_pose = M_FIELDS(NULL, POSE("psi"));
const char *const codec_msg_clocks[] = {"realtime", "lockstep", NULL},
                  *const codec_msg_run_states[] = {"running", "paused", "ended", "failed", "ready", "stepping", NULL},
                  *const codec_msg_pause_reasons[] = {"command", "solver_failed", "end_of_run", NULL};
const FieldTable codec_msg_planar_wp = M_FIELDS(NULL, M_NUM("t", MR, "s"), M_OBJ("macro", MR, codec_msg_macro_pose, NULL),
                                                M_OBJ("micro", MR, codec_msg_micro_pose, NULL));

/* ---- state -------------------------------------------------------------------------------- */

static const FieldTable macro_rate = M_FIELDS(NULL, POSE("phi"), RATES("phi")),
                        micro_rate = M_FIELDS(NULL, POSE("psi"), RATES("psi"));
static const FieldTable poses = M_FIELDS(NULL, M_OBJ("macro", MR, codec_msg_macro_pose, NULL),
                                         M_OBJ("micro", MR, codec_msg_micro_pose, NULL));

static const FieldTable body = M_FIELDS(NULL,
  M_STR("name", MR, 32, NULL), M_VEC("p", MR, 3, "[x, y, z] m, world, the CoM"),
  M_VEC("q", MR, 4, "[w, x, y, z] unit quaternion body -> world, as integrated"),
  M_VEC("euler_deg", MR, 3, "[roll, pitch, yaw] (Z-Y-X), deg"), M_VEC("v", MR, 3, "m/s, world"), M_VEC("w", MR, 3, "rad/s, world"),
  M_VEC("p_des", MR, 3, "the desired position now, m"), M_VEC("q_des", MR, 4, "the desired orientation now"),
  M_POS("err_mm", MR, "|p_des - p|, mm"), M_POS("rot_err_deg", MR, "rotation angle of q_des q^-1, deg"));

static const FieldTable curve = M_FIELDS(NULL,
  M_NAT("cable", MR, 0, "index in the robot file's cables"),
  M_ENUM("model", 0, M_NAMES("lumped"), "present for a lumped-mass cable (docs/robot.md): shape is its N + 1 nodes, slack a "
                                        "segment at A or B without tension"),
  M_LIST("shape", MR, 3, 201, codec_msg_vec3_item, "world points (m): a catenary's 17 at unstretched arc length k L0 / 16 "
                                                   "from A, k = 0..16; a lumped cable's N + 1 nodes from A to B"),
  M_POS("sag", MR, "largest distance of the curve from the chord, m"),
  M_POS("T_B", MR, "tension at the attachment B, N (the tension at A is tension[cable])"),
  M_GT0("L0", MR, "unstretched length, m"),
  M_BOOL("slack", MR, "the asked tension is below the least tension of the geometry: the cable delivers that least one"));
static const FieldTable cable_name = M_FIELDS(NULL, {.key = FIELDS_ITEM, .type = FT_STR, .n = 16});
static const FieldTable cables = M_FIELDS(
  "one entry per cable of the robot, in its order; a room of a short-form scenario has no name (its cables go by position, "
  "hello.robot names them) and has angle_deg",
  M_LIST("name", 0, 1, 64, cable_name, "each cable's name (the robot file's, or its body's initial and a count: L1..L8, C1..C8)"),
  M_LIST("A", MR, 1, 64, codec_msg_vec3_item, "each cable's winch point, m, world"),
  M_LIST("B", MR, 1, 64, codec_msg_vec3_item, "each cable's attachment point, m, world"),
  M_VECS("length", MR, 1, 64, "m"),
  M_VECS("angle_deg", 0, 1, 64, "a room of a short-form scenario: each cable's direction from A to B in the plane (deg, the "
                                "paper's alpha_i, beta_i)"),
  M_VECS("tension", MR, 1, 64, "N"), M_VECS("tension_cmd", MR, 1, 64, "N, as the controller asked"),
  M_LIST("saturated", MR, 1, 64, codec_msg_bool_item, NULL), M_LIST("push", MR, 1, 64, codec_msg_bool_item, NULL),
  M_BOOL("infeasible", MR, NULL),
  M_LIST("catenary", 0, 1, 64, curve, "robots with catenary or lumped cables (issues 21, 22): one entry per such cable, in "
                                      "cable order"));
static const FieldTable dist = M_FIELDS(NULL,
  M_VEC("F_D", 0, 3, "a room of a short-form scenario: [fx, fy, mz] on body 0 (macro)"),
  M_VEC("F_d", 0, 3, "a room of a short-form scenario: [fx, fy, mz] on body 1 (micro)"),
  M_LIST("F_ext", MR, 1, 8, codec_msg_vec6_item, "per body [fx, fy, fz, mx, my, mz] (N, N m, world, moment about the CoM)"));
static const FieldTable solver = M_FIELDS(NULL,
  M_NAT("steps", MR, 0, NULL), M_NAT("residual_evals", MR, 0, NULL), M_NAT("jacobian_evals", MR, 0, NULL),
  M_NAT("error_test_fails", MR, 0, NULL), M_NAT("nonlin_conv_fails", MR, 0, NULL), M_NAT("reinits", MR, 0, NULL),
  M_NUM("last_step", MR, "s"), M_NUM("wall_s", MR, "s"), M_NUM("push_time", MR, "s"), M_NUM("saturated_time", MR, "s"),
  M_NUM("infeasible_time", MR, "s"), M_POS("quat_drift", MR, "max over bodies of | |q| - 1 |"));

const FieldTable codec_state_msg = M_FIELDS(NULL,
  M_TYPE("state"), M_ID, M_NAT("seq", MR, 0, "server tick counter"), M_NUM("t", MR, "s"),
  M_NUM("wall_time", MR, "s since the Unix epoch when the frame was built"), M_BOOL("paused", MR, NULL),
  M_BOOL("failed", MR, NULL), M_POS("time_scale", MR, NULL), M_POS("rtf", MR, "measured sim s per wall s"),
  M_OBJ("macro", 0, macro_rate, NULL), M_OBJ("micro", 0, micro_rate, NULL), M_OBJ("desired", 0, poses, NULL),
  M_OBJ("error", 0, poses, NULL), M_OBJ("cables", 0, cables, NULL), M_OBJ("disturbance", 0, dist, NULL),
  M_OBJ("solver", 0, solver, NULL), M_NAT("skipped", MR, 0, "frames this client missed (not ready to write), cumulative"),
  M_LIST("bodies", 0, 1, 8, body, "one object per body, in the robot's order (every room; a short-form room's are macro and "
                                  "micro)"));

/* ---- event: a oneOf by "event" ------------------------------------------------------------ */

const char *const codec_event_names[] = {
  "disturbance_added", "disturbance_started", "disturbance_ended", "disturbances_cleared", "gains_changed", "paused", "resumed",
  "reset", "stepped", "time_scale_changed", "trajectory_changed", "resolver_changed", "solver_error", "end_of_run",
  "step_progress", "room_closing", "controller_changed", NULL};
#define TARGET_DOC "the body: macro, micro, or the name of a body past them"

/* disturbance_added's disturbance: the spec as the client gave it, by kind */
#define F_WRENCH M_VEC36("F", MR, "the force as given: [fx, fy, tau] (N, N, N*m) in a planar room, the wrench [fx, fy, fz, " \
                                "mx, my, mz] in a 3-D one")
#define NOISE M_NUM("f_c_hz", MR, "Hz"), M_NUM("f_min_hz", MR, "Hz"), M_NUM("f_max_hz", MR, "Hz"), \
              M_INT("n", MR, "the number of sines"), M_NAT("seed", MR, 0, NULL)
static const FieldTable wrench = M_FIELDS(NULL, F_WRENCH),
                        sine = M_FIELDS(NULL, F_WRENCH, M_NUM("freq_hz", MR, "Hz"), M_NUM("phase_deg", MR, "deg")),
                        gust = M_FIELDS(NULL, M_VEC36("mean", MR, "gust: the mean, 3 or 6 numbers as F"),
                                        M_VEC36("sigma", MR, "gust: the standard deviation, 3 or 6 numbers as F"), NOISE),
                        shear = M_FIELDS(NULL, M_NUM("z_ref", MR, "m"), M_NUM("alpha", MR, NULL));
static const FieldTable wind = M_FIELDS(NULL, M_OBJ("shear", 0, shear, NULL),
                                        M_VEC("velocity", MR, 3, "wind: mean velocity (m/s, world); target is then macro and "
                                                                 "means nothing"),
                                        M_VEC("sigma", MR, 3, "wind: the standard deviation of the velocity (3, m/s)"), NOISE);
static const FieldTable *const added_variants[] = {&wrench, &wrench, &wrench, &sine, &gust, &wind};
static const FieldTable added = M_FIELDS(NULL,
  M_STR("target", MR, 32, TARGET_DOC),
  {.key = "kind", .type = FT_ENUM, .flags = MR, .names = codec_kind_names, .variants = added_variants},
  M_NUM("start", MR, "s, absolute"), M_NUM("duration", MR, "s"));

/* a waypoint of trajectory_changed: the short form's, or by body name */
static const Field rot_alts[] = {{.type = FT_NUM}, {.type = FT_VEC, .n = 3}};
static const FieldTable body_pose = M_FIELDS(NULL,
  {.key = "p", .type = FT_VEC, .flags = MR, .n = FIELD_DIM, .doc = "m, world frame: [x, y, z] in 3-D, [x, y] in 2-D"},
  M_ONEOF("rotation_deg", MR, rot_alts, "deg: the world-frame rotation vector from the home orientation [rx, ry, rz] in 3-D, "
                                        "one angle about z in 2-D"));
static const FieldTable body_wp = M_FIELDS("body-named waypoint (any robot): a body not named holds its pose of the waypoint "
                                           "before",
                                           M_NUM("t", MR, "s"),
                                           M_MAP("bodies", MR, 8, body_pose, NULL, "poses by body name (the robot's bodies)"));
static const Field wp_alts[] = {{.type = FT_OBJ, .sub = &codec_msg_planar_wp}, {.type = FT_OBJ, .sub = &body_wp}};
static const FieldTable wp = M_FIELDS(NULL, M_ONEOF(FIELDS_ITEM, 0, wp_alts, NULL));

static const Field ev_gains_f[] = {
  M_ENUM("stage", 0, codec_stage_names, "bodies 0 and 1"),
  M_STR("body", 0, 32, "gains_changed in a spatial room: the body whose gains changed"),
  M_VEC36("kp", MR, M_GAIN3_DOC " or " M_GAIN6_DOC), M_VEC36("kd", MR, M_GAIN3_DOC " or " M_GAIN6_DOC)};
static const FieldTable ev_none = {NULL, 0, 0, NULL, NULL, NULL, NULL},
                        ev_added = M_FIELDS(NULL, M_OBJ("disturbance", MR, added, NULL)),
                        ev_edge = M_FIELDS(NULL, M_NAT("index", MR, 0, "in the simulation's list of disturbances"),
                                           M_STR("target", MR, 32, TARGET_DOC), M_ENUM("kind", MR, codec_dist_kinds, NULL)),
                        ev_gains = {ev_gains_f, FIELDS_N(ev_gains_f), 0, NULL,
                                    "{\"anyOf\": [{\"required\": [\"stage\"]}, {\"required\": [\"body\"]}]}", NULL, NULL},
                        ev_traj = M_FIELDS(NULL, M_LIST("waypoints", MR, 1, 64, wp, "trajectory_changed: the trajectory in "
                                                        "force, absolute times; planar rooms macro/micro, spatial rooms "
                                                        "every body by name")),
                        ev_resolver = M_FIELDS(NULL, M_ENUM("resolver", MR, codec_resolver_names, NULL));
/* the kinds whose members are one member of the Event each (frame_json.c writes them from it) */
static const FieldTable ev_paused = M_FIELDS(NULL, M_ENUM(M_AT("reason", EV(reason)), MR, codec_msg_pause_reasons, NULL)),
  ev_resumed = M_FIELDS(NULL, M_ENUM(M_AT("reason", EV(reason)), MR, M_NAMES("command", "reset", "gains_changed"), NULL)),
  ev_reset = M_FIELDS(NULL, M_ENUM(M_AT("reason", EV(reason)), MR, M_NAMES("command", "end_of_run"), NULL)),
  ev_stepped = M_FIELDS(NULL, M_NUM(M_AT("dt", EV(dt)), MR, "s")),
  ev_scale = M_FIELDS(NULL, M_POS(M_AT("time_scale", EV(time_scale)), MR, NULL)),
  ev_error = M_FIELDS(NULL, M_TEXT(M_AT("message", EV(message)), MR, "the solver's message")),
  ev_end = M_FIELDS(NULL, {.key = "behaviour", .type = FT_ENUM, .off = EV(reason), .flags = MR,
                           .names = M_NAMES("restart", "hold"), .def = 1,   /* NULL: hold */
                           .doc = "end_of_run: what the room does now"},
                    M_NAT(M_AT("lap", EV(lap)), MR, 1, "runs completed in the room")),
  ev_progress = M_FIELDS(NULL, M_NUM(M_AT("target", EV(step_target)), MR, "step_progress: s the step goes to")),
  ev_closing = M_FIELDS(NULL, M_ROOM(M_AT("room", EV(room)), MR, "a room id: main, r1, r2, ..."),
                        M_ENUM(M_AT("reason", EV(reason)), MR, M_NAMES("closed", "idle", "abandoned"), NULL)),
  ev_controller = M_FIELDS(NULL, M_OBJ(M_AT("controller", EV(controller)), MR, codec_spatial_controller_table,
                                       "controller_changed: the law set, the object set_controller carried "
                                       "(set_controller.json)"));
static const FieldTable *const ev_variants[] = {
  &ev_added, &ev_edge, &ev_edge, &ev_none, &ev_gains, &ev_paused, &ev_resumed, &ev_reset, &ev_stepped, &ev_scale, &ev_traj,
  &ev_resolver, &ev_error, &ev_end, &ev_progress, &ev_closing, &ev_controller};
const FieldTable codec_event_msg = M_FIELDS(NULL,
  M_TYPE("event"), {.key = "event", .type = FT_ENUM, .flags = MR, .names = codec_event_names, .variants = ev_variants},
  M_NUM("t", MR, "s, when it took effect"), M_NAT("source", MR, 0, "the client id, 0: the server"));

/* ---- replies ------------------------------------------------------------------------------ */

static const char *const acked[] = {"subscribe", "set_gains", "disturbance", "clear_disturbances", "pause", "resume", "reset",
                                    "step", "set_time_scale", "set_trajectory", "set_resolver", "set_controller", "ping", "auth",
                                    "create_room", "join_room", "leave_room", "list_rooms", "close_room", NULL};
static const FieldTable ack_ping = M_FIELDS(NULL, M_NUM("wall_time", MR, "ping: s since the Unix epoch")),
                        ack_room = M_FIELDS(NULL, M_ROOM("room", MR, "create_room, join_room, leave_room, close_room: the "
                                                                     "room"),
                                            M_TEXT("name", MR, "the room's name"), M_ENUM("clock", MR, codec_msg_clocks, NULL));
static const FieldTable *const ack_variants[] = {&ev_none, &ev_none, &ev_none, &ev_none, &ev_none, &ev_none, &ev_none,
                                                 &ev_none, &ev_none, &ev_none, &ev_none, &ev_none, &ack_ping, &ev_none,
                                                 &ack_room, &ack_room, &ack_room, &ev_none, &ack_room};
const FieldTable codec_ack_msg = M_FIELDS(NULL,
  M_TYPE("ack"), M_ID, {.key = "command", .type = FT_ENUM, .flags = MR, .names = acked, .variants = ack_variants},
  M_NUM("t", MR, "s, the room's simulation time"));

const FieldTable codec_error_msg = M_FIELDS(NULL, M_TYPE("error"), M_ID, M_ENUM("code", MR, codec_error_names + 1, NULL),
                                            M_TEXT("field", 0, "the field that was wrong, as a path"),
                                            M_TEXT("message", MR, NULL));

/* a RoomSummary (frame_json.c writes the room list from them; its t as cJSON prints it, as it always was) */
const Field codec_msg_room_f[] = {
  M_ROOM(M_AT("id", R(id)), MR, "a room id: main, r1, r2, ..."), M_TEXT(M_AT("name", R(name)), MR, NULL),
  M_ENUM(M_AT("clock", R(clock)), MR, codec_msg_clocks, NULL), M_NUM(M_AT("t", R(t)), MR | M_CJSON, "s"),
  M_NAT(M_AT("clients", R(clients)), MR, 0, NULL), M_BOOL(M_AT("failed", R(failed)), MR, NULL),
  M_ENUM(M_AT("run_state", R(run_state)), MR, codec_msg_run_states, M_RUN_STATE_DOC),
  M_FAILURE(M_AT("failure", R(failure)), MR), M_NAT(M_AT("lap", R(lap)), MR, 0, "runs completed in the room"),
  M_ENUM(M_AT("kind", R(kind)), 0, M_NAMES("planar", "spatial"), "the room's simulator: planar (the paper's 2x4RPR) or "
                                                                 "spatial (protocol/README.md, Spatial rooms)")};
static const FieldTable room = M_TABLE(codec_msg_room_f, NULL);
/* at most main and the 64 rooms of --max-rooms (net's NET_ROOMS_MAX) */
const FieldTable codec_rooms_msg = M_FIELDS(NULL, M_TYPE("rooms"), M_ID, M_LIST("rooms", MR, 1, 65, room, NULL));

static const FieldHook scenario_hook = {NULL, NULL, "{\"type\": \"object\", \"required\": [\"name\", \"duration\", "
                                                    "\"disturbances\", \"gains\"]}"};
const FieldTable codec_scenario_msg = M_FIELDS(NULL,
  M_TYPE("scenario"), M_ID, M_ROOM("room", MR, "the room whose scenario this is"),
  M_POS("t", MR, "s, the room's simulation time when it was written"),
  {.key = "scenario", .type = FT_HOOK, .flags = MR, .hook = &scenario_hook,
   .doc = "a scenario file (docs/scenario.md) with every field written out, as the first line of a recording: the gains, "
          "resolver, trajectory and disturbances now in force, the scenario's own disturbances included (with their forces, "
          "gust components and csv rows); mmsim run on it runs what the room runs"});
