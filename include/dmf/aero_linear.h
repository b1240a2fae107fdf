/* aero_linear.h - option 1: linear stability derivatives about a
 * reference condition.  The model's vehicle parameters (reference speed
 * and pitch, the derivatives, a constant drag) and the formulas that make
 * them dimensional, shared with the analysis layer (modes, excite). */
#ifndef DMF_AERO_LINEAR_H
#define DMF_AERO_LINEAR_H

#include "dmf/aero.h"

/* Option-1 stability derivatives, listed once (X-macro):
 * X(dimensional name, non-dimensional name, scale, dimensional unit).
 * Non-dimensional derivatives are per u/u0, w/u0 (= alpha), q c/(2 u0),
 * alpha-dot c/(2 u0), v/u0 (= beta), p b/(2 u0), r b/(2 u0), in flight-
 * mechanics axes (Etkin & Reid).  Scales (rho, u0, S, b, c of the vehicle):
 *   HALF_US  = rho u0 S / 2        QUARTER_UCS = rho u0 c S / 4
 *   QUARTER_CS = rho c S / 4       HALF_UCS  = rho u0 c S / 2
 *   QUARTER_UC2S = rho u0 c^2 S / 4  QUARTER_C2S = rho c^2 S / 4
 *   QUARTER_UBS = rho u0 b S / 4   HALF_UBS  = rho u0 b S / 2
 *   QUARTER_UB2S = rho u0 b^2 S / 4
 *   HALF_U2S = rho u0^2 S / 2        HALF_U2CS = rho u0^2 c S / 2
 *   HALF_U2BS = rho u0^2 b S / 2
 * Xu and Zu also get the weight terms +-rho u0 S C_W0 (sin|cos) theta0.
 * The control derivatives (the last nine) are per radian of de (trailing
 * edge down positive, so Czde < 0 and, for a tail aft, Cmde < 0), da and
 * dr (Etkin & Reid's signs: a positive da rolls left, Clda < 0; a positive
 * dr yaws left, Cndr < 0); zero by default. */
#define DMF_DERIVATIVES(X)                                    \
    X(Xu, Cxu, HALF_US, "kg/s")                               \
    X(Xw, Cxw, HALF_US, "kg/s")                               \
    X(Xq, Cxq, QUARTER_UCS, "kg m/s")                         \
    X(Xwdot, Cxadot, QUARTER_CS, "kg")                        \
    X(Zu, Czu, HALF_US, "kg/s")                               \
    X(Zw, Czw, HALF_US, "kg/s")                               \
    X(Zq, Czq, QUARTER_UCS, "kg m/s")                         \
    X(Zwdot, Czadot, QUARTER_CS, "kg")                        \
    X(Mu, Cmu, HALF_UCS, "kg m/s")                            \
    X(Mw, Cmw, HALF_UCS, "kg m/s")                            \
    X(Mq, Cmq, QUARTER_UC2S, "kg m^2/s")                      \
    X(Mwdot, Cmadot, QUARTER_C2S, "kg m")                     \
    X(Yv, Cyv, HALF_US, "kg/s")                               \
    X(Yp, Cyp, QUARTER_UBS, "kg m/s")                         \
    X(Yr, Cyr, QUARTER_UBS, "kg m/s")                         \
    X(Lv, Clv, HALF_UBS, "kg m/s")                            \
    X(Lp, Clp, QUARTER_UB2S, "kg m^2/s")                      \
    X(Lr, Clr, QUARTER_UB2S, "kg m^2/s")                      \
    X(Nv, Cnv, HALF_UBS, "kg m/s")                            \
    X(Np, Cnp, QUARTER_UB2S, "kg m^2/s")                      \
    X(Nr, Cnr, QUARTER_UB2S, "kg m^2/s")                      \
    X(Xde, Cxde, HALF_U2S, "N/rad")                           \
    X(Zde, Czde, HALF_U2S, "N/rad")                           \
    X(Mde, Cmde, HALF_U2CS, "N m/rad")                        \
    X(Yda, Cyda, HALF_U2S, "N/rad")                           \
    X(Lda, Clda, HALF_U2BS, "N m/rad")                        \
    X(Nda, Cnda, HALF_U2BS, "N m/rad")                        \
    X(Ydr, Cydr, HALF_U2S, "N/rad")                           \
    X(Ldr, Cldr, HALF_U2BS, "N m/rad")                        \
    X(Ndr, Cndr, HALF_U2BS, "N m/rad")

enum dmf_deriv_id {
#define DMF_D_ENUM(dim, nd, scale, unit) DMF_D_##dim,
    DMF_DERIVATIVES(DMF_D_ENUM)
#undef DMF_D_ENUM
    DMF_NDERIV
};

/* The linear model's part of a vehicle. */
typedef struct {
    double u0, theta0;         /* reference: speed m/s, pitch of the stability axes rad */
    double CDconst;            /* extra constant drag coefficient */
    double nd[DMF_NDERIV];     /* non-dimensional derivatives */
    double dim[DMF_NDERIV];    /* dimensional overrides; NaN = computed */
} dmf_linear_config;

/* Name of derivative i: dimensional ("Zw") and non-dimensional ("Czw"). */
const char *dmf_deriv_dim_name(int i);
const char *dmf_deriv_nd_name(int i);
const char *dmf_deriv_dim_unit(int i);

/* Dimensional derivatives for airframe a with gravity g: the override
 * where one is set, else the standard formula.  computed[] (may be NULL)
 * receives the formula values regardless of overrides. */
void dmf_linear_derivatives(const dmf_airframe *a, const dmf_linear_config *L, double g,
                            double out[DMF_NDERIV], double computed[DMF_NDERIV]);

/* The model's frame-independent core, shared with the analysis layer:
 * aerodynamic force and moment in flight-mechanics axes for body velocity
 * v_fm (m/s) relative to the air, rates w_fm (rad/s), gravity g_fm (m/s^2,
 * FM axes) and control deflections de, da, dr (rad; ctrl may be NULL: none),
 * in air of density sigma times the airframe's: every aerodynamic term
 * (X0, Z0, the derivatives, the CDconst drag) is the reference
 * condition's times sigma, the ratio of the dynamic pressures at u0. */
typedef struct {
    double D[DMF_NDERIV];
    double m, u0, X0, Z0;      /* kg, m/s, N, N */
    double half_rho_S_CD;      /* rho S CDconst / 2, kg/m */
} dmf_linear_aero;

void dmf_linear_aero_init(dmf_linear_aero *a, const dmf_airframe *air,
                          const dmf_linear_config *L, double g);
void dmf_linear_aero_fm(const dmf_linear_aero *a, vec3 v_fm, vec3 w_fm, vec3 g_fm,
                        const dmf_controls *ctrl, double sigma, vec3 *force_fm, vec3 *moment_fm);

#endif
