/* Command-line option helpers shared by the mmsim subcommands. */
#ifndef MMSIM_ARGS_H
#define MMSIM_ARGS_H

/* "--name VALUE" or "--name=VALUE" at argv[*i]: 1 if it matched (the value in *out, *i moved
 * past it), -1 if the value is missing, 0 if argv[*i] is another option. */
int cli_option_value(int argc, char **argv, int *i, const char *name, const char **out);

/* --method ida|rk2|rk4 and --dt S (s, >= 0; 0: automatic) of `mmsim run` at argv[*i], the
 * scenario's solver.method and solver.dt overridden: 1 if one matched (*method or *dt set, *i
 * moved past the value), -1 on a bad or missing value (printed, "mmsim run: --dt: ..."), 0 if
 * argv[*i] is another option. */
int cli_method_option(int argc, char **argv, int *i, int *method, double *dt);

/* The value of the first "--name VALUE" or "--name=VALUE" in argv, or NULL. */
const char *cli_find_option(int argc, char **argv, const char *name);

/* The arguments of the spec commands (mmsim sweep, workspace, tune): SPEC, --out DIR,
 * --resume, --progress and -h/--help. */
typedef struct CliSpecArgs {
  const char *spec, *out_dir;
  int resume, progress;
} CliSpecArgs;
/* argv[*i], after the command's own options were looked for (--progress only if
 * with_progress): 0 taken (*i past a value), 1 --help (usage printed), 2 bad usage (printed:
 * an unknown option, a second spec, --out without a value; "mmsim CMD: ..."). */
int cli_spec_arg(const char *cmd, const char *usage, int with_progress, int argc, char **argv, int *i, CliSpecArgs *a);
/* After the arguments: a spec given and, when need_out, --out. 0 ok, 2 printed. */
int cli_spec_args_done(const char *cmd, const CliSpecArgs *a, int need_out);

/* mkdir -p: 0 if path is (now) a directory, -1 otherwise (errno set). */
int cli_make_dirs(const char *path);

#endif
