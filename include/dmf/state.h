/* state.h - the state vector U of eq. 2.32 and its layout. */
#ifndef DMF_STATE_H
#define DMF_STATE_H

#include "dmf/frames.h"

/* U = [x, y, z, uI, vI, wI, p, q, r, Q1, Q2, Q3, Q4]:
 * position and velocity of the CG in inertial axes (m, m/s), angular
 * velocity in body axes (rad/s), attitude quaternion. */
enum {
    DMF_X, DMF_Y, DMF_Z, DMF_U, DMF_V, DMF_W, DMF_P, DMF_Q, DMF_R,
    DMF_Q1, DMF_Q2, DMF_Q3, DMF_Q4, DMF_NSTATE
};

static inline vec3 dmf_state_pos(const double *U) { return v3(U[DMF_X], U[DMF_Y], U[DMF_Z]); }
static inline vec3 dmf_state_vel(const double *U) { return v3(U[DMF_U], U[DMF_V], U[DMF_W]); }
static inline vec3 dmf_state_omega(const double *U) { return v3(U[DMF_P], U[DMF_Q], U[DMF_R]); }
static inline quat dmf_state_quat(const double *U)
{
    quat q = {U[DMF_Q1], U[DMF_Q2], U[DMF_Q3], U[DMF_Q4]};
    return q;
}
static inline void dmf_state_set_quat(double *U, quat q)
{
    U[DMF_Q1] = q.q1; U[DMF_Q2] = q.q2; U[DMF_Q3] = q.q3; U[DMF_Q4] = q.q4;
}

/* Mass properties (body axes, XZ plane of symmetry) and gravity. */
typedef struct {
    double m;                 /* kg */
    double Ix, Iy, Iz, Ixz;   /* kg m^2 */
    double g;                 /* m/s^2, along -Z inertial */
} dmf_body;

/* dU/dt of eq. 2.33-2.44 and 2.13 for the aerodynamic force (inertial
 * axes, N) and moment about the CG (body axes, N m); gravity is added. */
void dmf_body_rhs(const dmf_body *b, const double *U, vec3 force_I, vec3 moment_B, double *dU);

#endif
