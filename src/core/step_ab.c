/* step_ab.c - explicit Adams-Bashforth steppers of order 1 (Euler) to 4.
 * One right-hand-side evaluation per step, at the committed state, so they
 * also serve aerodynamic models that cannot be evaluated at trial states.
 *
 * Start-up: ab2 takes one Euler step first, exactly as the seed does
 * (eq. 2.20).  ab3 and ab4 start with RK4 steps when the model allows
 * trial states (which keeps their full order), otherwise with the lower-
 * order Adams-Bashforth formulas (order then drops to 2 globally). */
#include <string.h>
#include "dmf/stepper.h"

static const double ab_beta[DMF_AB_MAX][DMF_AB_MAX] = {
    {1.0},
    {3.0 / 2, -1.0 / 2},
    {23.0 / 12, -16.0 / 12, 5.0 / 12},
    {55.0 / 24, -59.0 / 24, 37.0 / 24, -9.0 / 24},
};

static int ab_step(const dmf_stepper_type *type, dmf_stepper_state *s, dmf_rhs_fn f,
                   void *ctx, double t, double dt, const double *y, const double *fy,
                   double *y_out)
{
    /* Shift the history and put f_n in front. */
    memmove(s->hist[1], s->hist[0], sizeof s->hist[0] * (DMF_AB_MAX - 1));
    memcpy(s->hist[0], fy, sizeof s->hist[0]);
    if (s->nhist < DMF_AB_MAX) s->nhist++;

    int k = s->nhist < type->ab_steps ? s->nhist : type->ab_steps;
    if (k < type->ab_steps && type->rk4_start && s->trial_ok) {
        memcpy(s->k[0], s->hist[0], sizeof s->k[0]);
        return dmf_rk4_from_k1(s, f, ctx, t, dt, y, y_out);
    }
    const double *beta = ab_beta[k - 1];
    for (int i = 0; i < DMF_NSTATE; i++) {
        double acc = 0;
        for (int j = 0; j < k; j++) acc += beta[j] * s->hist[j][i];
        y_out[i] = y[i] + dt * acc;
    }
    return 0;
}

const dmf_stepper_type dmf_step_euler = {
    .name = "euler", .help = "explicit Euler (Adams-Bashforth 1), first order",
    .order = 1, .step = ab_step, .ab_steps = 1};
const dmf_stepper_type dmf_step_ab2 = {
    .name = "ab2", .help = "Adams-Bashforth 2 with an Euler first step (the seed's eq. 2.19-2.20)",
    .order = 2, .step = ab_step, .ab_steps = 2};
const dmf_stepper_type dmf_step_ab3 = {
    .name = "ab3", .help = "Adams-Bashforth 3, RK4 start-up where the model allows it",
    .order = 3, .step = ab_step, .ab_steps = 3, .rk4_start = 1};
const dmf_stepper_type dmf_step_ab4 = {
    .name = "ab4", .help = "Adams-Bashforth 4, RK4 start-up where the model allows it",
    .order = 4, .step = ab_step, .ab_steps = 4, .rk4_start = 1};
