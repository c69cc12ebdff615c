/* The stability bound of rk2/rk4 on the closed loop at its start (spatial_sim_impl.h, docs/sim.md
 * "Fixed-step explicit integration"): the loop linearized at rest at the start state
 * (ssim_linearize, what `mmsim run --eigen` shows: z' = A z), A's eigenvalues by LAPACK dgeev,
 * and per eigenvalue the largest step with |R(h lambda)| <= 1 (rk_stab_step; Hairer & Wanner II,
 * IV.2); the smallest is the bound. */
#include "sim/spatial_sim_impl.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "model/rk_stab.h"

/* a real part within this fraction of the largest modulus is taken as 0: the finite differences
 * of ssim_linearize leave about 1e-10 on an undamped or free mode */
#define LOOP_RE_ZERO 1e-8

int ssim_rk_loop_bound(const SpatialDef *def, int order, double *bound, double lam[2], char *err, size_t errlen) {
  SsimLinear *lin = malloc(sizeof *lin);
  double *a = malloc(sizeof(double) * 3 * SSIM_LIN_MAX * SSIM_LIN_MAX), vl[1], vr[1];
  int rc = -1;
  if (!lin || !a) {
    snprintf(err, errlen, "out of memory");
    goto done;
  }
  if (ssim_linearize(def, lin, err, errlen)) goto done;
  int m = 2 * lin->n_dof + lin->n_winch;
  double *re = a + m * m, *im = re + m, big = 0.0;
  for (int i = 0; i < m; i++)
    for (int j = 0; j < m; j++) a[i + m * j] = lin->A[m * i + j];   /* column-major */
  if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', m, a, m, re, im, vl, 1, vr, 1) != 0) {
    snprintf(err, errlen, "solver.dt: 0 (automatic): the eigenvalues of the closed loop at the start were not found (dgeev)");
    goto done;
  }
  for (int i = 0; i < m; i++) big = fmax(big, hypot(re[i], im[i]));
  *bound = INFINITY;
  lam[0] = lam[1] = 0.0;
  for (int i = 0; i < m; i++) {
    double r = fabs(re[i]) <= LOOP_RE_ZERO * big ? 0.0 : re[i], h = rk_stab_step(r, im[i], order);
    if (h < *bound || (h == *bound && r > lam[0])) {
      *bound = h;
      lam[0] = r;
      lam[1] = fabs(im[i]);
    }
  }
  rc = 0;
done:
  free(lin);
  free(a);
  return rc;
}
