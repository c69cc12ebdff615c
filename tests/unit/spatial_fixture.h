/* A generic two-stage spatial robot with heavy cables, gravity and an off-centre load, dim-2
 * chains of other shapes than the paper's, and random states of them: the fixture of
 * test_spatial.c and test_spatial_sim.c. */
#ifndef MMSIM_SPATIAL_FIXTURE_H
#define MMSIM_SPATIAL_FIXTURE_H

#include "model/spatial.h"
#include "testutil.h"

static inline void fixture_robot(Robot *r, uint64_t *rng) {
  memset(r, 0, sizeof *r);
  r->dim = 3;
  r->n_bodies = 2;
  r->n_cables = 16;
  double mass[2] = {2500, 500}, z0[2] = {50, 40};
  for (int j = 0; j < 2; j++) {
    RobotBody *b = &r->body[j];
    b->name[0] = (char)('A' + j);
    b->mass = mass[j];
    double d = j ? 2e3 : 3.5e4;
    b->inertia[0] = d; b->inertia[4] = 1.3 * d; b->inertia[8] = 0.8 * d;
    b->inertia[1] = b->inertia[3] = 0.05 * d;
    b->inertia[2] = b->inertia[6] = -0.03 * d;
    b->inertia[5] = b->inertia[7] = 0.02 * d;
    b->p0[2] = z0[j];
    b->q0[0] = 1.0;
  }
  for (int i = 0; i < 16; i++) {
    RobotCable *c = &r->cable[i];
    int micro = i >= 8;
    double th = 2 * M_PI * (i % 8) / 8.0 + test_uniform(rng, -0.2, 0.2);
    double R0 = micro ? 5.0 : 60.0, R1 = micro ? 1.0 : 3.0;
    c->anchor = micro ? 0 : ROBOT_GROUND;
    c->body = micro;
    c->A0[0] = R0 * cos(th);
    c->A0[1] = R0 * sin(th);
    c->A0[2] = micro ? -2.0 : test_uniform(rng, 0, 5);
    c->B0[0] = R1 * cos(th + 0.7);
    c->B0[1] = R1 * sin(th + 0.7);
    c->B0[2] = (i % 2 ? 1 : -1) * (micro ? 0.5 : 1.0);
    c->rho = micro ? 10.0 : 20.0;     /* heavy, so that every cable term counts */
    c->tau_min = -1e5;
    c->tau_max = 1e5;
  }
  r->gravity[2] = -9.81;
  r->n_loads = 1;
  r->load[0] = (RobotLoad){.body = 0, .point = {0.3, 0.1, 0.5}, .force = {10, -20, 30000}};
}

/* a random pose near home, random velocities and accelerations, in d's inputs */
static inline void fixture_state(const Robot *r, SpatialData *d, uint64_t *rng) {
  spatial_home(r, d);
  for (int j = 0; j < r->n_bodies; j++) {
    double rv[3], dq[4], q0[4];
    memcpy(q0, d->q[j], sizeof q0);
    for (int k = 0; k < 3; k++) {
      d->p[j][k] += test_uniform(rng, -2, 2);
      rv[k] = test_uniform(rng, -0.3, 0.3);
      d->v[j][k] = test_uniform(rng, -1, 1);
      d->w[j][k] = test_uniform(rng, -0.5, 0.5);
      d->a[j][k] = test_uniform(rng, -1, 1);
      d->alpha[j][k] = test_uniform(rng, -0.5, 0.5);
    }
    spatial_quat_from_rotvec(rv, dq);
    spatial_quat_mul(dq, q0, d->q[j]);
  }
}

/* a dim-2 robot of another shape than the paper's: a chain of n_bodies bodies, stage j carrying
 * cables[j] crossed cables from the ground (j = 0) or body j - 1, heavy, with in-plane gravity */
static inline void fixture_planar_chain(Robot *r, int n_bodies, const int *cables, uint64_t *rng) {
  memset(r, 0, sizeof *r);
  r->dim = 2;
  r->n_bodies = n_bodies;
  for (int j = 0; j < n_bodies; j++) {
    RobotBody *b = &r->body[j];
    b->name[0] = (char)('A' + j);
    b->mass = 2500.0 / (1 + 4 * j);
    b->inertia[0] = b->inertia[4] = b->inertia[8] = 3.5e5 / (1 + 100 * j);
    b->q0[0] = 1.0;
    double R0 = j ? 10.0 / j : 900.0, R1 = 8.0 / (1 + j);
    for (int k = 0; k < cables[j]; k++) {
      RobotCable *c = &r->cable[r->n_cables++];
      double th = 2 * M_PI * k / cables[j] + test_uniform(rng, -0.2, 0.2), cross = k % 2 ? -M_PI / 2 : M_PI / 2;
      *c = (RobotCable){.anchor = j ? j - 1 : ROBOT_GROUND, .body = j, .rho = j ? 10.0 : 20.0, .tau_min = -1e5, .tau_max = 1e5};
      c->A0[0] = R0 * cos(th), c->A0[1] = R0 * sin(th);
      c->B0[0] = R1 * cos(th + cross), c->B0[1] = R1 * sin(th + cross);
    }
  }
  r->gravity[1] = -9.81;
}

/* a random pose in the plane (yaw only), random planar velocities and accelerations */
static inline void fixture_planar_state(const Robot *r, SpatialData *d, uint64_t *rng) {
  memset(d, 0, sizeof *d);
  for (int j = 0; j < r->n_bodies; j++) {
    d->p[j][0] = test_uniform(rng, -2, 2), d->p[j][1] = test_uniform(rng, -2, 2);
    double psi = test_uniform(rng, -0.3, 0.3);
    d->q[j][0] = cos(0.5 * psi), d->q[j][3] = sin(0.5 * psi);
    d->v[j][0] = test_uniform(rng, -1, 1), d->v[j][1] = test_uniform(rng, -1, 1), d->w[j][2] = test_uniform(rng, -0.5, 0.5);
    d->a[j][0] = test_uniform(rng, -1, 1), d->a[j][1] = test_uniform(rng, -1, 1), d->alpha[j][2] = test_uniform(rng, -1, 1);
  }
}

#endif
