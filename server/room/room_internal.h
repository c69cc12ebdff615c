/* Private to server/room: the room structure shared by room.c (life, queries, frames, hello),
 * room_tick.c (clock, commands, events, end of run, the bounded jobs) and room_record.c (the
 * room's recording). */
#ifndef MMSIM_ROOM_INTERNAL_H
#define MMSIM_ROOM_INTERNAL_H

#include <limits.h>
#include <stdio.h>
#include "room/room.h"
#include "room/apply.h"
#include "room/engine.h"

enum { ROOM_PAUSE_COMMAND = 0, ROOM_PAUSE_FAILURE = 1, ROOM_PAUSE_END = 2 };

/* A command waiting in the room. */
typedef struct RoomQueued {
  Command cmd;
  void *client;                     /* NULL once that client has gone */
  int client_id;
  double rate_hz;                   /* the client's frame rate (a step's n) */
} RoomQueued;

/* A step that takes longer than one slice of wall time: continued on later ticks. */
typedef struct RoomJob {
  int active;
  RoomQueued q;                     /* the step and who asked */
  double t0, target;                /* s */
  double progress_mono;             /* when progress was last announced */
} RoomJob;

struct Room {
  RoomConfig cfg;
  RoomHost host;
  RoomStats *st;
  RoomStats own_stats;              /* when the config gave none */
  Engine eng;                       /* its simulation, planar or spatial */
  CommandLimits lim;

  /* clock: sim time = anchor_sim + time_scale * (mono - anchor_mono) while running */
  double anchor_mono, anchor_sim;
  double time_scale;
  int paused;
  int pause_cause;                  /* why paused: ROOM_PAUSE_* */
  int past_end;                     /* held at the end and resumed: no end check until reset */
  int at_end;                       /* reached the end: restart or hold at the next tick */
  int ended;                        /* lock-step: stepped to the end; steps refused */
  int lap;                          /* runs completed (end of run) */
  double rtf, rtf_mono, rtf_sim;    /* measured real-time factor and its window start */
  double sim_run;                   /* s of simulated time advanced while running, ever */
  double tick_hz;                   /* the host's heartbeat rate (room_tick's caller) */
  long steps_seen;                  /* the engine's steps already in st->solver_steps */
  int changed;                      /* lock-step: the state changed since the last frame */

  FrameMeta meta;
  RoomFrame *cache[ROOM_CACHE];      /* by field set; allocated on first use */
  RoomFrame cache_spare;            /* when that allocation fails: encoded on every call */

  RoomQueued *queue;                /* ROOM_QUEUE, ring */
  int q_head, q_len;
  RoomJob job;

  unsigned char dist_phase[SIM_MAX_DIST];   /* 0 not started, 1 active, 2 ended */
  int dist_n;

  int clients;
  double idle_since;                /* mono s when the last client left */

  /* recording */
  FILE *rec;
  char rec_path[PATH_MAX];
  int rec_failed;
  CommandSampler sampler;

  char *scratch;                    /* FRAME_MSG_MAX, for building messages */
};

/* the simulation's state, through its engine */
static inline double eng_t(const Room *r) { return r->eng.ops->t(r->eng.sim); }
static inline int eng_failed(const Room *r) { return r->eng.ops->failed(r->eng.sim); }
static inline long eng_steps(const Room *r) { return r->eng.ops->steps(r->eng.sim); }
static inline const char *eng_error(const Room *r) { return r->eng.ops->error(r->eng.sim); }
/* the run's length; 0 = it never ends */
static inline double eng_duration(const Room *r) {
  return r->cfg.no_end ? 0.0 : r->eng.ops->duration(r->eng.sim);
}
static inline SimEndMode eng_end_mode(const Room *r) { return r->eng.ops->end_mode(r->eng.sim); }

/* room_tick.c */
void room_start_clock(Room *r, double now);
void room_count_steps(Room *r);

/* room_record.c: each is a no-op without a recording and after a write failed */
/* the recording starts with the scenario line of the room's running definition (which
 * room_create made canonical: codec_record_scenario) */
int room_record_open(Room *r, const char *path, const char *scenario_line, char *err, size_t errlen);
void room_record_command(Room *r, double t, const Command *c);
void room_record_restart(Room *r, double t);
void room_record_failure(Room *r, double t, const char *message);
void room_record_close(Room *r, double t);
void room_record_csv_failed(Room *r);

#endif
