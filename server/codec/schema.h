/* The JSON Schemas of the documents, generated from their field tables (codec/fields.h):
 * `mmsim schema NAME` prints one, and test_schemas proves the shipped files (docs/, protocol/)
 * equal them. */
#ifndef MMSIM_CODEC_SCHEMA_H
#define MMSIM_CODEC_SCHEMA_H

#include <cjson/cJSON.h>
#include "codec/fields.h"

extern const FieldTable codec_robot_table;       /* robot_json.c */
extern const FieldTable codec_workspace_table;   /* workspace_json.c */
extern const FieldTable codec_tune_table;        /* tune_json.c */
extern const FieldTable codec_sweep_table;       /* sweep_json.c */
extern const FieldTable codec_scenario_table;    /* spatial_scenario_json.c: the body-named form */
extern const FieldTable codec_short_scenario_table;   /* scenario_json.c: the short form */
extern const FieldTable codec_robot_drag_table, codec_robot_winch_table;   /* robot_json.c: a body's drag, a winch */
/* command_traj.c: a body-named waypoint {t, bodies} (set_trajectory's, a scenario's trajectory.waypoints);
 * controller_json.c: a controller {law, ...} of the generic model (a scenario's, set_controller's) */
extern const FieldTable codec_body_waypoint_table, codec_spatial_controller_table;
/* the server's messages (message_schema.c, message_hello.c): declared for their schemas; frame_json.c
 * writes them (tests/unit/test_message_schemas.c proves the two agree) */
extern const FieldTable codec_state_msg, codec_hello_msg, codec_event_msg, codec_ack_msg, codec_error_msg,
    codec_rooms_msg, codec_scenario_msg;
/* the event names in EventKind order (codec/frame.h), NULL-terminated */
extern const char *const codec_event_names[];

typedef struct CodecSchema {
  const char *name;         /* `mmsim schema NAME` */
  const char *file;         /* the shipped file, from the repository's root */
  const char *id, *title;
  const FieldTable *table;  /* a document's; NULL for a client message */
  int command;              /* 1 + the CommandType of a client message (codec/command.h); 0 for a document */
  int message;              /* 1: a server message (its numbers written exactly, as a client message's) */
} CodecSchema;

/* Every document with a table, in a fixed order; *n their count. */
const CodecSchema *codec_schemas(int *n);
/* The schema of the document called name; NULL if there is none (or out of memory). */
cJSON *codec_schema(const char *name);

#endif
