/* test_uvlm_tree.c - the tree code (uvlm_tree.h) against the direct sum
 * (dmf_uvlm_induce) on a rolled-up flapping wake like the drone's (4 x 20
 * wing rings, 62 wake rows, the far row) and on a random cloud of
 * segments: the largest error at any point, over the rms velocity, is
 * within the tolerance and falls with it; tolerance 0 is the direct sum;
 * the regularized core is Scully's; threads do not change a bit. */
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "dmf/uvlm_tree.h"
#include "rolledwake.h"

/* 40 x 40 points uniform in the unit cube (seeded), ring strengths in
 * [-1, 1], a 0.01 core; evaluation points: 1000 more in a cube of side 2
 * about it, so that some are far. */
static void random_cloud(lattice *T)
{
    const int nrows = 40, ncols = 40;
    srand(12345);
#define UNI() ((double)rand() / RAND_MAX)
    for (int q = 0; q < nrows * ncols; q++) { T->x[q] = UNI(); T->y[q] = UNI(); T->z[q] = UNI(); }
    static double circ[MAXP];
    for (int k = 0; k < (nrows - 1) * (ncols - 1); k++) circ[k] = 2 * UNI() - 1;
    strengths(T, circ, nrows, ncols, 0.01);
    T->npts = 1000;
    for (int i = 0; i < T->npts; i++) {
        T->px[i] = 2 * UNI() - 0.5; T->py[i] = 2 * UNI() - 0.5; T->pz[i] = 2 * UNI() - 0.5;
    }
#undef UNI
}

static void direct(const lattice *T, double *u, double *v, double *w)
{
    dmf_uvlm_work *wk = dmf_uvlm_work_new(1, T->L.nrows * T->L.ncols);
    assert_non_null(wk);
    dmf_uvlm_induce(wk, &T->L, T->npts, T->px, T->py, T->pz, u, v, w);
    dmf_uvlm_work_free(wk);
}

/* max |tree - direct| / rms |direct| at tol; the tree's statistics in st. */
static double tree_error(const lattice *T, const double *u0, const double *v0, const double *w0,
                         double tol, int threads, dmf_uvlm_tree_stats *st)
{
    static double u[MAXP], v[MAXP], w[MAXP];
    dmf_uvlm_tree *t = dmf_uvlm_tree_new(T->L.nrows * T->L.ncols, T->npts, threads);
    assert_non_null(t);
    assert_int_equal(dmf_uvlm_tree_induce(t, &T->L, tol, T->npts, T->px, T->py, T->pz, u, v, w), 0);
    if (st) dmf_uvlm_tree_get_stats(t, st);
    dmf_uvlm_tree_free(t);
    return max_error(T->npts, u0, v0, w0, u, v, w);
}

/* Within each tolerance, falling with it, and the expansions in use. */
static void check_tolerances(const lattice *T)
{
    static double u0[MAXP], v0[MAXP], w0[MAXP];
    direct(T, u0, v0, w0);
    const double tols[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6};
    double err[5];
    for (int k = 0; k < 5; k++) {
        dmf_uvlm_tree_stats st;
        err[k] = tree_error(T, u0, v0, w0, tols[k], 1, &st);
        print_message("tol %g: error %.3g, %ld direct and %ld expansion terms (direct sum: %ld)\n",
                      tols[k], err[k], st.direct, st.expansions, st.segments * T->npts);
        assert_true(err[k] <= tols[k]);
        assert_true(st.expansions > 0);
        assert_true(st.direct < st.segments * T->npts);
        if (k > 0) assert_true(err[k] < err[k - 1]);
    }
    assert_true(err[4] < 1e-3 * err[0]);
}

static void test_rolled_wake_within_tolerance(void **state)
{
    (void)state;
    static lattice T;
    rolled_wake(&T);
    check_tolerances(&T);
}

static void test_random_cloud_within_tolerance(void **state)
{
    (void)state;
    static lattice T;
    random_cloud(&T);
    check_tolerances(&T);
}

/* Tolerance 0 opens every cell: the direct sum, to round-off. */
static void test_zero_tolerance_is_the_direct_sum(void **state)
{
    (void)state;
    static lattice T;
    static double u0[MAXP], v0[MAXP], w0[MAXP];
    rolled_wake(&T);
    direct(&T, u0, v0, w0);
    dmf_uvlm_tree_stats st;
    assert_true(tree_error(&T, u0, v0, w0, 0, 1, &st) < 1e-12);
    assert_int_equal(st.expansions, 0);
    assert_int_equal(st.direct, st.segments * T.npts);
}

/* Scully's core: a straight segment of length 2 L, strength G, at
 * distance h from its middle: G/(2 pi) h/(h^2 + rc^2) L/sqrt(L^2 + h^2),
 * finite (and 0) on the segment itself (to 1e-7 relative: the kernel's
 * 1e-12 added to 1 + cos, against 2 h^2 / L^2 >= 1.25e-5 here). */
static void test_regularized_core(void **state)
{
    (void)state;
    static lattice T;
    const double G = 1.5, Lh = 1, rc = 0.01;
    T.x[0] = -Lh; T.x[1] = Lh;
    T.y[0] = T.y[1] = T.z[0] = T.z[1] = 0;
    T.gs[0] = G; T.gs[1] = 0; T.gc[0] = T.gc[1] = 0;
    T.l2s[0] = 4 * Lh * Lh; T.l2s[1] = T.l2c[0] = T.l2c[1] = 0;
    T.L = (dmf_uvlm_lattice){T.x, T.y, T.z, T.gs, T.gc, T.l2s, T.l2c, 1, 2, rc * rc, 0, NULL};
    const double hs[] = {0, 0.25 * rc, rc, 4 * rc, 100 * rc};
    T.npts = 5;
    for (int i = 0; i < 5; i++) { T.px[i] = 0; T.py[i] = 0; T.pz[i] = hs[i]; }
    double u[5], v[5], w[5];
    dmf_uvlm_tree *t = dmf_uvlm_tree_new(2, 5, 1);
    assert_int_equal(dmf_uvlm_tree_induce(t, &T.L, 1e-4, 5, T.px, T.py, T.pz, u, v, w), 0);
    dmf_uvlm_tree_free(t);
    for (int i = 0; i < 5; i++) {
        double h = hs[i];
        double want = G / (2 * M_PI) * h / (h * h + rc * rc) * Lh / sqrt(Lh * Lh + h * h);
        /* a point at z = h above a segment along +x: velocity along -y */
        assert_close(-v[i], want, 1e-7 * (1 + fabs(want)));
        assert_close(u[i], 0, 1e-12);
        assert_close(w[i], 0, 1e-12);
    }
}

/* One thread or two: the same bits. */
static void test_threads_do_not_change_a_bit(void **state)
{
    (void)state;
    static lattice T;
    static double u1[MAXP], v1[MAXP], w1[MAXP], u2[MAXP], v2[MAXP], w2[MAXP];
    rolled_wake(&T);
    for (int th = 1; th <= 2; th++) {
        dmf_uvlm_tree *t = dmf_uvlm_tree_new(T.L.nrows * T.L.ncols, T.npts, th);
        assert_int_equal(dmf_uvlm_tree_induce(t, &T.L, 1e-4, T.npts, T.px, T.py, T.pz,
                                              th == 1 ? u1 : u2, th == 1 ? v1 : v2,
                                              th == 1 ? w1 : w2), 0);
        dmf_uvlm_tree_free(t);
    }
    assert_memory_equal(u1, u2, T.npts * sizeof(double));
    assert_memory_equal(v1, v2, T.npts * sizeof(double));
    assert_memory_equal(w1, w2, T.npts * sizeof(double));
}

static void test_refuses_bad_sizes_and_tolerance(void **state)
{
    (void)state;
    static lattice T;
    static double u[MAXP], v[MAXP], w[MAXP];
    rolled_wake(&T);
    dmf_uvlm_tree *t = dmf_uvlm_tree_new(T.L.nrows * T.L.ncols, T.npts - 1, 1);
    assert_int_equal(dmf_uvlm_tree_induce(t, &T.L, 1e-4, T.npts, T.px, T.py, T.pz, u, v, w),
                     DMF_UVLM_EINVAL);
    assert_int_equal(dmf_uvlm_tree_induce(t, &T.L, -1, 10, T.px, T.py, T.pz, u, v, w),
                     DMF_UVLM_EINVAL);
    assert_int_equal(dmf_uvlm_tree_induce(t, &T.L, NAN, 10, T.px, T.py, T.pz, u, v, w),
                     DMF_UVLM_EINVAL);
    dmf_uvlm_tree_free(t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_rolled_wake_within_tolerance),
        cmocka_unit_test(test_random_cloud_within_tolerance),
        cmocka_unit_test(test_zero_tolerance_is_the_direct_sum),
        cmocka_unit_test(test_regularized_core),
        cmocka_unit_test(test_threads_do_not_change_a_bit),
        cmocka_unit_test(test_refuses_bad_sizes_and_tolerance),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
