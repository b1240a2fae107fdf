/* run.h - the run layer, between the prompt and the solvers: a workspace
 * holds the session's vehicles, cases and settings, the current run and
 * the database; one function advances the current run with the caller's
 * sinks (watch, live plot, progress), stops it on Ctrl-C, and stores it.
 * `run`, `step`, `rerun`, later trim and sweeps, tests and benchmarks use
 * it without the prompt.  Nothing here prints: messages come back in
 * buffers and in dmf_run_result. */
#ifndef DMF_RUN_H
#define DMF_RUN_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include "dmf/model.h"
#include "dmf/param.h"
#include "dmf/sim.h"
#include "dmf/store.h"

typedef enum { DMF_VEHICLES, DMF_CASES } dmf_kind;

typedef struct {
    dmf_vehicle *vehicles;
    int nvehicles, vehicle;       /* count, index in use */
    dmf_case *cases;
    int ncases, cas;
    dmf_settings settings;
    dmf_sim *sim;                 /* current run, NULL until needed */
    int sim_stale;                /* vehicle, case or settings changed since sim was built */
    int sim_switched;             /* another vehicle or case is current: the next run is new */
    dmf_vehicle began_vehicle;    /* the current vehicle and case as they were when the */
    dmf_case began_case;          /* current run began: what `set` changed since (dmf_ws_edits) */
    int edits_noted;              /* the prompt said that this run's edits wait for a reset */
    dmf_store *store;             /* NULL until first needed, or when it cannot open */
    char db_path[1024];           /* --db, DYMOFLAPS_DB, or ./dymoflaps.db */
    int db_failed;                /* do not retry until dmf_ws_open_db */
    char db_failed_why[1024];
    int64_t run_id;               /* stored run of the current sim, 0: none yet */
    size_t run_written;           /* trace samples already in the database */
    int sim_detached;             /* current sim is a loaded run: not stored */
    int aero_warned;              /* the aero model's warning was given for this run */
    /* A long set-up (the aero model's matrices): the caller's display of
     * its progress (report NULL: none; called with stage NULL when it
     * ends), and the signal that stopped the last one (0: none). */
    dmf_progress setup_progress;
    int setup_signal;
} dmf_workspace;

/* A workspace with one default vehicle and case.  -1 only out of memory. */
int dmf_ws_init(dmf_workspace *w, const char *db_path);
void dmf_ws_free(dmf_workspace *w);

/* ---- vehicles and cases (workspace.c) ---- */
const char *dmf_kind_name(dmf_kind k);                 /* "vehicle", "case" */
int dmf_ws_count(const dmf_workspace *w, dmf_kind k);
int dmf_ws_current(const dmf_workspace *w, dmf_kind k);
void *dmf_ws_item(const dmf_workspace *w, dmf_kind k, int i); /* starts with its name */
int dmf_ws_find(const dmf_workspace *w, dmf_kind k, const char *name); /* index or -1 */
/* 1 if name is a usable vehicle or case name, else 0 with why in err. */
int dmf_ws_valid_name(dmf_kind k, const char *name, char *err, size_t n);
/* Append a copy of src (defaults when NULL) named `name`; index, or -1. */
int dmf_ws_add(dmf_workspace *w, dmf_kind k, const char *name, const void *src, char *err, size_t n);
/* Add obj, or replace the one of its name; make it current. */
int dmf_ws_put(dmf_workspace *w, dmf_kind k, const void *obj, char *err, size_t n);
void dmf_ws_use(dmf_workspace *w, dmf_kind k, int i);
int dmf_ws_delete(dmf_workspace *w, dmf_kind k, int i, char *err, size_t n);

dmf_vehicle *dmf_ws_vehicle(const dmf_workspace *w);
dmf_case *dmf_ws_case(const dmf_workspace *w);
dmf_param_target dmf_ws_target(dmf_workspace *w);
/* The current vehicle, case or a setting was edited or switched. */
void dmf_ws_changed(dmf_workspace *w);

/* The vortex-lattice kernel's threads for the runs built from now on:
 * settings.threads, or all cores when 0.  Every run this layer builds
 * applies it first. */
void dmf_ws_apply_threads(const dmf_workspace *w);

/* The current run: rebuilt from the current vehicle and case when there is
 * none, when another vehicle or case became current (a run belongs to one
 * of each), or when they or the settings were edited and it has not taken
 * a step.  A run in progress whose vehicle or case was edited is kept (the
 * edits wait for dmf_ws_reset; dmf_ws_edits names them).  NULL with err
 * when it cannot be built. */
dmf_sim *dmf_ws_sim(dmf_workspace *w, char *err, size_t n);
/* Build a run: the aero model's set-up reports to setup_progress, and
 * SIGINT (Ctrl-C), SIGTERM or SIGHUP stop it (setup_signal says which, err
 * that it was interrupted; the run is returned when its set-up had ended
 * as the signal came, else NULL).  dmf_ws_sim, dmf_ws_reset,
 * dmf_ws_rerun_prepare and dmf_ws_load_run build through it and, when a
 * signal came, return NULL or -1: the run that was current stays so (but
 * after dmf_ws_reset, which let it go; dmf_ws_sim keeps a new run whose
 * set-up had ended). */
dmf_sim *dmf_ws_build_sim(dmf_workspace *w, const dmf_vehicle *v, const dmf_case *c,
                          dmf_recording recording, char *err, size_t n);
/* A new run from the current vehicle and case at t = 0. */
dmf_sim *dmf_ws_reset(dmf_workspace *w, char *err, size_t n);
/* Make sim (built by the caller) the current run, a new one: nothing
 * stored yet, nothing waiting; the current vehicle and case are what its
 * edits are counted from. */
void dmf_ws_new_sim(dmf_workspace *w, dmf_sim *sim);
/* The parameters of the current vehicle and case whose values differ from
 * when the run in progress began (or `load run`, `rerun` made it current):
 * their count, and in buf (may be NULL) e.g. "vehicle 'default' (m, Ix) and
 * case 'default' (g)".  0 when no run is in progress (none, or no step
 * yet) or the next run is a new one (another vehicle or case is current).
 * Settings are never edits of a run. */
int dmf_ws_edits(dmf_workspace *w, char *buf, size_t n);

/* ---- the database (workspace.c) ---- */
/* Open the workspace's database if it is not; NULL with err (the session
 * goes on without one, and says so until dmf_ws_open_db). */
dmf_store *dmf_ws_store(dmf_workspace *w, char *err, size_t n);
int dmf_ws_open_db(dmf_workspace *w, const char *path, char *err, size_t n);
void dmf_ws_close_db(dmf_workspace *w);
/* A stored run was deleted: the current run is no longer stored if it was that one. */
void dmf_ws_run_deleted(dmf_workspace *w, int64_t id);

/* ---- running (run.c) ---- */
#define DMF_RUN_WARNINGS 3
#define DMF_RUN_MAX_SINKS 8 /* the caller's sinks dmf_ws_advance takes */

typedef struct {
    dmf_run_status status;
    long steps;                   /* steps taken by this call */
    int signal;                   /* SIGINT, SIGTERM or SIGHUP that stopped it; 0: none */
    double wall;                  /* s, the steps and the chunks written between them */
    double store_wall;            /* s of it and after it spent writing to the database */
    char message[512];            /* why it stopped, when status is not DMF_RUN_OK */
    int nwarnings;                /* store or model warnings, one line each */
    char warnings[DMF_RUN_WARNINGS][600];
    /* What the store holds now: the run's id (0: not stored), its samples,
     * the database file's size; store_failed: storing was asked for and
     * failed (a warning says why). */
    int64_t stored_run;
    long stored_samples;
    double file_bytes;
    int store_failed;
} dmf_run_result;

/* Warnings (the run not stored, the model's advice) reach the caller as
 * they arise, one line each, without a "warning:" prefix. */
typedef struct {
    void *ctx;
    void (*warning)(void *ctx, const char *line);
} dmf_run_hooks;

/* Advance the current run by nsteps (building it first if needed) with the
 * caller's sinks (at most DMF_RUN_MAX_SINKS); SIGINT, SIGTERM or SIGHUP stops it between steps with the
 * state kept and stored (status DMF_RUN_INTERRUPTED, res->signal says which).  With store.runs on the run is recorded
 * before the first step, written in chunks while it goes on (every half
 * second of wall time: a killed process loses at most that) and brought
 * up to date after the last.  Returns
 * 0, or -1 when the run could not start (res->message says why). */
int dmf_ws_advance(dmf_workspace *w, long nsteps, const dmf_sink *sinks, int nsinks,
                   const dmf_run_hooks *hooks, dmf_run_result *res);
/* The status an advance stores for its run (and a sweep for its point):
 * complete, interrupted, diverged, error, or stopped / ground when sim's
 * stop rules ended it; *message why (NULL for complete). */
const char *dmf_run_outcome(const dmf_run_result *res, const dmf_sim *sim, const char **message);

/* Rebuild stored run `id` from its snapshot at t = 0 as the current run,
 * to be advanced by *nsteps (its step count) and stored as a new run; or
 * make its final state current (load: continuing it is not stored).  The
 * workspace's vehicles and cases are not touched.  until (n_until bytes)
 * gets the condition of a run that stopped on it (status stopped: the
 * rerun arms it, so that it stops, and is stored, as the run did), else "". */
int dmf_ws_rerun_prepare(dmf_workspace *w, int64_t id, long *nsteps, char *until, size_t n_until,
                         char *err, size_t n);
int dmf_ws_load_run(dmf_workspace *w, int64_t id, dmf_stored_run *out, char *err, size_t n);

/* A look at the clock from a sink called after every step, about every
 * `interval` s of wall time whatever a step costs (0.1 us with option 1,
 * 0.2 ms with option 2, far more with a large lattice or on a loaded
 * machine): the steps in between are counted down.  Start it as
 * {interval, max_steps, clock now, step now, 1}. */
typedef struct {
    double interval;   /* s between looks, about */
    long max_steps;    /* steps between looks, at most */
    double last;       /* wall clock and step of the last look */
    long last_step, countdown;
} dmf_clock_looks;
/* 1 with the clock in *now when a look is due at this step, else 0. */
int dmf_clock_look(dmf_clock_looks *l, long step, double *now);

/* For a progress display: the seconds left until end_step at the rate
 * since a first look at (look_time, look_step), so that what came before
 * the steps (the set-up, the database's first write) does not count; NAN
 * before any step since that look. */
double dmf_eta_seconds(double look_time, long look_step, double now, long step, long end_step);

/* Steps to cover T seconds at dt (the last one ends at or just past T). */
long dmf_steps_for(double T, double dt);

/* ---- sweeps (sweep.c) ----
 * A sweep: every combination of the swept parameters' values (a cartesian
 * product, the first parameter varying slowest) is one point, a run of the
 * current vehicle and case with those values set, from the case's initial
 * state.  The sweep and its points live in the database (store.h); each
 * point runs in a worker process of its own, which stores its run there. */
#define DMF_SWEEP_MAX_POINTS 10000
#define DMF_SWEEP_MAX_STEPS 1e11 /* of one point, as `run` allows */
/* A worker's exit status after a point it stored as failed (diverged,
 * error) or stopped (interrupted); 0 after a complete one. */
#define DMF_SWEEP_EXIT_FAILED 10
#define DMF_SWEEP_EXIT_STOPPED 11

typedef struct {
    const dmf_param *param;
    int nvalues;
    char (*values)[DMF_TEXT_MAX]; /* as `set` takes them: "0.02", "10 kt", "rk4" */
} dmf_sweep_axis;

typedef struct {
    int naxes;
    dmf_sweep_axis axis[DMF_SWEEP_MAX_PARAMS];
    long npoints;
} dmf_sweep_spec;

/* Add a swept parameter: LIST is "v1,v2,..." or "A:B:N" (N values from A
 * to B inclusive; with log, evenly spaced in log), unit ("" for none) is
 * appended to each value.  -1 with one line in err. */
int dmf_sweep_add(dmf_sweep_spec *s, const char *param, const char *list, const char *unit, int log,
                  char *err, size_t n);
void dmf_sweep_spec_free(dmf_sweep_spec *s);

/* Store a new sweep of spec from the current vehicle, case and settings;
 * a point whose values are refused is stored at once as 'error' with why.
 * rec gives name, command, run_time (NAN: tend) and uuid ("": a new one). */
int dmf_sweep_create(dmf_workspace *w, const dmf_sweep_spec *spec, const dmf_sweep_record *rec,
                     int64_t *id, char *err, size_t n);

/* Run point `point` of a stored sweep in this process (a worker): its
 * vehicle, case and settings become current, with threads (> 0) kernel
 * threads; the run is stored and the point records it.  Returns the run's
 * status, or DMF_RUN_ERROR (recorded, err says why) when it could not run. */
dmf_run_status dmf_sweep_run_point(dmf_workspace *w, int64_t sweep, long point, long threads,
                                   char *err, size_t n);

typedef struct {
    int64_t sweep;
    long points, done, failed, running; /* done: points no longer missing, failed among them */
    long ran;                           /* done by this call */
    double elapsed, eta;                /* s; eta NAN: not known yet */
} dmf_sweep_progress;

typedef struct {
    void *ctx;
    /* The worker's command line for a point (argv NULL-terminated, its
     * strings in buf); 0, or -1. */
    int (*worker_argv)(void *ctx, int64_t sweep, long point, long threads, char **argv, int maxargs,
                       char *buf, size_t n);
    void (*progress)(void *ctx, const dmf_sweep_progress *p); /* about twice a second, and at the end */
    void (*warning)(void *ctx, const char *line);             /* a worker died: which, how (may be NULL) */
} dmf_sweep_hooks;

typedef struct {
    dmf_sweep_progress last;
    int signal;                          /* SIGINT, SIGTERM or SIGHUP that stopped it; 0: none */
    char status[16];                     /* the sweep's: complete or interrupted */
} dmf_sweep_outcome;

/* Run the missing points (pending, interrupted, killed; only those from
 * first to last when last > 0) of a stored sweep in `jobs` worker processes at a time, each given cores / workers kernel
 * threads.  SIGINT, SIGTERM or SIGHUP stops the workers (their runs stored
 * as interrupted); a worker that dies is seen and its point marked
 * 'killed'.  The sweep ends 'complete' or 'interrupted'.  -1 when it cannot
 * start (err). */
int dmf_sweep_execute(dmf_workspace *w, int64_t sweep, int jobs, long first, long last,
                      const dmf_sweep_hooks *hooks, dmf_sweep_outcome *out, char *err, size_t n);

/* Cores this process may use (within a Slurm task, its CPUs). */
int dmf_sweep_cores(void);

/* ---- sweeps on Slurm (slurm.c) ---- */
/* The current vehicle, case and store.* settings as a command script that
 * rebuilds them exactly (vehicle new, case new, set lines). */
int dmf_ws_write_session(dmf_workspace *w, FILE *f, char *err, size_t n);

#define DMF_SLURM_MAX_TASKS 1000 /* array tasks at most (Slurm's MaxArraySize is 1001 by default) */
typedef struct {
    long tasks, per_task, cpus;   /* array tasks, points per task (the last may have fewer), CPUs per task */
    long max_steps;               /* of the points */
    double step_cost;             /* s per step on one thread here, the largest of the probes */
    double trim_cost;             /* s of a point's trim (`sweep ... trim`), the largest of the probes */
    double seconds;               /* --time per task */
    long mem_mb;                  /* --mem per task */
} dmf_slurm_plan;
/* `sweep ... trim`: v and c with their trim (the glide of `trim`) written
 * in (init.*, the freed control), as `trim` leaves them; -1 with trim's message. */
int dmf_sweep_trim(dmf_vehicle *v, dmf_case *c, char *err, size_t n);

/* The job array for spec's points run for run_time (NAN: each point's
 * tend), each trimmed first when trim is 1. */
int dmf_slurm_plan_for(dmf_workspace *w, const dmf_sweep_spec *spec, double run_time, int trim,
                       dmf_slurm_plan *plan, char *err, size_t n);

#endif
