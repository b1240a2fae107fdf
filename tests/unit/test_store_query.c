/* test_store_query.c - the typed reads of the store against a real SQLite
 * :memory: database filled through the public store API. */
#include "testutil.h"
#include <stdlib.h>
#include "dmf/store.h"

static char err[1024];

/* A ball falling for `steps` steps of dt, stored as one complete run. */
static int64_t store_shot(dmf_store *st, const char *case_name, double dt, long steps, long every)
{
    dmf_vehicle v;
    dmf_case c;
    dmf_settings set;
    dmf_vehicle_defaults(&v, "ball");
    dmf_case_defaults(&c, case_name);
    dmf_settings_defaults(&set);
    c.aero = test_aero_index("none");
    c.stepper = test_stepper_index("rk4");
    c.dt = dt;
    c.uI = 20;
    c.z = 1000;
    dmf_sim *sim = test_sim(&v, &c, every);
    int64_t id;
    size_t written = 0;
    assert_int_equal(dmf_store_run_begin(st, sim, &set, NAN, &id, err, sizeof err), 0);
    test_advance(sim, steps);
    assert_int_equal(dmf_store_run_update(st, id, sim, &written, "complete", NULL, 0.25, err, sizeof err), 0);
    dmf_sim_free(sim);
    return id;
}

static int setup(void **state)
{
    dmf_store *st;
    if (dmf_store_open(&st, ":memory:", err, sizeof err) != 0) return -1;
    store_shot(st, "shot", 0.01, 100, 1);
    store_shot(st, "other", 0.02, 50, 10);
    *state = st;
    return 0;
}

static int teardown(void **state)
{
    dmf_store_close(*state);
    return 0;
}

static void test_list_runs(void **state)
{
    dmf_store *st = *state;
    dmf_run_record *r;
    size_t n;
    assert_int_equal(dmf_store_list_runs(st, NULL, 0, &r, &n, err, sizeof err), 0);
    assert_int_equal(n, 2);
    assert_int_equal(r[0].id, 1);
    assert_string_equal(r[0].case_name, "shot");
    assert_string_equal(r[0].vehicle_name, "ball");
    assert_string_equal(r[0].stepper, "rk4");
    assert_string_equal(r[0].status, "complete");
    assert_int_equal(r[0].steps, 100);
    assert_close(r[0].dt, 0.01, 0);
    assert_close(r[0].t_end, 1.0, 1e-12);
    assert_close(r[0].wall_time, 0.25, 0);
    assert_string_equal(r[0].message, ""); /* NULL */
    assert_int_equal(r[1].id, 2);
    free(r);
    assert_int_equal(dmf_store_list_runs(st, "other", 0, &r, &n, err, sizeof err), 0);
    assert_int_equal(n, 1);
    assert_int_equal(r[0].id, 2);
    assert_int_equal(r[0].store_every, 10);
    free(r);
    assert_int_equal(dmf_store_list_runs(st, "", 1, &r, &n, err, sizeof err), 0);
    assert_int_equal(n, 1);
    assert_int_equal(r[0].id, 2); /* the last one */
    free(r);
    assert_int_equal(dmf_store_list_runs(st, "nosuch", 0, &r, &n, err, sizeof err), 0);
    assert_int_equal(n, 0);
    free(r);
}

static void test_get_run_and_last(void **state)
{
    dmf_store *st = *state;
    dmf_run_record r;
    assert_int_equal(dmf_store_get_run(st, 2, &r, err, sizeof err), 0);
    assert_string_equal(r.case_name, "other");
    assert_int_equal(r.steps, 50);
    assert_true(r.finished_at[0] != '\0');
    assert_int_equal(dmf_store_get_run(st, 9, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "has no run 9"));
    int64_t ids[4];
    int count;
    assert_int_equal(dmf_store_last_runs(st, 4, ids, &count, err, sizeof err), 0);
    assert_int_equal(count, 2);
    assert_int_equal(ids[0], 1);
    assert_int_equal(ids[1], 2);
    assert_int_equal(dmf_store_last_runs(st, 1, ids, &count, err, sizeof err), 0);
    assert_int_equal(count, 1);
    assert_int_equal(ids[0], 2);
}

static void test_metrics_and_params(void **state)
{
    dmf_store *st = *state;
    dmf_metric_row *m;
    size_t n;
    assert_int_equal(dmf_store_run_metrics(st, 1, &m, &n, err, sizeof err), 0);
    assert_true(n > 10);
    int found = 0;
    for (size_t i = 0; i < n; i++) {
        if (i > 0) assert_true(strcmp(m[i - 1].name, m[i].name) < 0); /* by name */
        if (!strcmp(m[i].name, "final_t")) {
            found = 1;
            assert_close(m[i].value, 1.0, 1e-12);
            assert_string_equal(m[i].unit, "s");
        }
    }
    assert_true(found);
    free(m);
    dmf_param_row *p;
    assert_int_equal(dmf_store_run_params(st, 1, &p, &n, err, sizeof err), 0);
    assert_true(n > 10);
    assert_string_equal(p[0].scope, "vehicle"); /* scope DESC: vehicle, session, case */
    assert_string_equal(p[n - 1].scope, "case");
    int dt = 0, stepper = 0;
    for (size_t i = 0; i < n; i++) {
        if (!strcmp(p[i].scope, "case") && !strcmp(p[i].name, "dt")) {
            dt = 1;
            assert_int_equal(p[i].value.type, DMF_VALUE_REAL);
            assert_close(p[i].value.real, 0.01, 0);
            assert_string_equal(p[i].unit, "s");
        }
        if (!strcmp(p[i].name, "stepper")) {
            stepper = 1;
            assert_int_equal(p[i].value.type, DMF_VALUE_TEXT);
            assert_string_equal(p[i].value.text, "rk4");
        }
    }
    assert_true(dt && stepper);
    free(p);
}

static void test_compare(void **state)
{
    dmf_store *st = *state;
    int64_t ids[2] = {1, 2};
    dmf_compare_row *r;
    size_t n;
    assert_int_equal(dmf_store_compare_params(st, ids, 2, &r, &n, err, sizeof err), 0);
    int dt = 0, g = 0;
    for (size_t i = 0; i < n; i++) {
        /* every parameter, marked when its values differ */
        const dmf_store_value *a = &r[i].values[0], *b = &r[i].values[1];
        int same = a->type == b->type && (a->type == DMF_VALUE_NULL ||
                                          (a->type == DMF_VALUE_REAL && a->real == b->real) ||
                                          (a->type == DMF_VALUE_TEXT && !strcmp(a->text, b->text)));
        assert_int_equal(r[i].differs, !same);
        if (!strcmp(r[i].scope, "case") && !strcmp(r[i].name, "dt")) {
            dt = 1;
            assert_true(r[i].differs);
            assert_close(a->real, 0.01, 0);
            assert_close(b->real, 0.02, 0);
        }
        if (!strcmp(r[i].name, "g")) g = !r[i].differs; /* equal in both */
    }
    assert_true(dt);
    assert_true(g);
    free(r);
    assert_int_equal(dmf_store_compare_metrics(st, ids, 2, &r, &n, err, sizeof err), 0);
    int t = 0;
    for (size_t i = 0; i < n; i++) {
        assert_string_equal(r[i].scope, "");
        if (!strcmp(r[i].name, "final_t")) {
            t = 1;
            assert_close(r[i].values[0].real, 1.0, 1e-12);
            assert_close(r[i].values[1].real, 1.0, 1e-12);
        }
    }
    assert_true(t);
    free(r);
    assert_int_equal(dmf_store_compare_metrics(st, ids, 1, &r, &n, err, sizeof err), -1);
}

static void test_samples(void **state)
{
    dmf_store *st = *state;
    const char *vars[2] = {"t", "z"};
    double *v;
    long n;
    assert_int_equal(dmf_store_samples(st, 1, vars, 2, 0, &v, &n, err, sizeof err), 0);
    assert_int_equal(n, 101); /* t = 0 and every step */
    assert_close(v[0], 0, 0);
    assert_close(v[1], 1000, 0);
    assert_close(v[2 * 100], 1.0, 1e-12);
    free(v);
    assert_int_equal(dmf_store_samples(st, 1, vars, 2, 10, &v, &n, err, sizeof err), 0);
    assert_true(n <= 10 && n >= 5);
    for (long i = 1; i < n; i++) assert_true(v[2 * i] > v[2 * (i - 1)]); /* in step order */
    free(v);
    const char *bad[1] = {"z; DROP TABLE runs"};
    assert_int_equal(dmf_store_samples(st, 1, bad, 1, 0, &v, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "no sample column"));
}

static void test_run_values(void **state)
{
    dmf_store *st = *state;
    const char *metrics[2] = {"final_t", "final_nosuch"};
    double out[3];
    assert_int_equal(dmf_store_run_values(st, 2, "dt", metrics, 2, out, err, sizeof err), 0);
    assert_close(out[0], 0.02, 0);
    assert_close(out[1], 1.0, 1e-12);
    assert_true(isnan(out[2]));
}

/* The names completion and `vehicle list saved` read: sorted, each once. */
static void test_names(void **state)
{
    dmf_store *st = *state;
    dmf_store_name *names;
    size_t n;
    assert_int_equal(dmf_store_names(st, DMF_NAMES_VEHICLES, &names, &n, err, sizeof err), 0);
    assert_int_equal(n, 0);
    free(names);
    dmf_vehicle v;
    dmf_vehicle_defaults(&v, "zeta");
    assert_int_equal(dmf_store_save_vehicle(st, &v, err, sizeof err), 0);
    dmf_vehicle_defaults(&v, "alpha");
    assert_int_equal(dmf_store_save_vehicle(st, &v, err, sizeof err), 0);
    assert_int_equal(dmf_store_names(st, DMF_NAMES_VEHICLES, &names, &n, err, sizeof err), 0);
    assert_int_equal(n, 2);
    assert_string_equal(names[0].name, "alpha");
    assert_string_equal(names[1].name, "zeta");
    assert_int_equal(strlen(names[0].saved_at), 20); /* 2026-12-16T10:35:16Z */
    free(names);
    assert_int_equal(dmf_store_names(st, DMF_NAMES_CASES, &names, &n, err, sizeof err), 0);
    assert_int_equal(n, 0);
    free(names);
    assert_int_equal(dmf_store_names(st, DMF_NAMES_RUNS, &names, &n, err, sizeof err), 0);
    assert_int_equal(n, 2);
    assert_string_equal(names[0].name, "1");
    assert_string_equal(names[1].name, "2");
    free(names);
    /* Both runs have the same metrics: each name comes once, in order. */
    dmf_metric_row *m;
    size_t nm;
    assert_int_equal(dmf_store_run_metrics(st, 1, &m, &nm, err, sizeof err), 0);
    assert_int_equal(dmf_store_names(st, DMF_NAMES_METRICS, &names, &n, err, sizeof err), 0);
    assert_int_equal(n, nm);
    for (size_t i = 0; i + 1 < n; i++) assert_true(strcmp(names[i].name, names[i + 1].name) < 0);
    free(names);
    free(m);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test_setup_teardown(test_list_runs, setup, teardown),
        cmocka_unit_test_setup_teardown(test_get_run_and_last, setup, teardown),
        cmocka_unit_test_setup_teardown(test_metrics_and_params, setup, teardown),
        cmocka_unit_test_setup_teardown(test_compare, setup, teardown),
        cmocka_unit_test_setup_teardown(test_samples, setup, teardown),
        cmocka_unit_test_setup_teardown(test_run_values, setup, teardown),
        cmocka_unit_test_setup_teardown(test_names, setup, teardown),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
