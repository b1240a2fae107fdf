/* plot_expr.c - a user's series expression ("z + 9.81/2*t**2") as the
 * gnuplot `using` text that computes it from datablock columns. */
#include <ctype.h>
#include <stdio.h>
#include <string.h>
#include "dmf/plot.h"

static int gnuplot_function(const char *name, size_t n)
{
    static const char *const fn[] = {"abs", "sqrt", "exp", "log", "log10", "sin", "cos", "tan",
                                     "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh",
                                     "floor", "ceil", "sgn", "pi", NULL};
    for (int i = 0; fn[i]; i++)
        if (strlen(fn[i]) == n && !strncmp(fn[i], name, n)) return 1;
    return 0;
}

int dmf_plot_expression(const char *text, dmf_plot_column_fn column, void *ctx, char *out,
                        size_t outlen, char *err, size_t errlen)
{
    size_t len = (size_t)snprintf(out, outlen, "(");
    int names = 0;
    for (const char *c = text; *c;) {
        if (isalpha((unsigned char)*c) || *c == '_') {
            const char *start = c;
            while (isalnum((unsigned char)*c) || *c == '_') c++;
            size_t n = (size_t)(c - start);
            char name[64];
            snprintf(name, sizeof name, "%.*s", (int)(n < 63 ? n : 63), start);
            int k = column(ctx, name);
            if (k == -2) return snprintf(err, errlen, "too many variables"), -1;
            if (k >= 0) {
                len += (size_t)snprintf(out + len, outlen - len, "column(%d)", k);
                names++;
            } else if (gnuplot_function(start, n)) {
                len += (size_t)snprintf(out + len, outlen - len, "%s", name);
            } else {
                snprintf(err, errlen, "'%.40s' in '%.80s' is neither a variable nor a function "
                         "(abs sqrt exp log log10 sin cos tan asin acos atan atan2 sinh "
                         "cosh tanh floor ceil sgn pi)", name, text);
                return -1;
            }
        } else if (isdigit((unsigned char)*c) || *c == '.') {
            const char *start = c;
            while (isdigit((unsigned char)*c) || *c == '.') c++;
            if ((*c == 'e' || *c == 'E') && (isdigit((unsigned char)c[1]) ||
                ((c[1] == '+' || c[1] == '-') && isdigit((unsigned char)c[2])))) {
                c += 2;
                while (isdigit((unsigned char)*c)) c++;
            }
            len += (size_t)snprintf(out + len, outlen - len, "%.*s", (int)(c - start), start);
        } else if (strchr("+-*/%()^ ", *c)) {
            out[len++] = *c == '^' ? '*' : *c; /* keep ** and operators; ^ is ** */
            if (*c == '^') out[len++] = '*';
            out[len] = '\0';
            c++;
        } else {
            snprintf(err, errlen, "character '%c' not allowed in the expression '%.80s'", *c, text);
            return -1;
        }
        if (len >= outlen - 16) return snprintf(err, errlen, "expression '%.40s...' too long", text), -1;
    }
    snprintf(out + len, outlen - len, ")");
    return names;
}
