/* test_uvlm_steady.c - the vortex-lattice solver (src/aero/uvlm.c) on
 * steady problems and on its contract: lift slope of flat rectangular wings
 * against lifting-surface, lifting-line and Helmbold results, converging
 * with the panel count; induced drag; the unsteady solution's steady limit;
 * refusals; loads without side effects; bit-reproducibility. */
#include "testutil.h"
#include <lapacke.h>
#include <stdlib.h>
#include "dmf/uvlm.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)


static dmf_uvlm_motion glide(double U, double alpha)
{
    dmf_uvlm_motion m = {{-U * cos(alpha), 0, -U * sin(alpha)}, {0, 0, 0}, NULL};
    return m;
}

/* Steady CL/alpha of a flat rectangular wing of chord 1 and span AR: the
 * prerolled start is the steady solution with a wake to infinity (the far
 * row), so two wake rows suffice. */
static double lift_slope_spaced(double AR, int nx, int ny, dmf_uvlm_spacing spacing, double *einv)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.c = 1; c.b = AR; c.nx = nx; c.ny = ny; c.dt = 0.1; c.wake_rows = 2; c.spacing = spacing;
    double a = 0.5 * DEG;
    dmf_uvlm_motion m = glide(1, a);
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f;
    assert_int_equal(dmf_uvlm_loads(s, 0, &m, &f), 0);
    dmf_uvlm_destroy(s);
    if (einv) *einv = f.CDi * M_PI * AR / (f.CL * f.CL);
    return f.CL / a;
}

/* Prandtl's lifting line for a rectangular wing (a0 = 2 pi), N odd Fourier
 * terms collocated on the half span; returns CL/alpha and 1/e. */
static double lifting_line(double AR, double *einv)
{
    enum { N = 60 };
    static double A[N * N], r[N];
    lapack_int ip[N];
    double mu = 2 * M_PI / (4 * AR);
    for (int m = 0; m < N; m++) {
        double th = (m + 1) * M_PI / (2 * N);
        for (int k = 0; k < N; k++) {
            int n = 2 * k + 1;
            A[m + k * N] = sin(n * th) * (mu * n + sin(th));
        }
        r[m] = mu * sin(th);
    }
    assert_int_equal(LAPACKE_dgesv(LAPACK_COL_MAJOR, N, 1, A, N, ip, r, N), 0);
    double s = 0;
    for (int k = 0; k < N; k++) s += (2 * k + 1) * r[k] * r[k];
    *einv = s / (r[0] * r[0]);
    return M_PI * AR * r[0];
}

static double lift_slope(double AR, int nx, int ny, double *einv)
{
    return lift_slope_spaced(AR, nx, ny, DMF_UVLM_SPACING_UNIFORM, einv);
}

static double helmbold(double AR) { return 2 * M_PI * AR / (2 + sqrt(AR * AR + 4)); }

/* Lift slope over AR = 1 ... 16.4.  The chordwise count converges fast (4
 * panels are within 0.1 % of 16 at AR 8), the spanwise one slowly: uniform
 * spacing resolves the square-root tip loading to first order, so each
 * doubling of ny halves the change.  We assert that first-order convergence
 * and compare the Richardson limit (p = 1) with:
 *  - lifting-surface results for AR 1 and 2 (Lan's quasi-vortex-lattice and
 *    kernel-function values 1.460 and 2.474): within 1.5 %;
 *  - Prandtl's lifting line (computed here): it ignores the chordwise extent
 *    of the load and over-predicts, by an amount that falls like 1/AR
 *    (11.5 % at AR 4, 5.6 % at AR 8, 2.6 % at AR 16.4); we assert
 *    0 < LL/VLM - 1 < 0.5/AR for AR >= 4 and that the gap shrinks with AR;
 *  - Helmbold's formula (elliptic-wing based, so above a rectangular wing):
 *    0 < Helmbold/VLM - 1 < 9 %. */
static void test_lift_slope(void **state)
{
    (void)state;
    const double ars[] = {1, 2, 4, 8, 16.4};
    const double surface[] = {1.460, 2.474, 0, 0, 0};
    double prev_gap = 1;
    for (int i = 0; i < 5; i++) {
        double AR = ars[i];
        int ny0 = AR < 4 ? 8 : (int)(2 * AR);
        double c1 = lift_slope(AR, 4, ny0, NULL), c2 = lift_slope(AR, 4, 2 * ny0, NULL),
               c3 = lift_slope(AR, 4, 4 * ny0, NULL);
        double ratio = (c1 - c2) / (c2 - c3);
        double lim = 2 * c3 - c2;
        double e_ll, ll = lifting_line(AR, &e_ll);
        print_message("# AR %4.1f  ny %3d/%3d/%3d: CLa %.4f %.4f %.4f  ratio %.2f  limit %.4f  "
                      "lifting-line %.4f  Helmbold %.4f\n",
                      AR, ny0, 2 * ny0, 4 * ny0, c1, c2, c3, ratio, lim, ll, helmbold(AR));
        assert_true(c1 > c2 && c2 > c3);            /* monotone */
        assert_true(ratio > 1.5 && ratio < 2.6);    /* first order in dy */
        if (surface[i] > 0) assert_rel(lim, surface[i], 0.015);
        double gap = ll / lim - 1;
        if (AR >= 4) {
            assert_true(gap > 0 && gap < 0.5 / AR);
            assert_true(gap < prev_gap);
            prev_gap = gap;
        }
        double hg = helmbold(AR) / lim - 1;
        assert_true(hg > 0 && hg < 0.09);
        /* chordwise convergence: 4 panels vs 16 */
        if (AR == 8) assert_rel(lift_slope(AR, 4, 32, NULL), lift_slope(AR, 16, 32, NULL), 2e-3);
    }
}

/* The drone's 4 x 20 lattice (seed): CLa of AR 16.4 within 3 % of the
 * converged value (the coarse tips over-predict), and well above the seed's
 * implied ~3 /rad. Induced drag: CDi pi AR / CL^2 = 1/e within 5 % of
 * lifting line's 1.137, and the force's drag equals K&P's induced drag. */
static void test_drone_lattice(void **state)
{
    (void)state;
    double einv;
    double cla = lift_slope(16.4, 4, 20, &einv);
    double e_ll;
    lifting_line(16.4, &e_ll);
    print_message("# drone 4x20: CLa %.4f /rad, 1/e %.4f (lifting line %.4f)\n", cla, einv, e_ll);
    assert_rel(cla, 2 * lift_slope(16.4, 4, 128, NULL) - lift_slope(16.4, 4, 64, NULL), 0.03);
    assert_rel(einv, e_ll, 0.05);

    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    dmf_uvlm_motion m = glide(20, 2 * DEG);
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f;
    assert_int_equal(dmf_uvlm_loads(s, 0, &m, &f), 0);
    assert_int_equal(dmf_uvlm_rows(s), 62); /* eq. 2.31: 4 * 0.2 / (20 * 0.00065) = 61.5 */
    assert_rel(f.CD, f.CDi, 0.02);
    assert_true(f.CDi > 0);
    assert_rel(f.L, f.F[2] * cos(2 * DEG) - f.F[0] * sin(2 * DEG), 1e-12);
    /* CM about the quarter chord of a flat plate: ~0 (tip panels put the
     * centre of pressure slightly off c/4) */
    assert_true(fabs(f.CM) < 0.01 * f.CL);
    dmf_uvlm_destroy(s);
}

/* Cosine spanwise spacing with semicircle collocation (wing.spacing
 * cosine, the default): on the drone's AR 16.4 the lift slope converges
 * in ny at about third order (each doubling divides the change by more
 * than 4; uniform panels: by 1.6 to 2), the 4 x 20 lattice is within
 * 0.3 % of the Richardson limit of the sequence (issue 14 asks 0.3 %; it
 * is about 0.05 %), and both spacings tend to the same limit (the
 * uniform one's first-order Richardson limit, to 0.5 %: its own error). */
static void test_cosine_spacing(void **state)
{
    (void)state;
    const dmf_uvlm_spacing cos_ = DMF_UVLM_SPACING_COSINE;
    double c[4];
    for (int k = 0; k < 4; k++) c[k] = lift_slope_spaced(16.4, 4, 10 << k, cos_, NULL);
    double r1 = (c[0] - c[1]) / (c[1] - c[2]), r2 = (c[1] - c[2]) / (c[2] - c[3]);
    double lim = c[3] + (c[3] - c[2]) / (r2 - 1);
    double uni = 2 * lift_slope(16.4, 4, 128, NULL) - lift_slope(16.4, 4, 64, NULL);
    print_message("# cosine ny 10/20/40/80: CLa %.6f %.6f %.6f %.6f  ratios %.2f %.2f  limit %.6f  "
                  "uniform limit %.6f\n", c[0], c[1], c[2], c[3], r1, r2, lim, uni);
    assert_true(r1 > 4 && r2 > 4);
    assert_rel(c[1], lim, 0.003);
    assert_rel(lim, uni, 0.005);
    /* chordwise at the cosine spacing: 4 panels vs 16 as with uniform ones */
    assert_rel(lift_slope_spaced(16.4, 4, 20, cos_, NULL), lift_slope_spaced(16.4, 16, 20, cos_, NULL), 2e-3);

    /* the stations are mirror images to the last bit, so a symmetric flight
     * loads the wing symmetrically to the solver's round-off */
    dmf_uvlm_config cfg;
    dmf_uvlm_defaults(&cfg);
    cfg.spacing = cos_;
    cfg.ny = 21; /* odd: a centre panel at eta = 0 */
    dmf_uvlm_motion m = glide(20, 3 * DEG);
    dmf_uvlm *s = make(&cfg, &m);
    double cl[21];
    assert_int_equal(dmf_uvlm_strip_cl(s, cl), 0);
    for (int j = 0; j < 21; j++) assert_rel(cl[j], cl[20 - j], 1e-12);
    assert_true(cl[10] > cl[0] && cl[0] > 0); /* the tips carry less */
    dmf_uvlm_forces f;
    assert_int_equal(dmf_uvlm_loads(s, 0, &m, &f), 0);
    assert_true(fabs(f.F[1]) < 1e-12 * f.F[2] && fabs(f.M[0]) < 1e-12 * f.F[2] * cfg.b);
    dmf_uvlm_destroy(s);
}

/* The same steady state from the wing's incidence ThetaM instead of the
 * body's angle of attack: the relative kinematics' frames and signs. */
static void test_incidence_equals_alpha(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.wake_rows = 4;
    dmf_uvlm_motion m = glide(20, 3 * DEG), m0 = glide(20, 0);
    dmf_uvlm *a = make(&c, &m);
    c.kin.theta_m = 3 * DEG;
    dmf_uvlm *b = make(&c, &m0);
    dmf_uvlm_forces fa, fb;
    dmf_uvlm_loads(a, 0, &m, &fa);
    dmf_uvlm_loads(b, 0, &m0, &fb);
    /* same lift; the wake of b leaves along the body x axis, that of a
     * along the flight path: 3 deg apart, a few 1e-4 */
    assert_rel(fb.CL, fa.CL, 2e-3);
    assert_true(fb.CL > 0);
    dmf_uvlm_destroy(a);
    dmf_uvlm_destroy(b);
}

/* Started impulsively, the lift grows to the prerolled (steady) value once
 * the starting vortex has gone into the far row.  Without the far row (the
 * seed's truncated 4-chord wake) the last spanwise segment stays 4 chords
 * behind as a starting vortex and costs several % of lift on AR 16.4. */
static void test_steady_limit(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.dt = 0.004; /* U dt = 0.4 c: a coarse but valid step for a steady limit */
    c.nc = 8;
    dmf_uvlm_motion m = glide(20, 2 * DEG);
    dmf_uvlm *pre = make(&c, &m);
    c.start = DMF_UVLM_START_IMPULSIVE;
    dmf_uvlm *imp = make(&c, &m);
    double tr;
    assert_true(dmf_uvlm_long_steps(imp, &tr) >= 1); /* 0.4 c per step: flagged */
    assert_true(tr > 0.25);
    c.far_wake = 0;
    c.start = DMF_UVLM_START_PREROLLED;
    dmf_uvlm *trunc = make(&c, &m);
    dmf_uvlm_forces fp, fi, ft;
    dmf_uvlm_loads(pre, 0, &m, &fp);
    dmf_uvlm_loads(trunc, 0, &m, &ft);
    for (int k = 1; k <= 400; k++) assert_int_equal(dmf_uvlm_advance(imp, k * c.dt, &m, &fi), 0);
    print_message("# steady CL: prerolled %.5f, impulsive after 400 steps %.5f, truncated wake %.5f "
                  "(%.1f %% lower)\n", fp.CL, fi.CL, ft.CL, 100 * (1 - ft.CL / fp.CL));
    assert_rel(fi.CL, fp.CL, 2e-3);
    assert_true(ft.CL < fp.CL * 0.99 && ft.CL > fp.CL * 0.85);
    dmf_uvlm_destroy(pre);
    dmf_uvlm_destroy(imp);
    dmf_uvlm_destroy(trunc);
}

static void expect_refusal(const dmf_uvlm_config *c, const dmf_uvlm_motion *m, const char *word)
{
    char err[256] = "";
    dmf_uvlm *s = dmf_uvlm_create(c, m, err, sizeof err);
    if (s) fail_msg("accepted settings that should be refused (%s)", word);
    if (!strstr(err, word)) fail_msg("message \"%s\" does not mention \"%s\"", err, word);
}

static void test_refusals(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_motion m = glide(20, 0);
    dmf_uvlm_defaults(&c); c.nx = 0; expect_refusal(&c, &m, "panel");
    dmf_uvlm_defaults(&c); c.ny = -1; expect_refusal(&c, &m, "panel");
    dmf_uvlm_defaults(&c); c.c = 0; expect_refusal(&c, &m, "chord");
    dmf_uvlm_defaults(&c); c.b = NAN; expect_refusal(&c, &m, "span");
    dmf_uvlm_defaults(&c); c.dt = 0; expect_refusal(&c, &m, "time step");
    dmf_uvlm_defaults(&c); c.nc = 0; expect_refusal(&c, &m, "wake");
    dmf_uvlm_defaults(&c); c.nc = 0.01; expect_refusal(&c, &m, "zero rows");
    dmf_uvlm_defaults(&c); c.kin.h0 = INFINITY; expect_refusal(&c, &m, "kinematics");
    dmf_uvlm_defaults(&c); c.kin.f = -1; expect_refusal(&c, &m, "frequency");
    dmf_uvlm_motion still = {{0, 0, 0}, {0, 0, 0}, NULL};
    dmf_uvlm_defaults(&c); expect_refusal(&c, &still, "rows directly");
    dmf_uvlm_motion bad = {{NAN, 0, 0}, {0, 0, 0}, NULL};
    dmf_uvlm_defaults(&c); expect_refusal(&c, &bad, "not finite");
    /* a hovering wing with the rows given is fine */
    dmf_uvlm_defaults(&c); c.wake_rows = 10; c.start = DMF_UVLM_START_IMPULSIVE;
    dmf_uvlm *s = make(&c, &still);
    dmf_uvlm_forces f;
    assert_int_equal(dmf_uvlm_loads(s, 0, &m, &f), 0);
    assert_true(dmf_uvlm_advance(s, -1, &m, &f) < 0); /* backwards in time */
    assert_non_null(strstr(dmf_uvlm_error(s), "time"));
    assert_true(dmf_uvlm_advance(s, c.dt, &bad, &f) < 0);
    assert_non_null(strstr(dmf_uvlm_error(s), "not finite"));
    dmf_uvlm_destroy(s);
}

/* Reduced-frequency helpers: the full-chord k is twice the semichord k. */
static void test_frequency_helpers(void **state)
{
    (void)state;
    assert_close(dmf_uvlm_k_chord(0.25, 0.2, 20), 2 * M_PI * 0.25 * 0.2 / 20, 1e-15);
    assert_close(dmf_uvlm_k_semichord(0.25, 0.2, 20), M_PI * 0.25 * 0.2 / 20, 1e-15);
    assert_close(dmf_uvlm_f_from_k_chord(dmf_uvlm_k_chord(3, 0.2, 20), 0.2, 20), 3, 1e-12);
    assert_int_equal(dmf_uvlm_rows_for(4, 0.2, 20, 0.00065), 62);
    assert_int_equal(dmf_uvlm_rows_for(4, 0.2, 0, 0.00065), 0);
}

/* A flapping wing run, with the given thread count, for the checks below. */
static void run_flapping(int threads, int trials, double *out, int nout)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.threads = threads;
    c.kin.h0 = 0.1;
    c.kin.f = 2;
    c.kin.theta0 = 2 * DEG;
    c.kin.phi = M_PI / 2;
    dmf_uvlm_motion m = glide(20, 2 * DEG);
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f, g;
    for (int k = 1; k <= nout; k++) {
        double t = k * c.dt;
        m.omega[1] = 0.1 * sin(3 * t); /* some body rotation too */
        if (trials) { /* trial states: other velocities, half steps */
            dmf_uvlm_motion mt = m;
            mt.v[2] += 0.5;
            assert_int_equal(dmf_uvlm_loads(s, t - 0.5 * c.dt, &mt, &g), 0);
            assert_int_equal(dmf_uvlm_loads(s, t, &mt, &g), 0);
        }
        assert_int_equal(dmf_uvlm_advance(s, t, &m, &f), 0);
        out[k - 1] = f.F[0] + 3 * f.F[2] + 7 * f.M[1];
    }
    dmf_uvlm_destroy(s);
}

/* Loads at trial states leave the committed state untouched: the same run
 * with and without them is bit-identical.  And runs are bit-reproducible,
 * with one thread or two (each point is summed by one thread, in order). */
static void test_no_side_effects_and_reproducible(void **state)
{
    (void)state;
    enum { NS = 60 };
    double a[NS], b[NS], c1[NS], d[NS];
    run_flapping(2, 0, a, NS);
    run_flapping(2, 1, b, NS);
    run_flapping(1, 0, c1, NS);
    run_flapping(2, 0, d, NS);
    assert_memory_equal(a, b, sizeof a);
    assert_memory_equal(a, c1, sizeof a);
    assert_memory_equal(a, d, sizeof a);
    /* the committed loads are returned for the committed time and motion */
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    dmf_uvlm_motion m = glide(20, 2 * DEG);
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f1, f2;
    dmf_uvlm_advance(s, c.dt, &m, &f1);
    dmf_uvlm_loads(s, c.dt, &m, &f2);
    assert_memory_equal(&f1, &f2, sizeof f1);
    dmf_uvlm_destroy(s);
}

/* The team or one thread for each solve, timed and chosen anew every
 * 2048 steps (uvlm.h, Threads), changes no bit: 2100 steps of the
 * drone's wing (54 000 segment evaluations per solve: parallel) across
 * the first re-probe, two threads against one, full and half span. */
static void test_thread_choice_changes_no_bit(void **state)
{
    (void)state;
    for (int symmetry = 0; symmetry < 2; symmetry++) {
        dmf_uvlm_forces f[2];
        double g[2][80];
        for (int th = 1; th <= 2; th++) {
            dmf_uvlm_config c;
            dmf_uvlm_defaults(&c);
            c.threads = th;
            c.symmetry = symmetry;
            dmf_uvlm_motion m = glide(20, 2 * DEG);
            dmf_uvlm *s = make(&c, &m);
            for (int k = 1; k <= 2100; k++) {
                m.omega[1] = 0.1 * sin(0.01 * k);
                assert_int_equal(dmf_uvlm_advance(s, k * c.dt, &m, &f[th - 1]), 0);
            }
            memcpy(g[th - 1], dmf_uvlm_gamma(s), sizeof g[0]);
            dmf_uvlm_destroy(s);
        }
        assert_memory_equal(&f[0], &f[1], sizeof f[0]);
        assert_memory_equal(g[0], g[1], sizeof g[0]);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lift_slope),
        cmocka_unit_test(test_drone_lattice),
        cmocka_unit_test(test_cosine_spacing),
        cmocka_unit_test(test_incidence_equals_alpha),
        cmocka_unit_test(test_steady_limit),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_frequency_helpers),
        cmocka_unit_test(test_no_side_effects_and_reproducible),
        cmocka_unit_test(test_thread_choice_changes_no_bit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
