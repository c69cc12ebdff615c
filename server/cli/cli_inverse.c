/* `mmsim inverse`: the open-loop inverse dynamics study of paper §5.1 along a scenario's
 * trajectory, on the generic model of every robot (sim/inverse.h): inverse.csv (every sample),
 * summary.json (peaks and shares) and Figs 9–14 as SVG. A short-form (params) scenario is read
 * into the body-named definition (ssim_def_from_planar) and keeps the short form's column names
 * (F_M_x_N, tau_A1_N, ...; docs/inverse.md); a body-named one gets the robot's (LCM.F_t0, tau0_N). */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/inverse_out.h"
#include "cli/scenario_load.h"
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
  "Open-loop inverse dynamics along the scenario's trajectory (paper section 5.1, Fig. 8), for\n"
  "every robot: the wrench the cables must apply, F_t = M acc + h - F_ext, and the minimum-norm\n"
  "tensions tau_t = -W^+ F_t, with and without the cables' inertia (density 0) and with and\n"
  "without the scenario's disturbances.\n\n"
  "  --scenario FILE  scenario JSON (docs/scenario.md); default " DEFAULT_SCENARIO "\n"
  "                   (the built-in paper scenario if that file is not there)\n"
  "  --out DIR        output folder, created if missing\n"
  "  --rate HZ        samples per second; default the scenario's output_rate\n\n"
  "writes DIR/inverse.csv (one row per sample, header with units), DIR/summary.json (peaks\n"
  "and shares, docs/inverse.md) and DIR/fig09.svg .. DIR/fig14.svg (the paper's Figs 9-14;\n"
  "11 and 12 for robots of two bodies or more). The short form's scenario (params) keeps the\n"
  "paper's column names; a body-named one names them by its robot's bodies and cables.\n"
  "exit status: 0 ok, 1 run-time failure (LAPACK, I/O), 2 bad usage or bad input.\n";

/* the scenario of FILE (or the default) as the body-named definition; *short_form 1 for the
 * short form (params). 0 ok, else the exit status (printed). */
static int load(const char *scenario, SpatialDef *def, int *short_form) {
  struct stat sb;
  if (scenario || stat(DEFAULT_SCENARIO, &sb) == 0)
    return cli_load_scenario("mmsim inverse", scenario ? scenario : DEFAULT_SCENARIO, def, short_form);
  fprintf(stderr, "mmsim inverse: no %s here, using the built-in paper scenario\n", DEFAULT_SCENARIO);
  SimDef p = sim_default_def();
  *short_form = 1;
  return cli_scenario_from_planar("mmsim inverse", &p, def);
}

int cli_inverse(int argc, char **argv) {
  const char *scenario = NULL, *out_dir = NULL, *rate_s = NULL;
  SpatialDef *def = calloc(1, sizeof *def);
  Inverse *inv = malloc(sizeof *inv);
  InverseSample *samples = NULL;
  InverseStudy st;
  char err[2048];
  double rate;
  long n, failed_k = 0;
  int rc = 1, loaded = 0, short_form = 0;

  if (!def || !inv) {
    fprintf(stderr, "mmsim inverse: out of memory\n");
    goto done;
  }
  for (int i = 1; i < argc; i++) {
    int r;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      rc = 0;
      goto done;
    }
    if ((r = cli_option_value(argc, argv, &i, "--scenario", &scenario)) == 0 &&
        (r = cli_option_value(argc, argv, &i, "--out", &out_dir)) == 0 &&
        (r = cli_option_value(argc, argv, &i, "--rate", &rate_s)) == 0) {
      fprintf(stderr, "mmsim inverse: unknown option '%s'\n%s", argv[i], usage_text);
      rc = 2;
      goto done;
    }
    if (r < 0) {
      fprintf(stderr, "mmsim inverse: %s needs a value\n", argv[i]);
      rc = 2;
      goto done;
    }
  }
  if (!out_dir || !*out_dir) {
    fprintf(stderr, "mmsim inverse: --out DIR is required\n%s", usage_text);
    rc = 2;
    goto done;
  }
  if ((rc = load(scenario, def, &short_form)) != 0) goto done;
  loaded = 1;
  rc = 2;
  rate = def->output_rate;
  if (rate_s) {
    char *end;
    errno = 0;
    rate = strtod(rate_s, &end);
    if (end == rate_s || *end || errno || !isfinite(rate) || rate <= 0) {
      fprintf(stderr, "mmsim inverse: --rate: expected a positive number of Hz (got '%s')\n", rate_s);
      goto done;
    }
  }
  if (!(def->duration >= 0) || def->duration * rate > (double)(MAX_SAMPLES - 1)) {
    fprintf(stderr, "mmsim inverse: --rate: %g Hz over %g s is more than %ld samples\n", rate, def->duration,
            MAX_SAMPLES);
    goto done;
  }
  if (inverse_init(inv, def, err, sizeof err)) {
    fprintf(stderr, "mmsim inverse: %s\n", err);
    goto done;
  }
  rc = 1;
  n = inverse_n_samples(def->duration, rate);
  if (!(samples = calloc((size_t)n, sizeof *samples))) {
    fprintf(stderr, "mmsim inverse: out of memory\n");
    goto done;
  }
  if (inverse_run(inv, rate, n, samples, &st, &failed_k)) {
    fprintf(stderr, "mmsim inverse: LAPACK failed at t = %.9g s\n", (double)failed_k / rate);
    goto done;
  }
  if (cli_make_dirs(out_dir)) {
    fprintf(stderr, "mmsim inverse: cannot create '%s': %s\n", out_dir, strerror(errno));
    goto done;
  }
  InverseOut out = {inv, samples, n, &st, rate, short_form};
  if (inverse_out_csv(&out, out_dir) || inverse_out_summary(&out, out_dir) || inverse_out_figures(&out, out_dir))
    goto done;
  printf("%s: %ld samples; %s F peak |%s| %.6g %s, limb share of it %.3g\n", def->name, st.n,
         short_form ? "macro" : def->robot.body[0].name, inv->per_body == 3 ? "mz" : "fz", st.F_peak[2],
         inv->per_body == 3 ? "N m" : "N", st.limb_share[2]);
  rc = 0;
done:
  free(samples);
  free(inv);
  if (loaded) codec_spatial_scenario_free(def);
  free(def);
  return rc;
}
