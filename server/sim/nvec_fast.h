/* The serial N_Vector kernels IDA spends its time in, compiled with the project's flags (issue
 * 22). Debian 12's SUNDIALS 6.4.1 (libsundials_ida, libsundials_nvecserial) is built without
 * optimisation: a linear sum of 938 states (the LAR on lumped tethers) took about 20 machine
 * instructions an element, and the vector operations were 45 % of a lumped run (callgrind).
 * nvf_use replaces the operations of one serial vector (its clones, IDA's work vectors, copy
 * them): linear sum, scale, const, product, quotient, abs, inverse, add-const, dot product, max
 * norm, WRMS norms and the linear combination. Each computes exactly what SUNDIALS' own serial
 * kernel (and, for the linear combination, its fallback of a scale and linear sums) computes,
 * in the same order: the results do not change by a bit. Prefix nvf_. */
#ifndef MMSIM_NVEC_FAST_H
#define MMSIM_NVEC_FAST_H

#include <nvector/nvector_serial.h>

/* Install the kernels in v's operations (before IDAInit: IDA clones v). */
void nvf_use(N_Vector v);

#endif
