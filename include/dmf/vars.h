/* vars.h - the variable list: every quantity `print`, `watch`, the store
 * and plots can name, with its unit and frame, derived from a sample.
 * The core's variables come first, then every aero model's outputs (in
 * registry order); an output of a model other than the run's is NaN
 * (NULL in the store): that model did not fly. */
#ifndef DMF_VARS_H
#define DMF_VARS_H

#include "dmf/descriptor.h"
#include "dmf/model.h"
#include "dmf/sim.h"

/* The core's variables: X(name, unit, frame, help). */
#define DMF_CORE_VARIABLES(X)                                                           \
    X(t, "s", "-", "time")                                                              \
    X(x, "m", "inertial", "CG position along X")                                        \
    X(y, "m", "inertial", "CG position along Y")                                        \
    X(z, "m", "inertial", "CG position along Z (up)")                                   \
    X(uI, "m/s", "inertial", "CG velocity along X")                                     \
    X(vI, "m/s", "inertial", "CG velocity along Y")                                     \
    X(wI, "m/s", "inertial", "CG velocity along Z (up)")                                \
    X(uB, "m/s", "body", "CG velocity along X body (aft; forward flight is negative)")  \
    X(vB, "m/s", "body", "CG velocity along Y body (starboard)")                        \
    X(wB, "m/s", "body", "CG velocity along Z body (up)")                               \
    X(p, "deg/s", "body", "roll rate about X body")                                     \
    X(q, "deg/s", "body", "pitch rate about Y body")                                    \
    X(r, "deg/s", "body", "yaw rate about Z body")                                      \
    X(q1, "", "-", "quaternion, vector part 1")                                         \
    X(q2, "", "-", "quaternion, vector part 2")                                         \
    X(q3, "", "-", "quaternion, vector part 3")                                         \
    X(q4, "", "-", "quaternion, scalar part")                                           \
    X(phi, "deg", "body", "bank angle (3-2-1 Euler, about X body)")                     \
    X(theta, "deg", "body", "pitch angle (3-2-1 Euler), nose up positive")              \
    X(psi, "deg", "body", "heading angle (3-2-1 Euler, about Z inertial)")              \
    X(alpha, "deg", "body", "angle of attack of the air-relative velocity, atan2(-wA, -uA) in body axes") \
    X(gamma, "deg", "inertial", "air-relative flight-path angle, climb positive: asin((wI - wzI) / vT)") \
    X(vT, "m/s", "-", "airspeed |v - wind|")                                            \
    X(FxI, "N", "inertial", "aerodynamic force along X")                                \
    X(FyI, "N", "inertial", "aerodynamic force along Y")                                \
    X(FzI, "N", "inertial", "aerodynamic force along Z")                                \
    X(FxB, "N", "body", "aerodynamic force along X body")                               \
    X(FyB, "N", "body", "aerodynamic force along Y body")                               \
    X(FzB, "N", "body", "aerodynamic force along Z body")                               \
    X(L, "N m", "body", "aerodynamic rolling moment about X body")                      \
    X(M, "N m", "body", "aerodynamic pitching moment about Y body (nose up positive)")  \
    X(N, "N m", "body", "aerodynamic yawing moment about Z body")                       \
    X(CL, "", "wind", "lift coefficient: force normal to the airspeed in the XZ body plane") \
    X(CD, "", "wind", "drag coefficient: force opposite the airspeed")                  \
    X(CM, "", "body", "pitching-moment coefficient M / (q S c)")                        \
    X(CXI, "", "inertial", "FxI / (q S)")                                               \
    X(CZI, "", "inertial", "FzI / (q S)")                                               \
    X(CXB, "", "body", "FxB / (q S): positive aft (drag in forward flight)")            \
    X(CZB, "", "body", "FzB / (q S): positive up")                                      \
    X(LD, "", "wind", "aerodynamic efficiency L/D = CL / CD (0 when CD = 0)")          \
    X(de, "deg", "body", "elevator deflection applied (set value + schedule)")         \
    X(da, "deg", "body", "aileron deflection applied")                                  \
    X(dr, "deg", "body", "rudder deflection applied")                                   \
    X(thrust, "N", "body", "thrust applied, along the forward body axis")              \
    X(flap_f, "Hz", "wing", "flapping frequency applied (flap.f + schedule)")           \
    X(flap_h0, "m", "wing", "heave amplitude applied")                                  \
    X(flap_theta0, "deg", "wing", "pitch amplitude applied")                            \
    X(flap_thetaM, "deg", "wing", "mean pitch applied")                                 \
    X(flap_phase, "deg", "wing", "pitch phase applied")                                 \
    X(wxI, "m/s", "inertial", "wind at the CG along X")                                 \
    X(wyI, "m/s", "inertial", "wind at the CG along Y")                                 \
    X(wzI, "m/s", "inertial", "wind at the CG along Z (up)")                            \
    X(vG, "m/s", "-", "ground speed |v|")                                               \
    X(gammaG, "deg", "inertial", "ground-relative flight-path angle: asin(wI / vG)")          \
    X(rho, "kg/m^3", "-", "air density at the CG (the case's atmosphere)")                  \
    X(Tair, "K", "-", "air temperature at the CG")                                       \
    X(pair, "Pa", "-", "air pressure at the CG")                                        \
    X(a, "m/s", "-", "speed of sound at the CG")                                         \
    X(mach, "", "-", "Mach number vT / a")

enum dmf_core_var {
#define DMF_VAR_ENUM(name, unit, frame, help) DMF_VAR_##name,
    DMF_CORE_VARIABLES(DMF_VAR_ENUM)
#undef DMF_VAR_ENUM
    DMF_NCORE_VARS
};

/* Every variable: a compile-time count, for buffers of one value each. */
#define DMF_NVARS (DMF_NCORE_VARS + DMF_AERO_NOUT_TOTAL)

const dmf_var *dmf_var_at(int i);   /* 0 <= i < DMF_NVARS */
int dmf_var_find(const char *name); /* index, or -1 */

/* All variables of one sample at once (out has DMF_NVARS entries);
 * coefficients use the local density rho and the vehicle's S and c. */
void dmf_vars_eval(const dmf_sample *s, const dmf_vehicle *v, double out[DMF_NVARS]);

#endif
