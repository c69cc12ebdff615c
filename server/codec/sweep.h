/* Sweep specs (`mmsim sweep`, docs/sweep.md, docs/sweep.schema.json): a base scenario, grid
 * axes and Monte-Carlo variables over scenario fields named by path, expanded into runs.
 * A run's scenario is the base scenario's JSON document with the run's values written at
 * their paths, read by the normal scenario reader (codec_scenario_from_json, or
 * codec_spatial_scenario_from_json when the base scenario's robot is dim 3): every field the
 * reader knows can be swept, and new fields need nothing here. Messages name the spec field
 * (`grid["gains.macro.kq"]: no such scenario field`). JSON <-> structs only: no I/O besides
 * reading the spec and its scenario file. */
#ifndef MMSIM_CODEC_SWEEP_H
#define MMSIM_CODEC_SWEEP_H

#include <stddef.h>
#include <stdint.h>
#include <cjson/cJSON.h>
#include "codec/fields.h"
#include "sim/sim.h"
#include "sim/spatial_sim.h"

#define SWEEP_MAX_AXES 8
#define SWEEP_MAX_VARS 16
#define SWEEP_TRUNC_MASS_MIN 1e-3         /* share of a normal a "truncated" interval must hold */
#define SWEEP_MAX_PATH 128
#define SWEEP_MAX_AXIS_VALUES 100000
#define SWEEP_MAX_RUNS 10000000L
#define SWEEP_MAX_FIGURES 16
#define SWEEP_MAX_VALUE_TEXT 1024       /* characters of one grid value written as text */

typedef enum SweepSpacing { SWEEP_LIST = 0, SWEEP_LINSPACE, SWEEP_LOGSPACE } SweepSpacing;
typedef enum SweepDist { SWEEP_UNIFORM = 0, SWEEP_NORMAL, SWEEP_LOGUNIFORM, SWEEP_INT, SWEEP_LOGNORMAL } SweepDist;

/* One grid axis: the values (any JSON; numbers for linspace / logspace) set at path. */
typedef struct SweepAxis {
  char path[SWEEP_MAX_PATH];
  SweepSpacing spacing;
  int n;
  cJSON *values;                     /* array of n values, owned by the spec */
  double span[3];                    /* linspace, logspace: [a, b, n] */
} SweepAxis;

/* One Monte-Carlo variable: uniform [a, b), normal (mean a, sd b), loguniform [a, b),
 * int (a..b inclusive). */
typedef struct SweepVar {
  char path[SWEEP_MAX_PATH];
  SweepDist dist;
  double a, b;
  int truncated;                     /* normal: draws outside [lo, hi] are drawn again */
  double lo, hi;
} SweepVar;

/* A spec (sweep, tune and workspace specs) and its "scenario": a file path relative to the spec's
 * folder, or a scenario object inline. */
typedef struct SpecScenario {
  cJSON *spec;                       /* the spec document as given, owned */
  cJSON *doc;                        /* the scenario document (inline or the file's), owned */
  cJSON *full;                       /* the same with every field explicit, owned */
  int spatial;                       /* 1: read into a SpatialDef (codec_scenario_doc_is_spatial), else a SimDef */
  char dir[4096];                    /* folder that its csv "file" paths are relative to */
} SpecScenario;

typedef struct SweepSpec {
  SpecScenario sc;                   /* the spec document and its base scenario */
  int n_axes;
  SweepAxis axes[SWEEP_MAX_AXES];    /* axis 0 varies slowest */
  long samples;                      /* Monte-Carlo draws per grid point; 1 without "random" */
  uint64_t seed;
  int n_vars;
  SweepVar vars[SWEEP_MAX_VARS];
  char objective_key[64];            /* "" without an objective */
  int objective_max;                 /* 1: the best run has the largest value */
  double run_timeout_s;              /* > 0: wall-time limit per run */
  int n_figures;                     /* summary keys to draw (sweep_<key>.svg); 0: defaults */
  char figures[SWEEP_MAX_FIGURES][64];
  long n_grid, n_runs;               /* grid points, runs = n_grid * samples */
} SweepSpec;

/* Parse a spec (len bytes of JSON text) read from spec_path (a relative "scenario" file is
 * taken relative to its folder; "-" or NULL: the working directory), load the base scenario,
 * expand the axes and check every path and every grid value against the scenario reader.
 * Errors name the spec field; -1 with err, *out then holds nothing to free. */
int codec_sweep_parse(const char *text, size_t len, const char *spec_path, SweepSpec *out,
                      char *err, size_t errlen);
void codec_sweep_free(SweepSpec *s);    /* NULL-safe */

/* Grid point of run index: axis values at index / samples (axis 0 slowest). */
long codec_sweep_grid_point(const SweepSpec *s, long index);
/* The value of axis a in run index: axes[a].values' element k, k returned. */
int codec_sweep_axis_k(const SweepSpec *s, long index, int a);
/* The draw of variable v in run index: a function of (seed, index, v) only. */
double codec_sweep_draw(const SweepSpec *s, long index, int v);

/* Run index's scenario document: the base with its grid values and, with draws, its random
 * draws at their paths. NULL with err naming the run and the field; release with cJSON_Delete. */
cJSON *codec_sweep_run_doc(const SweepSpec *s, long index, int draws, char *err, size_t errlen);
/* Run index's scenario (the base with the run's values at their paths) read into def, a
 * SpatialDef when s->sc.spatial (release with codec_spatial_scenario_free), else a SimDef
 * (codec_scenario_free). def NULL: only whether the reader takes the run's grid values (its
 * random draws left out: a draw the reader refuses makes a setup_failed row, not a refusal of
 * the spec). 0, or -1 with err naming the run and the reader's message. */
int codec_sweep_run_def(const SweepSpec *s, long index, void *def, char *err, size_t errlen);

/* ---- text and reports (sweep_report.c) ------------------------------------------------------ */

/* The spec as run: spec (a sweep's, a tune's or a workspace's) with its "scenario" replaced by
 * scenario (the document, or written whole), formatted. NULL if out of memory; release with
 * free(). Two starts of a sweep or a tune ran the same spec if these are equal. */
char *codec_spec_text(const cJSON *spec, const cJSON *scenario);

/* Value k of axis a as text: a number as the shortest decimal that reads back as the same
 * double, a string as is, anything else as compact JSON; its length, or -1. As a number: 0 ok,
 * -1 if it is not one. */
int codec_sweep_axis_text(const SweepSpec *s, int a, int k, char *buf, size_t cap);
int codec_sweep_axis_number(const SweepSpec *s, int a, int k, double *v);

/* The scenario of run index with every field written (codec_scenario_to_json), formatted;
 * NULL with err. Release with free(). */
char *codec_sweep_run_scenario_text(const SweepSpec *s, long index, char *err, size_t errlen);

/* The base scenario's number at axis a's path (an array of equal numbers counts as that
 * number), for marking it in figures: 0 with *v, -1 if there is none. */
int codec_sweep_axis_base(const SweepSpec *s, int a, double *v);

/* The name of body j of a spatial sweep's robot (robot.bodies[j].name) into buf; -1 when the
 * sweep is planar or has no such body. */
int codec_sweep_body_name(const SweepSpec *s, int j, char *buf, size_t n);

/* What sweep.json reports besides the spec. */
#define SWEEP_REPORT_MAX_STATUS 16
#define SWEEP_REPORT_MAX_KEYS 128     /* the summary keys and a body-named sweep's run columns (cli/sweep.h) */
typedef struct SweepKeyStats {
  const char *key;
  long n;                            /* ok runs with a finite value */
  double min, median, max;           /* NaN when n = 0 */
} SweepKeyStats;
typedef struct SweepReport {
  int processes;
  double wall_s;                     /* of this start */
  const long *rank_runs;             /* [processes]: runs each rank did in this start */
  const double *rank_busy_s;         /* [processes]: the wall seconds of those runs */
  int n_status;
  const char *status[SWEEP_REPORT_MAX_STATUS];
  long count[SWEEP_REPORT_MAX_STATUS];
  int n_keys;
  SweepKeyStats keys[SWEEP_REPORT_MAX_KEYS];
  long best_index;                   /* -1: no objective or no ok run */
  double best_value;
} SweepReport;

/* Write sweep.json: {"spec", "runs", "grid_points", "samples", "processes", "wall_s",
 * "ranks": [{"rank", "runs", "busy_s", "busy_fraction"}] (this start's runs; busy_fraction =
 * busy_s / wall_s),
 * "counts": {status: n}, "keys": {key: {"n", "min", "median", "max"}}, "best": {"index",
 * "key", "goal", "value", "values": {path: value}} or null}. 0 ok, -1 with err. */
int codec_sweep_write_report(const SweepSpec *s, const SweepReport *r, const char *path,
                             char *err, size_t errlen);

/* ---- paths into a JSON document (sweep_path.c) ---------------------------------------------
 * A path is keys joined by '.', each optionally followed by [N] indices: "gains.macro.kp",
 * "gains.macro.kp[2]", "disturbances[0].seed", and may end in a slice [a:b], elements a .. b - 1
 * ("gains.LCM.kp[0:3]"), which a number sets all of and an array of b - a numbers one by one. */

/* Write value at path in doc. A step missing from doc is copied from full (the same document
 * with every field explicit; may be NULL); a last key missing from both is created, so that
 * the scenario reader judges it (*created = 1). A number written to an array of numbers sets
 * every element. 0 ok, -1 with err ("no such scenario field", "index 4 beyond the 3 elements"). */
int codec_path_set(cJSON *doc, const cJSON *full, const char *path, const cJSON *value,
                   int *created, char *err, size_t errlen);

/* The node at path in doc, or NULL. */
const cJSON *codec_path_get(const cJSON *doc, const char *path);

/* 0 if path is well formed (keys of [A-Za-z0-9_], indices of digits), else -1 with err. */
int codec_path_check(const char *path, char *err, size_t errlen);

/* A path's JSON Schema (the keys of grids, random variables, parameters and cases). */
#define CODEC_PATH_SCHEMA                                                                                            \
  "{\"type\": \"string\", \"pattern\": \"^[A-Za-z0-9_]+(\\\\[[0-9]+\\\\])*(\\\\.[A-Za-z0-9_]+(\\\\[[0-9]+\\\\])*)*(\\\\[[0-9]+:[0-9]+\\\\])?$\", " \
  "\"maxLength\": 127}"

/* ---- a spec's scenario (sweep_path.c) ------------------------------------------------------ */

/* The "scenario" field of a spec's table: slot a SpecScenario, ctx->user the spec's folder; the
 * scenario is probed by its form's reader (messages "scenario: <the reader's>"). */
extern const FieldHook codec_spec_scenario_hook;
/* The first fields of every spec's table: "description" (a string, not kept) and "scenario" into
 * member m of T, described by text. */
#define CODEC_SPEC_FIELDS(T, m, text)                                                                                \
  {.key = "description", .type = FT_HOOK, .hook = &fields_text_hook},                                                 \
  {.key = "scenario", .type = FT_HOOK, .off = offsetof(T, m), .flags = FIELD_REQ, .hook = &codec_spec_scenario_hook, \
   .doc = text}
void codec_spec_free(SpecScenario *sc);   /* the spec and its scenario */
/* text (len bytes) parsed and read by a spec's table t into s (zeroed first), a relative
 * scenario file taken from spec_path's folder ("-" or NULL: the working directory); sc (s's own)
 * holds the document, on error too (codec_spec_free). 0, or -1 with err naming the field. */
int codec_spec_parse(const char *text, size_t len, const char *spec_path, const FieldTable *t, void *s, SpecScenario *sc,
                     char *err, size_t errlen);
/* value (NULL: the number x) at path in doc, a copy of sc->doc (codec_path_set with sc->full):
 * 0, or -1 with codec_path_set's message and doc deleted. */
int codec_spec_put(cJSON *doc, const SpecScenario *sc, const char *path, const cJSON *value, double x, char *err,
                   size_t errlen);
/* doc (deleted here; NULL: out of memory) read by sc's form into def, or with def NULL checked
 * and, with full, written back whole into *full (the caller's to delete): 0, or -1 with the
 * reader's message. */
int codec_spec_read(const SpecScenario *sc, cJSON *doc, void *def, cJSON **full, char *err, size_t errlen);
/* The message in err after "<where>: ", where the text of the printf format fmt; returns -1. */
int codec_spec_prefix(char *err, size_t errlen, const char *fmt, ...);

#endif
