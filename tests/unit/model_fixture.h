/* Random states in the workspace of the issue: |x|,|y| <= 50 m, |phi| <= 10 deg, micro within
 * 1 m and 10 deg of the macro pose; velocities and accelerations of ordinary size. */
#ifndef MMSIM_MODEL_FIXTURE_H
#define MMSIM_MODEL_FIXTURE_H

#include "testutil.h"
#include "oracle/planar.h"

static inline Model fixture_model(void) {
  Model m;
  ModelParams p = model_default_params();
  model_init(&m, &p);
  return m;
}

static inline void fixture_random_state(uint64_t *rng, ModelData *d) {
  const double deg = M_PI / 180;
  d->q[0] = test_uniform(rng, -50, 50);
  d->q[1] = test_uniform(rng, -50, 50);
  d->q[2] = test_uniform(rng, -10, 10) * deg;
  d->q[3] = d->q[0] + test_uniform(rng, -1, 1);
  d->q[4] = d->q[1] + test_uniform(rng, -1, 1);
  d->q[5] = d->q[2] + test_uniform(rng, -10, 10) * deg;
  for (int k = 0; k < 6; k++) {
    double scale = (k % 3 == 2) ? 0.05 : 1.0;      /* rad/s vs m/s */
    d->qd[k] = test_uniform(rng, -1, 1) * scale;
    d->qdd[k] = test_uniform(rng, -1, 1) * scale;
  }
}

#endif
