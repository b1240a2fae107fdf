/* test_params.c - the parameter table: parsing values with units, what is
 * rejected (and that a rejected `set` changes nothing), "auto" derivatives,
 * choices, integers, defaults and formatting.  Numbers are checked against
 * the unit definitions (1 deg = pi/180 rad) and the published values the
 * defaults stand for. */
#include <float.h>
#include "testutil.h"

typedef struct {
    dmf_vehicle v;
    dmf_case c;
    dmf_settings s;
} objects;

static objects *fresh(void)
{
    static objects o;
    dmf_vehicle_defaults(&o.v, "v");
    dmf_case_defaults(&o.c, "c");
    dmf_settings_defaults(&o.s);
    return &o;
}

static dmf_param_target target(objects *o)
{
    dmf_param_target t = {&o->v, &o->c, &o->s};
    return t;
}

static const dmf_param *param(const char *name)
{
    const dmf_param *p = dmf_param_find(name);
    if (!p) fail_msg("no parameter %s", name);
    return p;
}

/* set NAME TEXT must succeed. */
static void set_ok(objects *o, const char *name, const char *text)
{
    char err[256] = "";
    if (dmf_param_set(param(name), target(o), text, err, sizeof err) != 0)
        fail_msg("set %s '%s' rejected: %s", name, text, err);
}

/* set NAME TEXT must fail, name the parameter and the word `must_name`
 * (the offending token, or what was wrong) in its one-line message, and
 * leave every object bit-for-bit unchanged. */
static void set_bad(objects *o, const char *name, const char *text, const char *must_name)
{
    objects before;
    memcpy(&before, o, sizeof before); /* every byte, for the memcmp below */
    char err[256] = "";
    if (dmf_param_set(param(name), target(o), text, err, sizeof err) == 0)
        fail_msg("set %s '%s' was accepted", name, text);
    if (!strstr(err, name) || !strstr(err, must_name))
        fail_msg("set %s '%s': message \"%s\" does not name '%s'", name, text, err, must_name);
    assert_null(strchr(err, '\n'));
    assert_memory_equal(&before, o, sizeof before);
}

static const double DEG = M_PI / 180;

/* Parameters that hold a number (not a choice or a text). */
static int numeric(const dmf_param *p)
{
    return p->type == DMF_P_REAL || p->type == DMF_P_ANGLE || p->type == DMF_P_RATE ||
           p->type == DMF_P_AUTO || p->type == DMF_P_INT;
}

/* Values with and without units; angles are stored in rad and entered in
 * deg (or rad), rates in rad/s from deg/s (or rad/s).  1 ulp tolerance:
 * the conversion is one multiplication by pi/180. */
static void test_units_accepted(void **state)
{
    (void)state;
    objects *o = fresh();
    set_ok(o, "u0", "20 m/s");
    assert_true(dmf_vehicle_linear(&o->v)->u0 == 20);
    set_ok(o, "u0", "136.33");
    assert_true(dmf_vehicle_linear(&o->v)->u0 == 136.33);
    set_ok(o, "theta0", "5 deg");
    assert_close(dmf_vehicle_linear(&o->v)->theta0, 5 * DEG, DBL_EPSILON * 5 * DEG);
    set_ok(o, "theta0", "5");
    assert_close(dmf_vehicle_linear(&o->v)->theta0, 5 * DEG, DBL_EPSILON * 5 * DEG);
    set_ok(o, "theta0", "0.1 rad");
    assert_true(dmf_vehicle_linear(&o->v)->theta0 == 0.1);
    set_ok(o, "init.p", "10 deg/s");
    assert_close(o->c.p, 10 * DEG, DBL_EPSILON * 10 * DEG);
    set_ok(o, "init.q", "0.5 rad/s");
    assert_true(o->c.q == 0.5);
    set_ok(o, "Ix", "161064 kg m^2");
    assert_true(o->v.Ix == 161064);
    set_ok(o, "dt", "1e-3 s");
    assert_true(o->c.dt == 1e-3);
    set_ok(o, "g", "9.81 m/s^2");
    assert_true(o->c.g == 9.81);
    set_ok(o, "Cxu", "-0.05");
    assert_true(dmf_vehicle_linear(&o->v)->nd[DMF_D_Xu] == -0.05);
    /* an underflow is harmless: it reads as 0 */
    set_ok(o, "Ixz", "1e-400");
    assert_true(o->v.Ixz == 0);
}

/* Units that do not belong to the quantity. */
static void test_wrong_units_rejected(void **state)
{
    (void)state;
    objects *o = fresh();
    set_bad(o, "u0", "20 kg", "kg");
    set_bad(o, "u0", "20 deg", "deg");
    set_bad(o, "theta0", "5 m/s", "m/s");
    set_bad(o, "theta0", "5 deg/s", "deg/s");
    set_bad(o, "init.p", "0.5 rad", "rad");      /* a rate needs rad/s */
    set_bad(o, "init.p", "5 deg", "deg");
    set_bad(o, "m", "5 lbf", "lbf");
    set_bad(o, "Cxu", "0.1 kg", "kg");            /* non-dimensional: no unit */
    set_bad(o, "store.every", "5 s", "s");
    set_bad(o, "dt", "2 m", "m");
    set_bad(o, "Zw", "-21884 kg", "kg");          /* unit is kg/s */
}

/* Not numbers, or not finite: rejected with the token in the message. */
static void test_not_numbers_rejected(void **state)
{
    (void)state;
    objects *o = fresh();
    static const char *const names[] = {"u0", "theta0", "init.p", "Zw", "Ixz", "store.every"};
    static const char *const bad[] = {"1e400", "-1e400", "nan", "inf", "-inf", "abc", "infinity"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        for (size_t j = 0; j < sizeof bad / sizeof bad[0]; j++) set_bad(o, names[i], bad[j], bad[j]);
        set_bad(o, names[i], "", "empty");
    }
}

/* Ranges: out-of-range values rejected (naming the value), object
 * unchanged; the bounds themselves accepted where closed. */
static void test_ranges(void **state)
{
    (void)state;
    objects *o = fresh();
    set_bad(o, "m", "-1", "-1");
    set_bad(o, "m", "0", "0");            /* 0 < m */
    set_bad(o, "dt", "0", "0");
    set_bad(o, "dt", "10.5", "10.5");
    set_bad(o, "rho", "101", "101");
    set_bad(o, "CDconst", "-0.1", "-0.1");
    set_bad(o, "theta0", "90", "90");     /* |theta0| <= 89 deg */
    set_bad(o, "theta0", "1.6 rad", "1.6 rad"); /* 91.7 deg */
    set_bad(o, "init.theta", "90.001", "90.001");
    set_bad(o, "init.phi", "181", "181");
    set_bad(o, "init.psi", "-3.2 rad", "-3.2 rad");
    set_ok(o, "CDconst", "0");
    assert_true(dmf_vehicle_linear(&o->v)->CDconst == 0);
    set_ok(o, "dt", "10");
    assert_true(o->c.dt == 10);
    set_ok(o, "theta0", "-89");
    assert_close(dmf_vehicle_linear(&o->v)->theta0, -89 * DEG, DBL_EPSILON);
    set_ok(o, "init.theta", "90");
    assert_close(o->c.theta, M_PI / 2, DBL_EPSILON);
    set_ok(o, "init.phi", "-180");
    assert_close(o->c.phi, -M_PI, 2 * DBL_EPSILON);
    /* Every closed bound of every numeric parameter is accepted. */
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (!numeric(p)) continue;
        char text[64];
        if (!p->lo_open) {
            snprintf(text, sizeof text, "%.17g", p->lo);
            set_ok(o, p->name, text);
            assert_close(dmf_param_get(p, target(o)), p->lo, 4 * DBL_EPSILON * fabs(p->lo));
        }
        snprintf(text, sizeof text, "%.17g", p->hi);
        set_ok(o, p->name, text);
        assert_close(dmf_param_get(p, target(o)), p->hi, 4 * DBL_EPSILON * fabs(p->hi));
    }
}

/* Dimensional derivatives: "auto" (stored as NaN) uses the formula
 * rho u0 S Czw / 2; a number overrides it; "auto" again restores it. */
static void test_auto_derivatives(void **state)
{
    (void)state;
    objects *o = fresh();
    assert_true(isnan(dmf_vehicle_linear(&o->v)->dim[DMF_D_Zw])); /* default: auto */
    set_ok(o, "Czw", "-5.2");
    set_ok(o, "u0", "136.33");
    set_ok(o, "S", "50.4");
    double formula = 0.5 * 1.225 * 136.33 * 50.4 * -5.2, D[DMF_NDERIV], Dc[DMF_NDERIV];
    dmf_derivatives(&o->v, 9.81, D, Dc);
    assert_rel(D[DMF_D_Zw], formula, 1e-14);
    set_ok(o, "Zw", "-2188.4 kg/s");
    assert_true(dmf_vehicle_linear(&o->v)->dim[DMF_D_Zw] == -2188.4);
    dmf_derivatives(&o->v, 9.81, D, Dc);
    assert_true(D[DMF_D_Zw] == -2188.4);
    assert_rel(Dc[DMF_D_Zw], formula, 1e-14); /* computed[] ignores the override */
    char buf[64];
    dmf_param_format(param("Zw"), target(o), buf, sizeof buf);
    assert_string_equal(buf, "-2188.4 kg/s");
    set_ok(o, "Zw", "auto");
    assert_true(isnan(dmf_vehicle_linear(&o->v)->dim[DMF_D_Zw]));
    dmf_param_format(param("Zw"), target(o), buf, sizeof buf);
    assert_string_equal(buf, "auto");
    dmf_derivatives(&o->v, 9.81, D, NULL);
    assert_rel(D[DMF_D_Zw], formula, 1e-14);
    /* "auto" only where a computed value exists; NaN only through "auto" */
    set_bad(o, "m", "auto", "auto");
    set_bad(o, "Czw", "auto", "auto");
    set_bad(o, "Zw", "nan", "nan");
}

/* Choices: by name, in registry order; anything else lists the names. */
static void test_choices(void **state)
{
    (void)state;
    objects *o = fresh();
    char buf[64];
    set_ok(o, "aero", "linear");
    assert_int_equal(o->c.aero, test_aero_index("linear"));
    assert_ptr_equal(dmf_aero_models[o->c.aero], dmf_aero_find("linear"));
    set_ok(o, "aero", "none");
    assert_ptr_equal(dmf_aero_models[o->c.aero], dmf_aero_find("none"));
    static const char *const steppers[] = {"euler", "ab2", "ab3", "ab4", "rk4"};
    for (int i = 0; i < 5; i++) {
        set_ok(o, "stepper", steppers[i]);
        assert_ptr_equal(dmf_steppers[o->c.stepper], dmf_stepper_find(steppers[i]));
        dmf_param_format(param("stepper"), target(o), buf, sizeof buf);
        assert_string_equal(buf, steppers[i]);
    }
    /* the orders of the registry are the documented ones */
    assert_int_equal(dmf_stepper_find("euler")->order, 1);
    assert_int_equal(dmf_stepper_find("ab2")->order, 2);
    assert_int_equal(dmf_stepper_find("ab3")->order, 3);
    assert_int_equal(dmf_stepper_find("ab4")->order, 4);
    assert_int_equal(dmf_stepper_find("rk4")->order, 4);
    set_bad(o, "stepper", "rk5", "rk5");
    set_bad(o, "stepper", "RK4", "RK4");
    set_bad(o, "stepper", "", "one of");
    set_bad(o, "aero", "vortex", "linear"); /* the message lists what is allowed */
    set_ok(o, "store.runs", "off");
    assert_int_equal(o->s.store_runs, 0);
    set_ok(o, "store.runs", "on");
    assert_int_equal(o->s.store_runs, 1);
    set_bad(o, "store.runs", "1", "on");
    char err[256];
    dmf_param_set(param("stepper"), target(o), "rk5", err, sizeof err);
    for (int i = 0; i < 5; i++) assert_non_null(strstr(err, steppers[i]));
}

/* Integer parameters. */
static void test_int_params(void **state)
{
    (void)state;
    objects *o = fresh();
    char buf[64];
    set_ok(o, "store.every", "5");
    assert_int_equal(o->s.store_every, 5);
    dmf_param_format(param("store.every"), target(o), buf, sizeof buf);
    assert_string_equal(buf, "5");
    set_ok(o, "store.every", "0");
    assert_int_equal(o->s.store_every, 0);
    set_ok(o, "store.every", "1e3");
    assert_int_equal(o->s.store_every, 1000);
    set_ok(o, "store.every", "1000000000");
    assert_int_equal(o->s.store_every, 1000000000L);
    set_bad(o, "store.every", "2.5", "integer");
    set_bad(o, "store.every", "-1", "-1");
    set_bad(o, "store.every", "2e9", "2e9");
}

/* Defaults: every parameter starts at its table default; the physical ones
 * are the seed's values: g = 9.81 m/s^2, sea-level ISA rho = 1.225 kg/m^3
 * (appendix A), the seed's scheme ab2 (eq. 2.19-2.20) at dt = 1e-3 s
 * (section 3.2), no aerodynamics, derivatives auto. */
static void test_defaults(void **state)
{
    (void)state;
    objects *o = fresh();
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (!numeric(p)) continue;
        double x = dmf_param_get(p, target(o));
        if (isnan(p->def)) assert_true(isnan(x));
        else assert_close(x, p->def, 4 * DBL_EPSILON * fabs(p->def));
    }
    assert_true(o->c.g == 9.81 && o->v.rho == 1.225 && o->c.dt == 1e-3);
    assert_ptr_equal(dmf_steppers[o->c.stepper], dmf_stepper_find("ab2"));
    assert_ptr_equal(dmf_aero_models[o->c.aero], dmf_aero_find("none"));
    for (int i = 0; i < DMF_NDERIV; i++) {
        assert_true(isnan(dmf_vehicle_linear(&o->v)->dim[i]));
        assert_true(dmf_vehicle_linear(&o->v)->nd[i] == 0);
    }
    assert_int_equal(o->s.store_every, 0); /* store.dt rules */
    assert_true(isnan(o->s.store_dt));    /* auto */
    assert_int_equal(o->s.store_runs, 1);
    /* A default vehicle and case can fly (the inertia check passes). */
    char err[256];
    assert_int_equal(dmf_vehicle_check(&o->v, err, sizeof err), 0);
}

/* Formatting: value and unit, and what is printed reads back to the same
 * value (10 significant digits: 1e-10 relative). */
static void test_format(void **state)
{
    (void)state;
    objects *o = fresh();
    char buf[64];
    set_ok(o, "u0", "136.33");
    dmf_param_format(param("u0"), target(o), buf, sizeof buf);
    assert_string_equal(buf, "136.33 m/s");
    set_ok(o, "theta0", "2.5");
    dmf_param_format(param("theta0"), target(o), buf, sizeof buf);
    assert_string_equal(buf, "2.5 deg");
    set_ok(o, "init.r", "0.1 rad/s");
    assert_close(dmf_param_get(param("init.r"), target(o)), 0.1 / DEG, 1e-13);
    set_ok(o, "Cxu", "-0.05");
    dmf_param_format(param("Cxu"), target(o), buf, sizeof buf);
    assert_string_equal(buf, "-0.05");
    /* every numeric parameter at an awkward value round-trips its format */
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (!numeric(p) || p->type == DMF_P_INT) continue;
        double lo = p->lo, hi = p->hi;
        double x = lo + (hi - lo) * 0.3183098861837907; /* 1/pi of the way up */
        char text[64];
        snprintf(text, sizeof text, "%.17g", x);
        set_ok(o, p->name, text);
        dmf_param_format(p, target(o), buf, sizeof buf);
        double before = dmf_param_get(p, target(o));
        set_ok(o, p->name, buf);
        /* `show` prints 10 significant digits: a round trip is exact to 5e-10. */
        assert_close(dmf_param_get(p, target(o)), before, 5e-10 * fabs(before));
    }
}

/* The SI accessors the store uses: every numeric parameter written with
 * dmf_param_set_si reads back bit for bit (no unit conversion on the way),
 * and non-finite or out-of-range values are refused, changing nothing. */
static void test_si_accessors(void **state)
{
    (void)state;
    objects *o = fresh();
    char err[256];
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (!numeric(p)) continue;
        double f = p->type == DMF_P_ANGLE || p->type == DMF_P_RATE ? DEG : 1;
        double si = (p->lo + (p->hi - p->lo) * 0.3183098861837907) * f;
        if (p->type == DMF_P_INT) si = floor(si);
        if (dmf_param_set_si(p, target(o), si, err, sizeof err) != 0) fail_msg("%s: %s", p->name, err);
        assert_true(dmf_param_get_si(p, target(o)) == si);
        objects before;
        memcpy(&before, o, sizeof before);
        assert_int_equal(dmf_param_set_si(p, target(o), NAN, err, sizeof err), -1);
        assert_int_equal(dmf_param_set_si(p, target(o), INFINITY, err, sizeof err), -1);
        assert_int_equal(dmf_param_set_si(p, target(o), 2 * p->hi * f + 1, err, sizeof err), -1);
        assert_non_null(strstr(err, p->name));
        assert_memory_equal(&before, o, sizeof before);
    }
    /* angle: stored in rad, shown in deg */
    assert_int_equal(dmf_param_set_si(param("theta0"), target(o), 0.1, err, sizeof err), 0);
    assert_true(dmf_vehicle_linear(&o->v)->theta0 == 0.1);
    assert_close(dmf_param_get(param("theta0"), target(o)), 0.1 / DEG, 1e-13);
}

/* dmf_parse_quantity, used by commands that take a time or an angle. */
static void test_parse_quantity(void **state)
{
    (void)state;
    double x;
    char err[256];
    assert_int_equal(dmf_parse_quantity("2.5 s", DMF_P_REAL, "s", &x, err, sizeof err), 0);
    assert_true(x == 2.5);
    assert_int_equal(dmf_parse_quantity("30", DMF_P_ANGLE, "deg", &x, err, sizeof err), 0);
    assert_close(x, M_PI / 6, DBL_EPSILON);
    assert_int_equal(dmf_parse_quantity("1 rad", DMF_P_ANGLE, "deg", &x, err, sizeof err), 0);
    assert_true(x == 1);
    assert_int_equal(dmf_parse_quantity("90 deg/s", DMF_P_RATE, "deg/s", &x, err, sizeof err), 0);
    assert_close(x, M_PI / 2, DBL_EPSILON);
    assert_int_equal(dmf_parse_quantity("5 h", DMF_P_REAL, "s", &x, err, sizeof err), 0);
    assert_true(x == 18000);
    assert_int_equal(dmf_parse_quantity("5 m", DMF_P_REAL, "s", &x, err, sizeof err), -1);
    assert_non_null(strstr(err, "'5 m'"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_units_accepted),
        cmocka_unit_test(test_wrong_units_rejected),
        cmocka_unit_test(test_not_numbers_rejected),
        cmocka_unit_test(test_ranges),
        cmocka_unit_test(test_auto_derivatives),
        cmocka_unit_test(test_choices),
        cmocka_unit_test(test_int_params),
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_si_accessors),
        cmocka_unit_test(test_parse_quantity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
