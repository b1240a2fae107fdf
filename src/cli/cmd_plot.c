/* cmd_plot.c - `plot`, `replot` and live plots: variables of the current run
 * or of stored runs, sent to gnuplot as inline datablocks. */
#include <ctype.h>
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <unistd.h>
#include "cli.h"
#include "dmf/clock.h"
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
    int cols[64], ncols;         /* variables in data columns 2, 3, ... */
    int64_t runs[PLOT_MAX_RUNS];
    int nruns;                   /* 0: the current run */
    char to[1024];               /* output file, "" for the terminal */
    char script[1024];           /* write a standalone gnuplot script instead */
} plot_spec;

struct dmf_plot_state {
    dmf_gnuplot *gp;
    plot_spec last;
    int have_last;
    plot_spec live;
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

/* A gnuplot single-quoted string: '' stands for '. */
static void sq(FILE *f, const char *s)
{
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'') fputc('\'', f);
        fputc(*s, f);
    }
    fputc('\'', f);
}

static const char *ext_of(const char *path)
{
    const char *dot = strrchr(path, '.'), *slash = strrchr(path, '/');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

static const char *const term_names[] = {"auto", "dumb", "png", "svg", "pdf", "qt", "wxt", "x11"};

/* ---- parsing ---------------------------------------------------------- */

static int is_keyword(const char *w)
{
    return !strcmp(w, "vs") || !strcmp(w, "run") || !strcmp(w, "to") || !strcmp(w, "script") ||
           !strcmp(w, "every") || !strcmp(w, "last");
}

/* A name in a series: a variable, or in `plot runs` a metric final_<variable>. */
static int lookup(const plot_spec *p, const char *name)
{
    if (!p->over_runs) return dmf_var_find(name);
    return strncmp(name, "final_", 6) == 0 ? dmf_var_find(name + 6) : -1;
}

/* The data column (2, 3, ...) of variable k, added if new. */
static int column_of(plot_spec *p, int k)
{
    for (int i = 0; i < p->ncols; i++)
        if (p->cols[i] == k) return i + 2;
    p->cols[p->ncols] = k;
    return 2 + p->ncols++;
}

static int gnuplot_function(const char *name, size_t n)
{
    static const char *const fn[] = {"abs", "sqrt", "exp", "log", "log10", "sin", "cos", "tan",
                                     "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                                     "floor", "ceil", "sgn", "pi", NULL};
    for (int i = 0; fn[i]; i++)
        if (strlen(fn[i]) == n && !strncmp(fn[i], name, n)) return 1;
    return 0;
}

/* One Y: a variable name, or an expression of variables, numbers,
 * operators and gnuplot's functions. */
static int add_series(dmf_session *S, plot_spec *p, const char *text)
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
        return cli_error(S, p->over_runs ? "plot runs: unknown metric '%.60s' (final_ and a variable name)"
                                         : "plot: unknown variable '%.60s' (`help variables` lists them)", text);
    s->var = -1;
    size_t len = (size_t)snprintf(s->using, sizeof s->using, "(");
    int nvars = 0;
    for (const char *c = text; *c;) {
        if (isalpha((unsigned char)*c) || *c == '_') {
            const char *start = c;
            while (isalnum((unsigned char)*c) || *c == '_') c++;
            size_t n = (size_t)(c - start);
            char name[64];
            snprintf(name, sizeof name, "%.*s", (int)(n < 63 ? n : 63), start);
            if ((k = lookup(p, name)) >= 0) {
                if (p->ncols == 64) return cli_error(S, "plot: too many variables");
                len += (size_t)snprintf(s->using + len, sizeof s->using - len, "column(%d)", column_of(p, k));
                nvars++;
            } else if (gnuplot_function(start, n)) {
                len += (size_t)snprintf(s->using + len, sizeof s->using - len, "%s", name);
            } else {
                return cli_error(S, "plot: '%.40s' in '%.80s' is neither a variable nor a function "
                                 "(abs sqrt exp log log10 sin cos tan asin acos atan atan2 sinh "
                                 "cosh tanh floor ceil sgn pi)", name, text);
            }
        } else if (isdigit((unsigned char)*c) || *c == '.') {
            const char *start = c;
            while (isdigit((unsigned char)*c) || *c == '.') c++;
            if ((*c == 'e' || *c == 'E') && (isdigit((unsigned char)c[1]) ||
                ((c[1] == '+' || c[1] == '-') && isdigit((unsigned char)c[2])))) {
                c += 2;
                while (isdigit((unsigned char)*c)) c++;
            }
            len += (size_t)snprintf(s->using + len, sizeof s->using - len, "%.*s", (int)(c - start), start);
        } else if (strchr("+-*/%()^ ", *c) || (*c == '*' && c[1] == '*')) {
            s->using[len++] = *c == '^' ? '*' : *c; /* keep ** and operators */
            if (*c == '^') s->using[len++] = '*';
            s->using[len] = '\0';
            c++;
        } else {
            return cli_error(S, "plot: character '%c' not allowed in the expression '%.80s'", *c, text);
        }
        if (len >= sizeof s->using - 16) return cli_error(S, "plot: expression '%.40s...' too long", text);
    }
    if (nvars == 0) return cli_error(S, "plot: '%.80s' names no %s", text, p->over_runs ? "metric" : "variable");
    snprintf(s->using + len, sizeof s->using - len, ")");
    p->ny++;
    return 0;
}

/* "Y[,Y...]": commas separate series (they may stand alone or stick to
 * names); an expression is one word ("z+4.905*t**2", or quoted). */
static int parse_vars(dmf_session *S, int *argi, int argc, char **argv, plot_spec *p)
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

static int parse_spec(dmf_session *S, int argc, char **argv, int first, plot_spec *p, long *every)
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
            char *end;
            long long id = strtoll(val, &end, 10);
            if (*end || id <= 0) return cli_error(S, "plot: '%.40s' is not a run id (`runs` lists them)", val);
            if (p->nruns == PLOT_MAX_RUNS) return cli_error(S, "plot: at most %d runs", PLOT_MAX_RUNS);
            p->runs[p->nruns++] = id;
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
    if (p->over_runs && !p->nruns && !p->last) return cli_error(S, "plot runs: name the runs: run ID... or last N");
    if (p->last && p->nruns) return cli_error(S, "plot: `run ID` and `last N` do not go together");
    return 0;
}

/* ---- data ------------------------------------------------------------- */

/* Write one datablock ($NAME) with columns X Y1 Y2 ... ; returns rows. */
static long block_from_trace(FILE *f, const char *name, const plot_spec *p, const dmf_sim *sim,
                             long max_points)
{
    size_t n = sim->trace.n, stride = 1;
    if (max_points > 0 && n > (size_t)max_points) stride = (n + (size_t)max_points - 1) / (size_t)max_points;
    fprintf(f, "$%s << EOD\n", name);
    double var[64];
    long rows = 0;
    for (size_t k = 0; k < n; k += stride) {
        dmf_vars_eval(&sim->trace.s[k], &sim->vehicle, var);
        fprintf(f, "%.17g", var[p->x]);
        for (int j = 0; j < p->ncols; j++) fprintf(f, " %.17g", var[p->cols[j]]);
        fputc('\n', f);
        rows++;
    }
    fprintf(f, "EOD\n");
    return rows;
}

/* Write one row of doubles to a datablock (NaN where there is no value). */
static void block_line(FILE *f, const double *v, int n)
{
    for (int i = 0; i < n; i++) {
        if (isnan(v[i])) fprintf(f, "%sNaN", i ? " " : "");
        else fprintf(f, "%s%.17g", i ? " " : "", v[i]);
    }
    fputc('\n', f);
}

static long block_from_store(dmf_session *S, FILE *f, const char *name, const plot_spec *p, int64_t run)
{
    dmf_store *st = session_store(S);
    if (!st) return -1;
    const char *vars[65];
    vars[0] = dmf_vars[p->x].name;
    for (int j = 0; j < p->ncols; j++) vars[j + 1] = dmf_vars[p->cols[j]].name;
    double *rows;
    long nrows;
    if (dmf_store_samples(st, run, vars, p->ncols + 1, PLOT_MAX_POINTS, &rows, &nrows, S->err,
                          sizeof S->err) != 0)
        return -1;
    fprintf(f, "$%s << EOD\n", name);
    for (long r = 0; r < nrows; r++) block_line(f, rows + r * (p->ncols + 1), p->ncols + 1);
    fprintf(f, "EOD\n");
    free(rows);
    return nrows;
}

/* `last N`: the ids of the N most recent runs, oldest first. */
static int resolve_last(dmf_session *S, plot_spec *p)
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
    double v[65];
} run_row;

static int by_first(const void *a, const void *b)
{
    double x = ((const run_row *)a)->v[0], y = ((const run_row *)b)->v[0];
    return (x > y) - (x < y);
}

static int block_over_runs(dmf_session *S, FILE *f, const plot_spec *p)
{
    dmf_store *st = session_store(S);
    if (!st) return -1;
    char names[64][40];
    const char *metrics[64];
    for (int j = 0; j < p->ncols; j++) {
        snprintf(names[j], sizeof names[j], "final_%s", dmf_vars[p->cols[j]].name);
        metrics[j] = names[j];
    }
    run_row rows[PLOT_MAX_RUNS];
    for (int r = 0; r < p->nruns; r++) {
        dmf_stored_run info;
        if (dmf_store_load_run(st, p->runs[r], &info, S->err, sizeof S->err) != 0) return -1;
        if (dmf_store_run_values(st, p->runs[r], p->param->name, metrics, p->ncols, rows[r].v, S->err,
                                 sizeof S->err) != 0)
            return -1;
    }
    qsort(rows, (size_t)p->nruns, sizeof rows[0], by_first);
    fprintf(f, "$d0 << EOD\n");
    for (int r = 0; r < p->nruns; r++) block_line(f, rows[r].v, p->ncols + 1);
    fprintf(f, "EOD\n");
    return 0;
}

/* ---- the script ------------------------------------------------------- */

static void axis_label(FILE *f, const char *axis, const int *vars, int n)
{
    char text[1024] = "";
    int same_unit = 1;
    for (int j = 1; j < n; j++) same_unit &= !strcmp(dmf_vars[vars[j]].unit, dmf_vars[vars[0]].unit);
    for (int j = 0; j < n; j++) {
        const dmf_var *v = &dmf_vars[vars[j]];
        size_t len = strlen(text);
        if (same_unit)
            snprintf(text + len, sizeof text - len, "%s%s", j ? ", " : "", v->name);
        else
            snprintf(text + len, sizeof text - len, "%s%s [%s]", j ? ", " : "", v->name, v->unit[0] ? v->unit : "-");
    }
    if (same_unit) {
        size_t len = strlen(text);
        snprintf(text + len, sizeof text - len, " [%s]", dmf_vars[vars[0]].unit[0] ? dmf_vars[vars[0]].unit : "-");
    }
    fprintf(f, "set %slabel ", axis);
    sq(f, text);
    fputc('\n', f);
}

/* The terminal line for this plot; sets *text_out when gnuplot's standard
 * output is the plot (dumb). */
static int terminal(dmf_session *S, const plot_spec *p, FILE *f, int *text_out)
{
    const dmf_settings *set = &S->settings;
    const char *term = term_names[set->plot_term];
    *text_out = 0;
    if (p->to[0]) term = !strcmp(ext_of(p->to), "txt") ? "dumb" : ext_of(p->to);
    else if (!strcmp(term, "png") || !strcmp(term, "svg") || !strcmp(term, "pdf"))
        return cli_error(S, "plot: plot.term %s writes a file: add `to FILE.%s`", term, term);
    if (!strcmp(term, "auto")) term = getenv("DISPLAY") && *getenv("DISPLAY") ? "auto-window" : "dumb";
    long w = set->plot_width, h = set->plot_height;
    if (!strcmp(term, "png")) fprintf(f, "set terminal pngcairo size %ld,%ld noenhanced\n", w, h);
    else if (!strcmp(term, "svg")) fprintf(f, "set terminal svg size %ld,%ld noenhanced\n", w, h);
    else if (!strcmp(term, "pdf")) fprintf(f, "set terminal pdfcairo size %gin,%gin noenhanced\n", w / 100.0, h / 100.0);
    else if (!strcmp(term, "dumb")) {
        int cols = 79, rows = 24;
        struct winsize ws;
        if (!p->to[0] && isatty(STDOUT_FILENO) && ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 20) {
            cols = ws.ws_col - 1;
            rows = ws.ws_row > 10 ? ws.ws_row - 2 : rows;
        }
        fprintf(f, "set terminal dumb size %d,%d noenhanced\n", cols, rows);
        *text_out = !p->to[0];
    } else if (!strcmp(term, "auto-window")) {
        /* The first interactive terminal this gnuplot has. */
        fputs("set terminal (strstrt(GPVAL_TERMINALS, ' qt ') ? 'qt' : "
              "strstrt(GPVAL_TERMINALS, ' wxt ') ? 'wxt' : strstrt(GPVAL_TERMINALS, ' x11 ') ? 'x11' : 'dumb')\n", f);
        fputs("set termoption noenhanced\n", f);
    } else {
        fprintf(f, "set terminal %s noenhanced\n", term);
    }
    if (p->to[0]) {
        fputs("set output ", f);
        sq(f, p->to);
        fputc('\n', f);
    }
    return 0;
}

/* Build the whole script into f.  Returns 0, or CMD_ERROR before anything
 * reaches gnuplot (unknown run, empty data). */
static int build_script(dmf_session *S, const plot_spec *p, FILE *f, long max_points)
{
    fputs("reset\nset grid\nset key outside below\n", f);
    plot_spec resolved = *p;
    if (resolve_last(S, &resolved) != 0) return CMD_ERROR;
    p = &resolved;
    if (p->over_runs) {
        fprintf(f, "set xlabel ");
        char xl[160];
        snprintf(xl, sizeof xl, "%s%s%s%s", p->param->name, p->param->unit[0] ? " [" : "", p->param->unit,
                 p->param->unit[0] ? "]" : "");
        sq(f, xl);
        fputs("\nset ylabel ", f);
        char text[1024] = "";
        for (int j = 0; j < p->ny; j++)
            snprintf(text + strlen(text), sizeof text - strlen(text), "%s%s", j ? ", " : "", p->y[j].text);
        sq(f, text);
        fprintf(f, "\n%s logscale x\n%s logscale y\n", S->settings.plot_logx ? "set" : "unset",
                S->settings.plot_logy ? "set" : "unset");
        if (block_over_runs(S, f, p) != 0) return CMD_ERROR;
        fputs("plot ", f);
        for (int j = 0; j < p->ny; j++) {
            char title[320];
            snprintf(title, sizeof title, "%s over %d runs", p->y[j].text, p->nruns);
            fprintf(f, "%s$d0 using 1:%s with linespoints title ", j ? ", " : "", p->y[j].using);
            sq(f, title);
        }
        fputc('\n', f);
        if (p->to[0]) fputs("unset output\n", f);
        return CMD_OK;
    }
    if (p->traj) {
        fputs("set size ratio -1\nset title 'trajectory in the inertial x-z plane (equal axes)'\n", f);
        fputs("set xlabel 'x [m] (inertial)'\nset ylabel 'z [m] (inertial, up)'\n", f);
    } else {
        axis_label(f, "x", &p->x, 1);
        int vars[PLOT_MAX_Y], plain = 1;
        for (int j = 0; j < p->ny; j++) plain &= (vars[j] = p->y[j].var) >= 0;
        if (plain) {
            axis_label(f, "y", vars, p->ny);
        } else { /* expressions: their text is the label */
            char text[1024] = "";
            for (int j = 0; j < p->ny; j++)
                snprintf(text + strlen(text), sizeof text - strlen(text), "%s%s", j ? ", " : "", p->y[j].text);
            fputs("set ylabel ", f);
            sq(f, text);
            fputc('\n', f);
        }
    }
    fprintf(f, "%s logscale x\n%s logscale y\n", S->settings.plot_logx ? "set" : "unset",
            S->settings.plot_logy ? "set" : "unset");
    int nsrc = p->nruns ? p->nruns : 1;
    char titles[PLOT_MAX_RUNS][160];
    for (int r = 0; r < nsrc; r++) {
        char name[32];
        snprintf(name, sizeof name, "d%d", r);
        long rows;
        if (p->nruns) {
            dmf_store *st = session_store(S);
            if (!st) return CMD_ERROR;
            dmf_stored_run info;
            if (dmf_store_load_run(st, p->runs[r], &info, S->err, sizeof S->err) != 0) return CMD_ERROR;
            rows = block_from_store(S, f, name, p, p->runs[r]);
            if (rows < 0) return CMD_ERROR;
            snprintf(titles[r], sizeof titles[r], "run %" PRId64 " (%s, dt = %g s)", p->runs[r],
                     info.cas.name, info.cas.dt);
            if (rows == 0) return cli_error(S, "plot: run %" PRId64 " has no samples", p->runs[r]);
        } else {
            if (!S->sim || S->sim->trace.n == 0)
                return cli_error(S, "plot: the current run has no recorded samples: `run` first "
                                    "(with store.every > 0)");
            block_from_trace(f, name, p, S->sim, max_points);
            snprintf(titles[r], sizeof titles[r], "%s", S->sim->cas.name);
        }
    }
    fputs("plot ", f);
    for (int r = 0; r < nsrc; r++)
        for (int j = 0; j < p->ny; j++) {
            char title[256];
            snprintf(title, sizeof title, "%s%s%.160s", p->traj ? "" : p->y[j].text,
                     p->traj ? "" : ", ", titles[r]);
            fprintf(f, "%s$d%d using 1:%s with lines title ", r || j ? ", " : "", r, p->y[j].using);
            sq(f, title);
        }
    fputc('\n', f);
    if (p->to[0]) fputs("unset output\n", f);
    return CMD_OK;
}

/* Send a finished script to gnuplot, starting it when needed. */
static int send(dmf_session *S, const char *script, size_t len, int text_out)
{
    dmf_plot_state *ps = state(S);
    if (!ps) return cli_error(S, "out of memory");
    if (ps->gp && !dmf_gp_alive(ps->gp)) {
        dmf_gp_stop(ps->gp);
        ps->gp = NULL;
    }
    if (!ps->gp && !(ps->gp = dmf_gp_start(S->settings.gnuplot, S->err, sizeof S->err))) return CMD_ERROR;
    fwrite(script, 1, len, dmf_gp_stream(ps->gp));
    int rc = dmf_gp_sync(ps->gp, text_out ? stdout : NULL, 60, S->err, sizeof S->err);
    fflush(stdout);
    if (rc < 0) {
        if (!dmf_gp_alive(ps->gp)) { dmf_gp_stop(ps->gp); ps->gp = NULL; }
        return CMD_ERROR;
    }
    if (rc > 0) fprintf(stderr, "warning: %s\n", S->err);
    return CMD_OK;
}

static int plot_exec(dmf_session *S, const plot_spec *p, long max_points)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return cli_error(S, "out of memory");
    int text_out = 0;
    int rc = p->script[0] ? CMD_OK : terminal(S, p, f, &text_out);
    if (rc == CMD_OK && p->script[0]) {
        /* A standalone script: its own terminal line, data and plot. */
        plot_spec q = *p;
        fprintf(f, "# written by dymoflaps %s; run with: gnuplot -p %s\n", DMF_VERSION, p->script);
        if (q.to[0]) rc = terminal(S, &q, f, &text_out);
    }
    if (rc == CMD_OK) rc = build_script(S, p, f, max_points);
    fclose(f);
    if (rc == CMD_OK && p->script[0]) {
        FILE *out = fopen(p->script, "w");
        int bad = !out;
        if (out) {
            bad |= fwrite(buf, 1, len, out) != len;
            bad |= fclose(out) != 0;
        }
        if (bad) rc = cli_error(S, "plot: cannot write '%s': %s", p->script, strerror(errno));
    } else if (rc == CMD_OK) {
        rc = send(S, buf, len, text_out);
        struct stat sb;
        /* A plot gnuplot refused leaves an empty file: do not leave it behind. */
        if (rc != CMD_OK && p->to[0] && stat(p->to, &sb) == 0 && sb.st_size == 0) unlink(p->to);
    }
    free(buf);
    return rc;
}

int session_plot_table(dmf_session *S, const char *to, const char *xlabel, const char *ylabel,
                       const char *const *titles, int nseries, const double *rows, long nrows,
                       int width)
{
    plot_spec p;
    memset(&p, 0, sizeof p);
    snprintf(p.to, sizeof p.to, "%s", to ? to : "");
    if (to && strcmp(ext_of(to), "png") && strcmp(ext_of(to), "svg") && strcmp(ext_of(to), "pdf") &&
        strcmp(ext_of(to), "txt"))
        return cli_error(S, "to '%.60s': the file name must end in .png, .svg, .pdf or .txt", to);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return cli_error(S, "out of memory");
    int text_out = 0;
    if (terminal(S, &p, f, &text_out) != CMD_OK) {
        fclose(f);
        free(buf);
        return CMD_ERROR;
    }
    fputs("reset\nset grid\nset key outside below\nset xlabel ", f);
    sq(f, xlabel);
    fputs("\nset ylabel ", f);
    sq(f, ylabel);
    fputs("\n$d0 << EOD\n", f);
    long stride = nrows > PLOT_MAX_POINTS ? (nrows + PLOT_MAX_POINTS - 1) / PLOT_MAX_POINTS : 1;
    for (long r = 0; r < nrows; r += stride) {
        for (int i = 0; i <= nseries; i++) fprintf(f, "%s%.17g", i ? " " : "", rows[r * width + i]);
        fputc('\n', f);
    }
    fputs("EOD\nplot ", f);
    for (int i = 0; i < nseries; i++) {
        fprintf(f, "%s$d0 using 1:%d with lines title ", i ? ", " : "", i + 2);
        sq(f, titles[i]);
    }
    fputs(p.to[0] ? "\nunset output\n" : "\n", f);
    fclose(f);
    int rc = send(S, buf, len, text_out);
    free(buf);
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
        plot_spec p;
        if (parse_spec(S, argc, argv, 2, &p, &every) != 0) return CMD_ERROR;
        if (p.nruns || p.to[0] || p.script[0]) return cli_error(S, "plot live: shows the current run only, in the terminal or a window");
        ps->live = p;
        ps->live_on = 1;
        ps->live_every = every;
        ps->live_last = 0;
        ps->live_cost = 0;
        return CMD_OK;
    }
    plot_spec p;
    if (parse_spec(S, argc, argv, 1, &p, NULL) != 0) return CMD_ERROR;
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
