/* test_team.c - the kernel's helper threads (dmf/team.h): every thread of
 * a call runs once with its own tid, calls after the helpers have gone to
 * sleep still run on all of them, the caller returns only when every
 * thread has finished, and threads of a call can wait for one another. */
#include <stdlib.h>
#include <time.h>
#include "testutil.h"
#include "dmf/team.h"

#define MAXTH 4

typedef struct {
    int runs[MAXTH];   /* calls each tid ran */
    int nth_seen[MAXTH];
    volatile double sink[MAXTH];
} tally;

/* Some work of a few microseconds, then the tally (each tid writes only its
 * own entries: a tid run twice or not at all shows in the counts). */
static void count(void *arg, int tid, int nth)
{
    tally *t = arg;
    double a = 1;
    for (int i = 0; i < 2000 + 1000 * tid; i++) a = a * 1.0000001 + 1e-9;
    t->sink[tid] = a;
    t->runs[tid]++;
    t->nth_seen[tid] = nth;
}

static void test_every_thread_once_per_call(void **state)
{
    (void)state;
    dmf_team *team = dmf_team_new(MAXTH - 1);
    assert_non_null(team);
    assert_int_equal(dmf_team_helpers(team), MAXTH - 1);
    for (int nth = 1; nth <= MAXTH + 2; nth++) { /* beyond the team's size: cut to it */
        tally t = {{0}, {0}, {0}};
        const int calls = 5000, used = nth < MAXTH ? nth : MAXTH;
        for (int c = 0; c < calls; c++) {
            dmf_team_run(team, nth, count, &t);
            /* all of this call's threads have finished when it returns */
            for (int k = 0; k < used; k++) assert_int_equal(t.runs[k], c + 1);
        }
        for (int k = 0; k < MAXTH; k++) {
            assert_int_equal(t.runs[k], k < used ? calls : 0);
            if (k < used) assert_int_equal(t.nth_seen[k], used);
        }
    }
    dmf_team_free(team);
}

static void sleep_ms(int ms)
{
    struct timespec ts = {0, ms * 1000000L};
    nanosleep(&ts, NULL);
}

/* Calls far apart: the helpers have slept on the futex in between (they
 * spin 1 ms) and are woken by the call. */
static void test_calls_after_sleep(void **state)
{
    (void)state;
    dmf_team *team = dmf_team_new(2);
    tally t = {{0}, {0}, {0}};
    for (int c = 1; c <= 20; c++) {
        sleep_ms(5);
        dmf_team_run(team, 3, count, &t);
        for (int k = 0; k < 3; k++) assert_int_equal(t.runs[k], c);
    }
    sleep_ms(5);
    dmf_team_free(team); /* joins helpers that sleep */
}

/* No team (NULL, as when it could not be made): the caller alone. */
static void test_no_team_runs_on_caller(void **state)
{
    (void)state;
    tally t = {{0}, {0}, {0}};
    dmf_team_run(NULL, 4, count, &t);
    assert_int_equal(t.runs[0], 1);
    assert_int_equal(t.nth_seen[0], 1);
    assert_int_equal(t.runs[1], 0);
    assert_int_equal(dmf_team_helpers(NULL), 0);
    dmf_team_free(NULL);
}

/* dmf_team_wait_count: each thread writes its own value, counts it, and
 * waits for all; then every thread sees every value (the count's release
 * and acquire), in each of many calls (a thread that waited too little
 * would read an old value: the values change with each call). */
typedef struct {
    int values[MAXTH];
    int seen[MAXTH][MAXTH];
    int counted, call;
} exchange;

static void exchange_values(void *arg, int tid, int nth)
{
    exchange *x = arg;
    double a = 1;
    for (int i = 0; i < 500 * (nth - tid); i++) a = a * 1.0000001 + 1e-9; /* tid 0 the slowest */
    x->values[tid] = x->call * MAXTH + tid + (a < 0);
    __atomic_add_fetch(&x->counted, 1, __ATOMIC_RELEASE);
    dmf_team_wait_count(&x->counted, nth);
    for (int k = 0; k < nth; k++) x->seen[tid][k] = x->values[k];
}

static void test_wait_count_sees_every_thread(void **state)
{
    (void)state;
    dmf_team *team = dmf_team_new(MAXTH - 1);
    const int nth = 1 + dmf_team_helpers(team);
    exchange x = {{0}, {{0}}, 0, 0};
    for (x.call = 1; x.call <= 2000; x.call++) {
        x.counted = 0;
        dmf_team_run(team, nth, exchange_values, &x);
        for (int t = 0; t < nth; t++)
            for (int k = 0; k < nth; k++) assert_int_equal(x.seen[t][k], x.call * MAXTH + k);
    }
    dmf_team_free(team);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_every_thread_once_per_call),
        cmocka_unit_test(test_calls_after_sleep),
        cmocka_unit_test(test_no_team_runs_on_caller),
        cmocka_unit_test(test_wait_count_sees_every_thread),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
