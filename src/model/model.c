/* model.c - vehicles and cases: defaults, the models' slots, checks. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include "dmf/param.h"
#include "dmf/state.h"

void *dmf_vehicle_aero_cfg(const dmf_vehicle *v, int aero_id)
{
    return (void *)v->aero[aero_id].bytes;
}

void *dmf_case_aero_cfg(const dmf_case *c, int aero_id)
{
    return (void *)c->aero_cfg[aero_id].bytes;
}

void *dmf_case_stepper_cfg(const dmf_case *c, int stepper_id)
{
    return (void *)c->stepper_cfg[stepper_id].bytes;
}

dmf_airframe dmf_vehicle_airframe(const dmf_vehicle *v)
{
    dmf_airframe a = {v->m, v->Ix, v->Iy, v->Iz, v->Ixz, v->S, v->b, v->c, v->rho};
    return a;
}

dmf_aero_setup dmf_aero_setup_of(const dmf_vehicle *v, const dmf_case *c)
{
    dmf_aero_setup su = {v->name, dmf_vehicle_airframe(v), dmf_vehicle_aero_cfg(v, c->aero),
                         dmf_case_aero_cfg(c, c->aero), c->dt, c->g, c->captive, {0}, NULL};
    dmf_case_initial_state(c, su.U0);
    return su;
}

void dmf_derivatives(const dmf_vehicle *v, double g, double out[DMF_NDERIV],
                     double computed[DMF_NDERIV])
{
    dmf_airframe a = dmf_vehicle_airframe(v);
    dmf_linear_derivatives(&a, dmf_vehicle_linear(v), g, out, computed);
}

void dmf_vehicle_defaults(dmf_vehicle *v, const char *name)
{
    memset(v, 0, sizeof *v);
    dmf_param_defaults(DMF_SCOPE_VEHICLE, v);
    snprintf(v->name, sizeof v->name, "%s", name);
}

void dmf_case_defaults(dmf_case *c, const char *name)
{
    memset(c, 0, sizeof *c);
    dmf_param_defaults(DMF_SCOPE_CASE, c);
    snprintf(c->name, sizeof c->name, "%s", name);
}

void dmf_settings_defaults(dmf_settings *s)
{
    memset(s, 0, sizeof *s);
    dmf_param_defaults(DMF_SCOPE_SETTINGS, s);
}

void dmf_case_initial_state(const dmf_case *c, double *U)
{
    U[DMF_X] = c->x; U[DMF_Y] = c->y; U[DMF_Z] = c->z;
    U[DMF_U] = c->uI; U[DMF_V] = c->vI; U[DMF_W] = c->wI;
    U[DMF_P] = c->p; U[DMF_Q] = c->q; U[DMF_R] = c->r;
    dmf_state_set_quat(U, dmf_quat_from_euler(c->phi, c->theta, c->psi));
}

int dmf_vehicle_check(const dmf_vehicle *v, char *err, size_t errlen)
{
    if (!(v->Ix * v->Iz > v->Ixz * v->Ixz)) {
        snprintf(err, errlen,
                 "vehicle '%s': Ix Iz must exceed Ixz^2 (Ix=%g, Iz=%g, Ixz=%g kg m^2)", v->name,
                 v->Ix, v->Iz, v->Ixz);
        return -1;
    }
    /* Published inertias are rounded: a planar mass distribution has
     * Iz = Ix + Iy exactly (the drone's table C.1 misses by 1e-4). */
    double tol = 1e-3 * (v->Ix + v->Iy + v->Iz);
    if (!(v->Ix + v->Iy + tol >= v->Iz && v->Iy + v->Iz + tol >= v->Ix &&
          v->Ix + v->Iz + tol >= v->Iy)) {
        snprintf(err, errlen,
                 "vehicle '%s': inertia violates the triangle inequality (Ix=%g, Iy=%g, "
                 "Iz=%g kg m^2)", v->name, v->Ix, v->Iy, v->Iz);
        return -1;
    }
    return 0;
}
