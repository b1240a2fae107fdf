/* modes.c - eigenvalues and eigenvectors (LAPACK dgeev), mode names and
 * figures, excitation along a mode, and the linear-vs-nonlinear check. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/analysis.h"

int dmf_eigen(const dmf_linmodel *lm, double complex *lambda, double complex *vec, char *err,
              size_t errlen)
{
    int n = lm->n;
    double A[DMF_FULL_N * DMF_FULL_N], wr[DMF_FULL_N], wi[DMF_FULL_N];
    double vr[DMF_FULL_N * DMF_FULL_N];
    memcpy(A, lm->A, sizeof(double) * (size_t)(n * n));
    lapack_int info = LAPACKE_dgeev(LAPACK_ROW_MAJOR, 'N', 'V', n, A, n, wr, wi, NULL, 1, vr, n);
    if (info != 0) {
        snprintf(err, errlen, "eigenvalue computation failed (LAPACK dgeev info %d)", (int)info);
        return -1;
    }
    for (int k = 0; k < n; k++) {
        lambda[k] = wr[k] + I * wi[k];
        for (int i = 0; i < n; i++) {
            double complex x = vr[i * n + k];
            if (wi[k] > 0) x += I * vr[i * n + k + 1];
            else if (wi[k] < 0) x = vr[i * n + k - 1] - I * vr[i * n + k];
            vec[k * DMF_FULL_N + i] = x;
        }
    }
    return 0;
}

/* Longitudinal or lateral?  Compare normalized eigenvector parts. */
static int full_mode_is_lat(const double complex *v, double complex lambda, double u0)
{
    double s = fmax(cabs(lambda), 1e-12);
    double lon = cabs(v[3]) / u0 + cabs(v[5]) / u0 + cabs(v[10]) + cabs(v[7]) / s;
    double lat = cabs(v[4]) / u0 + cabs(v[9]) + cabs(v[11]) + (cabs(v[6]) + cabs(v[8])) / s;
    return lat > lon;
}

void dmf_mode_figures(dmf_mode *m)
{
    double re = creal(m->lambda), im = fabs(cimag(m->lambda));
    m->wn = cabs(m->lambda);
    m->zeta = m->wn > 0 ? -re / m->wn : 0;
    m->period = im > 0 ? 2 * M_PI / im : 0;
    m->t_half = re != 0 ? log(2) / fabs(re) : INFINITY;
}

static int by_magnitude_desc(const void *a, const void *b)
{
    double x = cabs(((const dmf_mode *)a)->lambda), y = cabs(((const dmf_mode *)b)->lambda);
    return (x < y) - (x > y);
}

/* The eigenvector as angles: speeds over u0 (du/u0, alpha = w/u0, beta =
 * v/u0), attitude angles as they are, and a rate with no angle of its own
 * in the system divided by |lambda| (the angle it turns through). */
enum { A_DU, A_ALPHA, A_THETA, A_BETA, A_PHI, A_PSI, A_N };
static const char *const amplitude_names[A_N] = {"du", "alpha", "theta", "beta", "phi", "psi"};

static void angle_amplitudes(const dmf_mode *m, dmf_linsys sys, double u0, double a[A_N])
{
    const double complex *v = m->vec;
    double s = fmax(cabs(m->lambda), 1e-300);
    for (int i = 0; i < A_N; i++) a[i] = 0;
    if (sys == DMF_LONG) {
        a[A_DU] = cabs(v[0]) / u0; a[A_ALPHA] = cabs(v[1]) / u0; a[A_THETA] = cabs(v[3]);
    } else if (sys == DMF_LAT) {
        a[A_BETA] = cabs(v[0]) / u0; a[A_PHI] = cabs(v[3]); a[A_PSI] = cabs(v[2]) / s;
    } else {
        a[A_DU] = cabs(v[3]) / u0; a[A_BETA] = cabs(v[4]) / u0; a[A_ALPHA] = cabs(v[5]) / u0;
        a[A_PHI] = cabs(v[9]); a[A_THETA] = cabs(v[10]); a[A_PSI] = cabs(v[11]);
    }
}

/* The rigid-body modes, each recognized by the states that dominate its
 * eigenvector (Etkin & Reid ch. 6 and 7): a mode that fits none is
 * "unnamed(...)" with its dominant states, not a name by rank. */
static const char *mode_name(const dmf_mode *m, int lat, const double a[A_N])
{
    int oscillating = cimag(m->lambda) != 0;
    if (!lat) {
        if (!oscillating) return NULL;
        if (a[A_DU] > 2 * a[A_ALPHA]) return "phugoid";       /* speed and attitude, alpha ~ const */
        if (a[A_ALPHA] > 2 * a[A_DU]) return "short-period";  /* alpha and pitch, speed ~ const */
        return NULL;
    }
    double big = fmax(a[A_BETA], fmax(a[A_PHI], a[A_PSI]));
    if (oscillating) return a[A_BETA] > 0.2 * big && a[A_PSI] > 0.2 * big ? "dutch-roll" : NULL;
    if (a[A_BETA] > 0.5 * big) return NULL;                  /* sideslip: no rigid-body mode */
    if (a[A_PHI] > 2 * a[A_PSI]) return "roll-subsidence";  /* a roll, little heading change */
    if (a[A_PSI] > 0.5 * a[A_PHI]) return "spiral";          /* bank and heading together */
    return NULL;
}

/* Name a group of modes of one kind. */
static void name_group(dmf_mode *m, int n, int lat, dmf_linsys sys, double u0)
{
    for (int k = 0; k < n; k++) {
        char *out = m[k].name;
        size_t size = sizeof m[k].name;
        if (cabs(m[k].lambda) < 1e-9) { /* e.g. no derivatives */
            snprintf(out, size, "%s", lat ? "lateral-neutral" : "longitudinal-neutral");
            continue;
        }
        double a[A_N], big = 0;
        angle_amplitudes(&m[k], sys, u0, a);
        const char *name = mode_name(&m[k], lat, a);
        if (name) { snprintf(out, size, "%s", name); continue; }
        for (int i = 0; i < A_N; i++) big = fmax(big, a[i]);
        size_t len = (size_t)snprintf(out, size, "unnamed(");
        for (int i = 0; i < A_N; i++)
            if (a[i] >= 0.5 * big && len < size)
                len += (size_t)snprintf(out + len, size - len, "%s%s", out[len - 1] == '(' ? "" : ",",
                                        amplitude_names[i]);
        if (len < size) snprintf(out + len, size - len, ")");
    }
    /* Unique names for `excite`: a second "unnamed(du)" becomes "unnamed(du)-2". */
    for (int k = 0; k < n; k++) {
        int dup = 1;
        for (int j = 0; j < k; j++)
            if (strncmp(m[j].name, m[k].name, strlen(m[k].name)) == 0) dup++;
        if (dup > 1) {
            size_t len = strlen(m[k].name);
            snprintf(m[k].name + len, sizeof m[k].name - len, "-%d", dup);
        }
    }
}

int dmf_modes(const dmf_linmodel *lm, dmf_mode *modes, char *err, size_t errlen)
{
    double complex lambda[DMF_FULL_N], vec[DMF_FULL_N * DMF_FULL_N];
    if (dmf_eigen(lm, lambda, vec, err, errlen) != 0) return -1;
    return dmf_modes_of_eigen(lm, lambda, vec, modes);
}

int dmf_modes_of_eigen(const dmf_linmodel *lm, const double complex *lambda,
                       const double complex *vec, dmf_mode *modes)
{
    double scale = 0;
    for (int k = 0; k < lm->n; k++) scale = fmax(scale, cabs(lambda[k]));
    dmf_mode lon[DMF_MAX_MODES], lat[DMF_MAX_MODES];
    int nlon = 0, nlat = 0;
    for (int k = 0; k < lm->n; k++) {
        if (cimag(lambda[k]) < 0) continue;                     /* keep one of a pair */
        if (lm->sys == DMF_FULL && cabs(lambda[k]) < 1e-7 * fmax(scale, 1)) continue; /* neutral */
        dmf_mode m = {.lambda = lambda[k]};
        memcpy(m.vec, &vec[k * DMF_FULL_N], sizeof m.vec);
        dmf_mode_figures(&m);
        int is_lat = lm->sys == DMF_LAT ||
                     (lm->sys == DMF_FULL && full_mode_is_lat(m.vec, m.lambda, lm->u0));
        if (is_lat) lat[nlat++] = m;
        else lon[nlon++] = m;
    }
    qsort(lon, (size_t)nlon, sizeof lon[0], by_magnitude_desc);
    qsort(lat, (size_t)nlat, sizeof lat[0], by_magnitude_desc);
    name_group(lon, nlon, 0, lm->sys, lm->u0);
    name_group(lat, nlat, 1, lm->sys, lm->u0);
    memcpy(modes, lon, sizeof lon[0] * (size_t)nlon);
    memcpy(modes + nlon, lat, sizeof lat[0] * (size_t)nlat);
    return nlon + nlat;
}

int dmf_excite(const dmf_vehicle *v, const dmf_mode *mode, dmf_linsys sys, double amplitude,
               dmf_case *c, char *err, size_t errlen)
{
    if (sys == DMF_FULL) {
        snprintf(err, errlen, "excite takes a longitudinal or lateral mode");
        return -1;
    }
    /* Normalized components that measure the amplitude: speeds over u0 and
     * angles; rates follow from them through lambda. */
    const dmf_linear_config *L = dmf_vehicle_linear(v);
    double w[DMF_LIN_N] = {1 / L->u0, sys == DMF_LONG ? 1 / L->u0 : 0, 0, 1};
    int best = 0;
    for (int i = 0; i < DMF_LIN_N; i++)
        if (cabs(mode->vec[i]) * w[i] > cabs(mode->vec[best]) * w[best]) best = i;
    double big = cabs(mode->vec[best]) * w[best];
    if (!(big > 0)) {
        snprintf(err, errlen, "mode %s has no speed or angle component to scale", mode->name);
        return -1;
    }
    double complex phase = conj(mode->vec[best]) / cabs(mode->vec[best]);
    double x[DMF_LIN_N];
    for (int i = 0; i < DMF_LIN_N; i++) x[i] = creal(mode->vec[i] * phase) * amplitude / big;

    vec3 v_fm = v3(L->u0, 0, 0), w_fm = v3(0, 0, 0);
    double phi_fm = 0, theta = L->theta0;
    if (sys == DMF_LONG) {
        v_fm.x += x[0]; v_fm.z = x[1]; w_fm.y = x[2]; theta += x[3];
    } else {
        v_fm.y = x[0]; w_fm.x = x[1]; w_fm.z = x[2]; phi_fm = x[3];
    }
    c->phi = -phi_fm; c->theta = theta; c->psi = 0;
    mat3 R = dmf_quat_to_dcm(dmf_quat_from_euler(c->phi, c->theta, c->psi));
    vec3 vI = m3_tmul_v(&R, dmf_fm_to_body(v_fm)), wB = dmf_fm_to_body(w_fm);
    c->x = c->y = 0; /* init.z stays: the altitude (the air, the ground) */
    c->uI = vI.x; c->vI = vI.y; c->wI = vI.z;
    c->p = wB.x; c->q = wB.y; c->r = wB.z;
    return 0;
}

/* The linear system's inputs at t: the run's controls, and the wind on
 * the reference path (the initial position moving on at the initial
 * velocity: the linear model's own position differs to second order) in
 * the FM axes of the reference attitude. */
static void linear_inputs(const dmf_sim *sim, dmf_linsys sys, double t, double *u)
{
    dmf_controls c;
    dmf_sim_controls_at(sim, t, &c);
    const double *U0 = sim->trace.s[0].U;
    vec3 r = v3_add(dmf_state_pos(U0), v3_scale(dmf_state_vel(U0), t));
    vec3 w_I = dmf_wind_at(&sim->inputs, t, r);
    const dmf_linear_config *L = dmf_vehicle_linear(&sim->vehicle);
    mat3 R = dmf_quat_to_dcm(dmf_quat_from_euler(0, L->theta0, 0));
    vec3 w = dmf_body_to_fm(m3_mul_v(&R, w_I));
    if (sys == DMF_LONG) { u[0] = c.de; u[1] = c.thrust; u[2] = w.x; u[3] = w.z; }
    else { u[0] = c.da; u[1] = c.dr; u[2] = w.y; u[3] = 0; }
}

static void linear_rate(const dmf_linmodel *lm, const double *x, const double *u, double *dx)
{
    for (int i = 0; i < DMF_LIN_N; i++) {
        dx[i] = 0;
        for (int k = 0; k < DMF_LIN_N; k++) dx[i] += lm->A[i * DMF_LIN_N + k] * x[k];
        for (int k = 0; k < lm->nin; k++) dx[i] += lm->B[i * lm->nin + k] * u[k];
    }
}

/* x' = A x + B u(t) by rk4 at the case's dt from x0, at each recorded
 * time (out: trace.n rows of n values). */
static void linear_forced(const dmf_sim *sim, const dmf_linmodel *lm, const double *x0, double *out)
{
    enum { n = DMF_LIN_N };
    const dmf_trace *tr = &sim->trace;
    double x[n], t = 0;
    memcpy(x, x0, sizeof x);
    for (size_t s = 0; s < tr->n; s++) {
        double target = tr->s[s].t;
        long steps = (long)ceil((target - t) / sim->cas.dt - 1e-9);
        double h = steps > 0 ? (target - t) / (double)steps : 0;
        for (long k = 0; k < steps; k++) {
            double u0[DMF_LIN_NIN], um[DMF_LIN_NIN], u1[DMF_LIN_NIN], k1[n], k2[n], k3[n], k4[n], y[n];
            linear_inputs(sim, lm->sys, t, u0);
            linear_inputs(sim, lm->sys, t + h / 2, um);
            linear_inputs(sim, lm->sys, t + h, u1);
            linear_rate(lm, x, u0, k1);
            for (int i = 0; i < n; i++) y[i] = x[i] + h / 2 * k1[i];
            linear_rate(lm, y, um, k2);
            for (int i = 0; i < n; i++) y[i] = x[i] + h / 2 * k2[i];
            linear_rate(lm, y, um, k3);
            for (int i = 0; i < n; i++) y[i] = x[i] + h * k3[i];
            linear_rate(lm, y, u1, k4);
            for (int i = 0; i < n; i++) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
            t += h;
        }
        t = target;
        memcpy(out + s * n, x, sizeof x);
    }
}

int dmf_compare_linear(const dmf_sim *sim, double g, dmf_linsys sys, double *max_err,
                       double *t_at, double *series, char *err, size_t errlen)
{
    const dmf_trace *tr = &sim->trace;
    if (tr->n < 2 || tr->s[0].t != 0) {
        snprintf(err, errlen, "no recorded run from t = 0 (a loaded run's record starts "
                 "where it was stored): `reset`, then `run`");
        return -1;
    }
    dmf_linmodel lm;
    if (dmf_linear_matrix(&sim->vehicle, g, sys, &lm, err, errlen) != 0) return -1;
    double complex lambda[DMF_FULL_N], vec[DMF_FULL_N * DMF_FULL_N];
    if (dmf_eigen(&lm, lambda, vec, err, errlen) != 0) return -1;

    /* x(t) = V exp(Lambda t) c with V c = x0 (LAPACK zgesv). */
    enum { n = DMF_LIN_N };
    double x0[n];
    dmf_perturbation(&sim->vehicle, tr->s[0].U, sys, x0);
    lapack_complex_double V[n * n], cvec[n];
    lapack_int ipiv[n];
    for (int i = 0; i < n; i++) {
        cvec[i] = x0[i];
        for (int k = 0; k < n; k++) V[i * n + k] = vec[k * DMF_FULL_N + i];
    }
    if (LAPACKE_zgesv(LAPACK_ROW_MAJOR, n, 1, V, n, ipiv, cvec, 1) != 0) {
        snprintf(err, errlen, "the eigenvectors are degenerate: no modal solution");
        return -1;
    }
    /* With inputs, x' = A x + B u(t) is integrated instead (rk4 at the
     * case's dt), from the same x0. */
    double *forced = NULL;
    if (dmf_sim_has_inputs(sim)) {
        forced = malloc(sizeof(double) * n * tr->n);
        if (!forced) {
            snprintf(err, errlen, "out of memory");
            return -1;
        }
        linear_forced(sim, &lm, x0, forced);
    }
    double lin_max[n] = {0};
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < n; i++) if (pass) { max_err[i] = 0; t_at[i] = 0; }
        for (size_t s = 0; s < tr->n; s++) {
            double t = tr->s[s].t, xn[n], xl[n];
            dmf_perturbation(&sim->vehicle, tr->s[s].U, sys, xn);
            for (int i = 0; i < n; i++) {
                double complex acc = 0;
                for (int k = 0; k < n; k++) acc += cvec[k] * vec[k * DMF_FULL_N + i] * cexp(lambda[k] * t);
                xl[i] = forced ? forced[s * n + i] : creal(acc);
                if (!pass) { lin_max[i] = fmax(lin_max[i], fabs(xl[i])); continue; }
                int speed = i == 0 || (sys == DMF_LONG && i == 1);
                double norm = speed ? dmf_vehicle_linear(&sim->vehicle)->u0 : lin_max[i];
                double e = norm > 0 ? (xn[i] - xl[i]) / norm : 0;
                if (series) {
                    double *row = series + s * (1 + 2 * n);
                    row[0] = t;
                    row[1 + i] = e;
                    row[1 + n + i] = xl[i];
                }
                if (fabs(e) > max_err[i]) { max_err[i] = fabs(e); t_at[i] = t; }
            }
        }
    }
    free(forced);
    return 0;
}
