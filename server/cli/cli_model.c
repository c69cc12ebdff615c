/* `mmsim model`: every stage of the model at one state given as JSON, printed as one JSON
 * object (a probe for tests, scripts and comparisons with other implementations). One model for
 * every robot (model/spatial.h); the short form (params, the paper's planar state) is its view
 * under the paper's names (sim/short_eval.h). */
#include "cli/args.h"
#include "cli/cli.h"
#include "codec/codec.h"
#include "model/model.h"
#include "model/spatial.h"
#include "model/spatial_cat.h"
#include "sim/spatial_lumped.h"
#include "sim/short_eval.h"
#include "sim/spatial_plant.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
  "usage: mmsim model [--params FILE | --robot FILE] [--state FILE]\n"
  "Evaluate the model at one state and print every stage result as one JSON object.\n\n"
  "  --params FILE  model parameters (JSON, docs/scenario.md \"params\"); default Table 1\n"
  "  --robot FILE   a robot file (docs/robot.md): every robot takes the generic state below\n"
  "                 (a key tau, F_ext or bodies); the paper's planar state is for a robot the\n"
  "                 params describe, and prints the paper's keys\n"
  "  --state FILE   the state (JSON); default: read it from standard input\n\n"
  "state: {\"q\":[6], \"qd\":[6], \"qdd\":[6], \"tau_A\":[4], \"tau_a\":[4], \"F_D\":[3], \"F_d\":[3]}\n"
  "  SI units and radians; q = [x_G, y_G, phi, x_g, y_g, psi] is required, the rest default to 0.\n"
  "output keys: L alpha l beta Ld alphad ld betad Ldd alphadd ldd betadd (4 each), J_M J_m J_Mm\n"
  "  (4x3 rows), J_t (8x6), residual (6, eq 89), mass_matrix (6x6), bias (6).\n"
  "dim-3 state: {\"bodies\": [{\"p\", \"q\" (w,x,y,z), \"v\", \"w\", \"a\", \"alpha\"}...], \"tau\": [n],\n"
  "  \"F_ext\": [[fx, fy, fz, mx, my, mz] per body]} (world frame, moments about the CoM);\n"
  "  output keys: cables (A, B, L, Ld, Ldd, model each; a catenary cable also L0, H, V_A, V_B,\n"
  "  T_A, T_B, F_A, F_B, T_min, slack, sag, K_B, shape; a lumped cable, relaxed at rest, segments,\n"
  "  L0, T_A, T_B, F_A, F_B, sag, shape (its N + 1 nodes)), residual (6 per body), W, mass_matrix, bias.\n"
  "dim-2 robots: {\"q\": [x, y, phi per body], \"qd\", \"qdd\", \"tau\": [n], \"F_ext\": [[fx, fy, mz]\n"
  "  per body]}; the same output keys, over fx, fy, mz per body (3 rows each).\n"
  "exit status: 0 ok, 1 output failed, 2 bad usage or bad input.\n";

/* all of a stream into a NUL-terminated heap buffer; NULL on failure */
static char *read_stream(FILE *f, size_t *len) {
  size_t n = 0, cap = 0;
  char *buf = NULL;
  for (;;) {
    if (cap - n < 4096) {
      char *nb = realloc(buf, (cap = cap ? 2 * cap : 65536) + 1);
      if (!nb) {
        free(buf);
        return NULL;
      }
      buf = nb;
    }
    size_t got = fread(buf + n, 1, cap - n, f);
    n += got;
    if (got == 0) break;
  }
  if (ferror(f)) {
    free(buf);
    return NULL;
  }
  buf[n] = '\0';
  *len = n;
  return buf;
}

/* the state text from a file or standard input; NULL after printing why */
static char *read_state(const char *state_path, size_t *len) {
  char err[1024], *text;
  if (state_path) {
    if (codec_read_file(state_path, state_path, &text, len, err, sizeof err)) {
      fprintf(stderr, "mmsim model: %s\n", err);
      return NULL;
    }
    return text;
  }
  if (!(text = read_stream(stdin, len))) fprintf(stderr, "mmsim model: cannot read the state from standard input\n");
  return text;
}

static int print_json(cJSON *o) {
  char *out = o ? cJSON_PrintUnformatted(o) : NULL;
  int rc;
  cJSON_Delete(o);
  if (!out) {
    fprintf(stderr, "mmsim model: out of memory\n");
    return 1;
  }
  rc = puts(out) == EOF || fflush(stdout) != 0;
  free(out);
  if (rc) fprintf(stderr, "mmsim model: cannot write the result\n");
  return rc;
}

/* lumped cables (issue 22): every line relaxed at rest for the ends of d and the tensions tau,
 * and the residual with the rigid cables of the plant, the catenaries and the lines' end forces
 * (their end nodes' inertia with the points' accelerations) */
static int lumped_at_rest(SpatialLumped *l, const Robot *r, SpatialData *d, const double *tau, const double *F, double *y,
                          double *tau_rigid, double *res) {
  for (int k = 0; k < l->nstate; k++) y[k] = NAN;
  if (slump_relax(l, r, d, tau, NULL, 0, 0.0, y)) return -1;
  slump_rows(l, d, tau, NULL, 0, NULL, y, NULL, NULL);
  for (int i = 0; i < r->n_cables; i++) tau_rigid[i] = r->cable[i].model == ROBOT_CABLE_RIGID ? tau[i] : 0.0;
  spatial_residual(&l->plant, d, tau_rigid, F, res);
  SpatialPlant p;
  splant_init(&p, r);
  if (p.n_cat && splant_forces(&p, r, d, tau, res)) return -1;
  slump_wrench(l, d, 1, r, res);
  return 0;
}

/* every cable's results at d: its ends and length rates; a catenary's solution sol[i] with
 * Irvine's end forces, stiffness and shape (issue 21); a lumped line relaxed at rest (issue 22) */
static void cable_results(const Robot *r, const SpatialData *d, const CatenarySol *sol, const SpatialLumped *l,
                          const double *y, CodecCableEval *cab) {
  for (int i = 0; i < r->n_cables; i++) {
    CodecCableEval *e = &cab[i];
    const CatenarySol *s = &sol[i];
    double ex[3], ez[3];
    memcpy(e->A, d->A[i], sizeof e->A);
    memcpy(e->B, d->B[i], sizeof e->B);
    e->L = d->L[i], e->Ld = d->Ld[i], e->Ldd = d->Ldd[i];
    e->model = r->cable[i].model == ROBOT_CABLE_CATENARY ? ROBOT_CABLE_CATENARY : ROBOT_CABLE_RIGID;
    if (e->model == ROBOT_CABLE_RIGID) continue;
    spatial_cat_frame(r, d, i, ex, ez);
    catenary_forces(s, ex, ez, e->F_A, e->F_B);
    catenary_stiffness(s, ex, ez, e->K_B);
    catenary_shape(s, d->A[i], ex, ez, e->shape);
    e->n_shape = CATENARY_SHAPE_POINTS;
    e->L0 = s->L0, e->H = s->H, e->V_A = s->V_A, e->V_B = s->V_B, e->T_A = s->T_A, e->T_B = s->T_B;
    e->T_min = s->T_min, e->slack = s->slack, e->sag = catenary_sag(s);
  }
  for (int c = 0; c < l->n; c++) {
    CodecCableEval *e = &cab[l->cab[c]];
    e->model = ROBOT_CABLE_LUMPED;
    e->segments = r->cable[l->cab[c]].segments;
    e->L0 = l->line[c].n * l->l0[c], e->T_A = l->TA[c], e->T_B = l->TB[c];
    memcpy(e->F_A, l->FA[c], sizeof e->F_A);
    memcpy(e->F_B, l->FB[c], sizeof e->F_B);
    slump_nodes(l, d, c, y, e->shape);
    e->n_shape = e->segments + 1;
    e->sag = lumped_sag(l->line[c].n, (const double (*)[3])e->shape);
  }
}

/* the spatial model at one state: the Newton–Euler residual, and M, h, W of the split form */
static int model_spatial(const Robot *r, const char *text, size_t len) {
  struct {
    SpatialData d;
    double tau[ROBOT_MAX_CABLES], F[ROBOT_MAX_DOF], res[ROBOT_MAX_DOF], h[ROBOT_MAX_DOF];
    double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];
    SpatialPlant plant;
    SpatialLumped lump;
    double y[6 * SLUMP_MAX_NODES], tau_rigid[ROBOT_MAX_CABLES];
    CodecCableEval cab[ROBOT_MAX_CABLES];
  } *w = calloc(1, sizeof *w);
  char err[1024];
  int rc = 2;
  if (!w) return 1;
  rc = codec_spatial_state_parse(text, len, r, &w->d, w->tau, w->F, err, sizeof err);
  if (rc) {
    fprintf(stderr, "mmsim model: %s\n", err);
    rc = 2;
    goto done;
  }
  spatial_kinematics(r, &w->d);
  spatial_velocity(r, &w->d);
  /* catenary cables: the residual with Irvine's end forces at the tensions tau (T_A); M, h and
   * W stay the rigid model's (what the controller uses) */
  splant_init(&w->plant, r);
  if (slump_init(&w->lump, r, 0, err, sizeof err)) {
    fprintf(stderr, "mmsim model: %s\n", err);
    goto done;
  }
  if (w->lump.n) {
    if (lumped_at_rest(&w->lump, r, &w->d, w->tau, w->F, w->y, w->tau_rigid, w->res)) {
      fprintf(stderr, "mmsim model: cables[%d]: the lumped line found no rest at this state\n", w->lump.relax_fail - 1);
      rc = 1;
      goto done;
    }
  } else if (!w->plant.n_cat) spatial_residual(r, &w->d, w->tau, w->F, w->res);
  else if (splant_residual(&w->plant, r, &w->d, w->tau, w->F, w->res)) {
    fprintf(stderr, "mmsim model: cables[%d]: the catenary did not solve at this state\n", w->plant.bad);
    rc = 1;
    goto done;
  }
  spatial_mass_bias(r, &w->d, w->M, w->h);
  spatial_wrench_matrix(r, &w->d, w->W);
  cable_results(r, &w->d, w->plant.sol, &w->lump, w->y, w->cab);
  cJSON *o = codec_spatial_eval_to_json(r, w->cab, w->res, w->M, w->h, w->W);
  rc = print_json(o);
done:
  free(w);
  return rc;
}

/* 1 if the state text uses a key of the generic form ("bodies", "tau", "F_ext") */
static int generic_state(const char *text, size_t len) {
  static const char *const keys[] = {"bodies", "tau", "F_ext"};
  cJSON *o = cJSON_ParseWithLength(text, len);
  int found = 0;
  for (int k = 0; o && k < 3; k++) found |= cJSON_GetObjectItemCaseSensitive(o, keys[k]) != NULL;
  cJSON_Delete(o);
  return found;
}

/* the short form: the paper's planar state in, its stage results out (sim/short_eval.h), on the
 * generic model of the robot of the parameters p */
static int model_short(const ModelParams *p, const char *text, size_t len) {
  CodecModelState st;
  CodecModelEval ev;
  char err[1024];
  struct {
    Robot r;
    SpatialData sd;
    ShortEval e;
  } *w = malloc(sizeof *w);
  if (!w) return fprintf(stderr, "mmsim model: out of memory\n"), 1;
  if (codec_model_state_parse(text, len, &st, err, sizeof err)) {
    fprintf(stderr, "mmsim model: %s\n", err);
    free(w);
    return 2;
  }
  robot_from_params(p, &w->r);
  short_eval(&w->r, st.q, st.qd, st.qdd, st.tau, st.F_D, st.F_d, &w->sd, &w->e);
  ev.d = &w->e.d;
  memcpy(ev.alpha, w->e.alpha, sizeof ev.alpha);
  memcpy(ev.beta, w->e.beta, sizeof ev.beta);
  memcpy(ev.residual, w->e.residual, sizeof ev.residual);
  memcpy(ev.mass, w->e.mass, sizeof ev.mass);
  memcpy(ev.bias, w->e.bias, sizeof ev.bias);
  memcpy(ev.J_t, w->e.J_t, sizeof ev.J_t);
  int rc = print_json(codec_model_eval_to_json(&ev));
  free(w);
  return rc;
}

int cli_model(int argc, char **argv) {
  const char *params_path = NULL, *state_path = NULL, *robot_path = NULL;
  ModelParams p = model_default_params();
  char err[1024], *text;
  size_t len = 0;
  int rc;

  for (int i = 1; i < argc; i++) {
    int r;
    if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(usage_text, stdout);
      return 0;
    }
    if ((r = cli_option_value(argc, argv, &i, "--params", &params_path)) == 0 &&
        (r = cli_option_value(argc, argv, &i, "--robot", &robot_path)) == 0)
      r = cli_option_value(argc, argv, &i, "--state", &state_path);
    if (r < 0) {
      fprintf(stderr, "mmsim model: %s needs a file name\n", argv[i]);
      return 2;
    }
    if (r == 0) {
      fprintf(stderr, "mmsim model: unknown option '%s'\n%s", argv[i], usage_text);
      return 2;
    }
  }

  if (params_path && robot_path) {
    fprintf(stderr, "mmsim model: --params and --robot exclude each other\n");
    return 2;
  }
  if (params_path && codec_load_params_file(params_path, &p, err, sizeof err)) {
    fprintf(stderr, "mmsim model: %s\n", err);
    return 2;
  }
  Robot *robot = NULL;
  if (robot_path) {
    if (!(robot = malloc(sizeof *robot))) return 1;
    if (codec_load_robot_file(robot_path, robot, err, sizeof err)) {
      fprintf(stderr, "mmsim model: %s\n", err);
      free(robot);
      return 2;
    }
  }
  if (!(text = read_state(state_path, &len))) {
    free(robot);
    return 2;
  }
  /* the short form's state (the paper's q, tau_A, tau_a, F_D, F_d) is for a robot the short
   * form's parameters describe, as a short-form scenario's "robot"; any other state or robot
   * gets the generic form */
  if (robot && (robot->dim == 3 || generic_state(text, len) || codec_robot_params(robot, &p, err, sizeof err)))
    rc = model_spatial(robot, text, len);
  else
    rc = model_short(&p, text, len);
  free(robot);
  free(text);
  return rc;
}
