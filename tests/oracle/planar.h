/* The paper's closed-form planar equations of the 2x4RPR (Taghirad & Nahon 2008, §3–§4, eqs
 * 1–89): the tests' oracle for the generic model (issue 20; tests/unit/test_oracle.c), compiled
 * into the test binaries only (build/liboracle.a). Frames and signs as model/model.h. */
#ifndef MMSIM_ORACLE_PLANAR_H
#define MMSIM_ORACLE_PLANAR_H

#include "model/model.h"

/* Stages; each needs the previous ones. */
void model_kinematics(const Model *m, ModelData *d);     /* uses q */
void model_velocity(const Model *m, ModelData *d);       /* uses qd */
void model_acceleration(const Model *m, ModelData *d);   /* uses qdd */
void model_limb_forces(const Model *m, ModelData *d, const double tau[MODEL_NT]);

/* Limb angles alpha_i, beta_i (rad, eqs 9, 14), kept out of the hot path (atan2). */
void model_limb_angles(const ModelData *d, double alpha[MODEL_NC], double beta[MODEL_NC]);

/* Full residual of eq (89) (rows 86, 87, 88, 83, 84, 85) at d->q, d->qd, d->qdd: runs every
 * stage. tau, F_D, F_d may be NULL (zero). */
void model_residual(const Model *m, ModelData *d, const double tau[MODEL_NT],
                    const double F_D[3], const double F_d[3], double r[MODEL_NQ]);

/* The residual from the velocity stage on: runs model_acceleration and model_limb_forces and
 * the platform equations. Needs model_kinematics and model_velocity done. */
void model_dynamics(const Model *m, ModelData *d, const double tau[MODEL_NT],
                    const double F_D[3], const double F_d[3], double r[MODEL_NQ]);

/* The same physics split as r = Mass qdd + bias + J_t^T tau - F_ext. Needs model_kinematics and
 * model_velocity done; does not read qdd. Mass is row-major 6x6, J_t is row-major 8x6. */
void model_mass_bias(const Model *m, const ModelData *d, double Mass[MODEL_NQ * MODEL_NQ],
                     double bias[MODEL_NQ]);
void model_total_jacobian(const ModelData *d, double J_t[MODEL_NT * MODEL_NQ]);   /* eq (37) */

/* The macro manipulator alone, eqs (65)–(67): no micro stage, 3 rows. Uses q[0..2], qd, qdd. */
void model_residual_macro(const Model *m, ModelData *d, const double tau_A[MODEL_NC],
                          const double F_D[3], double r[3]);

#endif
