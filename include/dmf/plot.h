/* plot.h - plots as specifications written as gnuplot scripts, and a
 * gnuplot process driven through pipes.  The caller writes a script;
 * dmf_gp_run() sends it and waits until gnuplot has run it and returns what
 * gnuplot printed: text output (the dumb terminal) and its first error
 * message, if any.  No temporary files. */
#ifndef DMF_PLOT_H
#define DMF_PLOT_H

#include <stdio.h>
#include <sys/types.h>

typedef struct dmf_gnuplot dmf_gnuplot;

/* Start gnuplot (exe: a name looked up on PATH, or a path).  Returns NULL
 * with a message that says how to fix it. */
dmf_gnuplot *dmf_gp_start(const char *exe, char *err, size_t errlen);
void dmf_gp_stop(dmf_gnuplot *gp);
int dmf_gp_alive(dmf_gnuplot *gp);

/* Send script to gnuplot and wait until it has run it, all within
 * timeout_s (writes included: a gnuplot that stops reading cannot block
 * us).  Text it wrote to its standard output is appended to out (may be
 * NULL).  Returns 0; 1 when gnuplot only warned; or -1 with gnuplot's own
 * error message (or why the process failed) in err; -2 when it died without
 * a word on either output (it may have been killed before this script: a
 * fresh one can be given it again).  After a missed deadline or a death
 * dmf_gp_alive() is false: stop it, start a new one. */
int dmf_gp_run(dmf_gnuplot *gp, const char *script, size_t len, FILE *out, double timeout_s, char *err,
               size_t errlen);

/* Is exe runnable (on PATH or as a path)? */
int dmf_gp_find(const char *exe, char *path, size_t pathlen);

/* ---- a plot as data: the script it makes (src/plot/plot_script.c) ------- */

#define DMF_PLOT_MAX_SERIES 256

typedef struct {
    int data;               /* datablock $d<data>: index into the data given */
    char using[512];        /* y of `using 1:...`: a column number, or "(expression)" */
    char title[320];
    int points;             /* with linespoints rather than lines */
} dmf_plot_series;

/* Rows of doubles (NAN: no value), column 1 the x of every series. */
typedef struct {
    const double *v;        /* row-major */
    long nrows;
    int ncols;
    long stride;            /* doubles from one row to the next; 0: ncols */
} dmf_plot_data;

typedef struct {
    char script[1024];      /* the script's own file, "" none: a first comment says how to run it */
    /* The terminal: "" none (a standalone script without output file), png,
     * svg, pdf (width x height pixels; pdf at 100 per inch), dumb (characters),
     * or another terminal (qt, wxt, x11: the caller asks gnuplot which it has). */
    char term[16];
    long width, height;
    char output[1024];      /* "" the terminal itself */
    char title[256];
    int equal_axes;         /* one unit is as long on both axes */
    char xlabel[1024], ylabel[1024];
    int logx, logy;
    dmf_plot_series series[DMF_PLOT_MAX_SERIES];
    int nseries;
} dmf_plot_spec;

/* Write the whole script: terminal, labels, the data as inline datablocks
 * ($d0, $d1, ...; no temporary files), and the plot command. */
void dmf_plot_write_script(FILE *f, const dmf_plot_spec *spec, const dmf_plot_data *data, int ndata);

/* ---- series expressions (src/plot/plot_expr.c) -------------------------- */

/* The data column of a name in an expression: >= 2, -1 when it is no name
 * of the data, -2 when the data has no room for another column. */
typedef int (*dmf_plot_column_fn)(void *ctx, const char *name);

/* Turn an expression of names, numbers, operators and gnuplot's functions
 * ("z + 9.81/2*t**2", '^' for '**') into a `using` part "(column(3) + ...)".
 * Returns how many names it uses, or -1 with a message in err. */
int dmf_plot_expression(const char *text, dmf_plot_column_fn column, void *ctx, char *using,
                        size_t usinglen, char *err, size_t errlen);

/* A compiled expression of variables, evaluated here: names, numbers,
 * + - * / % ** (^), the functions above (radians, as gnuplot's), and
 * comparisons < <= > >= == != joined by `and` and `or` (and binds first).
 * lookup gives a name's index into the values dmf_expr_eval reads (-1: no
 * such name).  condition: the whole must be a comparison or a join of
 * them.  NULL with a message in err naming what is wrong and where. */
typedef struct dmf_expr dmf_expr;
typedef int (*dmf_expr_lookup)(void *ctx, const char *name);
dmf_expr *dmf_expr_compile(const char *text, int condition, dmf_expr_lookup lookup, void *ctx,
                           char *err, size_t errlen);
/* Its value (a condition: 1 true, 0 false; NaN compares false). */
double dmf_expr_eval(const dmf_expr *e, const double *values);
void dmf_expr_free(dmf_expr *e);

#endif
