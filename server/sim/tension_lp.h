/* Tension-feasible redundancy resolution for any number of cables as a linear program (GLPK):
 * the tensions tau with W tau = b lie in a polytope of dimension n - rank W, not on an interval,
 * so the planar resolver's interval does not carry over. Solve
 *   minimize   sum_i weight_i tau_i + K sum_k (s+_k + s-_k)
 *   subject to W tau + s+ - s- = b,  lo <= tau <= hi,  s+, s- >= 0
 * with the simplex method, warm-started from the previous basis (its factorization computed afresh
 * each time, so that a solve depends on the basis and the data only, not on how GLPK's updated
 * factors got there). When that basis is still optimal for the new data (nearly every solve of a
 * run: W and b move a little), the simplex would stop at it without a pivot; tlp_solve checks
 * this itself, on a dense LU of the basis, and gives that basis's tensions without calling
 * GLPK. The slacks make the LP always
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

/* What the solves since tlp_create took: all solves, those that went to GLPK's simplex (the rest
 * found the last optimal basis still optimal), and the simplex's pivots. */
typedef struct TlpCounts {
  long solves, simplex, pivots;
} TlpCounts;
TlpCounts tlp_counts(const TensionLP *lp);

/* Keep the basis (tlp_save_basis) and go back to it (tlp_restore_basis): a solve in between, a
 * look at another state, then leaves the next solve where it would have been without it. */
void tlp_save_basis(TensionLP *lp);
void tlp_restore_basis(TensionLP *lp);

/* The LP stage by stage, as the robot's structure allows (the paper's macro-micro coupling,
 * section 4: the micro stage's cables act on the macro stage as known loads). Each row and each
 * cable belongs to a stage 0..S-1 (row_stage, col_stage: a body's wrench rows and the cables
 * that carry it), and a cable of stage j acts only on the rows of j and of stages before it (its
 * anchor is an earlier body or the ground). Then the last stage's rows are solved by its own
 * cables alone, and each stage before by its own cables with the later stages' tensions as
 * known loads. Where the whole wrench is feasible this may choose other tensions than the one
 * LP (which lets a later stage's cables help an earlier stage); where it is not, a stage whose
 * own wrench is feasible gets it exactly and only the infeasible stages carry a wrench error,
 * where the one LP spreads it over the rows at its least cost. Prefix tlp_stages_. */
typedef struct TensionStages TensionStages;

/* m rows, n cables; NULL with fewer than two stages or out of memory. */
TensionStages *tlp_stages_create(int m, int n, const int *row_stage, const int *col_stage);
void tlp_stages_destroy(TensionStages *st);   /* NULL-safe */

/* As tlp_solve, over the stages: 0 if every stage is feasible, 1 if some stage is not (each
 * infeasible stage at its least weighted error), -1 if a stage's LP failed. */
int tlp_stages_solve(TensionStages *st, const double *W, const double *b, const double *lo, const double *hi,
                     const double *weight, double *tau);
void tlp_stages_save_basis(TensionStages *st);
void tlp_stages_restore_basis(TensionStages *st);

#endif
