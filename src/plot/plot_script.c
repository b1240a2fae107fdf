/* plot_script.c - a plot specification and its data written as one gnuplot
 * script: terminal, labels, inline datablocks, the plot command. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "dmf/model.h"
#include "dmf/plot.h"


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

static void terminal(FILE *f, const dmf_plot_spec *p)
{
    const char *t = p->term;
    long w = p->width, h = p->height;
    if (!strcmp(t, "png")) fprintf(f, "set terminal pngcairo size %ld,%ld noenhanced\n", w, h);
    else if (!strcmp(t, "svg")) fprintf(f, "set terminal svg size %ld,%ld noenhanced\n", w, h);
    else if (!strcmp(t, "pdf")) fprintf(f, "set terminal pdfcairo size %gin,%gin noenhanced\n", w / 100.0, h / 100.0);
    else if (!strcmp(t, "dumb")) fprintf(f, "set terminal dumb size %ld,%ld noenhanced\n", w, h);
    else fprintf(f, "set terminal %s noenhanced\n", t);
}

static void datablock(FILE *f, int k, const dmf_plot_data *d)
{
    long stride = d->stride ? d->stride : d->ncols;
    fprintf(f, "$d%d << EOD\n", k);
    for (long r = 0; r < d->nrows; r++) {
        const double *v = d->v + r * stride;
        for (int i = 0; i < d->ncols; i++) {
            if (isnan(v[i])) fprintf(f, "%sNaN", i ? " " : "");
            else fprintf(f, "%s%.17g", i ? " " : "", v[i]);
        }
        fputc('\n', f);
    }
    fputs("EOD\n", f);
}

static void set_text(FILE *f, const char *what, const char *text)
{
    fprintf(f, "set %s ", what);
    sq(f, text);
    fputc('\n', f);
}

void dmf_plot_write_script(FILE *f, const dmf_plot_spec *p, const dmf_plot_data *data, int ndata)
{
    if (p->script[0]) fprintf(f, "# written by dymoflaps %s; run with: gnuplot -p %s\n", DMF_VERSION, p->script);
    if (p->term[0]) terminal(f, p);
    if (p->output[0]) set_text(f, "output", p->output);
    fputs("reset\nset grid\nset key outside below\n", f);
    if (p->equal_axes) fputs("set size ratio -1\n", f);
    if (p->title[0]) set_text(f, "title", p->title);
    set_text(f, "xlabel", p->xlabel);
    set_text(f, "ylabel", p->ylabel);
    fprintf(f, "%s logscale x\n%s logscale y\n", p->logx ? "set" : "unset", p->logy ? "set" : "unset");
    for (int k = 0; k < ndata; k++) datablock(f, k, &data[k]);
    fputs("plot ", f);
    for (int j = 0; j < p->nseries; j++) {
        const dmf_plot_series *s = &p->series[j];
        fprintf(f, "%s$d%d using 1:%s with %s title ", j ? ", " : "", s->data, s->using,
                s->points ? "linespoints" : "lines");
        sq(f, s->title);
    }
    fputc('\n', f);
    if (p->output[0]) fputs("unset output\n", f);
}
