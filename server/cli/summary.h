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

/* Every value is NaN until set; NaN and infinities are written as null. */
typedef struct Summary {
  char scenario[64];                 /* SimDef name */
  char status[16];                   /* "ok" or "failed" */
  char message[512];                 /* solver message when failed, else "" */
  double value[SUMMARY_N_KEYS];
} Summary;

/* Name and one-line meaning (with unit) of key i; NULL past the end. */
const char *summary_key(int i);
const char *summary_key_doc(int i);

/* The meaning of key i for a figure's title: the planar doc, or with body[0] and body[1] the
 * names of a spatial run's bodies 0 and 1, its 3-D definition naming the body. */
void summary_key_title(int i, const char *const body[2], char *buf, size_t n);

/* Index of key, or -1 if there is no such key. */
int summary_find(const char *key);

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

/* ---- assertions: "KEY OP NUMBER", OP one of < <= > >= ==, blanks optional; or "status == ok" */

typedef enum AssertOp { ASSERT_LT, ASSERT_LE, ASSERT_GT, ASSERT_GE, ASSERT_EQ } AssertOp;

typedef struct Assertion {
  int key;                           /* index into the summary keys; -1 for "status == ok" */
  AssertOp op;
  double bound;
  char text[160];                    /* the expression as given, for messages */
} Assertion;

/* Parse expr; -1 with a message naming the problem (malformed, unknown key, bad number). */
int assertion_parse(const char *expr, Assertion *a, char *err, size_t errlen);

/* 1 if the summary satisfies a (a NaN value never does; "status == ok": its status is "ok"), else 0. */
int assertion_holds(const Assertion *a, const Summary *s);

#endif
