/* Field tables (issue 20): a document's fields declared once per struct, as MuJoCo's schema
 * tables and libwebsockets' lws_struct maps do: key, type, range, default, offset and doc. One
 * generic reader (cJSON -> struct, errors naming the full field path, "cables[3].density: must
 * be in [0, 100000] kg/m (got -1)"), one writer (struct -> cJSON, exact doubles) and one JSON
 * Schema emitter (docs/ *.schema.json, protocol/schema/) come from each table; maps keyed by the
 * robot's body names are a type (FT_BODIES). What a table cannot say (cross-field rules, other
 * names that resolve to indices) is a struct's check hook or a field's hook, in hand code next
 * to the table. */
#ifndef MMSIM_CODEC_FIELDS_H
#define MMSIM_CODEC_FIELDS_H

#include <stddef.h>
#include <cjson/cJSON.h>

typedef enum FieldType {
  FT_NUM,     /* double; range [lo, hi] (FIELD_GT: lo excluded) */
  FT_INT,     /* int (n = 8: int64_t); an integral number in [lo, hi] */
  FT_STR,     /* char[n]: 1 to n - 1 characters (from chars; none a control one with FIELD_PRINT) */
  FT_ENUM,    /* int: the index of the string in names, or values[index] */
  FT_VEC,     /* double[n] (n = FIELD_DIM: the document's dim, stored in double[3]); items in [lo, hi] */
  FT_OBJ,     /* a struct described by sub */
  FT_LIST,    /* sub structs of size sub->size; the int count at count_off; n at most, lo at least */
  FT_MAP,     /* an object {KEY: sub object}: as FT_LIST, each item's KEY in its char[key_n] at key_off;
                 names (or NULL): the keys it must have */
              /* FT_LIST, FT_MAP of a sub table of one field without a key (FIELDS_ITEM): each item is
                 that field's value (a list of strings, a map of numbers), then sub->check */
  FT_BOOL,    /* int: 0 or 1 from false or true */
  FT_ONEOF,   /* one of the fields alts[] under this key: pick chooses it from the value, its index in
                 the int at count_off (without pick: the document's dim chooses, the key given or not, and
                 the alternative's FIELD_REQ says whether a missing one is an error) */
  FT_FLAGS,   /* unsigned: a bit mask from a list of names (bit k: names[k]), each at most once; def when absent;
                 lo > 0: at least lo names */
  FT_HOOK,    /* read, written and described by hook (what the table cannot say) */
  FT_BODIES,  /* an object {NAME: sub item} keyed by the robot's body names (FieldsCtx.robot), each at most once:
                 body j's item at the slot + j * sub->size (FIELDS_ITEM tables too), read in body order; with
                 need, every body must be given; written for every body; in the schema an object of sub items
                 (n > 0: of at most n, where the keys are names the reader resolves later) */
  FT_BODY,    /* int: the index of the robot's body of that name (FieldsCtx.robot; while a robot is read, a body read
                 before), or values[k] for the name names[k] (other names, "ground"; NULL: none) */
} FieldType;

#define FIELD_REQ 1u    /* required */
#define FIELD_GT 2u     /* lo is excluded (> lo) */
#define FIELD_DEF 4u    /* def is the documented default: in the schema, and not written when equal */
#define FIELD_OMIT0 8u  /* not written when zero (an empty string; a struct all zero or at its defaults): "absent" */
#define FIELD_DIM3 16u  /* only in a dim-3 document */
#define FIELD_KEEP 32u  /* with FIELD_DEF: written even when equal to the default */
#define FIELD_ALIAS 64u /* another key of the field before it: read into the same slot, never written; not both */
#define FIELD_BADNAME 128u /* FT_ENUM: a name not in the list is FERR_BAD, as a wrong type is (not FERR_RANGE);
                              FT_STR: so is a length out of range */
#define FIELD_PRINT 256u   /* FT_STR: no control characters */
#define FIELD_UPTO 512     /* FT_VEC with n2: n (0 or more) to n2 numbers (any count, in the int at count_off) */
#define FIELD_NULL 1024    /* null is a value too, read as absent ("or null" in the schema) */
#define FIELD_OVER 2048    /* FT_BODIES: each item is read over what it holds (no defaults first: a pose over its
                              home pose) */
#define FIELD_DIM (-1)  /* FT_VEC: as many numbers as the document's dim */
#define FIELD_DEG (3.14159265358979323846 / 180.0)   /* a scale: degrees read as radians */

/* What kind of refusal an error is (command_json.c maps them to the protocol's error codes). */
typedef enum FieldsErr {
  FERR_NONE,        /* no error, or a hook's own message without a kind */
  FERR_BAD,         /* missing, the wrong type or shape, given twice: bad_field */
  FERR_UNKNOWN,     /* a key the table does not declare: unknown_field */
  FERR_NOT_FINITE,  /* NaN, an infinity or a number too large for a double: not_finite */
  FERR_RANGE,       /* outside its range, a name not in the list, too many or too few items: out_of_range */
} FieldsErr;

typedef struct Field Field;

typedef struct FieldsCtx {
  int dim;              /* set by the field named "dim" when a table has one (2 or 3) */
  void *root;           /* the outermost struct being read or written (for names that resolve) */
  void *user;           /* what a document's hooks share (a folder, a parsed scenario) */
  int keep;             /* 1: an absent field of the outermost struct keeps what it holds (a document
                           read over defaults set in code: a scenario over sim_default_def) */
  int items;            /* 1: an FT_VEC item's error names the item ("kp[1]"), else the vector ("kp") */
  const double (*range)[2];   /* the [lo, hi] of a field with .range = k is range[k - 1] (limits known
                                 at read time; the table's lo, hi are their documented defaults) */
  FieldsErr code;       /* with an error: its kind (fields_fail) */
  char field[128];      /* with an error: the path it names */
  const struct Robot *robot;   /* FT_BODIES, FT_BODY: the robot whose body names are the keys or the values
                                  (model/spatial.h); NULL: none */
  const Field *hook_field;     /* FT_HOOK: the field whose hook is called (one hook for several keys; FIELD_REQ
                                  says whether it is required); read it on entry, a nested read changes it */
} FieldsCtx;

/* One item of an FT_VEC tuple: its own range, and whether it is an integer ([from, to, count]). */
typedef struct FieldItem {
  double lo, hi;
  int integer;
} FieldItem;

typedef struct FieldHook {
  /* item is NULL when the key is absent; 0 ok, -1 with err */
  int (*read)(const cJSON *item, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen);
  cJSON *(*write)(const void *slot, const FieldsCtx *ctx);
  const char *schema;   /* the field's JSON Schema as JSON text (its doc becomes "description") */
} FieldHook;

typedef struct FieldTable {
  const Field *f;
  int n;
  size_t size;                    /* sizeof the struct */
  const char *doc;                /* "description" of the object */
  const char *schema_extra;       /* JSON text of an object whose members join the object's schema */
  /* after every field is read: the cross-field rules (0 ok, -1 with err); NULL: none */
  int (*check)(const cJSON *obj, const char *path, void *s, FieldsCtx *ctx, char *err, size_t errlen);
  /* 1 if field f of s is not written (a key that belongs to another variant); NULL: none */
  int (*omit)(const void *s, const Field *f, const FieldsCtx *ctx);
} FieldTable;

struct Field {
  const char *key;
  FieldType type;
  size_t off;                     /* offsetof the slot */
  int n;                          /* FT_VEC numbers, FT_STR bytes, FT_LIST most items */
  int n2;                         /* FT_VEC: n or n2 numbers (n2 > n, the slot holds n2), how many
                                     were given in the int at count_off; 0: n */
  unsigned flags;
  double lo, hi;                  /* FT_NUM, FT_INT, FT_VEC items; FT_LIST least items (lo) */
  double def;                     /* FT_NUM, FT_INT, FT_ENUM (index) and every FT_VEC item */
  const double *defv;             /* FT_VEC: the default of each item instead, or NULL */
  const char *const *names;       /* FT_ENUM, FT_FLAGS, FT_BODY, NULL-terminated */
  const char *chars;              /* FT_STR: the characters allowed, as a regex class body ("A-Za-z0-9_-"); NULL: any */
  const int *values;              /* FT_ENUM, FT_BODY: the value stored for each name; NULL: its index */
  int range;                      /* k > 0: the range is ctx->range[k - 1] (FieldsCtx) */
  const FieldTable *sub;          /* FT_OBJ, FT_LIST; FT_HOOK: the table whose schema is the field's
                                     (a value the hook checks with it and keeps in another form;
                                     an item table: its one field's; with n, a list of at most n
                                     of them, lo at least) */
  /* FT_ENUM: a oneOf by this discriminator (at most one such field per table): it is read first,
   * and the object's other keys are the table's and those of variants[index of its name] */
  const FieldTable *const *variants;
  size_t count_off;               /* FT_LIST, FT_MAP, FT_VEC with n2: offsetof the int count */
  size_t key_off;                 /* FT_MAP: offsetof the item's key (char[key_n]) in the item */
  int key_n;
  const char *key_schema;         /* FT_MAP: JSON text of "propertyNames", or NULL */
  const char *unit;               /* in range messages ("N"), or NULL */
  const char *doc;                /* "description" in the schema */
  const FieldHook *hook;          /* FT_HOOK */
  double scale;                   /* FT_NUM: the value stored is the one given times scale (degrees
                                     read as radians; the writer gives back the exact number); 0: 1 */
  const double *scales;           /* FT_VEC: item k is stored as given times scales[k] (0: as given), the range
                                     checked on the number given; the writer gives back fields_descale's */
  const Field *alts;              /* FT_ONEOF: the alternatives (their key unused) */
  int n_alts;
  int (*pick)(const cJSON *item); /* FT_ONEOF: the index of the alternative for item; NULL: chosen by the
                                     document's dim, alts[0] in dim 2 and alts[1] in dim 3 (no index kept) */
  const FieldItem *items;         /* FT_VEC: a tuple, item k in items[k]'s range (an error names the item); NULL */
  const char *need;               /* FT_BODIES: every body must be given, else "PATH.NAME: missing (need)"; NULL: any */
};

#define FIELDS_N(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define FIELDS_ITEM NULL   /* the key of an item table's one field: the item is the field's value */

/* A string that is checked and dropped ("description"): never written. */
extern const FieldHook fields_text_hook;

/* Fill err with "path: text" and ctx->code, ctx->field with its kind and path; returns -1
 * (for hooks and checks: `return fields_fail(ctx, FERR_RANGE, path, err, errlen, ...)`). */
int fields_fail(FieldsCtx *ctx, FieldsErr code, const char *path, char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Set every field of s the table declares to its default (zero where none); what it does not
 * declare is left as it is (a reader starts from a zeroed struct). */
void fields_defaults(const FieldTable *t, void *s);
/* Read obj into s (its fields' defaults first; the rest of s zeroed by the caller): unknown and duplicate keys, wrong types, non-finite and
 * out-of-range numbers are errors naming path.key ("root" for an empty path at the top).
 * s may be left partly written on error: read into a scratch copy. 0 ok, -1 with err. */
int fields_read(const cJSON *obj, const char *path, const FieldTable *t, void *s, FieldsCtx *ctx, char *err,
                size_t errlen);
/* obj is an object whose keys are all in the NULL-terminated list keys (at most 32), each once:
 * the table reader's key check for a hand reader. 0 ok, -1 with err. */
int fields_check_keys(const cJSON *obj, const char *path, const char *const keys[], FieldsCtx *ctx, char *err, size_t errlen);
/* One value by field f's rules into s + f->off, item present or not (NULL), as the table's reader
 * reads it: what a hook or a hand reader reads with a field's rules. 0 ok, -1 with err. */
int fields_read_value(const cJSON *item, const char *path, const Field *f, void *s, FieldsCtx *ctx, char *err,
                      size_t errlen);
/* The value of field f of s (at s + f->off), as the table's writer writes it: what a hook or a hand
 * writer writes with a field's rules (fields_read_value's mirror). NULL if out of memory. */
cJSON *fields_write_value(const Field *f, const void *s, const FieldsCtx *ctx);
/* The shortest decimal (at most 15 digits) that, times scale, is x within 4 ulps: the number an FT_VEC
 * item of that scale is written as (-135 degrees, not -135.00000000000003); else x times 1 / scale. */
double fields_descale(double x, double scale);
/* s as an object, every field in table order (less the omitted ones). NULL if out of memory. */
cJSON *fields_write(const FieldTable *t, const void *s, FieldsCtx *ctx);
/* The number of names of a NULL-terminated list; t's discriminator (the FT_ENUM field with
 * variants), or NULL. */
int fields_n_names(const char *const *names);
const Field *fields_tag(const FieldTable *t);
/* The JSON Schema of t (an object schema; the caller adds $schema, $id and title). NULL if out
 * of memory. */
cJSON *fields_schema(const FieldTable *t);
/* A document's schema: draft-07 header, id, title and t's object schema (an item table's one
 * field's schema: a oneOf of whole objects, FT_ONEOF of FT_OBJ alternatives). */
cJSON *fields_document_schema(const FieldTable *t, const char *id, const char *title);
/* obj printed with every object's keys sorted (a canonical form to compare schemas byte by
 * byte); release with free(). */
char *fields_canonical(const cJSON *obj);

#endif
