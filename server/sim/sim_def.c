/* The paper's scenario as a SimDef (§5.2) and validation of any SimDef before a run; the gust
 * components are those of shared/data/paper_gust.json, embedded so the server needs no file. */
#include "sim/sim.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* paper_gust.json: mean [800, 400, 0] N, sigma 300 N on x and y, 20 log-spaced components */
#define PAPER_GUST_N 20
static const double gust_f[PAPER_GUST_N] = {
  0.01, 0.01321620729433604, 0.01746681352468613,
  0.023084502831376422, 0.030508957470615824, 0.04032127062657409,
  0.0532894270971826, 0.07042841151127738, 0.09307964859438446,
  0.12301599307073394, 0.16258048649414264, 0.214869741152059,
  0.28397630403459395, 0.3753089700800592, 0.4960161148001826,
  0.6555451794530399, 0.8663820982454096, 1.1450285406513152,
  1.5132934551178858, 2.0,
};
/* the same amplitudes on x and y (shared/data/paper_gust.json) */
static const double gust_amp[PAPER_GUST_N] = {
  52.133358530618594, 59.74977284991326, 68.3258243607015,
  77.83620510765171, 88.10996725905528, 98.72423690381164,
  108.89419154041643, 117.46273525823473, 123.14782440007431,
  125.06306403187934, 123.16779623829767, 118.22616440466784,
  111.34454986291016, 103.52423173966251, 95.47175564530984,
  87.609825450182, 80.15887426466261, 73.21541824219447,
  66.80671192682362, 60.9239124785969,
};
static const double gust_phase_x[PAPER_GUST_N] = {
  1.4283943561583687, 1.9902513459909192, 5.009994925965566,
  4.249033411174092, 2.4574137818395254, 2.091131581594794,
  3.7592847696959626, 1.1732854913333977, 4.227050891068932,
  5.917521925323705, 1.559773826730817, 5.961996111458747,
  4.192376561720188, 0.6025444999137793, 2.776160498594735,
  5.569917604228404, 4.382229582899701, 2.051289502718167,
  4.611406652360773, 1.3831487182800304,
};
static const double gust_phase_y[PAPER_GUST_N] = {
  0.5126738004932451, 1.0046536913573871, 2.136912485076464,
  2.9228947883412615, 1.673972690480249, 5.125674311942554,
  1.214504466744003, 0.8134781971706994, 0.5759466200934087,
  3.7609137488070523, 5.370501774993424, 3.780097746297077,
  5.855855577151994, 4.553935598931003, 5.407003393519571,
  5.839201620264605, 3.431787907253297, 5.89157295746918,
  3.110100952334358, 1.720167637720885,
};

/* §5.2: Table 1 model, Fig. 16 trajectory, PD gains K_P = 1e6 I, K_D = 1e8 I (macro) and
 * K_p = 1e5 I, K_d = 1e7 I (micro), J_t pseudo-inverse resolution, wind gust on the macro
 * platform standing in for the scaled Penticton record of §5.1. */
SimDef sim_default_def(void) {
  SimDef def;
  memset(&def, 0, sizeof def);
  snprintf(def.name, sizeof def.name, "paper");
  def.params = model_default_params();
  def.traj = traj_paper();

  def.n_dist = 1;
  Disturbance *d = &def.dist[0];
  d->kind = DIST_GUST;
  d->target = DIST_MACRO;
  d->start = 0.0;
  d->duration = 0.0;
  d->scale = 1.0;
  d->gust.mean[0] = 800.0;
  d->gust.mean[1] = 400.0;
  d->gust.mean[2] = 0.0;
  d->gust.n[0] = PAPER_GUST_N;
  d->gust.n[1] = PAPER_GUST_N;
  d->gust.n[2] = 0;
  for (int k = 0; k < PAPER_GUST_N; k++) {
    d->gust.f[0][k] = gust_f[k];
    d->gust.f[1][k] = gust_f[k];
    d->gust.amp[0][k] = gust_amp[k];
    d->gust.amp[1][k] = gust_amp[k];
    d->gust.phase[0][k] = gust_phase_x[k];
    d->gust.phase[1][k] = gust_phase_y[k];
  }

  for (int j = 0; j < 3; j++) {
    def.gains[SIM_MACRO].kp[j] = 1e6;
    def.gains[SIM_MACRO].kd[j] = 1e8;
    def.gains[SIM_MICRO].kp[j] = 1e5;
    def.gains[SIM_MICRO].kd[j] = 1e7;
  }
  def.resolver = SIM_RESOLVER_PINV;
  def.tau_min[SIM_MACRO] = 100.0;
  def.tau_min[SIM_MICRO] = 1.0;
  def.rtol = 1e-8;   /* the tracking errors (1e-5..1e-4 m on 1 m poses) converge to 4 digits */
  def.atol = 1e-8;
  def.max_step = 0.0;
  def.max_steps = 500000;
  def.duration = 15.0;
  def.output_rate = 100.0;
  def.end_mode = SIM_END_RESTART;
  def.force_limit = 1e5;
  return def;
}

/* v finite and > 0 (or >= 0 when zero_ok), else a message naming field */
static int check_num(double v, int zero_ok, const char *field, char *err, size_t errlen) {
  if (isfinite(v) && (v > 0.0 || (zero_ok && v == 0.0))) return 0;
  snprintf(err, errlen, "%s: must be finite and %s (got %s)", field, zero_ok ? ">= 0" : "> 0", sim_num(v).s);
  return -1;
}

int sim_check_def(const SimDef *def, char *err, size_t errlen) {
  static const char *const stage_name[2] = {"macro", "micro"};
  char sub[256], field[64];

  if (!memchr(def->name, '\0', sizeof def->name)) {
    snprintf(err, errlen, "name: must be shorter than %zu characters", sizeof def->name);
    return -1;
  }
  if (model_check_params(&def->params, sub, sizeof sub)) {
    snprintf(err, errlen, "params.%s", sub);
    return -1;
  }
  if (traj_check(&def->traj, err, errlen)) return -1;

  if (def->n_dist < 0 || def->n_dist > SIM_MAX_DIST) {
    snprintf(err, errlen, "n_dist: must be in 0..%d (got %d)", SIM_MAX_DIST, def->n_dist);
    return -1;
  }
  for (int i = 0; i < def->n_dist; i++) {
    if (dist_check(&def->dist[i], sub, sizeof sub)) {
      /* "disturbance.duration: ..." becomes "disturbances[i].duration: ..." */
      const char *rest = strncmp(sub, "disturbance.", 12) == 0 ? sub + 12 : sub;
      snprintf(err, errlen, "disturbances[%d].%s", i, rest);
      return -1;
    }
    if (def->dist[i].target > DIST_MICRO || def->dist[i].six) {
      snprintf(err, errlen, "disturbances[%d].target: the planar form takes [fx, fy, tau] on macro or micro", i);
      return -1;
    }
  }

  for (int s = 0; s < 2; s++) {
    for (int j = 0; j < 3; j++) {
      snprintf(field, sizeof field, "gains.%s.kp[%d]", stage_name[s], j);
      if (check_num(def->gains[s].kp[j], 1, field, err, errlen)) return -1;
      snprintf(field, sizeof field, "gains.%s.kd[%d]", stage_name[s], j);
      if (check_num(def->gains[s].kd[j], 1, field, err, errlen)) return -1;
    }
  }
  if (def->resolver != SIM_RESOLVER_PINV && def->resolver != SIM_RESOLVER_FEASIBLE) {
    snprintf(err, errlen, "resolver: unknown resolver %d", (int)def->resolver);
    return -1;
  }
  double tau_max[2] = {def->params.tau_A_max, def->params.tau_a_max};
  for (int s = 0; s < 2; s++) {
    snprintf(field, sizeof field, "tau_min[%d]", s);
    if (check_num(def->tau_min[s], 1, field, err, errlen)) return -1;
    if (!(def->tau_min[s] < tau_max[s])) {
      snprintf(err, errlen, "tau_min[%d]: must be below the %s force limit %s = %g N (got %s)", s,
               stage_name[s], s == 0 ? "tau_A_max" : "tau_a_max", tau_max[s], sim_num(def->tau_min[s]).s);
      return -1;
    }
  }
  SimRunLimits run = {def->duration, def->output_rate, def->rtol, def->atol, def->max_step, def->max_steps, def->method, def->dt};
  if (sim_check_run(&run, err, errlen)) return -1;
  if (def->end_mode != SIM_END_HOLD && def->end_mode != SIM_END_RESTART) {
    snprintf(err, errlen, "end_mode: unknown end mode %d", (int)def->end_mode);
    return -1;
  }
  if (check_num(def->force_limit, 0, "force_limit", err, errlen)) return -1;
  return 0;
}
