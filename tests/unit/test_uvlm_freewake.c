/* test_uvlm_freewake.c - the free wake (uvlm.wake free) with the tree code
 * stays bounded over a 200-s flapping flight, and the tree code's wake is
 * the direct sum's to its tolerance.  The 200-s run uses the drone's wing
 * (b 3.28 m, c 0.2 m, U 20 m/s) at 2 x 8 panels and dt = 0.0025 s (a row
 * every quarter chord, the seed's limit; 16 rows for the 4-chord wake):
 * the same physics as 4 x 20 at dt = 0.00065 s - the wake's roll-up about
 * the tip vortices, Scully cores of a tenth of a panel, rows dropped into
 * the far wake after 4 chords - at 80 000 steps that take seconds. */
#include <stdlib.h>
#include "testutil.h"
#include "uvlmtest.h"

typedef struct { double clmax, gmax, cl_last_mean; int finite; } history;

static void fly(dmf_uvlm_wake_model wake, double tol, int nx, int ny, double dt, double T,
                history *h)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.nx = nx;
    c.ny = ny;
    c.dt = dt;
    c.wake = wake;
    c.tree_tol = tol;
    c.threads = 1; /* cheap on a shared machine; threads change no bit (test_uvlm_tree.c) */
    c.kin.h0 = 0.05;
    c.kin.f = 4;
    c.kin.theta0 = 3 * M_PI / 180;
    c.kin.theta_m = 2 * M_PI / 180;
    dmf_uvlm_motion m = {{-20, 0, 0}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    long n = lround(T / dt), last = lround(0.25 / dt); /* one flapping period */
    *h = (history){0, 0, 0, 1};
    dmf_uvlm_forces f;
    for (long k = 1; k <= n; k++) {
        assert_int_equal(dmf_uvlm_advance(s, k * dt, &m, &f), 0);
        h->finite &= isfinite(f.CL) && isfinite(f.CD) && isfinite(f.CM);
        if (fabs(f.CL) > h->clmax) h->clmax = fabs(f.CL);
        const double *g = dmf_uvlm_gamma(s);
        for (int q = 0; q < nx * ny; q++)
            if (fabs(g[q]) > h->gmax) h->gmax = fabs(g[q]);
        if (k > n - last) h->cl_last_mean += f.CL / last;
    }
    dmf_uvlm_destroy(s);
}

/* 200 s of flapping: loads and circulations finite and within 10 % of the
 * prescribed wake's extremes, the last period's mean lift within 5 % of
 * the prescribed wake's (the roll-up changes the lift little at this
 * aspect ratio, as for the fixed wing). */
static void test_free_wake_bounded_for_200_s(void **state)
{
    (void)state;
    history fr, pr;
    fly(DMF_UVLM_WAKE_PRESCRIBED, 0, 2, 8, 0.0025, 200, &pr);
    fly(DMF_UVLM_WAKE_FREE, 1e-4, 2, 8, 0.0025, 200, &fr);
    print_message("prescribed: max |CL| %.5f max |G| %.5f last mean CL %.6f\n", pr.clmax, pr.gmax,
                  pr.cl_last_mean);
    print_message("free:       max |CL| %.5f max |G| %.5f last mean CL %.6f\n", fr.clmax, fr.gmax,
                  fr.cl_last_mean);
    assert_true(fr.finite);
    assert_true(fr.clmax < 1.1 * pr.clmax);
    assert_true(fr.gmax < 1.1 * pr.gmax);
    assert_close(fr.cl_last_mean, pr.cl_last_mean, 0.05 * fabs(pr.cl_last_mean));
}

/* The drone's 4 x 20 wing for 0.1 s of flapping (the wake full, rolling
 * up): the tree code's loads are the direct sum's to 1e-6 relative. */
static void test_tree_wake_matches_direct_wake(void **state)
{
    (void)state;
    history d, t;
    fly(DMF_UVLM_WAKE_FREE, 0, 4, 20, 0.00065, 0.1, &d);
    fly(DMF_UVLM_WAKE_FREE, 1e-4, 4, 20, 0.00065, 0.1, &t);
    assert_close(t.cl_last_mean, d.cl_last_mean, 1e-6 * fabs(d.cl_last_mean));
    assert_close(t.gmax, d.gmax, 1e-6 * d.gmax);
}

static void test_refuses_a_bad_tolerance(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.wake = DMF_UVLM_WAKE_FREE;
    dmf_uvlm_motion m = {{-20, 0, 0}, {0, 0, 0}, NULL};
    char err[256];
    c.tree_tol = -1e-4;
    assert_null(dmf_uvlm_create(&c, &m, err, sizeof err));
    assert_string_equal(err, "uvlm: the tree code's tolerance must be in [0, 0.1] (-0.0001)");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_free_wake_bounded_for_200_s),
        cmocka_unit_test(test_tree_wake_matches_direct_wake),
        cmocka_unit_test(test_refuses_a_bad_tolerance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
