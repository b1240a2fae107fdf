/* cmd_analysis.c - modes, excite, compare linear. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "dmf/trim_modes.h"

static int parse_system(dmf_session *S, const char *word, dmf_linsys *sys)
{
    if (strcmp(word, "long") == 0) *sys = DMF_LONG;
    else if (strcmp(word, "lat") == 0) *sys = DMF_LAT;
    else if (strcmp(word, "full") == 0) *sys = DMF_FULL;
    else return cli_error(S, "'%.40s' is not a system: long, lat, full or trim", word), -1;
    return 0;
}

int session_modes(dmf_session *S, dmf_linsys sys, dmf_mode *modes)
{
    dmf_linmodel lm;
    int rc = sys == DMF_FULL
                 ? dmf_full_jacobian(cur_vehicle(S), cur_case(S), &lm, S->err, sizeof S->err)
                 : dmf_linear_matrix(cur_vehicle(S), cur_case(S)->g, sys, &lm, S->err,
                                     sizeof S->err);
    if (rc != 0) return -1;
    return dmf_modes(&lm, modes, S->err, sizeof S->err);
}

/* `modes long|lat`, `excite` and `compare linear` describe the option-1
 * derivatives whatever the case's aero model: a user of another one must
 * not take them for its modes. */
static void note_option1(int aero, const char *what)
{
    if (aero != DMF_AERO_ID_linear)
        fprintf(stderr, "note: %s uses the option-1 derivatives (aero linear), not aero %s\n", what,
                dmf_aero_names[aero]);
}

/* Every option-1 derivative of the system zero as the user gave them
 * (non-dimensional, or a dimensional override; X, Z, M longitudinal and
 * Y, L, N lateral): its modes would be neutral or gravity's alone. */
static int derivatives_all_zero(dmf_session *S, dmf_linsys sys)
{
    const dmf_linear_config *L = dmf_vehicle_linear(cur_vehicle(S));
    for (int i = 0; i < DMF_NDERIV; i++) {
        int lateral = strchr("YLN", dmf_deriv_dim_name(i)[0]) != NULL;
        int given = L->nd[i] != 0 || (!isnan(L->dim[i]) && L->dim[i] != 0);
        if (lateral == (sys == DMF_LAT) && given) return 0;
    }
    return 1;
}

static void print_mode_header(void)
{
    printf("# %-20s %14s %14s %10s %12s %12s %12s %12s\n", "mode", "re[1/s]", "im[rad/s]",
           "zeta", "wn[rad/s]", "period[s]", "t_half[s]", "t_double[s]");
}

static void print_mode(const dmf_mode *m)
{
    double re = creal(m->lambda), im = cimag(m->lambda);
    printf("%-22s %14.6g %14.6g %10.5g %12.6g ", m->name, re, im, m->zeta, m->wn);
    if (m->period > 0) printf("%12.6g ", m->period);
    else printf("%12s ", "-");
    if (re < 0) printf("%12.6g %12s\n", m->t_half, "-");
    else if (re > 0) printf("%12s %12.6g\n", "-", m->t_half);
    else printf("%12s %12s\n", "-", "-");
}

/* `modes long|lat matrices`: A and B of x' = A x + B u, a row per state. */
static int print_matrices(dmf_session *S, dmf_linsys sys)
{
    if (sys == DMF_FULL) return cli_error(S, "modes full matrices: the full Jacobian has no inputs; "
                                             "use long or lat");
    dmf_linmodel lm;
    if (dmf_linear_matrix(cur_vehicle(S), cur_case(S)->g, sys, &lm, S->err, sizeof S->err) != 0)
        return CMD_ERROR;
    const char *const *x = dmf_linsys_vars(sys), *const *u = dmf_linsys_inputs(sys);
    printf("# %-7s", "x'");
    for (int j = 0; j < lm.n; j++) printf(" %14s", x[j]);
    for (int j = 0; j < lm.nin; j++) printf(" %14s", u[j]);
    printf("\n");
    for (int i = 0; i < lm.n; i++) {
        printf("  %-7s", x[i]);
        for (int j = 0; j < lm.n; j++) printf(" %14.7g", lm.A[i * lm.n + j]);
        for (int j = 0; j < lm.nin; j++) printf(" %14.7g", lm.B[i * lm.nin + j]);
        printf("\n");
    }
    return CMD_OK;
}

/* The glide trim of the current vehicle and case and its modes: their
 * number, or -1 with S->err. */
static int trim_and_modes(dmf_session *S, dmf_trim_result *tr, dmf_mode *modes, dmf_trim_fit *fit)
{
    dmf_trim_request rq = {.kind = DMF_TRIM_GLIDE};
    if (dmf_trim(cur_vehicle(S), cur_case(S), &rq, tr, S->err, sizeof S->err) != 0) return -1;
    return dmf_trim_modes(tr, DMF_TRIM_MODES_WINDOW, modes, fit, S->err, sizeof S->err);
}

/* Store the modes of `modes trim` (store.runs on): a mode set with the
 * session's parameters. */
static int store_trim_modes(dmf_session *S, const dmf_trim_result *tr, const dmf_trim_fit *fit,
                            const dmf_mode *modes, int n)
{
    if (!S->ws.settings.store_runs) return CMD_OK;
    dmf_store *st = session_store(S);
    if (!st) { /* as a run that cannot be stored: the modes are printed all the same */
        fprintf(stderr, "warning: modes not stored: %s\n", S->err);
        return CMD_OK;
    }
    dmf_mode_set_record rec = {fit->floquet ? "floquet" : fit->runs ? "identified" : "jacobian",
                               tr->vT, tr->alpha, tr->gamma, tr->theta,
                               fit->floquet ? tr->period : NAN, fit->runs,
                               fit->runs ? fit->window : NAN, fit->residual};
    dmf_mode_row rows[DMF_MAX_MODES];
    for (int k = 0; k < n; k++) {
        const dmf_mode *m = &modes[k];
        int resolved = !fit->floquet || cabs(fit->mu[k]) > 0;
        rows[k] = (dmf_mode_row){m->name, creal(m->lambda), cimag(m->lambda), m->zeta, m->wn,
                                 m->period, m->t_half, fit->floquet && resolved ? creal(fit->mu[k]) : NAN,
                                 fit->floquet && resolved ? cimag(fit->mu[k]) : NAN, {0}, {0}};
        for (int i = 0; i < DMF_MODE_VEC_N; i++) {
            rows[k].vec_re[i] = creal(m->vec[i]);
            rows[k].vec_im[i] = cimag(m->vec[i]);
        }
    }
    int64_t id;
    if (dmf_store_save_modes(st, &rec, rows, n, cur_vehicle(S), cur_case(S), &S->ws.settings, &id,
                             S->err, sizeof S->err) != 0) {
        fprintf(stderr, "warning: modes not stored: %s\n", S->err);
        return CMD_OK;
    }
    if (!S->quiet) fprintf(stderr, "stored modes as mode set %lld (tables mode_sets, modes, mode_vectors)\n",
                           (long long)id);
    return CMD_OK;
}

/* `modes trim`: trim a copy of the case (the case itself is not changed)
 * and print the modes of that flight. */
static int modes_of_trim(dmf_session *S)
{
    dmf_trim_result tr;
    dmf_mode modes[DMF_MAX_MODES];
    dmf_trim_fit fit;
    int n = trim_and_modes(S, &tr, modes, &fit);
    if (n < 0) return CMD_ERROR;
    if (fit.floquet) {
        printf("# Floquet modes of the periodic trim (period %.6g s; at the cycle start vT = %.6g m/s, "
               "theta = %.6g deg), aero %s: the monodromy matrix from %d perturbed periods, each "
               "after %d warm-up cycle%s; exponents ln(mu)/T\n", tr.period, tr.vT,
               tr.theta * 180 / M_PI, dmf_aero_names[tr.cas.aero], fit.runs, fit.warmup,
               fit.warmup == 1 ? "" : "s");
        printf("# %-20s %14s %14s %14s\n", "multiplier", "re(mu)", "im(mu)", "|mu|");
        for (int i = 0; i < n; i++)
            if (cabs(fit.mu[i]) >= DMF_FLOQUET_MU_MIN)
                printf("# %-20s %14.8g %14.8g %14.8g\n", modes[i].name, creal(fit.mu[i]),
                       cimag(fit.mu[i]), cabs(fit.mu[i]));
            else
                printf("# %-20s %14s %14s %14s (below %g: decays faster than its exponent says)\n",
                       modes[i].name, "-", "-", "-", DMF_FLOQUET_MU_MIN);
    } else {
        printf("# modes of the trimmed flight (vT = %.6g m/s, alpha = %.6g deg, gamma = %.6g deg), "
               "aero %s: ", tr.vT, tr.alpha * 180 / M_PI, tr.gamma * 180 / M_PI,
               dmf_aero_names[tr.cas.aero]);
        if (fit.runs == 0) printf("the full model's Jacobian about the trim\n");
        else
            printf("identified from %d runs of %.3g s, fit residual %.2g %%\n", fit.runs,
                   fit.window, 100 * fit.residual);
    }
    print_mode_header();
    if (n == 0) printf("# no modes: every root is neutral\n");
    for (int i = 0; i < n; i++) print_mode(&modes[i]);
    fflush(stdout);
    return store_trim_modes(S, &tr, &fit, modes, n);
}

int cmd_modes(dmf_session *S, int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "trim") == 0) return modes_of_trim(S);
    dmf_linsys systems[2] = {DMF_LONG, DMF_LAT};
    int nsys = 2;
    if (argc == 3) {
        if (strcmp(argv[2], "matrices") != 0)
            return cli_error(S, "modes %s: '%.40s' is not known; `modes %s matrices` prints A and B",
                             argv[1], argv[2], argv[1]);
        if (parse_system(S, argv[1], &systems[0]) != 0) return CMD_ERROR;
        return print_matrices(S, systems[0]);
    }
    if (argc == 2) {
        if (parse_system(S, argv[1], &systems[0]) != 0) return CMD_ERROR;
        nsys = 1;
    }
    dmf_mode modes[2][DMF_MAX_MODES];
    int n[2];
    for (int k = 0; k < nsys; k++) /* all or nothing: no header before an error */
        if ((n[k] = session_modes(S, systems[k], modes[k])) < 0) return CMD_ERROR;
    if (systems[0] != DMF_FULL) note_option1(cur_case(S)->aero, "modes");
    print_mode_header();
    if (nsys == 2 && derivatives_all_zero(S, DMF_LONG) && derivatives_all_zero(S, DMF_LAT)) {
        printf("# no modes: the vehicle's option-1 derivatives are all zero (set Cxu ... Cnr, "
               "or source drone.dmf or jetstar.dmf)\n");
        return CMD_OK;
    }
    for (int k = 0; k < nsys; k++) {
        if (systems[k] != DMF_FULL && derivatives_all_zero(S, systems[k])) {
            printf("# no %s modes: the vehicle's %s option-1 derivatives are all zero (%s)\n",
                   systems[k] == DMF_LONG ? "longitudinal" : "lateral",
                   systems[k] == DMF_LONG ? "X, Z, M" : "Y, L, N",
                   systems[k] == DMF_LONG ? "set Cxu ... Cmadot, or source drone.dmf or jetstar.dmf"
                                          : "set Cyv ... Cnr");
            continue;
        }
        if (n[k] == 0) printf("# no modes: every root of the full Jacobian is neutral\n");
        for (int i = 0; i < n[k]; i++) print_mode(&modes[k][i]);
    }
    return CMD_OK;
}

/* `excite trim MODE`: the trim, then a mode of `modes trim` on it. */
static int excite_trim(dmf_session *S, const char *name, double amplitude, char **argv)
{
    dmf_trim_result tr;
    dmf_mode modes[DMF_MAX_MODES];
    dmf_trim_fit fit;
    int n = trim_and_modes(S, &tr, modes, &fit);
    if (n < 0) return CMD_ERROR;
    char names[512] = "";
    for (int i = 0; i < n; i++) {
        if (strcmp(modes[i].name, name) != 0) {
            strncat(names, " ", sizeof names - strlen(names) - 1);
            strncat(names, modes[i].name, sizeof names - strlen(names) - 1);
            continue;
        }
        dmf_case c;
        if (dmf_trim_excite(&tr, &modes[i], amplitude, &c, S->err, sizeof S->err) != 0)
            return CMD_ERROR;
        *cur_vehicle(S) = tr.vehicle;
        *cur_case(S) = c;
        S->excited = 0; /* compare linear's option-1 model is not this flight's */
        session_changed(S);
        return cmd_reset(S, 1, argv);
    }
    return cli_error(S, "excite trim: no mode named '%.40s'; `modes trim` has:%s", name, names);
}

int cmd_excite(dmf_session *S, int argc, char **argv)
{
    double amplitude = 0.01;
    int on_trim = strcmp(argv[1], "trim") == 0;
    if (on_trim && argc < 3) return cli_error(S, "usage: excite trim MODE [AMPLITUDE]");
    if (!on_trim && argc > 3) return cli_error(S, "usage: excite MODE [AMPLITUDE]");
    if (argc == 3 + on_trim) {
        char *end;
        const char *text = argv[2 + on_trim];
        amplitude = strtod(text, &end);
        if (*end || end == text || !isfinite(amplitude) || fabs(amplitude) > 1)
            return cli_error(S, "excite: amplitude '%.40s' must be a number from -1 to 1", text);
    }
    if (on_trim) return excite_trim(S, argv[2], amplitude, argv);
    const dmf_linsys systems[2] = {DMF_LONG, DMF_LAT};
    char names[512] = "";
    for (int k = 0; k < 2; k++) {
        dmf_mode modes[DMF_MAX_MODES];
        int n = session_modes(S, systems[k], modes);
        if (n < 0) return CMD_ERROR;
        for (int i = 0; i < n; i++) {
            if (strcmp(modes[i].name, argv[1]) != 0) {
                strncat(names, " ", sizeof names - strlen(names) - 1);
                strncat(names, modes[i].name, sizeof names - strlen(names) - 1);
                continue;
            }
            if (dmf_excite(cur_vehicle(S), &modes[i], systems[k], amplitude, cur_case(S),
                           S->err, sizeof S->err) != 0)
                return CMD_ERROR;
            note_option1(cur_case(S)->aero, "excite");
            S->excited = 1;
            S->excited_sys = systems[k];
            session_changed(S);
            return cmd_reset(S, 1, argv);
        }
    }
    return cli_error(S, "excite: no mode named '%.40s'; this vehicle has:%s", argv[1], names);
}

int cmd_compare(dmf_session *S, int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "sweep")) return sweep_compare(S, argv[2]);
    if (strcmp(argv[1], "linear") != 0) return compare_runs(S, argc, argv);
    const char *to = NULL;
    if (argc >= 4 && !strcmp(argv[argc - 2], "to")) {
        to = argv[argc - 1];
        argc -= 2;
    }
    if (argc > 3) return cli_error(S, "usage: compare linear [long|lat] [to FILE]");
    dmf_linsys systems[2] = {DMF_LONG, DMF_LAT};
    int nsys = 2;
    if (argc == 3) {
        if (parse_system(S, argv[2], &systems[0]) != 0) return CMD_ERROR;
        if (systems[0] == DMF_FULL) return cli_error(S, "compare linear: takes long or lat");
        nsys = 1;
    } else if (S->excited) {
        systems[0] = S->excited_sys;
        nsys = 1;
    }
    if (!S->ws.sim) return cli_error(S, "compare linear: nothing has run yet");
    note_option1(S->ws.sim->cas.aero, "compare linear");
    if (to && nsys != 1) return cli_error(S, "compare linear ... to FILE: name the system (long or lat) or `excite` first");
    for (int k = 0; k < nsys; k++) {
        double err[DMF_LIN_N], t_at[DMF_LIN_N], *series = NULL;
        size_t width = 1 + 2 * DMF_LIN_N;
        if (to && !(series = malloc(sizeof(double) * width * (S->ws.sim->trace.n + 1))))
            return cli_error(S, "out of memory");
        if (dmf_compare_linear(S->ws.sim, S->ws.sim->cas.g, systems[k], err, t_at, series, S->err,
                               sizeof S->err) != 0) {
            free(series);
            return CMD_ERROR;
        }
        if (to) {
            /* The thesis' figures 3.7 and 3.9: the errors over time. */
            const char *const *v = dmf_linsys_vars(systems[k]);
            char titles[DMF_LIN_N][64];
            const char *tp[DMF_LIN_N];
            for (int i = 0; i < DMF_LIN_N; i++) {
                int speed = i == 0 || (systems[k] == DMF_LONG && i == 1);
                snprintf(titles[i], sizeof titles[i], "eps_%s (%s)", v[i], speed ? "by u0" : "by max");
                tp[i] = titles[i];
            }
            int rc = session_plot_table(S, to, "t [s]", "(nonlinear - linear) / normalization", tp,
                                        DMF_LIN_N, series, (long)S->ws.sim->trace.n, (int)width);
            free(series);
            if (rc != CMD_OK) return rc;
        }
        const char *const *names = dmf_linsys_vars(systems[k]);
        if (k == 0)
            printf("# %-6s %-8s %14s %-12s %12s\n", "system", "var", "max_error", "normalized", "at_t[s]");
        for (int i = 0; i < DMF_LIN_N; i++) {
            int speed = i == 0 || (systems[k] == DMF_LONG && i == 1);
            printf("  %-6s %-8s %14.6g %-12s %12.6g\n", systems[k] == DMF_LONG ? "long" : "lat",
                   names[i], err[i], speed ? "by-u0" : "by-max", t_at[i]);
        }
    }
    return CMD_OK;
}
