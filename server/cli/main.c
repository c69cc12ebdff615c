/* mmsim's entry point: dispatch argv[1] to a subcommand of cli.h; help and --version. */
#include "cli/cli.h"

#include <stdio.h>
#include <string.h>

static const struct Command {
  const char *name;
  int (*run)(int argc, char **argv);
  const char *summary;
} commands[] = {
  {"model", cli_model, "evaluate the model at one state (JSON in, JSON out)"},
  {"run", cli_run, "a headless closed-loop run: run.csv, summary.json, figures, --assert"},
  {"inverse", cli_inverse, "inverse dynamics along the trajectory (paper 5.1, Figs 9-14)"},
  {"sweep", cli_sweep, "parameter sweeps and Monte-Carlo runs, one process or under mpirun"},
  {"workspace", cli_workspace, "where the robot holds a body: sky or box maps of tensions, stiffness, errors"},
  {"tune", cli_tune, "tune scenario fields (gains, controller) on the simulation with NLopt, under mpirun too"},
  {"serve", cli_serve, "real-time simulation server: websocket /ws (mmsim.v1) and the viewer"},
  {"health", cli_health, "GET /healthz of a running server (the container's HEALTHCHECK)"},
  {"scenario", cli_scenario, "--normalize FILE: the body-named form of a scenario"},
  {"schema", cli_schema, "NAME: the JSON Schema of a document (robot, ...), from the codec's field tables"},
};
#define N_COMMANDS ((int)(sizeof commands / sizeof commands[0]))

static void usage(FILE *f) {
  fprintf(f, "usage: mmsim COMMAND [OPTIONS]\n"
             "Simulator of the macro-micro cable robot of Taghirad & Nahon (2008).\n\n"
             "commands:\n");
  for (int i = 0; i < N_COMMANDS; i++) fprintf(f, "  %-9s %s\n", commands[i].name, commands[i].summary);
  fprintf(f, "  %-9s %s\n", "help", "this text, or `mmsim help COMMAND` for one command");
  fprintf(f, "\n  --version  print the version\n");
}

static const struct Command *find(const char *name) {
  for (int i = 0; i < N_COMMANDS; i++)
    if (strcmp(commands[i].name, name) == 0) return &commands[i];
  return NULL;
}

int main(int argc, char **argv) {
  const struct Command *c;
  if (argc < 2) {
    usage(stderr);
    return 2;
  }
  if (strcmp(argv[1], "--version") == 0 || strcmp(argv[1], "version") == 0) {
    printf("mmsim %s\n", MMSIM_VERSION);
    return 0;
  }
  if (strcmp(argv[1], "help") == 0 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0) {
    char help_opt[] = "--help";
    char *sub_argv[3];
    if (argc < 3) {
      usage(stdout);
      return 0;
    }
    if (!(c = find(argv[2]))) {
      fprintf(stderr, "mmsim: unknown command '%s' (see mmsim help)\n", argv[2]);
      return 2;
    }
    sub_argv[0] = argv[2];
    sub_argv[1] = help_opt;
    sub_argv[2] = NULL;
    return c->run(2, sub_argv);
  }
  if (!(c = find(argv[1]))) {
    fprintf(stderr, "mmsim: unknown command '%s' (see mmsim help)\n", argv[1]);
    return 2;
  }
  return c->run(argc - 1, argv + 1);
}
