/* test_inputs.c - control inputs and their schedules.
 *  - each schedule's values at chosen times, its exact text, bad words;
 *  - option 1, an elevator step: the final state of a long run equals the
 *    linear model's steady response -A^-1 B de to 1 %, with B computed here
 *    from the derivatives (E b = [Xde Zde Mde 0]) and equal to the
 *    library's; the early response equals `compare linear` with inputs;
 *  - option 1, a 1-cos gust: the linear model with the gust as input and
 *    the nonlinear run agree to the small-perturbation order (the error
 *    grows as the square of the gust's amplitude);
 *  - refusals: a control the aero model lacks, a schedule the case cannot fly. */
#include "testutil.h"
#include "dmf/analysis.h"
#include "dmf/inputs.h"
#include "dmf/model.h"
#include "dmf/vars.h"

#define DEG (M_PI / 180)

static dmf_schedule parse(int input, const char *text)
{
    dmf_schedule s;
    char err[256];
    if (dmf_schedule_parse(input, text, &s, err, sizeof err) != 0) fail_msg("%s: %s", text, err);
    return s;
}

static void test_schedule_values(void **state)
{
    (void)state;
    dmf_schedule s = parse(DMF_IN_de, "step 1 2");
    assert_true(dmf_schedule_value(&s, 0.999) == 0 && dmf_schedule_value(&s, 1) == 2);
    s = parse(DMF_IN_de, "ramp 1 3 4");
    assert_true(dmf_schedule_value(&s, 1) == 0 && dmf_schedule_value(&s, 2) == 2 && dmf_schedule_value(&s, 5) == 4);
    s = parse(DMF_IN_de, "doublet 1 0.5 3");
    assert_true(dmf_schedule_value(&s, 0.9) == 0 && dmf_schedule_value(&s, 1.2) == 3 &&
                dmf_schedule_value(&s, 1.7) == -3 && dmf_schedule_value(&s, 2) == 0);
    s = parse(DMF_IN_de, "3211 0 1 1");
    double want[8] = {1, 1, 1, -1, -1, 1, -1, 0}; /* at t = 0.5, 1.5, ... 7.5 */
    for (int k = 0; k < 8; k++) assert_true(dmf_schedule_value(&s, k + 0.5) == want[k]);
    s = parse(DMF_IN_thrust, "sine 2 0.25 1");
    assert_true(dmf_schedule_value(&s, 0.5) == 0);
    assert_close(dmf_schedule_value(&s, 2), 2, 1e-15);
    s = parse(DMF_IN_thrust, "table 0 0 1 2 3 1");
    assert_close(dmf_schedule_value(&s, 0.5), 1, 0);
    assert_close(dmf_schedule_value(&s, 2), 1.5, 1e-15);
    assert_true(dmf_schedule_value(&s, -1) == 0 && dmf_schedule_value(&s, 9) == 1); /* ends held */
    /* The text reads back as the same schedule; units are converted. */
    char *words[] = {"doublet", "500ms", "0.25", "0.01rad"};
    char err[256], text[DMF_TEXT_MAX];
    assert_int_equal(dmf_schedule_parse_words(DMF_IN_de, 4, words, &s, err, sizeof err), 0);
    assert_close(s.a[0], 0.5, 1e-15);
    assert_close(s.a[2], 0.01 / DEG, 1e-12);
    assert_int_equal(dmf_schedule_format(&s, text, sizeof text), 0);
    dmf_schedule back = parse(DMF_IN_de, text);
    assert_memory_equal(&back, &s, sizeof s);
    /* Bad words: one line each. */
    const char *bad[] = {"step 1", "ramp 2 1 3", "doublet 0 0 1", "table 0 1 0 2", "table 1", "jump 1 2",
                         "step 1 2deg" /* a stored text takes plain numbers */};
    for (int i = 0; i < DMF_COUNT(bad); i++) {
        err[0] = 0;
        assert_int_equal(dmf_schedule_parse(-1, bad[i], &s, err, sizeof err), -1);
        assert_true(err[0] && !strchr(err, '\n'));
    }
    /* `set input.de` refuses what the schedule cannot be. */
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "v");
    dmf_case_defaults(&c, "c");
    dmf_settings st;
    dmf_settings_defaults(&st);
    dmf_param_target t = {&v, &c, &st};
    assert_int_equal(dmf_param_set(dmf_param_find("input.de"), t, "step x 1", err, sizeof err), -1);
    assert_string_equal(c.input[DMF_IN_de], "off");
}

/* The Jetstar of appendix A with elevator derivatives and a phugoid damped
 * by a larger Xu (its own takes minutes to settle), flown with rk4. */
static void damped_jetstar(dmf_vehicle *v, dmf_case *c)
{
    test_load_script("data/jetstar.dmf", v, c);
    char xu[64];
    snprintf(xu, sizeof xu, "%.17g", -0.16 * v->m);
    test_set(v, c, "Xu", xu);
    test_set(v, c, "Cxde", "0.02");
    test_set(v, c, "Czde", "-0.4");
    test_set(v, c, "Cmde", "-1.1");
    test_set(v, c, "stepper", "rk4");
    test_set(v, c, "dt", "0.01");
}

/* Solve the 4 x 4 system M y = b (Gaussian elimination, partial pivoting). */
static void solve4(double M[4][4], double *b)
{
    for (int k = 0; k < 4; k++) {
        int p = k;
        for (int i = k + 1; i < 4; i++) if (fabs(M[i][k]) > fabs(M[p][k])) p = i;
        for (int j = 0; j < 4; j++) { double t = M[k][j]; M[k][j] = M[p][j]; M[p][j] = t; }
        double t = b[k]; b[k] = b[p]; b[p] = t;
        for (int i = k + 1; i < 4; i++) {
            double f = M[i][k] / M[k][k];
            for (int j = k; j < 4; j++) M[i][j] -= f * M[k][j];
            b[i] -= f * b[k];
        }
    }
    for (int k = 3; k >= 0; k--) {
        for (int j = k + 1; j < 4; j++) b[k] -= M[k][j] * b[j];
        b[k] /= M[k][k];
    }
}

static void test_elevator_step_steady_state(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    damped_jetstar(&v, &c);
    const double de = 0.005 * DEG; /* the response is 2 % off linear at 0.02 deg (du/u0 = 0.9 %) */
    test_set(&v, &c, "input.de", "step 1 0.005");
    /* B of de, from the derivatives: E b = [Xde, Zde, Mde, 0]. */
    double D[DMF_NDERIV];
    dmf_derivatives(&v, c.g, D, NULL);
    double E[4][4] = {{v.m, -D[DMF_D_Xwdot], 0, 0}, {0, v.m - D[DMF_D_Zwdot], 0, 0},
                      {0, -D[DMF_D_Mwdot], v.Iy, 0}, {0, 0, 0, 1}};
    double b[4] = {D[DMF_D_Xde], D[DMF_D_Zde], D[DMF_D_Mde], 0};
    solve4(E, b);
    dmf_linmodel lm;
    char err[256];
    assert_int_equal(dmf_linear_matrix(&v, c.g, DMF_LONG, &lm, err, sizeof err), 0);
    assert_int_equal(lm.nin, 4);
    for (int i = 0; i < 4; i++) assert_close(lm.B[i * 4 + 0], b[i], 1e-12 * (fabs(b[i]) + 1e-9));
    assert_close(lm.B[0 * 4 + 1], 1 / v.m, 1e-15); /* thrust: du' = T / m */
    /* x_ss = -A^-1 b de */
    double A[4][4], xss[4];
    for (int i = 0; i < 4; i++) {
        xss[i] = -b[i] * de;
        for (int j = 0; j < 4; j++) A[i][j] = lm.A[i * 4 + j];
    }
    solve4(A, xss);
    assert_true(fabs(xss[0]) > 0.1 && fabs(xss[3]) > 1e-4); /* a response worth checking */

    dmf_sim *sim = test_sim(&v, &c, 100);
    test_advance(sim, 20000); /* 200 s: the phugoid (two real roots, t_half 7 and 12 s) has settled */
    double x[4];
    dmf_perturbation(&v, sim->now.U, DMF_LONG, x);
    assert_rel(x[0], xss[0], 0.01);
    assert_rel(x[1], xss[1], 0.01);
    assert_close(x[2], 0, 1e-3 * fabs(xss[3]));
    assert_rel(x[3], xss[3], 0.01);
    dmf_sim_free(sim);

    /* The early response: `compare linear` with the step as input. */
    sim = test_sim(&v, &c, 1);
    test_advance(sim, 500);
    double max_err[4], t_at[4];
    assert_int_equal(dmf_compare_linear(sim, c.g, DMF_LONG, max_err, t_at, NULL, err, sizeof err), 0);
    for (int i = 0; i < 4; i++)
        if (!(max_err[i] < 2e-3)) fail_msg("compare linear, %s: %g", dmf_linsys_vars(DMF_LONG)[i], max_err[i]);
    dmf_sim_free(sim);
}

/* Largest errors of `compare linear` after a 1-cos gust of amplitude w0. */
static void gust_errors(double w0, double *err_out)
{
    dmf_vehicle v;
    dmf_case c;
    damped_jetstar(&v, &c);
    char amp[32];
    snprintf(amp, sizeof amp, "%g", w0);
    test_set(&v, &c, "gust.model", "1-cos");
    test_set(&v, &c, "gust.w0", amp);
    test_set(&v, &c, "gust.length", "300");
    test_set(&v, &c, "gust.start", "1");
    dmf_sim *sim = test_sim(&v, &c, 1);
    test_advance(sim, 1000);
    double t_at[4];
    char err[256];
    assert_int_equal(dmf_compare_linear(sim, c.g, DMF_LONG, err_out, t_at, NULL, err, sizeof err), 0);
    /* The gust was met: the angle of attack moved by about w0 / u0. */
    double var[DMF_NVARS], amax = 0;
    for (size_t k = 0; k < sim->trace.n; k++) {
        dmf_vars_eval(&sim->trace.s[k], &sim->vehicle, var);
        amax = fmax(amax, fabs(var[DMF_VAR_wzI]));
    }
    assert_close(amax, w0, 1e-3 * w0);
    dmf_sim_free(sim);
}

static void test_gust_linear_vs_nonlinear(void **state)
{
    (void)state;
    double e1[4], e2[4];
    gust_errors(1, e1); /* w0 / u0 = 0.0073 */
    gust_errors(2, e2);
    for (int i = 0; i < 4; i++) {
        if (!(e1[i] < 0.01)) fail_msg("%s: %g", dmf_linsys_vars(DMF_LONG)[i], e1[i]);
    }
    /* Second order: du and w (normalized by u0) grow as w0^2; the rates and
     * angles (normalized by their own linear maximum) as w0. */
    assert_true(e2[0] / e1[0] > 3.5 && e2[0] / e1[0] < 4.5);
    assert_true(e2[1] / e1[1] > 3.5 && e2[1] / e1[1] < 4.5);
    assert_true(e2[2] / e1[2] > 1.7 && e2[2] / e1[2] < 2.3);
}

static void test_refusals(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    char err[256];
    test_set(&v, &c, "aero", "uvlm");
    test_set(&v, &c, "input.da", "step 1 2");
    dmf_sim *sim = dmf_sim_create(&v, &c, (dmf_recording){1, 0}, err, sizeof err);
    assert_null(sim);
    assert_non_null(strstr(err, "no aileron or rudder"));
    test_set(&v, &c, "input.da", "off");
    test_set(&v, &c, "aero", "linear");
    test_set(&v, &c, "input.flap.f", "step 1 2");
    assert_null(dmf_sim_create(&v, &c, (dmf_recording){1, 0}, err, sizeof err));
    assert_non_null(strstr(err, "no flapping wing"));
    test_set(&v, &c, "input.flap.f", "off");
    test_set(&v, &c, "gust.model", "sharp");
    test_set(&v, &c, "init.uI", "0");
    assert_null(dmf_sim_create(&v, &c, (dmf_recording){1, 0}, err, sizeof err));
    assert_non_null(strstr(err, "initial velocity is zero"));
}

/* Thrust along the forward axis, for any model: a body with no aerodynamics
 * accelerates forward at T / m. */
static void test_thrust(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_vehicle_defaults(&v, "box");
    dmf_case_defaults(&c, "push");
    test_set(&v, &c, "m", "2");
    test_set(&v, &c, "g", "0");
    test_set(&v, &c, "init.theta", "30");
    test_set(&v, &c, "thrust", "4");
    dmf_sim *sim = test_sim(&v, &c, 0);
    test_advance(sim, 1000); /* 1 s */
    /* Forward is -X body: pitched up 30 deg, (-cos 30, 0, sin 30) inertial, 2 m/s^2. */
    assert_close(sim->now.U[DMF_U], -2 * cos(30 * DEG), 1e-9);
    assert_close(sim->now.U[DMF_W], 2 * sin(30 * DEG), 1e-9);
    double var[DMF_NVARS];
    assert_int_equal(dmf_sim_current_loads(sim), 0);
    dmf_vars_eval(&sim->now, &sim->vehicle, var);
    assert_true(var[DMF_VAR_thrust] == 4 && var[DMF_VAR_FxI] == 0); /* no aerodynamic load */
    dmf_sim_free(sim);
}

/* Option 2's elevator is its tail: de adds to tail.incidence, so the
 * loads of a captive drone in level flight change by the tail's lift
 * q S_t CLa_t de (up, +Z body) and its moment about the CG, -tail.dist
 * times that (nose down for de > 0). */
static void test_uvlm_elevator(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_set(&v, &c, "aero", "uvlm");
    test_set(&v, &c, "motion", "captive");
    double F[2], M[2];
    for (int k = 0; k < 2; k++) {
        test_set(&v, &c, "de", k ? "2" : "0");
        dmf_sim *sim = test_sim(&v, &c, 1);
        assert_int_equal(dmf_sim_current_loads(sim), 0);
        F[k] = sim->now.loads.force_I.z;
        M[k] = sim->now.loads.moment_B.y;
        dmf_sim_free(sim);
    }
    dmf_param_target t = {&v, &c, NULL};
    double St = dmf_param_get_si(dmf_param_find("tail.S"), t), CLa = dmf_param_get_si(dmf_param_find("tail.CLa"), t);
    double dist = dmf_param_get_si(dmf_param_find("tail.dist"), t), U = fabs(c.uI);
    double dL = 0.5 * v.rho * U * U * St * CLa * 2 * DEG;
    assert_true(dL > 0.1);
    assert_close(F[1] - F[0], dL, 1e-9 * dL);
    assert_close(M[1] - M[0], -dist * dL, 1e-9 * dist * dL);
}

/* The largest second difference of the wing's heave (m) and pitch (rad)
 * over steps of a captive flapping drone (a coarse lattice: the motion is
 * what is checked) whose flap.f steps from 5 to 13 Hz at 0.025 s, an
 * eighth of a period (heave and pitch both move there): a jump of the
 * velocity v shows as v dt there. */
static void flap_step_run(const char *settle, double *d2h, double *d2th, dmf_sim **keep)
{
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_set(&v, &c, "aero", "uvlm");
    test_set(&v, &c, "motion", "captive");
    test_set(&v, &c, "flap.f", "5");
    test_set(&v, &c, "flap.h0", "0.02");
    test_set(&v, &c, "flap.theta0", "5");
    test_set(&v, &c, "flap.phase", "90");
    test_set(&v, &c, "flap.settle", settle);
    test_set(&v, &c, "wing.nx", "2");
    test_set(&v, &c, "wing.ny", "6");
    test_set(&v, &c, "uvlm.nc", "1");
    test_set(&v, &c, "dt", "0.0001");
    test_set(&v, &c, "input.flap.f", "step 0.025 8");
    dmf_sim *sim = test_sim(&v, &c, 1);
    test_advance(sim, 500); /* 0.05 s */
    int ih = dmf_var_find("heave"), ith = dmf_var_find("wpitch");
    double var[DMF_NVARS], h[3] = {0}, th[3] = {0};
    *d2h = *d2th = 0;
    for (size_t k = 0; k < sim->trace.n; k++) {
        dmf_vars_eval(&sim->trace.s[k], &sim->vehicle, var);
        h[0] = h[1]; h[1] = h[2]; h[2] = var[ih];
        th[0] = th[1]; th[1] = th[2]; th[2] = var[ith] * DEG;
        if (k >= 2) {
            *d2h = fmax(*d2h, fabs(h[2] - 2 * h[1] + h[0]));
            *d2th = fmax(*d2th, fabs(th[2] - 2 * th[1] + th[0]));
        }
    }
    if (keep) *keep = sim;
    else dmf_sim_free(sim);
}

static void test_flap_frequency_step(void **state)
{
    (void)state;
    double d2h, d2th, jump_h, jump_th;
    dmf_sim *a, *b;
    flap_step_run("0.02", &d2h, &d2th, &a);
    flap_step_run("0", &jump_h, &jump_th, NULL);
    /* At once, the velocity jumps by h0 (2 pi 8 Hz) cos(pi/4) = 0.7 m/s
     * over one step (the phase is integrated by the trapezoid rule): 3.5e-5
     * m in a second difference at dt = 1e-4 s (the pitch rate by 3.1 rad/s,
     * 1.5e-4 rad).  Settled over 0.02 s the wing moves smoothly: the second
     * differences stay those of the flapping itself at 13 Hz, h0 w^2 dt^2 =
     * 1.3e-6 m, and of the settling's acceleration, about 9e-7 m. */
    assert_true(jump_h > 2e-5 && jump_th > 1e-4);
    assert_true(d2h < 0.1 * jump_h && d2th < 0.1 * jump_th);
    /* The frequency did change: 13 Hz applied at the end. */
    double var[DMF_NVARS];
    dmf_vars_eval(&a->trace.s[a->trace.n - 1], &a->vehicle, var);
    assert_close(var[dmf_var_find("flap_f")], 13, 0);
    /* A run through the change is the same bit for bit. */
    flap_step_run("0.02", &d2h, &d2th, &b);
    assert_int_equal(a->trace.n, b->trace.n);
    assert_memory_equal(a->trace.s, b->trace.s, sizeof *a->trace.s * a->trace.n);
    dmf_sim_free(a);
    dmf_sim_free(b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_schedule_values),
        cmocka_unit_test(test_elevator_step_steady_state),
        cmocka_unit_test(test_gust_linear_vs_nonlinear),
        cmocka_unit_test(test_refusals),
        cmocka_unit_test(test_thrust),
        cmocka_unit_test(test_flap_frequency_step),
        cmocka_unit_test(test_uvlm_elevator),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
