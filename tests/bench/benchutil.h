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

/* Fly the 200 s of the seed's chapter 4 with (v, c) through the run layer
 * (nothing stored or recorded); returns the wall time in seconds (or a
 * negative value after printing why) and the final state. */
#include <math.h>
#include <string.h>
#include "dmf/run.h"
static inline double bench_flight(const dmf_vehicle *v, const dmf_case *c, long *steps,
                                  double U[DMF_NSTATE])
{
    *steps = dmf_steps_for(200.0, c->dt);
    dmf_workspace w;
    char err[256];
    if (dmf_ws_init(&w, ":memory:") != 0 || dmf_ws_put(&w, DMF_VEHICLES, v, err, sizeof err) != 0 ||
        dmf_ws_put(&w, DMF_CASES, c, err, sizeof err) != 0) {
        fprintf(stderr, "bench: cannot set up the workspace\n");
        return -1;
    }
    w.settings.store_runs = 0;
    w.settings.store_every = 0;
    dmf_run_result res;
    double wall = -1;
    if (dmf_ws_advance(&w, *steps, NULL, 0, NULL, &res) != 0 || res.status != DMF_RUN_OK)
        fprintf(stderr, "run failed: %s\n", res.message);
    else wall = res.wall;
    if (w.sim) memcpy(U, w.sim->now.U, sizeof(double) * DMF_NSTATE);
    dmf_ws_free(&w);
    return wall;
}

#endif
