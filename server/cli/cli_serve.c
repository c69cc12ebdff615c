/* `mmsim serve`: load a scenario, create the simulator and run the websocket server on it
 * until SIGINT or SIGTERM. Wiring only: the work is in server/net and server/sim. */
#include "cli/cli.h"
#include "codec/codec.h"
#include "net/net.h"
#include "sim/sim.h"

#include <errno.h>
#include <limits.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const char usage_text[] =
  "usage: mmsim serve [--scenario FILE] [--bind ADDR] [--port N] [--rate HZ] [--time-scale S]\n"
  "                   [--web DIR]\n"
  "Run the closed-loop simulation in real time and stream it over websockets (protocol\n"
  "mmsim.v1 at /ws, protocol/README.md); serve the viewer at /.\n\n"
  "  --scenario FILE  scenario JSON (docs/scenario.md); default scenarios/paper.json if it\n"
  "                   exists, else the built-in paper scenario\n"
  "  --bind ADDR      address to listen on (default 127.0.0.1)\n"
  "  --port N         TCP port, 0 = any free one (default 8080)\n"
  "  --rate HZ        default state frame rate of a client, 1..120 (default 30)\n"
  "  --time-scale S   simulated seconds per wall second, 0 = as fast as possible (default 1)\n"
  "  --web DIR        directory served at / (default web)\n\n"
  "Prints \"mmsim: serving http://ADDR:PORT/ (websocket /ws, protocol mmsim.v1)\" when ready.\n"
  "exit status: 0 after SIGINT/SIGTERM, 1 server failure, 2 bad usage or bad scenario.\n";

/* the signal handler's only way to reach the server */
static NetServer *volatile serving;

static void on_signal(int sig) {
  (void)sig;
  if (serving) net_stop(serving);
}

/* "--name VALUE" or "--name=VALUE" at argv[*i]; 1 if matched, -1 if the value is missing */
static int option_value(int argc, char **argv, int *i, const char *name, const char **out) {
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

static int parse_double(const char *s, const char *opt, double *out) {
  char *end;
  errno = 0;
  double v = strtod(s, &end);
  if (errno || end == s || *end) {
    fprintf(stderr, "mmsim serve: %s: expected a number (got '%s')\n", opt, s);
    return -1;
  }
  *out = v;
  return 0;
}

int cli_serve(int argc, char **argv) {
  const char *scenario = NULL, *v;
  NetConfig cfg = net_default_config();
  char err[1024];
  SimDef def;
  int loaded = 0, rc = 1;

  for (int i = 1; i < argc; i++) {
    int r;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      return 0;
    }
    if ((r = option_value(argc, argv, &i, "--scenario", &scenario)) != 0) {
    } else if ((r = option_value(argc, argv, &i, "--bind", &cfg.bind)) != 0) {
    } else if ((r = option_value(argc, argv, &i, "--web", &cfg.web_dir)) != 0) {
    } else if ((r = option_value(argc, argv, &i, "--port", &v)) > 0) {
      char *end;
      long p = strtol(v, &end, 10);
      if (end == v || *end || p < 0 || p > 65535) {
        fprintf(stderr, "mmsim serve: --port: expected 0..65535 (got '%s')\n", v);
        return 2;
      }
      cfg.port = (int)p;
    } else if ((r = option_value(argc, argv, &i, "--rate", &v)) > 0) {
      if (parse_double(v, "--rate", &cfg.rate_hz)) return 2;
    } else if ((r = option_value(argc, argv, &i, "--time-scale", &v)) > 0) {
      if (parse_double(v, "--time-scale", &cfg.time_scale)) return 2;
    } else if (r == 0) {
      fprintf(stderr, "mmsim serve: unknown option '%s' (see mmsim serve --help)\n", argv[i]);
      return 2;
    }
    if (r < 0) {
      fprintf(stderr, "mmsim serve: %s needs a value\n", argv[i]);
      return 2;
    }
  }

  if (!scenario && access("scenarios/paper.json", R_OK) == 0) scenario = "scenarios/paper.json";
  if (scenario) {
    if (codec_load_scenario_file(scenario, &def, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim serve: %s\n", err);
      return 2;
    }
    loaded = 1;
  } else {
    def = sim_default_def();
  }

  Sim *sim = sim_create(&def, err, sizeof err);
  if (!sim) {
    fprintf(stderr, "mmsim serve: %s\n", err);
    if (loaded) codec_scenario_free(&def);
    return 2;
  }
  char name[64];
  snprintf(name, sizeof name, "mmsim %s", MMSIM_VERSION);
  cfg.server_name = name;
  NetServer *srv = net_create(&cfg, sim, err, sizeof err);
  if (!srv) {
    fprintf(stderr, "mmsim serve: %s\n", err);
    rc = strncmp(err, "--", 2) == 0 ? 2 : 1;
    goto done;
  }

  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  serving = srv;
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sa.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &sa, NULL);

  printf("mmsim: serving http://%s:%d/ (websocket /ws, protocol mmsim.v1)\n", cfg.bind,
         net_port(srv));
  fflush(stdout);
  rc = net_run(srv) == 0 ? 0 : 1;
  serving = NULL;
  net_destroy(srv);
done:
  sim_destroy(sim);
  if (loaded) codec_scenario_free(&def);
  return rc;
}
