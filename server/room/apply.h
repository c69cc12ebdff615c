/* A parsed Command applied to the simulator, and its sampled advance: the part of a command that
 * changes the simulation, shared by the rooms of the server (room.h) and the headless replay of a
 * recording (`mmsim run --replay`), so that both change the simulation the same way, bit for bit.
 * Depends only on sim/ and codec/; no I/O, no allocation.
 *
 * Rows: a SpatialSampler hands the state to a row callback at the sample times k / rate_hz
 * (k = 0, 1, ...) as the simulation arrives at them, before any command applied at that same
 * time; after a reset the rows start over at k = 0. Because the simulator's solution does not
 * depend on where it is sampled (spatial_sim.h), the rows depend only on the commands and the
 * times they took effect, not on how the caller chopped the advance into calls. */
#ifndef MMSIM_ROOM_APPLY_H
#define MMSIM_ROOM_APPLY_H

#include "codec/command.h"
#include "codec/command_record.h"
#include "sim/spatial_sim.h"

/* What a room asks of the rows of --record-csv (its engine samples them): their rate
 * (0 = none) and whether writing them failed. */
typedef struct CommandSampler {
  double rate_hz;
  int failed;
} CommandSampler;

/* What applying a command did, for the events that announce it. */
typedef struct CommandApplied {
  double t;                           /* s, the sim time at which it took effect */
  double dist_start;                  /* disturbance: its absolute start (s) */
  double step_dt;                     /* step: s actually advanced */
  int advance_failed;                 /* step: the solver failed on the way */
  int reset_failed;                   /* reset: the initial state could not be set up */
} CommandApplied;

/* The step length of c (CMD_STEP): n frame periods at rate_hz, or dt, capped at
 * lim->step_dt_max. */
double room_step_dt(const Command *c, double rate_hz, const CommandLimits *lim);

/* ---- apply_spatial.c --------------------------------------------------------------------- */

/* Rows of a run at k / rate_hz (see above). */
typedef struct SpatialSampler {
  double rate_hz;                     /* 0 = no rows */
  long next_k;
  int (*row)(void *user, const SpatialFrame *f);   /* 0 ok, -1: failed is set */
  void *user;
  int failed;
} SpatialSampler;

/* Start the rows over at k = 0 (at creation and after a reset: the sim is at t = 0), handing
 * over row 0 now. NULL-safe. */
void room_ssampler_restart(SpatialSampler *smp, const SpatialSim *sim);
/* ssim_advance_until(sim, t, deadline), stopping at every sample time on the way (t included) to
 * hand the row over; smp may be NULL. 1 when the deadline (s, CLOCK_MONOTONIC) passed first:
 * called again with the same t it goes on where it stopped, with the same rows and solution as
 * one uninterrupted call; 0 at t, -1 on solver failure (ssim_error). */
int room_ssampler_advance_until(SpatialSampler *smp, SpatialSim *sim, double t, double deadline);

/* The body a set_gains names in robot r (stage macro = body 0, micro = body 1, or body by name),
 * or -1 with err (bad_field, body or stage). */
/* 0 if the trajectory_changed event of mv (robot r) fits in one message, else -1 and *e
 * (out_of_range, "waypoints") */
int room_traj_fits(const SpatialMove *mv, const Robot *r, CommandError *e);
int room_spatial_gains_body(const Robot *r, const Command *c, CommandError *err);

/* Apply c to sim at its current time: set_gains, disturbance, clear_disturbances, reset, step
 * (advancing through smp, rate_hz = the sender's frame rate for `n`), set_trajectory (the
 * body-named form, relative times made absolute), set_resolver and set_controller. pause,
 * resume and set_time_scale do not change the simulation itself (the caller keeps the clock) and
 * return 0 doing nothing; subscribe, get_state, ping and auth are not for this function
 * (CERR_INTERNAL). 0 = applied (*out says how); -1 = refused, with err (its code, the field and
 * a message naming the reason) and the simulation unchanged, except a step or reset whose
 * solver failed (out->advance_failed / reset_failed; ssim_error says why). */
int room_apply_spatial(SpatialSim *sim, SpatialSampler *smp, const Command *c, double rate_hz,
                       const CommandLimits *lim, CommandApplied *out, CommandError *err);

/* As room_apply_spatial in a room of a short-form scenario (docs/scenario.md, "Short form";
 * ssim_def_from_planar): the commands' planar forms translated first, set_gains by stage with 3
 * gains (x, y, angle) into the generic rows x, y and about z, set_trajectory with macro / micro
 * poses into the waypoints of bodies 0 and 1; set_controller unsupported (the short form has no
 * law). The body-named forms mean what they mean in any room. */
int room_apply_short(SpatialSim *sim, SpatialSampler *smp, const Command *c, double rate_hz,
                     const CommandLimits *lim, CommandApplied *out, CommandError *err);

/* One line of a recording (command_record.h) replayed on sim: advance to its time, then apply its
 * command (rate_hz for a step's `n`; short_form: by room_apply_short) or restart the run.
 * Scenario, failure and end lines only advance. 0 ok; -1 when the command failed on replay (err
 * says why) or the restart failed (ssim_error). `mmsim run --replay` and tests use it. */
int room_replay_line_spatial(SpatialSim *sim, SpatialSampler *smp, const RecordLine *rl, double rate_hz,
                             const CommandLimits *lim, int short_form, CommandError *err);

#endif
