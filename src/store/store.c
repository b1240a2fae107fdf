/* store.c - the SQLite store.  Prepared statements with bound parameters
 * only; WAL journal and a busy timeout so that two processes can write;
 * each write is one short transaction, so a killed process leaves either
 * nothing or a consistent run. */
#include <math.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "dmf/param.h"
#include "dmf/store.h"
#include "dmf/uvlm.h"
#include "dmf/vars.h"
#include "store_internal.h"

#define BUSY_TIMEOUT_MS 10000
#define DMF_XSTR(x) #x
#define DMF_STR(x) DMF_XSTR(x)

const char *dmf_store_path(const dmf_store *st) { return st->path; }

int store_fail(dmf_store *st, char *err, size_t n, const char *fmt, ...)
{
    int sys = sqlite3_system_errno(st->db); /* e.g. EFBIG, ENOSPC, EACCES */
    char what[256];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    snprintf(err, n, "database %s: %s: %s%s%s", st->path, what, sqlite3_errmsg(st->db),
             sys ? ": " : "", sys ? strerror(sys) : "");
    return -1;
}

/* Prepare SQL made from a format (sqlite3's own printf: %w quotes an
 * identifier); no fixed buffer to overflow.  -1 with the cause. */
static int prepare_f(dmf_store *st, sqlite3_stmt **s, char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char *sql = sqlite3_vmprintf(fmt, ap);
    va_end(ap);
    if (!sql) return snprintf(err, n, "out of memory"), -1;
    int rc = store_prepare(st, sql, s, err, n);
    sqlite3_free(sql);
    return rc;
}

static int exec(dmf_store *st, const char *sql, char *err, size_t n)
{
    char *msg = NULL;
    if (sqlite3_exec(st->db, sql, NULL, NULL, &msg) != SQLITE_OK) {
        snprintf(err, n, "database %s: %s", st->path, msg ? msg : sqlite3_errmsg(st->db));
        sqlite3_free(msg);
        return -1;
    }
    return 0;
}

static int user_version(dmf_store *st, int *v, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, "PRAGMA user_version", -1, &s, NULL) != SQLITE_OK)
        return store_fail(st, err, n, "cannot read it");
    int rc = sqlite3_step(s);
    *v = rc == SQLITE_ROW ? sqlite3_column_int(s, 0) : 0;
    sqlite3_finalize(s);
    return rc == SQLITE_ROW ? 0 : store_fail(st, err, n, "cannot read it");
}

/* Forward migrations: migrations[k] takes version k to k + 1.  An empty
 * file (version 0) gets the current schema at once. */
static const char *const migrations[DMF_SCHEMA_VERSION] = {NULL, dmf_migrate_1_2_sql,
                                                            dmf_migrate_2_3_sql};

/* Sample columns follow the variable list: a variable this program has
 * and the file lacks (a new model's output) becomes a new REAL column. */
static int add_missing_columns(dmf_store *st, char *err, size_t n)
{
    sqlite3_stmt *s;
    int have[DMF_NVARS] = {0}, missing = 0, rc;
    if (sqlite3_prepare_v2(st->db, "SELECT name FROM pragma_table_info('samples')", -1, &s, NULL) != SQLITE_OK)
        return store_fail(st, err, n, "cannot read the samples table");
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        int k = dmf_var_find((const char *)sqlite3_column_text(s, 0));
        if (k >= 0) have[k] = 1;
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) return store_fail(st, err, n, "cannot read the samples table");
    for (int k = 0; k < DMF_NVARS; k++) missing += !have[k];
    /* A read-only file stays as it is: reading it needs no new column. */
    if (missing == 0 || sqlite3_db_readonly(st->db, "main") == 1) return 0;
    if (exec(st, "BEGIN IMMEDIATE", err, n) != 0) return -1;
    for (int k = 0; k < DMF_NVARS; k++) {
        if (have[k]) continue;
        /* Another process may have added it meanwhile: a duplicate is fine. */
        char *sql = sqlite3_mprintf("ALTER TABLE samples ADD COLUMN \"%w\" REAL", dmf_var_at(k)->name);
        if (!sql) { sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL); return snprintf(err, n, "out of memory"), -1; }
        char *msg = NULL;
        rc = sqlite3_exec(st->db, sql, NULL, NULL, &msg);
        sqlite3_free(sql);
        int dup = rc != SQLITE_OK && msg && strstr(msg, "duplicate column");
        if (rc != SQLITE_OK && !dup) {
            snprintf(err, n, "database %s: cannot add sample column %s: %s", st->path,
                     dmf_var_at(k)->name, msg ? msg : sqlite3_errmsg(st->db));
            sqlite3_free(msg);
            sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
            return -1;
        }
        sqlite3_free(msg);
    }
    return exec(st, "COMMIT", err, n);
}

int dmf_store_open(dmf_store **out, const char *path, char *err, size_t n)
{
    *out = NULL;
    dmf_store *st = calloc(1, sizeof *st);
    if (!st) return snprintf(err, n, "out of memory"), -1;
    snprintf(st->path, sizeof st->path, "%s", path);
    /* One connection per thread of ours: no need for SQLite's mutexes. */
    int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
    if (sqlite3_open_v2(path, &st->db, flags, NULL) != SQLITE_OK) {
        store_fail(st, err, n, "cannot open");
        dmf_store_close(st);
        return -1;
    }
    sqlite3_busy_timeout(st->db, BUSY_TIMEOUT_MS);
    sqlite3_extended_result_codes(st->db, 1);
    int version;
    if (user_version(st, &version, err, n) != 0) goto bad;
    if (version > DMF_SCHEMA_VERSION) {
        snprintf(err, n, "database %s has schema version %d, newer than this dymoflaps knows "
                 "(%d): use a newer dymoflaps; the file is left untouched", path, version,
                 DMF_SCHEMA_VERSION);
        goto bad;
    }
    /* Samples rows are ~350 bytes: larger pages mean fewer of them (takes
     * effect only while the file is still empty). */
    if (version == 0 && exec(st, "PRAGMA page_size = 16384", err, n) != 0) goto bad;
    /* A deleted run's pages go back to the file at once (dmf_store_delete_run). */
    if (version == 0 && exec(st, "PRAGMA auto_vacuum = INCREMENTAL", err, n) != 0) goto bad;
    if (strcmp(path, ":memory:") != 0 && exec(st, "PRAGMA journal_mode = WAL", err, n) != 0) goto bad;
    /* In WAL mode NORMAL keeps the database consistent after a crash or a
     * kill (a power cut may lose the last transactions, never corrupt). */
    if (exec(st, "PRAGMA synchronous = NORMAL; PRAGMA cache_size = -32768", err, n) != 0) goto bad;
    if (version < DMF_SCHEMA_VERSION) {
        /* Foreign keys off while a migration rebuilds a table (runs, 2 -> 3):
         * dropping the old table must not delete its rows' children. */
        if (exec(st, "PRAGMA foreign_keys = OFF", err, n) != 0) goto bad;
        if (exec(st, "BEGIN IMMEDIATE", err, n) != 0) goto bad;
        if (user_version(st, &version, err, n) != 0) goto rollback; /* another process may have */
        if (version == 0 && exec(st, dmf_schema_sql, err, n) != 0) goto rollback;
        for (; version > 0 && version < DMF_SCHEMA_VERSION; version++)
            if (exec(st, migrations[version], err, n) != 0) goto rollback;
        if (exec(st, "PRAGMA user_version = " DMF_STR(DMF_SCHEMA_VERSION), err, n) != 0 ||
            exec(st, "COMMIT", err, n) != 0)
            goto rollback;
    }
    if (exec(st, "PRAGMA foreign_keys = ON", err, n) != 0) goto bad;
    if (add_missing_columns(st, err, n) != 0) goto bad;
    *out = st;
    return 0;
rollback:
    sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
bad:
    dmf_store_close(st);
    return -1;
}

void dmf_store_close(dmf_store *st)
{
    if (!st) return;
    sqlite3_close(st->db);
    free(st);
}

int store_prepare(dmf_store *st, const char *sql, sqlite3_stmt **s, char *err, size_t n)
{
    if (sqlite3_prepare_v2(st->db, sql, -1, s, NULL) != SQLITE_OK) return store_fail(st, err, n, "query failed");
    return 0;
}

/* A statement one of whose binds failed (bound: the OR of their results)
 * is finalized, not run: -1 with the cause; else 0. */
static int bind_failed(dmf_store *st, sqlite3_stmt *s, int bound, char *err, size_t n)
{
    if (bound == SQLITE_OK) return 0;
    sqlite3_finalize(s);
    snprintf(err, n, "database %s: cannot bind a value: %s", st->path, sqlite3_errstr(bound));
    return -1;
}

/* Step a statement that returns no rows, then finalize it. */
static int step_done(dmf_store *st, sqlite3_stmt *s, int bound, char *err, size_t n, const char *what)
{
    if (bind_failed(st, s, bound, err, n) != 0) return -1;
    int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    return rc == SQLITE_DONE ? 0 : store_fail(st, err, n, what);
}

/* The one integer a query returns, or -1. */
static long long query_int(dmf_store *st, const char *sql)
{
    sqlite3_stmt *s;
    if (sqlite3_prepare_v2(st->db, sql, -1, &s, NULL) != SQLITE_OK) return -1;
    long long v = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
    sqlite3_finalize(s);
    return v;
}

static long count(dmf_store *st, const char *table)
{
    char *sql = sqlite3_mprintf("SELECT count(*) FROM \"%w\"", table);
    long c = sql ? (long)query_int(st, sql) : -1;
    sqlite3_free(sql);
    return c;
}

double dmf_store_file_bytes(dmf_store *st)
{
    long long pages = query_int(st, "PRAGMA page_count"), size = query_int(st, "PRAGMA page_size");
    return pages < 0 || size < 0 ? NAN : (double)pages * (double)size;
}

int dmf_store_get_info(dmf_store *st, dmf_store_info *info, char *err, size_t n)
{
    memset(info, 0, sizeof *info);
    if (user_version(st, &info->schema_version, err, n) != 0) return -1;
    info->vehicles = count(st, "vehicles");
    info->cases = count(st, "cases");
    info->runs = count(st, "runs");
    info->samples = count(st, "samples");
    long long pages = query_int(st, "PRAGMA page_count"), size = query_int(st, "PRAGMA page_size"),
              free_pages = query_int(st, "PRAGMA freelist_count");
    if (info->vehicles < 0 || info->runs < 0 || info->samples < 0 || pages < 0 || size < 0 || free_pages < 0)
        return store_fail(st, err, n, "cannot count its rows");
    info->bytes = (double)pages * (double)size;
    info->free_bytes = (double)free_pages * (double)size;
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT run, count(*) FROM samples GROUP BY run ORDER BY 2 DESC, 1 "
                      "LIMIT " DMF_STR(DMF_STORE_LARGEST), &s, err, n) != 0)
        return -1;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW && info->nlargest < DMF_STORE_LARGEST) {
        info->largest[info->nlargest] = sqlite3_column_int64(s, 0);
        info->largest_samples[info->nlargest++] = (long)sqlite3_column_int64(s, 1);
    }
    sqlite3_finalize(s);
    return rc == SQLITE_DONE || rc == SQLITE_ROW ? 0 : store_fail(st, err, n, "cannot count samples");
}

/* ---- parameters as rows ---------------------------------------------- */

static dmf_param_target target_for(dmf_vehicle *v, dmf_case *c, dmf_settings *s)
{
    dmf_param_target t = {v, c, s};
    return t;
}

static const char *scope_name(dmf_scope s)
{
    return s == DMF_SCOPE_VEHICLE ? "vehicle" : s == DMF_SCOPE_CASE ? "case" : "session";
}

/* Insert the parameters of one scope with `sql`, whose ?1 is the owner id
 * and ?2.. are (scope,) name, value, unit, text, si. */
static int insert_params(dmf_store *st, const char *sql, int64_t owner, int with_scope,
                         dmf_scope scope, dmf_param_target t, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, sql, &s, err, n) != 0) return -1;
    int b = SQLITE_OK;
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = dmf_param_at(i);
        if (p->scope != scope) continue;
        int k = 1;
        sqlite3_reset(s);
        b |= sqlite3_bind_int64(s, k++, owner);
        if (with_scope) b |= sqlite3_bind_text(s, k++, scope_name(scope), -1, SQLITE_STATIC);
        b |= sqlite3_bind_text(s, k++, p->name, -1, SQLITE_STATIC);
        double shown = dmf_param_get(p, t), si = dmf_param_get_si(p, t);
        if (p->type == DMF_P_CHOICE || p->type == DMF_P_TEXT) {
            b |= sqlite3_bind_null(s, k++);
            b |= sqlite3_bind_text(s, k++, p->unit, -1, SQLITE_STATIC);
            b |= sqlite3_bind_text(s, k++, p->type == DMF_P_TEXT ? dmf_param_text(p, t) : p->choices[(int)shown],
                              -1, SQLITE_TRANSIENT);
            b |= sqlite3_bind_null(s, k++);
        } else if (isnan(shown)) { /* auto */
            b |= sqlite3_bind_null(s, k++);
            b |= sqlite3_bind_text(s, k++, p->unit, -1, SQLITE_STATIC);
            b |= sqlite3_bind_text(s, k++, "auto", -1, SQLITE_STATIC);
            b |= sqlite3_bind_null(s, k++);
        } else if (p->type == DMF_P_INT) {
            b |= sqlite3_bind_int64(s, k++, (sqlite3_int64)shown);
            b |= sqlite3_bind_text(s, k++, p->unit, -1, SQLITE_STATIC);
            b |= sqlite3_bind_null(s, k++);
            b |= sqlite3_bind_double(s, k++, si);
        } else {
            b |= sqlite3_bind_double(s, k++, shown);
            b |= sqlite3_bind_text(s, k++, p->unit, -1, SQLITE_STATIC);
            b |= sqlite3_bind_null(s, k++);
            b |= sqlite3_bind_double(s, k++, si);
        }
        if (bind_failed(st, s, b, err, n) != 0) return -1;
        if (sqlite3_step(s) != SQLITE_DONE) {
            sqlite3_finalize(s);
            return store_fail(st, err, n, "cannot write parameters");
        }
    }
    sqlite3_finalize(s);
    return 0;
}

/* Apply rows (name, text, si) of a query to a target; unknown names are
 * ignored (a parameter a later version dropped), bad values refused. */
static int load_params(dmf_store *st, sqlite3_stmt *s, dmf_param_target t, char *err, size_t n)
{
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        const char *name = (const char *)sqlite3_column_text(s, 0);
        const dmf_param *p = name ? dmf_param_find(name) : NULL;
        if (!p) continue;
        char why[256];
        int bad;
        if (sqlite3_column_type(s, 1) == SQLITE_TEXT)
            bad = dmf_param_set(p, t, (const char *)sqlite3_column_text(s, 1), why, sizeof why);
        else
            bad = dmf_param_set_si(p, t, sqlite3_column_double(s, 2), why, sizeof why);
        if (bad) {
            snprintf(err, n, "database %s: stored %s", st->path, why);
            return -1;
        }
    }
    return rc == SQLITE_DONE ? 0 : store_fail(st, err, n, "cannot read parameters");
}

static int save_object(dmf_store *st, const char *table, const char *ptable, const char *owner_col,
                       const char *name, dmf_scope scope, dmf_param_target t, char *err, size_t n)
{
    if (exec(st, "BEGIN IMMEDIATE", err, n) != 0) return -1;
    sqlite3_stmt *s;
    int b;
    if (prepare_f(st, &s, err, n, "DELETE FROM %s WHERE name = ?1", table) != 0) goto rollback;
    b = sqlite3_bind_text(s, 1, name, -1, SQLITE_TRANSIENT);
    if (step_done(st, s, b, err, n, "cannot replace") != 0) goto rollback;
    if (prepare_f(st, &s, err, n, "INSERT INTO %s (name) VALUES (?1)", table) != 0) goto rollback;
    b = sqlite3_bind_text(s, 1, name, -1, SQLITE_TRANSIENT);
    if (step_done(st, s, b, err, n, "cannot save") != 0) goto rollback;
    int64_t id = sqlite3_last_insert_rowid(st->db);
    char *sql = sqlite3_mprintf("INSERT INTO %s (%s, name, value, unit, text, si) "
                                "VALUES (?1, ?2, ?3, ?4, ?5, ?6)", ptable, owner_col);
    int rc = sql ? insert_params(st, sql, id, 0, scope, t, err, n) : (snprintf(err, n, "out of memory"), -1);
    sqlite3_free(sql);
    if (rc != 0) goto rollback;
    if (exec(st, "COMMIT", err, n) != 0) goto rollback;
    return 0;
rollback:
    sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
    return -1;
}

static int load_object(dmf_store *st, const char *table, const char *ptable, const char *owner_col,
                       const char *name, dmf_param_target t, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (prepare_f(st, &s, err, n, "SELECT p.name, p.text, p.si FROM %s p JOIN %s o ON o.id = p.%s "
                  "WHERE o.name = ?1", ptable, table, owner_col) != 0)
        return -1;
    if (bind_failed(st, s, sqlite3_bind_text(s, 1, name, -1, SQLITE_TRANSIENT), err, n) != 0) return -1;
    int rc = load_params(st, s, t, err, n);
    sqlite3_finalize(s);
    return rc;
}

static int exists(dmf_store *st, const char *table, const char *name)
{
    sqlite3_stmt *s;
    char err[256];
    if (prepare_f(st, &s, err, sizeof err, "SELECT 1 FROM %s WHERE name = ?1", table) != 0) return -1;
    if (sqlite3_bind_text(s, 1, name, -1, SQLITE_TRANSIENT) != SQLITE_OK) {
        sqlite3_finalize(s);
        return -1;
    }
    int rc = sqlite3_step(s);
    sqlite3_finalize(s);
    return rc == SQLITE_ROW ? 1 : rc == SQLITE_DONE ? 0 : -1;
}

int dmf_store_save_vehicle(dmf_store *st, const dmf_vehicle *v, char *err, size_t n)
{
    dmf_vehicle copy = *v;
    return save_object(st, "vehicles", "vehicle_params", "vehicle", v->name, DMF_SCOPE_VEHICLE,
                       target_for(&copy, NULL, NULL), err, n);
}

int dmf_store_save_case(dmf_store *st, const dmf_case *c, char *err, size_t n)
{
    dmf_case copy = *c;
    return save_object(st, "cases", "case_params", "\"case\"", c->name, DMF_SCOPE_CASE,
                       target_for(NULL, &copy, NULL), err, n);
}

/* Load the saved object `name` of table onto t (which holds defaults). */
static int load_named(dmf_store *st, const char *kind, const char *table, const char *ptable,
                      const char *owner_col, const char *name, dmf_param_target t, char *err, size_t n)
{
    int e = exists(st, table, name);
    if (e < 0) return store_fail(st, err, n, "cannot read it");
    if (e == 0) {
        snprintf(err, n, "database %s has no %s named '%.60s'", st->path, kind, name);
        return -1;
    }
    return load_object(st, table, ptable, owner_col, name, t, err, n);
}

int dmf_store_load_vehicle(dmf_store *st, const char *name, dmf_vehicle *v, char *err, size_t n)
{
    dmf_vehicle tmp;
    dmf_vehicle_defaults(&tmp, name);
    if (load_named(st, "vehicle", "vehicles", "vehicle_params", "vehicle", name,
                   target_for(&tmp, NULL, NULL), err, n) != 0)
        return -1;
    *v = tmp;
    return 0;
}

int dmf_store_load_case(dmf_store *st, const char *name, dmf_case *c, char *err, size_t n)
{
    dmf_case tmp;
    dmf_case_defaults(&tmp, name);
    if (load_named(st, "case", "cases", "case_params", "\"case\"", name,
                   target_for(NULL, &tmp, NULL), err, n) != 0)
        return -1;
    *c = tmp;
    return 0;
}

/* ---- runs ---------------------------------------------------------------- */

/* What a bit-identical rerun needs to be the same: the compiler, the
 * instruction set of the vortex-lattice kernel, the host. */
static void build_identity(char *buf, size_t n)
{
    char host[128] = "?";
    if (gethostname(host, sizeof host) != 0) snprintf(host, sizeof host, "?");
    host[sizeof host - 1] = '\0';
#ifdef __clang__
    const char *cc = "clang " __clang_version__;
#else
    const char *cc = "gcc " __VERSION__;
#endif
    snprintf(buf, n, "%s; kernel %s; host %s", cc, dmf_uvlm_kernel_isa(), host);
}

int dmf_store_run_begin(dmf_store *st, const dmf_sim *sim, const dmf_settings *settings,
                        int64_t *run_id, char *err, size_t n)
{
    if (exec(st, "BEGIN IMMEDIATE", err, n) != 0) return -1;
    sqlite3_stmt *s;
    if (store_prepare(st, "INSERT INTO runs (case_name, vehicle_name, stepper, aero, dt, t_end, steps, "
                "store_every, status, version, build) "
                "VALUES (?1, ?2, ?3, ?4, ?5, 0, 0, ?6, 'running', ?7, ?8)", &s, err, n) != 0)
        goto rollback;
    char build[256];
    build_identity(build, sizeof build);
    int b = sqlite3_bind_text(s, 1, sim->cas.name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 2, sim->vehicle.name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 3, sim->stepper->name, -1, SQLITE_STATIC);
    b |= sqlite3_bind_text(s, 4, sim->aero_type->name, -1, SQLITE_STATIC);
    b |= sqlite3_bind_double(s, 5, sim->cas.dt);
    b |= sqlite3_bind_int64(s, 6, sim->recording.every);
    b |= sqlite3_bind_text(s, 7, DMF_VERSION, -1, SQLITE_STATIC);
    b |= sqlite3_bind_text(s, 8, build, -1, SQLITE_TRANSIENT);
    if (step_done(st, s, b, err, n, "cannot record the run") != 0) goto rollback;
    *run_id = sqlite3_last_insert_rowid(st->db);
    dmf_vehicle v = sim->vehicle;
    dmf_case c = sim->cas;
    dmf_settings set = *settings;
    const char *sql = "INSERT INTO run_params (run, scope, name, value, unit, text, si) "
                      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)";
    for (dmf_scope sc = DMF_SCOPE_VEHICLE; sc <= DMF_SCOPE_SETTINGS; sc++)
        if (insert_params(st, sql, *run_id, 1, sc, target_for(&v, &c, &set), err, n) != 0) goto rollback;
    if (exec(st, "COMMIT", err, n) != 0) goto rollback;
    return 0;
rollback:
    sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
    return -1;
}

static int write_samples(dmf_store *st, int64_t run, const dmf_sim *sim, size_t from, char *err,
                         size_t n)
{
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "INSERT OR REPLACE INTO samples (run, step");
    for (int i = 0; i < DMF_NVARS; i++) sqlite3_str_appendf(q, ", \"%w\"", dmf_var_at(i)->name);
    sqlite3_str_appendall(q, ") VALUES (?, ?");
    for (int i = 0; i < DMF_NVARS; i++) sqlite3_str_appendall(q, ", ?");
    sqlite3_str_appendall(q, ")");
    char *sql = sqlite3_str_finish(q);
    if (!sql) return snprintf(err, n, "out of memory"), -1;
    sqlite3_stmt *s;
    int rc = store_prepare(st, sql, &s, err, n);
    sqlite3_free(sql);
    if (rc != 0) return -1;
    double var[DMF_NVARS];
    int b = SQLITE_OK;
    for (size_t k = from; k < sim->trace.n; k++) {
        const dmf_sample *smp = &sim->trace.s[k];
        dmf_vars_eval(smp, &sim->vehicle, var);
        sqlite3_reset(s);
        b |= sqlite3_bind_int64(s, 1, run);
        b |= sqlite3_bind_int64(s, 2, llround(smp->t / sim->cas.dt));
        for (int i = 0; i < DMF_NVARS; i++) b |= sqlite3_bind_double(s, 3 + i, var[i]);
        if (bind_failed(st, s, b, err, n) != 0) return -1;
        if (sqlite3_step(s) != SQLITE_DONE) {
            sqlite3_finalize(s);
            return store_fail(st, err, n, "cannot write samples");
        }
    }
    sqlite3_finalize(s);
    return 0;
}

static int write_state_and_metrics(dmf_store *st, int64_t run, const dmf_sim *sim, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "INSERT OR REPLACE INTO run_state (run, i, value) VALUES (?1, ?2, ?3)", &s, err, n) != 0)
        return -1;
    int b = SQLITE_OK;
    for (int i = 0; i < DMF_NSTATE; i++) {
        sqlite3_reset(s);
        b |= sqlite3_bind_int64(s, 1, run);
        b |= sqlite3_bind_int(s, 2, i);
        b |= sqlite3_bind_double(s, 3, sim->now.U[i]);
        if (bind_failed(st, s, b, err, n) != 0) return -1;
        if (sqlite3_step(s) != SQLITE_DONE) { sqlite3_finalize(s); return store_fail(st, err, n, "cannot write state"); }
    }
    sqlite3_finalize(s);
    /* The final value of every variable: final_<name>, in its unit. */
    double var[DMF_NVARS];
    dmf_sample now = sim->now;
    dmf_vars_eval(&now, &sim->vehicle, var);
    if (store_prepare(st, "INSERT OR REPLACE INTO metrics (run, name, value, unit) VALUES (?1, ?2, ?3, ?4)",
                &s, err, n) != 0)
        return -1;
    for (int k = 0; k < DMF_NVARS; k++) {
        char name[32];
        snprintf(name, sizeof name, "final_%s", dmf_var_at(k)->name);
        sqlite3_reset(s);
        b |= sqlite3_bind_int64(s, 1, run);
        b |= sqlite3_bind_text(s, 2, name, -1, SQLITE_TRANSIENT);
        b |= sqlite3_bind_double(s, 3, var[k]);
        b |= sqlite3_bind_text(s, 4, dmf_var_at(k)->unit, -1, SQLITE_STATIC);
        if (bind_failed(st, s, b, err, n) != 0) return -1;
        if (sqlite3_step(s) != SQLITE_DONE) { sqlite3_finalize(s); return store_fail(st, err, n, "cannot write metrics"); }
    }
    sqlite3_finalize(s);
    return 0;
}

int dmf_store_run_update(dmf_store *st, int64_t run, const dmf_sim *sim, size_t *written,
                         const char *status, const char *message, double wall, char *err, size_t n)
{
    if (exec(st, "BEGIN IMMEDIATE", err, n) != 0) return -1;
    /* The row first: if it is gone (another session deleted it; its id is
     * never given out again), nothing is written and the caller is told. */
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE runs SET t_end = ?2, steps = ?3, status = ?4, message = ?5, "
                "wall_time = coalesce(wall_time, 0) + ?6, "
                "finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?1", &s, err, n) != 0)
        goto rollback;
    int b = sqlite3_bind_int64(s, 1, run);
    b |= sqlite3_bind_double(s, 2, sim->now.t);
    b |= sqlite3_bind_int64(s, 3, sim->step);
    b |= sqlite3_bind_text(s, 4, status, -1, SQLITE_STATIC);
    if (message) b |= sqlite3_bind_text(s, 5, message, -1, SQLITE_TRANSIENT);
    else b |= sqlite3_bind_null(s, 5);
    b |= sqlite3_bind_double(s, 6, wall);
    if (step_done(st, s, b, err, n, "cannot update the run") != 0) goto rollback;
    if (sqlite3_changes(st->db) == 0) {
        snprintf(err, n, "database %s: run %lld is no longer there (deleted by another session?): "
                 "this run is no longer stored", st->path, (long long)run);
        goto rollback;
    }
    if (write_samples(st, run, sim, *written, err, n) != 0) goto rollback;
    if (write_state_and_metrics(st, run, sim, err, n) != 0) goto rollback;
    if (exec(st, "COMMIT", err, n) != 0) goto rollback;
    *written = sim->trace.n;
    return 0;
rollback:
    sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
    return -1;
}

int dmf_store_load_run(dmf_store *st, int64_t run, dmf_stored_run *out, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT case_name, vehicle_name, t_end, steps, status FROM runs WHERE id = ?1",
                &s, err, n) != 0)
        return -1;
    if (bind_failed(st, s, sqlite3_bind_int64(s, 1, run), err, n) != 0) return -1;
    int rc = sqlite3_step(s);
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(s);
        if (rc != SQLITE_DONE) return store_fail(st, err, n, "cannot read runs");
        snprintf(err, n, "database %s has no run %lld (`runs` lists them)", st->path, (long long)run);
        return -1;
    }
    dmf_vehicle_defaults(&out->vehicle, (const char *)sqlite3_column_text(s, 1));
    dmf_case_defaults(&out->cas, (const char *)sqlite3_column_text(s, 0));
    dmf_settings_defaults(&out->settings);
    out->t = sqlite3_column_double(s, 2);
    out->steps = (long)sqlite3_column_int64(s, 3);
    snprintf(out->status, sizeof out->status, "%s", (const char *)sqlite3_column_text(s, 4));
    sqlite3_finalize(s);
    if (store_prepare(st, "SELECT name, text, si FROM run_params WHERE run = ?1", &s, err, n) != 0) return -1;
    if (bind_failed(st, s, sqlite3_bind_int64(s, 1, run), err, n) != 0) return -1;
    rc = load_params(st, s, target_for(&out->vehicle, &out->cas, &out->settings), err, n);
    sqlite3_finalize(s);
    if (rc != 0) return -1;
    dmf_case_initial_state(&out->cas, out->U);
    if (store_prepare(st, "SELECT i, value FROM run_state WHERE run = ?1", &s, err, n) != 0) return -1;
    if (bind_failed(st, s, sqlite3_bind_int64(s, 1, run), err, n) != 0) return -1;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        int i = sqlite3_column_int(s, 0);
        if (i >= 0 && i < DMF_NSTATE) out->U[i] = sqlite3_column_double(s, 1);
    }
    sqlite3_finalize(s);
    return rc == SQLITE_DONE ? 0 : store_fail(st, err, n, "cannot read the run's state");
}

int dmf_store_delete_run(dmf_store *st, int64_t run, long *samples, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (exec(st, "BEGIN IMMEDIATE", err, n) != 0) return -1;
    if (store_prepare(st, "SELECT count(*) FROM samples WHERE run = ?1", &s, err, n) != 0) goto rollback;
    if (bind_failed(st, s, sqlite3_bind_int64(s, 1, run), err, n) != 0) goto rollback;
    long count_samples = sqlite3_step(s) == SQLITE_ROW ? (long)sqlite3_column_int64(s, 0) : 0;
    sqlite3_finalize(s);
    if (store_prepare(st, "DELETE FROM runs WHERE id = ?1", &s, err, n) != 0) goto rollback;
    int b = sqlite3_bind_int64(s, 1, run);
    if (step_done(st, s, b, err, n, "cannot delete") != 0) goto rollback;
    if (sqlite3_changes(st->db) == 0) {
        snprintf(err, n, "database %s has no run %lld", st->path, (long long)run);
        goto rollback;
    }
    if (exec(st, "COMMIT", err, n) != 0) goto rollback;
    if (samples) *samples = count_samples;
    /* The freed pages leave the file (a file made before auto_vacuum was on
     * keeps them until `db vacuum`). */
    return exec(st, "PRAGMA incremental_vacuum", err, n);
rollback:
    sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
    return -1;
}

/* VACUUM also turns on incremental auto-vacuum in a file made without it. */
int dmf_store_vacuum(dmf_store *st, char *err, size_t n)
{
    return exec(st, "PRAGMA auto_vacuum = INCREMENTAL; VACUUM", err, n);
}
