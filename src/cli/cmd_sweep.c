/* cmd_sweep.c - `sweep` and `sweeps`: parameter sweeps run by worker
 * processes on this machine, their progress line, their tables; the runs
 * of a sweep for compare and rerun. */
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "table.h"

static const char sweep_usage[] =
    "sweep PARAM LIST [PARAM LIST ...] [jobs N] [trim] [run TIME] [name NAME] [slurm DIR [submit]]";

static int is_keyword(const char *w)
{
    static const char *const words[] = {"jobs", "run", "name", "trim", "slurm", "submit", "uuid",
                                        "points", NULL};
    for (int i = 0; words[i]; i++)
        if (!strcmp(w, words[i])) return 1;
    return 0;
}

static int parse_count(dmf_session *S, const char *what, const char *word, long lo, long hi, long *out)
{
    char *end;
    long v = strtol(word, &end, 10);
    if (*end || end == word || v < lo || v > hi)
        return cli_error(S, "sweep: %s '%.40s' is not a whole number from %ld to %ld", what, word, lo, hi), -1;
    *out = v;
    return 0;
}

static int parse_sweep_id(dmf_session *S, const char *word, int64_t *id)
{
    char *end;
    long long v = strtoll(word, &end, 10);
    if (*end || end == word || v <= 0)
        return cli_error(S, "'%.40s' is not a sweep id (a positive integer; `sweeps` lists them)", word), -1;
    *id = v;
    return 0;
}

/* What `sweep PARAM LIST ...` asks for. */
typedef struct {
    dmf_sweep_spec spec;
    dmf_sweep_record rec;
    long jobs, first, last;      /* first..last: the points to run (0: all) */
    const char *slurm_dir;
    int submit;
    char task_words[DMF_LINE_MAX]; /* the words a Slurm task repeats: the lists, run, name */
    dmf_settings settings;         /* the session's, with slurm.* options of the command */
} sweep_request;

/* Append a word to a task's command ('quoted' when it has blanks). */
static void task_word(sweep_request *r, const char *w)
{
    size_t len = strlen(r->task_words);
    int quote = strpbrk(w, " \t") != NULL;
    snprintf(r->task_words + len, sizeof r->task_words - len, "%s%s%s%s", len ? " " : "", quote ? "'" : "", w,
             quote ? "'" : "");
}

/* PARAM LIST [UNIT...] [log]: the words after LIST up to the next keyword
 * or parameter (one followed by a value list) are its unit. */
static int parse_axis(dmf_session *S, int *i, int argc, char **argv, sweep_request *r)
{
    int from = *i;
    const char *param = argv[(*i)++];
    if (*i >= argc || is_keyword(argv[*i]))
        return cli_error(S, "sweep: %.60s needs a LIST (v1,v2,... or A:B:N [log]); usage: %s", param,
                         sweep_usage), -1;
    const char *list = argv[(*i)++];
    char unit[256] = "";
    int log = 0;
    while (*i < argc && !is_keyword(argv[*i])) {
        const char *w = argv[*i];
        if (!strcmp(w, "log")) log = 1;
        else if (dmf_param_find(w) && *i + 1 < argc && !is_keyword(argv[*i + 1])) break;
        else snprintf(unit + strlen(unit), sizeof unit - strlen(unit), "%s%s", unit[0] ? " " : "", w);
        (*i)++;
    }
    char why[512];
    if (dmf_sweep_add(&r->spec, param, list, unit, log, why, sizeof why) != 0)
        return cli_error(S, "sweep: %s", why), -1;
    for (int k = from; k < *i; k++) task_word(r, argv[k]);
    return 0;
}

static int parse_time(dmf_session *S, int *i, int argc, char **argv, double *T)
{
    char text[128], why[256];
    if (*i >= argc) return cli_error(S, "sweep: run needs a TIME (e.g. run 10 s)"), -1;
    const char *t = argv[(*i)++];
    /* "run 10 s": a unit word after the number, when it makes a time */
    if (*i < argc && !is_keyword(argv[*i]) && !dmf_param_find(argv[*i])) {
        snprintf(text, sizeof text, "%s %s", t, argv[*i]);
        if (dmf_parse_quantity(text, DMF_P_REAL, "s", T, why, sizeof why) == 0) {
            (*i)++;
            return *T > 0 ? 0 : (cli_error(S, "sweep: run %s: a time > 0 s is expected", text), -1);
        }
    }
    if (dmf_parse_quantity(t, DMF_P_REAL, "s", T, why, sizeof why) != 0) return cli_error(S, "sweep: run: %s", why), -1;
    if (!(*T > 0)) return cli_error(S, "sweep: run %s: a time > 0 s is expected", t), -1;
    return 0;
}

static int parse_points(dmf_session *S, const char *w, long *first, long *last)
{
    char *end;
    *first = strtol(w, &end, 10);
    *last = *end == '-' ? strtol(end + 1, &end, 10) : *first;
    if (*end || *first < 1 || *last < *first)
        return cli_error(S, "sweep: points '%.40s' is not A-B (point numbers from 1)", w), -1;
    return 0;
}

static int parse_request(dmf_session *S, int argc, char **argv, sweep_request *r)
{
    memset(r, 0, sizeof *r);
    r->rec.run_time = NAN;
    r->jobs = dmf_sweep_cores();
    r->settings = S->ws.settings;
    join_words(r->rec.command, sizeof r->rec.command, argc, argv);
    task_word(r, "sweep");
    for (int i = 1; i < argc;) {
        const char *w = argv[i];
        if (!strncmp(w, "slurm.", 6) && dmf_param_find(w)) { /* an option: slurm.time T */
            char why[512];
            dmf_param_target t = {NULL, NULL, &r->settings};
            if (i + 1 >= argc) return cli_error(S, "sweep: %s needs a value", w), -1;
            if (dmf_param_set(dmf_param_find(w), t, argv[i + 1], why, sizeof why) != 0)
                return cli_error(S, "sweep: %s", why), -1;
            i += 2;
            continue;
        }
        if (!strcmp(w, "trim")) { /* each point trimmed, then run */
            r->rec.trim = 1;
            task_word(r, w);
            i++;
            continue;
        }
        if (!is_keyword(w)) {
            if (parse_axis(S, &i, argc, argv, r) != 0) return -1;
            continue;
        }
        i++;
        if (!strcmp(w, "submit")) {
            if (!r->slurm_dir) return cli_error(S, "sweep: submit goes after slurm DIR"), -1;
            r->submit = 1;
            continue;
        }
        if (i >= argc) return cli_error(S, "sweep: %s needs a value; usage: %s", w, sweep_usage), -1;
        if (!strcmp(w, "run")) {
            int from = i;
            if (parse_time(S, &i, argc, argv, &r->rec.run_time) != 0) return -1;
            task_word(r, "run");
            for (int k = from; k < i; k++) task_word(r, argv[k]);
            continue;
        }
        const char *v = argv[i++];
        if (!strcmp(w, "jobs")) {
            if (parse_count(S, "jobs", v, 1, 1024, &r->jobs) != 0) return -1;
        } else if (!strcmp(w, "name")) {
            if (strlen(v) >= sizeof r->rec.name) return cli_error(S, "sweep: name '%.40s...' is too long", v), -1;
            snprintf(r->rec.name, sizeof r->rec.name, "%s", v);
            task_word(r, "name");
            task_word(r, v);
        } else if (!strcmp(w, "slurm")) {
            r->slurm_dir = v;
        } else if (!strcmp(w, "uuid")) {
            if (strlen(v) != 32 || strspn(v, "0123456789abcdef") != 32)
                return cli_error(S, "sweep: uuid '%.40s' is not 32 lower-case hex digits", v), -1;
            snprintf(r->rec.uuid, sizeof r->rec.uuid, "%s", v);
        } else if (parse_points(S, v, &r->first, &r->last) != 0) {
            return -1;
        }
    }
    if (r->spec.naxes == 0) return cli_error(S, "sweep: no parameter to sweep; usage: %s", sweep_usage), -1;
    if (r->last > r->spec.npoints)
        return cli_error(S, "sweep: points %ld-%ld: the sweep has %ld points", r->first, r->last,
                         r->spec.npoints), -1;
    return 0;
}

/* ---- running the workers ------------------------------------------------------ */

typedef struct {
    dmf_session *S;
    char exe[PATH_MAX];
    int drawn;
} sweep_ui;

/* The worker: this program, on the same database, one point. */
static int worker_argv(void *ctx, int64_t sweep, long point, long threads, char **argv, int maxargs,
                       char *buf, size_t n)
{
    sweep_ui *ui = ctx;
    const char *db = dmf_store_path(ui->S->ws.store);
    int len = snprintf(buf, n, "%s%c-q%c--db%c%s%c-c%csweep point %" PRId64 " %ld threads %ld", ui->exe, 0, 0,
                       0, db, 0, 0, sweep, point, threads);
    if (len < 0 || (size_t)len >= n || maxargs < 7) return -1;
    char *p = buf;
    for (int k = 0; k < 6; k++) {
        argv[k] = p;
        p += strlen(p) + 1;
    }
    argv[6] = NULL;
    return 0;
}

static void progress_text(const dmf_sweep_progress *p, char *buf, size_t n)
{
    int len = snprintf(buf, n, "sweep %" PRId64 ": %ld/%ld done, %ld failed", p->sweep, p->done, p->points,
                       p->failed);
    if (p->done < p->points && !isnan(p->eta)) snprintf(buf + len, n - (size_t)len, ", eta %.0f s", p->eta);
    else if (p->done == p->points) snprintf(buf + len, n - (size_t)len, ", %.3g s", p->elapsed);
}

static void show_progress(void *ctx, const dmf_sweep_progress *p)
{
    sweep_ui *ui = ctx;
    if (ui->S->quiet || !isatty(STDERR_FILENO)) return;
    char line[160];
    progress_text(p, line, sizeof line);
    fprintf(stderr, "\r\033[K%s", line);
    ui->drawn = 1;
}

static void worker_warning(void *ctx, const char *line)
{
    sweep_ui *ui = ctx;
    if (ui->drawn) fprintf(stderr, "\r\033[K");
    fprintf(stderr, "warning: %s\n", line);
}

/* Run the sweep's missing points (first..last when last > 0) and say how it went. */
static int execute(dmf_session *S, int64_t id, long jobs, long first, long last)
{
    sweep_ui ui = {S, "", 0};
    ssize_t len = readlink("/proc/self/exe", ui.exe, sizeof ui.exe - 1);
    if (len <= 0) return cli_error(S, "sweep: cannot find this program's path (/proc/self/exe) to start workers");
    ui.exe[len] = '\0';
    dmf_sweep_hooks hooks = {&ui, worker_argv, show_progress, worker_warning};
    dmf_sweep_outcome out;
    int rc = dmf_sweep_execute(&S->ws, id, (int)jobs, first, last, &hooks, &out, S->err, sizeof S->err);
    if (ui.drawn) fprintf(stderr, "\r\033[K");
    if (rc != 0) return CMD_ERROR;
    char line[160];
    progress_text(&out.last, line, sizeof line);
    long missing = out.last.points - out.last.done;
    if (!S->quiet || out.signal) {
        fprintf(stderr, "%s", line);
        if (out.signal) fprintf(stderr, "; %s", out.signal == SIGINT ? "interrupted" : strsignal(out.signal));
        if (missing > 0 && last == 0) fprintf(stderr, "; `sweep resume %" PRId64 "` runs the %ld missing", id, missing);
        fprintf(stderr, "\n");
    }
    if (out.signal == SIGTERM || out.signal == SIGHUP) {
        S->exit_status = 128 + out.signal;
        return CMD_QUIT;
    }
    return CMD_OK;
}

/* ---- sub-commands ------------------------------------------------------------ */

/* sweep point ID K [threads T]: a worker's job (the sweep starts these). */
static int sweep_point(dmf_session *S, int argc, char **argv)
{
    int64_t id;
    long point, threads = 0;
    if (argc != 4 && !(argc == 6 && !strcmp(argv[4], "threads")))
        return cli_error(S, "usage: sweep point ID K [threads T] (what the workers of a sweep run)");
    if (parse_sweep_id(S, argv[2], &id) != 0 || parse_count(S, "point", argv[3], 1, LONG_MAX, &point) != 0 ||
        (argc == 6 && parse_count(S, "threads", argv[5], 1, 4096, &threads) != 0))
        return CMD_ERROR;
    dmf_run_status st = dmf_sweep_run_point(&S->ws, id, point, threads, S->err, sizeof S->err);
    if (st == DMF_RUN_OK) return CMD_OK;
    S->exit_status = st == DMF_RUN_INTERRUPTED ? DMF_SWEEP_EXIT_STOPPED : DMF_SWEEP_EXIT_FAILED;
    return CMD_QUIT;
}

static int sweep_resume(dmf_session *S, int argc, char **argv)
{
    int64_t id;
    long jobs = dmf_sweep_cores(), first = 0, last = 0;
    if (argc < 3) return cli_error(S, "usage: sweep resume ID [jobs N]");
    if (parse_sweep_id(S, argv[2], &id) != 0) return CMD_ERROR;
    for (int i = 3; i < argc; i += 2) {
        if (i + 1 >= argc) return cli_error(S, "sweep resume: %s needs a value; usage: sweep resume ID [jobs N]", argv[i]);
        if (!strcmp(argv[i], "jobs")) {
            if (parse_count(S, "jobs", argv[i + 1], 1, 1024, &jobs) != 0) return CMD_ERROR;
        } else if (!strcmp(argv[i], "points")) {
            if (parse_points(S, argv[i + 1], &first, &last) != 0) return CMD_ERROR;
        } else {
            return cli_error(S, "sweep resume: unexpected '%.40s'; usage: sweep resume ID [jobs N]", argv[i]);
        }
    }
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    dmf_sweep_record rec;
    if (dmf_store_get_sweep(st, id, &rec, S->err, sizeof S->err) != 0) return CMD_ERROR;
    if (rec.missing == 0) {
        printf("sweep %" PRId64 " has no missing points (%ld complete, %ld failed)\n", id, rec.complete, rec.failed);
        return CMD_OK;
    }
    return execute(S, id, jobs, first, last);
}

/* The sweep's points, or CMD_ERROR. */
static int load_points(dmf_session *S, int64_t id, dmf_sweep_point **pts, size_t *n)
{
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    return dmf_store_sweep_points(st, id, pts, n, S->err, sizeof S->err) == 0 ? CMD_OK : CMD_ERROR;
}

/* sweep show ID [METRIC...]: one line per point. */
static int sweep_show(dmf_session *S, int argc, char **argv)
{
    int64_t id;
    if (argc < 3) return cli_error(S, "usage: sweep show ID [METRIC...]");
    if (parse_sweep_id(S, argv[2], &id) != 0) return CMD_ERROR;
    int nm = argc - 3;
    const char *const *metrics = (const char *const *)argv + 3;
    dmf_sweep_point *pts;
    size_t n;
    if (load_points(S, id, &pts, &n) != CMD_OK) return CMD_ERROR;
    double *vals = calloc(n * (size_t)(nm + 1), sizeof *vals);
    int *seen = calloc((size_t)nm + 1, sizeof *seen);
    if (!vals || !seen) {
        free(pts), free(vals), free(seen);
        return cli_error(S, "out of memory");
    }
    int rc = CMD_OK;
    for (size_t k = 0; k < n && rc == CMD_OK; k++) {
        double *row = vals + k * (size_t)(nm + 1);
        for (int j = 0; j <= nm; j++) row[j] = NAN;
        if (pts[k].run > 0 && dmf_store_run_values(S->ws.store, pts[k].run, "", metrics, nm, row, S->err,
                                                   sizeof S->err) != 0)
            rc = CMD_ERROR;
        for (int j = 0; j < nm; j++) seen[j] |= !isnan(row[j + 1]);
    }
    for (int j = 0; j < nm && rc == CMD_OK; j++)
        if (!seen[j] && n > 0)
            rc = cli_error(S, "sweep show: no run of sweep %" PRId64 " has a metric '%.60s' (`run show ID` lists "
                           "a run's metrics: final_VAR for every variable)", id, metrics[j]);
    if (rc == CMD_OK) {
        int nv = n > 0 ? pts[0].nvalues : 0, ncols = 1 + nv + 2 + nm + 1;
        const char **names = malloc(sizeof *names * (size_t)ncols);
        if (!names) {
            free(pts);
            free(vals);
            free(seen);
            return cli_error(S, "out of memory");
        }
        int c = 0;
        names[c++] = "point";
        for (int j = 0; j < nv; j++) names[c++] = pts[0].values[j].name;
        names[c++] = "status";
        names[c++] = "run";
        for (int j = 0; j < nm; j++) names[c++] = metrics[j];
        names[c++] = "message";
        cli_table t;
        table_start(&t, ncols);
        table_header(&t, names);
        for (size_t k = 0; k < n; k++) {
            const dmf_sweep_point *p = &pts[k];
            table_int(&t, p->point);
            for (int j = 0; j < nv; j++) table_text(&t, j < p->nvalues ? p->values[j].text : "");
            table_text(&t, p->status);
            table_int(&t, p->run > 0 ? p->run : -1);
            for (int j = 0; j < nm; j++) table_real(&t, vals[k * (size_t)(nm + 1) + 1 + (size_t)j]);
            table_text_opt(&t, p->message);
        }
        table_print(&t);
        free(names);
    }
    free(pts);
    free(vals);
    free(seen);
    return rc;
}

static int sweep_new(dmf_session *S, int argc, char **argv)
{
    sweep_request r;
    int rc = parse_request(S, argc, argv, &r);
    int64_t id = 0;
    if (rc == 0 && r.slurm_dir) rc = sweep_slurm(S, &r.spec, &r.rec, r.task_words, &r.settings, r.slurm_dir, r.submit);
    else if (rc == 0 && dmf_sweep_create(&S->ws, &r.spec, &r.rec, &id, S->err, sizeof S->err) != 0) rc = -1;
    dmf_sweep_spec_free(&r.spec);
    if (rc != 0) return CMD_ERROR;
    if (r.slurm_dir) return CMD_OK;
    return execute(S, id, r.jobs, r.first, r.last);
}

int cmd_sweep(dmf_session *S, int argc, char **argv)
{
    static const struct {
        const char *name;
        int (*fn)(dmf_session *S, int argc, char **argv);
    } subs[] = {{"resume", sweep_resume}, {"show", sweep_show}, {"point", sweep_point},
                {"status", sweep_status}};
    for (size_t i = 0; i < sizeof subs / sizeof subs[0]; i++)
        if (!strcmp(argv[1], subs[i].name)) return subs[i].fn(S, argc, argv);
    return sweep_new(S, argc, argv);
}

int cmd_sweeps(dmf_session *S, int argc, char **argv)
{
    (void)argc; (void)argv;
    dmf_store *st = session_store(S);
    if (!st) return CMD_ERROR;
    dmf_sweep_record *rows;
    size_t n;
    if (dmf_store_list_sweeps(st, &rows, &n, S->err, sizeof S->err) != 0) return CMD_ERROR;
    static const char *const names[] = {"id", "name", "points", "complete", "failed", "missing", "status",
                                        "vehicle", "case", "started_at", "command"};
    cli_table t;
    table_start(&t, 11);
    table_header(&t, names);
    for (size_t i = 0; i < n; i++) {
        const dmf_sweep_record *r = &rows[i];
        table_int(&t, r->id);
        table_text_opt(&t, r->name);
        table_int(&t, r->points);
        table_int(&t, r->complete);
        table_int(&t, r->failed);
        table_int(&t, r->missing);
        table_text(&t, r->status);
        table_text(&t, r->vehicle_name);
        table_text(&t, r->case_name);
        table_text(&t, r->started_at);
        table_text(&t, r->command);
    }
    table_print(&t);
    free(rows);
    return CMD_OK;
}

/* ---- the runs of a sweep ------------------------------------------------------- */

int sweep_run_ids(dmf_session *S, const char *idword, int64_t **ids, int *n)
{
    int64_t id;
    if (parse_sweep_id(S, idword, &id) != 0) return -1;
    dmf_sweep_point *pts;
    size_t np;
    if (load_points(S, id, &pts, &np) != CMD_OK) return -1;
    *ids = malloc(sizeof **ids * (np + 1));
    if (!*ids) {
        free(pts);
        return cli_error(S, "out of memory"), -1;
    }
    *n = 0;
    for (size_t k = 0; k < np; k++)
        if (pts[k].run > 0) (*ids)[(*n)++] = pts[k].run;
    free(pts);
    if (*n == 0) {
        free(*ids);
        return cli_error(S, "sweep %" PRId64 " has no runs yet (`sweep show %" PRId64 "`)", id, id), -1;
    }
    return 0;
}

/* compare sweep ID: the runs of the sweep side by side. */
int sweep_compare(dmf_session *S, const char *idword)
{
    int64_t *ids;
    int n;
    if (sweep_run_ids(S, idword, &ids, &n) != 0) return CMD_ERROR;
    const int most = session_command(S, "compare")->max_args; /* runs side by side at most */
    if (n < 2 || n > most) {
        free(ids);
        return cli_error(S, "compare sweep %s: it has %d runs; compare takes 2 to %d (`sweep show %s METRIC...` "
                         "tabulates any sweep)", idword, n, most, idword);
    }
    char (*words)[24] = malloc(sizeof *words * (size_t)n);
    char **argv = malloc(sizeof *argv * (size_t)(n + 2));
    int rc = CMD_ERROR;
    if (words && argv) {
        argv[0] = "compare";
        for (int k = 0; k < n; k++) {
            snprintf(words[k], sizeof words[k], "%" PRId64, ids[k]);
            argv[k + 1] = words[k];
        }
        argv[n + 1] = NULL;
        rc = compare_runs(S, n + 1, argv);
    } else {
        rc = cli_error(S, "out of memory");
    }
    free(words);
    free(argv);
    free(ids);
    return rc;
}

/* rerun ID | rerun sweep ID (the command table's rerun). */
int cmd_rerun_runs(dmf_session *S, int argc, char **argv)
{
    if (argc == 3 && !strcmp(argv[1], "sweep")) return sweep_rerun(S, argv[2]);
    if (argc != 2) return cli_error(S, "usage: rerun ID | rerun sweep ID");
    return cmd_rerun(S, argc, argv);
}

/* rerun sweep ID: each run of the sweep again, in point order, stored as new runs. */
int sweep_rerun(dmf_session *S, const char *idword)
{
    int64_t *ids;
    int n, rc = CMD_OK;
    if (sweep_run_ids(S, idword, &ids, &n) != 0) return CMD_ERROR;
    for (int k = 0; k < n && rc == CMD_OK; k++) rc = session_rerun(S, ids[k]);
    free(ids);
    return rc;
}
