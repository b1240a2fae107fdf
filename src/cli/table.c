/* table.c - the tables people read, aligned on a terminal and
 * tab-separated elsewhere (see table.h). */
#include "table.h"
#include <inttypes.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum { CELL_HEADER, CELL_NUMBER, CELL_TEXT };

#define COLUMN_GAP "  "

int table_aligned(void)
{
    static int aligned = -1; /* stdout stays what it was at the start */
    if (aligned < 0) aligned = isatty(STDOUT_FILENO);
    return aligned;
}

void table_start(cli_table *t, int ncols)
{
    memset(t, 0, sizeof *t);
    t->ncols = ncols;
}

static void add(cli_table *t, const char *text, int kind)
{
    if (t->failed) return;
    if (t->n == t->cap) {
        size_t cap = t->cap ? 2 * t->cap : 64;
        char **tx = realloc(t->text, cap * sizeof *tx);
        if (tx) t->text = tx;
        unsigned char *k = tx ? realloc(t->kind, cap) : NULL;
        if (k) t->kind = k;
        if (!tx || !k) {
            t->failed = 1;
            return;
        }
        t->cap = cap;
    }
    char *copy = strdup(text);
    if (!copy) {
        t->failed = 1;
        return;
    }
    t->text[t->n] = copy;
    t->kind[t->n++] = (unsigned char)kind;
}

void table_header(cli_table *t, const char *const *names)
{
    for (int i = 0; i < t->ncols; i++) add(t, names[i], CELL_HEADER);
}

void table_text(cli_table *t, const char *text) { add(t, text, CELL_TEXT); }

void table_text_opt(cli_table *t, const char *text) { add(t, text[0] ? text : "-", CELL_TEXT); }

void table_int(cli_table *t, int64_t v)
{
    char buf[32] = "-";
    if (v >= 0) snprintf(buf, sizeof buf, "%" PRId64, v);
    add(t, buf, CELL_NUMBER);
}

void table_real_digits(cli_table *t, double v, int digits)
{
    /* %g writes an integral value as an integer (60, not 60.0) below
     * 10^digits; + 0.0 turns -0 into 0. */
    char buf[64] = "-";
    if (!isnan(v)) snprintf(buf, sizeof buf, "%.*g", digits, v + 0.0);
    add(t, buf, CELL_NUMBER);
}

void table_real(cli_table *t, double v) { table_real_digits(t, v, 15); }

void table_value(cli_table *t, const dmf_store_value *v)
{
    if (v->type == DMF_VALUE_REAL) table_real(t, v->real);
    else if (v->type == DMF_VALUE_TEXT) table_text(t, v->text);
    else table_real(t, NAN);
}

/* Columns a cell takes on the terminal: its UTF-8 characters. */
static int width_of(const char *s)
{
    int w = 0;
    for (; *s; s++) w += ((unsigned char)*s & 0xC0) != 0x80;
    return w;
}

static void put_padded(const char *s, int width, int right, int last)
{
    int pad = width - width_of(s);
    if (right) printf("%*s", pad > 0 ? pad : 0, "");
    fputs(s, stdout);
    if (!right && !last) printf("%*s", pad > 0 ? pad : 0, "");
}

static void free_cells(cli_table *t)
{
    for (size_t i = 0; i < t->n; i++) free(t->text[i]);
    free(t->text);
    free(t->kind);
    t->text = NULL;
    t->kind = NULL;
    t->n = t->cap = 0;
}

int table_print(cli_table *t)
{
    int nc = t->ncols, failed = t->failed || nc <= 0;
    int *width = failed ? NULL : calloc((size_t)nc, sizeof *width);
    /* A column of numbers (and NULLs) is right-aligned, its header too. */
    int *numeric = width ? calloc((size_t)nc, sizeof *numeric) : NULL;
    if (!numeric) {
        free(width);
        free_cells(t);
        return -1;
    }
    size_t data = 0;
    for (int c = 0; c < nc; c++) numeric[c] = 1;
    for (size_t i = 0; i < t->n; i++) {
        int c = (int)(i % (size_t)nc), w = width_of(t->text[i]);
        if (w > width[c]) width[c] = w;
        if (t->kind[i] == CELL_TEXT && t->text[i][0] && strcmp(t->text[i], "-") != 0) numeric[c] = 0;
        data += t->kind[i] != CELL_HEADER && c == 0;
    }
    int aligned = table_aligned();
    for (size_t i = 0; i + (size_t)nc <= t->n; i += (size_t)nc) {
        int header = t->kind[i] == CELL_HEADER;
        if (header && data == 0) continue; /* a header over nothing */
        fputs(header ? "# " : "  ", stdout);
        for (int c = 0; c < nc; c++) {
            const char *s = t->text[i + (size_t)c];
            if (!aligned) {
                printf("%s%s", c ? "\t" : "", s);
                continue;
            }
            int right = header ? numeric[c] : t->kind[i + (size_t)c] == CELL_NUMBER;
            if (c) fputs(COLUMN_GAP, stdout);
            put_padded(s, width[c], right, c == nc - 1);
        }
        putchar('\n');
    }
    if (data == 0) printf("# (none)\n");
    free(width);
    free(numeric);
    free_cells(t);
    return 0;
}

void table_line(int header, const char *const *cells, int n, int width)
{
    int aligned = table_aligned();
    fputs(header ? "# " : aligned ? "  " : "", stdout);
    for (int c = 0; c < n; c++) {
        if (!aligned) printf("%s%s", c ? "\t" : "", cells[c]);
        else {
            if (c) fputs(COLUMN_GAP, stdout);
            put_padded(cells[c], width, 1, c == n - 1);
        }
    }
    putchar('\n');
}
