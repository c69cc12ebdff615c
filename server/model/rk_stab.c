/* Linear stability of the explicit Runge-Kutta methods (rk_stab.h). */
#include "model/rk_stab.h"

#include <math.h>

#define RK_STAB_SCAN 512   /* points of the bracketing scan along the ray */

/* Hairer & Wanner II, IV.2: R(x) = sum_{j <= p} x^j / j! for an explicit p-stage method of order p <= 4 */
double complex rk_stab_poly(double complex x, int order) {
  double complex r = 1.0 + x + 0.5 * x * x;
  return order == 4 ? r + x * x * x / 6.0 + x * x * x * x / 24.0 : r;
}

double rk_stab_step(double re, double im, int order) {
  double mod = hypot(re, im);
  if (mod == 0.0) return INFINITY;
  /* R(x) = e^x + O(x^{p+1}): |R| > 1 on short steps when re > 0; and rk2's region meets the
   * imaginary axis at 0 alone (|R(iy)|^2 = 1 + y^4/4, below rounding for y < 2e-4) */
  if (re > 0.0 || (order == 2 && re == 0.0)) return 0.0;
  double complex lam = re + I * im;
  double dh = 4.0 / mod / RK_STAB_SCAN, lo = 0.0, hi = 0.0;
  for (int k = 1; k <= RK_STAB_SCAN && hi == 0.0; k++)
    if (cabs(rk_stab_poly(k * dh * lam, order)) > 1.0) lo = (k - 1) * dh, hi = k * dh;
  if (hi == 0.0) return 4.0 / mod;   /* not reached for orders 2 and 4: |R(x)| > 1 at |x| = 4 */
  for (int it = 0; it < 80; it++) {
    double hm = 0.5 * (lo + hi);
    if (cabs(rk_stab_poly(hm * lam, order)) <= 1.0) lo = hm;
    else hi = hm;
  }
  return lo;
}
