/* Robots described by files (docs/robot.md): validation of the structure (chains of bodies, each
 * stage hanging on the ground or on an earlier body), and the paper's 2x4RPR as a robot and
 * back (the planar model takes exactly that shape). */
#include "model/spatial.h"

#include <math.h>
#include <string.h>

/* "field: message" into err without stdio (the model layer does no I/O); field may have one %d */
static int set_err(char *err, size_t errlen, const char *field, int index, const char *msg) {
  if (!err || errlen == 0) return -1;
  size_t n = 0;
  for (const char *p = field; *p && n + 1 < errlen; p++) {
    if (p[0] == '%' && p[1] == 'd') {
      char num[16];
      int k = 0, v = index;
      do { num[k++] = (char)('0' + v % 10); v /= 10; } while (v && k < 15);
      while (k && n + 1 < errlen) err[n++] = num[--k];
      p++;
      continue;
    }
    err[n++] = *p;
  }
  for (const char *p = ": "; *p && n + 1 < errlen; p++) err[n++] = *p;
  for (const char *p = msg; *p && n + 1 < errlen; p++) err[n++] = *p;
  err[n] = '\0';
  return -1;
}

static int finite_n(const double *x, int n) {
  for (int i = 0; i < n; i++)
    if (!isfinite(x[i])) return 0;
  return 1;
}

/* a dim-2 robot lies in z = 0 (spatial_in_plane relies on it): its points, gravity and loads */
static int check_plane(const Robot *r, char *err, size_t errlen) {
  static const char *const why = "a dim-2 robot lies in z = 0";
  if (r->gravity[2] != 0) return set_err(err, errlen, "gravity", 0, why);
  for (int i = 0; i < r->n_cables; i++) {
    if (r->cable[i].A0[2] != 0) return set_err(err, errlen, "cables[%d].anchor_point", i, why);
    if (r->cable[i].B0[2] != 0) return set_err(err, errlen, "cables[%d].point", i, why);
  }
  for (int l = 0; l < r->n_loads; l++) {
    if (r->load[l].point[2] != 0) return set_err(err, errlen, "loads[%d].point", l, why);
    if (r->load[l].force[2] != 0) return set_err(err, errlen, "loads[%d].force", l, why);
  }
  return 0;
}

int robot_check(const Robot *r, char *err, size_t errlen) {
  int dof = r->dim == 2 ? 3 : 6;
  if (r->dim != 2 && r->dim != 3) return set_err(err, errlen, "dim", 0, "must be 2 or 3");
  if (r->n_bodies < 1 || r->n_bodies > ROBOT_MAX_BODIES) return set_err(err, errlen, "bodies", 0, "need 1 to 8 bodies");
  if (r->n_cables > ROBOT_MAX_CABLES) return set_err(err, errlen, "cables", 0, "at most 64 cables");
  if (r->n_loads < 0 || r->n_loads > ROBOT_MAX_LOADS) return set_err(err, errlen, "loads", 0, "at most 16 loads");
  if (!finite_n(r->gravity, 3)) return set_err(err, errlen, "gravity", 0, "not finite");
  if (!(r->air_density >= 0) || !isfinite(r->air_density))
    return set_err(err, errlen, "air_density", 0, "must be a finite number >= 0");
  for (int j = 0; j < r->n_bodies; j++) {
    const RobotBody *b = &r->body[j];
    if (!(b->mass > 0) || !isfinite(b->mass)) return set_err(err, errlen, "bodies[%d].mass", j, "must be a finite number > 0");
    if (!finite_n(b->inertia, 9)) return set_err(err, errlen, "bodies[%d].inertia", j, "not finite");
    if (!(b->drag_area >= 0) || !isfinite(b->drag_area))
      return set_err(err, errlen, "bodies[%d].drag.area", j, "must be a finite number >= 0");
    if (!(b->drag_cd >= 0) || !isfinite(b->drag_cd))
      return set_err(err, errlen, "bodies[%d].drag.cd", j, "must be a finite number >= 0");
    /* symmetric positive definite (Sylvester's criterion) */
    const double *I = b->inertia;
    double s = fabs(I[0]) + fabs(I[4]) + fabs(I[8]);
    if (fabs(I[1] - I[3]) > 1e-12 * s || fabs(I[2] - I[6]) > 1e-12 * s || fabs(I[5] - I[7]) > 1e-12 * s)
      return set_err(err, errlen, "bodies[%d].inertia", j, "must be symmetric");
    double m2 = I[0] * I[4] - I[1] * I[3];
    double det = I[0] * (I[4] * I[8] - I[5] * I[7]) - I[1] * (I[3] * I[8] - I[5] * I[6]) + I[2] * (I[3] * I[7] - I[4] * I[6]);
    if (!(I[0] > 0 && m2 > 0 && det > 0)) return set_err(err, errlen, "bodies[%d].inertia", j, "must be positive definite");
    if (!finite_n(b->p0, 3)) return set_err(err, errlen, "bodies[%d].position", j, "not finite");
    double qn = sqrt(b->q0[0] * b->q0[0] + b->q0[1] * b->q0[1] + b->q0[2] * b->q0[2] + b->q0[3] * b->q0[3]);
    if (!finite_n(b->q0, 4) || fabs(qn - 1.0) > 1e-9)
      return set_err(err, errlen, "bodies[%d].orientation", j, "must be a unit quaternion [w, x, y, z]");
  }
  int count[ROBOT_MAX_BODIES] = {0};
  int anchor_of[ROBOT_MAX_BODIES];
  for (int i = 0; i < r->n_cables; i++) {
    const RobotCable *c = &r->cable[i];
    if (c->body < 0 || c->body >= r->n_bodies) return set_err(err, errlen, "cables[%d].body", i, "not a body of the robot");
    if (c->anchor != ROBOT_GROUND && (c->anchor < 0 || c->anchor >= r->n_bodies))
      return set_err(err, errlen, "cables[%d].anchor", i, "must be \"ground\" or a body of the robot");
    if (c->anchor != ROBOT_GROUND && c->anchor >= c->body)
      return set_err(err, errlen, "cables[%d].anchor", i, "must be the ground or a body listed before the cable's body (a chain)");
    if (count[c->body] && anchor_of[c->body] != c->anchor)
      return set_err(err, errlen, "cables[%d].anchor", i, "every cable of one body must hang on the same anchor (one stage)");
    anchor_of[c->body] = c->anchor;
    count[c->body]++;
    if (!finite_n(c->A0, 3)) return set_err(err, errlen, "cables[%d].anchor_point", i, "not finite");
    if (!finite_n(c->B0, 3)) return set_err(err, errlen, "cables[%d].point", i, "not finite");
    if (!isfinite(c->rho) || c->rho < 0) return set_err(err, errlen, "cables[%d].density", i, "must be a finite number >= 0");
    if (!isfinite(c->tau_min) || !isfinite(c->tau_max) || !(c->tau_min < c->tau_max))
      return set_err(err, errlen, "cables[%d].tension_limits", i, "must be finite with min < max");
    if (c->model != ROBOT_CABLE_RIGID && c->model != ROBOT_CABLE_CATENARY && c->model != ROBOT_CABLE_LUMPED)
      return set_err(err, errlen, "cables[%d].model", i, "must be \"rigid\", \"catenary\" or \"lumped\"");
    if (c->model != ROBOT_CABLE_RIGID && (!isfinite(c->EA) || !(c->EA > 0)))
      return set_err(err, errlen, "cables[%d].EA", i, "a catenary or lumped cable needs a finite EA > 0 (N)");
    if (c->model == ROBOT_CABLE_LUMPED) {   /* issue 22: MoorDyn's line needs mass, N in range, 3-D */
      if (r->dim != 3) return set_err(err, errlen, "cables[%d].model", i, "a lumped cable needs a robot of dim 3");
      if (c->segments < 2 || c->segments > 200) return set_err(err, errlen, "cables[%d].segments", i, "must be 2..200");
      if (!isfinite(c->damping_ratio) || !(c->damping_ratio >= 0))
        return set_err(err, errlen, "cables[%d].damping_ratio", i, "must be a finite number >= 0");
      if (!(c->rho > 0)) return set_err(err, errlen, "cables[%d].density", i, "a lumped cable needs a density > 0 (its node masses)");
    }
    const RobotWinch *w = &c->winch;
    if (w->bandwidth_hz == 0 && (w->rate_max != 0 || w->power_max != 0))
      return set_err(err, errlen, "cables[%d].winch.bandwidth_hz", i, "a winch needs its bandwidth");
    if (w->bandwidth_hz != 0 && (!(w->bandwidth_hz > 0) || !isfinite(w->bandwidth_hz)))
      return set_err(err, errlen, "cables[%d].winch.bandwidth_hz", i, "must be finite and > 0");
    if (w->bandwidth_hz != 0 && !(w->rate_max > 0)) return set_err(err, errlen, "cables[%d].winch.rate_max_N_per_s", i, "must be > 0");
    if (w->bandwidth_hz != 0 && !(w->power_max > 0)) return set_err(err, errlen, "cables[%d].winch.power_max_W", i, "must be > 0");
  }
  for (int j = 0; j < r->n_bodies; j++)
    if (count[j] < dof + 1)
      return set_err(err, errlen, "bodies[%d]", j, r->dim == 3 ? "needs at least 7 cables attached (DOF + 1)" : "needs at least 4 cables attached (DOF + 1)");
  for (int l = 0; l < r->n_loads; l++) {
    const RobotLoad *ld = &r->load[l];
    if (ld->body < 0 || ld->body >= r->n_bodies) return set_err(err, errlen, "loads[%d].body", l, "not a body of the robot");
    if (!finite_n(ld->point, 3)) return set_err(err, errlen, "loads[%d].point", l, "not finite");
    if (!finite_n(ld->force, 3)) return set_err(err, errlen, "loads[%d].force", l, "not finite");
  }
  return r->dim == 2 ? check_plane(r, err, errlen) : 0;
}

static void identity_body(RobotBody *b, const char *name, double mass, double Izz) {
  memset(b, 0, sizeof *b);
  strncpy(b->name, name, sizeof b->name - 1);
  b->mass = mass;
  /* the planar model has no inertia about x, y; any positive value leaves the plane unchanged */
  b->inertia[0] = b->inertia[4] = b->inertia[8] = Izz;
  b->q0[0] = 1.0;
}

void robot_from_params(const ModelParams *p, Robot *r) {
  Model m;
  model_init(&m, p);
  memset(r, 0, sizeof *r);
  strncpy(r->name, "paper-2x4rpr", sizeof r->name - 1);
  r->dim = 2;
  r->workspace = 1;
  r->air_density = ROBOT_AIR_DENSITY;   /* as a robot file's default: the paper's robot has no drag */
  r->n_bodies = 2;
  r->n_cables = 2 * MODEL_NC;
  identity_body(&r->body[0], "macro", p->M, p->I_M);
  identity_body(&r->body[1], "micro", p->m, p->I_m);
  for (int i = 0; i < MODEL_NC; i++) {
    RobotCable *M = &r->cable[i], *c = &r->cable[MODEL_NC + i];
    *M = (RobotCable){.name = {'A', (char)('1' + i)}, .anchor = ROBOT_GROUND, .body = 0, .rho = p->rho_M,
                      .tau_min = -p->tau_A_max, .tau_max = p->tau_A_max};   /* the paper's A_i, a_i */
    *c = (RobotCable){.name = {'a', (char)('1' + i)}, .anchor = 0, .body = 1, .rho = p->rho_m,
                      .tau_min = -p->tau_a_max, .tau_max = p->tau_a_max};
    for (int k = 0; k < 2; k++) {
      M->A0[k] = m.A[i][k];
      M->B0[k] = m.E0[i][k];
      c->A0[k] = m.D0[i][k];
      c->B0[k] = m.e0[i][k];
    }
  }
}

/* the common radius of the points of cables [i0, i0 + 4), and their angles; -1 if not common */
static int polar4(const Robot *r, int i0, int which, double *R, double th[MODEL_NC]) {
  for (int i = 0; i < MODEL_NC; i++) {
    const double *x = which ? r->cable[i0 + i].B0 : r->cable[i0 + i].A0;
    double Ri = hypot(x[0], x[1]);
    if (i == 0) *R = Ri;
    else if (fabs(Ri - *R) > 1e-9 * *R) return -1;
    th[i] = atan2(x[1], x[0]);
  }
  return 0;
}

int robot_to_params(const Robot *r, ModelParams *p, char *err, size_t errlen) {
  static const char shape[] =
      "a dim-2 robot must have the paper's 2x4RPR shape: 2 bodies, cables 0-3 from the ground to "
      "bodies[0], cables 4-7 from bodies[0] to bodies[1], each group's points on one circle, one "
      "density and symmetric limits +-max per group, no gravity or loads; use dim 3 for other robots";
  if (r->dim != 2) return set_err(err, errlen, "dim", 0, "the planar model needs dim 2");
  if (r->n_bodies != 2) return set_err(err, errlen, "bodies", 0, shape);
  if (r->n_cables != 2 * MODEL_NC) return set_err(err, errlen, "cables", 0, shape);
  if (r->n_loads) return set_err(err, errlen, "loads", 0, shape);
  if (r->gravity[0] != 0 || r->gravity[1] != 0 || r->gravity[2] != 0) return set_err(err, errlen, "gravity", 0, shape);
  for (int j = 0; j < 2; j++) {
    const RobotBody *b = &r->body[j];
    if (b->p0[0] != 0 || b->p0[1] != 0 || b->q0[0] != 1.0) return set_err(err, errlen, "bodies[%d].position", j, "the planar model starts from the origin, unrotated");
  }
  for (int i = 0; i < 2 * MODEL_NC; i++) {
    const RobotCable *c = &r->cable[i], *c0 = &r->cable[i < MODEL_NC ? 0 : MODEL_NC];
    int macro = i < MODEL_NC;
    if (c->anchor != (macro ? ROBOT_GROUND : 0) || c->body != (macro ? 0 : 1)) return set_err(err, errlen, "cables[%d]", i, shape);
    if (c->rho != c0->rho) return set_err(err, errlen, "cables[%d].density", i, shape);
    if (c->model != ROBOT_CABLE_RIGID) return set_err(err, errlen, "cables[%d].model", i, "the planar model has rigid cables only");
    if (c->tau_min != -c->tau_max || c->tau_max != c0->tau_max) return set_err(err, errlen, "cables[%d].tension_limits", i, shape);
    if (c->winch.bandwidth_hz != 0) return set_err(err, errlen, "cables[%d].winch", i, "the planar model has no winches");
  }
  ModelParams q = model_default_params();
  if (polar4(r, 0, 0, &q.R_A, q.theta_A) || polar4(r, 0, 1, &q.R_B, q.theta_B) ||
      polar4(r, MODEL_NC, 0, &q.R_a, q.theta_a) || polar4(r, MODEL_NC, 1, &q.R_b, q.theta_b))
    return set_err(err, errlen, "cables", 0, shape);
  q.M = r->body[0].mass;
  q.I_M = r->body[0].inertia[8];
  q.m = r->body[1].mass;
  q.I_m = r->body[1].inertia[8];
  q.rho_M = r->cable[0].rho;
  q.rho_m = r->cable[MODEL_NC].rho;
  q.tau_A_max = r->cable[0].tau_max;
  q.tau_a_max = r->cable[MODEL_NC].tau_max;
  if (model_check_params(&q, err, errlen)) return -1;
  *p = q;
  return 0;
}
