/* metrics.c - figures of one sampled signal: its oscillation (extrema,
 * period, damping), its statistics over a window, its moving average over
 * a cycle and its settling time.  Pure functions on arrays t[], x[] (t
 * increasing, any spacing); see metrics.h for what each one measures. */
#include <math.h>
#include <stdlib.h>
#include "dmf/metrics.h"

#define HYSTERESIS 1e-3      /* of the signal's range: smaller wiggles are not extrema */
#define MIN_EXTREMA 5        /* two whole periods */
#define SPACING_AGREE 0.2    /* half-periods within 20 % of their median */

/* The vertex of the parabola through samples i - 1, i, i + 1 (any
 * spacing), when it lies between them: the refined extremum (*tv, *xv);
 * else the sample itself. */
static void refine(const double *t, const double *x, size_t i, double *tv, double *xv)
{
    *tv = t[i];
    *xv = x[i];
    double d0 = t[i - 1] - t[i], d2 = t[i + 1] - t[i];
    double y0 = x[i - 1] - x[i], y2 = x[i + 1] - x[i];
    double det = d0 * d2 * (d0 - d2);
    double a = (y0 * d2 - y2 * d0) / det, b = (y2 * d0 * d0 - y0 * d2 * d2) / det;
    if (a == 0 || !isfinite(a) || !isfinite(b)) return;
    double tau = -b / (2 * a);
    if (tau <= d0 || tau >= d2) return;
    *tv = t[i] + tau;
    *xv = x[i] - b * b / (4 * a);
}

typedef struct {
    double t, x;
} extremum;

/* Alternating maxima and minima of x, each confirmed once x has moved
 * back by more than h; an end sample is no turning point and is left out.
 * Returns how many went into e (room for n). */
static size_t find_extrema(const double *t, const double *x, size_t n, double h, extremum *e)
{
    size_t ne = 0, imx = 0, imn = 0;
    double mx = x[0], mn = x[0];
    int look = 0; /* 1: for a maximum, -1: a minimum, 0: either */
    for (size_t i = 1; i < n; i++) {
        if (x[i] > mx) mx = x[i], imx = i;
        if (x[i] < mn) mn = x[i], imn = i;
        size_t found = 0;
        if (look >= 0 && x[i] < mx - h) {
            found = imx;
            look = -1;
            mn = x[i], imn = i;
        } else if (look <= 0 && x[i] > mn + h) {
            found = imn;
            look = 1;
            mx = x[i], imx = i;
        } else continue;
        if (found == 0) continue; /* the first sample: where the record starts, not a peak */
        refine(t, x, found, &e[ne].t, &e[ne].x);
        ne++;
    }
    return ne;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Least-squares slope of y against x over m points. */
static double slope(const double *x, const double *y, size_t m)
{
    double mx = 0, my = 0, sxy = 0, sxx = 0;
    for (size_t k = 0; k < m; k++) mx += x[k], my += y[k];
    mx /= (double)m;
    my /= (double)m;
    for (size_t k = 0; k < m; k++) {
        sxy += (x[k] - mx) * (y[k] - my);
        sxx += (x[k] - mx) * (x[k] - mx);
    }
    return sxy / sxx;
}

/* The period and damping of the extrema e[0 .. m-1], spaced alike; *fit
 * (3 m doubles) is scratch. */
static void fit_oscillation(const extremum *e, size_t m, double *fit, dmf_oscillation *out)
{
    double *k = fit, *tk = fit + m, *la = fit + 2 * m;
    for (size_t j = 0; j < m; j++) k[j] = (double)j, tk[j] = e[j].t;
    out->period = 2 * slope(k, tk, m);
    /* The amplitude of each inner extremum about the mean of its
     * neighbours: for x = c + b t + A exp(-sigma t) cos(wd t + phi) it is
     * A' exp(-sigma t_k), c and b gone. */
    size_t na = 0;
    for (size_t j = 1; j + 1 < m; j++) {
        double a = fabs(e[j].x - (e[j - 1].x + e[j + 1].x) / 2);
        if (a > 0) tk[na] = e[j].t, la[na] = log(a), na++;
    }
    if (na < 2) {
        out->zeta = NAN;
        return;
    }
    double sigma = -slope(tk, la, na), wd = 2 * M_PI / out->period;
    out->zeta = sigma / sqrt(sigma * sigma + wd * wd);
}

void dmf_oscillation_measure(const double *t, const double *x, size_t n, dmf_oscillation *out)
{
    *out = (dmf_oscillation){NAN, NAN, 0, NULL};
    double lo = INFINITY, hi = -INFINITY;
    for (size_t i = 0; i < n; i++) lo = fmin(lo, x[i]), hi = fmax(hi, x[i]);
    if (n < 3 || !(hi > lo)) {
        out->why = n < 3 ? "fewer than 3 samples" : "constant: no oscillation";
        return;
    }
    extremum *e = malloc(sizeof *e * n);
    size_t ne = e ? find_extrema(t, x, n, HYSTERESIS * (hi - lo), e) : 0;
    double *scratch = e ? malloc(sizeof *scratch * 3 * (ne + 1)) : NULL;
    if (!scratch) {
        out->why = "out of memory";
        free(e);
        return;
    }
    /* The half-periods, and the latest longest run of them that agree with their median. */
    size_t nh = ne > 1 ? ne - 1 : 0, best = 0, best_len = 0;
    double *h = scratch;
    for (size_t j = 0; j < nh; j++) h[j] = e[j + 1].t - e[j].t;
    if (nh > 0) {
        double *sorted = scratch + nh;
        for (size_t j = 0; j < nh; j++) sorted[j] = h[j];
        qsort(sorted, nh, sizeof *sorted, by_value);
        double median = sorted[nh / 2];
        for (size_t j = 0, len = 0; j < nh; j++) {
            len = fabs(h[j] / median - 1) <= SPACING_AGREE ? len + 1 : 0;
            if (len && len >= best_len) best_len = len, best = j + 1 - len;
        }
    }
    size_t m = best_len ? best_len + 1 : 0; /* extrema e[best .. best + m - 1] */
    if (m < MIN_EXTREMA) {
        out->why = ne < MIN_EXTREMA ? "no oscillation: fewer than 5 extrema (two whole periods)"
                                    : "no regular oscillation: no 5 extrema in a row spaced alike";
    } else {
        fit_oscillation(e + best, m, scratch, out);
        out->nextrema = (int)m;
        /* The samples that one period spans, over the extrema fitted. */
        size_t i0 = 0, i1 = 0;
        while (i0 < n && t[i0] < e[best].t) i0++;
        for (i1 = i0; i1 < n && t[i1] <= e[best + m - 1].t; i1++) {}
        double per_period = (double)(i1 - i0) * out->period / (e[best + m - 1].t - e[best].t);
        if (!(per_period >= DMF_METRICS_MIN_SAMPLES_PER_PERIOD)) {
            out->period = out->zeta = NAN;
            out->nextrema = 0;
            out->why = "no oscillation of at least 8 samples a period (a faster one needs a smaller "
                       "store.dt or store.every)";
        } else if (isnan(out->zeta)) {
            out->why = "the amplitudes of the peaks could not be measured";
        }
    }
    free(e);
    free(scratch);
}

int dmf_window_stats_of(const double *t, const double *x, size_t n, double t0, dmf_window_stats *out,
                        const char **why)
{
    *out = (dmf_window_stats){NAN, NAN, NAN, NAN, NAN};
    size_t i0 = 0;
    while (i0 < n && t[i0] < t0) i0++;
    if (n - i0 < 3) {
        *why = "fewer than 3 samples in the last whole cycle";
        return -1;
    }
    /* The window's first point: t0, interpolated between the samples around it. */
    double ta = t[i0], xa = x[i0];
    if (i0 > 0 && t[i0] > t0)
        ta = t0, xa = x[i0 - 1] + (x[i0] - x[i0 - 1]) * (t0 - t[i0 - 1]) / (t[i0] - t[i0 - 1]);
    double span = t[n - 1] - ta, sum = 0, lo = xa, hi = xa;
    size_t ilo = 0, ihi = 0; /* 0: the interpolated start */
    for (size_t i = i0; i < n; i++) {
        double tp = i == i0 ? ta : t[i - 1], xp = i == i0 ? xa : x[i - 1];
        sum += (t[i] - tp) * (x[i] + xp) / 2;
        if (x[i] < lo) lo = x[i], ilo = i;
        if (x[i] > hi) hi = x[i], ihi = i;
    }
    double mean = sum / span, var = 0;
    for (size_t i = i0; i < n; i++) {
        double tp = i == i0 ? ta : t[i - 1], dp = (i == i0 ? xa : x[i - 1]) - mean, d = x[i] - mean;
        var += (t[i] - tp) * (d * d + dp * dp) / 2;
    }
    double tv;
    if (ilo > 0 && ilo + 1 < n && x[ilo - 1] >= x[ilo] && x[ilo + 1] >= x[ilo]) refine(t, x, ilo, &tv, &lo);
    if (ihi > 0 && ihi + 1 < n && x[ihi - 1] <= x[ihi] && x[ihi + 1] <= x[ihi]) refine(t, x, ihi, &tv, &hi);
    *out = (dmf_window_stats){mean, lo, hi, (hi - lo) / 2, sqrt(var / span)};
    return 0;
}

size_t dmf_cycle_mean(const double *t, const double *x, size_t n, double P, double *ym, size_t *first)
{
    /* Two running trapezoid integrals from t[0]: to t[i], and to t[j] <= t[i] - P. */
    double Ci = 0, Cj = 0;
    size_t j = 0, m = 0;
    *first = n;
    for (size_t i = 0; i < n; i++) {
        if (i > 0) Ci += (t[i] - t[i - 1]) * (x[i] + x[i - 1]) / 2;
        double a = t[i] - P;
        if (a < t[0] - 1e-9 * P) continue;
        if (a < t[0]) a = t[0];
        while (j + 1 < n && t[j + 1] <= a) {
            Cj += (t[j + 1] - t[j]) * (x[j + 1] + x[j]) / 2;
            j++;
        }
        double xa = j + 1 < n ? x[j] + (x[j + 1] - x[j]) * (a - t[j]) / (t[j + 1] - t[j]) : x[j];
        if (m == 0) *first = i;
        ym[m++] = (Ci - Cj - (a - t[j]) * (x[j] + xa) / 2) / P;
    }
    return m;
}

double dmf_settling_time(const double *t, const double *x, size_t n, double xs, double tol, double t_by,
                         const char **why)
{
    double dev = 0;
    for (size_t i = 0; i < n; i++) dev = fmax(dev, fabs(x[i] - xs));
    double band = tol * fmax(fabs(xs), dev);
    size_t i = n;
    while (i > 0 && fabs(x[i - 1] - xs) <= band) i--;
    if (i == 0) return n ? t[0] : NAN; /* never out of the band */
    size_t out = i - 1;                /* the last sample outside it */
    if (out + 1 >= n || t[out] >= t_by) {
        *why = "not within metrics.tol of its stationary value over the last whole cycle";
        return NAN;
    }
    /* Where the segment to the next sample crosses into the band. */
    double d0 = x[out] - xs, d1 = x[out + 1] - xs, edge = d0 > 0 ? band : -band;
    return t[out] + (t[out + 1] - t[out]) * (d0 - edge) / (d0 - d1);
}
