/* test_uvlm_rings.c - the committed wake's rings (uvlm.c): a prescribed
 * wake's solve reads its lattice in place from them (the shedding line in
 * the spare slot before the head, the far row after the last committed row,
 * the first two and last two rows' strengths written for the call and put
 * back).  Its reference is the copied lattice (cfg.lattice_copy), which the
 * free wake always uses: the same bits, step by step, in every case that
 * changes which rows are special - the wake growing, full and dropping
 * rows (12 rows, and 1 to 4, where the first two and last two rows
 * overlap), the far wake on and off, a prerolled and an impulsive start,
 * mixed and double precision, the half span and an asymmetric flight - and
 * for the loads between steps, at the committed time (no shedding line)
 * and after it.  Both read the committed rows through the same views, so
 * the rings' second copies are checked apart (dmf_uvlm_ring_mismatches),
 * the free wake's too (its rows move at every step). */
#include <stddef.h>
#include <string.h>
#include "testutil.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)
#define STEPS 60 /* five times the wake's 12 rows: it fills, drops and wraps */

typedef struct {
    int precision, start, far_wake, asymmetric, rows;
    dmf_uvlm_wake_model wake;
} ring_case;

static dmf_uvlm *solver(const ring_case *k, int copy, dmf_uvlm_motion *m, double *dt)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.spacing = DMF_UVLM_SPACING_COSINE;
    c.nx = 3;
    c.ny = 8;
    c.wake_rows = k->rows;
    c.wake = k->wake;
    c.precision = k->precision;
    c.start = k->start;
    c.far_wake = k->far_wake;
    c.threads = 2;
    c.lattice_copy = copy;
    *dt = c.dt;
    *m = (dmf_uvlm_motion){{-15 * cos(3 * DEG), k->asymmetric ? 0.4 : 0, -15 * sin(3 * DEG)},
                           {0, 0, 0}, NULL};
    return make(&c, m);
}

/* Every field to the bit (the struct's padding is not compared). */
static void same_forces(const dmf_uvlm_forces *a, const dmf_uvlm_forces *b, int step)
{
    const size_t doubles = offsetof(dmf_uvlm_forces, wake_rows);
    if (memcmp(a, b, doubles) != 0 || a->wake_rows != b->wake_rows ||
        memcmp(&a->travel, &b->travel, sizeof a->travel) != 0)
        fail_msg("step %d: the in-place lattice's loads differ from the copy's (CL %.17g / %.17g)",
                 step, a->CL, b->CL);
}

static void rings_consistent(const dmf_uvlm *s, int step)
{
    int bad = dmf_uvlm_ring_mismatches(s);
    if (bad) fail_msg("step %d: %d rows of the committed wake differ from their second copy", step, bad);
}

static const int row_counts[] = {12, 1, 2, 3, 4};
#define NROWS ((int)(sizeof row_counts / sizeof row_counts[0]))

static void test_in_place_lattice_is_the_copy(void **state)
{
    (void)state;
    int cases = 0;
    for (int rows = 0; rows < NROWS; rows++)
    for (int precision = 0; precision < 2; precision++)
        for (int start = 0; start < 2; start++)
            for (int far_wake = 0; far_wake < 2; far_wake++)
                for (int asym = 0; asym < 2; asym++) {
                    if (rows > 0 && (precision == 0 || asym)) continue; /* short wakes: fewer cases */
                    ring_case k = {precision ? DMF_UVLM_PRECISION_MIXED : DMF_UVLM_PRECISION_DOUBLE,
                                   start ? DMF_UVLM_START_IMPULSIVE : DMF_UVLM_START_PREROLLED,
                                   far_wake, asym, row_counts[rows], DMF_UVLM_WAKE_PRESCRIBED};
                    dmf_uvlm_motion m, mc;
                    double dt;
                    dmf_uvlm *in = solver(&k, 0, &m, &dt), *cp = solver(&k, 1, &mc, &dt);
                    for (int step = 1; step <= STEPS; step++) {
                        m.omega[1] = mc.omega[1] = 0.3 * sin(0.2 * step);
                        dmf_uvlm_forces fi, fc;
                        assert_int_equal(dmf_uvlm_advance(in, step * dt, &m, &fi), 0);
                        assert_int_equal(dmf_uvlm_advance(cp, step * dt, &mc, &fc), 0);
                        same_forces(&fi, &fc, step);
                        rings_consistent(in, step);
                        rings_consistent(cp, step);
                        /* loads between steps: after the committed time, and at
                         * it with another motion (no shedding line) */
                        dmf_uvlm_motion other = m;
                        other.omega[1] += 0.1;
                        const double when[2] = {(step + 0.4) * dt, step * dt};
                        for (int w = 0; w < 2; w++) {
                            assert_int_equal(dmf_uvlm_loads(in, when[w], &other, &fi), 0);
                            assert_int_equal(dmf_uvlm_loads(cp, when[w], &other, &fc), 0);
                            same_forces(&fi, &fc, step);
                        }
                    }
                    int nx, ny;
                    dmf_uvlm_panels(in, &nx, &ny);
                    assert_memory_equal(dmf_uvlm_gamma(in), dmf_uvlm_gamma(cp), nx * ny * sizeof(double));
                    assert_int_equal(dmf_uvlm_symmetric(in), !asym);
                    dmf_uvlm_destroy(in);
                    dmf_uvlm_destroy(cp);
                    cases++;
                }
    assert_int_equal(cases, 16 + 4 * 4);
}

/* The free wake moves every committed row at every step, through the
 * views: the second copies follow (prerolled and impulsive, with the far
 * wake and without, the half span and the full). */
static void test_free_wake_rings_consistent(void **state)
{
    (void)state;
    for (int start = 0; start < 2; start++)
        for (int far_wake = 0; far_wake < 2; far_wake++)
            for (int asym = 0; asym < 2; asym++) {
                ring_case k = {DMF_UVLM_PRECISION_MIXED,
                               start ? DMF_UVLM_START_IMPULSIVE : DMF_UVLM_START_PREROLLED, far_wake,
                               asym, 6, DMF_UVLM_WAKE_FREE};
                dmf_uvlm_motion m;
                double dt;
                dmf_uvlm *s = solver(&k, 0, &m, &dt);
                for (int step = 1; step <= 20; step++) {
                    m.omega[1] = 0.3 * sin(0.2 * step);
                    dmf_uvlm_forces f;
                    assert_int_equal(dmf_uvlm_advance(s, step * dt, &m, &f), 0);
                    assert_true(isfinite(f.CL));
                    rings_consistent(s, step);
                }
                dmf_uvlm_destroy(s);
            }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_in_place_lattice_is_the_copy),
        cmocka_unit_test(test_free_wake_rings_consistent),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
