/* slurm.c - what a sweep needs to run on a Slurm cluster: the session's
 * vehicle and case as a command script that rebuilds them bit for bit,
 * and the job array's shape and limits (tasks, points per task, --time and
 * --mem from the points' step counts and a short calibration run). */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/clock.h"
#include "dmf/run.h"

/* One parameter as a `set` line whose value reads back exactly: reals
 * with 17 digits, angles and rates in rad and rad/s. */
static int write_set(FILE *f, const dmf_param *p, dmf_param_target t, char *err, size_t n)
{
    double si = dmf_param_get_si(p, t);
    switch (p->type) {
    case DMF_P_CHOICE: return fprintf(f, "set %s %s\n", p->name, p->choices[(int)si]) < 0;
    case DMF_P_TEXT: {
        const char *text = dmf_param_text(p, t);
        if (strpbrk(text, "\"'\n#;\\"))
            return snprintf(err, n, "%s: its text cannot be written to a script", p->name), -1;
        return fprintf(f, "set %s \"%s\"\n", p->name, text) < 0;
    }
    case DMF_P_INT: return fprintf(f, "set %s %ld\n", p->name, (long)si) < 0;
    case DMF_P_AUTO:
        if (isnan(si)) return fprintf(f, "set %s auto\n", p->name) < 0;
        return fprintf(f, "set %s %.17g\n", p->name, si) < 0;
    case DMF_P_ANGLE: return fprintf(f, "set %s %.17g rad\n", p->name, si) < 0;
    case DMF_P_RATE: return fprintf(f, "set %s %.17g rad/s\n", p->name, si) < 0;
    default: return fprintf(f, "set %s %.17g\n", p->name, si) < 0;
    }
}

int dmf_ws_write_session(dmf_workspace *w, FILE *f, char *err, size_t n)
{
    dmf_param_target t = dmf_ws_target(w);
    const dmf_vehicle *v = t.vehicle;
    const dmf_case *c = t.cas;
    int bad = fprintf(f, "# The vehicle '%s' and case '%s' of a sweep, written by dymoflaps %s: every\n"
                      "# parameter, reals to 17 digits, so that each point is bit-identical to the\n"
                      "# same sweep run on the machine that wrote it.\n", v->name, c->name, DMF_VERSION) < 0;
    static const struct { dmf_scope scope; const char *kind; } parts[] = {
        {DMF_SCOPE_VEHICLE, "vehicle"}, {DMF_SCOPE_CASE, "case"}, {DMF_SCOPE_SETTINGS, NULL}};
    for (int k = 0; k < 3 && !bad; k++) {
        const char *name = k == 0 ? v->name : c->name;
        if (parts[k].kind && strcmp(name, "default") != 0) bad |= fprintf(f, "%s new %s\n", parts[k].kind, name) < 0;
        for (int i = 0; i < dmf_param_count() && !bad; i++) {
            const dmf_param *p = dmf_param_at(i);
            if (p->scope != parts[k].scope) continue;
            /* of the settings, what the points' runs record; threads and
             * slurm.* are the task's own */
            if (p->scope == DMF_SCOPE_SETTINGS && strncmp(p->name, "store.", 6) != 0) continue;
            int rc = write_set(f, p, t, err, n);
            if (rc < 0) return -1;
            bad |= rc;
        }
    }
    if (bad) return snprintf(err, n, "cannot write the script"), -1;
    return 0;
}

/* The cost of one step of a point's run, s (one thread), from a short run. */
static double step_cost(const dmf_vehicle *v, const dmf_case *c, const dmf_settings *s, long steps)
{
    char why[256];
    dmf_sim *sim = dmf_sim_create(v, c, dmf_recording_for(s, v, c), why, sizeof why);
    if (!sim) return NAN;
    double start = dmf_clock_seconds(), wall = 0;
    long done = 0;
    while (done < steps && wall < 0.2) {
        long k = steps - done < 50 ? steps - done : 50;
        if (dmf_sim_advance(sim, k, NULL, 0, NULL) != DMF_RUN_OK) break;
        done += k;
        wall = dmf_clock_seconds() - start;
    }
    dmf_sim_free(sim);
    return done > 0 ? wall / (double)done : NAN;
}

/* The wall time of a point's trim, s (one thread). */
static double trim_cost(const dmf_vehicle *v, const dmf_case *c)
{
    dmf_vehicle tv = *v;
    dmf_case tc = *c;
    char why[1024];
    double start = dmf_clock_seconds();
    dmf_sweep_trim(&tv, &tc, why, sizeof why); /* a failing trim costs its iterations too */
    return dmf_clock_seconds() - start;
}

int dmf_slurm_plan_for(dmf_workspace *w, const dmf_sweep_spec *spec, double run_time, int trim,
                       dmf_slurm_plan *plan, char *err, size_t n)
{
    memset(plan, 0, sizeof *plan);
    plan->cpus = 1; /* one point per CPU packs a cluster best: the points are independent */
    plan->per_task = (spec->npoints + DMF_SLURM_MAX_TASKS - 1) / DMF_SLURM_MAX_TASKS;
    plan->tasks = (spec->npoints + plan->per_task - 1) / plan->per_task;
    double samples = 0;
    long probe[3] = {0, spec->npoints / 2, spec->npoints - 1}; /* the first, middle and last point */
    omp_set_num_threads(1);
    for (long k = 0; k < spec->npoints; k++) {
        dmf_vehicle v = *dmf_ws_vehicle(w);
        dmf_case c = *dmf_ws_case(w);
        dmf_settings s = w->settings;
        dmf_param_target t = {&v, &c, &s};
        long rest = k, refused = 0;
        for (int j = spec->naxes - 1; j >= 0; j--) {
            const dmf_sweep_axis *ax = &spec->axis[j];
            char why[256];
            refused |= dmf_param_set(ax->param, t, ax->values[rest % ax->nvalues], why, sizeof why) != 0;
            rest /= ax->nvalues;
        }
        if (refused) continue; /* stored as an error, not run */
        double T = isnan(run_time) ? c.tend : run_time;
        if (!(T / c.dt <= DMF_SWEEP_MAX_STEPS)) continue; /* an error when it runs */
        long steps = dmf_steps_for(T, c.dt);
        dmf_recording rec = dmf_recording_for(&s, &v, &c);
        double kept = rec.every > 0 ? (double)steps / (double)rec.every
                      : rec.interval > 0 ? steps * c.dt / rec.interval : 0;
        if (steps > plan->max_steps) plan->max_steps = steps;
        if (kept > samples) samples = kept;
        if (k == probe[0] || k == probe[1] || k == probe[2]) {
            double cost = step_cost(&v, &c, &s, steps);
            if (cost > plan->step_cost) plan->step_cost = cost;
            double tc = trim ? trim_cost(&v, &c) : 0;
            if (tc > plan->trim_cost) plan->trim_cost = tc;
        }
    }
    dmf_ws_apply_threads(w);
    if (!(plan->step_cost > 0))
        return snprintf(err, n, "slurm: no point could be calibrated (every one is refused or fails at once)"), -1;
    /* Three times the estimate, a minute to start: a cluster's nodes and
     * loads differ from this machine's; in whole minutes, at least 5. */
    double per_task = ceil((double)plan->per_task / (double)plan->cpus) *
                      ((double)plan->max_steps * plan->step_cost + plan->trim_cost);
    plan->seconds = fmax(300, 60 * ceil((3 * per_task + 60) / 60));
    /* The kept samples (160 bytes each) twice (the trace grows by doubling),
     * SQLite's cache and the program: per worker, plus the task's own. */
    plan->mem_mb = (long)ceil(plan->cpus * (2 * samples * sizeof(dmf_sample) / 1e6 + 100) + 100);
    return 0;
}
