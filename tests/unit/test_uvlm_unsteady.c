/* test_uvlm_unsteady.c - the vortex-lattice solver against classical
 * unsteady theory: impulsive start (added-mass peak, then Wagner's function
 * in R. T. Jones' approximation), harmonic heave and pitch (Theodorsen),
 * mean thrust of a heaving plate with leading-edge suction (Garrick), and
 * the free wake.
 *
 * "2-D" cases use a wing of aspect ratio 100 (4 or 8 x 20 panels, 5-chord
 * wide strips), whose lift is within ~1 % of the section's; reduced
 * frequencies here are Theodorsen's k = w c / (2 U). */
#include "testutil.h"
#include <complex.h>
#include <stdlib.h>
#include "dmf/uvlm.h"
#include "uvlmtest.h"

#define DEG (M_PI / 180)


static double jones_wagner(double s) { return 1 - 0.165 * exp(-0.0455 * s) - 0.335 * exp(-0.3 * s); }

/* Impulsive start of the drone's wing (AR 16.4, 4 x 20, dt = 0.00065 s,
 * U = 20 m/s, alpha = 2 deg): the first loads carry the added-mass spike
 * rho dPhi/dt S with dPhi/dt = Phi / dt > 0, so CL(0) is positive and far
 * above the steady value (a sign error in the dGamma/dt term gives a
 * negative spike).  Then the lift grows monotonically to the steady value. */
static void test_impulsive_drone(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.start = DMF_UVLM_START_IMPULSIVE;
    double a = 2 * DEG;
    dmf_uvlm_motion m = {{-20 * cos(a), 0, -20 * sin(a)}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    c.start = DMF_UVLM_START_PREROLLED;
    dmf_uvlm *ref = make(&c, &m);
    dmf_uvlm_forces f0, f, fs;
    dmf_uvlm_loads(s, 0, &m, &f0);
    dmf_uvlm_loads(ref, 0, &m, &fs);
    print_message("# drone impulsive: CL(0) = %.4f, steady %.4f\n", f0.CL, fs.CL);
    assert_true(f0.CL > 0);
    assert_true(f0.CL > 2 * fs.CL);
    double prev = 0;
    for (int k = 1; k <= 300; k++) {
        assert_int_equal(dmf_uvlm_advance(s, k * c.dt, &m, &f), 0);
        if (k >= 4) assert_true(f.CL >= prev - 1e-12); /* monotone growth after the first steps */
        prev = f.CL;
        assert_true(f.CL < fs.CL * 1.0001);
    }
    /* s = 2 U t / c = 39: 97 % of steady (2-D Wagner would give 0.972;
     * a finite wing gets there sooner, its tip vortices build up fast) */
    print_message("# drone impulsive: CL(s = %.0f) / steady = %.4f (Jones 2-D %.4f)\n",
                  2 * 20 * 300 * c.dt / c.c, f.CL / fs.CL, jones_wagner(2 * 20 * 300 * c.dt / c.c));
    assert_true(f.CL / fs.CL > jones_wagner(2 * 20 * 300 * c.dt / c.c) - 0.01);
    dmf_uvlm_destroy(s);
    dmf_uvlm_destroy(ref);
}

/* Wagner's function on a wing of AR 100 (4 x 20, U dt = 0.05 c, 20-chord
 * wake), lift over 2 pi alpha, against Jones' approximation
 * 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s} (itself within ~0.005 of
 * Wagner's exact function).  Early on (s < 4) the 4 chordwise panels and
 * the lumped newest shed vortex over-predict by up to 0.035 (8 panels
 * halve it); from s = 4 to 20 the curves agree within 0.015: the AR-100
 * wing's lift deficit (the ~1.5 % seen at low k in the Theodorsen test,
 * growing as the tip vortices develop) plus Jones' own error. */
static void test_wagner(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.c = 1; c.b = 100; c.nx = 4; c.ny = 20; c.dt = 0.05; c.nc = 20;
    c.start = DMF_UVLM_START_IMPULSIVE;
    double a = 1 * DEG;
    dmf_uvlm_motion m = {{-cos(a), 0, -sin(a)}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    dmf_uvlm_forces f;
    dmf_uvlm_loads(s, 0, &m, &f);
    assert_true(f.CL / (2 * M_PI * a) > 1); /* the added-mass spike */
    double worst_early = 0, worst_late = 0;
    for (int k = 1; k <= 200; k++) {
        assert_int_equal(dmf_uvlm_advance(s, k * c.dt, &m, &f), 0);
        double sv = 2 * k * c.dt, phi = f.CL / (2 * M_PI * a), d = phi - jones_wagner(sv);
        if (k % 40 == 0) print_message("# Wagner s = %4.1f: %.4f  Jones %.4f\n", sv, phi, jones_wagner(sv));
        if (sv >= 1 && sv < 4 && fabs(d) > worst_early) worst_early = fabs(d);
        if (sv >= 4 && fabs(d) > worst_late) worst_late = fabs(d);
    }
    print_message("# Wagner: largest |difference| %.4f for 1 <= s < 4, %.4f for 4 <= s <= 20\n",
                  worst_early, worst_late);
    assert_true(worst_early < 0.045);
    assert_true(worst_late < 0.015);
    dmf_uvlm_destroy(s);
}

/* Theodorsen's function and the 2-D lift of h = h0 sin(wt) (up) and
 * alpha = a0 sin(wt + phi) about the point a semichords behind mid-chord,
 * as a complex amplitude of CL = L / (rho U^2 b) (b = c/2). */
static double complex theodorsen_C(double k)
{
    double complex H1 = j1(k) - I * y1(k), H0 = j0(k) - I * y0(k);
    return H1 / (H1 + I * H0);
}

static double complex theodorsen_cl(double k, double h0_b, double a0, double phi, double a)
{
    double complex C = theodorsen_C(k), al = a0 * cexp(I * phi);
    double complex nc = M_PI * (k * k * h0_b + I * k * al + a * k * k * al);
    double complex circ = 2 * M_PI * C * (-I * k * h0_b + al + (0.5 - a) * I * k * al);
    return nc + circ;
}

typedef struct { double complex cl; double ct; } harmonic;

/* Harmonic motion of an AR-100 wing (8 x 20) from the prerolled start, 4
 * periods; CL fitted by a + b sin + c cos over the last two, and the mean
 * thrust coefficient -Fx / (q S) there. */
static harmonic run_harmonic(double k, double h0_c, double a0, double phi, dmf_uvlm_suction suc)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.c = 1; c.b = 100; c.nx = 8; c.ny = 20;
    double T = M_PI / k;                 /* period, c/U = 1 */
    c.dt = fmin(0.25, T / 64);           /* >= 64 steps a period, <= c/4 a step */
    c.nc = k < 0.4 ? 20 : (k < 0.75 ? 15 : 10);
    c.suction = suc;
    c.kin.h0 = h0_c; c.kin.theta0 = a0; c.kin.phi = phi; c.kin.f = k / M_PI;
    dmf_uvlm_motion m = {{-1, 0, 0}, {0, 0, 0}, NULL};
    dmf_uvlm *s = make(&c, &m);
    double w = 2 * M_PI * c.kin.f;
    int nst = (int)ceil(4 * T / c.dt), nfit = (int)ceil(2 * T / c.dt);
    double A[3][3] = {{0}}, B[3] = {0}, ct = 0;
    for (int i = 1; i <= nst; i++) {
        double t = i * c.dt;
        dmf_uvlm_forces f;
        assert_int_equal(dmf_uvlm_advance(s, t, &m, &f), 0);
        if (i > nst - nfit) {
            double e[3] = {1, sin(w * t), cos(w * t)};
            for (int r = 0; r < 3; r++) {
                for (int q = 0; q < 3; q++) A[r][q] += e[r] * e[q];
                B[r] += e[r] * f.CL;
            }
            ct += -f.F[0] / (f.q * c.b * c.c);
        }
    }
    dmf_uvlm_destroy(s);
    for (int r = 0; r < 3; r++) /* Gaussian elimination, 3 x 3 */
        for (int q = r + 1; q < 3; q++) {
            double g = A[q][r] / A[r][r];
            for (int j = r; j < 3; j++) A[q][j] -= g * A[r][j];
            B[q] -= g * B[r];
        }
    double x[3];
    for (int r = 2; r >= 0; r--) {
        double v = B[r];
        for (int j = r + 1; j < 3; j++) v -= A[r][j] * x[j];
        x[r] = v / A[r][r];
    }
    harmonic h = {x[1] + I * x[2], ct / nfit}; /* b sin + c cos = Im((b + i c) e^{iwt}) */
    return h;
}

/* Amplitude and phase of CL for heave (h0 = 0.05 c), pitch about the
 * quarter chord (1 deg) and both (pitch 90 deg ahead), k = 0.1 ... 1.
 * Bands: 6 % in amplitude and 2.5 deg in phase.  The amplitude error grows
 * with k (+3 % at k = 1: the added mass ~k^2, carried by 8 chordwise panels
 * and a backward difference in time) and at low k is the AR-100 wing's
 * -1.5 % lift deficit; the phase is within 1.5 deg throughout. */
static void test_theodorsen(void **state)
{
    (void)state;
    const double ks[] = {0.1, 0.25, 0.5, 1.0};
    const struct { double h0, a0, phi; const char *name; } mot[] = {
        {0.05, 0, 0, "heave"}, {0, 1 * DEG, 0, "pitch"}, {0.05, 2 * DEG, M_PI / 2, "both"}};
    for (int im = 0; im < 3; im++)
        for (int ik = 0; ik < 4; ik++) {
            double k = ks[ik];
            if (im == 2 && (ik == 0 || ik == 2)) continue; /* both: two frequencies suffice */
            harmonic h = run_harmonic(k, mot[im].h0, mot[im].a0, mot[im].phi, DMF_UVLM_SUCTION_KP);
            double complex th = theodorsen_cl(k, 2 * mot[im].h0, mot[im].a0, mot[im].phi, -0.5);
            double amp = cabs(h.cl) / cabs(th), dph = (carg(h.cl) - carg(th)) / DEG;
            if (dph > 180) dph -= 360;
            if (dph < -180) dph += 360;
            print_message("# Theodorsen %-5s k = %.2f: |CL| %.4f (theory %.4f, ratio %.3f), phase %7.2f "
                          "(theory %7.2f) deg\n", mot[im].name, k, cabs(h.cl), cabs(th), amp,
                          carg(h.cl) / DEG, carg(th) / DEG);
            assert_true(fabs(amp - 1) < 0.06);
            assert_true(fabs(dph) < 2.5);
        }
}

/* Garrick's mean thrust of a plate heaving at h0: C_T = 4 pi k^2 (h0/c)^2
 * (F^2 + G^2) with k = w c / (2U), from the leading-edge suction (a
 * horizontal plate's pressure has no x component).  With full suction the
 * solver gives it within 6 % for k <= 0.5 and 15 % at k = 1 (the suction
 * is the Kutta-Joukowski force of the first chordwise panels' bound
 * vortices; 8 panels resolve the leading-edge singularity coarsely when
 * the shed wake is short).  With K&P's suction (the seed) the same plate
 * makes no thrust: the drag is the wake's induced drag. */
static void test_garrick(void **state)
{
    (void)state;
    const double ks[] = {0.1, 0.5, 1.0}, tol[] = {0.06, 0.06, 0.15};
    for (int i = 0; i < 3; i++) {
        double k = ks[i], h0 = 0.05;
        double complex C = theodorsen_C(k);
        double ct_th = 4 * M_PI * k * k * h0 * h0 * creal(C * conj(C));
        harmonic h = run_harmonic(k, h0, 0, 0, DMF_UVLM_SUCTION_FULL);
        print_message("# Garrick k = %.2f: C_T %.6f (theory %.6f, ratio %.3f)\n", k, h.ct, ct_th,
                      h.ct / ct_th);
        assert_rel(h.ct, ct_th, tol[i]);
        if (k == 0.5) {
            harmonic kp = run_harmonic(k, h0, 0, 0, DMF_UVLM_SUCTION_KP);
            print_message("# Garrick k = %.2f, K&P suction: C_T %.6f\n", k, kp.ct);
            assert_true(kp.ct < 0);
        }
    }
}

/* Free wake: the drone wing, prerolled, 60 steps.  A rolled-up wake this
 * close to the wing changes the lift little (< 1 %, the wake stays near
 * the plane at 2 deg); the points move and stay finite; the free-wake run is
 * reproducible. */
static void test_free_wake(void **state)
{
    (void)state;
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    double a = 2 * DEG;
    dmf_uvlm_motion m = {{-20 * cos(a), 0, -20 * sin(a)}, {0, 0, 0}, NULL};
    dmf_uvlm *p = make(&c, &m);
    c.wake = DMF_UVLM_WAKE_FREE;
    dmf_uvlm *fr = make(&c, &m), *fr2 = make(&c, &m);
    dmf_uvlm_forces fp, ff, ff2;
    for (int k = 1; k <= 60; k++) {
        assert_int_equal(dmf_uvlm_advance(p, k * c.dt, &m, &fp), 0);
        assert_int_equal(dmf_uvlm_advance(fr, k * c.dt, &m, &ff), 0);
        assert_int_equal(dmf_uvlm_advance(fr2, k * c.dt, &m, &ff2), 0);
    }
    print_message("# free wake: CL %.5f, prescribed %.5f\n", ff.CL, fp.CL);
    assert_true(isfinite(ff.CL) && isfinite(ff.CD));
    assert_rel(ff.CL, fp.CL, 0.01);
    assert_true(ff.CL != fp.CL);
    assert_memory_equal(&ff, &ff2, sizeof ff);
    dmf_uvlm_destroy(p);
    dmf_uvlm_destroy(fr);
    dmf_uvlm_destroy(fr2);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_impulsive_drone),
        cmocka_unit_test(test_wagner),
        cmocka_unit_test(test_theodorsen),
        cmocka_unit_test(test_garrick),
        cmocka_unit_test(test_free_wake),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
