/* table.h - the one printer of the tables people read (runs, run show,
 * compare, show case, show derivatives, the watch header): cells are
 * collected, then printed aligned in columns when stdout is a terminal
 * (numbers right-aligned, text left, two blanks between columns) or
 * tab-separated when it is not, so that scripts split the lines on tabs.
 * A header row starts with "# ", a data row with two blanks. */
#ifndef DMF_CLI_TABLE_H
#define DMF_CLI_TABLE_H

#include <stdint.h>
#include "dmf/store.h"

typedef struct {
    char **text;          /* the cells, row after row */
    unsigned char *kind;  /* per cell: header, number (right-aligned) or text */
    size_t n, cap;
    int ncols, failed;    /* failed: out of memory, nothing is printed */
} cli_table;

/* An empty table of ncols columns; every row has ncols cells. */
void table_start(cli_table *t, int ncols);
/* A header row of the names. */
void table_header(cli_table *t, const char *const *names);
/* Cells of a data row, left to right; the row ends after ncols cells. */
void table_text(cli_table *t, const char *text);
void table_text_opt(cli_table *t, const char *text);      /* "": NULL, "-" */
void table_int(cli_table *t, int64_t v);                  /* v < 0: NULL, "-" */
void table_real(cli_table *t, double v);                  /* 15 digits; NaN: NULL, "-" */
void table_real_digits(cli_table *t, double v, int digits);
void table_value(cli_table *t, const dmf_store_value *v); /* a REAL, a TEXT or NULL */
/* Print the rows (only "# (none)" when there is no data row) and free
 * them; -1 when a cell could not be kept (out of memory). */
int table_print(cli_table *t);

/* 1 when stdout is a terminal: tables are aligned, not tab-separated. */
int table_aligned(void);
/* One row printed at once, for a table that streams (watch): on a terminal
 * every cell right-aligned in `width` columns after "# " (a header) or two
 * blanks, else tab-separated after "# " (a header) or nothing. */
void table_line(int header, const char *const *cells, int n, int width);

#endif
