/* store.c - the SQLite store.  Prepared statements with bound parameters
 * only; WAL journal, a busy timeout and retried transactions so that many
 * processes can write; each write is one short transaction, so a killed
 * process leaves either nothing or a consistent run. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include "dmf/param.h"
#include "dmf/store.h"
#include "dmf/uvlm.h"
#include "dmf/vars.h"
#include "store_internal.h"

#define BUSY_TIMEOUT_MS 10000
/* SQLite returns SQLITE_BUSY at once, without its busy handler, where
 * waiting could deadlock (a read snapshot that cannot become a write, a
 * WAL being recovered): the whole transaction is tried again after a
 * random pause of up to 50 ms, for up to BUSY_RETRY_MS. */
#define BUSY_RETRY_MS 30000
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

/* ---- the file opened, and writes that wait their turn --------------------- */

static int file_id_size(const char *path, dev_t *dev, ino_t *ino, off_t *size)
{
    struct stat sb;
    if (stat(path, &sb) != 0) return -1;
    *dev = sb.st_dev;
    *ino = sb.st_ino;
    if (size) *size = sb.st_size;
    return 0;
}

static int file_id(const char *path, dev_t *dev, ino_t *ino) { return file_id_size(path, dev, ino, NULL); }

static void wal_name(const dmf_store *st, char *buf, size_t n)
{
    snprintf(buf, n, "%.1000s-wal", st->file);
}

/* Once the journal is set: the file and its -wal, which SQLite keeps open
 * (and no other connection deletes) as long as this connection is open. */
static void remember_file(dmf_store *st)
{
    const char *f = sqlite3_db_filename(st->db, "main");
    snprintf(st->file, sizeof st->file, "%s", f ? f : "");
    st->has_file = st->file[0] && file_id(st->file, &st->dev, &st->ino) == 0;
    char wal[1100];
    wal_name(st, wal, sizeof wal);
    st->has_wal = st->has_file && file_id_size(wal, &st->wal_dev, &st->wal_ino, &st->wal_size) == 0;
}

/* After a write of ours: the -wal's size now, the least it can have until
 * the next one (SQLite reuses it from the start, it does not shrink it). */
static void remember_wal_size(dmf_store *st)
{
    char wal[1100];
    wal_name(st, wal, sizeof wal);
    dev_t dev;
    ino_t ino;
    if (st->has_wal) file_id_size(wal, &dev, &ino, &st->wal_size);
}

/* Before a write: does the name still lead to the file opened, and its
 * -wal to the WAL this connection writes, no shorter than it left it?
 * (A -wal truncated in place keeps its inode, not its size.) */
static int check_file(dmf_store *st, char *err, size_t n)
{
    if (!st->gone[0] && st->has_file) {
        char wal[1100];
        wal_name(st, wal, sizeof wal);
        dev_t dev;
        ino_t ino;
        const char *why = NULL;
        if (file_id(st->file, &dev, &ino) != 0) why = "no file has that name now";
        else if (dev != st->dev || ino != st->ino) why = "the name now leads to another file";
        else if (st->has_wal && file_id(wal, &dev, &ino) != 0) why = "its -wal file is gone";
        else if (st->has_wal && (dev != st->wal_dev || ino != st->wal_ino)) why = "its -wal file was replaced";
        off_t size;
        if (!why && st->has_wal && file_id_size(wal, &dev, &ino, &size) == 0 && size < st->wal_size)
            why = "its -wal file was truncated";
        if (why)
            snprintf(st->gone, sizeof st->gone, "database %s was deleted or replaced during the session "
                     "(%s): nothing more is stored in it; `db open %s` to start a new one",
                     st->path, why, st->path);
    }
    return st->gone[0] ? (snprintf(err, n, "%s", st->gone), -1) : 0;
}

typedef int (*store_body)(dmf_store *st, void *ctx, char *err, size_t n);

/* Sleep up to 50 ms, at random (so that the retrying processes spread). */
static int busy_pause(void)
{
    static unsigned seed;
    if (!seed) seed = (unsigned)getpid() * 2654435761u ^ (unsigned)time(NULL);
    int ms = 1 + rand_r(&seed) % 50;
    struct timespec ts = {0, ms * 1000000L};
    nanosleep(&ts, NULL);
    return ms;
}

/* Run body (in a write transaction, BEGIN IMMEDIATE .. COMMIT, when tx),
 * after check_file; rolled back when it fails, and run again while SQLite
 * answers busy. */
static int with_retry(dmf_store *st, int tx, store_body body, void *ctx, char *err, size_t n)
{
    if (check_file(st, err, n) != 0) return -1;
    for (int waited = 0;; waited += busy_pause()) {
        int rc = tx ? exec(st, "BEGIN IMMEDIATE", err, n) : 0;
        if (rc == 0) rc = body(st, ctx, err, n);
        if (rc == 0 && tx) rc = exec(st, "COMMIT", err, n);
        if (rc == 0) {
            remember_wal_size(st);
            return 0;
        }
        int code = sqlite3_extended_errcode(st->db) & 0xff;
        if (tx) sqlite3_exec(st->db, "ROLLBACK", NULL, NULL, NULL);
        if ((code != SQLITE_BUSY && code != SQLITE_LOCKED) || waited > BUSY_RETRY_MS) return -1;
    }
}

static int write_tx(dmf_store *st, store_body body, void *ctx, char *err, size_t n)
{
    return with_retry(st, 1, body, ctx, err, n);
}

static int exec_body(dmf_store *st, void *sql, char *err, size_t n) { return exec(st, sql, err, n); }

/* One statement outside a transaction (a PRAGMA), tried again while busy. */
static int exec_retry(dmf_store *st, const char *sql, char *err, size_t n)
{
    return with_retry(st, 0, exec_body, (void *)sql, err, n);
}

/* ---- who writes a run -------------------------------------------------------- */

static void read_line(const char *path, char *buf, size_t n)
{
    FILE *f = fopen(path, "r");
    buf[0] = '\0';
    if (f && fgets(buf, (int)n, f)) buf[strcspn(buf, "\n")] = '\0';
    if (f) fclose(f);
}

/* Field 22 of /proc/PID/stat: the process's start time in clock ticks
 * after boot; -1 when there is no such process (or no /proc).  The fields
 * follow the last ')' (the command name may hold spaces and parentheses). */
static long long process_start(long long pid)
{
    char path[64], buf[1024];
    snprintf(path, sizeof path, "/proc/%lld/stat", pid);
    read_line(path, buf, sizeof buf);
    const char *p = strrchr(buf, ')');
    for (int field = 2; p && field < 22; field++) p = strchr(p + 1, ' ');
    return p ? strtoll(p + 1, NULL, 10) : -1;
}

static void this_process(dmf_run_writer *w)
{
    w->pid = getpid();
    w->start = process_start(w->pid);
    if (gethostname(w->host, sizeof w->host) != 0) w->host[0] = '\0';
    w->host[sizeof w->host - 1] = '\0';
    read_line("/proc/sys/kernel/random/boot_id", w->boot, sizeof w->boot);
}

int store_writer_gone(const dmf_store *st, const dmf_run_writer *w, char *why, size_t n)
{
    /* Another host's process may well be running: left alone. */
    if (w->pid <= 0 || !w->host[0] || strcmp(w->host, st->me.host) != 0) return 0;
    int gone;
    if (w->boot[0] && st->me.boot[0] && strcmp(w->boot, st->me.boot) != 0) gone = 1; /* rebooted since */
    else if (w->start >= 0 && st->me.start >= 0) gone = process_start(w->pid) != w->start; /* or pid reused */
    else gone = kill((pid_t)w->pid, 0) != 0 && errno == ESRCH;
    if (gone)
        snprintf(why, n, "its process (pid %lld on host %s) ended without finishing it; the samples "
                 "written are kept", (long long)w->pid, w->host);
    return gone;
}

/* A 'running' run of this host whose writer is gone becomes 'interrupted'. */
typedef struct {
    int64_t id;
    char why[512];
} orphan;

static int mark_orphans_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const orphan *o = ctx;
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE runs SET status = 'interrupted', message = ?2, finished_at = "
                      "coalesce(finished_at, strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) "
                      "WHERE id = ?1 AND status = 'running'", &s, err, n) != 0)
        return -1;
    int b = sqlite3_bind_int64(s, 1, o->id);
    b |= sqlite3_bind_text(s, 2, o->why, -1, SQLITE_TRANSIENT);
    return step_done(st, s, b, err, n, "cannot mark an interrupted run");
}

static int recompute_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    return store_recompute_metrics(st, *(const int64_t *)ctx, err, n);
}

static int mark_orphans(dmf_store *st, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT id, writer_pid, writer_start, writer_host, writer_boot FROM runs "
                      "WHERE status = 'running' AND writer_host = ?1", &s, err, n) != 0)
        return -1;
    if (bind_failed(st, s, sqlite3_bind_text(s, 1, st->me.host, -1, SQLITE_STATIC), err, n) != 0) return -1;
    /* Found first, written after: a write while the query holds its
     * snapshot could not wait for another writer. */
    orphan *found = NULL;
    size_t nfound = 0;
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        dmf_run_writer w = {sqlite3_column_int64(s, 1), sqlite3_column_type(s, 2) == SQLITE_NULL ? -1
                            : sqlite3_column_int64(s, 2), "", ""};
        snprintf(w.host, sizeof w.host, "%s", (const char *)sqlite3_column_text(s, 3));
        const char *boot = (const char *)sqlite3_column_text(s, 4);
        snprintf(w.boot, sizeof w.boot, "%s", boot ? boot : "");
        orphan o = {sqlite3_column_int64(s, 0), ""};
        if (!store_writer_gone(st, &w, o.why, sizeof o.why)) continue;
        orphan *more = realloc(found, (nfound + 1) * sizeof *found);
        if (!more) break;
        found = more;
        found[nfound++] = o;
    }
    sqlite3_finalize(s);
    rc = rc == SQLITE_DONE ? 0 : store_fail(st, err, n, "cannot read runs");
    for (size_t i = 0; rc == 0 && i < nfound; i++) {
        rc = write_tx(st, mark_orphans_body, &found[i], err, n);
        /* Its metrics from the samples it left (a best effort: the run is marked). */
        char ignored[256];
        if (rc == 0) write_tx(st, recompute_body, &found[i].id, ignored, sizeof ignored);
    }
    free(found);
    return rc;
}

/* ---- the sample columns and the view samples ------------------------------------ */

#define STORE_MAX_COLUMNS 256
typedef struct {
    int n;
    char name[STORE_MAX_COLUMNS][64];
} column_list;

/* The result columns of a query.  It is run (for no row): that checks the
 * schema, which another process may have changed since it was read. */
static int columns_of(dmf_store *st, const char *sql, column_list *c, char *err, size_t n)
{
    sqlite3_stmt *s;
    char *q = sqlite3_mprintf("SELECT * FROM (%s) LIMIT 0", sql);
    int rc = q ? store_prepare(st, q, &s, err, n) : (snprintf(err, n, "out of memory"), -1);
    sqlite3_free(q);
    if (rc != 0) return -1;
    if (sqlite3_step(s) != SQLITE_DONE) {
        sqlite3_finalize(s);
        return store_fail(st, err, n, "cannot read the sample columns");
    }
    c->n = 0;
    for (int i = 0; i < sqlite3_column_count(s) && c->n < STORE_MAX_COLUMNS; i++)
        snprintf(c->name[c->n++], sizeof c->name[0], "%s", sqlite3_column_name(s, i));
    sqlite3_finalize(s);
    return 0;
}

static int has_column(const column_list *c, const char *name)
{
    for (int i = 0; i < c->n; i++)
        if (sqlite3_stricmp(c->name[i], name) == 0) return 1;
    return 0;
}

/* The columns of sample_state, and of sample_values.sql (those and the
 * derived ones). */
static int sample_columns(dmf_store *st, column_list *state, column_list *values, char *err, size_t n)
{
    if (columns_of(st, "SELECT * FROM sample_state", state, err, n) != 0) return -1;
    return columns_of(st, dmf_sample_values_sql, values, err, n);
}

static int add_column(dmf_store *st, const char *name, char *err, size_t n)
{
    char *sql = sqlite3_mprintf("ALTER TABLE sample_state ADD COLUMN \"%w\" REAL", name);
    int rc = sql ? exec(st, sql, err, n) : (snprintf(err, n, "out of memory"), -1);
    sqlite3_free(sql);
    return rc;
}

/* Stored columns the view's formulas read that a file made before them
 * lacks, and what its older rows hold: the wind at the CG (still air:
 * DEFAULT 0); the air at the CG (not recorded: NULL; the view then uses
 * the vehicle's rho). */
static const struct {
    const char *name, *type;
} view_reads[] = {
    {"wxI", "REAL DEFAULT 0"}, {"wyI", "REAL DEFAULT 0"}, {"wzI", "REAL DEFAULT 0"},
    {"rho", "REAL"}, {"Tair", "REAL"}, {"pair", "REAL"}, {"a", "REAL"},
};

static int view_reads_present(const column_list *state)
{
    for (int i = 0; i < DMF_COUNT(view_reads); i++)
        if (!has_column(state, view_reads[i].name)) return 0;
    return 1;
}

static int add_view_reads(dmf_store *st, char *err, size_t n)
{
    column_list *state = malloc(sizeof *state);
    int rc = state ? columns_of(st, "SELECT * FROM sample_state", state, err, n) : (snprintf(err, n, "out of memory"), -1);
    for (int i = 0; rc == 0 && i < DMF_COUNT(view_reads); i++)
        if (!has_column(state, view_reads[i].name)) {
            char *sql = sqlite3_mprintf("ALTER TABLE sample_state ADD COLUMN \"%w\" %s", view_reads[i].name,
                                        view_reads[i].type);
            rc = sql ? exec(st, sql, err, n) : (snprintf(err, n, "out of memory"), -1);
            sqlite3_free(sql);
        }
    free(state);
    return rc;
}

/* The view samples: run, step and every variable in the list's order, + 0.0
 * as in dmf_vars_eval (-0 reads as 0), then any other column of
 * sample_state (a model this program lacks).  NULL: out of memory. */
static char *samples_view_sql(dmf_store *st, const column_list *state)
{
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "CREATE VIEW samples AS SELECT run, step");
    for (int k = 0; k < DMF_NVARS; k++)
        sqlite3_str_appendf(q, ", \"%w\" + 0.0 AS \"%w\"", dmf_var_at(k)->name, dmf_var_at(k)->name);
    for (int i = 0; i < state->n; i++)
        if (dmf_var_find(state->name[i]) < 0 && sqlite3_stricmp(state->name[i], "run") != 0 &&
            sqlite3_stricmp(state->name[i], "step") != 0)
            sqlite3_str_appendf(q, ", \"%w\"", state->name[i]);
    sqlite3_str_appendf(q, " FROM (\n%s)", dmf_sample_values_sql);
    return sqlite3_str_finish(q);
}

/* Does the file need a new sample column (a variable neither stored nor
 * derived: a new model's output) or a new view samples?  *view: the view
 * it should have (sqlite3_free). */
static int samples_stale(dmf_store *st, column_list *state, char **view, char *err, size_t n)
{
    *view = NULL;
    if (columns_of(st, "SELECT * FROM sample_state", state, err, n) != 0) return -1;
    if (!view_reads_present(state)) return 1; /* the view cannot be read as it is */
    column_list *values = malloc(sizeof *values);
    if (!values) return snprintf(err, n, "out of memory"), -1;
    int stale = sample_columns(st, state, values, err, n);
    for (int k = 0; stale == 0 && k < DMF_NVARS; k++) stale = !has_column(values, dmf_var_at(k)->name);
    free(values);
    if (stale < 0) return -1;
    *view = samples_view_sql(st, state);
    if (!*view) return snprintf(err, n, "out of memory"), -1;
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT sql FROM sqlite_schema WHERE type = 'view' AND name = 'samples'", &s, err, n) != 0)
        return -1;
    const char *have = sqlite3_step(s) == SQLITE_ROW ? (const char *)sqlite3_column_text(s, 0) : NULL;
    stale = stale || !have || strcmp(have, *view) != 0;
    sqlite3_finalize(s);
    return stale;
}

static int samples_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    (void)ctx;
    column_list *state = malloc(sizeof *state), *values = malloc(sizeof *values);
    char *view = NULL;
    int rc = state && values ? add_view_reads(st, err, n) : (snprintf(err, n, "out of memory"), -1);
    if (rc == 0) rc = sample_columns(st, state, values, err, n);
    for (int k = 0; rc == 0 && k < DMF_NVARS; k++)
        if (!has_column(values, dmf_var_at(k)->name)) rc = add_column(st, dmf_var_at(k)->name, err, n);
    if (rc == 0) rc = columns_of(st, "SELECT * FROM sample_state", state, err, n);
    if (rc == 0 && !(view = samples_view_sql(st, state))) rc = (snprintf(err, n, "out of memory"), -1);
    if (rc == 0) rc = exec(st, "DROP VIEW IF EXISTS samples", err, n);
    if (rc == 0) rc = exec(st, view, err, n);
    sqlite3_free(view);
    free(state);
    free(values);
    return rc;
}

/* Bring sample_state and the view samples up to date (not in a read-only
 * file: reading it needs neither), then note which variables are stored. */
static int prepare_samples(dmf_store *st, char *err, size_t n)
{
    column_list *state = malloc(sizeof *state);
    char *view = NULL;
    int rc = state ? samples_stale(st, state, &view, err, n) : (snprintf(err, n, "out of memory"), -1);
    sqlite3_free(view);
    if (rc > 0 && sqlite3_db_readonly(st->db, "main") != 1) rc = write_tx(st, samples_body, NULL, err, n);
    if (rc >= 0) rc = columns_of(st, "SELECT * FROM sample_state", state, err, n);
    for (int k = 0; rc == 0 && k < DMF_NVARS; k++) st->stored[k] = has_column(state, dmf_var_at(k)->name);
    free(state);
    return rc < 0 ? -1 : 0;
}

/* Version 3 -> 4 (after migrate_3_4.sql renamed samples to samples_v3):
 * its rows go to sample_state but for the columns the view derives, which
 * it computes from the state as dymoflaps did (the same values to
 * round-off); a column of neither kind (an output of a model this program
 * lacks) is kept as a column of sample_state. */
static int move_v3_samples(dmf_store *st, char *err, size_t n)
{
    column_list *old = malloc(sizeof *old), *state = malloc(sizeof *state), *values = malloc(sizeof *values);
    sqlite3_str *cols = sqlite3_str_new(st->db);
    int rc = old && state && values ? columns_of(st, "SELECT * FROM samples_v3", old, err, n)
                                    : (snprintf(err, n, "out of memory"), -1);
    if (rc == 0) rc = add_view_reads(st, err, n);
    if (rc == 0) rc = sample_columns(st, state, values, err, n);
    for (int i = 0; rc == 0 && i < old->n; i++) {
        if (!has_column(state, old->name[i]) && has_column(values, old->name[i])) continue; /* derived */
        if (!has_column(state, old->name[i])) rc = add_column(st, old->name[i], err, n);
        sqlite3_str_appendf(cols, "%s\"%w\"", sqlite3_str_length(cols) ? ", " : "", old->name[i]);
    }
    char *list = sqlite3_str_finish(cols);
    char *sql = list ? sqlite3_mprintf("INSERT INTO sample_state (%s) SELECT %s FROM samples_v3; "
                                       "DROP TABLE samples_v3", list, list) : NULL;
    if (rc == 0) rc = sql ? exec(st, sql, err, n) : (snprintf(err, n, "out of memory"), -1);
    sqlite3_free(sql);
    sqlite3_free(list);
    free(old);
    free(state);
    free(values);
    return rc;
}

/* Forward migrations: migrations[k] takes version k to k + 1.  An empty
 * file (version 0) gets the current schema at once. */
static const char *const migrations[DMF_SCHEMA_VERSION] = {NULL, dmf_migrate_1_2_sql, dmf_migrate_2_3_sql,
                                                            dmf_migrate_3_4_sql, dmf_migrate_4_5_sql,
                                                            dmf_migrate_5_6_sql, dmf_migrate_6_7_sql,
                                                            dmf_migrate_7_8_sql, dmf_migrate_8_9_sql, dmf_migrate_9_10_sql,
                                                            dmf_migrate_10_11_sql};

static int migrate_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    (void)ctx;
    int version;
    if (user_version(st, &version, err, n) != 0) return -1; /* another process may have */
    if (version == 0 && exec(st, dmf_schema_sql, err, n) != 0) return -1;
    for (; version > 0 && version < DMF_SCHEMA_VERSION; version++) {
        if (exec(st, migrations[version], err, n) != 0) return -1;
        if (version == 3 && move_v3_samples(st, err, n) != 0) return -1;
    }
    return exec(st, "PRAGMA user_version = " DMF_STR(DMF_SCHEMA_VERSION), err, n);
}

/* After a failed open: a file in a directory this process cannot write.
 * SQLite says only "attempt to write a readonly database" (or "unable to
 * open database file" for a new one), whereas WAL needs the directory for
 * the -wal and -shm files it keeps beside the database. */
static void explain_directory(dmf_store *st, const char *path, char *err, size_t n)
{
    int code = sqlite3_errcode(st->db) & 0xff;
    if (strcmp(path, ":memory:") == 0 || (code != SQLITE_READONLY && code != SQLITE_CANTOPEN)) return;
    char dir[1024];
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(dir, sizeof dir, ".");
    else snprintf(dir, sizeof dir, "%.*s", slash == path ? 1 : (int)(slash - path), path);
    if (access(dir, W_OK) == 0 || errno != EACCES) return; /* not the cause */
    if (access(path, F_OK) != 0)
        snprintf(err, n, "database %s: cannot create it: the directory %s is not writable", path, dir);
    else
        snprintf(err, n, "database %s: the directory %s is not writable, and the database needs it "
                 "for its -wal and -shm files (copy the file to a writable directory, or make "
                 "that one writable)", path, dir);
}

int dmf_store_open(dmf_store **out, const char *path, char *err, size_t n)
{
    *out = NULL;
    dmf_store *st = calloc(1, sizeof *st);
    if (!st) return snprintf(err, n, "out of memory"), -1;
    snprintf(st->path, sizeof st->path, "%s", path);
    this_process(&st->me);
    /* One connection per thread of ours: no need for SQLite's mutexes. */
    int flags = SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX;
    if (sqlite3_open_v2(path, &st->db, flags, NULL) != SQLITE_OK) {
        store_fail(st, err, n, "cannot open");
        explain_directory(st, path, err, n);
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
    /* Sample rows are ~170 bytes: larger pages mean fewer of them (takes
     * effect only while the file is still empty). */
    /* Each PRAGMA tried again while busy: when several processes open a new
     * file at once, one may be creating the schema or recovering the WAL. */
    if (version == 0 && exec_retry(st, "PRAGMA page_size = 16384", err, n) != 0) goto bad;
    /* A deleted run's pages go back to the file at once (dmf_store_delete_run). */
    if (version == 0 && exec_retry(st, "PRAGMA auto_vacuum = INCREMENTAL", err, n) != 0) goto bad;
    if (strcmp(path, ":memory:") != 0 && exec_retry(st, "PRAGMA journal_mode = WAL", err, n) != 0) goto bad;
    /* In WAL mode NORMAL keeps the database consistent after a crash or a
     * kill (a power cut may lose the last transactions, never corrupt). */
    if (exec_retry(st, "PRAGMA synchronous = NORMAL; PRAGMA cache_size = -32768", err, n) != 0) goto bad;
    /* Foreign keys off while a migration rebuilds a table (runs, 2 -> 3;
     * samples, 3 -> 4): dropping the old table must not delete its rows'
     * children. */
    if (version < DMF_SCHEMA_VERSION && (exec(st, "PRAGMA foreign_keys = OFF", err, n) != 0 ||
                                         write_tx(st, migrate_body, NULL, err, n) != 0))
        goto bad;
    if (exec(st, "PRAGMA foreign_keys = ON", err, n) != 0) goto bad;
    if (prepare_samples(st, err, n) != 0) goto bad;
    if (sqlite3_db_readonly(st->db, "main") != 1 && mark_orphans(st, err, n) != 0) goto bad;
    remember_file(st); /* now: a new file's -wal appears with its first write */
    *out = st;
    return 0;
bad:
    explain_directory(st, path, err, n);
    dmf_store_close(st);
    return -1;
}

void dmf_store_close(dmf_store *st)
{
    if (!st) return;
    sqlite3_close(st->db);
    free(st);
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
    if (check_file(st, err, n) != 0) return -1; /* not the figures of a file that is gone */
    if (user_version(st, &info->schema_version, err, n) != 0) return -1;
    info->vehicles = count(st, "vehicles");
    info->cases = count(st, "cases");
    info->runs = count(st, "runs");
    info->samples = count(st, "sample_state");
    long long pages = query_int(st, "PRAGMA page_count"), size = query_int(st, "PRAGMA page_size"),
              free_pages = query_int(st, "PRAGMA freelist_count");
    if (info->vehicles < 0 || info->runs < 0 || info->samples < 0 || pages < 0 || size < 0 || free_pages < 0)
        return store_fail(st, err, n, "cannot count its rows");
    info->bytes = (double)pages * (double)size;
    info->free_bytes = (double)free_pages * (double)size;
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT run, count(*) FROM sample_state GROUP BY run ORDER BY 2 DESC, 1 "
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

/* Every parameter (vehicle, case, session) of v, c, s as rows of table
 * (owner column, scope, name, value, unit, text, si) owned by id. */
static int insert_snapshot(dmf_store *st, const char *table, const char *owner, int64_t id,
                           const dmf_vehicle *v0, const dmf_case *c0, const dmf_settings *s0,
                           char *err, size_t n)
{
    dmf_vehicle v = *v0;
    dmf_case c = *c0;
    dmf_settings set = *s0;
    char *sql = sqlite3_mprintf("INSERT INTO %s (%s, scope, name, value, unit, text, si) "
                                "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)", table, owner);
    if (!sql) return snprintf(err, n, "out of memory"), -1;
    int rc = 0;
    for (dmf_scope sc = DMF_SCOPE_VEHICLE; rc == 0 && sc <= DMF_SCOPE_SETTINGS; sc++)
        rc = insert_params(st, sql, id, 1, sc, target_for(&v, &c, &set), err, n);
    sqlite3_free(sql);
    return rc;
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

typedef struct {
    const char *table, *ptable, *owner_col, *name;
    dmf_scope scope;
    dmf_param_target t;
} saved_object;

static int save_object_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const saved_object *o = ctx;
    sqlite3_stmt *s;
    int b;
    if (prepare_f(st, &s, err, n, "DELETE FROM %s WHERE name = ?1", o->table) != 0) return -1;
    b = sqlite3_bind_text(s, 1, o->name, -1, SQLITE_TRANSIENT);
    if (step_done(st, s, b, err, n, "cannot replace") != 0) return -1;
    if (prepare_f(st, &s, err, n, "INSERT INTO %s (name) VALUES (?1)", o->table) != 0) return -1;
    b = sqlite3_bind_text(s, 1, o->name, -1, SQLITE_TRANSIENT);
    if (step_done(st, s, b, err, n, "cannot save") != 0) return -1;
    int64_t id = sqlite3_last_insert_rowid(st->db);
    char *sql = sqlite3_mprintf("INSERT INTO %s (%s, name, value, unit, text, si) "
                                "VALUES (?1, ?2, ?3, ?4, ?5, ?6)", o->ptable, o->owner_col);
    int rc = sql ? insert_params(st, sql, id, 0, o->scope, o->t, err, n) : (snprintf(err, n, "out of memory"), -1);
    sqlite3_free(sql);
    return rc;
}

static int save_object(dmf_store *st, const char *table, const char *ptable, const char *owner_col,
                       const char *name, dmf_scope scope, dmf_param_target t, char *err, size_t n)
{
    saved_object o = {table, ptable, owner_col, name, scope, t};
    return write_tx(st, save_object_body, &o, err, n);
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

typedef struct {
    const dmf_sim *sim;
    const dmf_settings *settings;
    double store_dt_auto;
    int64_t *run_id;
} run_start;

/* The interval between samples the run keeps, NAN where store_every rules. */
static double stored_interval(const run_start *r)
{
    if (r->settings->store_every > 0) return NAN;
    return isnan(r->settings->store_dt) ? r->store_dt_auto : r->settings->store_dt;
}

static int run_begin_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const run_start *r = ctx;
    const dmf_sim *sim = r->sim;
    sqlite3_stmt *s;
    if (store_prepare(st, "INSERT INTO runs (case_name, vehicle_name, stepper, aero, dt, t_end, steps, "
                "store_every, store_dt, status, version, build, writer_pid, writer_host, writer_boot, "
                "writer_start) VALUES (?1, ?2, ?3, ?4, ?5, 0, 0, ?6, ?7, 'running', ?8, ?9, ?10, ?11, "
                "?12, ?13)", &s, err, n) != 0)
        return -1;
    char build[256];
    build_identity(build, sizeof build);
    double store_dt = stored_interval(r);
    const dmf_run_writer *me = &st->me;
    int b = sqlite3_bind_text(s, 1, sim->cas.name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 2, sim->vehicle.name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 3, sim->stepper->name, -1, SQLITE_STATIC);
    b |= sqlite3_bind_text(s, 4, sim->aero_type->name, -1, SQLITE_STATIC);
    b |= sqlite3_bind_double(s, 5, sim->cas.dt);
    b |= sqlite3_bind_int64(s, 6, sim->recording.every);
    b |= isnan(store_dt) ? sqlite3_bind_null(s, 7) : sqlite3_bind_double(s, 7, store_dt);
    b |= sqlite3_bind_text(s, 8, DMF_VERSION, -1, SQLITE_STATIC);
    b |= sqlite3_bind_text(s, 9, build, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_int64(s, 10, me->pid);
    b |= sqlite3_bind_text(s, 11, me->host, -1, SQLITE_STATIC);
    b |= me->boot[0] ? sqlite3_bind_text(s, 12, me->boot, -1, SQLITE_STATIC) : sqlite3_bind_null(s, 12);
    b |= me->start >= 0 ? sqlite3_bind_int64(s, 13, me->start) : sqlite3_bind_null(s, 13);
    if (step_done(st, s, b, err, n, "cannot record the run") != 0) return -1;
    *r->run_id = sqlite3_last_insert_rowid(st->db);
    return insert_snapshot(st, "run_params", "run", *r->run_id, &sim->vehicle, &sim->cas,
                           r->settings, err, n);
}

int dmf_store_run_begin(dmf_store *st, const dmf_sim *sim, const dmf_settings *settings,
                        double store_dt_auto, int64_t *run_id, char *err, size_t n)
{
    run_start r = {sim, settings, store_dt_auto, run_id};
    return write_tx(st, run_begin_body, &r, err, n);
}

static int write_samples(dmf_store *st, int64_t run, const dmf_sim *sim, size_t from, char *err,
                         size_t n)
{
    /* The stored variables only: the view samples derives the others. */
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendall(q, "INSERT OR REPLACE INTO sample_state (run, step");
    for (int i = 0; i < DMF_NVARS; i++)
        if (st->stored[i]) sqlite3_str_appendf(q, ", \"%w\"", dmf_var_at(i)->name);
    sqlite3_str_appendall(q, ") VALUES (?, ?");
    for (int i = 0; i < DMF_NVARS; i++)
        if (st->stored[i]) sqlite3_str_appendall(q, ", ?");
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
        for (int i = 0, k = 3; i < DMF_NVARS; i++)
            if (st->stored[i]) b |= sqlite3_bind_double(s, k++, var[i]);
        if (bind_failed(st, s, b, err, n) != 0) return -1;
        if (sqlite3_step(s) != SQLITE_DONE) {
            sqlite3_finalize(s);
            return store_fail(st, err, n, "cannot write samples");
        }
    }
    sqlite3_finalize(s);
    return 0;
}

static int write_state_and_metrics(dmf_store *st, int64_t run, const dmf_sim *sim, int all, char *err,
                                   size_t n)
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
    return store_write_metrics(st, run, sim, all, err, n);
}

typedef struct {
    int64_t run;
    const dmf_sim *sim;
    size_t written;
    const char *status, *message;
    double wall;
} run_progress;

static int run_update_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const run_progress *r = ctx;
    /* The row first: if it is gone (another session deleted it; its id is
     * never given out again), nothing is written and the caller is told. */
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE runs SET t_end = ?2, steps = ?3, status = ?4, message = ?5, "
                "wall_time = coalesce(wall_time, 0) + ?6, stop_condition = coalesce(?7, stop_condition), "
                "finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?1", &s, err, n) != 0)
        return -1;
    int b = sqlite3_bind_int64(s, 1, r->run);
    b |= sqlite3_bind_double(s, 2, r->sim->now.t);
    b |= sqlite3_bind_int64(s, 3, r->sim->step);
    b |= sqlite3_bind_text(s, 4, r->status, -1, SQLITE_STATIC);
    if (r->message) b |= sqlite3_bind_text(s, 5, r->message, -1, SQLITE_TRANSIENT);
    else b |= sqlite3_bind_null(s, 5);
    b |= sqlite3_bind_double(s, 6, r->wall);
    if (r->sim->stop.until) b |= sqlite3_bind_text(s, 7, r->sim->stop.text, -1, SQLITE_TRANSIENT);
    else b |= sqlite3_bind_null(s, 7);
    if (step_done(st, s, b, err, n, "cannot update the run") != 0) return -1;
    if (sqlite3_changes(st->db) == 0) {
        snprintf(err, n, "database %s: run %lld is no longer there (deleted by another session?): "
                 "this run is no longer stored", st->path, (long long)r->run);
        return -1;
    }
    if (write_samples(st, r->run, r->sim, r->written, err, n) != 0) return -1;
    return write_state_and_metrics(st, r->run, r->sim, strcmp(r->status, "running") != 0, err, n);
}

int dmf_store_run_update(dmf_store *st, int64_t run, const dmf_sim *sim, size_t *written,
                         const char *status, const char *message, double wall, char *err, size_t n)
{
    run_progress r = {run, sim, *written, status, message, wall};
    if (write_tx(st, run_update_body, &r, err, n) != 0) return -1;
    *written = sim->trace.n;
    return 0;
}

typedef struct {
    int64_t run;
    const char *message;
} run_failure;

static int run_failed_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const run_failure *f = ctx;
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE runs SET status = 'error', message = ?2, "
                      "finished_at = strftime('%Y-%m-%dT%H:%M:%SZ', 'now') WHERE id = ?1", &s, err, n) != 0)
        return -1;
    int b = sqlite3_bind_int64(s, 1, f->run);
    b |= sqlite3_bind_text(s, 2, f->message, -1, SQLITE_TRANSIENT);
    return step_done(st, s, b, err, n, "cannot mark the run");
}

int dmf_store_run_failed(dmf_store *st, int64_t run, const char *message, char *err, size_t n)
{
    run_failure f = {run, message};
    return write_tx(st, run_failed_body, &f, err, n);
}

int dmf_store_load_run(dmf_store *st, int64_t run, dmf_stored_run *out, char *err, size_t n)
{
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT case_name, vehicle_name, t_end, steps, status, coalesce(stop_condition, '') "
                      "FROM runs WHERE id = ?1", &s, err, n) != 0)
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
    snprintf(out->stop_condition, sizeof out->stop_condition, "%s", (const char *)sqlite3_column_text(s, 5));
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

typedef struct {
    int64_t run;
    long samples;
} run_deletion;

static int delete_run_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    run_deletion *d = ctx;
    sqlite3_stmt *s;
    if (store_prepare(st, "SELECT count(*) FROM sample_state WHERE run = ?1", &s, err, n) != 0) return -1;
    if (bind_failed(st, s, sqlite3_bind_int64(s, 1, d->run), err, n) != 0) return -1;
    d->samples = sqlite3_step(s) == SQLITE_ROW ? (long)sqlite3_column_int64(s, 0) : 0;
    sqlite3_finalize(s);
    if (store_prepare(st, "DELETE FROM runs WHERE id = ?1", &s, err, n) != 0) return -1;
    int b = sqlite3_bind_int64(s, 1, d->run);
    if (step_done(st, s, b, err, n, "cannot delete") != 0) return -1;
    if (sqlite3_changes(st->db) == 0) {
        snprintf(err, n, "database %s has no run %lld", st->path, (long long)d->run);
        return -1;
    }
    return 0;
}

int dmf_store_delete_run(dmf_store *st, int64_t run, long *samples, char *err, size_t n)
{
    run_deletion d = {run, 0};
    if (write_tx(st, delete_run_body, &d, err, n) != 0) return -1;
    if (samples) *samples = d.samples;
    /* The freed pages leave the file (a file made before auto_vacuum was on
     * keeps them until `db vacuum`). */
    return exec_retry(st, "PRAGMA incremental_vacuum", err, n);
}

/* VACUUM also turns on incremental auto-vacuum in a file made without it. */
int dmf_store_vacuum(dmf_store *st, char *err, size_t n)
{
    return exec_retry(st, "PRAGMA auto_vacuum = INCREMENTAL; VACUUM", err, n);
}

/* ---- sweeps ------------------------------------------------------------------ */

typedef struct {
    const dmf_sweep_record *rec;
    const dmf_vehicle *v;
    const dmf_case *c;
    const dmf_settings *s;
    const dmf_sweep_point *points;
    int64_t *id;
} sweep_start;

static int bind_real_or_null(sqlite3_stmt *s, int k, double v)
{
    return isnan(v) ? sqlite3_bind_null(s, k) : sqlite3_bind_double(s, k, v);
}

static int insert_sweep_points(dmf_store *st, int64_t id, const sweep_start *w, char *err, size_t n)
{
    sqlite3_stmt *p, *v;
    if (store_prepare(st, "INSERT INTO sweep_points (sweep, point, status, message) VALUES (?1, ?2, ?3, ?4)",
                      &p, err, n) != 0)
        return -1;
    if (store_prepare(st, "INSERT INTO sweep_values (sweep, point, k, name, text, value, unit) "
                      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)", &v, err, n) != 0) {
        sqlite3_finalize(p);
        return -1;
    }
    int rc = 0;
    for (long k = 0; rc == 0 && k < w->rec->points; k++) {
        const dmf_sweep_point *pt = &w->points[k];
        sqlite3_reset(p);
        int b = sqlite3_bind_int64(p, 1, id);
        b |= sqlite3_bind_int64(p, 2, pt->point);
        b |= sqlite3_bind_text(p, 3, pt->status, -1, SQLITE_TRANSIENT);
        b |= pt->message[0] ? sqlite3_bind_text(p, 4, pt->message, -1, SQLITE_TRANSIENT) : sqlite3_bind_null(p, 4);
        if (b != SQLITE_OK || sqlite3_step(p) != SQLITE_DONE) rc = store_fail(st, err, n, "cannot write the sweep's points");
        for (int j = 0; rc == 0 && j < pt->nvalues; j++) {
            const dmf_sweep_value *x = &pt->values[j];
            sqlite3_reset(v);
            b = sqlite3_bind_int64(v, 1, id);
            b |= sqlite3_bind_int64(v, 2, pt->point);
            b |= sqlite3_bind_int(v, 3, j + 1);
            b |= sqlite3_bind_text(v, 4, x->name, -1, SQLITE_TRANSIENT);
            b |= sqlite3_bind_text(v, 5, x->text, -1, SQLITE_TRANSIENT);
            b |= bind_real_or_null(v, 6, x->value);
            b |= sqlite3_bind_text(v, 7, x->unit, -1, SQLITE_TRANSIENT);
            if (b != SQLITE_OK || sqlite3_step(v) != SQLITE_DONE)
                rc = store_fail(st, err, n, "cannot write the sweep's values");
        }
    }
    sqlite3_finalize(p);
    sqlite3_finalize(v);
    return rc;
}

static int sweep_create_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const sweep_start *w = ctx;
    const dmf_sweep_record *r = w->rec;
    sqlite3_stmt *s;
    if (store_prepare(st, "INSERT INTO sweeps (uuid, name, command, vehicle_name, case_name, run_time, "
                      "points, status, start) VALUES (coalesce(?1, lower(hex(randomblob(16)))), ?2, ?3, ?4, ?5, "
                      "?6, ?7, 'running', ?8)", &s, err, n) != 0)
        return -1;
    int b = r->uuid[0] ? sqlite3_bind_text(s, 1, r->uuid, -1, SQLITE_TRANSIENT) : sqlite3_bind_null(s, 1);
    b |= r->name[0] ? sqlite3_bind_text(s, 2, r->name, -1, SQLITE_TRANSIENT) : sqlite3_bind_null(s, 2);
    b |= sqlite3_bind_text(s, 3, r->command, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 4, r->vehicle_name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 5, r->case_name, -1, SQLITE_TRANSIENT);
    b |= bind_real_or_null(s, 6, r->run_time);
    b |= sqlite3_bind_int64(s, 7, r->points);
    b |= sqlite3_bind_text(s, 8, r->trim ? "trim" : "initial", -1, SQLITE_STATIC);
    if (step_done(st, s, b, err, n, "cannot record the sweep") != 0) return -1;
    int64_t id = sqlite3_last_insert_rowid(st->db);
    if (insert_snapshot(st, "sweep_base", "sweep", id, w->v, w->c, w->s, err, n) != 0) return -1;
    if (insert_sweep_points(st, id, w, err, n) != 0) return -1;
    *w->id = id;
    return 0;
}

/* ---- modes of a trimmed flight ---------------------------------------------------- */

typedef struct {
    const dmf_mode_set_record *rec;
    const dmf_mode_row *modes;
    int n;
    const dmf_vehicle *v;
    const dmf_case *c;
    const dmf_settings *s;
    int64_t *id;
} modes_save;

static const char *const mode_vec_states[DMF_MODE_VEC_N] = {
    NULL, NULL, NULL, "uB", "vB", "wB", "p", "q", "r", "phi", "theta", "psi"};

/* Mode k's row and its eigenvector's, with the prepared inserts m and vs. */
static int insert_mode(dmf_store *st, sqlite3_stmt *m, sqlite3_stmt *vs, int64_t set, int k,
                       const dmf_mode_row *r, char *err, size_t n)
{
    sqlite3_reset(m);
    int b = sqlite3_bind_int64(m, 1, set);
    b |= sqlite3_bind_int(m, 2, k + 1);
    b |= sqlite3_bind_text(m, 3, r->name, -1, SQLITE_TRANSIENT);
    double v[] = {r->re, r->im, r->zeta, r->wn, r->period > 0 ? r->period : NAN, r->t_half,
                  r->mu_re, r->mu_im};
    for (int j = 0; j < 8; j++) b |= bind_real_or_null(m, 4 + j, v[j]);
    if (b != SQLITE_OK || sqlite3_step(m) != SQLITE_DONE) return store_fail(st, err, n, "cannot record a mode");
    for (int i = 0; i < DMF_MODE_VEC_N; i++) {
        if (!mode_vec_states[i]) continue;
        sqlite3_reset(vs);
        b = sqlite3_bind_int64(vs, 1, set);
        b |= sqlite3_bind_text(vs, 2, r->name, -1, SQLITE_TRANSIENT);
        b |= sqlite3_bind_text(vs, 3, mode_vec_states[i], -1, SQLITE_STATIC);
        b |= sqlite3_bind_double(vs, 4, r->vec_re[i]);
        b |= sqlite3_bind_double(vs, 5, r->vec_im[i]);
        if (b != SQLITE_OK || sqlite3_step(vs) != SQLITE_DONE)
            return store_fail(st, err, n, "cannot record a mode's eigenvector");
    }
    return 0;
}

static int save_modes_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const modes_save *w = ctx;
    const dmf_mode_set_record *r = w->rec;
    sqlite3_stmt *s, *m, *vs;
    if (store_prepare(st, "INSERT INTO mode_sets (vehicle_name, case_name, aero, method, vT, alpha, "
                      "gamma, theta, period, runs, window, fit_residual, version) VALUES (?1, ?2, ?3, "
                      "?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13)", &s, err, n) != 0)
        return -1;
    const double deg = 180 / M_PI;
    int b = sqlite3_bind_text(s, 1, w->v->name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 2, w->c->name, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 3, dmf_aero_names[w->c->aero], -1, SQLITE_STATIC);
    b |= sqlite3_bind_text(s, 4, r->method, -1, SQLITE_STATIC);
    b |= bind_real_or_null(s, 5, r->vT);
    b |= bind_real_or_null(s, 6, r->alpha * deg);
    b |= bind_real_or_null(s, 7, r->gamma * deg);
    b |= bind_real_or_null(s, 8, r->theta * deg);
    b |= bind_real_or_null(s, 9, r->period);
    b |= r->runs > 0 ? sqlite3_bind_int(s, 10, r->runs) : sqlite3_bind_null(s, 10);
    b |= bind_real_or_null(s, 11, r->window);
    b |= bind_real_or_null(s, 12, r->fit_residual);
    b |= sqlite3_bind_text(s, 13, DMF_VERSION, -1, SQLITE_STATIC);
    if (step_done(st, s, b, err, n, "cannot record the modes") != 0) return -1;
    int64_t id = sqlite3_last_insert_rowid(st->db);
    if (insert_snapshot(st, "mode_set_params", "mode_set", id, w->v, w->c, w->s, err, n) != 0) return -1;
    if (store_prepare(st, "INSERT INTO modes (mode_set, k, name, re, im, zeta, wn, period, t_half, "
                      "mu_re, mu_im) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)", &m, err,
                      n) != 0)
        return -1;
    if (store_prepare(st, "INSERT INTO mode_vectors (mode_set, name, state, re, im) "
                      "VALUES (?1, ?2, ?3, ?4, ?5)", &vs, err, n) != 0) {
        sqlite3_finalize(m);
        return -1;
    }
    int rc = 0;
    for (int k = 0; rc == 0 && k < w->n; k++) rc = insert_mode(st, m, vs, id, k, &w->modes[k], err, n);
    sqlite3_finalize(m);
    sqlite3_finalize(vs);
    if (rc == 0) *w->id = id;
    return rc;
}

int dmf_store_save_modes(dmf_store *st, const dmf_mode_set_record *rec, const dmf_mode_row *modes,
                         int n, const dmf_vehicle *v, const dmf_case *c, const dmf_settings *s,
                         int64_t *id, char *err, size_t errlen)
{
    modes_save w = {rec, modes, n, v, c, s, id};
    return write_tx(st, save_modes_body, &w, err, errlen);
}

int dmf_store_sweep_create(dmf_store *st, const dmf_sweep_record *rec, const dmf_vehicle *v,
                           const dmf_case *c, const dmf_settings *s, const dmf_sweep_point *points,
                           int64_t *id, char *err, size_t n)
{
    sweep_start w = {rec, v, c, s, points, id};
    return write_tx(st, sweep_create_body, &w, err, n);
}

typedef struct {
    int64_t id, run, pid;
    long point;
    const char *status, *message;
} sweep_update;

static int sweep_point_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const sweep_update *u = ctx;
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE sweep_points SET status = ?2, message = ?5, run = coalesce(?4, "
                      "(SELECT max(id) FROM runs WHERE ?6 > 0 AND writer_pid = ?6 AND writer_host = ?7), run) "
                      "WHERE sweep = ?1 AND point = ?3", &s, err, n) != 0)
        return -1;
    int b = sqlite3_bind_int64(s, 1, u->id);
    b |= sqlite3_bind_text(s, 2, u->status, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_int64(s, 3, u->point);
    b |= u->run > 0 ? sqlite3_bind_int64(s, 4, u->run) : sqlite3_bind_null(s, 4);
    b |= u->message ? sqlite3_bind_text(s, 5, u->message, -1, SQLITE_TRANSIENT) : sqlite3_bind_null(s, 5);
    b |= sqlite3_bind_int64(s, 6, u->pid);
    b |= sqlite3_bind_text(s, 7, st->me.host, -1, SQLITE_STATIC);
    if (step_done(st, s, b, err, n, "cannot update the sweep") != 0) return -1;
    if (sqlite3_changes(st->db) == 0)
        return snprintf(err, n, "database %s has no sweep %lld with a point %ld", st->path, (long long)u->id,
                        u->point), -1;
    return 0;
}

typedef struct {
    int64_t id;
    const char *status;
} sweep_state;

/* The status, and the process that sets it running as the sweep's writer. */
static int sweep_status_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const sweep_state *u = ctx;
    const dmf_run_writer *me = &st->me;
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE sweeps SET status = ?2, finished_at = CASE WHEN ?2 = 'running' THEN NULL "
                      "ELSE strftime('%Y-%m-%dT%H:%M:%SZ', 'now') END, writer_pid = ?3, writer_host = ?4, "
                      "writer_boot = ?5, writer_start = ?6 WHERE id = ?1", &s, err, n) != 0)
        return -1;
    int b = sqlite3_bind_int64(s, 1, u->id);
    b |= sqlite3_bind_text(s, 2, u->status, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_int64(s, 3, me->pid);
    b |= sqlite3_bind_text(s, 4, me->host, -1, SQLITE_STATIC);
    b |= me->boot[0] ? sqlite3_bind_text(s, 5, me->boot, -1, SQLITE_STATIC) : sqlite3_bind_null(s, 5);
    b |= me->start >= 0 ? sqlite3_bind_int64(s, 6, me->start) : sqlite3_bind_null(s, 6);
    if (step_done(st, s, b, err, n, "cannot update the sweep") != 0) return -1;
    if (sqlite3_changes(st->db) == 0)
        return snprintf(err, n, "database %s has no sweep %lld (`sweeps` lists them)", st->path, (long long)u->id), -1;
    return 0;
}

int dmf_store_sweep_status(dmf_store *st, int64_t id, const char *status, char *err, size_t n)
{
    sweep_state u = {id, status};
    return write_tx(st, sweep_status_body, &u, err, n);
}

int dmf_store_sweep_point_set(dmf_store *st, int64_t sweep, long point, int64_t run, long writer_pid,
                              const char *status, const char *message, char *err, size_t n)
{
    sweep_update u = {sweep, run, writer_pid, point, status, message};
    return write_tx(st, sweep_point_body, &u, err, n);
}

typedef struct {
    int64_t id;
    const char *dir, *jobs;
} sweep_cluster;

static int sweep_slurm_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    const sweep_cluster *u = ctx;
    sqlite3_stmt *s;
    if (store_prepare(st, "UPDATE sweeps SET slurm_dir = ?2, slurm_jobs = nullif(?3, '') WHERE id = ?1", &s, err, n) != 0)
        return -1;
    int b = sqlite3_bind_int64(s, 1, u->id);
    b |= sqlite3_bind_text(s, 2, u->dir, -1, SQLITE_TRANSIENT);
    b |= sqlite3_bind_text(s, 3, u->jobs, -1, SQLITE_TRANSIENT);
    return step_done(st, s, b, err, n, "cannot update the sweep");
}

int dmf_store_sweep_slurm(dmf_store *st, int64_t id, const char *dir, const char *jobs, char *err, size_t n)
{
    sweep_cluster u = {id, dir, jobs};
    return write_tx(st, sweep_slurm_body, &u, err, n);
}

int dmf_store_sweep_base(dmf_store *st, int64_t id, dmf_vehicle *v, dmf_case *c, dmf_settings *s,
                         char *err, size_t n)
{
    sqlite3_stmt *q;
    if (store_prepare(st, "SELECT vehicle_name, case_name FROM sweeps WHERE id = ?1", &q, err, n) != 0) return -1;
    if (bind_failed(st, q, sqlite3_bind_int64(q, 1, id), err, n) != 0) return -1;
    int rc = sqlite3_step(q);
    if (rc != SQLITE_ROW) {
        sqlite3_finalize(q);
        if (rc != SQLITE_DONE) return store_fail(st, err, n, "cannot read sweeps");
        snprintf(err, n, "database %s has no sweep %lld (`sweeps` lists them)", st->path, (long long)id);
        return -1;
    }
    dmf_vehicle_defaults(v, (const char *)sqlite3_column_text(q, 0));
    dmf_case_defaults(c, (const char *)sqlite3_column_text(q, 1));
    dmf_settings_defaults(s);
    sqlite3_finalize(q);
    if (store_prepare(st, "SELECT name, text, si FROM sweep_base WHERE sweep = ?1", &q, err, n) != 0) return -1;
    if (bind_failed(st, q, sqlite3_bind_int64(q, 1, id), err, n) != 0) return -1;
    rc = load_params(st, q, target_for(v, c, s), err, n);
    sqlite3_finalize(q);
    return rc;
}

/* ---- db merge ---------------------------------------------------------------- */

/* Ids of another file's rows (old, in increasing order) and what they are
 * here (new); copied: the row was copied by this merge, its children are
 * copied with it (a run or sweep already here keeps its own). */
typedef struct {
    int64_t old, new;
    int copied;
} id_pair;

typedef struct {
    id_pair *v;
    size_t n, cap;
} id_map;

static int map_add(id_map *m, int64_t old, int64_t new, int copied)
{
    if (m->n == m->cap) {
        size_t cap = m->cap ? m->cap * 2 : 64;
        id_pair *v = realloc(m->v, cap * sizeof *v);
        if (!v) return -1;
        m->v = v;
        m->cap = cap;
    }
    m->v[m->n++] = (id_pair){old, new, copied};
    return 0;
}

static const id_pair *map_find(const id_map *m, int64_t old)
{
    size_t lo = 0, hi = m->n;
    while (lo < hi) {
        size_t mid = (lo + hi) / 2;
        if (m->v[mid].old == old) return &m->v[mid];
        if (m->v[mid].old < old) lo = mid + 1;
        else hi = mid;
    }
    return NULL;
}

/* Rows of a table of src whose owner (vehicles, cases by name; runs,
 * sweeps by uuid) is not in st are copied, the others found; map says. */
static int merge_owners(dmf_store *st, dmf_store *src, const char *table, const char *key,
                        const char *cols, id_map *map, long *added, char *err, size_t n)
{
    sqlite3_stmt *s, *find, *ins;
    int ncols = 1;
    for (const char *c = cols; *c; c++) ncols += *c == ',';
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendf(q, "INSERT INTO %s (%s) VALUES (?1", table, cols);
    for (int k = 2; k <= ncols; k++) sqlite3_str_appendf(q, ", ?%d", k);
    sqlite3_str_appendall(q, ")");
    char *insert = sqlite3_str_finish(q);
    if (!insert) return snprintf(err, n, "out of memory"), -1;
    int rc = prepare_f(src, &s, err, n, "SELECT id, %s FROM %s ORDER BY id", cols, table);
    if (rc == 0 && (rc = prepare_f(st, &find, err, n, "SELECT id FROM %s WHERE %s = ?1", table, key)) != 0)
        sqlite3_finalize(s);
    if (rc == 0 && (rc = store_prepare(st, insert, &ins, err, n)) != 0) {
        sqlite3_finalize(s);
        sqlite3_finalize(find);
    }
    sqlite3_free(insert);
    if (rc != 0) return -1;
    /* key is the first of cols */
    while (rc == 0 && (rc = sqlite3_step(s)) == SQLITE_ROW) {
        int64_t old = sqlite3_column_int64(s, 0), id;
        int copied = 0;
        sqlite3_reset(find);
        sqlite3_bind_value(find, 1, sqlite3_column_value(s, 1));
        if (sqlite3_step(find) == SQLITE_ROW) {
            id = sqlite3_column_int64(find, 0);
        } else {
            sqlite3_reset(ins);
            for (int k = 0; k < ncols; k++) sqlite3_bind_value(ins, k + 1, sqlite3_column_value(s, k + 1));
            if (sqlite3_step(ins) != SQLITE_DONE) {
                rc = store_fail(st, err, n, "cannot copy a row of %s from %s", table, src->path);
                break;
            }
            id = sqlite3_last_insert_rowid(st->db);
            copied = 1;
            if (added) (*added)++;
        }
        rc = map_add(map, old, id, copied) == 0 ? 0 : (snprintf(err, n, "out of memory"), -1);
    }
    if (rc == SQLITE_DONE) rc = 0;
    else if (rc > 0) rc = store_fail(src, err, n, "cannot read %s", table);
    sqlite3_finalize(s);
    sqlite3_finalize(find);
    sqlite3_finalize(ins);
    return rc;
}

/* The rows of src's table whose owner column was copied (with its new
 * id); a second mapped column (runs of sweep_points) may be NULL or
 * unknown (then NULL). */
static int merge_children(dmf_store *st, dmf_store *src, const char *table, const char *owner,
                          const id_map *owners, const char *ref, const id_map *refs, const char *cols,
                          char *err, size_t n)
{
    int ncols = 1;
    for (const char *c = cols; *c; c++) ncols += *c == ',';
    int first = ref ? 3 : 2; /* where cols start in the insert */
    sqlite3_str *q = sqlite3_str_new(st->db);
    sqlite3_str_appendf(q, "INSERT INTO %s (\"%w\"%s%s, %s) VALUES (?1", table, owner, ref ? ", " : "",
                        ref ? ref : "", cols);
    for (int k = 2; k < first + ncols; k++) sqlite3_str_appendf(q, ", ?%d", k);
    sqlite3_str_appendall(q, ")");
    char *insert = sqlite3_str_finish(q);
    if (!insert) return snprintf(err, n, "out of memory"), -1;
    sqlite3_stmt *s, *ins;
    int rc = prepare_f(src, &s, err, n, "SELECT \"%w\", %s%s%s FROM %s", owner, ref ? ref : "", ref ? ", " : "",
                       cols, table);
    if (rc == 0 && (rc = store_prepare(st, insert, &ins, err, n)) != 0) sqlite3_finalize(s);
    sqlite3_free(insert);
    if (rc != 0) return -1;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        const id_pair *o = map_find(owners, sqlite3_column_int64(s, 0));
        if (!o || !o->copied) continue;
        sqlite3_reset(ins);
        sqlite3_bind_int64(ins, 1, o->new);
        if (ref) {
            const id_pair *r = sqlite3_column_type(s, 1) == SQLITE_NULL ? NULL
                               : map_find(refs, sqlite3_column_int64(s, 1));
            if (r) sqlite3_bind_int64(ins, 2, r->new);
            else sqlite3_bind_null(ins, 2);
        }
        for (int k = 0; k < ncols; k++) sqlite3_bind_value(ins, first + k, sqlite3_column_value(s, first - 1 + k));
        if (sqlite3_step(ins) != SQLITE_DONE) {
            sqlite3_finalize(s);
            sqlite3_finalize(ins);
            return store_fail(st, err, n, "cannot copy a row of %s from %s", table, src->path);
        }
    }
    sqlite3_finalize(s);
    sqlite3_finalize(ins);
    return rc == SQLITE_DONE ? 0 : store_fail(src, err, n, "cannot read %s", table);
}

/* The points of a sweep already here that are missing here and done in
 * src take src's outcome (a Slurm task's part of the sweep). */
static int merge_points(dmf_store *st, dmf_store *src, const id_map *sweeps, const id_map *runs, char *err,
                        size_t n)
{
    static const char missing[] = "('pending', 'running', 'interrupted', 'killed')";
    sqlite3_stmt *s, *up;
    if (prepare_f(src, &s, err, n, "SELECT sweep, point, run, status, message FROM sweep_points "
                  "WHERE status NOT IN %s", missing) != 0)
        return -1;
    if (prepare_f(st, &up, err, n, "UPDATE sweep_points SET run = ?3, status = ?4, message = ?5 "
                  "WHERE sweep = ?1 AND point = ?2 AND status IN %s", missing) != 0) {
        sqlite3_finalize(s);
        return -1;
    }
    int rc;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
        const id_pair *w = map_find(sweeps, sqlite3_column_int64(s, 0));
        if (!w || w->copied) continue;
        const id_pair *r = sqlite3_column_type(s, 2) == SQLITE_NULL ? NULL : map_find(runs, sqlite3_column_int64(s, 2));
        sqlite3_reset(up);
        sqlite3_bind_int64(up, 1, w->new);
        sqlite3_bind_value(up, 2, sqlite3_column_value(s, 1));
        if (r) sqlite3_bind_int64(up, 3, r->new);
        else sqlite3_bind_null(up, 3);
        sqlite3_bind_value(up, 4, sqlite3_column_value(s, 3));
        sqlite3_bind_value(up, 5, sqlite3_column_value(s, 4));
        if (sqlite3_step(up) != SQLITE_DONE) {
            rc = store_fail(st, err, n, "cannot merge the points of a sweep");
            break;
        }
    }
    sqlite3_finalize(s);
    sqlite3_finalize(up);
    return rc == SQLITE_DONE ? 0 : rc == SQLITE_ROW || rc < 0 ? -1 : store_fail(src, err, n, "cannot read sweep_points");
}

/* ", col, col" of src's sample_state that st has too. */
static int shared_sample_columns(dmf_store *st, dmf_store *src, char *cols, size_t size, char *err, size_t n)
{
    column_list *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    int rc = a && b ? 0 : (snprintf(err, n, "out of memory"), -1);
    if (rc == 0) rc = columns_of(st, "SELECT * FROM sample_state", a, err, n);
    if (rc == 0) rc = columns_of(src, "SELECT * FROM sample_state", b, err, n);
    cols[0] = '\0';
    for (int i = 0; rc == 0 && i < b->n; i++) {
        if (!strcmp(b->name[i], "run") || !has_column(a, b->name[i])) continue;
        size_t len = strlen(cols);
        if (len + strlen(b->name[i]) + 5 >= size) rc = (snprintf(err, n, "too many sample columns"), -1);
        else snprintf(cols + len, size - len, "%s\"%s\"", len ? ", " : "", b->name[i]);
    }
    free(a);
    free(b);
    return rc;
}

typedef struct {
    const char *const *paths;
    int npaths;
    long runs, sweeps;
} merge_job;

#define PARAM_COLS "name, value, unit, text, si"

static int merge_one(dmf_store *st, dmf_store *src, merge_job *job, char *err, size_t n)
{
    id_map v = {0}, c = {0}, r = {0}, w = {0};
    char samples[8192];
    int rc = merge_owners(st, src, "vehicles", "name", "name, saved_at", &v, NULL, err, n);
    if (rc == 0) rc = merge_children(st, src, "vehicle_params", "vehicle", &v, NULL, NULL, PARAM_COLS, err, n);
    if (rc == 0) rc = merge_owners(st, src, "cases", "name", "name, saved_at", &c, NULL, err, n);
    if (rc == 0) rc = merge_children(st, src, "case_params", "case", &c, NULL, NULL, PARAM_COLS, err, n);
    if (rc == 0)
        rc = merge_owners(st, src, "runs", "uuid", "uuid, case_name, vehicle_name, stepper, aero, dt, t_end, "
                          "steps, store_every, store_dt, status, message, wall_time, version, build, started_at, "
                          "finished_at, writer_pid, writer_host, writer_boot, writer_start", &r, &job->runs, err, n);
    if (rc == 0) rc = merge_children(st, src, "run_params", "run", &r, NULL, NULL, "scope, " PARAM_COLS, err, n);
    if (rc == 0) rc = merge_children(st, src, "run_state", "run", &r, NULL, NULL, "i, value", err, n);
    if (rc == 0) rc = merge_children(st, src, "metrics", "run", &r, NULL, NULL, "name, value, unit", err, n);
    if (rc == 0) rc = shared_sample_columns(st, src, samples, sizeof samples, err, n);
    if (rc == 0) rc = merge_children(st, src, "sample_state", "run", &r, NULL, NULL, samples, err, n);
    if (rc == 0)
        rc = merge_owners(st, src, "sweeps", "uuid", "uuid, name, command, vehicle_name, case_name, run_time, "
                          "start, points, status, started_at, finished_at, slurm_dir, slurm_jobs", &w, &job->sweeps, err, n);
    if (rc == 0) rc = merge_children(st, src, "sweep_base", "sweep", &w, NULL, NULL, "scope, " PARAM_COLS, err, n);
    if (rc == 0) rc = merge_children(st, src, "sweep_points", "sweep", &w, "run", &r, "point, status, message", err, n);
    if (rc == 0) rc = merge_children(st, src, "sweep_values", "sweep", &w, NULL, NULL,
                                     "point, k, name, text, value, unit", err, n);
    if (rc == 0) rc = merge_points(st, src, &w, &r, err, n);
    /* A sweep with no point missing any more is complete. */
    if (rc == 0)
        rc = exec(st, "UPDATE sweeps SET status = 'complete', finished_at = coalesce(finished_at, "
                  "strftime('%Y-%m-%dT%H:%M:%SZ', 'now')) WHERE status <> 'complete' AND NOT EXISTS "
                  "(SELECT 1 FROM sweep_points p WHERE p.sweep = sweeps.id AND p.status IN "
                  "('pending', 'running', 'interrupted', 'killed'))", err, n);
    free(v.v);
    free(c.v);
    free(r.v);
    free(w.v);
    return rc;
}

/* Open a file to merge: it must exist and be a database of ours (an
 * older schema is migrated; a newer or corrupt one refused). */
static int open_part(dmf_store *st, const char *path, dmf_store **src, char *err, size_t n)
{
    struct stat sb, me;
    if (stat(path, &sb) != 0) return snprintf(err, n, "db merge: %s: %s", path, strerror(errno)), -1;
    if (!S_ISREG(sb.st_mode)) return snprintf(err, n, "db merge: %s is not a file", path), -1;
    if (sb.st_size == 0) return snprintf(err, n, "db merge: %s is empty, not a dymoflaps database", path), -1;
    if (st->has_file && stat(st->path, &me) == 0 && me.st_dev == sb.st_dev && me.st_ino == sb.st_ino)
        return snprintf(err, n, "db merge: %s is the current database itself", path), -1;
    char why[2048];
    if (dmf_store_open(src, path, why, sizeof why) != 0) return snprintf(err, n, "db merge: %s", why), -1;
    sqlite3_stmt *s;
    int ours = store_prepare(*src, "SELECT uuid FROM runs LIMIT 0", &s, why, sizeof why) == 0;
    if (ours) sqlite3_finalize(s);
    else {
        dmf_store_close(*src);
        return snprintf(err, n, "db merge: %s is not a dymoflaps database (%s)", path, why), -1;
    }
    return 0;
}

static int merge_body(dmf_store *st, void *ctx, char *err, size_t n)
{
    merge_job *job = ctx;
    job->runs = job->sweeps = 0;
    for (int i = 0; i < job->npaths; i++) {
        dmf_store *src;
        if (open_part(st, job->paths[i], &src, err, n) != 0) return -1;
        int rc = merge_one(st, src, job, err, n);
        dmf_store_close(src);
        if (rc != 0) return -1;
    }
    return 0;
}

int dmf_store_merge(dmf_store *st, const char *const *paths, int npaths, long *runs_added,
                    long *sweeps_added, char *err, size_t n)
{
    merge_job job = {paths, npaths, 0, 0};
    if (write_tx(st, merge_body, &job, err, n) != 0) return -1;
    if (runs_added) *runs_added = job.runs;
    if (sweeps_added) *sweeps_added = job.sweeps;
    return 0;
}
