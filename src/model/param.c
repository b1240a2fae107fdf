/* param.c - the parameter table (the core's rows and every model's) and
 * its parsing, formatting and checks. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/aero.h"
#include "dmf/atmosphere.h"
#include "dmf/inputs.h"
#include "dmf/param.h"
#include "dmf/units.h"

static const char *const motion_names[] = {"free", "captive", NULL};

const char *const dmf_plot_terms[] = {"auto", "dumb", "png", "svg", "pdf", "qt", "wxt", "x11", NULL};

#define VREAL(name, field, unit, def, lo, hi, lo_open, help) \
    DMF_PARAM_REAL(name, DMF_SCOPE_VEHICLE, dmf_vehicle, field, unit, def, lo, hi, lo_open, help)
#define CREAL(name, field, unit, def, lo, hi, lo_open, help) \
    DMF_PARAM_REAL(name, DMF_SCOPE_CASE, dmf_case, field, unit, def, lo, hi, lo_open, help)
#define CANGLE(name, field, def, lo, hi, help) \
    DMF_PARAM_ANGLE(name, DMF_SCOPE_CASE, dmf_case, field, def, lo, hi, help)
#define CRATE(name, field, help) DMF_PARAM_RATE(name, DMF_SCOPE_CASE, dmf_case, field, 0, -1e6, 1e6, help)
#define SCHOICE(name, field, names, def, help) \
    DMF_PARAM_CHOICE(name, DMF_SCOPE_SETTINGS, dmf_settings, field, names, def, help)
#define BIG 1e12

/* The parameters every vehicle and case has, and the session's; the
 * models' own follow (see build_table). */
static const dmf_param core_params[] = {
    /* vehicle: mass and geometry */
    VREAL("m", m, "kg", 1, 0, 1e9, 1, "mass"),
    VREAL("Ix", Ix, "kg m^2", 1, 0, BIG, 1, "moment of inertia about X body"),
    VREAL("Iy", Iy, "kg m^2", 1, 0, BIG, 1, "moment of inertia about Y body"),
    VREAL("Iz", Iz, "kg m^2", 1, 0, BIG, 1, "moment of inertia about Z body"),
    VREAL("Ixz", Ixz, "kg m^2", 0, -BIG, BIG, 0,
          "product of inertia, integral of x z dm (same in body and FM axes)"),
    VREAL("S", S, "m^2", 1, 0, 1e6, 1, "wing reference area"),
    VREAL("b", b, "m", 1, 0, 1e4, 1, "wing span"),
    VREAL("c", c, "m", 1, 0, 1e4, 1, "wing mean chord"),
    VREAL("rho", rho, "kg/m^3", 1.225, 0, 100, 1, "air density (reference condition and coefficients)"),
    /* case */
    DMF_PARAM_CHOICE("aero", DMF_SCOPE_CASE, dmf_case, aero, dmf_aero_names, "none",
                     "aerodynamic model"),
    DMF_PARAM_CHOICE("stepper", DMF_SCOPE_CASE, dmf_case, stepper, dmf_stepper_names, "ab2",
                     "time integrator"),
    DMF_PARAM_CHOICE("motion", DMF_SCOPE_CASE, dmf_case, captive, motion_names, "free",
                     "free: integrate the 6-DOF motion; captive: keep the initial velocity and "
                     "attitude (the loads are computed and recorded, not integrated)"),
    CREAL("dt", dt, "s", 0.001, 0, 10, 1, "time step"),
    CREAL("tend", tend, "s", 10, 0, 1e8, 0, "end time of `run` without a TIME"),
    CREAL("g", g, "m/s^2", 9.81, 0, 1000, 0, "gravity, along -Z inertial"),
    CREAL("init.x", x, "m", 0, -1e9, 1e9, 0, "initial CG position, X inertial"),
    CREAL("init.y", y, "m", 0, -1e9, 1e9, 0, "initial CG position, Y inertial"),
    CREAL("init.z", z, "m", 0, -1e9, 1e9, 0, "initial CG position, Z inertial (up)"),
    CREAL("init.uI", uI, "m/s", 0, -1e5, 1e5, 0, "initial velocity, X inertial"),
    CREAL("init.vI", vI, "m/s", 0, -1e5, 1e5, 0, "initial velocity, Y inertial"),
    CREAL("init.wI", wI, "m/s", 0, -1e5, 1e5, 0, "initial velocity, Z inertial"),
    CRATE("init.p", p, "initial roll rate, X body"),
    CRATE("init.q", q, "initial pitch rate, Y body"),
    CRATE("init.r", r, "initial yaw rate, Z body"),
    CANGLE("init.phi", phi, 0, -180, 180, "initial bank angle (3-2-1)"),
    CANGLE("init.theta", theta, 0, -90, 90, "initial pitch angle (3-2-1), nose up positive"),
    CANGLE("init.psi", psi, 0, -180, 180, "initial heading (3-2-1)"),
    DMF_PARAM_CHOICE("atmosphere", DMF_SCOPE_CASE, dmf_case, atmosphere, dmf_atmosphere_names, "constant",
                     "constant: the vehicle's rho at every altitude; isa: the 1976 U.S. Standard "
                     "Atmosphere at the CG's altitude z (-5 km to 80 km; rho, Tair, pair, a)"),
    DMF_PARAM_CHOICE("stop.ground", DMF_SCOPE_CASE, dmf_case, stop_ground, dmf_onoff_names, "on",
                     "on: `run` stops, with the status ground, at the first step that takes z below 0 "
                     "unless the case starts below it (init.z < 0)"),
    /* session settings */
    SCHOICE("store.runs", store_runs, dmf_onoff_names, "on", "store every run in the database"),
    DMF_PARAM_AUTO("store.dt", DMF_SCOPE_SETTINGS, dmf_settings, store_dt, "s", 0, 1e6, 1,
     "simulated time between the samples kept of a run (and its last state) in memory and "
     "in the database; auto: 0.02 s, or 1/50 of the flapping period when the wing flaps and that is "
     "shorter.  Ignored while store.every is set"),
    DMF_PARAM_INT("store.every", DMF_SCOPE_SETTINGS, dmf_settings, store_every, "", 0, 0, 1e9,
                  "N > 0: keep every N-th step of a run (and the last) instead of one sample every "
                  "store.dt; 0: store.dt rules"),
    DMF_PARAM_REAL("metrics.tol", DMF_SCOPE_SETTINGS, dmf_settings, metrics_tol, "%", 0.1, 0, 100, 1,
                   "the settling band of a run's metrics (settle_VAR): the time after which a "
                   "variable stays within this fraction of its stationary value (the seed's 0.1 %)"),
    SCHOICE("plot.term", plot_term, dmf_plot_terms, "auto",
            "gnuplot terminal; auto: a window if there is a display, else text sized to the terminal"),
    SCHOICE("plot.logx", plot_logx, dmf_onoff_names, "off", "logarithmic x axis"),
    SCHOICE("plot.logy", plot_logy, dmf_onoff_names, "off", "logarithmic y axis"),
    DMF_PARAM_INT("plot.width", DMF_SCOPE_SETTINGS, dmf_settings, plot_width, "px", 800, 50, 20000,
                  "width of png, svg and pdf plots (pdf: 100 px to the inch)"),
    DMF_PARAM_INT("plot.height", DMF_SCOPE_SETTINGS, dmf_settings, plot_height, "px", 600, 50, 20000,
                  "height of png, svg and pdf plots"),
    DMF_PARAM_TEXT("plot.gnuplot", DMF_SCOPE_SETTINGS, dmf_settings, gnuplot, "gnuplot",
                   "the gnuplot program: a name on PATH or a path"),
    DMF_PARAM_INT("threads", DMF_SCOPE_SETTINGS, dmf_settings, threads, "", 0, 0, 4096,
                  "threads of the vortex-lattice kernel (option 2) for the runs built from now on; "
                  "0: all cores (OMP_NUM_THREADS when set).  A sweep of N workers gives each "
                  "cores / N.  The result does not depend on it"),
    DMF_PARAM_TEXT("slurm.time", DMF_SCOPE_SETTINGS, dmf_settings, slurm_time, "auto",
                   "--time of each task of a sweep's Slurm job array (`sweep ... slurm DIR`): a Slurm "
                   "time (MM, HH:MM:SS, D-HH:MM:SS); auto: estimated from the points' steps and a "
                   "calibration run"),
    DMF_PARAM_TEXT("slurm.partition", DMF_SCOPE_SETTINGS, dmf_settings, slurm_partition, "default",
                   "--partition of a sweep's Slurm jobs; default: the cluster's default"),
    DMF_PARAM_TEXT("slurm.account", DMF_SCOPE_SETTINGS, dmf_settings, slurm_account, "default",
                   "--account of a sweep's Slurm jobs; default: the user's default"),
};

/* The whole table: the core's rows, then each aero model's and each
 * stepper's, their offsets moved from the model's own configuration struct
 * to its slot in dmf_vehicle or dmf_case, grouped by scope (vehicle, case,
 * session: the order `show all` prints).  Built once, on first use. */
static dmf_param *table;
static int table_n;

static void add_rows(int *n, const dmf_param *rows, int nrows, size_t vehicle_base, size_t case_base)
{
    for (int i = 0; i < nrows; i++) {
        dmf_param p = rows[i];
        p.offset += p.scope == DMF_SCOPE_VEHICLE ? vehicle_base : case_base;
        table[(*n)++] = p;
    }
}

static void build_table(void)
{
    int n = DMF_COUNT(core_params) + dmf_input_nparams;
    for (int k = 0; dmf_aero_models[k]; k++) n += dmf_aero_models[k]->nparams;
    for (int k = 0; dmf_steppers[k]; k++) n += dmf_steppers[k]->nparams;
    table = malloc(sizeof *table * (size_t)n);
    if (!table) abort(); /* a few kB at start-up */
    n = 0;
    add_rows(&n, core_params, DMF_COUNT(core_params), 0, 0);
    add_rows(&n, dmf_input_params, dmf_input_nparams, 0, 0);
    for (int k = 0; dmf_aero_models[k]; k++)
        add_rows(&n, dmf_aero_models[k]->params, dmf_aero_models[k]->nparams,
                 offsetof(dmf_vehicle, aero) + (size_t)k * sizeof(dmf_model_cfg),
                 offsetof(dmf_case, aero_cfg) + (size_t)k * sizeof(dmf_model_cfg));
    for (int k = 0; dmf_steppers[k]; k++)
        add_rows(&n, dmf_steppers[k]->params, dmf_steppers[k]->nparams, 0,
                 offsetof(dmf_case, stepper_cfg) + (size_t)k * sizeof(dmf_model_cfg));
    table_n = n;
    for (int i = 1; i < n; i++) /* a stable insertion sort by scope */
        for (int j = i; j > 0 && table[j - 1].scope > table[j].scope; j--) {
            dmf_param tmp = table[j];
            table[j] = table[j - 1];
            table[j - 1] = tmp;
        }
}

int dmf_param_count(void)
{
    if (!table) build_table();
    return table_n;
}

const dmf_param *dmf_param_at(int i)
{
    if (!table) build_table();
    return i >= 0 && i < table_n ? &table[i] : NULL;
}

const dmf_param *dmf_param_find(const char *name)
{
    for (int i = 0; i < dmf_param_count(); i++)
        if (strcmp(table[i].name, name) == 0) return &table[i];
    return NULL;
}

static int choice_index(const dmf_param *p, const char *name)
{
    for (int i = 0; p->choices[i]; i++)
        if (strcmp(p->choices[i], name) == 0) return i;
    return -1;
}

static void *target_object(const dmf_param *p, dmf_param_target t)
{
    switch (p->scope) {
    case DMF_SCOPE_VEHICLE: return t.vehicle;
    case DMF_SCOPE_CASE: return t.cas;
    case DMF_SCOPE_SETTINGS: return t.settings;
    }
    return NULL;
}

/* Factor from display units to storage units. */
static double to_si(dmf_ptype type) { return type == DMF_P_ANGLE || type == DMF_P_RATE ? M_PI / 180 : 1; }

void dmf_param_describe_range(const dmf_param *p, char *buf, size_t n)
{
    if (p->type == DMF_P_TEXT) {
        snprintf(buf, n, "text of at most %d bytes", DMF_TEXT_MAX - 1);
        return;
    }
    if (p->type == DMF_P_CHOICE) {
        size_t len = (size_t)snprintf(buf, n, "one of:");
        for (int i = 0; p->choices[i] && len < n; i++)
            len += (size_t)snprintf(buf + len, n - len, " %s", p->choices[i]);
        return;
    }
    /* integers in full (1000000000, not 1e+09) */
    const char *bound = p->type == DMF_P_INT ? "%.0f" : "%g";
    char lo[32], hi[32];
    snprintf(lo, sizeof lo, bound, p->lo);
    snprintf(hi, sizeof hi, bound, p->hi);
    snprintf(buf, n, "%s%s %s value <= %s%s%s%s", p->type == DMF_P_AUTO ? "auto, or " : "", lo,
             p->lo_open ? "<" : "<=", hi, p->unit[0] ? " " : "", p->unit,
             p->type == DMF_P_INT ? " (an integer)" : "");
}

/* x in the unit `given` (not empty) into the storage unit of a quantity
 * entered in `unit`: SI, rad for angles, rad/s for rates. */
static const char *si_unit(dmf_ptype type, const char *unit)
{
    return type == DMF_P_ANGLE ? "rad" : type == DMF_P_RATE ? "rad/s" : unit;
}

static int convert_unit(const char *text, double x, const char *given, dmf_ptype type,
                        const char *unit, double *out, char *err, size_t errlen)
{
    const char *si = si_unit(type, unit);
    if (!unit[0]) {
        snprintf(err, errlen, "'%.40s': unit '%.20s' not accepted here (no unit is taken)", text, given);
        return -1;
    }
    if (strcmp(given, unit) == 0 || strcmp(given, si) == 0) { /* no udunits2 needed */
        *out = strcmp(given, unit) == 0 ? x * to_si(type) : x;
        return 0;
    }
    switch (dmf_unit_convert(x, given, si, out)) {
    case DMF_UNIT_OK: return 0;
    case DMF_UNIT_UNKNOWN:
        snprintf(err, errlen, "'%.40s': unknown unit '%.20s'", text, given);
        break;
    case DMF_UNIT_FOREIGN:
        snprintf(err, errlen, "'%.40s': unit '%.20s' not accepted here (use %s)", text, given, unit);
        break;
    case DMF_UNIT_MISMATCH:
        snprintf(err, errlen, "'%.40s': unit '%.20s' cannot be converted to %s", text, given, unit);
        break;
    case DMF_UNIT_NO_DB:
        snprintf(err, errlen, "'%.40s': unit '%.20s' cannot be converted to %s: the udunits2 "
                 "database did not load (UDUNITS2_XML_PATH)", text, given, unit);
        break;
    }
    return -1;
}

int dmf_parse_quantity(const char *text, dmf_ptype type, const char *unit, double *out,
                       char *err, size_t errlen)
{
    char *end;
    if (!text || !*text) {
        snprintf(err, errlen, "empty value: a number%s%s is expected", unit[0] ? " in " : "", unit);
        return -1;
    }
    errno = 0;
    double x = strtod(text, &end);
    if (end == text || memchr(text, 'x', (size_t)(end - text)) || memchr(text, 'X', (size_t)(end - text))) {
        snprintf(err, errlen, "'%.40s' is not a number", text); /* no hexadecimal */
        return -1;
    }
    if (!isfinite(x) || errno == ERANGE) {
        if (errno == ERANGE && isfinite(x) && fabs(x) < 1) x = 0; /* underflow: harmless */
        else {
            snprintf(err, errlen, "'%.40s' is not a finite number", text);
            return -1;
        }
    }
    if (end[0] == ',' && isdigit((unsigned char)end[1])) {
        snprintf(err, errlen, "'%.40s': the decimal separator is a point (%.*s.%.30s)", text,
                 (int)(end - text), text, end + 1);
        return -1;
    }
    while (*end == ' ') end++;
    if (!*end) {
        *out = x * to_si(type);
        return 0;
    }
    return convert_unit(text, x, end, type, unit, out, err, errlen);
}

/* Range-check x (SI) and store it; text is how the user wrote it. */
static int store_checked(const dmf_param *p, char *obj, double x, const char *text,
                         const char *range, char *err, size_t errlen)
{
    double shown = x / to_si(p->type);
    int below = p->lo_open ? !(shown > p->lo) : !(shown >= p->lo);
    if (p->type == DMF_P_INT && shown != floor(shown)) {
        snprintf(err, errlen, "%s: %.40s is not an integer; allowed: %s", p->name, text, range);
        return -1;
    }
    if (below || shown > p->hi) {
        snprintf(err, errlen, "%s: %.40s is out of range; allowed: %s", p->name, text, range);
        return -1;
    }
    if (p->type == DMF_P_INT) *(long *)(obj + p->offset) = (long)shown;
    else *(double *)(obj + p->offset) = x;
    return 0;
}

static int set_text(const dmf_param *p, dmf_param_target t, const char *text, char *err,
                    size_t errlen)
{
    char *obj = target_object(p, t);
    char range[256];
    dmf_param_describe_range(p, range, sizeof range);
    if (p->type == DMF_P_CHOICE) {
        int i = choice_index(p, text);
        if (i >= 0) {
            *(int *)(obj + p->offset) = i;
            return 0;
        }
        snprintf(err, errlen, "%s: '%.40s' is not allowed; %s", p->name, text, range);
        return -1;
    }
    if (p->type == DMF_P_TEXT) {
        if (strlen(text) >= DMF_TEXT_MAX || !*text) {
            snprintf(err, errlen, "%s: %s; allowed: %s", p->name, *text ? "too long" : "empty value", range);
            return -1;
        }
        char why[300];
        if (p->check && p->check(text, why, sizeof why) != 0) {
            snprintf(err, errlen, "%s: %s", p->name, why);
            return -1;
        }
        snprintf(obj + p->offset, DMF_TEXT_MAX, "%s", text);
        return 0;
    }
    if (p->type == DMF_P_AUTO && strcmp(text, "auto") == 0) {
        *(double *)(obj + p->offset) = NAN;
        return 0;
    }
    double x;
    char why[300];
    if (dmf_parse_quantity(text, p->type, p->unit, &x, why, sizeof why) != 0) {
        snprintf(err, errlen, "%s: %s; allowed: %s", p->name, why, range);
        return -1;
    }
    return store_checked(p, obj, x, text, range, err, errlen);
}

/* A number in a unit other than the parameter's own and its SI one (rad
 * and rad/s were always taken, silently). */
static int unit_converted(const dmf_param *p, const char *text)
{
    if (p->type == DMF_P_CHOICE || p->type == DMF_P_TEXT) return 0;
    char *end;
    strtod(text, &end);
    if (end == text) return 0; /* auto */
    while (*end == ' ') end++;
    return *end && strcmp(end, p->unit) != 0 && strcmp(end, si_unit(p->type, p->unit)) != 0;
}

int dmf_param_set_noted(const dmf_param *p, dmf_param_target t, const char *text, char *note,
                        size_t notelen, char *err, size_t errlen)
{
    if (note && notelen) note[0] = '\0';
    if (set_text(p, t, text, err, errlen) != 0) return -1;
    if (note && unit_converted(p, text)) {
        char value[128];
        dmf_param_format(p, t, value, sizeof value);
        snprintf(note, notelen, "%s = %s (from %.60s)", p->name, value, text);
    }
    return 0;
}

int dmf_param_set(const dmf_param *p, dmf_param_target t, const char *text, char *err,
                  size_t errlen)
{
    return dmf_param_set_noted(p, t, text, NULL, 0, err, errlen);
}

int dmf_param_set_si(const dmf_param *p, dmf_param_target t, double si, char *err,
                     size_t errlen)
{
    char *obj = target_object(p, t);
    char range[256], text[64];
    dmf_param_describe_range(p, range, sizeof range);
    snprintf(text, sizeof text, "%.17g", si / to_si(p->type));
    if (p->type == DMF_P_CHOICE || (p->type == DMF_P_AUTO && isnan(si))) {
        snprintf(err, errlen, "%s: a %s is stored as text", p->name,
                 p->type == DMF_P_CHOICE ? "choice" : "auto value");
        return -1;
    }
    if (!isfinite(si)) {
        snprintf(err, errlen, "%s: '%s' is not a finite number; allowed: %s", p->name, text, range);
        return -1;
    }
    return store_checked(p, obj, si, text, range, err, errlen);
}

const char *dmf_param_text(const dmf_param *p, dmf_param_target t)
{
    return p->type == DMF_P_TEXT ? (const char *)target_object(p, t) + p->offset : "";
}

double dmf_param_get_si(const dmf_param *p, dmf_param_target t)
{
    const char *obj = target_object(p, t);
    switch (p->type) {
    case DMF_P_TEXT: return NAN;
    case DMF_P_CHOICE: return *(const int *)(obj + p->offset);
    case DMF_P_INT: return (double)*(const long *)(obj + p->offset);
    default: return *(const double *)(obj + p->offset);
    }
}

double dmf_param_get(const dmf_param *p, dmf_param_target t)
{
    double si = dmf_param_get_si(p, t);
    return p->type == DMF_P_CHOICE || p->type == DMF_P_INT ? si : si / to_si(p->type);
}

void dmf_param_format(const dmf_param *p, dmf_param_target t, char *buf, size_t n)
{
    double x = dmf_param_get(p, t) + 0.0; /* -0 shows as 0 */
    if (p->type == DMF_P_TEXT) snprintf(buf, n, "%s", dmf_param_text(p, t));
    else if (p->type == DMF_P_CHOICE) snprintf(buf, n, "%s", p->choices[(int)x]);
    else if (p->type == DMF_P_AUTO && isnan(x)) snprintf(buf, n, "auto");
    else if (p->type == DMF_P_INT) snprintf(buf, n, "%ld", (long)x);
    else snprintf(buf, n, "%.10g%s%s", x, p->unit[0] ? " " : "", p->unit);
}

void dmf_param_defaults(dmf_scope scope, void *object)
{
    dmf_param_target t = {object, object, object};
    for (int i = 0; i < dmf_param_count(); i++) {
        const dmf_param *p = &table[i];
        if (p->scope != scope) continue;
        char *obj = target_object(p, t);
        if (p->type == DMF_P_TEXT) snprintf(obj + p->offset, DMF_TEXT_MAX, "%s", p->def_text);
        else if (p->type == DMF_P_CHOICE) *(int *)(obj + p->offset) = choice_index(p, p->def_text);
        else if (p->type == DMF_P_INT) *(long *)(obj + p->offset) = (long)p->def;
        else *(double *)(obj + p->offset) = p->def * to_si(p->type);
    }
}
