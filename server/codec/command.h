/* Client messages of the websocket protocol mmsim.v1 (protocol/README.md): parse and validate
 * one JSON message into a Command, or say precisely what is wrong with it (a stable error code
 * and a message naming the field). Pure: no I/O, no allocation beyond cJSON's parse tree. */
#ifndef MMSIM_COMMAND_H
#define MMSIM_COMMAND_H

#include <stddef.h>
#include <stdint.h>
#include "sim/sim.h"
#include "sim/spatial_sim.h"

#define CMD_PROTOCOL "mmsim.v1"
#define CMD_MAX_BYTES 65536          /* larger messages: too_large, close 1009 */
#define CMD_ID_MAX 64                /* characters of a string id */
#define CMD_ID_JSON_MAX 400          /* the id as JSON text, escapes and quotes included, + NUL */
#define CMD_TOKEN_MAX 256            /* bytes of an access token (auth, --token) */
#define CMD_ROOM_ID_MAX 32           /* bytes of a room id, NUL included */
#define CMD_ROOM_NAME_MAX 64         /* bytes of a room name, NUL included */
#define CMD_FILE_MAX 128             /* bytes of a scenario file name, NUL included */
#define CMD_CONTROLLER_MAX 2048      /* bytes of a set_controller's controller as compact JSON, NUL included */

typedef enum CommandType {
  CMD_SUBSCRIBE, CMD_SET_GAINS, CMD_DISTURBANCE, CMD_CLEAR_DISTURBANCES, CMD_PAUSE, CMD_RESUME,
  CMD_RESET, CMD_STEP, CMD_SET_TIME_SCALE, CMD_SET_TRAJECTORY, CMD_SET_RESOLVER, CMD_GET_STATE,
  CMD_PING, CMD_AUTH, CMD_CREATE_ROOM, CMD_JOIN_ROOM, CMD_LEAVE_ROOM, CMD_LIST_ROOMS,
  CMD_CLOSE_ROOM, CMD_GET_SCENARIO, CMD_SET_CONTROLLER, CMD_COUNT
} CommandType;

/* The stable error codes of the protocol; codec_error_name() gives the wire name. */
typedef enum CommandErrorCode {
  CERR_NONE = 0, CERR_BAD_JSON, CERR_BAD_TYPE, CERR_UNKNOWN_FIELD, CERR_BAD_FIELD, CERR_NOT_FINITE,
  CERR_OUT_OF_RANGE, CERR_TOO_LARGE, CERR_NOT_PAUSED, CERR_SOLVER_FAILED, CERR_INTERNAL,
  CERR_FORBIDDEN, CERR_RATE_LIMITED, CERR_NOT_FOUND, CERR_LIMIT_REACHED, CERR_WRONG_CLOCK,
  CERR_END_OF_RUN, CERR_UNSUPPORTED, CERR_COUNT
} CommandErrorCode;

/* Groups of the state message a client may subscribe to (bit mask). */
enum {
  FRAME_F_MACRO = 1u << 0, FRAME_F_MICRO = 1u << 1, FRAME_F_DESIRED = 1u << 2,
  FRAME_F_ERROR = 1u << 3, FRAME_F_CABLES = 1u << 4, FRAME_F_DISTURBANCE = 1u << 5,
  FRAME_F_SOLVER = 1u << 6, FRAME_F_COUNT = 7, FRAME_F_ALL = (1u << 7) - 1
};

/* Bounds a command is checked against; every number is inclusive. */
typedef struct CommandLimits {
  double rate_min_hz, rate_max_hz;    /* subscribe.rate_hz: 1, 120 */
  double gain_max;                    /* kp, kd components (SI per rad): 1e10 */
  double force_limit;                 /* N or N*m, any disturbance component: SimDef.force_limit */
  double time_scale_max;              /* 100 */
  long step_n_max;                    /* 10000 */
  double step_dt_max;                 /* s, also the cap on n / rate: 60 */
  const char *robot_dir;              /* create_room's robots by name: the server's --robot-dir;
                                         NULL (codec_command_limits): robot objects only */
} CommandLimits;

/* A disturbance as the client described it (SI; the start is relative to the moment the
 * command takes effect). Kept as given so events can echo it; codec_dist_build makes the
 * simulator's Disturbance from it. */
typedef struct DistSpec {
  int target;                         /* macro (0) or micro (1) when body is "" */
  char body[32];                      /* "target" naming another body (spatial rooms), else "" */
  int six;                            /* F, mean, sigma given as [fx, fy, fz, mx, my, mz] */
  DistKind kind;                      /* DIST_STEP .. DIST_GUST, DIST_WIND (no target) */
  double delay;                       /* s after the command takes effect, >= 0 */
  double duration;                    /* s; pulse: length, ramp: rise time; else 0 = forever */
  double F[DIST_MAX_AXES];            /* step, pulse, ramp: force; sine: amplitude (N, N, N*m) */
  double freq_hz, phase_deg;          /* sine */
  double mean[DIST_MAX_AXES], sigma[DIST_MAX_AXES];   /* gust (N, N*m); wind: velocity and gust sigma (m/s) */
  double shear_z_ref, shear_alpha;    /* wind: U (z / z_ref)^alpha; z_ref 0: no shear */
  double f_c_hz, f_min_hz, f_max_hz;  /* gust spectrum */
  int n;                              /* gust components per axis */
  uint64_t seed;                      /* gust phases */
  int n_F, n_sigma;                   /* numbers given in F (or mean) and sigma: 3 or 6 */
} DistSpec;

/* set_trajectory's body-named form (protocol/README.md): waypoints {t, bodies: {NAME: {p,
 * rotation_deg}}} as given (metres, degrees, times as sent), the names read against the room's
 * robot when applied (codec_body_traj_resolve). Also the scenario's trajectory.waypoints. */
#define CMD_TRAJ_MAX_POSES 128        /* body poses over all waypoints */
typedef struct BodyPose {
  int wp, name;                       /* waypoint, index in names */
  int np, nrot;                       /* numbers given: p 0, 2 or 3; rotation_deg 0, 1 or 3 */
  double p[3], rot_deg[3];
} BodyPose;
typedef struct BodyTraj {
  int n;                              /* waypoints, 1..TRAJ_MAX_WAYPOINTS */
  double t[TRAJ_MAX_WAYPOINTS];
  int n_names;
  char names[ROBOT_MAX_BODIES][32];
  int n_poses;
  BodyPose pose[CMD_TRAJ_MAX_POSES];  /* by waypoint, then as given */
} BodyTraj;

typedef struct Command {
  CommandType type;
  int has_id;                         /* the request carried a valid "id" */
  char id[CMD_ID_JSON_MAX];           /* it, as JSON text ready to echo: "\"p-1\"" or "12" */
  union {
    struct { double rate_hz; unsigned fields; } subscribe;     /* fields: FRAME_F_* mask */
    /* kp, kd in sg: 3 each (nkp = 3, planar: x, y, angle in sg.kp[0..2]) or, for spatial rooms
     * (six = 1), 6; for the stage (macro = body 0, micro = body 1) or, with body[0] != 0, the body
     * of that name */
    struct { SimStage stage; int six; SpatialGains sg; char body[32]; int nkp, nkd; } gains;
    DistSpec dist;
    struct { long n; double dt; } step;                        /* exactly one is > 0 */
    double time_scale;
    /* the planar form (tr, angles in rad) or, with bodies, the body-named one (bt) */
    struct { int relative, bodies; union { Trajectory tr; BodyTraj bt; }; } traj;
    SimResolver resolver;
    /* set_controller: the controller object as compact JSON (exact numbers), read against the
     * room's robot when applied (codec_controller_from_json) */
    char controller[CMD_CONTROLLER_MAX];
    char token[CMD_TOKEN_MAX + 1];                             /* auth, NUL-terminated */
    /* create_room: scenario (heap, owned: codec_command_release) or file, clock, name;
     * join_room, close_room: room */
    struct {
      char room[CMD_ROOM_ID_MAX];
      char name[CMD_ROOM_NAME_MAX];
      char file[CMD_FILE_MAX];       /* "" = the scenario object below */
      SimDef *scenario;              /* NULL with a file or a spatial scenario */
      SpatialDef *spatial;           /* a scenario object naming a dim-3 robot; else NULL */
      int lockstep;
      double duration;               /* create_room's "duration": > 0 replaces the scenario's,
                                        0 = the run never ends, < 0 = not given */
      int end;                       /* create_room's "end": a SimEndMode, -1 = not given */
    } room;
  } u;
} Command;

typedef struct CommandError {
  CommandErrorCode code;
  char field[128];                    /* path of the offending member ("kp[1]"), "" if none */
  char message[512];                  /* starts with the field when there is one */
} CommandError;

/* The defaults listed above, with force_limit from the scenario. */
CommandLimits codec_command_limits(double force_limit);

/* Parse one message of len bytes (need not be NUL-terminated). 0 ok; -1 with *err filled.
 * On error out->has_id/out->id still hold the request's id when it could be read, so the
 * reply can echo it. Ranges are checked against lim; lim->force_limit bounds disturbances. */
int codec_parse_command(const char *buf, size_t len, const CommandLimits *lim, Command *out,
                        CommandError *err);

/* 1 for create_room, join_room, leave_room, list_rooms and close_room: requests about rooms,
 * handled by the server, never applied to a simulation or recorded. */
int codec_command_is_room_request(CommandType t);

/* waypoints (the array of a body-named set_trajectory or of a scenario's trajectory) into out;
 * 0 ok, -1 with *e naming the member under "waypoints". */
struct cJSON;
int codec_body_traj_read(const struct cJSON *waypoints, BodyTraj *out, CommandError *e);
/* bt against robot r as the motion from t0 (s, added to every t): a body a waypoint does not
 * name holds its pose of the waypoint before, at the first one hold_p / hold_rot (m, rad; per
 * body). 0 ok; -1 with *e naming the field (an unknown body, a 3-number rotation in 2-D,
 * ssim_move_check), out unspecified. */
int codec_body_traj_resolve(const BodyTraj *bt, const Robot *r, const double (*hold_p)[3], const double (*hold_rot)[3],
                            double t0, SpatialMove *out, CommandError *e);

/* Frees what a parsed create_room owns (its scenario). NULL-safe, idempotent. */
void codec_command_release(Command *c);

/* 1 if the n bytes are well-formed UTF-8 (no overlong forms, surrogates or values past
 * U+10FFFF). */
int codec_utf8_valid(const unsigned char *s, size_t n);

/* 0 if the len bytes are one JSON value exactly as RFC 8259 writes it, surrounded by nothing
 * but JSON whitespace; else -1 with *err: bad_json (a byte order mark, a leading zero, "1.",
 * a NUL or other text after the value, a raw control character or \u0000 in a string, a
 * lone surrogate, nesting deeper than 32) or not_finite (NaN, Infinity), naming the member
 * ("waypoints[1].t") where the text goes wrong. Assumes valid UTF-8. */
int codec_json_check(const char *buf, size_t len, CommandError *err);

/* 1 if a command of this type changes the simulation (everything but subscribe, get_state,
 * ping and auth, join_room, leave_room and list_rooms): with an access token set, only
 * clients that presented it may send these. */
int codec_command_changes_sim(CommandType t);

/* c (as codec_parse_command made it: written by its table, counts such as gains.nkp and
 * dist.n_F included) as one line of compact JSON without its id (and without a newline), which
 * codec_parse_command reads back into the same Command bit for bit (numbers as the shortest
 * text that reads back to the same double, angles as the degrees that convert back to the same
 * radians). Returns the length, or -1 if cap is
 * too small. For the recordings of `mmsim serve --record` (codec/command_record.h). */
int codec_command_to_json(const Command *c, char *buf, size_t cap);

/* The simulator's disturbance for spec, starting at t_now + spec->delay; a gust is
 * synthesized (gust_synthesize). 0 ok, -1 with a message naming the field. */
int codec_dist_build(const DistSpec *spec, double t_now, Disturbance *out, char *err,
                     size_t errlen);

/* Wire names: "set_gains", "out_of_range", "step", "cables"...
 * NULL for values out of range. */
const char *codec_command_name(CommandType t);
const char *codec_error_name(CommandErrorCode c);
const char *codec_dist_kind_name(DistKind k);
/* the disturbance kinds by DistKind ("step" ... "gust", "csv", "wind"), NULL-terminated: a scenario's
 * (dist_json.c), codec_dist_kind_name's and the server messages' */
extern const char *const codec_dist_kinds[];
const char *codec_field_name(int bit);              /* bit index 0..FRAME_F_COUNT-1 */

#endif
