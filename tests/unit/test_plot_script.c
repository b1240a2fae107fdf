/* test_plot_script.c - the gnuplot script written from a plot specification,
 * and series expressions turned into `using` text. */
#include "testutil.h"
#include <stdlib.h>
#include "dmf/plot.h"

/* The script of spec and data as one string (caller frees). */
static char *script(const dmf_plot_spec *spec, const dmf_plot_data *data, int ndata)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    assert_non_null(f);
    dmf_plot_write_script(f, spec, data, ndata);
    fclose(f);
    return buf;
}

static void assert_has_line(const char *text, const char *line)
{
    size_t n = strlen(line);
    for (const char *p = text; p && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
        if (!strncmp(p, line, n) && (p[n] == '\n' || p[n] == '\0')) return;
    fail_msg("no line '%s' in:\n%s", line, text);
}

/* A blank specification (static: it is large) with a terminal. */
static dmf_plot_spec *new_spec(const char *term, long width, long height)
{
    static dmf_plot_spec spec;
    memset(&spec, 0, sizeof spec);
    snprintf(spec.term, sizeof spec.term, "%s", term);
    spec.width = width;
    spec.height = height;
    return &spec;
}

static void test_file_plot(void **state)
{
    (void)state;
    dmf_plot_spec *spec = new_spec("png", 640, 480);
    snprintf(spec->output, sizeof spec->output, "it's.png");
    snprintf(spec->xlabel, sizeof spec->xlabel, "t [s]");
    snprintf(spec->ylabel, sizeof spec->ylabel, "uB, wB [m/s]");
    spec->logy = 1;
    spec->series[0] = (dmf_plot_series){0, "2", "uB, cruise", 0};
    spec->series[1] = (dmf_plot_series){0, "(column(3)*2)", "2 wB", 0};
    spec->nseries = 2;
    const double rows[] = {0, 1, 2, 0.1, NAN, 1e-300}; /* %.17g: exact */
    dmf_plot_data d = {rows, 2, 3, 0};
    char *s = script(spec, &d, 1);
    const char *expect =
        "set terminal pngcairo size 640,480 noenhanced\n"
        "set output 'it''s.png'\n"
        "reset\nset grid\nset key outside below\n"
        "set xlabel 't [s]'\n"
        "set ylabel 'uB, wB [m/s]'\n"
        "unset logscale x\nset logscale y\n"
        "$d0 << EOD\n0 1 2\n0.10000000000000001 NaN 1e-300\nEOD\n"
        "plot $d0 using 1:2 with lines title 'uB, cruise', $d0 using 1:(column(3)*2) with lines title '2 wB'\n"
        "unset output\n";
    assert_string_equal(s, expect);
    free(s);
}

static void test_script_trajectory_and_strides(void **state)
{
    (void)state;
    dmf_plot_spec *spec = new_spec("", 0, 0);
    snprintf(spec->script, sizeof spec->script, "t.gp");
    spec->equal_axes = 1;
    snprintf(spec->title, sizeof spec->title, "trajectory");
    spec->series[0] = (dmf_plot_series){0, "2", "run 1", 0};
    spec->series[1] = (dmf_plot_series){1, "2", "run 2", 1};
    spec->nseries = 2;
    const double a[] = {1, 2, 3, 4, 5, 6};
    /* every other row of a 3-column table, its first two columns */
    const double b[] = {1, 10, 99, 2, 20, 99, 3, 30, 99, 4, 40, 99};
    dmf_plot_data d[2] = {{a, 3, 2, 0}, {b, 2, 2, 6}};
    char *s = script(spec, d, 2);
    assert_true(!strncmp(s, "# written by dymoflaps " DMF_VERSION "; run with: gnuplot -p t.gp\nreset\n",
                         strlen("# written by dymoflaps " DMF_VERSION "; run with: gnuplot -p t.gp\nreset\n")));
    assert_null(strstr(s, "set terminal")); /* a standalone script without a file */
    assert_null(strstr(s, "output"));
    assert_has_line(s, "set size ratio -1");
    assert_has_line(s, "set title 'trajectory'");
    assert_has_line(s, "unset logscale y");
    assert_non_null(strstr(s, "$d0 << EOD\n1 2\n3 4\n5 6\nEOD\n$d1 << EOD\n1 10\n3 30\nEOD\n"));
    assert_has_line(s, "plot $d0 using 1:2 with lines title 'run 1', $d1 using 1:2 with linespoints title 'run 2'");
    free(s);
}

static void test_terminals(void **state)
{
    (void)state;
    struct { const char *term, *line; } cases[] = {
        {"svg", "set terminal svg size 800,600 noenhanced"},
        {"pdf", "set terminal pdfcairo size 8in,6in noenhanced"},
        {"dumb", "set terminal dumb size 800,600 noenhanced"},
        {"qt", "set terminal qt noenhanced"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char *s = script(new_spec(cases[i].term, 800, 600), NULL, 0);
        assert_has_line(s, cases[i].line);
        free(s);
    }
    int n = 0;
    while (dmf_plot_terms[n]) n++;
    assert_int_equal(n, 8);
    assert_string_equal(dmf_plot_terms[0], "auto");
}

/* Columns: t -> 2, z -> 3; anything else is no name of the data. */
static int column(void *ctx, const char *name)
{
    (void)ctx;
    return !strcmp(name, "t") ? 2 : !strcmp(name, "z") ? 3 : !strcmp(name, "full") ? -2 : -1;
}

static void test_expression(void **state)
{
    (void)state;
    char using[512], err[512];
    assert_int_equal(dmf_plot_expression("z + 9.81/2*t**2", column, NULL, using, sizeof using, err, sizeof err), 2);
    assert_string_equal(using, "(column(3) + 9.81/2*column(2)**2)");
    assert_int_equal(dmf_plot_expression("sqrt(z^2)+1e-3", column, NULL, using, sizeof using, err, sizeof err), 1);
    assert_string_equal(using, "(sqrt(column(3)**2)+1e-3)");
    assert_int_equal(dmf_plot_expression("2*3", column, NULL, using, sizeof using, err, sizeof err), 0);
    assert_int_equal(dmf_plot_expression("z + foo", column, NULL, using, sizeof using, err, sizeof err), -1);
    assert_non_null(strstr(err, "'foo' in 'z + foo' is neither a variable nor a function"));
    assert_int_equal(dmf_plot_expression("z & 2", column, NULL, using, sizeof using, err, sizeof err), -1);
    assert_string_equal(err, "character '&' not allowed in the expression 'z & 2'");
    assert_int_equal(dmf_plot_expression("full", column, NULL, using, sizeof using, err, sizeof err), -1);
    assert_string_equal(err, "too many variables");
    assert_int_equal(dmf_plot_expression("z+z+z+z+z+z", column, NULL, using, 40, err, sizeof err), -1);
    assert_non_null(strstr(err, "too long"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_file_plot),
        cmocka_unit_test(test_script_trajectory_and_strides),
        cmocka_unit_test(test_terminals),
        cmocka_unit_test(test_expression),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
