/* The simulator's disturbance of a client's disturbance command (command.h): a gust or a wind
 * synthesized from its spectrum (sim/disturbance.h gust_synthesize), then checked. */
#include "codec/command.h"
#include "sim/disturbance.h"

#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

int codec_dist_build(const DistSpec *spec, double t_now, Disturbance *out, char *err,
                     size_t errlen) {
  memset(out, 0, sizeof *out);
  out->kind = spec->kind;
  out->target = spec->target;
  out->six = spec->six;
  out->start = t_now + spec->delay;
  out->duration = spec->duration;
  out->scale = 1.0;
  memcpy(out->F, spec->F, sizeof out->F);
  if (spec->kind == DIST_SINE) {
    out->freq = spec->freq_hz;
    out->phase = spec->phase_deg * DEG;
  }
  out->shear_z_ref = spec->shear_z_ref;
  out->shear_alpha = spec->shear_alpha;
  if ((spec->kind == DIST_GUST || spec->kind == DIST_WIND) &&
      gust_synthesize(spec->six ? 6 : 3, spec->mean, spec->sigma, spec->f_c_hz, spec->f_min_hz, spec->f_max_hz,
                      spec->n, spec->seed, &out->gust, err, errlen))
    return -1;
  return dist_check(out, err, errlen);
}
