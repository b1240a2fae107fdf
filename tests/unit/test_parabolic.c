/* test_parabolic.c - seed section 3.1: the parabolic shot, aero "none".
 * Exact solution (eq. 3.1, gravity -g along Z inertial):
 *   x = v0 t,  y = 0,  z = h0 - g t^2 / 2,  uI = v0,  wI = -g t.
 *
 * What each scheme must do on this problem, derived by hand:
 *   wI' = -g is constant, so every scheme integrates wI exactly.
 *   z' = wI is linear in t:
 *   - Euler:  z_n = h0 - g dt^2 n(n-1)/2, so z_n - z(t_n) = +g t_n dt / 2
 *             (global order 1); after one step the error is g dt^2 / 2.
 *   - AB2 with the seed's Euler first step (eq. 2.20): the Euler step
 *             leaves z_1 - z(dt) = +g dt^2 / 2; AB2 is exact for a linear
 *             integrand, so that error is carried unchanged: at every t
 *             the error is exactly g dt^2 / 2 (slope 2, as figure 3.1 and
 *             3.2 of the seed show).
 *   - RK4 is exact for solutions polynomial of degree <= 4; AB3 and AB4
 *             start with RK4 (aero "none" allows trial states) and are then
 *             exact for integrands of degree <= 2 and 3: all three are exact
 *             up to roundoff. */
#include <float.h>
#include "testutil.h"

static const double V0 = 20, H0 = 1000, G = 9.81, TEND = 10;

static void shot_case(dmf_case *c, const char *stepper, double dt)
{
    dmf_case_defaults(c, "shot");
    c->aero = test_aero_index("none");
    c->stepper = test_stepper_index(stepper);
    c->dt = dt;
    c->g = G;
    c->uI = V0;
    c->z = H0;
}

/* Signed error z_num - z_exact and |x_num - x_exact| after nsteps. */
static double z_error(const char *stepper, double dt, long nsteps, double *xerr)
{
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "ball");
    shot_case(&c, stepper, dt);
    dmf_sim *sim = test_sim(&v, &c, 0);
    test_advance(sim, nsteps);
    double t = sim->now.t;
    assert_close(t, nsteps * dt, 1e-12 * t); /* t_n = n dt, no drift */
    double ez = sim->now.U[DMF_Z] - (H0 - 0.5 * G * t * t);
    if (xerr) *xerr = fabs(sim->now.U[DMF_X] - V0 * t);
    /* wI is integrated exactly by every scheme; y, vI stay zero. */
    assert_close(sim->now.U[DMF_W], -G * t, 2 * DBL_EPSILON * G * t * (double)nsteps);
    assert_true(sim->now.U[DMF_Y] == 0 && sim->now.U[DMF_V] == 0);
    dmf_sim_free(sim);
    return ez;
}

#define NDT 7
static const double dts[NDT] = {1e-1, 5e-2, 1e-2, 5e-3, 1e-3, 5e-4, 1e-4};

/* Roundoff of n steps on |z|, |x| <= H0: each step rounds z once, by at
 * most eps H0 / 2.  The worst case n eps H0 / 2 (1.1e-8 m at n = 1e5) would
 * hide AB2's whole error g dt^2 / 2 = 4.9e-8 m at dt = 1e-4, so the bound
 * is the random walk of n independent roundings, sqrt(n) eps H0 / 2, with
 * a factor 20 (measured: up to 5 times sqrt(n) eps H0 / 2); it is
 * 7e-10 m at n = 1e5, 1.4 % of AB2's error there. */
static double roundoff(long n) { return 10 * sqrt((double)n) * DBL_EPSILON * H0; }

/* AB2: error at t = 10 s and after one step, slope 2 +- 0.1 (the issue's
 * requirement) and, stronger, equal to g dt^2 / 2 (derived above) within
 * roundoff. */
static void test_ab2(void **state)
{
    (void)state;
    double e10[NDT], e1[NDT];
    for (int i = 0; i < NDT; i++) {
        long n = lround(TEND / dts[i]);
        double ex = 0;
        e10[i] = z_error("ab2", dts[i], n, &ex);
        e1[i] = z_error("ab2", dts[i], 1, NULL);
        double expect = 0.5 * G * dts[i] * dts[i];
        assert_close(e10[i], expect, roundoff(n));
        assert_close(e1[i], expect, roundoff(1));
        assert_true(ex <= roundoff(n)); /* x' = uI is constant: exact */
        e10[i] = fabs(e10[i]);
        e1[i] = fabs(e1[i]);
    }
    double s10 = loglog_slope(dts, e10, NDT), s1 = loglog_slope(dts, e1, NDT);
    print_message("# ab2 slopes: t = 10 s %.4f, one step %.4f\n", s10, s1);
    assert_close(s10, 2, 0.1);
    assert_close(s1, 2, 0.1);
}

/* Euler: global error g t dt / 2, slope 1; one step g dt^2 / 2, slope 2. */
static void test_euler(void **state)
{
    (void)state;
    double e10[NDT];
    for (int i = 0; i < NDT; i++) {
        long n = lround(TEND / dts[i]);
        e10[i] = z_error("euler", dts[i], n, NULL);
        assert_close(e10[i], 0.5 * G * TEND * dts[i], roundoff(n));
        assert_close(z_error("euler", dts[i], 1, NULL), 0.5 * G * dts[i] * dts[i], roundoff(1));
        e10[i] = fabs(e10[i]);
    }
    double s = loglog_slope(dts, e10, NDT);
    print_message("# euler slope at t = 10 s: %.4f\n", s);
    assert_close(s, 1, 0.05);
}

/* AB3, AB4 (RK4 start) and RK4 are exact on a parabola: the error is
 * roundoff, far below AB2's g dt^2 / 2 (4.9e-8 m at dt = 1e-4).  So is
 * every stepper of the registry of order 3 or more (its start-up, RK4 where
 * the model allows trial states, is exact here too). */
static void test_exact_schemes(void **state)
{
    (void)state;
    int nexact = 0;
    for (int k = 0; dmf_steppers[k]; k++) {
        if (dmf_steppers[k]->order < 3) continue;
        const char *const name = dmf_steppers[k]->name;
        nexact++;
        for (int i = 0; i < NDT; i++) {
            long n = lround(TEND / dts[i]);
            double ex = 0, ez = z_error(name, dts[i], n, &ex);
            if (!(fabs(ez) <= roundoff(n) && ex <= roundoff(n)))
                fail_msg("%s dt %g: z error %.3g, x error %.3g, roundoff bound %.3g", name,
                         dts[i], ez, ex, roundoff(n));
            double e1 = z_error(name, dts[i], 1, NULL);
            assert_true(fabs(e1) <= roundoff(1));
        }
    }
    /* ab3, ab4 and rk4 are among them */
    assert_true(nexact >= 3);
    assert_true(dmf_stepper_find("ab3")->order >= 3 && dmf_stepper_find("ab4")->order >= 3 &&
                dmf_stepper_find("rk4")->order >= 3);
}

/* A body that neither rotates nor feels a moment keeps its attitude: the
 * quaternion of a pitched, banked shot stays bit-for-bit the initial one
 * (Q' = 0 exactly, and normalizing a unit quaternion changes it by at most
 * 1 ulp per component, checked to 4 eps). */
static void test_attitude_constant(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "ball");
    shot_case(&c, "ab2", 1e-2);
    c.phi = 0.3; c.theta = -0.4; c.psi = 1.1;
    dmf_sim *sim = test_sim(&v, &c, 0);
    double U0[DMF_NSTATE];
    memcpy(U0, sim->now.U, sizeof U0);
    test_advance(sim, 1000);
    for (int i = DMF_Q1; i <= DMF_Q4; i++) assert_close(sim->now.U[i], U0[i], 4 * DBL_EPSILON);
    for (int i = DMF_P; i <= DMF_R; i++) assert_true(sim->now.U[i] == 0);
    dmf_sim_free(sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ab2),
        cmocka_unit_test(test_euler),
        cmocka_unit_test(test_exact_schemes),
        cmocka_unit_test(test_attitude_constant),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
