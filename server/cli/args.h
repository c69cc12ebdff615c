/* Command-line option helpers shared by the mmsim subcommands. */
#ifndef MMSIM_ARGS_H
#define MMSIM_ARGS_H

/* "--name VALUE" or "--name=VALUE" at argv[*i]: 1 if it matched (the value in *out, *i moved
 * past it), -1 if the value is missing, 0 if argv[*i] is another option. */
int cli_option_value(int argc, char **argv, int *i, const char *name, const char **out);

/* The value of the first "--name VALUE" or "--name=VALUE" in argv, or NULL. */
const char *cli_find_option(int argc, char **argv, const char *name);

/* mkdir -p: 0 if path is (now) a directory, -1 otherwise (errno set). */
int cli_make_dirs(const char *path);

#endif
