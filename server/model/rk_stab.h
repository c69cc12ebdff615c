/* The linear stability of the order-2 (explicit midpoint) and order-4 (classical) explicit
 * Runge-Kutta methods: y' = lambda y advances by y_{k+1} = R(h lambda) y_k (Hairer & Wanner II,
 * IV.2). Pure math, no allocation. */
#ifndef MMSIM_MODEL_RK_STAB_H
#define MMSIM_MODEL_RK_STAB_H

#include <complex.h>

/* R(x): 1 + x + x^2/2, and + x^3/6 + x^4/24 for order 4. */
double complex rk_stab_poly(double complex x, int order);

/* The largest h with |R(h' lambda)| <= 1 for every h' in [0, h], lambda = re + i im: the first
 * crossing of the boundary on the ray h lambda, bracketed by a scan of [0, 4 / |lambda|] (both
 * regions lie within |x| < 3) and found by bisection. INFINITY for lambda = 0; 0 when no step
 * is stable (re > 0, or rk2 on the imaginary axis: |R(iy)|^2 = 1 + y^4/4). */
double rk_stab_step(double re, double im, int order);

#endif
