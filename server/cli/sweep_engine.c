/* The sweep engine (sweep_engine.h): jobs handed out by rank 0 over server/mpi, rows journaled
 * in the output folder and collected in index order; shared by `mmsim sweep` and `mmsim
 * workspace`. */
#include "cli/sweep_engine.h"
#include "cli/args.h"
#include "cli/sweep.h"
#include "codec/codec.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

#define IN_FLIGHT 3                 /* jobs handed to a worker ahead of its results */
#define LOCK_WAIT_S 10              /* s to wait for the journal of a killed sweep */
#define SERVE_EVERY_S 0.0005        /* s between two looks for workers' results during a job */

struct SweepManager {
  const SweepJobs *j;
  const ParWorld *w;
  SweepResult *res;
  int journal;                      /* fd, O_APPEND */
  char *row;                        /* a buffer of j->row_max */
  long *queue, n_queue, next;       /* indices still to run, ascending */
  int *in_flight;                   /* per rank */
  long done;                        /* this start's jobs */
  long unreadable;                  /* journal rows of another layout, run again */
  int tty, last_decile, io_error;
  double t0, last_draw, last_serve;
};

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void manager_take(SweepManager *m, int block);

void sweep_engine_serve(void *user, double t, double T) {
  SweepManager *m = user;
  (void)t, (void)T;
  if (!m || m->w->size < 2) return;
  double now = now_s();
  if (now - m->last_serve < SERVE_EVERY_S) return;
  m->last_serve = now;
  manager_take(m, 0);
}

static void progress(SweepManager *m) {
  long total = m->res->total, failed = m->res->failed;
  double dt = now_s() - m->t0, rate = dt > 0 ? (double)m->done / dt : 0;
  double eta = rate > 0 ? (double)(total - m->done) / rate : 0;
  if (m->tty) {
    double t = now_s();
    if (m->done < total && t - m->last_draw < 0.1) return;   /* at most 10 redraws a second */
    m->last_draw = t;
    static const char bar[] = "##############################";
    int w = (int)sizeof bar - 1, k = total ? (int)(w * m->done / total) : w;
    fprintf(stderr, "\r[%.*s%*s] %ld/%ld %s, %.1f %s/s, ETA %.0f s, %ld failed  ", k, bar, w - k, "", m->done, total,
            m->j->unit, rate, m->j->unit, eta, failed);
    if (m->done == total) fputc('\n', stderr);
  } else {
    int decile = total ? (int)(10 * m->done / total) : 10;
    if (decile == m->last_decile) return;
    m->last_decile = decile;
    fprintf(stderr, "%s: %ld/%ld %s (%.0f%%), %.1f %s/s, ETA %.0f s, %ld failed\n", m->j->prog, m->done, total,
            m->j->unit, 100.0 * (double)m->done / (double)total, rate, m->j->unit, eta, failed);
  }
  fflush(stderr);
}

/* a finished row: into the journal (one write, so a kill leaves whole lines) and memory */
static void manager_record(SweepManager *m, int from, const char *row, size_t len) {
  long i = sweep_row_index(row);
  double wall = 0;
  if (i < 0 || i >= m->j->n || m->res->rows[i]) {
    fprintf(stderr, "%s: ignoring a malformed result: %.80s\n", m->j->prog, row);
    return;
  }
  if (!(m->res->rows[i] = strdup(row)) || write(m->journal, row, len) != (ssize_t)len) m->io_error = 1;
  m->res->failed += m->j->row_failed(m->j->user, row, &wall) != 0;
  m->res->rank_busy_s[from] += wall;
  m->res->rank_runs[from]++;
  m->done++;
  progress(m);
}

/* one more job for rank `to`; near the end (fewer jobs left than ranks) only to a rank with
 * none in flight, so that the jobs left are spread and the manager keeps some for itself */
static void manager_give(SweepManager *m, int to) {
  long left = m->n_queue - m->next;
  if (left <= 0 || (m->in_flight[to] > 0 && left < m->w->size)) return;
  if (par_send_run(m->w, to, m->queue[m->next]) == 0) {
    m->next++;
    m->in_flight[to]++;
  }
}

static void manager_take(SweepManager *m, int block) {
  int from;
  while (par_recv_result(m->w, block, &from, m->row, m->j->row_max) == 1) {
    manager_record(m, from, m->row, strlen(m->row));
    m->in_flight[from]--;
    manager_give(m, from);
    block = 0;
  }
}

static long in_flight(const SweepManager *m) {
  long n = 0;
  for (int r = 1; r < m->w->size; r++) n += m->in_flight[r];
  return n;
}

static void manager_run(SweepManager *m, char *row) {
  for (int k = 0; k < IN_FLIGHT; k++)
    for (int r = 1; r < m->w->size; r++) manager_give(m, r);
  for (;;) {
    manager_take(m, 0);
    if (m->next < m->n_queue) {
      long i = m->queue[m->next++];
      int len = m->j->compute(m->j->user, i, m, row, m->j->row_max);
      if (len > 0) manager_record(m, 0, row, (size_t)len);
    } else if (in_flight(m) > 0) {
      manager_take(m, 1);
    } else {
      break;
    }
  }
  for (int r = 1; r < m->w->size; r++) par_send_run(m->w, r, -1);
}

static void worker_run(const SweepJobs *j, const ParWorld *w, char *row) {
  long i;
  while (par_recv_run(w, &i) == 0 && i >= 0) {
    int len = j->compute(j->user, i, NULL, row, j->row_max);
    if (len > 0) par_send_result(w, row, (size_t)len);
  }
}

/* read the rows of an earlier start from the journal (fd, locked), drop a line a kill cut
 * short; a row the jobs' row_readable refuses leaves its job to run again (counted in
 * m->unreadable when no later row of the job is read); 0 ok */
static int read_journal(SweepManager *m, int fd, char *err, size_t errlen) {
  int dup_fd = dup(fd);
  FILE *f = dup_fd >= 0 ? fdopen(dup_fd, "r") : NULL;
  char *line = NULL;
  size_t cap = 0;
  ssize_t len;
  off_t good = 0;
  unsigned char *stale = m->j->row_readable ? calloc((size_t)m->j->n, 1) : NULL;   /* jobs with a row of another layout */
  if (!f) {
    free(stale);
    if (dup_fd >= 0) close(dup_fd);
    return snprintf(err, errlen, "cannot read the journal: %s", strerror(errno)), -1;
  }
  rewind(f);
  while ((len = getline(&line, &cap, f)) > 0) {
    long i = sweep_row_index(line);
    if (line[len - 1] != '\n') break;
    if (i < 0 || i >= m->j->n) {
      snprintf(err, errlen, "the journal has a line with no index of this job list: %.60s", line);
      free(stale);
      free(line);
      fclose(f);
      return -1;
    }
    good += len;
    if (m->res->rows[i]) continue;
    if (m->j->row_readable && !m->j->row_readable(m->j->user, line)) {
      if (stale) stale[i] = 1;
    } else if (!(m->res->rows[i] = strdup(line))) {
      break;
    }
  }
  for (long i = 0; stale && i < m->j->n; i++) m->unreadable += stale[i] && !m->res->rows[i];
  free(stale);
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
static int open_out(SweepManager *m, const char *out_dir, int resume, char *err, size_t errlen) {
  char path[4200], *old = NULL;
  size_t old_len = 0;
  int rc = 2;
  if (cli_make_dirs(out_dir) != 0)
    return snprintf(err, errlen, "--out '%s': cannot create the directory: %s", out_dir, strerror(errno)), 2;
  snprintf(path, sizeof path, "%s/%s", out_dir, m->j->spec_file);
  int had = access(path, F_OK) == 0;
  if (had && !resume) {
    snprintf(err, errlen, "--out '%s' holds a run already: add --resume to finish it, or choose another folder", out_dir);
    return 2;
  }
  snprintf(path, sizeof path, "%s/%s", out_dir, m->j->journal_file);
  if ((m->journal = open(path, O_RDWR | O_CREAT | O_APPEND, 0666)) < 0) {
    snprintf(err, errlen, "cannot write '%.1000s': %s", path, strerror(errno));
    goto done;
  }
  if (lock_journal(m->journal)) {
    snprintf(err, errlen, "'%.1000s' is in use by another run (still running after %d s)", path, LOCK_WAIT_S);
    goto done;
  }
  snprintf(path, sizeof path, "%s/%s", out_dir, m->j->spec_file);
  if (had) {
    char msg[512];
    if (codec_read_file(path, path, &old, &old_len, msg, sizeof msg)) {
      snprintf(err, errlen, "--resume: %s", msg);
      goto done;
    }
    if (strcmp(old, m->j->spec_text) != 0) {
      snprintf(err, errlen, "--resume: the spec (or its scenario) differs from the one the run in '%s' started with", out_dir);
      goto done;
    }
  } else {
    FILE *f = fopen(path, "w");
    if (!f || fputs(m->j->spec_text, f) < 0 || fclose(f) != 0 || ftruncate(m->journal, 0) != 0) {
      snprintf(err, errlen, "cannot write '%.1000s'", path);
      goto done;
    }
  }
  if (read_journal(m, m->journal, err, errlen)) goto done;
  rc = 0;
done:
  free(old);
  return rc;
}

void sweep_result_free(SweepResult *res, long n) {
  if (res->rows)
    for (long i = 0; i < n; i++) free(res->rows[i]);
  free(res->rows);
  free(res->rank_runs);
  free(res->rank_busy_s);
  memset(res, 0, sizeof *res);
}

int sweep_engine_run(const SweepJobs *j, const ParWorld *w, const char *out_dir, int resume, SweepResult *res) {
  SweepManager m = {.j = j, .w = w, .res = res, .journal = -1, .last_decile = -1, .tty = j->bar || isatty(STDERR_FILENO)};
  char err[1536] = "", *row = malloc(j->row_max);
  int rc = 0;
  memset(res, 0, sizeof *res);
  m.row = malloc(j->row_max);
  if (w->rank == 0) {
    res->rows = calloc((size_t)j->n, sizeof *res->rows);
    res->rank_runs = calloc((size_t)w->size, sizeof *res->rank_runs);
    res->rank_busy_s = calloc((size_t)w->size, sizeof *res->rank_busy_s);
    m.queue = malloc((size_t)j->n * sizeof *m.queue);
    m.in_flight = calloc((size_t)w->size, sizeof *m.in_flight);
    if (!row || !m.row || !res->rows || !res->rank_runs || !res->rank_busy_s || !m.queue || !m.in_flight) {
      snprintf(err, sizeof err, "out of memory for %ld %s", j->n, j->unit);
      rc = 1;
    } else {
      rc = open_out(&m, out_dir, resume, err, sizeof err);
    }
  } else if (!row || !m.row) {
    snprintf(err, sizeof err, "out of memory");
    rc = 1;
  }
  if ((rc = par_agree_max(w, rc)) != 0) goto done;
  if (w->rank != 0) {
    worker_run(j, w, row);
    goto done;
  }
  for (long i = 0; i < j->n; i++)
    if (!res->rows[i]) m.queue[m.n_queue++] = i;
  res->total = m.n_queue;
  m.t0 = now_s();
  if (resume)
    fprintf(stderr, "%s: resuming: %ld of %ld %s done, %ld to go\n", j->prog, j->n - m.n_queue, j->n, j->unit, m.n_queue);
  if (m.unreadable)
    fprintf(stderr, "%s: %ld row%s of the journal %s another layout (written by another mmsim build), run again\n",
            j->prog, m.unreadable, m.unreadable == 1 ? "" : "s", m.unreadable == 1 ? "is of" : "are of");
  if (res->total == 0) m.last_decile = 10;
  manager_run(&m, row);
  res->wall_s = now_s() - m.t0;
  if (m.io_error) {
    snprintf(err, sizeof err, "writing '%s/%s' failed", out_dir, j->journal_file);
    rc = 1;
  }
done:
  if (err[0]) fprintf(stderr, "%s: %s\n", j->prog, err);   /* the rank that failed says why */
  if (m.journal >= 0) close(m.journal);
  free(m.queue);
  free(m.in_flight);
  free(m.row);
  free(row);
  return rc;
}

int sweep_engine_start(const char *prog, const char *path, ParWorld *w, int *argc, char ***argv, SweepParseFn parse,
                       void (*release)(void *user), void *user) {
  char err[1536], *text = NULL;
  size_t len = 0;
  if (par_start(w, argc, argv, err, sizeof err)) return fprintf(stderr, "%s: %s\n", prog, err), 1;
  int local = codec_read_file(path, path, &text, &len, err, sizeof err) ? 2 : parse(user, text, len, err, sizeof err);
  free(text);
  if (local && w->rank == 0) fprintf(stderr, "%s: %s\n", prog, err);
  int rc = par_agree_max(w, local);
  if (rc) {
    if (!local) release(user);
    par_stop(w);
  }
  return rc;
}
