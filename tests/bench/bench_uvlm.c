/* bench_uvlm.c - `make bench`: the vortex-lattice solver (option 2) on the
 * drone of seed table 2.1: fixed wing, U = 20 m/s at alpha = 2.7 deg,
 * dt = 0.00065 s, 4-chord wake (62 rows by eq. 2.31), prescribed wake,
 * prerolled start.  Microseconds per step (committed loads + advance) for
 * 4 x 20, 8 x 40 and 16 x 80 panels - dt is kept at 0.00065 s for all three,
 * so the wake keeps 62 rows and the finer wings have more points per row -,
 * the projected wall time of the seed's 200 s flight (307 693 steps) at
 * 4 x 20, and the Biot-Savart kernel's achieved rate beside the machine's
 * peak, measured here by a loop of independent fused multiply-adds on all
 * threads.  Kernel flops are nominal: 11 per lattice point and 28
 * per vortex segment for each evaluation point (a division and the
 * Newton steps of 1/sqrt counted as the operations they replace). */
#include <math.h>
#include <stdio.h>
#include <omp.h>
#include "dmf/uvlm.h"
#include "benchutil.h"

/* 8 independent 8-wide chains of fma() per thread: enough to fill two FMA
 * ports of latency 4 with AVX-512 (more chains spill registers and run
 * slower here).  Returns GFLOP/s. */
static double fma_peak(void)
{
    enum { W = 64 };
    const long n = 4000000;
    double best = 0;
    for (int rep = 0; rep < 3; rep++) {
        double sink = 0, t0 = bench_now();
        int nth = 1;
#pragma omp parallel reduction(+ : sink)
        {
#pragma omp single
            nth = omp_get_num_threads();
            double a[W];
            for (int i = 0; i < W; i++) a[i] = 1.0 + 1e-9 * i;
            const double x = 0.999999999, y = 1e-12;
            for (long k = 0; k < n; k++) {
#pragma omp simd
                for (int i = 0; i < W; i++) a[i] = fma(a[i], x, y); /* -std=c11 does not contract */
            }
            for (int i = 0; i < W; i++) sink += a[i];
        }
        double el = bench_now() - t0;
        double gf = 2.0 * W * (double)n * nth / el * 1e-9;
        if (gf > best) best = gf;
        if (sink == 1234.5) printf(" ");
    }
    return best;
}

typedef struct {
    double us_step, us_trial, us_kernel, gflops, create_s, CL, CD;
    int rows;
    const char *isa;
} result;

static int run(int nx, int ny, int nsteps, result *r)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.nx = nx;
    c.ny = ny;
    double a = 2.7 * 3.14159265358979 / 180;
    dmf_uvlm_motion m = {{-20 * cos(a), 0, -20 * sin(a)}, {0, 0, 0}, NULL};
    char err[256];
    double t0 = bench_now();
    dmf_uvlm *s = dmf_uvlm_create(&c, &m, err, sizeof err);
    if (!s) { fprintf(stderr, "bench_uvlm: %s\n", err); return -1; }
    r->create_s = bench_now() - t0;
    dmf_uvlm_forces f;
    long k = 0;
    for (int i = 0; i < 20; i++) dmf_uvlm_advance(s, ++k * c.dt, &m, &f); /* warm-up */
    dmf_uvlm_reset_stats(s);
    t0 = bench_now();
    for (int i = 0; i < nsteps; i++) {
        double t = dmf_uvlm_time(s);
        if (dmf_uvlm_loads(s, t, &m, &f) != 0 || dmf_uvlm_advance(s, ++k * c.dt, &m, &f) != 0) {
            fprintf(stderr, "bench_uvlm: %s\n", dmf_uvlm_error(s));
            dmf_uvlm_destroy(s);
            return -1;
        }
    }
    double el = bench_now() - t0;
    dmf_uvlm_stats st;
    dmf_uvlm_get_stats(s, &st);
    r->us_step = 1e6 * el / nsteps;
    r->us_kernel = 1e6 * st.seconds / nsteps;
    r->gflops = st.flops / st.seconds * 1e-9;
    r->isa = st.isa;
    r->rows = dmf_uvlm_rows(s);
    r->CL = f.CL;
    r->CD = f.CD;
    /* a trial state (not the committed one): a full solve without commit */
    dmf_uvlm_motion mt = m;
    mt.v[2] += 0.1;
    int ntr = nsteps / 4 + 1;
    t0 = bench_now();
    for (int i = 0; i < ntr; i++) dmf_uvlm_loads(s, dmf_uvlm_time(s) + c.dt, &mt, &f);
    r->us_trial = 1e6 * (bench_now() - t0) / ntr;
    dmf_uvlm_destroy(s);
    return 0;
}

int main(void)
{
    double peak = fma_peak();
    const int cases[3][3] = {{4, 20, 4000}, {8, 40, 400}, {16, 80, 40}};
    result r[3];
    printf("option 2 (vortex lattice), drone fixed wing, U = 20 m/s, dt = 0.00065 s, prescribed "
           "wake, %d threads\n", omp_get_max_threads());
    printf("  %-6s %5s %12s %12s %12s %10s %9s\n", "panels", "rows", "us/step", "kernel us",
           "trial us", "create s", "CL");
    for (int i = 0; i < 3; i++) {
        if (run(cases[i][0], cases[i][1], cases[i][2], &r[i]) != 0) return 1;
        printf("  %2dx%-3d %5d %12.1f %12.1f %12.1f %10.3f %9.5f\n", cases[i][0], cases[i][1],
               r[i].rows, r[i].us_step, r[i].us_kernel, r[i].us_trial, r[i].create_s, r[i].CL);
    }
    const double steps = 307693;
    printf("  200 s flight at 4x20 (307 693 steps): %.1f s projected  [seed Matlab: ~3 days; "
           "K&P program 16 in Fortran: ~2 ms/step = ~10 min; target <= 60 s]\n",
           r[0].us_step * 1e-6 * steps);
    printf("  Biot-Savart kernel (%s): %.1f GFLOP/s at 4x20, %.1f at 8x40, %.1f at 16x80; "
           "FMA peak of this machine measured now: %.1f GFLOP/s (%.0f %% at 4x20)\n",
           r[0].isa, r[0].gflops, r[1].gflops, r[2].gflops, peak, 100 * r[0].gflops / peak);
    return 0;
}
