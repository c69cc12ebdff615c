/* The tension LP of tension_lp.h on GLPK's simplex (glp_simplex), one problem kept per resolver
 * so that each solve starts from the previous optimal basis. */
#include "sim/tension_lp.h"

#include <glpk.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SLACK_WEIGHT 1e3   /* per N or N*m of wrench error; the tension term is at most n */
#define TLP_PIVOTS_MAX 10000   /* simplex iterations a solve may take (glp_smcp.it_lim) */
/* basis_optimal's bound and reduced-cost tolerances (absolute): half of glp_simplex's own
 * (tol_bnd, tol_dj 1e-7, absolute at least), so that what it accepts glp_simplex accepts too */
#define TLP_FEAS_TOL (0.5 * lp->parm.tol_bnd)
#define TLP_DJ_TOL (0.5 * lp->parm.tol_dj)
#define TLP_PIVOT_MIN 1e-10    /* basis_optimal's smallest LU pivot, relative to B's largest entry */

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
  int *bstat;              /* GLPK's basis now: the rows' statuses, then the columns' (m + n + 2 m) */
  int *head, *piv, *end;   /* basis_optimal: the basic variables, the LU's row swaps and column ends (m) */
  double *B, *x, *y;       /* basis_optimal: the basis matrix and its LU (m x m), x_B, the duals (m) */
  TlpCounts counts;
};

/* bstat again from GLPK, after anything that set GLPK's basis */
static void sync_basis(TensionLP *lp) {
  for (int k = 0; k < lp->m; k++) lp->bstat[k] = glp_get_row_stat(lp->P, 1 + k);
  for (int j = 0; j < lp->n + 2 * lp->m; j++) lp->bstat[lp->m + j] = glp_get_col_stat(lp->P, 1 + j);
}

TensionLP *tlp_create(int m, int n) {
  TensionLP *lp = calloc(1, sizeof *lp);
  if (!lp) return NULL;
  lp->m = m;
  lp->n = n;
  /* one block of doubles (val, W, col, B with x and y) and one of ints (ind, stat, bstat, head
   * with piv and end) */
  size_t nd = (size_t)(n + 3) + (size_t)m * (size_t)n + 3 * (size_t)n + (size_t)m * (size_t)(m + 2);
  size_t ni = (size_t)(n + 3) + 2 * (size_t)(3 * m + n) + 3 * (size_t)m;
  lp->val = malloc(sizeof(double) * nd);
  lp->ind = calloc(ni, sizeof(int));
  if (!lp->val || !lp->ind) {
    tlp_destroy(lp);
    return NULL;
  }
  lp->W = lp->val + (n + 3);
  lp->col = lp->W + (size_t)m * (size_t)n;
  lp->B = lp->col + 3 * (size_t)n;
  lp->stat = lp->ind + (n + 3);
  lp->bstat = lp->stat + (3 * m + n);
  lp->head = lp->bstat + (3 * m + n);
  lp->piv = lp->head + m;
  lp->end = lp->piv + m;
  lp->x = lp->B + (size_t)m * (size_t)m;
  lp->y = lp->x + m;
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
  sync_basis(lp);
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
  free(lp);
}

/* B = P^T L U in place (column-major m x m, rows swapped as they go: piv[k] the row that came to
 * k), as LAPACK's dgetrf; end[k] is one past L's last nonzero in column k (a cable acts on its
 * own body's rows and those of the bodies before it only, so most of L is zero, and skipping the
 * zeros changes no value). -1 if a pivot falls below TLP_PIVOT_MIN of big, B's largest |entry|. */
static int lu_factor(double *B, int m, double big, int *piv, int *end) {
  for (int k = 0; k < m; k++) {
    double *ck = B + (size_t)m * (size_t)k, bp = fabs(ck[k]);
    int p = k;
    for (int i = k + 1; i < m; i++)
      if (fabs(ck[i]) > bp) {
        bp = fabs(ck[i]);
        p = i;
      }
    piv[k] = p;
    if (!(bp > TLP_PIVOT_MIN * big)) return -1;
    if (p != k)
      for (int c = 0; c < m; c++) {
        double t = B[k + m * c];
        B[k + m * c] = B[p + m * c];
        B[p + m * c] = t;
        if (c < k && t != 0.0 && p >= end[c]) end[c] = p + 1;   /* L's row k moved down to p */
      }
    int e = m;
    while (e > k + 1 && ck[e - 1] == 0.0) e--;
    end[k] = e;
    double inv = 1.0 / ck[k];
    for (int i = k + 1; i < e; i++) ck[i] *= inv;
    for (int c = k + 1; c < m; c++) {
      double *cc = B + (size_t)m * (size_t)c, f = cc[k];
      if (f != 0.0)
        for (int i = k + 1; i < e; i++) cc[i] -= ck[i] * f;
    }
  }
  return 0;
}

/* r = B^-1 r (trans 0) or B^-T r (trans 1) with lu_factor's factors */
static void lu_solve(const double *B, int m, const int *piv, const int *end, int trans, double *r) {
  if (!trans) {
    for (int k = 0; k < m; k++) {
      double t = r[k];
      r[k] = r[piv[k]];
      r[piv[k]] = t;
    }
    for (int k = 0; k < m; k++)
      for (int i = k + 1; i < end[k]; i++) r[i] -= B[i + m * k] * r[k];
    for (int k = m - 1; k >= 0; k--) {
      for (int c = k + 1; c < m; c++) r[k] -= B[k + m * c] * r[c];
      r[k] /= B[k + m * k];
    }
    return;
  }
  for (int k = 0; k < m; k++) {   /* U^T, then the unit L^T, then the swaps undone */
    for (int i = 0; i < k; i++) r[k] -= B[i + m * k] * r[i];
    r[k] /= B[k + m * k];
  }
  for (int k = m - 1; k >= 0; k--)
    for (int i = k + 1; i < end[k]; i++) r[k] -= B[i + m * k] * r[i];
  for (int k = m - 1; k >= 0; k--) {
    double t = r[k];
    r[k] = r[piv[k]];
    r[piv[k]] = t;
  }
}

/* Is the basis GLPK holds optimal for these data too? GLPK's variables are the rows' auxiliaries
 * r = W tau + s+ - s- (fixed at b), then tau, then s+ and s- per row; with G = [I, -A] the
 * basic values are x_B = -B^-1 N x_N and the reduced costs d_N = c_N - N^T B^-T c_B (Chvatal,
 * Linear Programming, ch. 7-8). Both within their bounds and signs to TLP_FEAS_TOL, TLP_DJ_TOL,
 * tighter than glp_simplex's own tests, mean glp_simplex would stop at this basis
 * without a pivot or a bound flip, and these are its tensions to round-off: 1, tau and *slack
 * (the largest wrench slack). 0 if not, or at a near-singular basis: GLPK then decides. */
static int basis_optimal(TensionLP *lp, const double *W, const double *b, const double *lo, const double *hi,
                         const double *weight, double *tau, double *slack) {
  int m = lp->m, n = lp->n, nv = 3 * m + n, nb = 0;
  double *B = lp->B, *x = lp->x, *y = lp->y, big = 0;
  for (int k = 0; k < m; k++) x[k] = 0;
  for (int j = 0; j < nv; j++) {
    int st = lp->bstat[j], i = j - m, k = (j - m - n) / 2;
    if (st == GLP_BS) {
      if (nb == m) return 0;
      double *col = B + (size_t)m * (size_t)nb;
      lp->head[nb++] = j;
      for (int a = 0; a < m; a++) col[a] = 0;
      if (i >= 0 && i < n)
        for (int a = 0; a < m; a++) {
          col[a] = -W[a * n + i];
          big = fabs(col[a]) > big ? fabs(col[a]) : big;
        }
      else {
        if (j < m) col[j] = 1;
        else col[k] = (i - n) % 2 ? 1 : -1;
        big = big > 1 ? big : 1;
      }
      continue;
    }
    if (j < m) x[j] -= b[j];   /* a fixed row at b */
    else if (i < n) {
      if (st != GLP_NL && st != GLP_NU) return 0;
      double z = st == GLP_NL ? lo[i] : hi[i];
      for (int a = 0; a < m; a++) x[a] += W[a * n + i] * z;
    } else if (st != GLP_NL) return 0;   /* a slack at its only bound, 0 */
  }
  if (nb != m || lu_factor(B, m, big, lp->piv, lp->end)) return 0;
  lu_solve(B, m, lp->piv, lp->end, 0, x);
  for (int a = 0; a < m; a++) {
    int j = lp->head[a], i = j - m;
    double v = x[a];
    int in = j < m ? fabs(v - b[j]) <= TLP_FEAS_TOL   /* written so that a NaN is never in */
             : i < n ? v >= lo[i] - TLP_FEAS_TOL && v <= hi[i] + TLP_FEAS_TOL : v >= -TLP_FEAS_TOL;
    if (!in) return 0;
    y[a] = j < m ? 0.0 : i < n ? weight[i] : SLACK_WEIGHT;
  }
  lu_solve(B, m, lp->piv, lp->end, 1, y);
  for (int j = m; j < nv; j++) {
    int st = lp->bstat[j], i = j - m, k = (j - m - n) / 2;
    if (st == GLP_BS) continue;
    double d;
    if (i < n) {
      d = weight[i];
      for (int a = 0; a < m; a++) d += W[a * n + i] * y[a];
    } else {
      d = SLACK_WEIGHT + ((i - n) % 2 ? -y[k] : y[k]);
    }
    if (!(st == GLP_NL ? d >= -TLP_DJ_TOL : d <= TLP_DJ_TOL)) return 0;
  }
  *slack = 0;   /* only now tau: a basis that is not optimal leaves it untouched */
  for (int i = 0; i < n; i++)
    if (lp->bstat[m + i] != GLP_BS) tau[i] = lp->bstat[m + i] == GLP_NL ? lo[i] : hi[i];
  for (int a = 0; a < m; a++) {
    int i = lp->head[a] - m;
    if (i >= n) *slack = fmax(*slack, x[a]);
    else if (i >= 0) tau[i] = x[a];
  }
  return 1;
}

int tlp_solve(TensionLP *lp, const double *W, const double *b, const double *lo, const double *hi, const double *weight,
              double *tau) {
  int m = lp->m, n = lp->n;
  double bnorm = 0, slack = 0;
  lp->counts.solves++;
  for (int k = 0; k < m; k++) bnorm = fabs(b[k]) > bnorm ? fabs(b[k]) : bnorm;
  /* the last basis, still optimal: GLPK's answer without GLPK (nearly every solve of a run) */
  if (lp->solved && basis_optimal(lp, W, b, lo, hi, weight, tau, &slack)) return slack > 1e-6 * (1.0 + bnorm) ? 1 : 0;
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
  lp->counts.simplex++;
  lp->counts.pivots += glp_get_it_cnt(lp->P) - it0;
  lp->fresh = rc == 0 && glp_get_status(lp->P) == GLP_OPT && glp_get_it_cnt(lp->P) == it0;
  if (rc != 0 || glp_get_status(lp->P) != GLP_OPT) {
    /* a stale basis can be singular: start over from the standard basis once */
    glp_std_basis(lp->P);
    it0 = glp_get_it_cnt(lp->P);
    rc = glp_simplex(lp->P, &lp->parm);
    lp->counts.simplex++;
    lp->counts.pivots += glp_get_it_cnt(lp->P) - it0;
    sync_basis(lp);
    if (rc != 0 || glp_get_status(lp->P) != GLP_OPT) return -1;
  }
  sync_basis(lp);
  for (int k = 0; k < 2 * m; k++) slack = fmax(slack, glp_get_col_prim(lp->P, n + 1 + k));
  for (int i = 0; i < n; i++) tau[i] = glp_get_col_prim(lp->P, 1 + i);
  return slack > 1e-6 * (1.0 + bnorm) ? 1 : 0;
}

TlpCounts tlp_counts(const TensionLP *lp) { return lp->counts; }

void tlp_save_basis(TensionLP *lp) {
  lp->saved = lp->solved;     /* never solved: GLPK's initial basis, nothing to keep */
  if (lp->saved) memcpy(lp->stat, lp->bstat, sizeof(int) * (size_t)(3 * lp->m + lp->n));
}

void tlp_restore_basis(TensionLP *lp) {
  lp->fresh = 0;
  if (!lp->saved) {
    if (lp->solved) {    /* the look was the first solve */
      glp_std_basis(lp->P);
      sync_basis(lp);
    }
    lp->solved = 0;
    return;
  }
  /* GLPK's basis is set again only if the look moved it (a look's solve rarely reaches GLPK) */
  if (memcmp(lp->stat, lp->bstat, sizeof(int) * (size_t)(3 * lp->m + lp->n)) == 0) return;
  for (int k = 0; k < lp->m; k++) glp_set_row_stat(lp->P, 1 + k, lp->stat[k]);
  for (int j = 0; j < lp->n + 2 * lp->m; j++) glp_set_col_stat(lp->P, 1 + j, lp->stat[lp->m + j]);
  sync_basis(lp);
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
