/* `mmsim run`: a headless closed-loop run (paper §5.2) of a scenario of any robot, for scripts
 * and CI: run.csv at the scenario's output rate, summary.json, SVG figures, --assert checks,
 * --eigen; and --replay (cli_replay.c), the headless replay of a `mmsim serve --record`
 * session. One path for both forms of a scenario: the short form is read as a SimDef, checked
 * and translated into the body-named definition at load; the run is srunner_run's on the one
 * simulator, and run_view.c writes what the scenario's form shows. Wiring only. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/cli_run.h"
#include "cli/eigen.h"
#include "cli/run_view.h"
#include "codec/codec.h"
#include "sim/sim.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char usage_text[] =
  "usage: mmsim run [--scenario FILE] [--duration S] [--rtol X] [--method M] [--dt S] [--resolver R]\n"
  "                 [--wind-csv FILE] [--wind-scale K] [--wind-target BODY] [--robot FILE] [--out DIR]\n"
  "                 [--assert EXPR]... [--eigen]\n"
  "       mmsim run --replay FILE [--out DIR] [--assert EXPR]...\n"
  "Run the closed-loop simulation of a scenario headless (paper section 5.2), on any robot:\n"
  "a scenario in the short form of the paper's robot (params, macro/micro waypoints) or the\n"
  "body-named form of any robot file (docs/scenario.md).\n\n"
  "  --scenario FILE  scenario (docs/scenario.md); default scenarios/paper.json, or the\n"
  "                   built-in paper scenario when that file is not there\n"
  "  --duration S     simulated time (s), instead of the scenario's duration\n"
  "  --rtol X         IDA relative tolerance, instead of the scenario's solver.rtol\n"
  "  --method M       ida, rk2 or rk4 (fixed-step explicit), instead of the scenario's solver.method\n"
  "  --dt S           rk2/rk4's fixed step (s; 0 automatic: 0.9 x the stability bound of the\n"
  "                   lumped lines, or of the closed loop at the start and at most the output\n"
  "                   interval), instead of solver.dt\n"
  "  --resolver R     pinv (the paper's minimum-norm pseudo-inverse) or feasible (cables\n"
  "                   only pull: tensions within [tau_min, tau_max]), instead of the scenario's\n"
  "  --wind-csv FILE  replace the disturbances on the target body with the replay of a record\n"
  "                   t,fx,fy,tau (a dim-2 robot; s, N, N, N*m) or t,fx,fy,fz,mx,my,mz (dim 3);\n"
  "                   a header line is allowed\n"
  "  --wind-scale K   factor on the record (default 1; the paper scales by 27)\n"
  "  --wind-target B  the body by name (macro and micro name bodies 0 and 1); default body 0\n"
  "  --robot FILE     a body-named scenario on another robot file with the same bodies\n"
  "  --out DIR        where the outputs go (created if missing); default . for the short\n"
  "                   form, out/<scenario name> for a body-named scenario\n"
  "  --assert EXPR    'KEY OP NUMBER' with OP one of < <= > >= ==, KEY a summary key below,\n"
  "                   or 'status == ok' (the run finished); may be repeated\n"
  "  --eigen          do not run: print the eigenvalues of the closed loop linearized at\n"
  "                   rest at the start pose (JSON on stdout)\n"
  "  --replay FILE    replay a session recorded by `mmsim serve --record FILE`: its scenario,\n"
  "                   then its commands at the simulation times they took effect, to its end;\n"
  "                   run.csv is byte-identical to the server's --record-csv (rows start over\n"
  "                   at t = 0 after each reset); writes run.csv and summary.json, no figures;\n"
  "                   a session that ended in a solver failure gives status failed and its message\n\n"
  "outputs in DIR:\n"
  "  run.csv          short form: t, X, X_d, x, x_d (3 each), tau_A (4), tau_a (4), F_D (3), F_d (3);\n"
  "                   body-named: t, then per body its pose, desired pose and errors, per cable\n"
  "                   its tension (docs/scenario.md); at the scenario's output_rate, units in\n"
  "                   the header names, angles in deg\n"
  "  summary.json     the keys below, nested on the first dot\n"
  "  figures          short form: fig16_tracking.svg, fig17_errors.svg, fig18_actuator_forces.svg;\n"
  "                   body-named: spatial_errors.svg, spatial_tensions.svg\n\n"
  "exit status: 0 ok, 1 an assertion failed (or an output could not be written),\n"
  "  2 bad usage or bad input, 3 the solver could not finish the run.\n\n"
  "summary keys:\n";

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

/* 0 ok, 2 bad usage (message printed), 1 for --help (usage printed) */
static int parse_args(int argc, char **argv, RunOpts *o) {
  memset(o, 0, sizeof *o);
  o->duration = o->rtol = o->dt = o->wind.scale = NAN;
  o->resolver = o->method = -1;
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
        (r = cli_option_value(argc, argv, &i, "--robot", &o->robot)) != 0 ||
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
      if (parse_number(v, &o->rtol) || !(o->rtol > 0 && o->rtol < 1)) {
        fprintf(stderr, "mmsim run: --rtol: expected a number in (0, 1) (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if ((r = cli_method_option(argc, argv, &i, &o->method, &o->dt)) != 0) {
      if (r < 0) return 2;
      continue;
    }
    if ((r = cli_wind_option(argc, argv, &i, &o->wind)) != 0) {
      if (r < 0) return 2;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--resolver", &v)) != 0) {
      if (r < 0) goto missing;
      if (strcmp(v, "pinv") != 0 && strcmp(v, "feasible") != 0) {
        fprintf(stderr, "mmsim run: --resolver: expected pinv or feasible (got '%s')\n", v);
        return 2;
      }
      o->resolver = strcmp(v, "feasible") == 0 ? SIM_RESOLVER_FEASIBLE : SIM_RESOLVER_PINV;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--assert", &v)) != 0) {
      if (r < 0) goto missing;
      if (o->n_assert >= RUN_MAX_ASSERTS) {
        fprintf(stderr, "mmsim run: at most %d --assert options\n", RUN_MAX_ASSERTS);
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
  if (!o->wind.csv && (!isnan(o->wind.scale) || o->wind.target)) {
    fprintf(stderr, "mmsim run: --wind-scale and --wind-target need --wind-csv\n");
    return 2;
  }
  if (o->replay && (o->scenario || o->wind.csv || o->robot || o->eigen || o->resolver >= 0 || !isnan(o->duration) ||
                    !isnan(o->rtol) || o->method >= 0 || !isnan(o->dt))) {
    fprintf(stderr, "mmsim run: --replay takes the scenario from the recording: only --out and "
                    "--assert go with it\n");
    return 2;
  }
  return 0;
}

/* The short form: read over the paper scenario, the options' overrides, checked by its own
 * rules (messages name its fields), then translated into sd. 0 ok, 2 or 3 with the message
 * printed. */
static int load_short(const RunOpts *o, const char *path, SpatialDef *sd) {
  char err[1024];
  SimDef def;
  if (!path) def = sim_default_def();
  else if (codec_load_scenario_file(path, &def, err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 2;
  if (!isnan(o->duration)) def.duration = o->duration;
  if (!isnan(o->rtol)) def.rtol = o->rtol;
  if (o->method >= 0) def.method = (SimMethod)o->method;
  if (!isnan(o->dt)) def.dt = o->dt;
  if (o->resolver >= 0) def.resolver = (SimResolver)o->resolver;
  int rc = 0;
  if (o->robot) rc = 2, fprintf(stderr, "mmsim run: --robot: needs a body-named scenario "
                                        "(`mmsim scenario --normalize FILE` writes one)\n");
  else if (sim_check_def(&def, err, sizeof err)) rc = 2, fprintf(stderr, "mmsim run: %s\n", err);
  else if (ssim_def_from_planar(&def, sd, err, sizeof err)) rc = 3, fprintf(stderr, "mmsim run: solver failure: %s\n", err);
  codec_scenario_free(&def);
  return rc;
}

/* A body-named scenario, on --robot's robot file if given, with the options' overrides. */
static int load_bodies(const RunOpts *o, SpatialDef *sd) {
  char err[2048], base[4096];
  if (codec_load_spatial_scenario_file(o->scenario, sd, err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 2;
  snprintf(base, sizeof base, "%s", o->scenario);
  char *slash = strrchr(base, '/');
  if (slash) *slash = '\0';
  else snprintf(base, sizeof base, ".");
  if (o->robot && cli_swap_robot(sd, o->robot, base, err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 2;
  if (!isnan(o->duration)) sd->duration = o->duration;
  if (!isnan(o->rtol)) sd->rtol = o->rtol;
  if (o->method >= 0) sd->method = (SimMethod)o->method;
  if (!isnan(o->dt)) sd->dt = o->dt;
  if (o->resolver >= 0) sd->resolver = (SimResolver)o->resolver;
  return 0;
}

/* The scenario of o (scenarios/paper.json or the built-in paper scenario when none is given)
 * into sd with o's overrides and wind record; *short_form: it is the short form. 0 ok, else the
 * exit status with the message printed. */
static int load(const RunOpts *o, SpatialDef *sd, int *short_form) {
  const char *path = o->scenario;
  char err[2048];
  if (!path && access("scenarios/paper.json", R_OK) == 0) path = "scenarios/paper.json";
  *short_form = !path || !codec_scenario_is_spatial(path);
  int rc = *short_form ? load_short(o, path, sd) : load_bodies(o, sd);
  if (rc) return rc;
  if (cli_wind_apply(&o->wind, sd, err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 2;
  return 0;
}

int cli_run_asserts(const RunOpts *o, const Summary *sum) {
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

/* the eigenvalues of the linearized loop; the short form's axes named as its X = (x, y, phi),
 * x = (x, y, psi) */
static int run_eigen(const SpatialDef *sd, int short_form) {
  static const char *const angle[2] = {"macro.phi", "micro.psi"};
  char err[512];
  EigenReport *r = calloc(1, sizeof *r);
  int rc = 3;
  if (!r || eigen_closed_loop_spatial(sd, r, err, sizeof err)) {
    fprintf(stderr, "mmsim run: %s\n", r ? err : "out of memory");
  } else {
    for (int j = 0; short_form && j < 2 && 3 * j + 2 < r->n_axes; j++)
      snprintf(r->axis[3 * j + 2], sizeof r->axis[0], "%s", angle[j]);
    rc = eigen_write_json(r, sd->name, stdout) ? 1 : 0;
  }
  free(r);
  return rc;
}

/* a run's view and its progress bar (on a terminal) */
typedef struct Run {
  RunView v;
  int last_pct;
} Run;

static int run_row(void *user, const SpatialFrame *f) { return run_view_row(&((Run *)user)->v, f); }

static void run_progress(void *user, double t, double T) {
  static const char bar[] = "########################################";
  int *last = &((Run *)user)->last_pct, pct = T > 0 ? (int)(100.0 * t / T) : 100, w = (int)sizeof bar - 1;
  if (pct == *last) return;
  *last = pct;
  int k = pct * w / 100;
  fprintf(stderr, "\r[%.*s%*s] %3d%%  t = %.2f s", k, bar, w - k, "", pct, t);
  fflush(stderr);
}

/* the run of sd into dir: the view's files, the printed lines, the assertions */
static int run(const RunOpts *o, const SpatialDef *sd, int short_form) {
  char err[2048], dir[4096];
  Run w = {.last_pct = -1};
  RunView *v = &w.v;
  int rc, tty = isatty(STDERR_FILENO);
  if (ssim_check_def(sd, err, sizeof err)) return fprintf(stderr, "mmsim run: %s\n", err), 2;
  if (o->out_dir) snprintf(dir, sizeof dir, "%s", o->out_dir);
  else if (short_form) snprintf(dir, sizeof dir, ".");
  else snprintf(dir, sizeof dir, "out/%s", sd->name[0] ? sd->name : "spatial");
  if (cli_make_dirs(dir)) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", dir, strerror(errno));
    return 2;
  }
  /* at most SIM_MAX_SAMPLES: ssim_check_def */
  if (run_view_open(v, short_form, &sd->robot, dir, srunner_n_samples(sd))) {
    run_view_free(v);
    return 2;
  }
  Summary sum;
  SrunnerHooks hooks = {.row = run_row, .progress = tty ? run_progress : NULL, .user = &w, .short_form = short_form};
  RunnerStatus st = srunner_run(sd, &hooks, &sum);
  if (tty) fputs("\n", stderr);
  if (st == RUNNER_SETUP_FAILED) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", sum.message);
    rc = 3;
  } else if (run_view_close_csv(v)) {
    fprintf(stderr, "mmsim run: writing '%s/run.csv' failed\n", dir);
    rc = 1;
  } else if (run_view_figures(v, dir) || run_view_summary(v, dir, &sum)) {
    fprintf(stderr, "mmsim run: writing the outputs in '%s' failed\n", dir);
    rc = 1;
  } else if (sum.message[0]) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", sum.message);
    rc = 3;
  } else {
    run_view_print(v, &sum, sd->name);
    rc = cli_run_asserts(o, &sum);
  }
  run_view_free(v);
  return rc;
}

int cli_run(int argc, char **argv) {
  RunOpts o;
  int rc = parse_args(argc, argv, &o), short_form;
  if (rc) return rc == 1 ? 0 : rc;
  if (o.replay) return cli_run_replay(&o);
  SpatialDef *sd = calloc(1, sizeof *sd);
  if (!sd) return fprintf(stderr, "mmsim run: out of memory\n"), 1;
  if ((rc = load(&o, sd, &short_form)) == 0) rc = o.eigen ? run_eigen(sd, short_form) : run(&o, sd, short_form);
  codec_spatial_scenario_free(sd);
  free(sd);
  return rc;
}
