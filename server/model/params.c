/* Table 1 of the paper: default parameters, their validation, and the constant geometry
 * derived from them (eqs 2, 10, 11, 18, 30 at zero rotation). */
#include "model/model.h"

#include <math.h>
#include <string.h>

#define DEG (M_PI / 180.0)

/* write "field: message" into err without stdio (the model layer does no I/O) */
static void set_err(char *err, size_t errlen, const char *field, const char *msg) {
  if (!err || errlen == 0) return;
  size_t n = 0;
  for (const char *p = field; *p && n + 1 < errlen; p++) err[n++] = *p;
  for (const char *p = ": "; *p && n + 1 < errlen; p++) err[n++] = *p;
  for (const char *p = msg; *p && n + 1 < errlen; p++) err[n++] = *p;
  err[n] = '\0';
}

ModelParams model_default_params(void) {
  ModelParams p = {
    .R_A = 900.0, .R_B = 10.0, .R_a = 10.0, .R_b = 2.0,
    .theta_A = {-135 * DEG, -45 * DEG, 45 * DEG, 135 * DEG},
    .theta_B = {-45 * DEG, -135 * DEG, 135 * DEG, 45 * DEG},
    .theta_a = {-45 * DEG, 45 * DEG, 135 * DEG, -135 * DEG},
    .theta_b = {45 * DEG, -45 * DEG, -135 * DEG, 135 * DEG},
    .M = 2500.0, .I_M = 3.5e5, .rho_M = 0.215,
    .m = 500.0, .I_m = 2e3, .rho_m = 0.1,
    .tau_A_max = 5000.0, .tau_a_max = 50.0,
  };
  return p;
}

static int check_positive(double v, const char *field, char *err, size_t errlen) {
  if (!isfinite(v)) { set_err(err, errlen, field, "not a finite number"); return -1; }
  if (v <= 0) { set_err(err, errlen, field, "must be > 0"); return -1; }
  return 0;
}

static int check_angles(const double th[MODEL_NC], const char *field, char *err, size_t errlen) {
  for (int i = 0; i < MODEL_NC; i++)
    if (!isfinite(th[i])) { set_err(err, errlen, field, "not a finite number"); return -1; }
  return 0;
}

int model_check_params(const ModelParams *p, char *err, size_t errlen) {
  if (check_positive(p->R_A, "R_A", err, errlen) || check_positive(p->R_B, "R_B", err, errlen) ||
      check_positive(p->R_a, "R_a", err, errlen) || check_positive(p->R_b, "R_b", err, errlen) ||
      check_positive(p->M, "M", err, errlen) || check_positive(p->I_M, "I_M", err, errlen) ||
      check_positive(p->m, "m", err, errlen) || check_positive(p->I_m, "I_m", err, errlen) ||
      check_positive(p->tau_A_max, "tau_A_max", err, errlen) ||
      check_positive(p->tau_a_max, "tau_a_max", err, errlen))
    return -1;
  /* physical bounds, as for robot files (docs/robot.schema.json) */
  static const char *const len_msg = "beyond the physical bound of 1e5 m", *const mass_msg = "must be in [1e-6, 1e9] kg",
                           *const inertia_msg = "beyond the physical bound of 1e15 kg m^2",
                           *const force_msg = "beyond the physical bound of 1e12 N",
                           *const rho_msg = "beyond the physical bound of 1e5 kg/m";
  const struct { double v, lo, hi; const char *field, *msg; } bound[] = {
    {p->R_A, 0, 1e5, "R_A", len_msg},         {p->R_B, 0, 1e5, "R_B", len_msg},
    {p->R_a, 0, 1e5, "R_a", len_msg},         {p->R_b, 0, 1e5, "R_b", len_msg},
    {p->M, 1e-6, 1e9, "M", mass_msg},         {p->m, 1e-6, 1e9, "m", mass_msg},
    {p->I_M, 0, 1e15, "I_M", inertia_msg},    {p->I_m, 0, 1e15, "I_m", inertia_msg},
    {p->tau_A_max, 0, 1e12, "tau_A_max", force_msg}, {p->tau_a_max, 0, 1e12, "tau_a_max", force_msg},
    {p->rho_M, 0, 1e5, "rho_M", rho_msg},     {p->rho_m, 0, 1e5, "rho_m", rho_msg},
  };
  for (size_t k = 0; k < sizeof bound / sizeof bound[0]; k++)
    if (bound[k].v < bound[k].lo || bound[k].v > bound[k].hi) { set_err(err, errlen, bound[k].field, bound[k].msg); return -1; }
  if (check_angles(p->theta_A, "theta_A", err, errlen) || check_angles(p->theta_B, "theta_B", err, errlen) ||
      check_angles(p->theta_a, "theta_a", err, errlen) || check_angles(p->theta_b, "theta_b", err, errlen))
    return -1;
  if (!isfinite(p->rho_M)) { set_err(err, errlen, "rho_M", "not a finite number"); return -1; }
  if (p->rho_M < 0) { set_err(err, errlen, "rho_M", "must be >= 0"); return -1; }
  if (!isfinite(p->rho_m)) { set_err(err, errlen, "rho_m", "not a finite number"); return -1; }
  if (p->rho_m < 0) { set_err(err, errlen, "rho_m", "must be >= 0"); return -1; }
  if (p->R_B >= p->R_A) { set_err(err, errlen, "R_B", "must be smaller than R_A (platform inside the base circle)"); return -1; }
  return 0;
}

/* eqs (2), (18), (11), (30): attachment vectors at zero rotation */
void model_init(Model *m, const ModelParams *p) {
  memset(m, 0, sizeof *m);
  m->p = *p;
  for (int i = 0; i < MODEL_NC; i++) {
    m->A[i][0] = p->R_A * cos(p->theta_A[i]);
    m->A[i][1] = p->R_A * sin(p->theta_A[i]);
    m->E0[i][0] = p->R_B * cos(p->theta_B[i]);
    m->E0[i][1] = p->R_B * sin(p->theta_B[i]);
    m->D0[i][0] = p->R_a * cos(p->theta_a[i]);
    m->D0[i][1] = p->R_a * sin(p->theta_a[i]);
    m->e0[i][0] = p->R_b * cos(p->theta_b[i]);
    m->e0[i][1] = p->R_b * sin(p->theta_b[i]);
  }
}
