/* The wind-record replay of spatial runs (cli_wind.h): §5.1's measured wind, on any body. */
#include "cli/cli_wind.h"

#include "cli/args.h"
#include "codec/codec.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int cli_wind_option(int argc, char **argv, int *i, CliWind *w) {
  const char *v;
  int r;
  if ((r = cli_option_value(argc, argv, i, "--wind-csv", &w->csv)) ||
      (r = cli_option_value(argc, argv, i, "--wind-target", &w->target)))
    return r < 0 ? (fprintf(stderr, "mmsim run: %s needs a value\n", argv[*i]), -1) : 1;
  if (!(r = cli_option_value(argc, argv, i, "--wind-scale", &v))) return 0;
  char *end;
  if (r < 0 || !(w->scale = strtod(v, &end), *end == '\0' && isfinite(w->scale)))
    return fprintf(stderr, "mmsim run: --wind-scale: expected a finite number\n"), -1;
  return 1;
}

int cli_wind_apply(const CliWind *w, SpatialDef *def, char *err, size_t errlen) {
  const Robot *r = &def->robot;
  if (!w->csv) return (w->target || !isnan(w->scale)) ? snprintf(err, errlen, "--wind-scale and --wind-target need --wind-csv"), -1 : 0;
  int j = w->target ? -1 : 0;
  for (int k = 0; w->target && k < r->n_bodies; k++)
    if (strcmp(r->body[k].name, w->target) == 0 || (k < 2 && strcmp(k ? "micro" : "macro", w->target) == 0)) j = k;
  if (j < 0) {
    int n = snprintf(err, errlen, "--wind-target: the robot has no body '%s' (its bodies:", w->target);
    for (int k = 0; k < r->n_bodies && n > 0 && (size_t)n < errlen; k++)
      n += snprintf(err + n, errlen - (size_t)n, "%s %s", k ? "," : "", r->body[k].name);
    if (n > 0 && (size_t)n < errlen) snprintf(err + n, errlen - (size_t)n, ")");
    return -1;
  }
  char *text = NULL, msg[512];
  size_t len = 0;
  Disturbance d = {.kind = DIST_CSV, .target = j, .six = r->dim == 3, .scale = isnan(w->scale) ? 1.0 : w->scale};
  if (codec_read_file(w->csv, w->csv, &text, &len, msg, sizeof msg)) return snprintf(err, errlen, "--wind-csv: %s", msg), -1;
  int rc = forceseries_parse(text, len, dist_axes(&d), &d.csv, msg, sizeof msg);
  free(text);
  if (rc) return snprintf(err, errlen, "--wind-csv '%s': %s", w->csv, msg), -1;
  /* the record replaces what the scenario applies to that body */
  int n = 0;
  for (int i = 0; i < def->n_dist; i++) {
    if (def->dist[i].target == j) dist_free(&def->dist[i]);
    else def->dist[n++] = def->dist[i];
  }
  def->n_dist = n;
  if (n >= SIM_MAX_DIST) {
    forceseries_free(&d.csv);
    return snprintf(err, errlen, "--wind-csv: the scenario already has %d disturbances", n), -1;
  }
  def->dist[def->n_dist++] = d;
  return 0;
}
