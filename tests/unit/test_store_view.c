/* test_store_view.c - the view samples (src/store/sample_values.sql)
 * derives from sample_state the values dymoflaps computes in C
 * (dmf_vars_eval), for every variable of every sample of runs of each aero
 * model, and NULL where C has NaN (another model's outputs). */
#include "testutil.h"
#include <sqlite3.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "dmf/param.h"
#include "dmf/store.h"
#include "dmf/vars.h"

static char err[1024];

/* Store `steps` steps of (v, c) with every step kept, then compare every
 * column of the view with the C value of the same sample.  The tolerance:
 * the view repeats vars.c's operations in the same order, so the values
 * are the same bit for bit, but theta, phi and psi, whose hypot() SQLite
 * lacks: sqrt(x*x + y*y) is off by at most an ulp or so, 1e-12 relative
 * leaves a margin of 1e4.  Returns the number of values compared. */
static long compare_run(const dmf_vehicle *v, const dmf_case *c, long steps)
{
    sqlite3 *db;
    char path[] = "/tmp/dmf-view-XXXXXX";
    int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    unlink(path);
    dmf_store *st;
    assert_int_equal(dmf_store_open(&st, path, err, sizeof err), 0);
    dmf_settings set;
    dmf_settings_defaults(&set);
    set.store_every = 1;
    dmf_sim *sim = test_sim(v, c, 1);
    int64_t id;
    size_t written = 0;
    assert_int_equal(dmf_store_run_begin(st, sim, &set, NAN, &id, err, sizeof err), 0);
    test_advance(sim, steps);
    assert_int_equal(dmf_store_run_update(st, id, sim, &written, "complete", NULL, 0, err, sizeof err), 0);
    dmf_store_close(st);

    assert_int_equal(sqlite3_open(path, &db), SQLITE_OK);
    sqlite3_stmt *s;
    assert_int_equal(sqlite3_prepare_v2(db, "SELECT * FROM samples WHERE run = ?1 ORDER BY step", -1, &s, NULL),
                     SQLITE_OK);
    sqlite3_bind_int64(s, 1, id);
    int col[DMF_NVARS];
    for (int k = 0; k < DMF_NVARS; k++) {
        col[k] = -1;
        for (int i = 0; i < sqlite3_column_count(s); i++)
            if (strcmp(sqlite3_column_name(s, i), dmf_var_at(k)->name) == 0) col[k] = i;
        if (col[k] < 0) fail_msg("the view has no column %s", dmf_var_at(k)->name);
    }
    long rows = 0, compared = 0;
    double var[DMF_NVARS];
    while (sqlite3_step(s) == SQLITE_ROW) {
        assert_true((size_t)rows < sim->trace.n);
        dmf_vars_eval(&sim->trace.s[rows], &sim->vehicle, var);
        for (int k = 0; k < DMF_NVARS; k++) {
            int null = sqlite3_column_type(s, col[k]) == SQLITE_NULL;
            double got = sqlite3_column_double(s, col[k]);
            if (isnan(var[k]) != null || (!null && !(fabs(got - var[k]) <= 1e-12 * fabs(var[k]))))
                fail_msg("sample %ld, %s: the view has %s%.17g, C %.17g", rows, dmf_var_at(k)->name,
                         null ? "NULL " : "", got, var[k]);
            compared++;
        }
        rows++;
    }
    sqlite3_finalize(s);
    sqlite3_close(db);
    unlink(path);
    assert_int_equal(rows, (long)sim->trace.n);
    dmf_sim_free(sim);
    return compared;
}

/* Option 1 (linear derivatives): the drone's glide. */
static void test_drone_option1(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_set(&v, &c, "aero", "linear");
    test_set(&v, &c, "init.theta", "5");
    assert_true(compare_run(&v, &c, 3000) > 0);
}

/* The standard atmosphere at 3 km: the stored air, and the coefficients
 * and mach from the local density and speed of sound. */
static void test_drone_isa(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_set(&v, &c, "aero", "linear");
    test_set(&v, &c, "atmosphere", "isa");
    test_set(&v, &c, "init.z", "3000");
    assert_true(compare_run(&v, &c, 2000) > 0);
}

/* Option 2 (vortex lattice): its wing outputs, the others' NULL. */
static void test_drone_option2(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_set(&v, &c, "aero", "uvlm");
    assert_true(compare_run(&v, &c, 40) > 0);
}

/* The Jetstar's phugoid, option 1 with the Jetstar's own S, c, rho. */
static void test_jetstar(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/jetstar.dmf", &v, &c);
    test_set(&v, &c, "init.theta", "1");
    assert_true(compare_run(&v, &c, 2000) > 0);
}

/* A tumbling body under a constant force: every attitude, both signs of
 * uB and wB, the lift direction flipping; the wing outputs NULL. */
static void test_tumbling(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "box");
    dmf_case_defaults(&c, "tumble");
    test_set(&v, &c, "aero", "constant");
    test_set(&v, &c, "constant.Fx", "3");
    test_set(&v, &c, "constant.Fz", "-2");
    test_set(&v, &c, "init.uI", "-10");
    test_set(&v, &c, "init.wI", "4");
    test_set(&v, &c, "init.p", "200");
    test_set(&v, &c, "init.q", "150");
    test_set(&v, &c, "init.r", "-90");
    test_set(&v, &c, "dt", "0.001");
    assert_true(compare_run(&v, &c, 5000) > 0);
}

/* At rest: vT = 0, so alpha, gamma and the coefficients are 0 as in C. */
static void test_at_rest(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "still");
    dmf_case_defaults(&c, "still");
    test_set(&v, &c, "g", "0");
    assert_true(compare_run(&v, &c, 10) > 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drone_option1), cmocka_unit_test(test_drone_isa), cmocka_unit_test(test_drone_option2),
        cmocka_unit_test(test_jetstar), cmocka_unit_test(test_tumbling), cmocka_unit_test(test_at_rest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
