/* A room: one simulation with its own clock (real time or lock-step), pause state, time
 * scale, command queue, events, end-of-run behaviour, recording and failure state. The
 * network layer hosts rooms and moves bytes; `mmsim run --replay` drives the same command
 * application (room/apply.h). No libwebsockets here: a room reaches its clients only through
 * the RoomHost callbacks, and clients are opaque pointers to it.
 *
 * Bounded work: nothing a room does runs past the deadline it is given (wall clock,
 * CLOCK_MONOTONIC seconds). A long step continues over later calls as a job, with the
 * commands after it waiting in order; the state frames show its progress. */
#ifndef MMSIM_ROOM_H
#define MMSIM_ROOM_H

#include <stddef.h>
#include <stdint.h>
#include "codec/command.h"
#include "codec/frame.h"
#include "sim/sim.h"

#define ROOM_ID_MAX 32               /* bytes of a room id, NUL included */
#define ROOM_NAME_MAX 64             /* bytes of a room name, NUL included */
#define ROOM_QUEUE 64                /* commands waiting in one room */
#define ROOM_CACHE (FRAME_F_ALL + 1)  /* encoded state frames kept: one slot per field set */
#define ROOM_FRAME_BYTES (FRAME_MSG_MAX - FRAME_TAIL_MAX)   /* an encoded state frame, planar or spatial */

typedef enum RoomClock { ROOM_REALTIME = 0, ROOM_LOCKSTEP = 1 } RoomClock;

typedef struct Room Room;

/* How a room reaches its clients; implemented by the host (server/net). client is the opaque
 * pointer given to room_command. */
typedef struct RoomHost {
  void *user;
  /* a message to every client of the room */
  void (*broadcast)(void *user, Room *r, const char *text, size_t len);
  /* a message to one client */
  void (*reply)(void *user, void *client, const char *text, size_t len);
  /* the state frame now, to one client, completing a lock-step step (id_json may be NULL) */
  void (*state)(void *user, Room *r, void *client, const char *id_json);
  /* a client-local command (subscribe, ping, get_state, auth) that waited behind the same
   * client's earlier commands, so that its reply comes in order: handle it now */
  void (*local)(void *user, Room *r, void *client, const Command *c);
} RoomHost;

/* Counters a room adds to (shared by all the rooms of a server; /metrics). */
typedef struct RoomStats {
  uint64_t commands_accepted;         /* acked */
  uint64_t commands_rejected[24];     /* by CommandErrorCode */
  uint64_t messages_sent;             /* events, acks and errors sent to clients */
  uint64_t overruns;                  /* ticks that dropped lag */
  uint64_t solver_steps;              /* IDA steps, across resets */
  uint64_t solver_failures;
  uint64_t record_errors[2];          /* failed writes: [0] --record, [1] the csv rows */
  uint64_t jobs_continued;            /* ticks on which a long step went on */
  uint64_t frames_encoded;            /* state frame heads encoded (at most one per field set
                                         and tick) */
} RoomStats;

typedef struct RoomConfig {
  char id[ROOM_ID_MAX];               /* "main", "r2", ... */
  char name[ROOM_NAME_MAX];           /* free text; "" = the id */
  RoomClock clock;
  int no_end;                         /* 1: the run never ends (create_room's duration 0) */
  double rate_hz;                     /* default frame rate of the server (a step's `n` without
                                         a client rate) */
  double time_scale;                  /* realtime: sim s per wall s, 0 = as fast as possible */
  const char *record_path;            /* JSON Lines of the room (command_record.h); NULL = none.
                                         The room then runs the canonical definition. */
  /* a row of the states at k / output_rate (room/apply.h); NULL = none. 0, or -1 when
   * writing failed (reported, and no more rows are handed over). */
  int (*scsv_row)(void *user, const SpatialFrame *f);
  void *scsv_user;
  RoomStats *stats;                   /* where to count; borrowed */
} RoomConfig;

/* An encoded state frame: `{"type":"state",...` without its per-client tail. */
typedef struct RoomFrame {
  unsigned fields;
  uint64_t seq;                       /* 0 = empty */
  int len;                            /* < 0: did not fit */
  char buf[ROOM_FRAME_BYTES];
} RoomFrame;

/* The clocks rooms and their host share (s): monotonic, and wall (the frames' wall_time). */
double room_mono(void);
double room_wall(void);

/* A room on a short-form scenario def (params; copied, with a recording the canonical definition
 * of def) on the generic model (ssim_def_from_planar), its hello, events, get_scenario reply and
 * frames in the short form's shape (engine_short). NULL with the reason in err (a bad definition,
 * a recording that cannot be opened). now: CLOCK_MONOTONIC s. */
Room *room_create(const RoomConfig *cfg, const SimDef *def, const RoomHost *host, double now,
                  char *err, size_t errlen);
/* A room on a body-named scenario (any robot file; copied, canonical when recorded): the same
 * clocks, commands, events, end of run and recording, with the commands' generic meanings
 * (protocol/README.md, "Spatial rooms"). */
Room *room_create_spatial(const RoomConfig *cfg, const SpatialDef *def, const RoomHost *host, double now,
                          char *err, size_t errlen);
/* Ends the recording (its end line) and frees the room. NULL-safe. */
void room_destroy(Room *r);

/* A command from client (its id, its frame rate for a step's `n`). A realtime room queues it
 * for its next tick; a lock-step room applies it now if the deadline (s, CLOCK_MONOTONIC) has
 * not passed (a longer step goes on in room_tick), else at its next tick. Commands after one
 * still waiting wait too, in arrival order; with ROOM_QUEUE waiting it is refused
 * (rate_limited). The client must be allowed to send it (the host checks the token).
 * Client-local commands go here only while room_busy_for(). */
void room_command(Room *r, void *client, int client_id, double rate_hz, const Command *c, double now,
                  double deadline);
/* 1 while client has a command waiting or in progress in r */
int room_busy_for(const Room *r, const void *client);
/* client has gone: its waiting commands are still applied, their replies dropped */
void room_forget(Room *r, const void *client);

/* The heartbeat: continue a long step, apply waiting commands, advance a realtime room to the
 * wall clock, report what changed as events; all within deadline (s, CLOCK_MONOTONIC).
 * Returns 1 if the state changed (a new frame is worth sending). */
int room_tick(Room *r, double now, double deadline);

/* The latest state encoded for fields (a FRAME_F_* mask), and the frame's seq: encoded at most
 * once per field set and tick, however many sets the clients ask for. */
const RoomFrame *room_frame(Room *r, unsigned fields);
uint64_t room_seq(const Room *r);

/* hello for a new client of the room; length or -1 */
int room_hello(Room *r, char *buf, size_t cap, const char *server, int client_id);
/* the reply to get_scenario (codec_encode_scenario_reply: the definition in force now) in a heap
 * string (free()), or NULL with the reason in err; id_json may be NULL */
char *room_scenario_reply(const Room *r, const char *id_json, char *err, size_t errlen);

/* Clients in the room (the host counts joins and leaves); wall s since it had none. */
void room_clients_changed(Room *r, int clients, double now);
double room_idle_s(const Room *r, double now);

/* An event the host announces in this room (room_closing, ...): encoded and broadcast. */
void room_broadcast_event(Room *r, const Event *e);

/* what GET /rooms and list_rooms tell about it; borrowed strings, valid until the next tick */
RoomSummary room_info(const Room *r);
/* the heartbeat's rate, Hz (bounds an as-fast-as-possible room's advance per tick) */
void room_set_tick_hz(Room *r, double hz);
const char *room_id(const Room *r);
RoomClock room_clock(const Room *r);
double room_t(const Room *r);            /* s, the simulation's time */
int room_failed(const Room *r);          /* 1 after a solver failure */
const CommandLimits *room_limits(const Room *r);
double room_time_scale(const Room *r);
int room_paused(const Room *r);
double room_rtf(const Room *r);
int room_recording(const Room *r);     /* 0 off, 1 ok, -1 failed */
const char *room_clock_name(RoomClock c);

#endif
