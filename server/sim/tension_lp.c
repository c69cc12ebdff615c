/* The tension LP of tension_lp.h on GLPK's simplex (glp_simplex), one problem kept per resolver
 * so that each solve starts from the previous optimal basis. */
#include "sim/tension_lp.h"

#include <glpk.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SLACK_WEIGHT 1e3   /* per N or N*m of wrench error; the tension term is at most n */
#define TLP_PIVOTS_MAX 10000   /* simplex iterations a solve may take (glp_smcp.it_lim) */

struct TensionLP {
  glp_prob *P;
  glp_smcp parm;
  int m, n;
  int *ind;                /* 1-based column indices of one row: tau 1..n, slacks */
  double *val;
  double *W;               /* the W of the loaded rows (m x n), NAN before the first solve */
  double *col;             /* the columns' loaded lo, hi and weight (3 n), NAN before the first solve */
  int *stat;               /* tlp_save_basis: the rows' statuses, then the columns' */
  int solved, saved;       /* a solve has set a basis; tlp_save_basis kept it */
  int fresh;               /* GLPK holds glp_factorize's own factors of the basis and rows now loaded
                              (the last simplex made no pivot since, nothing reset the basis) */
};

TensionLP *tlp_create(int m, int n) {
  TensionLP *lp = calloc(1, sizeof *lp);
  if (!lp) return NULL;
  lp->m = m;
  lp->n = n;
  lp->ind = malloc(sizeof(int) * (size_t)(n + 3));
  lp->val = malloc(sizeof(double) * (size_t)(n + 3));
  lp->W = malloc(sizeof(double) * (size_t)m * (size_t)n);
  lp->col = malloc(sizeof(double) * 3 * (size_t)n);
  lp->stat = calloc((size_t)(3 * m + n), sizeof(int));
  if (!lp->ind || !lp->val || !lp->W || !lp->col || !lp->stat) {
    tlp_destroy(lp);
    return NULL;
  }
  for (int k = 0; k < m * n; k++) lp->W[k] = NAN;
  for (int k = 0; k < 3 * n; k++) lp->col[k] = NAN;
  lp->P = glp_create_prob();
  glp_set_obj_dir(lp->P, GLP_MIN);
  glp_add_rows(lp->P, m);
  /* columns: tau 1..n, then s+ and s- per row */
  glp_add_cols(lp->P, n + 2 * m);
  for (int k = 0; k < m; k++) {
    int cp = n + 1 + 2 * k, cm = cp + 1;
    glp_set_col_bnds(lp->P, cp, GLP_LO, 0.0, 0.0);
    glp_set_col_bnds(lp->P, cm, GLP_LO, 0.0, 0.0);
    glp_set_obj_coef(lp->P, cp, SLACK_WEIGHT);
    glp_set_obj_coef(lp->P, cm, SLACK_WEIGHT);
  }
  glp_std_basis(lp->P);      /* the basis tlp_restore_basis goes back to before any solve */
  glp_init_smcp(&lp->parm);
  lp->parm.msg_lev = GLP_MSG_OFF;
  lp->parm.meth = GLP_DUALP;
  lp->parm.presolve = GLP_OFF;
  /* a bound on the pivots: a degenerate LP can make the simplex cycle (seen in the design wind,
   * minutes in one solve); a normal solve takes tens. Then it fails like any GLPK failure. */
  lp->parm.it_lim = TLP_PIVOTS_MAX;
  return lp;
}

void tlp_destroy(TensionLP *lp) {
  if (!lp) return;
  if (lp->P) glp_delete_prob(lp->P);
  free(lp->ind);
  free(lp->val);
  free(lp->W);
  free(lp->col);
  free(lp->stat);
  free(lp);
}

int tlp_solve(TensionLP *lp, const double *W, const double *b, const double *lo, const double *hi, const double *weight,
              double *tau) {
  int m = lp->m, n = lp->n;
  double bnorm = 0;
  for (int i = 0; i < n; i++) {   /* the bounds and weights again only where they changed */
    double *c = lp->col + 3 * i, v[3] = {lo[i], hi[i], weight[i]};   /* compared bit for bit */
    if (memcmp(c, v, 2 * sizeof(double))) glp_set_col_bnds(lp->P, 1 + i, GLP_DB, lo[i], hi[i]);
    if (memcmp(c + 2, v + 2, sizeof(double))) glp_set_obj_coef(lp->P, 1 + i, weight[i]);
    memcpy(c, v, sizeof v);
  }
  /* the rows again only when W changed: loading them costs more than the warm-started simplex,
   * and a new matrix voids GLPK's factorization of the basis */
  int same = memcmp(lp->W, W, sizeof(double) * (size_t)m * (size_t)n) == 0;
  if (!same) memcpy(lp->W, W, sizeof(double) * (size_t)m * (size_t)n);
  for (int k = 0; k < m; k++) {
    glp_set_row_bnds(lp->P, 1 + k, GLP_FX, b[k], b[k]);
    bnorm = fmax(bnorm, fabs(b[k]));
    if (same) continue;
    int len = 0;
    for (int i = 0; i < n; i++)
      if (W[k * n + i] != 0.0) {
        len++;
        lp->ind[len] = 1 + i;
        lp->val[len] = W[k * n + i];
      }
    lp->ind[len + 1] = n + 1 + 2 * k;
    lp->val[len + 1] = 1.0;
    lp->ind[len + 2] = n + 2 + 2 * k;
    lp->val[len + 2] = -1.0;
    glp_set_mat_row(lp->P, 1 + k, len + 2, lp->ind, lp->val);
  }
  /* the previous basis factorized afresh: GLPK's updated factors of it would make the result
   * depend on the solves before (and so a run on how often it is sampled). Factors that are
   * already glp_factorize's own for this basis and these rows (the last solve, on the same W,
   * made no pivot: a Jacobian column that moves only velocities) are the same numbers. */
  if (!(same && lp->fresh && glp_bf_exists(lp->P)) && glp_factorize(lp->P) != 0) glp_std_basis(lp->P);
  lp->solved = 1;
  int it0 = glp_get_it_cnt(lp->P);
  int rc = glp_simplex(lp->P, &lp->parm);
  lp->fresh = rc == 0 && glp_get_status(lp->P) == GLP_OPT && glp_get_it_cnt(lp->P) == it0;
  if (rc != 0 || glp_get_status(lp->P) != GLP_OPT) {
    /* a stale basis can be singular: start over from the standard basis once */
    glp_std_basis(lp->P);
    rc = glp_simplex(lp->P, &lp->parm);
    if (rc != 0 || glp_get_status(lp->P) != GLP_OPT) return -1;
  }
  double slack = 0;
  for (int k = 0; k < 2 * m; k++) slack = fmax(slack, glp_get_col_prim(lp->P, n + 1 + k));
  for (int i = 0; i < n; i++) tau[i] = glp_get_col_prim(lp->P, 1 + i);
  return slack > 1e-6 * (1.0 + bnorm) ? 1 : 0;
}

void tlp_save_basis(TensionLP *lp) {
  lp->saved = lp->solved;     /* never solved: GLPK's initial basis, nothing to keep */
  if (!lp->saved) return;
  for (int k = 0; k < lp->m; k++) lp->stat[k] = glp_get_row_stat(lp->P, 1 + k);
  for (int j = 0; j < lp->n + 2 * lp->m; j++) lp->stat[lp->m + j] = glp_get_col_stat(lp->P, 1 + j);
}

void tlp_restore_basis(TensionLP *lp) {
  lp->fresh = 0;
  if (!lp->saved) {
    if (lp->solved) glp_std_basis(lp->P);    /* the look was the first solve */
    lp->solved = 0;
    return;
  }
  for (int k = 0; k < lp->m; k++) glp_set_row_stat(lp->P, 1 + k, lp->stat[k]);
  for (int j = 0; j < lp->n + 2 * lp->m; j++) glp_set_col_stat(lp->P, 1 + j, lp->stat[lp->m + j]);
}

/* The stages of tension_lp.h: one LP per stage over its own rows and cables, and the packed
 * copies of W, b and the bounds it is given. */
typedef struct TlpStage {
  TensionLP *lp;
  int m, n, *row, *col;     /* the stage's rows of W and its cables (indices into W) */
  double *W, *b, *lo, *hi, *weight, *tau;
} TlpStage;

struct TensionStages {
  int m, n, count;
  TlpStage *s;
};

TensionStages *tlp_stages_create(int m, int n, const int *row_stage, const int *col_stage) {
  int count = 0;
  for (int k = 0; k < m; k++) count = row_stage[k] + 1 > count ? row_stage[k] + 1 : count;
  if (count < 2) return NULL;
  TensionStages *st = calloc(1, sizeof *st);
  if (!st) return NULL;
  st->m = m;
  st->n = n;
  st->count = count;
  st->s = calloc((size_t)count, sizeof *st->s);
  if (!st->s) {
    free(st);
    return NULL;
  }
  for (int j = 0; j < count; j++) {
    TlpStage *s = &st->s[j];
    for (int k = 0; k < m; k++) s->m += row_stage[k] == j;
    for (int i = 0; i < n; i++) s->n += col_stage[i] == j;
    s->row = malloc(sizeof(int) * (size_t)(s->m + 1));
    s->col = malloc(sizeof(int) * (size_t)(s->n + 1));
    s->W = malloc(sizeof(double) * (size_t)(s->m * s->n + 1));
    s->b = malloc(sizeof(double) * (size_t)(s->m + 1));
    s->lo = malloc(sizeof(double) * (size_t)(4 * s->n + 1));
    s->lp = s->m && s->n ? tlp_create(s->m, s->n) : NULL;
    if (!s->row || !s->col || !s->W || !s->b || !s->lo || !s->lp) {
      tlp_stages_destroy(st);
      return NULL;
    }
    s->hi = s->lo + s->n;
    s->weight = s->hi + s->n;
    s->tau = s->weight + s->n;
    int a = 0, c = 0;
    for (int k = 0; k < m; k++)
      if (row_stage[k] == j) s->row[a++] = k;
    for (int i = 0; i < n; i++)
      if (col_stage[i] == j) s->col[c++] = i;
  }
  return st;
}

void tlp_stages_destroy(TensionStages *st) {
  if (!st) return;
  for (int j = 0; j < st->count; j++) {
    TlpStage *s = &st->s[j];
    tlp_destroy(s->lp);
    free(s->row);
    free(s->col);
    free(s->W);
    free(s->b);
    free(s->lo);
  }
  free(st->s);
  free(st);
}

int tlp_stages_solve(TensionStages *st, const double *W, const double *b, const double *lo, const double *hi,
                     const double *weight, double *tau) {
  int n = st->n, infeasible = 0;
  /* the last stage first: the cables of the stages after j are known loads on j's rows */
  for (int j = st->count - 1; j >= 0; j--) {
    TlpStage *s = &st->s[j];
    for (int a = 0; a < s->m; a++) {
      const double *Wk = W + (size_t)s->row[a] * (size_t)n;
      double v = b[s->row[a]];
      for (int l = j + 1; l < st->count; l++)
        for (int c = 0; c < st->s[l].n; c++) v -= Wk[st->s[l].col[c]] * tau[st->s[l].col[c]];
      s->b[a] = v;
      for (int c = 0; c < s->n; c++) s->W[a * s->n + c] = Wk[s->col[c]];
    }
    for (int c = 0; c < s->n; c++) {
      s->lo[c] = lo[s->col[c]];
      s->hi[c] = hi[s->col[c]];
      s->weight[c] = weight[s->col[c]];
    }
    int rc = tlp_solve(s->lp, s->W, s->b, s->lo, s->hi, s->weight, s->tau);
    if (rc < 0) return -1;
    infeasible |= rc;
    for (int c = 0; c < s->n; c++) tau[s->col[c]] = s->tau[c];
  }
  return infeasible;
}

void tlp_stages_save_basis(TensionStages *st) {
  for (int j = 0; j < st->count; j++) tlp_save_basis(st->s[j].lp);
}

void tlp_stages_restore_basis(TensionStages *st) {
  for (int j = 0; j < st->count; j++) tlp_restore_basis(st->s[j].lp);
}
