/* help.c - `help` and the man page's generated tables, both read from the
 * command, parameter, variable, stepper and aero-model tables. */
#include <string.h>
#include "cli.h"
#include "dmf/stepper.h"

static const char frames_text[] =
    "Frames (seed section 2.1.1):\n"
    "  inertial  X, Y fixed to the ground, Z up; gravity is -g Z; the CG\n"
    "            starts at (init.x, init.y, init.z), the origin by default\n"
    "  body      at the CG: X aft, Y starboard, Z up (forward flight has uB < 0)\n"
    "  wing      parallel to body, origin at the wing's quarter chord (wing.dist aft of the\n"
    "            CG): the vortex-lattice wing (aero uvlm) and its motion live here\n"
    "  FM        flight mechanics: X forward, Y starboard, Z down = body turned half a\n"
    "            turn about Y; option-1 derivatives are given in FM axes\n"
    "R (show rotation) takes inertial components to body ones: v_B = R v_I.\n"
    "Euler angles are 3-2-1 (psi, theta, phi) of the body frame: theta is nose-up positive\n"
    "as usual, while phi and psi have the opposite sign of the FM convention.\n";

static const char *scope_name(dmf_scope s)
{
    return s == DMF_SCOPE_VEHICLE ? "vehicle" : s == DMF_SCOPE_CASE ? "case" : "session";
}

static void help_parameters(void)
{
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        char range[256];
        dmf_param_describe_range(p, range, sizeof range);
        printf("  %-12s %-7s %s; %s\n", p->name, scope_name(p->scope), p->help, range);
    }
}

int cmd_help(dmf_session *S, int argc, char **argv)
{
    if (argc == 1) {
        printf("Commands (`help COMMAND` for one; also `help parameters|variables|steppers|"
               "aero|frames`):\n");
        for (int i = 0; i < S->ncommands; i++)
            printf("  %-8s %s\n", S->commands[i].name, S->commands[i].summary);
        return CMD_OK;
    }
    const char *topic = argv[1];
    if (strcmp(topic, "parameters") == 0) {
        help_parameters();
    } else if (strcmp(topic, "variables") == 0) {
        for (int i = 0; i < DMF_NVARS; i++)
            printf("  %-6s %-6s %-9s %s\n", dmf_var_at(i)->name, dmf_var_at(i)->unit[0] ? dmf_var_at(i)->unit : "-",
                   dmf_var_at(i)->frame, dmf_var_at(i)->help);
    } else if (strcmp(topic, "steppers") == 0) {
        for (int i = 0; dmf_steppers[i]; i++)
            printf("  %-6s order %d  %s\n", dmf_steppers[i]->name, dmf_steppers[i]->order,
                   dmf_steppers[i]->help);
    } else if (strcmp(topic, "aero") == 0) {
        for (int i = 0; dmf_aero_models[i]; i++)
            printf("  %-8s %s\n", dmf_aero_models[i]->name, dmf_aero_models[i]->help);
    } else if (strcmp(topic, "frames") == 0) {
        fputs(frames_text, stdout);
    } else {
        const dmf_command *c = session_command(S, topic);
        if (!c) return cli_error(S, "help: no command or topic '%.40s' (`help` lists them)", topic);
        printf("usage: %s\n%s.\n%s\n", c->usage, c->summary, c->details);
    }
    return CMD_OK;
}

/* groff-escape: backslashes and leading dots/quotes. */
static void man_text(const char *s)
{
    if (*s == '.' || *s == '\'') fputs("\\&", stdout);
    for (; *s; s++) {
        if (*s == '\\') fputs("\\e", stdout);
        else if (*s == '-') fputs("\\-", stdout);
        else putchar(*s);
    }
}

int dump_man_table(const dmf_command *commands, int ncommands, const char *which)
{
    if (strcmp(which, "commands") == 0) {
        for (int i = 0; i < ncommands; i++) {
            const dmf_command *c = &commands[i];
            printf(".TP\n.B ");
            man_text(c->usage);
            printf("\n");
            man_text(c->summary);
            printf(".\n");
            man_text(c->details);
            printf("\n");
        }
    } else if (strcmp(which, "parameters") == 0) {
        for (int i = 0; i < dmf_param_count(); i++) {
            const dmf_param *p = dmf_param_at(i);
            char range[256];
            dmf_param_describe_range(p, range, sizeof range);
            printf(".TP\n.BR ");
            man_text(p->name);
            printf(" \" (%s)\"\n", scope_name(p->scope));
            man_text(p->help);
            printf("; ");
            man_text(range);
            printf(".\n");
        }
    } else if (strcmp(which, "variables") == 0) {
        for (int i = 0; i < DMF_NVARS; i++) {
            printf(".TP\n.B ");
            man_text(dmf_var_at(i)->name);
            printf("\n");
            man_text(dmf_var_at(i)->help);
            printf(" [");
            man_text(dmf_var_at(i)->unit[0] ? dmf_var_at(i)->unit : "-");
            printf("], %s.\n", dmf_var_at(i)->frame);
        }
    } else if (strcmp(which, "steppers") == 0) {
        for (int i = 0; dmf_steppers[i]; i++) {
            printf(".TP\n.B %s\n", dmf_steppers[i]->name);
            man_text(dmf_steppers[i]->help);
            printf(" (order %d).\n", dmf_steppers[i]->order);
        }
    } else if (strcmp(which, "aero") == 0) {
        for (int i = 0; dmf_aero_models[i]; i++) {
            printf(".TP\n.B %s\n", dmf_aero_models[i]->name);
            man_text(dmf_aero_models[i]->help);
            printf(".\n");
        }
    } else {
        fprintf(stderr, "dymoflaps: --man-table takes commands, parameters, variables, "
                        "steppers or aero\n");
        return 1;
    }
    return 0;
}
