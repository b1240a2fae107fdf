/* show.c - `show` of the current state, attitude, loads and derivatives. */
#include <math.h>
#include <string.h>
#include "cli.h"
#include "table.h"

#define DEG (180 / M_PI)


static void show_state(const dmf_sim *s)
{
    const double *U = s->now.U;
    printf("t = %.10g s  (step %ld, dt = %g s)\n", s->now.t, s->step, s->cas.dt);
    printf("position  x = %.10g  y = %.10g  z = %.10g m (inertial)\n", U[DMF_X], U[DMF_Y], U[DMF_Z]);
    printf("velocity  uI = %.10g  vI = %.10g  wI = %.10g m/s (inertial)\n", U[DMF_U], U[DMF_V], U[DMF_W]);
    /* deg/s as `set init.q`, `print q` and every other rate the user sees */
    printf("rates     p = %.10g  q = %.10g  r = %.10g deg/s (body)\n", U[DMF_P] * DEG, U[DMF_Q] * DEG,
           U[DMF_R] * DEG);
    printf("quaternion Q1 = %.10g  Q2 = %.10g  Q3 = %.10g  Q4 = %.10g\n", U[DMF_Q1], U[DMF_Q2],
           U[DMF_Q3], U[DMF_Q4]);
}

static int show_derivatives(dmf_session *S)
{
    const dmf_vehicle *v = cur_vehicle(S);
    const dmf_linear_config *L = dmf_vehicle_linear(v);
    double D[DMF_NDERIV];
    dmf_derivatives(v, cur_case(S)->g, D, NULL);
    printf("# option-1 derivatives of vehicle %s, FM axes, about u0 = %g m/s, theta0 = %g deg\n",
           v->name, L->u0, L->theta0 * DEG);
    static const char *const cols[] = {"nondim", "value", "dim", "value", "unit", "source"};
    cli_table t;
    table_start(&t, 6);
    table_header(&t, cols);
    for (int i = 0; i < DMF_NDERIV; i++) {
        table_text(&t, dmf_deriv_nd_name(i));
        table_real_digits(&t, L->nd[i], 6);
        table_text(&t, dmf_deriv_dim_name(i));
        table_real_digits(&t, D[i], 8);
        table_text(&t, dmf_deriv_dim_unit(i));
        table_text(&t, isnan(L->dim[i]) ? "computed" : "override");
    }
    return table_print(&t) == 0 ? CMD_OK : cli_error(S, "out of memory printing a table");
}

int cmd_show(dmf_session *S, int argc, char **argv)
{
    if (argc == 1) {
        printf("vehicle %s, case %s", cur_vehicle(S)->name, cur_case(S)->name);
        if (S->ws.sim) printf(", t = %.10g s after %ld steps", S->ws.sim->now.t, S->ws.sim->step);
        printf("\n");
        return CMD_OK;
    }
    const char *topic = argv[1];
    static const char *const state_topics[] = {"state", "quat", "rotation", "euler", "forces",
                                               "coeffs", NULL};
    if (strcmp(topic, "derivatives") == 0) {
        if (argc != 2) return cli_error(S, "usage: show derivatives");
        return show_derivatives(S);
    }
    int is_state = 0;
    for (int i = 0; state_topics[i]; i++) is_state |= strcmp(topic, state_topics[i]) == 0;
    if (!is_state) return show_params(S, argc, argv);
    if (argc != 2) return cli_error(S, "usage: show %s", topic);

    dmf_sim *s = ensure_sim(S);
    if (!s) return CMD_ERROR;
    if (dmf_sim_current_loads(s) != 0) return cli_error(S, "%s", s->err);
    double var[DMF_NVARS];
    dmf_vars_eval(&s->now, &s->vehicle, var);
#define VAR(name) var[dmf_var_find(name)]
    quat Q = dmf_state_quat(s->now.U);
    if (strcmp(topic, "state") == 0) {
        show_state(s);
    } else if (strcmp(topic, "quat") == 0) {
        printf("Q = (%.12g, %.12g, %.12g | %.12g)  |Q| - 1 = %.3g\n", Q.q1, Q.q2, Q.q3, Q.q4,
               sqrt(Q.q1 * Q.q1 + Q.q2 * Q.q2 + Q.q3 * Q.q3 + Q.q4 * Q.q4) - 1);
        double angle = 2 * acos(fmin(1, fabs(Q.q4))), sn = sin(angle / 2);
        if (sn > 1e-12)
            printf("axis (%.9g, %.9g, %.9g), angle %.9g deg\n", Q.q1 / sn, Q.q2 / sn, Q.q3 / sn,
                   angle * DEG * (Q.q4 < 0 ? -1 : 1));
    } else if (strcmp(topic, "rotation") == 0) {
        mat3 R = dmf_quat_to_dcm(Q);
        printf("R (eq. 2.15, inertial to body: v_B = R v_I)\n");
        for (int i = 0; i < 3; i++)
            printf("  %14.10f %14.10f %14.10f\n", R.m[i][0], R.m[i][1], R.m[i][2]);
    } else if (strcmp(topic, "euler") == 0) {
        printf("phi = %.10g deg  theta = %.10g deg  psi = %.10g deg (3-2-1, body frame)\n",
               VAR("phi"), VAR("theta"), VAR("psi"));
        printf("alpha = %.10g deg  gamma = %.10g deg\n", VAR("alpha"), VAR("gamma"));
    } else if (strcmp(topic, "forces") == 0) {
        printf("aerodynamic force, inertial: FxI = %.10g  FyI = %.10g  FzI = %.10g N\n",
               VAR("FxI"), VAR("FyI"), VAR("FzI"));
        printf("aerodynamic force, body:     FxB = %.10g  FyB = %.10g  FzB = %.10g N\n",
               VAR("FxB"), VAR("FyB"), VAR("FzB"));
        printf("moment about the CG, body:   L = %.10g  M = %.10g  N = %.10g N m\n", VAR("L"),
               VAR("M"), VAR("N"));
        printf("weight %.10g N along -Z inertial\n", s->vehicle.m * s->cas.g);
    } else { /* coeffs */
        printf("CL = %.10g  CD = %.10g  CM = %.10g  CXI = %.10g  CZI = %.10g  (vT = %.10g m/s)\n",
               VAR("CL"), VAR("CD"), VAR("CM"), VAR("CXI"), VAR("CZI"), VAR("vT"));
    }
#undef VAR
    return CMD_OK;
}
