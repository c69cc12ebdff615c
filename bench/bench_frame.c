/* make bench (issue 20, "the frame/CSV writers"): the state frames a room writes each tick, of the
 * paper robot (scenarios/paper.json, the short form's view and its tail) and of the LAR on catenary
 * tethers (scenarios/lar-catenary.json, bodies, 16 cables and their curves), at t = 1 s; CPU time
 * per frame, best of 5 rounds. And the LAR room's hello, once per connection: its robot written
 * for each hello (robot_json NULL) and the text a room keeps (codec_robot_text, once). */
#include "codec/codec.h"
#include "codec/frame.h"

#include <stdio.h>
#include <stdlib.h>

#include "bench.h"

#define N_FRAMES 5000

static char buf[FRAME_SPATIAL_MAX];

/* us per frame (best of 5) and its length */
static double frame_us(const Robot *r, const SpatialFrame *f, int short_view, int *len) {
  FrameMeta m = {.seq = 1234, .wall_time = 1718000000.5, .time_scale = 1, .rtf = 1};
  double best = 1e300;
  for (int round = 0; round < 5; round++) {
    double t0 = cpu_s();
    for (int i = 0; i < N_FRAMES; i++) {
      m.seq++;
      *len = short_view ? codec_encode_short_state_head(buf, sizeof buf, r, f, &m, FRAME_F_ALL)
                        : codec_encode_spatial_state_head(buf, sizeof buf, r, f, &m, FRAME_F_ALL);
      *len += codec_encode_state_tail(buf + *len, sizeof buf - (size_t)*len, 3, "\"q-1\"");
    }
    double us = 1e6 * (cpu_s() - t0) / N_FRAMES;
    if (us < best) best = us;
  }
  return best;
}

/* us per hello of the spatial def (best of 5), its robot's text kept or not */
static double hello_us(const SpatialDef *d, const char *kept) {
  CommandLimits lim = codec_command_limits(d->force_limit);
  HelloInfo h = {.lim = &lim, .server = "mmsim", .client_id = 1, .robot = &d->robot, .spatial = d, .robot_json = kept};
  double best = 1e300;
  for (int round = 0; round < 5; round++) {
    double t0 = cpu_s();
    for (int i = 0; i < N_FRAMES / 10; i++) codec_encode_hello(buf, sizeof buf, &h);
    double us = 1e6 * (cpu_s() - t0) / (N_FRAMES / 10);
    if (us < best) best = us;
  }
  return best;
}

int main(void) {
  static SimDef planar;
  static SpatialDef paper, lar;
  char err[2048];
  if (codec_load_scenario_file("scenarios/paper.json", &planar, err, sizeof err) ||
      ssim_def_from_planar(&planar, &paper, err, sizeof err) ||
      codec_load_spatial_scenario_file("scenarios/lar-catenary.json", &lar, err, sizeof err)) {
    fprintf(stderr, "bench_frame: %s\n", err);
    return 1;
  }
  SpatialSim *a = ssim_create(&paper, err, sizeof err), *b = a ? ssim_create(&lar, err, sizeof err) : NULL;
  if (!a || !b || ssim_advance(a, 1.0) || ssim_advance(b, 1.0)) {
    fprintf(stderr, "bench_frame: %s\n", a && b ? ssim_error(a) : err);
    return 1;
  }
  int n_paper, n_lar;
  double us_paper = frame_us(&paper.robot, ssim_frame(a), 1, &n_paper);
  double us_lar = frame_us(&lar.robot, ssim_frame(b), 0, &n_lar);
  printf("state frames (CPU, best of 5 x %d): paper %.2f us (%d bytes), LAR on catenaries %.2f us (%d bytes)\n",
         N_FRAMES, us_paper, n_paper, us_lar, n_lar);
  char *kept = codec_robot_text(&lar.robot);
  if (!kept) return fprintf(stderr, "bench_frame: out of memory\n"), 1;
  double fresh = hello_us(&lar, NULL), cached = hello_us(&lar, kept);
  printf("hello of the LAR on catenaries (CPU, best of 5 x %d): %.1f us with its robot written, %.1f us with the "
         "room's kept text\n", N_FRAMES / 10, fresh, cached);
  free(kept);
  ssim_destroy(a);
  ssim_destroy(b);
  codec_spatial_scenario_free(&paper);
  codec_spatial_scenario_free(&lar);
  codec_scenario_free(&planar);
  return 0;
}
