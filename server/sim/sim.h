/* The paper's scenario in its short form (docs/scenario.md): the SimDef a `params` scenario is
 * read into, its checks and defaults (sim_def.c), and what every run shares (the solver's
 * statistics, the limits of a run). It runs on the generic simulator (spatial_sim.h): read into
 * the body-named definition by ssim_def_from_planar; there is no second simulator. */
#ifndef MMSIM_SIM_H
#define MMSIM_SIM_H

#include <stddef.h>
#include "model/model.h"
#include "sim/trajectory.h"
#include "sim/disturbance.h"

#define SIM_MAX_DIST 16

typedef enum SimStage { SIM_MACRO = 0, SIM_MICRO = 1 } SimStage;
typedef enum SimResolver { SIM_RESOLVER_PINV = 0, SIM_RESOLVER_FEASIBLE = 1 } SimResolver;
/* The integrator (docs/sim.md, "Fixed-step explicit integration"): IDA's variable-step BDF, or
 * the fixed-step explicit midpoint (rk2, MoorDyn's) or classical Runge-Kutta (rk4) on a grid of
 * step dt. */
typedef enum SimMethod { SIM_METHOD_IDA = 0, SIM_METHOD_RK2 = 1, SIM_METHOD_RK4 = 2 } SimMethod;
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
  long max_steps;                     /* IDA steps toward one stop (a call's target or a breakpoint) */
  SimMethod method;                   /* the integrator (ida by default) */
  double dt;                          /* s, rk2/rk4's fixed step; 0 = automatic */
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
  /* judged at the end state of each ssim_advance call, so sampled at the caller's rate */
  double push_time;                   /* s of simulated time some cable was asked to push */
  double saturated_time;              /* s of simulated time some cable was saturated */
  double infeasible_time;             /* s (feasible resolver) with no feasible tension */
} SimStats;

SimDef sim_default_def(void);

/* 0 if valid, else -1 and a message naming the field. */
int sim_check_def(const SimDef *def, char *err, size_t errlen);

/* v as text for a message, as given: the shortest of %.15g, %.16g, %.17g that reads back as v
 * (num_text.c). Use it within one expression: snprintf(..., "(got %s)", sim_num(v).s). */
typedef struct SimNum { char s[32]; } SimNum;
SimNum sim_num(double v);

/* The limits of a run shared by planar and spatial definitions and so by every entry point
 * (run_check.c). Messages start with the field: "rtol", "atol", "max_step", "max_steps", "method", "dt",
 * "duration" (also for more than SIM_MAX_SAMPLES samples), "output_rate". */
#define SIM_MAX_SAMPLES 10000000L     /* samples of a run (run.csv rows): 100 Hz for 27 hours */
#define SIM_OUTPUT_RATE_MAX 10000.0   /* Hz */
#define SIM_RTOL_MIN 1e-14
#define SIM_RTOL_MAX 0.5
#define SIM_ATOL_MIN 1e-16
#define SIM_ATOL_MAX 1.0
#define SIM_MAX_STEPS_MAX 1000000000L
#define SIM_DT_MAX 1.0                /* s, the largest fixed step */
typedef struct SimRunLimits {
  double duration, output_rate;       /* s, Hz */
  double rtol, atol, max_step;        /* IDA; max_step 0 = no bound (s) */
  long max_steps;                     /* IDA steps toward one stop (docs/sim.md) */
  SimMethod method;
  double dt;                          /* s, >= 0 (0: automatic) */
} SimRunLimits;
int sim_check_run(const SimRunLimits *r, char *err, size_t errlen);

#endif
