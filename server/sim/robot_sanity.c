/* Absurd robots caught at load, not at t = 0 inside IDA (MoorDyn/OpenFAST-style input sanity
 * checks): physical bounds on every number of a robot file, and one evaluation of the spatial
 * model at the start state (residual, mass matrix, static tensions finite; mass matrix well
 * conditioned), naming the robot field most likely at fault. */
#include "sim/robot_sanity.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

/* one group of numbers of the robot: its path, where, how many, and its bounds (on |x| when
 * lo < 0) */
typedef struct Field {
  char path[64];
  const double *x;
  int n;
  double lo, hi;
  const char *unit;
} Field;

/* every number of r, in file order; returns the count */
static int fields_of(const Robot *r, Field *f) {
  int k = 0, d = r->dim;
#define ADD(fmt, idx, ptr, cnt, l, h, u)                        \
  do {                                                        \
    snprintf(f[k].path, sizeof f[k].path, fmt, idx);          \
    f[k].x = ptr, f[k].n = cnt, f[k].lo = l, f[k].hi = h, f[k].unit = u; \
    k++;                                                      \
  } while (0)
  ADD("gravity%s", "", r->gravity, d, -1, ROBOT_GRAVITY_MAX, "m/s^2");
  for (int j = 0; j < r->n_bodies; j++) {
    ADD("bodies[%d].mass", j, &r->body[j].mass, 1, ROBOT_MASS_MIN, ROBOT_MASS_MAX, "kg");
    ADD("bodies[%d].inertia", j, r->body[j].inertia, 9, -1, ROBOT_INERTIA_MAX, "kg m^2");
    ADD("bodies[%d].position", j, r->body[j].p0, d, -1, ROBOT_LENGTH_MAX, "m");
  }
  for (int i = 0; i < r->n_cables; i++) {
    ADD("cables[%d].anchor_point", i, r->cable[i].A0, d, -1, ROBOT_LENGTH_MAX, "m");
    ADD("cables[%d].point", i, r->cable[i].B0, d, -1, ROBOT_LENGTH_MAX, "m");
    ADD("cables[%d].density", i, &r->cable[i].rho, 1, 0, ROBOT_DENSITY_MAX, "kg/m");
    ADD("cables[%d].tension_limits", i, &r->cable[i].tau_min, 1, -1, ROBOT_FORCE_MAX, "N");
    ADD("cables[%d].tension_limits", i, &r->cable[i].tau_max, 1, -1, ROBOT_FORCE_MAX, "N");
  }
  for (int l = 0; l < r->n_loads; l++) {
    ADD("loads[%d].point", l, r->load[l].point, d, -1, ROBOT_LENGTH_MAX, "m");
    ADD("loads[%d].force", l, r->load[l].force, d, -1, ROBOT_FORCE_MAX, "N");
  }
#undef ADD
  return k;
}

#define MAX_FIELDS (1 + 3 * ROBOT_MAX_BODIES + 5 * ROBOT_MAX_CABLES + 2 * ROBOT_MAX_LOADS)

int ssim_robot_bounds(const Robot *r, char *err, size_t errlen) {
  Field f[MAX_FIELDS];
  int n = fields_of(r, f);
  for (int k = 0; k < n; k++)
    for (int i = 0; i < f[k].n; i++) {
      double x = f[k].x[i];
      int ok = f[k].lo < 0 ? fabs(x) <= f[k].hi : x >= f[k].lo && x <= f[k].hi;
      if (ok) continue;
      if (f[k].lo < 0)
        return snprintf(err, errlen, "%s: %s beyond the physical bound |x| <= %g %s (got %s)", f[k].path,
                        f[k].n > 1 ? "a component is" : "is", f[k].hi, f[k].unit, sim_num(x).s), -1;
      return snprintf(err, errlen, "%s: must be in [%g, %g] %s (got %s)", f[k].path, f[k].lo, f[k].hi, f[k].unit, sim_num(x).s), -1;
    }
  return 0;
}

void ssim_robot_suspect(const Robot *r, char *path, size_t n, double *value) {
  Field f[MAX_FIELDS];
  int nf = fields_of(r, f);
  double best = -1;
  path[0] = '\0';
  *value = NAN;
  for (int k = 0; k < nf; k++)
    for (int i = 0; i < f[k].n; i++) {
      double x = f[k].x[i], share = fabs(x) / f[k].hi;
      if (!(share <= best)) {
        best = share;
        snprintf(path, n, "%s", f[k].path);
        *value = x;
      }
    }
}

static int all_finite(const double *x, int n, int *at) {
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i])) return *at = i, 0;
  return 1;
}

/* "what overflowed; the field" */
static int blame(const Robot *r, char *err, size_t errlen, const char *what) {
  char path[64];
  double v;
  ssim_robot_suspect(r, path, sizeof path, &v);
  return snprintf(err, errlen, "robot.%s: the model at the start state gives %s (the largest input, "
                  "relative to its bound, is %s = %s)", path, what, path, sim_num(v).s), -1;
}

int ssim_check_start(const SpatialDef *def, char *err, size_t errlen) {
  SpatialData d;
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], Mr[ROBOT_MAX_DOF * ROBOT_MAX_DOF], h[ROBOT_MAX_DOF],
      W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], Wr[ROBOT_MAX_DOF * ROBOT_MAX_CABLES], b[ROBOT_MAX_CABLES + ROBOT_MAX_DOF],
      s[ROBOT_MAX_DOF];
  const Robot *r = &def->robot;
  int rows[ROBOT_MAX_DOF], at = 0;
  char what[160];
  spatial_home(r, &d);
  for (int j = 0; j < r->n_bodies; j++) memcpy(d.p[j], def->move.p[0][j], sizeof d.p[j]);
  spatial_kinematics(r, &d);
  spatial_velocity(r, &d);
  int n = spatial_ndof(r), nr = spatial_dof_rows(r, rows), nc = r->n_cables;
  spatial_mass_bias(r, &d, M, h);
  spatial_wrench_matrix(r, &d, W);
  if (!all_finite(M, n * n, &at))
    return snprintf(what, sizeof what, "a mass matrix entry of %.3g (row %d)", M[at], at / n), blame(r, err, errlen, what);
  if (!all_finite(h, n, &at))
    return snprintf(what, sizeof what, "a residual of %.3g (row %d)", h[at], at), blame(r, err, errlen, what);
  if (!all_finite(W, n * nc, &at))
    return snprintf(what, sizeof what, "a cable wrench of %.3g (cable %d)", W[at], at % nc), blame(r, err, errlen, what);
  /* the rows the robot moves in (3 per body in the plane) */
  double anorm = 0;
  for (int a = 0; a < nr; a++) {
    double col = 0;
    for (int c = 0; c < nr; c++) {
      Mr[a * nr + c] = M[rows[a] * n + rows[c]];
      col += fabs(M[rows[c] * n + rows[a]]);
    }
    anorm = fmax(anorm, col);
    for (int i = 0; i < nc; i++) Wr[a * nc + i] = W[rows[a] * nc + i];
    b[a] = -h[rows[a]];
  }
  double rcond = 0;
  if (LAPACKE_dpotrf(LAPACK_ROW_MAJOR, 'L', nr, Mr, nr) != 0)
    return blame(r, err, errlen, "a mass matrix that is not positive definite");
  if (LAPACKE_dpocon(LAPACK_ROW_MAJOR, 'L', nr, Mr, nr, anorm, &rcond) != 0 || !(rcond * SSIM_COND_MAX >= 1.0))
    return snprintf(what, sizeof what, "a mass matrix of condition number %.3g (more than %g)", 1.0 / rcond, SSIM_COND_MAX),
           blame(r, err, errlen, what);
  /* the tensions that hold the start pose, least squares (W tau = -h at rest) */
  lapack_int rank;
  int ldb = nc > nr ? nc : nr;
  for (int a = nr; a < ldb; a++) b[a] = 0;
  if (LAPACKE_dgelsd(LAPACK_ROW_MAJOR, nr, nc, 1, Wr, nc, b, 1, s, -1.0, &rank) != 0 || !all_finite(b, nc, &at))
    return snprintf(what, sizeof what, "a static tension of %.3g N (cable %d)", b[at], at), blame(r, err, errlen, what);
  return 0;
}
