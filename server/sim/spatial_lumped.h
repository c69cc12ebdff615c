/* Lumped-mass cables in the spatial closed loop (issue 22): MoorDyn's lines (model/lumped.h)
 * integrated with the bodies. Their interior nodes' positions and velocities are states of
 * IDA (after the bodies' and the winches'), node k of line c at y[off[c] + 6 (k - 1)]: r, then
 * v. Rows: r' - v = 0 and m v' - f = 0. The end nodes ride their points: the line acts on the
 * body at B with f_N - m_N a_B and on an anchor body at A with f_0 - m_0 a_A (their half masses'
 * weight and inertia, docs/model.md "Lumped-mass cables"). The body rows of the rigid cables come
 * from the plant robot (every catenary and lumped cable massless at zero tension). Prefix slump_. */
#ifndef MMSIM_SPATIAL_LUMPED_H
#define MMSIM_SPATIAL_LUMPED_H

#include "model/lumped.h"
#include "sim/disturbance.h"
#include "sim/wind.h"

/* interior nodes of all lines of one robot, at most */
#define SLUMP_MAX_NODES 2048

typedef struct SpatialLumped {
  int n;                               /* lumped cables; 0: none (nothing here is used) */
  int cab[ROBOT_MAX_CABLES];           /* their cable indices */
  int off[ROBOT_MAX_CABLES];           /* the offset of line c's node states in y */
  LumpedLine line[ROBOT_MAX_CABLES];
  int nstate;                          /* 6 x the interior nodes of all lines */
  Robot plant;                         /* the robot with its catenary and lumped cables massless */
  /* of the last slump_rows (per line): */
  double l0[ROBOT_MAX_CABLES];         /* unstretched segment length (m) */
  double FA[ROBOT_MAX_CABLES][3], FB[ROBOT_MAX_CABLES][3];   /* f_0, f_N: the line's forces on its end nodes (N) */
  double TA[ROBOT_MAX_CABLES], TB[ROBOT_MAX_CABLES];         /* first and last segments' tensions (N) */
  int relax_fail;                      /* 1 + the line (cable index) whose relaxation failed */
  int ends_only;                       /* 1: slump_rows fills only the rows of nodes 1 and N - 1 (and
                                          the end forces), all the Jacobian's body columns keep */
  int starting;                        /* 1 while the start looks for its equilibrium: a line then
                                          holds at least floor (below, a winch pays out freely) */
  double floor[ROBOT_MAX_CABLES];      /* 1.5 x the catenary's least tension T_min of a line asked
                                          for less at the start, else 0 (N) */
} SpatialLumped;

/* -1 with a message naming the field when the robot has more nodes than SLUMP_MAX_NODES. */
int slump_init(SpatialLumped *s, const Robot *r, int y0, char *err, size_t errlen);

/* The node rows res[off..] at (y, ydot) for the kinematics and velocities of d (the ends) and
 * the winch tensions tau; the wind of dist at the nodes, w its time terms (wind_at; NULL: no
 * wind). Fills l0, FA, FB, TA, TB. 1 if a value is not finite. */
int slump_rows(SpatialLumped *s, const SpatialData *d, const double *tau, const Disturbance *dist, int n_dist,
               const WindAt *w, const double *y, const double *ydot, double *res);

/* What slump_rows fills (l0, FA, FB, TA, TB), from the ends of each line alone (lumped_ends). */
void slump_ends(SpatialLumped *s, const SpatialData *d, const double *tau, const Disturbance *dist, int n_dist,
                const WindAt *w, const double *y);

/* res (6 n_bodies, the residual's sign) -= the wrenches of FA, FB, with inertia minus the end
 * masses' m a (d's aA, aB: spatial_residual on the plant computed them). */
void slump_wrench(const SpatialLumped *s, const SpatialData *d, int inertia, const Robot *r, double *res);

/* The end nodes' half masses in M (row-major n x n, n = 6 n_bodies) and h (the parts of their
 * inertia free of a, alpha): for consistent accelerations. Needs d's kinematics and velocities
 * and l0 of a slump_rows. */
void slump_mass_bias(const SpatialLumped *s, const Robot *r, const SpatialData *d, double *M, double *h);

/* ydot of the nodes consistent with y (r' = v, v' = f / m), and what slump_rows fills (l0, FA,
 * FB, TA, TB) from the same forces: 1 if a value is not finite. */
int slump_node_rates(SpatialLumped *s, const SpatialData *d, const double *tau, const Disturbance *dist,
                      int n_dist, const WindAt *w, const double *y, double *ydot);

/* Every line at rest for the ends of d and the tensions tau, in the wind at t: from the
 * catenary of its weight plus the wind's normal load (wind_cable_load) at that tension, the
 * lumped line's own rest by shooting (lumped_rest; the winds at the nodes found); velocities 0.
 * Always from the catenary, never from the last nodes: the result is a function of the ends and
 * tensions alone. A tension below 1.5 times the catenary's least one of that geometry (a slack
 * line, which would pay out for ever) is held at 1.5 T_min while s->starting (floor; T_min itself
 * is the fold of tension against length, where a line has no rest nearby at lower tension).
 * -1 when a line found no rest (relax_fail names it). */
int slump_relax(SpatialLumped *s, const Robot *r, const SpatialData *d, const double *tau, const Disturbance *dist,
                int n_dist, double t, double *y);

/* The nodes of line c (cable index i) into pts[0..N] (world, m). */
void slump_nodes(const SpatialLumped *s, const SpatialData *d, int c, const double *y, double (*pts)[3]);

#endif
