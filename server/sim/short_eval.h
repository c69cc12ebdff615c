/* The short form's view of the generic model at one state (`mmsim model --params`): the paper's
 * planar coordinates q = [x_G, y_G, phi, x_g, y_g, psi] in, every stage result out under the
 * paper's names (model.h's ModelData: L, alpha, l, beta and their rates, J_M, J_m, J_Mm, J_t,
 * the residual of eq 89, the mass matrix and the bias), all computed by the generic model
 * (model/spatial.h) and read off its rows x, y, moment about z. The robot is the short form's
 * (robot_from_params): dim 2, body 0 hung on the ground by cables 0..3, body 1 on body 0 by
 * cables 4..7. Prefix short_eval. */
#ifndef MMSIM_SHORT_EVAL_H
#define MMSIM_SHORT_EVAL_H

#include "model/model.h"
#include "model/spatial.h"

typedef struct ShortEval {
  /* q, qd, qdd; B, a, b, L, S, l, s; Ld, alphad, ld, betad; Ldd, alphadd, ldd, betadd; J_M, J_m,
   * J_Mm (the members the generic model gives; the others 0) */
  ModelData d;
  double alpha[MODEL_NC], beta[MODEL_NC];              /* the cables' angles (rad, eqs 9, 14) */
  double residual[MODEL_NQ];                           /* eq (89), rows 86-88 then 83-85 */
  double mass[MODEL_NQ * MODEL_NQ], bias[MODEL_NQ];    /* row-major */
  double J_t[MODEL_NT * MODEL_NQ];                     /* eq (37), row-major 8x6: W's rows transposed */
} ShortEval;

/* The planar state as the generic one: positions in z = 0, yaw quaternions, world-frame rates. */
void short_eval_state(const double q[MODEL_NQ], const double qd[MODEL_NQ], const double qdd[MODEL_NQ], SpatialData *d);

/* Every stage at q, qd, qdd with tensions tau (8: tau_A then tau_a; NULL: 0) and disturbances
 * F_D, F_d (3 each on bodies 0 and 1, [fx, fy, mz]; NULL: 0). sd is the generic state's scratch. */
void short_eval(const Robot *r, const double q[MODEL_NQ], const double qd[MODEL_NQ], const double qdd[MODEL_NQ],
                const double tau[MODEL_NT], const double F_D[3], const double F_d[3], SpatialData *sd, ShortEval *out);

#endif
