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

static void header(const char *const *names, int n)
{
    printf("#");
    for (int i = 0; i < n; i++) printf("%s%s", i ? "\t" : " ", names[i]);
    printf("\n");
}

static void none(size_t rows)
{
    if (rows == 0) printf("# (none)\n");
}

/* Cells of a row: *col counts them. */
static void cell(int *col, const char *text)
{
    printf("%s%s", (*col)++ ? "\t" : "  ", text);
}

static void cell_opt(int *col, const char *text) { cell(col, text[0] ? text : "-"); }

static void cell_real(int *col, double v)
{
    char buf[64] = "-";
    if (!isnan(v)) dmf_store_format_real(v, buf, sizeof buf);
    cell(col, buf);
}

static void cell_int(int *col, int64_t v)
{
    char buf[32] = "-";
    if (v >= 0) snprintf(buf, sizeof buf, "%" PRId64, v);
    cell(col, buf);
}

static void cell_value(int *col, const dmf_store_value *v)
{
    if (v->type == DMF_VALUE_REAL) cell_real(col, v->real);
    else cell(col, v->type == DMF_VALUE_TEXT ? v->text : "-");
}

static void end_row(void) { printf("\n"); }

/* The cells `runs` and `run show` both start with. */
static void record_cells(int *c, const dmf_run_record *r)
{
    cell_int(c, r->id);
    cell(c, r->case_name);
    cell(c, r->vehicle_name);
    cell(c, r->stepper);
    cell(c, r->aero);
    cell_real(c, r->dt);
    cell_real(c, r->t_end);
    cell_int(c, r->steps);
}

int cmd_runs(dmf_session *S, int argc, char **argv)
{
    const char *case_name = "";
    long last = -1;
    for (int i = 1; i < argc; i += 2) {
        if (i + 1 >= argc) return cli_error(S, "runs: '%s' needs a value; usage: runs [case NAME] [last N]", argv[i]);
        if (strcmp(argv[i], "case") == 0) case_name = argv[i + 1];
        else if (strcmp(argv[i], "last") == 0) {
            char *end;
            last = strtol(argv[i + 1], &end, 10);
            if (*end || last < 1) return cli_error(S, "runs: last '%.40s' is not a positive count", argv[i + 1]);
        } else return cli_error(S, "runs: unknown '%.40s'; usage: runs [case NAME] [last N]", argv[i]);
    }
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    dmf_run_record *runs;
    size_t n;
    if (dmf_store_list_runs(st, case_name, last, &runs, &n, S->err, sizeof S->err) != 0) return CMD_ERROR;
    static const char *const cols[] = {"id", "case", "vehicle", "stepper", "aero", "dt[s]", "t_end[s]",
                                       "steps", "status", "wall[s]", "started_at"};
    if (n) header(cols, 11);
    for (size_t i = 0; i < n; i++) {
        const dmf_run_record *r = &runs[i];
        int c = 0;
        record_cells(&c, r);
        cell(&c, r->status);
        cell_real(&c, r->wall_time);
        cell(&c, r->started_at);
        end_row();
    }
    none(n);
    free(runs);
    return CMD_OK;
}

static void print_record(const dmf_run_record *r)
{
    static const char *const cols[] = {"id", "case_name", "vehicle_name", "stepper", "aero", "dt[s]",
                                       "t_end[s]", "steps", "store_every", "status", "message",
                                       "wall[s]", "version", "started_at", "finished_at"};
    header(cols, 15);
    int c = 0;
    record_cells(&c, r);
    cell_int(&c, r->store_every);
    cell(&c, r->status);
    cell_opt(&c, r->message);
    cell_real(&c, r->wall_time);
    cell(&c, r->version);
    cell(&c, r->started_at);
    cell_opt(&c, r->finished_at);
    end_row();
}

int run_show(dmf_session *S, const char *idword)
{
    int64_t id;
    if (parse_run_id(S, idword, &id) != 0) return CMD_ERROR;
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    dmf_stored_run r;
    if (dmf_store_load_run(st, id, &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    dmf_run_record rec;
    if (dmf_store_get_run(st, id, &rec, S->err, sizeof S->err) != 0) return CMD_ERROR;
    print_record(&rec);
    dmf_metric_row *m;
    size_t nm;
    if (dmf_store_run_metrics(st, id, &m, &nm, S->err, sizeof S->err) != 0) return CMD_ERROR;
    static const char *const mcols[] = {"metric", "value", "unit"};
    if (nm) header(mcols, 3);
    for (size_t i = 0; i < nm; i++) {
        int c = 0;
        cell(&c, m[i].name);
        cell_real(&c, m[i].value);
        cell(&c, m[i].unit);
        end_row();
    }
    none(nm);
    free(m);
    dmf_param_row *p;
    size_t np;
    if (dmf_store_run_params(st, id, &p, &np, S->err, sizeof S->err) != 0) return CMD_ERROR;
    static const char *const pcols[] = {"scope", "parameter", "value", "unit"};
    if (np) header(pcols, 4);
    for (size_t i = 0; i < np; i++) {
        int c = 0;
        cell(&c, p[i].scope);
        cell(&c, p[i].name);
        cell_value(&c, &p[i].value);
        cell(&c, p[i].unit);
        end_row();
    }
    none(np);
    free(p);
    return CMD_OK;
}

/* One side-by-side table of compare: label column, unit, one per run. */
static void compare_table(const char *label, char **words, int nruns, const dmf_compare_row *rows,
                          size_t n)
{
    if (n) {
        printf("# %s\tunit", label);
        for (int k = 0; k < nruns; k++) printf("\trun %s", words[k]);
        printf("\n");
    }
    for (size_t i = 0; i < n; i++) {
        char name[128];
        snprintf(name, sizeof name, "%s%s%s", rows[i].scope, rows[i].scope[0] ? "." : "", rows[i].name);
        int c = 0;
        cell(&c, name);
        cell(&c, rows[i].unit);
        for (int k = 0; k < nruns; k++) cell_value(&c, &rows[i].values[k]);
        end_row();
    }
    none(n);
}

/* compare ID ID...: parameters that differ, then all metrics, side by side. */
int compare_runs(dmf_session *S, int argc, char **argv)
{
    if (argc < 3) return cli_error(S, "compare: at least two run ids; usage: compare ID ID...");
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    int64_t ids[DMF_ARGS_MAX];
    int nruns = argc - 1;
    for (int i = 0; i < nruns; i++) {
        if (parse_run_id(S, argv[i + 1], &ids[i]) != 0) return CMD_ERROR;
        dmf_stored_run r;
        if (dmf_store_load_run(st, ids[i], &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    }
    dmf_compare_row *rows;
    size_t n;
    if (dmf_store_compare_params(st, ids, nruns, &rows, &n, S->err, sizeof S->err) != 0) return CMD_ERROR;
    printf("# parameters that differ\n");
    compare_table("parameter", argv + 1, nruns, rows, n);
    free(rows);
    if (dmf_store_compare_metrics(st, ids, nruns, &rows, &n, S->err, sizeof S->err) != 0) return CMD_ERROR;
    printf("# metrics\n");
    compare_table("metric", argv + 1, nruns, rows, n);
    free(rows);
    return CMD_OK;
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

static int db_merge(dmf_session *S, int argc, char **argv);

int cmd_db(dmf_session *S, int argc, char **argv)
{
    const char *sub = argv[1];
    if (strcmp(sub, "merge") == 0) return db_merge(S, argc, argv);
    if (argc > 4) return cli_error(S, "db %s: too many arguments; usage: %s", sub, session_command(S, "db")->usage);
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
        printf("size %.3g MB (%.3g MB unused)\nlargest runs", info.bytes / 1e6, info.free_bytes / 1e6);
        for (int i = 0; i < info.nlargest; i++)
            printf("%s run %lld (%ld samples)", i ? "," : "", (long long)info.largest[i],
                   info.largest_samples[i]);
        printf("%s\n", info.nlargest ? "" : " -");
        return CMD_OK;
    }
    if (strcmp(sub, "vacuum") == 0) return dmf_store_vacuum(st, S->err, sizeof S->err) ? CMD_ERROR : CMD_OK;
    int64_t id;
    if (strcmp(sub, "delete") == 0) {
        if (argc != 4 || strcmp(argv[2], "run") != 0) return cli_error(S, "usage: db delete run ID");
        if (parse_run_id(S, argv[3], &id) != 0) return CMD_ERROR;
        long samples;
        if (dmf_store_delete_run(st, id, &samples, S->err, sizeof S->err) != 0) return CMD_ERROR;
        fprintf(stderr, "deleted run %lld and its %ld samples from %s\n", (long long)id, samples,
                dmf_store_path(st));
        dmf_ws_run_deleted(&S->ws, id);
        return CMD_OK;
    }
    /* export */
    if (argc != 4) return cli_error(S, "usage: db export ID FILE.csv");
    if (parse_run_id(S, argv[2], &id) != 0) return CMD_ERROR;
    long rows;
    if (dmf_store_export_csv(st, id, argv[3], &rows, S->err, sizeof S->err) != 0) return CMD_ERROR;
    fprintf(stderr, "wrote %ld samples of run %lld to %s\n", rows, (long long)id, argv[3]);
    return CMD_OK;
}

/* db merge FILE...: other databases' runs, sweeps, vehicles and cases, in one transaction. */
static int db_merge(dmf_session *S, int argc, char **argv)
{
    if (argc < 3) return cli_error(S, "usage: db merge FILE...");
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    long runs, sweeps;
    if (dmf_store_merge(st, (const char *const *)argv + 2, argc - 2, &runs, &sweeps, S->err, sizeof S->err) != 0)
        return CMD_ERROR;
    if (!S->quiet)
        fprintf(stderr, "merged %d file%s into %s: %ld new runs, %ld new sweeps\n", argc - 2, argc > 3 ? "s" : "",
                dmf_store_path(st), runs, sweeps);
    return CMD_OK;
}
