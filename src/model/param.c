/* param.c - the parameter table and its parsing, formatting and checks. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/aero.h"
#include "dmf/param.h"

static const char *dmf_onoff_name(int i) { return i == 0 ? "off" : i == 1 ? "on" : NULL; }

static const char *drag_model_name(int i) { return i == 0 ? "constant" : i == 1 ? "computed" : NULL; }
static const char *wake_model_name(int i) { return i == 0 ? "prescribed" : i == 1 ? "free" : NULL; }
static const char *wake_start_name(int i) { return i == 0 ? "prerolled" : i == 1 ? "impulsive" : NULL; }
static const char *suction_name(int i)
{
    static const char *const names[] = {"kp", "full", "none"};
    return i >= 0 && i < 3 ? names[i] : NULL;
}

static const char *coupling_name(int i) { return i == 0 ? "explicit" : i == 1 ? "partitioned" : NULL; }

static const char *motion_name(int i) { return i == 0 ? "free" : i == 1 ? "captive" : NULL; }

static const char *default_gnuplot(int i) { return i == 0 ? "gnuplot" : NULL; }

static const char *dmf_plot_term_name(int i)
{
    /* The plot layer's list (dmf/plot.h), declared here to keep this file's
     * includes as they are. */
    extern const char *const dmf_plot_terms[];
    for (int k = 0; dmf_plot_terms[k]; k++)
        if (k == i) return dmf_plot_terms[k];
    return NULL;
}

#define V(field) DMF_SCOPE_VEHICLE, offsetof(dmf_vehicle, field)
#define C(field) DMF_SCOPE_CASE, offsetof(dmf_case, field)
#define S(field) DMF_SCOPE_SETTINGS, offsetof(dmf_settings, field)
#define BIG 1e12
#define ND(i) offsetof(dmf_vehicle, nd) + (i) * sizeof(double)
#define DIM(i) offsetof(dmf_vehicle, dim) + (i) * sizeof(double)

const dmf_param dmf_params[] = {
    /* vehicle: mass and geometry */
    {"m", V(m), DMF_P_REAL, "kg", 1, 0, 1e9, 1, NULL, "mass"},
    {"Ix", V(Ix), DMF_P_REAL, "kg m^2", 1, 0, BIG, 1, NULL, "moment of inertia about X body"},
    {"Iy", V(Iy), DMF_P_REAL, "kg m^2", 1, 0, BIG, 1, NULL, "moment of inertia about Y body"},
    {"Iz", V(Iz), DMF_P_REAL, "kg m^2", 1, 0, BIG, 1, NULL, "moment of inertia about Z body"},
    {"Ixz", V(Ixz), DMF_P_REAL, "kg m^2", 0, -BIG, BIG, 0, NULL,
     "product of inertia, integral of x z dm (same in body and FM axes)"},
    {"S", V(S), DMF_P_REAL, "m^2", 1, 0, 1e6, 1, NULL, "wing reference area"},
    {"b", V(b), DMF_P_REAL, "m", 1, 0, 1e4, 1, NULL, "wing span"},
    {"c", V(c), DMF_P_REAL, "m", 1, 0, 1e4, 1, NULL, "wing mean chord"},
    /* vehicle: option-1 reference condition */
    {"u0", V(u0), DMF_P_REAL, "m/s", 10, 0, 1e4, 1, NULL,
     "option 1: reference airspeed (forward, along -X body)"},
    {"theta0", V(theta0), DMF_P_ANGLE, "deg", 0, -89, 89, 0, NULL,
     "option 1: reference pitch of the stability axes"},
    {"rho", V(rho), DMF_P_REAL, "kg/m^3", 1.225, 0, 100, 1, NULL,
     "air density (reference condition and coefficients)"},
    {"CDconst", V(CDconst), DMF_P_REAL, "", 0, 0, 10, 0, NULL,
     "option 1: extra constant drag coefficient opposite the airspeed (seed section 4.4)"},
#define DMF_P_ND(dim, nd, scale, unit) \
    {#nd, DMF_SCOPE_VEHICLE, ND(DMF_D_##dim), DMF_P_REAL, "", 0, -BIG, BIG, 0, NULL, \
     "option 1: non-dimensional derivative (FM axes)"},
    DMF_DERIVATIVES(DMF_P_ND)
#undef DMF_P_ND
#define DMF_P_DIM(dim, nd, scale, unit) \
    {#dim, DMF_SCOPE_VEHICLE, DIM(DMF_D_##dim), DMF_P_AUTO, unit, NAN, -BIG, BIG, 0, NULL, \
     "option 1: dimensional derivative; auto = computed from " #nd},
    DMF_DERIVATIVES(DMF_P_DIM)
#undef DMF_P_DIM
    /* vehicle: option 2 (aero uvlm), seed table 2.1 and section 4.2 */
    {"wing.nx", V(wing_nx), DMF_P_INT, "", 4, 1, 64, 0, NULL, "option 2: chordwise vortex rings"},
    {"wing.ny", V(wing_ny), DMF_P_INT, "", 20, 1, 400, 0, NULL, "option 2: spanwise vortex rings"},
    {"wing.dist", V(wing_dist), DMF_P_REAL, "m", 0.008, -100, 100, 0, NULL,
     "option 2: wing quarter chord aft of the CG (table 2.1 dw)"},
    {"wing.incidence", V(wing_incidence), DMF_P_ANGLE, "deg", 0, -30, 30, 0, NULL,
     "option 2: wing installation angle alpha_wI"},
    {"tail.S", V(tail_S), DMF_P_REAL, "m^2", 0.07, 0, 1e6, 0, NULL, "option 2: tail area (0: no tail)"},
    {"tail.dist", V(tail_dist), DMF_P_REAL, "m", 1.033, -1000, 1000, 0, NULL,
     "option 2: tail quarter chord aft of the CG (table 2.1 dt)"},
    {"tail.incidence", V(tail_incidence), DMF_P_ANGLE, "deg", -1, -30, 30, 0, NULL,
     "option 2: tail installation angle alpha_tI"},
    {"tail.CLa", V(tail_CLa), DMF_P_REAL, "1/rad", 4.8869, 0, 20, 0, NULL,
     "option 2: tail lift slope (default: lifting line 2 pi AR / (AR + 2) for AR 7)"},
    {"drag.model", V(drag_model), DMF_P_CHOICE, "", 0, 0, 0, 0, drag_model_name,
     "option 2: constant (CD0 + CDi imposed) or computed (CD0 + the wing's induced drag)"},
    {"drag.CD0", V(CD0), DMF_P_REAL, "", 0.01, 0, 10, 0, NULL, "option 2: parasite drag coefficient"},
    {"drag.CDi", V(CDi), DMF_P_REAL, "", 0.0035, 0, 10, 0, NULL,
     "option 2: imposed induced drag coefficient (drag.model constant)"},
    /* case */
    {"aero", C(aero), DMF_P_CHOICE, "", 0, 0, 0, 0, dmf_aero_name, "aerodynamic model"},
    {"stepper", C(stepper), DMF_P_CHOICE, "", 1, 0, 0, 0, dmf_stepper_name, "time integrator"},
    {"motion", C(captive), DMF_P_CHOICE, "", 0, 0, 0, 0, motion_name,
     "free: integrate the 6-DOF motion; captive: keep the initial velocity and attitude "
     "(the loads are computed and recorded, not integrated)"},
    {"dt", C(dt), DMF_P_REAL, "s", 0.001, 0, 10, 1, NULL, "time step"},
    {"tend", C(tend), DMF_P_REAL, "s", 10, 0, 1e8, 0, NULL, "end time of `run` without a TIME"},
    {"g", C(g), DMF_P_REAL, "m/s^2", 9.81, 0, 1000, 0, NULL, "gravity, along -Z inertial"},
    {"init.x", C(x), DMF_P_REAL, "m", 0, -1e9, 1e9, 0, NULL, "initial CG position, X inertial"},
    {"init.y", C(y), DMF_P_REAL, "m", 0, -1e9, 1e9, 0, NULL, "initial CG position, Y inertial"},
    {"init.z", C(z), DMF_P_REAL, "m", 0, -1e9, 1e9, 0, NULL, "initial CG position, Z inertial (up)"},
    {"init.uI", C(uI), DMF_P_REAL, "m/s", 0, -1e5, 1e5, 0, NULL, "initial velocity, X inertial"},
    {"init.vI", C(vI), DMF_P_REAL, "m/s", 0, -1e5, 1e5, 0, NULL, "initial velocity, Y inertial"},
    {"init.wI", C(wI), DMF_P_REAL, "m/s", 0, -1e5, 1e5, 0, NULL, "initial velocity, Z inertial"},
    {"init.p", C(p), DMF_P_RATE, "deg/s", 0, -1e6, 1e6, 0, NULL, "initial roll rate, X body"},
    {"init.q", C(q), DMF_P_RATE, "deg/s", 0, -1e6, 1e6, 0, NULL, "initial pitch rate, Y body"},
    {"init.r", C(r), DMF_P_RATE, "deg/s", 0, -1e6, 1e6, 0, NULL, "initial yaw rate, Z body"},
    {"init.phi", C(phi), DMF_P_ANGLE, "deg", 0, -180, 180, 0, NULL, "initial bank angle (3-2-1)"},
    {"init.theta", C(theta), DMF_P_ANGLE, "deg", 0, -90, 90, 0, NULL,
     "initial pitch angle (3-2-1), nose up positive"},
    {"init.psi", C(psi), DMF_P_ANGLE, "deg", 0, -180, 180, 0, NULL, "initial heading (3-2-1)"},
    /* case: option 2 wing motion and solver */
    {"flap.h0", C(flap_h0), DMF_P_REAL, "m", 0, 0, 100, 0, NULL, "option 2: heave amplitude h0"},
    {"flap.f", C(flap_f), DMF_P_REAL, "Hz", 0, 0, 1000, 0, NULL,
     "option 2: heave and pitch frequency f (w = 2 pi f; the seed's k = w c / U)"},
    {"flap.thetaM", C(flap_thetaM), DMF_P_ANGLE, "deg", 0, -45, 45, 0, NULL, "option 2: mean pitch ThetaM"},
    {"flap.theta0", C(flap_theta0), DMF_P_ANGLE, "deg", 0, 0, 45, 0, NULL, "option 2: pitch amplitude Theta0"},
    {"flap.phase", C(flap_phase), DMF_P_ANGLE, "deg", 0, -360, 360, 0, NULL,
     "option 2: phase Phi of the pitch ahead of the heave"},
    {"flap.pivot", C(flap_pivot), DMF_P_REAL, "", 0.25, 0, 1, 0, NULL,
     "option 2: pitch axis, chord fraction from the leading edge"},
    {"uvlm.wake", C(uvlm_wake), DMF_P_CHOICE, "", 0, 0, 0, 0, wake_model_name,
     "option 2: prescribed (wake stays where shed: the seed) or free (roll-up)"},
    {"uvlm.start", C(uvlm_start), DMF_P_CHOICE, "", 0, 0, 0, 0, wake_start_name,
     "option 2: prerolled (a wake of steady flight at t = 0: the seed) or impulsive"},
    {"uvlm.nc", C(uvlm_nc), DMF_P_REAL, "", 4, 0, 1000, 1, NULL,
     "option 2: wake length in chords, rows = round(nc c / (U dt)) (eq. 2.31)"},
    {"uvlm.rows", C(uvlm_rows), DMF_P_INT, "", 0, 0, 100000, 0, NULL,
     "option 2: wake rows kept; 0: from uvlm.nc"},
    {"uvlm.suction", C(uvlm_suction), DMF_P_CHOICE, "", 0, 0, 0, 0, suction_name,
     "option 2: in-plane force: kp (Katz-Plotkin induced drag, the seed), full (leading-edge "
     "suction: a heaving plate makes thrust), none"},
    {"uvlm.farwake", C(uvlm_farwake), DMF_P_CHOICE, "", 1, 0, 0, 0, dmf_onoff_name,
     "option 2: the wake beyond the kept rows continues to infinity (off: truncated, as the seed)"},
    {"uvlm.massratio", C(uvlm_massratio), DMF_P_REAL, "", 0.2, 0, 100, 1, NULL,
     "option 2: largest added mass of the wing (rho pi c^2 b / 4) over the vehicle's mass "
     "that aero uvlm accepts; its explicit coupling diverges above about 0.28"},
    {"uvlm.coupling", C(uvlm_coupling), DMF_P_CHOICE, "", 0, 0, 0, 0, coupling_name,
     "option 2: explicit (loads handed over once per step, the seed) or partitioned (the "
     "wing's heave added mass moved to the body's side: stable for light vehicles)"},
    /* session settings */
    {"store.runs", S(store_runs), DMF_P_CHOICE, "", 1, 0, 0, 0, dmf_onoff_name,
     "store every run in the database"},
    {"store.every", S(store_every), DMF_P_INT, "", 1, 0, 1e9, 0, NULL,
     "keep every N-th step of a run (and the last) in memory and in the database; 0: none"},
    {"plot.term", S(plot_term), DMF_P_CHOICE, "", 0, 0, 0, 0, dmf_plot_term_name,
     "gnuplot terminal; auto: a window if there is a display, else text sized to the terminal"},
    {"plot.logx", S(plot_logx), DMF_P_CHOICE, "", 0, 0, 0, 0, dmf_onoff_name, "logarithmic x axis"},
    {"plot.logy", S(plot_logy), DMF_P_CHOICE, "", 0, 0, 0, 0, dmf_onoff_name, "logarithmic y axis"},
    {"plot.width", S(plot_width), DMF_P_INT, "px", 800, 50, 20000, 0, NULL,
     "width of png, svg and pdf plots (pdf: 100 px to the inch)"},
    {"plot.height", S(plot_height), DMF_P_INT, "px", 600, 50, 20000, 0, NULL,
     "height of png, svg and pdf plots"},
    {"plot.gnuplot", S(gnuplot), DMF_P_TEXT, "", 0, 0, 0, 0, default_gnuplot,
     "the gnuplot program: a name on PATH or a path"},
};
const int dmf_nparams = (int)(sizeof dmf_params / sizeof dmf_params[0]);

const dmf_param *dmf_param_find(const char *name)
{
    for (int i = 0; i < dmf_nparams; i++)
        if (strcmp(dmf_params[i].name, name) == 0) return &dmf_params[i];
    return NULL;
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
        for (int i = 0; p->choice(i) && len < n; i++)
            len += (size_t)snprintf(buf + len, n - len, " %s", p->choice(i));
        return;
    }
    const char *unit = p->unit[0] ? p->unit : "";
    snprintf(buf, n, "%s%g %s value <= %g%s%s%s", p->type == DMF_P_AUTO ? "auto, or " : "",
             p->lo, p->lo_open ? "<" : "<=", p->hi, unit[0] ? " " : "", unit,
             p->type == DMF_P_INT ? " (an integer)" : "");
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
    while (*end == ' ') end++;
    double factor = to_si(type);
    if (*end) {
        int angle = type == DMF_P_ANGLE, rate = type == DMF_P_RATE;
        if ((angle && strcmp(end, "rad") == 0) || (rate && strcmp(end, "rad/s") == 0))
            factor = 1;
        else if (strcmp(end, unit) != 0 || !unit[0]) {
            snprintf(err, errlen, "'%.40s': unit '%.20s' not accepted here (%s%s%s)", text, end,
                     unit[0] ? "use " : "no unit is taken", unit,
                     angle ? " or rad" : rate ? " or rad/s" : "");
            return -1;
        }
    }
    *out = x * factor;
    return 0;
}

/* Range-check x (SI) and store it; text is how the user wrote it. */
static int store_checked(const dmf_param *p, char *obj, double x, const char *text,
                         const char *range, char *err, size_t errlen)
{
    double shown = x / to_si(p->type);
    int below = p->lo_open ? !(shown > p->lo) : !(shown >= p->lo);
    if (below || shown > p->hi || (p->type == DMF_P_INT && shown != floor(shown))) {
        snprintf(err, errlen, "%s: %.40s is out of range; allowed: %s", p->name, text, range);
        return -1;
    }
    if (p->type == DMF_P_INT) *(long *)(obj + p->offset) = (long)shown;
    else *(double *)(obj + p->offset) = x;
    return 0;
}

int dmf_param_set(const dmf_param *p, dmf_param_target t, const char *text, char *err,
                  size_t errlen)
{
    char *obj = target_object(p, t);
    char range[256];
    dmf_param_describe_range(p, range, sizeof range);
    if (p->type == DMF_P_CHOICE) {
        for (int i = 0; p->choice(i); i++)
            if (strcmp(p->choice(i), text) == 0) {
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
        snprintf(obj + p->offset, DMF_TEXT_MAX, "%s", text);
        return 0;
    }
    if (p->type == DMF_P_AUTO && strcmp(text, "auto") == 0) {
        *(double *)(obj + p->offset) = NAN;
        return 0;
    }
    double x;
    char why[200];
    if (dmf_parse_quantity(text, p->type, p->unit, &x, why, sizeof why) != 0) {
        snprintf(err, errlen, "%s: %s; allowed: %s", p->name, why, range);
        return -1;
    }
    return store_checked(p, obj, x, text, range, err, errlen);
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
    else if (p->type == DMF_P_CHOICE) snprintf(buf, n, "%s", p->choice((int)x));
    else if (p->type == DMF_P_AUTO && isnan(x)) snprintf(buf, n, "auto");
    else if (p->type == DMF_P_INT) snprintf(buf, n, "%ld", (long)x);
    else snprintf(buf, n, "%.10g%s%s", x, p->unit[0] ? " " : "", p->unit);
}

void dmf_param_defaults(dmf_scope scope, void *object)
{
    dmf_param_target t = {object, object, object};
    for (int i = 0; i < dmf_nparams; i++) {
        const dmf_param *p = &dmf_params[i];
        if (p->scope != scope) continue;
        char *obj = target_object(p, t);
        if (p->type == DMF_P_TEXT) snprintf(obj + p->offset, DMF_TEXT_MAX, "%s", p->choice(0));
        else if (p->type == DMF_P_CHOICE) *(int *)(obj + p->offset) = (int)p->def;
        else if (p->type == DMF_P_INT) *(long *)(obj + p->offset) = (long)p->def;
        else *(double *)(obj + p->offset) = p->def * to_si(p->type);
    }
}
