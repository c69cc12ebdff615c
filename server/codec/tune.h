/* Tune specs (`mmsim tune`, docs/tune.md, docs/tune.schema.json): a scenario, parameters named
 * by sweep paths (slices too) with bounds and a scale, an objective (a weighted sum of summary
 * keys), optional cases (the same parameters judged over several scenario variants: mean or
 * worst), constraints in the --assert syntax, and the optimizer's settings. The scenario and
 * paths go through the sweep machinery (codec/sweep.h): every field the scenario reader knows
 * can be tuned. JSON <-> structs only; summary keys are checked by the caller (cli). Prefix
 * codec_tune_. */
#ifndef MMSIM_CODEC_TUNE_H
#define MMSIM_CODEC_TUNE_H

#include <stddef.h>
#include <stdint.h>
#include <cjson/cJSON.h>
#include "codec/sweep.h"

#define TUNE_MAX_PARAMS 32
#define TUNE_MAX_TERMS 16
#define TUNE_MAX_CASES 64
#define TUNE_MAX_CONSTRAINTS 16
#define TUNE_MAX_STARTS 256
#define TUNE_MAX_EVALS 1000000L

typedef enum TuneScale { TUNE_LIN = 0, TUNE_LOG } TuneScale;
typedef enum TuneAlgorithm { TUNE_BOBYQA = 0, TUNE_SBPLX, TUNE_COBYLA, TUNE_DIRECT_L, TUNE_CRS2 } TuneAlgorithm;

typedef struct TuneParam {
  char path[SWEEP_MAX_PATH];
  double min, max;
  TuneScale scale;
} TuneParam;

typedef struct TuneTerm {
  char key[64];
  double weight;
} TuneTerm;

typedef struct TuneSpec {
  SpecScenario sc;                   /* the tune spec as given and its scenario */
  int n_params;
  TuneParam params[TUNE_MAX_PARAMS];
  int n_terms;
  TuneTerm terms[TUNE_MAX_TERMS];    /* objective: minimize sum weight * key */
  int minimize_map;                  /* 0: the objective was one key (weight 1), 1: {KEY: weight} */
  int n_cases;                       /* 0: the scenario alone */
  const cJSON *cases[TUNE_MAX_CASES];    /* n_cases objects {PATH: value}, owned by spec */
  int cases_worst;                   /* 1: the worst case's objective, 0: the mean */
  int n_constraints;
  char constraints[TUNE_MAX_CONSTRAINTS][160];
  TuneAlgorithm algorithm;
  long max_evals;                    /* in all, split over the starts */
  int starts;
  uint64_t seed;
  double run_timeout_s;              /* > 0: wall-time limit per run */
} TuneSpec;

/* Parse a spec read from spec_path (a relative scenario file is taken relative to its folder),
 * load the scenario and check every path (at min and max, in every case) against the scenario
 * reader. Errors name the spec field ("parameters[\"gains.LCM.kq\"]: no such scenario field");
 * -1 with err, *out then holds nothing to free. */
int codec_tune_parse(const char *text, size_t len, const char *spec_path, TuneSpec *out, char *err, size_t errlen);
void codec_tune_free(TuneSpec *s);

/* The scenario document with values (n_params; NULL: the scenario's own) at their paths, for
 * case c (-1: no case). NULL with err. Release with cJSON_Delete. */
cJSON *codec_tune_doc(const TuneSpec *s, const double *values, int c, char *err, size_t errlen);
/* It read into def: a SpatialDef (release with codec_spatial_scenario_free) when s->sc.spatial,
 * else a SimDef (codec_scenario_free); -1 with err. */
int codec_tune_def(const TuneSpec *s, const double *values, int c, void *def, char *err, size_t errlen);

/* The wire names: "bobyqa", "lin"... */
const char *codec_tune_algorithm_name(TuneAlgorithm a);

#endif
