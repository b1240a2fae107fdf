/* test_run.c - the run layer without the prompt: a workspace runs a case,
 * stores it as it goes (status, steps, final state), reruns it from its
 * snapshot bit for bit, and a sink that asks to stop leaves an
 * 'interrupted' run with the state kept. */
#include "testutil.h"
#include "dmf/run.h"

static void jetstar_workspace(dmf_workspace *w)
{
    assert_int_equal(dmf_ws_init(w, ":memory:"), 0);
    test_load_script("data/jetstar.dmf", dmf_ws_vehicle(w), dmf_ws_case(w));
    dmf_ws_changed(w);
}

static void test_advance_stores_the_run(void **state)
{
    (void)state;
    dmf_workspace w;
    jetstar_workspace(&w);
    dmf_run_result res;
    assert_int_equal(dmf_ws_advance(&w, 1000, NULL, 0, NULL, &res), 0);
    assert_int_equal(res.status, DMF_RUN_OK);
    assert_int_equal(res.steps, 1000);
    assert_int_equal(res.nwarnings, 0);
    assert_true(w.run_id > 0);
    dmf_stored_run r;
    char err[1024];
    assert_int_equal(dmf_store_load_run(w.store, w.run_id, &r, err, sizeof err), 0);
    assert_int_equal(r.steps, 1000);
    assert_string_equal(r.status, "complete");
    assert_memory_equal(r.U, w.sim->now.U, sizeof r.U); /* the exact final state */

    /* Advancing again brings the same stored run up to date. */
    int64_t id = w.run_id;
    assert_int_equal(dmf_ws_advance(&w, 500, NULL, 0, NULL, &res), 0);
    assert_true(w.run_id == id);
    assert_int_equal(dmf_store_load_run(w.store, id, &r, err, sizeof err), 0);
    assert_int_equal(r.steps, 1500);

    /* A rerun from the snapshot is a new run, bit-identical. */
    double U[DMF_NSTATE];
    memcpy(U, w.sim->now.U, sizeof U);
    long nsteps;
    char until[256];
    assert_int_equal(dmf_ws_rerun_prepare(&w, id, &nsteps, until, sizeof until, err, sizeof err), 0);
    assert_int_equal(nsteps, 1500);
    assert_int_equal(dmf_ws_advance(&w, nsteps, NULL, 0, NULL, &res), 0);
    assert_true(w.run_id != id);
    assert_memory_equal(w.sim->now.U, U, sizeof U);
    dmf_ws_free(&w);
}

static int stop_at_300(void *ctx, dmf_sim *sim)
{
    (void)ctx;
    return sim->step == 300;
}

static void test_interrupted_by_a_sink(void **state)
{
    (void)state;
    dmf_workspace w;
    jetstar_workspace(&w);
    dmf_sink stop = {NULL, 1, stop_at_300};
    dmf_run_result res;
    assert_int_equal(dmf_ws_advance(&w, 1000, &stop, 1, NULL, &res), 0);
    assert_int_equal(res.status, DMF_RUN_INTERRUPTED);
    assert_int_equal(res.steps, 300);
    dmf_stored_run r;
    char err[1024];
    assert_int_equal(dmf_store_load_run(w.store, w.run_id, &r, err, sizeof err), 0);
    assert_string_equal(r.status, "interrupted");
    assert_int_equal(r.steps, 300);
    dmf_ws_free(&w);
}

/* A sink that records the due sample of the state it sees (as the store's
 * chunks do, so that a kill -9 right after one leaves the samples up to the
 * stored state): the sample is the current state's, and the trace is the
 * one a run without the sink keeps (no sample twice, none moved). */
typedef struct { long recorded, calls; int wrong; } record_tally;

static int record_now(void *ctx, dmf_sim *sim)
{
    record_tally *t = ctx;
    const size_t n = sim->trace.n;
    assert_int_equal(dmf_sim_current_loads(sim), 0);
    dmf_sim_record_due(sim);
    t->calls++;
    if (sim->trace.n > n) {
        t->recorded++;
        t->wrong |= sim->trace.s[sim->trace.n - 1].t != sim->now.t;
    }
    return 0;
}

static void test_sink_records_the_due_sample(void **state)
{
    (void)state;
    dmf_workspace a, b;
    jetstar_workspace(&a);
    jetstar_workspace(&b);
    record_tally t = {0, 0, 0};
    dmf_sink sink = {&t, 1, record_now};
    dmf_run_result res;
    assert_int_equal(dmf_ws_advance(&a, 3000, &sink, 1, NULL, &res), 0);
    assert_int_equal(dmf_ws_advance(&b, 3000, NULL, 0, NULL, &res), 0);
    assert_int_equal(t.calls, 3000);
    assert_true(t.recorded > 0);
    assert_false(t.wrong);
    assert_int_equal(a.sim->trace.n, b.sim->trace.n);
    assert_int_equal(t.recorded, (long)a.sim->trace.n - 1); /* all but the initial state's */
    for (size_t k = 0; k < a.sim->trace.n; k++)
        assert_memory_equal(&a.sim->trace.s[k], &b.sim->trace.s[k], sizeof a.sim->trace.s[k]);
    dmf_ws_free(&a);
    dmf_ws_free(&b);
}

/* A run that ends by an error of its aero model is stored as 'error' with
 * the model's message (it was 'interrupted').  The model is swapped in as
 * test_sim_failure.c does: the registry builds only registered models. */
static int failing_loads(void *self, double t, const double *U, const dmf_inputs *in, dmf_loads *out)
{
    (void)self; (void)U; (void)in;
    out->force_I = v3(0, 0, 0);
    out->moment_B = v3(0, 0, 0);
    return t > 0.0025 ? -1 : 0;
}
static const char *failing_error(void *self) { (void)self; return "the test model gives up"; }
static void no_destroy(void *self) { (void)self; }
static const dmf_aero_type failing_type = {
    .name = "failing", .help = "fails after 2.5 ms", .trial_ok = 1, .memoryless = 1,
    .loads = failing_loads, .advance = dmf_aero_advance_nothing, .destroy = no_destroy,
    .error = failing_error,
};

static void test_error_is_stored_as_error(void **state)
{
    (void)state;
    dmf_workspace w;
    jetstar_workspace(&w);
    char err[256];
    dmf_sim *sim = dmf_ws_sim(&w, err, sizeof err);
    assert_non_null(sim);
    sim->aero_type->destroy(sim->aero);
    sim->aero_type = &failing_type;
    sim->aero = NULL;
    dmf_run_result res;
    assert_int_equal(dmf_ws_advance(&w, 100, NULL, 0, NULL, &res), 0);
    assert_int_equal(res.status, DMF_RUN_ERROR);
    assert_int_equal(res.steps, 3);
    assert_non_null(strstr(res.message, "the test model gives up"));
    dmf_stored_run r;
    assert_int_equal(dmf_store_load_run(w.store, w.run_id, &r, err, sizeof err), 0);
    assert_string_equal(r.status, "error");
    assert_int_equal(r.steps, 3);
    dmf_ws_free(&w);
}

/* No database: the run goes on and says why it is not stored. */
static void test_unstored_run_warns(void **state)
{
    (void)state;
    dmf_workspace w;
    jetstar_workspace(&w);
    snprintf(w.db_path, sizeof w.db_path, "/nonexistent-dir/x.db");
    dmf_run_result res;
    assert_int_equal(dmf_ws_advance(&w, 10, NULL, 0, NULL, &res), 0);
    assert_int_equal(res.status, DMF_RUN_OK);
    assert_int_equal(res.nwarnings, 1);
    assert_non_null(strstr(res.warnings[0], "run not stored"));
    assert_non_null(strstr(res.warnings[0], "/nonexistent-dir/x.db"));
    assert_int_equal(w.sim->step, 10);
    dmf_ws_free(&w);
}

/* Vehicles and cases: add, find, use, delete, and the rules on names. */
static void test_objects(void **state)
{
    (void)state;
    dmf_workspace w;
    assert_int_equal(dmf_ws_init(&w, ":memory:"), 0);
    char err[256];
    int i = dmf_ws_add(&w, DMF_VEHICLES, "drone", NULL, err, sizeof err);
    assert_int_equal(i, 1);
    assert_int_equal(dmf_ws_add(&w, DMF_VEHICLES, "drone", NULL, err, sizeof err), -1);
    assert_non_null(strstr(err, "exists already"));
    assert_int_equal(dmf_ws_add(&w, DMF_CASES, "", NULL, err, sizeof err), -1);
    dmf_ws_use(&w, DMF_VEHICLES, i);
    assert_string_equal(dmf_ws_vehicle(&w)->name, "drone");
    assert_int_equal(dmf_ws_delete(&w, DMF_VEHICLES, i, err, sizeof err), -1); /* in use */
    assert_int_equal(dmf_ws_delete(&w, DMF_VEHICLES, 0, err, sizeof err), 0);
    assert_int_equal(dmf_ws_count(&w, DMF_VEHICLES), 1);
    assert_string_equal(dmf_ws_vehicle(&w)->name, "drone");
    dmf_ws_free(&w);
}

/* `set NAME VALUE` as the prompt does it. */
static void set(dmf_workspace *w, const char *name, const char *value)
{
    char err[256];
    assert_int_equal(dmf_param_set(dmf_param_find(name), dmf_ws_target(w), value, err, sizeof err), 0);
    dmf_ws_changed(w);
}

/* What a run in progress counts as edits: values of the current vehicle
 * and case that differ from when it began; none before the first step,
 * after a switch, after a reset, or for settings. */
static void test_edits(void **state)
{
    (void)state;
    dmf_workspace w;
    jetstar_workspace(&w);
    w.settings.store_runs = 0;
    char err[256], what[256];
    dmf_run_result res;
    assert_non_null(dmf_ws_sim(&w, err, sizeof err));
    set(&w, "m", "2");
    assert_int_equal(dmf_ws_edits(&w, what, sizeof what), 0); /* no step yet */
    assert_int_equal(dmf_ws_advance(&w, 10, NULL, 0, NULL, &res), 0);
    assert_true(w.sim->vehicle.m == 2); /* rebuilt with it */
    set(&w, "m", "2");
    set(&w, "store.every", "5");
    assert_int_equal(dmf_ws_edits(&w, what, sizeof what), 0); /* the same value; a setting */
    set(&w, "rho", "1");
    set(&w, "m", "3");
    set(&w, "g", "9");
    assert_int_equal(dmf_ws_edits(&w, what, sizeof what), 3);
    assert_string_equal(what, "vehicle 'test' (m, rho) and case 'test' (g)");
    assert_int_equal(dmf_ws_edits(&w, what, 12), 3); /* truncated, terminated */
    assert_string_equal(what, "vehicle 'te");
    set(&w, "g", "9.81");
    assert_int_equal(dmf_ws_edits(&w, NULL, 0), 2); /* g set back */
    assert_non_null(dmf_ws_reset(&w, err, sizeof err));
    assert_int_equal(dmf_ws_advance(&w, 10, NULL, 0, NULL, &res), 0);
    assert_int_equal(dmf_ws_edits(&w, NULL, 0), 0);
    set(&w, "m", "4");
    assert_int_equal(dmf_ws_add(&w, DMF_VEHICLES, "other", NULL, err, sizeof err), 1);
    dmf_ws_use(&w, DMF_VEHICLES, 1);
    assert_int_equal(dmf_ws_edits(&w, NULL, 0), 0); /* the next run is a new one */
    dmf_ws_free(&w);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_advance_stores_the_run),
        cmocka_unit_test(test_interrupted_by_a_sink),
        cmocka_unit_test(test_sink_records_the_due_sample),
        cmocka_unit_test(test_error_is_stored_as_error),
        cmocka_unit_test(test_unstored_run_warns),
        cmocka_unit_test(test_objects),
        cmocka_unit_test(test_edits),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
