/* bench_freewake.c - `make bench`: the free wake (uvlm.wake free) of the
 * drone's wing (4 x 20 rings, 62 wake rows, dt = 0.00065 s, U = 20 m/s),
 * flapping (h0 = 0.05 m, f = 4 Hz, Theta0 = 3 deg), with the wake's
 * velocities by the direct sum and by the tree code (uvlm_tree.h): ms per
 * step, wall and user CPU, run side by side (alternating) so that a shared
 * machine's load falls on both (at this size the default, uvlm.tree_tol
 * 1e-4, takes the direct sum: DMF_UVLM_TREE_MIN_POINTS); the 200-s flight's
 * projected time; and
 * the tree code's error against the direct sum on a rolled wake of the
 * same size (tests/unit/rolledwake.h). */
#include <math.h>
#include <stdio.h>
#include <sys/resource.h>
#include <omp.h>
#include "dmf/uvlm.h"
#include "dmf/uvlm_tree.h"
#include "benchutil.h"
#include "../unit/rolledwake.h"

static double user_seconds(void)
{
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec;
}

typedef struct { double wall, user; double CL; } timing;

/* nsteps steps after 100 of warm-up (the wake fills its 62 rows first). */
static int run(double tol, int precision, int nsteps, timing *out)
{
    dmf_uvlm_config c;
    dmf_uvlm_defaults(&c);
    c.wake = DMF_UVLM_WAKE_FREE;
    /* the solve's terms and the wake's velocities alike (uvlm.precision,
     * uvlm.wake_precision: a user's flight has both mixed) */
    c.precision = c.wake_precision = precision;
    c.tree_tol = tol;
    c.tree_min_points = 0; /* the tree even where the direct sum is faster (the default takes it) */
    c.kin.h0 = 0.05;
    c.kin.f = 4;
    c.kin.theta0 = 3 * M_PI / 180;
    double a = 2.4 * M_PI / 180;
    dmf_uvlm_motion m = {{-20 * cos(a), 0, -20 * sin(a)}, {0, 0, 0}, NULL};
    char err[256];
    dmf_uvlm *s = dmf_uvlm_create(&c, &m, err, sizeof err);
    if (!s) { fprintf(stderr, "bench_freewake: %s\n", err); return -1; }
    dmf_uvlm_forces f;
    long k = 0;
    for (int i = 0; i < 100; i++) dmf_uvlm_advance(s, ++k * c.dt, &m, &f);
    double w0 = bench_now(), u0 = user_seconds();
    for (int i = 0; i < nsteps; i++)
        if (dmf_uvlm_advance(s, ++k * c.dt, &m, &f) != 0) {
            fprintf(stderr, "bench_freewake: %s\n", dmf_uvlm_error(s));
            dmf_uvlm_destroy(s);
            return -1;
        }
    out->wall += (bench_now() - w0) / nsteps;
    out->user += (user_seconds() - u0) / nsteps;
    out->CL = f.CL;
    dmf_uvlm_destroy(s);
    return 0;
}

/* max |tree - direct| / rms |direct| on the rolled wake at tol. */
static double tree_error(const lattice *T, double tol)
{
    static double u0[MAXP], v0[MAXP], w0[MAXP], u[MAXP], v[MAXP], w[MAXP];
    dmf_uvlm_work *wk = dmf_uvlm_work_new(1, T->L.nrows * T->L.ncols);
    dmf_uvlm_induce(wk, &T->L, T->npts, T->px, T->py, T->pz, u0, v0, w0);
    dmf_uvlm_work_free(wk);
    dmf_uvlm_tree *t = dmf_uvlm_tree_new(T->L.nrows * T->L.ncols, T->npts, 1);
    dmf_uvlm_tree_induce(t, &T->L, tol, T->npts, T->px, T->py, T->pz, u, v, w);
    dmf_uvlm_tree_free(t);
    return max_error(T->npts, u0, v0, w0, u, v, w);
}

int main(void)
{
    const int rounds = 3, nsteps = 300;
    /* the direct sum in double and mixed, the tree (its near field in double) */
    const double tols[3] = {0, 0, DMF_UVLM_TREE_TOL};
    const int precisions[3] = {DMF_UVLM_PRECISION_DOUBLE, DMF_UVLM_PRECISION_MIXED,
                               DMF_UVLM_PRECISION_DOUBLE};
    const char *const names[3] = {"direct sum, double", "direct sum, mixed", "tree, tol 1e-4"};
    timing tm[3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    for (int r = 0; r < rounds; r++)
        for (int i = 0; i < 3; i++)
            if (run(tols[i], precisions[i], nsteps, &tm[i]) != 0) return 1;
    printf("option 2, free wake, drone wing 4x20 flapping (h0 0.05 m, 4 Hz), 62 rows, dt = "
           "0.00065 s, %d threads, %d x %d steps each, alternating\n",
           omp_get_max_threads(), rounds, nsteps);
    const double steps = 307693;
    for (int i = 0; i < 3; i++) {
        double w = tm[i].wall / rounds, u = tm[i].user / rounds;
        printf("  %-22s %8.3f ms/step wall %8.3f ms/step user CPU   200 s flight: %6.1f min wall "
               "projected  CL %.9f\n", names[i], 1e3 * w, 1e3 * u, w * steps / 60, tm[i].CL);
    }
    printf("  double / mixed: %.2f wall (uvlm.precision and uvlm.wake_precision; the defaults are mixed); tree / direct "
           "(double): %.2f wall, %.2f user CPU; the default takes the direct sum below %d "
           "lattice points (this one: %d)  [issue 14's target: the free-wake 200-s flight in < 3 min]\n",
           tm[0].wall / tm[1].wall, tm[2].wall / tm[0].wall, tm[2].user / tm[0].user,
           DMF_UVLM_TREE_MIN_POINTS, (4 + 62 + 2) * 21);
    static lattice T;
    rolled_wake(&T);
    printf("  tree code's error on a rolled wake of that size (max |dv| / rms |v|):");
    const double et[] = {1e-2, 1e-3, 1e-4, 1e-5};
    for (int i = 0; i < 4; i++) printf(" %.0e: %.2e", et[i], tree_error(&T, et[i]));
    printf("\n");
    return 0;
}
