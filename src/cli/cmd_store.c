/* cmd_store.c - the database at the prompt: db, save, load, runs, run show,
 * rerun, compare ID..., and storing each run as it advances. */
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "dmf/store.h"

int parse_run_id(dmf_session *S, const char *word, int64_t *id)
{
    char *end;
    long long v = strtoll(word, &end, 10);
    if (*end || end == word || v <= 0)
        return cli_error(S, "'%.40s' is not a run id (a positive integer; `runs` lists them)", word), -1;
    *id = v;
    return 0;
}

/* ---- printing query results as aligned tables ---------------------------- */

typedef struct {
    int header_done;
    long rows;
} table_ctx;

static int print_row(void *ctx, int n, const char *const *v, const char *const *names)
{
    table_ctx *t = ctx;
    if (!t->header_done) {
        printf("#");
        for (int i = 0; i < n; i++) printf("%s%s", i ? "\t" : " ", names[i]);
        printf("\n");
        t->header_done = 1;
    }
    for (int i = 0; i < n; i++) printf("%s%s", i ? "\t" : "  ", v[i] ? v[i] : "-");
    printf("\n");
    t->rows++;
    return 0;
}

static int query_table(dmf_session *S, const char *sql, const char *const *params, int n)
{
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    table_ctx t = {0};
    if (dmf_store_query(st, sql, params, n, print_row, &t, S->err, sizeof S->err) != 0)
        return CMD_ERROR;
    if (t.rows == 0) printf("# (none)\n");
    return CMD_OK;
}

int cmd_runs(dmf_session *S, int argc, char **argv)
{
    const char *case_name = "", *last = "-1";
    for (int i = 1; i < argc; i += 2) {
        if (i + 1 >= argc) return cli_error(S, "runs: '%s' needs a value; usage: runs [case NAME] [last N]", argv[i]);
        if (strcmp(argv[i], "case") == 0) case_name = argv[i + 1];
        else if (strcmp(argv[i], "last") == 0) {
            char *end;
            long n = strtol(argv[i + 1], &end, 10);
            if (*end || n < 1) return cli_error(S, "runs: last '%.40s' is not a positive count", argv[i + 1]);
            last = argv[i + 1];
        } else return cli_error(S, "runs: unknown '%.40s'; usage: runs [case NAME] [last N]", argv[i]);
    }
    const char *p[2] = {case_name, last};
    return query_table(S,
        "SELECT * FROM (SELECT id, case_name AS \"case\", vehicle_name AS vehicle, stepper, aero, "
        "dt AS \"dt[s]\", t_end AS \"t_end[s]\", steps, status, round(wall_time, 4) AS \"wall[s]\", "
        "started_at FROM runs WHERE ?1 = '' OR case_name = ?1 ORDER BY id DESC "
        "LIMIT CAST(?2 AS INTEGER)) ORDER BY id", p, 2);
}

int run_show(dmf_session *S, const char *idword)
{
    int64_t id;
    if (parse_run_id(S, idword, &id) != 0) return CMD_ERROR;
    const char *p[1] = {idword};
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    dmf_stored_run r;
    if (dmf_store_load_run(st, id, &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    if (query_table(S, "SELECT id, case_name, vehicle_name, stepper, aero, dt AS \"dt[s]\", "
                       "t_end AS \"t_end[s]\", steps, store_every, status, message, "
                       "wall_time AS \"wall[s]\", version, started_at, finished_at "
                       "FROM runs WHERE id = ?1", p, 1) != CMD_OK)
        return CMD_ERROR;
    if (query_table(S, "SELECT name AS metric, value, unit FROM metrics WHERE run = ?1 ORDER BY name",
                    p, 1) != CMD_OK)
        return CMD_ERROR;
    return query_table(S, "SELECT scope, name AS parameter, coalesce(text, value) AS value, unit "
                          "FROM run_params WHERE run = ?1 ORDER BY scope DESC, rowid", p, 1);
}

/* compare ID ID...: parameters that differ, then all metrics, side by side. */
int compare_runs(dmf_session *S, int argc, char **argv)
{
    if (argc < 3) return cli_error(S, "compare: at least two run ids; usage: compare ID ID...");
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    char sql[4096];
    size_t len = (size_t)snprintf(sql, sizeof sql, "SELECT k.scope || '.' || k.name AS parameter, k.unit");
    for (int i = 1; i < argc; i++) {
        int64_t id;
        if (parse_run_id(S, argv[i], &id) != 0) return CMD_ERROR;
        dmf_stored_run r;
        if (dmf_store_load_run(st, id, &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
        len += (size_t)snprintf(sql + len, sizeof sql - len,
            ", (SELECT coalesce(text, value) FROM run_params p WHERE p.run = ?%d AND p.scope = k.scope "
            "AND p.name = k.name) AS \"run %s\"", i, argv[i]);
    }
    snprintf(sql + len, sizeof sql - len,
             " FROM (SELECT DISTINCT scope, name, unit FROM run_params WHERE run IN (?1, ?2)) k");
    /* Keep only rows whose values differ: wrap and filter. */
    char diff[8192];
    size_t dl = (size_t)snprintf(diff, sizeof diff, "SELECT * FROM (%s) WHERE ", sql);
    for (int i = 2; i < argc; i++)
        dl += (size_t)snprintf(diff + dl, sizeof diff - dl, "%s\"run %s\" IS NOT \"run %s\"",
                               i > 2 ? " OR " : "", argv[1], argv[i]);
    printf("# parameters that differ\n");
    if (query_table(S, diff, (const char *const *)argv + 1, argc - 1) != CMD_OK) return CMD_ERROR;
    len = (size_t)snprintf(sql, sizeof sql, "SELECT k.name AS metric, k.unit");
    for (int i = 1; i < argc; i++)
        len += (size_t)snprintf(sql + len, sizeof sql - len,
            ", (SELECT value FROM metrics m WHERE m.run = ?%d AND m.name = k.name) AS \"run %s\"", i, argv[i]);
    snprintf(sql + len, sizeof sql - len,
             " FROM (SELECT DISTINCT name, unit FROM metrics WHERE run IN (?1, ?2)) k ORDER BY k.name");
    printf("# metrics\n");
    return query_table(S, sql, (const char *const *)argv + 1, argc - 1);
}

static int load_run(dmf_session *S, const char *idword)
{
    int64_t id;
    dmf_stored_run r;
    if (parse_run_id(S, idword, &id) != 0) return CMD_ERROR;
    if (dmf_ws_load_run(&S->ws, id, &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    printf("run %s (%s, %s) loaded at t = %.10g s after %ld steps\n", idword, r.cas.name,
           r.vehicle.name, r.t, r.steps);
    return CMD_OK;
}

int cmd_save(dmf_session *S, int argc, char **argv)
{
    const char *kind = argv[1];
    int vehicle = strcmp(kind, "vehicle") == 0;
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    if (argc == 3 && !dmf_ws_valid_name(vehicle ? DMF_VEHICLES : DMF_CASES, argv[2], S->err, sizeof S->err))
        return CMD_ERROR;
    dmf_vehicle v = *cur_vehicle(S);
    dmf_case c = *cur_case(S);
    char *name = vehicle ? v.name : c.name;
    if (argc == 3) snprintf(name, DMF_NAME_MAX, "%s", argv[2]);
    int rc = vehicle ? dmf_store_save_vehicle(st, &v, S->err, sizeof S->err)
                     : dmf_store_save_case(st, &c, S->err, sizeof S->err);
    if (rc != 0) return CMD_ERROR;
    printf("%s %s saved to %s\n", kind, name, dmf_store_path(st));
    return CMD_OK;
}

int cmd_load(dmf_session *S, int argc, char **argv)
{
    (void)argc;
    if (strcmp(argv[1], "run") == 0) return load_run(S, argv[2]);
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    if (strcmp(argv[1], "vehicle") == 0) {
        dmf_vehicle v;
        if (dmf_store_load_vehicle(st, argv[2], &v, S->err, sizeof S->err) != 0) return CMD_ERROR;
        return dmf_ws_put(&S->ws, DMF_VEHICLES, &v, S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
    }
    dmf_case c;
    if (dmf_store_load_case(st, argv[2], &c, S->err, sizeof S->err) != 0) return CMD_ERROR;
    return dmf_ws_put(&S->ws, DMF_CASES, &c, S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
}

int cmd_db(dmf_session *S, int argc, char **argv)
{
    const char *sub = argv[1];
    if (strcmp(sub, "open") == 0) {
        if (argc != 3) return cli_error(S, "usage: db open FILE");
        return dmf_ws_open_db(&S->ws, argv[2], S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
    }
    if (strcmp(sub, "close") == 0) {
        if (argc != 2) return cli_error(S, "usage: db close");
        dmf_ws_close_db(&S->ws);
        return CMD_OK;
    }
    if (strcmp(sub, "schema") == 0) {
        fputs(dmf_schema_sql, stdout); /* what a new database gets */
        return CMD_OK;
    }
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    if (strcmp(sub, "info") == 0) {
        dmf_store_info info;
        if (dmf_store_get_info(st, &info, S->err, sizeof S->err) != 0) return CMD_ERROR;
        printf("file %s\nschema version %d\nvehicles %ld\ncases %ld\nruns %ld\nsamples %ld\n",
               dmf_store_path(st), info.schema_version, info.vehicles, info.cases, info.runs,
               info.samples);
        return CMD_OK;
    }
    if (strcmp(sub, "vacuum") == 0) return dmf_store_vacuum(st, S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
    int64_t id;
    if (strcmp(sub, "delete") == 0) {
        if (argc != 4 || strcmp(argv[2], "run") != 0) return cli_error(S, "usage: db delete run ID");
        if (parse_run_id(S, argv[3], &id) != 0) return CMD_ERROR;
        if (dmf_store_delete_run(st, id, S->err, sizeof S->err) != 0) return CMD_ERROR;
        dmf_ws_run_deleted(&S->ws, id);
        return CMD_OK;
    }
    /* export */
    if (argc != 4) return cli_error(S, "usage: db export ID FILE.csv");
    if (parse_run_id(S, argv[2], &id) != 0) return CMD_ERROR;
    return dmf_store_export_csv(st, id, argv[3], S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
}
