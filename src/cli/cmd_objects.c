/* cmd_objects.c - vehicles and cases (one generic list handler for both),
 * `set`, and `show` of parameters. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"

/* A named list of vehicles or of cases. */
typedef struct {
    const char *kind;
    dmf_scope scope;
    size_t size;
    void **items;
    int *count, *current;
    void (*defaults)(void *obj, const char *name);
} object_list;

static void vehicle_defaults(void *o, const char *n) { dmf_vehicle_defaults(o, n); }
static void case_defaults(void *o, const char *n) { dmf_case_defaults(o, n); }

static object_list vehicles_of(dmf_session *S)
{
    object_list l = {"vehicle", DMF_SCOPE_VEHICLE, sizeof(dmf_vehicle), (void **)&S->vehicles,
                     &S->nvehicles, &S->vehicle, vehicle_defaults};
    return l;
}

static object_list cases_of(dmf_session *S)
{
    object_list l = {"case", DMF_SCOPE_CASE, sizeof(dmf_case), (void **)&S->cases, &S->ncases,
                     &S->cas, case_defaults};
    return l;
}

/* Both structs start with their name. */
static char *item(const object_list *l, int i) { return (char *)*l->items + (size_t)i * l->size; }

static int find(const object_list *l, const char *name)
{
    for (int i = 0; i < *l->count; i++)
        if (strcmp(item(l, i), name) == 0) return i;
    return -1;
}

static int need(dmf_session *S, const object_list *l, const char *name)
{
    int i = find(l, name);
    if (i < 0) cli_error(S, "no %s named '%.60s' (`%s list` shows them)", l->kind, name, l->kind);
    return i;
}

/* Append a copy of src (or defaults when src is NULL) named `name`. */
static int add(dmf_session *S, const object_list *l, const char *name, const void *src)
{
    if (!valid_name(S, l->kind, name)) return -1;
    if (find(l, name) >= 0)
        return cli_error(S, "a %s named '%s' exists already", l->kind, name), -1;
    void *grown = realloc(*l->items, (size_t)(*l->count + 1) * l->size);
    if (!grown) return cli_error(S, "out of memory"), -1;
    *l->items = grown;
    char *obj = item(l, *l->count);
    if (src) memcpy(obj, src, l->size);
    else l->defaults(obj, name);
    snprintf(obj, DMF_NAME_MAX, "%s", name);
    return (*l->count)++;
}

static void show_scope(dmf_session *S, dmf_scope scope, void *obj)
{
    dmf_param_target t = cur_target(S);
    if (scope == DMF_SCOPE_VEHICLE) t.vehicle = obj;
    if (scope == DMF_SCOPE_CASE) t.cas = obj;
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (p->scope != scope) continue;
        char value[128];
        dmf_param_format(p, t, value, sizeof value);
        printf("  %-12s %-22s # %s\n", p->name, value, p->help);
    }
}

static int object_cmd(dmf_session *S, object_list l, int argc, char **argv)
{
    const char *sub = argv[1];
    int nargs = argc - 2;
    if (strcmp(sub, "list") == 0) {
        if (nargs != 0) return cli_error(S, "usage: %s list", l.kind);
        for (int i = 0; i < *l.count; i++)
            printf("%c %s\n", i == *l.current ? '*' : ' ', item(&l, i));
        return CMD_OK;
    }
    if (strcmp(sub, "show") == 0) {
        if (nargs > 1) return cli_error(S, "usage: %s show [NAME]", l.kind);
        int i = nargs ? need(S, &l, argv[2]) : *l.current;
        if (i < 0) return CMD_ERROR;
        printf("%s %s%s\n", l.kind, item(&l, i), i == *l.current ? " (in use)" : "");
        show_scope(S, l.scope, item(&l, i));
        return CMD_OK;
    }
    if (strcmp(sub, "new") == 0 || strcmp(sub, "use") == 0 || strcmp(sub, "delete") == 0) {
        if (nargs != 1) return cli_error(S, "usage: %s %s NAME", l.kind, sub);
    } else if (nargs != 2) {
        return cli_error(S, "usage: %s copy FROM NAME", l.kind);
    }
    const char *name = argv[argc - 1];
    int i;
    if (strcmp(sub, "new") == 0) {
        if ((i = add(S, &l, name, NULL)) < 0) return CMD_ERROR;
    } else if (strcmp(sub, "copy") == 0) {
        int from = need(S, &l, argv[2]);
        if (from < 0) return CMD_ERROR;
        char copy[sizeof(dmf_vehicle) > sizeof(dmf_case) ? sizeof(dmf_vehicle) : sizeof(dmf_case)];
        memcpy(copy, item(&l, from), l.size); /* `add` may move the list */
        if ((i = add(S, &l, name, copy)) < 0) return CMD_ERROR;
    } else if (strcmp(sub, "use") == 0) {
        if ((i = need(S, &l, name)) < 0) return CMD_ERROR;
    } else { /* delete */
        if ((i = need(S, &l, name)) < 0) return CMD_ERROR;
        if (i == *l.current)
            return cli_error(S, "%s '%s' is in use: `%s use` another one first", l.kind, name,
                             l.kind);
        memmove(item(&l, i), item(&l, i + 1), (size_t)(*l.count - i - 1) * l.size);
        (*l.count)--;
        if (*l.current > i) (*l.current)--;
        return CMD_OK;
    }
    if (*l.current != i) session_changed(S);
    *l.current = i;
    return CMD_OK;
}

/* Add obj to the list, or replace the one of the same name; make it current. */
static int put(dmf_session *S, const object_list *l, const void *obj)
{
    int i = find(l, (const char *)obj);
    if (i >= 0) memcpy(item(l, i), obj, l->size);
    else if ((i = add(S, l, (const char *)obj, obj)) < 0) return CMD_ERROR;
    *l->current = i;
    session_changed(S);
    return CMD_OK;
}

int session_put_vehicle(dmf_session *S, const dmf_vehicle *v)
{
    object_list l = vehicles_of(S);
    return put(S, &l, v);
}

int session_put_case(dmf_session *S, const dmf_case *c)
{
    object_list l = cases_of(S);
    return put(S, &l, c);
}

int cmd_vehicle(dmf_session *S, int argc, char **argv) { return object_cmd(S, vehicles_of(S), argc, argv); }
int cmd_case(dmf_session *S, int argc, char **argv) { return object_cmd(S, cases_of(S), argc, argv); }

static const dmf_param *need_param(dmf_session *S, const char *name)
{
    const dmf_param *p = dmf_param_find(name);
    if (!p) cli_error(S, "unknown parameter '%.60s' (`help parameters` lists them)", name);
    return p;
}

int cmd_set(dmf_session *S, int argc, char **argv)
{
    const dmf_param *p = need_param(S, argv[1]);
    if (!p) return CMD_ERROR;
    char text[256];
    snprintf(text, sizeof text, "%s%s%s", argv[2], argc > 3 ? " " : "", argc > 3 ? argv[3] : "");
    if (dmf_param_set(p, cur_target(S), text, S->err, sizeof S->err) != 0) return CMD_ERROR;
    session_changed(S); /* applies to the next run (at once if the current one has not begun) */
    return CMD_OK;
}

/* `show` of parameters; the state topics live in show.c. */
int show_params(dmf_session *S, int argc, char **argv)
{
    static const char *const groups[] = {"all", "vehicle", "case", "settings", NULL};
    for (int i = 1; i < argc; i++) { /* check every name before printing any */
        int group = 0;
        for (int k = 0; groups[k]; k++) group |= !strcmp(argv[i], groups[k]);
        if (!group && !need_param(S, argv[i])) return CMD_ERROR;
    }
    for (int i = 1; i < argc; i++) {
        if (strcmp(argv[i], "all") == 0 || strcmp(argv[i], "vehicle") == 0 ||
            strcmp(argv[i], "case") == 0 || strcmp(argv[i], "settings") == 0) {
            int all = strcmp(argv[i], "all") == 0;
            if (all || argv[i][0] == 'v') {
                printf("vehicle %s\n", cur_vehicle(S)->name);
                show_scope(S, DMF_SCOPE_VEHICLE, cur_vehicle(S));
            }
            if (all || argv[i][0] == 'c') {
                printf("case %s\n", cur_case(S)->name);
                show_scope(S, DMF_SCOPE_CASE, cur_case(S));
            }
            if (all || argv[i][0] == 's') {
                printf("settings\n");
                show_scope(S, DMF_SCOPE_SETTINGS, &S->settings);
            }
            continue;
        }
        const dmf_param *p = need_param(S, argv[i]);
        if (!p) return CMD_ERROR;
        char value[128];
        dmf_param_format(p, cur_target(S), value, sizeof value);
        printf("%s = %s\n", p->name, value);
    }
    return CMD_OK;
}
