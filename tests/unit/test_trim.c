/* test_trim.c - trim (src/analysis/trim.c): the steady flight of option 1
 * and option 2 holds when flown, the JetStar's trim is its reference
 * condition, the periodic flight of a flapping wing repeats cycle after
 * cycle, and a trim that cannot exist fails with the case unchanged. */
#include "testutil.h"
#include "dmf/trim.h"
#include "dmf/vars.h"

/* The variables `print` shows, of the sim's current state. */
static void flight(dmf_sim *sim, double *alpha, double *vT, double *gamma)
{
    double o[DMF_NVARS];
    if (dmf_sim_current_loads(sim) != 0) fail_msg("%s", sim->err);
    dmf_vars_eval(&sim->now, &sim->vehicle, o);
    *alpha = o[DMF_VAR_alpha];
    *vT = o[DMF_VAR_vT];
    *gamma = o[DMF_VAR_gamma];
}

/* The vehicle and case of the drone or the JetStar, with a case script
 * applied after it (NULL: none), trimmed. */
static void trim_script(const char *vehicle, const char *cas, dmf_vehicle *v, dmf_case *c,
                        dmf_trim_result *r)
{
    char err[512];
    dmf_trim_request rq = {DMF_TRIM_GLIDE, 0, 0};
    test_load_script(vehicle, v, c);
    if (cas) test_apply_script(cas, v, c);
    if (dmf_trim(v, c, &rq, r, err, sizeof err) != 0) fail_msg("%s", err);
}

/* Fly T seconds from the trim; the drift of alpha, gamma (deg) and vT (relative). */
static void drift(const dmf_trim_result *r, double T, double *dalpha, double *dvT, double *dgamma)
{
    dmf_sim *sim = test_sim(&r->vehicle, &r->cas, 0);
    double a0, v0, g0, a1, v1, g1;
    flight(sim, &a0, &v0, &g0);
    test_advance(sim, (long)ceil(T / r->cas.dt));
    flight(sim, &a1, &v1, &g1);
    dmf_sim_free(sim);
    *dalpha = fabs(a1 - a0);
    *dvT = fabs(v1 / v0 - 1);
    *dgamma = fabs(g1 - g0);
}

/* Option 1, the drone: a 20-s run from the trim changes alpha and gamma by
 * less than 1e-6 deg and vT by less than 1e-6 (the bar); the trim
 * reports what `print` shows at t = 0. */
static void test_drone_option1_holds(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_trim_result r;
    trim_script("data/drone.dmf", NULL, &v, &c, &r);
    assert_false(r.periodic);
    dmf_sim *sim = test_sim(&r.vehicle, &r.cas, 0);
    double a, vT, g;
    flight(sim, &a, &vT, &g);
    dmf_sim_free(sim);
    assert_close(a, r.alpha * 180 / M_PI, 1e-12);
    assert_close(g, r.gamma * 180 / M_PI, 1e-12);
    assert_rel(vT, r.vT, 1e-14);
    /* Gliding: drag CDconst q S balances m g sin(-gamma) along the path. */
    assert_true(r.gamma < 0);
    double da, dv, dg;
    drift(&r, 20, &da, &dv, &dg);
    assert_true(da < 1e-6);
    assert_true(dv < 1e-6);
    assert_true(dg < 1e-6);
    for (int i = 0; i < r.neq; i++) assert_true(fabs(r.residual[i]) < 1e-10);
}

/* The JetStar's linear model is about its reference condition, where X0
 * and Z0 balance the weight: its trim is that condition exactly. */
static void test_jetstar_reference(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_trim_result r;
    trim_script("data/jetstar.dmf", NULL, &v, &c, &r);
    const dmf_linear_config *L = dmf_vehicle_linear(&v);
    assert_rel(r.vT, L->u0, 1e-12);
    assert_close(r.alpha, 0, 1e-12);
    assert_close(r.theta, L->theta0, 1e-12);
    assert_close(r.gamma, L->theta0, 1e-12);
}

/* Option 2, the thesis' case 3 (scripts/thesis/case3.dmf): the prerolled
 * wake of steady flight at the case's dt makes the trim a fixed point of
 * the coupled simulation, so a run from it stays put.  (That it is the
 * stationary flight a long simulation settles in is the same statement for
 * a stable vehicle; the 150-s simulation's values are in test_trim.sh.) */
static void test_case3_option2_holds(void **state)
{
    (void)state;
    /* In double the trim holds to its own precision; with the default mixed
     * kernel the loads carry its 1e-8 (test_uvlm_precision.c), which moves
     * gamma by about 1e-7 deg in 2 s: still a tenth of the 1e-6. */
    const char *precisions[] = {"double", "mixed"};
    const double gamma_bar[] = {1e-7, 1e-6};
    for (int k = 0; k < 2; k++) {
        dmf_vehicle v;
        dmf_case c;
        dmf_trim_result r;
        char err[512];
        dmf_trim_request rq = {DMF_TRIM_GLIDE, 0, 0};
        test_load_script("data/drone.dmf", &v, &c);
        test_apply_script("scripts/thesis/case3.dmf", &v, &c);
        dmf_param_target t = {&v, &c, NULL};
        assert_int_equal(dmf_param_set(dmf_param_find("uvlm.precision"), t, precisions[k], err, sizeof err), 0);
        if (dmf_trim(&v, &c, &rq, &r, err, sizeof err) != 0) fail_msg("%s", err);
        assert_false(r.periodic);
        double da, dv, dg;
        drift(&r, 2, &da, &dv, &dg);
        print_message("%s: drift over 2 s: alpha %.3g deg, vT %.3g, gamma %.3g deg\n", precisions[k], da,
                      dv, dg);
        assert_true(da < 1e-7);
        assert_true(dv < 1e-8);
        assert_true(dg < gamma_bar[k]);
        for (int i = 0; i < r.neq; i++) assert_true(fabs(r.residual[i]) < 1e-8);
    }
}

/* trim vT frees the elevator: the tail incidence that holds 16 m/s, and
 * the flight holds (the case and vehicle of the result, not the input). */
static void test_speed_frees_the_tail(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_apply_script("scripts/thesis/case3.dmf", &v, &c);
    dmf_trim_request rq = {DMF_TRIM_SPEED, 16, 0};
    dmf_trim_result r;
    char err[512];
    if (dmf_trim(&v, &c, &rq, &r, err, sizeof err) != 0) fail_msg("%s", err);
    assert_rel(r.vT, 16, 1e-14);
    assert_non_null(r.control);
    assert_string_equal(r.control->name, "tail.incidence");
    dmf_param_target t = {&r.vehicle, &r.cas, NULL}, t0 = {&v, &c, NULL};
    assert_close(dmf_param_get_si(r.control, t), r.control_value, 0);
    /* Faster than the 14.7 m/s of -2.58 deg: less lift wanted, the nose goes down. */
    assert_true(r.control_value > dmf_param_get_si(r.control, t0));
    double da, dv, dg;
    drift(&r, 1, &da, &dv, &dg);
    assert_true(da < 1e-7);
    assert_true(dv < 1e-8);
}

/* The body state (uB, wB, q, theta) of state U. */
static void body_state(const double *U, double x[4])
{
    quat Q = dmf_quat_normalize(dmf_state_quat(U));
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 vB = m3_mul_v(&R, dmf_state_vel(U));
    double phi, psi;
    dmf_quat_to_euler(Q, &phi, &x[3], &psi);
    x[0] = vB.x;
    x[1] = vB.z;
    x[2] = U[DMF_Q];
}

/* The body state (uB, wB, q, theta) of the trace at time t, linearly
 * interpolated between the recorded steps around it (every step is
 * recorded: the error is dt^2/8 of the second derivative, below 1e-8 of
 * each here), and the largest |q| recorded. */
static void body_at(const dmf_trace *tr, double t, double x[4], double *qmax)
{
    size_t i = 0;
    *qmax = 0;
    for (size_t k = 0; k < tr->n; k++) *qmax = fmax(*qmax, fabs(tr->s[k].U[DMF_Q]));
    while (i + 2 < tr->n && tr->s[i + 1].t <= t) i++;
    const double *a = tr->s[i].U, *b = tr->s[i + 1].U;
    double w = (t - tr->s[i].t) / (tr->s[i + 1].t - tr->s[i].t), U[DMF_NSTATE];
    assert_true(w >= 0 && w <= 1);
    for (int j = 0; j < DMF_NSTATE; j++) U[j] = a[j] + w * (b[j] - a[j]);
    body_state(U, x);
}

/* The flapping case of the thesis' chapter 4 (scripts/thesis/case5.dmf:
 * h0/c = 0.5, f = 0.25 Hz): after trim, the body state at the start of each
 * of the next two cycles of a run repeats the trimmed one to the issue's
 * 1e-4 (velocity relative to vT, q relative to its largest value in the
 * cycles) and 1e-4 deg in theta.  The first cycle starts on the prerolled
 * wake, the second on the periodic one; they differ by the prerolled
 * wake's start error (1.2e-4 deg in theta when the trim gave the first
 * back exactly), which the trim splits between the two (dymoflaps(1),
 * Periodic trim). */
static void test_flapping_periodic(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    dmf_trim_result r;
    trim_script("data/drone.dmf", "scripts/thesis/case5.dmf", &v, &c, &r);
    assert_true(r.periodic);
    assert_close(r.period, 4, 1e-12);
    dmf_sim *sim = test_sim(&r.vehicle, &r.cas, 1);
    test_advance(sim, (long)ceil(2 * r.period / r.cas.dt) + 1);
    for (int k = 1; k <= 2; k++) {
        double x[4], qmax;
        body_at(&sim->trace, k * r.period, x, &qmax);
        print_message("cycle %d: duB/vT %.3g, dwB/vT %.3g, dq/qmax %.3g, dtheta %.3g deg\n", k,
                      (x[0] - r.x[0]) / r.vT, (x[1] - r.x[1]) / r.vT, (x[2] - r.x[2]) / qmax,
                      (x[3] - r.x[3]) * 180 / M_PI);
        assert_true(fabs(x[0] - r.x[0]) < 1e-4 * r.vT);
        assert_true(fabs(x[1] - r.x[1]) < 1e-4 * r.vT);
        assert_true(qmax > 0);
        assert_true(fabs(x[2] - r.x[2]) < 1e-4 * qmax);
        assert_true(fabs(x[3] - r.x[3]) * 180 / M_PI < 1e-4);
    }
    dmf_sim_free(sim);
    /* The cycle means lie between the extremes of the cycle. */
    assert_true(r.mean_vT > 0.9 * r.vT && r.mean_vT < 1.1 * r.vT);
}

/* dmf_trim_sim: the run at a cycle start (for `modes trim`): after one
 * period it stands within a step past T, and the state at T exactly is the
 * one-period map's (dmf_trim_cycle_map: the first cycle start of a run from
 * the trim, which returns to the trim only to half the prerolled wake's
 * start error).  A coarse flapping case (dt 0.002 s, f = 1 Hz) to be quick. */
static void test_trim_sim_at_cycle_start(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    test_apply_script("scripts/thesis/case5.dmf", &v, &c);
    c.dt = 0.002;
    char err[512];
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {&v, &c, &s};
    if (dmf_param_set(dmf_param_find("flap.f"), t, "1", err, sizeof err) != 0) fail_msg("%s", err);
    dmf_trim_request rq = {DMF_TRIM_GLIDE, 0, 0};
    dmf_trim_result r;
    if (dmf_trim(&v, &c, &rq, &r, err, sizeof err) != 0) fail_msg("%s", err);
    assert_true(r.periodic);
    assert_close(r.period, 1, 1e-15);
    double U[DMF_NSTATE];
    dmf_sim *sim = dmf_trim_sim(&r, 1, U, err, sizeof err);
    if (!sim) fail_msg("%s", err);
    assert_true(sim->now.t >= r.period && sim->now.t < r.period + r.cas.dt);
    double x[4], map[2][DMF_TRIM_NX];
    body_state(U, x);
    if (dmf_trim_cycle_map(&r.vehicle, &r.cas, r.period, 1, map, NULL, err, sizeof err) != 0)
        fail_msg("%s", err);
    for (int i = 0; i < 2; i++) assert_close(x[i], map[1][i], 1e-9 * r.vT);
    assert_close(x[2], map[1][2], 1e-9);
    assert_close(x[3], map[1][3], 1e-9);
    dmf_sim_free(sim);
    sim = dmf_trim_sim(&r, 0, U, err, sizeof err);
    if (!sim) fail_msg("%s", err);
    assert_true(sim->now.t == 0);
    dmf_sim_free(sim);
}

/* Failures leave the vehicle and the case as they were (dmf_trim writes
 * only its result) and say why. */
static void test_impossible(void **state)
{
    (void)state;
    dmf_vehicle v;
    dmf_case c;
    test_load_script("data/drone.dmf", &v, &c);
    dmf_linear_config *L = dmf_vehicle_linear(&v);
    const double CDconst = L->CDconst;
    L->CDconst = 10; /* drag far above the weight at any glide */
    dmf_vehicle v0 = v;
    dmf_case c0 = c;
    dmf_trim_request rq = {DMF_TRIM_GLIDE, 0, 0};
    dmf_trim_result r;
    char err[512];
    assert_int_equal(dmf_trim(&v, &c, &rq, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "gamma hit its bound -80 deg"));
    assert_memory_equal(&v, &v0, sizeof v);
    assert_memory_equal(&c, &c0, sizeof c);
    rq = (dmf_trim_request){DMF_TRIM_SPEED, 15, 0};
    assert_int_equal(dmf_trim(&v, &c, &rq, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "Cmde is 0"));
    rq = (dmf_trim_request){DMF_TRIM_GAMMA, 0, 85 * M_PI / 180};
    assert_int_equal(dmf_trim(&v, &c, &rq, &r, err, sizeof err), -1);
    assert_non_null(strstr(err, "trim gamma: 85 deg is out of range"));
    /* Level flight (the drone's own CDconst again): the thrust freed,
     * positive (it holds the constant drag), and written into the result only. */
    rq = (dmf_trim_request){DMF_TRIM_GAMMA, 0, 0};
    L->CDconst = CDconst;
    v0 = v;
    assert_int_equal(dmf_trim(&v, &c, &rq, &r, err, sizeof err), 0);
    assert_true(r.control && strcmp(r.control->name, "thrust") == 0 && r.control_value > 0);
    assert_memory_equal(&v, &v0, sizeof v);
    assert_memory_equal(&c, &c0, sizeof c);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_drone_option1_holds),
        cmocka_unit_test(test_jetstar_reference),
        cmocka_unit_test(test_case3_option2_holds),
        cmocka_unit_test(test_speed_frees_the_tail),
        cmocka_unit_test(test_flapping_periodic),
        cmocka_unit_test(test_trim_sim_at_cycle_start),
        cmocka_unit_test(test_impossible),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
