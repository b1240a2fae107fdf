/* cmd_run.c - run, step, reset, print, watch; the progress bar and Ctrl-C. */
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include "cli.h"
#include "dmf/clock.h"
#include "dmf/plot.h"
#include "table.h"

/* The progress bar on stderr (a terminal), drawn once a run has taken a
 * second.  When stdout is that terminal too, a watched line or a warning
 * clears the bar first and draws it again after: they never share a line. */
typedef struct {
    double start, last_draw;     /* wall clock */
    double look_time;            /* the first look: the ETA's rate is measured from there */
    long first_step, look_step, end_step;
    int looked, drawn, shares_terminal;
    dmf_clock_looks looks;       /* when the sink, called every step, reads the clock */
    char text[200];
} progress_bar;

static void bar_clear(progress_bar *bar)
{
    if (!bar || !bar->drawn) return;
    fputs("\r\033[K", stderr);
    bar->drawn = 0;
}

static void bar_draw(progress_bar *bar)
{
    fprintf(stderr, "\r\033[K%s", bar->text);
    bar->drawn = 1;
}

/* Before and after a line of ours on stdout or stderr. */
static void bar_hide(progress_bar *bar)
{
    if (bar && bar->shares_terminal) bar_clear(bar);
}

static void bar_show_again(progress_bar *bar)
{
    if (!bar || !bar->shares_terminal || !bar->text[0]) return;
    fflush(stdout);
    bar_draw(bar);
}

static int progress_sink(void *ctx, dmf_sim *sim)
{
    progress_bar *p = ctx;
    double t;
    if (!dmf_clock_look(&p->looks, sim->step, &t)) return 0;
    if (!p->looked) { /* what came before (the database, the first output) is no part of the rate */
        p->looked = 1;
        p->look_time = t;
        p->look_step = sim->step;
    }
    if (t - p->start < 1.0 || t - p->last_draw < 0.1) return 0;
    p->last_draw = t;
    double frac = (double)(sim->step - p->first_step) / (double)(p->end_step - p->first_step);
    int width = 30, fill = (int)(frac * width);
    double eta = dmf_eta_seconds(p->look_time, p->look_step, t, sim->step, p->end_step);
    char eta_text[32] = "";
    if (isfinite(eta)) snprintf(eta_text, sizeof eta_text, "  eta %.0f s", eta);
    snprintf(p->text, sizeof p->text, "[%.*s%*s] %3.0f%%  t = %.6g s%s", fill,
             "##############################", width - fill, "", 100 * frac, sim->now.t, eta_text);
    bar_draw(p);
    return 0;
}

/* On a terminal the watched columns are all one width, enough for a value
 * of %.10g (16 characters: -1.234567891e-05) and for the longest
 * name[unit]; elsewhere they are tab-separated (table.h). */
static int watch_width(void)
{
    static int width; /* the same for every watch: found once */
    if (width) return width;
    width = 16;
    for (int k = 0; k < DMF_NVARS; k++) {
        const dmf_var *v = dmf_var_at(k);
        int w = (int)(strlen(v->name) + (v->unit[0] ? strlen(v->unit) + 2 : 0));
        if (w > width) width = w;
    }
    return width;
}

/* The aero model's set-up, once it has taken a second: one line with its
 * stage, cleared when it ends (the run layer reports the end, stage NULL). */
static int setup_display(void *ctx, const char *stage, double done)
{
    progress_bar *p = ctx;
    double t = dmf_clock_seconds();
    if (!stage) {
        bar_clear(p);
        *p = (progress_bar){0};
        return 0;
    }
    if (!p->looked) {
        p->looked = 1;
        p->start = t;
    }
    if (t - p->start < 1.0 || t - p->last_draw < 0.1) return 0;
    p->last_draw = t;
    snprintf(p->text, sizeof p->text, "aero model set-up: %s %3.0f%%  (Ctrl-C cancels)", stage, 100 * done);
    bar_draw(p);
    return 0;
}

void session_show_setup(dmf_session *S)
{
    static progress_bar line;
    if (!S->quiet && isatty(STDERR_FILENO)) S->ws.setup_progress = (dmf_progress){&line, setup_display};
}

/* The sinks' and hooks' context during an advance. */
typedef struct {
    dmf_session *S;
    progress_bar *bar;           /* NULL: none */
} advance_ui;

static void print_watch_header(dmf_session *S)
{
    char names[DMF_VARLIST_MAX][64];
    const char *cells[DMF_VARLIST_MAX];
    for (int i = 0; i < S->nwatch; i++) {
        const dmf_var *v = dmf_var_at(S->watch[i]);
        snprintf(names[i], sizeof names[i], "%s%s%s%s", v->name, v->unit[0] ? "[" : "", v->unit,
                 v->unit[0] ? "]" : "");
        cells[i] = names[i];
    }
    table_line(1, cells, S->nwatch, watch_width());
}

/* One watched line of the variables var, in the columns of the header. */
static void print_watch_row(dmf_session *S, const double *var)
{
    char text[DMF_VARLIST_MAX][32];
    const char *cells[DMF_VARLIST_MAX];
    for (int i = 0; i < S->nwatch; i++) {
        snprintf(text[i], sizeof text[i], "%.10g", var[S->watch[i]]);
        cells[i] = text[i];
    }
    table_line(0, cells, S->nwatch, watch_width());
}

static int watch_sink(void *ctx, dmf_sim *sim)
{
    advance_ui *ui = ctx;
    dmf_session *S = ui->S;
    if (dmf_sim_current_loads(sim) != 0) return 1;
    double var[DMF_NVARS];
    dmf_vars_eval(&sim->now, &sim->vehicle, var);
    bar_hide(ui->bar);
    if (S->watch_header_due) {
        print_watch_header(S);
        S->watch_header_due = 0;
    }
    print_watch_row(S, var);
    bar_show_again(ui->bar);
    return 0;
}

static void print_warning(void *ctx, const char *line)
{
    advance_ui *ui = ctx;
    bar_hide(ui->bar);
    fprintf(stderr, "warning: %s\n", line);
    bar_show_again(ui->bar);
}

/* One line on stderr after a stored run (stdout stays the script's), and a
 * script that asked for storing fails when the run could not be stored. */
static void report_stored(dmf_session *S, const dmf_run_result *res)
{
    if (res->store_failed && !S->interactive && S->exit_status == 0) S->exit_status = 1;
    /* A run that failed says so in its error line (and is stored as such). */
    if (!res->stored_run || S->quiet || res->status == DMF_RUN_DIVERGED || res->status == DMF_RUN_ERROR)
        return;
    const dmf_sim *sim = S->ws.sim;
    const char *path = dmf_store_path(S->ws.store);
    if (strcmp(path, ":memory:") == 0) path = "the database in memory";
    fprintf(stderr, "stored run %lld: %.6g s, %ld steps, %ld samples; %s is %.3g MB\n",
            (long long)res->stored_run, sim->now.t, sim->step, res->stored_samples, path,
            res->file_bytes / 1e6);
}

int session_advance(dmf_session *S, long nsteps)
{
    dmf_sim *sim = ensure_sim(S);
    if (!sim) return CMD_ERROR;
    if (nsteps <= 0) return CMD_OK;
    if (dmf_sim_reserve(sim, nsteps) != 0) return cli_error(S, "%s", sim->err); /* before any output */
    long before = sim->step;
    double now = dmf_clock_seconds();
    progress_bar bar = {.start = now, .first_step = before, .end_step = before + nsteps,
                        .shares_terminal = isatty(STDOUT_FILENO), .looks = {0.05, 4096, now, before, 1}};
    int show_progress = !S->quiet && isatty(STDERR_FILENO);
    advance_ui ui = {S, show_progress ? &bar : NULL};
    dmf_sink sinks[3];
    int nsinks = 0;
    nsinks += session_live_sink(S, &sinks[nsinks]);
    if (S->nwatch > 0) sinks[nsinks++] = (dmf_sink){&ui, S->watch_every, watch_sink};
    if (show_progress) sinks[nsinks++] = (dmf_sink){&bar, 1, progress_sink};
    if (S->nwatch > 0 && before == 0) watch_sink(&ui, sim); /* the initial state */
    dmf_run_hooks hooks = {&ui, print_warning};
    dmf_run_result res;
    int rc = dmf_ws_advance(&S->ws, nsteps, sinks, nsinks, &hooks, &res);
    bar_clear(&bar);
    ui.bar = NULL; /* gone for good */
    if (rc != 0) return cli_error(S, "%s", res.message);
    /* The last step is always shown when it was not a multiple of `every`. */
    if (S->nwatch > 0 && res.steps > 0 && S->watch_every > 0 && sim->step % S->watch_every != 0)
        watch_sink(&ui, sim);
    session_live_final(S);
    fflush(stdout);
    report_stored(S, &res);
    switch (res.status) {
    case DMF_RUN_OK:
        if (sim->stopped != DMF_STOP_NONE) fprintf(stderr, "%s\n", sim->stop_msg);
        return CMD_OK;
    case DMF_RUN_INTERRUPTED:
        if (res.signal == SIGTERM || res.signal == SIGHUP) { /* the program ends, as asked */
            fprintf(stderr, "%s at t = %.6g s after %ld steps%s; exiting\n", res.message,
                    sim->now.t, res.steps, S->ws.run_id ? "; the run is stored as interrupted" : "");
            S->exit_status = 128 + res.signal;
            return CMD_QUIT;
        }
        if (S->interactive && S->source_depth == 0) {
            fprintf(stderr, "interrupted at t = %.6g s after %ld steps; the state is kept\n",
                    sim->now.t, res.steps);
            return CMD_OK;
        }
        cli_error(S, "interrupted at t = %.6g s after %ld steps (Ctrl-C); the state is kept, the "
                  "script stops", sim->now.t, res.steps);
        return session_stopped_by(S, res.signal);
    default: return cli_error(S, "%s", res.message);
    }
}

/* The dispatcher's message, for the words after `continue`. */
static int too_many_words(dmf_session *S, const char *cmd)
{
    return cli_error(S, "%s: wrong number of arguments; usage: %s", cmd, session_command(S, cmd)->usage);
}

/* `run` and `step` go on with a run in progress only as it began: after
 * edits to its vehicle or case they refuse, unless `continue` (the first
 * word, taken off argc/argv here) says to go on without the edits. */
static int refused(dmf_session *S, int *argc, char ***argv)
{
    const char *cmd = (*argv)[0];
    if (*argc >= 2 && strcmp((*argv)[1], "continue") == 0) {
        (*argc)--;
        (*argv)++;
        return 0;
    }
    char what[768];
    if (dmf_ws_edits(&S->ws, what, sizeof what) == 0) return 0;
    S->ws.edits_noted = 1; /* this says it all */
    cli_error(S, "%s: %s changed since this run started; `reset` starts again with the changes, "
              "`%s continue` goes on without them", cmd, what, cmd);
    return 1;
}

/* Steps to reach T at dt, refused (before any conversion to an integer
 * could overflow) beyond 1e11 steps, with TIME as the user wrote it. */
#define MAX_STEPS 1e11
static int steps_to(dmf_session *S, double T, double dt, const char *what, long *nsteps)
{
    if (!(T / dt <= MAX_STEPS))
        return cli_error(S, "run: %s is %.3g steps of %g s: too many (at most %.0e; a larger dt or "
                         "a shorter time)", what, T / dt, dt, MAX_STEPS);
    *nsteps = dmf_steps_for(T, dt);
    return 0;
}

/* A TIME of words w[0..n-1] ("2", "2 s", "2s") in seconds, >= 0. */
static int parse_time(dmf_session *S, const char *what, char **w, int n, double *T, char *text, size_t len)
{
    if (n < 1 || n > 2) return cli_error(S, "run: %s expects a TIME (s), such as 30 or 30 s", what);
    snprintf(text, len, "%s%s%s", w[0], n > 1 ? " " : "", n > 1 ? w[1] : "");
    char why[256];
    if (dmf_parse_quantity(text, DMF_P_REAL, "s", T, why, sizeof why) != 0) return cli_error(S, "run: %s", why);
    if (*T < 0) return cli_error(S, "run: TIME %s is negative; a time >= 0 s is expected", text);
    return 0;
}

static int var_lookup(void *ctx, const char *name)
{
    (void)ctx;
    return dmf_var_find(name);
}

static int until_holds(void *ctx, const double *var) { return dmf_expr_eval(ctx, var) != 0; }

/* The condition cond compiled, or NULL after one line that `what` begins. */
static dmf_expr *until_compile(dmf_session *S, const char *what, const char *cond)
{
    char why[512];
    dmf_expr *e = dmf_expr_compile(cond, 1, var_lookup, NULL, why, sizeof why);
    if (!e) cli_error(S, "%s: %s", what, why);
    return e;
}

/* Up to nsteps steps that stop after the first at which e (the condition
 * cond) holds; e is this advance's only, freed here. */
static int advance_until(dmf_session *S, dmf_sim *sim, dmf_expr *e, const char *cond, long nsteps)
{
    sim->stop.until = until_holds;
    sim->stop.ctx = e;
    snprintf(sim->stop.text, sizeof sim->stop.text, "%s", cond);
    int rc = nsteps > 0 ? session_advance(S, nsteps) : CMD_OK;
    if (S->ws.sim == sim) sim->stop.until = NULL;
    dmf_expr_free(e);
    return rc;
}

/* run until COND [max TIME]: the condition is the words between `until`
 * and the last `max`. */
static int run_until(dmf_session *S, dmf_sim *sim, int argc, char **argv)
{
    int max_at = argc;
    for (int i = argc - 1; i > 1; i--)
        if (strcmp(argv[i], "max") == 0) { max_at = i; break; }
    char cond[sizeof sim->stop.text] = "";
    size_t len = 0;
    for (int i = 2; i < max_at; i++)
        len += (size_t)snprintf(cond + len, len < sizeof cond ? sizeof cond - len : 0, "%s%s", i > 2 ? " " : "", argv[i]);
    if (len >= sizeof cond) return cli_error(S, "run until: the condition is too long (at most %zu characters)", sizeof cond - 1);
    if (!cond[0]) return cli_error(S, "run until: a condition is expected, such as `run until z < 0 max 60`");
    dmf_expr *e = until_compile(S, "run until", cond);
    if (!e) return CMD_ERROR;
    long nsteps = 0;
    double dt = sim->cas.dt, T;
    char text[128];
    int rc = 0;
    if (max_at < argc) {
        rc = parse_time(S, "max", argv + max_at + 1, argc - max_at - 1, &T, text, sizeof text);
        if (rc == 0) rc = steps_to(S, T, dt, text, &nsteps);
    } else {
        snprintf(text, sizeof text, "tend = %g s", sim->cas.tend);
        rc = steps_to(S, sim->cas.tend, dt, text, &nsteps);
        nsteps -= sim->step;
    }
    if (rc != 0) {
        dmf_expr_free(e);
        return CMD_ERROR;
    }
    if (nsteps <= 0) printf("t = %.6g s is already at tend = %.6g s (`run until COND max TIME` goes further)\n",
                            sim->now.t, sim->cas.tend);
    return advance_until(S, sim, e, cond, nsteps);
}

int cmd_run(dmf_session *S, int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "show") == 0) {
        if (argc != 3) return cli_error(S, "usage: run show ID");
        return run_show(S, argv[2]);
    }
    if (refused(S, &argc, &argv)) return CMD_ERROR;
    for (int i = 1; i < argc; i++)
        if (strcmp(argv[i], "max") == 0 && strcmp(argv[1], "until") != 0)
            return cli_error(S, "run: max TIME goes with until: run until COND max TIME");
    dmf_sim *sim = ensure_sim(S);
    if (!sim) return CMD_ERROR;
    if (argc >= 2 && strcmp(argv[1], "until") == 0) return run_until(S, sim, argc, argv);
    if (argc > 3) return too_many_words(S, "run");
    long nsteps = 0;
    double dt = sim->cas.dt;
    if (argc >= 2) {
        char text[128];
        double T;
        if (parse_time(S, "TIME", argv + 1, argc - 1, &T, text, sizeof text) != 0) return CMD_ERROR;
        if (steps_to(S, T, dt, text, &nsteps) != 0) return CMD_ERROR;
    } else {
        char what[64];
        snprintf(what, sizeof what, "tend = %g s", sim->cas.tend);
        if (steps_to(S, sim->cas.tend, dt, what, &nsteps) != 0) return CMD_ERROR;
        nsteps -= sim->step;
        if (nsteps <= 0) {
            printf("t = %.6g s is already at tend = %.6g s (`run TIME` goes further)\n",
                   sim->now.t, sim->cas.tend);
            return CMD_OK;
        }
    }
    return session_advance(S, nsteps);
}

int session_rerun(dmf_session *S, int64_t id)
{
    long nsteps = 0;
    char until[sizeof ((dmf_stop_rules *)0)->text];
    if (dmf_ws_rerun_prepare(&S->ws, id, &nsteps, until, sizeof until, S->err, sizeof S->err) != 0)
        return CMD_ERROR;
    if (!until[0]) return session_advance(S, nsteps); /* the ground, if it stopped there, is in the snapshot */
    /* A stopped run: its condition again, and its steps as the max. */
    char what[64];
    snprintf(what, sizeof what, "rerun: run %lld's condition", (long long)id);
    dmf_expr *e = until_compile(S, what, until);
    if (!e) return CMD_ERROR;
    dmf_sim *sim = S->ws.sim;
    int rc = advance_until(S, sim, e, until, nsteps);
    /* Earlier only if the run's `run until` began after other steps. */
    if (rc == CMD_OK && S->ws.sim == sim && sim->step < nsteps)
        fprintf(stderr, "warning: rerun of run %lld stopped at step %ld, before the run's %ld: its `run "
                "until %s` began after other steps, a rerun arms it from t = 0\n", (long long)id,
                sim->step, nsteps, until);
    return rc;
}

int cmd_rerun(dmf_session *S, int argc, char **argv)
{
    (void)argc;
    int64_t id;
    if (parse_run_id(S, argv[1], &id) != 0) return CMD_ERROR;
    return session_rerun(S, id);
}

int cmd_step(dmf_session *S, int argc, char **argv)
{
    if (refused(S, &argc, &argv)) return CMD_ERROR;
    if (argc > 2) return too_many_words(S, "step");
    long n = 1;
    if (argc == 2) {
        char *end;
        double x = strtod(argv[1], &end);
        if (*end || end == argv[1] || !(x >= 1 && x <= 1e11) || x != floor(x))
            return cli_error(S, "step: '%.40s' is not a step count (an integer from 1 to 1e11)", argv[1]);
        n = (long)x;
    }
    return session_advance(S, n);
}

int cmd_reset(dmf_session *S, int argc, char **argv)
{
    (void)argc; (void)argv;
    S->watch_header_due = S->nwatch > 0;
    return dmf_ws_reset(&S->ws, S->err, sizeof S->err) ? CMD_OK : CMD_ERROR;
}

/* Parse variable names (blanks or commas between) into indices; "every N"
 * ends the list for watch. */
static int parse_vars(dmf_session *S, int argc, char **argv, int *idx, long *every)
{
    int n = 0;
    for (int i = 1; i < argc; i++) {
        if (every && strcmp(argv[i], "every") == 0) {
            char *end;
            if (i + 2 != argc) return cli_error(S, "watch: `every N` must end the command"), -1;
            *every = strtol(argv[i + 1], &end, 10);
            if (*end || end == argv[i + 1] || *every < 1 || *every > 1000000000L)
                return cli_error(S, "watch: every '%.40s' is not a step count (1 to 1e9)", argv[i + 1]), -1;
            break;
        }
        char list[DMF_LINE_MAX + 1], *save; /* commas separate names too, as in plot */
        snprintf(list, sizeof list, "%s", argv[i]);
        for (char *name = strtok_r(list, ",", &save); name; name = strtok_r(NULL, ",", &save)) {
            int k = dmf_var_find(name);
            if (k < 0) return cli_error(S, "unknown variable '%.60s' (`help variables` lists them)", name), -1;
            if (n == DMF_VARLIST_MAX) return cli_error(S, "%s: at most %d variables", argv[0], DMF_VARLIST_MAX), -1;
            idx[n++] = k;
        }
    }
    if (n == 0) return cli_error(S, "%s: no variables named (`help variables` lists them)", argv[0]), -1;
    return n;
}

int cmd_print(dmf_session *S, int argc, char **argv)
{
    int idx[DMF_VARLIST_MAX];
    int n = parse_vars(S, argc, argv, idx, NULL);
    if (n < 0) return CMD_ERROR;
    dmf_sim *sim = ensure_sim(S);
    if (!sim) return CMD_ERROR;
    if (dmf_sim_current_loads(sim) != 0) return cli_error(S, "%s", sim->err);
    double var[DMF_NVARS];
    dmf_vars_eval(&sim->now, &sim->vehicle, var);
    for (int i = 0; i < n; i++) printf("%s%.17g", i ? "\t" : "", var[idx[i]]);
    printf("\n");
    return CMD_OK;
}

int cmd_watch(dmf_session *S, int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "off") == 0) {
        S->nwatch = 0;
        return CMD_OK;
    }
    int idx[DMF_VARLIST_MAX];
    long every = 1;
    int n = parse_vars(S, argc, argv, idx, &every);
    if (n < 0) return CMD_ERROR;
    memcpy(S->watch, idx, sizeof(int) * (size_t)n);
    S->nwatch = n;
    S->watch_every = every;
    S->watch_header_due = 1;
    return CMD_OK;
}
