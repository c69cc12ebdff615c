/* The recording of a server session, JSON Lines (protocol/README.md, "Recording"), written by
 * `mmsim serve --record FILE` and read by `mmsim run --replay FILE`:
 *   {"type":"scenario","scenario":{...}}                       line 1: codec_scenario_to_json
 *                                                              (a spatial room's: codec_spatial_scenario_to_json)
 *   {"type":"command","t":T,"command":{...}}                   an accepted command, at sim time T
 *   {"type":"command","t":T,"command":{"type":"reset"},"source":"end_of_run"}
 *   {"type":"restart","t":T}                                   end of run: back to t = 0 keeping
 *                                                              the gains, resolver, trajectory and
 *                                                              disturbances in force (sim_restart)
 *   {"type":"failure","t":T,"message":"..."}                   the solver failed; T = last good state
 *   {"type":"end","t":T}                                       the server stopped
 * Times are written with %.17g and commands with codec_command_to_json, so a replay applies
 * exactly the same commands at exactly the same times. Pure: text in, text out. */
#ifndef MMSIM_COMMAND_RECORD_H
#define MMSIM_COMMAND_RECORD_H

#include <stddef.h>
#include "codec/command.h"
#include "sim/sim.h"

typedef enum RecordKind { REC_SCENARIO, REC_COMMAND, REC_RESTART, REC_FAILURE, REC_END } RecordKind;

typedef struct RecordLine {
  RecordKind kind;
  double t;                           /* s; command, failure, end */
  char message[512];                  /* failure: the solver's message (cut to fit) */
  Command cmd;                        /* command */
  int end_of_run;                     /* command: "source":"end_of_run" (the server's own reset) */
  int spatial;                        /* scenario: the body-named form, read into *sdef */
} RecordLine;

/* The scenario line of def (with its newline) in a heap string (release with free()), and in
 * *canon the definition a replay reads back from it: def and canon are SimDefs (spatial 0:
 * codec_scenario_to_json) or SpatialDefs (spatial 1: codec_spatial_scenario_to_json, the robot
 * inline). The server must run *canon, not def: the printed numbers round-trip to within an ulp
 * only, and both sides must start from the same bits. *canon owns its csv rows
 * (codec_scenario_free, codec_spatial_scenario_free). NULL with err on failure. */
char *codec_record_scenario(const void *def, int spatial, void *canon, char *err, size_t errlen);

/* The reply to get_scenario (protocol/README.md): {"type":"scenario","id":...,"room":ROOM,
 * "t":T,"scenario":{...}} with def (a SimDef, or with spatial a SpatialDef) written as
 * codec_scenario_to_json (codec_spatial_scenario_to_json: the robot inline) writes it and every
 * number as the shortest text that reads back to the same double, so the scenario parses back to
 * def bit for bit; in a heap string (free()); id_json (the id as JSON text) may be NULL. NULL with
 * err on failure. */
char *codec_encode_scenario_reply(const void *def, int spatial, const char *room, double t, const char *id_json, char *err,
                                  size_t errlen);

/* One line each, with the newline, into buf; the length, or -1 if cap is too small.
 * end_of_run marks the server's own reset at the end of a run. */
int codec_record_command(char *buf, size_t cap, double t, const Command *c, int end_of_run);
int codec_record_failure(char *buf, size_t cap, double t, const char *message);
int codec_record_end(char *buf, size_t cap, double t);
int codec_record_restart(char *buf, size_t cap, double t);

/* Read one line (len bytes, no newline needed). A scenario line fills *def, or *sdef when it is
 * the body-named form and sdef is not NULL (then out->spatial = 1; with def NULL, always *sdef),
 * which then owns its csv rows (codec_scenario_free, codec_spatial_scenario_free; both NULL: a
 * scenario line is an error); commands are checked against lim. 0 ok, -1 with err naming the
 * member (and *def, *sdef untouched). */
int codec_record_parse(const char *line, size_t len, const CommandLimits *lim, RecordLine *out,
                       SimDef *def, SpatialDef *sdef, char *err, size_t errlen);

#endif
