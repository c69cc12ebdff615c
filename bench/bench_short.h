/* Shared by bench_sim and bench_sweep: a short-form scenario on the generic model, as `mmsim run`
 * runs it (ssim_def_from_planar). */
#ifndef MMSIM_BENCH_SHORT_H
#define MMSIM_BENCH_SHORT_H

#include "sim/spatial_sim.h"

static inline SpatialSim *bench_short_sim(const SimDef *def, char *err, size_t errlen) {
  static SpatialDef sd;
  if (ssim_def_from_planar(def, &sd, err, errlen)) return NULL;
  SpatialSim *s = ssim_create(&sd, err, errlen);
  for (int i = 0; i < sd.n_dist; i++) dist_free(&sd.dist[i]);
  return s;
}

#endif
