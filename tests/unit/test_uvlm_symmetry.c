/* test_uvlm_symmetry.c - the half-span solve of a symmetric flight
 * (uvlm.h, Symmetry) against the full-span solve (cfg.symmetry = 0): the
 * same loads to round-off while the flight is symmetric, the switch to the
 * full span at the first asymmetric step and the same loads after it, trial
 * loads that leave the state alone, and the wind's part in the test. */
#include "testutil.h"
#include <stdlib.h>
#include "dmf/uvlm.h"
#include "dmf/uvlm_tree.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)
/* Relative to the size of the force (moment): the two solves add the same
 * terms in another order and solve a system of another size, about 1e-16
 * each; the solver is a stable linear recurrence, so over a few hundred
 * steps that stays far below 1e-12. */
#define TOL 1e-12

static double norm3(const double *a) { return sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

/* The loads of a and b agree to TOL relative to the force, the moment,
 * the dynamic pressure. */
static void assert_same_loads(const dmf_uvlm_forces *a, const dmf_uvlm_forces *b)
{
    double F = norm3(b->F), M = norm3(b->M) + F * 0.2; /* a moment arm of a chord */
    for (int i = 0; i < 3; i++) {
        assert_close(a->F[i], b->F[i], TOL * F);
        assert_close(a->M[i], b->M[i], TOL * M);
    }
    assert_close(a->L, b->L, TOL * F);
    assert_close(a->D, b->D, TOL * F);
    assert_close(a->Di, b->Di, TOL * F);
    assert_close(a->suction, b->suction, TOL * F);
    assert_close(a->gamma_te, b->gamma_te, TOL * fabs(b->gamma_te) + 1e-300);
    assert_int_equal(a->wake_rows, b->wake_rows);
}

static void assert_same_gamma(const dmf_uvlm *a, const dmf_uvlm *b)
{
    int n = dmf_uvlm_panels(a, NULL, NULL);
    double big = 0;
    for (int k = 0; k < n; k++) big = fmax(big, fabs(dmf_uvlm_gamma(b)[k]));
    for (int k = 0; k < n; k++) assert_close(dmf_uvlm_gamma(a)[k], dmf_uvlm_gamma(b)[k], TOL * big);
}

/* The exactly symmetric loads of the half span: no side force, no rolling
 * or yawing moment, mirrored circulations and strip lift. */
static void assert_mirrored(const dmf_uvlm *s, const dmf_uvlm_forces *f)
{
    assert_true(f->F[1] == 0 && f->M[0] == 0 && f->M[2] == 0);
    int nx, ny;
    dmf_uvlm_panels(s, &nx, &ny);
    const double *g = dmf_uvlm_gamma(s);
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) assert_true(g[i * ny + j] == g[i * ny + ny - 1 - j]);
    double cl[64];
    dmf_uvlm_strip_cl(s, cl);
    for (int j = 0; j < ny; j++) assert_true(cl[j] == cl[ny - 1 - j]);
}

/* A flapping, pitching wing in a symmetric flight (pitch rate, no
 * sideslip), the half span against the full span, over 150 steps with a
 * trial evaluation in each: for the drone's 4 x 20 cosine lattice and an
 * odd 3 x 7 uniform one (its middle column its own mirror image), a
 * prerolled and an impulsive start, each suction model. */
static void test_symmetric_flight(void **state)
{
    (void)state;
    const int shapes[2][3] = {{4, 20, DMF_UVLM_SPACING_COSINE}, {3, 7, DMF_UVLM_SPACING_UNIFORM}};
    const dmf_uvlm_suction su[3] = {DMF_UVLM_SUCTION_KP, DMF_UVLM_SUCTION_FULL, DMF_UVLM_SUCTION_NONE};
    for (int sh = 0; sh < 2; sh++)
        for (int st = 0; st < 2; st++)
            for (int k = 0; k < 3; k++) {
                dmf_uvlm_config c;
                dmf_uvlm_defaults(&c);
                c.nx = shapes[sh][0]; c.ny = shapes[sh][1]; c.spacing = shapes[sh][2];
                c.start = st ? DMF_UVLM_START_IMPULSIVE : DMF_UVLM_START_PREROLLED;
                c.suction = su[k];
                c.wake_rows = 30;
                c.kin.h0 = 0.02; c.kin.f = 6; c.kin.theta_m = 3 * DEG; c.kin.theta0 = 2 * DEG;
                c.kin.phi = 1.2;
                c.ref[0] = 0.03; c.ref[2] = -0.01;
                dmf_uvlm_config cf = c;
                cf.symmetry = 0;
                dmf_uvlm_motion m = {{-20 * cos(0.04), 0, -20 * sin(0.04)}, {0, 0.3, 0}, NULL};
                dmf_uvlm *h = make(&c, &m), *f = make(&cf, &m);
                assert_int_equal(dmf_uvlm_symmetric(h), 1);
                assert_int_equal(dmf_uvlm_symmetric(f), 0);
                dmf_uvlm_forces fh, ff;
                for (int step = 1; step <= 150; step++) {
                    m.omega[1] = 0.3 * cos(0.05 * step);
                    m.v[2] = -20 * sin(0.04 + 0.01 * sin(0.03 * step));
                    assert_int_equal(dmf_uvlm_loads(h, (step - 0.5) * c.dt, &m, &fh), 0);
                    assert_int_equal(dmf_uvlm_loads(f, (step - 0.5) * c.dt, &m, &ff), 0);
                    assert_same_loads(&fh, &ff);
                    assert_int_equal(dmf_uvlm_advance(h, step * c.dt, &m, &fh), 0);
                    assert_int_equal(dmf_uvlm_advance(f, step * c.dt, &m, &ff), 0);
                    assert_same_loads(&fh, &ff);
                    assert_mirrored(h, &fh);
                }
                assert_int_equal(dmf_uvlm_symmetric(h), 1);
                assert_same_gamma(h, f);
                dmf_uvlm_destroy(h);
                dmf_uvlm_destroy(f);
            }
}

/* Fly a symmetric 40 steps, then perturb one step (a sideslip, a roll rate
 * or a yaw rate), then symmetric again: a trial evaluation of the
 * perturbed motion leaves the solver on the half span; the perturbed step
 * switches it to the full span for good (the wake remembers), and the loads
 * equal the full-span solver's all along. */
static void test_asymmetric_step(void **state)
{
    (void)state;
    for (int which = 0; which < 3; which++) {
        dmf_uvlm_config c;
        dmf_uvlm_defaults(&c);
        c.wake_rows = 25;
        c.kin.h0 = 0.01; c.kin.f = 5;
        dmf_uvlm_config cf = c;
        cf.symmetry = 0;
        dmf_uvlm_motion m = {{-20 * cos(0.05), 0, -20 * sin(0.05)}, {0, 0, 0}, NULL};
        dmf_uvlm *h = make(&c, &m), *f = make(&cf, &m);
        dmf_uvlm_forces fh, ff;
        for (int step = 1; step <= 80; step++) {
            dmf_uvlm_motion ms = m;
            if (which == 0) ms.v[1] = 0.2;
            else if (which == 1) ms.omega[0] = 0.05;
            else ms.omega[2] = 0.05;
            if (step <= 40) { /* a trial of the perturbed motion changes nothing */
                assert_int_equal(dmf_uvlm_loads(h, (step - 0.5) * c.dt, &ms, &fh), 0);
                assert_int_equal(dmf_uvlm_loads(f, (step - 0.5) * c.dt, &ms, &ff), 0);
                assert_same_loads(&fh, &ff);
                assert_true(fabs(fh.F[1]) + fabs(fh.M[0]) + fabs(fh.M[2]) > 0);
                assert_int_equal(dmf_uvlm_symmetric(h), 1);
            }
            const dmf_uvlm_motion *mo = step == 41 ? &ms : &m;
            assert_int_equal(dmf_uvlm_advance(h, step * c.dt, mo, &fh), 0);
            assert_int_equal(dmf_uvlm_advance(f, step * c.dt, mo, &ff), 0);
            assert_same_loads(&fh, &ff);
            assert_int_equal(dmf_uvlm_symmetric(h), step <= 40);
        }
        assert_same_gamma(h, f);
        dmf_uvlm_destroy(h);
        dmf_uvlm_destroy(f);
    }
}

/* The wind: a uniform head wind with an updraft is symmetric (the half
 * span); one with a side component, or an updraft on one wing only, is
 * not (the full span from the start).  Loads equal the full span's. */
static void test_wind_symmetry(void **state)
{
    (void)state;
    enum { NX = 3, NY = 8, N = NX * NY };
    for (int kind = 0; kind < 3; kind++) {
        double wind[3 * N];
        for (int k = 0; k < N; k++) {
            int j = k % NY;
            wind[k] = 1.5;
            wind[N + k] = kind == 1 ? 0.3 : 0;
            wind[2 * N + k] = kind == 2 && j < NY / 2 ? 0.8 : 0.4;
        }
        dmf_uvlm_config c;
        dmf_uvlm_defaults(&c);
        c.nx = NX; c.ny = NY; c.wake_rows = 20;
        dmf_uvlm_config cf = c;
        cf.symmetry = 0;
        dmf_uvlm_motion m = {{-20, 0, -1}, {0, 0.1, 0}, wind};
        dmf_uvlm *h = make(&c, &m), *f = make(&cf, &m);
        dmf_uvlm_forces fh, ff;
        for (int step = 1; step <= 40; step++) {
            assert_int_equal(dmf_uvlm_advance(h, step * c.dt, &m, &fh), 0);
            assert_int_equal(dmf_uvlm_advance(f, step * c.dt, &m, &ff), 0);
            assert_same_loads(&fh, &ff);
            assert_int_equal(dmf_uvlm_symmetric(h), kind == 0);
        }
        dmf_uvlm_destroy(h);
        dmf_uvlm_destroy(f);
    }
}

/* The free wake, and a moment reference off the plane of symmetry, always
 * take the full span. */
static void test_full_span_cases(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.nx = 2; c.ny = 6; c.wake_rows = 10;
    c.ref[1] = 0.1;
    dmf_uvlm_motion m = {{-20, 0, -1}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f;
    assert_int_equal(dmf_uvlm_advance(s, c.dt, &m, &f), 0);
    assert_int_equal(dmf_uvlm_symmetric(s), 0);
    dmf_uvlm_destroy(s);
}

/* The free wake of a symmetric flapping flight: the half span finds the
 * velocities of one half of the wake's points and mirrors them.  With the
 * direct sum the loads equal the full span's to round-off over 120 steps
 * of roll-up (an even and an odd lattice: the middle column of wake points
 * moves in the plane of symmetry), and so with tree_tol 1e-4 on a lattice
 * too small for the tree code (the direct sum is used); with the tree code
 * (6 x 30, 62 rows) the full span's own velocities are mirror-symmetric
 * only to the tree's tolerance, so the two agree to that (1e-4 of the rms
 * velocity moves the wake by 1e-4 of its motion in a step; the loads
 * within 1e-6 of the force over 120 steps).
 * A sideslip step then moves both to the full span, with the same loads. */
static void test_free_wake(void **state)
{
    (void)state;
    /* nx, ny, wake rows, tree_tol */
    const struct { int nx, ny, rows; double tol; } cases[] = {
        {2, 6, 30, 0}, {3, 7, 30, 0}, {2, 6, 30, 1e-4}, {6, 30, 62, 1e-4}};
    for (size_t cs = 0; cs < sizeof cases / sizeof cases[0]; cs++) {
        const int points = (cases[cs].nx + cases[cs].rows + 3) * (cases[cs].ny + 1); /* uvlm.c maxlat */
        const int tree = cases[cs].tol > 0 && points >= DMF_UVLM_TREE_MIN_POINTS;
        dmf_uvlm_config c;
        dmf_uvlm_defaults(&c);
        c.nx = cases[cs].nx; c.ny = cases[cs].ny;
        c.wake = DMF_UVLM_WAKE_FREE;
        c.tree_tol = cases[cs].tol;
        c.wake_rows = cases[cs].rows;
        c.kin.h0 = 0.05; c.kin.f = 8; c.kin.theta0 = 3 * DEG; c.kin.phi = 1.2;
        dmf_uvlm_config cf = c;
        cf.symmetry = 0;
        dmf_uvlm_motion m = {{-20 * cos(0.04), 0, -20 * sin(0.04)}, {0, 0.3, 0}, NULL};
        dmf_uvlm *h = make(&c, &m), *f = make(&cf, &m);
        dmf_uvlm_forces fh, ff;
        const double tol = tree ? 1e-6 : TOL;
        for (int step = 1; step <= 121; step++) {
            if (step == 121) m.v[1] = 0.5;
            assert_int_equal(dmf_uvlm_advance(h, step * c.dt, &m, &fh), 0);
            assert_int_equal(dmf_uvlm_advance(f, step * c.dt, &m, &ff), 0);
            double F = norm3(ff.F);
            for (int i = 0; i < 3; i++) assert_close(fh.F[i], ff.F[i], tol * F);
            assert_close(fh.M[1], ff.M[1], tol * F * 0.2);
            if (step < 121) assert_mirrored(h, &fh);
        }
        assert_int_equal(dmf_uvlm_symmetric(h), 0);
        dmf_uvlm_destroy(h);
        dmf_uvlm_destroy(f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_symmetric_flight),
        cmocka_unit_test(test_asymmetric_step),
        cmocka_unit_test(test_wind_symmetry),
        cmocka_unit_test(test_full_span_cases),
        cmocka_unit_test(test_free_wake),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
