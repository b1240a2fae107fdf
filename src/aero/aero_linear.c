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
#include "dmf/aero.h"

void dmf_linear_aero_init(dmf_linear_aero *a, const dmf_vehicle *v, double g)
{
    dmf_derivatives(v, g, a->D, NULL);
    a->m = v->m;
    a->u0 = v->u0;
    a->X0 = v->m * g * sin(v->theta0);   /* eq. 2.21 */
    a->Z0 = -v->m * g * cos(v->theta0);  /* eq. 2.23 */
    a->half_rho_S_CD = 0.5 * v->rho * v->S * v->CDconst;
}

void dmf_linear_aero_fm(const dmf_linear_aero *a, vec3 v_fm, vec3 w_fm, vec3 g_fm,
                        vec3 *force_fm, vec3 *moment_fm)
{
    const double *D = a->D;
    double du = v_fm.x - a->u0, v = v_fm.y, w = v_fm.z;
    double p = w_fm.x, q = w_fm.y, r = w_fm.z;

    /* Constant-CD drag, opposite the airspeed; it depends on the velocity
     * only, so it enters Z before w-dot is solved for. */
    vec3 drag = v3_scale(v_fm, -a->half_rho_S_CD * v3_norm(v_fm));
    double Z1 = a->Z0 + D[DMF_D_Zu] * du + D[DMF_D_Zw] * w + D[DMF_D_Zq] * q + drag.z;
    double wdot = (Z1 + a->m * g_fm.z - a->m * (p * v - q * v_fm.x)) / (a->m - D[DMF_D_Zwdot]);

    *force_fm = v3(a->X0 + D[DMF_D_Xu] * du + D[DMF_D_Xw] * w + D[DMF_D_Xwdot] * wdot +
                       D[DMF_D_Xq] * q + drag.x,
                   D[DMF_D_Yv] * v + D[DMF_D_Yp] * p + D[DMF_D_Yr] * r + drag.y,
                   Z1 + D[DMF_D_Zwdot] * wdot);
    *moment_fm = v3(D[DMF_D_Lv] * v + D[DMF_D_Lp] * p + D[DMF_D_Lr] * r,
                    D[DMF_D_Mu] * du + D[DMF_D_Mw] * w + D[DMF_D_Mwdot] * wdot + D[DMF_D_Mq] * q,
                    D[DMF_D_Nv] * v + D[DMF_D_Np] * p + D[DMF_D_Nr] * r);
}

typedef struct {
    dmf_linear_aero lin;
    double g;
} linear_model;

static void *linear_create(const dmf_vehicle *v, const dmf_case *c, char *err, size_t n)
{
    linear_model *m = malloc(sizeof *m);
    if (!m) {
        snprintf(err, n, "out of memory");
        return NULL;
    }
    dmf_linear_aero_init(&m->lin, v, c->g);
    m->g = c->g;
    return m;
}

static int linear_loads(void *self, double t, const double *U, dmf_loads *out)
{
    (void)t;
    const linear_model *m = self;
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    vec3 v_B = m3_mul_v(&R, dmf_state_vel(U));
    vec3 g_B = m3_mul_v(&R, v3(0, 0, -m->g));
    vec3 F_fm, M_fm;
    dmf_linear_aero_fm(&m->lin, dmf_body_to_fm(v_B), dmf_body_to_fm(dmf_state_omega(U)),
                       dmf_body_to_fm(g_B), &F_fm, &M_fm);
    out->force_I = m3_tmul_v(&R, dmf_fm_to_body(F_fm));
    out->moment_B = dmf_fm_to_body(M_fm);
    return 0;
}

static int linear_advance(void *self, double t, const double *U)
{
    (void)self; (void)t; (void)U;
    return 0;
}

static void linear_destroy(void *self) { free(self); }

const dmf_aero_type dmf_aero_linear = {
    "linear", "option 1: linear stability derivatives about (u0, theta0)", 1, 1,
    linear_create, linear_loads, linear_advance, linear_destroy, NULL, NULL,
};
