/* Private to server/room: the simulation a room runs behind one table of operations: the
 * SpatialSim of its robot (engine_spatial.c), with the planar view of a short-form scenario or
 * without. The room's clock, commands, events, end of run and bounded jobs
 * (room_tick.c) are written once against it. */
#ifndef MMSIM_ROOM_ENGINE_H
#define MMSIM_ROOM_ENGINE_H

#include "codec/command.h"
#include "codec/frame.h"
#include "room/apply.h"
#include "sim/spatial_sim.h"

/* What a reset may change besides time, kept to announce the difference (engine_changes). */
typedef struct EngineSaved {
  SpatialGains sgains[ROBOT_MAX_BODIES];
  SimResolver resolver;
  SpatialMove move;
} EngineSaved;

typedef struct EngineOps {
  void (*destroy)(void *sim);
  const char *(*error)(const void *sim);
  double (*t)(const void *sim);
  int (*failed)(const void *sim);
  long (*steps)(const void *sim);                  /* IDA steps since the last (re)start */
  double (*duration)(const void *sim);             /* s */
  double (*output_rate)(const void *sim);          /* Hz, the rows of --record-csv */
  double (*force_limit)(const void *sim);
  SimEndMode (*end_mode)(const void *sim);
  SimResolver (*resolver)(const void *sim);
  /* the trajectory_changed members of ev (the trajectory in force); 1 if it differs from
   * before's (before NULL: 1) */
  int (*traj_event)(const void *sim, const EngineSaved *before, Event *ev);
  const Disturbance *(*dists)(const void *sim, int *n);
  /* to t through the sample times of the rows within deadline (s, CLOCK_MONOTONIC): 0 arrived,
   * 1 deadline, -1 failed; smp->failed is set when writing a row failed */
  int (*advance)(void *sim, CommandSampler *smp, double t, double deadline);
  /* the rows start over at k = 0, at smp's rate (room_ssampler_restart) */
  void (*rows_start)(const void *sim, CommandSampler *smp);
  /* t = 0 keeping the definition in force, the rows started over: 0 ok, -1 failed */
  int (*restart)(void *sim, CommandSampler *smp);
  /* as room_apply_spatial (apply.h) */
  int (*apply)(void *sim, CommandSampler *smp, const Command *c, double rate_hz, const CommandLimits *lim,
               CommandApplied *out, CommandError *err);
  void (*save)(const void *sim, EngineSaved *out);
  /* the stage (spatial: the body) an applied set_gains changed */
  int (*stage_of)(const void *sim, const Command *c);
  /* gains_changed of stage (its gains now) */
  void (*gains_event)(const void *sim, int stage, Event *ev);
  /* stages whose gains differ from before (bit mask) */
  unsigned (*gains_changed)(const void *sim, const EngineSaved *before);
  int (*encode_head)(const void *sim, char *buf, size_t cap, const FrameMeta *m, unsigned fields);
  /* the definition members of hello */
  void (*hello)(const void *sim, HelloInfo *h);
  /* the get_scenario reply (command_record.h), heap; NULL with err */
  char *(*scenario_reply)(const void *sim, const char *room, const char *id_json, char *err, size_t errlen);
  int spatial;                                     /* 0 for the planar view of a short-form room */
} EngineOps;

typedef struct Engine {
  const EngineOps *ops;
  void *sim;                          /* the engine's state (a Sim; a SpatialSim and its rows), owned */
} Engine;

/* 0 and *e on a new simulation of def, or -1 with the reason in err (a robot whose state frames
 * would not fit a RoomFrame is refused). row (may be NULL): the rows of --record-csv, at the rate
 * the room's sampler sets (rows_start); 0 ok, -1 failed (then no more rows) */
int engine_spatial(Engine *e, const SpatialDef *def, int (*row)(void *user, const SpatialFrame *f), void *user,
                   char *err, size_t errlen);
/* The same for a short-form scenario (ssim_def_from_planar), with its planar view (engine_spatial.c). */
int engine_short(Engine *e, const SimDef *def, int (*row)(void *user, const SpatialFrame *f), void *user,
                 char *err, size_t errlen);

#endif
