/* test_spacecraft.c - seed section 3.2: torque-free spin of an
 * axisymmetric cylinder (aero "none", g = 0).
 *
 * Inertia (eq. 3.2): Ix = Iy = m (3 r^2 + h^2) / 12, Iz = m r^2 / 2, Ixz = 0.
 * Euler's equations with no moment, in the right-handed body frame (the
 * form src/core/body.c integrates, L = Ix p' - Ixz (r' + pq) + (Iz - Iy) qr,
 * M = Iy q' + (Ix - Iz) pr + Ixz (p^2 - r^2), N = Iz r' + ...):
 *   p' = -(Iz - Iy) q r / Ix = -k q,   q' = (Iz - Ix) p r / Iy = +k p,   r' = 0
 * with Ix = Iy and k = r (Iz - Ix) / Ix.  So y = p + i q obeys y' = i k y:
 *   p(t) = p0 cos kt - q0 sin kt,   q(t) = p0 sin kt + q0 cos kt,
 * which is eq. 3.3 with the seed's k = wz (Iz - Ix) / Ix: the printed sign
 * is right (test_k_sign shows that the opposite sign is off by O(1)).
 * For the prolate cylinder used here (Iz < Ix) k < 0: the transverse rate
 * turns retrograde in body axes.
 *
 * The discrete solutions on y' = i k y, kappa = k dt, N = T / dt steps, give
 * the leading error of each scheme at t = T (relative to |y0|):
 *   euler  y_n = (1 + i kappa)^n y0 exactly: amplitude grows, ~ k^2 dt T / 2
 *   ab2    principal root |rho| = 1 + kappa^4/4, phase error 5/12 kappa^3 per
 *          step: error ~ 5/12 |k|^3 dt^2 T; the Euler start changes the
 *          amplitude by kappa^2 / 2 once (see test_wxy_constant)
 *   ab3    |rho| = 1 - 3/8 kappa^4: amplitude error ~ 3/8 k^4 dt^3 T
 *   ab4    phase error 251/720 kappa^5 per step: ~ 251/720 |k|^5 dt^4 T
 *   rk4    R(i kappa) = 1 + z + z^2/2 + z^3/6 + z^4/24 exactly; its phase
 *          error kappa^5 / 120 per step gives ~ |k|^5 dt^4 T / 120 */
#include <complex.h>
#include <float.h>
#include "testutil.h"

static const double WZ = 1, WX0 = 0.01, WY0 = 0.005, T = 100;

typedef struct { double m, r, h; } cylinder;
static const cylinder PROLATE = {100, 1, 3}; /* Ix = Iy = 100, Iz = 50 kg m^2: k = -wz/2 */
static const cylinder OBLATE = {100, 1, 0.5}; /* Ix = Iy = 27.08, Iz = 50: k = +0.846 wz */

static void cylinder_vehicle(dmf_vehicle *v, cylinder cy)
{
    dmf_vehicle_defaults(v, "cylinder");
    v->m = cy.m;
    v->Ix = v->Iy = cy.m * (3 * cy.r * cy.r + cy.h * cy.h) / 12; /* eq. 3.2 */
    v->Iz = cy.m * cy.r * cy.r / 2;
    v->Ixz = 0;
}

static double k_of(const dmf_vehicle *v) { return WZ * (v->Iz - v->Ix) / v->Ix; }

/* Eq. 3.3 as y = p + i q. */
static double complex analytic(double k, double t) { return (WX0 + I * WY0) * cexp(I * k * t); }

typedef struct {
    double err;          /* |y_num - y_an| / |y0| at t = T */
    double err_p, err_q; /* the seed's per-variable error: |x_n - x_a| / max|x_a| */
    double wxy_dev;      /* max over the run of | |y_n| / |y0| - 1 | */
    double r_end;        /* final spin rate */
    double complex y;    /* final p + i q */
} spin_result;

static spin_result spin(cylinder cy, const char *stepper, double dt, double tend, int watch)
{
    dmf_vehicle v;
    dmf_case c;
    cylinder_vehicle(&v, cy);
    dmf_case_defaults(&c, "spin");
    c.aero = test_aero_index("none");
    c.stepper = test_stepper_index(stepper);
    c.dt = dt;
    c.g = 0;
    c.p = WX0; c.q = WY0; c.r = WZ;
    dmf_sim *sim = test_sim(&v, &c, 0);
    long n = lround(tend / dt);
    double w0 = hypot(WX0, WY0);
    spin_result res = {0};
    if (watch) {
        for (long i = 0; i < n; i++) {
            test_advance(sim, 1);
            double d = fabs(hypot(sim->now.U[DMF_P], sim->now.U[DMF_Q]) / w0 - 1);
            if (d > res.wxy_dev) res.wxy_dev = d;
        }
    } else {
        test_advance(sim, n);
    }
    double complex ya = analytic(k_of(&v), sim->now.t);
    res.y = sim->now.U[DMF_P] + I * sim->now.U[DMF_Q];
    res.err = cabs(res.y - ya) / w0;
    /* max over t of |p_a| and |q_a| is the amplitude |y0| (eq. 3.4) */
    res.err_p = fabs(sim->now.U[DMF_P] - creal(ya)) / w0;
    res.err_q = fabs(sim->now.U[DMF_Q] - cimag(ya)) / w0;
    res.r_end = sim->now.U[DMF_R];
    dmf_sim_free(sim);
    return res;
}

/* The seed's claim (section 3.2): ab2 at dt = 1e-3 is within 1e-5 of eq.
 * 3.3 after 100 s.  Stronger: the error is AB2's phase lag 5/12 |k|^3 dt^2
 * T = 5.2e-6; 1 % covers the next-order terms (kappa = 5e-4) and the start. */
static void test_ab2_seed_accuracy(void **state)
{
    (void)state;
    dmf_vehicle v;
    cylinder_vehicle(&v, PROLATE);
    double dt = 1e-3, k = fabs(k_of(&v));
    spin_result r = spin(PROLATE, "ab2", dt, T, 0);
    print_message("# ab2 dt 1e-3, 100 s: error p %.3g, q %.3g, |y| %.3g\n", r.err_p, r.err_q, r.err);
    assert_true(r.err_p < 1e-5 && r.err_q < 1e-5);
    assert_rel(r.err, 5.0 / 12 * k * k * k * dt * dt * T, 0.01);
    /* wz is exactly constant: with Ix = Iy, (Iy - Ix) p q = 0 exactly, so
     * r' = 0 in floating point too. */
    assert_true(r.r_end == WZ);
}

/* Eq. 3.4: w_xy = |y| is constant.  AB2 with the Euler start keeps it to
 * kappa^2 / 2 (the first step: the principal-root amplitude after the
 * start is |(1 + z/2 + z^2/2) / (1 + z/2 + z^2)| = 1 + kappa^2/2 for
 * z = i kappa) plus N kappa^4 / 4 (AB2's root just outside the unit circle
 * on the imaginary axis): 1.25e-7 + 1.6e-9 at dt = 1e-3 over 100 s.
 * Asserted to 2 % (the neglected terms are O(kappa^3) relative). */
static void test_wxy_constant(void **state)
{
    (void)state;
    dmf_vehicle v;
    cylinder_vehicle(&v, PROLATE);
    double dt = 1e-3, kap = fabs(k_of(&v)) * dt, N = T / dt;
    spin_result r = spin(PROLATE, "ab2", dt, T, 1);
    double expect = kap * kap / 2 + N * pow(kap, 4) / 4;
    print_message("# ab2 dt 1e-3: max |w_xy/w_xy(0) - 1| = %.4g (predicted %.4g)\n", r.wxy_dev,
                  expect);
    assert_true(r.wxy_dev < 2e-7);
    assert_rel(r.wxy_dev, expect, 0.02);
}

/* Convergence in dt at t = 100 s, each over a dt range where the leading
 * term dominates (kappa <= 0.05) and the error stays far above roundoff
 * (~1e-14 relative after 1e5 steps): slope within 0.05 of the order, and
 * the error within 3 % of the leading term of the header comment at the
 * smallest dt of the range. */
typedef struct {
    const char *name;
    int order;
    double dts[6];
    int ndt;
    double (*lead)(double k, double dt); /* leading error term at t = T */
} conv_case;

static double lead_euler(double k, double dt) { return k * k * dt * T / 2; }
static double lead_ab2(double k, double dt) { return 5.0 / 12 * pow(fabs(k), 3) * dt * dt * T; }
static double lead_ab3(double k, double dt) { return 3.0 / 8 * pow(k, 4) * pow(dt, 3) * T; }
static double lead_ab4(double k, double dt) { return 251.0 / 720 * pow(fabs(k), 5) * pow(dt, 4) * T; }
static double lead_rk4(double k, double dt) { return pow(fabs(k), 5) * pow(dt, 4) * T / 120; }

static void check_convergence(const conv_case *cc)
{
    dmf_vehicle v;
    cylinder_vehicle(&v, PROLATE);
    double k = k_of(&v), err[6];
    for (int i = 0; i < cc->ndt; i++) err[i] = spin(PROLATE, cc->name, cc->dts[i], T, 0).err;
    double s = loglog_slope(cc->dts, err, cc->ndt);
    double last = cc->dts[cc->ndt - 1];
    print_message("# %s: slope %.4f over dt %g..%g (errors %.3g..%.3g)\n", cc->name, s, cc->dts[0],
                  last, err[0], err[cc->ndt - 1]);
    if (!(fabs(s - cc->order) <= 0.05)) fail_msg("%s: slope %.4f, order %d", cc->name, s, cc->order);
    assert_rel(err[cc->ndt - 1], cc->lead(k, last), 0.03);
}

static void test_convergence_euler(void **state)
{
    (void)state;
    /* Euler's amplitude grows as exp(k^2 dt T / 2): linear only for small dt. */
    conv_case cc = {"euler", 1, {1e-3, 5e-4, 2e-4, 1e-4}, 4, lead_euler};
    check_convergence(&cc);
}

static void test_convergence_ab2(void **state)
{
    (void)state;
    conv_case cc = {"ab2", 2, {2e-2, 1e-2, 5e-3, 2e-3, 1e-3}, 5, lead_ab2};
    check_convergence(&cc);
}

static void test_convergence_ab3(void **state)
{
    (void)state;
    conv_case cc = {"ab3", 3, {5e-2, 2e-2, 1e-2, 5e-3, 2e-3}, 5, lead_ab3};
    check_convergence(&cc);
}

static void test_convergence_ab4(void **state)
{
    (void)state;
    /* AB4 starts with 3 RK4 steps here (aero "none" allows trial states). */
    conv_case cc = {"ab4", 4, {1e-1, 5e-2, 2e-2, 1e-2, 5e-3}, 5, lead_ab4};
    check_convergence(&cc);
}

static void test_convergence_rk4(void **state)
{
    (void)state;
    conv_case cc = {"rk4", 4, {2e-1, 1e-1, 5e-2, 2e-2, 1e-2}, 5, lead_rk4};
    check_convergence(&cc);
}

/* One-step schemes on a linear ODE have a closed-form discrete solution:
 * Euler y_n = (1 + i kappa)^n y0, RK4 y_n = R(i kappa)^n y0 with the
 * stability polynomial R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24.  The program
 * must reproduce them up to roundoff (1e-12 relative: ~n eps for n <= 1e3
 * steps plus the 1 ulp per step of the quaternion normalization, which does
 * not touch p, q). */
static void test_discrete_closed_form(void **state)
{
    (void)state;
    dmf_vehicle v;
    cylinder_vehicle(&v, OBLATE);
    double k = k_of(&v), y0m = hypot(WX0, WY0);
    static const double dts[] = {0.1, 0.05, 0.01};
    for (int i = 0; i < 3; i++) {
        double dt = dts[i], tend = 10;
        long n = lround(tend / dt);
        double complex z = I * k * dt, y0 = WX0 + I * WY0;
        double complex ye = y0 * cpow(1 + z, n);
        double complex yr = y0 * cpow(1 + z + z * z / 2 + z * z * z / 6 + z * z * z * z / 24, n);
        spin_result re = spin(OBLATE, "euler", dt, tend, 0), rr = spin(OBLATE, "rk4", dt, tend, 0);
        assert_true(cabs(re.y - ye) / y0m <= 1e-12);
        assert_true(cabs(rr.y - yr) / y0m <= 1e-12);
    }
}

/* The sign of k: eq. 3.3 with the printed k fits to the scheme's error;
 * with -k it is off by O(1).  Both a prolate (k < 0) and an oblate (k > 0)
 * cylinder, rk4 at dt = 0.01 (error ~1e-10 over 20 s). */
static void test_k_sign(void **state)
{
    (void)state;
    const cylinder cys[2] = {PROLATE, OBLATE};
    for (int j = 0; j < 2; j++) {
        dmf_vehicle v;
        cylinder_vehicle(&v, cys[j]);
        double k = k_of(&v), tend = 20;
        spin_result r = spin(cys[j], "rk4", 0.01, tend, 0);
        double w0 = hypot(WX0, WY0);
        assert_true(cabs(r.y - analytic(k, tend)) / w0 < 1e-8);
        assert_true(cabs(r.y - analytic(-k, tend)) / w0 > 0.1);
    }
}

/* ab3 and ab4 with a model that allows no trial states start with the
 * lower-order formulas (Euler, then AB2, ...), as src/core/step_ab.c
 * documents; the Euler step's local error kappa^2 / 2 is then carried
 * unchanged, so the global order drops to 2 with error k^2 dt^2 / 2.
 * Driven through the stepper interface with dmf_body_rhs (torque free)
 * and trial_ok = 0.  Slope within 0.05 of 2; error within 2 % of
 * k^2 dt^2 / 2 at the smallest dt (the method's own error, O(dt^3) and
 * O(dt^4), is below 1 % there). */
typedef struct { dmf_body b; } body_ctx;

static int torque_free_rhs(void *ctx, double t, const double *y, double *dy)
{
    (void)t;
    vec3 zero = v3(0, 0, 0);
    dmf_body_rhs(&((body_ctx *)ctx)->b, y, zero, zero, dy);
    return 0;
}

static double stepper_error(const char *name, int trial_ok, const dmf_vehicle *v, double dt,
                            double tend)
{
    const dmf_stepper_type *st = dmf_stepper_find(name);
    body_ctx cx = {{v->m, v->Ix, v->Iy, v->Iz, v->Ixz, 0}};
    dmf_stepper_state s;
    dmf_stepper_reset(&s, trial_ok);
    double y[DMF_NSTATE] = {0}, f[DMF_NSTATE], yn[DMF_NSTATE];
    y[DMF_P] = WX0; y[DMF_Q] = WY0; y[DMF_R] = WZ; y[DMF_Q4] = 1;
    long n = lround(tend / dt);
    for (long j = 0; j < n; j++) {
        torque_free_rhs(&cx, j * dt, y, f);
        assert_int_equal(st->step(st, &s, torque_free_rhs, &cx, j * dt, dt, y, f, yn), 0);
        memcpy(y, yn, sizeof y);
    }
    return cabs(y[DMF_P] + I * y[DMF_Q] - analytic(k_of(v), n * dt)) / hypot(WX0, WY0);
}

/* Every stepper of the registry converges at its declared order: on the
 * torque-free spin (through the stepper interface, trial states allowed,
 * so ab3 and ab4 start with RK4 and keep their full order) over 10 s,
 * each halving of dt from 0.1 to 0.0125 s divides the error at t = 10 s
 * by 2^order.  Measured, the observed order p = log2(e(dt) / e(dt/2))
 * departs from the declared one by the next-order term, O(kappa) relative
 * with kappa = |k| dt <= 0.05: at most 0.045 (euler at dt = 0.1), so 0.06
 * is allowed, far from order +- 1.  The smallest error (rk4, 6e-11) is
 * over 300 times the worst-case roundoff of 800 steps (800 eps). */
static void test_registry_orders(void **state)
{
    (void)state;
    dmf_vehicle v;
    cylinder_vehicle(&v, PROLATE);
    int n = 0;
    for (int m = 0; dmf_steppers[m]; m++, n++) {
        const dmf_stepper_type *st = dmf_steppers[m];
        double dt = 0.1, e = stepper_error(st->name, 1, &v, dt, 10);
        for (int i = 0; i < 3; i++, dt /= 2) {
            double e2 = stepper_error(st->name, 1, &v, dt / 2, 10), p = log2(e / e2);
            print_message("# %s: dt %g -> %g, error %.3g -> %.3g, order %.4f (declared %d)\n",
                          st->name, dt, dt / 2, e, e2, p, st->order);
            if (!(fabs(p - st->order) <= 0.06))
                fail_msg("%s: dt %g -> %g: observed order %.4f, declared %d", st->name, dt,
                         dt / 2, p, st->order);
            e = e2;
        }
    }
    assert_true(n >= 5); /* euler, ab2, ab3, ab4, rk4 at least */
}

static void test_no_trial_startup(void **state)
{
    (void)state;
    dmf_vehicle v;
    cylinder_vehicle(&v, PROLATE);
    double k = k_of(&v);
    static const double dts[] = {0.02, 0.01, 0.005, 0.0025, 0.00125};
    static const char *const names[] = {"ab3", "ab4"};
    for (int m = 0; m < 2; m++) {
        double e[5], e_trial[5];
        for (int i = 0; i < 5; i++) {
            e[i] = stepper_error(names[m], 0, &v, dts[i], 10);
            e_trial[i] = stepper_error(names[m], 1, &v, dts[i], 10);
        }
        double s = loglog_slope(dts, e, 5), st = loglog_slope(dts, e_trial, 5);
        print_message("# %s without trial states: slope %.4f (with: %.4f)\n", names[m], s, st);
        assert_close(s, 2, 0.05);
        assert_rel(e[4], k * k * dts[4] * dts[4] / 2, 0.02);
        assert_close(st, m == 0 ? 3 : 4, 0.05); /* the RK4 start keeps the full order */
    }
}

/* A general rigid body (Ix != Iy != Iz, Ixz != 0, tumbling): torque free,
 * the angular momentum in inertial axes H_I = R^T I w and the kinetic
 * energy w . I w / 2 are constant, with I = [[Ix 0 -Ixz] [0 Iy 0]
 * [-Ixz 0 Iz]] (Ixz = integral of x z dm).  This ties Euler's equations
 * (incl. every Ixz term), the quaternion kinematics and eq. 2.15
 * together.  rk4 at dt = 1e-3 over 20 s: truncation ~(|w| dt)^4 ~ 1e-12
 * per unit time; 1e-10 relative allows for 2e4 steps of roundoff.  With
 * the opposite sign of Ixz in I, H_I is not constant (off by > 1e-3): the
 * test sees that sign. */
static vec3 body_momentum(const dmf_vehicle *v, vec3 w, double sign_ixz)
{
    return v3(v->Ix * w.x - sign_ixz * v->Ixz * w.z, v->Iy * w.y,
              v->Iz * w.z - sign_ixz * v->Ixz * w.x);
}

static void test_general_body_invariants(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "tumbler");
    v.m = 10; v.Ix = 3; v.Iy = 5; v.Iz = 7; v.Ixz = 0.8;
    dmf_case_defaults(&c, "tumble");
    c.aero = test_aero_index("none");
    c.stepper = test_stepper_index("rk4");
    c.dt = 1e-3;
    c.g = 0;
    c.p = 0.4; c.q = -1.1; c.r = 0.7;
    c.phi = 0.3; c.theta = -0.2; c.psi = 1.0;
    dmf_sim *sim = test_sim(&v, &c, 0);
    vec3 HI0[2];
    double E0 = 0;
    for (int k = 0; k < 2; k++) {
        mat3 R = dmf_quat_to_dcm(dmf_state_quat(sim->now.U));
        vec3 w = dmf_state_omega(sim->now.U);
        HI0[k] = m3_tmul_v(&R, body_momentum(&v, w, k == 0 ? 1 : -1));
        if (k == 0) E0 = 0.5 * v3_dot(w, body_momentum(&v, w, 1));
    }
    double Hn = v3_norm(HI0[0]), worst_h = 0, worst_e = 0, wrong_sign = 0;
    for (int chunk = 0; chunk < 20; chunk++) {
        test_advance(sim, 1000);
        mat3 R = dmf_quat_to_dcm(dmf_state_quat(sim->now.U));
        vec3 w = dmf_state_omega(sim->now.U);
        vec3 HI = m3_tmul_v(&R, body_momentum(&v, w, 1));
        vec3 HIw = m3_tmul_v(&R, body_momentum(&v, w, -1));
        worst_h = fmax(worst_h, v3_norm(v3_sub(HI, HI0[0])) / Hn);
        worst_e = fmax(worst_e, fabs(0.5 * v3_dot(w, body_momentum(&v, w, 1)) - E0) / E0);
        wrong_sign = fmax(wrong_sign, v3_norm(v3_sub(HIw, HI0[1])) / Hn);
    }
    print_message("# tumbling body: |dH_I|/|H| %.3g, |dE|/E %.3g; with -Ixz: %.3g\n", worst_h,
                  worst_e, wrong_sign);
    assert_true(worst_h < 1e-10);
    assert_true(worst_e < 1e-10);
    assert_true(wrong_sign > 1e-3);
    dmf_sim_free(sim);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_ab2_seed_accuracy),
        cmocka_unit_test(test_wxy_constant),
        cmocka_unit_test(test_convergence_euler),
        cmocka_unit_test(test_convergence_ab2),
        cmocka_unit_test(test_convergence_ab3),
        cmocka_unit_test(test_convergence_ab4),
        cmocka_unit_test(test_convergence_rk4),
        cmocka_unit_test(test_discrete_closed_form),
        cmocka_unit_test(test_k_sign),
        cmocka_unit_test(test_no_trial_startup),
        cmocka_unit_test(test_registry_orders),
        cmocka_unit_test(test_general_body_invariants),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
