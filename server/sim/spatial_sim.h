/* The closed loop of a spatial robot (a dim-3 robot file): SUNDIALS IDA on the implicit
 * equations of motion of server/model/spatial.h with quaternion rows, PD control per stage on
 * position and on the rotation-vector error, a static-load feedforward, tensions by the
 * pseudo-inverse of W clipped to the limits (the paper's scheme) or by the tension LP
 * (sim/tension_lp.h), and disturbances. docs/sim.md, "Spatial runs". Prefix ssim_. */
#ifndef MMSIM_SPATIAL_SIM_H
#define MMSIM_SPATIAL_SIM_H

#include <stddef.h>
#include "model/catenary.h"
#include "model/spatial.h"
#include "sim/sim.h"

/* PD gains of one stage (body): kp, kd along x, y, z (N/m, N*s/m), then about x, y, z
 * (N*m/rad, N*m*s/rad), world frame. */
typedef struct SpatialGains {
  double kp[6], kd[6];
} SpatialGains;

/* The control law (docs/sim.md, "Control laws"): pd, today's PD per body plus the static-load
 * feedforward; pd_ff, PD plus the inverse-dynamics feedforward M(q_d) a_d + h(q_d, v_d);
 * ctc, computed torque M(q) (a_d + K_D e' + K_P e) + h(q, v) with K_P = omega_n^2 and
 * K_D = 2 zeta omega_n per body and axis (x, y, z, about x, y, z). */
typedef enum SpatialLaw { SPATIAL_LAW_PD = 0, SPATIAL_LAW_PD_FF, SPATIAL_LAW_CTC } SpatialLaw;
/* The cables the tension distribution assumes (issue 23): rigid, the straight rods of W (the
 * default); robot, each cable by its own model (catenaries: the tensions whose end forces deliver
 * the wrench, sim/spatial_ctrl.c). The same for a robot of rigid cables. */
typedef enum SpatialCableModel { SPATIAL_CABLES_RIGID = 0, SPATIAL_CABLES_ROBOT } SpatialCableModel;
typedef struct SpatialController {
  SpatialLaw law;
  SpatialCableModel cable_model;
  double omega_n[ROBOT_MAX_BODIES][6];        /* rad/s, ctc only */
  double zeta[ROBOT_MAX_BODIES][6];           /* 1, ctc only */
} SpatialController;

/* Desired motion (docs/scenario.md, "Trajectory"): timed waypoints, each with the pose of every
 * body, p (m, world) and rot, the world-frame rotation vector (rad) of the orientation
 * exp(rot) q0 from the body's home orientation q0. Between waypoints i and i + 1 each body moves
 * by the planar trajectory's law (sim/trajectory.h, the paper's §5.1), the cubic
 * s = 3u^2 - 2u^3 of u = (t - t_i) / (t_i+1 - t_i), rest to rest: p = p_i + s (p_i+1 - p_i), and
 * the orientation turns about one world axis, exp(s d_i) exp(rot_i) q0, d_i the rotation vector
 * of exp(rot_i+1) exp(rot_i)^-1 (rot_i+1 - rot_i when the two are parallel). Before the first
 * waypoint it holds the first pose, from the last one on the last. */
#define SSIM_MAX_WAYPOINTS TRAJ_MAX_WAYPOINTS
typedef struct SpatialMove {
  int n;                                                /* 1..SSIM_MAX_WAYPOINTS */
  double t[SSIM_MAX_WAYPOINTS];                         /* s, strictly increasing */
  double p[SSIM_MAX_WAYPOINTS][ROBOT_MAX_BODIES][3];    /* m */
  double rot[SSIM_MAX_WAYPOINTS][ROBOT_MAX_BODIES][3];  /* rad, |rot| < pi */
} SpatialMove;

/* The one-segment move of the short form: from (rotation 0) at t = 0 to (to, rot) at T. */
void ssim_move_segment(SpatialMove *mv, int n_bodies, double T, const double (*from)[3], const double (*to)[3],
                       const double (*rot)[3]);
/* 0 if mv is a valid move of robot r (n, times, finite poses, |rot| < pi; a dim-2 robot in
 * z = 0 about z), else -1 and a message naming the field after prefix ("trajectory." or ""). */
int ssim_move_check(const Robot *r, const SpatialMove *mv, const char *prefix, char *err, size_t errlen);

typedef struct SpatialDef {
  char name[64];
  Robot robot;
  SpatialMove move;
  int n_dist;
  Disturbance dist[SIM_MAX_DIST];             /* target: a body index; [fx, fy, mz], or six: the full wrench */
  SpatialGains gains[ROBOT_MAX_BODIES];
  SpatialController ctrl;                     /* zeroed: pd */
  SimResolver resolver;
  double tau_pre[ROBOT_MAX_BODIES];           /* N, the feasible resolver's lower bound for the cables of each body */
  double rtol, atol, max_step;
  long max_steps;
  SimMethod method;                           /* the integrator; rk2, rk4: fixed step dt (s, 0 automatic) */
  double dt;
  double duration, output_rate;               /* s, Hz */
  SimEndMode end_mode;                        /* what a realtime room does at the end of the run */
  double force_limit;                         /* N or N*m, bound on any disturbance a client injects */
} SpatialDef;

/* The state at the current time; borrowed, valid until the next call that changes the sim. */
#define SSIM_LUMP_SHAPE (2048 + 2 * ROBOT_MAX_CABLES)   /* the lumped lines' nodes in a frame, at most */

typedef struct SpatialFrame {
  double t;
  double p[ROBOT_MAX_BODIES][3], q[ROBOT_MAX_BODIES][4];          /* q as integrated (norm drifts) */
  double v[ROBOT_MAX_BODIES][3], w[ROBOT_MAX_BODIES][3];
  double p_des[ROBOT_MAX_BODIES][3], q_des[ROBOT_MAX_BODIES][4];
  double err_pos[ROBOT_MAX_BODIES][3];        /* p_des - p (m) */
  double err_rot[ROBOT_MAX_BODIES][3];        /* rotation vector of q_des (x) q^-1 (rad, world) */
  double A[ROBOT_MAX_CABLES][3], B[ROBOT_MAX_CABLES][3], L[ROBOT_MAX_CABLES];
  double tau[ROBOT_MAX_CABLES], tau_cmd[ROBOT_MAX_CABLES];       /* applied, asked (N) */
  unsigned char saturated[ROBOT_MAX_CABLES], push[ROBOT_MAX_CABLES];
  unsigned char infeasible;                   /* the LP found no tension in bounds */
  unsigned char held;                         /* ctc: the resolver failed, the last feasible tensions held */
  long held_samples;                          /* arrivals (ssim_advance) at which held was set */
  double winch_power_W;                       /* max over the winches of |tau L'| (0 without winches) */
  unsigned char winch_limited;                /* a winch's rate or power limit acts */
  double F_ext[ROBOT_MAX_BODIES][6];          /* disturbances (N, N*m) */
  double quat_drift;                          /* max over bodies of | |q| - 1 | */
  int n_cat;                                  /* catenary cables of the robot (0: none; cat unused) */
  CatenarySol cat[ROBOT_MAX_CABLES];          /* their solutions at this state (the others zero) */
  double cat_load[ROBOT_MAX_CABLES][3];       /* the load each one carries, the "gravity" of its plane
                                                 (catenary_frame): the robot's gravity, or in a wind
                                                 its load per length q (N/m, sim/wind.h) */
  int cat_iterations_max;                     /* the largest Newton count of a catenary solve so far */
  long cat_solves;                            /* residual evaluations that solved the catenaries (since
                                                 the last restart; not the Jacobian's columns, which
                                                 solve only cables slack at its state) */
  int n_lump;                                 /* lumped-mass cables of the robot (0: none; lump_* unused) */
  double lump_L0[ROBOT_MAX_CABLES];           /* their unstretched lengths N l0 (m), the others 0 */
  double lump_TA[ROBOT_MAX_CABLES], lump_TB[ROBOT_MAX_CABLES];   /* first and last segments' tensions (N) */
  double lump_sag[ROBOT_MAX_CABLES];          /* the largest distance of a node from the chord (m) */
  double lump_FB[ROBOT_MAX_CABLES][3];        /* the line's force on B (N, world; its end node's share) */
  int lump_at[ROBOT_MAX_CABLES];              /* where lumped cable i's N + 1 nodes start in lump_shape */
  double lump_shape[SSIM_LUMP_SHAPE][3];      /* the nodes from A to B (m, world) */
  SimStats stats;
  int failed;
} SpatialFrame;

typedef struct SpatialSim SpatialSim;

/* 0 if valid, else -1 and a message naming the field. */
int ssim_check_def(const SpatialDef *def, char *err, size_t errlen);

/* NULL on a bad definition or a solver setup failure, with the reason in err. */
SpatialSim *ssim_create(const SpatialDef *def, char *err, size_t errlen);
void ssim_destroy(SpatialSim *s);              /* NULL-safe */

/* Integrate to t (>= current), stopping at the end of the move and at disturbance breakpoints.
 * 0 ok; -1 on solver failure (the last good state is kept and the frame shows it, ssim_error says
 * why; the sim stays failed until ssim_reset, ssim_restart or a change below). */
int ssim_advance(SpatialSim *s, double t);

/* ssim_advance with a wall-clock budget: IDA is called for at most SSIM_SLICE_STEPS steps at a
 * time, and when CLOCK_MONOTONIC (s) passes deadline before t is reached it returns 1 with the
 * state at the last IDA step (the frame shows it). Calling it again with the same t goes on
 * where it stopped: an advance cut into any number of calls is the same solution, bit for bit,
 * as one call (max_steps counts across the calls). 0 at t, -1 on solver failure. */
#define SSIM_SLICE_STEPS 2     /* a stiff robot with the tension LP takes ~4 ms a step (26 LP solves
                                  for the Jacobian): 20 would overrun a tick's budget tenfold */
int ssim_advance_until(SpatialSim *s, double t, double deadline);

/* The integrator of a sim: its method; with rk2/rk4 the fixed step dt (s), the smallest
 * stability bound (s; 0 when none bounds it) and the cable whose lumped line (bound_winch 0)
 * or winch lag (1) set it (-1: none), or bound_loop 1 when the closed loop set it (an automatic
 * step without lumped cables): at the start (loop_t NaN) or with the last change of gains,
 * controller, resolver or trajectory (at loop_t s, a change at t = 0 too); dt, bound 0 for ida (docs/sim.md, "Fixed-step
 * explicit integration"). */
typedef struct SsimStepInfo {
  SimMethod method;
  double dt, bound, loop_t;
  int bound_cable, bound_winch, bound_loop;
} SsimStepInfo;
void ssim_step_info(const SpatialSim *s, SsimStepInfo *out);

/* Back to t = 0 and the initial state with the definition given to ssim_create (ssim_reset),
 * or keeping the one now in force: gains, resolver and disturbances as changed (ssim_restart).
 * Solver statistics start over. 0 ok, -1 (ssim_error). */
int ssim_reset(SpatialSim *s);
int ssim_restart(SpatialSim *s);

/* Changes from the current time on (these four, a disturbance added, the disturbances cleared);
 * each restarts IDA at the current state and clears a failure. 0 ok; -1 with a message naming
 * the field (nothing changed), or when IDA cannot restart after the check passed (IDAReInit:
 * only on IDA's own memory; ssim_error and err say so; the sim is failed, its setting kept);
 * -2 when the change gives no consistent y' at the last good state (err says so): refused, the
 * sim as it was (its setting, its state, IDA's, a failure and its message). body: 0 ..
 * n_bodies - 1. */
int ssim_set_gains(SpatialSim *s, int body, const SpatialGains *g, char *err, size_t errlen);
int ssim_set_resolver(SpatialSim *s, SimResolver r, char *err, size_t errlen);
int ssim_set_controller(SpatialSim *s, const SpatialController *c, char *err, size_t errlen);
/* the desired motion from now on (absolute times; ssim_move_check without a prefix) */
int ssim_set_trajectory(SpatialSim *s, const SpatialMove *mv, char *err, size_t errlen);
/* 0 if c is a valid law for robot r, else -1 and a message naming the field ("controller.omega_n.LCM"). */
int ssim_check_controller(const Robot *r, const SpatialController *c, char *err, size_t errlen);
int ssim_add_disturbance(SpatialSim *s, const Disturbance *d, char *err, size_t errlen);
int ssim_clear_disturbances(SpatialSim *s, char *err, size_t errlen);
const SpatialFrame *ssim_frame(const SpatialSim *s);
const SpatialDef *ssim_def(const SpatialSim *s);
const char *ssim_error(const SpatialSim *s);

/* With catenary cables the run starts at rest at the closed loop's equilibrium near the desired
 * pose of t = 0 (the controller of that pose and the real cables balance the loads of t = 0):
 * fills each body's distance from the desired pose (m, n_bodies) and the cables' tensions there
 * (N, n_cables) and returns 1; 0 for a robot of rigid cables (it starts on the trajectory). */
int ssim_start_state(const SpatialSim *s, double *offset_m, double *tau);

/* The residual of that equilibrium (at rest, every lumped line held at its start tension): the
 * largest of the bodies' rows (N, N m) and of the lumped lines' node rows (N); 1, or 0 for a robot
 * of rigid cables. */
int ssim_start_residual(const SpatialSim *s, double *bodies, double *nodes);

/* IDA's system (for tests and benches): the state y and y' of the current time into y, yp (may be
 * NULL), returning the state size; the residual F(t, y, y') at any state (0 ok, 1 not admissible,
 * as for IDA); and the Jacobian dF/dy + cj dF/dy' (column-major, size^2) IDA gets: IDA's own
 * difference quotients (step h, error weights ewt), on a robot with catenary cables with every
 * catenary's end forces linearised about the state (K_B at the winch's tension, dF/dT_A) instead
 * of solved again per column, on a rigid 3-D robot with one quaternion column per body from the
 * others (docs/sim.md, "IDA's Jacobian"). ssim_use_jacobian(s, 0) makes IDA difference the
 * residual itself, as it always does for 2-D robots (a no-op there and with lumped cables); 0 ok. */
int ssim_state(const SpatialSim *s, double *y, double *yp);
int ssim_residual(SpatialSim *s, double t, const double *y, const double *yp, double *res);
int ssim_jacobian(SpatialSim *s, double t, const double *y, const double *yp, double cj, double h,
                  const double *ewt, double *J);
int ssim_use_jacobian(SpatialSim *s, int structured);

/* The desired motion of every body at one time (world frame). */
typedef struct SpatialTarget {
  double p[ROBOT_MAX_BODIES][3], q[ROBOT_MAX_BODIES][4];
  double v[ROBOT_MAX_BODIES][3], w[ROBOT_MAX_BODIES][3];
  double a[ROBOT_MAX_BODIES][3], alpha[ROBOT_MAX_BODIES][3];
} SpatialTarget;

/* The desired pose, velocity and acceleration of every body at t. */
void ssim_desired(const SpatialDef *def, double t, SpatialTarget *out);

/* The desired pose of every body at t as waypoint values: p (m) and the world rotation vector
 * from the home orientation (rad), n_bodies each. */
void ssim_move_hold(const SpatialDef *def, double t, double (*p)[3], double (*rot)[3]);

/* The disturbance wrenches at t, 6 per body. */
void ssim_disturbances(const SpatialDef *def, double t, double *F_ext);

/* The closed loop linearized at rest at its start state (t = 0, on the trajectory, no
 * disturbance; spatial_lin.c) by central differences of the run's own equations, so with its
 * law, resolver, cable models (catenaries: their end forces) and winches: z = [x, x', tau_s]
 * with x the robot's degrees of freedom (spatial_dof_rows' order: per body dp and the world
 * rotation vector of q = exp(dtheta) q_0 in 3-D, dx, dy, dphi in 2-D) and tau_s the winches'
 * delivered tensions; z' = A z with A row-major m x m, m = 2 n_dof + n_winch. */
#define SSIM_LIN_MAX (2 * ROBOT_MAX_DOF + ROBOT_MAX_CABLES)
typedef struct SsimLinear {
  int n_dof, n_winch;
  double A[SSIM_LIN_MAX * SSIM_LIN_MAX];
  double mass[ROBOT_MAX_DOF];      /* the mass matrix's diagonal in the rows of x */
  double pose[ROBOT_MAX_DOF];      /* x's positions at the start state (m; rotations 0: about it) */
  int winch_cable[ROBOT_MAX_CABLES];
  double winch_tau[ROBOT_MAX_CABLES];   /* N, at the start state */
} SsimLinear;
/* 0 ok; -1 with a message. */
int ssim_linearize(const SpatialDef *def, SsimLinear *out, char *err, size_t errlen);

/* The body-named definition of a planar one (the paper's robot of p->params as a dim-2 robot,
 * robot_from_params): the same trajectory (waypoints of bodies 0 and 1), gains, resolver,
 * tau_min, solver, disturbances (deep copies of csv rows: release with dist_free) and clocks.
 * 0 ok; -1 and a message (out of memory). */
int ssim_def_from_planar(const SimDef *p, SpatialDef *out, char *err, size_t errlen);
/* The short form of d (made by ssim_def_from_planar, then changed by a run: ssim_set_*) into view,
 * whose other members (name, params, solver, clocks) are the short form's own: its trajectory from
 * bodies 0 and 1's waypoints, gains (x, y, about z), tau_min, resolver and disturbances (shallow
 * copies: their csv rows stay d's; never dist_free them). */
void ssim_def_to_planar(const SpatialDef *d, SimDef *view);

#endif
