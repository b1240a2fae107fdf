/* run_metrics.c - every metric of every variable of a run, from its
 * samples (a trace in memory or the rows of the store, through one column
 * reader), and the metric names KIND_VAR. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/metrics.h"

static const dmf_metric_kind_info kinds[DMF_NMETRIC_KINDS] = {
#define DMF_METRIC_ROW(kind, unit, help) {#kind, unit, help},
    DMF_METRIC_KINDS(DMF_METRIC_ROW)
#undef DMF_METRIC_ROW
};

const dmf_metric_kind_info *dmf_metric_kind_at(int kind)
{
    return kind >= 0 && kind < DMF_NMETRIC_KINDS ? &kinds[kind] : NULL;
}

int dmf_metric_parse(const char *name, int *kind, int *var)
{
    for (int k = 0; k < DMF_NMETRIC_KINDS; k++) {
        size_t len = strlen(kinds[k].name);
        if (strncmp(name, kinds[k].name, len) != 0 || name[len] != '_') continue;
        int v = dmf_var_find(name + len + 1);
        if (v < 0) return -1;
        *kind = k;
        *var = v;
        return 0;
    }
    return -1;
}

void dmf_metric_name(int kind, int var, char *buf, size_t n)
{
    snprintf(buf, n, "%s_%s", kinds[kind].name, dmf_var_at(var)->name);
}

const char *dmf_metric_unit(int kind, int var)
{
    return kinds[kind].unit ? kinds[kind].unit : dmf_var_at(var)->unit;
}

/* Columns of at most this many bytes at a time: a long run's variables
 * are read in several passes rather than all at once (a run of 10 000
 * samples in one, of the most a trace holds, 1e7, in 16 of 3 variables). */
#define COLUMN_BUDGET ((size_t)256 << 20)

typedef struct {
    size_t n;
    dmf_columns_fn fill;
    void *ctx;
    int block;        /* variables per pass */
    int first;        /* the block in cols, -1: none */
    double *cols, *t, *work;
} columns;

/* Variable k's column (reading its block when another is in). */
static const double *column(columns *c, int k, char *err, size_t n)
{
    int first = k - k % c->block;
    if (first != c->first) {
        int count = DMF_NVARS - first < c->block ? DMF_NVARS - first : c->block;
        if (c->fill(c->ctx, first, count, c->cols, c->n, err, n) != 0) return NULL;
        c->first = first;
    }
    return c->cols + (size_t)(k - first) * c->n;
}

static void set_all(dmf_var_metrics *m, const char *why)
{
    for (int k = 0; k < DMF_NMETRIC_KINDS; k++) m->value[k] = NAN, m->why[k] = why;
}

/* The signal whose oscillation and settling count: x, or with a flapping
 * wing its cycle mean: *ts, *xs, *m samples. */
static void signal_of(columns *c, const double *x, double P, const double **ts, const double **xs, size_t *m)
{
    *ts = c->t;
    *xs = x;
    *m = c->n;
    if (P > 0) {
        size_t first;
        *m = dmf_cycle_mean(c->t, x, c->n, P, c->work, &first);
        *ts = c->t + first;
        *xs = c->work;
    }
}

/* Pass 1: the final value and the oscillation of variable k. */
static void measure_oscillation(columns *c, const double *x, double P, dmf_var_metrics *m)
{
    size_t n = c->n, finite = 0;
    for (size_t i = 0; i < n; i++) finite += isfinite(x[i]) != 0;
    if (finite < n) {
        set_all(m, finite ? "not finite in every sample" : "no value: an output of another aero model");
        return;
    }
    m->value[DMF_METRIC_final] = x[n - 1];
    const double *ts, *xs;
    size_t ns;
    signal_of(c, x, P, &ts, &xs, &ns);
    dmf_oscillation o;
    if (ns == 0) o = (dmf_oscillation){NAN, NAN, 0, "the run is shorter than one flapping period"};
    else dmf_oscillation_measure(ts, xs, ns, &o);
    m->value[DMF_METRIC_period] = o.period;
    m->value[DMF_METRIC_freq] = 1 / o.period;
    m->value[DMF_METRIC_zeta] = o.zeta;
    m->why[DMF_METRIC_period] = m->why[DMF_METRIC_freq] = m->why[DMF_METRIC_zeta] = o.why;
}

/* Pass 2: the statistics over the window and the settling time. */
static void measure_window(columns *c, const double *x, double P, double t0, const char *no_window, double tol,
                           dmf_var_metrics *m)
{
    if (isnan(m->value[DMF_METRIC_final])) return; /* not finite: said in pass 1 */
    static const int stat_kinds[] = {DMF_METRIC_mean, DMF_METRIC_min, DMF_METRIC_max, DMF_METRIC_amp,
                                     DMF_METRIC_rms};
    dmf_window_stats w;
    const char *why = no_window;
    if (!no_window) dmf_window_stats_of(c->t, x, c->n, t0, &w, &why);
    else w = (dmf_window_stats){NAN, NAN, NAN, NAN, NAN};
    double v[] = {w.mean, w.min, w.max, w.amp, w.rms};
    for (int j = 0; j < 5; j++) {
        m->value[stat_kinds[j]] = v[j];
        m->why[stat_kinds[j]] = isnan(v[j]) ? why : NULL;
    }
    m->why[DMF_METRIC_settle] = why;
    if (isnan(w.mean)) return;
    const double *ts, *xs;
    size_t ns;
    signal_of(c, x, P, &ts, &xs, &ns);
    /* The stationary value: the mean over the last whole cycle (with a
     * flapping wing, the last cycle mean: the same). */
    m->why[DMF_METRIC_settle] = NULL;
    m->value[DMF_METRIC_settle] = dmf_settling_time(ts, xs, ns, w.mean, tol, t0, &m->why[DMF_METRIC_settle]);
}

int dmf_run_metrics_compute(size_t n, dmf_columns_fn fill, void *ctx, double P, double tol,
                            dmf_run_metrics *out, char *err, size_t errlen)
{
    out->window_start = out->cycle = NAN;
    snprintf(out->cycle_of, sizeof out->cycle_of, "no samples");
    for (int k = 0; k < DMF_NVARS; k++) set_all(&out->var[k], "the run has no samples");
    if (n == 0) return 0;
    columns c = {n, fill, ctx, 1, -1, NULL, NULL, NULL};
    size_t per_var = n * sizeof(double);
    c.block = per_var * DMF_NVARS <= COLUMN_BUDGET ? DMF_NVARS : COLUMN_BUDGET / per_var > 0
              ? (int)(COLUMN_BUDGET / per_var) : 1;
    c.cols = malloc(per_var * (size_t)c.block);
    c.t = malloc(per_var);
    c.work = malloc(per_var);
    int rc = -1;
    if (!c.cols || !c.t || !c.work) {
        snprintf(err, errlen, "out of memory for the metrics of %zu samples", n);
        goto done;
    }
    if (fill(ctx, DMF_VAR_t, 1, c.t, n, err, errlen) != 0) goto done;
    for (int k = 0; k < DMF_NVARS; k++) {
        const double *x = column(&c, k, err, errlen);
        if (!x) goto done;
        measure_oscillation(&c, x, P, &out->var[k]);
    }
    /* The window: the last whole cycle of the flapping, else of the
     * longest oscillation measured, else the last tenth. */
    double span = c.t[n - 1] - c.t[0], cycle = P;
    const char *no_window = NULL;
    if (P > 0) {
        snprintf(out->cycle_of, sizeof out->cycle_of, "the flapping period");
        if (span < P * (1 - 1e-9)) no_window = "the run is shorter than one flapping period";
    } else {
        /* The longest, as measured in the first variable (the state comes
         * first) within 1 % of it: the same oscillation seen in many. */
        int longest = -1;
        double T_max = 0;
        for (int k = 0; k < DMF_NVARS; k++) {
            double T = out->var[k].value[DMF_METRIC_period]; /* NAN compares false */
            if (T <= span && T > T_max) T_max = T;
        }
        for (int k = 0; k < DMF_NVARS && longest < 0; k++) {
            double T = out->var[k].value[DMF_METRIC_period];
            if (T_max > 0 && T <= span && T >= 0.99 * T_max) longest = k, cycle = T;
        }
        if (longest >= 0) snprintf(out->cycle_of, sizeof out->cycle_of, "the oscillation of %s",
                                   dmf_var_at(longest)->name);
        else cycle = NAN, snprintf(out->cycle_of, sizeof out->cycle_of, "no oscillation: the last tenth");
    }
    out->cycle = cycle;
    out->window_start = no_window ? NAN : c.t[n - 1] - (isnan(cycle) ? span / 10 : cycle);
    for (int k = 0; k < DMF_NVARS; k++) {
        const double *x = column(&c, k, err, errlen);
        if (!x) goto done;
        measure_window(&c, x, P, out->window_start, no_window, tol, &out->var[k]);
    }
    rc = 0;
done:
    free(c.cols);
    free(c.t);
    free(c.work);
    return rc;
}

double dmf_flap_period(const dmf_vehicle *v, const dmf_case *c)
{
    const dmf_aero_type *aero = dmf_aero_models[c->aero];
    if (!aero->motion_period) return 0;
    dmf_aero_setup setup = dmf_aero_setup_of(v, c);
    return aero->motion_period(&setup);
}

typedef struct {
    const dmf_trace *trace;
    const dmf_vehicle *vehicle;
} trace_columns;

static int fill_from_trace(void *ctx, int first, int count, double *cols, size_t n, char *err, size_t errlen)
{
    (void)err, (void)errlen;
    const trace_columns *tc = ctx;
    double var[DMF_NVARS];
    for (size_t i = 0; i < n; i++) {
        dmf_vars_eval(&tc->trace->s[i], tc->vehicle, var);
        for (int j = 0; j < count; j++) cols[(size_t)j * n + i] = var[first + j];
    }
    return 0;
}

int dmf_trace_metrics(const dmf_trace *trace, const dmf_vehicle *v, double flap_period, double tol,
                      dmf_run_metrics *out, char *err, size_t errlen)
{
    trace_columns tc = {trace, v};
    return dmf_run_metrics_compute(trace->n, fill_from_trace, &tc, flap_period, tol, out, err, errlen);
}
