/* NLopt behind topt_minimize (tune_opt.h): BOBYQA (Powell 2009), Sbplx (Rowan's subplex),
 * COBYLA (Powell 1994), DIRECT-L (Gablonsky & Kelley 2001), CRS2 with local mutation (Kaelo &
 * Ali 2006), all on the unit box; constraints reach them as penalties in the score. */
#include "cli/tune_opt.h"

#include <nlopt.h>

typedef struct Wrap {
  ToptFn f;
  void *user;
  long evals;
} Wrap;

static double call(unsigned n, const double *x, double *grad, void *data) {
  Wrap *w = data;
  (void)grad;   /* derivative-free algorithms only */
  w->evals++;
  return w->f((int)n, x, w->user);
}

int topt_minimize(TuneAlgorithm a, int n, const double *x0, long max_evals, uint64_t seed, ToptFn f, void *user,
                  long *evals) {
  static const nlopt_algorithm algs[] = {NLOPT_LN_BOBYQA, NLOPT_LN_SBPLX, NLOPT_LN_COBYLA, NLOPT_GN_DIRECT_L,
                                         NLOPT_GN_CRS2_LM};
  Wrap w = {f, user, 0};
  double x[TUNE_MAX_PARAMS], lo[TUNE_MAX_PARAMS], hi[TUNE_MAX_PARAMS], fx;
  nlopt_opt o = nlopt_create(algs[a], (unsigned)n);
  if (!o) return -1;
  for (int i = 0; i < n; i++) {
    lo[i] = 0;
    hi[i] = 1;
    x[i] = x0[i];
  }
  nlopt_srand((unsigned long)seed);
  int ok = nlopt_set_lower_bounds(o, lo) > 0 && nlopt_set_upper_bounds(o, hi) > 0 &&
           nlopt_set_min_objective(o, call, &w) > 0 && nlopt_set_maxeval(o, (int)max_evals) > 0 &&
           nlopt_set_xtol_abs1(o, 1e-6) > 0 && nlopt_set_initial_step1(o, 0.1) > 0;
  nlopt_result r = ok ? nlopt_optimize(o, x, &fx) : NLOPT_FAILURE;
  nlopt_destroy(o);
  *evals = w.evals;
  return r > 0 || r == NLOPT_ROUNDOFF_LIMITED ? 0 : -1;
}
