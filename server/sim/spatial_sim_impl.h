/* The spatial closed loop's state and the functions its files share (spatial_sim.c: IDA and the
 * residual; spatial_sim_start.c: the state of t = 0; spatial_sim_frame.c: the frame;
 * spatial_sim_cmd.c: the changes a client makes). Private to server/sim/spatial_sim*.c. */
#ifndef MMSIM_SIM_SPATIAL_SIM_IMPL_H
#define MMSIM_SIM_SPATIAL_SIM_IMPL_H

#include <ida/ida.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "sim/spatial_ctrl.h"
#include "sim/spatial_lumped.h"
#include "sim/spatial_plant.h"
#include "sim/spatial_sim.h"
#include "sim/spatial_ws.h"
#include "sim/wind.h"

#define GAMMA 1.0          /* 1/s: |q|^2 - 1 decays as exp(-2 GAMMA t) on top of the integration error */
#define NYB3 13            /* state per body in 3-D */
#define NYB2 6             /* and in 2-D */
#define INIT_STEP 1e-6     /* s, IDA's first step after every (re)start */
#define SSIM_MAX_Y (NYB3 * ROBOT_MAX_BODIES + ROBOT_MAX_CABLES + 6 * SLUMP_MAX_NODES)   /* states, at most */

typedef struct SsimJac SsimJac;   /* the lumped lines' sparse Jacobian (spatial_sim_lumped.c) */

/* rk2/rk4 (spatial_sim_rk.c): the grid t_k = t0 + k dt and its points a (ta, at or before s->t)
 * and b (tb, after it, once stepped) */
typedef struct SsimRk {
  int order;                  /* 2 or 4; 0: IDA integrates */
  double dt;                  /* s, the grid's step */
  double bound;               /* s, the smallest stability bound (INFINITY: none) */
  int bound_cable, bound_winch;   /* its cable (-1: none); 1 if its winch's lag, 0 its lumped line */
  int bound_loop;             /* 1: bound is the closed loop's (no lumped cables, dt 0): at the start,
                                 or with the last change of gains, controller, resolver or trajectory */
  double dt0, bound0;         /* s, dt and bound at the start (ssim_reset puts them back) */
  double loop_t;              /* s, the time of the change whose loop set the bound; NaN: the start's */
  double t0, ta, tb, h_last;  /* s */
  long k;                     /* ta = t0 + k dt (or a breakpoint) */
  int have_b;
  int started;                /* the grid was started once (restarts count from the second) */
  double *work;               /* 8 ny: y and y' at a and b, a stage's state, three stage rates */
} SsimRk;   /* the lumped lines' sparse Jacobian (spatial_sim_lumped.c) */

struct SpatialSim {
  SpatialDef def;
  SpatialDef def0;            /* as created, for ssim_reset (owns its csv rows too) */
  SpatialData d;
  SctlWork cw;
  SctlOut co;
  SpatialTarget target;       /* of the last control_at, at time des_t */
  double des_t;               /* reused at the same t while dist_t == t too (a change of the def
                                 sets dist_t to NaN) */
  double dist_t;              /* cache: disturbances at dist_t (a Jacobian evaluates one t many times) */
  double dist_F[ROBOT_MAX_DOF];
  WindAt wind;                /* the winds' time terms at dist_t (sim/wind.h) */
  int kin_ok;                 /* d's kinematics are those of the pose in y_kin (control_at) */
  double y_kin[SSIM_MAX_Y];
  int nb, ny, nyb, npose, ndof;   /* bodies, states, states per body, of its pose, its degrees of freedom */
  int rows[ROBOT_MAX_DOF];        /* the rows of r the robot moves in (spatial_dof_rows) */
  int nw, wcab[ROBOT_MAX_CABLES];   /* winches: their cables; their tension states follow the bodies' in y */
  double tau_app[ROBOT_MAX_CABLES]; /* the tensions delivered (the command's without winches) */
  double wrate[ROBOT_MAX_CABLES];   /* the winch states' rates */
  int wlimited;                     /* a winch limit acted at the last control_at */

  SUNContext ctx;
  N_Vector yy, yp;
  SUNMatrix A;
  SUNLinearSolver LS;
  void *ida;

  double t;
  double t_judged;            /* push, saturation: judged up to here (the last arrival) */
  double tout;                /* output time IDA is working toward (ssim_advance_until) */
  long tout_steps;            /* IDA steps taken toward tout, across interrupted calls */
  double y_good[SSIM_MAX_Y];
  SimStats base;
  long f_evals;
  SpatialFrame frame;
  SpatialPlant cat;           /* catenary cables (spatial_plant.h); cat.n_cat == 0: rigid robot */
  int cat_fail;               /* 1 + the catenary cable whose last solve failed, else 0 */
  double start_offset[ROBOT_MAX_BODIES], start_tau[ROBOT_MAX_CABLES];   /* m, N */
  double start_res[2];        /* the start's largest residual rows: bodies' (N, N m), lumped nodes' (N) */
  SpatialLumped lump;         /* lumped-mass cables (spatial_lumped.h); lump.n == 0: none */
  int ylump;                  /* where their node states start in y (after the bodies' and winches') */
  SsimJac *jac;               /* with lumped cables: KLU's matrix pattern and work (else NULL) */
  double ys[SSIM_MAX_Y], yds[SSIM_MAX_Y], rs[SSIM_MAX_Y];   /* scratch of the start's Newton */
  SsimRk rk;                  /* the fixed-step explicit integrator, with method rk2 or rk4 */
  int failed;
  SsimWorkspace ws;           /* the bodies' planar workspaces (spatial_ws.h) */
  char err[1024], ida_msg[256], ws_msg[256];
};

/* spatial_sim.c */
int ssim_control_at(SpatialSim *s, double t, const double *y);
const double *ssim_external_at(SpatialSim *s, double t, double *buf);
const WindAt *ssim_wind_at(SpatialSim *s, double t);   /* the winds' time terms at t (cached per t) */
void ssim_cable_loads(SpatialSim *s, double t);
int ssim_eval(SpatialSim *s, double t, const double *y, const double *ydot, double *res);
/* y' consistent with y at t (the residual solved for the rates); 0 ok, -1 (spatial_lin.c) */
int ssim_consistent_yp(SpatialSim *s, double t, const double *y, double *ydot);
void ssim_rest_state(const SpatialSim *s, const double p[3], const double q[4], double *yj);
int ssim_restart_ida(SpatialSim *s);
/* spatial_sim_fail.c: marks the run failed at t (IDA flag, 0 for none) with a message that names
 * where; returns -1 */
int ssim_fail_at(SpatialSim *s, double t, int flag);
/* spatial_lu.c: SUNLinSol_Dense's LU for the dense Jacobian A (n x n, n the length of y), built
 * optimized; NULL if out of memory */
SUNLinearSolver ssim_dense_solver(N_Vector y, SUNMatrix A, SUNContext ctx);
/* spatial_lu.c: b = A^-1 b for the small row-major systems of the consistent accelerations
 * (A n x n, overwritten); -1 if singular */
int ssim_lu_solve(double *A, int n, double *b);
/* spatial_sim_start.c */
int ssim_start_pose(SpatialSim *s, char *err, size_t errlen);
/* spatial_sim_lumped.c: with lumped cables, KLU on a sparse Jacobian by coloured differences */
int ssim_lumped_linsol(SpatialSim *s);
int ssim_lumped_jacfn(SpatialSim *s);
void ssim_lumped_free(SpatialSim *s);
void ssim_lumped_frame(SpatialSim *s);   /* the frame's lump_* at y_good (after ssim_control_at there) */
/* spatial_sim_rk.c: the integrator of def.method rk2 or rk4 (a no-op for ida): its step (the
 * automatic one from the stability bound at the start's state, or def.dt checked against it) and
 * work arrays, 0 ok or -1 with a message naming solver.dt; free; a new grid at s->t from y_good
 * (0 ok, -1 with s->err); advance to t_target (ssim_advance_until's 0, 1 at the deadline, -1
 * failed with s->err); ssim_state's y and y' at s->t (y_good, and the rate at the grid point or
 * the derivative of the interpolant between two; IDA's yy and yp are not kept) */
int ssim_rk_init(SpatialSim *s, char *err, size_t errlen);
void ssim_rk_free(SpatialSim *s);
/* The largest stable step of rk2 (order 2) or rk4 (4) on the closed loop linearized at its start
 * (spatial_sim_rk_loop.c): into bound (INFINITY: every eigenvalue 0; 0: none stable) with the
 * eigenvalue that set it, lam = re + i |im| (1/s; re > 0: the loop is unstable). 0 ok, -1 with a
 * message. */
int ssim_rk_loop_bound(const SpatialDef *def, int order, double *bound, double lam[2], char *err, size_t errlen);
int ssim_rk_restart(SpatialSim *s);
/* A change of the def that moves the closed loop's poles (gains, controller, resolver, trajectory)
 * under rk2/rk4 without lumped cables: the loop's bound again with the changed def, the
 * automatic step following it, a given step above it refused (as ssim_rk_init at the start); 0
 * ok (dt and bound set), -1 with a message naming solver.dt (nothing changed). ssim_rk_reset
 * puts the start's step back. */
int ssim_rk_change(SpatialSim *s, char *err, size_t errlen);
void ssim_rk_reset(SpatialSim *s);
int ssim_rk_advance(SpatialSim *s, double t_target, double deadline, double (*next_break)(const SpatialSim *, double));
int ssim_rk_state(const SpatialSim *s, double *y, double *yp);
/* spatial_sim_frame.c */
void ssim_add_counters(const SpatialSim *s, SimStats *st);
void ssim_fill_frame(SpatialSim *s);
void ssim_fill_stats(SpatialSim *s);

#endif
