/* Catenary cables in the spatial model (issue 21): the cables of a robot with "model":
 * "catenary" act on their bodies through Irvine's end forces (model/catenary.h) instead of the
 * rigid rod's law; the body equations keep their form, r = M a + h - sum of the wrenches of F_B
 * (and F_A on a body anchor) - loads - F_ext, with the rod terms of spatial_dyn.c for the rigid
 * cables only. The "plant" robot is the robot with every catenary cable a massless rod, so that
 * spatial_residual and spatial_mass_bias on it, with zero tension on those cables, give exactly
 * the rigid cables' terms. Math only: no I/O, no globals, no allocation. Prefix spatial_cat_. */
#ifndef MMSIM_SPATIAL_CAT_H
#define MMSIM_SPATIAL_CAT_H

#include "model/catenary.h"
#include "model/spatial.h"

/* The number of catenary cables of r. */
int spatial_cat_count(const Robot *r);

/* plant = r with every catenary cable massless (its rod terms vanish at zero tension). */
void spatial_cat_plant(const Robot *r, Robot *plant);

/* tau_plant = tau with 0 on the catenary cables (n_cables entries). */
void spatial_cat_rigid_tau(const Robot *r, const double *tau, double *tau_plant);

/* Solve every catenary cable i at the kinematics of d (spatial_kinematics done) for the tension
 * tau[i] at its winch (a push, tau < 0, is a slack cable at T_min); sol[i] for those cables (the
 * others untouched). warm: the previous solutions or NULL (a cold start from the chord: the
 * result is then a function of the state alone). 0 ok; -1 when a cable did not solve, with its
 * index in *bad. *iters (may be NULL) gets the largest Newton count of the cables. */
int spatial_cat_solve(const Robot *r, const SpatialData *d, const double *tau, const CatenarySol *warm,
                      CatenarySol *sol, int *bad, int *iters);

/* spatial_cat_solve and spatial_cat_wrench with a uniform load per unstretched length q[i] (N/m,
 * world) on catenary cable i in place of its weight rho g: a wind's normal drag plus the weight
 * (FRyDoM's vector catenary, issue 22). The cable lies in the plane of its chord and q, with
 * w = |q| and e_z = -q / |q|. q NULL: the weight (the functions without _q, bit for bit). */
int spatial_cat_solve_q(const Robot *r, const SpatialData *d, const double (*q)[3], const double *tau,
                        const CatenarySol *warm, CatenarySol *sol, int *bad, int *iters);
void spatial_cat_wrench_q(const Robot *r, const SpatialData *d, const double (*q)[3], const CatenarySol *sol,
                          double *res);

/* res (6 n_bodies rows, sign of the residual) -= the wrenches about the CoMs of F_B on each
 * catenary cable's body and of F_A on its anchor body (none for the ground). */
void spatial_cat_wrench(const Robot *r, const SpatialData *d, const CatenarySol *sol, double *res);

/* The catenaries' part of the Jacobian of the residual's body rows with respect to the poses,
 * at fixed tensions: J (row-major n x n, n = 6 n_bodies) += d(-wrenches)/d(dp, dtheta) per body,
 * dtheta a world-frame rotation vector at the CoM. From catenary_stiffness_tau (K_B at fixed
 * tension and dL0/dB) and the moment arms; for IDA's Jacobian or a stiffness study
 * (K = -J). Needs d's kinematics and the solutions of spatial_cat_solve. */
void spatial_cat_jacobian(const Robot *r, const SpatialData *d, const CatenarySol *sol, double *J);

/* A catenary cable's end forces linearised about a solution, as functions of the chord d = B - A
 * and the winch's tension T (>= 0; a push is T = 0): F = F0 + K (d - d0) + g (T - T0) at B and at
 * A, K from catenary_stiffness_tau (K_A = -K_B - w e_z dL0/dd^T) and g from catenary_tension_rate.
 * Exact to first order in the poses of both ends and in T; for IDA's Jacobian (issue 21). A cable
 * slack at the solution is linearised as its T_min configuration (K its rates with the chord,
 * g = 0: no tension below T_min moves it). */
typedef struct SpatialCatLin {
  double d0[3], T0;               /* m, N */
  double F_B[3], F_A[3];          /* N, at (d0, T0) */
  double K_B[9], K_A[9];          /* N/m, row-major */
  double g_B[3], g_A[3];          /* N/N */
} SpatialCatLin;

/* lin[i] for every catenary cable i at d's kinematics, the solutions sol for the tensions tau and
 * the loads q (as spatial_cat_solve_q; NULL: the weight). */
void spatial_cat_linearize_q(const Robot *r, const SpatialData *d, const double (*q)[3], const CatenarySol *sol,
                             const double *tau, SpatialCatLin *lin);

/* res -= the wrenches of the linearised end forces of lin at d's kinematics (its moment arms) and
 * the tensions tau. */
void spatial_cat_wrench_lin(const Robot *r, const SpatialData *d, const SpatialCatLin *lin, const double *tau,
                            double *res);

/* The cable's plane: e_x, e_z for cable i at d's kinematics. */
void spatial_cat_frame(const Robot *r, const SpatialData *d, int i, double ex[3], double ez[3]);

#endif
