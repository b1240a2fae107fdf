/* linear.c - state matrices about the reference condition: eq. 3.5 and
 * 3.6 of the seed (Etkin's small-perturbation equations), and the
 * numerical Jacobian of the full nonlinear model. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "dmf/analysis.h"

static const char *const long_vars[] = {"du", "w", "q", "dtheta"};
static const char *const lat_vars[] = {"v", "p", "r", "phi"};
static const char *const full_vars[] = {"x", "y", "z", "uB", "vB", "wB",
                                        "p", "q", "r", "phi", "theta", "psi"};

static const char *const long_inputs[] = {"de", "thrust", "ug", "wg"};
static const char *const lat_inputs[] = {"da", "dr", "vg"};

const char *const *dmf_linsys_vars(dmf_linsys sys)
{
    return sys == DMF_LONG ? long_vars : sys == DMF_LAT ? lat_vars : full_vars;
}

const char *const *dmf_linsys_inputs(dmf_linsys sys) { return sys == DMF_LONG ? long_inputs : lat_inputs; }

/* A = E^-1 K and B = E^-1 Ku with LAPACK's LU solve (dgesv) of E [A B] =
 * [K Ku], K and Ku side by side in the rows of KK (4 + nin columns). */
static int solve_EK(int n, int nin, double *E, double *KK, dmf_linmodel *out, char *err, size_t errlen)
{
    lapack_int ipiv[DMF_LIN_N];
    int w = n + nin;
    lapack_int info = LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, w, E, n, ipiv, KK, w);
    if (info != 0) {
        snprintf(err, errlen, "the mass matrix of the linear model is singular "
                 "(check m - Zwdot and Ix Iz - Ixz^2)");
        return -1;
    }
    out->nin = nin;
    for (int i = 0; i < n; i++) {
        memcpy(out->A + i * n, KK + i * w, sizeof(double) * (size_t)n);
        memcpy(out->B + i * nin, KK + i * w + n, sizeof(double) * (size_t)nin);
    }
    return 0;
}

int dmf_linear_matrix(const dmf_vehicle *v, double g, dmf_linsys sys, dmf_linmodel *out,
                      char *err, size_t errlen)
{
    double D[DMF_NDERIV];
    dmf_derivatives(v, g, D, NULL);
    const dmf_linear_config *L = dmf_vehicle_linear(v);
    double m = v->m, u0 = L->u0, st = sin(L->theta0), ct = cos(L->theta0);
    memset(out, 0, sizeof *out);
    out->sys = sys;
    out->n = DMF_LIN_N;
    out->u0 = u0;
    if (sys == DMF_LONG) {
        /* m du'            = Xu du + Xw w + Xwdot w' + Xq q - m g cos(theta0) dtheta
         * (m - Zwdot) w'   = Zu du + Zw w + (Zq + m u0) q - m g sin(theta0) dtheta
         * Iy q'            = Mu du + Mw w + Mwdot w' + Mq q
         * dtheta'          = q */
        double E[16] = {m, -D[DMF_D_Xwdot], 0, 0, 0, m - D[DMF_D_Zwdot], 0, 0,
                        0, -D[DMF_D_Mwdot], v->Iy, 0, 0, 0, 0, 1};
        /* Inputs: + Xde de + thrust, and the wind, whose velocity the
         * derivatives' du and w are taken relative to. */
        double K[32] = {D[DMF_D_Xu], D[DMF_D_Xw], D[DMF_D_Xq], -m * g * ct,
                        D[DMF_D_Xde], 1, -D[DMF_D_Xu], -D[DMF_D_Xw],
                        D[DMF_D_Zu], D[DMF_D_Zw], D[DMF_D_Zq] + m * u0, -m * g * st,
                        D[DMF_D_Zde], 0, -D[DMF_D_Zu], -D[DMF_D_Zw],
                        D[DMF_D_Mu], D[DMF_D_Mw], D[DMF_D_Mq], 0,
                        D[DMF_D_Mde], 0, -D[DMF_D_Mu], -D[DMF_D_Mw],
                        0, 0, 1, 0, 0, 0, 0, 0};
        return solve_EK(4, 4, E, K, out, err, errlen);
    }
    if (sys == DMF_LAT) {
        /* m v'                 = Yv v + Yp p + (Yr - m u0) r + m g cos(theta0) phi
         * Ix p' - Ixz r'       = Lv v + Lp p + Lr r
         * -Ixz p' + Iz r'      = Nv v + Np p + Nr r
         * phi'                 = p + tan(theta0) r */
        double E[16] = {m, 0, 0, 0, 0, v->Ix, -v->Ixz, 0, 0, -v->Ixz, v->Iz, 0, 0, 0, 0, 1};
        double K[28] = {D[DMF_D_Yv], D[DMF_D_Yp], D[DMF_D_Yr] - m * u0, m * g * ct,
                        D[DMF_D_Yda], D[DMF_D_Ydr], -D[DMF_D_Yv],
                        D[DMF_D_Lv], D[DMF_D_Lp], D[DMF_D_Lr], 0,
                        D[DMF_D_Lda], D[DMF_D_Ldr], -D[DMF_D_Lv],
                        D[DMF_D_Nv], D[DMF_D_Np], D[DMF_D_Nr], 0,
                        D[DMF_D_Nda], D[DMF_D_Ndr], -D[DMF_D_Nv],
                        0, 1, st / ct, 0, 0, 0, 0};
        return solve_EK(4, 3, E, K, out, err, errlen);
    }
    snprintf(err, errlen, "internal: dmf_linear_matrix takes long or lat");
    return -1;
}

void dmf_reference_state(const dmf_vehicle *v, double U[DMF_NSTATE])
{
    memset(U, 0, sizeof(double) * DMF_NSTATE);
    const dmf_linear_config *L = dmf_vehicle_linear(v);
    quat q = dmf_quat_from_euler(0, L->theta0, 0);
    mat3 R = dmf_quat_to_dcm(q);
    vec3 vI = m3_tmul_v(&R, dmf_fm_to_body(v3(L->u0, 0, 0)));
    U[DMF_U] = vI.x; U[DMF_V] = vI.y; U[DMF_W] = vI.z;
    dmf_state_set_quat(U, q);
}

void dmf_perturbation(const dmf_vehicle *v, const double *U, dmf_linsys sys, double *x)
{
    quat Q = dmf_state_quat(U);
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 v_fm = dmf_body_to_fm(m3_mul_v(&R, dmf_state_vel(U)));
    vec3 w_fm = dmf_body_to_fm(dmf_state_omega(U));
    double phi, theta, psi;
    dmf_quat_to_euler(Q, &phi, &theta, &psi);
    if (sys == DMF_LONG) {
        const dmf_linear_config *L = dmf_vehicle_linear(v);
        x[0] = v_fm.x - L->u0; x[1] = v_fm.z; x[2] = w_fm.y; x[3] = theta - L->theta0;
    } else {
        x[0] = v_fm.y; x[1] = w_fm.x; x[2] = w_fm.z; x[3] = -phi; /* phi_FM = -phi_B */
    }
}

/* Full model in minimal coordinates z = [x y z uB vB wB p q r phi theta psi]. */
typedef struct {
    const dmf_aero_type *aero_type;
    void *aero;
    dmf_body body;
} full_model;

static int full_rhs(const full_model *fm, const double *z, double *zdot)
{
    double U[DMF_NSTATE], dU[DMF_NSTATE];
    quat Q = dmf_quat_from_euler(z[9], z[10], z[11]);
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 vB = v3(z[3], z[4], z[5]), w = v3(z[6], z[7], z[8]);
    vec3 vI = m3_tmul_v(&R, vB);
    U[DMF_X] = z[0]; U[DMF_Y] = z[1]; U[DMF_Z] = z[2];
    U[DMF_U] = vI.x; U[DMF_V] = vI.y; U[DMF_W] = vI.z;
    U[DMF_P] = w.x; U[DMF_Q] = w.y; U[DMF_R] = w.z;
    dmf_state_set_quat(U, Q);
    dmf_loads L;
    memset(&L, 0, sizeof L);
    if (fm->aero_type->loads(fm->aero, 0, U, NULL, &L) != 0) return -1;
    dmf_body_rhs(&fm->body, U, L.force_I, L.moment_B, dU);
    /* d(vB)/dt = R a_I - w x vB */
    vec3 aB = v3_sub(m3_mul_v(&R, v3(dU[DMF_U], dU[DMF_V], dU[DMF_W])), v3_cross(w, vB));
    double sf = sin(z[9]), cf = cos(z[9]), tt = tan(z[10]), ct = cos(z[10]);
    zdot[0] = vI.x; zdot[1] = vI.y; zdot[2] = vI.z;
    zdot[3] = aB.x; zdot[4] = aB.y; zdot[5] = aB.z;
    zdot[6] = dU[DMF_P]; zdot[7] = dU[DMF_Q]; zdot[8] = dU[DMF_R];
    zdot[9] = w.x + tt * (w.y * sf + w.z * cf);
    zdot[10] = w.y * cf - w.z * sf;
    zdot[11] = (w.y * sf + w.z * cf) / ct;
    return 0;
}

int dmf_full_jacobian(const dmf_vehicle *v, const dmf_case *c, dmf_linmodel *out, char *err,
                      size_t errlen)
{
    const dmf_linear_config *L = dmf_vehicle_linear(v);
    double z0[DMF_FULL_N] = {0};
    z0[3] = -L->u0; /* reference: body velocity (-u0, 0, 0), pitched by theta0 */
    z0[10] = L->theta0;
    return dmf_full_jacobian_at(v, c, z0, out, err, errlen);
}

int dmf_full_jacobian_at(const dmf_vehicle *v, const dmf_case *c, const double z0[DMF_FULL_N],
                         dmf_linmodel *out, char *err, size_t errlen)
{
    if (dmf_vehicle_check(v, err, errlen) != 0) return -1;
    if (!dmf_aero_models[c->aero]->memoryless) {
        snprintf(err, errlen, "aero %s has memory (its wake): its loads are no function of the "
                 "state alone, so `modes full` has no Jacobian to take; fly a perturbed case "
                 "instead, or use aero linear", dmf_aero_models[c->aero]->name);
        return -1;
    }
    full_model fm = {dmf_aero_models[c->aero], NULL, {v->m, v->Ix, v->Iy, v->Iz, v->Ixz, c->g}};
    dmf_aero_setup setup = dmf_aero_setup_of(v, c);
    snprintf(err, errlen, "aero model %s could not be built", fm.aero_type->name);
    fm.aero = fm.aero_type->create(&setup, err, errlen);
    if (!fm.aero) return -1;
    memset(out, 0, sizeof *out);
    out->sys = DMF_FULL;
    out->n = DMF_FULL_N;
    out->u0 = fmax(hypot(z0[3], hypot(z0[4], z0[5])), 1e-9); /* scales the eigenvectors */
    int rc = 0;
    for (int j = 0; j < DMF_FULL_N && rc == 0; j++) {
        double zp[DMF_FULL_N], zm[DMF_FULL_N], fp[DMF_FULL_N], fmn[DMF_FULL_N];
        double h = 1e-6 * fmax(1, fabs(z0[j]));
        memcpy(zp, z0, sizeof zp);
        memcpy(zm, z0, sizeof zm);
        zp[j] += h;
        zm[j] -= h;
        rc = full_rhs(&fm, zp, fp) | full_rhs(&fm, zm, fmn);
        for (int i = 0; i < DMF_FULL_N; i++) out->A[i * DMF_FULL_N + j] = (fp[i] - fmn[i]) / (2 * h);
    }
    fm.aero_type->destroy(fm.aero);
    if (rc != 0) snprintf(err, errlen, "aero model failed while linearizing");
    return rc;
}
