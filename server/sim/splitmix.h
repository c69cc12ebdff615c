/* splitmix64 (Steele, Lea & Flood 2014), the one generator behind mmsim's seeded draws: a gust's
 * phases (disturbance.c), a sweep's draws (codec/sweep_json.c) and a tune's start points
 * (cli/cli_tune.c). splitmix64_mix(z) is its step from state z (z plus the golden gamma, then the
 * finalizer), also used as a hash of z. */
#ifndef MMSIM_SPLITMIX_H
#define MMSIM_SPLITMIX_H

#include <stdint.h>

#define SPLITMIX64_GAMMA 0x9e3779b97f4a7c15ULL

static inline uint64_t splitmix64_mix(uint64_t z) {
  z += SPLITMIX64_GAMMA;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/* the next number of the stream at *state, which moves on */
static inline uint64_t splitmix64_next(uint64_t *state) {
  uint64_t z = splitmix64_mix(*state);
  *state += SPLITMIX64_GAMMA;
  return z;
}

#endif
