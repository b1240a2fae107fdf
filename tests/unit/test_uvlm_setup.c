/* test_uvlm_setup.c - the vortex-lattice set-up reports its progress, stage
 * by stage, and stops when the report asks: at every stage, with NULL and
 * "uvlm: set-up cancelled"; with or without a report the solver is the
 * same, bit for bit. */
#include "testutil.h"
#include "uvlmtest.h"

#define MAX_REPORTS 1000
typedef struct {
    int n;
    const char *stage[MAX_REPORTS];
    double done[MAX_REPORTS];
    const char *cancel_at; /* the stage whose first report cancels, NULL: none */
} reports;

static int record(void *ctx, const char *stage, double done)
{
    reports *r = ctx;
    if (r->n < MAX_REPORTS) {
        r->stage[r->n] = stage;
        r->done[r->n] = done;
        r->n++;
    }
    return r->cancel_at && strcmp(stage, r->cancel_at) == 0;
}

/* 12 x 24 panels (288: five panels of the blocked LU factors), prerolled. */
static void config(dmf_uvlm_config *c, dmf_uvlm_motion *m)
{
    dmf_uvlm_defaults(c);
    c->nx = 12;
    c->ny = 24;
    *m = (dmf_uvlm_motion){{-20, 0, -1}, {0, 0, 0}, NULL};
}

static const char *const stages[] = {"the influence matrix", "its LU factors",
                                     "the prerolled wake's influence",
                                     "the steady system with that wake", "the first solution"};
#define NSTAGES ((int)(sizeof stages / sizeof stages[0]))

static void test_reports_each_stage_in_order(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_motion m;
    config(&c, &m);
    reports r = {0};
    dmf_progress p = {&r, record};
    c.progress = &p;
    dmf_uvlm *s = make(&c, &m);
    assert_true(r.n > NSTAGES);
    int seen = 0; /* stages met, in this order ("its LU factors" twice) */
    for (int i = 0; i < r.n; i++) {
        assert_true(r.done[i] >= 0 && r.done[i] < 1);
        int same = i > 0 && strcmp(r.stage[i], r.stage[i - 1]) == 0;
        if (same) assert_true(r.done[i] > r.done[i - 1]); /* it moves on */
        else seen++;
    }
    assert_int_equal(seen, 6);
    for (int k = 0; k < NSTAGES; k++) {
        int found = 0;
        for (int i = 0; i < r.n; i++) found |= strcmp(r.stage[i], stages[k]) == 0;
        assert_true(found);
    }
    dmf_uvlm_destroy(s);
}

static void test_cancel_at_every_stage(void **state)
{
    (void)state;
    for (int k = 0; k < NSTAGES; k++) {
        dmf_uvlm_config c;
        dmf_uvlm_motion m;
        config(&c, &m);
        reports r = {.cancel_at = stages[k]};
        dmf_progress p = {&r, record};
        c.progress = &p;
        char err[256] = "";
        assert_null(dmf_uvlm_create(&c, &m, err, sizeof err));
        assert_string_equal(err, "uvlm: set-up cancelled");
        assert_string_equal(r.stage[r.n - 1], stages[k]); /* at once */
    }
}

static void test_same_solver_with_or_without_reports(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_motion m;
    config(&c, &m);
    dmf_uvlm *a = make(&c, &m);
    reports r = {0};
    dmf_progress p = {&r, record};
    c.progress = &p;
    dmf_uvlm *b = make(&c, &m);
    dmf_uvlm_forces fa, fb;
    m.v[2] = -1.5; /* a step on: the LU factors and the wake at work */
    assert_int_equal(dmf_uvlm_advance(a, c.dt, &m, &fa), 0);
    assert_int_equal(dmf_uvlm_advance(b, c.dt, &m, &fb), 0);
    assert_memory_equal(dmf_uvlm_gamma(a), dmf_uvlm_gamma(b), sizeof(double) * 12 * 24);
    assert_memory_equal(&fa, &fb, sizeof fa);
    dmf_uvlm_destroy(a);
    dmf_uvlm_destroy(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_reports_each_stage_in_order),
        cmocka_unit_test(test_cancel_at_every_stage),
        cmocka_unit_test(test_same_solver_with_or_without_reports),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
