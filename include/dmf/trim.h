/* trim.h - trimmed flight of a vehicle and case, found on the model as
 * `run` flies it (the same sim, the same aero model, the same wake):
 *
 *   steady   the wings-level, unaccelerated flight: d(uB, wB, q)/dt = 0 at
 *            q = 0, by Newton's method on the accelerations of the state
 *            at t = 0 (for aero uvlm, the prerolled wake of steady flight
 *            at the case's dt and wake settings);
 *   periodic for a flapping wing: the body state x = (uB, wB, q, theta) at
 *            the start of a cycle that the one-period map P gives back,
 *            P(x) = x, by shooting (Newton on P(x) - x, the Jacobian by
 *            finite differences once, then Broyden's updates).
 *
 * `modes trim` builds on this: dmf_trim_cycle_map is the map whose
 * Jacobian is the monodromy matrix, dmf_trim_write_state puts a
 * (perturbed) body state into a case, and dmf_trim_sim gives the run at a
 * cycle start with the wake in its periodic regime.  Nothing here prints. */
#ifndef DMF_TRIM_H
#define DMF_TRIM_H

#include <stddef.h>
#include "dmf/model.h"
#include "dmf/param.h"
#include "dmf/sim.h"

/* The body state of a longitudinal flight: uB, wB (m/s, body axes: X aft,
 * Z up), q (rad/s), theta (rad). */
enum { DMF_TRIM_UB, DMF_TRIM_WB, DMF_TRIM_Q, DMF_TRIM_THETA, DMF_TRIM_NX };

/* What a trim fixes and frees. */
typedef enum {
    DMF_TRIM_GLIDE, /* controls as set; free: vT, alpha, gamma */
    DMF_TRIM_SPEED, /* vT fixed; free: alpha, gamma and the elevator (tail.incidence; option 1: de) */
    DMF_TRIM_GAMMA, /* gamma fixed; free: vT, alpha and the thrust (input thrust, along the body axis) */
} dmf_trim_kind;

typedef struct {
    dmf_trim_kind kind;
    double vT;               /* m/s, for DMF_TRIM_SPEED */
    double gamma;            /* rad, for DMF_TRIM_GAMMA (climb positive) */
} dmf_trim_request;

#define DMF_TRIM_MAXEQ 4

typedef struct {
    int periodic;            /* a flapping wing: values at the start of a cycle */
    double period;           /* s (periodic) */
    double vT, alpha, gamma, theta, q; /* m/s, rad, rad, rad, rad/s */
    double x[DMF_TRIM_NX];   /* the body state (uB, wB, q, theta) */
    const dmf_param *control; /* the freed control (NULL: none), its value in SI */
    double control_value;
    double mean_vT, mean_alpha, mean_gamma, mean_theta; /* periodic: over the cycle */
    /* The equations and their residuals at the trim: "duB/dt" in m/s^2 ...
     * (steady) or "uB(T) - uB(0)" in m/s ... (periodic), SI (rad). */
    int neq;
    const char *eq_name[DMF_TRIM_MAXEQ], *eq_unit[DMF_TRIM_MAXEQ];
    double residual[DMF_TRIM_MAXEQ];
    int eq_angle[DMF_TRIM_MAXEQ];      /* residual is an angle or a rate: shown in deg */
    int iterations;          /* Newton steps */
    long evaluations;        /* residual evaluations (sims built; periodic: periods flown) */
    int impulsive_start;     /* aero uvlm with uvlm.start impulsive: the trim used the
                              * prerolled wake; a run from it begins with a transient */
    dmf_vehicle vehicle;     /* the vehicle and case with the trim written in: */
    dmf_case cas;            /* init.* (and the freed control) */
} dmf_trim_result;

/* Trim vehicle v flying case c.  Returns 0 with the result, or -1 with one
 * line in err: why no trim is possible (aero none, a captive case, a
 * combination that has no control to free), or which equation could not
 * be satisfied, the closest point reached and which unknown hit its
 * bound.  v and c are not changed. */
int dmf_trim(const dmf_vehicle *v, const dmf_case *c, const dmf_trim_request *rq,
             dmf_trim_result *out, char *err, size_t errlen);


/* Write a wings-level body state x into c's init.uI, init.wI, init.q and
 * init.theta (init.vI, init.p, init.r and init.phi to 0; heading and
 * position kept). */
void dmf_trim_write_state(dmf_case *c, const double x[DMF_TRIM_NX]);

/* Fly case c from its initial state (t = 0) for ncycles periods T: the body
 * state at the start of each cycle, x[0 .. ncycles] (interpolated at t = k T
 * exactly, cubic Hermite between the steps around it), and the mean vT,
 * alpha, gamma, theta over each cycle, means[0 .. ncycles - 1] (may be
 * NULL).  P(x[0]) = x[1] is the one-period map.  0, or -1 with err. */
int dmf_trim_cycle_map(const dmf_vehicle *v, const dmf_case *c, double T, int ncycles,
                       double (*x)[DMF_TRIM_NX], double (*means)[4], char *err, size_t errlen);

/* The run from trim r (t = 0, the prerolled wake), for a periodic trim
 * flown `cycles` whole periods further: the wake then in its periodic
 * regime.  It stands at the first step at or past cycles T (less than one
 * dt later; dmf_sim_restore puts a perturbed body state there with the
 * wake kept); U_start receives the state at cycles T exactly.  cycles = 0,
 * or a steady trim: the run at t = 0.  Recording off; the caller frees it.
 * NULL with err. */
dmf_sim *dmf_trim_sim(const dmf_trim_result *r, int cycles, double U_start[DMF_NSTATE],
                      char *err, size_t errlen);

/* Fly sim on from its current time t0 for n periods T: it stops at the
 * first step at or past t0 + n T; U_end receives the state at t0 + n T
 * exactly (cubic Hermite between the steps around it).  0, or -1 with
 * sim->err. */
int dmf_trim_fly_periods(dmf_sim *sim, double T, int n, double U_end[DMF_NSTATE]);

#endif
