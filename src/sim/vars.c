/* vars.c - the variable list and how each variable derives from a sample.
 * Angles are in degrees and rates in deg/s, as everywhere at the user's
 * side; coefficients use q = rho vT^2 / 2, rho the air's at the CG,
 * with the vehicle's S and c. */
#include <math.h>
#include <string.h>
#include "dmf/vars.h"

#define DEG (180 / M_PI)

#define VAR(name) o[DMF_VAR_##name]

/* The table: the core's rows, then each aero model's outputs; built on
 * first use.  owner[i] is the model of an output (-1: core), slot[i] its
 * place in dmf_loads.out. */
static dmf_var table[DMF_NVARS];
static int owner[DMF_NVARS], slot[DMF_NVARS];
static int built;

static void build_table(void)
{
    static const dmf_var core[DMF_NCORE_VARS] = {
#define DMF_VAR_ROW(name, unit, frame, help) {#name, unit, frame, help, 0},
        DMF_CORE_VARIABLES(DMF_VAR_ROW)
#undef DMF_VAR_ROW
    };
    int n = 0;
    for (; n < DMF_NCORE_VARS; n++) {
        table[n] = core[n];
        owner[n] = -1;
    }
    for (int k = 0; dmf_aero_models[k]; k++)
        for (int j = 0; j < dmf_aero_models[k]->noutputs; j++, n++) {
            table[n] = dmf_aero_models[k]->outputs[j];
            owner[n] = k;
            slot[n] = j;
        }
    built = 1;
}

const dmf_var *dmf_var_at(int i)
{
    if (!built) build_table();
    return i >= 0 && i < DMF_NVARS ? &table[i] : NULL;
}

int dmf_var_find(const char *name)
{
    for (int i = 0; i < DMF_NVARS; i++)
        if (strcmp(dmf_var_at(i)->name, name) == 0) return i;
    return -1;
}

void dmf_vars_eval(const dmf_sample *s, const dmf_vehicle *veh, double o[DMF_NVARS])
{
    if (!built) build_table();
    const double *U = s->U;
    quat Q = dmf_state_quat(U);
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 vI = dmf_state_vel(U), vB = m3_mul_v(&R, vI);
    vec3 vA = v3_sub(vI, s->wind), vA_B = m3_mul_v(&R, vA); /* relative to the air */
    vec3 F_B = m3_mul_v(&R, s->loads.force_I);
    double phi, theta, psi, vT = v3_norm(vA), vG = v3_norm(vI);
    dmf_quat_to_euler(Q, &phi, &theta, &psi);

    VAR(t) = s->t;
    VAR(x) = U[DMF_X]; VAR(y) = U[DMF_Y]; VAR(z) = U[DMF_Z];
    VAR(uI) = vI.x; VAR(vI) = vI.y; VAR(wI) = vI.z;
    VAR(uB) = vB.x; VAR(vB) = vB.y; VAR(wB) = vB.z;
    VAR(p) = U[DMF_P] * DEG; VAR(q) = U[DMF_Q] * DEG; VAR(r) = U[DMF_R] * DEG;
    VAR(q1) = Q.q1; VAR(q2) = Q.q2; VAR(q3) = Q.q3; VAR(q4) = Q.q4;
    VAR(phi) = phi * DEG; VAR(theta) = theta * DEG; VAR(psi) = psi * DEG;
    VAR(alpha) = vT > 0 ? atan2(-vA_B.z, -vA_B.x) * DEG : 0;
    VAR(gamma) = vT > 0 ? asin(vA.z / vT) * DEG : 0;
    VAR(vT) = vT;
    VAR(vG) = vG;
    VAR(gammaG) = vG > 0 ? asin(vI.z / vG) * DEG : 0;
    VAR(wxI) = s->wind.x; VAR(wyI) = s->wind.y; VAR(wzI) = s->wind.z;
    const dmf_controls *c = &s->controls;
    VAR(de) = c->de * DEG; VAR(da) = c->da * DEG; VAR(dr) = c->dr * DEG;
    VAR(thrust) = c->thrust;
    VAR(flap_f) = c->flap_f; VAR(flap_h0) = c->flap_h0;
    VAR(flap_theta0) = c->flap_theta0 * DEG; VAR(flap_thetaM) = c->flap_thetaM * DEG;
    VAR(flap_phase) = c->flap_phase * DEG;
    VAR(rho) = s->air.rho; VAR(Tair) = s->air.T; VAR(pair) = s->air.p; VAR(a) = s->air.a;
    VAR(mach) = vT / s->air.a; /* a > 0: T > 0 in either model */
    VAR(FxI) = s->loads.force_I.x; VAR(FyI) = s->loads.force_I.y;
    VAR(FzI) = s->loads.force_I.z;
    VAR(FxB) = F_B.x; VAR(FyB) = F_B.y; VAR(FzB) = F_B.z;
    VAR(L) = s->loads.moment_B.x; VAR(M) = s->loads.moment_B.y;
    VAR(N) = s->loads.moment_B.z;

    /* Lift and drag: drag opposes the velocity relative to the air; lift is
     * normal to it in the XZ body plane, positive towards +Z body (up). */
    double qS = 0.5 * s->air.rho * vT * vT * veh->S;
    double CL = 0, CD = 0;
    if (qS > 0) {
        vec3 e_v = v3_scale(vA_B, 1 / vT);
        vec3 e_lift = v3(-e_v.z, 0, e_v.x); /* e_v rotated in the XZ plane */
        double n = v3_norm(e_lift);
        if (n > 0) e_lift = v3_scale(e_lift, 1 / n);
        if (e_lift.z < 0) e_lift = v3_scale(e_lift, -1);
        CD = -v3_dot(F_B, e_v) / qS;
        CL = v3_dot(F_B, e_lift) / qS;
    }
    VAR(CL) = CL;
    VAR(CD) = CD;
    VAR(CM) = qS > 0 ? s->loads.moment_B.y / (qS * veh->c) : 0;
    VAR(CXI) = qS > 0 ? s->loads.force_I.x / qS : 0;
    VAR(CZI) = qS > 0 ? s->loads.force_I.z / qS : 0;
    VAR(CXB) = qS > 0 ? F_B.x / qS : 0;
    VAR(CZB) = qS > 0 ? F_B.z / qS : 0;
    VAR(LD) = CD != 0 ? CL / CD : 0;
    for (int i = DMF_NCORE_VARS; i < DMF_NVARS; i++) /* outputs of the model that flew */
        o[i] = owner[i] != s->loads.model ? NAN
               : s->loads.out[slot[i]] * (table[i].angle ? DEG : 1);
    for (int i = 0; i < DMF_NVARS; i++) o[i] += 0.0; /* -0 shows as 0 */
}
