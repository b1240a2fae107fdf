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

static void gust_case(dmf_case *c, const char *model, const char *dir)
{
    dmf_vehicle v;
    dmf_vehicle_defaults(&v, "v");
    dmf_case_defaults(c, "gust");
    test_set(&v, c, "init.uI", "-50"); /* flying along -X */
    test_set(&v, c, "gust.model", model);
    test_set(&v, c, "gust.dir", dir);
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

/* ---- the vortex-lattice wing in gusts ----
 * A flat rectangular wing of chord 1 m and aspect ratio A, 4 x A/2 panels,
 * its quarter chord at the CG, captive at U = 10 m/s, dt = 0.024 s (U dt
 * = 0.24 c), a wake of 10 chords. */
static void gust_wing(int aspect, dmf_vehicle *v, dmf_case *c)
{
    char b[32], ny[32];
    snprintf(b, sizeof b, "%d", aspect);
    snprintf(ny, sizeof ny, "%d", aspect / 2);
    dmf_vehicle_defaults(v, "wing");
    dmf_case_defaults(c, "gust");
    const char *rows[][2] = {{"m", "1000"}, {"Ix", "1000"}, {"Iy", "1000"}, {"Iz", "2000"}, {"b", b},
                             {"S", b}, {"c", "1"}, {"wing.nx", "4"}, {"wing.ny", ny}, {"wing.dist", "0"},
                             {"tail.S", "0"}, {"aero", "uvlm"}, {"motion", "captive"}, {"init.uI", "-10"},
                             {"dt", "0.024"}, {"uvlm.nc", "10"}};
    for (int i = 0; i < DMF_COUNT(rows); i++) test_set(v, c, rows[i][0], rows[i][1]);
}

/* CLw of the wing's first (prerolled, steady) solution. */
static double first_CLw(const dmf_vehicle *v, const dmf_case *c)
{
    dmf_sim *sim = test_sim(v, c, 1);
    assert_int_equal(dmf_sim_current_loads(sim), 0);
    double var[DMF_NVARS];
    dmf_vars_eval(&sim->now, &sim->vehicle, var);
    dmf_sim_free(sim);
    return var[dmf_var_find("CLw")];
}

/* Steady CLw at the gust's angle w0 / U: the same wing sinking at w0
 * through still air (Galilean). */
static double steady_CLw(int aspect, const char *w0)
{
    dmf_vehicle v;
    dmf_case c;
    gust_wing(aspect, &v, &c);
    char wI[32];
    snprintf(wI, sizeof wI, "-%s", w0);
    test_set(&v, &c, "init.wI", wI);
    return first_CLw(&v, &c);
}

/* Kussner's function (R. T. Jones' approximation), s in semichords. */
static double kussner(double s)
{
    return 1 - 0.236 * exp(-0.058 * s) - 0.513 * exp(-0.364 * s) - 0.171 * exp(-2.42 * s);
}

/* Largest |CLw / CLw_steady - kussner(s)| over s = 2.5 .. 18 semichords
 * after a sharp-edged vertical gust of 0.1 m/s. */
static double kussner_distance(int aspect)
{
    dmf_vehicle v;
    dmf_case c;
    gust_wing(aspect, &v, &c);
    test_set(&v, &c, "gust.model", "sharp");
    test_set(&v, &c, "gust.w0", "0.1");
    test_set(&v, &c, "gust.start", "0.2"); /* the CG at 0.2 s, the leading edge c / (4 U) before */
    double Linf = steady_CLw(aspect, "0.1");
    dmf_sim *sim = test_sim(&v, &c, 1);
    test_advance(sim, 45);
    double var[DMF_NVARS], worst = 0, t_le = 0.2 - 0.25 / 10;
    int iCL = dmf_var_find("CLw"), n = 0;
    for (size_t k = 0; k < sim->trace.n; k++) {
        double s = 2 * 10 * (sim->trace.s[k].t - t_le);
        if (s < 0) assert_true(sim->trace.s[k].loads.out[0] == 0); /* still air before the front */
        if (s < 2.5 || s > 18) continue;
        dmf_vars_eval(&sim->trace.s[k], &sim->vehicle, var);
        worst = fmax(worst, fabs(var[iCL] / Linf - kussner(s)));
        n++;
    }
    assert_true(n > 30);
    dmf_sim_free(sim);
    return worst;
}

/* Kussner's function is the two-dimensional indicial lift; a finite wing
 * builds its lift faster (its wake induces less), the more so the smaller
 * its aspect ratio: at A = 8 the lattice is 0.12 above Kussner's curve, at
 * A = 32 0.047 (and 0.063 at A = 32 with dt and the wake halved: the
 * lattice is converged in dt to that, so the distance is the finite span's).
 * The first two semichords are the front crossing the 4 chordwise panels:
 * each collocation point meets a step, a dPhi/dt impulse a continuous
 * front has not, so the comparison starts at s = 2.5; it ends before the
 * 10-chord wake drops its first rows (s = 20).  Asserted: within 0.06 at
 * A = 32, and the distance falls with the aspect ratio towards 2-D. */
static void test_kussner(void **state)
{
    (void)state;
    double d32 = kussner_distance(32), d8 = kussner_distance(8);
    assert_true(d32 < 0.06);
    assert_true(d8 > 1.8 * d32);
}

/* A sinusoidal vertical gust frozen in the air, w0 sin(kappa xi) along
 * the track (flight along -X from x = 0). */
typedef struct { double w0, kappa; } sine_gust;

static vec3 sine_wind(const void *ctx, double t, vec3 r)
{
    (void)t;
    const sine_gust *g = ctx;
    return v3(0, 0, g->w0 * sin(g->kappa * -r.x));
}

/* Sears' function of the reduced frequency k = w c / (2 U), the gust
 * referred to the mid-chord: S = (J0 - i J1) C + i J1, with Theodorsen's
 * C = H1 / (H1 + i H0), H = J - i Y (Hankel functions of the second kind). */
static double complex sears(double k)
{
    double J0 = gsl_sf_bessel_J0(k), J1 = gsl_sf_bessel_J1(k);
    double complex H0 = J0 - I * gsl_sf_bessel_Y0(k), H1 = J1 - I * gsl_sf_bessel_Y1(k);
    double complex C = H1 / (H1 + I * H0);
    return (J0 - I * J1) * C + I * J1;
}

/* The wing of aspect ratio 32 in the gust of reduced frequency k: the
 * amplitude of CLw over its steady value at w0 / U, and the phase of the
 * lift after the gust at the mid-chord, fitted over the last wavelength
 * of a flight of five. */
static void sears_response(double k, double *amp, double *phase)
{
    dmf_vehicle v;
    dmf_case c;
    gust_wing(32, &v, &c);
    const double U = 10, chord = 1, w0 = 0.1, omega = 2 * k * U / chord;
    sine_gust g = {w0, omega / U};
    dmf_sim *sim = test_sim(&v, &c, 1);
    sim->inputs.wind.at = sine_wind;
    sim->inputs.wind.ctx = &g;
    double period = 2 * M_PI / omega;
    long steps = (long)ceil(4 * period / c.dt);
    test_advance(sim, steps);
    /* Least squares CLw = a sin(w t) + b cos(w t) + d over the last period. */
    double M[3][3] = {{0}}, r[3] = {0}, var[DMF_NVARS];
    int iCL = dmf_var_find("CLw");
    for (size_t n = 0; n < sim->trace.n; n++) {
        double t = sim->trace.s[n].t;
        if (t < sim->now.t - period) continue;
        dmf_vars_eval(&sim->trace.s[n], &sim->vehicle, var);
        double f[3] = {sin(omega * t), cos(omega * t), 1};
        for (int i = 0; i < 3; i++) {
            r[i] += f[i] * var[iCL];
            for (int j = 0; j < 3; j++) M[i][j] += f[i] * f[j];
        }
    }
    dmf_sim_free(sim);
    /* Cramer's rule for a and b. */
    double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                 M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    double a = (r[0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (r[1] * M[2][2] - M[1][2] * r[2]) +
                M[0][2] * (r[1] * M[2][1] - M[1][1] * r[2])) / det;
    double b = (M[0][0] * (r[1] * M[2][2] - M[1][2] * r[2]) - r[0] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                M[0][2] * (M[1][0] * r[2] - r[1] * M[2][0])) / det;
    /* The gust at the mid-chord (c / 4 aft of the CG): w0 sin(w t - k / 2);
     * the lift A sin(w t - k / 2 + arg S). */
    *amp = sqrt(a * a + b * b) / steady_CLw(32, "0.1");
    *phase = atan2(b, a) + k / 2;
}

/* Sears' function is two-dimensional too: the wing of aspect ratio 32,
 * whose indicial lift is 0.04 above Kussner's (test_kussner), lags and
 * falls short of the quasi-steady lift by less than a section does: its
 * amplitude is 5.5 % (k = 0.2) and 8.5 % (k = 0.5) above |S| and its
 * phase lag 0.03 rad shorter (|S| = 0.72 and 0.53, arg S = -0.22 and
 * -0.08 rad; quasi-steady would be 1 and 0).  Asserted: the amplitude to
 * 10 % and the phase to 0.05 rad, at k = 0.2 and 0.5, after three of the
 * four wavelengths flown have let the start's transient die out. */
static void test_sears(void **state)
{
    (void)state;
    const double ks[] = {0.2, 0.5};
    for (int i = 0; i < 2; i++) {
        double amp, phase;
        sears_response(ks[i], &amp, &phase);
        double complex S = sears(ks[i]);
        assert_rel(amp, cabs(S), 0.10);
        assert_close(phase, carg(S), 0.05);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_field_shapes),
        cmocka_unit_test(test_dryden_vertical),
        cmocka_unit_test(test_dryden_head),
        cmocka_unit_test(test_kussner),
        cmocka_unit_test(test_sears),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
