/* Decentralized PD per stage, pseudo-inverse redundancy resolution, saturation (Fig. 15). */
#include "sim/controller.h"

int sim_control(const Model *m, const ModelData *d, const Gains gains[2], const double q_des[MODEL_NQ],
                const double qd_des[MODEL_NQ], ResolverWork *w, ControlOut *out) {
  for (int k = 0; k < MODEL_NQ; k++) {
    const Gains *g = &gains[k / 3];
    out->W[k] = g->kp[k % 3] * (q_des[k] - d->q[k]) + g->kd[k % 3] * (qd_des[k] - d->qd[k]);
  }
  double J_t[MODEL_NT * MODEL_NQ];
  model_total_jacobian(d, J_t);
  int rc = resolver_min_norm(w, J_t, out->W, out->tau_cmd);
  if (rc < 0) return -1;
  out->svd_used = rc == 1;
  for (int i = 0; i < MODEL_NT; i++) {
    double lim = i < MODEL_NC ? m->p.tau_A_max : m->p.tau_a_max, t = out->tau_cmd[i];
    out->push[i] = t < 0;
    out->saturated[i] = t > lim || t < -lim;
    out->tau[i] = t > lim ? lim : (t < -lim ? -lim : t);
  }
  return 0;
}
