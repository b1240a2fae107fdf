/* test_progress.c - the progress bar's ETA: the seconds left at the rate of
 * the steps since the first look, so that what came before the steps (the
 * set-up, the database's first write) does not count.  Clock values are
 * given, not read: the check is exact and does not depend on the machine. */
#include "testutil.h"
#include "dmf/run.h"

/* 10 000 steps of 1 ms each after 2 s spent before the first step; the
 * first look at step 1024.  At 75 % (step 7500) the steps left take
 * 2500 ms: the ETA is 2.5 s.  (Elapsed time over the fraction done, the
 * formula before, counts the 2 s too: (2 + 7.5) / 3 = 3.17 s.) */
static void test_eta_at_75_percent(void **state)
{
    (void)state;
    double start = 100, t0 = start + 2; /* the steps begin at t0 */
    long look = 1024, at = 7500, end = 10000;
    double eta = dmf_eta_seconds(t0 + look * 1e-3, look, t0 + at * 1e-3, at, end);
    assert_true(fabs(eta - 2.5) < 1e-9);
}

/* Exact at any point of a uniform run, and zero at its end. */
static void test_eta_uniform_rate(void **state)
{
    (void)state;
    for (long at = 2000; at <= 10000; at += 1000) {
        double eta = dmf_eta_seconds(50 + 1024 * 0.004, 1024, 50 + at * 0.004, at, 10000);
        assert_true(fabs(eta - (10000 - at) * 0.004) < 1e-9);
    }
}

/* No rate yet: no number. */
static void test_eta_unknown_before_a_step(void **state)
{
    (void)state;
    assert_true(isnan(dmf_eta_seconds(5, 1024, 6, 1024, 10000)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_eta_at_75_percent),
        cmocka_unit_test(test_eta_uniform_rate),
        cmocka_unit_test(test_eta_unknown_before_a_step),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
