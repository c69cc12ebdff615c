/* MoorDyn's lumped-mass line (Hall & Goupee, Ocean Eng. 104, 2015; FloatingArrayDesign/MoorDyn
 * source/Line.cpp) for a cable with "model": "lumped" (issue 22, docs/model.md "Lumped-mass
 * cables"). N equal segments of unstretched length l0, N + 1 nodes r_0 = A (the winch) .. r_N = B.
 * Node masses rho l0 (the end nodes rho l0 / 2: they ride the winch and the attached body).
 * Segment k (nodes k, k+1), length l, unit q, strain e = l / l0 - 1, strain rate
 *   e' = l' / l0 - l l0' / l0^2  (l' = q.(v_k+1 - v_k); MoorDyn's l' / l0 when l0 is constant)
 * carries the tension T = max(0, EA e + BA e') while l > l0 and 0 when slack: a segment never
 * pushes. BA = zeta l0 sqrt(EA rho) (MoorDyn's damping ratio input). The force-controlled winch
 * sets l0 so that the first segment's elastic tension is tau: l0 = l_1 EA / (EA + tau) for every
 * segment (MoorDyn's unstretched-length update, all rescaled together); tau <= 0 pays out freely
 * (l0 = l_1). Weight m g at each node; drag of the relative flow u = U - v split along the node's
 * tangent (the unit of r_k+1 - r_k-1, the segment's at the ends): 1/2 rho_air d ell C_dn |u_n| u_n
 * + 1/2 rho_air pi d ell C_dt |u_t| u_t, ell the half lengths of the node's segments.
 * Pure math: no I/O, no globals, no allocation. Prefix lumped_. */
#ifndef MMSIM_LUMPED_H
#define MMSIM_LUMPED_H

#include "model/spatial.h"

#define LUMPED_MIN_SEG 2
#define LUMPED_MAX_SEG 200

/* The constants of one line. */
typedef struct LumpedLine {
  int n;                    /* segments N */
  double EA, rho, zeta;     /* N, kg/m, damping ratio */
  double dia, cdn, cdt;     /* m, drag coefficients */
  double rho_air;           /* kg/m^3 */
  double g[3];              /* m/s^2 */
} LumpedLine;

/* The line of cable i of robot r (its EA, density, segments, damping_ratio, diameter, drag
 * coefficients, the robot's air density and gravity). */
void lumped_line(const Robot *r, int i, LumpedLine *ln);

/* The winch law: l0 and dl0/dt from the first segment (r0, v0 the winch point, r1, v1 node 1). */
void lumped_winch(const LumpedLine *ln, const double r0[3], const double r1[3], const double v0[3],
                  const double v1[3], double tau, double *l0, double *l0d);

/* The mass of node k (0..N) for segments of unstretched length l0. */
double lumped_node_mass(const LumpedLine *ln, double l0, int k);

/* The forces on the N + 1 nodes (segments, weight, drag) at positions r and velocities v for
 * unstretched segments l0 changing at l0d; U the wind at the nodes (NULL: still air). f[0] and
 * f[N] are the forces on the end nodes (the winch's and the body's share: the force the line puts
 * on A is f[0], on B is f[N], their masses' inertia apart). T (may be NULL) gets the N tensions. */
void lumped_forces_l0(const LumpedLine *ln, const double (*r)[3], const double (*v)[3],
                      const double (*U)[3], double l0, double l0d, double (*f)[3], double *T);

/* lumped_forces_l0 on the nodes k0..k1 alone (0 <= k0 <= k1 <= N): f[k0..k1] and the tensions
 * T[k0 - 1 .. k1] of the segments they touch (those that exist), the same values to the bit, from
 * the nodes k0 - 1 .. k1 + 1 of r, v, U. */
void lumped_forces_range(const LumpedLine *ln, const double (*r)[3], const double (*v)[3], const double (*U)[3],
                         double l0, double l0d, int k0, int k1, double (*f)[3], double *T);

/* lumped_forces_l0 with the winch's l0 for tension tau; returns l0, *l0d (may be NULL) its rate. */
double lumped_forces(const LumpedLine *ln, const double (*r)[3], const double (*v)[3],
                     const double (*U)[3], double tau, double (*f)[3], double *T, double *l0d);

/* What lumped_forces gives at the ends, in O(1): returns l0; FA = f[0], FB = f[N] and the first
 * and last segments' tensions TA, TB, the same values to the bit. U (NULL: still air) holds the
 * wind at node 0 and at node N (U[0], U[1]). */
double lumped_ends(const LumpedLine *ln, const double (*r)[3], const double (*v)[3], const double (*U)[3],
                   double tau, double FA[3], double FB[3], double *TA, double *TB);

/* The line at rest: the interior nodes r[1..N-1] (a first guess on entry, e.g. the catenary's)
 * moved to where their forces vanish, r[0] and r[N] fixed, winch tension tau > 0, wind U at the
 * nodes (NULL: none; the nodes are at rest, so u = U). A damped Newton with a block-tridiagonal
 * Jacobian by 3-coloured central differences and the winch's l0 as a rank-one term (Sherman–Morrison).
 * Stops when every node force is <= ftol (N). 0 ok (*iters may be NULL), -1 no convergence. */
int lumped_relax(const LumpedLine *ln, double (*r)[3], const double (*U)[3], double tau, double ftol,
                 int *iters);

/* The lumped line at rest between r[0] = A and r[N] = B for winch tension tau > 0 at A in the
 * wind U at the nodes (NULL: none), by shooting along the line: segment k carries the tension
 * vector P_k = P_0 - sum_{j=1..k} F_j (each interior node j balances its two segments and its
 * load F_j: weight rho l0 g, drag), the winch law makes |P_0| = tau and the segments, each
 * l0 (1 + |P_k| / EA) long, must close from A to B. Newton on (P_0, l0), from P0 and l0 (e.g. the
 * catenary's end force at A and L0 / N) with the drag of the shape in r (interior nodes: a first
 * guess, e.g. the catenary's points) held, then again with the drag of the new shape, until every
 * node force is <= ftol (N); where a pass gains less than half (the shooting's rounding, summed
 * along a line of many short segments) lumped_relax finishes from there. Without wind the first
 * pass is exact: Irvine's catenary as the line lumps it. Every segment is taut by construction, and every pass is a 4-unknown Newton: unlike
 * a Newton on the nodes, it is not thrown by the line's axial stiffness against its small
 * transverse one, nor by slack segments in the guess (the catenary's points near its fold have
 * chords shorter than l0). 0 ok (*iters, may be NULL: the passes), -1 no convergence. */
int lumped_rest(const LumpedLine *ln, double (*r)[3], const double (*U)[3], double tau, const double P0[3],
                double l0, double ftol, int *iters);

/* Step bounds of an explicit integrator on this line (reported, mmsim integrates implicitly):
 * *cfl = pi l0 / sqrt(EA / rho), MoorDyn's; the return value is the largest step with which
 * MoorDyn's RK2 (Heun) is stable on the stiffest axial mode with its damping: w = 2 c / l0
 * (c = sqrt(EA / rho)), damping ratio zeta (the segment damping BA e' is BA / EA times the
 * stiffness, so the highest mode gets exactly zeta), lambda = w (-zeta +- sqrt(zeta^2 - 1)),
 * |1 + h lambda + (h lambda)^2 / 2| <= 1. zeta = 1 gives l0 / c, pi times below MoorDyn's. */
double lumped_step_bound(const LumpedLine *ln, double l0, double *cfl);
/* The same for the order-2 or order-4 explicit Runge-Kutta method (order 2 or 4). */
double lumped_step_bound_rk(const LumpedLine *ln, double l0, int order, double *cfl);
/* The largest step h with |R(h lambda)| <= 1 for both roots of lambda^2 + 2 zeta w lambda + w^2
 * (w > 0, zeta >= 0), R the stability polynomial of the order-2 or order-4 explicit Runge-Kutta
 * method; by bisection. A real rate -a is w = a, zeta = 1. 0 when no step is stable (rk2 on an
 * undamped oscillator). */
double lumped_rk_step(double w, double zeta, int order);

/* The largest distance of the nodes r[0..N] from the chord r[0] -> r[N] (m). */
double lumped_sag(int n, const double (*r)[3]);

#endif
