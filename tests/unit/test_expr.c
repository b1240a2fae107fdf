/* test_expr.c - expressions of variables compiled and evaluated
 * (plot_expr.c): precedence as gnuplot's, the functions, comparisons
 * joined by and/or, and a message for every malformed one. */
#include "testutil.h"
#include "dmf/plot.h"

/* Three variables: x = 2, y = -3, phi = 70. */
static const char *const names[] = {"x", "y", "phi"};
static const double values[] = {2, -3, 70};

static int lookup(void *ctx, const char *name)
{
    (void)ctx;
    for (int i = 0; i < 3; i++)
        if (strcmp(names[i], name) == 0) return i;
    return -1;
}

static double value_of(const char *text, int condition)
{
    char err[256];
    dmf_expr *e = dmf_expr_compile(text, condition, lookup, NULL, err, sizeof err);
    if (!e) fail_msg("%s: %s", text, err);
    double v = dmf_expr_eval(e, values);
    dmf_expr_free(e);
    return v;
}

static void test_numbers(void **state)
{
    (void)state;
    assert_close(value_of("1 + 2 * 3", 0), 7, 0);
    assert_close(value_of("(1 + 2) * 3", 0), 9, 0);
    assert_close(value_of("-2**2", 0), -4, 0);       /* gnuplot: the power first */
    assert_close(value_of("2^3^2", 0), 512, 0);      /* right to left */
    assert_close(value_of("x*y - 1.5e1", 0), -21, 0);
    assert_close(value_of("10 % 4 / 2", 0), 1, 0);
    assert_close(value_of("abs(y) + sqrt(x*8)", 0), 7, 0);
    assert_close(value_of("atan2(1, -1)", 0), 3 * M_PI / 4, 1e-15);
    assert_close(value_of("sgn(y) * pi", 0), -M_PI, 0);
}

static void test_conditions(void **state)
{
    (void)state;
    assert_true(value_of("x < 3", 1) == 1);
    assert_true(value_of("x >= 3", 1) == 0);
    assert_true(value_of("abs(phi) > 60", 1) == 1);
    assert_true(value_of("x == 2 and y != -3", 1) == 0);
    assert_true(value_of("x > 5 or y < 0", 1) == 1);
    assert_true(value_of("x > 5 or y < 0 and phi < 0", 1) == 0); /* and binds first */
    assert_true(value_of("(x > 5 or y < 0) and phi > 0", 1) == 1);
    assert_true(value_of("x + 1 <= y * -1", 1) == 1);
}

static void refused(const char *text, int condition, const char *says)
{
    char err[256] = "";
    dmf_expr *e = dmf_expr_compile(text, condition, lookup, NULL, err, sizeof err);
    assert_null(e);
    if (!strstr(err, says)) fail_msg("%s: '%s' does not say '%s'", text, err, says);
}

static void test_refused(void **state)
{
    (void)state;
    refused("", 1, "an expression is expected");
    refused("x <", 1, "expected at the end of 'x <'");
    refused("x + 1", 1, "is no condition");
    refused("z < 0", 1, "'z' in 'z < 0' is neither a variable");
    refused("x < 1 < 2", 1, "one comparison at a time");
    refused("x < 1 and 3", 1, "a comparison is expected after and/or");
    refused("3 or x < 1", 1, "a comparison is expected before and/or");
    refused("(x < 1) + 1", 0, "a number is expected, not a comparison");
    refused("sin x", 0, "'(' expected after a function");
    refused("atan2(x)", 0, "atan2 takes two arguments");
    refused("(x + 1", 0, "')' expected");
    refused("x $ 1", 0, "character not allowed");
    refused("x 1", 0, "an operator or the end expected");
    refused("1..2", 0, "not a number");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_numbers),
        cmocka_unit_test(test_conditions),
        cmocka_unit_test(test_refused),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
