/* The mmsim subcommands: one function per command, each in its own server/cli/cli_<name>.c,
 * called by main.c with argv[0] = the command name. Wiring only: the work is in the layers.
 *
 * Adding a subcommand: write server/cli/cli_<name>.c defining int cli_<name>(int, char **)
 * (declared below), then add one line { "<name>", cli_<name>, "<summary>" } to the commands[]
 * table in main.c. The table lists only commands whose file exists, so the tree always links.
 *
 * Every command returns its exit status: 0 ok, 1 failure at run time (solver, I/O), 2 bad
 * usage or bad input (the message on stderr names the option or the field). "--help" prints
 * the command's usage on stdout and returns 0. */
#ifndef MMSIM_CLI_H
#define MMSIM_CLI_H

#include <stdio.h>

#define MMSIM_VERSION "0.1.0"

/* mmsim model [--params FILE] [--state FILE]: the model at one state, JSON in and out. */
int cli_model(int argc, char **argv);
/* mmsim run: a headless simulation run (server/cli/cli_run.c). */
int cli_run(int argc, char **argv);
/* mmsim inverse: inverse dynamics along a trajectory, every robot (server/cli/cli_inverse.c). */
int cli_inverse(int argc, char **argv);
/* mmsim sweep: grids and Monte-Carlo runs of a scenario, on MPI ranks (server/cli/cli_sweep.c). */
int cli_sweep(int argc, char **argv);
/* `mmsim run --robot FILE` (cli_robot.c): def's robot replaced by the robot file FILE (a path, or
 * a name in the robots folder beside the scenario's, base_dir), which must have the same bodies,
 * by name and in order, so that the scenario's trajectory, gains and disturbances apply. 0 ok,
 * -1 and a message naming --robot. */
struct SpatialDef;
int cli_swap_robot(struct SpatialDef *def, const char *file, const char *base_dir, char *err, size_t errlen);
/* The run.csv of a spatial run (spatial_csv.c), for mmsim serve --record-csv: the header, and
 * one row (0 ok, -1 write error). */
struct Robot;
struct SpatialFrame;
void cli_spatial_csv_header(FILE *f, const struct Robot *r);
int cli_spatial_csv_row(FILE *f, const struct Robot *r, const struct SpatialFrame *fr);
/* mmsim workspace: sky-coverage and workspace maps, on the sweep engine (server/cli/cli_workspace.c). */
int cli_workspace(int argc, char **argv);
/* mmsim tune: scenario fields tuned with NLopt, on MPI ranks (server/cli/cli_tune.c). */
int cli_tune(int argc, char **argv);
/* mmsim serve: the websocket server and viewer (server/cli/cli_serve.c). */
int cli_serve(int argc, char **argv);

/* mmsim scenario --normalize FILE: the body-named form of a scenario (cli_scenario.c). */
int cli_scenario(int argc, char **argv);

/* mmsim schema NAME: a document's JSON Schema from the codec's field tables (cli_schema.c). */
int cli_schema(int argc, char **argv);

/* mmsim health: GET /healthz of a running server, exit 0 on 200 (server/cli/cli_health.c). */
int cli_health(int argc, char **argv);

#endif
