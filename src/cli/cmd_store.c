/* cmd_store.c - the database at the prompt: db, save, load, runs, run show,
 * rerun, compare ID..., and storing each run as it advances. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "cli.h"
#include "dmf/store.h"
#include "table.h"

/* `last` or `last-N`: N (0 for `last`), else -1. */
static long last_offset(const char *word)
{
    if (strncmp(word, "last", 4) != 0) return -1;
    if (word[4] == '\0') return 0;
    char *end;
    long n = word[4] == '-' ? strtol(word + 5, &end, 10) : -1;
    return n >= 1 && n < 1000000 && *end == '\0' && end != word + 5 ? n : -1;
}

int is_run_ref(const char *word)
{
    char *end;
    long long v = strtoll(word, &end, 10);
    return (end != word && *end == '\0' && v > 0) || last_offset(word) >= 0;
}

int parse_run_id(dmf_session *S, const char *word, int64_t *id)
{
    long back = last_offset(word);
    if (back >= 0) { /* the stored runs counted back from the newest */
        dmf_store *st = session_store(S);
        if (!st) return -1;
        int64_t *ids = malloc((size_t)(back + 1) * sizeof *ids);
        int count = 0;
        if (!ids) return cli_error(S, "out of memory"), -1;
        int rc = dmf_store_last_runs(st, (int)back + 1, ids, &count, S->err, sizeof S->err);
        if (rc == 0 && count == back + 1) *id = ids[0];
        else if (rc == 0) cli_error(S, "%s: the database has only %d stored run%s (last is the newest, last-1 the one before)", word, count, count == 1 ? "" : "s");
        free(ids);
        return rc == 0 && count == back + 1 ? 0 : -1;
    }
    if (!is_run_ref(word))
        return cli_error(S, "'%.40s' is not a run id (a positive integer, or last, last-1, ...; `runs` lists "
                            "them)", word), -1;
    *id = strtoll(word, NULL, 10);
    return 0;
}

/* A table printed, or the error of one that could not be kept. */
static int print_table(dmf_session *S, cli_table *t)
{
    return table_print(t) == 0 ? CMD_OK : cli_error(S, "out of memory printing a table");
}

/* The cells `runs` and `run show` both start with. */
static void record_cells(cli_table *t, const dmf_run_record *r)
{
    table_int(t, r->id);
    table_text(t, r->case_name);
    table_text(t, r->vehicle_name);
    table_text(t, r->stepper);
    table_text(t, r->aero);
    table_real(t, r->dt);
    table_real(t, r->t_end);
    table_int(t, r->steps);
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
    cli_table t;
    table_start(&t, 11);
    table_header(&t, cols);
    for (size_t i = 0; i < n; i++) {
        const dmf_run_record *r = &runs[i];
        record_cells(&t, r);
        table_text(&t, r->status);
        table_real_digits(&t, r->wall_time, 4);
        table_text(&t, r->started_at);
    }
    free(runs);
    return print_table(S, &t);
}

static int print_record(dmf_session *S, const dmf_run_record *r)
{
    static const char *const cols[] = {"id", "case_name", "vehicle_name", "stepper", "aero", "dt[s]",
                                       "t_end[s]", "steps", "store_every", "status", "message",
                                       "wall[s]", "version", "started_at", "finished_at"};
    cli_table t;
    table_start(&t, 15);
    table_header(&t, cols);
    record_cells(&t, r);
    table_int(&t, r->store_every);
    table_text(&t, r->status);
    table_text_opt(&t, r->message);
    table_real_digits(&t, r->wall_time, 4);
    table_text(&t, r->version);
    table_text(&t, r->started_at);
    table_text_opt(&t, r->finished_at);
    return print_table(S, &t);
}

static int print_metrics(dmf_session *S, dmf_store *st, int64_t id)
{
    dmf_metric_row *m;
    size_t nm;
    if (dmf_store_run_metrics(st, id, &m, &nm, S->err, sizeof S->err) != 0) return CMD_ERROR;
    static const char *const cols[] = {"metric", "value", "unit"};
    cli_table t;
    table_start(&t, 3);
    table_header(&t, cols);
    for (size_t i = 0; i < nm; i++) {
        table_text(&t, m[i].name);
        table_real(&t, m[i].value);
        table_text(&t, m[i].unit);
    }
    free(m);
    return print_table(S, &t);
}

static int print_params(dmf_session *S, dmf_store *st, int64_t id)
{
    dmf_param_row *p;
    size_t np;
    if (dmf_store_run_params(st, id, &p, &np, S->err, sizeof S->err) != 0) return CMD_ERROR;
    static const char *const cols[] = {"scope", "parameter", "value", "unit"};
    cli_table t;
    table_start(&t, 4);
    table_header(&t, cols);
    for (size_t i = 0; i < np; i++) {
        table_text(&t, p[i].scope);
        table_text(&t, p[i].name);
        table_value(&t, &p[i].value);
        table_text(&t, p[i].unit);
    }
    free(p);
    return print_table(S, &t);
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
    if (print_record(S, &rec) != CMD_OK || print_metrics(S, st, id) != CMD_OK) return CMD_ERROR;
    return print_params(S, st, id);
}

/* The difference column of compare: for two runs the second minus the
 * first, for more the largest minus the smallest; NaN (NULL) when a value
 * is text or missing. */
static double difference(const dmf_store_value *v, int nruns)
{
    double lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < nruns; k++) {
        if (v[k].type != DMF_VALUE_REAL) return NAN;
        lo = fmin(lo, v[k].real);
        hi = fmax(hi, v[k].real);
    }
    return nruns == 2 ? v[1].real - v[0].real : hi - lo;
}

/* One side-by-side table of compare: name, unit, one column per run, the
 * difference; only the rows that differ unless `all`.  Returns how many
 * rows were left out, or -1. */
static long compare_table(dmf_session *S, const char *label, char **words, int nruns,
                          const dmf_compare_row *rows, size_t n, int all)
{
    char names[DMF_ARGS_MAX + 3][48];
    snprintf(names[0], sizeof names[0], "%s", label);
    snprintf(names[1], sizeof names[1], "unit");
    for (int k = 0; k < nruns; k++) snprintf(names[2 + k], sizeof names[0], "run %.30s", words[k]);
    if (nruns == 2) snprintf(names[2 + nruns], sizeof names[0], "run %.16s - run %.16s", words[1], words[0]);
    else snprintf(names[2 + nruns], sizeof names[0], "max - min");
    const char *cols[DMF_ARGS_MAX + 3];
    for (int k = 0; k < nruns + 3; k++) cols[k] = names[k];
    cli_table t;
    table_start(&t, nruns + 3);
    table_header(&t, cols);
    long left_out = 0;
    for (size_t i = 0; i < n; i++) {
        if (!rows[i].differs && !all) {
            left_out++;
            continue;
        }
        char name[128];
        snprintf(name, sizeof name, "%s%s%s", rows[i].scope, rows[i].scope[0] ? "." : "", rows[i].name);
        table_text(&t, name);
        table_text(&t, rows[i].unit);
        for (int k = 0; k < nruns; k++) table_value(&t, &rows[i].values[k]);
        table_real(&t, difference(rows[i].values, nruns));
    }
    return print_table(S, &t) == CMD_OK ? left_out : -1;
}

/* compare ID ID... METRIC...: the metrics named, in that order, side by side. */
static int compare_named_metrics(dmf_session *S, dmf_store *st, char **ids_words, int nruns,
                                 const int64_t *ids, char **names, int nnames)
{
    dmf_compare_row *rows, *picked = malloc((size_t)nnames * sizeof *picked);
    size_t n;
    if (!picked) return cli_error(S, "out of memory");
    if (dmf_store_compare_metrics(st, ids, nruns, &rows, &n, S->err, sizeof S->err) != 0) {
        free(picked);
        return CMD_ERROR;
    }
    int rc = CMD_OK;
    for (int k = 0; k < nnames && rc == CMD_OK; k++) {
        size_t i = 0;
        while (i < n && strcmp(rows[i].name, names[k]) != 0) i++;
        if (i < n) picked[k] = rows[i];
        else rc = cli_error(S, "compare: no run of these has a metric '%.60s' (`metrics ID` lists a run's)", names[k]);
    }
    if (rc == CMD_OK && compare_table(S, "metric", ids_words, nruns, picked, (size_t)nnames, 1) < 0) rc = CMD_ERROR;
    free(picked);
    free(rows);
    return rc;
}

/* compare ID ID... [all | METRIC...]: the parameters, then the metrics, that
 * differ (all of them with `all`), side by side; or only the metrics named. */
int compare_runs(dmf_session *S, int argc, char **argv)
{
    int nruns = 0;
    while (1 + nruns < argc && is_run_ref(argv[1 + nruns])) nruns++;
    int all = argc == nruns + 2 && strcmp(argv[argc - 1], "all") == 0;
    int nnames = all ? 0 : argc - 1 - nruns;
    if (nruns < 2)
        return cli_error(S, "compare: at least two run ids; usage: compare ID ID... [all | METRIC...]");
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    int64_t ids[DMF_ARGS_MAX];
    for (int i = 0; i < nruns; i++) {
        if (parse_run_id(S, argv[i + 1], &ids[i]) != 0) return CMD_ERROR;
        dmf_stored_run r;
        if (dmf_store_load_run(st, ids[i], &r, S->err, sizeof S->err) != 0) return CMD_ERROR;
    }
    char idtext[DMF_ARGS_MAX][24], *idwords[DMF_ARGS_MAX]; /* the columns name runs by id, also for last-N */
    for (int i = 0; i < nruns; i++) {
        snprintf(idtext[i], sizeof idtext[i], "%lld", (long long)ids[i]);
        idwords[i] = idtext[i];
    }
    if (nnames > 0) return compare_named_metrics(S, st, idwords, nruns, ids, argv + 1 + nruns, nnames);
    dmf_compare_row *rows;
    size_t n;
    if (dmf_store_compare_params(st, ids, nruns, &rows, &n, S->err, sizeof S->err) != 0) return CMD_ERROR;
    printf(all ? "# parameters\n" : "# parameters that differ\n");
    long same_params = compare_table(S, "parameter", idwords, nruns, rows, n, all);
    free(rows);
    if (same_params < 0) return CMD_ERROR;
    if (dmf_store_compare_metrics(st, ids, nruns, &rows, &n, S->err, sizeof S->err) != 0) return CMD_ERROR;
    printf(all ? "# metrics\n" : "# metrics that differ\n");
    long same_metrics = compare_table(S, "metric", idwords, nruns, rows, n, all);
    free(rows);
    if (same_metrics < 0) return CMD_ERROR;
    if (!all) {
        char again[DMF_LINE_MAX];
        join_words(again, sizeof again, argc, argv);
        printf("# left out: %ld parameters and %ld metrics equal in every run (`%s all` lists them)\n",
               same_params, same_metrics, again);
    }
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
