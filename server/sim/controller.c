/* Decentralized PD per stage, redundancy resolution, saturation (Fig. 15). */
#include "sim/controller.h"

/* Fig. 15: W = K_P (X_d - X) + K_D (Xd_d - Xd) per stage */
static void pd_wrench(const ModelData *d, const Gains gains[2], const double q_des[MODEL_NQ],
                      const double qd_des[MODEL_NQ], double W[MODEL_NQ]) {
  for (int k = 0; k < MODEL_NQ; k++) {
    const Gains *g = &gains[k / 3];
    W[k] = g->kp[k % 3] * (q_des[k] - d->q[k]) + g->kd[k % 3] * (qd_des[k] - d->qd[k]);
  }
}

/* saturation at +-tau_max (§5.2) and the flags of each cable */
static void saturate(const Model *m, ControlOut *out) {
  for (int i = 0; i < MODEL_NT; i++) {
    double lim = i < MODEL_NC ? m->p.tau_A_max : m->p.tau_a_max, t = out->tau_cmd[i];
    out->push[i] = t < 0;
    out->saturated[i] = t > lim || t < -lim;
    out->tau[i] = t > lim ? lim : (t < -lim ? -lim : t);
  }
}

int sim_control(const Model *m, const ModelData *d, const Gains gains[2], const double q_des[MODEL_NQ],
                const double qd_des[MODEL_NQ], ResolverWork *w, ControlOut *out) {
  double J_t[MODEL_NT * MODEL_NQ];
  pd_wrench(d, gains, q_des, qd_des, out->W);
  model_total_jacobian(d, J_t);
  int rc = resolver_min_norm(w, J_t, out->W, out->tau_cmd);
  if (rc < 0) return -1;
  out->svd_used = rc == 1;
  out->infeasible = 0;
  saturate(m, out);
  return 0;
}

int sim_control_feasible(const Model *m, const ModelData *d, const Gains gains[2], const double tau_min[2],
                         const double q_des[MODEL_NQ], const double qd_des[MODEL_NQ], ResolverWork *w,
                         ControlOut *out) {
  double J_t[MODEL_NT * MODEL_NQ], tau_max[2] = {m->p.tau_A_max, m->p.tau_a_max};
  pd_wrench(d, gains, q_des, qd_des, out->W);
  model_total_jacobian(d, J_t);
  int rc = resolver_feasible(w, J_t, out->W, tau_min, tau_max, out->tau_cmd);
  if (rc < 0) return -1;
  out->svd_used = 0;
  out->infeasible = (unsigned char)rc;
  saturate(m, out);
  return 0;
}
