/* External disturbances on a body: the planar wrench [f_x, f_y, tau] (N, N, N*m), or in 3-D the
 * full wrench [f_x, f_y, f_z, m_x, m_y, m_z] (six = 1): step, pulse, ramp, sine, gust (sum of sines with a von Karman-like spectrum) and
 * replay of a measured CSV record. Several add up. */
#ifndef MMSIM_DISTURBANCE_H
#define MMSIM_DISTURBANCE_H

#include <stddef.h>
#include <stdint.h>

#define GUST_MAX_COMPONENTS 64
#define DIST_MAX_AXES 6   /* components of a full wrench */

/* DIST_WIND: a wind field, no force of its own (dist_eval gives zero); its drag on the bodies
 * depends on the state (sim/wind.h). */
typedef enum DistKind { DIST_STEP, DIST_PULSE, DIST_RAMP, DIST_SINE, DIST_GUST, DIST_CSV, DIST_WIND } DistKind;
typedef enum DistTarget { DIST_MACRO = 0, DIST_MICRO = 1 } DistTarget;

/* Explicit gust components per axis (x, y, torque; or x, y, z, mx, my, mz):
 * F_j(t) = mean_j + sum_k amp[j][k] sin(2 pi f[j][k] (t - start) + phase[j][k]). */
typedef struct Gust {
  double mean[DIST_MAX_AXES];
  int n[DIST_MAX_AXES];
  double f[DIST_MAX_AXES][GUST_MAX_COMPONENTS];       /* Hz */
  double amp[DIST_MAX_AXES][GUST_MAX_COMPONENTS];     /* N or N*m */
  double phase[DIST_MAX_AXES][GUST_MAX_COMPONENTS];   /* rad */
} Gust;

/* A measured force record, columns t, fx, fy, tau (m = 3) or t, fx, fy, fz, mx, my, mz (m = 6);
 * owned by the Disturbance that holds it. */
typedef struct ForceSeries {
  size_t n;          /* rows, >= 1 */
  int m;             /* components per row: 3 or 6 */
  double *t;         /* s, non-decreasing, n */
  double *F;         /* n x m, row-major */
} ForceSeries;

typedef struct Disturbance {
  DistKind kind;
  int target;        /* body index (DIST_MACRO, DIST_MICRO are bodies 0 and 1) */
  int six;           /* 0: F is [fx, fy, tau]; 1: [fx, fy, fz, mx, my, mz] */
  double start;      /* s, when it begins */
  double duration;   /* s; pulse: its length; ramp: the rise time; step/sine/gust/csv: <= 0 means forever */
  double F[DIST_MAX_AXES];   /* step, pulse: the force; ramp: the final force; sine: the amplitude */
  double freq;       /* sine: Hz */
  double phase;      /* sine: rad */
  Gust gust;         /* gust */
  ForceSeries csv;   /* csv: the record (heap, owned) */
  double scale;      /* csv: factor on the record (the paper scales by 27) */
  /* wind: gust.mean is the mean velocity (m/s, world), gust's axes x, y, z its gusts (m/s);
   * shear U(z) = U (z / shear_z_ref)^shear_alpha when shear_z_ref > 0 (sim/wind.h) */
  double shear_z_ref, shear_alpha;
} Disturbance;

/* Components of the disturbance's wrench: 3 or 6 (six). */
int dist_axes(const Disturbance *d);

/* Force of one disturbance at time t, dist_axes(d) values (zero before start and after it ends). */
void dist_eval(const Disturbance *d, double t, double *F);

/* Times at which the disturbance is discontinuous in value or slope (start, end); returns
 * how many were written (<= 2). */
int dist_breakpoints(const Disturbance *d, double t_out[2]);

/* 0 if valid, else -1 and a message naming the field. */
int dist_check(const Disturbance *d, char *err, size_t errlen);

/* Synthetic gust per axis j < m (3 or 6): N components at log-spaced f from f_min to f_max (Hz),
 * amp ~ sqrt(S(f) f) with S(f) = (1 + (f/f_c)^2)^(-5/6), scaled so sum amp^2 / 2 = sigma_j^2,
 * phases uniform in [0, 2 pi) from splitmix64(seed). 0 ok, -1 and a message on bad input. */
int gust_synthesize(int m, const double *mean, const double *sigma, double f_c, double f_min,
                    double f_max, int N, uint64_t seed, Gust *out, char *err, size_t errlen);

/* Deep copy (csv rows included) and release; dist_free leaves a zero csv. 0 ok, -1 no memory. */
int dist_copy(Disturbance *dst, const Disturbance *src);
void dist_free(Disturbance *d);

/* Parse a CSV record of m (3 or 6) components, "t,fx,fy,tau" or "t,fx,fy,fz,mx,my,mz" (a header
 * line is allowed and skipped). On error returns -1
 * and a message with the line number. The caller releases it with forceseries_free. */
int forceseries_parse(const char *text, size_t len, int m, ForceSeries *out, char *err, size_t errlen);
void forceseries_free(ForceSeries *fs);

#endif
