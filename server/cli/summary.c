/* summary.json of `mmsim run`: the fixed list of keys, nested JSON output, --assert parsing. */
#include "cli/summary.h"

#include <assert.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const struct Key {
  const char *name, *doc;
} keys[] = {
  {"duration_s", "simulated time reached (s)"},
  {"samples", "output samples written to run.csv"},
  {"macro.pos_err_max_mm", "max over samples of |(X_d - X, Y_d - Y)| (mm)"},
  {"macro.rot_err_max_deg", "max over samples of |phi_d - phi| (deg)"},
  {"macro.pos_err_final_mm", "macro position error at the last sample (mm)"},
  {"macro.rot_err_final_deg", "macro orientation error at the last sample (deg)"},
  {"macro.pos_err_rms_mm", "rms over samples of the macro position error (mm)"},
  {"macro.tau_peak_N", "max |tau_A| applied, after saturation (N)"},
  {"macro.tau_cmd_peak_N", "max |tau_A| asked by the resolver, before saturation (N)"},
  {"macro.tau_min_N", "min tau_A applied; negative = a cable pushes (N)"},
  {"macro.F_D_peak_N", "max |(F_Dx, F_Dy)| of the disturbance on the macro platform (N)"},
  {"micro.pos_err_max_mm", "max over samples of |(x_d - x, y_d - y)| (mm)"},
  {"micro.rot_err_max_deg", "max over samples of |psi_d - psi| (deg)"},
  {"micro.pos_err_final_mm", "micro position error at the last sample (mm)"},
  {"micro.rot_err_final_deg", "micro orientation error at the last sample (deg)"},
  {"micro.pos_err_rms_mm", "rms over samples of the micro position error (mm)"},
  {"micro.tau_peak_N", "max |tau_a| applied, after saturation (N)"},
  {"micro.tau_cmd_peak_N", "max |tau_a| asked by the resolver, before saturation (N)"},
  {"micro.tau_min_N", "min tau_a applied; negative = a cable pushes (N)"},
  {"micro.F_d_peak_N", "max |(F_dx, F_dy)| of the disturbance on the micro platform (N)"},
  {"improvement_ratio", "macro.pos_err_max_mm / micro.pos_err_max_mm"},
  {"rot_improvement_ratio", "macro.rot_err_max_deg / micro.rot_err_max_deg"},
  {"saturated_fraction", "fraction of samples at which some cable is saturated"},
  {"push_fraction", "fraction of samples at which the resolver asks some cable to push"},
  {"infeasible_fraction", "fraction of samples with no tension in bounds (feasible resolver)"},
  {"solver.steps", "IDA steps (rk2, rk4: the fixed steps)"},
  {"solver.residual_evals", "IDA residual evaluations (rk2, rk4: rate evaluations)"},
  {"solver.jacobian_evals", "Jacobian evaluations"},
  {"solver.error_test_fails", "IDA local error test failures"},
  {"solver.nonlin_conv_fails", "IDA nonlinear convergence failures"},
  {"solver.reinits", "IDA restarts at discontinuities (rk2, rk4: the grid's)"},
  {"solver.rtol", "relative tolerance"},
  {"solver.wall_s", "wall time inside the integrator (s)"},
  {"solver.realtime_factor", "duration_s / solver.wall_s"},
  {"solver.failed", "1 if the solver could not finish the run"},
  {"solver.quat_norm_drift_max", "spatial runs: max over samples and bodies of | |q| - 1 | (null for planar runs)"},
  {"winch.power_peak_W", "max over samples and winches of |tau L'| (null without winches, docs/robot.md)"},
  {"winch.limited_fraction", "fraction of samples at which a winch's rate or power limit acts (null without winches)"},
};
#define N_KEYS ((int)(sizeof keys / sizeof keys[0]))

_Static_assert(sizeof keys / sizeof keys[0] <= SUMMARY_N_KEYS, "SUMMARY_N_KEYS too small");

/* the keys only some runs have (summary.h); list: one value per body or cable */
static const struct RunKey {
  const char *name, *doc;
  int list;
} run_keys[] = {
  {"cables.sag_max_m", "catenary cables: max over samples and cables of the curve's distance from its chord (m)", 0},
  {"cables.T_B_max_N", "catenary cables: max over samples and cables of the tension at the body's end B (N)", 0},
  {"cables.slack_fraction", "catenary cables: fraction of samples at which some catenary cable is slack", 0},
  {"cables.newton_iterations_max", "catenary cables: the largest Newton count of a catenary solve", 0},
  {"start.offset_mm", "catenary cables: per body, the equilibrium start's distance from the desired pose (mm; [i])", 1},
  {"start.tau_N", "catenary cables: per cable, the tensions of the equilibrium start (N; [i])", 1},
  {"bodies.pos_err_max_mm", "body-named runs: per body, the largest position error |p_des - p| (mm; [j], body_names)", 1},
  {"bodies.rot_err_max_deg", "body-named runs: per body, the largest rotation error (deg; [j])", 1},
  {"bodies.pos_err_final_mm", "body-named runs: per body, the position error at the end (mm; [j])", 1},
  {"bodies.rot_err_final_deg", "body-named runs: per body, the rotation error at the end (deg; [j])", 1},
  {"bodies.pos_err_rms_mm", "body-named runs: per body, the RMS position error over the samples (mm; [j])", 1},
  {"bodies.tau_peak_N", "body-named runs: per body, the peak |tension| of the cables attached to it (N; [j])", 1},
  {"bodies.tau_min_N", "body-named runs: per body, the lowest tension of the cables attached to it (N; [j])", 1},
};
#define N_RUN_KEYS ((int)(sizeof run_keys / sizeof run_keys[0]))

_Static_assert(sizeof run_keys / sizeof run_keys[0] == SUMMARY_N_RUN_KEYS, "SUMMARY_N_RUN_KEYS");

/* the 3-D definitions of the per-body keys of a spatial run (spatial_runner.c); %s = the body */
static const struct Key spatial_keys[] = {
  {"pos_err_max_mm", "max over samples of the 3-D distance |p_d - p| of %s (mm)"},
  {"rot_err_max_deg", "max over samples of the rotation angle from q to q_d of %s (deg)"},
  {"pos_err_final_mm", "3-D distance |p_d - p| of %s at the last sample (mm)"},
  {"rot_err_final_deg", "rotation angle from q to q_d of %s at the last sample (deg)"},
  {"pos_err_rms_mm", "rms over samples of the 3-D distance |p_d - p| of %s (mm)"},
  {"tau_peak_N", "max |tension| applied to the cables of %s (N)"},
  {"tau_cmd_peak_N", "max |tension| asked of the cables of %s, before the limits (N)"},
  {"tau_min_N", "min tension applied to the cables of %s; negative = a cable pushes (N)"},
  {"F_D_peak_N", "max |(F_x, F_y)| of the disturbance on %s (N)"},
  {"F_d_peak_N", "max |(F_x, F_y)| of the disturbance on %s (N)"},
};

void summary_key_title(int i, const char *const body[2], char *buf, size_t n) {
  const char *name = summary_key(i), *doc = summary_key_doc(i);
  if (!name) {
    snprintf(buf, n, "?");
    return;
  }
  int st = strncmp(name, "macro.", 6) == 0 ? 0 : strncmp(name, "micro.", 6) == 0 ? 1 : -1;
  if (body && st >= 0)
    for (size_t k = 0; k < sizeof spatial_keys / sizeof spatial_keys[0]; k++)
      if (strcmp(name + 6, spatial_keys[k].name) == 0) {
        char who[80];
        snprintf(who, sizeof who, "body %d (%s)", st, body[st]);
        snprintf(buf, n, spatial_keys[k].doc, who);
        return;
      }
  if (body && strcmp(name, "improvement_ratio") == 0)
    snprintf(buf, n, "3-D position error of %s / that of %s (max over samples)", body[0], body[1]);
  else if (body && strcmp(name, "rot_improvement_ratio") == 0)
    snprintf(buf, n, "rotation error of %s / that of %s (max over samples)", body[0], body[1]);
  else
    snprintf(buf, n, "%s", doc);
}

const char *summary_key(int i) { return i >= 0 && i < N_KEYS ? keys[i].name : NULL; }
const char *summary_key_doc(int i) { return i >= 0 && i < N_KEYS ? keys[i].doc : NULL; }

int summary_find(const char *key) {
  for (int i = 0; i < N_KEYS; i++)
    if (strcmp(keys[i].name, key) == 0) return i;
  return -1;
}

const char *summary_run_key(int i) { return i >= 0 && i < N_RUN_KEYS ? run_keys[i].name : NULL; }
const char *summary_run_key_doc(int i) { return i >= 0 && i < N_RUN_KEYS ? run_keys[i].doc : NULL; }
int summary_run_key_is_list(int i) { return i >= 0 && i < N_RUN_KEYS ? run_keys[i].list : 0; }

int summary_run_find(const char *key) {
  for (int i = 0; i < N_RUN_KEYS; i++)
    if (strcmp(run_keys[i].name, key) == 0) return i;
  return -1;
}

void summary_set_run(Summary *s, const char *key, const double *v, int n) {
  int i = summary_run_find(key);
  assert(i >= 0 && n >= 0 && n <= SUMMARY_LIST_MAX && (run_keys[i].list || n == 1));
  if (i < 0 || n < 0 || n > SUMMARY_LIST_MAX) return;
  memcpy(s->run_value[i], v, sizeof(double) * (size_t)n);
  s->run_n[i] = n;
}

double summary_run_get(const Summary *s, const char *key, int k) {
  int i = summary_run_find(key);
  assert(i >= 0);
  return k >= 0 && k < s->run_n[i] ? s->run_value[i][k] : NAN;
}

void summary_init(Summary *s, const char *scenario) {
  memset(s, 0, sizeof *s);
  snprintf(s->scenario, sizeof s->scenario, "%s", scenario);
  snprintf(s->status, sizeof s->status, "ok");
  for (int i = 0; i < SUMMARY_N_KEYS; i++) s->value[i] = NAN;
}

void summary_set(Summary *s, const char *key, double v) {
  int i = summary_find(key);
  assert(i >= 0);
  if (i >= 0) s->value[i] = v;
}

double summary_get(const Summary *s, const char *key) {
  int i = summary_find(key);
  assert(i >= 0);
  return i >= 0 ? s->value[i] : NAN;
}

void summary_put_string(FILE *f, const char *text) {
  fputc('"', f);
  for (const unsigned char *c = (const unsigned char *)text; *c; c++) {
    if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
    else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
    else fputc(*c, f);
  }
  fputc('"', f);
}

void summary_put_number(FILE *f, double v) {
  if (isfinite(v)) fprintf(f, "%.9g", v);
  else fputs("null", f);
}

#define N_WARNINGS 4

int summary_warning(const Summary *s, int k, char *buf, size_t cap) {
  static const char *const stage[2] = {"macro", "micro"};
  double tmin[2] = {summary_get(s, "macro.tau_min_N"), summary_get(s, "micro.tau_min_N")};
  double push = summary_get(s, "push_fraction"), inf = summary_get(s, "infeasible_fraction");
  if (k < 0 || k >= N_WARNINGS) return -1;
  buf[0] = '\0';
  if (k < 2) {
    if (!(tmin[k] < 0.0)) return 0;
    snprintf(buf, cap, "%s cables pushed: the lowest tension applied is %.5g N, but a cable cannot push "
             "(tension limits [0, max] or the feasible resolver keep it taut or slack)", stage[k], tmin[k]);
    return 1;
  }
  if (k == 2) {
    if (!(push > 0.0) || tmin[0] < 0.0 || tmin[1] < 0.0) return 0;
    snprintf(buf, cap, "the resolver asked cables to push at %.3g of the samples; their lower tension limits "
             "held them there (slack cables, the wrench not fully applied)", push);
    return 1;
  }
  if (!(inf > 0.0)) return 0;
  snprintf(buf, cap, "no tensions within the cables' limits balance the wrench at %.3g of the samples", inf);
  return 1;
}

void summary_print_warnings(const Summary *s, FILE *f) {
  char one[256];
  for (int k = 0; summary_warning(s, k, one, sizeof one) >= 0; k++)
    if (one[0]) fprintf(f, "  warning: %s\n", one);
}

void summary_warnings_text(const Summary *s, char *buf, size_t cap) {
  char one[256];
  size_t len = 0;
  buf[0] = '\0';
  for (int k = 0; summary_warning(s, k, one, sizeof one) >= 0; k++)
    if (one[0] && len < cap) {
      int n = snprintf(buf + len, cap - len, "%s%s", len ? "; " : "", one);
      if (n > 0) len += (size_t)n;
    }
}

static void put_key(FILE *f, const char *key) { fprintf(f, ",\n    \"%s\": ", key); }

/* the explicit integrator's keys at the end of the group "solver" */
static void put_method(const Summary *s, FILE *f) {
  if (!s->method[0]) return;
  put_key(f, "method"), summary_put_string(f, s->method);
  put_key(f, "dt"), summary_put_number(f, s->dt);
  put_key(f, "dt_bound"), summary_put_number(f, s->dt_bound);
  put_key(f, "dt_bound_by"), summary_put_string(f, s->dt_bound_by);
}

int summary_write_json(const Summary *s, FILE *f) {
  char group[32] = "", w[256];
  int nw = 0;
  fputs("{\n  \"scenario\": ", f);
  summary_put_string(f, s->scenario);
  fputs(",\n  \"status\": ", f);
  summary_put_string(f, s->status);
  fputs(",\n  \"message\": ", f);
  summary_put_string(f, s->message);
  fputs(",\n  \"warnings\": [", f);
  for (int k = 0; summary_warning(s, k, w, sizeof w) >= 0; k++)
    if (w[0]) {
      fputs(nw++ ? ",\n    " : "\n    ", f);
      summary_put_string(f, w);
    }
  fputs(nw ? "\n  ]" : "]", f);
  for (int i = 0; i < N_KEYS; i++) {
    const char *dot = strchr(keys[i].name, '.');
    size_t glen = dot ? (size_t)(dot - keys[i].name) : 0;
    /* keys of a group are contiguous in the table: open or close the group on a change */
    if (strlen(group) != glen || strncmp(group, keys[i].name, glen) != 0) {
      if (strcmp(group, "solver") == 0) put_method(s, f);
      if (group[0]) fputs("\n  }", f);
      snprintf(group, sizeof group, "%.*s", (int)glen, keys[i].name);
      if (glen) fprintf(f, ",\n  \"%s\": {\n    ", group);
      else fputs(",\n  ", f);
    } else {
      fputs(glen ? ",\n    " : ",\n  ", f);
    }
    fprintf(f, "\"%s\": ", dot ? dot + 1 : keys[i].name);
    summary_put_number(f, s->value[i]);
  }
  if (strcmp(group, "solver") == 0) put_method(s, f);
  if (group[0]) fputs("\n  }", f);
  group[0] = '\0';
  for (int i = 0; i < N_RUN_KEYS; i++) {   /* the run keys that are set, in their groups */
    if (!s->run_n[i]) continue;
    const char *dot = strchr(run_keys[i].name, '.');
    size_t glen = (size_t)(dot - run_keys[i].name);
    if (strlen(group) != glen || strncmp(group, run_keys[i].name, glen) != 0) {
      if (group[0]) fputs("\n  }", f);
      snprintf(group, sizeof group, "%.*s", (int)glen, run_keys[i].name);
      fprintf(f, ",\n  \"%s\": {\n    ", group);
    } else {
      fputs(",\n    ", f);
    }
    fprintf(f, "\"%s\": ", dot + 1);
    if (run_keys[i].list) fputc('[', f);
    for (int k = 0; k < s->run_n[i]; k++) {
      if (k) fputs(", ", f);
      summary_put_number(f, s->run_value[i][k]);
    }
    if (run_keys[i].list) fputc(']', f);
  }
  if (group[0]) fputs("\n  }", f);
  fputs("\n}\n", f);
  return ferror(f) ? -1 : 0;
}

static const char *skip_blanks(const char *p) {
  while (*p && isspace((unsigned char)*p)) p++;
  return p;
}

int assertion_parse(const char *expr, Assertion *a, char *err, size_t errlen) {
  char key[64];
  size_t n = 0;
  const char *p = skip_blanks(expr);
  memset(a, 0, sizeof *a);
  snprintf(a->text, sizeof a->text, "%s", expr);
  while (isalnum((unsigned char)p[n]) || p[n] == '_' || p[n] == '.') n++;
  if (n == 0 || n >= sizeof key) {
    snprintf(err, errlen, "--assert '%s': expected KEY OP NUMBER, OP one of < <= > >= ==, or status == ok", expr);
    return -1;
  }
  memcpy(key, p, n);
  key[n] = '\0';
  p = skip_blanks(p + n);
  long item = -1;
  if (*p == '[') {   /* an entry of a list: KEY[I] */
    char *end;
    errno = 0;
    item = strtol(p + 1, &end, 10);
    if (end == p + 1 || !isdigit((unsigned char)p[1]) || *end != ']' || errno == ERANGE || item >= SUMMARY_LIST_MAX) {
      snprintf(err, errlen, "--assert '%s': expected an index 0..%d in '%s[I]'", expr, SUMMARY_LIST_MAX - 1, key);
      return -1;
    }
    p = skip_blanks(end + 1);
  }
  if (item >= 0) snprintf(a->name, sizeof a->name, "%s[%ld]", key, item);
  else snprintf(a->name, sizeof a->name, "%s", key);
  if (p[0] == '<' && p[1] == '=') a->op = ASSERT_LE, p += 2;
  else if (p[0] == '>' && p[1] == '=') a->op = ASSERT_GE, p += 2;
  else if (p[0] == '=' && p[1] == '=') a->op = ASSERT_EQ, p += 2;
  else if (p[0] == '<') a->op = ASSERT_LT, p += 1;
  else if (p[0] == '>') a->op = ASSERT_GT, p += 1;
  else {
    snprintf(err, errlen, "--assert '%s': expected an operator < <= > >= == after '%s'", expr, a->name);
    return -1;
  }
  p = skip_blanks(p);
  if (strcmp(key, "status") == 0 && item < 0) {
    if (a->op != ASSERT_EQ || strncmp(p, "ok", 2) != 0 || *skip_blanks(p + 2) != '\0') {
      snprintf(err, errlen, "--assert '%s': the status takes only 'status == ok'", expr);
      return -1;
    }
    a->key = ASSERT_STATUS;
    return 0;
  }
  char *end;
  errno = 0;
  a->bound = strtod(p, &end);
  if (end == p || errno == ERANGE || !isfinite(a->bound) || *skip_blanks(end) != '\0') {
    snprintf(err, errlen, "--assert '%s': expected a finite number after the operator", expr);
    return -1;
  }
  int rk = summary_run_find(key);
  if ((a->key = summary_find(key)) < 0 && rk < 0) {
    snprintf(err, errlen, "--assert '%s': unknown key '%s' (see mmsim run --help)", expr, key);
    return -1;
  }
  int list = rk >= 0 && run_keys[rk].list;
  if (list != (item >= 0)) {
    snprintf(err, errlen, list ? "--assert '%s': '%s' is a list: give an entry, '%s[0]'"
                               : "--assert '%s': '%s' is a number, not a list: no index",
             expr, key, key);
    return -1;
  }
  if (rk >= 0) {
    a->key = ASSERT_RUN_KEY;
    a->run_key = rk;
    a->item = item < 0 ? 0 : (int)item;
  }
  return 0;
}

double assertion_value(const Assertion *a, const Summary *s) {
  if (a->key == ASSERT_STATUS) return NAN;
  if (a->key != ASSERT_RUN_KEY) return s->value[a->key];
  return a->item < s->run_n[a->run_key] ? s->run_value[a->run_key][a->item] : NAN;
}

int assertion_holds(const Assertion *a, const Summary *s) {
  if (a->key == ASSERT_STATUS) return strcmp(s->status, "ok") == 0;
  double v = assertion_value(a, s);
  if (isnan(v)) return 0;
  switch (a->op) {
  case ASSERT_LT: return v < a->bound;
  case ASSERT_LE: return v <= a->bound;
  case ASSERT_GT: return v > a->bound;
  case ASSERT_GE: return v >= a->bound;
  case ASSERT_EQ: return v == a->bound;       /* exact: counts, flags, bit-for-bit values */
  }
  return 0;
}

void assertion_describe(const Assertion *a, const Summary *s, char *buf, size_t n) {
  if (a->key == ASSERT_STATUS) snprintf(buf, n, "status %s", s->status);
  else if (a->key == ASSERT_RUN_KEY && s->run_n[a->run_key] == 0)
    snprintf(buf, n, "%s: not in this run's summary", a->name);
  else if (a->key == ASSERT_RUN_KEY && a->item >= s->run_n[a->run_key])
    snprintf(buf, n, "%s: the list has %d values", a->name, s->run_n[a->run_key]);
  else snprintf(buf, n, "%s = %.9g", a->name, assertion_value(a, s));
}
