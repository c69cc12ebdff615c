/* The closed-loop simulator (paper §5.2, Fig. 15): SUNDIALS IDA integrates the implicit
 * equations of motion (89) with decentralized Cartesian PD control per stage, redundancy
 * resolution through the total Jacobian, actuator saturation and disturbances.
 * A stepping object: create from a SimDef, advance to a time, read the frame, change gains or
 * disturbances between steps, reset. No global state; all allocation happens in sim_create. */
#ifndef MMSIM_SIM_H
#define MMSIM_SIM_H

#include <stddef.h>
#include "model/model.h"
#include "sim/trajectory.h"
#include "sim/disturbance.h"

#define SIM_MAX_DIST 16

typedef enum SimStage { SIM_MACRO = 0, SIM_MICRO = 1 } SimStage;
typedef enum SimResolver { SIM_RESOLVER_PINV = 0, SIM_RESOLVER_FEASIBLE = 1 } SimResolver;
typedef enum SimEndMode { SIM_END_HOLD = 0, SIM_END_RESTART = 1 } SimEndMode;

/* Cartesian PD gains of one stage: F = kp (X_d - X) + kd (Xd_d - Xd), per axis (x, y, angle):
 * N/m, N/m, N*m/rad and N*s/m, N*s/m, N*m*s/rad. */
typedef struct Gains {
  double kp[3], kd[3];
} Gains;

/* Everything a run needs; sim_default_def() gives the paper scenario (scenarios/paper.json). */
typedef struct SimDef {
  char name[64];
  ModelParams params;
  Trajectory traj;
  int n_dist;
  Disturbance dist[SIM_MAX_DIST];     /* csv rows are borrowed by sim_create (copied) */
  Gains gains[2];                     /* [SIM_MACRO], [SIM_MICRO] */
  SimResolver resolver;
  double tau_min[2];                  /* N, pretension for the feasible resolver per stage */
  double rtol, atol;                  /* IDA tolerances */
  double max_step;                    /* s, 0 = IDA's choice */
  long max_steps;                     /* IDA steps per advance call before giving up */
  double duration;                    /* s, length of the run */
  double output_rate;                 /* Hz, for headless output (run.csv) */
  SimEndMode end_mode;                /* what the server does at the end of the run */
  double force_limit;                 /* N, bound on any disturbance a client may inject */
} SimDef;

/* Solver statistics since creation (or the last reset). */
typedef struct SimStats {
  long steps, residual_evals, jacobian_evals, error_test_fails, nonlin_conv_fails, reinits;
  long model_evals;                   /* evaluations of f, Jacobian columns included */
  double last_step;                   /* s */
  double wall_s;                      /* s spent inside the integrator */
  /* judged at the end state of each sim_advance call, so sampled at the caller's rate */
  double push_time;                   /* s of simulated time some cable was asked to push */
  double saturated_time;              /* s of simulated time some cable was saturated */
  double infeasible_time;             /* s (feasible resolver) with no feasible tension */
} SimStats;

/* The state at the current time. Borrowed from the Sim; valid until the next call that
 * changes it. */
typedef struct SimFrame {
  double t;                           /* s */
  double q[6], qd[6];                 /* pose, velocity (m, rad) */
  double q_des[6], qd_des[6];         /* desired pose, velocity */
  double err[6];                      /* q_des - q */
  double L[MODEL_NC], alpha[MODEL_NC];   /* macro cables: length (m), angle (rad) */
  double l[MODEL_NC], beta[MODEL_NC];    /* micro cables */
  double tau[MODEL_NT];               /* applied tensions after saturation (N) */
  double tau_cmd[MODEL_NT];           /* tensions asked by the resolver before saturation (N) */
  unsigned char saturated[MODEL_NT];  /* 1 if |tau_cmd| beyond the limit */
  unsigned char push[MODEL_NT];       /* 1 if tau_cmd < 0: the resolver asks the cable to push */
  unsigned char infeasible;           /* feasible resolver found no tension in bounds */
  double F_D[3], F_d[3];              /* applied disturbances on macro, micro (N, N, N*m) */
  SimStats stats;
  int failed;                         /* 1 after a solver failure: sim_error() says why */
} SimFrame;

typedef struct Sim Sim;

SimDef sim_default_def(void);

/* 0 if valid, else -1 and a message naming the field. */
int sim_check_def(const SimDef *def, char *err, size_t errlen);

/* v as text for a message, as given: the shortest of %.15g, %.16g, %.17g that reads back as v
 * (num_text.c). Use it within one expression: snprintf(..., "(got %s)", sim_num(v).s). */
typedef struct SimNum { char s[32]; } SimNum;
SimNum sim_num(double v);

/* The limits of a run shared by planar and spatial definitions and so by every entry point
 * (run_check.c). Messages start with the field: "rtol", "atol", "max_step", "max_steps",
 * "duration" (also for more than SIM_MAX_SAMPLES samples), "output_rate". */
#define SIM_MAX_SAMPLES 10000000L     /* samples of a run (run.csv rows): 100 Hz for 27 hours */
#define SIM_OUTPUT_RATE_MAX 10000.0   /* Hz */
#define SIM_RTOL_MIN 1e-14
#define SIM_RTOL_MAX 0.5
#define SIM_ATOL_MIN 1e-16
#define SIM_ATOL_MAX 1.0
#define SIM_MAX_STEPS_MAX 1000000000L
typedef struct SimRunLimits {
  double duration, output_rate;       /* s, Hz */
  double rtol, atol, max_step;        /* IDA; max_step 0 = no bound (s) */
  long max_steps;                     /* IDA steps toward one output time */
} SimRunLimits;
int sim_check_run(const SimRunLimits *r, char *err, size_t errlen);

/* NULL on bad definition or solver setup failure, with the reason in err. */
Sim *sim_create(const SimDef *def, char *err, size_t errlen);
void sim_destroy(Sim *s);               /* NULL-safe */

/* Integrate to time t (>= current time), stopping exactly at every discontinuity on the way.
 * 0 ok; -1 on solver failure: the last good state is kept, sim_error() names the IDA flag and
 * the time, and the sim stays failed until sim_reset() or a gain change. */
int sim_advance(Sim *s, double t);

/* sim_advance with a wall-clock budget: returns 1 when CLOCK_MONOTONIC (s) passes deadline
 * before t is reached, with the state at the last IDA step on the way (the frame shows this
 * progress). Calling it again with the same t continues exactly where it stopped, so an
 * advance cut into any number of calls gives the same solution, bit for bit, as one call
 * (the step limit max_steps counts across the calls). 0 at t, -1 on solver failure. */
int sim_advance_until(Sim *s, double t, double deadline);

/* Back to the initial state of the definition (gains and disturbances back to the def's). */
int sim_reset(Sim *s);

/* Back to t = 0 and the initial state, keeping the definition now in force: the gains,
 * resolver, trajectory and disturbances as changed since creation. 0 ok, -1 (sim_error). */
int sim_restart(Sim *s);

const SimFrame *sim_frame(const Sim *s);
const SimDef *sim_def(const Sim *s);    /* the current (possibly changed) definition */
const char *sim_error(const Sim *s);    /* "" if none */

/* Changes take effect from the current time; each reinitializes IDA. 0 ok, -1 with err. */
int sim_set_gains(Sim *s, SimStage stage, const Gains *g, char *err, size_t errlen);
int sim_add_disturbance(Sim *s, const Disturbance *d, char *err, size_t errlen);
void sim_clear_disturbances(Sim *s);
int sim_set_trajectory(Sim *s, const Trajectory *tr, char *err, size_t errlen);
int sim_set_resolver(Sim *s, SimResolver r, char *err, size_t errlen);

/* The closed loop linearized at the current state and time: y' = A y with y = [q, v], A
 * row-major 12x12 (finite differences of f, exact kinematic rows, Mass from the model). Its
 * eigenvalues show the stiffness. 0 ok, -1 outside the workspace. */
int sim_linearize(Sim *s, double A[144]);

#endif
