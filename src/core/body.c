/* body.c - rigid-body equations of motion (seed eq. 2.33-2.44, 2.13).
 *
 * Translation is integrated in inertial axes, rotation in body axes with
 * the full Ix, Iy, Iz, Ixz inertia (XZ plane of symmetry).  Euler's
 * equations, written in any right-handed body frame:
 *   L = Ix p' - Ixz (r' + p q) + (Iz - Iy) q r
 *   M = Iy q' + (Ix - Iz) p r + Ixz (p^2 - r^2)
 *   N = Iz r' - Ixz (p' - q r) + (Iy - Ix) p q
 * (seed eq. 2.7 prints Ix r' where Iz r' is meant.)  The p', r' pair is
 * solved exactly, which is what eq. 2.33 and 2.35 do with Ix', Iz', Ixz'. */
#include "dmf/state.h"

void dmf_body_rhs(const dmf_body *b, const double *U, vec3 F, vec3 M, double *dU)
{
    double p = U[DMF_P], q = U[DMF_Q], r = U[DMF_R];
    double det = b->Ix * b->Iz - b->Ixz * b->Ixz;
    double a = M.x + b->Ixz * p * q - (b->Iz - b->Iy) * q * r;
    double c = M.z - b->Ixz * q * r - (b->Iy - b->Ix) * p * q;

    dU[DMF_X] = U[DMF_U];
    dU[DMF_Y] = U[DMF_V];
    dU[DMF_Z] = U[DMF_W];
    dU[DMF_U] = F.x / b->m;
    dU[DMF_V] = F.y / b->m;
    dU[DMF_W] = F.z / b->m - b->g;
    dU[DMF_P] = (b->Iz * a + b->Ixz * c) / det;
    dU[DMF_Q] = (M.y - (b->Ix - b->Iz) * p * r - b->Ixz * (p * p - r * r)) / b->Iy;
    dU[DMF_R] = (b->Ixz * a + b->Ix * c) / det;

    quat dq = dmf_quat_rate(dmf_state_quat(U), v3(p, q, r));
    dU[DMF_Q1] = dq.q1;
    dU[DMF_Q2] = dq.q2;
    dU[DMF_Q3] = dq.q3;
    dU[DMF_Q4] = dq.q4;
}
