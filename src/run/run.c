/* run.c - advance the workspace's current run with the caller's sinks,
 * stop on SIGINT, SIGTERM or SIGHUP, and keep the run in the database. */
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "dmf/clock.h"
#include "dmf/run.h"

/* The signal that stopped the run or its set-up (0: none).  SIGINT
 * (Ctrl-C), SIGTERM and SIGHUP (a closed terminal) all stop a run between
 * steps, state kept and stored, and the aero model's set-up at its next
 * report; the caller decides what comes next (the prompt goes on after
 * Ctrl-C; a program exits after SIGTERM or SIGHUP). */
static volatile sig_atomic_t interrupted;
static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};
#define NSTOP ((int)(sizeof stop_signals / sizeof stop_signals[0]))

static void on_stop_signal(int sig) { interrupted = sig; }

/* Catch the stop signals while a run or a set-up goes on; then give them
 * back to whoever had them. */
static void catch_stop_signals(struct sigaction old[NSTOP])
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    interrupted = 0;
    for (int i = 0; i < NSTOP; i++) sigaction(stop_signals[i], &sa, &old[i]);
}

static void release_stop_signals(const struct sigaction old[NSTOP])
{
    for (int i = 0; i < NSTOP; i++) sigaction(stop_signals[i], &old[i], NULL);
}

static const char *stop_reason(int sig)
{
    return sig == SIGTERM ? "terminated (SIGTERM)" : sig == SIGHUP ? "hung up (SIGHUP)"
                                                                   : "interrupted by the user";
}

/* The set-up's reports: a stop signal cancels it, else the caller's display. */
static int setup_report(void *ctx, const char *stage, double done)
{
    return interrupted ? 1 : dmf_progress_report(ctx, stage, done);
}

dmf_sim *dmf_ws_build_sim(dmf_workspace *w, const dmf_vehicle *v, const dmf_case *c,
                          dmf_recording recording, char *err, size_t n)
{
    struct sigaction old[NSTOP];
    catch_stop_signals(old);
    dmf_progress watched = {&w->setup_progress, setup_report};
    dmf_sim *sim = dmf_sim_create_reporting(v, c, recording, &watched, err, n);
    /* Armed for a case that starts on or above the ground; one that starts
     * below it flies on (it was put there on purpose). */
    if (sim) sim->stop.ground = c->stop_ground && c->z >= 0;
    release_stop_signals(old);
    dmf_progress_report(&w->setup_progress, NULL, 1); /* the end: the display goes */
    w->setup_signal = interrupted;
    if (interrupted)
        snprintf(err, n, "%s during the set-up of aero %s", stop_reason(interrupted),
                 dmf_aero_models[c->aero]->name);
    return sim;
}

long dmf_steps_for(double T, double dt)
{
    /* 200 s at 0.00065 s is 307 693 steps (the last one ends just past T);
     * the tolerance keeps 10 s at 0.001 s at 10 000 steps. */
    return (long)ceil(T / dt - 1e-6);
}

int dmf_clock_look(dmf_clock_looks *l, long step, double *now)
{
    if (--l->countdown > 0) return 0;
    *now = dmf_clock_seconds();
    /* at least one step since the last look: the countdown is at least 1 */
    double per_step = (*now - l->last) / (double)(step - l->last_step);
    double ahead = per_step > 0 ? l->interval / per_step : (double)l->max_steps;
    l->countdown = ahead < 1 ? 1 : ahead > l->max_steps ? l->max_steps : (long)ahead;
    l->last = *now;
    l->last_step = step;
    return 1;
}

double dmf_eta_seconds(double look_time, long look_step, double now, long step, long end_step)
{
    if (step <= look_step) return NAN;
    return (now - look_time) / (double)(step - look_step) * (double)(end_step - step);
}

/* A warning: to the caller's hook now (a long run should not hide it until
 * it ends), and kept in the result. */
static void warn(dmf_run_result *res, const dmf_run_hooks *hooks, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void warn(dmf_run_result *res, const dmf_run_hooks *hooks, const char *fmt, ...)
{
    char line[sizeof res->warnings[0]];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    if (res->nwarnings < DMF_RUN_WARNINGS)
        memcpy(res->warnings[res->nwarnings++], line, sizeof line);
    if (hooks && hooks->warning) hooks->warning(hooks->ctx, line);
}

/* Before an advance: the run's row, status 'running', committed before the
 * first step (so a killed process leaves a consistent 'running' run). */
static void store_begin(dmf_workspace *w, dmf_run_result *res, const dmf_run_hooks *hooks)
{
    if (!w->settings.store_runs || w->sim_detached || w->run_id != 0) return;
    char err[1024];
    dmf_store *st = dmf_ws_store(w, err, sizeof err);
    double interval = w->sim->recording.interval; /* what store.dt auto resolved to */
    if (!st || dmf_store_run_begin(st, w->sim, &w->settings, interval > 0 ? interval : NAN,
                                   &w->run_id, err, sizeof err) != 0) {
        warn(res, hooks, "run not stored: %s", err);
        res->store_failed = 1;
    }
}

/* Storing while the run goes on: the samples not yet written, the state
 * and the status 'running' go in one short transaction half a second of
 * wall time after the last one or every 4096 samples, whichever comes first, so that a
 * killed process loses at most that much and other processes storing into
 * the same file never wait long for it.  A write that fails (the store
 * has already waited out a busy file) stops the chunks of this advance:
 * the final update tries once more and reports what still fails. */
#define CHUNK_WALL 0.5      /* s */
#define CHUNK_SAMPLES 4096
#define CHUNK_LOOK 0.01     /* s between looks at the clock, about */
#define CHUNK_LOOK_STEPS 4096 /* at most, between looks */

typedef struct {
    dmf_workspace *w;
    double mark;      /* wall clock of the last write's start (the wall time stored) */
    double wrote;     /* and of its end (the next chunk's clock) */
    double spent;     /* s spent writing chunks */
    dmf_clock_looks looks;
    int failed;
} store_chunks;

/* Called every step: the clock is read about every CHUNK_LOOK s. */
static int store_chunk_sink(void *ctx, dmf_sim *sim)
{
    store_chunks *c = ctx;
    double now;
    if (c->failed || !dmf_clock_look(&c->looks, sim->step, &now)) return 0;
    dmf_workspace *w = c->w;
    if (now - c->wrote < CHUNK_WALL && sim->trace.n - w->run_written < CHUNK_SAMPLES) return 0;
    if (dmf_sim_current_loads(sim) != 0) return 0; /* the loop stops on it and says why */
    /* the sample of the state this chunk writes, when one is due (else the
     * next step would record it, after a kill -9 at this chunk lost: the
     * samples one store.dt and a step short of the stored state) */
    dmf_sim_record_due(sim);
    char err[1024];
    int failed = dmf_store_run_update(w->store, w->run_id, sim, &w->run_written, "running", NULL,
                                      now - c->mark, err, sizeof err) != 0;
    double after = dmf_clock_seconds();
    c->spent += after - now;
    /* The next chunk half a second after this one's end: were it counted
     * from its start, writes slower than that (a loaded disk) would follow
     * each other with a sample or two each, and their pages would fill
     * the -wal (and the disk) without samples. */
    if (failed) {
        c->failed = 1;
    } else {
        c->mark = now;
        c->wrote = after;
    }
    return 0;
}

const char *dmf_run_outcome(const dmf_run_result *res, const dmf_sim *sim, const char **message)
{
    static const char *const status_name[] = {
        [DMF_RUN_OK] = "complete", [DMF_RUN_INTERRUPTED] = "interrupted",
        [DMF_RUN_DIVERGED] = "diverged", [DMF_RUN_ERROR] = "error"};
    static const char *const stopped_name[] = {[DMF_STOP_CONDITION] = "stopped", [DMF_STOP_GROUND] = "ground"};
    if (res->status == DMF_RUN_OK && sim && sim->stopped != DMF_STOP_NONE) {
        *message = sim->stop_msg;
        return stopped_name[sim->stopped];
    }
    *message = res->status == DMF_RUN_OK ? NULL : res->message;
    return status_name[res->status];
}

/* After an advance: the new samples, state, metrics and status in one transaction. */
static void store_update(dmf_workspace *w, double wall, dmf_run_result *res,
                         const dmf_run_hooks *hooks)
{
    if (w->run_id == 0 || !w->store) return;
    char err[1024];
    const char *message;
    const char *status = dmf_run_outcome(res, w->sim, &message);
    if (dmf_store_run_update(w->store, w->run_id, w->sim, &w->run_written, status,
                             message, wall, err, sizeof err) != 0) {
        warn(res, hooks, "run %lld not brought up to date: %s", (long long)w->run_id, err);
        res->store_failed = 1;
        char why[1100], ignored[256];
        snprintf(why, sizeof why, "its samples could not be stored: %.1000s", err);
        dmf_store_run_failed(w->store, w->run_id, why, ignored, sizeof ignored);
        return;
    }
    res->stored_run = w->run_id;
    res->stored_samples = (long)w->run_written;
    res->file_bytes = dmf_store_file_bytes(w->store);
}

int dmf_ws_advance(dmf_workspace *w, long nsteps, const dmf_sink *sinks, int nsinks,
                   const dmf_run_hooks *hooks, dmf_run_result *res)
{
    memset(res, 0, sizeof *res);
    res->status = DMF_RUN_ERROR;
    dmf_sim *sim = dmf_ws_sim(w, res->message, sizeof res->message);
    if (!sim) return -1;
    res->status = DMF_RUN_OK;
    if (nsteps <= 0) return 0;
    if (dmf_sim_reserve(sim, nsteps) != 0) {
        snprintf(res->message, sizeof res->message, "%s", sim->err);
        res->status = DMF_RUN_ERROR;
        return -1;
    }
    double before_begin = dmf_clock_seconds();
    store_begin(w, res, hooks);
    /* The caller's sinks and, when the run is stored, the chunk writer. */
    dmf_sink all[DMF_RUN_MAX_SINKS + 1];
    if (nsinks > DMF_RUN_MAX_SINKS) nsinks = DMF_RUN_MAX_SINKS;
    if (nsinks > 0) memcpy(all, sinks, sizeof *all * (size_t)nsinks);
    double start = dmf_clock_seconds();
    store_chunks chunks = {w, start, start, start - before_begin,
                           {CHUNK_LOOK, CHUNK_LOOK_STEPS, start, sim->step, 1}, 0};
    if (w->run_id != 0 && w->store) all[nsinks++] = (dmf_sink){&chunks, 1, store_chunk_sink};

    struct sigaction old[NSTOP];
    catch_stop_signals(old);
    long before = sim->step;
    res->status = dmf_sim_advance(sim, nsteps, all, nsinks, &interrupted);
    double end = dmf_clock_seconds();
    res->wall = end - start;
    release_stop_signals(old);
    res->steps = sim->step - before;
    res->signal = interrupted;
    if (res->status == DMF_RUN_INTERRUPTED)
        snprintf(res->message, sizeof res->message, "%s", stop_reason(interrupted));
    else if (res->status != DMF_RUN_OK) snprintf(res->message, sizeof res->message, "%s", sim->err);

    char why[sizeof res->warnings[0]];
    if (sim->aero_type->warning && !w->aero_warned && sim->aero_type->warning(sim->aero, why, sizeof why)) {
        warn(res, hooks, "%s", why);
        w->aero_warned = 1; /* once per run */
    }
    store_update(w, end - chunks.mark, res, hooks);
    res->store_wall = chunks.spent + (dmf_clock_seconds() - end);
    return 0;
}

static int load_stored(dmf_workspace *w, int64_t id, dmf_stored_run *r, char *err, size_t n)
{
    dmf_store *st = dmf_ws_store(w, err, n);
    return st ? dmf_store_load_run(st, id, r, err, n) : -1;
}

/* Make stored run r (id) current, rebuilt from its snapshot at t = 0. */
static int sim_from_run(dmf_workspace *w, int64_t id, const dmf_stored_run *r, char *err, size_t n)
{
    char why[256];
    dmf_ws_apply_threads(w); /* this session's, not the stored run's: results do not depend on it */
    dmf_recording rec = dmf_recording_for(&r->settings, &r->vehicle, &r->cas);
    dmf_sim *sim = dmf_ws_build_sim(w, &r->vehicle, &r->cas, rec, why, sizeof why);
    if (!sim || w->setup_signal) { /* the current run stays */
        dmf_sim_free(sim);
        snprintf(err, n, "run %lld: %s", (long long)id, why);
        return -1;
    }
    dmf_ws_new_sim(w, sim);
    return 0;
}

int dmf_ws_rerun_prepare(dmf_workspace *w, int64_t id, long *nsteps, char *until, size_t n_until,
                         char *err, size_t n)
{
    dmf_stored_run r;
    if (load_stored(w, id, &r, err, n) != 0) return -1;
    if (r.steps <= 0) {
        snprintf(err, n, "run %lld has no steps to run again (status %s: it stopped before its "
                 "first step was stored)", (long long)id, r.status);
        return -1;
    }
    if (sim_from_run(w, id, &r, err, n) != 0) return -1;
    w->sim_detached = 0; /* a rerun starts at t = 0: it is stored as a new run */
    *nsteps = r.steps;
    snprintf(until, n_until, "%s", strcmp(r.status, "stopped") == 0 ? r.stop_condition : "");
    return 0;
}

int dmf_ws_load_run(dmf_workspace *w, int64_t id, dmf_stored_run *r, char *err, size_t n)
{
    if (load_stored(w, id, r, err, n) != 0 || sim_from_run(w, id, r, err, n) != 0) return -1;
    dmf_sim_restore(w->sim, r->t, r->steps, r->U);
    w->sim_detached = 1; /* continuing it is not stored: it does not start at t = 0 */
    return 0;
}
