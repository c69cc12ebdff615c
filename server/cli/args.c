/* Command-line option helpers shared by the mmsim subcommands. */
#include "cli/args.h"

#include <string.h>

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
