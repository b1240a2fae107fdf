/* test_uvlm_wind.c - the vortex-lattice solver's wind field (the air's
 * velocity at the collocation points): the collocation points it is given
 * at, still air as a zero field, and a uniform upwind gust against the
 * same relative motion without wind. */
#include "testutil.h"
#include <stdlib.h>
#include "dmf/uvlm.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)

static const dmf_uvlm_suction SUCTIONS[3] = {DMF_UVLM_SUCTION_KP, DMF_UVLM_SUCTION_FULL,
                                             DMF_UVLM_SUCTION_NONE};

/* The committed collocation points: three-quarter chord of each panel,
 * mid-span, on the plate pitched by ThetaM about the quarter chord (the W
 * origin, pivot 0.25) and raised by the heave h0 sin(w t0). */
static void test_collocation_points(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.nx = 3; c.ny = 5; c.kin.theta_m = 4 * DEG; c.kin.h0 = 0.01; c.kin.f = 2; c.t0 = 0.1;
    dmf_uvlm_motion m = {{-20, 0, 0}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    double x[15], y[15], z[15];
    assert_int_equal(dmf_uvlm_collocation_points(s, x, y, z), 0);
    double h = c.kin.h0 * sin(2 * M_PI * c.kin.f * c.t0), th = c.kin.theta_m;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 5; j++) {
            int k = i * 5 + j;
            double xi = -0.25 * c.c + (i + 0.75) * c.c / 3, eta = -0.5 * c.b + (j + 0.5) * c.b / 5;
            /* a few roundings of numbers up to b/2 = 1.64 m (ulp 2.2e-16 m) */
            assert_close(x[k], xi * cos(th), 1e-15);
            assert_close(y[k], eta, 1e-15);
            assert_close(z[k], h - xi * sin(th), 1e-15);
        }
    assert_int_equal(dmf_uvlm_collocation_points(s, NULL, y, z), DMF_UVLM_EINVAL);
    dmf_uvlm_destroy(s);
}

/* A zero wind field is still air: the same bits as wind = NULL, flapping,
 * with body rotation, for each wake model and suction model. */
static void test_zero_wind_is_still_air(void **state)
{
    (void)state;
    for (int wake = 0; wake < 2; wake++)
        for (int su = 0; su < 3; su++) {
            dmf_uvlm_config c;
            dmf_uvlm_defaults(&c);
            c.nx = 3; c.ny = 8; c.wake_rows = 10;
            c.wake = wake ? DMF_UVLM_WAKE_FREE : DMF_UVLM_WAKE_PRESCRIBED;
            c.suction = SUCTIONS[su];
            c.kin.h0 = 0.02; c.kin.f = 8; c.kin.theta0 = 3 * DEG; c.kin.phi = 1;
            double zero[3 * 24] = {0};
            dmf_uvlm_motion m = {{-20 * cos(0.05), 0, -20 * sin(0.05)}, {0, 0.2, 0}, NULL};
            dmf_uvlm_motion mz = m;
            mz.wind = zero;
            dmf_uvlm *a = make(&c, &m), *b = make(&c, &mz);
            dmf_uvlm_forces fa, fb;
            for (int k = 1; k <= 30; k++) {
                assert_int_equal(dmf_uvlm_loads(a, (k - 0.5) * c.dt, &m, &fa), 0);
                assert_int_equal(dmf_uvlm_loads(b, (k - 0.5) * c.dt, &mz, &fb), 0);
                assert_memory_equal(&fa, &fb, sizeof fa);
                assert_int_equal(dmf_uvlm_advance(a, k * c.dt, &m, &fa), 0);
                assert_int_equal(dmf_uvlm_advance(b, k * c.dt, &mz, &fb), 0);
                assert_memory_equal(&fa, &fb, sizeof fa);
            }
            assert_memory_equal(dmf_uvlm_gamma(a), dmf_uvlm_gamma(b), 24 * sizeof(double));
            dmf_uvlm_destroy(a);
            dmf_uvlm_destroy(b);
        }
}

/* A uniform upwind gust W (+Z) on a steady wing at V is the wing moving at
 * V - W in still air: the angle of attack grows by atan(W/U).  On the
 * first solution of a prerolled start the two are the same arithmetic
 * (the prerolled wake trails along the velocity relative to the air), so
 * the force and moment agree to round-off; 1e-12 relative leaves room for
 * a compiler's contractions.  The lift relative to the air is the force
 * along e_L of V - W (the solver's L, D use V, the still-air velocity). */
static void test_uniform_gust_is_relative_motion(void **state)
{
    (void)state;
    for (int su = 0; su < 3; su++) {
        dmf_uvlm_config c;
        dmf_uvlm_defaults(&c);
        c.suction = SUCTIONS[su];
        /* |V| at creation sets the rows and the shedding line: the same lattice */
        c.wake_rows = 62;
        c.shed_fraction = 0;
        const int n = c.nx * c.ny;
        const double U = 20, a = 2 * DEG, W = 0.5;
        double *wind = calloc(3 * (size_t)n, sizeof *wind);
        assert_non_null(wind);
        for (int k = 0; k < n; k++) wind[2 * n + k] = W;
        dmf_uvlm_motion still = {{-U * cos(a), 0, -U * sin(a)}, {0, 0, 0}, NULL};
        dmf_uvlm_motion gust = still;
        gust.wind = wind;
        dmf_uvlm_motion rel = {{still.v[0], still.v[1], still.v[2] - W}, {0, 0, 0}, NULL};
        dmf_uvlm *sg = make(&c, &gust), *sr = make(&c, &rel), *ss = make(&c, &still);
        dmf_uvlm_forces fg, fr, fs;
        assert_int_equal(dmf_uvlm_loads(sg, c.t0, &gust, &fg), 0);
        assert_int_equal(dmf_uvlm_loads(sr, c.t0, &rel, &fr), 0);
        assert_int_equal(dmf_uvlm_loads(ss, c.t0, &still, &fs), 0);
        double Fn = sqrt(fr.F[0] * fr.F[0] + fr.F[1] * fr.F[1] + fr.F[2] * fr.F[2]);
        double Mn = sqrt(fr.M[0] * fr.M[0] + fr.M[1] * fr.M[1] + fr.M[2] * fr.M[2]);
        for (int i = 0; i < 3; i++) {
            assert_close(fg.F[i], fr.F[i], 1e-12 * Fn);
            assert_close(fg.M[i], fr.M[i], 1e-12 * Mn);
        }
        assert_close(fg.gamma_te, fr.gamma_te, 1e-12 * fabs(fr.gamma_te));
        /* lift relative to the air: e_L = unit(e_D x Y), e_D = -(V - W)/|V - W| */
        double vr = sqrt(rel.v[0] * rel.v[0] + rel.v[2] * rel.v[2]);
        double eL[3] = {rel.v[2] / vr, 0, -rel.v[0] / vr};
        double Lg = fg.F[0] * eL[0] + fg.F[2] * eL[2];
        assert_close(Lg, fr.L, 1e-12 * fabs(fr.L));
        /* and the gust acts: CL (on the still-air q) grows by CL_alpha
         * atan(W/U) for this linear plate, within 1 %: the angle of V - W is
         * a + 0.9987 atan(W/U) and its q is 0.24 % higher (+0.43 % in all) */
        double dCL = (Lg - fs.L) / fs.q / (c.b * c.c);
        assert_close(dCL / atan(W / U), fs.CL / a, 0.01 * fs.CL / a);
        free(wind);
        dmf_uvlm_destroy(sg);
        dmf_uvlm_destroy(sr);
        dmf_uvlm_destroy(ss);
    }
}

/* A wind that is not finite is refused, at creation and in a step. */
static void test_wind_refusals(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    const int n = c.nx * c.ny;
    double wind[3 * 80] = {0};
    wind[2 * n + 7] = NAN;
    dmf_uvlm_motion m = {{-20, 0, 0}, {0, 0, 0}, NULL}, mw = m;
    mw.wind = wind;
    char err[256] = "";
    assert_null(dmf_uvlm_create(&c, &mw, err, sizeof err));
    assert_non_null(strstr(err, "wind"));
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f;
    assert_int_equal(dmf_uvlm_advance(s, c.dt, &mw, &f), DMF_UVLM_EINVAL);
    assert_non_null(strstr(dmf_uvlm_error(s), "wind"));
    dmf_uvlm_destroy(s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_collocation_points),
        cmocka_unit_test(test_zero_wind_is_still_air),
        cmocka_unit_test(test_uniform_gust_is_relative_motion),
        cmocka_unit_test(test_wind_refusals),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
