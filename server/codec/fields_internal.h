/* What the field tables' reader (fields.c) and writer (fields_write.c) share: a field's slot in
 * its struct, its count, its number, the body names of the robot being read or written. */
#ifndef MMSIM_CODEC_FIELDS_INTERNAL_H
#define MMSIM_CODEC_FIELDS_INTERNAL_H

#include <math.h>
#include <stdint.h>
#include "codec/fields.h"
#include "model/spatial.h"

static inline void *slot_of(void *s, const Field *f) { return (char *)s + f->off; }
static inline const void *cslot_of(const void *s, const Field *f) { return (const char *)s + f->off; }
static inline int vec_n(const Field *f, const FieldsCtx *ctx) { return f->n == FIELD_DIM ? ctx->dim : f->n; }
static inline int ccount_of(const void *s, const Field *f) { return *(const int *)((const char *)s + f->count_off); }

/* the index of the name the tag field holds (its value, mapped back) */
static inline int tag_index(const Field *f, const void *s) {
  int v = *(const int *)cslot_of(s, f), n = fields_n_names(f->names);
  for (int k = 0; f->values && k < n; k++)
    if (f->values[k] == v) return k;
  return f->values ? 0 : v;
}

/* a field of one number as a number (a double, an int or int64_t, a name's index, a bit mask, a
 * boolean); NAN for the other types */
static inline double scalar_of(const Field *f, const void *s) {
  const void *p = cslot_of(s, f);
  return f->type == FT_NUM                        ? *(const double *)p
         : f->type == FT_INT && f->n == 8        ? (double)*(const int64_t *)p
         : f->type == FT_INT || f->type == FT_BOOL ? *(const int *)p
         : f->type == FT_ENUM                    ? tag_index(f, s)
         : f->type == FT_FLAGS                   ? *(const unsigned *)p
                                                 : NAN;
}

static inline const char *body_name(const FieldsCtx *ctx, int j) { return ctx->robot->body[j].name; }
static inline int n_bodies(const FieldsCtx *ctx) { return ctx->robot ? ctx->robot->n_bodies : 0; }

#endif
