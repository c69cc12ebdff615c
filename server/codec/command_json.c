/* Parsing and validation of the client messages of mmsim.v1 (protocol/README.md): JSON text
 * in, a Command or an error code with a message naming the field out. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <cjson/cJSON.h>
#include "codec/command.h"
#include "codec/command_internal.h"

#define SAFE_INT 9007199254740992.0     /* 2^53 */
#define TIME_MAX_S 1e6                  /* |t| of a waypoint, delay, duration */
#define FREQ_MAX_HZ 100.0

static const char *const command_names[CMD_COUNT] = {
  "subscribe", "set_gains", "disturbance", "clear_disturbances", "pause", "resume", "reset",
  "step", "set_time_scale", "set_trajectory", "set_resolver", "get_state", "ping", "auth",
  "create_room", "join_room", "leave_room", "list_rooms", "close_room", "get_scenario", "set_controller"};
static const char *const error_names[CERR_COUNT] = {
  "none", "bad_json", "bad_type", "unknown_field", "bad_field", "not_finite", "out_of_range",
  "too_large", "not_paused", "solver_failed", "internal", "forbidden", "rate_limited",
  "not_found", "limit_reached", "wrong_clock", "end_of_run", "unsupported"};
static const char *const stage_names[] = {"macro", "micro", NULL};
static const char *const kind_names[] = {"step", "pulse", "ramp", "sine", "gust", NULL};
/* the kinds a client may send, in this order: kind_names, then the wind (no csv on the wire) */
static const char *const live_kind_names[] = {"step", "pulse", "ramp", "sine", "gust", "wind", NULL};
static const DistKind live_kinds[] = {DIST_STEP, DIST_PULSE, DIST_RAMP, DIST_SINE, DIST_GUST, DIST_WIND};
#define WIND_MAX_MS 150.0   /* m/s, bound on |velocity| + 3 sigma of a live wind */
static const char *const resolver_names[] = {"pinv", "feasible", NULL};
static const char *const field_names[] = {"macro", "micro", "desired", "error", "cables",
                                          "disturbance", "solver", NULL};

const char *codec_command_name(CommandType t) {
  return (t >= 0 && t < CMD_COUNT) ? command_names[t] : NULL;
}
const char *codec_error_name(CommandErrorCode c) {
  return (c >= 0 && c < CERR_COUNT) ? error_names[c] : NULL;
}
const char *codec_stage_name(int stage) { return (stage == 0 || stage == 1) ? stage_names[stage] : NULL; }
const char *codec_dist_kind_name(DistKind k) {
  if (k == DIST_CSV) return "csv";
  if (k == DIST_WIND) return "wind";
  return (k >= DIST_STEP && k <= DIST_GUST) ? kind_names[k] : NULL;
}
const char *codec_resolver_name(SimResolver r) {
  return (r == SIM_RESOLVER_PINV || r == SIM_RESOLVER_FEASIBLE) ? resolver_names[r] : NULL;
}
const char *codec_field_name(int bit) {
  return (bit >= 0 && bit < FRAME_F_COUNT) ? field_names[bit] : NULL;
}

CommandLimits codec_command_limits(double force_limit) {
  CommandLimits l = {1.0, 120.0, 1e10, force_limit, 100.0, 10000, 60.0, NULL};
  return l;
}

/* ---- errors ------------------------------------------------------------------------------ */

/* copy at most cap-1 bytes of s without cutting a UTF-8 sequence */
static void copy_utf8(char *dst, size_t cap, const char *s) {
  size_t n = strlen(s);
  if (n >= cap) {
    n = cap - 1;
    while (n > 0 && ((unsigned char)s[n] & 0xC0) == 0x80) n--;
  }
  memcpy(dst, s, n);
  dst[n] = '\0';
}

/* append s to the string in dst (capacity cap), truncating at a UTF-8 boundary */
static void cat_utf8(char *dst, size_t cap, const char *s) {
  size_t n = strlen(dst);
  if (n + 1 < cap) copy_utf8(dst + n, cap - n, s);
}

int codec_command_error(CommandError *e, CommandErrorCode code, const char *field, const char *text) {
  e->code = code;
  copy_utf8(e->field, sizeof e->field, field ? field : "");
  e->message[0] = '\0';
  if (e->field[0]) {
    cat_utf8(e->message, sizeof e->message, e->field);
    cat_utf8(e->message, sizeof e->message, ": ");
  }
  cat_utf8(e->message, sizeof e->message, text);
  return -1;
}

/* always returns -1; the message is "field: text" (or text alone without a field) */
static int fail(CommandError *e, CommandErrorCode code, const char *field, const char *fmt, ...) {
  char text[200];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(text, sizeof text, fmt, ap);
  va_end(ap);
  return codec_command_error(e, code, field, text);
}

/* path.key, path[i] */
static void join_key(char *out, size_t cap, const char *path, const char *key) {
  copy_utf8(out, cap, path);
  if (path[0]) cat_utf8(out, cap, ".");
  cat_utf8(out, cap, key);
}
static void join_index(char *out, size_t cap, const char *path, int i) {
  snprintf(out, cap, "%s[%d]", path, i);
}

/* ---- text checks --------------------------------------------------------------------------- */

/* a string that spells a non-finite number: NaN, Inf, Infinity with optional sign */
static int spells_nonfinite(const char *s) {
  if (*s == '+' || *s == '-') s++;
  static const char *const words[] = {"nan", "inf", "infinity"};
  for (size_t w = 0; w < 3; w++) {
    size_t n = strlen(words[w]), i = 0;
    while (i < n && s[i] && (s[i] | 0x20) == words[w][i]) i++;
    if (i == n && s[n] == '\0') return 1;
  }
  return 0;
}

/* ---- member readers --------------------------------------------------------------------- */

/* obj's keys must all be in allowed (NULL-terminated), each at most once */
static int check_keys(const cJSON *obj, const char *path, const char *const allowed[],
                      const char *what, CommandError *e) {
  unsigned seen = 0;
  char field[160];
  for (const cJSON *c = obj->child; c; c = c->next) {
    const char *k = c->string ? c->string : "";
    int idx = -1;
    for (int i = 0; allowed[i]; i++)
      if (strcmp(k, allowed[i]) == 0) { idx = i; break; }
    join_key(field, sizeof field, path, k);
    if (idx < 0) return fail(e, CERR_UNKNOWN_FIELD, field, "not a member of %s", what);
    if (seen & (1u << idx)) return fail(e, CERR_BAD_FIELD, field, "given more than once");
    seen |= 1u << idx;
  }
  return 0;
}

static int read_number(const cJSON *it, const char *field, double *out, CommandError *e) {
  if (!it) return fail(e, CERR_BAD_FIELD, field, "missing (expected a number)");
  if (cJSON_IsString(it) && spells_nonfinite(it->valuestring))
    return fail(e, CERR_NOT_FINITE, field, "must be a finite number (got \"%s\")", it->valuestring);
  if (!cJSON_IsNumber(it)) return fail(e, CERR_BAD_FIELD, field, "expected a number");
  if (!isfinite(it->valuedouble)) return fail(e, CERR_NOT_FINITE, field, "must be a finite number");
  *out = it->valuedouble;
  return 0;
}

/* a finite number in [lo, hi] (or (lo, hi] when lo_open) */
static int read_range(const cJSON *it, const char *field, double lo, double hi, int lo_open,
                      double *out, CommandError *e) {
  double v;
  if (read_number(it, field, &v, e)) return -1;
  if (lo_open ? !(v > lo && v <= hi) : !(v >= lo && v <= hi))
    return fail(e, CERR_OUT_OF_RANGE, field, "must be in %c%g, %g] (got %s)", lo_open ? '(' : '[',
                lo, hi, sim_num(v).s);
  *out = v;
  return 0;
}

int codec_command_check_keys(const cJSON *obj, const char *path, const char *const allowed[], const char *what,
                             CommandError *e) {
  return check_keys(obj, path, allowed, what, e);
}
int codec_command_read_range(const cJSON *it, const char *field, double lo, double hi, CommandError *e, double *out) {
  return read_range(it, field, lo, hi, 0, out, e);
}

/* an integral number in [lo, hi] */
static int read_integer(const cJSON *it, const char *field, double lo, double hi, double *out,
                        CommandError *e) {
  double v;
  if (read_number(it, field, &v, e)) return -1;
  if (v != floor(v)) return fail(e, CERR_BAD_FIELD, field, "expected an integer (got %s)", sim_num(v).s);
  if (!(v >= lo && v <= hi))
    return fail(e, CERR_OUT_OF_RANGE, field, "must be in [%.0f, %.0f] (got %s)", lo, hi, sim_num(v).s);
  *out = v;
  return 0;
}

/* an array of exactly n numbers, each in [lo, hi] */
static int read_vector(const cJSON *it, const char *field, int n, double lo, double hi,
                       double *out, CommandError *e) {
  if (!it) return fail(e, CERR_BAD_FIELD, field, "missing (expected an array of %d numbers)", n);
  if (!cJSON_IsArray(it)) return fail(e, CERR_BAD_FIELD, field, "expected an array of %d numbers", n);
  int count = cJSON_GetArraySize(it);
  if (count != n)
    return fail(e, CERR_BAD_FIELD, field, "expected an array of %d numbers (got %d elements)", n, count);
  char sub[160];
  int i = 0;
  for (const cJSON *c = it->child; c; c = c->next, i++) {
    join_index(sub, sizeof sub, field, i);
    if (read_range(c, sub, lo, hi, 0, &out[i], e)) return -1;
  }
  return 0;
}

/* a string from names (NULL-terminated): its index */
static int read_enum(const cJSON *it, const char *field, const char *const names[], int *out,
                     CommandError *e) {
  char list[160] = "";
  for (int i = 0; names[i]; i++) {
    size_t n = strlen(list);
    snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "", names[i]);
  }
  if (!it) return fail(e, CERR_BAD_FIELD, field, "missing (expected one of %s)", list);
  if (!cJSON_IsString(it)) return fail(e, CERR_BAD_FIELD, field, "expected a string, one of %s", list);
  for (int i = 0; names[i]; i++)
    if (strcmp(it->valuestring, names[i]) == 0) { *out = i; return 0; }
  char got[64];
  copy_utf8(got, sizeof got, it->valuestring);
  return fail(e, CERR_OUT_OF_RANGE, field, "must be one of %s (got \"%s\")", list, got);
}

/* the request id as JSON text */
static int read_id(const cJSON *it, Command *out, CommandError *e) {
  if (cJSON_IsString(it)) {
    const unsigned char *s = (const unsigned char *)it->valuestring;
    size_t chars = 0;
    for (const unsigned char *p = s; *p; p++) chars += (*p & 0xC0) != 0x80;
    if (chars > CMD_ID_MAX)
      return fail(e, CERR_BAD_FIELD, "id", "a string id has at most %d characters (got %zu)",
                  CMD_ID_MAX, chars);
    char *o = out->id;
    *o++ = '"';
    for (const unsigned char *p = s; *p; p++) {
      if (*p == '"' || *p == '\\') { *o++ = '\\'; *o++ = (char)*p; }
      else if (*p < 0x20) o += sprintf(o, "\\u%04x", *p);
      else *o++ = (char)*p;
    }
    *o++ = '"';
    *o = '\0';
  } else if (cJSON_IsNumber(it)) {
    double v = it->valuedouble;
    if (!(isfinite(v) && v == floor(v) && fabs(v) < SAFE_INT))
      return fail(e, CERR_BAD_FIELD, "id", "a numeric id must be an integer within +-2^53");
    snprintf(out->id, sizeof out->id, "%.0f", v);
  } else {
    return fail(e, CERR_BAD_FIELD, "id", "expected a string or an integer");
  }
  out->has_id = 1;
  return 0;
}

/* ---- per message ------------------------------------------------------------------------- */

static int parse_subscribe(const cJSON *m, const CommandLimits *lim, Command *out, CommandError *e) {
  static const char *const keys[] = {"type", "id", "rate_hz", "fields", NULL};
  if (check_keys(m, "", keys, "subscribe", e)) return -1;
  if (read_range(cJSON_GetObjectItemCaseSensitive(m, "rate_hz"), "rate_hz", lim->rate_min_hz,
                 lim->rate_max_hz, 0, &out->u.subscribe.rate_hz, e))
    return -1;
  const cJSON *f = cJSON_GetObjectItemCaseSensitive(m, "fields");
  unsigned mask = FRAME_F_ALL;
  if (f) {
    if (!cJSON_IsArray(f)) return fail(e, CERR_BAD_FIELD, "fields", "expected an array of strings");
    mask = 0;
    int i = 0;
    char sub[32];
    for (const cJSON *c = f->child; c; c = c->next, i++) {
      int bit;
      join_index(sub, sizeof sub, "fields", i);
      if (read_enum(c, sub, field_names, &bit, e)) return -1;
      if (mask & (1u << bit)) return fail(e, CERR_BAD_FIELD, sub, "\"%s\" given twice", field_names[bit]);
      mask |= 1u << bit;
    }
  }
  out->u.subscribe.fields = mask;
  return 0;
}

/* kp and kd: 3 numbers (planar) or 6 (spatial rooms: x, y, z, about x, y, z); the stage, or a
 * body by name (spatial rooms) */
static int parse_gains(const cJSON *m, const CommandLimits *lim, Command *out, CommandError *e) {
  static const char *const keys[] = {"type", "id", "stage", "body", "kp", "kd", NULL};
  const cJSON *kp = cJSON_GetObjectItemCaseSensitive(m, "kp"), *kd = cJSON_GetObjectItemCaseSensitive(m, "kd");
  const cJSON *body = cJSON_GetObjectItemCaseSensitive(m, "body");
  int stage = 0;
  if (check_keys(m, "", keys, "set_gains", e)) return -1;
  out->u.gains.body[0] = '\0';   /* the union may hold an earlier command's bytes (a disturbance's) */
  if (body) {
    if (cJSON_GetObjectItemCaseSensitive(m, "stage"))
      return fail(e, CERR_BAD_FIELD, "body", "give stage or body, not both");
    if (!cJSON_IsString(body) || !body->valuestring[0] || strlen(body->valuestring) >= sizeof out->u.gains.body)
      return fail(e, CERR_BAD_FIELD, "body", "expected the name of a body of the robot (at most %zu characters)",
                  sizeof out->u.gains.body - 1);
    snprintf(out->u.gains.body, sizeof out->u.gains.body, "%s", body->valuestring);
  } else if (read_enum(cJSON_GetObjectItemCaseSensitive(m, "stage"), "stage", stage_names, &stage, e)) {
    return -1;
  }
  out->u.gains.stage = stage == 0 ? SIM_MACRO : SIM_MICRO;
  out->u.gains.six = cJSON_IsArray(kp) && cJSON_GetArraySize(kp) == 6;
  if (out->u.gains.six)
    return read_vector(kp, "kp", 6, 0.0, lim->gain_max, out->u.gains.sg.kp, e) ||
           read_vector(kd, "kd", 6, 0.0, lim->gain_max, out->u.gains.sg.kd, e) ? -1 : 0;
  return read_vector(kp, "kp", 3, 0.0, lim->gain_max, out->u.gains.g.kp, e) ||
         read_vector(kd, "kd", 3, 0.0, lim->gain_max, out->u.gains.g.kd, e) ? -1 : 0;
}

static int parse_disturbance(const cJSON *m, const CommandLimits *lim, Command *out,
                             CommandError *e) {
  static const char *const keys[4][10] = {   /* step, pulse, ramp, sine */
    {"type", "id", "target", "kind", "delay", "duration", "F", NULL},
    {"type", "id", "target", "kind", "delay", "duration", "F", NULL},
    {"type", "id", "target", "kind", "delay", "duration", "F", NULL},
    {"type", "id", "target", "kind", "delay", "duration", "F", "freq_hz", "phase_deg", NULL}};
  static const char *const gust_keys[] = {"type", "id", "target", "kind", "delay", "duration", "mean",
                                          "sigma", "f_c_hz", "f_min_hz", "f_max_hz", "f_c", "f_min", "f_max",
                                          "n", "seed", NULL};
  static const char *const wind_keys[] = {"type", "id", "kind", "delay", "duration", "velocity", "sigma", "f_c_hz",
                                          "f_min_hz", "f_max_hz", "n", "seed", "shear", NULL};
  DistSpec *d = &out->u.dist;
  memset(d, 0, sizeof *d);
  int kind, target = 0;
  if (read_enum(cJSON_GetObjectItemCaseSensitive(m, "kind"), "kind", live_kind_names, &kind, e)) return -1;
  char what[32];
  snprintf(what, sizeof what, "a %s disturbance", live_kind_names[kind]);
  kind = (int)live_kinds[kind];
  int wind = kind == DIST_WIND;
  if (check_keys(m, "", wind ? wind_keys : kind == DIST_GUST ? gust_keys : keys[kind], what, e)) return -1;
  const cJSON *tg = cJSON_GetObjectItemCaseSensitive(m, "target");
  if (wind) {
    target = 0;                       /* a wind has no target: every body with drag feels it */
  } else if (cJSON_IsString(tg) && strcmp(tg->valuestring, "macro") != 0 && strcmp(tg->valuestring, "micro") != 0) {   /* a body */
    size_t len = strlen(tg->valuestring);
    if (len == 0 || len >= sizeof d->body)
      return fail(e, CERR_OUT_OF_RANGE, "target", "expected macro, micro or a body's name of at most %zu characters", sizeof d->body - 1);
    memcpy(d->body, tg->valuestring, len + 1);
    target = -1;
  } else if (read_enum(tg, "target", stage_names, &target, e)) {
    return -1;
  }
  d->kind = (DistKind)kind;
  d->target = target;
  /* F, mean, sigma: [fx, fy, tau] or the full wrench [fx, fy, fz, mx, my, mz] (3-D rooms) */
  d->six = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(m, kind == DIST_GUST ? "mean" : "F")) == 6;
  int axes = d->six ? 6 : 3;

  const cJSON *it = cJSON_GetObjectItemCaseSensitive(m, "delay");
  if (it && read_range(it, "delay", 0.0, TIME_MAX_S, 0, &d->delay, e)) return -1;
  it = cJSON_GetObjectItemCaseSensitive(m, "duration");
  int need_duration = kind == DIST_PULSE || kind == DIST_RAMP;
  if (it || need_duration) {
    if (read_range(it, "duration", 0.0, TIME_MAX_S, need_duration, &d->duration, e)) return -1;
  }
  double FL = wind ? WIND_MAX_MS : lim->force_limit;   /* a wind's bound is on its speed */
  if (kind != DIST_GUST && !wind) {
    if (read_vector(cJSON_GetObjectItemCaseSensitive(m, "F"), "F", axes, -FL, FL, d->F, e)) return -1;
  }
  if (kind == DIST_SINE) {
    if (read_range(cJSON_GetObjectItemCaseSensitive(m, "freq_hz"), "freq_hz", 0.0, FREQ_MAX_HZ, 1,
                   &d->freq_hz, e))
      return -1;
    it = cJSON_GetObjectItemCaseSensitive(m, "phase_deg");
    if (it && read_range(it, "phase_deg", -1e6, 1e6, 0, &d->phase_deg, e)) return -1;
  }
  if (kind == DIST_GUST || wind) {
    double v;
    d->f_c_hz = 0.1;
    d->f_min_hz = 0.01;
    d->f_max_hz = 2.0;
    d->n = 32;
    d->seed = 1;
    const char *mean = wind ? "velocity" : "mean";
    const cJSON *sg = cJSON_GetObjectItemCaseSensitive(m, "sigma");
    if (read_vector(cJSON_GetObjectItemCaseSensitive(m, mean), mean, axes, -FL, FL, d->mean, e) ||
        ((sg || !wind) && read_vector(sg, "sigma", axes, 0.0, FL, d->sigma, e)))   /* a wind's gust is optional */
      return -1;
    if (wind && (it = cJSON_GetObjectItemCaseSensitive(m, "shear"))) {
      static const char *const shear_keys[] = {"z_ref", "alpha", NULL};
      if (!cJSON_IsObject(it)) return fail(e, CERR_BAD_FIELD, "shear", "expected an object {z_ref, alpha}");
      if (check_keys(it, "shear", shear_keys, "shear", e) ||
          read_range(cJSON_GetObjectItemCaseSensitive(it, "z_ref"), "shear.z_ref", 0.0, 1e5, 1, &d->shear_z_ref, e) ||
          read_range(cJSON_GetObjectItemCaseSensitive(it, "alpha"), "shear.alpha", -10.0, 10.0, 0, &d->shear_alpha, e))
        return -1;
    }
    /* f_c_hz, f_min_hz, f_max_hz, or the scenario files' older f_c, f_min, f_max */
    static const char *const fkeys[3][2] = {{"f_c_hz", "f_c"}, {"f_min_hz", "f_min"}, {"f_max_hz", "f_max"}};
    double *fdst[3] = {&d->f_c_hz, &d->f_min_hz, &d->f_max_hz};
    for (int k = 0; k < 3; k++) {
      const cJSON *a = cJSON_GetObjectItemCaseSensitive(m, fkeys[k][0]);
      const cJSON *b = cJSON_GetObjectItemCaseSensitive(m, fkeys[k][1]);
      if (a && b) return fail(e, CERR_BAD_FIELD, fkeys[k][1], "given twice, as %s and %s (one is enough)",
                              fkeys[k][0], fkeys[k][1]);
      if ((it = a ? a : b) && read_range(it, a ? fkeys[k][0] : fkeys[k][1], 0.0, FREQ_MAX_HZ, 1, fdst[k], e))
        return -1;
    }
    if (!(d->f_min_hz < d->f_max_hz))
      return fail(e, CERR_OUT_OF_RANGE, "f_max_hz", "must be greater than f_min_hz = %g (got %s)",
                  d->f_min_hz, sim_num(d->f_max_hz).s);
    if ((it = cJSON_GetObjectItemCaseSensitive(m, "n"))) {
      if (read_integer(it, "n", 1, GUST_MAX_COMPONENTS, &v, e)) return -1;
      d->n = (int)v;
    }
    if ((it = cJSON_GetObjectItemCaseSensitive(m, "seed"))) {
      if (read_integer(it, "seed", 0, SAFE_INT, &v, e)) return -1;
      d->seed = (uint64_t)v;
    }
    static const char *const sigma_field[6] = {"sigma[0]", "sigma[1]", "sigma[2]", "sigma[3]", "sigma[4]", "sigma[5]"};
    for (int j = 0; j < axes; j++)
      if (fabs(d->mean[j]) + 3.0 * d->sigma[j] > FL)
        return fail(e, CERR_OUT_OF_RANGE, sigma_field[j],
                    wind ? "|velocity| + 3 sigma must be <= %g m/s (got %s)" : "|mean| + 3 sigma must be <= the force limit %g (got %s)", FL,
                    sim_num(fabs(d->mean[j]) + 3.0 * d->sigma[j]).s);
  }
  /* what the simulator would refuse, refused here with the same message */
  Disturbance tmp;
  DistSpec probe = *d;   /* a body by name is the room's to resolve */
  char err[200];
  if (d->body[0]) probe.target = DIST_MACRO;
  if (codec_dist_build(&probe, 0.0, &tmp, err, sizeof err))
    return fail(e, CERR_OUT_OF_RANGE, "", "%s", err);
  return 0;
}

static int parse_step(const cJSON *m, const CommandLimits *lim, Command *out, CommandError *e) {
  static const char *const keys[] = {"type", "id", "n", "dt", NULL};
  if (check_keys(m, "", keys, "step", e)) return -1;
  const cJSON *n = cJSON_GetObjectItemCaseSensitive(m, "n");
  const cJSON *dt = cJSON_GetObjectItemCaseSensitive(m, "dt");
  out->u.step.n = 0;
  out->u.step.dt = 0.0;
  if (n && dt) return fail(e, CERR_BAD_FIELD, "dt", "give either n or dt, not both");
  if (!n && !dt) return fail(e, CERR_BAD_FIELD, "n", "missing (give n steps or dt seconds)");
  if (n) {
    double v;
    if (read_integer(n, "n", 1, (double)lim->step_n_max, &v, e)) return -1;
    out->u.step.n = (long)v;
    return 0;
  }
  return read_range(dt, "dt", 0.0, lim->step_dt_max, 1, &out->u.step.dt, e);
}

static int parse_auth(const cJSON *m, Command *out, CommandError *e) {
  static const char *const keys[] = {"type", "id", "token", NULL};
  if (check_keys(m, "", keys, "auth", e)) return -1;
  const cJSON *t = cJSON_GetObjectItemCaseSensitive(m, "token");
  if (!t) return fail(e, CERR_BAD_FIELD, "token", "missing (expected a string)");
  if (!cJSON_IsString(t)) return fail(e, CERR_BAD_FIELD, "token", "expected a string");
  size_t n = strlen(t->valuestring);
  if (n < 1 || n > CMD_TOKEN_MAX)
    return fail(e, CERR_OUT_OF_RANGE, "token", "must have 1..%d bytes (got %zu)", CMD_TOKEN_MAX, n);
  memcpy(out->u.token, t->valuestring, n + 1);
  return 0;
}

/* ---- entry points -------------------------------------------------------------------------- */

int codec_parse_command(const char *buf, size_t len, const CommandLimits *lim, Command *out,
                        CommandError *e) {
  memset(out, 0, offsetof(Command, u));
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  if (len > CMD_MAX_BYTES)
    return fail(e, CERR_TOO_LARGE, "", "message of %zu bytes is larger than %d bytes", len, CMD_MAX_BYTES);
  if (!codec_utf8_valid((const unsigned char *)buf, len))
    return fail(e, CERR_BAD_JSON, "", "message is not valid UTF-8");
  if (codec_json_check(buf, len, e)) return -1;
  cJSON *root = cJSON_ParseWithLength(buf, len);
  if (!root) return fail(e, CERR_INTERNAL, "", "out of memory reading the message");
  int rc = codec_command_from_json(root, lim, out, e);
  cJSON_Delete(root);
  return rc;
}

int codec_command_from_json(const cJSON *root, const CommandLimits *lim, Command *out,
                            CommandError *e) {
  int rc = -1;
  memset(out, 0, offsetof(Command, u));
  e->code = CERR_NONE;
  e->field[0] = e->message[0] = '\0';
  if (!cJSON_IsObject(root)) {
    fail(e, CERR_BAD_JSON, "", "a message must be a JSON object");
    goto done;
  }
  const cJSON *id = cJSON_GetObjectItemCaseSensitive(root, "id");
  if (id && read_id(id, out, e)) goto done;
  const cJSON *type = cJSON_GetObjectItemCaseSensitive(root, "type");
  if (!type) {
    fail(e, CERR_BAD_TYPE, "type", "missing (every message has a \"type\")");
    goto done;
  }
  if (!cJSON_IsString(type)) {
    fail(e, CERR_BAD_TYPE, "type", "expected a string");
    goto done;
  }
  int t = -1;
  for (int i = 0; i < CMD_COUNT; i++)
    if (strcmp(type->valuestring, command_names[i]) == 0) { t = i; break; }
  if (t < 0) {
    char got[64];
    copy_utf8(got, sizeof got, type->valuestring);
    fail(e, CERR_BAD_TYPE, "type", "unknown message type \"%s\"", got);
    goto done;
  }
  out->type = (CommandType)t;
  static const char *const bare_keys[] = {"type", "id", NULL};
  switch (out->type) {
    case CMD_SUBSCRIBE: rc = parse_subscribe(root, lim, out, e); break;
    case CMD_SET_GAINS: rc = parse_gains(root, lim, out, e); break;
    case CMD_DISTURBANCE: rc = parse_disturbance(root, lim, out, e); break;
    case CMD_STEP: rc = parse_step(root, lim, out, e); break;
    case CMD_SET_TIME_SCALE: {
      static const char *const keys[] = {"type", "id", "time_scale", NULL};
      rc = check_keys(root, "", keys, "set_time_scale", e) ||
           read_range(cJSON_GetObjectItemCaseSensitive(root, "time_scale"), "time_scale", 0.0,
                      lim->time_scale_max, 0, &out->u.time_scale, e) ? -1 : 0;
      break;
    }
    case CMD_SET_TRAJECTORY: rc = codec_parse_trajectory_command(root, out, e); break;
    case CMD_AUTH: rc = parse_auth(root, out, e); break;
    case CMD_CREATE_ROOM:
    case CMD_JOIN_ROOM:
    case CMD_CLOSE_ROOM: rc = codec_parse_room_command(root, lim, out, e); break;
    case CMD_SET_CONTROLLER: rc = codec_parse_controller_command(root, out, e); break;
    case CMD_SET_RESOLVER: {
      static const char *const keys[] = {"type", "id", "resolver", NULL};
      int r;
      rc = check_keys(root, "", keys, "set_resolver", e) ||
           read_enum(cJSON_GetObjectItemCaseSensitive(root, "resolver"), "resolver", resolver_names, &r, e)
           ? -1 : 0;
      if (rc == 0) out->u.resolver = r == 0 ? SIM_RESOLVER_PINV : SIM_RESOLVER_FEASIBLE;
      break;
    }
    default: rc = check_keys(root, "", bare_keys, command_names[out->type], e); break;
  }
done:
  return rc;
}

int codec_command_changes_sim(CommandType t) {
  return t != CMD_SUBSCRIBE && t != CMD_GET_STATE && t != CMD_PING && t != CMD_AUTH &&
         t != CMD_JOIN_ROOM && t != CMD_LEAVE_ROOM && t != CMD_LIST_ROOMS && t != CMD_GET_SCENARIO &&
         t >= 0 && t < CMD_COUNT;
}
