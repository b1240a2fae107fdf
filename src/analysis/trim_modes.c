/* trim_modes.c - the modes of a trimmed flight (`modes trim`).
 *
 * A memoryless aero model (linear, none): the full model's Jacobian about
 * the trimmed state, exactly what `modes full` takes about the reference.
 * A model with a wake (uvlm): its loads depend on the wake as well as the
 * state, so there is no state-only Jacobian; the modes are identified from
 * the model's own response instead.  From the trim, one run per body state
 * (uB vB wB p q r phi theta) starts with that state nudged, a reference run
 * starts from the trim itself, and the deviations d(t) = run - reference,
 * sampled every step, give dd/dt by central differences; least squares
 * (LAPACK dgels) over every sample of every run fits dd/dt = A d.  The wake
 * is a hidden state: what it adds shows as a fit residual, the misfit of
 * the identified model's own solution from each run's start, which is
 * reported with the modes.  Nothing here prints. */
#include <complex.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/trim_modes.h"

/* The identified states: their index in the full model's coordinates z =
 * (x y z uB vB wB p q r phi theta psi); position and heading are neutral. */
enum { NID = 8 };
static const int id_state[NID] = {3, 4, 5, 6, 7, 8, 9, 10};

/* The trimmed state in full coordinates. */
static void trim_z(const dmf_trim_result *tr, double z[DMF_FULL_N])
{
    memset(z, 0, sizeof(double) * DMF_FULL_N);
    z[3] = tr->x[DMF_TRIM_UB];
    z[5] = tr->x[DMF_TRIM_WB];
    z[7] = tr->x[DMF_TRIM_Q];
    z[10] = tr->x[DMF_TRIM_THETA];
}

/* Full coordinates of a sim state. */
static void z_of(const double *U, double z[DMF_FULL_N])
{
    quat Q = dmf_state_quat(U);
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 vB = m3_mul_v(&R, dmf_state_vel(U));
    z[0] = U[DMF_X]; z[1] = U[DMF_Y]; z[2] = U[DMF_Z];
    z[3] = vB.x; z[4] = vB.y; z[5] = vB.z;
    z[6] = U[DMF_P]; z[7] = U[DMF_Q]; z[8] = U[DMF_R];
    dmf_quat_to_euler(Q, &z[9], &z[10], &z[11]);
}

/* Case c started at full coordinates z (position and heading as in c). */
static void write_z(dmf_case *c, const double z[DMF_FULL_N])
{
    c->phi = z[9]; c->theta = z[10];
    mat3 R = dmf_quat_to_dcm(dmf_quat_from_euler(c->phi, c->theta, c->psi));
    vec3 vI = m3_tmul_v(&R, v3(z[3], z[4], z[5]));
    c->uI = vI.x; c->vI = vI.y; c->wI = vI.z;
    c->p = z[6]; c->q = z[7]; c->r = z[8];
}

typedef struct {
    double *d;   /* nsteps + 1 rows of NID: the identified states */
    long n, cap;
} track;

static int record(void *ctx, dmf_sim *sim)
{
    track *tk = ctx;
    if (tk->n >= tk->cap) return 1;
    double z[DMF_FULL_N];
    z_of(sim->now.U, z);
    for (int i = 0; i < NID; i++) tk->d[tk->n * NID + i] = z[id_state[i]];
    tk->n++;
    return 0;
}

/* Fly case c for nsteps steps; tk receives the initial state and every step. */
static int fly(const dmf_vehicle *v, const dmf_case *c, long nsteps, track *tk, char *err,
               size_t errlen)
{
    dmf_sim *sim = dmf_sim_create(v, c, (dmf_recording){0, 0}, err, errlen);
    if (!sim) return -1;
    tk->n = 0;
    record(tk, sim);
    dmf_sink sink = {tk, 1, record};
    dmf_run_status st = dmf_sim_advance(sim, nsteps, &sink, 1, NULL);
    int rc = 0;
    if (st != DMF_RUN_OK || tk->n != nsteps + 1) {
        snprintf(err, errlen, "a perturbation run from the trim failed at t = %.4g s: %s", sim->now.t,
                 sim->err[0] ? sim->err : "it stopped");
        rc = -1;
    }
    dmf_sim_free(sim);
    return rc;
}

/* The identified model's solution x(t) = V exp(L t) V^-1 x0 at the sample
 * times, against a run's deviations: sum of squared misfits and of squared
 * deviations, each state scaled by s[i]. */
static void misfit(const double complex *lam, const double complex *V, const double complex *Vinv,
                   const double *dev, long n, double dt, const double *s, double *sq_err,
                   double *sq_dev)
{
    double complex c[NID];
    for (int k = 0; k < NID; k++) {
        c[k] = 0;
        for (int i = 0; i < NID; i++) c[k] += Vinv[k * NID + i] * dev[i];
    }
    for (long r = 0; r < n; r++) {
        for (int i = 0; i < NID; i++) {
            double complex x = 0;
            for (int k = 0; k < NID; k++) x += V[i * NID + k] * c[k] * cexp(lam[k] * (double)r * dt);
            double e = (creal(x) - dev[r * NID + i]) * s[i], y = dev[r * NID + i] * s[i];
            *sq_err += e * e;
            *sq_dev += y * y;
        }
    }
}

/* Identify A (NID x NID, row-major) from the runs; fills fit. */
static int identify(const dmf_trim_result *tr, double window, double *A, dmf_trim_fit *fit,
                    char *err, size_t errlen)
{
    const dmf_vehicle *v = &tr->vehicle;
    const dmf_case *c = &tr->cas;
    const double dt = c->dt;
    long nsteps = (long)ceil(window / dt);
    if (nsteps < 10) nsteps = 10;
    double z0[DMF_FULL_N];
    trim_z(tr, z0);
    /* Nudges small enough to stay linear, large enough over round-off:
     * 1e-3 of vT in speed, rates that move the wing's edge by as much, 1e-3 rad. */
    double vT = tr->vT, eps[NID] = {1e-3 * vT, 1e-3 * vT, 1e-3 * vT, 2e-3 * vT / v->b,
                                    1e-3 * vT / v->c, 2e-3 * vT / v->b, 1e-3, 1e-3};
    size_t rows = (size_t)(nsteps + 1) * NID;
    double *ref = malloc(sizeof(double) * rows), *runs = malloc(sizeof(double) * rows * NID);
    /* least squares: X (m x NID) A^T = Y (m x NID), m = NID (nsteps - 1) */
    size_t m = (size_t)NID * (size_t)(nsteps - 1);
    double *X = malloc(sizeof(double) * m * NID), *Y = malloc(sizeof(double) * m * NID);
    int rc = -1;
    if (!ref || !runs || !X || !Y) {
        snprintf(err, errlen, "out of memory for %ld perturbation steps", nsteps);
        goto done;
    }
    track tk = {ref, 0, nsteps + 1};
    if (fly(v, c, nsteps, &tk, err, errlen) != 0) goto done;
    for (int j = 0; j < NID; j++) {
        double z[DMF_FULL_N];
        memcpy(z, z0, sizeof z);
        z[id_state[j]] += eps[j];
        dmf_case cj = *c;
        write_z(&cj, z);
        track tj = {runs + (size_t)j * rows, 0, nsteps + 1};
        if (fly(v, &cj, nsteps, &tj, err, errlen) != 0) goto done;
        double *dev = runs + (size_t)j * rows;
        for (size_t q = 0; q < rows; q++) dev[q] -= ref[q];
        for (long r = 1; r < nsteps; r++) {
            size_t row = (size_t)j * (size_t)(nsteps - 1) + (size_t)(r - 1);
            for (int i = 0; i < NID; i++) {
                X[row * NID + i] = dev[r * NID + i];
                Y[row * NID + i] = (dev[(r + 1) * NID + i] - dev[(r - 1) * NID + i]) / (2 * dt);
            }
        }
    }
    /* Column scaling keeps the speeds' and the angles' columns comparable. */
    double s[NID];
    for (int i = 0; i < NID; i++) s[i] = 1 / eps[i];
    for (size_t q = 0; q < m; q++)
        for (int i = 0; i < NID; i++) X[q * NID + i] *= s[i];
    lapack_int info = LAPACKE_dgels(LAPACK_ROW_MAJOR, 'N', (lapack_int)m, NID, NID, X, NID, Y, NID);
    if (info != 0) {
        snprintf(err, errlen, "the perturbation runs do not determine a linear model "
                 "(LAPACK dgels info %d)", (int)info);
        goto done;
    }
    /* Y's first NID rows hold (A S)^T: A[i][k] = Y[k][i] s[k] */
    for (int i = 0; i < NID; i++)
        for (int k = 0; k < NID; k++) A[i * NID + k] = Y[k * NID + i] * s[k];

    /* The identified model's own solution against each run. */
    dmf_linmodel id = {.sys = DMF_FULL, .n = NID, .u0 = tr->vT};
    memcpy(id.A, A, sizeof(double) * NID * NID);
    double complex lam[DMF_FULL_N], vec[DMF_FULL_N * DMF_FULL_N];
    if (dmf_eigen(&id, lam, vec, err, errlen) != 0) goto done;
    lapack_complex_double V[NID * NID], Vinv[NID * NID];
    for (int k = 0; k < NID; k++)
        for (int i = 0; i < NID; i++) {
            V[i * NID + k] = vec[k * DMF_FULL_N + i];
            Vinv[i * NID + k] = i == k;
        }
    lapack_complex_double Vlu[NID * NID];
    lapack_int ipiv[NID];
    memcpy(Vlu, V, sizeof Vlu);
    if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, NID, NID, Vlu, NID, ipiv, Vinv, NID) != 0) {
        snprintf(err, errlen, "the identified model's eigenvectors are degenerate");
        goto done;
    }
    double sq_err = 0, sq_dev = 0;
    for (int j = 0; j < NID; j++)
        misfit(lam, V, Vinv, runs + (size_t)j * rows, nsteps + 1, dt, s, &sq_err, &sq_dev);
    fit->residual = sq_dev > 0 ? sqrt(sq_err / sq_dev) : NAN;
    fit->runs = NID + 1;
    fit->window = (double)nsteps * dt;
    rc = 0;
done:
    free(ref);
    free(runs);
    free(X);
    free(Y);
    return rc;
}

int dmf_trim_modes(const dmf_trim_result *tr, double window, dmf_mode *modes, dmf_trim_fit *fit,
                   char *err, size_t errlen)
{
    memset(fit, 0, sizeof *fit);
    if (tr->periodic) {
        snprintf(err, errlen, "the Floquet modes of a periodic trim are not available yet");
        return -1;
    }
    double z0[DMF_FULL_N];
    trim_z(tr, z0);
    dmf_linmodel lm;
    if (dmf_aero_models[tr->cas.aero]->memoryless) {
        if (dmf_full_jacobian_at(&tr->vehicle, &tr->cas, z0, &lm, err, errlen) != 0) return -1;
        lm.u0 = tr->vT;
        fit->residual = NAN; /* exact: no fit */
        return dmf_modes(&lm, modes, err, errlen);
    }
    double A[NID * NID];
    if (identify(tr, window, A, fit, err, errlen) != 0) return -1;
    memset(&lm, 0, sizeof lm);
    lm.sys = DMF_FULL;
    lm.n = DMF_FULL_N;
    lm.u0 = tr->vT;
    for (int i = 0; i < NID; i++)
        for (int k = 0; k < NID; k++) lm.A[id_state[i] * DMF_FULL_N + id_state[k]] = A[i * NID + k];
    /* The heading is no identified state, but its kinematics are known:
     * psi' = (q sin phi + r cos phi) / cos theta, linearized at phi = 0;
     * a spiral is named by it. */
    lm.A[11 * DMF_FULL_N + 8] = 1 / cos(z0[10]);
    return dmf_modes(&lm, modes, err, errlen);
}
