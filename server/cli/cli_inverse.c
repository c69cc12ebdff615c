/* `mmsim inverse`: the open-loop inverse dynamics study of paper §5.1 along a scenario's
 * trajectory: inverse.csv (every sample), summary.json (peaks and shares) and Figs 9–14 as SVG. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/svg.h"
#include "codec/codec.h"
#include "sim/inverse.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#define DEFAULT_SCENARIO "scenarios/paper.json"
#define MAX_SAMPLES 10000000L

static const char usage_text[] =
  "usage: mmsim inverse [--scenario FILE] --out DIR [--rate HZ]\n"
  "Open-loop inverse dynamics along the scenario's trajectory (paper section 5.1, Fig. 8):\n"
  "the Cartesian force the cables must apply, F_t = Mass qdd + bias - F_ext, and the\n"
  "minimum-norm actuator forces tau_t = -(J_t^T)^+ F_t, with and without limb inertia\n"
  "(rho = 0) and with and without the scenario's disturbances.\n\n"
  "  --scenario FILE  scenario JSON (docs/scenario.md); default " DEFAULT_SCENARIO "\n"
  "                   (the built-in paper scenario if that file is not there)\n"
  "  --out DIR        output folder, created if missing\n"
  "  --rate HZ        samples per second; default the scenario's output_rate\n\n"
  "writes DIR/inverse.csv (one row per sample, header with units), DIR/summary.json (peaks\n"
  "and shares, docs/inverse.md) and DIR/fig09.svg .. DIR/fig14.svg (the paper's Figs 9-14).\n"
  "exit status: 0 ok, 1 run-time failure (LAPACK, I/O), 2 bad usage or bad input.\n";

/* ---- csv ---------------------------------------------------------------------------------- */

/* column groups of inverse.csv: the order first, then what Figs 11–14 also need */
typedef struct Column {
  const char *name;     /* prefix of the column names */
  size_t offset;        /* of the first value in InverseSample */
  int n;                /* 3 (x, y, angle) or 4 (cables) */
  const char *angle;    /* name of the third of 3: phi, psi, or tau for a disturbance */
} Column;

#define COL(name, field, first, n, angle) \
  {name, offsetof(InverseSample, field) + (first) * sizeof(double), n, angle}
static const Column columns[] = {
  COL("F_M", F_t, 0, 3, "phi"),
  COL("F_M_nolimb", F_t_rigid, 0, 3, "phi"),
  COL("F_m", F_t, 3, 3, "psi"),
  COL("tau_A", tau, 0, 4, NULL),
  COL("tau_A_nolimb", tau_rigid, 0, 4, NULL),
  COL("tau_a", tau, 4, 4, NULL),
  COL("F_D", F_ext, 0, 3, "tau"),
  COL("F_d", F_ext, 3, 3, "tau"),
  COL("F_m_nolimb", F_t_rigid, 3, 3, "psi"),
  COL("tau_a_nolimb", tau_rigid, 4, 4, NULL),
  COL("F_M_dist", F_t_dist, 0, 3, "phi"),
  COL("F_m_dist", F_t_dist, 3, 3, "psi"),
  COL("tau_A_dist", tau_dist, 0, 4, NULL),
  COL("tau_a_dist", tau_dist, 4, 4, NULL),
};
#define N_COLUMNS ((int)(sizeof columns / sizeof columns[0]))

static const double *sample_values(const InverseSample *s, const Column *c) {
  return (const double *)((const char *)s + c->offset);
}

static int write_csv(const char *path, const InverseSample *s, long n) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fputs("t_s", f);
  for (int c = 0; c < N_COLUMNS; c++) {
    const Column *col = &columns[c];
    if (col->n == 3) {
      fprintf(f, ",%s_x_N,%s_y_N,%s_%s_Nm", col->name, col->name, col->name, col->angle);
    } else {
      for (int i = 0; i < 4; i++) fprintf(f, ",%s%d_N", col->name, i + 1);
    }
  }
  fputc('\n', f);
  for (long k = 0; k < n; k++) {
    fprintf(f, "%.9g", s[k].t);
    for (int c = 0; c < N_COLUMNS; c++) {
      const double *v = sample_values(&s[k], &columns[c]);
      for (int i = 0; i < columns[c].n; i++) fprintf(f, ",%.9g", v[i]);
    }
    fputc('\n', f);
  }
  if (ferror(f)) {
    fclose(f);
    return -1;
  }
  return fclose(f);
}

/* ---- summary ------------------------------------------------------------------------------ */

static cJSON *numbers(const double *v, int n) {
  cJSON *a = cJSON_CreateArray();
  for (int i = 0; a && i < n; i++) {
    cJSON *x = isfinite(v[i]) ? cJSON_CreateNumber(v[i]) : cJSON_CreateNull();
    if (!x || !cJSON_AddItemToArray(a, x)) {
      cJSON_Delete(x);
      cJSON_Delete(a);
      return NULL;
    }
  }
  return a;
}

/* adds key: [n numbers] to obj; 0 ok, -1 out of memory */
static int add_numbers(cJSON *obj, const char *key, const double *v, int n) {
  cJSON *a = numbers(v, n);
  if (!a || !cJSON_AddItemToObject(obj, key, a)) {
    cJSON_Delete(a);
    return -1;
  }
  return 0;
}

/* adds key: v (null if not finite) to obj; 0 ok, -1 out of memory */
static int add_number(cJSON *obj, const char *key, double v) {
  return (isfinite(v) ? cJSON_AddNumberToObject(obj, key, v) : cJSON_AddNullToObject(obj, key)) ? 0 : -1;
}

/* summary.json: the keys of issue 3 (docs/inverse.md), all without disturbance except under
 * "disturbance" */
static cJSON *summary_json(const InverseStudy *st, const SimDef *def, double rate) {
  static const char *const stage_key[2] = {"macro", "micro"};
  cJSON *root = cJSON_CreateObject(), *o;
  if (!root) return NULL;
  if (!cJSON_AddStringToObject(root, "scenario", def->name) ||
      !cJSON_AddNumberToObject(root, "samples", (double)st->n) ||
      !cJSON_AddNumberToObject(root, "rate_hz", rate) ||
      !cJSON_AddNumberToObject(root, "duration_s", def->duration))
    goto fail;
  for (int s = 0; s < 2; s++) {
    if (!(o = cJSON_AddObjectToObject(root, stage_key[s])) ||
        add_numbers(o, "F_peak", st->F_peak[s], 3) ||
        add_numbers(o, "F_peak_no_limb", st->F_peak_no_limb[s], 3) ||
        add_numbers(o, "limb_share", st->limb_share[s], 3) ||
        add_numbers(o, "tau_peak", st->tau_peak[s], MODEL_NC) ||
        add_numbers(o, "tau_peak_no_limb", st->tau_peak_no_limb[s], MODEL_NC))
      goto fail;
  }
  // the disturbance acts on the macro platform in the paper: its keys are the macro figures
  if (!(o = cJSON_AddObjectToObject(root, "disturbance")) ||
      add_numbers(o, "F_peak", st->F_peak_dist[0], 3) ||
      add_numbers(o, "share", st->dist_share[0], 3) ||
      add_numbers(o, "tau_peak", st->tau_peak_dist[0], MODEL_NC) ||
      add_numbers(o, "micro_F_peak", st->F_peak_dist[1], 3) ||
      add_numbers(o, "micro_share", st->dist_share[1], 3) ||
      add_numbers(o, "micro_tau_peak", st->tau_peak_dist[1], MODEL_NC) ||
      add_number(o, "push_fraction", st->push_fraction_dist) ||
      add_number(root, "push_fraction", st->push_fraction) ||
      add_number(root, "svd_fallbacks", (double)st->svd_used))
    goto fail;
  return root;
fail:
  cJSON_Delete(root);
  return NULL;
}

/* ---- figures ------------------------------------------------------------------------------ */

/* one panel per component k0..k0+n-1 of the given fields; -1 on failure */
typedef struct Line {
  size_t offset;        /* of the field in InverseSample */
  double sign;          /* +1, or -1 to plot the opposite */
  const char *label;
  SvgStyle style;
} Line;

static int figure(const char *dir, const char *file, const char *title, const InverseSample *s,
                  long n, const double *t, double *buf, int k0, int n_panels,
                  const char *const ylabels[], const Line *lines, int n_lines) {
  char path[4096];
  SvgPlot *p = svg_plot_begin(title, n_panels);
  if (!p) return -1;
  for (int j = 0; j < n_panels; j++) {
    svg_panel(p, ylabels[j]);
    for (int l = 0; l < n_lines; l++) {
      for (long k = 0; k < n; k++)
        buf[k] = lines[l].sign * ((const double *)((const char *)&s[k] + lines[l].offset))[k0 + j];
      if (svg_series(p, lines[l].label, t, buf, (size_t)n, lines[l].style)) {
        svg_plot_free(p);
        return -1;
      }
    }
  }
  snprintf(path, sizeof path, "%s/%s", dir, file);
  return svg_plot_save(p, "t (s)", path);
}

static int figures(const char *dir, const InverseSample *s, long n) {
  static const char *const yM[3] = {"F_X (N)", "F_Y (N)", "F_phi (N m)"};
  static const char *const ym[3] = {"F_x (N)", "F_y (N)", "F_psi (N m)"};
  static const char *const yA[4] = {"tau_A1 (N)", "tau_A2 (N)", "tau_A3 (N)", "tau_A4 (N)"};
  static const char *const ya[4] = {"tau_a1 (N)", "tau_a2 (N)", "tau_a3 (N)", "tau_a4 (N)"};
  const Line limb[2] = {{offsetof(InverseSample, F_t), 1, "total", SVG_SOLID},
                        {offsetof(InverseSample, F_t_rigid), 1, "neglecting limb inertia", SVG_DASHED}};
  const Line limb_tau[2] = {{offsetof(InverseSample, tau), 1, "total", SVG_SOLID},
                            {offsetof(InverseSample, tau_rigid), 1, "neglecting limb inertia", SVG_DASHED}};
  const Line gust[3] = {{offsetof(InverseSample, F_t_dist), 1, "with disturbance", SVG_SOLID},
                        {offsetof(InverseSample, F_t), 1, "without disturbance", SVG_DASHED},
                        {offsetof(InverseSample, F_ext), -1, "-F_D (the disturbance, opposed)", SVG_DOTTED}};
  const Line gust_tau[2] = {{offsetof(InverseSample, tau_dist), 1, "with disturbance", SVG_SOLID},
                            {offsetof(InverseSample, tau), 1, "without disturbance", SVG_DASHED}};
  double *t = malloc((size_t)n * sizeof *t), *buf = malloc((size_t)n * sizeof *buf);
  int rc = -1;
  if (!t || !buf) goto done;
  for (long k = 0; k < n; k++) t[k] = s[k].t;
  if (figure(dir, "fig09.svg", "Fig. 9: Cartesian forces of the macro manipulator F_M", s, n, t,
             buf, 0, 3, yM, limb, 2) ||
      figure(dir, "fig10.svg", "Fig. 10: actuator forces of the macro manipulator tau_A", s, n, t,
             buf, 0, 4, yA, limb_tau, 2) ||
      figure(dir, "fig11.svg", "Fig. 11: Cartesian forces of the micro manipulator F_m", s, n, t,
             buf, 3, 3, ym, limb, 2) ||
      figure(dir, "fig12.svg", "Fig. 12: actuator forces of the micro manipulator tau_a", s, n, t,
             buf, 4, 4, ya, limb_tau, 2) ||
      figure(dir, "fig13.svg", "Fig. 13: Cartesian forces of the macro manipulator F_M with the disturbance",
             s, n, t, buf, 0, 3, yM, gust, 3) ||
      figure(dir, "fig14.svg", "Fig. 14: actuator forces of the macro manipulator tau_A with the disturbance",
             s, n, t, buf, 0, 4, yA, gust_tau, 2))
    goto done;
  rc = 0;
done:
  free(t);
  free(buf);
  return rc;
}

/* ---- the command -------------------------------------------------------------------------- */

static int make_dir(const char *dir) {
  struct stat sb;
  if (mkdir(dir, 0777) == 0) return 0;
  if (errno == EEXIST && stat(dir, &sb) == 0 && S_ISDIR(sb.st_mode)) return 0;
  if (errno == EEXIST) errno = ENOTDIR;
  return -1;
}

int cli_inverse(int argc, char **argv) {
  const char *scenario = NULL, *out_dir = NULL, *rate_s = NULL;
  SimDef def;
  Inverse *inv = NULL;
  InverseSample *samples = NULL;
  InverseStudy st;
  cJSON *summary = NULL;
  char err[1024], path[4096];
  double rate;

  /* a dim-3 robot or a dim-2 robot of another shape than the paper's: a spatial study (cli_spatial.c) */
  const char *spatial = cli_find_option(argc, argv, "--scenario");
  if (spatial && codec_scenario_is_spatial(spatial)) return cli_inverse_spatial(argc, argv);
  long n, failed_k = 0;
  int rc = 1, loaded = 0;
  struct stat sb;

  for (int i = 1; i < argc; i++) {
    int r;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      return 0;
    }
    if ((r = cli_option_value(argc, argv, &i, "--scenario", &scenario)) == 0 &&
        (r = cli_option_value(argc, argv, &i, "--out", &out_dir)) == 0 &&
        (r = cli_option_value(argc, argv, &i, "--rate", &rate_s)) == 0) {
      fprintf(stderr, "mmsim inverse: unknown option '%s'\n%s", argv[i], usage_text);
      return 2;
    }
    if (r < 0) {
      fprintf(stderr, "mmsim inverse: %s needs a value\n", argv[i]);
      return 2;
    }
  }
  if (!out_dir || !*out_dir) {
    fprintf(stderr, "mmsim inverse: --out DIR is required\n%s", usage_text);
    return 2;
  }

  if (scenario || stat(DEFAULT_SCENARIO, &sb) == 0) {
    const char *file = scenario ? scenario : DEFAULT_SCENARIO;
    if (codec_load_scenario_file(file, &def, err, sizeof err)) {
      fprintf(stderr, "mmsim inverse: %s\n", err);
      return 2;
    }
    loaded = 1;
  } else {
    fprintf(stderr, "mmsim inverse: no %s here, using the built-in paper scenario\n", DEFAULT_SCENARIO);
    def = sim_default_def();
  }

  rate = def.output_rate;
  if (rate_s) {
    char *end;
    errno = 0;
    rate = strtod(rate_s, &end);
    if (end == rate_s || *end || errno || !isfinite(rate) || rate <= 0) {
      fprintf(stderr, "mmsim inverse: --rate: expected a positive number of Hz (got '%s')\n", rate_s);
      rc = 2;
      goto done;
    }
  }
  if (!(def.duration >= 0) || def.duration * rate > (double)(MAX_SAMPLES - 1)) {
    fprintf(stderr, "mmsim inverse: --rate: %g Hz over %g s is more than %ld samples\n", rate,
            def.duration, MAX_SAMPLES);
    rc = 2;
    goto done;
  }
  n = inverse_n_samples(def.duration, rate);

  if (!(inv = malloc(sizeof *inv)) || !(samples = calloc((size_t)n, sizeof *samples))) {
    fprintf(stderr, "mmsim inverse: out of memory\n");
    goto done;
  }
  if (inverse_init(inv, &def, err, sizeof err)) {
    fprintf(stderr, "mmsim inverse: %s\n", err);
    rc = 2;
    goto done;
  }
  if (inverse_run(inv, rate, n, samples, &st, &failed_k)) {
    fprintf(stderr, "mmsim inverse: LAPACK failed at t = %.9g s\n", (double)failed_k / rate);
    goto done;
  }

  if (make_dir(out_dir)) {
    fprintf(stderr, "mmsim inverse: cannot create '%s': %s\n", out_dir, strerror(errno));
    goto done;
  }
  snprintf(path, sizeof path, "%s/inverse.csv", out_dir);
  if (write_csv(path, samples, n)) {
    fprintf(stderr, "mmsim inverse: cannot write '%s': %s\n", path, strerror(errno));
    goto done;
  }
  if (!(summary = summary_json(&st, &def, rate))) {
    fprintf(stderr, "mmsim inverse: out of memory\n");
    goto done;
  }
  snprintf(path, sizeof path, "%s/summary.json", out_dir);
  if (codec_write_file(path, summary, err, sizeof err)) {
    fprintf(stderr, "mmsim inverse: %s\n", err);
    goto done;
  }
  if (figures(out_dir, samples, n)) {
    fprintf(stderr, "mmsim inverse: cannot write the figures in '%s': %s\n", out_dir, strerror(errno));
    goto done;
  }
  rc = 0;
done:
  cJSON_Delete(summary);
  free(samples);
  free(inv);
  if (loaded) codec_scenario_free(&def);
  return rc;
}
