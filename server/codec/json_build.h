/* What the scenario tables share (scenario_json.c, spatial_scenario_json.c, dist_json.c), and the
 * writers of the JSON their hooks emit beside the tables (named arrays, objects keyed by body names). */
#ifndef MMSIM_CODEC_JSON_BUILD_H
#define MMSIM_CODEC_JSON_BUILD_H

#include <cjson/cJSON.h>
#include <stddef.h>
#include "codec/fields.h"
#include "sim/sim.h"
#include "model/spatial.h"

/* A writer's named array: n rows of m numbers, or n numbers (m = 0), row-major at v. */
typedef struct CodecArray {
  const char *key;
  const double *v;
  int n, m;
} CodecArray;
/* obj with the n arrays of a added in order (codec_rows for rows); NULL (obj deleted) if out of memory */
cJSON *codec_arrays(cJSON *obj, const CodecArray *a, int n);

/* The run keys both scenario forms have (docs/scenario.md), in the field tables of SimDef and
 * SpatialDef, whose tails from resolver on are laid out alike: resolver, solver {rtol, atol,
 * max_step, max_steps}, duration, output_rate, end, force_limit. Their defaults are
 * sim_default_def()'s. */
extern const FieldTable codec_solver_table;
extern const char *const codec_run_resolvers[], *const codec_run_ends[];
#define CODEC_RESOLVER_FIELD(T) \
  {.key = "resolver", .type = FT_ENUM, .off = offsetof(T, resolver), .names = codec_run_resolvers, \
   .doc = "the tension resolver: the pseudo-inverse, or the LP of feasible tensions"}
#define CODEC_RUN_FIELDS(T)                                                                                          \
  {.key = "solver", .type = FT_OBJ, .off = offsetof(T, rtol), .sub = &codec_solver_table},                           \
  {.key = "duration", .type = FT_NUM, .off = offsetof(T, duration), .def = 15, .unit = "s"},                         \
  {.key = "output_rate", .type = FT_NUM, .off = offsetof(T, output_rate), .def = 100, .unit = "Hz"},                 \
  {.key = "end", .type = FT_ENUM, .off = offsetof(T, end_mode), .names = codec_run_ends, .def = SIM_END_RESTART,   \
   .doc = "what a realtime room does at the end of the run"},                                                        \
  {.key = "force_limit", .type = FT_NUM, .off = offsetof(T, force_limit), .def = 1e5, .unit = "N",                   \
   .doc = "bound on any disturbance a client injects"}

/* what a scenario table's hooks share (FieldsCtx.user): the folder csv and robot files are
 * relative to, and the document (the disturbance while one is read: dist_json.c) */
typedef struct CodecScenarioUser {
  const char *base_dir;
  const cJSON *doc;
} CodecScenarioUser;
/* "disturbances": n_dist and dist[] of SimDef or SpatialDef (dist_json.c) */
extern const FieldHook codec_dists_hook;
extern const FieldTable codec_dist_table;   /* one disturbance, for the schema */
#define CODEC_DISTS_FIELD(T) \
  {.key = "disturbances", .type = FT_HOOK, .off = offsetof(T, n_dist), .hook = &codec_dists_hook, .sub = &codec_dist_table, \
   .n = SIM_MAX_DIST}
/* the csv rows of the disturbances at def + off (n_dist, dist[] of SimDef or SpatialDef) freed,
 * none left; NULL-safe */
void codec_dists_free(void *def, size_t off);
/* "name": a string of at most 63 characters (absent: the struct's) */
extern const FieldHook codec_name_hook;

/* the index of r's body of that name, or -1 */
int codec_body_index(const Robot *r, const char *name);

/* err = prefix + msg with msg's leading field renamed by the first entry of table (NULL-ended)
 * that matches it: sim/ names struct fields, the user wrote JSON paths. Returns -1. */
typedef struct CodecRename {
  const char *from, *to;
} CodecRename;
int codec_renamed(char *err, size_t errlen, const char *prefix, const CodecRename *table, const char *msg);

#endif
