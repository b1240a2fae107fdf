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

/* ---- Floquet: a periodic trim ------------------------------------------------ */

/* The monodromy matrix's states: the identified ones and the heading,
 * z[3 .. 11].  The heading changes nothing (its column is e_psi, by
 * symmetry, with no run), but its row puts the heading in the
 * eigenvectors, which tells a spiral from a roll. */
enum { NF = DMF_FLOQUET_N + 1, F0 = 3 };

/* Cycles flown from the prerolled start before each perturbed period:
 * the wake remembers about 4 chords of flight (0.05 s for the drone),
 * so after one period it is in its periodic regime. */
#define FLOQUET_WARMUP 1

/* U given the body state of z (position kept). */
static void set_body(double *U, const double z[DMF_FULL_N])
{
    quat Q = dmf_quat_from_euler(z[9], z[10], z[11]);
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 vI = m3_tmul_v(&R, v3(z[3], z[4], z[5]));
    U[DMF_U] = vI.x; U[DMF_V] = vI.y; U[DMF_W] = vI.z;
    U[DMF_P] = z[6]; U[DMF_Q] = z[7]; U[DMF_R] = z[8];
    dmf_state_set_quat(U, Q);
}

/* One period from the periodic orbit (after the warm-up, the wake kept)
 * with z[F0 + j] nudged by h (j < 0: none); the state at its end. */
static int one_period(const dmf_trim_result *tr, int j, double h, double zend[DMF_FULL_N],
                      char *err, size_t errlen)
{
    dmf_sim *sim = dmf_trim_sim(tr, FLOQUET_WARMUP, NULL, err, errlen);
    if (!sim) return -1;
    double U[DMF_NSTATE], z[DMF_FULL_N];
    memcpy(U, sim->now.U, sizeof U);
    z_of(U, z);
    if (j >= 0) z[F0 + j] += h;
    set_body(U, z); /* the reference too: the same round trip through the angles */
    /* The stepper restarts there, in every run alike: its start error cancels. */
    dmf_sim_restore(sim, sim->now.t, sim->step, U);
    int rc = dmf_trim_fly_periods(sim, tr->period, 1, U);
    if (rc != 0) snprintf(err, errlen, "a perturbation period of the periodic trim failed: %s", sim->err);
    else z_of(U, zend);
    dmf_sim_free(sim);
    return rc;
}

/* The monodromy matrix M (NF x NF, row-major) by one-sided differences. */
static int monodromy(const dmf_trim_result *tr, double *M, dmf_trim_fit *fit, char *err,
                     size_t errlen)
{
    /* Nudges of 1e-5 (of vT in speed, rates that move the wing's edge by
     * as much, rad): the one-sided difference's error is of that order
     * relative, the round-off of the runs (1e-13 of the state) far below. */
    const dmf_vehicle *v = &tr->vehicle;
    double vT = tr->vT, h[NF] = {1e-5 * vT, 1e-5 * vT, 1e-5 * vT, 2e-5 * vT / v->b,
                                 1e-5 * vT / v->c, 2e-5 * vT / v->b, 1e-5, 1e-5, 0};
    double ref[DMF_FULL_N];
    if (one_period(tr, -1, 0, ref, err, errlen) != 0) return -1;
    memset(M, 0, sizeof(double) * NF * NF);
    for (int j = 0; j < NF; j++) {
        if (j == NF - 1) { M[j * NF + j] = 1; break; } /* the heading: no run */
        double z[DMF_FULL_N];
        if (one_period(tr, j, h[j], z, err, errlen) != 0) return -1;
        for (int i = 0; i < NF; i++) {
            double d = z[F0 + i] - ref[F0 + i];
            if (i == NF - 1) d = remainder(d, 2 * M_PI);
            M[i * NF + j] = d / h[j];
        }
    }
    fit->runs = NF;
    fit->window = tr->period;
    fit->warmup = FLOQUET_WARMUP;
    fit->residual = NAN;
    return 0;
}

/* Eigenvector components comparable across modes: speeds over vT,
 * angles, rates over |lambda| (the angle they turn through). */
static void comparable(const double complex *vec, double complex lambda, double vT, double complex *a)
{
    double s = fmax(cabs(lambda), 1e-12);
    for (int i = 0; i < NF; i++) {
        int k = F0 + i;
        a[i] = vec[k] / (k <= 5 ? vT : k <= 8 ? s : 1);
    }
}

/* |cos| of the angle between a Floquet eigenvector and a steady one (or
 * its conjugate: *conj set), both measured as the steady mode's. */
static double similarity(const dmf_mode *f, const dmf_mode *st, double vT, int *conj_better)
{
    double complex a[NF], b[NF], dot = 0, dotc = 0;
    double na = 0, nb = 0;
    comparable(f->vec, st->lambda, vT, a);
    comparable(st->vec, st->lambda, vT, b);
    for (int i = 0; i < NF; i++) {
        dot += conj(a[i]) * b[i];
        dotc += a[i] * b[i];
        na += creal(a[i] * conj(a[i]));
        nb += creal(b[i] * conj(b[i]));
    }
    if (!(na > 0 && nb > 0)) return 0;
    *conj_better = cabs(dotc) > cabs(dot);
    return fmax(cabs(dot), cabs(dotc)) / sqrt(na * nb);
}

/* An eigenvector that matches by less is not taken for the same mode. */
#define FLOQUET_MATCH 0.9

/* Name the Floquet modes f after the steady modes st of the flight with
 * the wing held still (greedy, best match first) and put each matched
 * exponent on the branch nearest its steady mode. */
static void continue_steady(dmf_mode *f, int nf, const dmf_mode *st, int ns, double T, double vT)
{
    int taken_f[DMF_MAX_MODES] = {0}, taken_s[DMF_MAX_MODES] = {0};
    for (;;) {
        int bf = -1, bs = -1, bconj = 0;
        double best = FLOQUET_MATCH;
        for (int i = 0; i < nf; i++)
            for (int k = 0; k < ns; k++) {
                int cj = 0;
                double m = taken_f[i] || taken_s[k] ? 0 : similarity(&f[i], &st[k], vT, &cj);
                if (m > best) best = m, bf = i, bs = k, bconj = cj;
            }
        if (bf < 0) return;
        taken_f[bf] = taken_s[bs] = 1;
        dmf_mode *m = &f[bf];
        if (bconj) {
            m->lambda = conj(m->lambda);
            for (int i = 0; i < DMF_FULL_N; i++) m->vec[i] = conj(m->vec[i]);
        }
        /* The multiplier fixes the exponent's im to within 2 pi / T. */
        double im = cimag(m->lambda), target = cimag(st[bs].lambda);
        im += 2 * M_PI / T * round((target - im) * T / (2 * M_PI));
        m->lambda = creal(m->lambda) + I * im;
        dmf_mode_figures(m);
        snprintf(m->name, sizeof m->name, "%s", st[bs].name);
    }
}

/* The steady modes of tr's flight with the wing held still. */
static int held_wing_modes(const dmf_trim_result *tr, dmf_mode *modes, char *err, size_t errlen)
{
    dmf_vehicle v = tr->vehicle;
    dmf_case c = tr->cas;
    dmf_param_target target = {&v, &c, NULL};
    static const char *const held[] = {"flap.h0", "flap.theta0"};
    for (size_t i = 0; i < sizeof held / sizeof held[0]; i++)
        if (dmf_param_set_si(dmf_param_find(held[i]), target, 0, err, errlen) != 0) return -1;
    dmf_trim_request rq = {.kind = DMF_TRIM_GLIDE};
    dmf_trim_result still;
    if (dmf_trim(&v, &c, &rq, &still, err, errlen) != 0) return -1;
    dmf_trim_fit fit;
    return dmf_trim_modes(&still, DMF_TRIM_MODES_WINDOW, modes, &fit, err, errlen);
}

static int floquet_modes(const dmf_trim_result *tr, dmf_mode *modes, dmf_trim_fit *fit, char *err,
                         size_t errlen)
{
    double M[NF * NF];
    if (monodromy(tr, M, fit, err, errlen) != 0) return -1;
    dmf_linmodel mono = {.sys = DMF_FULL, .n = NF, .u0 = tr->vT};
    memcpy(mono.A, M, sizeof M);
    double complex mu[DMF_FULL_N], vec[DMF_FULL_N * DMF_FULL_N];
    if (dmf_eigen(&mono, mu, vec, err, errlen) != 0) return -1;
    /* The exponents, principal branch, eigenvectors in full coordinates. */
    double complex lambda[DMF_FULL_N], full[DMF_FULL_N * DMF_FULL_N] = {0};
    for (int k = 0; k < NF; k++) {
        lambda[k] = cabs(mu[k]) > 0 ? clog(mu[k]) / tr->period : -INFINITY;
        for (int i = 0; i < NF; i++) full[k * DMF_FULL_N + F0 + i] = vec[k * DMF_FULL_N + i];
    }
    dmf_linmodel lm = {.sys = DMF_FULL, .n = NF, .u0 = tr->vT};
    int n = dmf_modes_of_eigen(&lm, lambda, full, modes);
    dmf_mode steady[DMF_MAX_MODES];
    int ns = held_wing_modes(tr, steady, err, errlen);
    if (ns < 0) return -1;
    /* A multiplier below the differences' resolution is no measurement:
     * only a bound on the decay.  Those modes keep out of the matching. */
    int nres = 0, unresolved = 0;
    for (int k = 0; k < n; k++) {
        if (cabs(cexp(modes[k].lambda * tr->period)) >= DMF_FLOQUET_MU_MIN) {
            modes[nres++] = modes[k];
            continue;
        }
        unresolved++;
    }
    continue_steady(modes, nres, steady, ns, tr->period, tr->vT);
    for (int k = 0; k < unresolved; k++) { /* at the end, their exponent the bound */
        dmf_mode *m = &modes[nres + k];
        memset(m, 0, sizeof *m);
        m->lambda = log(DMF_FLOQUET_MU_MIN) / tr->period;
        dmf_mode_figures(m);
        snprintf(m->name, sizeof m->name, "unresolved-%d", k + 1);
    }
    fit->floquet = 1;
    for (int k = 0; k < n; k++) fit->mu[k] = k < nres ? cexp(modes[k].lambda * tr->period) : 0;
    return n;
}

int dmf_trim_modes(const dmf_trim_result *tr, double window, dmf_mode *modes, dmf_trim_fit *fit,
                   char *err, size_t errlen)
{
    memset(fit, 0, sizeof *fit);
    if (tr->periodic) return floquet_modes(tr, modes, fit, err, errlen);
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

int dmf_trim_excite(const dmf_trim_result *tr, const dmf_mode *m, double amplitude, dmf_case *c,
                    char *err, size_t errlen)
{
    /* The components that measure the amplitude: speeds over vT, angles;
     * the rates follow from the eigenvector. */
    int best = -1;
    double big = 0;
    for (int k = 3; k < DMF_FULL_N; k++) {
        if (k >= 6 && k <= 8) continue;
        double a = cabs(m->vec[k]) / (k <= 5 ? tr->vT : 1);
        if (a > big) big = a, best = k;
    }
    if (best < 0 || !(big > 0)) {
        snprintf(err, errlen, "mode %s has no speed or angle component to scale%s", m->name,
                 strncmp(m->name, "unresolved", 10) == 0 ? " (its multiplier is below the "
                 "resolution of the monodromy matrix: no eigenvector)" : "");
        return -1;
    }
    double complex phase = conj(m->vec[best]) / cabs(m->vec[best]);
    double z[DMF_FULL_N];
    trim_z(tr, z);
    for (int k = 3; k < DMF_FULL_N; k++) z[k] += creal(m->vec[k] * phase) * amplitude / big;
    *c = tr->cas;
    write_z(c, z);
    return 0;
}
