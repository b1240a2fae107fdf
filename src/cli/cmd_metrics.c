/* cmd_metrics.c - `metrics [ID] [VAR...]`: a run's metrics (metrics.h),
 * one row per variable (every one, or those named, then the reason for
 * each of their metrics not measured). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "table.h"
#include "dmf/metrics.h"

/* A stored run's metrics as the table holds them (no reasons). */
static int stored_metrics(dmf_session *S, dmf_store *st, int64_t id, dmf_run_metrics *m)
{
    dmf_metric_row *rows;
    size_t n;
    if (dmf_store_run_metrics(st, id, &rows, &n, S->err, sizeof S->err) != 0) return -1;
    m->window_start = m->cycle = NAN;
    m->cycle_of[0] = '\0';
    for (int k = 0; k < DMF_NVARS; k++)
        for (int j = 0; j < DMF_NMETRIC_KINDS; j++) m->var[k].value[j] = NAN, m->var[k].why[j] = NULL;
    for (size_t i = 0; i < n; i++) {
        int kind, var;
        if (strcmp(rows[i].name, "window_start") == 0) m->window_start = rows[i].value;
        else if (strcmp(rows[i].name, "window_cycle") == 0) m->cycle = rows[i].value;
        else if (dmf_metric_parse(rows[i].name, &kind, &var) == 0) m->var[var].value[kind] = rows[i].value;
    }
    free(rows);
    return 0;
}

static int has_value(const dmf_var_metrics *v)
{
    for (int j = 0; j < DMF_NMETRIC_KINDS; j++)
        if (!isnan(v->value[j])) return 1;
    return 0;
}

static void print_window(const char *which, const dmf_run_metrics *m, double t_end)
{
    if (isnan(m->window_start)) {
        printf("# %s: no whole cycle to average over\n", which);
        return;
    }
    printf("# %s: over t = %.10g .. %.10g s (", which, m->window_start, t_end);
    if (isnan(m->cycle)) printf("the last tenth: no oscillation");
    else printf("the last whole cycle, %.6g s", m->cycle);
    if (m->cycle_of[0] && !isnan(m->cycle)) printf(": %s", m->cycle_of);
    printf(")\n");
}

/* One row per variable (those named, else every one that has a value:
 * another aero model's outputs have none). */
static void print_table(const dmf_run_metrics *m, const int *vars, int nvars)
{
    char heads[2 + DMF_NMETRIC_KINDS][32];
    const char *names[2 + DMF_NMETRIC_KINDS] = {"variable", "unit"};
    for (int j = 0; j < DMF_NMETRIC_KINDS; j++) {
        const dmf_metric_kind_info *k = dmf_metric_kind_at(j);
        int unit = k->unit && k->unit[0];
        snprintf(heads[j], sizeof heads[j], "%s%s%s%s", k->name, unit ? "[" : "", unit ? k->unit : "",
                 unit ? "]" : "");
        names[2 + j] = heads[j];
    }
    cli_table t;
    table_start(&t, 2 + DMF_NMETRIC_KINDS);
    table_header(&t, names);
    int missing = 0;
    for (int i = 0; i < (nvars ? nvars : DMF_NVARS); i++) {
        int k = nvars ? vars[i] : i;
        const dmf_var_metrics *v = &m->var[k];
        if (!nvars && !has_value(v)) continue;
        table_text(&t, dmf_var_at(k)->name);
        table_text(&t, dmf_var_at(k)->unit[0] ? dmf_var_at(k)->unit : "-");
        for (int j = 0; j < DMF_NMETRIC_KINDS; j++) {
            missing |= isnan(v->value[j]);
            table_real_digits(&t, v->value[j], 7);
        }
    }
    table_print(&t);
    if (missing && !nvars) printf("# -: not measurable (NULL in the database); `metrics [ID] VAR...` says why\n");
}

/* Why the metrics of the variables named are not measured: one line per
 * reason and set of kinds ("# period, freq, zeta of vB, p: constant: ..."). */
typedef struct {
    unsigned kinds;   /* bit j: kind j */
    const char *why;
    int vars[DMF_ARGS_MAX], nvars;
} reason_line;

static void print_reasons(const dmf_run_metrics *m, const int *vars, int nvars)
{
    reason_line *lines = calloc((size_t)nvars * DMF_NMETRIC_KINDS, sizeof *lines);
    int nlines = 0;
    for (int i = 0; lines && i < nvars; i++) {
        const dmf_var_metrics *v = &m->var[vars[i]];
        unsigned done = 0;
        for (int j = 0; j < DMF_NMETRIC_KINDS; j++) {
            if (done >> j & 1 || !isnan(v->value[j])) continue;
            const char *why = v->why[j] ? v->why[j] : "not measured";
            unsigned kinds = 0;
            for (int k = j; k < DMF_NMETRIC_KINDS; k++)
                if (isnan(v->value[k]) && strcmp(v->why[k] ? v->why[k] : "not measured", why) == 0) kinds |= 1u << k;
            done |= kinds;
            int l = 0;
            while (l < nlines && !(lines[l].kinds == kinds && strcmp(lines[l].why, why) == 0)) l++;
            if (l == nlines) lines[nlines++] = (reason_line){kinds, why, {0}, 0};
            lines[l].vars[lines[l].nvars++] = vars[i];
        }
    }
    for (int l = 0; l < nlines; l++) {
        printf("#");
        for (int j = 0, first = 1; j < DMF_NMETRIC_KINDS; j++)
            if (lines[l].kinds >> j & 1) printf("%s %s", first ? "" : ",", dmf_metric_kind_at(j)->name), first = 0;
        printf(" of");
        for (int i = 0; i < lines[l].nvars; i++) printf("%s %s", i ? "," : "", dmf_var_at(lines[l].vars[i])->name);
        printf(": %s\n", lines[l].why);
    }
    free(lines);
}

int cmd_metrics(dmf_session *S, int argc, char **argv)
{
    int64_t id = 0;
    int first_var = 1;
    if (argc > 1 && (strspn(argv[1], "0123456789") == strlen(argv[1]) || is_run_ref(argv[1]))) {
        if (parse_run_id(S, argv[1], &id) != 0) return CMD_ERROR;
        first_var = 2;
    }
    int vars[DMF_ARGS_MAX], nvars = 0;
    for (int i = first_var; i < argc; i++) {
        int k = dmf_var_find(argv[i]);
        if (k < 0)
            return cli_error(S, "metrics: unknown variable '%.60s' (`help variables` lists them); "
                             "usage: metrics [ID] [VAR...]", argv[i]);
        vars[nvars++] = k;
    }
    dmf_workspace *w = &S->ws;
    if (id == 0 && w->sim && w->run_id != 0 && w->store) id = w->run_id;
    dmf_run_metrics *m = malloc(sizeof *m);
    if (!m) return cli_error(S, "out of memory");
    int rc = CMD_ERROR;
    char which[128];
    double t_end;
    if (id == 0) {
        /* The current run, not stored: from its trace. */
        if (!w->sim || w->sim->trace.n == 0) {
            cli_error(S, "metrics: no run yet (`run` one, or `metrics ID` for a stored run: `runs` lists them)");
            goto done;
        }
        const dmf_sim *sim = w->sim;
        if (dmf_trace_metrics(&sim->trace, &sim->vehicle, dmf_flap_period(&sim->vehicle, &sim->cas),
                              w->settings.metrics_tol / 100, m, S->err, sizeof S->err) != 0)
            goto done;
        snprintf(which, sizeof which, "the current run (not stored; samples from t = %.6g s)", sim->trace.s[0].t);
        t_end = sim->trace.s[sim->trace.n - 1].t;
    } else {
        dmf_store *st = session_store(S);
        dmf_run_record rec;
        if (!st || dmf_store_get_run(st, id, &rec, S->err, sizeof S->err) != 0) goto done;
        if (stored_metrics(S, st, id, m) != 0) goto done;
        if (nvars > 0) {
            /* The values stored; the reasons (and what the cycle is) from the samples again. */
            dmf_run_metrics *again = malloc(sizeof *again);
            if (!again) {
                cli_error(S, "out of memory");
                goto done;
            }
            int ok = dmf_store_metrics_of(st, id, again, S->err, sizeof S->err) == 0;
            for (int k = 0; ok && k < DMF_NVARS; k++) memcpy(m->var[k].why, again->var[k].why, sizeof m->var[k].why);
            if (ok) memcpy(m->cycle_of, again->cycle_of, sizeof m->cycle_of);
            free(again);
            if (!ok) goto done;
        }
        snprintf(which, sizeof which, "run %lld (%.40s, %s)", (long long)id, rec.case_name, rec.status);
        t_end = rec.t_end;
    }
    print_window(which, m, t_end);
    print_table(m, vars, nvars);
    print_reasons(m, vars, nvars);
    rc = CMD_OK;
done:
    free(m);
    return rc;
}
