/* Tension-feasible redundancy resolution for any number of cables as a linear program (GLPK):
 * the tensions tau with W tau = b lie in a polytope of dimension n - rank W, not on an interval,
 * so the planar resolver's interval does not carry over. Solve
 *   minimize   sum_i weight_i tau_i + K sum_k (s+_k + s-_k)
 *   subject to W tau + s+ - s- = b,  lo <= tau <= hi,  s+, s- >= 0
 * with the simplex method, warm-started from the previous basis (its factorization computed afresh
 * each time, so that a solve depends on the basis and the data only, not on how GLPK's updated
 * factors got there). The slacks make the LP always
 * solvable: when no tension in bounds gives b exactly, it returns the tensions of least weighted
 * wrench error and says so. Prefix tlp_. */
#ifndef MMSIM_TENSION_LP_H
#define MMSIM_TENSION_LP_H

typedef struct TensionLP TensionLP;

/* An LP for m wrench rows and n cables; NULL if out of memory. */
TensionLP *tlp_create(int m, int n);
void tlp_destroy(TensionLP *lp);   /* NULL-safe */

/* W row-major m x n, b (m), bounds lo, hi (n, lo < hi), objective weights (n, > 0: the
 * resolvers give 1 / (tau_max,i - tau_min,i) of each cable's own limits). Writes tau (n). Returns 0 if W tau = b
 * holds in bounds (to 1e-6 relative), 1 if not (tau then minimizes the weighted wrench error),
 * -1 if GLPK failed, or took more than 10000 pivots (a degenerate LP that cycles; tau untouched).
 * GLPK allocates inside the simplex. */
int tlp_solve(TensionLP *lp, const double *W, const double *b, const double *lo, const double *hi, const double *weight,
              double *tau);

/* Keep the basis (tlp_save_basis) and go back to it (tlp_restore_basis): a solve in between, a
 * look at another state, then leaves the next solve where it would have been without it. */
void tlp_save_basis(TensionLP *lp);
void tlp_restore_basis(TensionLP *lp);

#endif
