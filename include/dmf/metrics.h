/* metrics.h - figures of a run from its samples: for every variable its
 * final value, its mean, extremes, amplitude and rms over the last whole
 * cycle, and, where it oscillates or settles, the period, frequency,
 * damping ratio and settling time.  The signal functions are pure, on
 * arrays t[] (increasing, any spacing) and x[]; NAN marks what cannot be
 * measured, with the reason in a static string. */
#ifndef DMF_METRICS_H
#define DMF_METRICS_H

#include <stddef.h>
#include "dmf/vars.h"

/* The kinds of metric, named KIND_VAR in the store: X(kind, unit, help);
 * unit NULL: the variable's own. */
#define DMF_METRIC_KINDS(X)                                                                  \
    X(final, NULL, "the value at the end of the run")                                        \
    X(mean, NULL, "time average over the last whole cycle")                                  \
    X(min, NULL, "least value over the last whole cycle")                                    \
    X(max, NULL, "largest value over the last whole cycle")                                  \
    X(amp, NULL, "half the peak-to-peak over the last whole cycle")                          \
    X(rms, NULL, "rms of the deviation from the mean over the last whole cycle")             \
    X(period, "s", "period of the oscillation (of the cycle mean when the wing flaps)")      \
    X(freq, "Hz", "1 / period")                                                              \
    X(zeta, "", "damping ratio, from the decay of successive peaks (negative: growing)")     \
    X(settle, "s", "time after which the variable (its cycle mean when the wing flaps) stays " \
                   "within metrics.tol of its stationary value")

enum dmf_metric_kind {
#define DMF_METRIC_ENUM(kind, unit, help) DMF_METRIC_##kind,
    DMF_METRIC_KINDS(DMF_METRIC_ENUM)
#undef DMF_METRIC_ENUM
    DMF_NMETRIC_KINDS
};

typedef struct {
    const char *name, *unit, *help;
} dmf_metric_kind_info;

const dmf_metric_kind_info *dmf_metric_kind_at(int kind); /* NULL outside the table */
/* "mean_alpha": kind and variable index, 0; -1 when it names no metric. */
int dmf_metric_parse(const char *name, int *kind, int *var);
void dmf_metric_name(int kind, int var, char *buf, size_t n);
const char *dmf_metric_unit(int kind, int var);

/* ---- signals ---------------------------------------------------------- */

/* The fewest samples a period must span to be measured: fewer cannot
 * place its peaks (and a faster oscillation may alias to a slower one). */
#define DMF_METRICS_MIN_SAMPLES_PER_PERIOD 8

/* The oscillation of x: extrema found with a hysteresis of 1e-3 of the
 * range of x (smaller wiggles are noise), each refined by the parabola
 * through its sample and the two beside it; the period from the latest
 * run of at least 5 extrema whose spacings agree to 20 %, fitted by least
 * squares; zeta from the decay of the amplitudes of those extrema about
 * the mean of their neighbours (which a linear drift does not change),
 * fitted on a log scale: x = c + A exp(-sigma t) cos(wd t + phi) gives
 * period 2 pi / wd and zeta sigma / sqrt(sigma^2 + wd^2) exactly. */
typedef struct {
    double period, zeta;   /* s, -; NAN: not measured */
    int nextrema;          /* in the run measured */
    const char *why;       /* why period is NAN, else NULL */
} dmf_oscillation;
void dmf_oscillation_measure(const double *t, const double *x, size_t n, dmf_oscillation *out);

/* Over [t0, t[n-1]], t0 interpolated: the time average and rms deviation
 * (trapezoids: exact over whole periods of a sampled sine), the extremes
 * (refined by parabolas at interior peaks) and half their difference.
 * -1 (all NAN) with why when the window holds fewer than 3 samples. */
typedef struct {
    double mean, min, max, amp, rms;
} dmf_window_stats;
int dmf_window_stats_of(const double *t, const double *x, size_t n, double t0, dmf_window_stats *out,
                        const char **why);

/* The moving average of x over one period P (trapezoids), ym[k] at
 * t[*first + k], for the samples at least P after t[0]; returns their
 * count (0: the samples span less than P).  ym has room for n. */
size_t dmf_cycle_mean(const double *t, const double *x, size_t n, double P, double *ym, size_t *first);

/* The settling time: after it x stays within tol * max(|xs|, the largest
 * |x - xs|) of its stationary value xs (the second term gives a variable
 * that settles at zero a band).  t[0] when x never leaves the band; NAN
 * with why when x is outside it at or after t_by (the start of the last
 * whole cycle: a variable must hold its band over it to be settled). */
double dmf_settling_time(const double *t, const double *x, size_t n, double xs, double tol, double t_by,
                         const char **why);

/* ---- a run -------------------------------------------------------------- */

/* Fill cols[j * n + i] with variable first + j (0 <= j < count) of sample
 * i; 0, or -1 with err. */
typedef int (*dmf_columns_fn)(void *ctx, int first, int count, double *cols, size_t n, char *err,
                              size_t errlen);

typedef struct {
    double value[DMF_NMETRIC_KINDS];
    const char *why[DMF_NMETRIC_KINDS]; /* why value is NAN */
} dmf_var_metrics;

typedef struct {
    double window_start, cycle;  /* the window [window_start, end]; cycle: its period (NAN: the last tenth) */
    char cycle_of[64];           /* "the flapping period", "the oscillation of VAR", "no oscillation: ..." */
    dmf_var_metrics var[DMF_NVARS];
} dmf_run_metrics;

/* Every metric of every variable of a run of n samples (columns from
 * fill).  flap_period > 0: the wing flaps with that period (the window is
 * its last whole cycle, oscillation and settling are of the cycle mean);
 * else the window is the last whole period of the run's dominant
 * oscillation (the longest period measured), or its last tenth.  tol: a
 * fraction.  0, or -1 with err (out of memory, a failed fill). */
int dmf_run_metrics_compute(size_t n, dmf_columns_fn fill, void *ctx, double flap_period, double tol,
                            dmf_run_metrics *out, char *err, size_t errlen);

/* The period of the prescribed motion of the wing of vehicle v in case c
 * (the aero model's: 1 / flap.f when it flaps), 0 when it does not flap. */
double dmf_flap_period(const dmf_vehicle *v, const dmf_case *c);

/* The same for the samples of a trace (variables of vehicle v). */
int dmf_trace_metrics(const dmf_trace *trace, const dmf_vehicle *v, double flap_period, double tol,
                      dmf_run_metrics *out, char *err, size_t errlen);

#endif
