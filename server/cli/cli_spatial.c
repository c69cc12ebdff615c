/* `mmsim run` for a body-named scenario (every robot file: a dim-3 robot, or a dim-2 robot
 * restricted to its plane) and `mmsim run --replay` of its room's recordings: run.csv,
 * summary.json with the planar summaries' keys (body 0 is "macro", body
 * 1 "micro"; errors are 3-D distances and rotation angles) and SVG figures. Each run goes
 * through srunner_run (spatial_runner.h), as the runs of a spatial sweep do. Wiring only. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/eigen.h"
#include "cli/spatial_runner.h"
#include "cli/cli_catenary.h"
#include "cli/cli_wind.h"
#include "cli/spatial_csv.h"
#include "cli/summary.h"
#include "cli/svg.h"
#include "codec/codec.h"
#include "codec/command_record.h"
#include "room/apply.h"
#include "sim/spatial_ctrl.h"
#include "sim/spatial_sim.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define MAX_ASSERT 32
#define RAD2DEG (180.0 / 3.14159265358979323846)

typedef struct SpatialOpts {
  const char *scenario, *out_dir, *robot;   /* robot: --robot FILE, or NULL */
  double duration, rtol;
  int resolver;                         /* -1: the scenario's */
  int method;                           /* -1: the scenario's */
  double dt;                            /* NaN: the scenario's */
  int eigen;                            /* --eigen: print the linearized loop's eigenvalues, no run */
  int n_assert;
  Assertion asserts[MAX_ASSERT];
  CliWind wind;                         /* --wind-csv, --wind-scale, --wind-target */
} SpatialOpts;

static const char run_usage[] =
  "usage: mmsim run --scenario FILE [--duration S] [--rtol X] [--method ida|rk2|rk4] [--dt S]\n"
  "                 [--resolver pinv|feasible] [--out DIR]\n"
  "                 [--assert 'KEY OP NUMBER']... [--eigen] [--wind-csv FILE [--wind-scale K] [--wind-target BODY]]\n"
  "                 [--robot FILE]\n"
  "A spatial scenario (a dim-3 robot, or a dim-2 robot of another shape than the paper's): run.csv,\n"
  "summary.json and figures in --out (default out/<scenario name>). Keys as for planar runs;\n"
  "--eigen prints the eigenvalues of the closed loop linearized at rest at the start pose instead.\n"
  "--wind-csv replays a record t,fx,fy,tau (dim 2) or t,fx,fy,fz,mx,my,mz (dim 3) on BODY (default body 0).\n"
  "--robot runs the scenario on another robot file with the same bodies.\n"
  "--method and --dt choose the integrator and rk2/rk4's fixed step (s; 0 automatic) instead of solver.method, solver.dt.\n"
  "docs/scenario.md.\n";

static int parse(int argc, char **argv, SpatialOpts *o) {
  memset(o, 0, sizeof *o);
  o->resolver = -1;
  o->method = -1;
  o->dt = NAN;
  o->wind.scale = NAN;
  for (int i = 1; i < argc; i++) {
    const char *v;
    int r;
    char err[256];
    if ((r = cli_option_value(argc, argv, &i, "--scenario", &o->scenario)) ||
        (r = cli_option_value(argc, argv, &i, "--out", &o->out_dir))) {
      if (r < 0) return fprintf(stderr, "mmsim %s: %s needs a value\n", argv[0], argv[i]), 2;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--duration", &v))) {
      char *end;
      if (r < 0 || !(o->duration = strtod(v, &end), *end == '\0' && o->duration > 0 && isfinite(o->duration)))
        return fprintf(stderr, "mmsim run: --duration: expected a number of seconds > 0\n"), 2;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--robot", &o->robot))) {
      if (r < 0) return fprintf(stderr, "mmsim run: --robot: expected a robot file\n"), 2;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--rtol", &v))) {
      char *end;
      if (r < 0 || !(o->rtol = strtod(v, &end), *end == '\0' && o->rtol > 0 && o->rtol < 1))
        return fprintf(stderr, "mmsim run: --rtol: expected a number in (0, 1)\n"), 2;
      continue;
    }
    if ((r = cli_method_option(argc, argv, &i, &o->method, &o->dt))) {
      if (r < 0) return 2;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--resolver", &v))) {
      if (r < 0 || (strcmp(v, "pinv") != 0 && strcmp(v, "feasible") != 0))
        return fprintf(stderr, "mmsim run: --resolver: expected pinv or feasible\n"), 2;
      o->resolver = strcmp(v, "feasible") == 0 ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
      continue;
    }
    if (strcmp(argv[i], "--eigen") == 0) {
      o->eigen = 1;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--assert", &v))) {
      if (r < 0 || o->n_assert >= MAX_ASSERT) return fprintf(stderr, "mmsim run: --assert: expected at most %d expressions\n", MAX_ASSERT), 2;
      if (assertion_parse(v, &o->asserts[o->n_assert], err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 2;
      o->n_assert++;
      continue;
    }
    if ((r = cli_wind_option(argc, argv, &i, &o->wind))) {
      if (r < 0) return 2;
      continue;
    }
    fprintf(stderr, "mmsim %s: '%s' is not an option for spatial scenarios\n%s", argv[0], argv[i],
            run_usage);
    return 2;
  }
  if (!o->scenario) return fprintf(stderr, "mmsim %s: --scenario is required\n", argv[0]), 2;
  return 0;
}

static FILE *open_out(const char *dir, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  FILE *f = fopen(path, "w");
  if (!f) fprintf(stderr, "mmsim: cannot write '%s': %s\n", path, strerror(errno));
  return f;
}

/* a run.csv row, and the errors and tensions kept for the figures */
typedef struct Rows {
  FILE *csv;
  const Robot *r;
  long k, n;
  double *t, *pe, *re, *tau, *tb;   /* tb: T_B per cable (0 for rigid ones) */
} Rows;

static int sample(void *user, const SpatialFrame *fr) {
  Rows *w = user;
  const Robot *r = w->r;
  if (w->k >= w->n) return -1;
  w->t[w->k] = fr->t;
  cli_spatial_csv_write(w->csv, r, fr, w->pe + w->k * r->n_bodies, w->re + w->k * r->n_bodies);
  memcpy(w->tau + w->k * r->n_cables, fr->tau, sizeof(double) * (size_t)r->n_cables);
  for (int i = 0; i < r->n_cables; i++)
    w->tb[w->k * r->n_cables + i] = r->cable[i].model == ROBOT_CABLE_LUMPED ? fr->lump_TB[i] : fr->cat[i].T_B;
  w->k++;
  return 0;
}

static int write_summary(const char *dir, const Summary *s, const Robot *r) {
  FILE *js = open_out(dir, "summary.json");
  if (!js) return -1;
  int bad = catsum_write(js, s, r);
  return (fclose(js) != 0 || bad) ? -1 : 0;
}

/* figures from the rows kept in memory: errors per body, tensions */
static int figures(const char *dir, const Robot *r, const double *t, const double *pe, const double *re,
                   const double *tau, const double *tb, long n) {
  char path[4200], label[48];
  int rc = 0;
  SvgPlot *p = svg_plot_begin("Spatial tracking errors (3-D distance and rotation angle)", 2);
  if (!p) return -1;
  svg_panel(p, "position error (mm)");
  for (int j = 0; j < r->n_bodies; j++) rc |= svg_series_stride(p, r->body[j].name, t, pe + j, (size_t)n, (size_t)r->n_bodies, SVG_SOLID);
  svg_panel(p, "rotation error (deg)");
  for (int j = 0; j < r->n_bodies; j++) rc |= svg_series_stride(p, r->body[j].name, t, re + j, (size_t)n, (size_t)r->n_bodies, SVG_SOLID);
  snprintf(path, sizeof path, "%s/spatial_errors.svg", dir);
  rc |= svg_plot_save(p, "t (s)", path);
  if (!(p = svg_plot_begin("Spatial cable tensions", r->n_bodies))) return -1;
  for (int j = 0; j < r->n_bodies; j++) {
    snprintf(label, sizeof label, "cables of %s (N)", r->body[j].name);
    svg_panel(p, label);
    for (int i = 0; i < r->n_cables; i++)
      if (r->cable[i].body == j) {
        snprintf(label, sizeof label, "tau%d", i);
        rc |= svg_series_stride(p, label, t, tau + i, (size_t)n, (size_t)r->n_cables, SVG_SOLID);
        if (r->cable[i].model == ROBOT_CABLE_RIGID) continue;
        snprintf(label, sizeof label, "T_B%d", i);   /* a sagging cable's tension at B, beside T_A = tau */
        rc |= svg_series_stride(p, label, t, tb + i, (size_t)n, (size_t)r->n_cables, SVG_DASHED);
      }
  }
  snprintf(path, sizeof path, "%s/spatial_tensions.svg", dir);
  rc |= svg_plot_save(p, "t (s)", path);
  return rc ? -1 : 0;
}

int cli_run_spatial(int argc, char **argv) {
  SpatialOpts o;
  SpatialDef *def = calloc(1, sizeof *def);
  FILE *csv = NULL;
  double *t = NULL, *pe = NULL, *re = NULL, *tau = NULL, *tb = NULL;
  char err[2048], dir[4096];
  int rc = def ? parse(argc, argv, &o) : 1;
  if (rc) goto done;
  if (codec_load_spatial_scenario_file(o.scenario, def, err, sizeof err) || cli_wind_apply(&o.wind, def, err, sizeof err)) {
    fprintf(stderr, "mmsim run: %s\n", err);
    rc = 2;
    goto done;
  }
  if (o.robot) {
    char base[4096];
    snprintf(base, sizeof base, "%s", o.scenario);
    char *slash = strrchr(base, '/');
    if (slash) *slash = '\0';
    else snprintf(base, sizeof base, ".");
    if (cli_swap_robot(def, o.robot, base, err, sizeof err)) {
      fprintf(stderr, "mmsim run: %s\n", err);
      rc = 2;
      goto done;
    }
  }
  if (o.duration > 0) def->duration = o.duration;
  if (o.rtol > 0) def->rtol = o.rtol;
  if (o.method >= 0) def->method = (SimMethod)o.method;
  if (!isnan(o.dt)) def->dt = o.dt;
  if (o.resolver >= 0) def->resolver = (SimResolver)o.resolver;
  if (o.eigen) {
    EigenReport *er = calloc(1, sizeof *er);
    if (!er || eigen_closed_loop_spatial(def, er, err, sizeof err)) {
      fprintf(stderr, "mmsim run: %s\n", er ? err : "out of memory");
      rc = 3;
    } else {
      rc = eigen_write_json(er, def->name, stdout) ? 1 : 0;
    }
    free(er);
    goto done;
  }
  if (ssim_check_def(def, err, sizeof err)) {       /* the options' values: the scenario's limits */
    fprintf(stderr, "mmsim run: %s\n", err);
    rc = 2;
    goto done;
  }
  if (o.out_dir) snprintf(dir, sizeof dir, "%s", o.out_dir);
  else snprintf(dir, sizeof dir, "out/%s", def->name[0] ? def->name : "spatial");
  const Robot *r = &def->robot;
  /* at most SIM_MAX_SAMPLES: ssim_check_def */
  long n = srunner_n_samples(def);
  if (cli_make_dirs(dir)) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", dir, strerror(errno));
    rc = 2;
    goto done;
  }
  t = malloc(sizeof *t * (size_t)n);
  pe = malloc(sizeof *pe * (size_t)n * (size_t)r->n_bodies);
  re = malloc(sizeof *re * (size_t)n * (size_t)r->n_bodies);
  tau = malloc(sizeof *tau * (size_t)n * (size_t)r->n_cables);
  tb = malloc(sizeof *tb * (size_t)n * (size_t)r->n_cables);
  if (!t || !pe || !re || !tau || !tb) {
    rc = 1;
    goto done;
  }
  if (!(csv = open_out(dir, "run.csv"))) {
    rc = 2;
    goto done;
  }
  Summary sum;
  Rows rows = {csv, r, 0, n, t, pe, re, tau, tb};
  SrunnerHooks hooks = {.row = sample, .user = &rows};
  cli_spatial_csv_header(csv, r);
  if (srunner_run(def, &hooks, &sum) == RUNNER_SETUP_FAILED) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", sum.message);
    rc = 3;
    goto done;
  }
  if (ferror(csv) | fclose(csv)) {
    csv = NULL;
    fprintf(stderr, "mmsim run: writing '%s/run.csv' failed\n", dir);
    rc = 1;
    goto done;
  }
  csv = NULL;
  if (figures(dir, r, t, pe, re, tau, tb, rows.k) || write_summary(dir, &sum, r)) {
    fprintf(stderr, "mmsim run: writing the outputs in '%s' failed\n", dir);
    rc = 1;
    goto done;
  }
  if (sum.message[0]) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", sum.message);
    rc = 3;
    goto done;
  }
  printf("%s: %.9g s simulated in %.3g s (%.0fx real time), %ld steps\n", def->name, summary_get(&sum, "duration_s"),
         summary_get(&sum, "solver.wall_s"), summary_get(&sum, "solver.realtime_factor"), (long)summary_get(&sum, "solver.steps"));
  printf("  macro error max %.4g mm, %.4g deg; micro %.4g mm, %.4g deg; ratio %.4g\n", summary_get(&sum, "macro.pos_err_max_mm"),
         summary_get(&sum, "macro.rot_err_max_deg"), summary_get(&sum, "micro.pos_err_max_mm"),
         summary_get(&sum, "micro.rot_err_max_deg"), summary_get(&sum, "improvement_ratio"));
  printf("  tension min macro %.5g N, micro %.5g N; peak %.5g N, %.5g N; |q| drift %.3g\n", summary_get(&sum, "macro.tau_min_N"),
         summary_get(&sum, "micro.tau_min_N"), summary_get(&sum, "macro.tau_peak_N"), summary_get(&sum, "micro.tau_peak_N"),
         summary_get(&sum, "solver.quat_norm_drift_max"));
  summary_print_warnings(&sum, stdout);
  rc = 0;
  for (int i = 0; i < o.n_assert; i++)
    if (!assertion_holds(&o.asserts[i], &sum)) {
      char what[160];
      assertion_describe(&o.asserts[i], &sum, what, sizeof what);
      fprintf(stderr, "mmsim run: assertion failed: %s (%s)\n", o.asserts[i].text, what);
      rc = 1;
    }
done:
  if (csv) fclose(csv);
  free(t);
  free(pe);
  free(re);
  free(tau);
  free(tb);
  if (def) codec_spatial_scenario_free(def);
  free(def);
  return rc;
}

/* ---- mmsim run --replay of a spatial room's recording --------------------------------------- */

typedef struct ReplayRows {
  FILE *csv;
  const Robot *r;
  long n;
  SrunnerAcc acc;   /* summary.json's figures over the rows, as mmsim run reduces them */
} ReplayRows;

static int replay_row(void *user, const SpatialFrame *fr) {
  ReplayRows *w = user;
  cli_spatial_csv_write(w->csv, w->r, fr, NULL, NULL);
  srunner_acc_sample(&w->acc, w->r, fr);
  w->n++;
  return ferror(w->csv) ? -1 : 0;
}

int cli_replay_spatial(const char *path, const char *out_dir, const Assertion *asserts, int n_assert) {
  static RecordLine rl;          /* a Command: 9 kB */
  SpatialDef *def = calloc(1, sizeof *def);
  SpatialSim *sim = NULL;
  FILE *in = fopen(path, "r"), *csv = NULL;
  char *line = NULL, err[2048];
  size_t cap = 0;
  long lineno = 1, n_commands = 0, n_diverged = 0;
  int rc = 2, have_def = 0, ended = 0;
  ReplayRows rows = {NULL, NULL, 0, {0}};
  if (!in || !def) {
    fprintf(stderr, "mmsim run: --replay '%s': %s\n", path, def ? strerror(errno) : "out of memory");
    goto done;
  }
  ssize_t len = getline(&line, &cap, in);
  if (len <= 0 || codec_record_parse_spatial_scenario(line, (size_t)len, def, err, sizeof err) != 0) {
    fprintf(stderr, "mmsim run: --replay '%s': line 1: %s\n", path, len <= 0 ? "empty file" : err);
    goto done;
  }
  have_def = 1;
  CommandLimits lim = codec_command_limits(def->force_limit);
  if (cli_make_dirs(out_dir) || !(csv = open_out(out_dir, "run.csv"))) goto done;
  if (!(sim = ssim_create(def, err, sizeof err))) {
    fprintf(stderr, "mmsim run: --replay: solver failure: %s\n", err);
    rc = 3;
    goto done;
  }
  rows.csv = csv;
  rows.r = &def->robot;
  srunner_acc_init(&rows.acc, sim);
  cli_spatial_csv_header(csv, &def->robot);
  SpatialSampler smp = {def->output_rate, 0, replay_row, &rows, 0};
  room_ssampler_restart(&smp, sim);
  while (!ended && (len = getline(&line, &cap, in)) > 0) {
    CommandError e;
    lineno++;
    if (len == 1 && line[0] == '\n') continue;
    if (codec_record_parse(line, (size_t)len, &lim, &rl, NULL, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: %s\n", path, lineno, err);
      goto done;
    }
    if (rl.t < ssim_frame(sim)->t) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: t = %.17g is before the simulation's %.17g\n", path,
              lineno, rl.t, ssim_frame(sim)->t);
      goto done;
    }
    if (rl.kind == REC_END) ended = 1;
    if (rl.kind == REC_COMMAND) n_commands++;
    if (room_replay_line_spatial(sim, &smp, &rl, def->output_rate, &lim, 0, &e) != 0) {
      fprintf(stderr, "mmsim run: --replay: line %ld: %s at t = %.9g failed on replay: %s\n", lineno,
              rl.kind == REC_RESTART ? "restart" : codec_command_name(rl.cmd.type), rl.t,
              e.message[0] ? e.message : ssim_error(sim));
      n_diverged++;
    }
  }
  if (!ended) fprintf(stderr, "mmsim run: --replay '%s': no end line; replayed up to the last line\n", path);
  int werr = smp.failed | ferror(csv);
  werr |= fclose(csv) != 0;
  csv = NULL;
  if (werr) {
    fprintf(stderr, "mmsim run: writing '%s/run.csv' failed\n", out_dir);
    rc = 1;
    goto done;
  }
  Summary sum;
  summary_init(&sum, def->name);
  srunner_acc_summary(&sum, &rows.acc, ssim_frame(sim), def);
  srunner_method_summary(&sum, sim);
  if (write_summary(out_dir, &sum, &def->robot)) {
    fprintf(stderr, "mmsim run: writing '%s/summary.json' failed\n", out_dir);
    rc = 1;
    goto done;
  }
  printf("%s: replayed %ld commands of '%s', %ld rows, t = %.9g s at the end\n", def->name, n_commands, path, rows.n,
         ssim_frame(sim)->t);
  rc = n_diverged ? 1 : 0;
  if (n_diverged) fprintf(stderr, "mmsim run: --replay: %ld commands the server had accepted failed on replay\n", n_diverged);
  for (int i = 0; i < n_assert; i++) {
    char what[160];
    assertion_describe(&asserts[i], &sum, what, sizeof what);
    if (assertion_holds(&asserts[i], &sum)) {
      printf("assert ok: %s (%s)\n", asserts[i].text, what);
    } else {
      fprintf(stderr, "mmsim run: assertion failed: %s (%s)\n", asserts[i].text, what);
      rc = 1;
    }
  }
done:
  if (csv) fclose(csv);
  if (in) fclose(in);
  ssim_destroy(sim);
  if (have_def) codec_spatial_scenario_free(def);
  free(def);
  free(line);
  return rc;
}
