/* sim.c - the stepping loop.  No allocation, printing or string work
 * inside it: the trace is reserved before the loop starts. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/sim.h"
#include "dmf/vars.h"

/* A state is "runaway" past these: far beyond any vehicle this tool models,
 * and well before doubles overflow. */
#define RUNAWAY_SPEED 1e6  /* m/s */
#define RUNAWAY_RATE 1e6   /* rad/s */

/* The air at altitude z into sim->inputs (and *air); -1 with sim->err
 * outside the atmosphere model. */
static int air_at(dmf_sim *sim, double z, dmf_air *air)
{
    sim->air_failed = dmf_air_at(sim->cas.atmosphere, sim->vehicle.rho, z, air, sim->err, sizeof sim->err) != 0;
    sim->inputs.rho = air->rho;
    return sim->air_failed ? -1 : 0;
}

/* The right-hand side the stepper sees: the air, aero loads, then rigid body. */
static int sim_rhs_loads(dmf_sim *sim, double t, const double *U, double *dU, dmf_loads *L, dmf_air *air)
{
    memset(L, 0, sizeof *L); /* models fill only what they have */
    L->model = sim->cas.aero;
    dmf_sim_inputs_at(sim, t);
    if (air_at(sim, U[DMF_Z], air) != 0) return -1;
    if (sim->aero_type->loads(sim->aero, t, U, &sim->inputs, L) != 0) return -1;
    /* The thrust is no aerodynamic load: it goes to the body only. */
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    vec3 thrust_I = m3_tmul_v(&R, v3(-sim->inputs.controls.thrust, 0, 0));
    dmf_body_rhs(&sim->body, U, v3_add(L->force_I, thrust_I), L->moment_B, dU);
    if (sim->cas.captive) /* a wind-tunnel run: the body moves on at its initial velocity */
        for (int i = DMF_U; i < DMF_NSTATE; i++) dU[i] = 0;
    return 0;
}

static int sim_rhs(void *ctx, double t, const double *U, double *dU)
{
    dmf_loads L;
    dmf_air air;
    return sim_rhs_loads(ctx, t, U, dU, &L, &air);
}

dmf_recording dmf_recording_for(const dmf_settings *s, const dmf_vehicle *v, const dmf_case *c)
{
    if (s->store_every > 0) return (dmf_recording){s->store_every, 0};
    if (!isnan(s->store_dt)) return (dmf_recording){0, s->store_dt};
    double interval = 0.02; /* 50 per second: the drone's 200 s in 10 001 samples */
    const dmf_aero_type *aero = dmf_aero_models[c->aero];
    if (aero->motion_period) {
        dmf_aero_setup setup = dmf_aero_setup_of(v, c);
        double period = aero->motion_period(&setup);
        if (period > 0 && period / 50 < interval) interval = period / 50;
    }
    return (dmf_recording){0, interval};
}

dmf_sim *dmf_sim_create(const dmf_vehicle *v, const dmf_case *c, dmf_recording recording,
                        char *err, size_t errlen)
{
    return dmf_sim_create_reporting(v, c, recording, NULL, err, errlen);
}

dmf_sim *dmf_sim_create_reporting(const dmf_vehicle *v, const dmf_case *c, dmf_recording recording,
                                  const dmf_progress *progress, char *err, size_t errlen)
{
    const dmf_aero_type *aero = dmf_aero_models[c->aero];
    const dmf_stepper_type *stepper = dmf_steppers[c->stepper];
    if (stepper->needs_trial && !aero->trial_ok) {
        snprintf(err, errlen, "stepper %s evaluates trial states, which aero model %s cannot: "
                 "use euler, ab2, ab3 or ab4", stepper->name, aero->name);
        return NULL;
    }
    if (dmf_vehicle_check(v, err, errlen) != 0) return NULL;
    dmf_sim *sim = calloc(1, sizeof *sim);
    if (!sim) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    sim->vehicle = *v;
    sim->cas = *c;
    sim->body = (dmf_body){v->m, v->Ix, v->Iy, v->Iz, v->Ixz, c->g};
    sim->aero_type = aero;
    dmf_aero_setup setup = dmf_aero_setup_of(&sim->vehicle, &sim->cas);
    setup.progress = progress;
    snprintf(err, errlen, "aero model %s could not be built", aero->name); /* unless it says why */
    sim->aero = aero->create(&setup, err, errlen);
    if (!sim->aero) {
        free(sim);
        return NULL;
    }
    if (dmf_sim_inputs_init(sim, err, errlen) != 0) {
        dmf_sim_free(sim);
        return NULL;
    }
    sim->stepper = stepper;
    dmf_stepper_reset(&sim->st, aero->trial_ok);
    sim->st.cfg = dmf_case_stepper_cfg(&sim->cas, c->stepper);
    dmf_case_initial_state(c, sim->now.U);
    if (air_at(sim, sim->now.U[DMF_Z], &sim->now.air) != 0) {
        snprintf(err, errlen, "%s (init.z)", sim->err);
        dmf_sim_free(sim);
        return NULL;
    }
    sim->recording = recording;
    sim->last_recorded = -1;
    return sim;
}

void dmf_sim_free(dmf_sim *sim)
{
    if (!sim) return;
    sim->aero_type->destroy(sim->aero);
    dmf_sim_inputs_free(sim);
    free(sim->trace.s);
    free(sim);
}

void dmf_sim_restore(dmf_sim *sim, double t, long step, const double U[DMF_NSTATE])
{
    memcpy(sim->now.U, U, sizeof sim->now.U);
    sim->now.t = t;
    sim->step = step;
    sim->now_loads_ok = 0;
    sim->diverged = 0;
    sim->trace.n = 0;
    sim->last_recorded = -1;
    sim->next_interval = 0;
    dmf_stepper_reset(&sim->st, sim->aero_type->trial_ok);
    sim->st.cfg = dmf_case_stepper_cfg(&sim->cas, sim->cas.stepper);
}

int dmf_sim_current_loads(dmf_sim *sim)
{
    if (sim->now_loads_ok) return 0;
    if (sim_rhs_loads(sim, sim->now.t, sim->now.U, sim->dU, &sim->now.loads, &sim->now.air) != 0) {
        if (sim->air_failed) return -1; /* sim->err says why */
        const char *why = sim->aero_type->error ? sim->aero_type->error(sim->aero) : NULL;
        snprintf(sim->err, sizeof sim->err, "aero model %s failed at t = %.6g s%s%.180s",
                 sim->aero_type->name, sim->now.t, why ? ": " : "", why ? why : "");
        return -1;
    }
    sim->now.controls = sim->inputs.controls;
    sim->now.wind = dmf_wind_at(&sim->inputs, sim->now.t, dmf_state_pos(sim->now.U));
    sim->now_loads_ok = 1;
    return 0;
}

static int recording_on(const dmf_recording *r) { return r->every > 0 || r->interval > 0; }

/* How many whole recording intervals lie in t.  t is dt * step exactly,
 * so which steps are kept depends on dt and the interval only; the
 * tolerance keeps t = 0.02 s at 0.001-s steps on its multiple. */
static long intervals_in(const dmf_sim *sim)
{
    return (long)floor((sim->now.t + 1e-6 * sim->cas.dt) / sim->recording.interval);
}

/* Is the current step one the recording keeps? */
static int record_due(const dmf_sim *sim)
{
    const dmf_recording *r = &sim->recording;
    if (r->every > 0) return sim->step % r->every == 0;
    return r->interval > 0 && intervals_in(sim) >= sim->next_interval;
}

static void record(dmf_sim *sim)
{
    if (!recording_on(&sim->recording) || sim->last_recorded == sim->step) return;
    if (sim->trace.n == sim->trace.cap) return; /* reserved before the loop; never grows here */
    sim->trace.s[sim->trace.n++] = sim->now;
    sim->last_recorded = sim->step;
    if (sim->recording.interval > 0) sim->next_interval = intervals_in(sim) + 1;
}

int dmf_sim_reserve(dmf_sim *sim, long nsteps)
{
    if (dmf_sim_inputs_reserve(sim, nsteps) != 0) return -1;
    const dmf_recording *r = &sim->recording;
    if (!recording_on(r)) return 0;
    double per_step = r->every > 0 ? 1.0 / (double)r->every
                      : sim->cas.dt >= r->interval ? 1.0 : sim->cas.dt / r->interval;
    double more = (double)nsteps * per_step + 2;
    if (sim->trace.n + more <= sim->trace.cap) return 0;
    size_t need = sim->trace.n + more > DMF_TRACE_MAX ? 0 : sim->trace.n + (size_t)more;
    dmf_sample *s = need == 0 ? NULL : realloc(sim->trace.s, need * sizeof *s);
    if (!s) {
        /* What would keep half the limit: a store.dt when it rules, else a
         * store.every within its range (or store.dt instead). */
        double fit_dt = (double)nsteps * sim->cas.dt / ((double)DMF_TRACE_MAX / 2);
        double fit_every = ceil((double)nsteps / ((double)DMF_TRACE_MAX / 2));
        char advice[128];
        if (r->every > 0 && fit_every <= 1e9)
            snprintf(advice, sizeof advice, "`set store.every %.0f` or more, or `set store.every 0` "
                     "and a store.dt of %.3g s or more", fit_every, fit_dt);
        else
            snprintf(advice, sizeof advice, "%s`set store.dt %.3g` or more (s between samples)",
                     r->every > 0 ? "`set store.every 0` and " : "", fit_dt);
        snprintf(sim->err, sizeof sim->err, "%ld steps would keep %.3g samples in memory, more than "
                 "the %.3g a run may: %s", nsteps, (double)sim->trace.n + more, (double)DMF_TRACE_MAX,
                 advice);
        return -1;
    }
    sim->trace.s = s;
    sim->trace.cap = need;
    return 0;
}

static int state_ok(const double *U)
{
    double sum = 0;
    for (int i = 0; i < DMF_NSTATE; i++) sum += U[i];
    if (!isfinite(sum)) return 0;
    double v2 = U[DMF_U] * U[DMF_U] + U[DMF_V] * U[DMF_V] + U[DMF_W] * U[DMF_W];
    double w2 = U[DMF_P] * U[DMF_P] + U[DMF_Q] * U[DMF_Q] + U[DMF_R] * U[DMF_R];
    return v2 < RUNAWAY_SPEED * RUNAWAY_SPEED && w2 < RUNAWAY_RATE * RUNAWAY_RATE;
}

/* Has the run reached one of its stop rules at the current state?  The
 * condition needs the loads, which the next step needs anyway. */
static int stop_due(dmf_sim *sim)
{
    if (sim->stop.ground && sim->now.U[DMF_Z] < 0) {
        sim->stopped = DMF_STOP_GROUND;
        /* A case that starts at z = 0 was most likely given no altitude. */
        snprintf(sim->stop_msg, sizeof sim->stop_msg, "reached the ground at t = %.6g s (z = %.3g m "
                 "after the step); %s", sim->now.t, sim->now.U[DMF_Z],
                 sim->cas.z == 0 ? "the case started at z = 0 m: `set init.z` gives it an altitude, "
                                   "`set stop.ground off` flies on (then `reset`)"
                                 : "`set stop.ground off` and `reset` fly on below z = 0");
        return 1;
    }
    if (!sim->stop.until || dmf_sim_current_loads(sim) != 0) return 0; /* the loop reports a failure */
    double var[DMF_NVARS];
    dmf_vars_eval(&sim->now, &sim->vehicle, var);
    if (!sim->stop.until(sim->stop.ctx, var)) return 0;
    sim->stopped = DMF_STOP_CONDITION;
    snprintf(sim->stop_msg, sizeof sim->stop_msg, "stopped at t = %.6g s: %.200s", sim->now.t, sim->stop.text);
    return 1;
}

static int call_sinks(dmf_sim *sim, const dmf_sink *sinks, int nsinks, int last)
{
    int stop = 0;
    for (int i = 0; i < nsinks; i++)
        if (last || (sinks[i].every > 0 && sim->step % sinks[i].every == 0))
            stop |= sinks[i].on_sample(sinks[i].ctx, sim);
    return stop;
}

void dmf_sim_record_due(dmf_sim *sim)
{
    if (sim->now_loads_ok && record_due(sim)) record(sim);
}

dmf_run_status dmf_sim_advance(dmf_sim *sim, long nsteps, const dmf_sink *sinks, int nsinks,
                               volatile sig_atomic_t *stop)
{
    if (sim->diverged) {
        snprintf(sim->err, sizeof sim->err,
                 "this run diverged at t = %.6g s; `reset` to start again", sim->now.t);
        return DMF_RUN_DIVERGED;
    }
    if (dmf_sim_reserve(sim, nsteps) != 0) return DMF_RUN_ERROR;
    sim->stopped = DMF_STOP_NONE;
    sim->stop_msg[0] = '\0';
    const double dt = sim->cas.dt;
    double next[DMF_NSTATE];
    dmf_run_status status = DMF_RUN_OK;
    /* A step that does not complete leaves the stepper as it was (as GSL's
     * evolve keeps y0): a multistep scheme has already pushed f_n into its
     * history, and a continued run must not count that derivative twice. */
    dmf_stepper_state before;
    for (long k = 0; k < nsteps; k++) {
        if (k == 0 && stop_due(sim)) break; /* already there: not a step more */
        if (dmf_sim_current_loads(sim) != 0) { status = DMF_RUN_ERROR; break; }
        dmf_sim_record_due(sim);
        before = sim->st;
        if (sim->stepper->step(sim->stepper, &sim->st, sim_rhs, sim, sim->now.t, dt,
                               sim->now.U, sim->dU, next) != 0) {
            if (!sim->air_failed)
                snprintf(sim->err, sizeof sim->err, "aero model %s failed at a trial state "
                         "near t = %.6g s", sim->aero_type->name, sim->now.t);
            sim->st = before;
            status = DMF_RUN_ERROR;
            break;
        }
        dmf_state_set_quat(next, dmf_quat_normalize(dmf_state_quat(next)));
        if (!state_ok(next)) {
            sim->diverged = 1;
            snprintf(sim->err, sizeof sim->err,
                     "diverged at t = %.6g s (step %ld): the state became %s; try a smaller "
                     "time step (dt = %g s), or see `modes` for an unstable vehicle",
                     sim->now.t + dt, sim->step + 1,
                     isfinite(next[0] + next[3] + next[6]) ? "unbounded" : "non-finite", dt);
            sim->st = before;
            status = DMF_RUN_DIVERGED;
            break;
        }
        double t_next = dt * (double)(sim->step + 1); /* no drift from repeated sums */
        dmf_sim_inputs_at(sim, t_next);
        dmf_air air;
        air_at(sim, next[DMF_Z], &air); /* the air the committed state is in (a failure: the next loads say it) */
        if (sim->aero_type->advance(sim->aero, t_next, next, &sim->inputs) != 0) {
            const char *why = sim->aero_type->error ? sim->aero_type->error(sim->aero) : NULL;
            snprintf(sim->err, sizeof sim->err, "aero model %s failed to advance at t = %.6g s%s%.180s",
                     sim->aero_type->name, t_next, why ? ": " : "", why ? why : "");
            sim->st = before;
            status = DMF_RUN_ERROR;
            break;
        }
        memcpy(sim->now.U, next, sizeof next);
        sim->now.t = t_next;
        sim->step++;
        sim->now_loads_ok = 0;
        if (nsinks && call_sinks(sim, sinks, nsinks, 0)) { status = DMF_RUN_INTERRUPTED; break; }
        if (stop && *stop) { status = DMF_RUN_INTERRUPTED; break; }
        if (stop_due(sim)) break;
    }
    /* The final state is always recorded, with its loads. */
    if (status != DMF_RUN_ERROR && dmf_sim_current_loads(sim) == 0) record(sim);
    return status;
}
