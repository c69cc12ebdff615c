/* `mmsim run`: a headless closed-loop run (paper §5.2) for scripts and CI: run.csv at the
 * scenario's output rate, summary.json, SVG figures like Figs 16-18, --assert checks; and
 * --replay, the headless replay of a `mmsim serve --record` session. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/eigen.h"
#include "cli/runcsv.h"
#include "cli/summary.h"
#include "cli/svg.h"
#include "codec/codec.h"
#include "codec/command_apply.h"
#include "codec/command_record.h"
#include "sim/sim.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define MAX_ASSERTS 64
#define MAX_SAMPLES 10000000L       /* run.csv rows; 100 Hz for 27 hours */
#define PLOT_POINTS 4000            /* at most this many points per figure line */
#define DEG (180.0 / M_PI)

static const char usage_text[] =
  "usage: mmsim run [--scenario FILE] [--duration S] [--rtol X] [--resolver R] [--wind-csv FILE]\n"
  "                 [--wind-scale K] [--wind-target macro|micro] [--out DIR]\n"
  "                 [--assert EXPR]... [--eigen]\n"
  "       mmsim run --replay FILE [--out DIR] [--assert EXPR]...\n"
  "Run the closed-loop simulation of a scenario headless (paper section 5.2).\n\n"
  "  --scenario FILE  scenario (docs/scenario.md); default scenarios/paper.json, or the\n"
  "                   built-in paper scenario when that file is not there\n"
  "  --duration S     simulated time (s), instead of the scenario's duration\n"
  "  --rtol X         IDA relative tolerance, instead of the scenario's solver.rtol\n"
  "  --resolver R     pinv (the paper's minimum-norm pseudo-inverse) or feasible (cables\n"
  "                   only pull: tensions within [tau_min, tau_max]), instead of the scenario's\n"
  "  --wind-csv FILE  replace the disturbances on the target platform with the replay of\n"
  "                   a record t,fx,fy,tau (s, N, N, N*m; a header line is allowed)\n"
  "  --wind-scale K   factor on the record (default 1; the paper scales by 27)\n"
  "  --wind-target P  macro (default) or micro\n"
  "  --out DIR        where the outputs go (created if missing); default .\n"
  "  --assert EXPR    'KEY OP NUMBER' with OP one of < <= > >=, KEY a summary key below;\n"
  "                   may be repeated\n"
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

/* CSV columns, in order (runcsv.h) */
enum {
  C_T = RUNCSV_T, C_X = RUNCSV_X, C_XD = RUNCSV_XD, C_MX = RUNCSV_MX, C_MXD = RUNCSV_MXD,
  C_TAU_A = RUNCSV_TAU_A, C_TAU_a = RUNCSV_TAU_a, C_FD = RUNCSV_FD, C_Fd = RUNCSV_Fd,
  N_COL = RUNCSV_NCOL
};

typedef struct RunOpts {
  const char *scenario, *wind_csv, *out_dir, *replay;
  double duration, rtol, wind_scale;       /* NaN when not given */
  int wind_target;                         /* -1 when not given */
  int resolver;                            /* -1 when not given */
  int eigen;
  int n_assert;
  Assertion asserts[MAX_ASSERTS];
} RunOpts;

/* running maxima over the samples */
typedef struct Acc {
  long n, n_sat, n_push, n_infeasible;
  double pos_max[2], rot_max[2], pos_sq[2], pos_last[2], rot_last[2];
  double tau_peak[2], tau_cmd_peak[2], tau_min[2], F_peak[2];
} Acc;

static void print_usage(FILE *f) {
  fputs(usage_text, f);
  for (int i = 0; summary_key(i); i++) fprintf(f, "  %-26s %s\n", summary_key(i), summary_key_doc(i));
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
  o->duration = o->rtol = o->wind_scale = NAN;
  o->wind_target = -1;
  o->resolver = -1;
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
    if ((r = cli_option_value(argc, argv, &i, "--wind-scale", &v)) != 0) {
      if (r < 0) goto missing;
      if (parse_number(v, &o->wind_scale)) {
        fprintf(stderr, "mmsim run: --wind-scale: expected a finite number (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--wind-target", &v)) != 0) {
      if (r < 0) goto missing;
      if (strcmp(v, "macro") == 0) o->wind_target = DIST_MACRO;
      else if (strcmp(v, "micro") == 0) o->wind_target = DIST_MICRO;
      else {
        fprintf(stderr, "mmsim run: --wind-target: expected macro or micro (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--resolver", &v)) != 0) {
      if (r < 0) goto missing;
      if (strcmp(v, "pinv") == 0) o->resolver = SIM_RESOLVER_PINV;
      else if (strcmp(v, "feasible") == 0) o->resolver = SIM_RESOLVER_FEASIBLE;
      else {
        fprintf(stderr, "mmsim run: --resolver: expected pinv or feasible (got '%s')\n", v);
        return 2;
      }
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
                    !isnan(o->duration) || !isnan(o->rtol))) {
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
    int rc = forceseries_parse(text, len, &w.csv, err, sizeof err);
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

/* mkdir -p; 0 ok */
static int make_dirs(const char *path) {
  char buf[4096];
  size_t n = strlen(path);
  if (n == 0 || n >= sizeof buf) return -1;
  memcpy(buf, path, n + 1);
  for (size_t i = 1; i <= n; i++) {
    if (buf[i] != '/' && buf[i] != '\0') continue;
    char c = buf[i];
    buf[i] = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    buf[i] = c;
  }
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode) ? 0 : -1;
}

static FILE *open_out(const char *dir, const char *name, char *path, size_t pathlen) {
  snprintf(path, pathlen, "%s/%s", dir, name);
  return fopen(path, "w");
}

/* one sample: the CSV row into row[N_COL] and the running figures */
static void take_sample(const SimFrame *fr, double row[N_COL], Acc *a) {
  runcsv_row(fr, row);
  int sat = 0, push = 0;
  for (int i = 0; i < MODEL_NT; i++) {
    int st = i / MODEL_NC;
    sat |= fr->saturated[i];
    push |= fr->push[i];
    a->tau_peak[st] = fmax(a->tau_peak[st], fabs(fr->tau[i]));
    a->tau_cmd_peak[st] = fmax(a->tau_cmd_peak[st], fabs(fr->tau_cmd[i]));
    a->tau_min[st] = a->n == 0 && i % MODEL_NC == 0 ? fr->tau[i] : fmin(a->tau_min[st], fr->tau[i]);
  }
  for (int st = 0; st < 2; st++) {
    const double *e = fr->err + 3 * st, *F = st ? fr->F_d : fr->F_D;
    double pos = 1e3 * hypot(e[0], e[1]), rot = DEG * fabs(e[2]);
    a->pos_max[st] = fmax(a->pos_max[st], pos);
    a->rot_max[st] = fmax(a->rot_max[st], rot);
    a->pos_sq[st] += pos * pos;
    a->pos_last[st] = pos;
    a->rot_last[st] = rot;
    a->F_peak[st] = fmax(a->F_peak[st], hypot(F[0], F[1]));
  }
  a->n_sat += sat;
  a->n_push += push;
  a->n_infeasible += fr->infeasible;
  a->n++;
}

static void fill_summary(Summary *s, const Acc *a, const SimFrame *fr, const SimDef *def) {
  static const char *const stage[2] = {"macro", "micro"};
  char key[64];
  summary_set(s, "duration_s", fr->t);
  summary_set(s, "samples", (double)a->n);
  for (int st = 0; st < 2; st++) {
#define SET(name, v) (snprintf(key, sizeof key, "%s." name, stage[st]), summary_set(s, key, (v)))
    SET("pos_err_max_mm", a->pos_max[st]);
    SET("rot_err_max_deg", a->rot_max[st]);
    SET("pos_err_final_mm", a->pos_last[st]);
    SET("rot_err_final_deg", a->rot_last[st]);
    SET("pos_err_rms_mm", a->n ? sqrt(a->pos_sq[st] / a->n) : NAN);
    SET("tau_peak_N", a->tau_peak[st]);
    SET("tau_cmd_peak_N", a->tau_cmd_peak[st]);
    SET("tau_min_N", a->tau_min[st]);
#undef SET
    summary_set(s, st ? "micro.F_d_peak_N" : "macro.F_D_peak_N", a->F_peak[st]);
  }
  summary_set(s, "improvement_ratio", a->pos_max[1] > 0 ? a->pos_max[0] / a->pos_max[1] : INFINITY);
  summary_set(s, "rot_improvement_ratio", a->rot_max[1] > 0 ? a->rot_max[0] / a->rot_max[1] : INFINITY);
  summary_set(s, "saturated_fraction", a->n ? (double)a->n_sat / a->n : NAN);
  summary_set(s, "push_fraction", a->n ? (double)a->n_push / a->n : NAN);
  summary_set(s, "infeasible_fraction", a->n ? (double)a->n_infeasible / a->n : NAN);
  summary_set(s, "solver.steps", (double)fr->stats.steps);
  summary_set(s, "solver.residual_evals", (double)fr->stats.residual_evals);
  summary_set(s, "solver.jacobian_evals", (double)fr->stats.jacobian_evals);
  summary_set(s, "solver.error_test_fails", (double)fr->stats.error_test_fails);
  summary_set(s, "solver.nonlin_conv_fails", (double)fr->stats.nonlin_conv_fails);
  summary_set(s, "solver.reinits", (double)fr->stats.reinits);
  summary_set(s, "solver.rtol", def->rtol);
  summary_set(s, "solver.wall_s", fr->stats.wall_s);
  summary_set(s, "solver.realtime_factor", fr->stats.wall_s > 0 ? fr->t / fr->stats.wall_s : INFINITY);
  summary_set(s, "solver.failed", fr->failed ? 1.0 : 0.0);
}

/* ---- figures ----------------------------------------------------------------------------- */

/* extra plot columns after the CSV ones: errors macro x, y (mm), phi (deg), micro the same */
enum { P_ERR = N_COL, P_COL = N_COL + 6 };

static int add(SvgPlot *p, const char *label, const double *t, const double *P, size_t m, int col,
               SvgStyle style) {
  return svg_series_stride(p, label, t, P + col, m, P_COL, style);
}

/* write the figure p to dir/name and free p; 0 ok */
static int save(SvgPlot *p, const char *dir, const char *name) {
  char path[4200];
  snprintf(path, sizeof path, "%s/%s", dir, name);
  return svg_plot_save(p, "t (s)", path);
}

static int write_figures(const char *dir, const double *rows, long n) {
  long stride = (n + PLOT_POINTS - 1) / PLOT_POINTS;
  size_t m = (size_t)((n + stride - 1) / stride);
  double *t = malloc(m * sizeof *t), *P = malloc(m * P_COL * sizeof *P);
  int rc = 0;
  if (!t || !P) goto fail;
  for (size_t i = 0; i < m; i++) {
    const double *r = rows + (size_t)stride * i * N_COL;
    double *q = P + i * P_COL;
    memcpy(q, r, N_COL * sizeof *q);
    t[i] = r[C_T];
    for (int k = 0; k < 3; k++) {
      double s = k == 2 ? 1.0 : 1e3;   /* m -> mm; angles are already in degrees */
      q[P_ERR + k] = s * (r[C_XD + k] - r[C_X + k]);
      q[P_ERR + 3 + k] = s * (r[C_MXD + k] - r[C_MX + k]);
    }
  }

  static const char *const pos_label[3] = {"x (m)", "y (m)", "orientation (deg)"};
  static const char *const err_label[3] = {"x error (mm)", "y error (mm)", "orientation error (deg)"};
  static const char *const tau_A_label[4] = {"tau_A1", "tau_A2", "tau_A3", "tau_A4"};
  static const char *const tau_a_label[4] = {"tau_a1", "tau_a2", "tau_a3", "tau_a4"};
  SvgPlot *p = svg_plot_begin("Fig. 16: closed-loop tracking", 3);
  if (!p) goto fail;
  for (int k = 0; k < 3; k++) {
    svg_panel(p, pos_label[k]);
    rc |= add(p, k == 2 ? "desired (phi_d = psi_d)" : "desired", t, P, m, C_XD + k, SVG_SOLID);
    rc |= add(p, "macro X", t, P, m, C_X + k, SVG_DASHED);
    rc |= add(p, "micro x", t, P, m, C_MX + k, SVG_DOTTED);
  }
  rc |= save(p, dir, "fig16_tracking.svg");

  if (!(p = svg_plot_begin("Fig. 17: tracking errors, macro (solid) and micro (dashed)", 3))) goto fail;
  for (int k = 0; k < 3; k++) {
    svg_panel(p, err_label[k]);
    rc |= add(p, "macro", t, P, m, P_ERR + k, SVG_SOLID);
    rc |= add(p, "micro", t, P, m, P_ERR + 3 + k, SVG_DASHED);
  }
  rc |= save(p, dir, "fig17_errors.svg");

  if (!(p = svg_plot_begin("Fig. 18: closed-loop actuator forces", 3))) goto fail;
  svg_panel(p, "tau_A (N)");
  for (int i = 0; i < 4; i++) rc |= add(p, tau_A_label[i], t, P, m, C_TAU_A + i, SVG_SOLID);
  svg_panel(p, "tau_a (N)");
  for (int i = 0; i < 4; i++) rc |= add(p, tau_a_label[i], t, P, m, C_TAU_a + i, SVG_SOLID);
  svg_panel(p, "disturbance (N)");
  rc |= add(p, "F_Dx (macro)", t, P, m, C_FD, SVG_SOLID);
  rc |= add(p, "F_Dy (macro)", t, P, m, C_FD + 1, SVG_SOLID);
  rc |= add(p, "F_dx (micro)", t, P, m, C_Fd, SVG_DASHED);
  rc |= add(p, "F_dy (micro)", t, P, m, C_Fd + 1, SVG_DASHED);
  rc |= save(p, dir, "fig18_actuator_forces.svg");
  free(t);
  free(P);
  return rc ? -1 : 0;
fail:
  free(t);
  free(P);
  return -1;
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

static int run_eigen(const SimDef *def) {
  static EigenReport r;
  char err[256];
  if (eigen_closed_loop(def, &r, err, sizeof err)) {
    fprintf(stderr, "mmsim run: %s\n", err);
    return 3;
  }
  return eigen_write_json(&r, def->name, stdout) ? 1 : 0;
}

/* ---- --replay ---------------------------------------------------------------------------- */

typedef struct ReplayRows {
  FILE *csv;
  Acc acc;
} ReplayRows;

static int replay_row(void *user, const SimFrame *f) {
  ReplayRows *r = user;
  double row[N_COL];
  take_sample(f, row, &r->acc);
  return runcsv_write_row(r->csv, row);
}

/* the assertions against the summary; 0 all hold, 1 one failed */
static int check_asserts(const RunOpts *o, const Summary *sum) {
  int rc = 0;
  for (int i = 0; i < o->n_assert; i++) {
    const Assertion *a = &o->asserts[i];
    double v = sum->value[a->key];
    if (assertion_holds(a, sum)) {
      printf("assert ok: %s (%s = %.9g)\n", a->text, summary_key(a->key), v);
    } else {
      fprintf(stderr, "mmsim run: assertion failed: %s (%s = %.9g)\n", a->text, summary_key(a->key), v);
      rc = 1;
    }
  }
  return rc;
}

/* the recording's scenario, then its commands at their times, through the same code as the
 * server (codec_command_apply), so the rows come out as the server's --record-csv did */
static int run_replay(const RunOpts *o) {
  static RecordLine rl;          /* a Command: 9 kB */
  static ReplayRows rows;
  SimDef def;
  Sim *sim = NULL;
  FILE *in = NULL;
  char *line = NULL, err[1024], path[4200];
  size_t cap = 0;
  long lineno = 0, n_commands = 0, n_diverged = 0;
  int rc = 2, have_def = 0, ended = 0;
  CommandSampler smp = {0};
  memset(&rows, 0, sizeof rows);

  if (!(in = fopen(o->replay, "r"))) {
    fprintf(stderr, "mmsim run: --replay '%s': %s\n", o->replay, strerror(errno));
    return 2;
  }
  ssize_t len = getline(&line, &cap, in);
  lineno = 1;
  CommandLimits lim = codec_command_limits(1e300);
  int prc = len > 0 ? codec_record_parse(line, (size_t)len, &lim, &rl, &def, err, sizeof err) : -1;
  if (prc != 0 || rl.kind != REC_SCENARIO) {
    fprintf(stderr, "mmsim run: --replay '%s': line 1: %s\n", o->replay,
            len <= 0 ? "empty file (expected the scenario line)"
                     : prc == 0 ? "expected the scenario line" : err);
    goto done;
  }
  have_def = 1;
  lim = codec_command_limits(def.force_limit);
  if (make_dirs(o->out_dir) != 0) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", o->out_dir, strerror(errno));
    goto done;
  }
  if (!(rows.csv = open_out(o->out_dir, "run.csv", path, sizeof path))) {
    fprintf(stderr, "mmsim run: cannot write '%s': %s\n", path, strerror(errno));
    goto done;
  }
  if (!(sim = sim_create(&def, err, sizeof err))) {
    fprintf(stderr, "mmsim run: --replay: solver failure: %s\n", err);
    rc = 3;
    goto done;
  }
  fputs(runcsv_header, rows.csv);
  smp.rate_hz = def.output_rate;
  smp.row = replay_row;
  smp.user = &rows;
  codec_sampler_restart(&smp, sim);
  while (!ended && (len = getline(&line, &cap, in)) > 0) {
    lineno++;
    if (len == 1 && line[0] == '\n') continue;
    if (codec_record_parse(line, (size_t)len, &lim, &rl, NULL, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: %s\n", o->replay, lineno, err);
      goto done;
    }
    const SimFrame *f = sim_frame(sim);
    if (rl.t < f->t) {
      fprintf(stderr, "mmsim run: --replay '%s': line %ld: t = %.17g is before the simulation's %.17g\n",
              o->replay, lineno, rl.t, f->t);
      goto done;
    }
    /* a solver failure stops the advance where the server's did: the failure line says where */
    codec_sampler_advance(&smp, sim, rl.t);
    if (rl.kind == REC_END) {
      ended = 1;
    } else if (rl.kind == REC_COMMAND) {
      CommandApplied a;
      CommandError e;
      n_commands++;
      if (codec_command_apply(sim, &smp, &rl.cmd, def.output_rate, &lim, &a, &e) != 0 || a.reset_failed) {
        fprintf(stderr, "mmsim run: --replay: line %ld: %s at t = %.9g failed on replay: %s\n", lineno,
                codec_command_name(rl.cmd.type), rl.t, e.message[0] ? e.message : sim_error(sim));
        n_diverged++;
      }
    }
  }
  if (!ended) fprintf(stderr, "mmsim run: --replay '%s': no end line (the server did not stop cleanly?); "
                              "replayed up to the last line\n", o->replay);
  Summary sum;
  summary_init(&sum, def.name);
  fill_summary(&sum, &rows.acc, sim_frame(sim), &def);
  if (sim_frame(sim)->failed) {
    snprintf(sum.status, sizeof sum.status, "failed");
    snprintf(sum.message, sizeof sum.message, "%s", sim_error(sim));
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
         o->replay, rows.acc.n, sim_frame(sim)->t);
  rc = check_asserts(o, &sum);
  if (n_diverged) {
    fprintf(stderr, "mmsim run: --replay: %ld commands the server had accepted failed on replay\n", n_diverged);
    rc = 1;
  }
done:
  if (rows.csv) fclose(rows.csv);
  free(line);
  fclose(in);
  sim_destroy(sim);
  if (have_def) codec_scenario_free(&def);
  return rc;
}

int cli_run(int argc, char **argv) {
  RunOpts o;
  SimDef def;
  Sim *sim = NULL;
  FILE *csv = NULL, *js = NULL;
  double *rows = NULL;
  char err[1024], path[4200];
  int rc = parse_args(argc, argv, &o);
  if (rc) return rc == 1 ? 0 : rc;
  if (o.replay) return run_replay(&o);
  if ((rc = load_def(&o, &def)) != 0) return rc;
  if (o.eigen) {
    rc = run_eigen(&def);
    codec_scenario_free(&def);
    return rc;
  }

  /* samples at k / output_rate, and the end of the run if it falls between two */
  double rate = def.output_rate, T = def.duration;
  double kmax = floor(T * rate + 1e-9);
  if (kmax + 2 > (double)MAX_SAMPLES) {
    fprintf(stderr, "mmsim run: duration x output_rate gives more than %ld samples\n", MAX_SAMPLES);
    rc = 2;
    goto done;
  }
  long n_k = (long)kmax + 1, n_samples = n_k + (kmax / rate < T * (1 - 1e-12) ? 1 : 0);

  if (make_dirs(o.out_dir) != 0) {
    fprintf(stderr, "mmsim run: --out '%s': cannot create the directory: %s\n", o.out_dir, strerror(errno));
    rc = 2;
    goto done;
  }
  if (!(csv = open_out(o.out_dir, "run.csv", path, sizeof path))) {
    fprintf(stderr, "mmsim run: cannot write '%s': %s\n", path, strerror(errno));
    rc = 2;
    goto done;
  }
  if (!(rows = malloc((size_t)n_samples * N_COL * sizeof *rows))) {
    fprintf(stderr, "mmsim run: out of memory for %ld samples\n", n_samples);
    rc = 1;
    goto done;
  }
  if (!(sim = sim_create(&def, err, sizeof err))) {
    fprintf(stderr, "mmsim run: solver failure: %s\n", err);
    rc = 3;
    goto done;
  }

  Summary sum;
  Acc acc;
  memset(&acc, 0, sizeof acc);
  summary_init(&sum, def.name);
  fputs(runcsv_header, csv);
  int tty = isatty(STDERR_FILENO), last_pct = -1;
  long k = 0;
  for (; k < n_samples; k++) {
    double t = k < n_k ? (double)k / rate : T;
    if (k > 0 && sim_advance(sim, t) != 0) {
      snprintf(sum.status, sizeof sum.status, "failed");
      snprintf(sum.message, sizeof sum.message, "%s", sim_error(sim));
      break;
    }
    double *row = rows + (size_t)k * N_COL;
    take_sample(sim_frame(sim), row, &acc);
    runcsv_write_row(csv, row);
    if (tty) progress(t, T, &last_pct);
  }
  if (tty) fputs("\n", stderr);
  fill_summary(&sum, &acc, sim_frame(sim), &def);
  if (ferror(csv) | fclose(csv)) {
    csv = NULL;
    fprintf(stderr, "mmsim run: writing '%s/run.csv' failed\n", o.out_dir);
    rc = 1;
    goto done;
  }
  csv = NULL;
  if (write_figures(o.out_dir, rows, k) != 0) {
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
         acc.pos_max[0], acc.rot_max[0], acc.pos_max[1], acc.rot_max[1],
         summary_get(&sum, "improvement_ratio"));
  printf("  tension peak macro %.5g N, micro %.5g N; saturated %.3g, push %.3g of the samples\n",
         acc.tau_peak[0], acc.tau_peak[1], summary_get(&sum, "saturated_fraction"),
         summary_get(&sum, "push_fraction"));
  rc = check_asserts(&o, &sum);
done:
  if (csv) fclose(csv);
  if (js) fclose(js);
  free(rows);
  sim_destroy(sim);
  codec_scenario_free(&def);
  return rc;
}
