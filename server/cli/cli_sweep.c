/* `mmsim sweep SPEC.json --out DIR [--resume]`: parameter sweeps and Monte-Carlo runs of a
 * scenario (docs/sweep.md), in one process or on the ranks of `mpirun`. Rank 0 is the manager:
 * it hands out run indices one at a time (three in flight per worker), runs scenarios itself
 * between messages, appends each finished row to DIR/sweep.journal, and at the end writes
 * sweep.csv in index order, sweep.json and the figures. Every run goes through runner_run
 * (srunner_run for a spatial scenario), the code path of `mmsim run`. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/runner.h"
#include "cli/spatial_runner.h"
#include "cli/sweep.h"
#include "codec/codec.h"
#include "codec/sweep.h"
#include "mpi/par.h"

#include <assert.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#define IN_FLIGHT 3                 /* runs handed to a worker ahead of its results */
#define LOCK_WAIT_S 10              /* s to wait for the journal of a killed sweep */
#define SERVE_EVERY_S 0.0005        /* s between two looks for workers' results during a run */

static const char usage_text[] =
  "usage: mmsim sweep SPEC.json --out DIR [--resume]\n"
  "       mpirun -n N mmsim sweep SPEC.json --out DIR [--resume]\n"
  "       mmsim sweep SPEC.json --scenario-of INDEX\n"
  "Run a scenario over a grid of field values and Monte-Carlo draws (docs/sweep.md).\n\n"
  "  --out DIR          where the outputs go (created if missing)\n"
  "  --resume           finish the sweep DIR holds (after a kill): redo only the runs its\n"
  "                     journal lacks; the spec must be the one it started with\n"
  "  --scenario-of I    do not run: print the scenario of run I (JSON, every field written),\n"
  "                     for `mmsim run --scenario` on that run alone\n\n"
  "outputs in DIR:\n"
  "  sweep.csv          one row per run in index order: index, the swept values, status,\n"
  "                     message, every summary key of `mmsim run`, wall_s\n"
  "  sweep.json         the spec as run, counts by status, min/median/max per key, best run\n"
  "  sweep_<key>.svg    heat map (2-D grid), lines (1-D grid) or histogram (Monte-Carlo)\n"
  "  sweep.journal      the rows in the order they finished (what --resume reads)\n\n"
  "Under mpirun every rank runs scenarios; rank 0 also writes the outputs. Without mpirun\n"
  "the sweep runs in one process and MPI is not initialized. As root, Open MPI needs\n"
  "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 (or mpirun --allow-run-as-root).\n\n"
  "exit status: 0 ok (failed runs are rows, not errors), 1 an output could not be written,\n"
  "  2 bad usage or a bad spec (the message names the field).\n";

typedef struct SweepOpts {
  const char *spec, *out_dir;
  int resume;
  long scenario_of;                 /* -1 when not given */
} SweepOpts;

/* the manager's state */
typedef struct Manager {
  const SweepSpec *s;
  const ParWorld *w;
  int journal;                      /* fd, O_APPEND */
  char **rows;                      /* [n_runs], NULL until done */
  long *queue, n_queue, next;       /* indices still to run, ascending */
  int *in_flight;                   /* per rank */
  long *rank_runs;                  /* per rank: runs done in this start */
  double *rank_busy_s;              /* per rank: their wall seconds */
  long done, total, failed;         /* this start's runs, of total */
  int tty, last_decile, io_error;
  double t0, last_draw, last_serve;
} Manager;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* 0 ok, 1 --help, 2 bad usage (printed) */
static int parse_args(int argc, char **argv, SweepOpts *o) {
  memset(o, 0, sizeof *o);
  o->scenario_of = -1;
  for (int i = 1; i < argc; i++) {
    const char *v = NULL;
    int r;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      return 1;
    }
    if (strcmp(argv[i], "--resume") == 0) {
      o->resume = 1;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--out", &o->out_dir)) != 0) {
      if (r < 0) goto missing;
      continue;
    }
    if ((r = cli_option_value(argc, argv, &i, "--scenario-of", &v)) != 0) {
      char *end;
      if (r < 0) goto missing;
      errno = 0;
      o->scenario_of = strtol(v, &end, 10);
      if (end == v || *end || errno || o->scenario_of < 0) {
        fprintf(stderr, "mmsim sweep: --scenario-of: expected a run index >= 0 (got '%s')\n", v);
        return 2;
      }
      continue;
    }
    if (argv[i][0] == '-' && argv[i][1]) {
      fprintf(stderr, "mmsim sweep: unknown option '%s' (see mmsim sweep --help)\n", argv[i]);
      return 2;
    }
    if (o->spec) {
      fprintf(stderr, "mmsim sweep: one spec only (got '%s' and '%s')\n", o->spec, argv[i]);
      return 2;
    }
    o->spec = argv[i];
    continue;
  missing:
    fprintf(stderr, "mmsim sweep: %s needs a value\n", argv[i]);
    return 2;
  }
  if (!o->spec) {
    fprintf(stderr, "mmsim sweep: no spec given (see mmsim sweep --help)\n");
    return 2;
  }
  if (!o->out_dir && o->scenario_of < 0) {
    fprintf(stderr, "mmsim sweep: --out DIR is required\n");
    return 2;
  }
  return 0;
}

/* the spec, its summary keys, and every run's scenario through the reader; 0 ok, 2 (err) */
static int load_spec(const SweepOpts *o, SweepSpec *s, char *err, size_t errlen) {
  char *text = NULL, msg[1024];
  size_t len = 0;
  if (codec_read_file(o->spec, o->spec, &text, &len, msg, sizeof msg)) {
    snprintf(err, errlen, "%s", msg);
    return 2;
  }
  int rc = codec_sweep_parse(text, len, o->spec, s, msg, sizeof msg);
  free(text);
  if (rc) {
    snprintf(err, errlen, "%s: %s", o->spec, msg);
    return 2;
  }
  if (s->objective_key[0] && summary_find(s->objective_key) < 0) {
    snprintf(err, errlen, "%s: objective.key: '%s' is not a summary key (see mmsim run --help)", o->spec, s->objective_key);
    goto fail;
  }
  for (int f = 0; f < s->n_figures; f++)
    if (summary_find(s->figures[f]) < 0) {
      snprintf(err, errlen, "%s: figures[%d]: '%s' is not a summary key (see mmsim run --help)", o->spec, f, s->figures[f]);
      goto fail;
    }
  if (o->scenario_of >= s->n_runs) {
    snprintf(err, errlen, "--scenario-of %ld: the sweep has runs 0..%ld", o->scenario_of, s->n_runs - 1);
    goto fail;
  }
  /* grid combinations the reader refuses: errors before any run starts (draws: rows) */
  for (long i = 0; i < s->n_runs; i += s->samples)
    if (codec_sweep_check_run(s, i, msg, sizeof msg)) {
      snprintf(err, errlen, "%s: %s", o->spec, msg);
      goto fail;
    }
  return 0;
fail:
  codec_sweep_free(s);
  return 2;
}

/* ---- one run ----------------------------------------------------------------------------- */

static void manager_serve(Manager *m);

/* the manager answers its workers between two samples of its own runs, at most every
 * SERVE_EVERY_S: each look drives MPI's progress engine, which costs microseconds */
static void serve_hook(void *user, double t, double T) {
  Manager *m = user;
  double now = now_s();
  (void)t, (void)T;
  if (now - m->last_serve < SERVE_EVERY_S) return;
  m->last_serve = now;
  manager_serve(m);
}

/* run index's summary through the runner of its kind (planar or spatial); its status name */
static const char *run_one(const SweepSpec *s, long index, Manager *m, Summary *sum) {
  char err[1024];
  void (*serve)(void *, double, double) = m && m->w->size > 1 ? serve_hook : NULL;
  const char *status;
  SimDef def;
  SpatialDef *sdef = s->spatial ? calloc(1, sizeof *sdef) : NULL;
  if (s->spatial ? !sdef || codec_sweep_run_spatial_def(s, index, sdef, err, sizeof err)
                 : codec_sweep_run_def(s, index, &def, err, sizeof err)) {
    /* grid values are checked before the start: a random draw the reader refuses, or out of memory */
    summary_init(sum, "");
    snprintf(sum->message, sizeof sum->message, "%.511s", sdef || !s->spatial ? err : "out of memory");
    free(sdef);
    return "setup_failed";
  }
  if (s->spatial) {
    SrunnerHooks h = {.progress = serve, .user = m, .wall_limit_s = s->run_timeout_s};
    status = runner_status_name(srunner_run(sdef, &h, sum));
    codec_spatial_scenario_free(sdef);
    free(sdef);
  } else {
    RunnerHooks h = {.progress = serve, .user = m, .wall_limit_s = s->run_timeout_s};
    status = runner_status_name(runner_run(&def, &h, sum));
    codec_scenario_free(&def);
  }
  return status;
}

/* run index into its CSV row; its length */
static int compute_row(const SweepSpec *s, long index, Manager *m, char *row, size_t cap) {
  Summary sum;
  double t0 = now_s();
  const char *status = run_one(s, index, m, &sum);
  int len = sweep_csv_row(s, index, status, &sum, now_s() - t0, row, cap);
  if (len < 0) {
    /* SWEEP_ROW_MAX holds any row the spec allows; should that fail, the row says so */
    summary_init(&sum, "");
    snprintf(sum.message, sizeof sum.message, "the row did not fit in %d bytes", SWEEP_ROW_MAX);
    len = sweep_csv_row(s, index, "row_failed", &sum, now_s() - t0, row, cap);
  }
  assert(len > 0);
  return len;
}

/* ---- the manager ------------------------------------------------------------------------- */

static void progress(Manager *m) {
  double dt = now_s() - m->t0, rate = dt > 0 ? (double)m->done / dt : 0;
  double eta = rate > 0 ? (double)(m->total - m->done) / rate : 0;
  if (m->tty) {
    double t = now_s();
    if (m->done < m->total && t - m->last_draw < 0.1) return;   /* at most 10 redraws a second */
    m->last_draw = t;
    static const char bar[] = "##############################";
    int w = (int)sizeof bar - 1, k = m->total ? (int)(w * m->done / m->total) : w;
    fprintf(stderr, "\r[%.*s%*s] %ld/%ld runs, %.1f runs/s, ETA %.0f s, %ld failed  ", k, bar, w - k, "",
            m->done, m->total, rate, eta, m->failed);
    if (m->done == m->total) fputc('\n', stderr);
  } else {
    int decile = m->total ? (int)(10 * m->done / m->total) : 10;
    if (decile == m->last_decile) return;
    m->last_decile = decile;
    fprintf(stderr, "mmsim sweep: %ld/%ld runs (%.0f%%), %.1f runs/s, ETA %.0f s, %ld failed\n", m->done, m->total,
            100.0 * (double)m->done / (double)m->total, rate, eta, m->failed);
  }
  fflush(stderr);
}

/* a finished row: into the journal (one write, so a kill leaves whole lines) and memory */
static void manager_record(Manager *m, int from, const char *row, size_t len) {
  long i = sweep_row_index(row);
  if (i < 0 || i >= m->s->n_runs || m->rows[i]) {
    fprintf(stderr, "mmsim sweep: ignoring a malformed result: %.80s\n", row);
    return;
  }
  if (!(m->rows[i] = strdup(row)) || write(m->journal, row, len) != (ssize_t)len) m->io_error = 1;
  SweepRowValues v;
  if (sweep_row_parse(m->s, row, &v) == 0) {
    m->failed += strcmp(v.status, "ok") != 0;
    m->rank_busy_s[from] += v.wall_s;
  }
  m->rank_runs[from]++;
  m->done++;
  progress(m);
}

/* one more run for rank `to`; near the end (fewer runs left than ranks) only to a rank with
 * none in flight, so that the runs left are spread and the manager keeps some for itself */
static void manager_give(Manager *m, int to) {
  long left = m->n_queue - m->next;
  if (left <= 0 || (m->in_flight[to] > 0 && left < m->w->size)) return;
  if (par_send_run(m->w, to, m->queue[m->next]) == 0) {
    m->next++;
    m->in_flight[to]++;
  }
}

static void manager_take(Manager *m, int block) {
  static char row[SWEEP_ROW_MAX];
  int from;
  while (par_recv_result(m->w, block, &from, row, sizeof row) == 1) {
    manager_record(m, from, row, strlen(row));
    m->in_flight[from]--;
    manager_give(m, from);
    block = 0;
  }
}

static void manager_serve(Manager *m) { manager_take(m, 0); }

static long in_flight(const Manager *m) {
  long n = 0;
  for (int r = 1; r < m->w->size; r++) n += m->in_flight[r];
  return n;
}

static void manager_run(Manager *m) {
  static char row[SWEEP_ROW_MAX];
  for (int k = 0; k < IN_FLIGHT; k++)
    for (int r = 1; r < m->w->size; r++) manager_give(m, r);
  for (;;) {
    manager_serve(m);
    if (m->next < m->n_queue) {
      long i = m->queue[m->next++];
      int len = compute_row(m->s, i, m, row, sizeof row);
      if (len > 0) manager_record(m, 0, row, (size_t)len);
    } else if (in_flight(m) > 0) {
      manager_take(m, 1);
    } else {
      break;
    }
  }
  for (int r = 1; r < m->w->size; r++) par_send_run(m->w, r, -1);
}

static void worker_run(const ParWorld *w, const SweepSpec *s) {
  static char row[SWEEP_ROW_MAX];
  long i;
  while (par_recv_run(w, &i) == 0 && i >= 0) {
    int len = compute_row(s, i, NULL, row, sizeof row);
    if (len > 0) par_send_result(w, row, (size_t)len);
  }
}

/* ---- the output folder ------------------------------------------------------------------- */

/* read the rows of an earlier start from the journal (fd, locked), drop a line a kill cut
 * short; 0 ok */
static int read_journal(Manager *m, int fd, char *err, size_t errlen) {
  int dup_fd = dup(fd);
  FILE *f = dup_fd >= 0 ? fdopen(dup_fd, "r") : NULL;
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  off_t good = 0;
  if (!f) {
    if (dup_fd >= 0) close(dup_fd);
    return snprintf(err, errlen, "cannot read the journal: %s", strerror(errno)), -1;
  }
  rewind(f);
  while ((len = getline(&line, &cap, f)) > 0) {
    long i = sweep_row_index(line);
    if (line[len - 1] != '\n') break;
    if (i < 0 || i >= m->s->n_runs) {
      snprintf(err, errlen, "the journal has a line with no run index of this sweep: %.60s", line);
      free(line);
      fclose(f);
      return -1;
    }
    good += len;
    if (!m->rows[i] && !(m->rows[i] = strdup(line))) break;
  }
  free(line);
  fclose(f);
  return ftruncate(fd, good) == 0 ? 0 : (snprintf(err, errlen, "cannot truncate the journal: %s", strerror(errno)), -1);
}

/* an exclusive lock on the journal, waiting LOCK_WAIT_S for a killed sweep's last ranks (an
 * mpirun killed with SIGKILL leaves its ranks running for a moment); 0 ok */
static int lock_journal(int fd) {
  for (int k = 0; k < 10 * LOCK_WAIT_S; k++) {
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return 0;
    if (errno != EWOULDBLOCK) return -1;
    usleep(100000);
  }
  return -1;
}

/* the folder, the spec record and the journal for this start; 0 ok, 2 with err */
static int open_out(Manager *m, const SweepOpts *o, char *err, size_t errlen) {
  char path[4200], *text = codec_sweep_spec_text(m->s), *old = NULL;
  size_t old_len = 0;
  int rc = 2;
  if (!text) return snprintf(err, errlen, "out of memory"), 2;
  if (cli_make_dirs(o->out_dir) != 0) {
    snprintf(err, errlen, "--out '%s': cannot create the directory: %s", o->out_dir, strerror(errno));
    goto done;
  }
  snprintf(path, sizeof path, "%s/sweep.spec.json", o->out_dir);
  int had = access(path, F_OK) == 0;
  if (had && !o->resume) {
    snprintf(err, errlen, "--out '%s' holds a sweep already: add --resume to finish it, or choose another folder", o->out_dir);
    goto done;
  }
  snprintf(path, sizeof path, "%s/sweep.journal", o->out_dir);
  if ((m->journal = open(path, O_RDWR | O_CREAT | O_APPEND, 0666)) < 0) {
    snprintf(err, errlen, "cannot write '%.1000s': %s", path, strerror(errno));
    goto done;
  }
  if (lock_journal(m->journal)) {
    snprintf(err, errlen, "'%.1000s' is in use by another sweep (still running after %d s)", path, LOCK_WAIT_S);
    goto done;
  }
  snprintf(path, sizeof path, "%s/sweep.spec.json", o->out_dir);
  if (had) {
    char msg[512];
    if (codec_read_file(path, path, &old, &old_len, msg, sizeof msg)) {
      snprintf(err, errlen, "--resume: %s", msg);
      goto done;
    }
    if (strcmp(old, text) != 0) {
      snprintf(err, errlen, "--resume: the spec (or its scenario) differs from the one the sweep in '%s' started with", o->out_dir);
      goto done;
    }
  } else {
    FILE *f = fopen(path, "w");
    if (!f || fputs(text, f) < 0 || fclose(f) != 0 || ftruncate(m->journal, 0) != 0) {
      snprintf(err, errlen, "cannot write '%.1000s'", path);
      goto done;
    }
  }
  if (read_journal(m, m->journal, err, errlen)) goto done;
  rc = 0;
done:
  free(text);
  free(old);
  return rc;
}

/* sweep.csv in index order (through a temporary file and a rename), sweep.json, figures */
static int write_outputs(const Manager *m, const SweepOpts *o, double wall_s) {
  char path[4200], tmp[4300], err[1024], *header = malloc(SWEEP_ROW_MAX);
  int rc = 0;
  snprintf(path, sizeof path, "%s/sweep.csv", o->out_dir);
  snprintf(tmp, sizeof tmp, "%s.tmp", path);
  FILE *f = fopen(tmp, "w");
  if (!header || !f || sweep_csv_header(m->s, header, SWEEP_ROW_MAX) < 0 || fputs(header, f) < 0) rc = 1;
  for (long i = 0; f && !rc && i < m->s->n_runs; i++)
    if (fputs(m->rows[i], f) < 0) rc = 1;
  if (f && fclose(f) != 0) rc = 1;
  if (rc || rename(tmp, path) != 0) {
    fprintf(stderr, "mmsim sweep: cannot write '%s'\n", path);
    rc = 1;
  }
  free(header);
  snprintf(path, sizeof path, "%s/sweep.json", o->out_dir);
  SweepStart start = {m->w->size, wall_s, m->rank_runs, m->rank_busy_s};
  if (sweep_write_json(m->s, m->rows, &start, path, err, sizeof err)) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    rc = 1;
  }
  if (sweep_write_figures(m->s, m->rows, o->out_dir, err, sizeof err)) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    rc = 1;
  }
  return rc;
}

static int print_scenario(const SweepSpec *s, long index) {
  char err[1024], *text = codec_sweep_run_scenario_text(s, index, err, sizeof err);
  if (!text) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    return 2;
  }
  int rc = printf("%s\n", text) > 0 ? 0 : 1;
  free(text);
  return rc;
}

int cli_sweep(int argc, char **argv) {
  SweepOpts o;
  SweepSpec s;
  ParWorld w;
  char err[1536];
  int rc = parse_args(argc, argv, &o);
  if (rc) return rc == 1 ? 0 : rc;
  if (par_start(&w, &argc, &argv, err, sizeof err)) {
    fprintf(stderr, "mmsim sweep: %s\n", err);
    return 1;
  }
  int local = load_spec(&o, &s, err, sizeof err);
  if (local && w.rank == 0) fprintf(stderr, "mmsim sweep: %s\n", err);
  if ((rc = par_agree_max(&w, local)) != 0) {
    if (!local) codec_sweep_free(&s);
    goto stop;
  }
  if (o.scenario_of >= 0) {
    rc = w.rank == 0 ? print_scenario(&s, o.scenario_of) : 0;
    goto done;
  }

  Manager m = {.s = &s, .w = &w, .journal = -1, .last_decile = -1, .tty = isatty(STDERR_FILENO)};
  if (w.rank == 0) {
    m.rows = calloc((size_t)s.n_runs, sizeof *m.rows);
    m.queue = malloc((size_t)s.n_runs * sizeof *m.queue);
    m.in_flight = calloc((size_t)w.size, sizeof *m.in_flight);
    m.rank_runs = calloc((size_t)w.size, sizeof *m.rank_runs);
    m.rank_busy_s = calloc((size_t)w.size, sizeof *m.rank_busy_s);
    if (!m.rows || !m.queue || !m.in_flight || !m.rank_runs || !m.rank_busy_s) {
      snprintf(err, sizeof err, "out of memory for %ld runs", s.n_runs);
      rc = 1;
    } else {
      rc = open_out(&m, &o, err, sizeof err);
    }
    if (rc) fprintf(stderr, "mmsim sweep: %s\n", err);
  }
  if ((rc = par_agree_max(&w, rc)) != 0) goto release;
  if (w.rank != 0) {
    worker_run(&w, &s);
    goto release;
  }

  for (long i = 0; i < s.n_runs; i++)
    if (!m.rows[i]) m.queue[m.n_queue++] = i;
  m.total = m.n_queue;
  m.t0 = now_s();
  if (o.resume)
    fprintf(stderr, "mmsim sweep: resuming: %ld of %ld runs done, %ld to go\n", s.n_runs - m.n_queue, s.n_runs, m.n_queue);
  if (m.total == 0) m.last_decile = 10;
  manager_run(&m);
  double wall = now_s() - m.t0;
  if (m.io_error) {
    fprintf(stderr, "mmsim sweep: writing '%s/sweep.journal' failed\n", o.out_dir);
    rc = 1;
  } else {
    rc = write_outputs(&m, &o, wall);
  }
  if (rc == 0)
    printf("sweep: %ld runs (%ld now, %ld failed) on %d process%s in %.3g s (%.1f runs/s); %s/sweep.csv\n",
           s.n_runs, m.total, m.failed, w.size, w.size > 1 ? "es" : "", wall, wall > 0 ? (double)m.total / wall : 0.0,
           o.out_dir);
release:
  if (m.journal >= 0) close(m.journal);
  if (m.rows)
    for (long i = 0; i < s.n_runs; i++) free(m.rows[i]);
  free(m.rows);
  free(m.queue);
  free(m.in_flight);
  free(m.rank_runs);
  free(m.rank_busy_s);
done:
  codec_sweep_free(&s);
stop:
  par_stop(&w);
  return rc;
}
