/* IDA's linear solver for a robot with lumped-mass cables (issue 22, docs/sim.md "Lumped-mass
 * cables"): SUNDIALS' KLU on a sparse Jacobian J = dF/dy + cj dF/dy' by difference quotients
 * (IDA's own increments, sqrt(uround) max(|y|, |h y'|, 1/ewt)):
 *   - the bodies' and winches' columns one at a time, the whole residual, kept in the body and
 *     winch rows and in the rows of the end nodes they hold: node 1 of a line whose winch rides
 *     that body or is that winch, node N-1 of a line ending on it; the lines evaluated at those
 *     two nodes alone (slump's ends_only: the same values to the bit, half the lines' work of a
 *     Jacobian in the design wind);
 *   - the node columns coloured, the lines alone (slump_rows): node k moves the rows of nodes
 *     k-1..k+1 of its line, so 3 colours x 6 components, every line at once, and node 1 its own
 *     6 (it moves every segment's l0 through the winch law, so it must not share a colour); the
 *     body rows of node N-1's columns follow from the change of its line's end force (its
 *     wrench), and those of node 1 where its winch rides a body.
 * The Jacobian is a modified Newton's: what a uniform change of a line's tension does is left
 * out of the interior node rows (the winch's l0 through node 1, a winch state, the controller's
 * coupling of every body to every tension), and so is node 1's l0 (the cable paid out) in the
 * force on B: the net force of a uniform tension change on a node is the tension times the bend
 * between its segments, about 2 % of the segment stiffness EA / l0 on the LAR. IDA's Newton
 * takes as many iterations per step without them (491 for 414 steps against 508 for 412 on the
 * LAR's last 5 s; lar-cpm-lumped 2828 steps against 2799), and the matrix is block-tridiagonal
 * per line with the bodies as border and no ring through B (A: 45 700 -> 17 400 nonzeros, KLU's
 * L + U 51 300 -> 18 400). 24 line evaluations and 13 n_bodies + n_winches residuals per
 * Jacobian, whatever N. KLU orders by AMD on A + A^T (its ordering 0): against its default
 * COLAMD the LAR ran 1.3-1.4x faster here; an order of our own (each line's nodes 2..N-1, its
 * node 1, then the bodies) gave no less fill than AMD. */
#include "sim/spatial_sim_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sundials/sundials_math.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_sparse.h>

#define NCOLOR 24

struct SsimJac {
  int nnz, nbw;                  /* nonzeros; the dense columns (bodies and winches) */
  sunindextype *colptr, *rowind; /* the pattern, CSC */
  N_Vector ewt;
  double *y, *yp, *r0, *r1;      /* work, ny each */
  int *color;                    /* per state: the colour of a node column, -1 for a dense one */
  int *line;                     /* per state: its line, -1 for a dense one */
  int cstart[NCOLOR + 1], *clist; /* the node columns of colour c: clist[cstart[c] .. cstart[c + 1]) */
};

/* the line's rows a node column moves: the nodes k0..k1 of line c */
static void node_span(const SpatialSim *s, int c, int k, int *k0, int *k1) {
  int n = s->lump.line[c].n;
  *k0 = k == 1 ? 1 : k - 1;
  *k1 = k + 1 < n - 1 ? k + 1 : n - 1;
}

/* the body rows of body b (its 6 dof rows) */
static int body_row(const SpatialSim *s, int b, int k) { return s->nyb * b + s->npose + k; }

/* the rows of column col, ascending, into out (NULL: count) */
static int col_rows(const SpatialSim *s, int col, sunindextype *out) {
  const SsimJac *J = s->jac;
  int m = 0;
  if (col < J->nbw) {
    for (int r = 0; r < s->ylump; r++)
      if (out) out[m++] = r;
      else m++;
    int b = col < s->nyb * s->nb ? col / s->nyb : -1, w = b < 0 ? s->wcab[col - s->nyb * s->nb] : -1;
    for (int c = 0; c < s->lump.n; c++) {   /* node 1 at a moving winch, node N-1 at B */
      const RobotCable *cb = &s->def.robot.cable[s->lump.cab[c]];
      int n = s->lump.line[c].n, o = s->lump.off[c];
      int first = (b >= 0 && cb->anchor == b) || w == s->lump.cab[c], last = b >= 0 && cb->body == b;
      for (int r = o; first && r < o + 6; r++)
        if (out) out[m++] = r;
        else m++;
      for (int r = o + 6 * (n - 2); last && r < o + 6 * (n - 1); r++)
        if (!(first && r < o + 6)) {
          if (out) out[m] = r;
          m++;
        }
    }
    return m;
  }
  int c = J->line[col], k = 1 + (col - s->lump.off[c]) / 6, k0, k1, n = s->lump.line[c].n;
  const RobotCable *cb = &s->def.robot.cable[s->lump.cab[c]];
  int bodies[2] = {-1, -1};
  if (k == n - 1) bodies[0] = cb->body;
  if (k == 1 && cb->anchor != ROBOT_GROUND) bodies[1] = cb->anchor;
  if (bodies[1] >= 0 && bodies[1] < bodies[0]) {
    int t = bodies[0];
    bodies[0] = bodies[1];
    bodies[1] = t;
  }
  for (int e = 0; e < 2; e++)
    if (bodies[e] >= 0 && !(e == 1 && bodies[1] == bodies[0]))
      for (int a = 0; a < s->ndof; a++) {
        if (out) out[m] = body_row(s, bodies[e], a);
        m++;
      }
  node_span(s, c, k, &k0, &k1);
  for (int r = s->lump.off[c] + 6 * (k0 - 1); r < s->lump.off[c] + 6 * k1; r++) {
    if (out) out[m] = r;
    m++;
  }
  return m;
}

int ssim_lumped_linsol(SpatialSim *s) {
  SsimJac *J = s->jac = calloc(1, sizeof *J);
  if (!J) return -1;
  size_t ny = (size_t)s->ny;
  J->nbw = s->ylump;
  J->y = malloc(4 * ny * sizeof(double));
  J->color = malloc(3 * ny * sizeof(int));
  J->colptr = malloc((ny + 1) * sizeof *J->colptr);
  J->ewt = N_VNew_Serial(s->ny, s->ctx);
  if (!J->y || !J->color || !J->colptr || !J->ewt) return -1;
  J->yp = J->y + ny;
  J->r0 = J->yp + ny;
  J->r1 = J->r0 + ny;
  J->line = J->color + ny;
  J->clist = J->line + ny;
  for (int col = 0; col < s->ny; col++) J->color[col] = J->line[col] = -1;
  for (int c = 0; c < s->lump.n; c++)
    for (int k = 1; k < s->lump.line[c].n; k++)
      for (int a = 0; a < 6; a++) {
        int col = s->lump.off[c] + 6 * (k - 1) + a;
        J->line[col] = c;
        J->color[col] = k == 1 ? a : 6 + 6 * ((k - 2) % 3) + a;
      }
  int m = 0;
  for (int color = 0; color < NCOLOR; color++) {
    J->cstart[color] = m;
    for (int col = J->nbw; col < s->ny; col++)
      if (J->color[col] == color) J->clist[m++] = col;
  }
  J->cstart[NCOLOR] = m;
  long nnz = 0;
  for (int col = 0; col < s->ny; col++) nnz += col_rows(s, col, NULL);
  J->nnz = (int)nnz;
  J->rowind = malloc((size_t)nnz * sizeof *J->rowind);
  if (!J->rowind) return -1;
  J->colptr[0] = 0;
  for (int col = 0; col < s->ny; col++) J->colptr[col + 1] = J->colptr[col] + col_rows(s, col, J->rowind + J->colptr[col]);
  s->A = SUNSparseMatrix(s->ny, s->ny, J->nnz, CSC_MAT, s->ctx);
  if (!s->A) return -1;
  s->LS = SUNLinSol_KLU(s->yy, s->A, s->ctx);
  return s->LS && SUNLinSol_KLUSetOrdering(s->LS, 0) == 0 ? 0 : -1;
}

void ssim_lumped_free(SpatialSim *s) {
  SsimJac *J = s->jac;
  if (!J) return;
  if (J->ewt) N_VDestroy(J->ewt);
  free(J->y);
  free(J->color);
  free(J->colptr);
  free(J->rowind);
  free(J);
  s->jac = NULL;
}

/* IDA's increment for column j at its current step h */
static double increment(double h, const double *y, const double *yp, const double *ewt, int j) {
  double inc = SUNRsqrt(UNIT_ROUNDOFF) * fmax(fmax(fabs(y[j]), fabs(h * yp[j])), 1.0 / ewt[j]);
  if (h * yp[j] < 0) inc = -inc;
  return (y[j] + inc) - y[j];
}

static int jac(realtype t, realtype cj, N_Vector yy, N_Vector yp, N_Vector rr, SUNMatrix A, void *user, N_Vector t1,
               N_Vector t2, N_Vector t3) {
  (void)t1, (void)t2, (void)t3;
  SpatialSim *s = user;
  SsimJac *J = s->jac;
  const double *y = N_VGetArrayPointer(yy), *ydot = N_VGetArrayPointer(yp), *r = N_VGetArrayPointer(rr);
  size_t sz = sizeof(double) * (size_t)s->ny;
  if (IDAGetErrWeights(s->ida, J->ewt) != IDA_SUCCESS) return -1;
  const double *ewt = N_VGetArrayPointer(J->ewt);
  double h = 0.0;
  IDAGetCurrentStep(s->ida, &h);
  sunindextype *cp = SUNSparseMatrix_IndexPointers(A), *ri = SUNSparseMatrix_IndexValues(A);
  double *v = SUNSparseMatrix_Data(A);
  memcpy(cp, J->colptr, sizeof *cp * (size_t)(s->ny + 1));
  memcpy(ri, J->rowind, sizeof *ri * (size_t)J->nnz);
  memcpy(J->y, y, sz);
  memcpy(J->yp, ydot, sz);
  s->lump.ends_only = 1;   /* the rows they keep: the bodies', the winches', nodes 1 and N - 1 */
  for (int col = 0; col < J->nbw; col++) {   /* dense: the whole residual */
    double inc = increment(h, y, ydot, ewt, col);
    J->y[col] += inc;
    J->yp[col] += cj * inc;
    int rc = ssim_eval(s, t, J->y, J->yp, J->r1);
    J->y[col] = y[col];
    J->yp[col] = ydot[col];
    if (rc) {
      s->lump.ends_only = 0;
      return rc;
    }
    for (sunindextype p = cp[col]; p < cp[col + 1]; p++) v[p] = (J->r1[ri[p]] - r[ri[p]]) / inc;
  }
  s->lump.ends_only = 0;
  /* the node columns at the bodies of y: the lines alone */
  if (ssim_eval(s, t, y, ydot, J->r0)) return 1;
  const WindAt *w = ssim_wind_at(s, t);
  double FA0[ROBOT_MAX_CABLES][3], FB0[ROBOT_MAX_CABLES][3];
  memcpy(FA0, s->lump.FA, sizeof FA0);
  memcpy(FB0, s->lump.FB, sizeof FB0);
  for (int color = 0; color < NCOLOR; color++) {
    const int *c0 = J->clist + J->cstart[color], *c1 = J->clist + J->cstart[color + 1];
    if (c0 == c1) continue;
    for (const int *pc = c0; pc < c1; pc++) {
      int col = *pc;
      double inc = increment(h, y, ydot, ewt, col);
      J->y[col] += inc;
      J->yp[col] += cj * inc;
    }
    if (slump_rows(&s->lump, &s->d, s->tau_app, s->def.dist, s->def.n_dist, w, J->y, J->yp, J->r1)) return 1;
    for (const int *pc = c0; pc < c1; pc++) {
      int col = *pc;
      double inc = J->y[col] - y[col];
      int c = J->line[col], i = s->lump.cab[c];
      const RobotCable *cb = &s->def.robot.cable[i];
      for (sunindextype p = cp[col]; p < cp[col + 1]; p++) {
        int row = (int)ri[p];
        if (row >= s->ylump) {
          v[p] = (J->r1[row] - J->r0[row]) / inc;
          continue;
        }
        /* a body row: minus the wrench of the change of the line's end force on that body */
        int b = (row - s->npose) / s->nyb, a = row - s->nyb * b - s->npose;
        double val = 0.0;
        for (int e = 0; e < 2; e++) {
          int on = e == 0 ? cb->body : cb->anchor;
          if (on != b) continue;
          const double *F1 = e == 0 ? s->lump.FB[c] : s->lump.FA[c], *F0 = e == 0 ? FB0[c] : FA0[c];
          const double *rp = e == 0 ? s->d.rB[i] : s->d.rA[i];
          double dF[3] = {(F1[0] - F0[0]) / inc, (F1[1] - F0[1]) / inc, (F1[2] - F0[2]) / inc};
          double m[3] = {rp[1] * dF[2] - rp[2] * dF[1], rp[2] * dF[0] - rp[0] * dF[2], rp[0] * dF[1] - rp[1] * dF[0]};
          val -= a < 3 ? dF[a] : m[a - 3];
        }
        v[p] = val;
      }
    }
    for (const int *pc = c0; pc < c1; pc++) {
      J->y[*pc] = y[*pc];
      J->yp[*pc] = ydot[*pc];
    }
  }
  memcpy(s->lump.FA, FA0, sizeof FA0);
  memcpy(s->lump.FB, FB0, sizeof FB0);
  return 0;
}

int ssim_lumped_jacfn(SpatialSim *s) { return IDASetJacFn(s->ida, jac) == IDA_SUCCESS ? 0 : -1; }

void ssim_lumped_frame(SpatialSim *s) {
  SpatialFrame *f = &s->frame;
  SpatialLumped *l = &s->lump;
  slump_ends(l, &s->d, s->tau_app, s->def.dist, s->def.n_dist, ssim_wind_at(s, s->t), s->y_good);
  int at = 0;
  for (int c = 0; c < l->n; c++) {
    int i = l->cab[c];
    double (*pts)[3] = f->lump_shape + at;
    f->lump_at[i] = at;
    at += l->line[c].n + 1;
    slump_nodes(l, &s->d, c, s->y_good, pts);
    f->lump_L0[i] = l->line[c].n * l->l0[c];
    f->lump_TA[i] = l->TA[c];
    f->lump_TB[i] = l->TB[c];
    f->lump_sag[i] = lumped_sag(l->line[c].n, (const double (*)[3])pts);
    memcpy(f->lump_FB[i], l->FB[c], sizeof f->lump_FB[i]);
  }
}
