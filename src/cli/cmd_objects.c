/* cmd_objects.c - `vehicle` and `case` (one handler for both lists of the
 * workspace, and of those saved in the database), `set`, and `show` of
 * parameters. */
#include <fnmatch.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "table.h"

dmf_store *session_store_if_any(dmf_session *S, char *err, size_t n)
{
    dmf_workspace *w = &S->ws;
    err[0] = '\0';
    if (!w->store && !w->db_failed && strcmp(w->db_path, ":memory:") != 0 && access(w->db_path, F_OK) != 0)
        return NULL; /* opening would create it */
    return dmf_ws_store(w, err, n);
}

/* `vehicle list saved`, `case list saved`: names and when they were saved. */
static int list_saved(dmf_session *S, dmf_kind k)
{
    const char *kind = dmf_kind_name(k);
    char why[1024];
    dmf_store *st = session_store_if_any(S, why, sizeof why);
    if (!st && why[0]) return cli_error(S, "%s list saved: %s", kind, why);
    if (!st) {
        printf("no %s saved: the database %s does not exist yet (`save %s [NAME]` creates it)\n", kind,
               S->ws.db_path, kind);
        return CMD_OK;
    }
    dmf_store_name *names;
    size_t n;
    if (dmf_store_names(st, k == DMF_VEHICLES ? DMF_NAMES_VEHICLES : DMF_NAMES_CASES, &names, &n,
                        S->err, sizeof S->err) != 0)
        return CMD_ERROR;
    if (n == 0)
        printf("no %s saved in %s (`save %s [NAME]` saves the current one)\n", kind, dmf_store_path(st), kind);
    else
        printf("# %s\tsaved_at\n", kind);
    for (size_t i = 0; i < n; i++) printf("  %s\t%s\n", names[i].name, names[i].saved_at);
    free(names);
    return CMD_OK;
}

static int need(dmf_session *S, dmf_kind k, const char *name)
{
    int i = dmf_ws_find(&S->ws, k, name);
    if (i < 0) cli_error(S, "no %s named '%.60s' (`%s list` shows them)", dmf_kind_name(k), name,
                         dmf_kind_name(k));
    return i;
}

/* A table of the scope's parameters: name, value with its unit, "# help". */
static int show_scope(dmf_session *S, dmf_scope scope, void *obj)
{
    dmf_param_target t = cur_target(S);
    if (scope == DMF_SCOPE_VEHICLE) t.vehicle = obj;
    if (scope == DMF_SCOPE_CASE) t.cas = obj;
    cli_table tab;
    table_start(&tab, 3);
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (p->scope != scope) continue;
        char value[128], help[512];
        dmf_param_format(p, t, value, sizeof value);
        snprintf(help, sizeof help, "# %s", p->help);
        table_text(&tab, p->name);
        table_text(&tab, value);
        table_text(&tab, help);
    }
    return table_print(&tab) == 0 ? CMD_OK : cli_error(S, "out of memory printing a table");
}

static int object_cmd(dmf_session *S, dmf_kind k, int argc, char **argv)
{
    const char *sub = argv[1], *kind = dmf_kind_name(k);
    dmf_scope scope = k == DMF_VEHICLES ? DMF_SCOPE_VEHICLE : DMF_SCOPE_CASE;
    dmf_workspace *w = &S->ws;
    int nargs = argc - 2, current = dmf_ws_current(w, k);
    if (strcmp(sub, "list") == 0) {
        if (nargs == 1 && strcmp(argv[2], "saved") == 0) return list_saved(S, k);
        if (nargs != 0) return cli_error(S, "usage: %s list [saved]", kind);
        for (int i = 0; i < dmf_ws_count(w, k); i++)
            printf("%c %s\n", i == current ? '*' : ' ', (char *)dmf_ws_item(w, k, i));
        return CMD_OK;
    }
    if (strcmp(sub, "show") == 0) {
        if (nargs > 1) return cli_error(S, "usage: %s show [NAME]", kind);
        int i = nargs ? need(S, k, argv[2]) : current;
        if (i < 0) return CMD_ERROR;
        printf("%s %s%s\n", kind, (char *)dmf_ws_item(w, k, i), i == current ? " (in use)" : "");
        return show_scope(S, scope, dmf_ws_item(w, k, i));
    }
    if (strcmp(sub, "new") == 0 || strcmp(sub, "use") == 0 || strcmp(sub, "delete") == 0) {
        if (nargs != 1) return cli_error(S, "usage: %s %s NAME", kind, sub);
    } else if (nargs != 2) {
        return cli_error(S, "usage: %s copy FROM NAME", kind);
    }
    const char *name = argv[argc - 1];
    int i;
    if (strcmp(sub, "new") == 0) {
        i = dmf_ws_add(w, k, name, NULL, S->err, sizeof S->err);
    } else if (strcmp(sub, "copy") == 0) {
        int from = need(S, k, argv[2]);
        if (from < 0) return CMD_ERROR;
        i = dmf_ws_add(w, k, name, dmf_ws_item(w, k, from), S->err, sizeof S->err);
    } else if (strcmp(sub, "use") == 0) {
        i = need(S, k, name);
    } else { /* delete */
        if ((i = need(S, k, name)) < 0) return CMD_ERROR;
        return dmf_ws_delete(w, k, i, S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
    }
    if (i < 0) return CMD_ERROR;
    dmf_ws_use(w, k, i);
    return CMD_OK;
}

int cmd_vehicle(dmf_session *S, int argc, char **argv) { return object_cmd(S, DMF_VEHICLES, argc, argv); }
int cmd_case(dmf_session *S, int argc, char **argv) { return object_cmd(S, DMF_CASES, argc, argv); }

static const dmf_param *need_param(dmf_session *S, const char *name)
{
    const dmf_param *p = dmf_param_find(name);
    if (!p) {
        dmf_suggestion near;
        char hint[200];
        suggest_start(&near, name);
        for (int i = 0; i < dmf_param_count(); i++) suggest_offer(&near, dmf_param_at(i)->name);
        cli_error(S, "unknown parameter '%.60s'%s (`help parameters` lists them)", name,
                  suggest_text(&near, hint, sizeof hint));
    }
    return p;
}

int cmd_set(dmf_session *S, int argc, char **argv)
{
    const dmf_param *p = need_param(S, argv[1]);
    if (!p) return CMD_ERROR;
    char text[DMF_LINE_MAX + 1], note[256];
    join_words(text, sizeof text, argc - 2, argv + 2); /* set Ix 4 kg m^2 */
    if (dmf_param_set_noted(p, cur_target(S), text, note, sizeof note, S->err, sizeof S->err) != 0)
        return CMD_ERROR;
    if (note[0] && !S->quiet) fprintf(stderr, "%s\n", note); /* m = 0.45359237 kg (from 1 lb) */
    session_changed(S); /* applies to the next run (at once if the current one has not begun) */
    return CMD_OK;
}

/* `show` of parameters; the state topics live in show.c. */
/* Which of store.every and store.dt decides what a run keeps, in words. */
static void recording_note(const dmf_session *S)
{
    const dmf_settings *set = &S->ws.settings;
    dmf_recording r = dmf_recording_for(set, dmf_ws_vehicle(&S->ws), dmf_ws_case(&S->ws));
    if (r.every > 0)
        printf("# store.every rules: one step in %ld is kept (and the last); store.dt is ignored\n",
               r.every);
    else
        printf("# store.dt rules: one sample every %.6g s of flight (%s) and the last state\n",
               r.interval, isnan(set->store_dt) ? "auto for this vehicle and case" : "as set");
}

static int is_group(const char *name)
{
    static const char *const groups[] = {"all", "vehicle", "case", "settings", NULL};
    for (int k = 0; groups[k]; k++)
        if (strcmp(name, groups[k]) == 0) return 1;
    return 0;
}

/* NAME, a pattern (store.*, flap.?0) or a group; patterns must match. */
static int check_show_arg(dmf_session *S, const char *arg)
{
    if (is_group(arg)) return 0;
    if (!strpbrk(arg, "*?[")) return need_param(S, arg) ? 0 : -1;
    for (int i = 0; i < dmf_param_count(); i++)
        if (fnmatch(arg, dmf_param_at(i)->name, 0) == 0) return 0;
    cli_error(S, "no parameter matches '%.60s' (`help parameters` lists them)", arg);
    return -1;
}

static void show_one(dmf_session *S, const dmf_param *p, int *store_shown)
{
    char value[128];
    dmf_param_format(p, cur_target(S), value, sizeof value);
    printf("%s = %s\n", p->name, value);
    *store_shown |= strncmp(p->name, "store.", 6) == 0 && strcmp(p->name, "store.runs") != 0;
}

int show_params(dmf_session *S, int argc, char **argv)
{
    for (int i = 1; i < argc; i++) /* check every argument before printing any */
        if (check_show_arg(S, argv[i]) != 0) return CMD_ERROR;
    int store_shown = 0;
    for (int i = 1; i < argc; i++) {
        if (is_group(argv[i])) {
            int all = strcmp(argv[i], "all") == 0;
            if (all || argv[i][0] == 'v') {
                printf("vehicle %s\n", cur_vehicle(S)->name);
                if (show_scope(S, DMF_SCOPE_VEHICLE, cur_vehicle(S)) != CMD_OK) return CMD_ERROR;
            }
            if (all || argv[i][0] == 'c') {
                printf("case %s\n", cur_case(S)->name);
                if (show_scope(S, DMF_SCOPE_CASE, cur_case(S)) != CMD_OK) return CMD_ERROR;
            }
            if (all || argv[i][0] == 's') {
                printf("settings\n");
                if (show_scope(S, DMF_SCOPE_SETTINGS, &S->ws.settings) != CMD_OK) return CMD_ERROR;
                store_shown = 1;
            }
        } else if (strpbrk(argv[i], "*?[")) {
            for (int k = 0; k < dmf_param_count(); k++)
                if (fnmatch(argv[i], dmf_param_at(k)->name, 0) == 0)
                    show_one(S, dmf_param_at(k), &store_shown);
        } else { /* one name: its value alone (scripts read it) */
            int ignored = 0;
            show_one(S, dmf_param_find(argv[i]), &ignored);
        }
    }
    if (store_shown) recording_note(S);
    return CMD_OK;
}
