/* aero_linear.c - option 1: loads from linear stability derivatives
 * (seed eq. 2.21-2.30) about the reference condition (u0, theta0).
 *
 * Everything is evaluated in flight-mechanics axes, where the derivatives
 * are defined, from the body-axis state, and turned back into body and
 * inertial axes.  The forces are fixed to the body, so a pitched body sees
 * gravity rotate while X0 and Z0 do not: to first order this is exactly
 * the small-perturbation model of Etkin (eq. 3.5-3.6).
 *
 * The w-dot derivatives make the loads depend on the body's own
 * acceleration.  Z = Z' + Zwdot wdot and m (wdot + p v - q u) = Z + m g_z
 * are solved for wdot algebraically, so there is no lag and no iteration. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dmf/aero_linear.h"

enum dmf_scale {
    HALF_US, QUARTER_UCS, QUARTER_CS, HALF_UCS, QUARTER_UC2S, QUARTER_C2S,
    QUARTER_UBS, HALF_UBS, QUARTER_UB2S, HALF_U2S, HALF_U2CS, HALF_U2BS
};

static const struct {
    const char *dim, *nd, *unit;
    enum dmf_scale scale;
} deriv_table[DMF_NDERIV] = {
#define DMF_D_ROW(dim, nd, scale, unit) {#dim, #nd, unit, scale},
    DMF_DERIVATIVES(DMF_D_ROW)
#undef DMF_D_ROW
};

const char *dmf_deriv_dim_name(int i) { return deriv_table[i].dim; }
const char *dmf_deriv_nd_name(int i) { return deriv_table[i].nd; }
const char *dmf_deriv_dim_unit(int i) { return deriv_table[i].unit; }

static double scale_value(enum dmf_scale s, const dmf_airframe *a, double u)
{
    double r = a->rho, S = a->S, b = a->b, c = a->c;
    switch (s) {
    case HALF_US: return 0.5 * r * u * S;
    case QUARTER_UCS: return 0.25 * r * u * c * S;
    case QUARTER_CS: return 0.25 * r * c * S;
    case HALF_UCS: return 0.5 * r * u * c * S;
    case QUARTER_UC2S: return 0.25 * r * u * c * c * S;
    case QUARTER_C2S: return 0.25 * r * c * c * S;
    case QUARTER_UBS: return 0.25 * r * u * b * S;
    case HALF_UBS: return 0.5 * r * u * b * S;
    case QUARTER_UB2S: return 0.25 * r * u * b * b * S;
    case HALF_U2S: return 0.5 * r * u * u * S;
    case HALF_U2CS: return 0.5 * r * u * u * c * S;
    case HALF_U2BS: return 0.5 * r * u * u * b * S;
    }
    return 0;
}

void dmf_linear_derivatives(const dmf_airframe *a, const dmf_linear_config *L, double g,
                            double out[DMF_NDERIV], double computed[DMF_NDERIV])
{
    /* C_W0 = m g / (rho u0^2 S / 2): the weight coefficient (Etkin). */
    double CW0 = a->m * g / (0.5 * a->rho * L->u0 * L->u0 * a->S);
    for (int i = 0; i < DMF_NDERIV; i++) {
        double d = scale_value(deriv_table[i].scale, a, L->u0) * L->nd[i];
        if (i == DMF_D_Xu) d += a->rho * L->u0 * a->S * CW0 * sin(L->theta0);
        if (i == DMF_D_Zu) d -= a->rho * L->u0 * a->S * CW0 * cos(L->theta0);
        if (computed) computed[i] = d;
        out[i] = isnan(L->dim[i]) ? d : L->dim[i];
    }
}

void dmf_linear_aero_init(dmf_linear_aero *a, const dmf_airframe *air,
                          const dmf_linear_config *L, double g)
{
    dmf_linear_derivatives(air, L, g, a->D, NULL);
    a->m = air->m;
    a->u0 = L->u0;
    a->X0 = air->m * g * sin(L->theta0);   /* eq. 2.21 */
    a->Z0 = -air->m * g * cos(L->theta0);  /* eq. 2.23 */
    a->half_rho_S_CD = 0.5 * air->rho * air->S * L->CDconst;
}

void dmf_linear_aero_fm(const dmf_linear_aero *a, vec3 v_fm, vec3 w_fm, vec3 g_fm,
                        const dmf_controls *ctrl, double sigma, vec3 *force_fm, vec3 *moment_fm)
{
    const double *D = a->D;
    double du = v_fm.x - a->u0, v = v_fm.y, w = v_fm.z;
    double p = w_fm.x, q = w_fm.y, r = w_fm.z;
    double de = ctrl ? ctrl->de : 0, da = ctrl ? ctrl->da : 0, dr = ctrl ? ctrl->dr : 0;

    /* Constant-CD drag, opposite the airspeed; it depends on the velocity
     * only, so it enters Z before w-dot is solved for. */
    vec3 drag = v3_scale(v_fm, -a->half_rho_S_CD * v3_norm(v_fm));
    double Z1 = a->Z0 + D[DMF_D_Zu] * du + D[DMF_D_Zw] * w + D[DMF_D_Zq] * q + drag.z +
                D[DMF_D_Zde] * de;
    double wdot = (sigma * Z1 + a->m * g_fm.z - a->m * (p * v - q * v_fm.x)) /
                  (a->m - sigma * D[DMF_D_Zwdot]);

    *force_fm = v3_scale(v3(a->X0 + D[DMF_D_Xu] * du + D[DMF_D_Xw] * w + D[DMF_D_Xwdot] * wdot +
                                D[DMF_D_Xq] * q + drag.x + D[DMF_D_Xde] * de,
                            D[DMF_D_Yv] * v + D[DMF_D_Yp] * p + D[DMF_D_Yr] * r + drag.y +
                                D[DMF_D_Yda] * da + D[DMF_D_Ydr] * dr,
                            Z1 + D[DMF_D_Zwdot] * wdot), sigma);
    *moment_fm = v3_scale(v3(D[DMF_D_Lv] * v + D[DMF_D_Lp] * p + D[DMF_D_Lr] * r + D[DMF_D_Lda] * da +
                                 D[DMF_D_Ldr] * dr,
                             D[DMF_D_Mu] * du + D[DMF_D_Mw] * w + D[DMF_D_Mwdot] * wdot + D[DMF_D_Mq] * q +
                                 D[DMF_D_Mde] * de,
                             D[DMF_D_Nv] * v + D[DMF_D_Np] * p + D[DMF_D_Nr] * r + D[DMF_D_Nda] * da +
                                 D[DMF_D_Ndr] * dr), sigma);
}

#define BIG 1e12
#define LIN(name, field, unit, def, lo, hi, lo_open, help) \
    DMF_PARAM_REAL(name, DMF_SCOPE_VEHICLE, dmf_linear_config, field, unit, def, lo, hi, lo_open, help)

static const dmf_param linear_params[] = {
    LIN("u0", u0, "m/s", 10, 0, 1e4, 1, "option 1: reference airspeed (forward, along -X body)"),
    DMF_PARAM_ANGLE("theta0", DMF_SCOPE_VEHICLE, dmf_linear_config, theta0, 0, -89, 89,
                    "option 1: reference pitch of the stability axes"),
    LIN("CDconst", CDconst, "", 0, 0, 10, 0,
        "option 1: extra constant drag coefficient opposite the airspeed (seed section 4.4)"),
#define LIN_ND(d_, n_, s_, u_) \
    LIN(#n_, nd[DMF_D_##d_], "", 0, -BIG, BIG, 0, DMF_D_##d_ >= DMF_D_Xde ? \
        "option 1: non-dimensional control derivative, per rad (FM axes, Etkin's signs)" : \
        "option 1: non-dimensional derivative (FM axes)"),
    DMF_DERIVATIVES(LIN_ND)
#undef LIN_ND
#define LIN_DIM(d_, n_, s_, u_)                                                           \
    DMF_PARAM_AUTO(#d_, DMF_SCOPE_VEHICLE, dmf_linear_config, dim[DMF_D_##d_], u_, -BIG, BIG, 0, \
                   "option 1: dimensional derivative; auto = computed from " #n_),
    DMF_DERIVATIVES(LIN_DIM)
#undef LIN_DIM
};
DMF_MODEL_CFG_FITS(dmf_linear_config);

typedef struct {
    dmf_linear_aero lin;
    double rho, g;             /* the airframe's density (the reference condition's), gravity */
} linear_model;

static void *linear_create(const dmf_aero_setup *su, char *err, size_t n)
{
    linear_model *m = malloc(sizeof *m);
    if (!m) {
        snprintf(err, n, "aero linear: out of memory");
        return NULL;
    }
    dmf_linear_aero_init(&m->lin, &su->air, su->vehicle_cfg, su->g);
    m->rho = su->air.rho;
    m->g = su->g;
    return m;
}

/* The wind at the CG shifts the airspeed the derivatives see; the
 * controls add their derivatives' loads; the local density scales them. */
static int linear_loads(void *self, double t, const double *U, const dmf_inputs *in, dmf_loads *out)
{
    const linear_model *m = self;
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    vec3 v_air = v3_sub(dmf_state_vel(U), dmf_wind_at(in, t, dmf_state_pos(U)));
    vec3 v_B = m3_mul_v(&R, v_air);
    vec3 g_B = m3_mul_v(&R, v3(0, 0, -m->g));
    vec3 F_fm, M_fm;
    dmf_linear_aero_fm(&m->lin, dmf_body_to_fm(v_B), dmf_body_to_fm(dmf_state_omega(U)),
                       dmf_body_to_fm(g_B), in ? &in->controls : NULL, dmf_density_ratio(in, m->rho),
                       &F_fm, &M_fm);
    out->force_I = m3_tmul_v(&R, dmf_fm_to_body(F_fm));
    out->moment_B = dmf_fm_to_body(M_fm);
    return 0;
}

static void linear_destroy(void *self) { free(self); }

const dmf_aero_type dmf_aero_linear = {
    .name = "linear",
    .help = "option 1: linear stability derivatives about (u0, theta0)",
    .trial_ok = 1, .memoryless = 1,
    .controls = DMF_CTRL_DE | DMF_CTRL_DA | DMF_CTRL_DR,
    .params = linear_params, .nparams = DMF_COUNT(linear_params),
    .create = linear_create, .loads = linear_loads, .advance = dmf_aero_advance_nothing,
    .destroy = linear_destroy,
};
