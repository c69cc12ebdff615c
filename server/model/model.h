/* The short form of the paper's planar macro–micro 2x4RPR cable robot (Taghirad & Nahon 2008,
 * §2–§4): its parameters (Table 1, a scenario's "params"), the attachment geometry derived from
 * them (model_init, read into a robot by robot_from_params, model/spatial.h), and ModelData, one
 * state with its stage results under the paper's names: the record `mmsim model --params` prints
 * (sim/short_eval.c fills it from the generic model). The paper's closed forms that compute every
 * member are the tests' oracle (tests/oracle/planar.h), not part of the product.
 * Math only: no I/O, no globals, no allocation.
 *
 * Frames and signs (docs/model.md has the derivation and every discrepancy with the paper):
 *   q  = [x_G, y_G, phi, x_g, y_g, psi]   m, m, rad, m, m, rad (absolute, fixed frame O)
 *   tau = [tau_A (4), tau_a (4)]           N, positive = cable tension
 *   F_D = [f_x, f_y, tau] on the macro platform, F_d on the micro one (N, N, N*m)
 *   residual r = M(q) qdd + h(q, qd) + J_t^T tau - [F_D; F_d]        eq (89)
 *   rows: macro x, y, phi (eqs 86–88) then micro x, y, psi (eqs 83–85).
 * The wrench the cables apply to the platforms is -J_t^T tau. */
#ifndef MMSIM_MODEL_H
#define MMSIM_MODEL_H

#include <stddef.h>

#define MODEL_NQ 6   /* generalized coordinates */
#define MODEL_NC 4   /* cables per stage */
#define MODEL_NT 8   /* cables in all */

/* Table 1 of the paper; all SI, angles in radians. */
typedef struct ModelParams {
  double R_A, R_B, R_a, R_b;            /* attachment circle radii (m) */
  double theta_A[MODEL_NC];             /* macro fixed points A_i (rad) */
  double theta_B[MODEL_NC];             /* macro moving points B_i (rad, at phi = 0) */
  double theta_a[MODEL_NC];             /* micro base points a_i on the macro platform (rad) */
  double theta_b[MODEL_NC];             /* micro moving points b_i (rad, at psi = 0) */
  double M, I_M, rho_M;                 /* macro platform mass (kg), inertia (kg m^2), cable density (kg/m) */
  double m, I_m, rho_m;                 /* micro platform mass, inertia, cable density */
  double tau_A_max, tau_a_max;          /* actuator force limits (N) */
} ModelParams;

/* Constant model: parameters and the attachment geometry derived from them. */
typedef struct Model {
  ModelParams p;
  double A[MODEL_NC][2];                /* fixed points A_i in O (m), eq (2) */
  double E0[MODEL_NC][2];               /* G->B_i in the platform frame (m), eq (18) at phi = 0 */
  double D0[MODEL_NC][2];               /* G->a_i in the platform frame (m), E_i + d_i at phi = 0 */
  double e0[MODEL_NC][2];               /* g->b_i in the micro frame (m), at psi = 0 */
} Model;

/* One state and its stage results, by the paper's equations (the oracle's stages fill them all;
 * sim/short_eval.c the members `mmsim model` prints). */
typedef struct ModelData {
  double q[MODEL_NQ], qd[MODEL_NQ], qdd[MODEL_NQ];

  /* computed by model_kinematics: eqs (1)–(14), (17)–(18), (29)–(30) */
  double E[MODEL_NC][2];                /* G->B_i (m) */
  double d[MODEL_NC][2];                /* B_i->a_i (m), eq (30) corrected */
  double D[MODEL_NC][2];                /* G->a_i = E_i + d_i (m) */
  double e[MODEL_NC][2];                /* g->b_i (m) */
  double B[MODEL_NC][2], a[MODEL_NC][2], b[MODEL_NC][2];   /* points in O (m), eqs (10)–(11) */
  double L[MODEL_NC], S[MODEL_NC][2];   /* macro cable length (m), unit vector A_i->B_i, eqs (8), (17) */
  double l[MODEL_NC], s[MODEL_NC][2];   /* micro cable length (m), unit vector a_i->b_i, eqs (12), (29) */

  /* computed by model_velocity: eqs (15)–(39) */
  double J_M[MODEL_NC][3];              /* Ld = J_M Xd, eq (21) */
  double J_alpha[MODEL_NC][3];          /* alphad = J_alpha Xd (1/m), eq (25) */
  double J_m[MODEL_NC][3];              /* eq (33) */
  double J_Mm[MODEL_NC][3];             /* eq (34): ld = J_m xd - J_Mm Xd, eq (35) */
  double J_beta[MODEL_NC][3];           /* betad = J_beta xd - J_betaM Xd (1/m), eq (39) */
  double J_betaM[MODEL_NC][3];
  double Ld[MODEL_NC], alphad[MODEL_NC], ld[MODEL_NC], betad[MODEL_NC];  /* m/s, rad/s */

  /* computed by model_acceleration: eqs (40)–(50) */
  double Ldd[MODEL_NC], alphadd[MODEL_NC], ldd[MODEL_NC], betadd[MODEL_NC];
  double vC[MODEL_NC][2], aC[MODEL_NC][2];  /* macro cable centre of mass, eqs (44)–(45) */
  double vc[MODEL_NC][2], ac[MODEL_NC][2];  /* micro cable centre of mass, eqs (49)–(50) */

  /* computed by model_limb_forces: eqs (51)–(62), (69)–(82), for the tau passed in */
  double F_BS[MODEL_NC], F_BN[MODEL_NC];    /* force of platform on macro cable at B_i along S_i, N_i (N) */
  double F_AN[MODEL_NC];                    /* pivot force on macro cable at A_i along N_i (N) */
  double F_bs[MODEL_NC], F_bn[MODEL_NC];    /* force of micro platform on micro cable at b_i along s_i, n_i */
  double F_an[MODEL_NC];                    /* pivot force of macro platform on micro cable at a_i along n_i */
} ModelData;

/* Table 1 defaults. */
ModelParams model_default_params(void);

/* 0 if the parameters are physically possible; else -1 and a message naming the field. */
int model_check_params(const ModelParams *p, char *err, size_t errlen);

/* Derive the constant geometry. The parameters must pass model_check_params. */
void model_init(Model *m, const ModelParams *p);

#endif
