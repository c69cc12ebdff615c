/* A number in a message as it was given: the shortest %.15g..%.17g text that reads back as
 * the same double ("60.000001", not "60"; "-0.1", not "-0.10000000000000001"). */
#include "sim/sim.h"

#include <stdio.h>
#include <stdlib.h>

SimNum sim_num(double v) {
  SimNum n;
  for (int digits = 15; digits <= 17; digits++) {
    snprintf(n.s, sizeof n.s, "%.*g", digits, v);
    if (strtod(n.s, NULL) == v) break;
  }
  return n;
}
