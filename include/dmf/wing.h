/* wing.h - a flapping wing as a value: its geometry (a vehicle's) and its
 * prescribed kinematics relative to the body (a case's), each with its own
 * parameter rows under a prefix.  A model that flies a wing keeps these
 * structs in its configuration and lists the rows with the prefix it
 * chooses ("wing." and "flap." today; "wingL." for a second wing later). */
#ifndef DMF_WING_H
#define DMF_WING_H

#include "dmf/descriptor.h"
#include "dmf/uvlm.h"

typedef struct {
    long nx, ny;        /* chordwise and spanwise vortex rings */
    int spacing;        /* spanwise panel edges: dmf_uvlm_spacing (uniform, cosine) */
    double dist;        /* quarter chord aft of the CG, m (table 2.1 dw) */
    double incidence;   /* installation angle alpha_wI, rad */
} dmf_wing_geometry;

/* Heave h = h0 sin(w t), pitch Theta = ThetaM + Theta0 sin(w t + Phi),
 * w = 2 pi f (seed section 2.4.2). */
typedef struct {
    double h0, f;                 /* heave amplitude m, frequency Hz */
    double thetaM, theta0, phase; /* mean pitch, amplitude, phase of the pitch ahead, rad */
    double pivot;                 /* pitch axis, chord fraction from the leading edge */
} dmf_wing_kinematics;

/* Parameter rows of a wing geometry at member M of struct T (vehicle scope). */
#define DMF_WING_GEOMETRY_PARAMS(PREFIX, T, M)                                                \
    DMF_PARAM_INT(PREFIX "nx", DMF_SCOPE_VEHICLE, T, M.nx, "", 4, 1, 64,                      \
                  "option 2: chordwise vortex rings"),                                        \
    DMF_PARAM_INT(PREFIX "ny", DMF_SCOPE_VEHICLE, T, M.ny, "", 20, 1, 400,                    \
                  "option 2: spanwise vortex rings"),                                         \
    DMF_PARAM_CHOICE(PREFIX "spacing", DMF_SCOPE_VEHICLE, T, M.spacing, dmf_uvlm_spacing_names, \
                     "cosine", "option 2: spanwise panel edges: cosine (finer at the tips) or uniform"), \
    DMF_PARAM_REAL(PREFIX "dist", DMF_SCOPE_VEHICLE, T, M.dist, "m", 0.008, -100, 100, 0,     \
                   "option 2: wing quarter chord aft of the CG (table 2.1 dw)"),              \
    DMF_PARAM_ANGLE(PREFIX "incidence", DMF_SCOPE_VEHICLE, T, M.incidence, 0, -30, 30,        \
                    "option 2: wing installation angle alpha_wI")

/* Parameter rows of a wing kinematics at member M of struct T (case scope). */
#define DMF_WING_KINEMATICS_PARAMS(PREFIX, T, M)                                              \
    DMF_PARAM_REAL(PREFIX "h0", DMF_SCOPE_CASE, T, M.h0, "m", 0, 0, 100, 0,                   \
                   "option 2: heave amplitude h0"),                                           \
    DMF_PARAM_REAL(PREFIX "f", DMF_SCOPE_CASE, T, M.f, "Hz", 0, 0, 1000, 0,                   \
                   "option 2: heave and pitch frequency f (w = 2 pi f; the seed's k = w c / U)"), \
    DMF_PARAM_ANGLE(PREFIX "thetaM", DMF_SCOPE_CASE, T, M.thetaM, 0, -45, 45,                 \
                    "option 2: mean pitch ThetaM"),                                           \
    DMF_PARAM_ANGLE(PREFIX "theta0", DMF_SCOPE_CASE, T, M.theta0, 0, 0, 45,                   \
                    "option 2: pitch amplitude Theta0"),                                      \
    DMF_PARAM_ANGLE(PREFIX "phase", DMF_SCOPE_CASE, T, M.phase, 0, -360, 360,                 \
                    "option 2: phase Phi of the pitch ahead of the heave"),                   \
    DMF_PARAM_REAL(PREFIX "pivot", DMF_SCOPE_CASE, T, M.pivot, "", 0.25, 0, 1, 0,             \
                   "option 2: pitch axis, chord fraction from the leading edge")

#endif
