/* The figures of one `mmsim run` (summary.json) and the --assert expressions checked against
 * them. Keys are dotted paths ("macro.pos_err_max_mm"); the JSON nests them one level deep
 * ({"macro": {"pos_err_max_mm": ...}}). Numbers are printed with %.9g, so the file is the same
 * for the same run except for the wall-clock figures solver.wall_s and solver.realtime_factor. */
#ifndef MMSIM_SUMMARY_H
#define MMSIM_SUMMARY_H

#include <stddef.h>
#include <stdio.h>

/* How many keys the summary has (summary_key(i) for i < SUMMARY_N_KEYS). */
#define SUMMARY_N_KEYS 40

/* The keys only some runs have (summary_run_key(i)): those of robots with catenary cables
 * (issue 21: "cables.*", "start.*") and of body-named runs ("bodies.*": every body's errors and
 * tensions, a chain's third body too), some of them lists (one value per body or per cable, in
 * the robot file's order; at most SUMMARY_LIST_MAX). Written after the others, in their groups,
 * only when set. A body-named sweep's sweep.csv has the "bodies.*" entries as columns (cli/sweep.h). */
#define SUMMARY_N_RUN_KEYS 13
#define SUMMARY_LIST_MAX 64

/* Every value is NaN until set; NaN and infinities are written as null. */
typedef struct Summary {
  char scenario[64];                 /* SimDef name */
  char status[16];                   /* "ok" or "failed" */
  char message[512];                 /* solver message when failed, else "" */
  double value[SUMMARY_N_KEYS];
  int run_n[SUMMARY_N_RUN_KEYS];     /* values set of each run key: 0 not set (not written) */
  double run_value[SUMMARY_N_RUN_KEYS][SUMMARY_LIST_MAX];
  /* rk2/rk4 runs only (written in "solver" when method is set; not columns of sweep.csv): */
  char method[8];                    /* solver.method: "rk2" or "rk4"; "" for ida (not written) */
  double dt, dt_bound;               /* solver.dt (s), the fixed step; solver.dt_bound (s), the
                                        smallest stability bound, null without lumped cables */
  char dt_bound_by[48];              /* solver.dt_bound_by: what set it ("cables[3] lumped line") */
} Summary;

/* Name and one-line meaning (with unit) of key i; NULL past the end. */
const char *summary_key(int i);
const char *summary_key_doc(int i);

/* The meaning of key i for a figure's title: the planar doc, or with body[0] and body[1] the
 * names of a spatial run's bodies 0 and 1, its 3-D definition naming the body. */
void summary_key_title(int i, const char *const body[2], char *buf, size_t n);

/* Index of key, or -1 if there is no such key. */
int summary_find(const char *key);

/* The run keys: name, meaning, 1 if a list (NULL / 0 past the end); index of a name or -1; set
 * one (n values, n = 1 for a scalar key; a key that must exist). */
const char *summary_run_key(int i);
const char *summary_run_key_doc(int i);
int summary_run_key_is_list(int i);
int summary_run_find(const char *key);
void summary_set_run(Summary *s, const char *key, const double *v, int n);
/* entry k of run key (a key that must exist); NaN when not set or past its values */
double summary_run_get(const Summary *s, const char *key, int k);

/* All values NaN, status "ok". */
void summary_init(Summary *s, const char *scenario);

/* Set a key that must exist (programmer error otherwise). */
void summary_set(Summary *s, const char *key, double v);
double summary_get(const Summary *s, const char *key);

/* Warning k (0, 1, ...) the values call for, as one sentence in buf: cables that pushed (a
 * negative tension applied), a resolver that asked cables to push while their limits held them
 * slack, samples without feasible tensions. 1 if warning k applies, 0 if not, -1 past the last. */
int summary_warning(const Summary *s, int k, char *buf, size_t cap);

/* Every warning that applies, one line "  warning: ..." each, to f. */
void summary_print_warnings(const Summary *s, FILE *f);

/* Every warning that applies, joined by "; " into buf ("" for none). */
void summary_warnings_text(const Summary *s, char *buf, size_t cap);

/* Write the nested JSON object with a trailing newline, "warnings" (a list of the warnings'
 * sentences) after "message". 0 ok, -1 on a write error. */
int summary_write_json(const Summary *s, FILE *f);
/* The JSON pieces the mmsim outputs written by hand share (summary.json, the eigenvalues, the
 * catenary keys): text as a string literal (quotes, backslashes and control characters
 * escaped), v as %.9g or null when not finite. */
void summary_put_string(FILE *f, const char *text);
void summary_put_number(FILE *f, double v);

/* ---- assertions: "KEY OP NUMBER", OP one of < <= > >= ==, blanks optional; or "status == ok".
 * KEY is a summary key or a run key; a list run key takes an index, KEY[I] (I from 0, the body
 * or cable in file order: "start.offset_mm[0] < 100"). */

typedef enum AssertOp { ASSERT_LT, ASSERT_LE, ASSERT_GT, ASSERT_GE, ASSERT_EQ } AssertOp;

#define ASSERT_STATUS (-1)           /* Assertion.key of "status == ok" */
#define ASSERT_RUN_KEY (-2)          /* Assertion.key of a run key (run_key, item) */

typedef struct Assertion {
  int key;                           /* index into the summary keys, or ASSERT_STATUS, ASSERT_RUN_KEY */
  int run_key, item;                 /* ASSERT_RUN_KEY: the run key and its entry (0 for a scalar) */
  AssertOp op;
  double bound;
  char name[80];                     /* the key as written, with its index */
  char text[160];                    /* the expression as given, for messages */
} Assertion;

/* Parse expr; -1 with a message naming the problem (malformed, unknown key, a list without an
 * index or a scalar with one, bad number). */
int assertion_parse(const char *expr, Assertion *a, char *err, size_t errlen);

/* The value a judges (NaN for the status, or a run key the run has not set or an index past the
 * list's end). */
double assertion_value(const Assertion *a, const Summary *s);

/* 1 if the summary satisfies a (a NaN value never does; "status == ok": its status is "ok"), else 0. */
int assertion_holds(const Assertion *a, const Summary *s);

/* What a judged, for a message: "KEY = VALUE", "status STATUS", or "KEY: not in this run's
 * summary" / "KEY: the list has N values". */
void assertion_describe(const Assertion *a, const Summary *s, char *buf, size_t n);

#endif
