/* `mmsim run`: a headless closed-loop run (paper §5.2) for scripts and CI: run.csv at the
 * scenario's output rate, summary.json, SVG figures like Figs 16-18, --assert checks; and
 * --replay, the headless replay of a `mmsim serve --record` session. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/eigen.h"
#include "cli/runcsv.h"
#include "cli/runfig.h"
#include "cli/runner.h"
#include "cli/spatial_runner.h"
#include "cli/summary.h"
#include "codec/codec.h"
#include "room/apply.h"
#include "codec/command_record.h"
#include "sim/sim.h"
#include "sim/spatial_sim.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_ASSERTS 64

static const char usage_text[] =
  "usage: mmsim run [--scenario FILE] [--duration S] [--rtol X] [--method M] [--dt S] [--resolver R]\n"
  "                 [--wind-csv FILE] [--wind-scale K] [--wind-target macro|micro] [--out DIR]\n"
  "                 [--assert EXPR]... [--eigen]\n"
  "       mmsim run --replay FILE [--out DIR] [--assert EXPR]...\n"
  "Run the closed-loop simulation of a scenario headless (paper section 5.2).\n\n"
  "  --scenario FILE  scenario (docs/scenario.md); default scenarios/paper.json, or the\n"
  "                   built-in paper scenario when that file is not there\n"
  "  --duration S     simulated time (s), instead of the scenario's duration\n"
  "  --rtol X         IDA relative tolerance, instead of the scenario's solver.rtol\n"
  "  --method M       ida, rk2 or rk4 (fixed-step explicit), instead of the scenario's solver.method\n"
  "  --dt S           rk2/rk4's fixed step (s; 0 automatic), instead of the scenario's solver.dt\n"
  "  --resolver R     pinv (the paper's minimum-norm pseudo-inverse) or feasible (cables\n"
  "                   only pull: tensions within [tau_min, tau_max]), instead of the scenario's\n"
  "  --wind-csv FILE  replace the disturbances on the target platform with the replay of\n"
  "                   a record t,fx,fy,tau (s, N, N, N*m; a header line is allowed)\n"
  "  --wind-scale K   factor on the record (default 1; the paper scales by 27)\n"
  "  --wind-target P  macro (default) or micro\n"
  "  --out DIR        where the outputs go (created if missing); default .\n"
  "  --assert EXPR    'KEY OP NUMBER' with OP one of < <= > >= ==, KEY a summary key below,\n"
  "                   or 'status == ok' (the run finished); may be repeated\n"
  "  --eigen          do not run: print the eigenvalues of the closed loop linearized at\n"
  "                   rest at the start pose (JSON on stdout)\n"
  "  --replay FILE    replay a session recorded by `mmsim serve --record FILE`: its scenario,\n"
  "                   then its commands at the simulation times they took effect, to its end;\n"
  "                   run.csv is byte-identical to the server's --record-csv (rows start over\n"
  "                   at t = 0 after each reset); writes run.csv and summary.json, no figures\n\n"
  "outputs in DIR:\n"
  "  run.csv          t, X, X_d, x, x_d (3 each), tau_A (4), tau_a (4), F_D (3), F_d (3) at\n"
  "                   the scenario's output_rate; units in the header names, angles in deg\n"
  "  summary.json     the keys below, nested on the first dot\n"
  "  fig16_tracking.svg, fig17_errors.svg, fig18_actuator_forces.svg\n\n"
  "exit status: 0 ok, 1 an assertion failed (or an output could not be written),\n"
  "  2 bad usage or bad input, 3 the solver could not finish the run.\n\n"
  "summary keys:\n";

enum { N_COL = RUNCSV_NCOL };          /* run.csv columns (runcsv.h) */

typedef struct RunOpts {
  const char *scenario, *wind_csv, *out_dir, *replay;
  double duration, rtol, wind_scale;       /* NaN when not given */
  int wind_target;                         /* -1 when not given */
  int resolver;                            /* -1 when not given */
  int method;                              /* -1 when not given */
  double dt;                               /* NaN when not given */
  int eigen;
  int n_assert;
  Assertion asserts[MAX_ASSERTS];
} RunOpts;

static void print_usage(FILE *f) {
  fputs(usage_text, f);
  for (int i = 0; summary_key(i); i++) fprintf(f, "  %-26s %s\n", summary_key(i), summary_key_doc(i));
  fputs("keys of runs on robots with catenary cables (spatial scenarios; a list takes KEY[I], I from 0):\n", f);
  for (int i = 0; summary_run_key(i); i++) fprintf(f, "  %-26s %s\n", summary_run_key(i), summary_run_key_doc(i));
}

/* a finite number, all of text; 0 ok */
static int parse_number(const char *text, double *out) {
  char *end;
  errno = 0;
  *out = strtod(text, &end);
  return end != text && *end == '\0' && errno != ERANGE && isfinite(*out) ? 0 : -1;
}

/* which of two words v is for option opt: 0 for a, 1 for b, -1 after printing why */
static int parse_choice(const char *v, const char *opt, const char *a, const char *b) {
  if (strcmp(v, a) == 0) return 0;
  if (strcmp(v, b) == 0) return 1;
  fprintf(stderr, "mmsim run: %s: expected %s or %s (got '%s')\n", opt, a, b, v);
  return -1;
}

/* 0 ok, 2 bad usage (message printed), 1 for --help (usage printed) */
static int parse_args(int argc, char **argv, RunOpts *o) {
  memset(o, 0, sizeof *o);
  o->duration = o->rtol = o->wind_scale = NAN;
  o->wind_target = -1;
  o->resolver = -1;
  o->method = -1;
  o->dt = NAN;
  o->out_dir = ".";
  for (int i = 1; i < argc; i++) {
    const char *v = NULL, *opt = argv[i];
    char err[256];
    int r;
    if (strcmp(opt, "--help") == 0 || strcmp(opt, "-h") == 0) {
      print_usage(stdout);
      return 1;
    }
    if (strcmp(opt, "--eigen") == 0) {
      o->eigen = 1;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--scenario", &o->scenario)) != 0 ||
        (r = cli_option_value(argc, argv, &i, "--replay", &o->replay)) != 0 ||
        (r = cli_option_value(argc, argv, &i, "--wind-csv", &o->wind_csv)) != 0 ||
        (r = cli_option_value(argc, argv, &i, "--out", &o->out_dir)) != 0) {
      if (r < 0) goto missing;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--duration", &v)) != 0) {
      if (r < 0) goto missing;
      if (parse_number(v, &o->duration) || !(o->duration > 0)) {
        fprintf(stderr, "mmsim run: --duration: expected a number of seconds > 0 (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--rtol", &v)) != 0) {
      if (r < 0) goto missing;
      if (parse_number(v, &o->rtol) || !(o->rtol > 0) || !(o->rtol < 1)) {
        fprintf(stderr, "mmsim run: --rtol: expected a number in (0, 1) (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if ((r = cli_method_option(argc, argv, &i, &o->method, &o->dt)) != 0) {
      if (r < 0) return 2;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--wind-scale", &v)) != 0) {
      if (r < 0) goto missing;
      if (parse_number(v, &o->wind_scale)) {
        fprintf(stderr, "mmsim run: --wind-scale: expected a finite number (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    /* the options of one of two words */
    static const struct { const char *name, *word[2]; int value[2]; } choice[2] = {
        {"--wind-target", {"macro", "micro"}, {DIST_MACRO, DIST_MICRO}},
        {"--resolver", {"pinv", "feasible"}, {SIM_RESOLVER_PINV, SIM_RESOLVER_FEASIBLE}}};
    int *chosen[2] = {&o->wind_target, &o->resolver}, k = 0;
    while (k < 2 && (r = cli_option_value(argc, argv, &i, choice[k].name, &v)) == 0) k++;
    if (k < 2) {
      if (r < 0) goto missing;
      int c = parse_choice(v, choice[k].name, choice[k].word[0], choice[k].word[1]);
      if (c < 0) return 2;
      *chosen[k] = choice[k].value[c];
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--assert", &v)) != 0) {
      if (r < 0) goto missing;
      if (o->n_assert >= MAX_ASSERTS) {
        fprintf(stderr, "mmsim run: at most %d --assert options\n", MAX_ASSERTS);
        return 2;
      }
      if (assertion_parse(v, &o->asserts[o->n_assert], err, sizeof err)) {
        fprintf(stderr, "mmsim run: %s\n", err);
        return 2;
      }
      o->n_assert++;
      continue;
    }
    fprintf(stderr, "mmsim run: unknown option '%s' (see mmsim run --help)\n", opt);
    return 2;
  missing:
    fprintf(stderr, "mmsim run: %s needs a value\n", opt);
    return 2;
  }
  if (!o->wind_csv && (!isnan(o->wind_scale) || o->wind_target >= 0)) {
    fprintf(stderr, "mmsim run: --wind-scale and --wind-target need --wind-csv\n");
    return 2;
  }
  if (o->replay && (o->scenario || o->wind_csv || o->eigen || o->resolver >= 0 ||
                    !isnan(o->duration) || !isnan(o->rtol) || o->method >= 0 || !isnan(o->dt))) {
    fprintf(stderr, "mmsim run: --replay takes the scenario from the recording: only --out and "
                    "--assert go with it\n");
    return 2;
  }
  return 0;
}

/* the scenario with the command line's overrides; 0 ok, 2 with the message printed */
static int load_def(const RunOpts *o, SimDef *def) {
  char err[1024];
  const char *path = o->scenario;
  if (!path && access("scenarios/paper.json", R_OK) == 0) path = "scenarios/paper.json";
  if (path) {
    if (codec_load_scenario_file(path, def, err, sizeof err)) {
      fprintf(stderr, "mmsim run: %s\n", err);
      return 2;
    }
  } else {
    *def = sim_default_def();
  }
  if (!isnan(o->duration)) def->duration = o->duration;
  if (!isnan(o->rtol)) def->rtol = o->rtol;
  if (o->method >= 0) def->method = (SimMethod)o->method;
  if (!isnan(o->dt)) def->dt = o->dt;
  if (o->resolver >= 0) def->resolver = (SimResolver)o->resolver;

  if (o->wind_csv) {
    char *text = NULL;
    size_t len = 0;
    Disturbance w;
    memset(&w, 0, sizeof w);
    if (codec_read_file(o->wind_csv, o->wind_csv, &text, &len, err, sizeof err)) {
      fprintf(stderr, "mmsim run: --wind-csv: %s\n", err);
      goto fail;
    }
    int rc = forceseries_parse(text, len, 3, &w.csv, err, sizeof err);
    free(text);
    if (rc) {
      fprintf(stderr, "mmsim run: --wind-csv '%s': %s\n", o->wind_csv, err);
      goto fail;
    }
    w.kind = DIST_CSV;
    w.target = o->wind_target >= 0 ? (DistTarget)o->wind_target : DIST_MACRO;
    w.scale = isnan(o->wind_scale) ? 1.0 : o->wind_scale;
    /* the record replaces what the scenario applies to that platform */
    int n = 0;
    for (int i = 0; i < def->n_dist; i++) {
      if (def->dist[i].target == w.target) dist_free(&def->dist[i]);
      else def->dist[n++] = def->dist[i];
    }
    def->n_dist = n;
    if (n >= SIM_MAX_DIST) {
      forceseries_free(&w.csv);
      fprintf(stderr, "mmsim run: --wind-csv: the scenario already has %d disturbances\n", n);
      goto fail;
    }
    def->dist[def->n_dist++] = w;
  }
  if (sim_check_def(def, err, sizeof err)) {
    fprintf(stderr, "mmsim run: %s\n", err);
    goto fail;
  }
  return 0;
fail:
  codec_scenario_free(def);
  return 2;
}

static FILE *open_out(const char *dir, const char *name, char *path, size_t pathlen) {
  snprintf(path, pathlen, "%s/%s", dir, name);
  return fopen(path, "w");
}

/* ---- the run ----------------------------------------------------------------------------- */

static void progress(double t, double T, int *last) {
  static const char bar[] = "########################################";
  int pct = T > 0 ? (int)(100.0 * t / T) : 100, w = (int)sizeof bar - 1;
  if (pct == *last) return;
  *last = pct;
  int k = pct * w / 100;
  fprintf(stderr, "\r[%.*s%*s] %3d%%  t = %.2f s", k, bar, w - k, "", pct, t);
  fflush(stderr);
}

/* the generic linearization of the short form's robot, its axes named as the short form's
 * X = (x, y, phi), x = (x, y, psi) */
static int run_eigen(const SimDef *def) {
  static EigenReport r;
  static SpatialDef sd;
  static const char *const angle[2] = {"macro.phi", "micro.psi"};
  char err[256];
  if (ssim_def_from_planar(def, &sd, err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 3;
  int rc = eigen_closed_loop_spatial(&sd, &r, err, sizeof err);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
  if (rc) {
    fprintf(stderr, "mmsim run: %s\n", err);
    return 3;
  }
  for (int j = 0; j < 2 && 3 * j + 2 < r.n_axes; j++) snprintf(r.axis[3 * j + 2], sizeof r.axis[0], "%s", angle[j]);
  return eigen_write_json(&r, def->name, stdout) ? 1 : 0;
}

/* ---- --replay ---------------------------------------------------------------------------- */

typedef struct ReplayRows {
  FILE *csv;
  const Robot *r;
  SrunnerAcc acc;
} ReplayRows;

/* the short form's run.csv row of a generic frame, as the server's --record-csv writes it */
static int replay_row(void *user, const SpatialFrame *f) {
  ReplayRows *r = user;
  double row[N_COL];
  srunner_acc_sample(&r->acc, r->r, f);
  runcsv_row_spatial(r->r, f, row);
  return runcsv_write_row(r->csv, row);
}

/* the assertions against the summary; 0 all hold, 1 one failed */
static int check_asserts(const RunOpts *o, const Summary *sum) {
  int rc = 0;
  for (int i = 0; i < o->n_assert; i++) {
    const Assertion *a = &o->asserts[i];
    char what[160];
    assertion_describe(a, sum, what, sizeof what);
    if (a->key == ASSERT_STATUS && assertion_holds(a, sum)) {
      printf("assert ok: %s\n", a->text);
    } else if (assertion_holds(a, sum)) {
      printf("assert ok: %s (%s)\n", a->text, what);
    } else {
      fprintf(stderr, "mmsim run: assertion failed: %s (%s)\n", a->text, what);
      rc = 1;
    }
  }
  return rc;
}

/* the recording's scenario, then its commands at their times, through the same code as the
 * server's room of the short form (room_replay_line_spatial with room_apply_short, on the generic
 * model), so the rows come out as the server's --record-csv did */
static int run_replay(const RunOpts *o) {
  static RecordLine rl;          /* a Command: 9 kB */
  static ReplayRows rows;
  static SpatialDef sd;
  SimDef def;
  SpatialSim *sim = NULL;
  FILE *in = NULL;
  char *line = NULL, err[1024], path[4200];
  size_t cap = 0;
  long lineno = 0, n_commands = 0, n_diverged = 0;
  int rc = 2, have_def = 0, have_sd = 0, ended = 0;
  SpatialSampler smp = {0};
  memset(&rows, 0, sizeof rows);

  if (!(in = fopen(o->replay, "r"))) {
    fprintf(stderr, "mmsim run: --replay '%s': %s\n", o->replay, strerror(errno));
    return 2;
  }
  ssize_t len = getline(&line, &cap, in);
  lineno = 1;
  CommandLimits lim = codec_command_limits(1e300);
  int prc = len > 0 ? codec_record_parse(line, (size_t)len, &lim, &rl, &def, err, sizeof err) : -1;
  if (prc != 0 && codec_record_is_spatial(line, (size_t)len)) {
    fclose(in);
    in = NULL;
    rc = cli_replay_spatial(o->replay, o->out_dir, o->asserts, o->n_assert);
    goto done;
  }
  if (prc != 0 || rl.kind != REC_SCENARIO) {
    fprintf(stderr, "mmsim run: --replay '%s': line 1: %s\n", o->replay,
            len <= 0 ? "empty file (expected the scenario line)"
                     : prc == 0 ? "expected the scenario line" : err);
    goto done;
  }
  have_def = 1;
  lim = codec_command_limits(def.force_limit);
  if (cli_make_dirs(o->out_dir) != 0) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", o->out_dir, strerror(errno));
    goto done;
  }
  if (!(rows.csv = open_out(o->out_dir, "run.csv", path, sizeof path))) {
    fprintf(stderr, "mmsim run: cannot write '%s': %s\n", path, strerror(errno));
    goto done;
  }
  if (ssim_def_from_planar(&def, &sd, err, sizeof err) || (have_sd = 1, !(sim = ssim_create(&sd, err, sizeof err)))) {
    fprintf(stderr, "mmsim run: --replay: solver failure: %s\n", err);
    rc = 3;
    goto done;
  }
  fputs(runcsv_header, rows.csv);
  rows.r = &sd.robot;
  srunner_acc_init(&rows.acc, sim);
  smp.rate_hz = def.output_rate;
  smp.row = replay_row;
  smp.user = &rows;
  room_ssampler_restart(&smp, sim);
  while (!ended && (len = getline(&line, &cap, in)) > 0) {
    lineno++;
    if (len == 1 && line[0] == '\n') continue;
    if (codec_record_parse(line, (size_t)len, &lim, &rl, NULL, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: %s\n", o->replay, lineno, err);
      goto done;
    }
    const SpatialFrame *f = ssim_frame(sim);
    if (rl.t < f->t) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: t = %.17g is before the simulation's %.17g\n",
              o->replay, lineno, rl.t, f->t);
      goto done;
    }
    /* the room's own replay of a line: advance to its time, then its command or restart */
    CommandError e;
    if (rl.kind == REC_END) ended = 1;
    if (rl.kind == REC_COMMAND) n_commands++;
    if (room_replay_line_spatial(sim, &smp, &rl, def.output_rate, &lim, 1, &e) != 0) {
      fprintf(stderr, "mmsim run: --replay: line %ld: %s at t = %.9g failed on replay: %s\n", lineno,
              rl.kind == REC_RESTART ? "restart" : codec_command_name(rl.cmd.type), rl.t,
              e.message[0] ? e.message : ssim_error(sim));
      n_diverged++;
    }
  }
  if (!ended) fprintf(stderr, "mmsim run: --replay '%s': no end line (the server did not stop cleanly?); "
                              "replayed up to the last line\n", o->replay);
  Summary sum;
  summary_init(&sum, def.name);
  srunner_acc_summary(&sum, &rows.acc, ssim_frame(sim), ssim_def(sim));
  srunner_method_summary(&sum, sim);
  if (ssim_frame(sim)->failed) {
    snprintf(sum.status, sizeof sum.status, "failed");
    snprintf(sum.message, sizeof sum.message, "%s", ssim_error(sim));
  }
  int werr = smp.failed | ferror(rows.csv);
  werr |= fclose(rows.csv) != 0;
  rows.csv = NULL;
  FILE *js = open_out(o->out_dir, "summary.json", path, sizeof path);
  if (werr || !js || summary_write_json(&sum, js) || fclose(js) != 0) {
    fprintf(stderr, "mmsim run: writing '%s' failed\n", werr ? "run.csv" : path);
    rc = 1;
    goto done;
  }
  printf("%s: replayed %ld commands of '%s', %ld rows, t = %.9g s at the end\n", def.name, n_commands,
         o->replay, rows.acc.n, ssim_frame(sim)->t);
  rc = check_asserts(o, &sum);
  if (n_diverged) {
    fprintf(stderr, "mmsim run: --replay: %ld commands the server had accepted failed on replay\n", n_diverged);
    rc = 1;
  }
done:
  if (rows.csv) fclose(rows.csv);
  free(line);
  if (in) fclose(in);
  ssim_destroy(sim);
  if (have_sd)
    for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
  if (have_def) codec_scenario_free(&def);
  return rc;
}

/* run.csv and the figures' rows, filled sample by sample by runner_run; the header goes with
 * the first row, so a run that cannot start leaves run.csv empty */
typedef struct RunRows {
  FILE *csv;
  double *rows;                 /* n x N_COL */
  long n;
  int last_pct;                 /* of the progress bar */
} RunRows;

static int run_row(void *user, const double row[N_COL]) {
  RunRows *r = user;
  if (r->n == 0) fputs(runcsv_header, r->csv);
  memcpy(r->rows + (size_t)r->n * N_COL, row, N_COL * sizeof *row);
  r->n++;
  runcsv_write_row(r->csv, row);
  return 0;
}

static void run_progress(void *user, double t, double T) { progress(t, T, &((RunRows *)user)->last_pct); }

int cli_run(int argc, char **argv) {
  RunOpts o;
  SimDef def;
  FILE *js = NULL;
  RunRows rr = {0};
  char path[4200];
  /* a dim-3 robot or a dim-2 robot of another shape than the paper's: a spatial run (cli_spatial.c) */
  const char *scenario = cli_find_option(argc, argv, "--scenario");
  if (scenario && codec_scenario_is_spatial(scenario)) return cli_run_spatial(argc, argv);
  int rc = parse_args(argc, argv, &o);
  if (rc) return rc == 1 ? 0 : rc;
  if (o.replay) return run_replay(&o);
  if ((rc = load_def(&o, &def)) != 0) return rc;
  if (o.eigen) {
    rc = run_eigen(&def);
    codec_scenario_free(&def);
    return rc;
  }

  /* at most SIM_MAX_SAMPLES: sim_check_def */
  long n_samples = runner_n_samples(&def);

  if (cli_make_dirs(o.out_dir) != 0) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", o.out_dir, strerror(errno));
    rc = 2;
    goto done;
  }
  if (!(rr.csv = open_out(o.out_dir, "run.csv", path, sizeof path))) {
    fprintf(stderr, "mmsim run: cannot write '%s': %s\n", path, strerror(errno));
    rc = 2;
    goto done;
  }
  if (!(rr.rows = malloc((size_t)n_samples * N_COL * sizeof *rr.rows))) {
    fprintf(stderr, "mmsim run: out of memory for %ld samples\n", n_samples);
    rc = 1;
    goto done;
  }

  Summary sum;
  int tty = isatty(STDERR_FILENO);
  rr.last_pct = -1;
  RunnerHooks hooks = {.row = run_row, .progress = tty ? run_progress : NULL, .user = &rr};
  if (runner_run(&def, &hooks, &sum) == RUNNER_SETUP_FAILED) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", sum.message);
    rc = 3;
    goto done;
  }
  if (tty) fputs("\n", stderr);
  FILE *csv = rr.csv;
  rr.csv = NULL;
  if (ferror(csv) | fclose(csv)) {
    fprintf(stderr, "mmsim run: writing '%s/run.csv' failed\n", o.out_dir);
    rc = 1;
    goto done;
  }
  if (runfig_write(o.out_dir, rr.rows, rr.n) != 0) {
    fprintf(stderr, "mmsim run: writing the figures in '%s' failed\n", o.out_dir);
    rc = 1;
    goto done;
  }
  if (!(js = open_out(o.out_dir, "summary.json", path, sizeof path)) || summary_write_json(&sum, js) ||
      fclose(js) != 0) {
    js = NULL;
    fprintf(stderr, "mmsim run: cannot write '%s'\n", path);
    rc = 1;
    goto done;
  }
  js = NULL;

  if (sum.message[0]) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", sum.message);
    rc = 3;
    goto done;
  }
  printf("%s: %.9g s simulated in %.3g s (%.0fx real time), %ld steps\n", def.name,
         summary_get(&sum, "duration_s"), summary_get(&sum, "solver.wall_s"),
         summary_get(&sum, "solver.realtime_factor"), (long)summary_get(&sum, "solver.steps"));
  printf("  macro error max %.4g mm, %.4g deg; micro %.4g mm, %.4g deg; ratio %.4g\n",
         summary_get(&sum, "macro.pos_err_max_mm"), summary_get(&sum, "macro.rot_err_max_deg"),
         summary_get(&sum, "micro.pos_err_max_mm"), summary_get(&sum, "micro.rot_err_max_deg"),
         summary_get(&sum, "improvement_ratio"));
  printf("  tension peak macro %.5g N, micro %.5g N; saturated %.3g, push %.3g of the samples\n",
         summary_get(&sum, "macro.tau_peak_N"), summary_get(&sum, "micro.tau_peak_N"),
         summary_get(&sum, "saturated_fraction"),
         summary_get(&sum, "push_fraction"));
  summary_print_warnings(&sum, stdout);
  rc = check_asserts(&o, &sum);
done:
  if (rr.csv) fclose(rr.csv);
  if (js) fclose(js);
  free(rr.rows);
  codec_scenario_free(&def);
  return rc;
}
