/* store_metrics.c - a run's rows of the table metrics, KIND_VAR (metrics.h)
 * with the unit of each: computed from its samples, the trace in memory
 * at the end of an advance or the rows stored (a run whose process was
 * killed), with the run's metrics.tol as snapshotted.  NULL: not
 * measurable (`metrics ID VAR` says why). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dmf/metrics.h"
#include "store_internal.h"

/* The run's metrics.tol as a fraction (0.1 % when its snapshot has none:
 * a run of an older dymoflaps). */
static double run_tol(dmf_store *st, int64_t run)
{
    sqlite3_stmt *s;
    double tol = 0.1;
    if (sqlite3_prepare_v2(st->db, "SELECT si FROM run_params WHERE run = ?1 AND scope = 'session' "
                           "AND name = 'metrics.tol'", -1, &s, NULL) != SQLITE_OK)
        return tol / 100;
    if (sqlite3_bind_int64(s, 1, run) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW &&
        sqlite3_column_type(s, 0) != SQLITE_NULL)
        tol = sqlite3_column_double(s, 0);
    sqlite3_finalize(s);
    return tol / 100;
}

static int insert(dmf_store *st, sqlite3_stmt *s, int64_t run, const char *name, double value, const char *unit,
                  char *err, size_t n)
{
    sqlite3_reset(s);
    int b = sqlite3_bind_int64(s, 1, run);
    b |= sqlite3_bind_text(s, 2, name, -1, SQLITE_TRANSIENT);
    b |= isfinite(value) ? sqlite3_bind_double(s, 3, value) : sqlite3_bind_null(s, 3);
    b |= sqlite3_bind_text(s, 4, unit, -1, SQLITE_STATIC);
    if (b != SQLITE_OK) {
        snprintf(err, n, "database %s: cannot bind a metric: %s", st->path, sqlite3_errstr(b));
        return -1;
    }
    return sqlite3_step(s) == SQLITE_DONE ? 0 : store_fail(st, err, n, "cannot write metrics");
}

/* The rows: with m NULL only final_VAR, from final[]; else every metric of
 * m (final_VAR from final[] when given) and the window, in place of the
 * run's old rows. */
static int write_rows(dmf_store *st, int64_t run, const double *final, const dmf_run_metrics *m, char *err,
                      size_t n)
{
    sqlite3_stmt *s;
    if (m) {
        char *del = sqlite3_mprintf("DELETE FROM metrics WHERE run = %lld", (long long)run);
        int rc = del ? sqlite3_exec(st->db, del, NULL, NULL, NULL) : SQLITE_NOMEM;
        sqlite3_free(del);
        if (rc != SQLITE_OK) return store_fail(st, err, n, "cannot replace the metrics");
    }
    if (store_prepare(st, "INSERT OR REPLACE INTO metrics (run, name, value, unit) VALUES (?1, ?2, ?3, ?4)",
                      &s, err, n) != 0)
        return -1;
    int rc = 0;
    for (int k = 0; rc == 0 && k < DMF_NVARS; k++)
        for (int kind = 0; rc == 0 && kind < (m ? DMF_NMETRIC_KINDS : 1); kind++) {
            char name[96];
            dmf_metric_name(kind, k, name, sizeof name);
            double v = kind == DMF_METRIC_final && final ? final[k] : m->var[k].value[kind];
            rc = insert(st, s, run, name, v, dmf_metric_unit(kind, k), err, n);
        }
    if (rc == 0 && m) rc = insert(st, s, run, "window_start", m->window_start, "s", err, n);
    if (rc == 0 && m) rc = insert(st, s, run, "window_cycle", m->cycle, "s", err, n);
    sqlite3_finalize(s);
    return rc;
}

int store_write_metrics(dmf_store *st, int64_t run, const dmf_sim *sim, int all, char *err, size_t n)
{
    /* The final values are those of the exact final state (run_state). */
    double final[DMF_NVARS];
    dmf_sample now = sim->now;
    dmf_vars_eval(&now, &sim->vehicle, final);
    if (!all) return write_rows(st, run, final, NULL, err, n);
    dmf_run_metrics *m = malloc(sizeof *m);
    if (!m) return snprintf(err, n, "out of memory"), -1;
    int rc = dmf_trace_metrics(&sim->trace, &sim->vehicle, dmf_flap_period(&sim->vehicle, &sim->cas),
                               run_tol(st, run), m, err, n);
    if (rc == 0) rc = write_rows(st, run, final, m, err, n);
    free(m);
    return rc;
}

/* ---- from the stored samples ---------------------------------------------- */

typedef struct {
    dmf_store *st;
    int64_t run;
} stored_columns;

static int fill_from_store(void *ctx, int first, int count, double *cols, size_t n, char *err, size_t errlen)
{
    const stored_columns *sc = ctx;
    sqlite3_str *q = sqlite3_str_new(sc->st->db);
    sqlite3_str_appendall(q, "SELECT ");
    for (int j = 0; j < count; j++) sqlite3_str_appendf(q, "%s\"%w\"", j ? ", " : "", dmf_var_at(first + j)->name);
    sqlite3_str_appendall(q, " FROM samples WHERE run = ?1 ORDER BY step");
    char *sql = sqlite3_str_finish(q);
    if (!sql) return snprintf(err, errlen, "out of memory"), -1;
    sqlite3_stmt *s;
    int rc = store_prepare(sc->st, sql, &s, err, errlen);
    sqlite3_free(sql);
    if (rc != 0) return -1;
    size_t i = 0;
    if (sqlite3_bind_int64(s, 1, sc->run) == SQLITE_OK)
        while (i < n && (rc = sqlite3_step(s)) == SQLITE_ROW) {
            for (int j = 0; j < count; j++)
                cols[(size_t)j * n + i] = sqlite3_column_type(s, j) == SQLITE_NULL ? NAN : sqlite3_column_double(s, j);
            i++;
        }
    sqlite3_finalize(s);
    if (i == n) return 0;
    return store_fail(sc->st, err, errlen, "cannot read the samples of run %lld", (long long)sc->run);
}

int dmf_store_metrics_of(dmf_store *st, int64_t run, dmf_run_metrics *out, char *err, size_t n)
{
    dmf_stored_run *r = malloc(sizeof *r);
    if (!r) return snprintf(err, n, "out of memory"), -1;
    int rc = dmf_store_load_run(st, run, r, err, n);
    sqlite3_stmt *s = NULL;
    if (rc == 0) rc = store_prepare(st, "SELECT count(*) FROM sample_state WHERE run = ?1", &s, err, n);
    size_t count = 0;
    if (rc == 0 && sqlite3_bind_int64(s, 1, run) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
        count = (size_t)sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
    stored_columns sc = {st, run};
    if (rc == 0)
        rc = dmf_run_metrics_compute(count, fill_from_store, &sc, dmf_flap_period(&r->vehicle, &r->cas),
                                     run_tol(st, run), out, err, n);
    free(r);
    return rc;
}

int store_recompute_metrics(dmf_store *st, int64_t run, char *err, size_t n)
{
    dmf_run_metrics *m = malloc(sizeof *m);
    if (!m) return snprintf(err, n, "out of memory"), -1;
    int rc = dmf_store_metrics_of(st, run, m, err, n);
    if (rc == 0) rc = write_rows(st, run, NULL, m, err, n);
    free(m);
    return rc;
}
