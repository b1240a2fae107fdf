/* test_recording.c - what a run keeps: one sample per store.dt of simulated
 * time (the first step at or past each multiple, and the last state), or
 * every store.every-th step; store.dt auto is 0.02 s, or 1/50 of a
 * flapping period when that is shorter.  The recorded samples are the
 * states the run went through, bit for bit. */
#include "testutil.h"

static void drone(dmf_vehicle *v, dmf_case *c) { test_load_script("data/drone.dmf", v, c); }

static dmf_sim *sim_recording(const dmf_vehicle *v, const dmf_case *c, dmf_recording r)
{
    char err[256];
    dmf_sim *sim = dmf_sim_create(v, c, r, err, sizeof err);
    if (!sim) fail_msg("dmf_sim_create: %s", err);
    return sim;
}

/* The drone's 200-s flight at dt = 0.00065 s, one sample per 0.02 s:
 * 10 001 samples, each the first step at or past its multiple of 0.02 s
 * (the step before it is short of it), the last one the final state. */
static void test_interval_keeps_first_step_past_each_multiple(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    drone(&v, &c);
    c.aero = test_aero_index("linear"); /* option 1: the whole flight in a moment */
    assert_true(c.dt == 0.00065);
    dmf_sim *sim = sim_recording(&v, &c, (dmf_recording){0, 0.02});
    long nsteps = 307693; /* 200 s */
    test_advance(sim, nsteps);
    assert_int_equal(sim->trace.n, 10001);
    for (size_t k = 0; k < sim->trace.n; k++) {
        double t = sim->trace.s[k].t, multiple = 0.02 * (double)k;
        long step = lround(t / c.dt);
        assert_true(t >= multiple - 1e-9);
        assert_true(c.dt * (double)(step - 1) < multiple - 1e-9 || step == 0);
    }
    assert_true(sim->trace.s[sim->trace.n - 1].t == sim->now.t);
    assert_memory_equal(sim->trace.s[sim->trace.n - 1].U, sim->now.U, sizeof sim->now.U);
    dmf_sim_free(sim);
}

/* The same run recorded every step: the interval's samples are exactly
 * those of its steps (the recording does not change what is computed). */
static void test_interval_samples_are_the_run_states(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    drone(&v, &c);
    c.aero = test_aero_index("linear");
    long nsteps = 20000;
    dmf_sim *every = sim_recording(&v, &c, (dmf_recording){1, 0});
    dmf_sim *by_time = sim_recording(&v, &c, (dmf_recording){0, 0.05});
    test_advance(every, nsteps);
    test_advance(by_time, 7000); /* in two advances: the schedule goes on across them */
    test_advance(by_time, nsteps - 7000);
    assert_int_equal(every->trace.n, (size_t)nsteps + 1);
    /* 13 s in 0.05-s intervals: 261 multiples (0 .. 13 s), the last at the final step */
    assert_int_equal(by_time->trace.n, 261);
    for (size_t k = 0; k < by_time->trace.n; k++) {
        const dmf_sample *s = &by_time->trace.s[k];
        size_t step = (size_t)lround(s->t / c.dt);
        assert_true(every->trace.s[step].t == s->t);
        assert_memory_equal(every->trace.s[step].U, s->U, sizeof s->U);
    }
    assert_memory_equal(every->now.U, by_time->now.U, sizeof every->now.U);
    dmf_sim_free(every);
    dmf_sim_free(by_time);
}

/* store.every and store.dt: which rules, and store.dt auto. */
static void test_recording_for_settings(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_settings s;
    drone(&v, &c);
    dmf_settings_defaults(&s);
    c.aero = test_aero_index("linear");
    dmf_recording r = dmf_recording_for(&s, &v, &c);
    assert_int_equal(r.every, 0);
    assert_true(r.interval == 0.02); /* auto: 50 per second of flight */
    c.aero = test_aero_index("uvlm");
    dmf_param_target t = {&v, &c, &s};
    char err[256];
    /* A wing flapping at 5 Hz: 50 per period is 0.004 s. */
    assert_int_equal(dmf_param_set(dmf_param_find("flap.f"), t, "5", err, sizeof err), 0);
    assert_int_equal(dmf_param_set(dmf_param_find("flap.h0"), t, "0.01", err, sizeof err), 0);
    assert_close(dmf_recording_for(&s, &v, &c).interval, 0.2 / 50, 1e-18);
    /* A slow one (0.5 Hz: 0.04 s per fiftieth) keeps 0.02 s. */
    assert_int_equal(dmf_param_set(dmf_param_find("flap.f"), t, "0.5", err, sizeof err), 0);
    assert_true(dmf_recording_for(&s, &v, &c).interval == 0.02);
    /* No amplitude: the wing does not flap, whatever f. */
    assert_int_equal(dmf_param_set(dmf_param_find("flap.f"), t, "50", err, sizeof err), 0);
    assert_int_equal(dmf_param_set(dmf_param_find("flap.h0"), t, "0", err, sizeof err), 0);
    assert_true(dmf_recording_for(&s, &v, &c).interval == 0.02);
    /* store.dt as set, unless store.every is. */
    assert_int_equal(dmf_param_set(dmf_param_find("store.dt"), t, "0.1", err, sizeof err), 0);
    assert_true(dmf_recording_for(&s, &v, &c).interval == 0.1);
    assert_int_equal(dmf_param_set(dmf_param_find("store.every"), t, "7", err, sizeof err), 0);
    r = dmf_recording_for(&s, &v, &c);
    assert_int_equal(r.every, 7);
    assert_true(r.interval == 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_interval_keeps_first_step_past_each_multiple),
        cmocka_unit_test(test_interval_samples_are_the_run_states),
        cmocka_unit_test(test_recording_for_settings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
