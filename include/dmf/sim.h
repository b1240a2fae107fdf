/* sim.h - one simulation run: the vehicle and case snapshot it started
 * from, the aero model instance, the stepper and its history, the state,
 * and an in-memory trace.  Create, advance, free; nothing global.  The
 * loop knows nothing of terminals or databases: it calls sinks. */
#ifndef DMF_SIM_H
#define DMF_SIM_H

#include <signal.h>
#include <stddef.h>
#include "dmf/aero.h"
#include "dmf/atmosphere.h"
#include "dmf/model.h"
#include "dmf/stepper.h"
#include "dmf/wind.h"

/* One recorded instant: everything the variable list derives from. */
typedef struct {
    double t;
    double U[DMF_NSTATE];
    dmf_loads loads;
    dmf_controls controls;  /* the inputs applied (set values + schedules) */
    vec3 wind;              /* the wind at the CG, inertial, m/s */
    dmf_air air;            /* the atmosphere at the CG */
} dmf_sample;

typedef struct {
    dmf_sample *s;
    size_t n, cap;
} dmf_trace;

/* Most samples one run keeps in memory (about 300 bytes each: 3 GB). */
#define DMF_TRACE_MAX ((size_t)10000000)

typedef enum {
    DMF_RUN_OK,          /* all requested steps done */
    DMF_RUN_INTERRUPTED, /* a sink or the stop flag asked to stop */
    DMF_RUN_DIVERGED,    /* the state became non-finite or ran away */
    DMF_RUN_ERROR,       /* the aero model failed; message in sim->err */
} dmf_run_status;

typedef struct dmf_sim dmf_sim;

/* How a run may end before its steps are done, checked after every step;
 * a run that ends so returns DMF_RUN_OK with sim->stopped saying why.  A
 * sim from dmf_sim_create has none: the run layer arms the ground from the
 * case (stop.ground), `run until` sets the condition. */
typedef struct {
    int ground;                                /* stop once z < 0 */
    int (*until)(void *ctx, const double *var); /* 1: stop (var: every variable, dmf_vars_eval) */
    void *ctx;
    char text[256];                            /* the condition as given (the store keeps it) */
} dmf_stop_rules;

typedef enum { DMF_STOP_NONE, DMF_STOP_CONDITION, DMF_STOP_GROUND } dmf_stop_reason;

/* What a run keeps in its trace (and the store): every `every`-th step
 * when every > 0, else one sample per `interval` s of simulated time (the
 * first step at or past each multiple of it) when interval > 0, else
 * nothing; and always the last state. */
typedef struct {
    long every;
    double interval; /* s */
} dmf_recording;

/* The recording the session's store.every and store.dt ask for, store.dt
 * auto resolved: 0.02 s (50 samples per second of flight), or 1/50 of the
 * period of the aero model's prescribed motion (a flapping wing) when that
 * is shorter. */
dmf_recording dmf_recording_for(const dmf_settings *s, const dmf_vehicle *v, const dmf_case *c);

/* Called after every `every`-th step (and after the last one) with the
 * current sample.  Return nonzero to stop the run. */
typedef struct {
    void *ctx;
    long every;
    int (*on_sample)(void *ctx, dmf_sim *sim); /* may call dmf_sim_current_loads */
} dmf_sink;

struct dmf_sim {
    dmf_vehicle vehicle;            /* snapshot the run started from */
    dmf_case cas;
    dmf_body body;
    const dmf_aero_type *aero_type;
    void *aero;
    const dmf_stepper_type *stepper;
    dmf_stepper_state st;
    dmf_inputs inputs;              /* controls and wind handed to the aero model */
    dmf_schedule schedule[DMF_NINPUTS]; /* the case's input.NAME, parsed */
    double flap_set[DMF_NFLAP];     /* the case's flap.* values (SI) the flap schedules add to */
    dmf_wind_field wind;            /* the case's gust field */
    long step;                      /* steps taken */
    dmf_sample now;                 /* current state; loads valid if now_loads_ok */
    int now_loads_ok;
    double dU[DMF_NSTATE];          /* derivative at `now` when now_loads_ok */
    int diverged;                   /* the run cannot go on; reset needed */
    dmf_recording recording;
    long last_recorded;             /* step of the last trace sample, -1: none */
    long next_interval;             /* by interval: the multiple of it the next sample is due at */
    dmf_trace trace;
    dmf_stop_rules stop;
    dmf_stop_reason stopped;        /* why the last advance ended early (NONE: it did not) */
    char stop_msg[256];             /* and what it says about it */
    int air_failed;                 /* the last loads failed for the atmosphere (err says why) */
    char err[256];
};

/* Build a run from a vehicle and a case at t = 0.  Returns NULL with a
 * message in err when the combination cannot run (e.g. rk4 with a model
 * that allows no trial states, an impossible inertia). */
dmf_sim *dmf_sim_create(const dmf_vehicle *v, const dmf_case *c, dmf_recording recording,
                        char *err, size_t errlen);
/* The same, the aero model's set-up reporting to progress (may be NULL),
 * which may cancel it (NULL, err from the model). */
dmf_sim *dmf_sim_create_reporting(const dmf_vehicle *v, const dmf_case *c, dmf_recording recording,
                                  const dmf_progress *progress, char *err, size_t errlen);
void dmf_sim_free(dmf_sim *sim);

/* Take up to nsteps steps.  The stop flag (may be NULL) is polled every
 * step.  The state stays consistent whatever the status: on divergence it
 * is the last finite state. */
dmf_run_status dmf_sim_advance(dmf_sim *sim, long nsteps, const dmf_sink *sinks, int nsinks,
                               volatile sig_atomic_t *stop);

/* Make room in the trace for nsteps more steps (dmf_sim_advance does it
 * too; call it first to fail before anything starts).  -1: sim->err says
 * why and what store.every would fit. */
int dmf_sim_reserve(dmf_sim *sim, long nsteps);

/* Make sim->now.loads valid (evaluates the model once if needed). */
int dmf_sim_current_loads(dmf_sim *sim);
/* Record the current state in the trace now if its sample is due (the
 * loads current: dmf_sim_current_loads), as the next step would before it
 * steps: a sink that writes the trace (the store's chunks) then has the
 * sample of the state it writes. */
void dmf_sim_record_due(dmf_sim *sim);

/* The run's inputs (sim_inputs.c): the case's schedules parsed and
 * checked against the aero model, the gust field built (-1 with err);
 * their values at t into sim->inputs; the Dryden record made long enough
 * for nsteps more (-1 with sim->err); freed. */
int dmf_sim_inputs_init(dmf_sim *sim, char *err, size_t errlen);
void dmf_sim_inputs_at(dmf_sim *sim, double t);
/* The controls at t (set values + schedules), and whether the run has any
 * input at all (a control set or scheduled, a gust). */
void dmf_sim_controls_at(const dmf_sim *sim, double t, dmf_controls *c);
int dmf_sim_has_inputs(const dmf_sim *sim);
int dmf_sim_inputs_reserve(dmf_sim *sim, long nsteps);
void dmf_sim_inputs_free(dmf_sim *sim);

/* Put a run at a given instant (a stored run's final state).  The stepper
 * starts afresh from there; the trace is emptied. */
void dmf_sim_restore(dmf_sim *sim, double t, long step, const double U[DMF_NSTATE]);


#endif
