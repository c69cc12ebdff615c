/* The spatial (6-DOF) model of a chain of rigid bodies hung on cables, described by a robot file
 * (docs/robot.md): the laws of the planar model (docs/model.md) in 3-D. Math only: no I/O, no
 * globals, no allocation. Robot is constant after robot_check(); SpatialData holds one state and
 * every stage result computed from it, sized by the compile-time capacities below and filled up
 * to the robot's counts.
 *
 * Frames and signs (docs/model.md, "The spatial model"):
 *   body j: position p (m, world), unit quaternion q = (w, x, y, z) body -> world, linear velocity
 *           v and angular velocity w (world frame); accelerations a, alpha (world frame)
 *   tau    one tension per cable (N, positive pulls): at the winch end A it pulls the attached
 *          body at B toward A and the anchor body at A toward B
 *   F_ext  [fx, fy, fz, mx, my, mz] per body, world frame, moment about the CoM
 *   residual r = M [a; alpha] + h + W tau - F_ext, 6 rows per body (force, then moment about the
 *          CoM), body-major; the wrench the cables apply is -W tau. */
#ifndef MMSIM_SPATIAL_H
#define MMSIM_SPATIAL_H

#include <stddef.h>
#include "model/model.h"

#define ROBOT_MAX_BODIES 8
#define ROBOT_MAX_CABLES 64
#define ROBOT_MAX_LOADS 16
#define ROBOT_MAX_DOF (6 * ROBOT_MAX_BODIES)
#define ROBOT_GROUND (-1)
#define ROBOT_AIR_DENSITY 1.225   /* kg/m^3, ISA sea level: the air of a robot that names none */

typedef struct RobotBody {
  char name[32];
  double mass;                 /* kg */
  double inertia[9];           /* about the CoM in the body frame, row-major (kg m^2) */
  double p0[3];                /* home position of the CoM (m, world); the body frame is at the CoM */
  double q0[4];                /* home orientation (unit quaternion, body -> world) */
  double drag_area, drag_cd;   /* "drag": {"area" (m^2), "cd"}: 1/2 rho_air cd A |u| u at the CoM in a
                                  wind (sim/wind.h); 0: none */
} RobotBody;

/* How a cable behaves: a straight rigid rod (the paper's law, spatial_dyn.c), Irvine's elastic
 * catenary (model/catenary.h: quasi-static, sags under its weight, stretches by EA) or MoorDyn's
 * lumped-mass line (model/lumped.h: N segments, node states, tether dynamics; issue 22). */
typedef enum RobotCableModel { ROBOT_CABLE_RIGID = 0, ROBOT_CABLE_CATENARY = 1, ROBOT_CABLE_LUMPED = 2 } RobotCableModel;
/* A winch that cannot deliver any tension at once (issue 23, docs/robot.md): the delivered
 * tension follows the command through a first-order lag of bandwidth_hz, its rate limited to
 * rate_max and its power |tau L'| to power_max. bandwidth_hz 0: no winch model (the tension is
 * applied as commanded; rate_max and power_max then 0). INFINITY: that limit is absent. */
typedef struct RobotWinch {
  double bandwidth_hz;         /* Hz, > 0 */
  double rate_max;             /* N/s, > 0 */
  double power_max;            /* W, > 0 */
} RobotWinch;
#define ROBOT_CABLE_NAME 16

typedef struct RobotCable {
  char name[ROBOT_CABLE_NAME]; /* "L1", ...: the robot file's, or its stage's initial and count */
  int anchor;                  /* body index of the winch, or ROBOT_GROUND */
  double A0[3];                /* winch point A in the anchor's frame (world for the ground) (m) */
  int body;                    /* body the cable is attached to */
  double B0[3];                /* attachment point B in that body's frame (m) */
  double rho;                  /* linear density (kg/m) */
  double tau_min, tau_max;     /* tension limits (N) */
  RobotCableModel model;
  double EA;                   /* axial stiffness (N): > 0 for a catenary or lumped cable; a rigid cable's
                                  dynamics ignore it (the workspace's stiffness uses it); 0 when
                                  the file gives none */
  RobotWinch winch;            /* zero: none */
  double diameter;             /* m, for a wind's drag on the cable (issue 22); 0: none */
  double cd[2];                /* drag coefficients [normal C_dn, tangential C_dt]; default [1.2, 0.008] */
  int segments;                /* a lumped cable's N (2..200, default 20); 0 for the others */
  double damping_ratio;        /* a lumped cable's zeta of its segments' axial modes (default 1) */
} RobotCable;

/* A constant force (world frame) at a point of a body (body frame), e.g. buoyancy. */
typedef struct RobotLoad {
  int body;
  double point[3];             /* m, body frame */
  double force[3];             /* N, world frame */
} RobotLoad;

typedef struct Robot {
  char name[64];
  int dim;                     /* 2 (the planar model) or 3 */
  int n_bodies, n_cables, n_loads;
  RobotBody body[ROBOT_MAX_BODIES];
  RobotCable cable[ROBOT_MAX_CABLES];
  RobotLoad load[ROBOT_MAX_LOADS];
  double gravity[3];           /* m/s^2, world frame */
  double air_density;          /* kg/m^3, for drag in a wind (default ROBOT_AIR_DENSITY) */
  int workspace;               /* 1: a dim-2 robot's bodies end the run when they leave their anchors'
                                  disc (the paper's §2 bound, sim/spatial_ws.h); robot_from_params sets
                                  it, a robot file by its key "workspace" (default 0) */
} Robot;

/* One state and its stage results. Fill the inputs, then run the stages in order. */
typedef struct SpatialData {
  /* inputs, per body (world frame) */
  double p[ROBOT_MAX_BODIES][3], q[ROBOT_MAX_BODIES][4];
  double v[ROBOT_MAX_BODIES][3], w[ROBOT_MAX_BODIES][3];
  double a[ROBOT_MAX_BODIES][3], alpha[ROBOT_MAX_BODIES][3];

  /* computed by spatial_kinematics */
  double R[ROBOT_MAX_BODIES][9];        /* rotation of the normalized q, row-major */
  double Iw[ROBOT_MAX_BODIES][9];       /* R I R^T, world-frame inertia about the CoM */
  double A[ROBOT_MAX_CABLES][3], B[ROBOT_MAX_CABLES][3];   /* cable ends in the world (m) */
  double rA[ROBOT_MAX_CABLES][3];       /* A - p_anchor (0 for the ground) */
  double rB[ROBOT_MAX_CABLES][3];       /* B - p_body */
  double L[ROBOT_MAX_CABLES];           /* |B - A| (m) */
  double S[ROBOT_MAX_CABLES][3];        /* unit vector A -> B */

  /* computed by spatial_velocity */
  double vA[ROBOT_MAX_CABLES][3], vB[ROBOT_MAX_CABLES][3];
  double Ld[ROBOT_MAX_CABLES];          /* m/s */
  double Om[ROBOT_MAX_CABLES][3];       /* angular velocity of the cable across it, S x (vB - vA) / L */

  /* computed by spatial_residual */
  double aA[ROBOT_MAX_CABLES][3], aB[ROBOT_MAX_CABLES][3];
  double Ldd[ROBOT_MAX_CABLES];         /* m/s^2 */
  double fA[ROBOT_MAX_CABLES][3];       /* force of the winch (anchor body or ground) on the cable at A (N) */
  double fB[ROBOT_MAX_CABLES][3];       /* force of the attached body on the cable at B (N) */
} SpatialData;

/* 0 if the robot is physically possible and its bodies form chains that hang on the ground
 * (every body carried by at least 7 cables of one anchor, anchors earlier in the list; a dim-2
 * robot's points, gravity and loads in z = 0); else -1 and a message naming the field
 * ("cables[3].body: ..."). */
int robot_check(const Robot *r, char *err, size_t errlen);

/* The paper's 2x4RPR as a robot (z = 0, gravity zero, no loads), in the planar model's cable
 * order: macro cables 0..3 (ground -> body 0), micro cables 4..7 (body 0 -> body 1). */
void robot_from_params(const ModelParams *p, Robot *r);

/* A dim-2 robot of the paper's shape back to the planar model's parameters; -1 and a message
 * naming the field when the robot has another shape (the planar model has exactly that one). */
int robot_to_params(const Robot *r, ModelParams *p, char *err, size_t errlen);

/* 6 * n_bodies. */
int spatial_ndof(const Robot *r);

/* The rows of the residual in which a robot moves: all 6 per body in 3-D; for dim 2, the
 * force along x, y and the moment about z (rows 6j + 0, 1, 5), the plane's three degrees of
 * freedom. A dim-2 robot has every point, force and the gravity in z = 0, so at a pose in the
 * plane the other three rows of W, of the static load and of the residual of a planar motion
 * are zero (docs/model.md, "Other planar robots"). Fills rows (up to ROBOT_MAX_DOF), returns
 * their number: 6 or 3 per body. */
int spatial_dof_rows(const Robot *r, int *rows);

/* 1 if the robot has dim 2 and the state in d lies in its plane z = 0 (p, v, a in the plane;
 * q, w, alpha about z only); robot_check refuses a dim-2 robot whose points, gravity or loads
 * leave the plane. The stages then compute the plane's components only (the same arithmetic
 * without its zero terms; out-of-plane components 0), else the 3-D ones. */
int spatial_in_plane(const Robot *r, const SpatialData *d);

/* Inputs at the home pose, at rest. */
void spatial_home(const Robot *r, SpatialData *d);

/* Stages; each needs the previous ones. */
void spatial_kinematics(const Robot *r, SpatialData *d);   /* uses p, q */
void spatial_velocity(const Robot *r, SpatialData *d);     /* uses v, w */

/* The residual the Newton–Euler way: point accelerations -> cable end forces from the cable laws
 * -> body equations. Uses a, alpha. tau (n_cables) and F_ext (6 per body) may be NULL (zero).
 * r has 6 * n_bodies rows. */
void spatial_residual(const Robot *r, SpatialData *d, const double *tau, const double *F_ext,
                      double *res);

/* cols = the derivatives of spatial_residual at d's state along body b's velocity e_c and, times cj,
 * its rate (c = 0..2 of v, 3..5 of w; the pose and the tensions held): the Jacobian columns of b's
 * velocities, exact (the residual is quadratic in the velocities and linear in the
 * accelerations). 3-D (not spatial_in_plane); needs kinematics and velocity done. Column c at
 * cols + 6 n_bodies c. */
void spatial_residual_rates(const Robot *r, const SpatialData *d, int b, double cj, double *cols);

/* dres = the derivative of spatial_residual(r, d, tau, F_ext) along a translation e_k of body b's
 * position, the rest of the state held (a Jacobian column of a position; exact). 3-D (not
 * spatial_in_plane); d after spatial_kinematics, spatial_velocity and spatial_residual (its aA, aB).
 * tau may be NULL (zero). dres has 6 n_bodies rows. */
void spatial_residual_shift(const Robot *r, const SpatialData *d, const double *tau, int b, int k, double *dres);

/* dres = the derivative of spatial_residual(r, d, tau, F_ext) along a turn of body b about its CoM
 * by e_k in the world frame (q -> exp(eps e_k) (x) q), the rest of the state held (world-frame
 * velocities and accelerations). 3-D (not spatial_in_plane); d after spatial_kinematics,
 * spatial_velocity and spatial_residual with this tau (its aA, aB, fA, fB). tau may be NULL. */
void spatial_residual_turn(const Robot *r, const SpatialData *d, const double *tau, int b, int k, double *dres);

/* The same physics as r = M [a; alpha] + h + W tau - F_ext (an independent route, assembled
 * from the cable laws in acceleration-affine form). Needs kinematics and velocity done; does
 * not read a, alpha. M is row-major n x n and h has n rows, n = 6 n_bodies. */
void spatial_mass_bias(const Robot *r, const SpatialData *d, double *M, double *h);

/* The static load: r at the pose with zero velocity, acceleration and tension and no F_ext
 * (weights of bodies and cables, loads). Needs spatial_kinematics only. res has n rows. */
void spatial_static_load(const Robot *r, const SpatialData *d, double *res);

/* W, row-major n x n_cables: column i is the wrench map of cable i's tension. */
void spatial_wrench_matrix(const Robot *r, const SpatialData *d, double *W);
/* The same matrix by columns (W transposed, column i at Wt + n i, n = 6 n_bodies), every entry the
 * same number. */
void spatial_wrench_columns(const Robot *r, const SpatialData *d, double *Wt);

/* Statics with the winches locked (spatial_stiff.c, docs/workspace.md). The 3x3 end stiffnesses
 * of cable i at rest under tension tau: KB = dF_B/du, KA = dF_A/du, u = B - A, where F_B and F_A
 * are the forces the attached body and the anchor apply on the cable at B and A (the residual's
 * sign: spatial_static_load's end forces plus +tau S at B, -tau S at A; for a catenary minus
 * Irvine's end forces, model/catenary.h). One case per cable model: a rigid cable's tension
 * changes by EA / L per metre of stretch (cable[i].EA; 0 gives the geometric part alone); a
 * catenary (solved for the winch tension tau) keeps its unstretched length: KB = -K_B of
 * catenary_stiffness, KA = -KB (NaN when it does not solve). Needs spatial_kinematics. */
void spatial_cable_stiffness(const Robot *r, const SpatialData *d, int i, double tau, double KB[9], double KA[9]);

/* K = d res / d x at the pose in d, res = static load + W tau (spatial_static_load,
 * spatial_wrench_matrix; a catenary cable's rod terms replaced by its end forces, as in
 * spatial_cat.h's plant), x = [dp; dtheta] per body (world frame; a small rotation dtheta turns
 * R into exp([dtheta]x) R), each cable's tension following spatial_cable_stiffness from tau.
 * K is row-major n x n, n = 6 n_bodies; an equilibrium is stable where K is positive definite
 * (the wrench on the bodies is -K x). Needs spatial_kinematics. */
void spatial_stiffness(const Robot *r, const SpatialData *d, const double *tau, double *K);

/* Quaternion helpers (w, x, y, z). */
void spatial_quat_to_rot(const double q[4], double R[9]);           /* normalizes q first */
/* a (x) b; inline: the residual's q' rows, the controller's rotation errors and the kinematics
 * call it at every evaluation */
static inline void spatial_quat_mul(const double a[4], const double b[4], double o[4]) {
  double w = a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3];
  double x = a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2];
  double y = a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1];
  double z = a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0];
  o[0] = w;
  o[1] = x;
  o[2] = y;
  o[3] = z;
}
/* Rotation vector (axis * angle, |angle| <= pi) of the unit quaternion q. */
void spatial_quat_to_rotvec(const double q[4], double rv[3]);
/* Z-Y-X Euler angles [roll, pitch, yaw] (rad) of q (normalized first): R = Rz(yaw) Ry(pitch) Rx(roll). */
void spatial_quat_to_euler(const double q[4], double euler[3]);
/* Unit quaternion of the rotation vector rv. */
void spatial_quat_from_rotvec(const double rv[3], double q[4]);

#endif
