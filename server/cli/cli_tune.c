/* `mmsim tune SPEC --out DIR [--resume] [--progress]`: gains (any scenario fields) tuned on the
 * simulation with NLopt (docs/tune.md), in one process or on the ranks of `mpirun`. The ranks
 * form groups (one rank each, or with cases and more ranks than starts, ranks that share an
 * evaluation's cases); a group's leader draws the next start from a shared counter when it is
 * free (the baseline first) and runs it whole (a point of a seeded low-discrepancy sequence,
 * then the optimizer's own path), so a start's evaluations are the same for any K. Every
 * leader appends each evaluation's row to DIR/tune.journal as it finishes (one write per
 * line), and at the end rank 0 writes the outputs from it in (start, evaluation) order.
 * --resume replays each start: evaluations the journal holds give the optimizer their
 * recorded score, bit for bit, and only the rest run. */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/sweep_engine.h"
#include "cli/tune_opt.h"
#include "cli/tune_run.h"
#include "codec/codec.h"
#include "codec/tune.h"
#include "mpi/par.h"
#include "sim/splitmix.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

static const char usage_text[] =
  "usage: mmsim tune SPEC.json --out DIR [--resume] [--progress]\n"
  "       mpirun -n N mmsim tune SPEC.json --out DIR [--resume]\n"
  "Tune scenario fields (gains, controller, ...) on the simulation with NLopt (docs/tune.md).\n\n"
  "  --out DIR     where the outputs go (created if missing)\n"
  "  --resume      finish the tune DIR holds (after a kill); the spec must be the one it started with\n"
  "  --progress    evaluations done, best so far, time left (default when stderr is a terminal)\n\n"
  "outputs in DIR: tune.csv (every evaluation), summary.json, best.json (the tuned scenario,\n"
  "runnable), convergence.svg, tune.spec.json and tune.journal (what --resume reads).\n"
  "Under mpirun each free rank takes the next start (with cases and more ranks than starts,\n"
  "groups of ranks share each evaluation's cases); the outputs are the same for any N.\n"
  "exit status: 0 ok (failed evaluations are rows), 1 an output could not be written, 2 bad\n"
  "usage or a bad spec (the message names the field).\n";

typedef CliSpecArgs TuneOpts;

/* what a group's leader sends its members: an evaluation's parameters (baseline: the
 * scenario's own), or stop */
typedef struct TuneOrder {
  int stop, baseline;
  double values[TUNE_MAX_PARAMS];
} TuneOrder;

/* one process's state while it runs its starts */
typedef struct Tuner {
  TuneJudge j;
  ParGroup g;                       /* the ranks that share each evaluation's cases */
  TuneCase *mine, *all;             /* [n_cases]: this rank's cases; [g.size][n_cases] on the leader */
  int n_cases;
  const char *dir;
  int journal;                      /* fd, O_APPEND */
  char ***cache;                    /* [starts + 1][budget]: rows of an earlier start, or NULL */
  long *budget;                     /* [starts + 1]: evaluations of each start (1 for the baseline) */
  int start;
  long eval;
  long done, total;                 /* this process's evaluations, for --progress */
  double best, t0;
  int progress, io_error, groups;
} Tuner;

static int parse_args(int argc, char **argv, TuneOpts *o) {
  memset(o, 0, sizeof *o);
  o->progress = isatty(STDERR_FILENO);
  for (int i = 1; i < argc; i++) {
    int r = cli_spec_arg("tune", usage_text, 1, argc, argv, &i, o);
    if (r) return r;
  }
  return cli_spec_args_done("tune", o, 1);
}

typedef struct TuneLoad {
  const TuneOpts *o;
  TuneSpec *s;
  TuneJudge *j;
} TuneLoad;

/* sweep_engine_start's parse: the spec and its summary keys */
static int load_spec(void *user, const char *text, size_t len, char *err, size_t errlen) {
  const TuneOpts *o = ((TuneLoad *)user)->o;
  TuneSpec *s = ((TuneLoad *)user)->s;
  TuneJudge *j = ((TuneLoad *)user)->j;
  char msg[1024];
  int rc = codec_tune_parse(text, len, o->spec, s, msg, sizeof msg);
  if (rc) return snprintf(err, errlen, "%s: %s", o->spec, msg), 2;
  if (tune_judge_init(j, s, msg, sizeof msg)) {
    codec_tune_free(s);
    return snprintf(err, errlen, "%s: %s", o->spec, msg), 2;
  }
  return 0;
}

/* the radical inverse of i in base b (Halton's sequence) */
static double radical_inverse(unsigned long i, unsigned b) {
  double f = 1, r = 0;
  for (; i > 0; i /= b) {
    f /= b;
    r += f * (double)(i % b);
  }
  return r;
}

/* start st's point: Halton's point st + 1 shifted by a seeded vector modulo 1 (a
 * Cranley-Patterson rotation), one prime base per parameter */
static void start_point(const TuneSpec *s, int st, double *u) {
  static const unsigned primes[TUNE_MAX_PARAMS] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53,
                                                   59, 61, 67, 71, 73, 79, 83, 89, 97, 101, 103, 107, 109, 113, 127, 131};
  for (int p = 0; p < s->n_params; p++) {
    double shift = (double)(splitmix64_mix(splitmix64_mix(s->seed) ^ (uint64_t)p) >> 11) * 0x1.0p-53;
    double x = radical_inverse((unsigned long)st + 1, primes[p]) + shift;
    u[p] = x - floor(x);
  }
}

static void progress(Tuner *t) {
  if (!t->progress) return;
  double dt = tune_now_s() - t->t0, eta = t->done ? dt / (double)t->done * (double)(t->total - t->done) : 0;
  fprintf(stderr, "\rmmsim tune: %ld/~%ld evaluations here, best score %.6g, %.0f s left   ", t->done, t->total, t->best, eta);
  if (t->done >= t->total) fputc('\n', stderr);
  fflush(stderr);
}

/* this rank's share of an evaluation's cases (c mod the group's size), gathered on the leader */
static int share_cases(Tuner *t, const double *values) {
  memset(t->mine, 0, sizeof *t->mine * (size_t)t->n_cases);
  for (int c = t->g.rank; c < t->n_cases; c += t->g.size) tune_case(&t->j, values, c, &t->mine[c]);
  return par_group_gather(&t->g, t->mine, t->all, sizeof *t->mine * (size_t)t->n_cases);
}

static char row[TUNE_ROW_MAX];

/* evaluation k of t->start at values into row: alone the cases one after the other, in a
 * group of ranks each member its share at once; the same row either way */
static double group_evaluate(Tuner *t, long k, const double *values) {
  double t0 = tune_now_s();
  if (t->g.size == 1) return tune_evaluate(&t->j, t->start, k, values, NULL, t0, row, sizeof row);
  TuneOrder o = {0, values == NULL, {0}};
  if (values) memcpy(o.values, values, sizeof *values * (size_t)t->j.s->n_params);
  if (par_group_bcast(&t->g, &o, sizeof o) || share_cases(t, values)) t->io_error = 1;
  for (int c = 0; c < t->n_cases; c++) t->mine[c] = t->all[(size_t)(c % t->g.size) * (size_t)t->n_cases + (size_t)c];
  return tune_evaluate(&t->j, t->start, k, values, t->mine, t0, row, sizeof row);
}

/* a member of a group: its share of every evaluation its leader orders, until stop */
static int serve_leader(Tuner *t) {
  TuneOrder o;
  for (;;) {
    if (par_group_bcast(&t->g, &o, sizeof o)) return 1;
    if (o.stop) return 0;
    if (share_cases(t, o.baseline ? NULL : o.values)) return 1;
  }
}

/* evaluation t->eval of t->start at the parameters (values; NULL: the baseline): the cached
 * row's score on --resume, else run it and journal its row */
static double evaluate(Tuner *t, const double *values) {
  int slot = t->start + 1;
  long k = t->eval++;
  const char *cached = k < t->budget[slot] && t->cache[slot] ? t->cache[slot][k] : NULL;
  double score;
  TuneRow r;
  if (cached && tune_row_parse(t->j.s, cached, &r) == 0) {
    score = r.score;
  } else {
    score = group_evaluate(t, k, values);
    size_t n = strlen(row);
    if (write(t->journal, row, n) != (ssize_t)n) t->io_error = 1;
  }
  t->done++;
  if (score < t->best) t->best = score;
  progress(t);
  return score;
}

/* parameter p's value at u in [0, 1]: lin min + u (max - min), log geometric */
static double param_value(const TuneParam *p, double u) {
  if (u <= 0) return p->min;
  if (u >= 1) return p->max;
  if (p->scale == TUNE_LOG) return exp(log(p->min) + u * (log(p->max) - log(p->min)));
  return p->min + u * (p->max - p->min);
}

static double objective(int n, const double *u, void *user) {
  Tuner *t = user;
  double v[TUNE_MAX_PARAMS];
  for (int p = 0; p < n; p++) v[p] = param_value(&t->j.s->params[p], u[p]);
  return evaluate(t, v);
}

/* the journal's rows by start and evaluation (the first of each; a line a kill cut short is
 * dropped); into rows[slot][k] */
static int read_journal(const Tuner *t, int slots, char ***rows, char *err, size_t errlen) {
  char path[4200], *line = NULL;
  size_t cap = 0;
  ssize_t len;
  snprintf(path, sizeof path, "%s/tune.journal", t->dir);
  FILE *f = fopen(path, "r");
  if (!f) return snprintf(err, errlen, "cannot read '%.1000s': %s", path, strerror(errno)), -1;
  while ((len = getline(&line, &cap, f)) > 0) {
    TuneRow r;
    if (line[len - 1] != '\n' || tune_row_parse(t->j.s, line, &r)) continue;
    int slot = r.start + 1;
    if (slot < 0 || slot >= slots || r.eval >= t->budget[slot] || rows[slot][r.eval]) continue;
    rows[slot][r.eval] = strdup(line);
  }
  free(line);
  fclose(f);
  return 0;
}

/* cut the file at path after its last newline; 0 ok */
static int cut_journal(const char *path) {
  FILE *f = fopen(path, "r");
  long good = 0, at = 0;
  int c;
  if (!f) return -1;
  while ((c = getc(f)) != EOF)
    if (at++, c == '\n') good = at;
  fclose(f);
  return truncate(path, (off_t)good);
}

/* the folder, the spec record and the journal; 0 ok, 2 with err (rank 0) */
static int open_out(const TuneOpts *o, const TuneSpec *s, char *err, size_t errlen) {
  char path[4200], *text = codec_spec_text(s->sc.spec, s->sc.doc), *old = NULL, msg[512];
  size_t old_len = 0;
  int rc = 2;
  if (!text) return snprintf(err, errlen, "out of memory"), 2;
  if (cli_make_dirs(o->out_dir) != 0) {
    snprintf(err, errlen, "--out '%s': cannot create the directory: %s", o->out_dir, strerror(errno));
    goto done;
  }
  snprintf(path, sizeof path, "%s/tune.spec.json", o->out_dir);
  int had = access(path, F_OK) == 0;
  if (had && !o->resume) {
    snprintf(err, errlen, "--out '%s' holds a tune already: add --resume to finish it, or choose another folder", o->out_dir);
    goto done;
  }
  if (had) {
    if (codec_read_file(path, path, &old, &old_len, msg, sizeof msg)) {
      snprintf(err, errlen, "--resume: %s", msg);
      goto done;
    }
    if (strcmp(old, text) != 0) {
      snprintf(err, errlen, "--resume: the spec (or its scenario) differs from the one the tune in '%s' started with", o->out_dir);
      goto done;
    }
    /* a line a kill cut short goes, so that the rows appended now start on a line of their own */
    snprintf(path, sizeof path, "%s/tune.journal", o->out_dir);
    if (cut_journal(path)) {
      snprintf(err, errlen, "--resume: cannot read or cut '%.1000s'", path);
      goto done;
    }
  } else {
    FILE *f = fopen(path, "w");
    int bad = !f || fputs(text, f) < 0;
    if (f && fclose(f) != 0) bad = 1;
    snprintf(path, sizeof path, "%s/tune.journal", o->out_dir);
    int fd = bad ? -1 : open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    if (fd < 0) {
      snprintf(err, errlen, "cannot write in '%.1000s'", o->out_dir);
      goto done;
    }
    close(fd);
  }
  rc = 0;
done:
  free(text);
  free(old);
  return rc;
}

static void free_rows(char ***rows, const long *budget, int slots) {
  for (int i = 0; rows && i < slots; i++) {
    for (long k = 0; rows[i] && k < budget[i]; k++) free(rows[i][k]);
    free(rows[i]);
  }
  free(rows);
}

/* the group of world rank r of K: with cases and more ranks than starts, the ranks r, r + G,
 * r + 2G ... (G = K / the ranks per start, at most one per case) share each evaluation's
 * cases; else every rank is a group of its own */
static int group_of(const TuneSpec *s, int n_cases, int rank, int size, int *groups) {
  int per = n_cases > 1 && size > s->starts ? size / s->starts : 1;
  if (per > n_cases) per = n_cases;
  *groups = size / per;
  return rank % *groups;
}

/* the starts this rank's group draws (the baseline is unit 0), run by its leader with the
 * members' help; 0 ok, 1 on a journal or message error */
static int run_starts(Tuner *t, const TuneSpec *s, const ParWorld *w) {
  double u0[TUNE_MAX_PARAMS];
  int groups, color = group_of(s, t->n_cases, w->rank, w->size, &groups);
  ParCounter *next = par_counter_create(w);
  if (!next || par_group_create(w, color, &t->g)) return par_counter_free(next), 1;
  size_t n = (size_t)t->n_cases;
  t->mine = calloc(n, sizeof *t->mine);
  t->all = calloc(n * (size_t)t->g.size, sizeof *t->all);
  if (!t->mine || !t->all) t->io_error = 1;
  for (int st = 0; st < s->starts + 1; st++) t->total += t->budget[st];
  t->total = (t->total + groups - 1) / groups;
  t->t0 = tune_now_s();
  if (t->g.rank != 0) {
    t->io_error |= serve_leader(t);
  } else {
    long u;
    while (!t->io_error && (u = par_counter_next(next)) >= 0 && u <= s->starts) {
      int st = (int)u - 1;
      t->start = st;
      t->eval = 0;
      if (st < 0) {
        evaluate(t, NULL);
        continue;
      }
      long evals = 0;
      start_point(s, st, u0);
      topt_minimize(s->algorithm, s->n_params, u0, t->budget[st + 1], s->seed + (uint64_t)st, objective, t, &evals);
      t->done += t->budget[st + 1] - evals;   /* a start that converged early */
    }
    TuneOrder stop = {1, 0, {0}};
    if (par_group_bcast(&t->g, &stop, sizeof stop)) t->io_error = 1;
  }
  t->groups = groups;
  free(t->mine);
  free(t->all);
  par_group_free(&t->g);
  par_counter_free(next);
  return t->io_error;
}

static void release(void *user) { codec_tune_free(((TuneLoad *)user)->s); }

int cli_tune(int argc, char **argv) {
  TuneOpts o;
  TuneSpec s;
  ParWorld w;
  Tuner t;
  char err[1536], path[4200];
  int rc = parse_args(argc, argv, &o), slots = 0;
  if (rc) return rc == 1 ? 0 : rc;
  memset(&t, 0, sizeof t);
  TuneLoad load = {&o, &s, &t.j};
  if ((rc = sweep_engine_start("mmsim tune", o.spec, &w, &argc, &argv, load_spec, release, &load)) != 0) return rc;
  if (w.rank == 0 && (rc = open_out(&o, &s, err, sizeof err)) != 0) fprintf(stderr, "mmsim tune: %s\n", err);
  if ((rc = par_agree_max(&w, rc)) != 0) goto done;
  slots = s.starts + 1;
  t.n_cases = s.n_cases ? s.n_cases : 1;
  t.dir = o.out_dir;
  t.best = INFINITY;
  t.progress = o.progress && w.rank == 0;
  t.budget = calloc((size_t)slots, sizeof *t.budget);
  t.cache = calloc((size_t)slots, sizeof *t.cache);
  rc = !t.budget || !t.cache;
  for (int i = 0; !rc && i < slots; i++) {
    t.budget[i] = i == 0 ? 1 : s.max_evals / s.starts + (i - 1 < s.max_evals % s.starts);
    rc = !(t.cache[i] = calloc((size_t)t.budget[i], sizeof *t.cache[i]));
  }
  snprintf(path, sizeof path, "%s/tune.journal", o.out_dir);
  if (!rc && o.resume && read_journal(&t, slots, t.cache, err, sizeof err)) rc = 1;
  if (!rc && (t.journal = open(path, O_WRONLY | O_APPEND)) < 0) rc = 1, snprintf(err, sizeof err, "cannot append to '%.1000s'", path);
  if (rc) fprintf(stderr, "mmsim tune: %s\n", err[0] ? err : "out of memory");
  if ((rc = par_agree_max(&w, rc)) != 0) goto release;
  double t0 = tune_now_s();
  rc = run_starts(&t, &s, &w);
  if (rc) fprintf(stderr, "mmsim tune: writing '%s' failed\n", path);
  close(t.journal);
  if ((rc = par_agree_max(&w, rc)) != 0 || w.rank != 0) goto release;
  /* rank 0: every row, in order, from the journal */
  char ***rows = calloc((size_t)slots, sizeof *rows);
  long n = 0, need = 0;
  for (int i = 0; rows && i < slots; i++) rows[i] = calloc((size_t)t.budget[i], sizeof *rows[i]);
  rc = rows && read_journal(&t, slots, rows, err, sizeof err) == 0 ? 0 : 1;
  char **flat = rc ? NULL : malloc(sizeof *flat * (size_t)(s.max_evals + 1));
  for (int i = 0; flat && i < slots; i++)
    for (long k = 0; k < t.budget[i]; k++) {
      need += i > 0;
      if (rows[i][k]) flat[n++] = rows[i][k];
    }
  if (!flat || !rows[0][0]) {
    fprintf(stderr, "mmsim tune: %s\n", rc ? err : "the journal lacks the baseline");
    rc = 1;
  } else if (tune_write_outputs(&t.j, o.out_dir, flat, n, err, sizeof err)) {
    fprintf(stderr, "mmsim tune: %s\n", err);
    rc = 1;
  } else {
    printf("tune: %ld evaluations of at most %ld (%s, %d start%s) on %d process%s", n - 1, need,
           codec_tune_algorithm_name(s.algorithm), s.starts, s.starts > 1 ? "s" : "", w.size, w.size > 1 ? "es" : "");
    if (t.groups < w.size) printf(" (%d groups sharing each evaluation's cases)", t.groups);
    printf(" in %.3g s; %s/tune.csv\n", tune_now_s() - t0, o.out_dir);
  }
  free(flat);
  free_rows(rows, t.budget, rows ? slots : 0);
release:
  free_rows(t.cache, t.budget, t.cache ? slots : 0);
  free(t.budget);
done:
  codec_tune_free(&s);
  par_stop(&w);
  return rc;
}
