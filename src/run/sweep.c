/* sweep.c - parameter sweeps: the points of a cartesian product of value
 * lists, stored as a sweep; each point run by a worker process of its own
 * (the same program, started with posix_spawn), the workers watched and
 * stopped from here.  Workers are processes, not threads or forks of this
 * one: each opens the database afresh (SQLite connections must not cross
 * a fork), starts from the stored sweep alone (as a Slurm task does), and
 * a worker that dies takes nothing else with it. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include "dmf/clock.h"
#include "dmf/run.h"
#include "dmf/trim.h"

extern char **environ;

/* ---- the points ---------------------------------------------------------------- */

void dmf_sweep_spec_free(dmf_sweep_spec *s)
{
    for (int i = 0; i < s->naxes; i++) free(s->axis[i].values);
    memset(s, 0, sizeof *s);
}

static int parse_number(const char *text, size_t len, double *out)
{
    char buf[64], *end;
    if (len == 0 || len >= sizeof buf) return -1;
    memcpy(buf, text, len);
    buf[len] = '\0';
    *out = strtod(buf, &end);
    return *end || !isfinite(*out) ? -1 : 0;
}

/* "A:B:N": N values from A to B inclusive, evenly spaced (in log when log). */
static int range_values(const char *list, int log, double **vals, int *nvals, char *err, size_t n)
{
    const char *c1 = strchr(list, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    double a, b, count;
    if (!c2 || strchr(c2 + 1, ':') || parse_number(list, (size_t)(c1 - list), &a) != 0 ||
        parse_number(c1 + 1, (size_t)(c2 - c1 - 1), &b) != 0 ||
        parse_number(c2 + 1, strlen(c2 + 1), &count) != 0)
        return snprintf(err, n, "'%.60s' is not A:B:N (numbers A and B, a count N)", list), -1;
    if (count != floor(count) || count < 1 || count > DMF_SWEEP_MAX_POINTS)
        return snprintf(err, n, "'%.60s': N is a count of values from 1 to %d", list, DMF_SWEEP_MAX_POINTS), -1;
    if (log && !(a > 0 && b > 0))
        return snprintf(err, n, "'%.60s' log: A and B must be > 0", list), -1;
    *nvals = (int)count;
    *vals = malloc(sizeof **vals * (size_t)*nvals);
    if (!*vals) return snprintf(err, n, "out of memory"), -1;
    for (int i = 0; i < *nvals; i++) {
        double f = *nvals > 1 ? (double)i / (*nvals - 1) : 0;
        (*vals)[i] = log ? a * pow(b / a, f) : *nvals > 1 ? (a * (*nvals - 1 - i) + b * i) / (*nvals - 1) : a;
    }
    return 0;
}

static int set_value(dmf_sweep_axis *ax, int i, const char *text, const char *unit, char *err, size_t n)
{
    int len = snprintf(ax->values[i], DMF_TEXT_MAX, "%s%s%s", text, unit[0] ? " " : "", unit);
    if (len >= DMF_TEXT_MAX) return snprintf(err, n, "value '%.40s...' is too long", text), -1;
    return 0;
}

static int axis_values(dmf_sweep_axis *ax, const char *list, const char *unit, int log, char *err, size_t n)
{
    const dmf_param *p = ax->param;
    if (strchr(list, ':')) {
        if (p->type == DMF_P_CHOICE || p->type == DMF_P_TEXT)
            return snprintf(err, n, "%s is a choice: list its values (v1,v2,...), not A:B:N", p->name), -1;
        double *vals;
        if (range_values(list, log, &vals, &ax->nvalues, err, n) != 0) return -1;
        ax->values = malloc(sizeof *ax->values * (size_t)ax->nvalues);
        int rc = ax->values ? 0 : (snprintf(err, n, "out of memory"), -1);
        for (int i = 0; rc == 0 && i < ax->nvalues; i++) {
            /* 15 digits: a decimal grid as meant (0.02, not the 0.019999999999999997
             * of its arithmetic); `set` reads the text back */
            char text[32];
            snprintf(text, sizeof text, "%.15g", p->type == DMF_P_INT ? round(vals[i]) : vals[i]);
            rc = set_value(ax, i, text, unit, err, n);
        }
        free(vals);
        return rc;
    }
    if (log) return snprintf(err, n, "log goes with A:B:N, not with a list of values"), -1;
    int count = 1;
    for (const char *c = list; *c; c++) count += *c == ',';
    if (count > DMF_SWEEP_MAX_POINTS) return snprintf(err, n, "more than %d values", DMF_SWEEP_MAX_POINTS), -1;
    ax->values = malloc(sizeof *ax->values * (size_t)count);
    if (!ax->values) return snprintf(err, n, "out of memory"), -1;
    const char *start = list;
    for (int i = 0; i < count; i++) {
        const char *end = strchr(start, ',');
        size_t len = end ? (size_t)(end - start) : strlen(start);
        char text[DMF_TEXT_MAX];
        if (len == 0) return snprintf(err, n, "'%.60s' has an empty value (v1,v2,...)", list), -1;
        if (len >= sizeof text) return snprintf(err, n, "a value of '%.40s...' is too long", list), -1;
        memcpy(text, start, len);
        text[len] = '\0';
        if (set_value(ax, i, text, unit, err, n) != 0) return -1;
        ax->nvalues = i + 1;
        start = end ? end + 1 : start + len;
    }
    return 0;
}

int dmf_sweep_add(dmf_sweep_spec *s, const char *param, const char *list, const char *unit, int log,
                  char *err, size_t n)
{
    const dmf_param *p = dmf_param_find(param);
    if (!p) return snprintf(err, n, "unknown parameter '%.60s' (`help parameters` lists them)", param), -1;
    if (!strcmp(p->name, "threads"))
        return snprintf(err, n, "threads is not swept: a sweep gives each worker cores / jobs (the "
                         "results do not depend on it)"), -1;
    if (s->naxes == DMF_SWEEP_MAX_PARAMS)
        return snprintf(err, n, "at most %d swept parameters", DMF_SWEEP_MAX_PARAMS), -1;
    for (int i = 0; i < s->naxes; i++)
        if (s->axis[i].param == p) return snprintf(err, n, "%s is swept twice", p->name), -1;
    dmf_sweep_axis *ax = &s->axis[s->naxes];
    memset(ax, 0, sizeof *ax);
    ax->param = p;
    s->naxes++; /* from here on freed with the spec */
    if (axis_values(ax, list, unit, log, err, n) != 0) return -1;
    long total = s->npoints ? s->npoints : 1;
    if ((double)total * ax->nvalues > DMF_SWEEP_MAX_POINTS)
        return snprintf(err, n, "more than %d points in all", DMF_SWEEP_MAX_POINTS), -1;
    s->npoints = total * ax->nvalues;
    return 0;
}

/* The values of point k (from 0), the first axis varying slowest. */
static void point_values(const dmf_sweep_spec *s, long k, const char *values[DMF_SWEEP_MAX_PARAMS])
{
    for (int j = s->naxes - 1; j >= 0; j--) {
        const dmf_sweep_axis *ax = &s->axis[j];
        values[j] = ax->values[k % ax->nvalues];
        k /= ax->nvalues;
    }
}

/* Apply a point's values to t; -1 with "NAME: why" for the first refused. */
static int apply_values(const dmf_sweep_value *v, int nv, dmf_param_target t, char *err, size_t n)
{
    for (int j = 0; j < nv; j++) {
        char why[512];
        const dmf_param *p = dmf_param_find(v[j].name);
        if (!p) return snprintf(err, n, "%s: no such parameter in this dymoflaps", v[j].name), -1;
        if (dmf_param_set(p, t, v[j].text, why, sizeof why) != 0) return snprintf(err, n, "%.500s", why), -1;
    }
    return 0;
}

int dmf_sweep_create(dmf_workspace *w, const dmf_sweep_spec *spec, const dmf_sweep_record *in,
                     int64_t *id, char *err, size_t n)
{
    dmf_store *st = dmf_ws_store(w, err, n);
    if (!st) return -1;
    dmf_sweep_point *points = calloc((size_t)spec->npoints, sizeof *points);
    if (!points) return snprintf(err, n, "out of memory for %ld points", spec->npoints), -1;
    dmf_sweep_record rec = *in;
    const dmf_vehicle *v = dmf_ws_vehicle(w);
    const dmf_case *c = dmf_ws_case(w);
    snprintf(rec.vehicle_name, sizeof rec.vehicle_name, "%s", v->name);
    snprintf(rec.case_name, sizeof rec.case_name, "%s", c->name);
    rec.points = spec->npoints;
    for (long k = 0; k < spec->npoints; k++) {
        dmf_sweep_point *pt = &points[k];
        const char *texts[DMF_SWEEP_MAX_PARAMS];
        point_values(spec, k, texts);
        pt->point = k + 1;
        pt->nvalues = spec->naxes;
        for (int j = 0; j < spec->naxes; j++) {
            dmf_sweep_value *x = &pt->values[j];
            const dmf_param *p = spec->axis[j].param;
            snprintf(x->name, sizeof x->name, "%s", p->name);
            snprintf(x->unit, sizeof x->unit, "%s", p->unit);
            snprintf(x->text, sizeof x->text, "%s", texts[j]);
            x->value = NAN;
        }
        /* Each value checked on copies, as the worker will set it. */
        dmf_vehicle cv = *v;
        dmf_case cc = *c;
        dmf_settings cs = w->settings;
        dmf_param_target t = {&cv, &cc, &cs};
        if (apply_values(pt->values, pt->nvalues, t, pt->message, sizeof pt->message) != 0) {
            snprintf(pt->status, sizeof pt->status, "error");
            continue;
        }
        snprintf(pt->status, sizeof pt->status, "pending");
        for (int j = 0; j < spec->naxes; j++) {
            const dmf_param *p = spec->axis[j].param;
            if (p->type != DMF_P_CHOICE && p->type != DMF_P_TEXT) pt->values[j].value = dmf_param_get(p, t);
        }
    }
    int rc = dmf_store_sweep_create(st, &rec, v, c, &w->settings, points, id, err, n);
    free(points);
    return rc;
}

/* ---- one point, in a worker ----------------------------------------------------- */

int dmf_sweep_trim(dmf_vehicle *v, dmf_case *c, char *err, size_t n)
{
    const dmf_trim_request glide = {.kind = DMF_TRIM_GLIDE};
    dmf_trim_result r;
    if (dmf_trim(v, c, &glide, &r, err, n) != 0) return -1; /* its message names the trim */
    *v = r.vehicle;
    *c = r.cas;
    return 0;
}

/* The point's vehicle, case and settings made current, and its steps. */
static int prepare_point(dmf_workspace *w, dmf_store *st, int64_t sweep, long point, long threads,
                         long *nsteps, char *err, size_t n)
{
    dmf_sweep_record rec;
    dmf_vehicle v;
    dmf_case c;
    dmf_settings s;
    if (dmf_store_get_sweep(st, sweep, &rec, err, n) != 0) return -1;
    if (dmf_store_sweep_base(st, sweep, &v, &c, &s, err, n) != 0) return -1;
    dmf_sweep_point *pts;
    size_t npts, k;
    if (dmf_store_sweep_points(st, sweep, &pts, &npts, err, n) != 0) return -1;
    for (k = 0; k < npts && pts[k].point != point; k++) {}
    int rc = k < npts ? 0 : (snprintf(err, n, "sweep %lld has no point %ld", (long long)sweep, point), -1);
    dmf_param_target t = {&v, &c, &s};
    if (rc == 0) rc = apply_values(pts[k].values, pts[k].nvalues, t, err, n);
    free(pts);
    if (rc != 0) return -1;
    if (threads > 0) s.threads = threads;
    s.store_runs = 1; /* a point is its stored run */
    w->settings = s;
    if (rec.trim && dmf_sweep_trim(&v, &c, err, n) != 0) return -1;
    if (dmf_ws_put(w, DMF_VEHICLES, &v, err, n) != 0 || dmf_ws_put(w, DMF_CASES, &c, err, n) != 0) return -1;
    if (!dmf_ws_reset(w, err, n)) return -1;
    double T = isnan(rec.run_time) ? c.tend : rec.run_time;
    if (!(T / c.dt <= DMF_SWEEP_MAX_STEPS))
        return snprintf(err, n, "%g s is %.3g steps of %g s: too many (at most %.0e)", T, T / c.dt, c.dt,
                        DMF_SWEEP_MAX_STEPS), -1;
    *nsteps = dmf_steps_for(T, c.dt);
    return 0;
}

dmf_run_status dmf_sweep_run_point(dmf_workspace *w, int64_t sweep, long point, long threads,
                                   char *err, size_t n)
{
    dmf_store *st = dmf_ws_store(w, err, n);
    if (!st) return DMF_RUN_ERROR;
    long nsteps;
    char why[1024], ignored[256];
    if (prepare_point(w, st, sweep, point, threads, &nsteps, why, sizeof why) != 0) {
        snprintf(err, n, "%s", why);
        dmf_store_sweep_point_set(st, sweep, point, 0, 0, "error", why, ignored, sizeof ignored);
        return DMF_RUN_ERROR;
    }
    dmf_run_result res;
    if (dmf_ws_advance(w, nsteps, NULL, 0, NULL, &res) != 0 || res.store_failed) {
        snprintf(err, n, "%s", res.store_failed && res.nwarnings ? res.warnings[0] : res.message);
        dmf_store_sweep_point_set(st, sweep, point, res.stored_run, 0, "error", err, ignored, sizeof ignored);
        return DMF_RUN_ERROR;
    }
    snprintf(err, n, "%s", res.message);
    const char *message, *status = dmf_run_outcome(&res, w->sim, &message); /* the point's is its run's */
    if (dmf_store_sweep_point_set(st, sweep, point, res.stored_run, 0, status, message, why, sizeof why) != 0) {
        snprintf(err, n, "%s", why);
        return DMF_RUN_ERROR;
    }
    return res.status;
}

/* ---- the workers ---------------------------------------------------------------- */

int dmf_sweep_cores(void)
{
    int cores = omp_get_num_procs();
    const char *slurm = getenv("SLURM_CPUS_PER_TASK"); /* a task may use its CPUs, not the node's */
    int cpus = slurm ? atoi(slurm) : 0;
    return cpus > 0 && cpus < cores ? cpus : cores;
}

static volatile sig_atomic_t stop_signal;
static void on_stop(int sig) { stop_signal = sig; }
static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};
#define NSTOP ((int)(sizeof stop_signals / sizeof stop_signals[0]))

typedef struct {
    pid_t pid;
    long point;
} worker;

/* Start a worker for point; its pid, or -1 with err. */
static pid_t spawn_worker(const dmf_sweep_hooks *hooks, int64_t sweep, long point, long threads,
                          char *err, size_t n)
{
    char *argv[32], buf[4096];
    if (hooks->worker_argv(hooks->ctx, sweep, point, threads, argv, 32, buf, sizeof buf) != 0)
        return snprintf(err, n, "cannot build the worker's command line"), -1;
    posix_spawn_file_actions_t fa;
    posix_spawnattr_t at;
    posix_spawn_file_actions_init(&fa);
    /* Its messages are in the database: nothing on our terminal. */
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
    posix_spawnattr_init(&at);
    /* A process group of its own: Ctrl-C reaches this process, which
     * stops the workers itself (once each). */
    posix_spawnattr_setpgroup(&at, 0);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    for (int i = 0; i < NSTOP; i++) sigaddset(&defaults, stop_signals[i]);
    posix_spawnattr_setsigmask(&at, &none);
    posix_spawnattr_setsigdefault(&at, &defaults);
    posix_spawnattr_setflags(&at, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    pid_t pid;
    int rc = posix_spawn(&pid, argv[0], &fa, &at, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&at);
    if (rc != 0) return snprintf(err, n, "cannot start a worker (%s): %s", argv[0], strerror(rc)), -1;
    return pid;
}

/* What a worker's end means for its point: recorded here unless the
 * worker recorded it (it exits 0, or DMF_SWEEP_EXIT_FAILED after a point
 * that failed, or DMF_SWEEP_EXIT_STOPPED after one it stopped). */
static int worker_ended(dmf_store *st, int64_t sweep, const worker *wk, int wstatus, int forwarded,
                        int *failed, const dmf_sweep_hooks *hooks)
{
    char why[256], ignored[256];
    const char *status = "error";
    *failed = 1;
    if (WIFEXITED(wstatus)) {
        int code = WEXITSTATUS(wstatus);
        if (code == 0) return *failed = 0, 0;
        if (code == DMF_SWEEP_EXIT_FAILED) return 0;
        if (code == DMF_SWEEP_EXIT_STOPPED) return *failed = 0, 1;
        snprintf(why, sizeof why, "its worker (pid %ld) exited with status %d without storing it",
                 (long)wk->pid, code);
    } else {
        int sig = WTERMSIG(wstatus);
        if (forwarded && sig == forwarded) {
            status = "interrupted";
            *failed = 0;
            snprintf(why, sizeof why, "stopped before its run began");
        } else {
            status = "killed";
            snprintf(why, sizeof why, "its worker (pid %ld) was killed by signal %d (%s)", (long)wk->pid,
                     sig, strsignal(sig));
        }
    }
    dmf_store_sweep_point_set(st, sweep, wk->point, 0, wk->pid, status, why, ignored, sizeof ignored);
    if (*failed && hooks->warning) {
        char line[400];
        snprintf(line, sizeof line, "sweep %lld: point %ld: %s", (long long)sweep, wk->point, why);
        hooks->warning(hooks->ctx, line);
    }
    return !strcmp(status, "interrupted");
}

static void sleep_ms(int ms)
{
    struct timespec ts = {0, ms * 1000000L};
    nanosleep(&ts, NULL);
}

int dmf_sweep_execute(dmf_workspace *w, int64_t sweep, int jobs, long first, long last,
                      const dmf_sweep_hooks *hooks, dmf_sweep_outcome *out, char *err, size_t n)
{
    memset(out, 0, sizeof *out);
    dmf_store *st = dmf_ws_store(w, err, n);
    if (!st) return -1;
    if (!strcmp(dmf_store_path(st), ":memory:"))
        return snprintf(err, n, "the database is in memory: the workers need a file (`db open FILE`)"), -1;
    dmf_sweep_point *pts;
    size_t npts;
    if (dmf_store_sweep_points(st, sweep, &pts, &npts, err, n) != 0) return -1;
    long *todo = malloc(sizeof *todo * (npts + 1));
    worker *running = calloc((size_t)(jobs > 0 ? jobs : 1), sizeof *running);
    if (!todo || !running) {
        free(pts), free(todo), free(running);
        return snprintf(err, n, "out of memory"), -1;
    }
    long ntodo = 0, failed = 0, done = 0;
    for (size_t k = 0; k < npts; k++) {
        int chosen = last == 0 || (pts[k].point >= first && pts[k].point <= last);
        int missing = dmf_sweep_point_missing(pts[k].status);
        if (missing && chosen) todo[ntodo++] = pts[k].point;
        done += !missing;
        failed += !missing && !dmf_sweep_point_finished(pts[k].status);
    }
    free(pts);
    dmf_sweep_progress *pr = &out->last;
    pr->sweep = sweep;
    pr->points = (long)npts;
    pr->done = done;
    pr->failed = failed;
    pr->eta = NAN;
    if (jobs > ntodo) jobs = ntodo > 0 ? (int)ntodo : 1;
    long threads = dmf_sweep_cores() / jobs;
    if (threads < 1) threads = 1;
    if (dmf_store_sweep_status(st, sweep, "running", err, n) != 0) {
        free(todo), free(running);
        return -1;
    }

    struct sigaction sa, old[NSTOP];
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    stop_signal = 0;
    for (int i = 0; i < NSTOP; i++) sigaction(stop_signals[i], &sa, &old[i]);
    double start = dmf_clock_seconds(), last_report = 0;
    long next = 0, stopped = 0;
    int nrunning = 0, forwarded = 0, rc = 0;
    while ((next < ntodo && !stop_signal && rc == 0) || nrunning > 0) {
        while (nrunning < jobs && next < ntodo && !stop_signal && rc == 0) {
            pid_t pid = spawn_worker(hooks, sweep, todo[next], threads, err, n);
            if (pid < 0) { rc = -1; break; }
            running[nrunning++] = (worker){pid, todo[next++]};
        }
        if (stop_signal && !forwarded) {
            forwarded = stop_signal;
            for (int i = 0; i < nrunning; i++) kill(running[i].pid, forwarded);
        }
        int changed = 0;
        for (int i = 0; i < nrunning; i++) {
            int wstatus;
            if (waitpid(running[i].pid, &wstatus, WNOHANG) != running[i].pid) continue;
            int point_failed;
            if (worker_ended(st, sweep, &running[i], wstatus, forwarded, &point_failed, hooks)) {
                stopped++;
            } else {
                pr->done++;
                pr->ran++;
                pr->failed += point_failed;
            }
            running[i--] = running[--nrunning];
            changed = 1;
        }
        double now = dmf_clock_seconds();
        pr->running = nrunning;
        pr->elapsed = now - start;
        long left = pr->points - pr->done;
        /* elapsed / ran is the time per point with the workers side by side */
        pr->eta = pr->ran > 0 ? pr->elapsed / (double)pr->ran * (double)left : NAN;
        if (hooks->progress && (changed || now - last_report >= 0.5)) {
            hooks->progress(hooks->ctx, pr);
            last_report = now;
        }
        if (nrunning > 0 && !changed) sleep_ms(20);
    }
    for (int i = 0; i < NSTOP; i++) sigaction(stop_signals[i], &old[i], NULL);
    free(todo);
    free(running);
    out->signal = stop_signal;
    (void)stopped;
    /* Complete when no point is missing (a killed one is: resume runs it). */
    dmf_sweep_record rec;
    char why[512];
    int missing = dmf_store_get_sweep(st, sweep, &rec, why, sizeof why) != 0 || rec.missing > 0;
    snprintf(out->status, sizeof out->status, "%s", missing ? "interrupted" : "complete");
    if (dmf_store_sweep_status(st, sweep, out->status, why, sizeof why) != 0 && rc == 0) {
        snprintf(err, n, "%s", why);
        rc = -1;
    }
    return rc;
}
