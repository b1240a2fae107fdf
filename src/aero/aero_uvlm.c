/* aero_uvlm.c - option 2: the unsteady vortex-lattice wing (uvlm.c) with
 * prescribed heave and pitch, plus a linear tail and a drag model
 * (seed section 4.2), as one aerodynamic model of the 6-DOF vehicle.
 *
 * Wing axes are parallel to the body axes (X aft, Z up); the wing's
 * quarter chord sits wing.dist aft of the CG, the tail's tail.dist aft.
 * The wing's origin moves at v_B + w x r_w; the air moves with the wind of
 * the inputs (none: at rest), which the solver takes at each collocation
 * point and the drag and the tail at the CG and the tail.  The tail lifts at its local angle of attack
 * (body angle of attack, tail.incidence, and the pitch rate's w x r_t; the
 * wing's downwash at the tail is neglected, as the seed does).  Drag:
 * `constant` replaces the wing's own drag by (CD0 + CDi) q S along the
 * airspeed; `computed` keeps the wing's induced drag and adds CD0 q S. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/aero.h"
#include "dmf/uvlm.h"
#include "dmf/uvlm_tree.h"
#include "dmf/wing.h"

typedef enum { DRAG_CONSTANT, DRAG_COMPUTED } drag_kind;
static const char *const drag_model_names[] = {[DRAG_CONSTANT] = "constant",
                                               [DRAG_COMPUTED] = "computed", NULL};
typedef enum { COUPLING_EXPLICIT, COUPLING_PARTITIONED } coupling_scheme;
static const char *const coupling_names[] = {[COUPLING_EXPLICIT] = "explicit",
                                             [COUPLING_PARTITIONED] = "partitioned", NULL};
static const char *const wake_names[] = {[DMF_UVLM_WAKE_PRESCRIBED] = "prescribed",
                                         [DMF_UVLM_WAKE_FREE] = "free", NULL};
static const char *const start_names[] = {[DMF_UVLM_START_PREROLLED] = "prerolled",
                                          [DMF_UVLM_START_IMPULSIVE] = "impulsive", NULL};
static const char *const symmetry_names[] = {"off", "auto", NULL}; /* cfg.symmetry 0, 1 */
static const char *const precision_names[] = {"double", "mixed", NULL}; /* DMF_UVLM_PRECISION_* */
static const char *const suction_names[] = {[DMF_UVLM_SUCTION_KP] = "kp",
                                            [DMF_UVLM_SUCTION_FULL] = "full",
                                            [DMF_UVLM_SUCTION_NONE] = "none", NULL};

/* The model's part of a vehicle: the wing, the tail, the drag model. */
typedef struct {
    dmf_wing_geometry wing;
    double tail_S;             /* tail area, m^2 */
    double tail_dist;          /* tail quarter chord aft of the CG, m (table 2.1 dt) */
    double tail_incidence;     /* rad (alpha_tI) */
    double tail_CLa;           /* tail lift slope, 1/rad */
    int drag;                  /* drag_kind */
    double CD0, CDi;           /* parasite and imposed induced drag coefficients */
} uvlm_vehicle_config;
DMF_MODEL_CFG_FITS(uvlm_vehicle_config);

/* Its part of a case: the wing's motion and the solver. */
typedef struct {
    dmf_wing_kinematics flap;
    int wake;                  /* dmf_uvlm_wake_model */
    int start;                 /* dmf_uvlm_start */
    double nc;                 /* wake length in chords (eq. 2.31) */
    long rows;                 /* wake rows kept; 0: from nc */
    int suction;               /* dmf_uvlm_suction */
    int farwake;               /* 1: the dropped wake continues to infinity */
    double tree_tol;           /* free wake: the tree code's relative error; 0: direct sum */
    long tree_points;          /* free wake: the tree code from this many lattice points on */
    double massratio;          /* largest wing added mass / vehicle mass allowed (explicit) */
    int coupling;              /* coupling_scheme */
    double settle;             /* s: a flapping input's change reaches the wing in this time */
    int symmetry;              /* 1 (auto): the half span while the flight is symmetric */
    int precision;             /* DMF_UVLM_PRECISION_*: the Biot-Savart terms' */
    int wake_precision;        /* and the free wake's velocities' */
} uvlm_case_config;
DMF_MODEL_CFG_FITS(uvlm_case_config);

#define VREAL(name, field, unit, def, lo, hi, lo_open, help) \
    DMF_PARAM_REAL(name, DMF_SCOPE_VEHICLE, uvlm_vehicle_config, field, unit, def, lo, hi, lo_open, help)
#define CREAL(name, field, unit, def, lo, hi, lo_open, help) \
    DMF_PARAM_REAL(name, DMF_SCOPE_CASE, uvlm_case_config, field, unit, def, lo, hi, lo_open, help)
#define CCHOICE(name, field, names, def, help) \
    DMF_PARAM_CHOICE(name, DMF_SCOPE_CASE, uvlm_case_config, field, names, def, help)

/* Seed table 2.1 and section 4.2. */
static const dmf_param uvlm_params[] = {
    DMF_WING_GEOMETRY_PARAMS("wing.", uvlm_vehicle_config, wing),
    VREAL("tail.S", tail_S, "m^2", 0.07, 0, 1e6, 0, "option 2: tail area (0: no tail)"),
    VREAL("tail.dist", tail_dist, "m", 1.033, -1000, 1000, 0,
          "option 2: tail quarter chord aft of the CG (table 2.1 dt)"),
    DMF_PARAM_ANGLE("tail.incidence", DMF_SCOPE_VEHICLE, uvlm_vehicle_config, tail_incidence, -1,
                    -30, 30, "option 2: tail installation angle alpha_tI"),
    VREAL("tail.CLa", tail_CLa, "1/rad", 4.8869, 0, 20, 0,
          "option 2: tail lift slope (default: lifting line 2 pi AR / (AR + 2) for AR 7)"),
    DMF_PARAM_CHOICE("drag.model", DMF_SCOPE_VEHICLE, uvlm_vehicle_config, drag, drag_model_names,
                     "constant",
                     "option 2: constant (CD0 + CDi imposed) or computed (CD0 + the wing's induced drag)"),
    VREAL("drag.CD0", CD0, "", 0.01, 0, 10, 0, "option 2: parasite drag coefficient"),
    VREAL("drag.CDi", CDi, "", 0.0035, 0, 10, 0,
          "option 2: imposed induced drag coefficient (drag.model constant)"),
    DMF_WING_KINEMATICS_PARAMS("flap.", uvlm_case_config, flap),
    CCHOICE("uvlm.wake", wake, wake_names, "prescribed",
            "option 2: prescribed (wake stays where shed: the seed) or free (roll-up)"),
    CREAL("uvlm.tree_tol", tree_tol, "", 1e-4, 0, 0.1, 0,
          "option 2, free wake: relative error of the tree code (Barnes-Hut, multipoles of the "
          "vortex segments) for the wake's velocities, against the rms velocity; 0: the exact "
          "direct sum, which is also used on lattices smaller than uvlm.tree_points"),
    DMF_PARAM_INT("uvlm.tree_points", DMF_SCOPE_CASE, uvlm_case_config, tree_points, "",
                  DMF_UVLM_TREE_MIN_POINTS, 0, 100000000,
                  "option 2, free wake: the tree code from a lattice of this many points on "
                  "((wing.nx + wake rows + 3) (wing.ny + 1)); below, the exact direct sum, which is "
                  "the faster there (the default: this machine's crossover; 0: always the tree)"),
    CCHOICE("uvlm.start", start, start_names, "prerolled",
            "option 2: prerolled (a wake of steady flight at t = 0: the seed) or impulsive"),
    CREAL("uvlm.nc", nc, "", 4, 0, 1000, 1,
          "option 2: wake length in chords, rows = round(nc c / (U dt)) (eq. 2.31)"),
    DMF_PARAM_INT("uvlm.rows", DMF_SCOPE_CASE, uvlm_case_config, rows, "", 0, 0, 100000,
                  "option 2: wake rows kept; 0: from uvlm.nc"),
    CCHOICE("uvlm.suction", suction, suction_names, "kp",
            "option 2: in-plane force: kp (Katz-Plotkin induced drag, the seed), full (leading-edge "
            "suction: a heaving plate makes thrust), none"),
    CCHOICE("uvlm.farwake", farwake, dmf_onoff_names, "on",
            "option 2: the wake beyond the kept rows continues to infinity (off: truncated, as the seed)"),
    CREAL("uvlm.massratio", massratio, "", 0.2, 0, 100, 1,
          "option 2: largest added mass of the wing (rho pi c^2 b / 4) over the vehicle's mass "
          "that aero uvlm accepts; its explicit coupling diverges above about 0.28"),
    CREAL("flap.settle", settle, "s", 0.1, 0, 100, 0,
          "option 2: the time a change of a flapping input (input flap.*) takes to reach the wing: "
          "a critically damped response, 99 % after it, so that a step of flap.f or flap.h0 "
          "moves the wing smoothly (0: at once; a step then jumps the wing's velocity)"),
    CCHOICE("uvlm.symmetry", symmetry, symmetry_names, "auto",
            "option 2: auto (solve half the span with its mirror image while the flight is "
            "symmetric: no sideslip, roll or yaw rate, a symmetric wind; the same loads to "
            "round-off at half the cost) or off (always the full span)"),
    CCHOICE("uvlm.precision", precision, precision_names, "mixed",
            "option 2: the Biot-Savart terms in double or mixed precision (single-precision "
            "terms summed in double: about twice as fast, the error in the man page)"),
    CCHOICE("uvlm.wake_precision", wake_precision, precision_names, "mixed",
            "option 2, free wake: the wake's velocities (its roll-up) from its direct sum in double "
            "or mixed precision (1.6 times as fast, within 1e-5 of the rms velocity; the tree "
            "code's sums are in double)"),
    CCHOICE("uvlm.coupling", coupling, coupling_names, "explicit",
            "option 2: explicit (loads handed over once per step, the seed) or partitioned (the "
            "wing's heave added mass moved to the body's side: stable for light vehicles)"),
};

enum { OUT_CLW, OUT_CDW, OUT_CMW, OUT_WAKE, OUT_HEAVE, OUT_PITCH, OUT_GTE };
static const dmf_var uvlm_outputs[] = {
    [OUT_CLW] = {"CLw", "", "wing", "wing lift coefficient (vortex-lattice model)", 0},
    [OUT_CDW] = {"CDw", "", "wing", "wing induced-drag coefficient (vortex-lattice model)", 0},
    [OUT_CMW] = {"CMw", "", "wing", "wing pitching-moment coefficient about its quarter chord", 0},
    [OUT_WAKE] = {"wake", "", "-", "wake rows behind the wing", 0},
    [OUT_HEAVE] = {"heave", "m", "wing", "wing heave h(t) relative to the body", 0},
    [OUT_PITCH] = {"wpitch", "deg", "wing", "wing pitch Theta(t) relative to the body", 1},
    [OUT_GTE] = {"GammaTE", "m^2/s", "wing", "trailing-edge circulation at mid-span", 0},
};
DMF_AERO_OUTPUTS_MATCH(uvlm, uvlm_outputs);

typedef struct {
    dmf_uvlm *wing;
    vec3 r_wing, r_tail;        /* body axes, from the CG, m */
    double rho, S;
    double tail_S, tail_CLa, tail_incidence;
    int drag_model;
    int suction_discarded;      /* suction full, but the constant drag replaces it */
    double CD0, CDi;
    /* Partitioned coupling: the wing's added mass in heave, moved to the
     * body's side of the equation (see uvlm_partition). */
    int partitioned;
    double mass, added, g;
    double wn_prev2, wn_prev, wn_now;      /* committed normal velocity of the wing, m/s */
    double t_prev, t_now;
    int committed;                         /* steps committed (history depth) */
    /* The wind at the collocation points: their positions (W axes) and
     * the air's velocity there, 3 n values each (n = nx ny). */
    int npoints;
    double *points, *wind;
    /* The flapping parameters as inputs: their committed values and rates
     * (f Hz, h0 m, Theta0, ThetaM, Phi rad) and phase psi at t_now, the
     * critically damped response's rate (1/s, 0: at once), the incidence. */
    double flap_y[5], flap_yd[5], flap_psi, flap_a, incidence;
    char err[256];
} uvlm_model;

static dmf_uvlm_motion wing_motion(const uvlm_model *m, const double *U, vec3 *v_B, vec3 *w_B)
{
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    *v_B = m3_mul_v(&R, dmf_state_vel(U));
    *w_B = dmf_state_omega(U);
    vec3 v = v3_add(*v_B, v3_cross(*w_B, m->r_wing));
    dmf_uvlm_motion mo = {{v.x, v.y, v.z}, {w_B->x, w_B->y, w_B->z}, NULL};
    return mo;
}

static void *uvlm_create(const dmf_aero_setup *su, char *err, size_t n)
{
    const uvlm_vehicle_config *vc = su->vehicle_cfg;
    const uvlm_case_config *cc = su->case_cfg;
    const dmf_airframe *v = &su->air;
    uvlm_model *m = calloc(1, sizeof *m);
    if (!m) {
        snprintf(err, n, "aero uvlm: out of memory");
        return NULL;
    }
    dmf_uvlm_config cfg;
    dmf_uvlm_defaults(&cfg);
    cfg.b = v->b;
    cfg.c = v->c;
    cfg.nx = (int)vc->wing.nx;
    cfg.ny = (int)vc->wing.ny;
    cfg.spacing = (dmf_uvlm_spacing)vc->wing.spacing;
    cfg.rho = v->rho;
    cfg.dt = su->dt;
    cfg.t0 = 0;
    cfg.wake_rows = (int)cc->rows;
    cfg.nc = cc->nc;
    cfg.far_wake = cc->farwake;
    cfg.wake = (dmf_uvlm_wake_model)cc->wake;
    cfg.tree_tol = cc->tree_tol;
    cfg.tree_min_points = (int)cc->tree_points;
    cfg.start = (dmf_uvlm_start)cc->start;
    cfg.suction = (dmf_uvlm_suction)cc->suction;
    cfg.symmetry = cc->symmetry;
    cfg.precision = cc->precision;
    cfg.wake_precision = cc->wake_precision;
    cfg.kin.h0 = cc->flap.h0;
    cfg.kin.f = cc->flap.f;
    cfg.kin.theta_m = cc->flap.thetaM + vc->wing.incidence;
    cfg.kin.theta0 = cc->flap.theta0;
    cfg.kin.phi = cc->flap.phase;
    cfg.kin.pivot = cc->flap.pivot;
    cfg.progress = su->progress;
    /* The dGamma/dt loads carry the wing's added mass, about that of a flat
     * plate in heave, rho pi c^2 b / 4.  Handed over explicitly once per
     * step, they make the coupled motion diverge within tens of steps, at
     * any dt, once that mass is about 0.28 of the vehicle's (measured with
     * ab2; see dymoflaps(1)).  Refuse before it happens. */
    double added = v->rho * M_PI * v->c * v->c * v->b / 4;
    m->partitioned = cc->coupling == COUPLING_PARTITIONED;
    m->mass = v->m;
    m->added = added;
    m->g = su->g;
    if (!su->captive && !m->partitioned && added > cc->massratio * v->m) {
        snprintf(err, n, "aero uvlm: the wing's added mass rho pi c^2 b / 4 = %.3g kg is %.2f of the "
                 "vehicle's %.3g kg, above uvlm.massratio = %g: the explicit coupling would "
                 "diverge (set uvlm.coupling partitioned, or a heavier vehicle)", added,
                 added / v->m, v->m, cc->massratio);
        free(m);
        return NULL;
    }
    m->r_wing = v3(vc->wing.dist, 0, 0);
    m->r_tail = v3(vc->tail_dist, 0, 0);
    m->rho = v->rho;
    m->S = v->S;
    m->tail_S = vc->tail_S;
    m->tail_CLa = vc->tail_CLa;
    m->tail_incidence = vc->tail_incidence;
    m->drag_model = vc->drag;
    m->suction_discarded = vc->drag == DRAG_CONSTANT && cc->suction == DMF_UVLM_SUCTION_FULL;
    /* 1 - (1 + a t) e^(-a t) = 0.99 at t = settle */
    m->flap_a = cc->settle > 0 ? 6.6383520679 / cc->settle : 0;
    m->incidence = vc->wing.incidence;
    const double flap0[5] = {cc->flap.f, cc->flap.h0, cc->flap.theta0, cc->flap.thetaM, cc->flap.phase};
    memcpy(m->flap_y, flap0, sizeof flap0);
    m->CD0 = vc->CD0;
    m->CDi = vc->CDi;
    vec3 vB, wB;
    dmf_uvlm_motion m0 = wing_motion(m, su->U0, &vB, &wB);
    char why[256];
    if (!(m->wing = dmf_uvlm_create(&cfg, &m0, why, sizeof why))) {
        snprintf(err, n, "aero uvlm: %s", why);
        free(m);
        return NULL;
    }
    m->wn_now = m->wn_prev = m->wn_prev2 = m0.v[2];
    m->npoints = cfg.nx * cfg.ny;
    m->points = malloc(sizeof(double) * 6 * (size_t)m->npoints);
    if (!m->points) {
        snprintf(err, n, "aero uvlm: out of memory");
        dmf_uvlm_destroy(m->wing);
        free(m);
        return NULL;
    }
    m->wind = m->points + 3 * m->npoints;
    return m;
}

/* Unit vector normal to v in the body XZ plane, towards +Z ("up"). */
static vec3 lift_direction(vec3 v)
{
    vec3 e = v3(-v.z, 0, v.x);
    double n = v3_norm(e);
    if (n == 0) return v3(0, 0, 1);
    e = v3_scale(e, 1 / n);
    return e.z < 0 ? v3_scale(e, -1) : e;
}

/* The dGamma/dt loads hold about -m_a dw/dt with m_a = rho pi c^2 b / 4,
 * but with the acceleration of the step before (a backward difference):
 * handed over explicitly, that lag makes the motion diverge once m_a is a
 * fair part of m.  Partitioned: add m_a times that lagged acceleration
 * back to the normal force and solve (m + m_a) w' = F_z + m_a w'_lag + m
 * (g_z - c_z) instead of m w' = F_z + m (g_z - c_z), c = w x v; the force
 * handed to the rigid body is what gives that w'.  Steady flight is
 * unchanged; the heave added mass is treated implicitly. */
static double uvlm_partition(const uvlm_model *m, double t, double wn, double Fz, double gz, double cz,
                             double sigma)
{
    /* The same second-order backward difference the solver takes of Gamma
     * (first order on the first step), at t or at the committed time. */
    double w0, w1, w2, h;
    int k = m->committed;
    if (t > m->t_now) { w0 = wn; w1 = m->wn_now; w2 = m->wn_prev; h = t - m->t_now; k++; }
    else { w0 = m->wn_now; w1 = m->wn_prev; w2 = m->wn_prev2; h = m->t_now - m->t_prev; }
    double wdot_lag = k >= 2 ? (3 * w0 - 4 * w1 + w2) / (2 * h) : k == 1 ? (w0 - w1) / h : 0;
    double added = m->added * sigma; /* the local density's */
    return m->mass * (Fz + added * (wdot_lag - gz + cz)) / (m->mass + added);
}

/* The air's velocity, body axes, at body point r (from the CG). */
static vec3 wind_B(const dmf_inputs *in, double t, const double *U, const mat3 *R, vec3 r)
{
    vec3 r_I = v3_add(dmf_state_pos(U), m3_tmul_v(R, r));
    return m3_mul_v(R, dmf_wind_at(in, t, r_I));
}

/* wind_B when the flight has a wind (mo->wind set), else zero at no cost. */
static vec3 wind_if(const dmf_uvlm_motion *mo, const dmf_inputs *in, double t, const double *U,
                    const mat3 *R, vec3 r)
{
    return mo->wind ? wind_B(in, t, U, R, r) : v3(0, 0, 0);
}

/* The wind at each collocation point (W axes are parallel to the body's,
 * their origin r_wing from the CG), for the solver; NULL in still air. */
static const double *wing_wind(uvlm_model *m, const dmf_inputs *in, double t, const double *U,
                               const mat3 *R)
{
    if (!in || !in->wind.at) return NULL;
    int n = m->npoints;
    double *x = m->points, *y = x + n, *z = y + n;
    dmf_uvlm_collocation_points(m->wing, x, y, z);
    for (int k = 0; k < n; k++) {
        vec3 w = wind_B(in, t, U, R, v3_add(m->r_wing, v3(x[k], y[k], z[k])));
        m->wind[k] = w.x;
        m->wind[n + k] = w.y;
        m->wind[2 * n + k] = w.z;
    }
    return m->wind;
}

/* The flapping parameters at t: from the committed ones towards the
 * commanded ones (held over the step) by the exact critically damped
 * response y'' + 2 a y' + a^2 y = a^2 u; the phase by the trapezoid rule
 * of 2 pi f.  With no flapping input, the configuration's kinematics. */
static void flap_inputs(uvlm_model *m, double t, const dmf_inputs *in, double y[5], double yd[5],
                        double *psi)
{
    const dmf_controls *c = &in->controls;
    const double u[5] = {c->flap_f, c->flap_h0, c->flap_theta0, c->flap_thetaM, c->flap_phase};
    double tau = t - m->t_now, a = m->flap_a, decay = exp(-a * tau);
    for (int k = 0; k < 5; k++) {
        if (tau == 0) { y[k] = m->flap_y[k]; yd[k] = m->flap_yd[k]; continue; }
        if (a == 0) { y[k] = u[k]; yd[k] = 0; continue; }
        double e0 = m->flap_y[k] - u[k], b = m->flap_yd[k] + a * e0;
        y[k] = u[k] + (e0 + b * tau) * decay;
        yd[k] = (m->flap_yd[k] - a * b * tau) * decay;
    }
    *psi = m->flap_psi + M_PI * (m->flap_y[0] + y[0]) * tau;
    dmf_uvlm_flap f = {*psi, 2 * M_PI * y[0], y[1], y[3] + m->incidence, y[2], y[4],
                       yd[1], yd[3], yd[2], yd[4]};
    dmf_uvlm_set_flap(m->wing, &f);
}

/* Hand the wing its kinematics at t; 1 when they are inputs (y, yd, psi
 * filled), 0 when the configuration's. */
static int flap_for(uvlm_model *m, double t, const dmf_inputs *in, double y[5], double yd[5], double *psi)
{
    if (!(in && in->controls.flap_given)) {
        dmf_uvlm_set_flap(m->wing, NULL);
        return 0;
    }
    flap_inputs(m, t, in, y, yd, psi);
    return 1;
}

static int uvlm_loads(void *self, double t, const double *U, const dmf_inputs *in, dmf_loads *out)
{
    uvlm_model *m = self;
    vec3 v_B, w_B;
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    dmf_uvlm_motion mo = wing_motion(m, U, &v_B, &w_B);
    mo.wind = wing_wind(m, in, t, U, &R);
    double y[5], yd[5], psi;
    flap_for(m, t, in, y, yd, &psi);
    /* Drag and tail see the velocity relative to the air. */
    vec3 v_air = v3_sub(v_B, wind_if(&mo, in, t, U, &R, v3(0, 0, 0)));
    dmf_uvlm_forces f;
    if (dmf_uvlm_loads(m->wing, t, &mo, &f) != 0) {
        snprintf(m->err, sizeof m->err, "%s", dmf_uvlm_error(m->wing));
        return -1;
    }
    /* The wing's loads are the density times those of its circulation,
     * which the density does not change: the local density scales them. */
    double sigma = dmf_density_ratio(in, m->rho), rho = m->rho * sigma;
    vec3 F = v3_scale(v3(f.F[0], f.F[1], f.F[2]), sigma);
    vec3 M = v3_add(v3_scale(v3(f.M[0], f.M[1], f.M[2]), sigma), v3_cross(m->r_wing, F));

    double speed = v3_norm(v_air);
    vec3 e_D = speed > 0 ? v3_scale(v_air, -1 / speed) : v3(0, 0, 0);
    double qS = 0.5 * rho * speed * speed * m->S;
    if (m->drag_model == DRAG_CONSTANT) { /* the imposed drag replaces the wing's */
        vec3 vw = v3_sub(v3(mo.v[0], mo.v[1], mo.v[2]), wind_if(&mo, in, t, U, &R, m->r_wing));
        double sw = v3_norm(vw);
        vec3 e_Dw = sw > 0 ? v3_scale(vw, -1 / sw) : v3(0, 0, 0);
        F = v3_sub(F, v3_scale(e_Dw, v3_dot(F, e_Dw)));
        F = v3_add(F, v3_scale(e_D, qS * (m->CD0 + m->CDi)));
    } else {
        F = v3_add(F, v3_scale(e_D, qS * m->CD0));
    }

    if (m->tail_S > 0) {
        vec3 v_t = v3_sub(v3_add(v_B, v3_cross(w_B, m->r_tail)),
                          wind_if(&mo, in, t, U, &R, m->r_tail));
        double st = v3_norm(v_t);
        if (st > 0) {
            /* The elevator is the tail itself: de adds to its incidence. */
            double alpha = atan2(-v_t.z, -v_t.x) + m->tail_incidence + (in ? in->controls.de : 0);
            vec3 Lt = v3_scale(lift_direction(v_t), 0.5 * rho * st * st * m->tail_S * m->tail_CLa * alpha);
            F = v3_add(F, Lt);
            M = v3_add(M, v3_cross(m->r_tail, Lt));
        }
    }
    if (m->partitioned) {
        vec3 g_B = m3_mul_v(&R, v3(0, 0, -m->g));
        F.z = uvlm_partition(m, t, mo.v[2], F.z, g_B.z, v3_cross(w_B, v_B).z, sigma);
    }
    out->force_I = m3_tmul_v(&R, F);
    out->moment_B = M;
    out->out[OUT_CLW] = f.CL;
    out->out[OUT_CDW] = f.CD;
    out->out[OUT_CMW] = f.CM;
    out->out[OUT_WAKE] = f.wake_rows;
    out->out[OUT_HEAVE] = f.h;
    out->out[OUT_PITCH] = f.theta;
    out->out[OUT_GTE] = f.gamma_te;
    return 0;
}

static int uvlm_advance(void *self, double t, const double *U, const dmf_inputs *in)
{
    uvlm_model *m = self;
    vec3 v_B, w_B;
    dmf_uvlm_motion mo = wing_motion(m, U, &v_B, &w_B);
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    mo.wind = wing_wind(m, in, t, U, &R);
    double y[5], yd[5], psi = 0;
    int flapping = flap_for(m, t, in, y, yd, &psi);
    if (dmf_uvlm_advance(m->wing, t, &mo, NULL) != 0) {
        snprintf(m->err, sizeof m->err, "%s", dmf_uvlm_error(m->wing));
        return -1;
    }
    if (flapping) {
        memcpy(m->flap_y, y, sizeof y);
        memcpy(m->flap_yd, yd, sizeof yd);
        m->flap_psi = psi;
    }
    m->wn_prev2 = m->wn_prev;
    m->wn_prev = m->wn_now;
    m->t_prev = m->t_now;
    m->wn_now = mo.v[2];
    m->t_now = t;
    m->committed++;
    return 0;
}

static void uvlm_destroy(void *self)
{
    uvlm_model *m = self;
    dmf_uvlm_destroy(m->wing);
    free(m->points);
    free(m);
}

static const char *uvlm_error(void *self) { return ((uvlm_model *)self)->err; }

static int uvlm_warning(void *self, char *msg, size_t n)
{
    uvlm_model *m = self;
    double travel;
    long steps = dmf_uvlm_long_steps(m->wing, &travel);
    int len = 0;
    if (m->suction_discarded)
        len = snprintf(msg, n, "uvlm.suction full with drag.model constant: the constant drag replaces "
                       "the wing's force along its airspeed, its leading-edge suction thrust with it "
                       "(drag.model computed keeps it)");
    /* Enough digits that a travel just past 0.25 does not read as 0.25. */
    int digits = travel < 0.2505 ? 7 : 3;
    if (steps > 0 && len >= 0 && (size_t)len < n)
        snprintf(msg + len, n - (size_t)len, "%sthe wing moved more than a quarter chord in %ld step%s "
                 "(up to %.*g chords): the vortex-lattice model wants a smaller dt", len ? "; " : "",
                 steps, steps == 1 ? "" : "s", digits, travel);
    return m->suction_discarded || steps > 0;
}

/* A flapping wing's period: 1/f when it heaves or pitches, else none. */
static double uvlm_motion_period(const dmf_aero_setup *su)
{
    const uvlm_case_config *cc = su->case_cfg;
    int flaps = cc->flap.f > 0 && (cc->flap.h0 != 0 || cc->flap.theta0 != 0);
    return flaps ? 1 / cc->flap.f : 0;
}

/* uvlm.precision mixed: the far wake's single-precision terms make the
 * loads ragged at a few 1e-9 of themselves from one state to the next
 * (tests/unit/test_uvlm_precision.c: within 6e-9 of double's), and a
 * free wake's in uvlm.wake_precision mixed as much or less; double:
 * round-off. */
static double uvlm_loads_resolution(const dmf_aero_setup *su)
{
    const uvlm_case_config *cc = su->case_cfg;
    const int free_mixed = cc->wake == DMF_UVLM_WAKE_FREE && cc->wake_precision == DMF_UVLM_PRECISION_MIXED;
    return cc->precision == DMF_UVLM_PRECISION_MIXED || free_mixed ? 1e-8 : 0;
}

const dmf_aero_type dmf_aero_uvlm = {
    .name = "uvlm",
    .help = "option 2: unsteady vortex-lattice wing (heave, pitch) with a linear tail and drag",
    .trial_ok = 1, .memoryless = 0,
    .controls = DMF_CTRL_DE,
    .controls_why = "its elevator is the tail (de adds to tail.incidence); it has no aileron or rudder yet",
    .params = uvlm_params, .nparams = DMF_COUNT(uvlm_params),
    .outputs = uvlm_outputs, .noutputs = DMF_COUNT(uvlm_outputs),
    .create = uvlm_create, .loads = uvlm_loads, .advance = uvlm_advance,
    .destroy = uvlm_destroy, .error = uvlm_error, .warning = uvlm_warning,
    .motion_period = uvlm_motion_period,
    .loads_resolution = uvlm_loads_resolution,
};
