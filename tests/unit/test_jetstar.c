/* test_jetstar.c - seed section 3.3 and appendix A: the Lockheed JetStar
 * with option 1 (linear stability derivatives), built from the shipped
 * data/jetstar.dmf through the program's own parameter table, so the data
 * a user flies is what is tested. */
#include <complex.h>
#include <float.h>
#include "testutil.h"
#include "dmf/analysis.h"

static dmf_vehicle V;
static dmf_case C;

static int setup(void **state)
{
    (void)state;
    test_load_script("data/jetstar.dmf", &V, &C);
    return 0;
}

static const dmf_mode *find_mode(const dmf_mode *m, int n, const char *name)
{
    for (int k = 0; k < n; k++)
        if (strcmp(m[k].name, name) == 0) return &m[k];
    fail_msg("no mode named %s", name);
    return NULL;
}

static int modes_of(dmf_linsys sys, dmf_mode *m)
{
    char err[256];
    dmf_linmodel lm;
    if (sys == DMF_FULL) {
        if (dmf_full_jacobian(&V, &C, &lm, err, sizeof err) != 0) fail_msg("%s", err);
    } else if (dmf_linear_matrix(&V, C.g, sys, &lm, err, sizeof err) != 0) {
        fail_msg("%s", err);
    }
    int n = dmf_modes(&lm, m, err, sizeof err);
    if (n < 0) fail_msg("%s", err);
    return n;
}

/* The script describes the vehicle of tables A.1 and A.2 (exact copies). */
static void test_script_is_appendix_a(void **state)
{
    (void)state;
    assert_true(V.m == 17329 && V.S == 50.40 && V.b == 16.38 && V.c == 3.33);
    assert_true(V.Ix == 161064 && V.Iy == 182479 && V.Iz == 330210 && V.Ixz == 6863);
    assert_true(dmf_vehicle_linear(&V)->u0 == 136.33 && dmf_vehicle_linear(&V)->theta0 == 0 && V.rho == 1.225);
    assert_int_equal(C.aero, test_aero_index("linear"));
    assert_true(C.uI == -dmf_vehicle_linear(&V)->u0); /* level flight: forward is -X body = -X inertial */
}

/* Section 3.3.1 prints lambda_SP = -0.7026 +- 2.4196i and lambda_PH =
 * -0.0043 +- 0.0773i.  Real and imaginary parts within 1 % each: the
 * thesis computed them from its table A.3, whose entries differ from the
 * formula values by up to 0.15 % (Mw), and rounds to 4 decimals (the
 * phugoid's real part to 1 %: -0.0043 is -0.00430 +- 0.00005). */
static void test_longitudinal_modes_vs_seed(void **state)
{
    (void)state;
    dmf_mode m[DMF_MAX_MODES];
    int n = modes_of(DMF_LONG, m);
    assert_int_equal(n, 2);
    const dmf_mode *sp = find_mode(m, n, "short-period"), *ph = find_mode(m, n, "phugoid");
    print_message("# short period %.6f %+.6fi, phugoid %.6f %+.6fi\n", creal(sp->lambda),
                  cimag(sp->lambda), creal(ph->lambda), cimag(ph->lambda));
    assert_rel(creal(sp->lambda), -0.7026, 0.01);
    assert_rel(cimag(sp->lambda), 2.4196, 0.01);
    assert_rel(creal(ph->lambda), -0.0043, 0.012); /* 1 % plus the last printed digit */
    assert_rel(cimag(ph->lambda), 0.0773, 0.01);
    /* The naming follows the physics: the short period is the fast pair. */
    assert_true(cabs(sp->lambda) > 10 * cabs(ph->lambda));
    /* figures of a mode: period 2 pi / Im, t_half ln 2 / |Re| */
    assert_close(ph->period, 2 * M_PI / cimag(ph->lambda), 1e-12 * ph->period);
    assert_close(ph->t_half, log(2) / fabs(creal(ph->lambda)), 1e-12 * ph->t_half);
}

/* Lateral: one oscillatory pair (dutch roll) and two real roots, the fast
 * one named roll-subsidence and the slow one spiral.  (Section 3.3.2 of the
 * seed names them the other way round: "rolling convergence -0.0367,
 * spiral -2.687"; the roll subsidence is the fast, heavily damped roll.) */
static void test_lateral_mode_names(void **state)
{
    (void)state;
    dmf_mode m[DMF_MAX_MODES];
    int n = modes_of(DMF_LAT, m);
    assert_int_equal(n, 3);
    const dmf_mode *dr = find_mode(m, n, "dutch-roll"), *rs = find_mode(m, n, "roll-subsidence"),
                   *sp = find_mode(m, n, "spiral");
    print_message("# dutch roll %.6f %+.6fi, roll %.6f, spiral %.6f\n", creal(dr->lambda),
                  cimag(dr->lambda), creal(rs->lambda), creal(sp->lambda));
    assert_true(cimag(dr->lambda) > 0);
    assert_true(cimag(rs->lambda) == 0 && cimag(sp->lambda) == 0);
    assert_true(creal(rs->lambda) < creal(sp->lambda) && creal(sp->lambda) < 0);
    assert_true(fabs(creal(rs->lambda)) > 10 * fabs(creal(sp->lambda)));
    /* The roll subsidence is mostly roll: |p| dominates its eigenvector
     * over |r| (lateral state order v, p, r, phi). */
    assert_true(cabs(rs->vec[1]) > cabs(rs->vec[2]));
}

/* The central-difference Jacobian of the full nonlinear model (body axes,
 * quaternion attitude, Z up) about the reference state has the modes of the
 * linear FM-axes models (Z down, Etkin's equations).  Any frame or sign
 * slip in the nonlinear model moves them by O(1).  Tolerance 1e-5 relative:
 * central differences with h = 1e-6 have truncation error ~h^2 and
 * roundoff ~eps/h ~ 1e-10 in A, far below it. */
static void test_full_jacobian_matches_linear(void **state)
{
    (void)state;
    dmf_mode lin[2 * DMF_MAX_MODES], full[DMF_MAX_MODES];
    int nl = modes_of(DMF_LONG, lin);
    nl += modes_of(DMF_LAT, lin + nl);
    int nf = modes_of(DMF_FULL, full);
    assert_int_equal(nf, nl); /* x, y, z, psi are neutral and dropped */
    for (int k = 0; k < nl; k++) {
        const dmf_mode *f = find_mode(full, nf, lin[k].name);
        double rel = cabs(f->lambda - lin[k].lambda) / cabs(lin[k].lambda);
        if (!(rel <= 1e-5))
            fail_msg("%s: full %.10g%+.10gi, linear %.10g%+.10gi (rel %.3g)", lin[k].name,
                     creal(f->lambda), cimag(f->lambda), creal(lin[k].lambda),
                     cimag(lin[k].lambda), rel);
    }
}

/* Table A.3 / A.4 against the standard dimensional formulas (Etkin), where
 * the table is right: within 0.5 %, the table's rounding and the small
 * differences of its inputs (its values run up to 0.15 % off, Mw, with the
 * same u0, rho, S, b, c).  The errata are asserted as ratios. */
static void test_derivatives_vs_tables(void **state)
{
    (void)state;
    double D[DMF_NDERIV], Dc[DMF_NDERIV];
    dmf_derivatives(&V, C.g, D, Dc);
    for (int i = 0; i < DMF_NDERIV; i++) assert_true(D[i] == Dc[i]); /* no overrides in the script */
    static const struct { int id; double table; } ok[] = {
        {DMF_D_Xu, -210.4213}, {DMF_D_Xw, 378.7584}, {DMF_D_Zu, -2494},
        {DMF_D_Zq, -2599.8}, {DMF_D_Zwdot, -6.5118}, {DMF_D_Mu, -392.56},
        {DMF_D_Mw, -8421.1}, {DMF_D_Mq, -19150}, {DMF_D_Mwdot, -47.9661},
        {DMF_D_Yv, -2945.9}, {DMF_D_Lv, -5515.7}, {DMF_D_Nv, 8273.6},
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        double rel = fabs(D[ok[i].id] - ok[i].table) / fabs(ok[i].table);
        if (!(rel <= 0.005))
            fail_msg("%s = %.6g, table %.6g (%.2g %%)", dmf_deriv_dim_name(ok[i].id), D[ok[i].id],
                     ok[i].table, 100 * rel);
    }
    assert_true(D[DMF_D_Xq] == 0 && D[DMF_D_Xwdot] == 0);
    /* Zu = -2 m g / u0 at theta0 = 0 with Czu = 0 (the weight term alone). */
    assert_rel(D[DMF_D_Zu], -2 * V.m * C.g / dmf_vehicle_linear(&V)->u0, 1e-14);
    /* Errata: table Zw = -2188.4 is 1/10 of rho u0 S Czw / 2 = -21884. */
    assert_rel(-2188.4 / D[DMF_D_Zw], 0.1, 0.005);
    /* Errata: table Lp, Lr, Np, Nr are twice rho u0 b^2 S C / 4. */
    static const struct { int id; double table; } twice[] = {
        {DMF_D_Lp, -413420}, {DMF_D_Lr, 67773}, {DMF_D_Np, -90364}, {DMF_D_Nr, -180730},
    };
    for (size_t i = 0; i < 4; i++) assert_rel(twice[i].table / D[twice[i].id], 2, 0.005);
}

/* The trimmed reference condition is an equilibrium of the nonlinear
 * model: X0 = m g sin(theta0) and Z0 = -m g cos(theta0) balance the weight,
 * so 100 s of flight leave velocity, rates and attitude unchanged (to
 * roundoff: 1e-12 relative), level and climbing at theta0 = 0.1 rad. */
static void test_trim_is_equilibrium(void **state)
{
    (void)state;
    static const double thetas[] = {0, 0.1};
    for (int j = 0; j < 2; j++) {
        dmf_vehicle v = V;
        dmf_case c = C;
        dmf_vehicle_linear(&v)->theta0 = thetas[j];
        double U[DMF_NSTATE];
        dmf_reference_state(&v, U);
        c.uI = U[DMF_U]; c.vI = U[DMF_V]; c.wI = U[DMF_W];
        c.theta = dmf_vehicle_linear(&v)->theta0;
        dmf_sim *sim = test_sim(&v, &c, 0);
        test_advance(sim, lround(100 / c.dt));
        for (int i = DMF_U; i <= DMF_W; i++) assert_close(sim->now.U[i], U[i], 1e-12 * dmf_vehicle_linear(&v)->u0);
        for (int i = DMF_P; i <= DMF_R; i++) assert_close(sim->now.U[i], 0, 1e-15);
        for (int i = DMF_Q1; i <= DMF_Q4; i++) assert_close(sim->now.U[i], U[i], 1e-14);
        /* and the path is the straight line x = uI t, z = init.z + wI t */
        assert_close(sim->now.U[DMF_Z] - c.z, U[DMF_W] * sim->now.t, 1e-9 * dmf_vehicle_linear(&v)->u0 * sim->now.t);
        dmf_sim_free(sim);
    }
}

/* Nonlinear run vs the linear solution after excitation of the phugoid
 * (section 3.3.1, figure 3.7): ab2, dt = 1e-3, 300 s. */
static double phugoid_eps_u(double amplitude, double *eps_theta)
{
    dmf_mode m[DMF_MAX_MODES];
    int n = modes_of(DMF_LONG, m);
    const dmf_mode *ph = find_mode(m, n, "phugoid");
    dmf_case c = C;
    char err[256];
    c.stepper = test_stepper_index("ab2");
    c.dt = 1e-3;
    if (dmf_excite(&V, ph, DMF_LONG, amplitude, &c, err, sizeof err) != 0) fail_msg("%s", err);
    dmf_sim *sim = test_sim(&V, &c, 1);
    /* dmf_excite's scaling: the largest of |du|/u0, |w|/u0, |dtheta| of the
     * initial perturbation is the amplitude (to roundoff of the Euler-angle
     * and frame conversions, 1e-12). */
    double x0[DMF_LIN_N];
    dmf_perturbation(&V, sim->now.U, DMF_LONG, x0);
    double big = fmax(fmax(fabs(x0[0]) / dmf_vehicle_linear(&V)->u0, fabs(x0[1]) / dmf_vehicle_linear(&V)->u0), fabs(x0[3]));
    assert_close(big, amplitude, 1e-12);
    test_advance(sim, lround(300 / c.dt));
    double e[DMF_LIN_N], t_at[DMF_LIN_N];
    if (dmf_compare_linear(sim, c.g, DMF_LONG, e, t_at, NULL, err, sizeof err) != 0) fail_msg("%s", err);
    dmf_sim_free(sim);
    *eps_theta = e[3];
    return e[0];
}

/* eps_u = max |u_nonlinear - u_linear| / u0 is of order 1e-4 for an
 * amplitude of 0.01 (figure 3.7): 1e-6 < eps_u < 5e-4.  The difference is
 * the nonlinear terms, so it scales as amplitude^2: halving the amplitude
 * divides eps_u by 4 (+- 0.5).  The integration error of ab2 cannot spoil
 * the ratio: its phase lag 5/12 w^3 dt^2 t = 6e-8 rad for the phugoid
 * (w = 0.077 rad/s, 300 s) is ~6e-10 in u/u0 at amplitude 0.01.
 * eps_theta is normalized by the linear amplitude, so it halves. */
static void test_phugoid_nonlinear_vs_linear(void **state)
{
    (void)state;
    double th1, th2;
    double e1 = phugoid_eps_u(0.01, &th1), e2 = phugoid_eps_u(0.005, &th2);
    print_message("# phugoid eps_u: %.4g (amplitude 0.01), %.4g (0.005), ratio %.4f; "
                  "eps_theta ratio %.4f\n", e1, e2, e1 / e2, th1 / th2);
    assert_true(e1 > 1e-6 && e1 < 5e-4);
    assert_close(e1 / e2, 4, 0.5);
    assert_close(th1 / th2, 2, 0.25);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_script_is_appendix_a),
        cmocka_unit_test(test_longitudinal_modes_vs_seed),
        cmocka_unit_test(test_lateral_mode_names),
        cmocka_unit_test(test_full_jacobian_matches_linear),
        cmocka_unit_test(test_derivatives_vs_tables),
        cmocka_unit_test(test_trim_is_equilibrium),
        cmocka_unit_test(test_phugoid_nonlinear_vs_linear),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
