/* bench_option2.c - `make bench`: the drone of table 2.1 with option 2
 * (4 x 20 vortex rings, cosine spacing, 4-chord prescribed wake: 62 rows at
 * dt = 0.00065 s), fixed wing, coupled to the 6-DOF motion for 200 s
 * (307 693 steps), as in the seed's section 4.6 (about three days in
 * Matlab).  First the solver alone at that configuration, ms per step on 1
 * and 2 threads (wall and CPU time: on a shared machine the CPU time is the
 * fairer figure), on the half span of the symmetric flight and on the full
 * span, against Katz & Plotkin's Program 16 (1.59 ms per step here,
 * gfortran -O2, frozen wake, the same rows), in mixed precision (the
 * default) and in double; then the 200-s flight in both, and how far apart
 * their final states are (the mixed kernel's cost in accuracy); then the
 * same flight with a free wake (uvlm.wake free, issue 14: under 3 min). */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <omp.h>
#include "dmf/aero.h"
#include "dmf/param.h"
#include "dmf/sim.h"
#include "dmf/uvlm.h"
#include "benchutil.h"

#define KP_PROGRAM16_MS 1.59
#define SOLVER_RUNS 3

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ms per committed step (wall, CPU) of the drone's wing at 20 m/s and
 * 2.7 deg, pitching gently (a symmetric flight), over nsteps steps. */
static int solver_ms(int precision, int threads, int symmetry, int nsteps, double *wall_ms,
                     double *cpu_ms)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.spacing = DMF_UVLM_SPACING_COSINE;
    c.precision = precision;
    c.threads = threads;
    c.symmetry = symmetry;
    double a = 2.7 * M_PI / 180;
    dmf_uvlm_motion m = {{-20 * cos(a), 0, -20 * sin(a)}, {0, 0, 0}, NULL};
    char err[256];
    dmf_uvlm *s = dmf_uvlm_create(&c, &m, err, sizeof err);
    if (!s) { fprintf(stderr, "bench_option2: %s\n", err); return -1; }
    dmf_uvlm_forces f;
    long k = 0;
    for (int i = 0; i < 50; i++) dmf_uvlm_advance(s, ++k * c.dt, &m, &f); /* warm-up */
    double w0 = bench_now(), c0 = cpu_now();
    for (int i = 0; i < nsteps; i++) {
        m.omega[1] = 0.05 * sin(0.01 * (double)k);
        if (dmf_uvlm_advance(s, ++k * c.dt, &m, &f) != 0) {
            fprintf(stderr, "bench_option2: %s\n", dmf_uvlm_error(s));
            dmf_uvlm_destroy(s);
            return -1;
        }
    }
    *wall_ms = 1e3 * (bench_now() - w0) / nsteps;
    *cpu_ms = 1e3 * (cpu_now() - c0) / nsteps;
    int half = dmf_uvlm_symmetric(s);
    dmf_uvlm_destroy(s);
    if (half != symmetry) { fprintf(stderr, "bench_option2: the half span was not used as asked\n"); return -1; }
    return 0;
}

/* The 200-s flight at uvlm.precision `precision` with uvlm.wake `wake`;
 * its final state in U.  Returns the wall time (s), or -1. */
static double flight(const char *precision, const char *wake, double U[DMF_NSTATE], long *steps,
                     double *cpu)
{
    dmf_vehicle v;
    dmf_case c;
    if (bench_load_drone(&v, &c) != 0) return -1;
    char err[256];
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {&v, &c, &s};
    if (dmf_param_set(dmf_param_find("aero"), t, "uvlm", err, sizeof err) != 0 ||
        dmf_param_set(dmf_param_find("init.theta"), t, "1.66", err, sizeof err) != 0 || /* 4.2.1 */
        dmf_param_set(dmf_param_find("uvlm.precision"), t, precision, err, sizeof err) != 0 ||
        dmf_param_set(dmf_param_find("uvlm.wake"), t, wake, err, sizeof err) != 0) {
        fprintf(stderr, "bench_option2: %s\n", err);
        return -1;
    }
    double c0 = cpu_now();
    double wall = bench_flight(&v, &c, steps, U);
    *cpu = cpu_now() - c0;
    const int free_wake = strcmp(wake, "free") == 0;
    if (wall >= 0)
        printf("option 2, drone, fixed wing, 200 s at dt = %g s, uvlm.precision %s, uvlm.wake %s, %d "
               "threads: %ld steps, %.1f s wall (%.1f s CPU), %.1f us/step  [seed: about 3 days; "
               "target < %s]\n", c.dt, precision, wake, omp_get_max_threads(), *steps, wall, *cpu,
               1e6 * wall / *steps, free_wake ? "3 min" : "10 s");
    return wall;
}

/* |a - b| / |b| over the components [k0, k1) of the state. */
static double rel_diff(const double *a, const double *b, int k0, int k1)
{
    double d = 0, n = 0;
    for (int k = k0; k < k1; k++) {
        d += (a[k] - b[k]) * (a[k] - b[k]);
        n += b[k] * b[k];
    }
    return n > 0 ? sqrt(d / n) : sqrt(d);
}

int main(void)
{
    printf("option 2 solver, drone 4 x 20 cosine, 62 wake rows, ms per step (wall / CPU, the best of "
           "%d runs of 4000 steps)  [K&P Program 16: %.2f ms]\n", SOLVER_RUNS, KP_PROGRAM16_MS);
    for (int precision = DMF_UVLM_PRECISION_MIXED; precision >= DMF_UVLM_PRECISION_DOUBLE; precision--)
        for (int symmetry = 1; symmetry >= 0; symmetry--)
            for (int threads = 1; threads <= 2; threads++) {
                double wall = INFINITY, cpu = INFINITY;
                for (int r = 0; r < SOLVER_RUNS; r++) { /* the machine's other work only slows a run */
                    double w, c;
                    if (solver_ms(precision, threads, symmetry, 4000, &w, &c) != 0) return 1;
                    if (w < wall) { wall = w; cpu = c; }
                }
                printf("  %-6s %-9s %d thread%s: %.4f / %.4f ms  (Program 16 / this: %.1fx wall, %.1fx CPU)\n",
                       precision == DMF_UVLM_PRECISION_MIXED ? "mixed" : "double",
                       symmetry ? "half span" : "full span", threads, threads > 1 ? "s" : " ", wall, cpu,
                       KP_PROGRAM16_MS / wall, KP_PROGRAM16_MS / cpu);
            }

    long steps;
    double Um[DMF_NSTATE], Ud[DMF_NSTATE], Uf[DMF_NSTATE], cpu;
    if (flight("mixed", "prescribed", Um, &steps, &cpu) < 0 ||
        flight("double", "prescribed", Ud, &steps, &cpu) < 0)
        return 1;
    printf("  final state (mixed): x = %.10g m, z = %.10g m, uI = %.10g m/s, wI = %.10g m/s\n", Um[DMF_X],
           Um[DMF_Z], Um[DMF_U], Um[DMF_W]);
    printf("  mixed against double, relative: position %.2g, velocity %.2g, quaternion %.2g  "
           "[target <= 1e-6]\n", rel_diff(Um, Ud, DMF_X, DMF_X + 3), rel_diff(Um, Ud, DMF_U, DMF_U + 3),
           rel_diff(Um, Ud, DMF_Q1, DMF_Q1 + 4));
    /* the same flight with the wake rolling up (issue 14: under 3 min) */
    if (flight("mixed", "free", Uf, &steps, &cpu) < 0) return 1;
    printf("  free wake against the prescribed one, relative: position %.2g, velocity %.2g\n",
           rel_diff(Uf, Um, DMF_X, DMF_X + 3), rel_diff(Uf, Um, DMF_U, DMF_U + 3));
    return 0;
}
