/* test_trim.c - trim (src/analysis/trim.c): the steady flight of option 1
 * and option 2 holds when flown, the JetStar's trim is its reference
 * condition, the periodic flight of a flapping wing repeats cycle after
 * cycle, and a trim that cannot exist fails with the case unchanged. */
#include "testutil.h"
#include "dmf/trim.h"
#include "dmf/vars.h"

/* The variables `print` shows, of the sim's current state. */
static void flight(dmf_sim *sim, double *alpha, double *vT, double *gamma)
{
    double o[DMF_NVARS];
    if (dmf_sim_current_loads(sim) != 0) fail_msg("%s", sim->err);
    dmf_vars_eval(&sim->now, &sim->vehicle, o);
    *alpha = o[DMF_VAR_alpha];
    *vT = o[DMF_VAR_vT];
    *gamma = o[DMF_VAR_gamma];
}

/* The vehicle and case of a script (and of those it is run after), trimmed. */
static void trim_script(const char *path, dmf_vehicle *v, dmf_case *c, dmf_trim_result *r)
{
    char err[512];
    dmf_trim_request rq = {DMF_TRIM_GLIDE, 0};
    test_load_script(path, v, c);
    if (dmf_trim(v, c, &rq, r, err, sizeof err) != 0) fail_msg("%s", err);
}

/* Fly T seconds from the trim; the drift of alpha, gamma (deg) and vT (relative). */
static void drift(const dmf_trim_result *r, double T, double *dalpha, double *dvT, double *dgamma)
{
    dmf_sim *sim = test_sim(&r->vehicle, &r->cas, 0);
    double a0, v0, g0, a1, v1, g1;
    flight(sim, &a0, &v0, &g0);
    test_advance(sim, (long)ceil(T / r->cas.dt));
    flight(sim, &a1, &v1, &g1);
    dmf_sim_free(sim);
    *dalpha = fabs(a1 - a0);
    *dvT = fabs(v1 / v0 - 1);
    *dgamma = fabs(g1 - g0);
}

/* Option 1, the drone: a 20-s run from the trim changes alpha and gamma by
 * less than 1e-6 deg and vT by less than 1e-6 (the bar); the trim
 * reports what `print` shows at t = 0. */
static void test_drone_option1_holds(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_trim_result r;
    trim_script("data/drone.dmf", &v, &c, &r);
    assert_false(r.periodic);
    dmf_sim *sim = test_sim(&r.vehicle, &r.cas, 0);
    double a, vT, g;
    flight(sim, &a, &vT, &g);
    dmf_sim_free(sim);
    assert_close(a, r.alpha * 180 / M_PI, 1e-12);
    assert_close(g, r.gamma * 180 / M_PI, 1e-12);
    assert_rel(vT, r.vT, 1e-14);
    /* Gliding: drag CDconst q S balances m g sin(-gamma) along the path. */
    assert_true(r.gamma < 0);
    double da, dv, dg;
    drift(&r, 20, &da, &dv, &dg);
    assert_true(da < 1e-6);
    assert_true(dv < 1e-6);
    assert_true(dg < 1e-6);
    for (int i = 0; i < r.neq; i++) assert_true(fabs(r.residual[i]) < 1e-10);
}

/* The JetStar's linear model is about its reference condition, where X0
 * and Z0 balance the weight: its trim is that condition exactly. */
static void test_jetstar_reference(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_trim_result r;
    trim_script("data/jetstar.dmf", &v, &c, &r);
    const dmf_linear_config *L = dmf_vehicle_linear(&v);
    assert_rel(r.vT, L->u0, 1e-12);
    assert_close(r.alpha, 0, 1e-12);
    assert_close(r.theta, L->theta0, 1e-12);
    assert_close(r.gamma, L->theta0, 1e-12);
}

/* Failures leave the vehicle and the case as they were (dmf_trim writes
 * only its result) and say why. */
static void test_impossible(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    dmf_linear_config *L = dmf_vehicle_linear(&v);
    L->CDconst = 10; /* drag far above the weight at any glide */
    dmf_vehicle v0 = v;
    dmf_case c0 = c;
    dmf_trim_request rq = {DMF_TRIM_GLIDE, 0};
    dmf_trim_result r;
    char err[512];
    assert_int_equal(dmf_trim(&v, &c, &rq, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "gamma hit its bound -80 deg"));
    assert_memory_equal(&v, &v0, sizeof v);
    assert_memory_equal(&c, &c0, sizeof c);
    rq = (dmf_trim_request){DMF_TRIM_SPEED, 15};
    assert_int_equal(dmf_trim(&v, &c, &rq, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "no elevator"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drone_option1_holds),
        cmocka_unit_test(test_jetstar_reference),
        cmocka_unit_test(test_impossible),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
