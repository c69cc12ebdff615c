/* External force/torque disturbances [f_x, f_y, tau] (N, N, N*m) on the macro or the micro
 * platform: step, pulse, ramp, sine, gust (sum of sines with a von Karman-like spectrum) and
 * replay of a measured CSV record. Several add up. */
#ifndef MMSIM_DISTURBANCE_H
#define MMSIM_DISTURBANCE_H

#include <stddef.h>
#include <stdint.h>

#define GUST_MAX_COMPONENTS 64

/* DIST_WIND: a wind field, no force of its own (dist_eval gives zero); its drag on the bodies
 * depends on the state (sim/wind.h). */
typedef enum DistKind { DIST_STEP, DIST_PULSE, DIST_RAMP, DIST_SINE, DIST_GUST, DIST_CSV, DIST_WIND } DistKind;
typedef enum DistTarget { DIST_MACRO = 0, DIST_MICRO = 1 } DistTarget;

/* Explicit gust components per axis (x, y, torque):
 * F_j(t) = mean_j + sum_k amp[j][k] sin(2 pi f[j][k] (t - start) + phase[j][k]). */
typedef struct Gust {
  double mean[3];
  int n[3];
  double f[3][GUST_MAX_COMPONENTS];       /* Hz */
  double amp[3][GUST_MAX_COMPONENTS];     /* N or N*m */
  double phase[3][GUST_MAX_COMPONENTS];   /* rad */
} Gust;

/* A measured force record, columns t, fx, fy, tau; owned by the Disturbance that holds it. */
typedef struct ForceSeries {
  size_t n;          /* rows, >= 1 */
  double *t;         /* s, non-decreasing, n */
  double *F;         /* n x 3, row-major */
} ForceSeries;

typedef struct Disturbance {
  DistKind kind;
  DistTarget target;
  double start;      /* s, when it begins */
  double duration;   /* s; pulse: its length; ramp: the rise time; step/sine/gust/csv: <= 0 means forever */
  double F[3];       /* step, pulse: the force; ramp: the final force; sine: the amplitude */
  double freq;       /* sine: Hz */
  double phase;      /* sine: rad */
  Gust gust;         /* gust */
  ForceSeries csv;   /* csv: the record (heap, owned) */
  double scale;      /* csv: factor on the record (the paper scales by 27) */
  /* wind: gust.mean is the mean velocity (m/s, world), gust's axes x, y, z its gusts (m/s);
   * shear U(z) = U (z / shear_z_ref)^shear_alpha when shear_z_ref > 0 (sim/wind.h) */
  double shear_z_ref, shear_alpha;
} Disturbance;

/* Force of one disturbance at time t (zero before start and after it ends). */
void dist_eval(const Disturbance *d, double t, double F[3]);

/* Times at which the disturbance is discontinuous in value or slope (start, end); returns
 * how many were written (<= 2). */
int dist_breakpoints(const Disturbance *d, double t_out[2]);

/* 0 if valid, else -1 and a message naming the field. */
int dist_check(const Disturbance *d, char *err, size_t errlen);

/* Synthetic gust per axis j: N components at log-spaced f from f_min to f_max (Hz),
 * amp ~ sqrt(S(f) f) with S(f) = (1 + (f/f_c)^2)^(-5/6), scaled so sum amp^2 / 2 = sigma_j^2,
 * phases uniform in [0, 2 pi) from splitmix64(seed). 0 ok, -1 and a message on bad input. */
int gust_synthesize(const double mean[3], const double sigma[3], double f_c, double f_min,
                    double f_max, int N, uint64_t seed, Gust *out, char *err, size_t errlen);

/* Deep copy (csv rows included) and release; dist_free leaves a zero csv. 0 ok, -1 no memory. */
int dist_copy(Disturbance *dst, const Disturbance *src);
void dist_free(Disturbance *d);

/* Parse a CSV record "t,fx,fy,tau" (a header line is allowed and skipped). On error returns -1
 * and a message with the line number. The caller releases it with forceseries_free. */
int forceseries_parse(const char *text, size_t len, ForceSeries *out, char *err, size_t errlen);
void forceseries_free(ForceSeries *fs);

#endif
