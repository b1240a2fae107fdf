/* store_query.c - reading runs back: typed rows for the tables, the
 * comparisons and the plots, and the CSV export.  Every value is bound;
 * only column names from the variable list are written into SQL text. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/vars.h"
#include "store_internal.h"

/* ---- binding and reading columns ----------------------------------------- */

static int bound(dmf_store *st, int rc, int k, char *err, size_t n)
{
    if (rc == SQLITE_OK) return 0;
    snprintf(err, n, "database %s: cannot bind query parameter %d: %s", st->path, k, sqlite3_errstr(rc));
    return -1;
}

static int bind_id(dmf_store *st, sqlite3_stmt *s, int k, int64_t v, char *err, size_t n)
{
    return bound(st, sqlite3_bind_int64(s, k, v), k, err, n);
}

static int bind_text(dmf_store *st, sqlite3_stmt *s, int k, const char *v, char *err, size_t n)
{
    return bound(st, sqlite3_bind_text(s, k, v, -1, SQLITE_TRANSIENT), k, err, n);
}

static void col_text(sqlite3_stmt *s, int i, char *buf, size_t n)
{
    const char *v = (const char *)sqlite3_column_text(s, i);
    snprintf(buf, n, "%s", v ? v : "");
}

static double col_real(sqlite3_stmt *s, int i)
{
    return sqlite3_column_type(s, i) == SQLITE_NULL ? NAN : sqlite3_column_double(s, i);
}

static int64_t col_int(sqlite3_stmt *s, int i)
{
    return sqlite3_column_type(s, i) == SQLITE_NULL ? -1 : (int64_t)sqlite3_column_int64(s, i);
}

static void col_value(sqlite3_stmt *s, int i, dmf_store_value *v)
{
    int type = sqlite3_column_type(s, i);
    v->type = type == SQLITE_NULL ? DMF_VALUE_NULL : type == SQLITE_TEXT ? DMF_VALUE_TEXT : DMF_VALUE_REAL;
    v->real = type == SQLITE_NULL ? NAN : sqlite3_column_double(s, i);
    if (type == SQLITE_TEXT) col_text(s, i, v->text, sizeof v->text);
    else v->text[0] = '\0';
}

/* Room for one more element of size `size` in *arr (capacity *cap). */
static void *grow(void **arr, size_t *cap, size_t used, size_t size)
{
    if (used == *cap) {
        size_t c = *cap ? *cap * 2 : 16;
        void *a = realloc(*arr, c * size);
        if (!a) return NULL;
        *arr = a;
        *cap = c;
    }
    return (char *)*arr + used * size;
}

/* Step s to the end, turning each row into an element with `row`; frees
 * the array on failure.  Finalizes s. */
typedef void (*row_fn)(sqlite3_stmt *s, void *out);

static int collect(dmf_store *st, sqlite3_stmt *s, size_t size, row_fn row, void **out, size_t *nout,
                   char *err, size_t n)
{
    void *arr = NULL;
    size_t cap = 0, used = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        void *e = grow(&arr, &cap, used, size);
        if (!e) {
            sqlite3_finalize(s);
            free(arr);
            snprintf(err, n, "database %s: out of memory", st->path);
            return -1;
        }
        row(s, e);
        used++;
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(arr);
        return store_fail(st, err, n, "query failed");
    }
    *out = arr;
    *nout = used;
    return 0;
}

/* SQL from a format (sqlite3_str: no fixed buffer); NULL with err set. */
static char *sql_finish(dmf_store *st, sqlite3_str *q, char *err, size_t n)
{
    int rc = sqlite3_str_errcode(q);
    char *sql = sqlite3_str_finish(q);
    if (rc == SQLITE_OK && sql) return sql;
    sqlite3_free(sql);
    snprintf(err, n, "database %s: cannot build a query: %s", st->path, sqlite3_errstr(rc ? rc : SQLITE_NOMEM));
    return NULL;
}

/* Prepare SQL built with sqlite3_str, then free it. */
static int prepare_built(dmf_store *st, sqlite3_str *q, sqlite3_stmt **s, char *err, size_t n)
{
    char *sql = sql_finish(st, q, err, n);
    if (!sql) return -1;
    int rc = store_prepare(st, sql, s, err, n);
    sqlite3_free(sql);
    return rc;
}

/* ", name1, name2, ..." of sample columns; unknown names are refused. */
static int append_columns(dmf_store *st, sqlite3_str *q, const char *const *vars, int nvars,
                          char *err, size_t n)
{
    for (int i = 0; i < nvars; i++) {
        if (dmf_var_find(vars[i]) < 0) {
            snprintf(err, n, "database %s: no sample column '%.60s'", st->path, vars[i]);
            return -1;
        }
        sqlite3_str_appendf(q, "%s\"%w\"", i ? ", " : "", vars[i]);
    }
    return 0;
}

static int run_missing(dmf_store *st, int64_t run, char *err, size_t n)
{
    snprintf(err, n, "database %s has no run %lld (`runs` lists them)", st->path, (long long)run);
    return -1;
}

/* Rows of a query whose only parameter ?1 is an integer (a run id, a count). */
static int rows_with_int(dmf_store *st, const char *sql, int64_t v, size_t size, row_fn row,
                       void **out, size_t *nout, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, sql, &s, err, n) != 0) return -1;
    if (bind_id(st, s, 1, v, err, n) != 0) {
        sqlite3_finalize(s);
        return -1;
    }
    return collect(st, s, size, row, out, nout, err, n);
}

/* ---- runs ------------------------------------------------------------------ */

#define RECORD_COLUMNS "id, case_name, vehicle_name, stepper, aero, dt, t_end, steps, store_every, " \
                       "status, message, wall_time, version, started_at, finished_at, store_dt, " \
                       "writer_pid, writer_start, writer_host, writer_boot"

static void record_row(sqlite3_stmt *s, void *out)
{
    dmf_run_record *r = out;
    r->id = col_int(s, 0);
    col_text(s, 1, r->case_name, sizeof r->case_name);
    col_text(s, 2, r->vehicle_name, sizeof r->vehicle_name);
    col_text(s, 3, r->stepper, sizeof r->stepper);
    col_text(s, 4, r->aero, sizeof r->aero);
    r->dt = col_real(s, 5);
    r->t_end = col_real(s, 6);
    r->steps = col_int(s, 7);
    r->store_every = col_int(s, 8);
    col_text(s, 9, r->status, sizeof r->status);
    col_text(s, 10, r->message, sizeof r->message);
    r->wall_time = col_real(s, 11);
    col_text(s, 12, r->version, sizeof r->version);
    col_text(s, 13, r->started_at, sizeof r->started_at);
    col_text(s, 14, r->finished_at, sizeof r->finished_at);
    r->store_dt = col_real(s, 15);
    r->writer.pid = col_int(s, 16);
    r->writer.start = col_int(s, 17);
    col_text(s, 18, r->writer.host, sizeof r->writer.host);
    col_text(s, 19, r->writer.boot, sizeof r->writer.boot);
}

/* A 'running' run whose writer is gone reads as what it is, interrupted
 * (dmf_store_open marks it so in a file it may write). */
static void present(const dmf_store *st, dmf_run_record *r, size_t nr)
{
    for (size_t i = 0; i < nr; i++)
        if (strcmp(r[i].status, "running") == 0 && store_writer_gone(st, &r[i].writer, r[i].message, sizeof r[i].message))
            snprintf(r[i].status, sizeof r[i].status, "interrupted");
}

int dmf_store_list_runs(dmf_store *st, const char *case_name, int64_t last, dmf_run_record **runs,
                        size_t *nruns, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT * FROM (SELECT id, case_name, vehicle_name, stepper, aero, dt, t_end, "
                      "steps, store_every, status, message, round(wall_time, 4), version, started_at, "
                      "finished_at, store_dt, writer_pid, writer_start, writer_host, writer_boot FROM runs "
                      "WHERE ?1 = '' OR case_name = ?1 ORDER BY id DESC LIMIT ?2) ORDER BY id", &s, err, n) != 0)
        return -1;
    if (bind_text(st, s, 1, case_name ? case_name : "", err, n) != 0 ||
        bind_id(st, s, 2, last > 0 ? last : -1, err, n) != 0) {
        sqlite3_finalize(s);
        return -1;
    }
    if (collect(st, s, sizeof **runs, record_row, (void **)runs, nruns, err, n) != 0) return -1;
    present(st, *runs, *nruns);
    return 0;
}

int dmf_store_get_run(dmf_store *st, int64_t run, dmf_run_record *out, char *err, size_t n)
{
    dmf_run_record *r;
    size_t nr;
    if (rows_with_int(st, "SELECT " RECORD_COLUMNS " FROM runs WHERE id = ?1", run, sizeof *r, record_row,
                      (void **)&r, &nr, err, n) != 0)
        return -1;
    present(st, r, nr);
    if (nr == 1) *out = *r;
    free(r);
    return nr == 1 ? 0 : run_missing(st, run, err, n);
}

static void id_row(sqlite3_stmt *s, void *out)
{
    *(int64_t *)out = col_int(s, 0);
}

int dmf_store_last_runs(dmf_store *st, int want, int64_t *ids, int *count, char *err, size_t n)
{
    int64_t *got;
    size_t ngot;
    if (rows_with_int(st, "SELECT id FROM (SELECT id FROM runs ORDER BY id DESC LIMIT ?1) ORDER BY id", want,
                      sizeof *got, id_row, (void **)&got, &ngot, err, n) != 0)
        return -1;
    *count = 0;
    for (size_t i = 0; i < ngot && *count < want; i++) ids[(*count)++] = got[i];
    free(got);
    return 0;
}

/* ---- a run's metrics and parameters ----------------------------------------- */

static void metric_row(sqlite3_stmt *s, void *out)
{
    dmf_metric_row *m = out;
    col_text(s, 0, m->name, sizeof m->name);
    m->value = col_real(s, 1);
    col_text(s, 2, m->unit, sizeof m->unit);
}

static void param_row(sqlite3_stmt *s, void *out)
{
    dmf_param_row *p = out;
    col_text(s, 0, p->scope, sizeof p->scope);
    col_text(s, 1, p->name, sizeof p->name);
    col_value(s, 2, &p->value);
    col_text(s, 3, p->unit, sizeof p->unit);
}

int dmf_store_run_metrics(dmf_store *st, int64_t run, dmf_metric_row **rows, size_t *nrows,
                          char *err, size_t n)
{
    return rows_with_int(st, "SELECT name, value, unit FROM metrics WHERE run = ?1 ORDER BY name", run,
                       sizeof **rows, metric_row, (void **)rows, nrows, err, n);
}

int dmf_store_run_params(dmf_store *st, int64_t run, dmf_param_row **rows, size_t *nrows,
                         char *err, size_t n)
{
    return rows_with_int(st, "SELECT scope, name, coalesce(text, value), unit FROM run_params "
                       "WHERE run = ?1 ORDER BY scope DESC, rowid", run, sizeof **rows, param_row,
                       (void **)rows, nrows, err, n);
}

/* ---- compare ------------------------------------------------------------------ */

/* Run the comparison query (columns scope, name, unit, then one value per
 * run, then whether they differ; ids bound to ?1..?nruns); rows and
 * values end in one allocation. */
static int compare(dmf_store *st, sqlite3_str *q, const int64_t *runs, int nruns,
                   dmf_compare_row **rows, size_t *nrows, char *err, size_t n)
{
    if (nruns < 2) {
        sqlite3_free(sqlite3_str_finish(q));
        return snprintf(err, n, "compare: at least two runs"), -1;
    }
    sqlite3_stmt *s;
    if (prepare_built(st, q, &s, err, n) != 0) return -1;
    for (int k = 0; k < nruns; k++)
        if (bind_id(st, s, k + 1, runs[k], err, n) != 0) {
            sqlite3_finalize(s);
            return -1;
        }
    size_t vsize = sizeof(dmf_store_value) * (size_t)nruns, used = 0, cap = 0;
    char *buf = NULL; /* per row: the row, then its values */
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        char *e = grow((void **)&buf, &cap, used, sizeof(dmf_compare_row) + vsize);
        if (!e) break;
        dmf_compare_row *r = (dmf_compare_row *)e;
        col_text(s, 0, r->scope, sizeof r->scope);
        col_text(s, 1, r->name, sizeof r->name);
        col_text(s, 2, r->unit, sizeof r->unit);
        for (int k = 0; k < nruns; k++) col_value(s, 3 + k, (dmf_store_value *)(e + sizeof *r) + k);
        r->differs = sqlite3_column_int(s, 3 + nruns);
        used++;
    }
    sqlite3_finalize(s);
    dmf_compare_row *all = rc == SQLITE_DONE ? malloc(used * (sizeof *all + vsize) + 1) : NULL;
    if (!all) {
        free(buf);
        if (rc == SQLITE_DONE || rc == SQLITE_ROW) return snprintf(err, n, "database %s: out of memory", st->path), -1;
        return store_fail(st, err, n, "query failed");
    }
    /* Rows first (an array), then the values. */
    char *vals = (char *)(all + used);
    for (size_t i = 0; i < used; i++) {
        char *e = buf + i * (sizeof *all + vsize);
        all[i] = *(dmf_compare_row *)e;
        all[i].values = (dmf_store_value *)(vals + i * vsize);
        memcpy(all[i].values, e + sizeof *all, vsize);
    }
    free(buf);
    *rows = all;
    *nrows = used;
    return 0;
}

/* The comparison query: for each key (scope, name, unit, o) of the runs'
 * rows in `keys` (whose "%s" is the run ids), the value in each run from
 * `value` (a format taking ?k), whether any differs (IS NOT: a type, a bit
 * or a NULL), sorted by `order`. */
static int compare_query(dmf_store *st, const char *keys, const char *value, const char *order,
                         const int64_t *runs, int nruns, dmf_compare_row **rows, size_t *nrows,
                         char *err, size_t n)
{
    sqlite3_str *q = sqlite3_str_new(st->db), *ids = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "SELECT scope, name, unit");
    for (int k = 1; k <= nruns; k++) sqlite3_str_appendf(q, ", v%d", k);
    for (int k = 2; k <= nruns; k++) sqlite3_str_appendf(q, "%sv1 IS NOT v%d", k > 2 ? " OR " : ", ", k);
    sqlite3_str_appendall(q, " FROM (SELECT k.scope AS scope, k.name AS name, k.unit AS unit, k.o AS o");
    for (int k = 1; k <= nruns; k++) {
        sqlite3_str_appendall(q, ", (");
        sqlite3_str_appendf(q, value, k);
        sqlite3_str_appendf(q, ") AS v%d", k);
        sqlite3_str_appendf(ids, "%s?%d", k > 1 ? ", " : "", k);
    }
    char *idlist = sql_finish(st, ids, err, n);
    if (!idlist) {
        sqlite3_free(sqlite3_str_finish(q));
        return -1;
    }
    sqlite3_str_appendall(q, " FROM (");
    sqlite3_str_appendf(q, keys, idlist);
    sqlite3_str_appendf(q, ") k) ORDER BY %s", order);
    sqlite3_free(idlist);
    return compare(st, q, runs, nruns, rows, nrows, err, n);
}

int dmf_store_compare_params(dmf_store *st, const int64_t *runs, int nruns, dmf_compare_row **rows,
                             size_t *nrows, char *err, size_t n)
{
    /* In the snapshot's order: the scopes as `run show`, table order within. */
    return compare_query(st, "SELECT scope, name, unit, min(rowid) AS o FROM run_params WHERE run IN (%s) "
                         "GROUP BY scope, name, unit",
                         "SELECT coalesce(text, value) FROM run_params p WHERE p.run = ?%d "
                         "AND p.scope = k.scope AND p.name = k.name",
                         "scope DESC, o", runs, nruns, rows, nrows, err, n);
}

int dmf_store_compare_metrics(dmf_store *st, const int64_t *runs, int nruns, dmf_compare_row **rows,
                              size_t *nrows, char *err, size_t n)
{
    return compare_query(st, "SELECT DISTINCT '' AS scope, name, unit, 0 AS o FROM metrics WHERE run IN (%s)",
                         "SELECT value FROM metrics m WHERE m.run = ?%d AND m.name = k.name",
                         "name", runs, nruns, rows, nrows, err, n);
}

/* ---- plots ------------------------------------------------------------------- */

int dmf_store_samples(dmf_store *st, int64_t run, const char *const *vars, int nvars, long max_rows,
                      double **rows, long *nrows, char *err, size_t n)
{
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "SELECT ");
    if (append_columns(st, q, vars, nvars, err, n) != 0) {
        sqlite3_free(sqlite3_str_finish(q));
        return -1;
    }
    /* Every k-th row, so that at most max_rows come back: picked in
     * sample_state, which is cheap to count and number. */
    sqlite3_str_appendall(q, " FROM samples WHERE run = ?1 AND step IN (SELECT step FROM (SELECT step, "
                          "row_number() OVER (ORDER BY step) AS k_ FROM sample_state WHERE run = ?1) "
                          "WHERE (k_ - 1) % (1 + (SELECT count(*) FROM sample_state WHERE run = ?1) / ?2) = 0) "
                          "ORDER BY step");
    sqlite3_stmt *s;
    if (prepare_built(st, q, &s, err, n) != 0) return -1;
    if (bind_id(st, s, 1, run, err, n) != 0 || bind_id(st, s, 2, max_rows > 0 ? max_rows : INT64_MAX, err, n) != 0) {
        sqlite3_finalize(s);
        return -1;
    }
    double *v = NULL;
    size_t cap = 0, used = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        double *row = grow((void **)&v, &cap, used, sizeof *v * (size_t)nvars);
        if (!row) break;
        for (int i = 0; i < nvars; i++) row[i] = col_real(s, i);
        used++;
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
        free(v);
        return rc == SQLITE_ROW ? (snprintf(err, n, "database %s: out of memory", st->path), -1)
                                : store_fail(st, err, n, "cannot read samples");
    }
    *rows = v;
    *nrows = (long)used;
    return 0;
}

int dmf_store_run_values(dmf_store *st, int64_t run, const char *param, const char *const *metrics,
                         int nmetrics, double *out, char *err, size_t n)
{
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "SELECT (SELECT coalesce(value, si) FROM run_params WHERE run = ?1 AND name = ?2)");
    for (int k = 0; k < nmetrics; k++)
        sqlite3_str_appendf(q, ", (SELECT value FROM metrics WHERE run = ?1 AND name = ?%d)", k + 3);
    sqlite3_stmt *s;
    if (prepare_built(st, q, &s, err, n) != 0) return -1;
    int bad = bind_id(st, s, 1, run, err, n) || bind_text(st, s, 2, param, err, n);
    for (int k = 0; k < nmetrics && !bad; k++) bad = bind_text(st, s, k + 3, metrics[k], err, n);
    int rc = bad ? SQLITE_ERROR : sqlite3_step(s);
    for (int k = 0; rc == SQLITE_ROW && k <= nmetrics; k++) out[k] = col_real(s, k);
    sqlite3_finalize(s);
    if (bad) return -1;
    return rc == SQLITE_ROW ? 0 : store_fail(st, err, n, "cannot read metrics");
}

/* ---- CSV ------------------------------------------------------------------------ */

int dmf_store_export_csv(dmf_store *st, int64_t run, const char *path, long *nrows, char *err, size_t n)
{
    long rows = 0;
    dmf_run_record r;
    if (dmf_store_get_run(st, run, &r, err, n) != 0) {
        snprintf(err, n, "database %s has no run %lld", st->path, (long long)run);
        return -1;
    }
    const char *names[DMF_NVARS];
    for (int i = 0; i < DMF_NVARS; i++) names[i] = dmf_var_at(i)->name;
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "SELECT step, ");
    if (append_columns(st, q, names, DMF_NVARS, err, n) != 0) {
        sqlite3_free(sqlite3_str_finish(q));
        return -1;
    }
    sqlite3_str_appendall(q, " FROM samples WHERE run = ?1 ORDER BY step");
    sqlite3_stmt *s;
    if (prepare_built(st, q, &s, err, n) != 0) return -1;
    if (bind_id(st, s, 1, run, err, n) != 0) {
        sqlite3_finalize(s);
        return -1;
    }
    FILE *f = fopen(path, "w");
    if (!f) {
        sqlite3_finalize(s);
        snprintf(err, n, "cannot write '%s': %s", path, strerror(errno));
        return -1;
    }
    fprintf(f, "step");
    for (int i = 0; i < DMF_NVARS; i++)
        fprintf(f, ",%s[%s]", dmf_var_at(i)->name, dmf_var_at(i)->unit[0] ? dmf_var_at(i)->unit : "-");
    fprintf(f, "\n");
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        fprintf(f, "%lld", (long long)sqlite3_column_int64(s, 0));
        for (int i = 0; i < DMF_NVARS; i++) /* NULL: a model that did not fly */
            if (sqlite3_column_type(s, i + 1) == SQLITE_NULL) fputc(',', f);
            else fprintf(f, ",%.17g", sqlite3_column_double(s, i + 1));
        fprintf(f, "\n");
        rows++;
    }
    sqlite3_finalize(s);
    int werr = ferror(f);
    if (fclose(f) != 0 || werr) {
        snprintf(err, n, "cannot write '%s': %s", path, strerror(errno));
        return -1;
    }
    if (nrows) *nrows = rows;
    return rc == SQLITE_DONE ? 0 : store_fail(st, err, n, "cannot read samples");
}

/* ---- names: saved vehicles and cases, run ids, metric names ------------------- */

static void name_row(sqlite3_stmt *s, void *out)
{
    dmf_store_name *r = out;
    col_text(s, 0, r->name, sizeof r->name);
    col_text(s, 1, r->saved_at, sizeof r->saved_at);
}

int dmf_store_names(dmf_store *st, dmf_store_names_of which, dmf_store_name **names, size_t *n,
                    char *err, size_t errlen)
{
    static const char *const sql[] = {
        [DMF_NAMES_VEHICLES] = "SELECT name, saved_at FROM vehicles ORDER BY name",
        [DMF_NAMES_CASES] = "SELECT name, saved_at FROM cases ORDER BY name",
        [DMF_NAMES_RUNS] = "SELECT id, '' FROM runs ORDER BY id",
        [DMF_NAMES_METRICS] = "SELECT DISTINCT name, '' FROM metrics ORDER BY name",
    };
    sqlite3_stmt *s;
    if (store_prepare(st, sql[which], &s, err, errlen) != 0) return -1;
    return collect(st, s, sizeof **names, name_row, (void **)names, n, err, errlen);
}

/* ---- sweeps ---------------------------------------------------------------------- */

int dmf_sweep_point_missing(const char *status)
{
    return !strcmp(status, "pending") || !strcmp(status, "running") || !strcmp(status, "interrupted") ||
           !strcmp(status, "killed");
}

int dmf_sweep_point_finished(const char *status)
{
    return !strcmp(status, "complete") || !strcmp(status, "stopped") || !strcmp(status, "ground");
}

#define SWEEP_COLUMNS "id, uuid, name, command, vehicle_name, case_name, run_time, points, status, " \
    "started_at, finished_at, " \
    "(SELECT count(*) FROM sweep_points p WHERE p.sweep = w.id AND p.status IN ('complete', 'stopped', 'ground')), " \
    "(SELECT count(*) FROM sweep_points p WHERE p.sweep = w.id AND p.status IN ('diverged', 'error')), " \
    "(SELECT count(*) FROM sweep_points p WHERE p.sweep = w.id AND " \
    "p.status IN ('pending', 'running', 'interrupted', 'killed')), slurm_dir, slurm_jobs, " \
    "writer_pid, writer_start, writer_host, writer_boot, start = 'trim'"

static void sweep_row(sqlite3_stmt *s, void *out)
{
    dmf_sweep_record *r = out;
    r->id = col_int(s, 0);
    col_text(s, 1, r->uuid, sizeof r->uuid);
    col_text(s, 2, r->name, sizeof r->name);
    col_text(s, 3, r->command, sizeof r->command);
    col_text(s, 4, r->vehicle_name, sizeof r->vehicle_name);
    col_text(s, 5, r->case_name, sizeof r->case_name);
    r->run_time = col_real(s, 6);
    r->points = (long)col_int(s, 7);
    col_text(s, 8, r->status, sizeof r->status);
    col_text(s, 9, r->started_at, sizeof r->started_at);
    col_text(s, 10, r->finished_at, sizeof r->finished_at);
    r->complete = (long)col_int(s, 11);
    r->failed = (long)col_int(s, 12);
    r->missing = (long)col_int(s, 13);
    col_text(s, 14, r->slurm_dir, sizeof r->slurm_dir);
    col_text(s, 15, r->slurm_jobs, sizeof r->slurm_jobs);
    dmf_run_writer w;
    w.pid = col_int(s, 16);
    w.start = col_int(s, 17);
    col_text(s, 18, w.host, sizeof w.host);
    col_text(s, 19, w.boot, sizeof w.boot);
    r->writer = w;
    r->trim = col_int(s, 20) != 0;
}

/* A 'running' sweep whose process is gone (killed, a reboot) reads as interrupted. */
static void present_sweeps(const dmf_store *st, dmf_sweep_record *r, size_t nr)
{
    char why[512];
    for (size_t i = 0; i < nr; i++)
        if (!strcmp(r[i].status, "running") && store_writer_gone(st, &r[i].writer, why, sizeof why))
            snprintf(r[i].status, sizeof r[i].status, "interrupted");
}

int dmf_store_list_sweeps(dmf_store *st, dmf_sweep_record **rows, size_t *nrows, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT " SWEEP_COLUMNS " FROM sweeps w ORDER BY id", &s, err, n) != 0) return -1;
    if (collect(st, s, sizeof **rows, sweep_row, (void **)rows, nrows, err, n) != 0) return -1;
    present_sweeps(st, *rows, *nrows);
    return 0;
}

int dmf_store_get_sweep(dmf_store *st, int64_t id, dmf_sweep_record *out, char *err, size_t n)
{
    dmf_sweep_record *r;
    size_t nr;
    if (rows_with_int(st, "SELECT " SWEEP_COLUMNS " FROM sweeps w WHERE id = ?1", id, sizeof *r, sweep_row,
                      (void **)&r, &nr, err, n) != 0)
        return -1;
    if (nr == 1) {
        present_sweeps(st, r, nr);
        *out = *r;
    }
    free(r);
    if (nr == 1) return 0;
    snprintf(err, n, "database %s has no sweep %lld (`sweeps` lists them)", st->path, (long long)id);
    return -1;
}

/* One row per point and value, in point order: point, run, status, message, name, text, value, unit. */
static void point_value_row(sqlite3_stmt *s, void *out)
{
    dmf_sweep_point *p = out;
    p->point = (long)col_int(s, 0);
    p->run = col_int(s, 1);
    if (p->run < 0) p->run = 0;
    col_text(s, 2, p->status, sizeof p->status);
    col_text(s, 3, p->message, sizeof p->message);
    dmf_sweep_value *v = &p->values[0];
    col_text(s, 4, v->name, sizeof v->name);
    col_text(s, 5, v->text, sizeof v->text);
    v->value = col_real(s, 6);
    col_text(s, 7, v->unit, sizeof v->unit);
    p->nvalues = sqlite3_column_type(s, 4) == SQLITE_NULL ? 0 : 1;
}

int dmf_store_sweep_points(dmf_store *st, int64_t id, dmf_sweep_point **rows, size_t *nrows, char *err,
                           size_t n)
{
    dmf_sweep_record rec;
    if (dmf_store_get_sweep(st, id, &rec, err, n) != 0) return -1;
    dmf_sweep_point *flat;
    size_t nflat;
    if (rows_with_int(st, "SELECT p.point, p.run, p.status, p.message, v.name, v.text, v.value, v.unit "
                      "FROM sweep_points p LEFT JOIN sweep_values v ON v.sweep = p.sweep AND v.point = p.point "
                      "WHERE p.sweep = ?1 ORDER BY p.point, v.k", id, sizeof *flat, point_value_row,
                      (void **)&flat, &nflat, err, n) != 0)
        return -1;
    /* Fold the rows of a point into one. */
    size_t used = 0;
    for (size_t i = 0; i < nflat; i++) {
        if (used > 0 && flat[used - 1].point == flat[i].point) {
            dmf_sweep_point *p = &flat[used - 1];
            if (flat[i].nvalues && p->nvalues < DMF_SWEEP_MAX_PARAMS) p->values[p->nvalues++] = flat[i].values[0];
        } else {
            flat[used++] = flat[i];
        }
    }
    *rows = flat;
    *nrows = used;
    return 0;
}

int dmf_store_sweep_by_uuid(dmf_store *st, const char *uuid, int64_t *id, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT id FROM sweeps WHERE uuid = ?1", &s, err, n) != 0) return -1;
    if (bind_text(st, s, 1, uuid, err, n) != 0) {
        sqlite3_finalize(s);
        return -1;
    }
    int rc = sqlite3_step(s);
    *id = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : 0;
    sqlite3_finalize(s);
    return rc == SQLITE_ROW || rc == SQLITE_DONE ? 0 : store_fail(st, err, n, "cannot read sweeps");
}
