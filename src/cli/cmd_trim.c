/* cmd_trim.c - trim: find the steady (or, for a flapping wing, periodic)
 * flight of the current vehicle and case, print it with the residuals,
 * write it into the case's initial state and reset the run. */
#include <math.h>
#include <string.h>
#include "cli.h"
#include "dmf/trim.h"

#define DEG (180 / M_PI)

static void print_value(const char *name, double value, const char *unit)
{
    printf("%-18s %16.10g %s\n", name, value, unit);
}

static void print_trim(dmf_session *S, dmf_trim_kind kind, const dmf_trim_result *r)
{
    const char *aero = dmf_aero_models[cur_case(S)->aero]->name;
    if (r->periodic)
        printf("# trim: periodic flight of vehicle '%s', case '%s' (aero %s, period %.6g s): the "
               "state at the start of a cycle; %d iterations, %ld periods flown\n",
               cur_vehicle(S)->name, cur_case(S)->name, aero, r->period, r->iterations,
               r->evaluations);
    else
        printf("# trim: steady flight of vehicle '%s', case '%s' (aero %s): %s free; "
               "%d iterations, %ld evaluations\n", cur_vehicle(S)->name, cur_case(S)->name, aero,
               kind == DMF_TRIM_SPEED ? "alpha, gamma and the control"
               : kind == DMF_TRIM_GAMMA ? "vT, alpha and the thrust (gamma fixed)" : "vT, alpha, gamma",
               r->iterations, r->evaluations);
    print_value("vT", r->vT, "m/s");
    print_value("alpha", r->alpha * DEG, "deg");
    print_value("gamma", r->gamma * DEG, "deg");
    print_value("theta", r->theta * DEG, "deg");
    if (r->periodic) print_value("q", r->q * DEG, "deg/s");
    if (r->control) {
        dmf_vehicle v = r->vehicle;
        dmf_case c = r->cas;
        dmf_param_target target = {&v, &c, NULL};
        print_value(r->control->name, dmf_param_get(r->control, target), r->control->unit);
    }
    if (r->periodic) {
        printf("# cycle means\n");
        print_value("mean_vT", r->mean_vT, "m/s");
        print_value("mean_alpha", r->mean_alpha * DEG, "deg");
        print_value("mean_gamma", r->mean_gamma * DEG, "deg");
        print_value("mean_theta", r->mean_theta * DEG, "deg");
    }
    printf("# residuals (each equation = 0)\n");
    for (int i = 0; i < r->neq; i++)
        printf("%-18s %16.3g %s\n", r->eq_name[i], r->residual[i] * (r->eq_angle[i] ? DEG : 1),
               r->eq_unit[i]);
}

int cmd_trim(dmf_session *S, int argc, char **argv)
{
    dmf_trim_request rq = {.kind = DMF_TRIM_GLIDE};
    if (argc > 1) {
        int speed = strcmp(argv[1], "vT") == 0, gamma = strcmp(argv[1], "gamma") == 0;
        if (!(speed || gamma) || argc < 3)
            return cli_error(S, "trim: '%.40s' is not a trim; usage: trim [vT SPEED [UNIT] | "
                             "gamma ANGLE [UNIT]]", argv[1]);
        char text[128], why[300];
        join_words(text, sizeof text, argc - 2, argv + 2);
        if (dmf_parse_quantity(text, speed ? DMF_P_REAL : DMF_P_ANGLE, speed ? "m/s" : "deg",
                               speed ? &rq.vT : &rq.gamma, why, sizeof why) != 0)
            return cli_error(S, "trim %s: %s", argv[1], why);
        rq.kind = speed ? DMF_TRIM_SPEED : DMF_TRIM_GAMMA;
    }
    dmf_trim_result r;
    if (dmf_trim(cur_vehicle(S), cur_case(S), &rq, &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    print_trim(S, rq.kind, &r);
    *cur_vehicle(S) = r.vehicle;
    *cur_case(S) = r.cas;
    if (r.impulsive_start)
        fprintf(stderr, "note: uvlm.start is impulsive: the trim holds with the prerolled wake; "
                "a run from it begins with the starting vortex's transient\n");
    session_changed(S);
    return cmd_reset(S, 1, argv);
}
