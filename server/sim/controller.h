/* Decentralized Cartesian PD control of both stages, redundancy resolution and actuator
 * saturation (paper §5.2, Fig. 15). */
#ifndef MMSIM_CONTROLLER_H
#define MMSIM_CONTROLLER_H

#include "sim/resolver.h"
#include "sim/sim.h"

typedef struct ControlOut {
  double W[MODEL_NQ];                 /* PD wrench asked of the cables (N, N*m), macro then micro */
  double tau_cmd[MODEL_NT];           /* resolver tensions before saturation (N) */
  double tau[MODEL_NT];               /* applied: tau_cmd clipped to +-tau_max (N) */
  unsigned char saturated[MODEL_NT], push[MODEL_NT];
  unsigned char svd_used;             /* the resolver fell back to the SVD (near-singular pose) */
  unsigned char infeasible;           /* feasible resolver: bit 0 macro, bit 1 micro had no solution in bounds */
} ControlOut;

/* Fig. 15: W = [K_P (X_d - X) + K_D (Xd_d - Xd); k_p (x_d - x) + k_d (xd_d - xd)],
 * tau_cmd = -(J_t^T)^+ W, then saturation at +-tau_A_max, +-tau_a_max. d must have kinematics
 * and velocity done. 0 ok, -1 if the resolver failed. */
int sim_control(const Model *m, const ModelData *d, const Gains gains[2], const double q_des[MODEL_NQ],
                const double qd_des[MODEL_NQ], ResolverWork *w, ControlOut *out);

/* The same with the tension-feasible resolver (resolver_feasible): every cable between its
 * stage's tau_min and tau_max whenever that is possible. */
int sim_control_feasible(const Model *m, const ModelData *d, const Gains gains[2], const double tau_min[2],
                         const double q_des[MODEL_NQ], const double qd_des[MODEL_NQ], ResolverWork *w,
                         ControlOut *out);

#endif
