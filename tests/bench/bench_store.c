/* bench_store.c - `make bench`: what storing costs, through the run layer
 * as `run` stores (the chunks written while the run goes on).
 *  - The option-1 drone flight of bench_option1 (200 s, 307 693 steps):
 *    unstored, stored with the default store.dt (auto: 0.02 s) into a fresh
 *    file, with store.every 1 and store.every 100; best of 5, the unstored
 *    and default runs taken in turn.  Target (issue 8): the default at most
 *    3 times the unstored run, at most 10 MB and at least 10 001 samples.
 *  - The coupled option-2 flight (vortex-lattice wing): 20 s of it stored
 *    and unstored in turn, and the share of the stored run's wall time
 *    spent writing.  Target: under 2 %. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>
#include "benchutil.h"

static char dir[] = "/tmp/dmf-bench-XXXXXX";

static void remove_db(const char *db)
{
    const char *suffix[] = {"", "-wal", "-shm", "-journal"};
    char path[128];
    for (int i = 0; i < 4; i++) {
        snprintf(path, sizeof path, "%s%s", db, suffix[i]);
        unlink(path);
    }
}

typedef struct {
    double wall, store_wall, bytes;
    long samples;
} stored_flight;

/* One flight into a fresh file db (NULL: unstored), timed whole. */
static stored_flight fly(const dmf_vehicle *v, const dmf_case *c, double T, const char *db,
                         long every, double store_dt)
{
    stored_flight f = {0};
    bench_storing how = {db, every, store_dt};
    dmf_run_result res;
    double U[DMF_NSTATE];
    if (db) remove_db(db);
    double t0 = bench_now(); /* all of it: opening (creating) the file, the run, the last write */
    if (bench_flight_stored(v, c, T, db ? &how : NULL, &res, U) != 0) exit(1);
    f.wall = bench_now() - t0;
    f.store_wall = res.store_wall;
    f.samples = res.stored_samples;
    struct stat sb;
    f.bytes = db && stat(db, &sb) == 0 ? (double)sb.st_size : 0;
    return f;
}

static const char *met(int ok) { return ok ? "met" : "NOT MET"; }

int main(void)
{
    dmf_vehicle v;
    dmf_case c;
    if (bench_load_drone(&v, &c) != 0) return 1;
    if (!mkdtemp(dir)) { perror("mkdtemp"); return 1; }
    char db[96];
    snprintf(db, sizeof db, "%s/bench.db", dir);

    stored_flight bare = {.wall = INFINITY}, lean = {.wall = INFINITY};
    for (int k = 0; k < 5; k++) {
        stored_flight a = fly(&v, &c, 200, NULL, 0, NAN), b = fly(&v, &c, 200, db, 0, NAN);
        if (a.wall < bare.wall) bare = a;
        if (b.wall < lean.wall) lean = b;
    }
    stored_flight every1 = fly(&v, &c, 200, db, 1, NAN), every100 = fly(&v, &c, 200, db, 100, NAN);
    long steps = dmf_steps_for(200, c.dt);
    printf("storing the option-1 drone flight (200 s, %ld steps), best of 5, side by side:\n", steps);
    printf("  unstored                          %9.4f s\n", bare.wall);
    printf("  store.dt auto (0.02 s) %7ld samples %9.4f s  (writing %.4f s)  %6.2f MB  %.2fx unstored\n",
           lean.samples, lean.wall, lean.store_wall, lean.bytes / 1e6, lean.wall / bare.wall);
    printf("  store.every 1   %7ld samples %9.4f s  (writing %.4f s)  %6.2f MB\n", every1.samples,
           every1.wall, every1.store_wall, every1.bytes / 1e6);
    printf("  store.every 100 %7ld samples %9.4f s  (writing %.4f s)  %6.2f MB\n", every100.samples,
           every100.wall, every100.store_wall, every100.bytes / 1e6);
    printf("  target: default <= 3x unstored (%s), <= 10 MB (%s), >= 10001 samples (%s)\n",
           met(lean.wall <= 3 * bare.wall), met(lean.bytes <= 10e6), met(lean.samples >= 10001));

    /* Option 2: 20 s of the coupled flight, in turn. */
    c.aero = DMF_AERO_ID_uvlm;
    stored_flight u2 = {.wall = INFINITY}, s2 = {.wall = INFINITY};
    for (int k = 0; k < 2; k++) {
        stored_flight a = fly(&v, &c, 20, NULL, 0, NAN), b = fly(&v, &c, 20, db, 0, NAN);
        if (a.wall < u2.wall) u2 = a;
        if (b.wall < s2.wall) s2 = b;
    }
    printf("storing 20 s of the option-2 drone flight (%ld steps), best of 2, side by side:\n",
           dmf_steps_for(20, c.dt));
    printf("  unstored %.3f s, stored %.3f s (%ld samples, %.2f MB): %+.1f %% overall; "
           "writing %.4f s = %.2f %% of the stored run  target < 2 %% (%s)\n",
           u2.wall, s2.wall, s2.samples, s2.bytes / 1e6, 100 * (s2.wall / u2.wall - 1), s2.store_wall,
           100 * s2.store_wall / s2.wall, met(s2.store_wall < 0.02 * s2.wall));
    remove_db(db);
    rmdir(dir);
    return 0;
}
