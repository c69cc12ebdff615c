/* Control of a spatial robot, stage by stage (issue 14): PD on the position error and on the
 * rotation-vector error of q_d (x) q^-1 (world frame), plus the static load (the residual at
 * the actual pose with zero velocity, acceleration and tension); tensions tau = -W^+ w clipped
 * to the limits, or the tension LP. Prefix sctl_. */
#ifndef MMSIM_SPATIAL_CTRL_H
#define MMSIM_SPATIAL_CTRL_H

#include "sim/spatial_sim.h"
#include "sim/tension_lp.h"
#include "model/cable_deliver.h"

/* Workspaces sized once; lp is made by sctl_init (NULL if the pinv resolver only). */
typedef struct SctlWork {
  double W[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];    /* row-major n x n_cables */
  int n_rows, rows[ROBOT_MAX_DOF];               /* the rows the robot moves in (spatial_dof_rows) */
  const double *Wr;                              /* those rows of W (the tension LP's): W itself in 3-D,
                                                    where they are all of them, else Wpack */
  double Wpack[ROBOT_MAX_DOF * ROBOT_MAX_CABLES]; /* the rows of W, packed (dim 2) */
  double Wt[ROBOT_MAX_CABLES * ROBOT_MAX_DOF];   /* W_r by columns (cable i's at Wt + n_rows i): the
                                                    pseudo-inverse's */
  /* a cable's column of W (and of D) is zero outside the rows of its body and its anchor: the
   * cables with entries in the rows of both bodies j and k lie in [pair_lo, pair_hi)[j][k]
   * (empty: lo = hi), for the product W_r W_r^T; cable i's bodies are blk[i][0] <= blk[i][1] */
  int nb, pair_lo[ROBOT_MAX_BODIES][ROBOT_MAX_BODIES], pair_hi[ROBOT_MAX_BODIES][ROBOT_MAX_BODIES];
  int blk[ROBOT_MAX_CABLES][2];
  double N[ROBOT_MAX_DOF * ROBOT_MAX_DOF];       /* W_r W_r^T, column-major, then its Cholesky factor */
  double y[ROBOT_MAX_DOF], b[ROBOT_MAX_DOF];
  double lo[ROBOT_MAX_CABLES], hi[ROBOT_MAX_CABLES];
  double weight[ROBOT_MAX_CABLES];               /* the LP's 1 / (tau_max,i - tau_min,i), docs/sim.md */
  double load[ROBOT_MAX_DOF];                    /* the static load at the pose */
  /* Cache of what depends on the pose only (the static load; W and W_r when rows_ok, Wt when
   * cols_ok, N's factor when factored), valid for the pose p, q when pose_ok: a Jacobian column
   * that moves only velocities reuses them. */
  double p[ROBOT_MAX_BODIES][3], q[ROBOT_MAX_BODIES][4];
  int pose_ok, rows_ok, cols_ok, factored;
  double M[ROBOT_MAX_DOF * ROBOT_MAX_DOF], h[ROBOT_MAX_DOF], acc[ROBOT_MAX_DOF];   /* pd_ff, ctc */
  SpatialData dd;                                /* pd_ff: the desired state */
  double tau_last[ROBOT_MAX_CABLES];             /* ctc: the last feasible tensions */
  int have_last;
  /* cable_model robot (catenary cables): the Newton on the delivered wrench (model/cable_deliver.h) */
  int n_cat;
  CatenarySol cat[2][ROBOT_MAX_CABLES];          /* the catenaries of the last two Newton iterates */
  double D[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];    /* d delivered / d tau, row-major n x n_cables */
  double Dr[ROBOT_MAX_DOF * ROBOT_MAX_CABLES];   /* -D's rows the robot moves in (the resolver's matrix) */
  double Nd[ROBOT_MAX_DOF * ROBOT_MAX_DOF];      /* Dr Dr^T's factor */
  double Dt[ROBOT_MAX_CABLES * ROBOT_MAX_DOF];   /* Dr by columns */
  double dw[ROBOT_MAX_DOF], rhs[ROBOT_MAX_DOF];
  int newton_steps, newton_evals;                /* of the last call (0: rigid): steps, delivered wrenches */
  /* sctl_warm_start: the last converged Newton of the integration (tensions and catenaries),
   * where the next one starts (mem_ok); a look (sctl_look_begin) reads it but does not write it */
  int warm_on, looking, mem_ok;
  int converged;                                 /* the last Newton reached SCTL_NEWTON_TOL */
  const CatenarySol *cat_last;                   /* then its catenaries (at this pose, its tensions) */
  double tau_mem[ROBOT_MAX_CABLES];
  CatenarySol cat_mem[ROBOT_MAX_CABLES];
  /* the pseudo-inverse's first step from there (pred_ok): tau = D^+ (wrench + c_mem + (W -
   * W_mem) tau_mem), with c_mem = D tau_mem - wrench_mem at the answer, wt_mem = W_mem tau_mem
   * (the rigid -W tau's change with the pose: a frame's pose is not the answer's) and D^+ of
   * its Newton's last step */
  int pred_ok;
  double c_mem[ROBOT_MAX_DOF], wt_mem[ROBOT_MAX_DOF];
  double Dt_mem[ROBOT_MAX_CABLES * ROBOT_MAX_DOF], Nd_mem[ROBOT_MAX_DOF * ROBOT_MAX_DOF];
  TensionLP *lp;
  TensionStages *stages;                         /* the LP stage by stage, its fallback (NULL: one body) */
} SctlWork;

typedef struct SctlOut {
  double wrench[ROBOT_MAX_DOF];                  /* asked of the cables: PD + static load (N, N*m) */
  double err_rot[ROBOT_MAX_BODIES][3];           /* the law's rotation-vector error of q_d (x) q^-1 (rad) */
  double tau_cmd[ROBOT_MAX_CABLES], tau[ROBOT_MAX_CABLES];
  unsigned char saturated[ROBOT_MAX_CABLES], push[ROBOT_MAX_CABLES];
  unsigned char infeasible;
  unsigned char held;                            /* ctc: the resolver failed, tau_last applied */
} SctlOut;

/* 0 ok, -1 out of memory (the LP). */
int sctl_init(SctlWork *w, const Robot *r);
void sctl_free(SctlWork *w);

/* tau = -W^+ wrench, the least-norm tensions whose wrench -W tau is the one asked (W from d's
 * kinematics, kept in w->W), over the rows the robot moves in (spatial_dof_rows; w from
 * zeroed or from sctl_init). 0 ok, -1 if W W^T is singular. */
int sctl_min_norm(const Robot *r, const SpatialData *d, const double *wrench, SctlWork *w, double *tau);

/* tau = -W_r^T (W_r W_r^T)^-1 wrench_r at the pose of the last sctl_control with the pseudo-inverse
 * (its kept factor; the map is linear, so wrench may be a change of one): -1 when that call
 * factored none */
int sctl_min_norm_again(SctlWork *w, int nc, const double *wrench, double *tau);

/* Needs spatial_kinematics and spatial_velocity done on d; g is the desired motion (its
 * accelerations are used by pd_ff and ctc only; pd has no acceleration feedforward, as in the
 * paper). Reuses w's pose cache when d has its pose (above). 0 ok, -1 if the resolver failed
 * (singular W, LP failure) and, under ctc, no feasible tensions were found before to hold. */
int sctl_control(const Robot *r, const SpatialData *d, const SpatialGains *gains, const SpatialController *ctl,
                 SimResolver resolver, const double *tau_pre, const SpatialTarget *g, SctlWork *w, SctlOut *out);

/* A look at another state (a frame between the integrator's evaluations) that leaves w as the
 * next sctl_control would have found it: ctc's held tensions and the tension LP's basis. */
typedef struct SctlLook {
  double tau_last[ROBOT_MAX_CABLES];
  int have_last;
} SctlLook;
void sctl_look_begin(SctlWork *w, SctlLook *k);
void sctl_look_end(SctlWork *w, const SctlLook *k);

/* cable_model robot in a closed loop (the start of a run): from here on each call's Newton starts
 * from the last call outside a look that converged (its tensions and catenaries; 1-2 Newton steps
 * instead of 3-4 from the rigid cables' tensions and cold catenaries), as the plant's catenaries
 * start from their last solve, and falls back to the cold start where that does not converge. A
 * look (a frame) starts there too but leaves it as it was, so the integration does not depend on
 * its sampling. Without this call (statics) every call starts cold. */
void sctl_warm_start(SctlWork *w);

/* Forget the tensions ctc holds on a failure (a restart from t = 0). */
void sctl_forget(SctlWork *w);

#endif
