/* The planar workspace of each body (spatial_ws.h; the paper's §2 bound |G| < R_A - R_B). */
#include "sim/spatial_ws.h"

#include <math.h>
#include <stdio.h>

void ssim_ws_init(const Robot *r, SsimWorkspace *w) {
  w->n = 0;
  if (r->dim != 2 || !r->workspace) return;
  for (int j = 0; j < r->n_bodies; j++) {
    int n = 0, frame = 0, mixed = 0;
    double c[3] = {0, 0, 0}, reach = 0, b_max = 0;
    for (int i = 0; i < r->n_cables; i++) {
      const RobotCable *k = &r->cable[i];
      if (k->body != j) continue;
      if (n && k->anchor != frame) mixed = 1;
      frame = k->anchor;
      for (int a = 0; a < 3; a++) c[a] += k->A0[a];
      b_max = fmax(b_max, hypot(k->B0[0], k->B0[1]));
      n++;
    }
    if (n < 2 || mixed) continue;
    for (int a = 0; a < 3; a++) c[a] /= n;
    reach = INFINITY;
    for (int i = 0; i < r->n_cables; i++)
      if (r->cable[i].body == j) reach = fmin(reach, hypot(r->cable[i].A0[0] - c[0], r->cable[i].A0[1] - c[1]));
    if (!(reach - b_max > 0)) continue;
    w->body[w->n] = j;
    w->frame[w->n] = frame;
    for (int a = 0; a < 3; a++) w->c[w->n][a] = c[a];
    w->radius[w->n] = reach - b_max;
    w->n++;
  }
}

int ssim_ws_outside(const Robot *r, const SsimWorkspace *w, const SpatialData *d, char *msg, size_t n) {
  for (int k = 0; k < w->n; k++) {
    int j = w->body[k], f = w->frame[k];
    double c[2] = {w->c[k][0], w->c[k][1]};
    if (f != ROBOT_GROUND) {   /* the centroid rides on body f: p_f + R_f c */
      const double *R = d->R[f], *cf = w->c[k];
      c[0] = d->p[f][0] + R[0] * cf[0] + R[1] * cf[1] + R[2] * cf[2];
      c[1] = d->p[f][1] + R[3] * cf[0] + R[4] * cf[1] + R[5] * cf[2];
    }
    double dist = hypot(d->p[j][0] - c[0], d->p[j][1] - c[1]);
    if (dist >= w->radius[k]) {
      snprintf(msg, n, "%s left the workspace (its centre %.6g m from its anchors' centroid, >= %.6g m: their "
               "least distance from it less its attachments' largest)", r->body[j].name, dist, w->radius[k]);
      return 1;
    }
  }
  return 0;
}
