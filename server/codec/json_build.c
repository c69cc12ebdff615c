/* Builders of scenario JSON (json_build.h). */
#include "codec/json_build.h"
#include "codec/codec.h"

#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include "sim/spatial_sim.h"

cJSON *codec_arrays(cJSON *obj, const CodecArray *a, int n) {
  for (int k = 0; obj && k < n; k++) {
    cJSON *v = a[k].m ? codec_rows(a[k].v, a[k].n, a[k].m) : cJSON_CreateDoubleArray(a[k].v, a[k].n);
    if (!v || !cJSON_AddItemToObject(obj, a[k].key, v)) {
      cJSON_Delete(v);
      cJSON_Delete(obj);
      return NULL;
    }
  }
  return obj;
}

const char *const codec_run_resolvers[] = {"pinv", "feasible", NULL}, *const codec_run_ends[] = {"hold", "restart", NULL};

/* solver {rtol, atol, max_step, max_steps, method, dt}: at the offset of rtol in SimDef and
 * SpatialDef alike */
typedef struct SolverKeys {
  double rtol, atol, max_step;
  long max_steps;
  SimMethod method;
  double dt;
} SolverKeys;
#define SAME(T, m) (offsetof(T, m) - offsetof(T, rtol) == offsetof(SolverKeys, m))
_Static_assert(SAME(SimDef, atol) && SAME(SimDef, max_step) && SAME(SimDef, max_steps) && SAME(SimDef, method) &&
                   SAME(SimDef, dt), "SimDef's solver keys");
#define SAME_S(m) SAME(SpatialDef, m)
_Static_assert(SAME_S(atol) && SAME_S(max_step) && SAME_S(max_steps) && SAME_S(method) && SAME_S(dt), "SpatialDef's solver keys");
static const char *const solver_methods[] = {"ida", "rk2", "rk4", NULL};
_Static_assert(sizeof(long) == sizeof(int64_t), "max_steps is read as an int64_t");
static const Field solver_fields[] = {
  {.key = "rtol", .type = FT_NUM, .off = offsetof(SolverKeys, rtol), .def = 1e-8, .doc = "IDA's relative tolerance"},
  {.key = "atol", .type = FT_NUM, .off = offsetof(SolverKeys, atol), .def = 1e-8, .doc = "IDA's absolute tolerance"},
  {.key = "max_step", .type = FT_NUM, .off = offsetof(SolverKeys, max_step), .unit = "s", .doc = "0: IDA's choice"},
  {.key = "max_steps", .type = FT_INT, .off = offsetof(SolverKeys, max_steps), .n = 8, .lo = 1, .hi = 1e12, .def = 500000,
   .doc = "IDA steps per advance before giving up"},
  {.key = "method", .type = FT_ENUM, .off = offsetof(SolverKeys, method), .flags = FIELD_DEF, .names = solver_methods,
   .doc = "the integrator: ida (variable-step BDF), or the fixed-step explicit rk2 (midpoint, MoorDyn's) or rk4 "
          "(docs/sim.md, \"Fixed-step explicit integration\")"},
  {.key = "dt", .type = FT_NUM, .off = offsetof(SolverKeys, dt), .flags = FIELD_DEF, .lo = 0, .hi = SIM_DT_MAX, .unit = "s",
   .doc = "rk2/rk4: the fixed step; 0: automatic (the lumped lines' stability bound times 0.9)"},
};
const FieldTable codec_solver_table = {solver_fields, FIELDS_N(solver_fields), sizeof(SolverKeys), NULL, NULL, NULL, NULL};

static int name_read(const cJSON *it, const char *path, void *slot, FieldsCtx *ctx, char *err, size_t errlen) {
  if (!it) return 0;
  if (!cJSON_IsString(it)) return fields_fail(ctx, FERR_BAD, path, err, errlen, "expected a string");
  if (strlen(it->valuestring) >= 64) return fields_fail(ctx, FERR_RANGE, path, err, errlen, "longer than 63 characters");
  memcpy(slot, it->valuestring, strlen(it->valuestring) + 1);
  return 0;
}
static cJSON *name_write(const void *slot, const FieldsCtx *ctx) {
  (void)ctx;
  return cJSON_CreateString(slot);
}
const FieldHook codec_name_hook = {name_read, name_write, "{\"type\": \"string\", \"maxLength\": 63}"};

int codec_body_index(const Robot *r, const char *name) {
  for (int j = 0; j < r->n_bodies; j++)
    if (strcmp(r->body[j].name, name) == 0) return j;
  return -1;
}

int codec_renamed(char *err, size_t errlen, const char *prefix, const CodecRename *table, const char *msg) {
  for (int i = 0; table[i].from; i++) {
    size_t n = strlen(table[i].from);
    char next = msg[n];
    if (strncmp(msg, table[i].from, n) != 0) continue;
    if (table[i].from[n - 1] != '.' && next != ':' && next != '.' && next != '[') continue;
    return codec_errorf(err, errlen, "%s%s%s", prefix, table[i].to, msg + n);
  }
  return codec_errorf(err, errlen, "%s%s", prefix, msg);
}
