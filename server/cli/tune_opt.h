/* The optimizer of `mmsim tune`: NLopt 2.7 (libnlopt-dev) behind one call, the only file that
 * includes nlopt.h. Minimizes f over the unit box [0, 1]^n from x0 with at most max_evals
 * evaluations; NLopt's own random numbers (crs2) are seeded with seed first, so a start is the
 * same sequence of evaluations wherever and whenever it runs. Prefix topt_. */
#ifndef MMSIM_TUNE_OPT_H
#define MMSIM_TUNE_OPT_H

#include <stdint.h>
#include "codec/tune.h"

/* the score of the point x (n numbers in [0, 1]); lower is better */
typedef double (*ToptFn)(int n, const double *x, void *user);

/* 0 when NLopt stopped normally (budget, tolerance), -1 when it failed (the evaluations made
 * until then stand). *evals: how many calls of f were made. */
int topt_minimize(TuneAlgorithm a, int n, const double *x0, long max_evals, uint64_t seed, ToptFn f, void *user,
                  long *evals);

#endif
