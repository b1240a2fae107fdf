/* test_uvlm_precision.c - uvlm.precision mixed (uvlm_kernel.c): the
 * single-precision terms against the double-precision kernel.
 *
 * The bounds: a float carries 6e-8 relative; each term of the sum is good
 * to a few of those, and terms of both signs cancel in a wake (the sides of
 * a ring), so the sum may lose a factor of ten or so: 1e-6 of the rms
 * velocity is the bound on the lattice (measured: 2.2e-7 to 3.0e-7 for the
 * three variants of the kernel, each tested where the CPU runs it, with the
 * spanwise segments of the nearest two rows in double; 1.7e-7 to 3.1e-7
 * with those rows all in double, 6e-7 to 7e-7 with the shedding line's
 * alone).  The solver keeps those segments in double, where the largest
 * terms are, so its circulations are closer, 1e-8 relative (measured:
 * 1.5e-9 to 2.2e-9), and its loads 5e-8 (measured: 3e-9; the load is a
 * difference of the circulation's rate and the wake's velocities, which
 * may give back part of the gain).  The kernel's partial sums are 16 lanes of 16 terms whether or
 * not the compiler vectorizes it: the baseline variant, which gcc -O2
 * vectorizes only for SSE2, measures about the same errors. */
#include <stdlib.h>
#include <string.h>
#include "testutil.h"
#include "rolledwake.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)

/* The kernel's variants (dmf_uvlm_work_set_isa); those this CPU does not
 * run are skipped. */
static const char *const isas[] = {"avx512+fma", "avx2+fma", "baseline"};
#define NISA ((int)(sizeof isas / sizeof isas[0]))
static const char *isa; /* the one induce uses (main: the CPU's best) */

static void induce(const dmf_uvlm_lattice *L, int threads, int npts, const double *px,
                   const double *py, const double *pz, double *u, double *v, double *w)
{
    dmf_uvlm_work *wk = dmf_uvlm_work_new(threads, L->nrows * L->ncols);
    assert_non_null(wk);
    assert_int_equal(dmf_uvlm_work_set_isa(wk, isa), 0);
    dmf_uvlm_induce(wk, L, npts, px, py, pz, u, v, w);
    dmf_uvlm_work_free(wk);
}

/* 1 when the CPU runs isas[k] (then induce uses it). */
static int use_isa(int k)
{
    dmf_uvlm_work *wk = dmf_uvlm_work_new(1, 1);
    assert_non_null(wk);
    int ok = dmf_uvlm_work_set_isa(wk, isas[k]) == 0;
    dmf_uvlm_work_free(wk);
    if (ok) isa = isas[k];
    return ok;
}

/* max error / rms of mixed against double on T, shifted by (X, 0, 0). */
static double mixed_error(lattice *T, double X)
{
    static double u0[MAXP], v0[MAXP], w0[MAXP], u[MAXP], v[MAXP], w[MAXP];
    const int np = (int)(T->L.x - T->x) + T->L.nrows * T->L.ncols; /* the points up to the lattice's last */
    for (int q = 0; q < np; q++) T->x[q] += X;
    for (int i = 0; i < T->npts; i++) T->px[i] += X;
    dmf_uvlm_lattice L = T->L;
    induce(&L, 1, T->npts, T->px, T->py, T->pz, u0, v0, w0);
    L.mixed = 1;
    induce(&L, 1, T->npts, T->px, T->py, T->pz, u, v, w);
    for (int q = 0; q < np; q++) T->x[q] -= X;
    for (int i = 0; i < T->npts; i++) T->px[i] -= X;
    return max_error(T->npts, u0, v0, w0, u, v, w);
}

/* The velocity the drone's rolled wake induces at the collocation points
 * of its 4 x 20 wing (the solver's lattice: the wake alone, from the
 * shedding line; no core): within 1e-6, and as close 10 km from the
 * origin (the distances are formed in double; coordinates rounded to float
 * there would leave 1e-3 m). */
/* The drone's rolled wake seen from the collocation points of its 4 x 20
 * wing (the solver's lattice: the wake alone, from the shedding line; no
 * core): point rows 4 on, evaluated at the centres of the first four. */
static void wing_and_wake(lattice *T)
{
    rolled_wake(T);
    T->npts = 0;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 20; j++, T->npts++) {
            int q = i * 21 + j;
            T->px[T->npts] = 0.5 * (T->x[q] + T->x[q + 21]);
            T->py[T->npts] = 0.5 * (T->y[q] + T->y[q + 1]);
            T->pz[T->npts] = 0;
        }
    const size_t o = 4 * 21;
    T->L = (dmf_uvlm_lattice){T->x + o, T->y + o, T->z + o, T->gs + o, T->gc + o, NULL, NULL,
                              T->L.nrows - 4, 21, 0, 0, NULL};
}

static void test_mixed_kernel_within_bound(void **state)
{
    (void)state;
    static lattice T;
    wing_and_wake(&T);
    int ran = 0;
    for (int k = 0; k < NISA; k++) {
        if (!use_isa(k)) continue;
        double e0 = mixed_error(&T, 0), e1 = mixed_error(&T, 1e4);
        print_message("%s: mixed error %.3g (at the origin), %.3g (10 km away)\n", isa, e0, e1);
        assert_true(e0 < 1e-6);
        assert_true(e1 < 1e-6);
        assert_true(e0 > 0); /* the single-precision path ran */
        ran++;
    }
    assert_true(ran >= 1); /* baseline runs everywhere */
    isa = dmf_uvlm_kernel_isa();
}

/* The free wake's lattice (a core) at its own points, rolled up about the
 * tips (uvlm.wake_precision mixed): all in single precision but the pairs
 * close to a segment between its ends, in double.  Bound 1e-5 of the rms
 * velocity (measured 2.1e-6 to 2.3e-6 for the three variants: where the
 * roll-up brings points within a few core radii of other rows' segments,
 * L x r1 keeps L's rounding, 6e-8 of |L| |r1|, against a cross product of
 * |L| d; without the double pairs, 1.9e-4). */
static void test_cored_mixed_within_bound(void **state)
{
    (void)state;
    static lattice T;
    rolled_wake(&T);
    assert_true(T.L.core2 > 0);
    for (int k = 0; k < NISA; k++) {
        if (!use_isa(k)) continue;
        double e0 = mixed_error(&T, 0), e1 = mixed_error(&T, 1e4);
        print_message("%s: cored mixed error %.3g (at the origin), %.3g (10 km away)\n", isa, e0, e1);
        assert_true(e0 < 1e-5);
        assert_true(e1 < 1e-5);
        assert_true(e0 > 0);
    }
    isa = dmf_uvlm_kernel_isa();
}

/* ... as reproducible: one thread or two, all the points or 13, the same
 * bits in every variant. */
static void test_cored_mixed_threads_change_no_bit(void **state)
{
    (void)state;
    static lattice T;
    static double u1[MAXP], v1[MAXP], w1[MAXP], u2[MAXP], v2[MAXP], w2[MAXP];
    rolled_wake(&T);
    T.L.mixed = 1;
    const int counts[2] = {T.npts, 13};
    for (int k = 0; k < NISA; k++) {
        if (!use_isa(k)) continue;
        for (int c = 0; c < 2; c++) {
            induce(&T.L, 1, counts[c], T.px, T.py, T.pz, u1, v1, w1);
            induce(&T.L, 2, counts[c], T.px, T.py, T.pz, u2, v2, w2);
            assert_memory_equal(u1, u2, counts[c] * sizeof(double));
            assert_memory_equal(v1, v2, counts[c] * sizeof(double));
            assert_memory_equal(w1, w2, counts[c] * sizeof(double));
        }
    }
    isa = dmf_uvlm_kernel_isa();
}

/* The drone's wing heaving (5 cm at 4 Hz) with a free wake for 300 steps
 * (the wake fills its 62 rows and rolls up): its loads with the wake's
 * velocities in mixed precision within 1e-7 of double's (in CL and in the
 * force over the dynamic pressure and area, i.e. as coefficients: the
 * kernel's 1e-5 on the wake's velocities, which move the wake some 1e-9 m
 * per step; measured 1e-12). */
static void test_mixed_free_wake_close_to_double(void **state)
{
    (void)state;
    dmf_uvlm_forces f[2];
    for (int p = 0; p < 2; p++) {
        dmf_uvlm_config c;
        dmf_uvlm_defaults(&c);
        c.wake = DMF_UVLM_WAKE_FREE;
        c.wake_precision = p ? DMF_UVLM_PRECISION_MIXED : DMF_UVLM_PRECISION_DOUBLE;
        c.kin.h0 = 0.05;
        c.kin.f = 4;
        dmf_uvlm_motion m = {{-20 * cos(2 * DEG), 0, -20 * sin(2 * DEG)}, {0, 0, 0}, NULL};
        dmf_uvlm *s = make(&c, &m);
        for (int k = 1; k <= 300; k++) assert_int_equal(dmf_uvlm_advance(s, k * c.dt, &m, &f[p]), 0);
        dmf_uvlm_destroy(s);
    }
    const double qS = 0.5 * 1.225 * 400 * 3.28 * 0.2;
    print_message("free wake: CL %.12f (double) / %.12f (mixed)\n", f[0].CL, f[1].CL);
    assert_true(f[0].CL != f[1].CL); /* the single-precision path ran */
    assert_close(f[1].CL, f[0].CL, 1e-7);
    for (int k = 0; k < 3; k++) assert_close(f[1].F[k] / qS, f[0].F[k] / qS, 1e-7);
}

static dmf_uvlm *pitching_wing(int precision, int threads, int symmetry, dmf_uvlm_forces *f)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.spacing = DMF_UVLM_SPACING_COSINE;
    c.precision = precision;
    c.threads = threads;
    c.symmetry = symmetry;
    dmf_uvlm_motion m = {{-20 * cos(2 * DEG), 0, -20 * sin(2 * DEG)}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    for (int k = 1; k <= 1500; k++) {
        m.omega[1] = 0.1 * sin(0.01 * k);
        assert_int_equal(dmf_uvlm_advance(s, k * c.dt, &m, f), 0);
    }
    return s;
}

/* The drone's wing pitching for 1500 steps (62 wake rows): the loads and
 * circulations of mixed precision within 1e-8 of double's. */
static void test_mixed_solver_close_to_double(void **state)
{
    (void)state;
    for (int symmetry = 0; symmetry < 2; symmetry++) {
        dmf_uvlm_forces fd, fm;
        dmf_uvlm *sd = pitching_wing(DMF_UVLM_PRECISION_DOUBLE, 1, symmetry, &fd);
        dmf_uvlm *sm = pitching_wing(DMF_UVLM_PRECISION_MIXED, 1, symmetry, &fm);
        int nx, ny;
        dmf_uvlm_panels(sd, &nx, &ny);
        const double *gd = dmf_uvlm_gamma(sd), *gm = dmf_uvlm_gamma(sm);
        double gmax = 0, emax = 0;
        for (int k = 0; k < nx * ny; k++) {
            gmax = fmax(gmax, fabs(gd[k]));
            emax = fmax(emax, fabs(gm[k] - gd[k]));
        }
        print_message("symmetry %d: CL %.12f / %.12f, Gamma error %.3g, CL %.3g, Fx %.3g relative\n",
                      symmetry, fd.CL, fm.CL, emax / gmax, fabs(fm.CL / fd.CL - 1),
                      fabs(fm.F[0] / fd.F[0] - 1));
        assert_true(emax > 0);
        assert_true(emax < 1e-8 * gmax);
        assert_rel(fm.CL, fd.CL, 5e-8);
        assert_close(fm.CM, fd.CM, 5e-8 * fabs(fd.CL)); /* CM is small about this reference */
        assert_rel(fm.F[0], fd.F[0], 5e-8);
        dmf_uvlm_destroy(sd);
        dmf_uvlm_destroy(sm);
    }
}

/* Mixed precision is as reproducible as double: one thread or two, the
 * same bits. */
static void test_mixed_threads_change_no_bit(void **state)
{
    (void)state;
    dmf_uvlm_forces f1, f2;
    dmf_uvlm *s1 = pitching_wing(DMF_UVLM_PRECISION_MIXED, 1, 0, &f1);
    dmf_uvlm *s2 = pitching_wing(DMF_UVLM_PRECISION_MIXED, 2, 0, &f2);
    assert_memory_equal(&f1, &f2, sizeof f1);
    assert_memory_equal(dmf_uvlm_gamma(s1), dmf_uvlm_gamma(s2), 80 * sizeof(double));
    dmf_uvlm_destroy(s1);
    dmf_uvlm_destroy(s2);
}

/* Each variant of the kernel, mixed and double, gives the same bits on
 * one thread and two, at the collocation points and at a subset of them
 * (the points' chunks and tiles change with the count and the threads), and
 * in double the variants agree within 1e-12 of the rms velocity (the same
 * terms in other orders and with or without fused multiply-adds). */
static void test_variants_threads_change_no_bit(void **state)
{
    (void)state;
    static lattice T;
    static double u1[MAXP], v1[MAXP], w1[MAXP], u2[MAXP], v2[MAXP], w2[MAXP];
    static double ub[MAXP], vb[MAXP], wb[MAXP];
    wing_and_wake(&T);
    const int counts[2] = {T.npts, 13};
    int base = NISA - 1; /* baseline: the reference in double */
    assert_true(use_isa(base));
    induce(&T.L, 1, T.npts, T.px, T.py, T.pz, ub, vb, wb);
    for (int k = 0; k < NISA; k++) {
        if (!use_isa(k)) continue;
        for (int mixed = 0; mixed < 2; mixed++)
            for (int c = 0; c < 2; c++) {
                const int n = counts[c];
                dmf_uvlm_lattice L = T.L;
                L.mixed = mixed;
                induce(&L, 1, n, T.px, T.py, T.pz, u1, v1, w1);
                induce(&L, 2, n, T.px, T.py, T.pz, u2, v2, w2);
                assert_memory_equal(u1, u2, n * sizeof(double));
                assert_memory_equal(v1, v2, n * sizeof(double));
                assert_memory_equal(w1, w2, n * sizeof(double));
                if (!mixed && c == 0) {
                    double e = max_error(n, ub, vb, wb, u1, v1, w1);
                    print_message("%s: double against baseline %.3g of the rms\n", isa, e);
                    assert_true(e < 1e-12);
                }
            }
    }
    isa = dmf_uvlm_kernel_isa();
}

int main(void)
{
    isa = dmf_uvlm_kernel_isa();
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_mixed_kernel_within_bound),
        cmocka_unit_test(test_cored_mixed_within_bound),
        cmocka_unit_test(test_cored_mixed_threads_change_no_bit),
        cmocka_unit_test(test_mixed_free_wake_close_to_double),
        cmocka_unit_test(test_mixed_solver_close_to_double),
        cmocka_unit_test(test_mixed_threads_change_no_bit),
        cmocka_unit_test(test_variants_threads_change_no_bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
