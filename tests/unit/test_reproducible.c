/* test_reproducible.c - a run is a pure function of (vehicle, case): the
 * same inputs give the same bits, and a run split into pieces gives the
 * same bits as one piece.  Exact (memcmp) comparisons: nothing global,
 * no uninitialized history, no dependence on how `run` was chunked.
 *
 * The flight: the JetStar of data/jetstar.dmf (option 1, every derivative
 * and the w-dot coupling) started off trim in all axes, so that every term
 * of the model and of each stepper's history is non-trivial. */
#include "testutil.h"

static dmf_vehicle V;
static dmf_case C;

static int setup(void **state)
{
    (void)state;
    test_load_script("data/jetstar.dmf", &V, &C);
    C.dt = 0.01;
    C.uI = -130; C.vI = 3; C.wI = 2;          /* m/s */
    C.p = 0.05; C.q = -0.02; C.r = 0.03;      /* rad/s */
    C.phi = 0.1; C.theta = 0.05; C.psi = -0.2; /* rad */
    return 0;
}

static dmf_sim *run(const char *stepper, long n1, long n2, long record_every)
{
    dmf_case c = C;
    c.stepper = test_stepper_index(stepper);
    dmf_sim *sim = test_sim(&V, &c, record_every);
    test_advance(sim, n1);
    if (n2 > 0) test_advance(sim, n2);
    return sim;
}

/* The flight must actually move away from its start, or bit-equality
 * would be trivial. */
static void assert_moved(const dmf_sim *sim)
{
    double U0[DMF_NSTATE];
    dmf_case_initial_state(&sim->cas, U0);
    assert_true(fabs(sim->now.U[DMF_P] - U0[DMF_P]) > 1e-3);
    assert_true(fabs(sim->now.U[DMF_Q1] - U0[DMF_Q1]) > 1e-3);
}

/* Same vehicle, case, stepper and dt twice: identical final state, time
 * and loads, for every stepper of the registry dmf_steppers[].  2000 steps
 * (20 s). */
static void test_same_inputs_same_bits(void **state)
{
    (void)state;
    for (int k = 0; dmf_steppers[k]; k++) {
        const char *name = dmf_steppers[k]->name;
        dmf_sim *a = run(name, 2000, 0, 0), *b = run(name, 2000, 0, 0);
        assert_moved(a);
        assert_memory_equal(a->now.U, b->now.U, sizeof a->now.U);
        assert_true(a->now.t == b->now.t && a->step == b->step);
        assert_memory_equal(&a->now.loads, &b->now.loads, sizeof a->now.loads);
        dmf_sim_free(a);
        dmf_sim_free(b);
    }
}

/* advance(N) then advance(M) equals advance(N + M) bit for bit, at split
 * points inside each stepper's start-up (1, 2, 3 steps: the multistep
 * history is being filled) and later; with a trace (every step kept),
 * the traces are identical too, the split point recorded once. */
static void test_split_run_same_bits(void **state)
{
    (void)state;
    static const long splits[] = {1, 2, 3, 4, 777};
    const long total = 1500;
    for (int k = 0; dmf_steppers[k]; k++) {
        const char *name = dmf_steppers[k]->name;
        dmf_sim *whole = run(name, total, 0, 1);
        assert_moved(whole);
        assert_int_equal(whole->trace.n, total + 1); /* t = 0 .. total dt */
        for (size_t s = 0; s < sizeof splits / sizeof splits[0]; s++) {
            dmf_sim *part = run(name, splits[s], total - splits[s], 1);
            if (memcmp(whole->now.U, part->now.U, sizeof whole->now.U) != 0)
                fail_msg("%s split at %ld: final state differs (p %.17g vs %.17g)", name,
                         splits[s], whole->now.U[DMF_P], part->now.U[DMF_P]);
            assert_true(whole->now.t == part->now.t);
            assert_int_equal(part->trace.n, whole->trace.n);
            assert_memory_equal(part->trace.s, whole->trace.s, whole->trace.n * sizeof(dmf_sample));
            dmf_sim_free(part);
        }
        /* many pieces: 1500 single steps */
        dmf_case c = C;
        c.stepper = k;
        dmf_sim *steps = test_sim(&V, &c, 0);
        for (long i = 0; i < total; i++) test_advance(steps, 1);
        assert_memory_equal(whole->now.U, steps->now.U, sizeof whole->now.U);
        dmf_sim_free(steps);
        dmf_sim_free(whole);
    }
}

/* The time of step n is n dt exactly (computed, not summed: 0.01 added
 * 1000 times is 9.99999999999983, not 10), however the run is split. */
static void test_time_is_n_dt(void **state)
{
    (void)state;
    dmf_sim *sim = run("ab2", 333, 667, 0);
    assert_true(sim->now.t == 0.01 * 1000);
    assert_int_equal(sim->step, 1000);
    dmf_sim_free(sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_same_inputs_same_bits),
        cmocka_unit_test(test_split_run_same_bits),
        cmocka_unit_test(test_time_is_n_dt),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
