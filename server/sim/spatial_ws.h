/* The workspace of a dim-2 robot's bodies (the paper's |G| < R_A - R_B, |g - G| < R_a - R_b of
 * §2, for any planar robot): a body's centre stays inside the disc about the centroid of its
 * cables' anchors whose radius is the anchors' least distance from that centroid less the
 * attachments' largest distance from the body's centre. Outside it a platform has crossed its
 * cables and the run cannot go on (IDA is told the state is fatal). Bodies whose cables are
 * anchored on more than one frame, or whose disc is empty, and every body of a dim-3 robot, have
 * none, and so does a robot without Robot.workspace. Prefix ssim_ws_. */
#ifndef MMSIM_SPATIAL_WS_H
#define MMSIM_SPATIAL_WS_H

#include <stddef.h>
#include "model/spatial.h"

typedef struct SsimWorkspace {
  int n;                                  /* bodies with a workspace */
  int body[ROBOT_MAX_BODIES];             /* which */
  int frame[ROBOT_MAX_BODIES];            /* their anchors' frame: a body index or ROBOT_GROUND */
  double c[ROBOT_MAX_BODIES][3];          /* the anchors' centroid in that frame (m) */
  double radius[ROBOT_MAX_BODIES];        /* m */
} SsimWorkspace;

/* The workspaces of robot r's bodies. */
void ssim_ws_init(const Robot *r, SsimWorkspace *w);

/* 1 if a body's centre is outside its workspace at d's pose (spatial_kinematics done), with a
 * message naming the body in msg; else 0. */
int ssim_ws_outside(const Robot *r, const SsimWorkspace *w, const SpatialData *d, char *msg, size_t n);

#endif
