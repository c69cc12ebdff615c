/* `mmsim sweep SPEC.json --out DIR [--resume]`: parameter sweeps and Monte-Carlo runs of a
 * scenario (docs/sweep.md), in one process or on the ranks of `mpirun`, on the sweep engine
 * (cli/sweep_engine.h: rank 0 hands out run indices, journals each finished row in
 * DIR/sweep.journal); at the end rank 0 writes sweep.csv in index order, sweep.json and the
 * figures. Every run goes through srunner_run (a short-form scenario translated first), the code
 * path of `mmsim run`. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/runner.h"
#include "cli/spatial_runner.h"
#include "cli/sweep.h"
#include "cli/sweep_engine.h"
#include "codec/codec.h"
#include "codec/sweep.h"

#include <assert.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

static const char usage_text[] =
  "usage: mmsim sweep SPEC.json --out DIR [--resume]\n"
  "       mpirun -n N mmsim sweep SPEC.json --out DIR [--resume]\n"
  "       mmsim sweep SPEC.json --scenario-of INDEX\n"
  "Run a scenario over a grid of field values and Monte-Carlo draws (docs/sweep.md).\n\n"
  "  --out DIR          where the outputs go (created if missing)\n"
  "  --resume           finish the sweep DIR holds (after a kill): redo only the runs its\n"
  "                     journal lacks; the spec must be the one it started with\n"
  "  --scenario-of I    do not run: print the scenario of run I (JSON, every field written),\n"
  "                     for `mmsim run --scenario` on that run alone\n\n"
  "outputs in DIR:\n"
  "  sweep.csv          one row per run in index order: index, the swept values, status,\n"
  "                     message, every summary key of `mmsim run` (a body-named sweep:\n"
  "                     every body's run keys too, bodies.pos_err_max_mm[2]), wall_s\n"
  "  sweep.json         the spec as run, counts by status, min/median/max per key, best run\n"
  "  sweep_<key>.svg    heat map (2-D grid), lines (1-D grid) or histogram (Monte-Carlo)\n"
  "  sweep.journal      the rows in the order they finished (what --resume reads)\n\n"
  "Under mpirun every rank runs scenarios; rank 0 also writes the outputs. Without mpirun\n"
  "the sweep runs in one process and MPI is not initialized. As root, Open MPI needs\n"
  "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (or mpirun --allow-run-as-root).\n\n"
  "exit status: 0 ok (failed runs are rows, not errors), 1 an output could not be written,\n"
  "  2 bad usage or a bad spec (the message names the field).\n";

typedef struct SweepOpts {
  CliSpecArgs a;                    /* SPEC, --out, --resume */
  long scenario_of;                 /* -1 when not given */
} SweepOpts;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 0 ok, 1 --help, 2 bad usage (printed) */
static int parse_args(int argc, char **argv, SweepOpts *o) {
  memset(o, 0, sizeof *o);
  o->scenario_of = -1;
  for (int i = 1; i < argc; i++) {
    const char *v = NULL;
    int r;
    if ((r = cli_option_value(argc, argv, &i, "--scenario-of", &v)) != 0) {
      char *end;
      if (r < 0) return fprintf(stderr, "mmsim sweep: --scenario-of needs a value\n"), 2;
      errno = 0;
      o->scenario_of = strtol(v, &end, 10);
      if (end == v || *end || errno || o->scenario_of < 0) {
        fprintf(stderr, "mmsim sweep: --scenario-of: expected a run index >= 0 (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if ((r = cli_spec_arg("sweep", usage_text, 0, argc, argv, &i, &o->a))) return r;
  }
  return cli_spec_args_done("sweep", &o->a, o->scenario_of < 0);
}

typedef struct SweepLoad {
  const SweepOpts *o;
  SweepSpec *s;
} SweepLoad;

/* sweep_engine_start's parse: the spec, its summary keys, and every run's scenario through the
 * reader; 0 ok, 2 (err) */

/* 0 if key (spec field where) names a column of the sweep (cli/sweep.h): a summary key, or in a
 * body-named sweep a run key's entry of a body ("bodies.pos_err_max_mm[2]"); else 1 with err */
static int column_refused(const SweepSpec *s, const char *spec, const char *where, const char *key, char *err,
                          size_t errlen) {
  SweepColumns c;
  sweep_columns(s, &c);
  if (sweep_column_find(&c, key) >= 0) return 0;
  if (!c.nb) snprintf(err, errlen, "%s: %s: '%s' is not a summary key (see mmsim run --help)", spec, where, key);
  else
    snprintf(err, errlen,
             "%s: %s: '%s' is not a summary key, nor a run key's entry KEY[I] of one of the base robot's %d bodies "
             "(bodies.pos_err_max_mm[0] .. bodies.pos_err_max_mm[%d], ...; see mmsim run --help)",
             spec, where, key, c.nb, c.nb - 1);
  return 1;
}
static int load_spec(void *user, const char *text, size_t len, char *err, size_t errlen) {
  const SweepOpts *o = ((SweepLoad *)user)->o;
  SweepSpec *s = ((SweepLoad *)user)->s;
  char msg[1024];
  int rc = codec_sweep_parse(text, len, o->a.spec, s, msg, sizeof msg);
  if (rc) {
    snprintf(err, errlen, "%s: %s", o->a.spec, msg);
    return 2;
  }
  if (s->objective_key[0] && column_refused(s, o->a.spec, "objective.key", s->objective_key, err, errlen)) goto fail;
  for (int f = 0; f < s->n_figures; f++) {
    char where[32];
    snprintf(where, sizeof where, "figures[%d]", f);
    if (column_refused(s, o->a.spec, where, s->figures[f], err, errlen)) goto fail;
  }
  if (o->scenario_of >= s->n_runs) {
    snprintf(err, errlen, "--scenario-of %ld: the sweep has runs 0..%ld", o->scenario_of, s->n_runs - 1);
    goto fail;
  }
  /* grid combinations the reader refuses: errors before any run starts (draws: rows) */
  for (long i = 0; i < s->n_runs; i += s->samples)
    if (codec_sweep_run_def(s, i, NULL, msg, sizeof msg)) {
      snprintf(err, errlen, "%s: %s", o->a.spec, msg);
      goto fail;
    }
  return 0;
fail:
  codec_sweep_free(s);
  return 2;
}

/* ---- one run ----------------------------------------------------------------------------- */

/* run index's summary through srunner_run (a short-form scenario translated at load, as mmsim run
 * does); its status name */
static const char *run_one(const SweepSpec *s, long index, SweepManager *m, Summary *sum) {
  char err[1024];
  SimDef def;
  SpatialDef *sdef = calloc(1, sizeof *sdef);
  if (!sdef || (s->sc.spatial ? codec_sweep_run_def(s, index, sdef, err, sizeof err)
                              : codec_sweep_run_def(s, index, &def, err, sizeof err) ||
                                    srunner_def_of_short(&def, sdef, err, sizeof err))) {
    /* grid values are checked before the start: a random draw the reader refuses, or out of memory */
    summary_init(sum, "");
    snprintf(sum->message, sizeof sum->message, "%.511s", sdef ? err : "out of memory");
    codec_spatial_scenario_free(sdef);
    free(sdef);
    return "setup_failed";
  }
  SrunnerHooks h = {.progress = sweep_engine_serve, .user = m, .wall_limit_s = s->run_timeout_s};
  const char *status = runner_status_name(srunner_run(sdef, &h, sum));
  codec_spatial_scenario_free(sdef);
  free(sdef);
  return status;
}

/* what the engine's callbacks are given: the spec and its columns, found once */
typedef struct SweepRun {
  const SweepSpec *s;
  SweepColumns cols;
} SweepRun;

/* run index into its CSV row (the engine's compute); its length */
static int compute_row(void *user, long index, SweepManager *m, char *row, size_t cap) {
  const SweepRun *r = user;
  const SweepSpec *s = r->s;
  Summary sum;
  double t0 = now_s();
  const char *status = run_one(s, index, m, &sum);
  int len = sweep_csv_row(s, &r->cols, index, status, &sum, now_s() - t0, row, cap);
  if (len < 0) {
    /* SWEEP_ROW_MAX holds any row the spec allows; should that fail, the row says so */
    summary_init(&sum, "");
    snprintf(sum.message, sizeof sum.message, "the row did not fit in %d bytes", SWEEP_ROW_MAX);
    len = sweep_csv_row(s, &r->cols, index, "row_failed", &sum, now_s() - t0, row, cap);
  }
  assert(len > 0);
  return len;
}

/* the engine's row_failed: status other than ok, and the row's wall seconds */
static int row_failed(void *user, const char *row, double *wall_s) {
  const SweepRun *r = user;
  SweepRowValues v;
  if (sweep_row_parse(r->s, &r->cols, row, &v) != 0) return 1;
  *wall_s = v.wall_s;
  return strcmp(v.status, "ok") != 0;
}

/* the engine's row_readable: a journal row of this sweep's columns (an older build wrote a
 * body-named sweep's rows without the bodies' columns) */
static int row_readable(void *user, const char *row) {
  const SweepRun *r = user;
  SweepRowValues v;
  return sweep_row_parse(r->s, &r->cols, row, &v) == 0;
}

/* ---- the output folder ------------------------------------------------------------------- */

/* sweep.csv in index order (through a temporary file and a rename), sweep.json, figures */
static int write_outputs(const SweepSpec *s, const SweepResult *res, const ParWorld *w, const SweepOpts *o) {
  char path[4200], tmp[4300], err[1024], *header = malloc(SWEEP_ROW_MAX);
  int rc = 0;
  snprintf(path, sizeof path, "%s/sweep.csv", o->a.out_dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!header || !f || sweep_csv_header(s, header, SWEEP_ROW_MAX) < 0 || fputs(header, f) < 0) rc = 1;
  for (long i = 0; f && !rc && i < s->n_runs; i++)
    if (fputs(res->rows[i], f) < 0) rc = 1;
  if (f && fclose(f) != 0) rc = 1;
  if (rc || rename(tmp, path) != 0) {
    fprintf(stderr, "mmsim sweep: cannot write '%s'\n", path);
    rc = 1;
  }
  free(header);
  snprintf(path, sizeof path, "%s/sweep.json", o->a.out_dir);
  SweepStart start = {w->size, res->wall_s, res->rank_runs, res->rank_busy_s};
  if (sweep_write_json(s, res->rows, &start, path, err, sizeof err)) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    rc = 1;
  }
  if (sweep_write_figures(s, res->rows, o->a.out_dir, err, sizeof err)) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    rc = 1;
  }
  return rc;
}

static int print_scenario(const SweepSpec *s, long index) {
  char err[1024], *text = codec_sweep_run_scenario_text(s, index, err, sizeof err);
  if (!text) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    return 2;
  }
  int rc = printf("%s\n", text) > 0 ? 0 : 1;
  free(text);
  return rc;
}

static void release(void *user) { codec_sweep_free(((SweepLoad *)user)->s); }

int cli_sweep(int argc, char **argv) {
  SweepOpts o;
  SweepSpec s;
  ParWorld w;
  int rc = parse_args(argc, argv, &o);
  if (rc) return rc == 1 ? 0 : rc;
  SweepLoad load = {&o, &s};
  if ((rc = sweep_engine_start("mmsim sweep", o.a.spec, &w, &argc, &argv, load_spec, release, &load)) != 0) return rc;
  if (o.scenario_of >= 0) {
    rc = w.rank == 0 ? print_scenario(&s, o.scenario_of) : 0;
    goto done;
  }

  char *text = codec_spec_text(s.sc.spec, s.sc.doc);
  SweepRun run = {.s = &s};
  sweep_columns(&s, &run.cols);
  SweepJobs jobs = {.prog = "mmsim sweep", .unit = "runs", .spec_file = "sweep.spec.json", .journal_file = "sweep.journal",
                    .spec_text = text, .n = s.n_runs, .compute = compute_row, .row_failed = row_failed,
                    .row_readable = row_readable, .user = &run, .row_max = SWEEP_ROW_MAX};
  SweepResult res = {0};
  rc = text ? 0 : 1;
  if (!text) fprintf(stderr, "mmsim sweep: out of memory\n");
  if ((rc = par_agree_max(&w, rc)) == 0) rc = sweep_engine_run(&jobs, &w, o.a.out_dir, o.a.resume, &res);
  if (rc == 0 && w.rank == 0) {
    rc = write_outputs(&s, &res, &w, &o);
    if (rc == 0)
      printf("sweep: %ld runs (%ld now, %ld failed) on %d process%s in %.3g s (%.1f runs/s); %s/sweep.csv\n", s.n_runs,
             res.total, res.failed, w.size, w.size > 1 ? "es" : "", res.wall_s, res.wall_s > 0 ? (double)res.total / res.wall_s : 0.0,
             o.a.out_dir);
  }
  sweep_result_free(&res, s.n_runs);
  free(text);
done:
  codec_sweep_free(&s);
  par_stop(&w);
  return rc;
}
