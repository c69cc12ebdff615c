/* Absurd robots refused at load (robot_sanity.c): physical bounds on the numbers of a robot
 * file (docs/robot.schema.json) and one evaluation of the spatial model at a scenario's start
 * state. Messages name the robot field ("bodies[0].mass: must be in [1e-06, 1e+09] kg ..."). */
#ifndef MMSIM_ROBOT_SANITY_H
#define MMSIM_ROBOT_SANITY_H

#include <stddef.h>
#include "sim/spatial_sim.h"

#define ROBOT_MASS_MIN 1e-6        /* kg */
#define ROBOT_MASS_MAX 1e9         /* kg */
#define ROBOT_INERTIA_MAX 1e15     /* kg m^2, each entry */
#define ROBOT_LENGTH_MAX 1e5       /* m, each coordinate of a position or point */
#define ROBOT_DENSITY_MAX 1e5      /* kg/m */
#define ROBOT_FORCE_MAX 1e12       /* N: tension limits, loads */
#define ROBOT_GRAVITY_MAX 1e3      /* m/s^2, each component */
#define SSIM_COND_MAX 1e14         /* largest condition number of the mass matrix at the start */

/* 0 if every number of r is within its bound, else -1 and "FIELD: ..." in err. */
int ssim_robot_bounds(const Robot *r, char *err, size_t errlen);
/* The number of r largest relative to its bound: its field path (e.g. "bodies[1].inertia") and
 * value. */
void ssim_robot_suspect(const Robot *r, char *path, size_t n, double *value);
/* The spatial model once at def's start state (the trajectory's first poses, at rest): mass
 * matrix, bias (the residual at rest) and cable wrenches finite, the mass matrix positive
 * definite with condition number <= SSIM_COND_MAX, the static tensions (least squares) finite.
 * 0, or -1 with "robot.FIELD: the model at the start state gives ..." naming the figure and the
 * suspect field. */
int ssim_check_start(const SpatialDef *def, char *err, size_t errlen);

#endif
