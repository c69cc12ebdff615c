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

/* The cable's plane: e_x, e_z for cable i at d's kinematics. */
void spatial_cat_frame(const Robot *r, const SpatialData *d, int i, double ex[3], double ez[3]);

#endif
