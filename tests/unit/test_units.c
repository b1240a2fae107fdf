/* test_units.c - `set` of a value in a unit other than the parameter's:
 * each unit a flight-dynamics user types, on a parameter of its kind,
 * against the unit's definition (1 kt = 1852/3600 m/s, 1 ft = 0.3048 m,
 * 1 lb = 0.45359237 kg, 1 lbf = 1 lb x 9.80665 m/s^2, 1 slug = 1 lbf s^2/ft),
 * and the units refused: another quantity, a reciprocal, an angle where
 * none is, a number inside the unit.
 *
 * Tolerance: 4 DBL_EPSILON relative.  udunits2 builds a factor from its
 * definitions by a few multiplications and divisions, each rounded to
 * half an ulp, and the expected values here are built the same way in a
 * different order; a wrong or rounded definition is off by far more (its
 * own slug, 14.59390 kg, by 2e-7). */
#include <float.h>
#include "testutil.h"
#include "dmf/units.h"

static const double FT = 0.3048, LB = 0.45359237, G0 = 9.80665, NMI = 1852;

static struct {
    dmf_vehicle v;
    dmf_case c;
    dmf_settings s;
} o;

static dmf_param_target target(void)
{
    dmf_param_target t = {&o.v, &o.c, &o.s};
    return t;
}

/* set NAME TEXT; the stored (SI) value. */
static double set_si(const char *name, const char *text)
{
    char err[512] = "";
    const dmf_param *p = dmf_param_find(name);
    if (!p) fail_msg("no parameter %s", name);
    if (dmf_param_set(p, target(), text, err, sizeof err) != 0)
        fail_msg("set %s '%s' rejected: %s", name, text, err);
    return dmf_param_get_si(p, target());
}

static void expect(const char *name, const char *text, double si)
{
    double got = set_si(name, text);
    if (!(fabs(got / si - 1) <= 4 * DBL_EPSILON))
        fail_msg("set %s '%s': %.17g, expected %.17g (relative %.2g)", name, text, got, si,
                 got / si - 1);
}

/* The message names both units (the one given and the parameter's). */
static void refused(const char *name, const char *text, const char *given, const char *own)
{
    char err[512] = "";
    const dmf_param *p = dmf_param_find(name);
    if (dmf_param_set(p, target(), text, err, sizeof err) == 0)
        fail_msg("set %s '%s' was accepted", name, text);
    if (!strstr(err, given) || !strstr(err, own))
        fail_msg("set %s '%s': \"%s\" does not name '%s' and '%s'", name, text, err, given, own);
}

static int setup(void **state)
{
    (void)state;
    dmf_vehicle_defaults(&o.v, "v");
    dmf_case_defaults(&o.c, "c");
    dmf_settings_defaults(&o.s);
    return 0;
}

static void test_lengths_speeds(void **state)
{
    (void)state;
    expect("c", "1 ft", FT);
    expect("b", "30 ft", 30 * FT);
    expect("init.x", "1 nmi", NMI);
    expect("init.z", "-2 mi", -2 * 5280 * FT);
    expect("wing.dist", "3 in", 3 * FT / 12);
    expect("u0", "1 kt", NMI / 3600);
    expect("u0", "250 kts", 250 * NMI / 3600);
    expect("u0", "1 knot", NMI / 3600);
    expect("init.uI", "1 ft/s", FT);
    expect("init.wI", "-500 ft/min", -500 * FT / 60);
    expect("init.uI", "1 mph", 5280 * FT / 3600);
    expect("init.uI", "1 km/h", 1 / 3.6);
    expect("S", "1 ft^2", FT * FT);
    expect("S", "100 ft2", 100 * FT * FT);
}

static void test_mass_force_inertia(void **state)
{
    (void)state;
    expect("m", "1 lb", LB);
    expect("m", "1 slug", LB * G0 / FT);
    expect("m", "500 g", 0.5); /* g on a mass is a gram */
    expect("Ix", "1 slug ft^2", LB * G0 * FT);
    expect("Ix", "4 slug ft^2", 4 * LB * G0 * FT);
    expect("Ixz", "-2 lb ft^2", -2 * LB * FT * FT);
    expect("constant.Fx", "1 lbf", LB * G0);
    expect("constant.Fz", "10 lbf", 10 * LB * G0);
    expect("rho", "0.0023769 slug/ft^3", 0.0023769 * LB * G0 / (FT * FT * FT * FT));
    expect("Xu", "1 slug/s", LB * G0 / FT);
    expect("Mq", "1 slug ft^2/s", LB * G0 * FT);
    expect("g", "1 g", G0); /* g on an acceleration is standard gravity */
    expect("g", "32.174 ft/s^2", 32.174 * FT);
}

static void test_times_angles_rates(void **state)
{
    (void)state;
    expect("dt", "2 ms", 2e-3);
    expect("tend", "1 min", 60);
    expect("tend", "1.5 h", 5400);
    expect("flap.f", "120 1/min", 2);
    expect("init.theta", "1 rad", 1);
    expect("init.theta", "10 deg", 10 * M_PI / 180);
    expect("init.theta", "10 degree", 10 * M_PI / 180);
    expect("init.psi", "0.25 rev", M_PI / 2);
    expect("init.q", "1 rad/s", 1);
    expect("init.q", "10 deg/s", 10 * M_PI / 180);
    expect("init.q", "1 rpm", 2 * M_PI / 60);
    expect("init.r", "-30 rpm", -M_PI);
    expect("init.p", "60 deg/min", M_PI / 180);
    expect("tail.CLa", "0.1 1/deg", 0.1 * 180 / M_PI);
}

/* A unit the parameter's own needs no conversion: the value is exact. */
static void test_own_units_exact(void **state)
{
    (void)state;
    assert_true(set_si("init.theta", "0.1 rad") == 0.1);
    assert_true(set_si("init.q", "0.7 rad/s") == 0.7);
    assert_true(set_si("Ix", "161064 kg m^2") == 161064);
    assert_true(set_si("u0", "136.33 m/s") == 136.33);
}

static void test_refused(void **state)
{
    (void)state;
    refused("m", "1 ft", "ft", "kg");
    refused("u0", "1 kg", "kg", "m/s");
    refused("dt", "100 Hz", "Hz", "s");        /* udunits2 would take the reciprocal */
    refused("flap.f", "60 rpm", "rpm", "Hz");  /* rpm is an angular rate: 1 rpm is not 1/60 Hz */
    refused("init.q", "1 Hz", "Hz", "deg/s");
    refused("init.q", "1 rad", "rad", "deg/s");
    refused("init.theta", "1 rad/s", "rad/s", "deg");
    refused("init.theta", "5 %", "%", "deg");  /* a pure number is no angle */
    refused("tail.CLa", "0.1 deg", "deg", "1/rad");
    refused("c", "5 m/m", "m/m", "m");
    refused("m", "2 5 kg", "5 kg", "kg");      /* a number inside the unit */
    refused("m", "2 furlongs_of_cheese", "furlongs_of_cheese", "m");
    refused("plot.width", "3 in", "in", "px"); /* px is no unit of udunits2 */
    refused("Cxu", "1 kg", "kg", "no unit");
}

static void test_convert_status(void **state)
{
    (void)state;
    double x = 0;
    assert_int_equal(dmf_unit_convert(2, "kt", "m/s", &x), DMF_UNIT_OK);
    assert_true(fabs(x / (2 * NMI / 3600) - 1) <= 4 * DBL_EPSILON);
    assert_int_equal(dmf_unit_convert(2, "nosuchunit", "m/s", &x), DMF_UNIT_UNKNOWN);
    assert_int_equal(dmf_unit_convert(2, "m", "px", &x), DMF_UNIT_FOREIGN);
    assert_int_equal(dmf_unit_convert(2, "s", "Hz", &x), DMF_UNIT_MISMATCH);
    assert_int_equal(dmf_unit_convert(2, "rpm", "Hz", &x), DMF_UNIT_MISMATCH);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup(test_lengths_speeds, setup),
        cmocka_unit_test_setup(test_mass_force_inertia, setup),
        cmocka_unit_test_setup(test_times_angles_rates, setup),
        cmocka_unit_test_setup(test_own_units_exact, setup),
        cmocka_unit_test_setup(test_refused, setup),
        cmocka_unit_test_setup(test_convert_status, setup),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
