/* test_uvlm_wind.c - what a wind field needs from the vortex-lattice
 * solver: the collocation points, where it would be evaluated. */
#include "testutil.h"
#include <stdlib.h>
#include "dmf/uvlm.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)

/* The committed collocation points: three-quarter chord of each panel,
 * mid-span, on the plate pitched by ThetaM about the quarter chord (the W
 * origin, pivot 0.25) and raised by the heave h0 sin(w t0). */
static void test_collocation_points(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.nx = 3; c.ny = 5; c.kin.theta_m = 4 * DEG; c.kin.h0 = 0.01; c.kin.f = 2; c.t0 = 0.1;
    dmf_uvlm_motion m = {{-20, 0, 0}, {0, 0, 0}};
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_collocation_points),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
