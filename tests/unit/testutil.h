/* Small helpers shared by the cmocka unit tests. */
#ifndef MMSIM_TESTUTIL_H
#define MMSIM_TESTUTIL_H

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

/* |a - b| <= tol * max(1, |a|, |b|), printing both on failure */
#define assert_close(a, b, tol) do { \
    double a_ = (a), b_ = (b), s_ = fmax(1.0, fmax(fabs(a_), fabs(b_))); \
    if (!(fabs(a_ - b_) <= (tol) * s_)) \
      fail_msg("%s = %.15g, %s = %.15g, differ by %.3g (tol %.3g)", #a, a_, #b, b_, fabs(a_ - b_), (double)(tol)); \
  } while (0)

/* deterministic uniform numbers in [lo, hi) for randomized property tests */
static inline double test_uniform(uint64_t *state, double lo, double hi) {
  uint64_t z = (*state += 0x9e3779b97f4a7c15ull);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  z ^= z >> 31;
  return lo + (hi - lo) * (double)(z >> 11) * (1.0 / 9007199254740992.0);
}

#endif
