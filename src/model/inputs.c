/* inputs.c - the inputs of a flight, their schedules (parsing, exact text,
 * values in time) and the case parameters of inputs and gusts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/inputs.h"
#include "dmf/model.h"
#include "dmf/param.h"

static const dmf_input_info input_table[DMF_NINPUTS] = {
#define DMF_IN_ROW(id, name, var, unit, angle, help) {name, var, unit, help, angle},
    DMF_INPUT_LIST(DMF_IN_ROW)
#undef DMF_IN_ROW
};

const dmf_input_info *dmf_input_at(int i) { return i >= 0 && i < DMF_NINPUTS ? &input_table[i] : NULL; }

int dmf_input_find(const char *name)
{
    for (int i = 0; i < DMF_NINPUTS; i++)
        if (strcmp(input_table[i].name, name) == 0) return i;
    return -1;
}

double dmf_input_to_si(int i) { return input_table[i].angle ? M_PI / 180 : 1; }

/* The kinds: name, the numbers they take (-1: pairs), usage. */
static const struct {
    const char *name;
    int nmin, nmax;
    const char *usage;
} kinds[DMF_NSCHED] = {
    [DMF_SCHED_OFF] = {"off", 0, 0, "off"},
    [DMF_SCHED_STEP] = {"step", 2, 2, "step T VALUE"},
    [DMF_SCHED_RAMP] = {"ramp", 3, 3, "ramp T0 T1 VALUE"},
    [DMF_SCHED_DOUBLET] = {"doublet", 3, 3, "doublet T0 WIDTH AMPLITUDE"},
    [DMF_SCHED_3211] = {"3211", 3, 3, "3211 T0 WIDTH AMPLITUDE"},
    [DMF_SCHED_SINE] = {"sine", 2, 3, "sine AMPLITUDE FREQUENCY [T0]"},
    [DMF_SCHED_TABLE] = {"table", -1, -1, "table FILE (two columns: t in s, value)"},
};

const char *dmf_schedule_kind_name(int kind) { return kind >= 0 && kind < DMF_NSCHED ? kinds[kind].name : NULL; }
const char *dmf_schedule_usage(int kind) { return kind >= 0 && kind < DMF_NSCHED ? kinds[kind].usage : NULL; }

/* Which of a kind's numbers are times (s); the others are values of the
 * input (sine: its FREQUENCY in Hz). */
static const char *number_unit(int kind, int k, int input)
{
    const char *value_unit = input >= 0 ? input_table[input].unit : "";
    switch (kind) {
    case DMF_SCHED_STEP: return k == 0 ? "s" : value_unit;
    case DMF_SCHED_RAMP: return k < 2 ? "s" : value_unit;
    case DMF_SCHED_DOUBLET: case DMF_SCHED_3211: return k < 2 ? "s" : value_unit;
    case DMF_SCHED_SINE: return k == 0 ? value_unit : k == 1 ? "Hz" : "s";
    case DMF_SCHED_TABLE: return k % 2 == 0 ? "s" : value_unit;
    }
    return "";
}

/* One number in `unit` (display units: deg for an angle input).  A plain
 * number is taken as it is, so that a schedule's text reads back exactly;
 * with a unit (input >= 0 only) it is converted. */
static int parse_number(const char *word, const char *unit, int input, double *out, char *err,
                        size_t n)
{
    char *end;
    double x = strtod(word, &end);
    if (end != word && !*end && isfinite(x)) {
        *out = x;
        return 0;
    }
    if (input < 0) {
        snprintf(err, n, "'%.40s' is not a number (a schedule's text holds plain numbers; "
                 "`input NAME ...` takes units)", word);
        return -1;
    }
    int angle = strcmp(unit, "deg") == 0;
    double si;
    if (dmf_parse_quantity(word, angle ? DMF_P_ANGLE : DMF_P_REAL, unit, &si, err, n) != 0) return -1;
    *out = angle ? si * 180 / M_PI : si;
    return 0;
}

int dmf_schedule_parse_words(int input, int nwords, char **words, dmf_schedule *out, char *err,
                             size_t errlen)
{
    memset(out, 0, sizeof *out);
    if (nwords < 1) {
        snprintf(err, errlen, "no schedule: one of off, step, ramp, doublet, 3211, sine, table");
        return -1;
    }
    int kind = -1;
    for (int k = 0; k < DMF_NSCHED; k++)
        if (strcmp(words[0], kinds[k].name) == 0) kind = k;
    if (kind < 0) {
        snprintf(err, errlen, "'%.40s' is not a schedule; one of: off, step, ramp, doublet, 3211, "
                 "sine, table", words[0]);
        return -1;
    }
    int nnum = nwords - 1;
    out->kind = kind;
    if (kind == DMF_SCHED_TABLE) {
        if (nnum < 2 || nnum % 2 != 0 || nnum / 2 > DMF_TABLE_MAX) {
            snprintf(err, errlen, "a table takes 1 to %d pairs of t (s) and value; %d number%s given",
                     DMF_TABLE_MAX, nnum, nnum == 1 ? "" : "s");
            return -1;
        }
        out->n = nnum / 2;
        for (int k = 0; k < nnum; k++) {
            double *slot = k % 2 == 0 ? &out->t[k / 2] : &out->v[k / 2];
            if (parse_number(words[1 + k], number_unit(kind, k, input), input, slot, err, errlen) != 0)
                return -1;
            if (k % 2 == 0 && k > 0 && !(out->t[k / 2] > out->t[k / 2 - 1])) {
                snprintf(err, errlen, "a table's times must increase: t = %g s follows t = %g s "
                         "(point %d)", out->t[k / 2], out->t[k / 2 - 1], k / 2 + 1);
                return -1;
            }
        }
        return 0;
    }
    if (nnum < kinds[kind].nmin || nnum > kinds[kind].nmax) {
        snprintf(err, errlen, "%s takes %s: `%s`", kinds[kind].name,
                 kinds[kind].nmin == kinds[kind].nmax ? "these numbers" : "these numbers (the last optional)",
                 kinds[kind].usage);
        return -1;
    }
    for (int k = 0; k < nnum; k++)
        if (parse_number(words[1 + k], number_unit(kind, k, input), input, &out->a[k], err, errlen) != 0)
            return -1;
    if (kind == DMF_SCHED_RAMP && !(out->a[1] > out->a[0])) {
        snprintf(err, errlen, "ramp: T1 = %g s must come after T0 = %g s", out->a[1], out->a[0]);
        return -1;
    }
    if ((kind == DMF_SCHED_DOUBLET || kind == DMF_SCHED_3211) && !(out->a[1] > 0)) {
        snprintf(err, errlen, "%s: WIDTH = %g s must be positive", kinds[kind].name, out->a[1]);
        return -1;
    }
    if (kind == DMF_SCHED_SINE && !(out->a[1] >= 0)) {
        snprintf(err, errlen, "sine: FREQUENCY = %g Hz must be >= 0", out->a[1]);
        return -1;
    }
    return 0;
}

int dmf_schedule_parse(int input, const char *text, dmf_schedule *out, char *err, size_t errlen)
{
    char buf[DMF_TEXT_MAX], *words[2 * DMF_TABLE_MAX + 2], *save = NULL;
    if (strlen(text) >= sizeof buf) {
        snprintf(err, errlen, "a schedule's text is at most %d bytes", DMF_TEXT_MAX - 1);
        return -1;
    }
    snprintf(buf, sizeof buf, "%s", text);
    int n = 0;
    for (char *w = strtok_r(buf, " \t", &save); w; w = strtok_r(NULL, " \t", &save)) {
        if (n == DMF_COUNT(words)) {
            snprintf(err, errlen, "a table takes at most %d points", DMF_TABLE_MAX);
            return -1;
        }
        words[n++] = w;
    }
    return dmf_schedule_parse_words(input, n, words, out, err, errlen);
}

int dmf_schedule_format(const dmf_schedule *s, char *buf, size_t n)
{
    size_t len = (size_t)snprintf(buf, n, "%s", kinds[s->kind].name);
    int count = s->kind == DMF_SCHED_TABLE ? 2 * s->n : s->kind == DMF_SCHED_SINE && s->a[2] == 0 ? 2
                : kinds[s->kind].nmax;
    for (int k = 0; k < count && len < n; k++) {
        double x = s->kind == DMF_SCHED_TABLE ? (k % 2 == 0 ? s->t[k / 2] : s->v[k / 2]) : s->a[k];
        len += (size_t)snprintf(buf + len, n - len, " %.17g", x + 0.0);
    }
    return len < n ? 0 : -1;
}

double dmf_table_lookup(const double *x, const double *y, int n, double at)
{
    if (n <= 0) return 0;
    if (at <= x[0]) return y[0];
    if (at >= x[n - 1]) return y[n - 1];
    int lo = 0, hi = n - 1; /* x[lo] < at < x[hi] */
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (x[mid] <= at) lo = mid;
        else hi = mid;
    }
    double f = (at - x[lo]) / (x[hi] - x[lo]);
    return y[lo] + f * (y[hi] - y[lo]);
}

double dmf_schedule_value(const dmf_schedule *s, double t)
{
    const double *a = s->a;
    switch (s->kind) {
    case DMF_SCHED_OFF: return 0;
    case DMF_SCHED_STEP: return t >= a[0] ? a[1] : 0;
    case DMF_SCHED_RAMP:
        return t <= a[0] ? 0 : t >= a[1] ? a[2] : a[2] * (t - a[0]) / (a[1] - a[0]);
    case DMF_SCHED_DOUBLET: {
        double u = (t - a[0]) / a[1];
        return u < 0 || u >= 2 ? 0 : u < 1 ? a[2] : -a[2];
    }
    case DMF_SCHED_3211: { /* +3 -2 +1 -1 widths */
        double u = (t - a[0]) / a[1];
        return u < 0 || u >= 7 ? 0 : u < 3 ? a[2] : u < 5 ? -a[2] : u < 6 ? a[2] : -a[2];
    }
    case DMF_SCHED_SINE: return t < a[2] ? 0 : a[0] * sin(2 * M_PI * a[1] * (t - a[2]));
    case DMF_SCHED_TABLE: return dmf_table_lookup(s->t, s->v, s->n, t);
    case DMF_NSCHED: break;
    }
    return 0;
}

int dmf_gust_table_parse(const char *text, double *d, double *v, int *n, char *err, size_t errlen)
{
    *n = 0;
    if (!*text || strcmp(text, "off") == 0) return 0;
    char buf[DMF_TEXT_MAX + 8];
    snprintf(buf, sizeof buf, "table %s", text);
    dmf_schedule s;
    if (dmf_schedule_parse(-1, buf, &s, err, errlen) != 0) return -1;
    memcpy(d, s.t, sizeof(double) * (size_t)s.n);
    memcpy(v, s.v, sizeof(double) * (size_t)s.n);
    *n = s.n;
    return 0;
}

/* ---- the case's parameters ---- */

static int check_schedule(const char *text, char *err, size_t n)
{
    dmf_schedule s;
    return dmf_schedule_parse(-1, text, &s, err, n);
}

static int check_gust_table(const char *text, char *err, size_t n)
{
    double d[DMF_TABLE_MAX], v[DMF_TABLE_MAX];
    int count;
    return dmf_gust_table_parse(text, d, v, &count, err, n);
}

const char *const dmf_gust_model_names[] = {[DMF_GUST_NONE] = "none", [DMF_GUST_SHARP] = "sharp",
                                            [DMF_GUST_1COS] = "1-cos", [DMF_GUST_DRYDEN] = "dryden",
                                            [DMF_GUST_TABLE] = "table", NULL};
const char *const dmf_gust_dir_names[] = {[DMF_GUST_VERTICAL] = "vertical", [DMF_GUST_LATERAL] = "lateral",
                                          [DMF_GUST_HEAD] = "head", NULL};

#define CREAL(name, field, unit, def, lo, hi, lo_open, help) \
    DMF_PARAM_REAL(name, DMF_SCOPE_CASE, dmf_case, field, unit, def, lo, hi, lo_open, help)
#define CANGLE(name, field, help) DMF_PARAM_ANGLE(name, DMF_SCOPE_CASE, dmf_case, field, 0, -90, 90, help)
#define SCHEDULE(i, name_)                                                                  \
    DMF_PARAM_TEXT_CHECKED("input." name_, DMF_SCOPE_CASE, dmf_case, input[i], "off", check_schedule, \
                           "schedule of " name_ " added to its set value: off, or what `input " name_ \
                           "` sets (`help input`)")

const dmf_param dmf_input_params[] = {
    CANGLE("de", de, "set elevator deflection, trailing edge down positive (schedules add to it)"),
    CANGLE("da", da, "set aileron deflection (Etkin's sign; aero linear only)"),
    CANGLE("dr", dr, "set rudder deflection (Etkin's sign; aero linear only)"),
    CREAL("thrust", thrust, "N", 0, -1e9, 1e9, 0,
          "set thrust along the body's forward axis (-X body) through the CG, any aero model"),
#define SCHED_ROW(id, name, var, unit, angle, help) SCHEDULE(DMF_IN_##id, name),
    DMF_INPUT_LIST(SCHED_ROW)
#undef SCHED_ROW
    DMF_PARAM_CHOICE("gust.model", DMF_SCOPE_CASE, dmf_case, gust.model, dmf_gust_model_names, "none",
                     "the wind field: none, sharp (a sharp-edged gust), 1-cos, dryden (turbulence), "
                     "table (gust.table: wind against distance flown)"),
    DMF_PARAM_CHOICE("gust.dir", DMF_SCOPE_CASE, dmf_case, gust.dir, dmf_gust_dir_names, "vertical",
                     "the wind's direction: vertical (up positive), lateral (towards starboard of "
                     "the initial track), head (against the initial track)"),
    CREAL("gust.w0", gust.w0, "m/s", 1, -1e4, 1e4, 0, "sharp and 1-cos gusts: amplitude"),
    CREAL("gust.start", gust.start, "s", 1, -1e8, 1e8, 0,
          "when the gust's front reaches the CG, flying on at the initial velocity (the front "
          "stands still in the air)"),
    CREAL("gust.length", gust.length, "m", 10, 0, 1e8, 1, "1-cos gust: its length (twice the gradient distance)"),
    CREAL("gust.sigma", gust.sigma, "m/s", 1, 0, 1e3, 0, "dryden: turbulence intensity (rms)"),
    CREAL("gust.L", gust.L, "m", 100, 0, 1e6, 1, "dryden: turbulence scale length"),
    DMF_PARAM_INT("gust.seed", DMF_SCOPE_CASE, dmf_case, gust.seed, "", 1, 0, 4294967295.0,
                  "dryden: random-number seed (the same seed, the same turbulence)"),
    DMF_PARAM_TEXT_CHECKED("gust.table", DMF_SCOPE_CASE, dmf_case, gust.table, "off", check_gust_table,
                           "table: pairs of distance flown (m) and wind (m/s); `input gust table FILE` "
                           "reads them from a file"),
};
const int dmf_input_nparams = DMF_COUNT(dmf_input_params);
