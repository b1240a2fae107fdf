/* bench_store.c - `make bench`: what storing costs.  The option-1 drone run
 * of bench_option1 (307 693 steps), unstored, then stored to a database
 * file with store.every 1 and store.every 100 (the trace written in one
 * transaction after the run, as the program does). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include "dmf/param.h"
#include "dmf/sim.h"
#include "dmf/store.h"
#include "benchutil.h"

static double timed_run(const dmf_vehicle *v, const dmf_case *c, long steps, long every,
                        const char *db, double *store_time)
{
    char err[1024];
    dmf_settings set;
    dmf_settings_defaults(&set);
    set.store_every = every;
    dmf_sim *sim = dmf_sim_create(v, c, every, err, sizeof err);
    if (!sim) { fprintf(stderr, "%s\n", err); exit(1); }
    double t0 = bench_now();
    dmf_store *st = NULL;
    int64_t id = 0;
    if (db && (dmf_store_open(&st, db, err, sizeof err) != 0 ||
               dmf_store_run_begin(st, sim, &set, NAN, &id, err, sizeof err) != 0)) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    if (dmf_sim_advance(sim, steps, NULL, 0, NULL) != DMF_RUN_OK) { fprintf(stderr, "%s\n", sim->err); exit(1); }
    double t1 = bench_now();
    size_t written = 0;
    if (st && dmf_store_run_update(st, id, sim, &written, "complete", NULL, t1 - t0, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        exit(1);
    }
    double t2 = bench_now();
    *store_time = t2 - t1;
    dmf_store_close(st);
    dmf_sim_free(sim);
    return t2 - t0;
}

int main(void)
{
    dmf_vehicle v;
    dmf_case c;
    if (bench_load_drone(&v, &c) != 0) return 1;
    long steps = (long)ceil(200.0 / c.dt - 1e-6);
    char db[] = "/tmp/dmf-bench-XXXXXX";
    int fd = mkstemp(db);
    if (fd < 0) { perror("mkstemp"); return 1; }
    close(fd);
    unlink(db);
    double s0, s1, s100;
    double unstored = timed_run(&v, &c, steps, 0, NULL, &s0);
    double every1 = timed_run(&v, &c, steps, 1, db, &s1);
    double every100 = timed_run(&v, &c, steps, 100, db, &s100);
    printf("storing the option-1 drone run (%ld steps):\n", steps);
    printf("  unstored                 %8.4f s\n", unstored);
    printf("  store.every 1   %7ld rows %8.4f s  (of which writing %.4f s)\n", steps + 1, every1, s1);
    printf("  store.every 100 %7ld rows %8.4f s  (of which writing %.4f s)\n", steps / 100 + 2, every100, s100);
    char wal[64], shm[64];
    snprintf(wal, sizeof wal, "%s-wal", db);
    snprintf(shm, sizeof shm, "%s-shm", db);
    unlink(db); unlink(wal); unlink(shm);
    return 0;
}
