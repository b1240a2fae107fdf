/* stepper.h - time integrators behind one interface (GSL odeiv2 style).
 * A stepper advances y (DMF_NSTATE values) by one step dt using a right-
 * hand side f that has no side effects.  Multistep schemes keep their
 * derivative history in dmf_stepper_state; nothing is allocated. */
#ifndef DMF_STEPPER_H
#define DMF_STEPPER_H

#include "dmf/descriptor.h"
#include "dmf/state.h"

#define DMF_AB_MAX 4

/* Right-hand side: dydt = f(t, y).  Returns 0, or nonzero when it cannot
 * be evaluated (the step then fails and y_out is not written). */
typedef int (*dmf_rhs_fn)(void *ctx, double t, const double *y, double *dydt);

typedef struct {
    double hist[DMF_AB_MAX][DMF_NSTATE]; /* f_n, f_n-1, ... (newest first) */
    int nhist;                           /* valid rows of hist */
    int trial_ok;                        /* f may be evaluated at trial states */
    double k[4][DMF_NSTATE], ytmp[DMF_NSTATE];
    const void *cfg;                     /* the stepper's configuration (its parameters) */
} dmf_stepper_state;

typedef struct dmf_stepper_type {
    const char *name;
    const char *help;
    int order;        /* global order of accuracy */
    int needs_trial;  /* evaluates f at trial states: needs a model that allows it */
    /* One step from (t, y), whose derivative fy = f(t, y) the caller has
     * already evaluated (it also wants the loads there).  Writes y_out,
     * never y.  Returns 0, or nonzero when f failed at a trial state. */
    int (*step)(const struct dmf_stepper_type *type, dmf_stepper_state *s, dmf_rhs_fn f,
                void *ctx, double t, double dt, const double *y, const double *fy,
                double *y_out);
    int ab_steps;     /* Adams-Bashforth steps (0: not a multistep scheme) */
    int rk4_start;    /* start-up steps by RK4 when the model allows trials */
    /* Its parameters: case scope, offsets into its configuration struct
     * (dmf_stepper_state.cfg points to it during a run).  None so far. */
    const dmf_param *params;
    int nparams;
} dmf_stepper_type;

/* The registry, in the order `help steppers` lists them: adding a stepper
 * is a file defining `const dmf_stepper_type dmf_step_ID` and a row here. */
#define DMF_STEPPERS(X) X(euler) X(ab2) X(ab3) X(ab4) X(rk4)

enum dmf_stepper_id {
#define DMF_STEPPER_ENUM(id) DMF_STEPPER_ID_##id,
    DMF_STEPPERS(DMF_STEPPER_ENUM)
#undef DMF_STEPPER_ENUM
    DMF_NSTEPPERS
};

extern const dmf_stepper_type *const dmf_steppers[]; /* by enum dmf_stepper_id, NULL-terminated */
extern const char *const dmf_stepper_names[];
const dmf_stepper_type *dmf_stepper_find(const char *name);

/* A fresh start: no history, no configuration (the caller sets cfg). */
void dmf_stepper_reset(dmf_stepper_state *s, int trial_ok);

/* Classical RK4 with k1 = f(t, y) already in s->k[0]. */
int dmf_rk4_from_k1(dmf_stepper_state *s, dmf_rhs_fn f, void *ctx, double t, double dt,
                    const double *y, double *y_out);

#endif
