/* `mmsim serve`: load a scenario, create the simulator and run the websocket server on it
 * until SIGINT or SIGTERM; optionally record the session and its states. Wiring only: the
 * work is in server/net, server/sim and server/codec. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/runcsv.h"
#include "codec/codec.h"
#include "codec/command_record.h"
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
  "                   [--web DIR] [--token TOKEN] [--insecure] [--allow-origin LIST]\n"
  "                   [--max-clients N] [--rate-limit N] [--record FILE|DIR] [--record-csv FILE]\n"
  "                   [--max-rooms N] [--room-idle S] [--room-grace S] [--scenario-dir DIR]\n"
  "                   [--robot-dir DIR]\n"
  "Run the closed-loop simulation in real time and stream it over websockets (protocol\n"
  "mmsim.v1 at /ws, protocol/README.md); serve the viewer at /, GET /healthz and /metrics.\n\n"
  "  --scenario FILE  scenario JSON (docs/scenario.md); default scenarios/paper.json if it\n"
  "                   exists, else the built-in paper scenario\n"
  "  --bind ADDR      address to listen on (default 127.0.0.1); an address other than\n"
  "                   loopback needs --token or --insecure\n"
  "  --port N         TCP port, 0 = any free one (default 8080)\n"
  "  --rate HZ        default state frame rate of a client, 1..120 (default 30)\n"
  "  --time-scale S   simulated seconds per wall second, 0 = as fast as possible (default 1)\n"
  "  --web DIR        directory served at / (default: web, else the web/ of the tree\n"
  "                   mmsim was built in)\n"
  "  --token TOKEN    only clients that present TOKEN (/ws?token=TOKEN or an auth message)\n"
  "                   may change the simulation; everyone may watch. Default: $MMSIM_TOKEN\n"
  "  --insecure       allow a non-loopback --bind without a token\n"
  "  --allow-origin LIST  comma-separated Origin values a browser page may connect from\n"
  "                   (default any)\n"
  "  --max-clients N  websocket clients at once; more are refused (default 1024)\n"
  "  --rate-limit N   messages per second and client, excess refused with rate_limited;\n"
  "                   0 = no limit (default 50)\n"
  "  --record FILE    record room main as JSON Lines (replay: mmsim run --replay FILE);\n"
  "                   an existing directory: every room into DIR/ROOM_ID.jsonl\n"
  "  --record-csv FILE  main's states at the scenario's output_rate, in the run.csv format\n"
  "                   (a spatial scenario: mmsim run's spatial columns)\n"
  "  --max-rooms N    rooms clients may create besides main, 0..64 (default 16)\n"
  "  --room-idle S    a created room without clients for S seconds is closed (default 600)\n"
  "  --room-grace S   ... or for S seconds once the client that created it has disconnected\n"
  "                   (default 30)\n"
  "  --scenario-dir DIR  where create_room finds scenario files by name (default: the\n"
  "                   folder of --scenario, else scenarios)\n"
  "  --robot-dir DIR  where a served scenario's robot by name is (\"robot\": \"lar-spatial\");\n"
  "                   clients name robots only by plain names in it, or give them inline\n"
  "                   (default: robots beside the scenario folder, or beside its parent for\n"
  "                   a group of scenarios such as scenarios/control)\n\n"
  "Prints \"mmsim: serving http://ADDR:PORT/ (websocket /ws, protocol mmsim.v1)\" when ready.\n"
  "On SIGINT/SIGTERM: refuses new connections, closes every client with 1001, ends and closes\n"
  "the recordings, exits 0. A recording that cannot be written is reported, not fatal.\n"
  "exit status: 0 after SIGINT/SIGTERM, 1 server failure, 2 bad usage or bad scenario.\n";

/* the signal handler's only way to reach the server */
static NetServer *volatile serving;

static void on_signal(int sig) {
  (void)sig;
  if (serving) net_stop(serving);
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

/* a whole number in [lo, hi] for option opt; 0 ok, -1 after printing why */
static int parse_count(const char *s, const char *opt, long lo, long hi, int *out) {
  char *end;
  long v = strtol(s, &end, 10);
  if (end == s || *end || v < lo || v > hi) {
    fprintf(stderr, "mmsim serve: %s: expected %ld..%ld (got '%s')\n", opt, lo, hi, s);
    return -1;
  }
  *out = (int)v;
  return 0;
}

/* --record-csv: the rows of run.csv */
typedef struct CsvOut {
  FILE *f;
  const char *path;
  const Robot *robot;     /* a spatial main's */
} CsvOut;

static int scsv_row(void *user, const SpatialFrame *f) {
  CsvOut *c = user;
  return cli_spatial_csv_row(c->f, c->robot, f);
}

/* a short-form main's rows: mmsim run's run.csv of the short form (runcsv_row_spatial) */
static int short_csv_row(void *user, const SpatialFrame *f) {
  CsvOut *c = user;
  double row[RUNCSV_NCOL];
  runcsv_row_spatial(c->robot, f, row);
  return runcsv_write_row(c->f, row) != 0 || ferror(c->f) ? -1 : 0;
}

/* the viewer without --web: web/ in the working directory, else the web/ of the tree the
 * binary was built in (build/mmsim, build/asan/mmsim -> web) or installed beside
 * (bin/mmsim -> share/mmsim/web) */
static const char *default_web_dir(char *buf, size_t cap) {
  if (access("web/index.html", R_OK) == 0) return "web";
  char dir[PATH_MAX];
  ssize_t n = readlink("/proc/self/exe", dir, sizeof dir - 1);
  if (n <= 0) return "web";
  dir[n] = '\0';
  for (int up = 0; up < 3; up++) {
    char *slash = strrchr(dir, '/');
    if (!slash || slash == dir) break;
    *slash = '\0';
    static const char *const beside[] = {"/web", "/share/mmsim/web"};
    for (int i = 0; i < 2; i++) {
      int w = snprintf(buf, cap, "%s%s/index.html", dir, beside[i]);
      if (w > 0 && (size_t)w < cap && access(buf, R_OK) == 0) {
        buf[strlen(buf) - strlen("/index.html")] = '\0';
        return buf;
      }
    }
  }
  return "web";
}

int cli_serve(int argc, char **argv) {
  const char *scenario = NULL, *v, *csv_path = NULL;
  NetConfig cfg = net_default_config();
  char err[1024];
  SimDef def;
  SpatialDef *sdef = NULL;              /* a spatial --scenario */
  CsvOut csv = {NULL, NULL, NULL};
  int loaded = 0, rc = 1, scenario_dir_given = 0, web_given = 0;
  char scenario_dir[PATH_MAX];

  cfg.token = getenv("MMSIM_TOKEN");
  /* the numeric options: a double, or a whole number in [lo, hi] */
  const struct { const char *name; double *real; int *count; long lo, hi; } numeric[] = {
      {"--port", NULL, &cfg.port, 0, 65535},          {"--rate", &cfg.rate_hz, NULL, 0, 0},
      {"--time-scale", &cfg.time_scale, NULL, 0, 0},  {"--max-clients", NULL, &cfg.max_clients, 1, 100000},
      {"--max-rooms", NULL, &cfg.max_rooms, 0, 64},   {"--room-idle", &cfg.room_idle_s, NULL, 0, 0},
      {"--room-grace", &cfg.room_grace_s, NULL, 0, 0}, {"--rate-limit", &cfg.command_rate, NULL, 0, 0}};
  const int n_numeric = (int)(sizeof numeric / sizeof numeric[0]);
  for (int i = 1; i < argc; i++) {
    int r = 0, k = 0;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      return 0;
    }
    while (k < n_numeric && (r = cli_option_value(argc, argv, &i, numeric[k].name, &v)) == 0) k++;
    if (k < n_numeric) {
      if (r > 0 && (numeric[k].real ? parse_double(v, numeric[k].name, numeric[k].real)
                                    : parse_count(v, numeric[k].name, numeric[k].lo, numeric[k].hi, numeric[k].count)))
        return 2;
    } else if ((r = cli_option_value(argc, argv, &i, "--scenario", &scenario)) != 0) {
    } else if ((r = cli_option_value(argc, argv, &i, "--bind", &cfg.bind)) != 0) {
    } else if ((r = cli_option_value(argc, argv, &i, "--web", &cfg.web_dir)) != 0) {
      web_given = 1;
    } else if ((r = cli_option_value(argc, argv, &i, "--token", &cfg.token)) != 0) {
    } else if ((r = cli_option_value(argc, argv, &i, "--allow-origin", &cfg.allow_origin)) != 0) {
    } else if ((r = cli_option_value(argc, argv, &i, "--record", &cfg.record_path)) != 0) {
    } else if ((r = cli_option_value(argc, argv, &i, "--record-csv", &csv_path)) != 0) {
    } else if ((r = cli_option_value(argc, argv, &i, "--scenario-dir", &cfg.scenario_dir)) != 0) {
      scenario_dir_given = 1;
    } else if ((r = cli_option_value(argc, argv, &i, "--robot-dir", &cfg.robot_dir)) != 0) {
    } else if (strcmp(argv[i], "--insecure") == 0) {
      cfg.insecure = 1;
      r = 1;
    } else if (r == 0) {
      fprintf(stderr, "mmsim serve: unknown option '%s' (see mmsim serve --help)\n", argv[i]);
      return 2;
    }
    if (r < 0) {
      fprintf(stderr, "mmsim serve: %s needs a value\n", argv[i]);
      return 2;
    }
  }

  char web[PATH_MAX];
  if (!web_given) cfg.web_dir = default_web_dir(web, sizeof web);
  if (!scenario && access("scenarios/paper.json", R_OK) == 0) scenario = "scenarios/paper.json";
  if (scenario && codec_scenario_is_spatial(scenario)) {
    if (!(sdef = calloc(1, sizeof *sdef)) || codec_load_spatial_scenario_file(scenario, sdef, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim serve: %s\n", sdef ? err : "out of memory");
      free(sdef);
      return 2;
    }
    cfg.spatial = sdef;
    def = sim_default_def();
  } else if (scenario) {
    if (codec_load_scenario_file(scenario, &def, err, sizeof err) != 0) {
      fprintf(stderr, "mmsim serve: %s\n", err);
      return 2;
    }
    loaded = 1;
  } else {
    def = sim_default_def();
  }

  if (cfg.token && !cfg.token[0]) cfg.token = NULL;   /* MMSIM_TOKEN= : none */
  if (!scenario_dir_given && scenario) {
    /* the folder of --scenario */
    snprintf(scenario_dir, sizeof scenario_dir, "%s", scenario);
    char *slash = strrchr(scenario_dir, '/');
    if (slash) *slash = '\0';
    else snprintf(scenario_dir, sizeof scenario_dir, ".");
    cfg.scenario_dir = scenario_dir;
  }
  NetServer *srv = NULL;
  if (sim_check_def(&def, err, sizeof err) != 0) {
    fprintf(stderr, "mmsim serve: %s\n", err);
    rc = 2;
    goto done;
  }
  if (csv_path) {
    csv.path = csv_path;
    if (!(csv.f = fopen(csv_path, "w"))) {
      fprintf(stderr, "mmsim serve: --record-csv '%s': %s\n", csv_path, strerror(errno));
      rc = 2;
      goto done;
    }
    if (cfg.spatial) {
      csv.robot = &cfg.spatial->robot;
      cli_spatial_csv_header(csv.f, csv.robot);
      cfg.scsv_row = scsv_row;
      cfg.scsv_user = &csv;
    } else {
      static Robot paper;   /* the short form's robot, as the room's engine reads it */
      robot_from_params(&def.params, &paper);
      csv.robot = &paper;
      fputs(runcsv_header, csv.f);
      cfg.scsv_row = short_csv_row;
      cfg.scsv_user = &csv;
    }
  }
  char name[64];
  snprintf(name, sizeof name, "mmsim %s", MMSIM_VERSION);
  cfg.server_name = name;
  srv = net_create(&cfg, &def, err, sizeof err);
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
done:;
  int csv_reported = srv && net_stats(srv)->room.record_errors[1] != 0;
  net_destroy(srv);
  if (csv.f && fclose(csv.f) != 0 && srv && !csv_reported)
    fprintf(stderr, "mmsim serve: --record-csv '%s': writing failed: %s\n", csv.path, strerror(errno));
  if (loaded) codec_scenario_free(&def);
  codec_spatial_scenario_free(sdef);
  free(sdef);
  return rc;
}
