/* plot_expr.c - a user's expression of variables: as the gnuplot `using`
 * text that computes a series from datablock columns ("z + 9.81/2*t**2"),
 * or compiled and evaluated here (a run's stop condition, "z < 0 or
 * abs(phi) > 60").  One lexer and one list of functions serve both. */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/plot.h"

/* The functions, as gnuplot names them (pi is a constant). */
static const struct {
    const char *name;
    double (*f1)(double);
} functions[] = {
    {"abs", fabs}, {"sqrt", sqrt}, {"exp", exp}, {"log", log}, {"log10", log10}, {"sin", sin},
    {"cos", cos}, {"tan", tan}, {"asin", asin}, {"acos", acos}, {"atan", atan}, {"atan2", NULL},
    {"sinh", sinh}, {"cosh", cosh}, {"tanh", tanh}, {"floor", floor}, {"ceil", ceil}, {"sgn", NULL},
    {"pi", NULL},
};
#define NFUNCTIONS ((int)(sizeof functions / sizeof functions[0]))
#define FUNCTION_LIST "abs sqrt exp log log10 sin cos tan asin acos atan atan2 sinh cosh tanh floor ceil sgn pi"

static int function_index(const char *name, size_t n)
{
    for (int i = 0; i < NFUNCTIONS; i++)
        if (strlen(functions[i].name) == n && !strncmp(functions[i].name, name, n)) return i;
    return -1;
}

/* ---- the lexer ---------------------------------------------------------- */

typedef enum { TOK_END, TOK_SPACE, TOK_NAME, TOK_NUMBER, TOK_OP, TOK_BAD } tok_kind;
typedef struct {
    tok_kind kind;
    const char *start;
    size_t len;
} token;

/* The token at c: a name, a number (with an exponent), an operator (two
 * characters for ** <= >= == !=), a run of blanks; TOK_BAD: a character
 * that is none of these. */
static const char *lex(const char *c, token *t)
{
    t->start = c;
    if (!*c) t->kind = TOK_END;
    else if (*c == ' ' || *c == '\t') {
        t->kind = TOK_SPACE;
        while (*c == ' ' || *c == '\t') c++;
    } else if (isalpha((unsigned char)*c) || *c == '_') {
        t->kind = TOK_NAME;
        while (isalnum((unsigned char)*c) || *c == '_') c++;
    } else if (isdigit((unsigned char)*c) || *c == '.') {
        t->kind = TOK_NUMBER;
        while (isdigit((unsigned char)*c) || *c == '.') c++;
        if ((*c == 'e' || *c == 'E') && (isdigit((unsigned char)c[1]) ||
            ((c[1] == '+' || c[1] == '-') && isdigit((unsigned char)c[2])))) {
            c += 2;
            while (isdigit((unsigned char)*c)) c++;
        }
    } else if (strchr("+-*/%()^,<>=!", *c)) {
        t->kind = TOK_OP;
        c += (c[1] == '=' && strchr("<>=!", *c)) || (c[0] == '*' && c[1] == '*') ? 2 : 1;
    } else {
        t->kind = TOK_BAD;
        c++;
    }
    t->len = (size_t)(c - t->start);
    return c;
}

static int tok_is(const token *t, const char *text)
{
    return t->len == strlen(text) && !strncmp(t->start, text, t->len);
}

int dmf_plot_expression(const char *text, dmf_plot_column_fn column, void *ctx, char *out,
                        size_t outlen, char *err, size_t errlen)
{
    size_t len = (size_t)snprintf(out, outlen, "(");
    int names = 0;
    token t;
    for (const char *c = lex(text, &t); t.kind != TOK_END; c = lex(c, &t)) {
        if (t.kind == TOK_NAME) {
            char name[64];
            snprintf(name, sizeof name, "%.*s", (int)(t.len < 63 ? t.len : 63), t.start);
            int k = column(ctx, name);
            if (k == -2) return snprintf(err, errlen, "too many variables"), -1;
            if (k >= 0) {
                len += (size_t)snprintf(out + len, outlen - len, "column(%d)", k);
                names++;
            } else if (function_index(t.start, t.len) >= 0) {
                len += (size_t)snprintf(out + len, outlen - len, "%s", name);
            } else {
                snprintf(err, errlen, "'%.40s' in '%.80s' is neither a variable nor a function "
                         "(" FUNCTION_LIST ")", name, text);
                return -1;
            }
        } else if (t.kind == TOK_NUMBER || t.kind == TOK_SPACE ||
                   (t.kind == TOK_OP && strchr("+-*/%()", *t.start))) {
            len += (size_t)snprintf(out + len, outlen - len, "%.*s", (int)t.len, t.start); /* keep ** */
        } else if (tok_is(&t, "^")) {
            len += (size_t)snprintf(out + len, outlen - len, "**"); /* ^ is ** */
        } else {
            snprintf(err, errlen, "character '%c' not allowed in the expression '%.80s'", *t.start, text);
            return -1;
        }
        if (len >= outlen - 16) return snprintf(err, errlen, "expression '%.40s...' too long", text), -1;
    }
    snprintf(out + len, outlen - len, ")");
    return names;
}

/* ---- compiled expressions ------------------------------------------------ */

/* A program for a stack machine, in postfix order. */
typedef enum {
    OP_CONST, OP_VAR, OP_NEG, OP_ADD, OP_SUB, OP_MUL, OP_DIV, OP_MOD, OP_POW,
    OP_LT, OP_LE, OP_GT, OP_GE, OP_EQ, OP_NE, OP_AND, OP_OR, OP_FN1, OP_ATAN2, OP_SGN,
} op_code;

#define EXPR_MAX_OPS 128

struct dmf_expr {
    int n;
    struct {
        op_code op;
        double value;          /* OP_CONST */
        int var;               /* OP_VAR */
        double (*f1)(double);  /* OP_FN1 */
    } ops[EXPR_MAX_OPS];
};

typedef struct {
    const char *text, *c;
    token t;                   /* the current token (blanks skipped) */
    dmf_expr_lookup lookup;
    void *ctx;
    dmf_expr *e;
    char *err;
    size_t errlen;
    int failed;
} parser;

static void next(parser *P)
{
    do P->c = lex(P->c, &P->t);
    while (P->t.kind == TOK_SPACE);
}

static int fail(parser *P, const char *what)
{
    if (!P->failed) {
        if (P->t.kind == TOK_END) snprintf(P->err, P->errlen, "%s at the end of '%.80s'", what, P->text);
        else snprintf(P->err, P->errlen, "%s at '%.*s' in '%.80s'", what, (int)(P->t.len < 40 ? P->t.len : 40),
                      P->t.start, P->text);
    }
    P->failed = 1;
    return -1;
}

static void emit(parser *P, op_code op, double value, int var, double (*f1)(double))
{
    if (P->failed) return;
    if (P->e->n == EXPR_MAX_OPS) {
        snprintf(P->err, P->errlen, "the expression '%.60s' is too long", P->text);
        P->failed = 1;
        return;
    }
    P->e->ops[P->e->n].op = op;
    P->e->ops[P->e->n].value = value;
    P->e->ops[P->e->n].var = var;
    P->e->ops[P->e->n].f1 = f1;
    P->e->n++;
}

/* Each level returns the kind of what it parsed: 0 a number, 1 a truth
 * value, -1 an error. */
static int parse_or(parser *P);

static int expect_number(parser *P, int kind)
{
    if (kind == 1) return fail(P, "a number is expected, not a comparison,");
    return kind;
}

static int parse_primary(parser *P)
{
    token t = P->t;
    if (t.kind == TOK_NUMBER) {
        char buf[64], *end;
        snprintf(buf, sizeof buf, "%.*s", (int)(t.len < 63 ? t.len : 63), t.start);
        double v = strtod(buf, &end);
        if (*end) return fail(P, "not a number");
        emit(P, OP_CONST, v, 0, NULL);
        next(P);
        return 0;
    }
    if (tok_is(&t, "(")) {
        next(P);
        int kind = parse_or(P);
        if (kind < 0) return -1;
        if (!tok_is(&P->t, ")")) return fail(P, "')' expected");
        next(P);
        return kind;
    }
    if (t.kind != TOK_NAME) return fail(P, "a number, a variable or '(' expected");
    char name[64];
    snprintf(name, sizeof name, "%.*s", (int)(t.len < 63 ? t.len : 63), t.start);
    int var = P->lookup(P->ctx, name);
    if (var >= 0) {
        emit(P, OP_VAR, 0, var, NULL);
        next(P);
        return 0;
    }
    int f = function_index(t.start, t.len);
    if (f < 0) {
        snprintf(P->err, P->errlen, "'%.40s' in '%.80s' is neither a variable (`help variables`) nor a "
                 "function (" FUNCTION_LIST ")", name, P->text);
        P->failed = 1;
        return -1;
    }
    next(P);
    if (tok_is(&t, "pi")) {
        emit(P, OP_CONST, M_PI, 0, NULL);
        return 0;
    }
    if (!tok_is(&P->t, "(")) return fail(P, "'(' expected after a function");
    next(P);
    if (expect_number(P, parse_or(P)) < 0) return -1;
    if (tok_is(&t, "atan2")) {
        if (!tok_is(&P->t, ",")) return fail(P, "atan2 takes two arguments: ',' expected");
        next(P);
        if (expect_number(P, parse_or(P)) < 0) return -1;
    }
    if (!tok_is(&P->t, ")")) return fail(P, "')' expected");
    next(P);
    emit(P, tok_is(&t, "atan2") ? OP_ATAN2 : tok_is(&t, "sgn") ? OP_SGN : OP_FN1, 0, 0, functions[f].f1);
    return 0;
}

/* ** and ^, right to left; a minus sign binds less tightly (-2**2 = -4). */
static int parse_unary(parser *P);

static int parse_power(parser *P)
{
    int kind = parse_primary(P);
    if (kind < 0) return -1;
    if (!tok_is(&P->t, "**") && !tok_is(&P->t, "^")) return kind;
    if (expect_number(P, kind) < 0) return -1;
    next(P);
    if (expect_number(P, parse_unary(P)) < 0) return -1;
    emit(P, OP_POW, 0, 0, NULL);
    return 0;
}

static int parse_unary(parser *P)
{
    if (tok_is(&P->t, "-") || tok_is(&P->t, "+")) {
        int minus = tok_is(&P->t, "-");
        next(P);
        if (expect_number(P, parse_unary(P)) < 0) return -1;
        if (minus) emit(P, OP_NEG, 0, 0, NULL);
        return 0;
    }
    return parse_power(P);
}

/* One level of left-associative binary operators of numbers. */
static int parse_binary(parser *P, int (*operand)(parser *), const char *const *names, const op_code *codes)
{
    int kind = operand(P);
    for (;;) {
        if (kind < 0) return -1;
        int k = 0;
        while (names[k] && !tok_is(&P->t, names[k])) k++;
        if (!names[k]) return kind;
        if (expect_number(P, kind) < 0) return -1;
        next(P);
        if (expect_number(P, operand(P)) < 0) return -1;
        emit(P, codes[k], 0, 0, NULL);
    }
}

static int parse_product(parser *P)
{
    static const char *const names[] = {"*", "/", "%", NULL};
    static const op_code codes[] = {OP_MUL, OP_DIV, OP_MOD};
    return parse_binary(P, parse_unary, names, codes);
}

static int parse_sum(parser *P)
{
    static const char *const names[] = {"+", "-", NULL};
    static const op_code codes[] = {OP_ADD, OP_SUB};
    return parse_binary(P, parse_product, names, codes);
}

/* One comparison at most: "a < b < c" means nothing here. */
static int parse_comparison(parser *P)
{
    static const char *const names[] = {"<", "<=", ">", ">=", "==", "!=", NULL};
    static const op_code codes[] = {OP_LT, OP_LE, OP_GT, OP_GE, OP_EQ, OP_NE};
    int kind = parse_sum(P);
    if (kind != 0) return kind;
    int k = 0;
    while (names[k] && !tok_is(&P->t, names[k])) k++;
    if (!names[k]) return 0;
    next(P);
    if (expect_number(P, parse_sum(P)) < 0) return -1;
    emit(P, codes[k], 0, 0, NULL);
    if (P->t.kind == TOK_OP && strchr("<>=!", *P->t.start))
        return fail(P, "one comparison at a time (join them with and/or)");
    return 1;
}

static int parse_logic(parser *P, int (*operand)(parser *), const char *word, op_code code)
{
    int kind = operand(P);
    while (kind >= 0 && tok_is(&P->t, word)) {
        if (kind != 1) return fail(P, "a comparison is expected before and/or,");
        next(P);
        if (operand(P) != 1) return P->failed ? -1 : fail(P, "a comparison is expected after and/or,");
        emit(P, code, 0, 0, NULL);
    }
    return kind;
}

static int parse_and(parser *P) { return parse_logic(P, parse_comparison, "and", OP_AND); }
static int parse_or(parser *P) { return parse_logic(P, parse_and, "or", OP_OR); }

dmf_expr *dmf_expr_compile(const char *text, int condition, dmf_expr_lookup lookup, void *ctx,
                           char *err, size_t errlen)
{
    dmf_expr *e = calloc(1, sizeof *e);
    if (!e) return snprintf(err, errlen, "out of memory"), NULL;
    parser P = {text, text, {0}, lookup, ctx, e, err, errlen, 0};
    next(&P);
    int kind = P.t.kind == TOK_END ? fail(&P, "an expression is expected") : parse_or(&P);
    if (kind >= 0 && P.t.kind == TOK_BAD) kind = fail(&P, "character not allowed");
    if (kind >= 0 && P.t.kind != TOK_END) kind = fail(&P, "an operator or the end expected");
    if (kind >= 0 && condition && kind != 1) {
        snprintf(err, errlen, "'%.80s' is no condition: a comparison (<, <=, >, >=, ==, !=) of "
                 "variables, such as z < 0 or abs(phi) > 60, joined by and/or, is expected", text);
        kind = -1;
    }
    if (kind < 0) {
        free(e);
        return NULL;
    }
    return e;
}

double dmf_expr_eval(const dmf_expr *e, const double *values)
{
    double st[EXPR_MAX_OPS];
    int n = 0;
    for (int i = 0; i < e->n; i++) {
        double b = n > 0 ? st[n - 1] : 0, a = n > 1 ? st[n - 2] : 0;
        switch (e->ops[i].op) {
        case OP_CONST: st[n++] = e->ops[i].value; continue;
        case OP_VAR: st[n++] = values[e->ops[i].var]; continue;
        case OP_NEG: st[n - 1] = -b; continue;
        case OP_FN1: st[n - 1] = e->ops[i].f1(b); continue;
        case OP_SGN: st[n - 1] = b > 0 ? 1 : b < 0 ? -1 : 0; continue;
        case OP_ADD: a = a + b; break;
        case OP_SUB: a = a - b; break;
        case OP_MUL: a = a * b; break;
        case OP_DIV: a = a / b; break;
        case OP_MOD: a = fmod(a, b); break;
        case OP_POW: a = pow(a, b); break;
        case OP_ATAN2: a = atan2(a, b); break;
        case OP_LT: a = a < b; break;
        case OP_LE: a = a <= b; break;
        case OP_GT: a = a > b; break;
        case OP_GE: a = a >= b; break;
        case OP_EQ: a = a == b; break;
        case OP_NE: a = a != b; break;
        case OP_AND: a = a != 0 && b != 0; break;
        case OP_OR: a = a != 0 || b != 0; break;
        }
        st[n - 2] = a;
        n--;
    }
    return n > 0 ? st[0] : NAN;
}

void dmf_expr_free(dmf_expr *e) { free(e); }
