/* cmd_plot.c - `plot`, `replot` and live plots: variables of the current run
 * or of stored runs, sent to gnuplot as inline datablocks. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli.h"
#include "dmf/clock.h"
#include "dmf/metrics.h"
#include "dmf/plot.h"

#define PLOT_MAX_Y 16
#define PLOT_MAX_RUNS 16
#define LIVE_MAX_POINTS 2000
#define PLOT_MAX_POINTS 20000  /* per series: more only makes files big */

/* A series: a variable, or a gnuplot expression of variables
 * ("z + 9.81/2*t**2") whose names became column(k) of the datablock. */
typedef struct {
    int var;                     /* variable index, or -1 for an expression */
    char text[256];              /* as the user wrote it (legend and label) */
    char using[512];             /* gnuplot's `using` y part */
} plot_series;

typedef struct {
    int traj;                    /* x-z trajectory with equal axes */
    int over_runs;               /* `plot runs`: metrics of runs against a parameter */
    const dmf_param *param;      /* its x axis */
    int last;                    /* `last N`: the N most recent runs */
    int x;                       /* variable index of the x axis (data column 1) */
    plot_series y[PLOT_MAX_Y];
    int ny;
    int cols[DMF_NVARS], ncols;         /* variables in data columns 2, 3, ... */
    int64_t runs[PLOT_MAX_RUNS];
    int nruns;                   /* 0: the current run */
    int64_t sweep;               /* `plot runs ... sweep ID`: the runs of a sweep, 0: none */
    char to[1024];               /* output file, "" for the terminal */
    char script[1024];           /* write a standalone gnuplot script instead */
} plot_request;                  /* a plot as the words asked for it */

struct dmf_plot_state {
    dmf_gnuplot *gp;
    int window_known;            /* this gnuplot was asked for a window terminal */
    char window[8];              /* its answer: qt, wxt, x11, or "" none */
    int told_no_window;
    plot_request last;
    int have_last;
    plot_request live;
    int live_on;
    long live_every;
    double live_last, live_cost;
};

static dmf_plot_state *state(dmf_session *S)
{
    if (!S->plot) S->plot = calloc(1, sizeof *S->plot);
    return S->plot;
}

void session_plot_free(dmf_session *S)
{
    if (!S->plot) return;
    dmf_gp_stop(S->plot->gp);
    free(S->plot);
    S->plot = NULL;
}

static const char *ext_of(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

/* ---- parsing ---------------------------------------------------------- */

static int is_keyword(const char *w)
{
    return !strcmp(w, "vs") || !strcmp(w, "run") || !strcmp(w, "to") || !strcmp(w, "script") ||
           !strcmp(w, "every") || !strcmp(w, "last") || !strcmp(w, "sweep");
}

/* A name in a series: a variable, or in `plot runs` a metric KIND_VAR
 * (metrics.h), as kind * DMF_NVARS + variable. */
static int lookup(const plot_request *p, const char *name)
{
    if (!p->over_runs) return dmf_var_find(name);
    int kind, var;
    return dmf_metric_parse(name, &kind, &var) == 0 ? kind * DMF_NVARS + var : -1;
}

/* The data column (2, 3, ...) of variable k, added if new. */
static int column_of(plot_request *p, int k)
{
    for (int i = 0; i < p->ncols; i++)
        if (p->cols[i] == k) return i + 2;
    p->cols[p->ncols] = k;
    return 2 + p->ncols++;
}

/* An expression's name as a data column (see dmf_plot_column_fn). */
static int expr_column(void *ctx, const char *name)
{
    plot_request *p = ctx;
    int k = lookup(p, name);
    if (k < 0) return -1;
    return p->ncols == DMF_NVARS ? -2 : column_of(p, k);
}

/* One Y: a variable name, or an expression of variables, numbers,
 * operators and gnuplot's functions. */
static int add_series(dmf_session *S, plot_request *p, const char *text)
{
    if (p->ny == PLOT_MAX_Y) return cli_error(S, "plot: at most %d series", PLOT_MAX_Y);
    plot_series *s = &p->y[p->ny];
    snprintf(s->text, sizeof s->text, "%s", text);
    int k = lookup(p, text);
    if (k >= 0) {
        s->var = k;
        snprintf(s->using, sizeof s->using, "%d", column_of(p, k));
        p->ny++;
        return 0;
    }
    if (text[strspn(text, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")] == '\0')
        return cli_error(S, p->over_runs ? "plot runs: unknown metric '%.60s' (KIND_VAR: final, mean, min, max, "
                                           "amp, rms, period, freq, zeta or settle, _ and a variable name)"
                                         : "plot: unknown variable '%.60s' (`help variables` lists them)", text);
    s->var = -1;
    char why[512];
    int nvars = dmf_plot_expression(text, expr_column, p, s->using, sizeof s->using, why, sizeof why);
    if (nvars < 0) return cli_error(S, "plot: %s", why);
    if (nvars == 0) return cli_error(S, "plot: '%.80s' names no %s", text, p->over_runs ? "metric" : "variable");
    p->ny++;
    return 0;
}

/* "Y[,Y...]": commas separate series (they may stand alone or stick to
 * names); an expression is one word ("z+4.905*t**2", or quoted). */
static int parse_vars(dmf_session *S, int *argi, int argc, char **argv, plot_request *p)
{
    for (; *argi < argc && !is_keyword(argv[*argi]); (*argi)++) {
        char buf[DMF_LINE_MAX];
        snprintf(buf, sizeof buf, "%s", argv[*argi]);
        for (char *tok = strtok(buf, ","); tok; tok = strtok(NULL, ","))
            if (add_series(S, p, tok) != 0) return -1;
    }
    if (p->ny == 0) return cli_error(S, "plot: no variable named; usage: plot Y[,Y...] [vs X] [run ID...] [to FILE]");
    return 0;
}

static int parse_request(dmf_session *S, int argc, char **argv, int first, plot_request *p, long *every)
{
    memset(p, 0, sizeof *p);
    p->x = dmf_var_find("t");
    int i = first;
    if (i < argc && strcmp(argv[i], "runs") == 0) {
        p->over_runs = 1;
        i++;
        if (parse_vars(S, &i, argc, argv, p) != 0) return -1;
    } else if (i < argc && strcmp(argv[i], "traj") == 0) {
        p->traj = 1;
        p->x = dmf_var_find("x");
        add_series(S, p, "z");
        i++;
    } else if (parse_vars(S, &i, argc, argv, p) != 0) {
        return -1;
    }
    while (i < argc) {
        const char *kw = argv[i++];
        if (i >= argc) return cli_error(S, "plot: '%s' needs a value", kw);
        const char *val = argv[i++];
        if (!strcmp(kw, "vs") && p->over_runs) {
            if (!(p->param = dmf_param_find(val)) || p->param->type == DMF_P_CHOICE || p->param->type == DMF_P_TEXT)
                return cli_error(S, "plot runs: '%.60s' is not a numeric parameter (`help parameters`)", val);
        } else if (!strcmp(kw, "vs") && !p->traj) {
            if ((p->x = dmf_var_find(val)) < 0)
                return cli_error(S, "plot: unknown variable '%.60s' (`help variables` lists them)", val);
        } else if (!strcmp(kw, "last")) {
            char *end;
            long n = strtol(val, &end, 10);
            if (*end || n < 1 || n > PLOT_MAX_RUNS) return cli_error(S, "plot: last '%.40s': a count from 1 to %d", val, PLOT_MAX_RUNS);
            p->last = (int)n;
        } else if (!strcmp(kw, "run")) {
            int64_t id;
            if (parse_run_id(S, val, &id) != 0) return -1;
            if (p->nruns == PLOT_MAX_RUNS) return cli_error(S, "plot: at most %d runs", PLOT_MAX_RUNS);
            p->runs[p->nruns++] = id;
        } else if (!strcmp(kw, "sweep") && p->over_runs) {
            char *end;
            long long id = strtoll(val, &end, 10);
            if (*end || id <= 0) return cli_error(S, "plot runs: '%.40s' is not a sweep id (`sweeps` lists them)", val);
            p->sweep = id;
        } else if (!strcmp(kw, "to")) {
            const char *e = ext_of(val);
            if (strcmp(e, "png") && strcmp(e, "svg") && strcmp(e, "pdf") && strcmp(e, "txt"))
                return cli_error(S, "plot: to '%.60s': the file name must end in .png, .svg, .pdf or .txt", val);
            snprintf(p->to, sizeof p->to, "%s", val);
        } else if (!strcmp(kw, "script")) {
            if (strcmp(ext_of(val), "gp"))
                return cli_error(S, "plot: script '%.60s': the file name must end in .gp", val);
            snprintf(p->script, sizeof p->script, "%s", val);
        } else if (!strcmp(kw, "every") && every) {
            char *end;
            *every = strtol(val, &end, 10);
            if (*end || *every < 1) return cli_error(S, "plot live: every '%.40s' is not a step count", val);
        } else {
            return cli_error(S, "plot: unexpected '%.40s'; usage: plot Y[,Y...] [vs X] [run ID...] "
                             "[to FILE] [script FILE.gp] | plot traj ...", kw);
        }
    }
    if (p->over_runs && !p->param) return cli_error(S, "plot runs: needs `vs PARAMETER` (e.g. vs dt)");
    if (p->over_runs && !p->nruns && !p->last && !p->sweep)
        return cli_error(S, "plot runs: name the runs: run ID..., last N or sweep ID");
    if ((p->last != 0) + (p->nruns != 0) + (p->sweep != 0) > 1)
        return cli_error(S, "plot: `run ID`, `last N` and `sweep ID` do not go together");
    return 0;
}

/* ---- data ------------------------------------------------------------- */

/* The datablocks of one plot, and the arrays to free after it. */
typedef struct {
    dmf_plot_data d[PLOT_MAX_RUNS];
    double *owned[PLOT_MAX_RUNS];
    int n;
} plot_data;

static void add_data(plot_data *pd, double *v, long nrows, int ncols, long stride)
{
    pd->d[pd->n] = (dmf_plot_data){v, nrows, ncols, stride};
    pd->owned[pd->n++] = v;
}

static void free_data(plot_data *pd)
{
    for (int i = 0; i < pd->n; i++) free(pd->owned[i]);
    pd->n = 0;
}

/* Columns X Y1 Y2 ... of the current run's trace, every k-th sample so that
 * at most max_points. */
static int data_from_trace(dmf_session *S, const plot_request *p, long max_points, plot_data *pd)
{
    const dmf_sim *sim = S->ws.sim;
    size_t n = sim->trace.n, stride = 1, w = (size_t)p->ncols + 1;
    if (max_points > 0 && n > (size_t)max_points) stride = (n + (size_t)max_points - 1) / (size_t)max_points;
    size_t rows = (n + stride - 1) / stride;
    double *v = malloc(sizeof *v * w * rows), var[DMF_NVARS];
    if (!v) return cli_error(S, "out of memory"), -1;
    for (size_t k = 0, r = 0; k < n; k += stride, r++) {
        dmf_vars_eval(&sim->trace.s[k], &sim->vehicle, var);
        v[r * w] = var[p->x];
        for (int j = 0; j < p->ncols; j++) v[r * w + 1 + (size_t)j] = var[p->cols[j]];
    }
    add_data(pd, v, (long)rows, (int)w, 0);
    return 0;
}

static long data_from_store(dmf_session *S, const plot_request *p, int64_t run, plot_data *pd)
{
    dmf_store *st = session_store(S);
    if (!st) return -1;
    const char *vars[DMF_NVARS + 1];
    vars[0] = dmf_var_at(p->x)->name;
    for (int j = 0; j < p->ncols; j++) vars[j + 1] = dmf_var_at(p->cols[j])->name;
    double *rows;
    long nrows;
    if (dmf_store_samples(st, run, vars, p->ncols + 1, PLOT_MAX_POINTS, &rows, &nrows, S->err,
                          sizeof S->err) != 0)
        return -1;
    add_data(pd, rows, nrows, p->ncols + 1, 0);
    return nrows;
}

/* `last N`: the ids of the N most recent runs, oldest first. */
static int resolve_last(dmf_session *S, plot_request *p)
{
    if (!p->last) return 0;
    dmf_store *st = session_store(S);
    if (!st) return -1;
    if (dmf_store_last_runs(st, p->last, p->runs, &p->nruns, S->err, sizeof S->err) != 0) return -1;
    if (p->nruns == 0) return cli_error(S, "plot: the database has no runs"), -1;
    return 0;
}

/* One row per run: the parameter, then the metrics; sorted by the parameter. */
typedef struct {
    double v[DMF_NVARS + 1];
} run_row;

static int by_first(const void *a, const void *b)
{
    double x = ((const run_row *)a)->v[0], y = ((const run_row *)b)->v[0];
    return (x > y) - (x < y);
}

static int data_over_runs(dmf_session *S, const plot_request *p, plot_data *pd)
{
    dmf_store *st = session_store(S);
    if (!st) return -1;
    char names[DMF_NVARS][96];
    const char *metrics[DMF_NVARS];
    for (int j = 0; j < p->ncols; j++) {
        dmf_metric_name(p->cols[j] / DMF_NVARS, p->cols[j] % DMF_NVARS, names[j], sizeof names[j]);
        metrics[j] = names[j];
    }
    run_row *rows = malloc(sizeof *rows * (size_t)p->nruns);
    if (!rows) return cli_error(S, "out of memory"), -1;
    add_data(pd, rows->v, p->nruns, p->ncols + 1, DMF_NVARS + 1);
    for (int r = 0; r < p->nruns; r++) {
        dmf_stored_run info;
        if (dmf_store_load_run(st, p->runs[r], &info, S->err, sizeof S->err) != 0) return -1;
        if (dmf_store_run_values(st, p->runs[r], p->param->name, metrics, p->ncols, rows[r].v, S->err,
                                 sizeof S->err) != 0)
            return -1;
    }
    qsort(rows, (size_t)p->nruns, sizeof rows[0], by_first);
    return 0;
}

/* A sweep's runs: one curve per combination of the values of the swept
 * parameters other than the x axis (the second swept parameter's values,
 * when two are swept), each sorted by x. */
typedef struct {
    char key[320];               /* "dt = 0.001, ..." or "" */
    run_row *rows;
    long n;
} sweep_curve;

static dmf_plot_series *add_series_to(dmf_plot_spec *spec, int data, const char *using, int points);

static void point_key(const dmf_sweep_point *pt, const dmf_param *x, char *key, size_t n)
{
    key[0] = '\0';
    for (int j = 0; j < pt->nvalues; j++) {
        if (!strcmp(pt->values[j].name, x->name)) continue;
        size_t len = strlen(key);
        snprintf(key + len, n - len, "%s%s = %s", len ? ", " : "", pt->values[j].name, pt->values[j].text);
    }
}

static int data_over_sweep(dmf_session *S, const plot_request *p, dmf_plot_spec *spec, plot_data *pd)
{
    dmf_store *st = session_store(S);
    if (!st) return -1;
    dmf_sweep_point *pts;
    size_t npts;
    if (dmf_store_sweep_points(st, p->sweep, &pts, &npts, S->err, sizeof S->err) != 0) return -1;
    char names[DMF_NVARS][40];
    const char *metrics[DMF_NVARS];
    for (int j = 0; j < p->ncols; j++) {
        snprintf(names[j], sizeof names[j], "final_%s", dmf_var_at(p->cols[j])->name);
        metrics[j] = names[j];
    }
    sweep_curve curves[PLOT_MAX_RUNS];
    int ncurves = 0, rc = 0;
    long used = 0;
    for (size_t k = 0; k < npts && rc == 0; k++) {
        if (pts[k].run <= 0 || !dmf_sweep_point_finished(pts[k].status)) continue;
        char key[320];
        point_key(&pts[k], p->param, key, sizeof key);
        int c;
        for (c = 0; c < ncurves && strcmp(curves[c].key, key) != 0; c++) {}
        if (c == ncurves) {
            if (ncurves == PLOT_MAX_RUNS) {
                rc = cli_error(S, "plot runs: sweep %" PRId64 " makes more than %d curves (one per value of "
                               "the swept parameters other than %s)", p->sweep, PLOT_MAX_RUNS, p->param->name);
                break;
            }
            snprintf(curves[c].key, sizeof curves[c].key, "%s", key);
            curves[c].rows = malloc(sizeof *curves[c].rows * npts);
            curves[c].n = 0;
            if (!curves[c].rows) { rc = cli_error(S, "out of memory"); break; }
            add_data(pd, curves[c].rows->v, 0, p->ncols + 1, DMF_NVARS + 1);
            ncurves++;
        }
        run_row *row = &curves[c].rows[curves[c].n++];
        rc = dmf_store_run_values(st, pts[k].run, p->param->name, metrics, p->ncols, row->v, S->err,
                                  sizeof S->err);
        used++;
    }
    free(pts);
    if (rc != 0) return -1;
    if (used == 0) return cli_error(S, "plot runs: sweep %" PRId64 " has no complete runs", p->sweep), -1;
    for (int c = 0; c < ncurves; c++) {
        qsort(curves[c].rows, (size_t)curves[c].n, sizeof curves[c].rows[0], by_first);
        pd->d[pd->n - ncurves + c].nrows = curves[c].n;
        for (int j = 0; j < p->ny; j++)
            snprintf(add_series_to(spec, pd->n - ncurves + c, p->y[j].using, 1)->title,
                     sizeof spec->series[0].title, "%.100s%s%.200s", p->y[j].text, curves[c].key[0] ? ", " : "",
                     curves[c].key);
    }
    return 0;
}

/* ---- the specification ------------------------------------------------ */

/* "a [u], b [v]", or "a, b [u]" when the units agree. */
static void axis_label(char *text, size_t size, const int *vars, int n)
{
    int same_unit = 1;
    text[0] = '\0';
    for (int j = 1; j < n; j++) same_unit &= !strcmp(dmf_var_at(vars[j])->unit, dmf_var_at(vars[0])->unit);
    for (int j = 0; j < n; j++) {
        const dmf_var *v = dmf_var_at(vars[j]);
        size_t len = strlen(text);
        if (same_unit)
            snprintf(text + len, size - len, "%s%s", j ? ", " : "", v->name);
        else
            snprintf(text + len, size - len, "%s%s [%s]", j ? ", " : "", v->name, v->unit[0] ? v->unit : "-");
    }
    if (same_unit) {
        size_t len = strlen(text);
        snprintf(text + len, size - len, " [%s]", dmf_var_at(vars[0])->unit[0] ? dmf_var_at(vars[0])->unit : "-");
    }
}

/* The series' own texts, as the label of expressions. */
static void texts_label(char *text, size_t size, const plot_request *p)
{
    text[0] = '\0';
    for (int j = 0; j < p->ny; j++)
        snprintf(text + strlen(text), size - strlen(text), "%s%s", j ? ", " : "", p->y[j].text);
}

/* Text in characters: the terminal's size when it is ours, else 79 x 24. */
static void text_size(dmf_plot_spec *spec, int to_terminal)
{
    spec->width = 79;
    spec->height = 24;
    struct winsize ws;
    if (to_terminal && isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) {
        spec->width = ws.ws_col - 1;
        spec->height = ws.ws_row > 10 ? ws.ws_row - 2 : spec->height;
    }
}

/* The terminal from plot.term and `to` (""); sets *text_out when gnuplot's
 * standard output is the plot (dumb).  "window" (auto with a display) is
 * settled when gnuplot runs: see pick_window. */
static int terminal(dmf_session *S, const char *to, dmf_plot_spec *spec, int *text_out)
{
    const dmf_settings *set = &S->ws.settings;
    const char *term = dmf_plot_terms[set->plot_term];
    *text_out = 0;
    if (to[0]) term = !strcmp(ext_of(to), "txt") ? "dumb" : ext_of(to);
    else if (!strcmp(term, "png") || !strcmp(term, "svg") || !strcmp(term, "pdf"))
        return cli_error(S, "plot: plot.term %s writes a file: add `to FILE.%s`", term, term);
    if (!strcmp(term, "auto")) term = getenv("DISPLAY") && *getenv("DISPLAY") ? "window" : "dumb";
    spec->width = set->plot_width;
    spec->height = set->plot_height;
    if (!strcmp(term, "dumb")) {
        text_size(spec, !to[0]);
        *text_out = !to[0];
    }
    snprintf(spec->term, sizeof spec->term, "%s", term);
    snprintf(spec->output, sizeof spec->output, "%s", to);
    return 0;
}

static dmf_plot_series *add_series_to(dmf_plot_spec *spec, int data, const char *using, int points)
{
    dmf_plot_series *s = &spec->series[spec->nseries++];
    s->data = data;
    snprintf(s->using, sizeof s->using, "%s", using);
    s->points = points;
    return s;
}

/* Labels, series and data of a plot.  Returns 0, or CMD_ERROR before
 * anything reaches gnuplot (unknown run, empty data). */
static int fill(dmf_session *S, const plot_request *p, dmf_plot_spec *spec, plot_data *pd, long max_points)
{
    plot_request resolved = *p;
    if (resolve_last(S, &resolved) != 0) return CMD_ERROR;
    p = &resolved;
    spec->logx = S->ws.settings.plot_logx;
    spec->logy = S->ws.settings.plot_logy;
    if (p->over_runs) {
        const dmf_param *x = p->param;
        snprintf(spec->xlabel, sizeof spec->xlabel, "%s%s%s%s", x->name, x->unit[0] ? " [" : "", x->unit,
                 x->unit[0] ? "]" : "");
        texts_label(spec->ylabel, sizeof spec->ylabel, p);
        if (p->sweep) return data_over_sweep(S, p, spec, pd) == 0 ? CMD_OK : CMD_ERROR;
        if (data_over_runs(S, p, pd) != 0) return CMD_ERROR;
        for (int j = 0; j < p->ny; j++)
            snprintf(add_series_to(spec, 0, p->y[j].using, 1)->title, sizeof spec->series[0].title,
                     "%s over %d runs", p->y[j].text, p->nruns);
        return CMD_OK;
    }
    if (p->traj) {
        spec->equal_axes = 1;
        snprintf(spec->title, sizeof spec->title, "trajectory in the inertial x-z plane (equal axes)");
        snprintf(spec->xlabel, sizeof spec->xlabel, "x [m] (inertial)");
        snprintf(spec->ylabel, sizeof spec->ylabel, "z [m] (inertial, up)");
    } else {
        axis_label(spec->xlabel, sizeof spec->xlabel, &p->x, 1);
        int vars[PLOT_MAX_Y], plain = 1;
        for (int j = 0; j < p->ny; j++) plain &= (vars[j] = p->y[j].var) >= 0;
        if (plain) axis_label(spec->ylabel, sizeof spec->ylabel, vars, p->ny);
        else texts_label(spec->ylabel, sizeof spec->ylabel, p);
    }
    int nsrc = p->nruns ? p->nruns : 1;
    char titles[PLOT_MAX_RUNS][160];
    for (int r = 0; r < nsrc; r++) {
        if (p->nruns) {
            dmf_store *st = session_store(S);
            if (!st) return CMD_ERROR;
            dmf_stored_run info;
            if (dmf_store_load_run(st, p->runs[r], &info, S->err, sizeof S->err) != 0) return CMD_ERROR;
            long rows = data_from_store(S, p, p->runs[r], pd);
            if (rows < 0) return CMD_ERROR;
            snprintf(titles[r], sizeof titles[r], "run %" PRId64 " (%s, dt = %g s)", p->runs[r],
                     info.cas.name, info.cas.dt);
            if (rows == 0) return cli_error(S, "plot: run %" PRId64 " has no samples", p->runs[r]);
        } else {
            if (!S->ws.sim || S->ws.sim->trace.n == 0)
                return cli_error(S, "plot: the current run has no recorded samples: `run` first "
                                    "(with store.every > 0)");
            if (data_from_trace(S, p, max_points, pd) != 0) return CMD_ERROR;
            snprintf(titles[r], sizeof titles[r], "%s", S->ws.sim->cas.name);
        }
    }
    for (int r = 0; r < nsrc; r++)
        for (int j = 0; j < p->ny; j++) {
            /* 150 + 2 + 160 characters fit a series title (320). */
            snprintf(add_series_to(spec, r, p->y[j].using, 0)->title, sizeof spec->series[0].title,
                     "%.150s%s%.160s", p->traj ? "" : p->y[j].text, p->traj ? "" : ", ", titles[r]);
        }
    return CMD_OK;
}

/* How long gnuplot may take over one plot, its reading included. */
static double plot_timeout(void)
{
    const char *e = getenv("DYMOFLAPS_PLOT_TIMEOUT");
    char *end;
    double t = e ? strtod(e, &end) : 0;
    return e && *e && !*end && t > 0 ? t : 60;
}

/* The session's gnuplot, started when needed (again after it died). */
static dmf_gnuplot *gnuplot(dmf_session *S)
{
    dmf_plot_state *ps = state(S);
    if (!ps) return cli_error(S, "out of memory"), NULL;
    if (ps->gp && !dmf_gp_alive(ps->gp)) {
        dmf_gp_stop(ps->gp);
        ps->gp = NULL;
    }
    if (!ps->gp) {
        ps->window_known = 0; /* plot.gnuplot may name another one now */
        ps->gp = dmf_gp_start(S->ws.settings.gnuplot, S->err, sizeof S->err);
    }
    return ps->gp;
}

/* Run a script in the session's gnuplot; a gnuplot that died or missed the
 * deadline is stopped, and the next plot starts a fresh one.  One that died
 * without a word - killed since the last plot, before we could see it gone -
 * is replaced at once and the script given to the new one, once. */
static int send(dmf_session *S, const char *script, size_t len, FILE *out)
{
    dmf_plot_state *ps = state(S);
    int rc = -2;
    for (int attempt = 0; attempt < 2 && rc == -2; attempt++) {
        if (!gnuplot(S)) return CMD_ERROR;
        rc = dmf_gp_run(ps->gp, script, len, out, plot_timeout(), S->err, sizeof S->err);
        if (rc < 0 && !dmf_gp_alive(ps->gp)) { dmf_gp_stop(ps->gp); ps->gp = NULL; }
    }
    fflush(stdout);
    if (rc < 0) return CMD_ERROR;
    if (rc > 0) fprintf(stderr, "warning: %s\n", S->err);
    return CMD_OK;
}

/* plot.term auto with a display: the first window terminal this gnuplot
 * has, or (gnuplot-nox has none) text on our standard output, where the
 * user looks. */
static int pick_window(dmf_session *S, dmf_plot_spec *spec, int *text_out)
{
    dmf_plot_state *ps = state(S);
    if (!gnuplot(S)) return CMD_ERROR;
    if (!ps->window_known) {
        static const char ask[] = "set print \"-\"\nprint ' ', GPVAL_TERMINALS, ' '\nset print\n";
        char *terms = NULL;
        size_t len = 0;
        FILE *f = open_memstream(&terms, &len);
        if (!f) return cli_error(S, "out of memory");
        int rc = send(S, ask, sizeof ask - 1, f);
        fclose(f);
        ps->window[0] = '\0';
        for (const char *const *w = (const char *const[]){" qt ", " wxt ", " x11 ", NULL}; *w && rc == CMD_OK; w++)
            if (strstr(terms, *w)) {
                snprintf(ps->window, sizeof ps->window, "%.*s", (int)strlen(*w) - 2, *w + 1);
                break;
            }
        free(terms);
        if (rc != CMD_OK) return rc;
        ps->window_known = 1;
    }
    if (ps->window[0]) {
        snprintf(spec->term, sizeof spec->term, "%s", ps->window);
        return CMD_OK;
    }
    if (!ps->told_no_window && !S->quiet)
        fprintf(stderr, "note: DISPLAY is set but this gnuplot has no window terminal (qt, wxt, x11): "
                        "plots are drawn as text\n");
    ps->told_no_window = 1;
    snprintf(spec->term, sizeof spec->term, "dumb");
    text_size(spec, 1);
    *text_out = 1;
    return CMD_OK;
}

/* Write the script of spec and data, then send it to gnuplot, or with
 * script_path write it to that file. */
static int render(dmf_session *S, dmf_plot_spec *spec, const dmf_plot_data *data, int ndata,
                  int text_out, const char *script_path)
{
    if (!script_path && !strcmp(spec->term, "window") && pick_window(S, spec, &text_out) != CMD_OK)
        return CMD_ERROR;
    /* gnuplot says neither which file it could not open nor, at once, that it
     * failed (it then writes the plot to its standard output): try first. */
    int created = 0;
    if (!script_path && spec->output[0]) {
        int fd = open(spec->output, O_WRONLY | O_CREAT | O_EXCL, 0666);
        if (fd >= 0) created = 1;
        else if (errno == EEXIST) fd = open(spec->output, O_WRONLY);
        if (fd < 0) return cli_error(S, "plot: cannot open '%s': %s", spec->output, strerror(errno));
        close(fd);
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return cli_error(S, "out of memory");
    dmf_plot_write_script(f, spec, data, ndata);
    fclose(f);
    int rc = CMD_OK;
    if (script_path) {
        FILE *out = fopen(script_path, "w");
        int bad = !out;
        if (out) {
            bad |= fwrite(buf, 1, len, out) != len;
            bad |= fclose(out) != 0;
        }
        if (bad) rc = cli_error(S, "plot: cannot write '%s': %s", script_path, strerror(errno));
    } else {
        rc = send(S, buf, len, text_out ? stdout : NULL);
    }
    free(buf);
    struct stat sb;
    /* A plot gnuplot refused leaves an empty file: do not leave it behind. */
    if (rc != CMD_OK && created && stat(spec->output, &sb) == 0 && sb.st_size == 0) unlink(spec->output);
    return rc;
}

static int plot_exec(dmf_session *S, const plot_request *p, long max_points)
{
    dmf_plot_spec *spec = calloc(1, sizeof *spec);
    if (!spec) return cli_error(S, "out of memory");
    plot_data pd = {0};
    int text_out = 0, rc = CMD_OK;
    /* A standalone script has a terminal line only when it writes a file. */
    snprintf(spec->script, sizeof spec->script, "%s", p->script);
    if (!p->script[0] || p->to[0]) rc = terminal(S, p->to, spec, &text_out);
    if (rc == CMD_OK) rc = fill(S, p, spec, &pd, max_points);
    if (rc == CMD_OK) rc = render(S, spec, pd.d, pd.n, text_out, p->script[0] ? p->script : NULL);
    free_data(&pd);
    free(spec);
    return rc;
}

int session_plot_table(dmf_session *S, const char *to, const char *xlabel, const char *ylabel,
                       const char *const *titles, int nseries, const double *rows, long nrows,
                       int width)
{
    if (to && strcmp(ext_of(to), "png") && strcmp(ext_of(to), "svg") && strcmp(ext_of(to), "pdf") &&
        strcmp(ext_of(to), "txt"))
        return cli_error(S, "to '%.60s': the file name must end in .png, .svg, .pdf or .txt", to);
    if (nseries > DMF_PLOT_MAX_SERIES) return cli_error(S, "plot: at most %d series", DMF_PLOT_MAX_SERIES);
    dmf_plot_spec *spec = calloc(1, sizeof *spec);
    if (!spec) return cli_error(S, "out of memory");
    int text_out = 0;
    if (terminal(S, to ? to : "", spec, &text_out) != CMD_OK) {
        free(spec);
        return CMD_ERROR;
    }
    snprintf(spec->xlabel, sizeof spec->xlabel, "%s", xlabel);
    snprintf(spec->ylabel, sizeof spec->ylabel, "%s", ylabel);
    for (int i = 0; i < nseries; i++) {
        char using[16];
        snprintf(using, sizeof using, "%d", i + 2);
        snprintf(add_series_to(spec, 0, using, 0)->title, sizeof spec->series[0].title, "%s", titles[i]);
    }
    long stride = nrows > PLOT_MAX_POINTS ? (nrows + PLOT_MAX_POINTS - 1) / PLOT_MAX_POINTS : 1;
    dmf_plot_data d = {rows, (nrows + stride - 1) / stride, nseries + 1, stride * width};
    int rc = render(S, spec, &d, 1, text_out, NULL);
    free(spec);
    return rc;
}

int cmd_plot(dmf_session *S, int argc, char **argv)
{
    dmf_plot_state *ps = state(S);
    if (!ps) return cli_error(S, "out of memory");
    if (!strcmp(argv[1], "live")) {
        if (argc == 3 && !strcmp(argv[2], "off")) {
            ps->live_on = 0;
            return CMD_OK;
        }
        long every = 1000;
        plot_request p;
        if (parse_request(S, argc, argv, 2, &p, &every) != 0) return CMD_ERROR;
        if (p.nruns || p.to[0] || p.script[0]) return cli_error(S, "plot live: shows the current run only, in the terminal or a window");
        ps->live = p;
        ps->live_on = 1;
        ps->live_every = every;
        ps->live_last = 0;
        ps->live_cost = 0;
        return CMD_OK;
    }
    plot_request p;
    if (parse_request(S, argc, argv, 1, &p, NULL) != 0) return CMD_ERROR;
    int rc = plot_exec(S, &p, PLOT_MAX_POINTS);
    if (rc == CMD_OK) {
        ps->last = p;
        ps->have_last = 1;
    }
    return rc;
}

int cmd_replot(dmf_session *S, int argc, char **argv)
{
    (void)argc; (void)argv;
    dmf_plot_state *ps = state(S);
    if (!ps || !ps->have_last) return cli_error(S, "replot: nothing plotted yet");
    return plot_exec(S, &ps->last, PLOT_MAX_POINTS);
}

/* Live plot sink: redraw at most every max(0.5 s, 20 x the last redraw's
 * cost), so that plotting takes at most about 5 % of the run. */
static int live_sink(void *ctx, dmf_sim *sim)
{
    dmf_session *S = ctx;
    dmf_plot_state *ps = S->plot;
    (void)sim;
    double t = dmf_clock_seconds();
    double gap = ps->live_cost * 20 > 0.5 ? ps->live_cost * 20 : 0.5;
    if (t - ps->live_last < gap) return 0;
    int rc = plot_exec(S, &ps->live, LIVE_MAX_POINTS);
    ps->live_last = dmf_clock_seconds();
    ps->live_cost = ps->live_last - t;
    if (rc != CMD_OK) {
        fprintf(stderr, "warning: live plot stopped: %s\n", S->err);
        S->err[0] = '\0';
        ps->live_on = 0;
    }
    return 0;
}

int session_live_sink(dmf_session *S, dmf_sink *sink)
{
    if (!S->plot || !S->plot->live_on) return 0;
    *sink = (dmf_sink){S, S->plot->live_every, live_sink};
    return 1;
}

/* After the run: the final picture. */
void session_live_final(dmf_session *S)
{
    if (!S->plot || !S->plot->live_on) return;
    if (plot_exec(S, &S->plot->live, LIVE_MAX_POINTS) != CMD_OK) {
        fprintf(stderr, "warning: live plot: %s\n", S->err);
        S->err[0] = '\0';
    }
}
