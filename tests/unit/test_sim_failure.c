/* test_sim_failure.c - a step that does not complete leaves the run as it
 * was, stepper history included (as GSL's evolve keeps y0): continuing
 * after the failure gives the same bits as a run that never failed.
 *
 * Without that, a multistep stepper that had already pushed f_n into its
 * history before the failure pushes it again on the retry and the
 * Adams-Bashforth sum counts that derivative twice.
 *
 * The failures come from a small aero model defined here ("flaky"): linear
 * drag on the inertial velocity and a damping moment (so that every
 * derivative changes from step to step), whose `advance` fails once at a
 * chosen step, or whose `loads` fails once at a chosen trial state.
 * dmf_sim_create takes its model from the registry dmf_aero_models[] (an
 * index in dmf_case), so the run is built with aero "none" through the
 * public API and its model instance is then swapped for a flaky one by
 * setting sim->aero_type and sim->aero (the fields dmf_sim_advance uses). */
#include "testutil.h"

typedef struct {
    double dt;
    long fail_advance_at; /* fail the advance to this step once (-1: never) */
    long fail_trial_from; /* fail the first half-step trial at or after this step once */
    int failed;           /* failures so far */
} flaky;

static int flaky_loads(void *self, double t, const double *U, const dmf_inputs *in, dmf_loads *out)
{
    (void)in;
    flaky *f = self;
    double n = t / f->dt;
    int half_step = fabs(n - round(n)) > 0.25; /* an RK4 trial at t_n + dt/2 */
    if (f->fail_trial_from >= 0 && !f->failed && half_step && n >= (double)f->fail_trial_from) {
        f->failed++;
        return -1;
    }
    out->force_I = v3(-0.3 * U[DMF_U], -0.3 * U[DMF_V], -0.2 * U[DMF_W] + 0.1 * U[DMF_U]);
    out->moment_B = v3(-0.05 * U[DMF_P] + 0.02 * U[DMF_R], -0.04 * U[DMF_Q], -0.03 * U[DMF_R]);
    return 0;
}

static int flaky_advance(void *self, double t, const double *U, const dmf_inputs *in)
{
    flaky *f = self;
    (void)U; (void)in;
    if (!f->failed && lround(t / f->dt) == f->fail_advance_at) {
        f->failed++;
        return -1;
    }
    return 0;
}

static void flaky_destroy(void *self) { (void)self; }

static const dmf_aero_type flaky_type = {
    .name = "flaky", .help = "fails once, on purpose", .trial_ok = 1, .memoryless = 1,
    .loads = flaky_loads, .advance = flaky_advance, .destroy = flaky_destroy,
};

/* A run of nsteps with stepper `name` on model *f; a failure is retried
 * (once) with the remaining steps.  Returns the run; *failures counts the
 * DMF_RUN_ERROR returns. */
static dmf_sim *flaky_run(const char *name, flaky *f, long nsteps, int *failures)
{
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "flaky");
    v.m = 2; v.Ix = 0.5; v.Iy = 0.7; v.Iz = 0.9; v.Ixz = 0.05;
    dmf_case_defaults(&c, "flaky");
    c.aero = test_aero_index("none");
    c.stepper = test_stepper_index(name);
    c.dt = f->dt;
    c.uI = 12; c.wI = 1.5; c.z = 100;
    c.p = 0.4; c.q = -0.3; c.r = 0.8;
    dmf_sim *sim = test_sim(&v, &c, 0);
    sim->aero_type->destroy(sim->aero);
    sim->aero_type = &flaky_type;
    sim->aero = f;
    sim->now_loads_ok = 0;
    *failures = 0;
    while (sim->step < nsteps) {
        dmf_run_status st = dmf_sim_advance(sim, nsteps - sim->step, NULL, 0, NULL);
        if (st == DMF_RUN_OK) break;
        assert_int_equal(st, DMF_RUN_ERROR);
        assert_true(++*failures <= 1);
    }
    assert_int_equal(sim->step, nsteps);
    return sim;
}

/* The same bits with and without one failure at step `at`, and the
 * failure did happen. */
static void check_same_bits(const char *name, int trial, long at)
{
    const long n = 60;
    flaky clean = {0.01, -1, -1, 0}, bad = {0.01, trial ? -1 : at, trial ? at : -1, 0};
    int fc, fb;
    dmf_sim *a = flaky_run(name, &clean, n, &fc), *b = flaky_run(name, &bad, n, &fb);
    assert_int_equal(fc, 0);
    assert_int_equal(fb, 1);
    assert_int_equal(bad.failed, 1);
    assert_true(a->now.t == b->now.t);
    if (memcmp(a->now.U, b->now.U, sizeof a->now.U) != 0)
        fail_msg("%s, %s failing once at step %ld: final state differs (uI %.17g vs %.17g)", name,
                 trial ? "a trial state" : "advance", at, a->now.U[DMF_U], b->now.U[DMF_U]);
    assert_memory_equal(&a->now.loads, &b->now.loads, sizeof a->now.loads);
    /* the runs really move: the derivatives are not constant */
    assert_true(fabs(a->now.U[DMF_P] - 0.4) > 1e-3 && fabs(a->now.U[DMF_U] - 12) > 1e-2);
    dmf_sim_free(a);
    dmf_sim_free(b);
}

/* advance fails: every Adams-Bashforth stepper (history filled or still
 * in its RK4 start-up) and rk4. */
static void test_advance_failure_keeps_stepper(void **state)
{
    (void)state;
    static const long at[] = {1, 2, 3, 10, 37};
    for (int k = 0; dmf_steppers[k]; k++)
        for (size_t i = 0; i < sizeof at / sizeof at[0]; i++)
            check_same_bits(dmf_steppers[k]->name, 0, at[i]);
}

/* loads fail at a trial state: ab3 and ab4 during their RK4 start-up
 * (steps 0 and 1 of ab3, 0 to 2 of ab4: f_n is already in the history
 * when the trial fails), and rk4. */
static void test_trial_failure_keeps_stepper(void **state)
{
    (void)state;
    static const char *const names[] = {"ab3", "ab4", "rk4"};
    for (int k = 0; k < 3; k++)
        for (long at = 0; at < 2; at++) check_same_bits(names[k], 1, at);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_advance_failure_keeps_stepper),
        cmocka_unit_test(test_trial_failure_keeps_stepper),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
