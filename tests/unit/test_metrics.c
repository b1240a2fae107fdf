/* test_metrics.c - the signal metrics against analytic signals: a damped
 * sinusoid of known period and damping ratio sampled at several rates, a
 * pure sine (amplitude A, rms A / sqrt 2), a constant, a ramp, a first-
 * order decay (settling time tau ln(1 / tol)), and the names KIND_VAR. */
#include "testutil.h"
#include <stdlib.h>
#include "dmf/metrics.h"
#include "dmf/store.h"

#define NMAX 200001

static double t[NMAX], x[NMAX];

/* x = c + A exp(-sigma t) cos(wd t + phi) on [0, tend] every dt. */
static size_t damped(double T, double zeta, double dt, double tend, double c, double phi)
{
    double wd = 2 * M_PI / T, sigma = zeta * wd / sqrt(1 - zeta * zeta);
    size_t n = (size_t)llround(tend / dt) + 1;
    for (size_t i = 0; i < n; i++) {
        t[i] = (double)i * dt;
        x[i] = c + 3 * exp(-sigma * t[i]) * cos(wd * t[i] + phi);
    }
    return n;
}

/* Period and zeta of a damped sinusoid (the Jetstar's phugoid) at 8 to
 * 1000 samples a period, not a whole number of them (the peaks fall at
 * every phase between samples): the error of the parabolic peaks falls
 * as the sampling gets finer (3e-5 and 8e-4 at 8, 6e-7 and 2e-6 at 50). */
static void test_damped_sinusoid(void **state)
{
    (void)state;
    const double T = 81.3, zeta = 0.0558;
    const double per[] = {8, 20, 50, 1000}, tol_T[] = {2e-4, 2e-5, 2e-6, 1e-8},
                 tol_z[] = {3e-3, 1e-4, 1e-5, 3e-8};
    for (int k = 0; k < 4; k++) {
        size_t n = damped(T, zeta, T / (per[k] + 0.37), 600, -136.33, 0.3); /* peaks at every phase */
        dmf_oscillation o;
        dmf_oscillation_measure(t, x, n, &o);
        assert_null(o.why);
        assert_true(o.nextrema >= 13);
        assert_close(o.period / T, 1, tol_T[k]);
        assert_close(o.zeta / zeta, 1, tol_z[k]);
    }
}

/* A growing oscillation has a negative damping ratio. */
static void test_growing(void **state)
{
    (void)state;
    size_t n = damped(10, -0.02, 0.05, 100, 0, 0);
    dmf_oscillation o;
    dmf_oscillation_measure(t, x, n, &o);
    assert_close(o.period, 10, 1e-3);
    assert_close(o.zeta, -0.02, 1e-4);
}

/* A drift does not change the damping measured: the amplitudes are taken
 * about the mean of the neighbouring extrema. */
static void test_drift(void **state)
{
    (void)state;
    size_t n = damped(10, 0.05, 0.01, 100, 0, 0);
    for (size_t i = 0; i < n; i++) x[i] += 0.05 * t[i];
    dmf_oscillation o;
    dmf_oscillation_measure(t, x, n, &o);
    assert_close(o.period, 10, 0.02); /* the peaks shift a little as the amplitude decays */
    assert_close(o.zeta, 0.05, 2e-3);
}

/* Fewer than 8 samples a period: not measured, and said why. */
static void test_too_fast(void **state)
{
    (void)state;
    size_t n = damped(1, 0, 1.0 / 6, 60, 0, 0.1);
    dmf_oscillation o;
    dmf_oscillation_measure(t, x, n, &o);
    assert_true(isnan(o.period) && isnan(o.zeta));
    assert_non_null(strstr(o.why, "8 samples"));
}

static void test_constant_and_ramp(void **state)
{
    (void)state;
    for (size_t i = 0; i < 1001; i++) t[i] = 0.1 * (double)i, x[i] = 2.5;
    dmf_oscillation o;
    dmf_oscillation_measure(t, x, 1001, &o);
    assert_true(isnan(o.period));
    assert_non_null(strstr(o.why, "constant"));
    dmf_window_stats w;
    const char *why = NULL;
    assert_int_equal(dmf_window_stats_of(t, x, 1001, 90, &w, &why), 0);
    assert_close(w.mean, 2.5, 1e-15);
    assert_close(w.amp, 0, 0);
    assert_close(w.rms, 0, 1e-15);
    assert_close(dmf_settling_time(t, x, 1001, w.mean, 1e-3, 90, &why), 0, 0);
    /* A ramp: no oscillation; the trapezoids give the window's midpoint exactly; it never settles. */
    for (size_t i = 0; i < 1001; i++) x[i] = 3 * t[i] - 1;
    dmf_oscillation_measure(t, x, 1001, &o);
    assert_true(isnan(o.period));
    assert_int_equal(dmf_window_stats_of(t, x, 1001, 90.05, &w, &why), 0);
    assert_close(w.mean, 3 * 95.025 - 1, 1e-12);
    assert_close(w.amp, 3 * 9.95 / 2, 1e-12);
    assert_close(w.rms, 3 * 9.95 / sqrt(12), 1e-3); /* the trapezoids' rms of a line: O(dt^2) off */
    why = NULL;
    assert_true(isnan(dmf_settling_time(t, x, 1001, w.mean, 1e-3, 90.05, &why)));
    assert_non_null(why);
}

/* A sine over whole periods, at 50 samples a period, the window starting
 * on a sample or between two: mean and rms exact but for the
 * interpolated start; the amplitude from the parabolic peaks. */
static void test_sine(void **state)
{
    (void)state;
    const double A = 0.7, T = 4, dt = T / 50;
    size_t n = 2501;
    for (size_t i = 0; i < n; i++) t[i] = (double)i * dt, x[i] = 1.25 + A * sin(2 * M_PI * t[i] / T + 0.4);
    dmf_window_stats w;
    const char *why;
    assert_int_equal(dmf_window_stats_of(t, x, n, t[n - 1] - T, &w, &why), 0);
    assert_close(w.mean, 1.25, 1e-13);
    assert_close(w.rms, A / sqrt(2), 1e-13);
    assert_close(w.amp, A, 1e-5 * A);
    assert_close(w.max, 1.25 + A, 1e-5 * A);
    assert_close(w.min, 1.25 - A, 1e-5 * A);
    /* The last sample off the grid (a run's last state) and the window of
     * three periods starting between samples: the first point linearly
     * interpolated, an error O(dt^2 / window). */
    t[n - 1] = t[n - 2] + 0.63 * dt;
    x[n - 1] = 1.25 + A * sin(2 * M_PI * t[n - 1] / T + 0.4);
    assert_int_equal(dmf_window_stats_of(t, x, n, t[n - 1] - 3 * T, &w, &why), 0);
    assert_close(w.mean, 1.25, 1e-4 * A);
    assert_close(w.rms, A / sqrt(2), 1e-3 * A);
    x[n - 1] = 1.25 + A * sin(2 * M_PI * (t[n - 1] = t[n - 2] + dt) / T + 0.4);
    /* Its cycle mean is the offset, from one period after the start. */
    static double ym[NMAX];
    size_t first;
    size_t m = dmf_cycle_mean(t, x, n, T, ym, &first);
    assert_int_equal(first, 50);
    assert_int_equal(m, n - 50);
    for (size_t k = 0; k < m; k++) assert_close(ym[k], 1.25, 1e-12);
    /* Too few samples in the window. */
    assert_int_equal(dmf_window_stats_of(t, x, n, t[n - 2], &w, &why), -1);
    assert_true(isnan(w.mean));
}

/* x = 1 + exp(-t / tau): within 0.1 % of 1 after tau ln 1000 (to the
 * linear interpolation between samples). */
static void test_settling(void **state)
{
    (void)state;
    const double tau = 5, dt = 0.01;
    size_t n = 10001;
    for (size_t i = 0; i < n; i++) t[i] = (double)i * dt, x[i] = 1 + exp(-t[i] / tau);
    const char *why = NULL;
    assert_close(dmf_settling_time(t, x, n, 1, 1e-3, 90, &why), tau * log(1000), 1e-4);
    /* A damped oscillation about 0: the band is tol times its largest excursion. */
    n = damped(10, 0.1, 0.01, 200, 0, 0);
    double sigma = 0.1 * 2 * M_PI / 10 / sqrt(1 - 0.01), ts = dmf_settling_time(t, x, n, 0, 1e-3, 190, &why);
    assert_true(ts < log(1000) / sigma && ts > log(1000) / sigma - 10);
}

static void test_names(void **state)
{
    (void)state;
    int kind, var;
    assert_int_equal(dmf_metric_parse("period_uB", &kind, &var), 0);
    assert_int_equal(kind, DMF_METRIC_period);
    assert_int_equal(var, dmf_var_find("uB"));
    assert_string_equal(dmf_metric_unit(kind, var), "s");
    assert_string_equal(dmf_metric_unit(DMF_METRIC_amp, dmf_var_find("alpha")), "deg");
    assert_string_equal(dmf_metric_unit(DMF_METRIC_freq, var), "Hz");
    char name[64];
    dmf_metric_name(DMF_METRIC_settle, dmf_var_find("CL"), name, sizeof name);
    assert_string_equal(name, "settle_CL");
    assert_int_equal(dmf_metric_parse("final_nosuch", &kind, &var), -1);
    assert_int_equal(dmf_metric_parse("average_uB", &kind, &var), -1);
    assert_int_equal(dmf_metric_parse("uB", &kind, &var), -1);
}

/* A run whose every variable is a slow damped oscillation (period 10 s,
 * zeta 0.05) under a flapping one (period 1 s, amplitude 0.3) about 2:
 * with the flapping period the window is its last cycle, the mean there
 * is the cycle mean, the amplitude the flapping's (to the slow change
 * over one cycle), and period and zeta those of the slow oscillation,
 * measured on the cycle mean (a moving average keeps both exactly). */
typedef struct {
    double dt;
} synthetic;

static double slow(double tt)
{
    double wd = 2 * M_PI / 10, sigma = 0.05 * wd / sqrt(1 - 0.05 * 0.05);
    return exp(-sigma * tt) * cos(wd * tt);
}

static int fill_synthetic(void *ctx, int first, int count, double *cols, size_t n, char *err, size_t errlen)
{
    (void)err, (void)errlen;
    const synthetic *sy = ctx;
    for (int j = 0; j < count; j++)
        for (size_t i = 0; i < n; i++) {
            double tt = (double)i * sy->dt;
            cols[(size_t)j * n + i] = first + j == DMF_VAR_t ? tt : 2 + slow(tt) + 0.3 * sin(2 * M_PI * tt);
        }
    return 0;
}

static void test_flapping_run(void **state)
{
    (void)state;
    synthetic sy = {0.02}; /* 50 samples a flapping period */
    size_t n = 10001;      /* 200 s */
    dmf_run_metrics *m = malloc(sizeof *m);
    char err[256];
    assert_int_equal(dmf_run_metrics_compute(n, fill_synthetic, &sy, 1.0, 1e-3, m, err, sizeof err), 0);
    assert_close(m->window_start, 199, 1e-9);
    assert_close(m->cycle, 1, 0);
    assert_string_equal(m->cycle_of, "the flapping period");
    const dmf_var_metrics *v = &m->var[dmf_var_find("alpha")];
    double tail = fabs(slow(200)); /* what is left of the slow oscillation */
    assert_close(v->value[DMF_METRIC_final], 2 + slow(200), 1e-12);
    assert_close(v->value[DMF_METRIC_mean], 2, 1.1 * tail);
    assert_close(v->value[DMF_METRIC_amp], 0.3, 1.1 * tail);
    assert_close(v->value[DMF_METRIC_rms], 0.3 / sqrt(2), 1.1 * tail);
    assert_rel(v->value[DMF_METRIC_period], 10, 1e-3);
    assert_rel(v->value[DMF_METRIC_zeta], 0.05, 1e-2);
    /* The cycle mean settles within 0.1 % of 2 when the envelope of the
     * slow oscillation, attenuated by the moving average (sinc(pi / 10)),
     * falls below 0.002. */
    double sigma = 0.05 * 2 * M_PI / 10 / sqrt(1 - 0.05 * 0.05), gain = sin(M_PI / 10) / (M_PI / 10);
    double t_env = log(gain / 0.002) / sigma;
    assert_true(v->value[DMF_METRIC_settle] > t_env - 6 && v->value[DMF_METRIC_settle] < t_env + 1);
    /* A run shorter than one flapping period: no window, and why. */
    assert_int_equal(dmf_run_metrics_compute(40, fill_synthetic, &sy, 1.0, 1e-3, m, err, sizeof err), 0);
    v = &m->var[dmf_var_find("alpha")];
    assert_true(isnan(v->value[DMF_METRIC_mean]) && isnan(v->value[DMF_METRIC_period]));
    assert_string_equal(v->why[DMF_METRIC_mean], "the run is shorter than one flapping period");
    assert_false(isnan(v->value[DMF_METRIC_final]));
    free(m);
}

/* A stored run's metrics: only the final values while it is 'running';
 * after, every metric, the same (to round-off: the store derives theta
 * with sqrt where dymoflaps uses hypot) as those computed again from the
 * samples stored, the path of a run whose process was killed. */
static void test_stored_run(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_settings set;
    test_load_script("data/jetstar.dmf", &v, &c);
    dmf_settings_defaults(&set);
    c.dt = 0.01;
    c.q = 0.02; /* rad/s: the short period and the phugoid */
    dmf_sim *sim = test_sim(&v, &c, 10);
    char err[1024];
    dmf_store *st;
    assert_int_equal(dmf_store_open(&st, ":memory:", err, sizeof err), 0);
    int64_t id;
    size_t written = 0;
    assert_int_equal(dmf_store_run_begin(st, sim, &set, NAN, &id, err, sizeof err), 0);
    test_advance(sim, 10000);
    assert_int_equal(dmf_store_run_update(st, id, sim, &written, "running", NULL, 0, err, sizeof err), 0);
    dmf_metric_row *rows;
    size_t n;
    assert_int_equal(dmf_store_run_metrics(st, id, &rows, &n, err, sizeof err), 0);
    assert_int_equal(n, DMF_NVARS);
    free(rows);
    test_advance(sim, 50000);
    assert_int_equal(dmf_store_run_update(st, id, sim, &written, "complete", NULL, 0, err, sizeof err), 0);
    assert_int_equal(dmf_store_run_metrics(st, id, &rows, &n, err, sizeof err), 0);
    assert_int_equal(n, DMF_NVARS * DMF_NMETRIC_KINDS + 2);
    dmf_run_metrics *again = malloc(sizeof *again);
    assert_int_equal(dmf_store_metrics_of(st, id, again, err, sizeof err), 0);
    int measured = 0;
    for (size_t i = 0; i < n; i++) {
        int kind, var;
        if (dmf_metric_parse(rows[i].name, &kind, &var) != 0) continue;
        double a = again->var[var].value[kind], b = rows[i].value;
        if (isnan(a) || isnan(b)) {
            if (isnan(a) != isnan(b)) fail_msg("%s: %g stored, %g from the samples", rows[i].name, b, a);
            continue;
        }
        measured += kind == DMF_METRIC_period;
        if (!(fabs(a - b) <= 1e-9 * fmax(fabs(b), 1e-12)))
            fail_msg("%s: %.17g stored, %.17g from the samples", rows[i].name, b, a);
    }
    assert_true(measured >= 10);
    /* The phugoid: theta's period is the window's. */
    int theta = dmf_var_find("theta");
    assert_rel(again->cycle, again->var[theta].value[DMF_METRIC_period], 0.01);
    assert_rel(again->var[theta].value[DMF_METRIC_period], 81.29, 0.01);
    free(again);
    free(rows);
    dmf_store_close(st);
    dmf_sim_free(sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_damped_sinusoid), cmocka_unit_test(test_growing),
        cmocka_unit_test(test_drift),           cmocka_unit_test(test_too_fast),
        cmocka_unit_test(test_constant_and_ramp), cmocka_unit_test(test_sine),
        cmocka_unit_test(test_settling),        cmocka_unit_test(test_names),
        cmocka_unit_test(test_flapping_run),    cmocka_unit_test(test_stored_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
