/* The LAR of scenarios/lar-spatial.json as a test group's fixture, and its design wind on the
 * lumped tethers made extreme from a given time (test_spatial_move, _sim, _refuse, _rk.c).
 * Static inline: a file that leaves one out gets no warning. */
#ifndef MMSIM_LAR_FIXTURE_H
#define MMSIM_LAR_FIXTURE_H

#include "codec/codec.h"
#include "sim/spatial_sim.h"
#include "testutil.h"

/* the group's setup: 0, or -1 with the loader's message on stderr; and its teardown */
static inline int lar_load(SpatialDef *lar) {
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-spatial.json", lar, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  return 0;
}

static inline int lar_free(SpatialDef *lar) {
  codec_spatial_scenario_free(lar);
  return 0;
}

/* def: lar-wind.json on the lumped robot, its wind's mean x speed (m/s) from start (s) on */
static inline void lar_wind_lumped(SpatialDef *def, double start, double speed) {
  static Robot lumped;
  char err[2048];
  if (codec_load_spatial_scenario_file("scenarios/lar-wind.json", def, err, sizeof err) ||
      codec_load_robot_file("robots/lar-lumped.json", &lumped, err, sizeof err))
    fail_msg("%s", err);
  def->robot = lumped;
  int w = -1;
  for (int i = 0; i < def->n_dist; i++)
    if (def->dist[i].kind == DIST_WIND) w = i;
  assert_true(w >= 0);
  def->dist[w].start = start;
  def->dist[w].gust.mean[0] = speed;
}

#endif
