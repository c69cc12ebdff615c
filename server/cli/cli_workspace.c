/* `mmsim workspace SPEC --out DIR [--resume] [--progress]`: where a cable robot can hold a
 * body (docs/workspace.md). Every point of the spec's grid (a sky or a box) is one job of the
 * sweep engine (cli/sweep_engine.h, one process or mpirun's ranks): the static tensions and
 * the tension LP (sim/statics.h), the stiffness with the winches locked, and a short closed-loop
 * hold through srunner_run (the code path of `mmsim run`). Rank 0 writes workspace.csv,
 * summary.json and the maps (cli/workspace.h). */
#include "cli/args.h"
#include "cli/cli.h"
#include "cli/spatial_runner.h"
#include "cli/sweep_engine.h"
#include "cli/workspace.h"
#include "codec/codec.h"
#include "sim/statics.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char usage_text[] =
  "usage: mmsim workspace SPEC.json --out DIR [--resume] [--progress]\n"
  "       mpirun -n N mmsim workspace SPEC.json --out DIR [--resume] [--progress]\n"
  "Map where a robot holds a body: over a sky (zenith x azimuth on a sphere) or a box (x, y, z)\n"
  "of poses, the static tensions and their margins, the stiffness and a closed-loop hold\n"
  "(docs/workspace.md, spec schema docs/workspace.schema.json).\n\n"
  "  --out DIR          where the outputs go (created if missing)\n"
  "  --resume           finish the map DIR holds (after a kill): compute only the points its\n"
  "                     journal lacks; the spec must be the one it started with\n"
  "  --progress         draw the progress bar even when stderr is not a terminal\n\n"
  "outputs in DIR:\n"
  "  workspace.csv         one row per point in index order: the pose, status, feasible,\n"
  "                        tensions and margins, stiffness, closed-loop errors\n"
  "  summary.json          fraction feasible, worst margin and where, stiffness and error extremes,\n"
  "                        the failed points and why\n"
  "  workspace_<col>.svg   a map per column (sky: polar; box: x-y slices)\n"
  "  workspace.spec.json   the spec as run (the scenario written whole); workspace.journal\n\n"
  "exit status: 0 ok (failed points are rows, not errors), 1 an output could not be written,\n"
  "  2 bad usage or a bad spec (the message names the field).\n";

typedef CliSpecArgs WsOpts;

/* what a process keeps between points */
typedef struct WsCtx {
  const WorkspaceSpec *s;
  SctlWork *work;
  SpatialDef *hold;                 /* the scenario with the hold at a point's pose */
} WsCtx;

/* the closed-loop figures over a hold's samples */
typedef struct HoldAcc {
  const WorkspaceSpec *s;
  SweepManager *m;
  long n;
  double max[2], sq[2];             /* mapped body, the one below (mm) */
} HoldAcc;

static int parse_args(int argc, char **argv, WsOpts *o) {
  memset(o, 0, sizeof *o);
  for (int i = 1; i < argc; i++) {
    int r = cli_spec_arg("workspace", usage_text, 1, argc, argv, &i, o);
    if (r) return r;
  }
  return cli_spec_args_done("workspace", o, 1);
}

static double norm3(const double x[3]) { return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }

static int hold_row(void *user, const SpatialFrame *fr) {
  HoldAcc *a = user;
  int body[2] = {a->s->body, a->s->below};
  for (int k = 0; k < 2; k++) {
    if (body[k] < 0) continue;
    double e = norm3(fr->err_pos[body[k]]) * 1e3;
    a->max[k] = fmax(a->max[k], e);
    a->sq[k] += e * e;
  }
  a->n++;
  return 0;
}

static void hold_progress(void *user, double t, double T) { sweep_engine_serve(((HoldAcc *)user)->m, t, T); }

/* the closed loop holding the pose of d for hold_s under the scenario's disturbances */
static void closed_loop(WsCtx *c, const SpatialData *d, SweepManager *m, WsRow *row) {
  const WorkspaceSpec *s = c->s;
  const Robot *r = &s->def->robot;
  SpatialDef *h = c->hold;
  *h = *s->def;                     /* the disturbances' csv rows stay borrowed */
  h->duration = s->hold_s;
  double rot[ROBOT_MAX_BODIES][3];
  for (int j = 0; j < r->n_bodies; j++) {
    const double *q0 = r->body[j].q0;
    double qinv[4] = {q0[0], -q0[1], -q0[2], -q0[3]}, dq[4];
    spatial_quat_mul(d->q[j], qinv, dq);
    spatial_quat_to_rotvec(dq, rot[j]);
  }
  ssim_move_segment(&h->move, r->n_bodies, s->hold_s, d->p, d->p, (const double(*)[3])rot);
  HoldAcc acc = {.s = s, .m = m};
  SrunnerHooks hooks = {.row = hold_row, .progress = hold_progress, .user = &acc, .wall_limit_s = s->run_timeout_s};
  Summary sum;
  RunnerStatus st = srunner_run(h, &hooks, &sum);
  if (st != RUNNER_OK) {
    snprintf(row->status, sizeof row->status, "%s", runner_status_name(st));
    snprintf(row->message, sizeof row->message, "closed loop: %.230s", sum.message);
    return;
  }
  row->v[WS_ERR_MAX] = acc.max[0];
  row->v[WS_ERR_RMS] = acc.n ? sqrt(acc.sq[0] / acc.n) : NAN;
  if (s->below >= 0) {
    row->v[WS_BELOW_ERR_MAX] = acc.max[1];
    row->v[WS_BELOW_ERR_RMS] = acc.n ? sqrt(acc.sq[1] / acc.n) : NAN;
  }
}

/* point index's figures */
static void compute_point(WsCtx *c, long index, SweepManager *m, WsRow *row) {
  const WorkspaceSpec *s = c->s;
  const Robot *r = &s->def->robot;
  double p[3], q[4], los[3];
  char err[256];
  SpatialData d;
  memset(row, 0, sizeof *row);
  row->index = index;
  for (int k = 0; k < WS_N_VALUES; k++) row->v[k] = NAN;
  snprintf(row->status, sizeof row->status, "ok");
  ws_point(s, index, p, q, row->coord, los);
  statics_place(r, s->body, p, q, &d);
  if (s->checks & (WS_CHECK_STATIC | WS_CHECK_STIFFNESS)) {
    StaticsTensions t;
    if (statics_tensions(s->def, &d, c->work, &t, err, sizeof err)) {
      snprintf(row->status, sizeof row->status, "failed");
      snprintf(row->message, sizeof row->message, "static: %.230s", err);
      return;
    }
    if (s->checks & WS_CHECK_STATIC) {
      row->v[WS_FEASIBLE] = t.feasible;
      row->v[WS_TAU_MIN] = t.tau_min, row->v[WS_TAU_MAX] = t.tau_max;
      row->v[WS_MARGIN] = t.margin, row->v[WS_MARGIN_FRAC] = t.margin_frac;
    }
    if (s->checks & WS_CHECK_STIFFNESS) {
      StaticsStiffness k;
      if (statics_stiffness(r, &d, t.tau, s->body, s->grid == WS_SKY ? los : NULL, &k, err, sizeof err)) {
        snprintf(row->status, sizeof row->status, "failed");
        snprintf(row->message, sizeof row->message, "stiffness: %.230s", err);
        return;
      }
      row->v[WS_K_TRANS] = k.k_trans_min, row->v[WS_K_ROT] = k.k_rot_min;
      row->v[WS_COMPLIANCE] = k.compliance_los * 1e3;      /* m/N -> m per kN */
    }
  }
  if (s->checks & WS_CHECK_CLOSED_LOOP) closed_loop(c, &d, m, row);
}

static int compute_row(void *user, long index, SweepManager *m, char *buf, size_t cap) {
  WsRow row;
  compute_point(user, index, m, &row);
  return ws_row_format(((WsCtx *)user)->s, &row, buf, cap);
}

static int row_failed(void *user, const char *line, double *wall_s) {
  WsRow row;
  *wall_s = 0;
  return ws_row_parse(((WsCtx *)user)->s, line, &row) != 0 || strcmp(row.status, "ok") != 0;
}

typedef struct WsLoad {
  const char *path;
  WorkspaceSpec *s;
} WsLoad;

/* sweep_engine_start's parse */
static int load_spec(void *user, const char *text, size_t len, char *err, size_t errlen) {
  WsLoad *l = user;
  char msg[1024];
  int rc = codec_workspace_parse(text, len, l->path, l->s, msg, sizeof msg);
  return rc ? (snprintf(err, errlen, "%s: %s", l->path, msg), 2) : 0;
}

static void release(void *user) { codec_workspace_free(((WsLoad *)user)->s); }

/* rank 0 at the end: the rows back in index order, then the outputs */
static int write_all(const WorkspaceSpec *s, const SweepResult *res, const char *dir) {
  char err[1024];
  WsRow *rows = malloc((size_t)s->n_points * sizeof *rows);
  int rc = rows ? 0 : 1;
  for (long i = 0; !rc && i < s->n_points; i++)
    if (ws_row_parse(s, res->rows[i], &rows[i])) {
      fprintf(stderr, "mmsim workspace: the journal's row of point %ld is malformed\n", i);
      rc = 1;
    }
  if (!rc && ws_write_outputs(s, rows, dir, err, sizeof err)) {
    fprintf(stderr, "mmsim workspace: %s\n", err);
    rc = 1;
  }
  free(rows);
  return rc;
}

int cli_workspace(int argc, char **argv) {
  WsOpts o;
  WorkspaceSpec s;
  ParWorld w;
  int rc = parse_args(argc, argv, &o);
  if (rc) return rc == 1 ? 0 : rc;
  WsLoad load = {o.spec, &s};
  if ((rc = sweep_engine_start("mmsim workspace", o.spec, &w, &argc, &argv, load_spec, release, &load)) != 0) return rc;
  WsCtx ctx = {.s = &s, .work = malloc(sizeof *ctx.work), .hold = malloc(sizeof *ctx.hold)};
  SweepJobs jobs = {.prog = "mmsim workspace", .unit = "points", .spec_file = "workspace.spec.json",
                    .journal_file = "workspace.journal", .spec_text = s.text, .n = s.n_points, .compute = compute_row,
                    .row_failed = row_failed, .user = &ctx, .row_max = WS_ROW_MAX, .bar = o.progress};
  SweepResult res = {0};
  rc = ctx.work && ctx.hold ? 0 : 1;
  if (rc) fprintf(stderr, "mmsim workspace: out of memory\n");
  if ((rc = par_agree_max(&w, rc)) == 0) rc = sweep_engine_run(&jobs, &w, o.out_dir, o.resume, &res);
  if (rc == 0 && w.rank == 0 && (rc = write_all(&s, &res, o.out_dir)) == 0) {
    printf("workspace: %ld points (%ld now, %ld failed) on %d process%s in %.3g s; %s/workspace.csv", s.n_points, res.total,
           res.failed, w.size, w.size > 1 ? "es" : "", res.wall_s, o.out_dir);
    for (int r = 0; w.size > 1 && r < w.size; r++) printf("%s%ld", r ? ", " : "; points per rank: ", res.rank_runs[r]);
    printf("\n");
  }
  sweep_result_free(&res, s.n_points);
  free(ctx.work);
  free(ctx.hold);
  codec_workspace_free(&s);
  par_stop(&w);
  return rc;
}
