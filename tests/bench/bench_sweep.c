/* bench_sweep.c - `make bench`: a sweep of 4 option-2 points of the drone
 * (CDconst 0.01 .. 0.03, 5 s each) with `jobs 1` (one worker, all cores'
 * threads) and with `jobs 2` (two workers of cores / 2 threads), side by
 * side, through the program itself ($BUILD/dymoflaps: the workers are its
 * processes).  Target: jobs 2 within 10 % of the sum of the points'
 * single-threaded wall times (the runs of the jobs-2 sweep on a 2-core
 * machine) divided by 2.  On a shared machine the numbers are noisy. */
#include <sqlite3.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>
#include "benchutil.h"

#define SWEEP "source data/drone.dmf; set aero uvlm; sweep CDconst 0.01,0.0141,0.02,0.03 run 5"

/* Wall time of `sweep ... jobs N` into a fresh database; the sum of its
 * points' own wall times (runs.wall_time) in *points. */
static double sweep_wall(const char *bin, const char *db, int jobs, double *points)
{
    char cmd[1024];
    unlink(db);
    snprintf(cmd, sizeof cmd, "%s -q --db %s -c '" SWEEP " jobs %d'", bin, db, jobs);
    double start = bench_now();
    if (system(cmd) != 0) {
        fprintf(stderr, "bench_sweep: failed: %s\n", cmd);
        return -1;
    }
    double wall = bench_now() - start;
    sqlite3 *h;
    sqlite3_stmt *s;
    *points = -1;
    if (sqlite3_open(db, &h) == SQLITE_OK &&
        sqlite3_prepare_v2(h, "SELECT sum(r.wall_time), count(*) FROM sweep_points p JOIN runs r ON r.id = p.run "
                           "WHERE r.status = 'complete'", -1, &s, NULL) == SQLITE_OK) {
        if (sqlite3_step(s) == SQLITE_ROW && sqlite3_column_int(s, 1) == 4) *points = sqlite3_column_double(s, 0);
        sqlite3_finalize(s);
    }
    sqlite3_close(h);
    if (*points < 0) fprintf(stderr, "bench_sweep: %s does not hold 4 complete points\n", db);
    return *points < 0 ? -1 : wall;
}

int main(void)
{
    const char *build = getenv("BUILD");
    char bin[512], db[64];
    snprintf(bin, sizeof bin, "%s/dymoflaps", build && *build ? build : "build");
    snprintf(db, sizeof db, "/tmp/bench_sweep_%ld.db", (long)getpid());
    double p1, p2;
    double w1 = sweep_wall(bin, db, 1, &p1);
    double w2 = w1 < 0 ? -1 : sweep_wall(bin, db, 2, &p2);
    char wal[80];
    snprintf(wal, sizeof wal, "%s-wal", db);
    unlink(db);
    unlink(wal);
    if (w2 < 0) return 1;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    printf("sweep of 4 option-2 points (drone, 5 s each) on %ld cores:\n"
           "  jobs 1: %.1f s wall (points %.1f s, each with all cores' threads)\n"
           "  jobs 2: %.1f s wall (points %.1f s, each with cores / 2 threads)\n"
           "  jobs 2 against the points' wall times / 2: %.2f  [target <= 1.10; a shared machine is noisy]\n",
           cores, w1, p1, w2, p2, w2 / (p2 / 2));
    return 0;
}
