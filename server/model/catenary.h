/* Irvine's elastic catenary (Irvine, Cable Structures, 1981; the FAST/MoorDyn `Catenary` equations,
 * docs/model.md "Catenary cables") as a force law for a force-controlled winch: given the chord
 * from A to B, the weight per unstretched metre w, the axial stiffness EA and the tension at A,
 * the unstretched length L0 and the end forces. Pure math: no I/O, no globals, no allocation.
 *
 * The plane is the vertical plane through A and B: e_z = -g/|g|, e_x the horizontal direction
 * from A to B, x >= 0 and z (either sign) the chord's components. H >= 0 is the horizontal
 * tension, V_A the vertical component at A, V_B = V_A + w L0:
 *   x = (H/w)[asinh(V_B/H) - asinh(V_A/H)] + H L0/EA
 *   z = (H/w)[sqrt(1+(V_B/H)^2) - sqrt(1+(V_A/H)^2)] + (V_A L0 + w L0^2/2)/EA
 * The winch sets T_A = sqrt(H^2 + V_A^2) = tau; of the lengths with that tension the cable takes
 * the taut branch (the shortest L0). Below T_min, the least tension of the geometry, the cable is
 * slack and delivers the T_min configuration. Forces: on the body at B F_B = -(H e_x + V_B e_z),
 * on the anchor at A F_A = H e_x + V_A e_z, so F_A + F_B = -w L0 e_z. Prefix catenary_. */
#ifndef MMSIM_CATENARY_H
#define MMSIM_CATENARY_H

/* A solution in the cable's plane. */
typedef struct CatenarySol {
  double x, z;          /* chord components the solution is for (m) */
  double w, EA;         /* N/m, N */
  double H, V_A, V_B;   /* N */
  double L0;            /* unstretched length (m) */
  double T_A, T_B;      /* end tensions (N) */
  double T_min;         /* the least T_A of this geometry (N); computed when slack, else 0 */
  int slack;            /* 1: the asked tension was below T_min, the solution is the T_min one */
  int iterations;       /* Newton iterations of this solve (all stages) */
  double flex[4];       /* d(x, z)/d(H, V) at fixed L0, row-major (m/N); symmetric */
} CatenarySol;

#define CATENARY_SHAPE_POINTS 17

/* Solve for tension tau (N, >= 0) at A. warm: the previous solution of this cable (its angle and
 * length start the Newton) or NULL for a cold start (Peyrot–Goulois). 0 on success; -1 when no
 * solution was found (out is then not a solution). Exact limits: w = 0 (straight elastic cable),
 * x = 0 (vertical chord). */
int catenary_solve(double x, double z, double w, double EA, double tau, const CatenarySol *warm,
                   CatenarySol *out);

/* The cable of unstretched length L0 (m, > 0) instead of a given tension: the closure for (H, V_A)
 * (a damped Newton from warm or Peyrot–Goulois). 0 on success, -1 when it did not converge.
 * The chord must not be vertical (x > 0) and w > 0. */
int catenary_solve_length(double x, double z, double w, double EA, double L0, const CatenarySol *warm,
                          CatenarySol *out);

/* The vertical plane of the chord A -> B for gravity g: e_x, e_z (unit), and x, z. With g = 0,
 * e_z = (0, 0, 1). With a vertical chord e_x is some horizontal unit vector. */
void catenary_frame(const double A[3], const double B[3], const double g[3], double ex[3],
                    double ez[3], double *x, double *z);

/* End forces in the world: F_A on the anchor at A, F_B on the body at B (N). */
void catenary_forces(const CatenarySol *c, const double ex[3], const double ez[3], double F_A[3],
                     double F_B[3]);

/* K_B = dF_B/dB at fixed L0 (N/m), 3x3 row-major, world frame: the in-plane block is the inverse
 * of the flexibility, the lateral one H/x (the plane turns with B). Symmetric, negative
 * semidefinite. */
void catenary_stiffness(const CatenarySol *c, const double ex[3], const double ez[3], double K[9]);

/* dF_B/dB at fixed tension T_A (the winch's law), 3x3 row-major, world frame; dL0 (may be NULL)
 * gets dL0/dB at fixed tension (m/m, world; zero for a slack or weightless cable). For a slack
 * cable K is the fixed-L0 law of its T_min configuration, not the derivative of that
 * configuration (which moves L0 as well). */
void catenary_stiffness_tau(const CatenarySol *c, const double ex[3], const double ez[3], double K[9],
                            double dL0[3]);

/* The end forces' rates with the winch's tension at a fixed chord (the third column of
 * catenary_stiffness_tau's system): dF_B/dT_A, dF_A/dT_A (world, per N) and dL0/dT_A (m/N; may be
 * NULL). Zero for a slack cable (it holds its T_min configuration). */
void catenary_tension_rate(const CatenarySol *c, const double ex[3], const double ez[3], double dF_B[3],
                           double dF_A[3], double *dL0);

/* The largest distance of the curve from the chord (m). */
double catenary_sag(const CatenarySol *c);

/* The point at unstretched arc length s from A, in the plane (m). */
void catenary_point(const CatenarySol *c, double s, double *x, double *z);

/* CATENARY_SHAPE_POINTS world points at s = k L0 / 16, k = 0..16, from A. */
void catenary_shape(const CatenarySol *c, const double A[3], const double ex[3], const double ez[3],
                    double pts[][3]);

#endif
