/* Server messages of the websocket protocol mmsim.v1 (protocol/README.md): state frames from a
 * SpatialFrame, hello, event, ack, error and the rooms, written as JSON text into a caller's buffer
 * (frame_json.c, no allocation). Every function returns the length written (the text is also
 * NUL-terminated) or -1 when cap is too small; the output is always valid UTF-8. */
#ifndef MMSIM_FRAME_H
#define MMSIM_FRAME_H

#include <stddef.h>
#include <stdint.h>
#include "sim/sim.h"
#include "sim/spatial_sim.h"
#include "codec/command.h"

#define FRAME_STATE_MAX 4096          /* a full state message fits */
#define FRAME_TAIL_MAX (64 + CMD_ID_JSON_MAX)
#define FRAME_MSG_MAX 16384           /* hello, event (64 waypoints), ack, error fit */
#define FRAME_SPATIAL_MAX 65536       /* a spatial state message of up to 8 bodies and 64 cables fits */

/* What a state message says besides the simulator's frame. */
typedef struct FrameMeta {
  uint64_t seq;                       /* server tick counter */
  double wall_time;                   /* s since the Unix epoch when the frame was built */
  int paused;
  double time_scale;
  double rtf;                         /* measured sim s per wall s */
} FrameMeta;

/* The tail that completes a state head (codec_encode_spatial_state_head, ..._short_...):
 * `,"skipped":N,"id":ID}` (id_json NULL: no id). */
int codec_encode_state_tail(char *buf, size_t cap, uint64_t skipped, const char *id_json);

typedef struct HelloInfo {
  const SimDef *def;                  /* the current definition (sim_def): gains, trajectory */
  const CommandLimits *lim;
  const char *server;                 /* "mmsim 0.1" */
  int client_id;                      /* >= 1 */
  double t;                           /* s */
  int paused, failed;
  double time_scale;
  double default_rate_hz;
  /* rooms and honest state (NULL members are left out) */
  const char *room_id, *room_name, *clock;  /* "main", "main", "realtime" | "lockstep" */
  const char *run_state;              /* "running", "paused", "ended", "failed", "ready", "stepping" */
  const char *pause_reason;           /* while paused: "command", "solver_failed", "end_of_run" */
  const char *failure;                /* the solver's message while failed */
  int lap;                            /* runs completed in the room */
  const Robot *robot;                 /* the room's robot; NULL: the paper's, from def->params */
  /* a spatial room: its current definition (def is then NULL; robot is spatial->robot) */
  const SpatialDef *spatial;
  const char *robot_json;             /* the robot's text as codec_robot_text writes it, kept by the
                                         room (its robot never changes); NULL: written for this hello */
} HelloInfo;

int codec_encode_hello(char *buf, size_t cap, const HelloInfo *h);

/* hello's robot: the robot file's writer (codec_robot_to_json) with exact numbers, unformatted
 * (malloc'd; NULL when out of memory). A room writes it once and hands it to every hello. */
char *codec_robot_text(const Robot *r);

/* The head of a state message of a spatial room (protocol/README.md, "Robots and spatial rooms"),
 * robot r, frame f, without its per-client tail (codec_encode_state_tail): the always-present
 * members, then the groups of the FRAME_F_* mask fields: "bodies" for any of macro, micro,
 * desired and error (each body carries its pose, desired pose and error), "cables" (with end
 * points A, B), "disturbance" (F_ext), "solver". */
int codec_encode_spatial_state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                                    unsigned fields);

/* The state head of a room of a short-form scenario (robot r is bodies 0 and 1 in the plane,
 * ssim_def_from_planar): the spatial head with the short form's groups too, "macro", "micro",
 * "desired", "error" (x, y and the angle about z of bodies 0 and 1; their errors p_des - p and the
 * rotation error about z), each cable's "angle_deg" in the plane from A to B (and no "name": the
 * short form's frames index cables by position, hello.robot names them), and the disturbance's
 * "F_D", "F_d" ([fx, fy, mz] on bodies 0 and 1), beside "bodies", "cables" and "F_ext". */
int codec_encode_short_state_head(char *buf, size_t cap, const Robot *r, const SpatialFrame *f, const FrameMeta *m,
                                  unsigned fields);

typedef enum EventKind {
  EV_DISTURBANCE_ADDED, EV_DISTURBANCE_STARTED, EV_DISTURBANCE_ENDED, EV_DISTURBANCES_CLEARED,
  EV_GAINS_CHANGED, EV_PAUSED, EV_RESUMED, EV_RESET, EV_STEPPED, EV_TIME_SCALE_CHANGED,
  EV_TRAJECTORY_CHANGED, EV_RESOLVER_CHANGED, EV_SOLVER_ERROR, EV_END_OF_RUN, EV_STEP_PROGRESS,
  EV_ROOM_CLOSING, EV_CONTROLLER_CHANGED, EV_COUNT
} EventKind;

/* One event; only the members its kind uses are read (see protocol/README.md). */
typedef struct Event {
  EventKind kind;
  double t;                           /* s, when it took effect */
  int source;                         /* client id, 0 = the server */
  const char *reason;                 /* paused, resumed, reset: "command", "end_of_run", ...;
                                         end_of_run: the behaviour, "restart" or "hold";
                                         room_closing: "closed", "idle" */
  int stage;                          /* gains_changed: SIM_MACRO / SIM_MICRO (spatial: the body) */
  const Gains *gains;                 /* gains_changed */
  const SpatialGains *sgains;         /* gains_changed in a spatial room (gains NULL), of body: */
  const char *body;
  const DistSpec *dist;               /* disturbance_added, with its absolute start: */
  double dist_start;                  /* s */
  int index;                          /* disturbance_started/_ended: index in the sim's list */
  int target;                         /* the body index */
  const char *target_name;            /* its name past micro (spatial rooms) */
  DistKind dist_kind;
  double dt;                          /* stepped: s */
  double time_scale;                  /* time_scale_changed */
  const Trajectory *traj;             /* trajectory_changed (absolute times, rad); or in a spatial
                                         room (traj NULL) the move of the robot: */
  const SpatialMove *move;
  const Robot *robot;
  SimResolver resolver;               /* resolver_changed */
  const char *controller;             /* controller_changed: the law set, compact JSON (set_controller's object) */
  const char *message;                /* solver_error */
  int lap;                            /* end_of_run: runs completed in the room */
  double step_target;                 /* step_progress: s the step is going to */
  const char *room;                   /* room_closing: its id */
} Event;

int codec_encode_event(char *buf, size_t cap, const Event *e);
const char *codec_event_name(EventKind k);

/* ack of command `type` applied at sim time t; wall_time < 0 leaves it out (only ping has it);
 * id_json NULL: no id. */
int codec_encode_ack(char *buf, size_t cap, CommandType type, const char *id_json, double t,
                     double wall_time);
/* field "" or NULL: no field member. */
int codec_encode_error(char *buf, size_t cap, CommandErrorCode code, const char *field,
                       const char *message, const char *id_json);

/* ---- rooms ---------------------------------------------------------------------------- */

/* One room as GET /rooms and list_rooms tell it. */
typedef struct RoomSummary {
  const char *id, *name, *clock, *run_state;
  const char *failure;                /* the solver's message, "" if none */
  double t;                           /* s */
  int clients, failed, lap;
  const char *kind;                   /* "planar" or "spatial" (its simulator); NULL: left out */
} RoomSummary;

/* {"rooms":[...]} (GET /rooms; id_json NULL) or, with type_rooms, the list_rooms reply
 * {"type":"rooms","id":ID,"rooms":[...]}. Length or -1. */
int codec_encode_rooms(char *buf, size_t cap, const RoomSummary *rooms, int n, int type_rooms,
                       const char *id_json);
/* the ack of create_room / join_room / leave_room / close_room, naming the room:
 * {"type":"ack","id":ID,"command":"create_room","t":T,"room":"r1","name":"...","clock":"..."} */
int codec_encode_room_ack(char *buf, size_t cap, CommandType type, const char *id_json, double t,
                          const RoomSummary *room);

#endif
