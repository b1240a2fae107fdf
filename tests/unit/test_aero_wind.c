/* test_aero_wind.c - the aero interface's wind input.  A uniform wind W is
 * the same as flying at V - W through still air (Galilean invariance), so
 * a model's loads with the wind must equal its loads at the velocity
 * V - W without it: the linear model (wind at the CG) and the vortex-
 * lattice model (the wind at every collocation point, at the CG for the
 * drag and at the tail), for both drag models.  The two evaluations share
 * one instance (its wake), so they differ by round-off only: 1e-12 of the
 * force.  Still air must give the loads of no inputs at all, bit for bit. */
#include "testutil.h"
#include "dmf/model.h"

static vec3 uniform_wind(const void *ctx, double t, vec3 r_I)
{
    (void)t; (void)r_I;
    return *(const vec3 *)ctx;
}

static void check_galilean(const char *aero, const char *drag)
{
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {&v, &c, &s};
    char err[256];
    assert_int_equal(dmf_param_set(dmf_param_find("aero"), t, aero, err, sizeof err), 0);
    assert_int_equal(dmf_param_set(dmf_param_find("drag.model"), t, drag, err, sizeof err), 0);
    assert_int_equal(dmf_param_set(dmf_param_find("init.theta"), t, "2", err, sizeof err), 0);
    assert_int_equal(dmf_param_set(dmf_param_find("init.q"), t, "3", err, sizeof err), 0);
    const dmf_aero_type *type = dmf_aero_models[c.aero];
    dmf_aero_setup su = dmf_aero_setup_of(&v, &c);
    void *model = type->create(&su, err, sizeof err);
    if (!model) fail_msg("%s: %s", aero, err);

    double U[DMF_NSTATE], Urel[DMF_NSTATE];
    dmf_case_initial_state(&c, U);
    vec3 W = v3(0.7, 0.3, -0.4); /* m/s, inertial */
    memcpy(Urel, U, sizeof U);
    Urel[DMF_U] -= W.x; Urel[DMF_V] -= W.y; Urel[DMF_W] -= W.z;
    dmf_inputs windy = {{0}, {uniform_wind, &W}, 0}, still = {{0}, {NULL, NULL}, 0};
    dmf_loads a, b, none, calm;
    memset(&a, 0, sizeof a); memset(&b, 0, sizeof b);
    memset(&none, 0, sizeof none); memset(&calm, 0, sizeof calm);
    assert_int_equal(type->loads(model, 0, U, &windy, &a), 0);
    assert_int_equal(type->loads(model, 0, Urel, &still, &b), 0);
    double scale = v3_norm(b.force_I);
    assert_true(scale > 0.1); /* the drone's weight is carried: a real test */
    assert_close(a.force_I.x, b.force_I.x, 1e-12 * scale);
    assert_close(a.force_I.y, b.force_I.y, 1e-12 * scale);
    assert_close(a.force_I.z, b.force_I.z, 1e-12 * scale);
    double mscale = fmax(v3_norm(b.moment_B), 1e-3 * scale);
    assert_close(a.moment_B.x, b.moment_B.x, 1e-12 * mscale);
    assert_close(a.moment_B.y, b.moment_B.y, 1e-12 * mscale);
    assert_close(a.moment_B.z, b.moment_B.z, 1e-12 * mscale);
    /* The wind matters: the loads at V itself differ by far more. */
    assert_int_equal(type->loads(model, 0, U, NULL, &none), 0);
    assert_true(fabs(none.force_I.z - b.force_I.z) > 1e-3 * scale);
    /* Still air is no inputs, bit for bit. */
    assert_int_equal(type->loads(model, 0, U, &still, &calm), 0);
    assert_memory_equal(&calm, &none, sizeof calm);
    type->destroy(model);
}

static void test_linear_wind(void **state) { (void)state; check_galilean("linear", "constant"); }
static void test_uvlm_wind_computed_drag(void **state) { (void)state; check_galilean("uvlm", "computed"); }
static void test_uvlm_wind_constant_drag(void **state) { (void)state; check_galilean("uvlm", "constant"); }

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_linear_wind),
        cmocka_unit_test(test_uvlm_wind_computed_drag),
        cmocka_unit_test(test_uvlm_wind_constant_drag),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
