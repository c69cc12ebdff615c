/* Winches of a robot's cables (RobotWinch, issue 23): the delivered tension tau_s is a state
 * that follows the command tau_c (after the tension limits) through a first-order lag,
 *   tau_s' = clamp(2 pi f (clamp(tau_c, 0, P/|L'|) - tau_s), -r, r),
 * and is delivered as clamp(tau_s, 0, P/|L'|): the rate limit r and the power limit
 * |tau L'| <= P of a motor, and a winch pulls but cannot push (a negative command delivers 0).
 * Prefix winch_. */
#ifndef MMSIM_WINCH_H
#define MMSIM_WINCH_H

#include "model/spatial.h"

/* The cables that have a winch (bandwidth_hz > 0), in order; their number. */
int winch_list(const Robot *r, int *cables);

/* Winch w at state tau_s, command tau_c, cable rate Ld (m/s): the tension delivered; the
 * state's rate in *rate; *limited = 1 when the rate or the power limit acts. */
double winch_step(const RobotWinch *w, double tau_c, double tau_s, double Ld, double *rate, int *limited);

/* The tensions delivered to every cable: tau_cmd's, and for the nw winches (cables wcab[k],
 * states x[k]) winch_step's, with the states' rates in rates[k]; 1 if a winch limit acted. */
int winch_deliver(const Robot *r, int nw, const int *wcab, const double *tau_cmd, const double *x, const double *Ld,
                  double *tau_app, double *rates);

#endif
