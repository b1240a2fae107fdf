/* workspace.c - the session's vehicles and cases (one generic list for
 * both), the current run and the database it is stored in. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/run.h"

int dmf_ws_init(dmf_workspace *w, const char *db_path)
{
    memset(w, 0, sizeof *w);
    w->vehicles = calloc(1, sizeof *w->vehicles);
    w->cases = calloc(1, sizeof *w->cases);
    if (!w->vehicles || !w->cases) {
        free(w->vehicles);
        free(w->cases);
        return -1;
    }
    dmf_vehicle_defaults(&w->vehicles[0], "default");
    dmf_case_defaults(&w->cases[0], "default");
    w->nvehicles = w->ncases = 1;
    dmf_settings_defaults(&w->settings);
    snprintf(w->db_path, sizeof w->db_path, "%s", db_path);
    return 0;
}

void dmf_ws_free(dmf_workspace *w)
{
    dmf_sim_free(w->sim);
    dmf_store_close(w->store);
    free(w->vehicles);
    free(w->cases);
    memset(w, 0, sizeof *w);
}

/* ---- vehicles and cases ---------------------------------------------------- */

/* A named list: vehicles or cases, both structs starting with their name. */
typedef struct {
    dmf_kind kind;
    size_t size;
    void **items;
    int *count, *current;
} object_list;

static object_list list_of(const dmf_workspace *cw, dmf_kind k)
{
    dmf_workspace *w = (dmf_workspace *)cw; /* the list is written only by the writers below */
    object_list l = k == DMF_VEHICLES
        ? (object_list){k, sizeof(dmf_vehicle), (void **)&w->vehicles, &w->nvehicles, &w->vehicle}
        : (object_list){k, sizeof(dmf_case), (void **)&w->cases, &w->ncases, &w->cas};
    return l;
}

static char *item(const object_list *l, int i) { return (char *)*l->items + (size_t)i * l->size; }

const char *dmf_kind_name(dmf_kind k) { return k == DMF_VEHICLES ? "vehicle" : "case"; }
int dmf_ws_count(const dmf_workspace *w, dmf_kind k) { return *list_of(w, k).count; }
int dmf_ws_current(const dmf_workspace *w, dmf_kind k) { return *list_of(w, k).current; }

void *dmf_ws_item(const dmf_workspace *w, dmf_kind k, int i)
{
    object_list l = list_of(w, k);
    return i >= 0 && i < *l.count ? item(&l, i) : NULL;
}

int dmf_ws_find(const dmf_workspace *w, dmf_kind k, const char *name)
{
    object_list l = list_of(w, k);
    for (int i = 0; i < *l.count; i++)
        if (strcmp(item(&l, i), name) == 0) return i;
    return -1;
}

int dmf_ws_valid_name(dmf_kind k, const char *name, char *err, size_t n)
{
    size_t len = strlen(name);
    if (len == 0 || len >= DMF_NAME_MAX) {
        snprintf(err, n, "%s name '%.40s%s' must have 1 to %d characters", dmf_kind_name(k), name,
                 len > 40 ? "..." : "", DMF_NAME_MAX - 1);
        return 0;
    }
    /* Any text but control characters: quotes, semicolons and UTF-8 are fine
     * (the store binds names as parameters; they inject nothing). */
    for (size_t i = 0; i < len; i++) {
        unsigned char c = (unsigned char)name[i];
        if (c < 0x20 || c == 0x7f) {
            snprintf(err, n, "%s name: control character 0x%02x not allowed", dmf_kind_name(k), c);
            return 0;
        }
    }
    return 1;
}

int dmf_ws_add(dmf_workspace *w, dmf_kind k, const char *name, const void *src, char *err, size_t n)
{
    object_list l = list_of(w, k);
    if (!dmf_ws_valid_name(k, name, err, n)) return -1;
    if (dmf_ws_find(w, k, name) >= 0) {
        snprintf(err, n, "a %s named '%s' exists already", dmf_kind_name(k), name);
        return -1;
    }
    /* src may point into the list, which realloc may move. */
    char copy[sizeof(dmf_vehicle) > sizeof(dmf_case) ? sizeof(dmf_vehicle) : sizeof(dmf_case)];
    if (src) memcpy(copy, src, l.size);
    void *grown = realloc(*l.items, (size_t)(*l.count + 1) * l.size);
    if (!grown) {
        snprintf(err, n, "out of memory");
        return -1;
    }
    *l.items = grown;
    char *obj = item(&l, *l.count);
    if (src) memcpy(obj, copy, l.size);
    else if (k == DMF_VEHICLES) dmf_vehicle_defaults((dmf_vehicle *)obj, name);
    else dmf_case_defaults((dmf_case *)obj, name);
    snprintf(obj, DMF_NAME_MAX, "%s", name);
    return (*l.count)++;
}

/* Another vehicle or case is current: the run that goes on is a new one. */
static void switched(dmf_workspace *w)
{
    dmf_ws_changed(w);
    w->sim_switched = 1;
}

void dmf_ws_use(dmf_workspace *w, dmf_kind k, int i)
{
    object_list l = list_of(w, k);
    if (*l.current != i) switched(w);
    *l.current = i;
}

int dmf_ws_put(dmf_workspace *w, dmf_kind k, const void *obj, char *err, size_t n)
{
    object_list l = list_of(w, k);
    int i = dmf_ws_find(w, k, (const char *)obj);
    if (i >= 0) memcpy(item(&l, i), obj, l.size);
    else if ((i = dmf_ws_add(w, k, (const char *)obj, obj, err, n)) < 0) return -1;
    *l.current = i;
    switched(w); /* a loaded object, even under the current name, is another one */
    return 0;
}

int dmf_ws_delete(dmf_workspace *w, dmf_kind k, int i, char *err, size_t n)
{
    object_list l = list_of(w, k);
    if (i == *l.current) {
        snprintf(err, n, "%s '%s' is in use: `%s use` another one first", dmf_kind_name(k),
                 item(&l, i), dmf_kind_name(k));
        return -1;
    }
    memmove(item(&l, i), item(&l, i + 1), (size_t)(*l.count - i - 1) * l.size);
    (*l.count)--;
    if (*l.current > i) (*l.current)--;
    return 0;
}

dmf_vehicle *dmf_ws_vehicle(const dmf_workspace *w) { return &w->vehicles[w->vehicle]; }
dmf_case *dmf_ws_case(const dmf_workspace *w) { return &w->cases[w->cas]; }

dmf_param_target dmf_ws_target(dmf_workspace *w)
{
    dmf_param_target t = {dmf_ws_vehicle(w), dmf_ws_case(w), &w->settings};
    return t;
}

void dmf_ws_changed(dmf_workspace *w) { w->sim_stale = 1; }

/* ---- the current run ------------------------------------------------------- */

void dmf_ws_new_sim(dmf_workspace *w, dmf_sim *sim)
{
    dmf_sim_free(w->sim);
    w->sim = sim;
    w->sim_stale = 0;
    w->sim_switched = 0;
    w->run_id = 0; /* a new run: stored afresh when it first advances */
    w->aero_warned = 0;
    w->run_written = 0;
    w->sim_detached = 0;
    w->began_vehicle = *dmf_ws_vehicle(w);
    w->began_case = *dmf_ws_case(w);
    w->edits_noted = 0;
}

static dmf_sim *rebuild(dmf_workspace *w, char *err, size_t n)
{
    const dmf_vehicle *v = dmf_ws_vehicle(w);
    const dmf_case *c = dmf_ws_case(w);
    dmf_sim *sim = dmf_ws_build_sim(w, v, c, dmf_recording_for(&w->settings, v, c), err, n);
    if (sim) dmf_ws_new_sim(w, sim);
    return w->setup_signal ? NULL : sim;
}

dmf_sim *dmf_ws_sim(dmf_workspace *w, char *err, size_t n)
{
    if (w->sim && !w->sim_stale) return w->sim;
    if (w->sim && w->sim->step > 0 && !w->sim_switched) return w->sim; /* edits wait for a reset */
    return rebuild(w, err, n);
}

dmf_sim *dmf_ws_reset(dmf_workspace *w, char *err, size_t n)
{
    dmf_sim_free(w->sim);
    w->sim = NULL;
    w->sim_stale = 0;
    return rebuild(w, err, n);
}

/* The same value: exactly (SI), or both auto, or the same text. */
static int same_value(const dmf_param *p, dmf_param_target a, dmf_param_target b)
{
    if (p->type == DMF_P_TEXT) return strcmp(dmf_param_text(p, a), dmf_param_text(p, b)) == 0;
    double x = dmf_param_get_si(p, a), y = dmf_param_get_si(p, b);
    return x == y || (isnan(x) && isnan(y));
}

int dmf_ws_edits(dmf_workspace *w, char *buf, size_t n)
{
    static const struct { dmf_kind kind; dmf_scope scope; } parts[] = {
        {DMF_VEHICLES, DMF_SCOPE_VEHICLE}, {DMF_CASES, DMF_SCOPE_CASE}};
    if (buf && n) buf[0] = '\0';
    if (!w->sim || w->sim->step == 0 || w->sim_switched) return 0;
    dmf_param_target now = dmf_ws_target(w), began = {&w->began_vehicle, &w->began_case, &w->settings};
    int count = 0;
    size_t len = 0; /* of buf's text: "vehicle 'NAME' (P, P) and case 'NAME' (P)" */
    for (int k = 0; k < 2; k++) {
        int in_part = 0;
        for (int i = 0; i < dmf_param_count(); i++) {
            const dmf_param *p = dmf_param_at(i);
            if (p->scope != parts[k].scope || same_value(p, now, began)) continue;
            if (buf && len < n && in_part)
                len += (size_t)snprintf(buf + len, n - len, ", %s", p->name);
            else if (buf && len < n)
                len += (size_t)snprintf(buf + len, n - len, "%s%s '%s' (%s", count ? ") and " : "",
                                        dmf_kind_name(parts[k].kind),
                                        (char *)dmf_ws_item(w, parts[k].kind, dmf_ws_current(w, parts[k].kind)),
                                        p->name);
            in_part++;
            count++;
        }
    }
    if (buf && count && len < n) snprintf(buf + len, n - len, ")");
    return count;
}

/* ---- the database ------------------------------------------------------------ */

dmf_store *dmf_ws_store(dmf_workspace *w, char *err, size_t n)
{
    if (w->store) return w->store;
    if (w->db_failed) {
        snprintf(err, n, "no database open (%.900s); `db open FILE` opens one", w->db_failed_why);
        return NULL;
    }
    if (dmf_store_open(&w->store, w->db_path, err, n) != 0) {
        w->db_failed = 1;
        snprintf(w->db_failed_why, sizeof w->db_failed_why, "%.900s", err);
        return NULL;
    }
    return w->store;
}

/* The current run's record lives in the file it was started in: after a
 * switch it is no longer stored (a run that has not begun is stored afresh). */
static void forget_run_record(dmf_workspace *w)
{
    w->run_id = 0;
    w->sim_detached = w->sim && w->sim->step > 0;
}

int dmf_ws_open_db(dmf_workspace *w, const char *path, char *err, size_t n)
{
    dmf_store *st;
    if (dmf_store_open(&st, path, err, n) != 0) return -1;
    dmf_store_close(w->store);
    w->store = st;
    w->db_failed = 0;
    snprintf(w->db_path, sizeof w->db_path, "%s", path);
    forget_run_record(w);
    return 0;
}

void dmf_ws_close_db(dmf_workspace *w)
{
    dmf_store_close(w->store);
    w->store = NULL;
    w->db_failed = 1;
    snprintf(w->db_failed_why, sizeof w->db_failed_why, "closed with `db close`");
    forget_run_record(w);
}

void dmf_ws_run_deleted(dmf_workspace *w, int64_t id)
{
    if (id != w->run_id) return;
    w->run_id = 0;
    w->sim_detached = 1;
}
