/* The wrench a robot's cables deliver at rest under winch tensions tau, each cable by its own
 * model (issues 23 and 24: "the tensions tau at the winches that deliver the wanted wrench
 * through the catenary end forces"), in the controller's sign: the rigid model's -W tau, so that
 * for a robot of rigid cables it is exactly -W tau. A catenary cable contributes the wrenches of
 * its end forces F_B (on the body) and F_A (on an anchor body) plus its weight as the rigid model
 * counts it in the static load (spatial_static_load's split of rho L g between the ends): so the
 * robot is at rest where static load = delivered wrench, for every cable model. Math only: no
 * I/O, no globals, no allocation. Prefix cdeliver_. */
#ifndef MMSIM_CABLE_DELIVER_H
#define MMSIM_CABLE_DELIVER_H

#include "model/catenary.h"
#include "model/spatial.h"

/* dF_A/dtau, dF_B/dtau of a catenary solution at a fixed chord (N/N, world): with the closure's
 * d(x, z)/d(H, V_A) = flex, d(x, z)/dL0 = (H, V_B) (1/T_B + 1/EA) and T_A = tau,
 * [flex c; (H, V_A)/T_A 0] d(H, V_A, L0) = (0, 0, dtau) (Irvine 1981, Eqs. 2.23-2.24
 * differentiated); zero for a slack cable (it stays at its T_min configuration). */
void cdeliver_catenary_dtau(const CatenarySol *c, const double ex[3], const double ez[3], double dFA[3],
                            double dFB[3]);

/* wrench (n = 6 n_bodies rows) delivered at d (spatial_kinematics done) under tau; W is
 * spatial_wrench_matrix at d (row-major n x n_cables). sol gets the catenaries' solutions,
 * started from warm moved along its tension rates to tau at its chord (a Newton iterate's; NULL:
 * cold, a function of the state alone; must not alias sol). D (may be
 * NULL) gets d wrench / d tau, row-major n x n_cables (-W's columns for the rigid cables).
 * 0 ok; -1 when a catenary did not solve (its index in *bad). */
int cdeliver_wrench(const Robot *r, const SpatialData *d, const double *W, const double *tau, const CatenarySol *warm,
                    CatenarySol *sol, double *wrench, double *D, int *bad);

/* t_min[i]: the least winch tension that holds catenary cable i at d (catenary.h's T_min, from a
 * slack solve; 0 for a weightless one), 0 for the other cables. 0 ok; -1 (its index in *bad). */
int cdeliver_tmin(const Robot *r, const SpatialData *d, double *t_min, int *bad);

#endif
