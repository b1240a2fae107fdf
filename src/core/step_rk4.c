/* step_rk4.c - classical fourth-order Runge-Kutta.  Four evaluations per
 * step, three of them at trial states: only for models that allow it. */
#include <string.h>
#include "dmf/stepper.h"

int dmf_rk4_from_k1(dmf_stepper_state *s, dmf_rhs_fn f, void *ctx, double t, double dt,
                    const double *y, double *y_out)
{
    double *yt = s->ytmp;
    for (int i = 0; i < DMF_NSTATE; i++) yt[i] = y[i] + 0.5 * dt * s->k[0][i];
    if (f(ctx, t + 0.5 * dt, yt, s->k[1]) != 0) return -1;
    for (int i = 0; i < DMF_NSTATE; i++) yt[i] = y[i] + 0.5 * dt * s->k[1][i];
    if (f(ctx, t + 0.5 * dt, yt, s->k[2]) != 0) return -1;
    for (int i = 0; i < DMF_NSTATE; i++) yt[i] = y[i] + dt * s->k[2][i];
    if (f(ctx, t + dt, yt, s->k[3]) != 0) return -1;
    for (int i = 0; i < DMF_NSTATE; i++)
        y_out[i] = y[i] + dt / 6 * (s->k[0][i] + 2 * s->k[1][i] + 2 * s->k[2][i] + s->k[3][i]);
    return 0;
}

static int rk4_step(const dmf_stepper_type *type, dmf_stepper_state *s, dmf_rhs_fn f,
                    void *ctx, double t, double dt, const double *y, const double *fy,
                    double *y_out)
{
    (void)type;
    memcpy(s->k[0], fy, sizeof s->k[0]);
    return dmf_rk4_from_k1(s, f, ctx, t, dt, y, y_out);
}

const dmf_stepper_type dmf_step_rk4 = {
    .name = "rk4", .help = "classical Runge-Kutta 4 (needs a model that allows trial states)",
    .order = 4, .needs_trial = 1, .step = rk4_step};
