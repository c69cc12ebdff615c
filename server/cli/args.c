/* Command-line option helpers shared by the mmsim subcommands. */
#include "cli/args.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>

#include "sim/sim.h"

int cli_option_value(int argc, char **argv, int *i, const char *name, const char **out) {
  size_t n = strlen(name);
  if (strncmp(argv[*i], name, n) != 0) return 0;
  if (argv[*i][n] == '=') {
    *out = argv[*i] + n + 1;
    return 1;
  }
  if (argv[*i][n] != '\0') return 0;
  if (*i + 1 >= argc) return -1;
  *out = argv[++*i];
  return 1;
}

const char *cli_find_option(int argc, char **argv, const char *name) {
  for (int i = 1; i < argc; i++) {
    const char *v = NULL;
    if (cli_option_value(argc, argv, &i, name, &v) == 1) return v;
  }
  return NULL;
}

int cli_spec_arg(const char *cmd, const char *usage, int with_progress, int argc, char **argv, int *i, CliSpecArgs *a) {
  const char *arg = argv[*i];
  int r;
  if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) return fputs(usage, stdout), 1;
  if (strcmp(arg, "--resume") == 0) return a->resume = 1, 0;
  if (with_progress && strcmp(arg, "--progress") == 0) return a->progress = 1, 0;
  if ((r = cli_option_value(argc, argv, i, "--out", &a->out_dir)) != 0)
    return r > 0 ? 0 : (fprintf(stderr, "mmsim %s: --out needs a value\n", cmd), 2);
  if (arg[0] == '-' && arg[1]) return fprintf(stderr, "mmsim %s: unknown option '%s' (see mmsim %s --help)\n", cmd, arg, cmd), 2;
  if (a->spec) return fprintf(stderr, "mmsim %s: one spec only (got '%s' and '%s')\n", cmd, a->spec, arg), 2;
  a->spec = arg;
  return 0;
}

int cli_spec_args_done(const char *cmd, const CliSpecArgs *a, int need_out) {
  if (!a->spec) return fprintf(stderr, "mmsim %s: no spec given (see mmsim %s --help)\n", cmd, cmd), 2;
  if (need_out && !a->out_dir) return fprintf(stderr, "mmsim %s: --out DIR is required\n", cmd), 2;
  return 0;
}

int cli_make_dirs(const char *path) {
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

int cli_method_option(int argc, char **argv, int *i, int *method, double *dt) {
  static const char *const names[] = {"ida", "rk2", "rk4"};
  const char *v;
  int r = cli_option_value(argc, argv, i, "--method", &v);
  if (r < 0) return fprintf(stderr, "mmsim run: --method needs a value\n"), -1;
  if (r > 0) {
    for (int k = 0; k < 3; k++)
      if (strcmp(v, names[k]) == 0) return *method = k, 1;
    return fprintf(stderr, "mmsim run: --method: expected ida, rk2 or rk4 (got '%s')\n", v), -1;
  }
  if ((r = cli_option_value(argc, argv, i, "--dt", &v)) == 0) return 0;
  char *end = NULL;
  double x = r > 0 ? strtod(v, &end) : NAN;
  if (r < 0 || end == v || *end != '\0' || !isfinite(x) || !(x >= 0 && x <= SIM_DT_MAX))
    return fprintf(stderr, "mmsim run: --dt: expected a step in [0, %g] s, 0 automatic (got '%s')\n", SIM_DT_MAX,
                   r > 0 ? v : ""), -1;
  *dt = x;
  return 1;
}
