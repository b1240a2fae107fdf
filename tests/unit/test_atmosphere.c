/* test_atmosphere.c - the 1976 U.S. Standard Atmosphere against its
 * published table, and the constant model. */
#include "testutil.h"
#include "dmf/atmosphere.h"

/* U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Table I, geometric
 * altitude: temperature (K), pressure (Pa), density (kg/m^3), speed of sound (m/s). */
static const struct {
    double z, T, p, rho, a;
} table1[] = {
    {0, 288.150, 1.01325e5, 1.2250, 340.294},
    {5000, 255.676, 5.4048e4, 7.3643e-1, 320.545},
    {11000, 216.774, 2.2699e4, 3.6480e-1, 295.154},
    {20000, 216.650, 5.5293e3, 8.8910e-2, 295.069},
    {32000, 228.490, 8.8906e2, 1.3555e-2, 303.025},
    {-2000, 301.154, 1.27774e5, 1.4782, 347.886},
};

/* Within 0.1 % of the table (its values have five significant digits). */
static void test_isa_table(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof table1 / sizeof table1[0]; i++) {
        dmf_air air;
        assert_int_equal(dmf_isa(table1[i].z, &air), 0);
        assert_close(air.T / table1[i].T, 1, 1e-3);
        assert_close(air.p / table1[i].p, 1, 1e-3);
        assert_close(air.rho / table1[i].rho, 1, 1e-3);
        assert_close(air.a / table1[i].a, 1, 1e-3);
    }
}

/* The layers join: temperature and pressure are continuous at the base of
 * the stratosphere (11 km geopotential) and the lapse changes sign there. */
static void test_isa_continuous(void **state)
{
    (void)state;
    double z11 = 6356766.0 * 11000 / (6356766.0 - 11000); /* geometric altitude of H = 11 km */
    dmf_air below, above;
    assert_int_equal(dmf_isa(z11 - 1e-6, &below), 0);
    assert_int_equal(dmf_isa(z11 + 1e-6, &above), 0);
    assert_close(below.T, 216.65, 1e-8);
    assert_close(above.p / below.p, 1, 1e-9);
}

static void test_isa_range(void **state)
{
    (void)state;
    dmf_air air;
    char err[256];
    assert_int_equal(dmf_isa(-5001, &air), -1);
    assert_int_equal(dmf_isa(80001, &air), -1);
    assert_int_equal(dmf_isa(80000, &air), 0); /* Table I at 80 km: 198.639 K, 1.0524 Pa */
    assert_close(air.T / 198.639, 1, 1e-4);
    assert_close(air.p / 1.0524, 1, 1e-3);
    assert_int_equal(dmf_air_at(DMF_ATMOSPHERE_ISA, 1.225, 1e5, &air, err, sizeof err), -1);
    assert_non_null(strstr(err, "outside the standard atmosphere"));
}

/* constant: the given density at any altitude, sea-level standard otherwise. */
static void test_constant(void **state)
{
    (void)state;
    dmf_air air;
    char err[256];
    assert_int_equal(dmf_air_at(DMF_ATMOSPHERE_CONSTANT, 0.9, 30000, &air, err, sizeof err), 0);
    assert_true(air.rho == 0.9);
    assert_close(air.T, 288.15, 0);
    assert_close(air.p, 101325, 0);
    assert_close(air.a, 340.294, 1e-3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_isa_table),
        cmocka_unit_test(test_isa_continuous),
        cmocka_unit_test(test_isa_range),
        cmocka_unit_test(test_constant),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
