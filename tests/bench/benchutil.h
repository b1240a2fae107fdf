/* benchutil.h - shared by the benchmarks: a clock and the drone of
 * data/drone.dmf, read through the program's own parameter table. */
#ifndef DMF_BENCHUTIL_H
#define DMF_BENCHUTIL_H

#include <stdio.h>
#include <time.h>
#include "dmf/param.h"

static inline double bench_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Apply the `set NAME VALUE` lines of data/drone.dmf. */
static inline int bench_load_drone(dmf_vehicle *v, dmf_case *c)
{
    const char *path = "data/drone.dmf";
    dmf_vehicle_defaults(v, "drone");
    dmf_case_defaults(c, "drone-glide");
    FILE *f = fopen(path, "r");
    if (!f) { perror(path); return -1; }
    char line[512], name[128], value[256], err[256];
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {v, c, &s};
    while (fgets(line, sizeof line, f)) {
        if (sscanf(line, "set %127s %255[^\n]", name, value) != 2) continue;
        const dmf_param *p = dmf_param_find(name);
        if (!p || dmf_param_set(p, t, value, err, sizeof err) != 0) {
            fprintf(stderr, "%s: %s\n", path, p ? err : name);
            fclose(f);
            return -1;
        }
    }
    fclose(f);
    return 0;
}

/* How a benchmark flight is stored: in the file db (NULL: not stored, and
 * the trace holds the first and last states only), with store.every
 * (0: store.dt rules) and store.dt (NAN: auto), as `set` would give them. */
#include <math.h>
#include <string.h>
#include "dmf/run.h"
typedef struct {
    const char *db;
    long store_every;
    double store_dt;
} bench_storing;

/* Fly T seconds with (v, c) through the run layer, as `run` does; the run's
 * result (wall time, what was stored) in *res and the final state in U.
 * Returns 0, or -1 after printing why. */
static inline int bench_flight_stored(const dmf_vehicle *v, const dmf_case *c, double T,
                                      const bench_storing *how, dmf_run_result *res,
                                      double U[DMF_NSTATE])
{
    dmf_workspace w;
    char err[256];
    if (dmf_ws_init(&w, how ? how->db : ":memory:") != 0 ||
        dmf_ws_put(&w, DMF_VEHICLES, v, err, sizeof err) != 0 ||
        dmf_ws_put(&w, DMF_CASES, c, err, sizeof err) != 0) {
        fprintf(stderr, "bench: cannot set up the workspace\n");
        return -1;
    }
    w.settings.store_runs = how != NULL;
    w.settings.store_every = how ? how->store_every : 0;
    w.settings.store_dt = how ? how->store_dt : 1e6;
    int rc = 0;
    if (dmf_ws_advance(&w, dmf_steps_for(T, c->dt), NULL, 0, NULL, res) != 0 ||
        res->status != DMF_RUN_OK || res->nwarnings > 0) {
        fprintf(stderr, "run failed: %s\n", res->nwarnings ? res->warnings[0] : res->message);
        rc = -1;
    }
    if (w.sim) memcpy(U, w.sim->now.U, sizeof(double) * DMF_NSTATE);
    dmf_ws_free(&w);
    return rc;
}

/* Fly the 200 s of the seed's chapter 4 with (v, c), nothing stored;
 * returns the wall time in seconds (or a negative value after printing
 * why) and the final state. */
static inline double bench_flight(const dmf_vehicle *v, const dmf_case *c, long *steps,
                                  double U[DMF_NSTATE])
{
    dmf_run_result res;
    *steps = dmf_steps_for(200.0, c->dt);
    return bench_flight_stored(v, c, 200.0, NULL, &res, U) == 0 ? res.wall : -1;
}

#endif
