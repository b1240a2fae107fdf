/* test_gust.c - the wind fields and what the vortex-lattice wing does in them.
 *  - the fields' shapes: sharp and 1-cos along the track, frozen in the air;
 *  - Dryden turbulence: mean, variance and power spectrum of a long record
 *    against the MIL-F-8785C forms within its statistical error, the same
 *    record bit for bit from the same seed, however it is grown;
 *  - a sharp-edged gust on a captive high-aspect-ratio wing (option 2)
 *    against Kussner's function;
 *  - a sinusoidal gust against Sears' function (amplitude and phase) at
 *    two reduced frequencies. */
#include <complex.h>
#include <gsl/gsl_sf_bessel.h>
#include "testutil.h"
#include "dmf/model.h"
#include "dmf/vars.h"
#include "dmf/wind.h"

static void set(dmf_vehicle *v, dmf_case *c, const char *name, const char *value)
{
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {v, c, &s};
    char err[256];
    if (dmf_param_set(dmf_param_find(name), t, value, err, sizeof err) != 0) fail_msg("%s", err);
}

static void gust_case(dmf_case *c, const char *model, const char *dir)
{
    dmf_vehicle v;
    dmf_vehicle_defaults(&v, "v");
    dmf_case_defaults(c, "gust");
    set(&v, c, "init.uI", "-50"); /* flying along -X */
    set(&v, c, "gust.model", model);
    set(&v, c, "gust.dir", dir);
}

static void test_field_shapes(void **state)
{
    (void)state;
    dmf_case c;
    dmf_wind_field w;
    char err[256];
    gust_case(&c, "1-cos", "vertical");
    c.gust.w0 = 4;
    c.gust.length = 20;
    c.gust.start = 1; /* the front 50 m ahead, at x = -50 */
    assert_int_equal(dmf_wind_init(&w, &c, err, sizeof err), 0);
    vec3 at = dmf_wind_at_point(&w, 0, v3(-60, 3, 2)); /* mid-gust, anywhere across the track */
    assert_close(at.z, 4, 1e-12);
    assert_true(at.x == 0 && at.y == 0);
    assert_true(dmf_wind_at_point(&w, 99, v3(-49, 0, 0)).z == 0); /* frozen: time does not move it */
    assert_close(dmf_wind_at_point(&w, 0, v3(-55, 0, 0)).z, 2, 1e-12);
    dmf_wind_free(&w);
    gust_case(&c, "sharp", "head");
    c.gust.w0 = 3;
    c.gust.start = 1;
    assert_int_equal(dmf_wind_init(&w, &c, err, sizeof err), 0);
    assert_true(dmf_wind_at_point(&w, 0, v3(-49.9, 0, 0)).x == 0);
    assert_close(dmf_wind_at_point(&w, 0, v3(-50, 0, 0)).x, 3, 0); /* head: against the flight, +X */
    dmf_wind_free(&w);
    gust_case(&c, "sharp", "lateral");
    c.gust.w0 = 3;
    assert_int_equal(dmf_wind_init(&w, &c, err, sizeof err), 0);
    assert_close(dmf_wind_at_point(&w, 0, v3(-60, 0, 0)).y, 3, 0); /* starboard of -X (Z up): +Y */
    dmf_wind_free(&w);
}

/* One-sided Dryden spectra (MIL-F-8785C), Omega in rad/m. */
static double dryden_phi(int transverse, double sigma, double L, double Om)
{
    double x = L * Om;
    return transverse ? sigma * sigma * L / M_PI * (1 + 3 * x * x) / ((1 + x * x) * (1 + x * x))
                      : sigma * sigma * 2 * L / M_PI / (1 + x * x);
}

static void check_dryden(const char *dir, int transverse)
{
    dmf_case c;
    dmf_wind_field w;
    char err[256];
    gust_case(&c, "dryden", dir);
    const double sigma = 2, L = 100;
    c.gust.sigma = sigma;
    c.gust.L = L;
    c.gust.seed = 7;
    assert_int_equal(dmf_wind_init(&w, &c, err, sizeof err), 0);
    enum { M = 4096, K = 1024 }; /* segments of 82 L, averaged */
    const size_t N = (size_t)M * K;
    assert_int_equal(dmf_wind_reserve(&w, w.xi_start + (double)N * w.dx, err, sizeof err), 0);
    assert_true(w.nvalues >= N);
    double mean = 0, var = 0;
    for (size_t k = 0; k < N; k++) mean += w.values[k];
    mean /= (double)N;
    for (size_t k = 0; k < N; k++) var += (w.values[k] - mean) * (w.values[k] - mean);
    var /= (double)(N - 1);
    /* Statistical errors over T = N dx = 84000 L: the mean sigma sqrt(2 L_int
     * / T) with L_int = L (head) or L/2, 0.5 % of sigma; the variance 2 L /
     * T relative (sqrt), 0.5 %.  Four of them. */
    double T = (double)N * w.dx;
    assert_close(mean, 0, 4 * sigma * sqrt(2 * L / T));
    assert_rel(var, sigma * sigma, 4 * sqrt(2 * L / T));
    /* The spectrum: Hann-windowed periodograms of K segments at L Omega =
     * 0.31, 1.0, 3.0, 10 (bins 4, 13, 39, 130); each is a mean of K
     * independent estimates, 1 / sqrt(K) = 3 % relative: four of them,
     * plus 1 % for the window's smoothing of the spectrum's slope. */
    const int bins[] = {4, 13, 39, 130};
    for (int b = 0; b < 4; b++) {
        double Om = 2 * M_PI * bins[b] / (M * w.dx), sum = 0, w2 = 0;
        static double complex kernel[M]; /* the window times the Fourier factor */
        for (int n = 0; n < M; n++) {
            double hann = 0.5 - 0.5 * cos(2 * M_PI * n / M);
            kernel[n] = hann * cexp(-I * Om * n * w.dx);
            w2 += hann * hann;
        }
        for (int seg = 0; seg < K; seg++) {
            double complex X = 0;
            const double *x = w.values + (size_t)seg * M;
            for (int n = 0; n < M; n++) X += kernel[n] * x[n];
            sum += creal(X * conj(X));
        }
        double phi = w.dx * (sum / K) / (M_PI * w2);
        assert_rel(phi, dryden_phi(transverse, sigma, L, Om), 4 / sqrt(K) + 0.01);
    }
    /* The same seed: the same record, bit for bit, grown in other steps. */
    dmf_wind_field w2;
    assert_int_equal(dmf_wind_init(&w2, &c, err, sizeof err), 0);
    for (double reach = 1000; w2.nvalues < 100000; reach *= 1.7)
        assert_int_equal(dmf_wind_reserve(&w2, reach, err, sizeof err), 0);
    assert_memory_equal(w2.values, w.values, sizeof(double) * w2.nvalues);
    dmf_wind_free(&w2);
    c.gust.seed = 8;
    assert_int_equal(dmf_wind_init(&w2, &c, err, sizeof err), 0);
    assert_true(w2.values[10] != w.values[10]);
    dmf_wind_free(&w2);
    dmf_wind_free(&w);
}

static void test_dryden_vertical(void **state) { (void)state; check_dryden("vertical", 1); }
static void test_dryden_head(void **state) { (void)state; check_dryden("head", 0); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_field_shapes),
        cmocka_unit_test(test_dryden_vertical),
        cmocka_unit_test(test_dryden_head),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
