/* The limits of a run every entry point shares (mmsim run, sweep, tune, workspace, serve
 * --scenario, create_room): planar and spatial definitions are checked by this one function,
 * so a scenario one of them refuses is refused by all, with the same message. */
#include "sim/sim.h"

#include <math.h>
#include <stdio.h>

int sim_check_run(const SimRunLimits *r, char *err, size_t errlen) {
  if (!(isfinite(r->rtol) && r->rtol > 0.0))
    return snprintf(err, errlen, "rtol: must be finite and > 0 (got %s)", sim_num(r->rtol).s), -1;
  if (!(r->rtol >= SIM_RTOL_MIN && r->rtol <= SIM_RTOL_MAX))
    return snprintf(err, errlen, "rtol: must be in [%g, %g] (got %s)", SIM_RTOL_MIN, SIM_RTOL_MAX, sim_num(r->rtol).s), -1;
  if (!(isfinite(r->atol) && r->atol > 0.0))
    return snprintf(err, errlen, "atol: must be finite and > 0 (got %s)", sim_num(r->atol).s), -1;
  if (!(r->atol >= SIM_ATOL_MIN && r->atol <= SIM_ATOL_MAX))
    return snprintf(err, errlen, "atol: must be in [%g, %g] (got %s)", SIM_ATOL_MIN, SIM_ATOL_MAX, sim_num(r->atol).s), -1;
  if (!(isfinite(r->max_step) && r->max_step >= 0.0))
    return snprintf(err, errlen, "max_step: must be finite and >= 0 (got %s)", sim_num(r->max_step).s), -1;
  if (r->max_steps < 1 || r->max_steps > SIM_MAX_STEPS_MAX)
    return snprintf(err, errlen, "max_steps: must be in 1..%ld (got %ld)", SIM_MAX_STEPS_MAX, r->max_steps), -1;
  if (r->method != SIM_METHOD_IDA && r->method != SIM_METHOD_RK2 && r->method != SIM_METHOD_RK4)
    return snprintf(err, errlen, "method: must be ida, rk2 or rk4"), -1;
  if (!(isfinite(r->dt) && r->dt >= 0.0 && r->dt <= SIM_DT_MAX))
    return snprintf(err, errlen, "dt: must be finite and in [0, %g] s (got %s)", SIM_DT_MAX, sim_num(r->dt).s), -1;
  if (!(isfinite(r->duration) && r->duration > 0.0))
    return snprintf(err, errlen, "duration: must be finite and > 0 (got %s)", sim_num(r->duration).s), -1;
  if (!(isfinite(r->output_rate) && r->output_rate > 0.0 && r->output_rate <= SIM_OUTPUT_RATE_MAX))
    return snprintf(err, errlen, "output_rate: must be in (0, %g] Hz (got %s)", SIM_OUTPUT_RATE_MAX, sim_num(r->output_rate).s), -1;
  /* the samples k / output_rate up to the duration, and the end */
  if (floor(r->duration * r->output_rate + 1e-9) + 2 > (double)SIM_MAX_SAMPLES)
    return snprintf(err, errlen, "duration: duration x output_rate gives more than %ld samples (got %s s x %s Hz)",
                    SIM_MAX_SAMPLES, sim_num(r->duration).s, sim_num(r->output_rate).s), -1;
  return 0;
}
