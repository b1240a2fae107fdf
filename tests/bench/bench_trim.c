/* bench_trim.c - `make bench`: trim against the simulation it replaces.
 * The thesis' case 3 (option 2, the drone's vortex-lattice wing, fixed,
 * tail.incidence = -2.58 deg, started at theta = 1.66 deg and 20 m/s):
 * `trim` must take less wall time than a 20-s simulation of the same
 * flight (issue 11).  Both are printed side by side, with what each gives. */
#include <math.h>
#include <stdio.h>
#include "dmf/aero.h"
#include "dmf/param.h"
#include "dmf/trim.h"
#include "benchutil.h"

#define DEG (180 / M_PI)

int main(void)
{
    dmf_vehicle v;
    dmf_case c;
    if (bench_load_drone(&v, &c) != 0) return 1;
    char err[512];
    dmf_settings s;
    dmf_settings_defaults(&s);
    dmf_param_target t = {&v, &c, &s};
    if (dmf_param_set(dmf_param_find("aero"), t, "uvlm", err, sizeof err) != 0 ||
        dmf_param_set(dmf_param_find("init.theta"), t, "1.66", err, sizeof err) != 0 ||
        dmf_param_set(dmf_param_find("tail.incidence"), t, "-2.58", err, sizeof err) != 0) {
        fprintf(stderr, "bench_trim: %s\n", err);
        return 1;
    }
    dmf_trim_request rq = {DMF_TRIM_GLIDE, 0, 0};
    dmf_trim_result r;
    double t0 = bench_now();
    if (dmf_trim(&v, &c, &rq, &r, err, sizeof err) != 0) {
        fprintf(stderr, "bench_trim: %s\n", err);
        return 1;
    }
    double trim_wall = bench_now() - t0;
    dmf_run_result res;
    double U[DMF_NSTATE];
    if (bench_flight_stored(&v, &c, 20.0, NULL, &res, U) != 0) return 1;
    double vT = sqrt(U[DMF_U] * U[DMF_U] + U[DMF_V] * U[DMF_V] + U[DMF_W] * U[DMF_W]);
    printf("option 2, case 3 glide: trim %.2f s wall (%d iterations, %ld evaluations) vs a 20-s "
           "simulation %.2f s wall: trim takes %.3g of it  [target < 1]\n", trim_wall,
           r.iterations, r.evaluations, res.wall, trim_wall / res.wall);
    printf("  trim: vT = %.6g m/s, alpha = %.5g deg, gamma = %.5g deg; the 20-s flight from the "
           "case's start is still in its phugoid: vT = %.6g m/s, gamma = %.5g deg\n", r.vT,
           r.alpha * DEG, r.gamma * DEG, vT, asin(U[DMF_W] / vT) * DEG);
    return trim_wall < res.wall ? 0 : 1;
}
