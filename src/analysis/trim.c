/* trim.c - steady and periodic trim (trim.h): Newton's method on the
 * residuals of the sim itself, so that a run started from the trim flies
 * the model the trim solved (same aero model, same prerolled wake, same
 * stepper from t = 0).
 *
 * Each unknown has bounds: a Newton step is shortened to at most max_step
 * per unknown and then clipped to the bounds; an iteration that does not
 * lower the residual gets a fresh finite-difference Jacobian, then shorter
 * steps.  A failure names the equation with the largest (scaled) residual
 * at the closest point reached and the unknowns that sit on a bound. */
#include <lapacke.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include "dmf/metrics.h"
#include "dmf/model.h"
#include "dmf/trim.h"

#define DEG (M_PI / 180)

/* The unknowns a trim may free, their bounds and what a bound means. */
typedef enum { K_VT, K_ALPHA, K_GAMMA, K_CONTROL, K_UB, K_WB, K_Q, K_THETA, K_N } unknown_id;

typedef struct {
    const char *name, *unit;
    int angle;               /* shown in deg (rates in deg/s) */
    double lo, hi;           /* SI; the control's come from its parameter */
    const char *why_lo, *why_hi;
} unknown_row;

static const unknown_row unknowns[K_N] = {
    [K_VT] = {"vT", "m/s", 0, 0.5, 1000, "vT going to zero: nothing holds the weight",
              "beyond any speed these models hold"},
    [K_ALPHA] = {"alpha", "deg", 1, -15 * DEG, 15 * DEG,
                 "beyond attached flow, where neither the linear derivatives nor the vortex "
                 "lattice (no stall) hold",
                 "beyond attached flow, where neither the linear derivatives nor the vortex "
                 "lattice (no stall) hold"},
    [K_GAMMA] = {"gamma", "deg", 1, -80 * DEG, 80 * DEG, "a vertical dive", "a vertical climb"},
    [K_CONTROL] = {"control", "deg", 1, 0, 0, NULL, NULL}, /* unit, bounds and why: its control_row */
    [K_UB] = {"uB", "m/s", 0, -1000, -0.5, "beyond any speed these models hold",
              "the forward speed going to zero"},
    [K_WB] = {"wB", "m/s", 0, -1000, 1000, "beyond any speed", "beyond any speed"},
    [K_Q] = {"q", "deg/s", 1, -3, 3, "a pitch rate of a loop, not a cycle of flight",
             "a pitch rate of a loop, not a cycle of flight"},
    [K_THETA] = {"theta", "deg", 1, -80 * DEG, 80 * DEG, "a vertical attitude",
                 "a vertical attitude"},
};

typedef struct trim_ctx trim_ctx;
/* Residuals F(x) of the n equations at unknowns x; 0 or -1 with t->err. */
typedef int (*residual_fn)(trim_ctx *t, const double *x, double *F);

struct trim_ctx {
    dmf_vehicle v;           /* working copies: each evaluation writes the unknowns in */
    dmf_case c;
    const dmf_param *control;
    const char *control_why; /* what its bound means */
    double vT_fixed;         /* m/s, DMF_TRIM_SPEED */
    double gamma_fixed;      /* rad, DMF_TRIM_GAMMA */
    double period;           /* s, periodic */
    int n;
    unknown_id id[DMF_TRIM_MAXEQ];
    double lo[DMF_TRIM_MAXEQ], hi[DMF_TRIM_MAXEQ];
    double max_step[DMF_TRIM_MAXEQ], fd[DMF_TRIM_MAXEQ]; /* SI */
    double fscale[DMF_TRIM_MAXEQ]; /* residual scales: the norm and the tolerances */
    const char *eq_name[DMF_TRIM_MAXEQ], *eq_unit[DMF_TRIM_MAXEQ];
    int eq_angle[DMF_TRIM_MAXEQ];
    double tol_ok, tol_tight;  /* scaled residual accepted; aimed at */
    int broyden;               /* update the Jacobian between fresh ones (costly residuals) */
    residual_fn f;
    double means[4];           /* periodic: cycle means of the last evaluation */
    double accepted_means[4];  /* ... and of the point Newton stands on */
    long evals;
    int iterations;
    char err[400];
};

/* ---- body states ------------------------------------------------------------- */

void dmf_trim_write_state(dmf_case *c, const double x[DMF_TRIM_NX])
{
    c->phi = 0;
    c->theta = x[DMF_TRIM_THETA];
    mat3 R = dmf_quat_to_dcm(dmf_quat_from_euler(0, c->theta, c->psi));
    vec3 vI = m3_tmul_v(&R, v3(x[DMF_TRIM_UB], 0, x[DMF_TRIM_WB]));
    c->uI = vI.x; c->vI = vI.y; c->wI = vI.z;
    c->p = 0; c->q = x[DMF_TRIM_Q]; c->r = 0;
}

/* Body state x and the flight values f = (vT, alpha, gamma, theta) of U. */
static void body_of(const double *U, double x[DMF_TRIM_NX], double f[4])
{
    quat Q = dmf_quat_normalize(dmf_state_quat(U));
    mat3 R = dmf_quat_to_dcm(Q);
    vec3 vI = dmf_state_vel(U), vB = m3_mul_v(&R, vI);
    double phi, theta, psi, vT = v3_norm(vI);
    dmf_quat_to_euler(Q, &phi, &theta, &psi);
    x[DMF_TRIM_UB] = vB.x; x[DMF_TRIM_WB] = vB.z; x[DMF_TRIM_Q] = U[DMF_Q]; x[DMF_TRIM_THETA] = theta;
    f[0] = vT;
    f[1] = vT > 0 ? atan2(-vB.z, -vB.x) : 0;
    f[2] = vT > 0 ? asin(vI.z / vT) : 0;
    f[3] = theta;
}

/* ---- the one-period map ------------------------------------------------------ */

/* U at time t between two steps (t0, U0, dU0) and (t1, U1, dU1): cubic Hermite. */
static void hermite(double t0, const double *U0, const double *dU0, double t1, const double *U1,
                    const double *dU1, double t, double *U)
{
    double h = t1 - t0, s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    for (int i = 0; i < DMF_NSTATE; i++)
        U[i] = h00 * U0[i] + h10 * h * dU0[i] + h01 * U1[i] + h11 * h * dU1[i];
}

static int fly_fail(dmf_sim *sim, char *err, size_t errlen)
{
    snprintf(err, errlen, "%s", sim->err);
    dmf_sim_free(sim);
    return -1;
}

/* Fly sim from its current time t0 through ncycles periods T (see
 * dmf_trim_cycle_map; x may be NULL too); it stops at the first step at or
 * past t0 + ncycles T, U_end (may be NULL) the state there exactly.  -1
 * with sim->err. */
static int fly_cycles(dmf_sim *sim, double T, int ncycles, double (*x)[DMF_TRIM_NX],
                      double (*means)[4], double *U_end)
{
    if (dmf_sim_current_loads(sim) != 0) return -1;
    const double start = sim->now.t;
    double f_prev[4], t_prev = start, integral[4] = {0}, unkept[DMF_TRIM_NX];
    body_of(sim->now.U, x ? x[0] : unkept, f_prev);
    if (U_end) memcpy(U_end, sim->now.U, sizeof(double) * DMF_NSTATE);
    int k = 1;
    while (k <= ncycles) {
        double U0[DMF_NSTATE], dU0[DMF_NSTATE], t0 = sim->now.t;
        memcpy(U0, sim->now.U, sizeof U0);
        memcpy(dU0, sim->dU, sizeof dU0);
        if (dmf_sim_advance(sim, 1, NULL, 0, NULL) != DMF_RUN_OK) return -1;
        if (dmf_sim_current_loads(sim) != 0) return -1;
        double t1 = sim->now.t, xs[DMF_TRIM_NX], f1[4];
        /* Cycle starts within this step: close the cycle's mean there. */
        while (k <= ncycles && t1 >= start + k * T) {
            double UT[DMF_NSTATE], fT[4], tk = start + k * T;
            hermite(t0, U0, dU0, t1, sim->now.U, sim->dU, tk, UT);
            body_of(UT, x ? x[k] : unkept, fT);
            if (U_end) memcpy(U_end, UT, sizeof UT);
            for (int i = 0; i < 4; i++) {
                integral[i] += (tk - t_prev) * (f_prev[i] + fT[i]) / 2;
                if (means) means[k - 1][i] = integral[i] / T;
                integral[i] = 0;
                f_prev[i] = fT[i];
            }
            t_prev = tk;
            k++;
        }
        body_of(sim->now.U, xs, f1);
        for (int i = 0; i < 4; i++) {
            integral[i] += (t1 - t_prev) * (f_prev[i] + f1[i]) / 2;
            f_prev[i] = f1[i];
        }
        t_prev = t1;
    }
    return 0;
}

int dmf_trim_fly_periods(dmf_sim *sim, double T, int n, double U_end[DMF_NSTATE])
{
    return fly_cycles(sim, T, n, NULL, NULL, U_end);
}

int dmf_trim_cycle_map(const dmf_vehicle *v, const dmf_case *c, double T, int ncycles,
                       double (*x)[DMF_TRIM_NX], double (*means)[4], char *err, size_t errlen)
{
    dmf_sim *sim = dmf_sim_create(v, c, (dmf_recording){0, 0}, err, errlen);
    if (!sim) return -1;
    if (fly_cycles(sim, T, ncycles, x, means, NULL) != 0) return fly_fail(sim, err, errlen);
    dmf_sim_free(sim);
    return 0;
}

dmf_sim *dmf_trim_sim(const dmf_trim_result *r, int cycles, double U_start[DMF_NSTATE],
                      char *err, size_t errlen)
{
    dmf_sim *sim = dmf_sim_create(&r->vehicle, &r->cas, (dmf_recording){0, 0}, err, errlen);
    if (!sim) return NULL;
    int n = r->periodic && cycles > 0 ? cycles : 0;
    if (fly_cycles(sim, r->period, n, NULL, NULL, U_start) != 0) {
        fly_fail(sim, err, errlen);
        return NULL;
    }
    return sim;
}

/* ---- residuals ----------------------------------------------------------------- */

static double unknown_value(const trim_ctx *t, const double *x, unknown_id k, double dflt)
{
    for (int j = 0; j < t->n; j++)
        if (t->id[j] == k) return x[j];
    return dflt;
}

static int set_control(trim_ctx *t, dmf_vehicle *v, dmf_case *c, double value)
{
    dmf_param_target target = {v, c, NULL};
    return dmf_param_set_si(t->control, target, value, t->err, sizeof t->err);
}

/* The steady flight of x written into the working copies. */
static int apply_steady(trim_ctx *t, const double *x, dmf_vehicle *v, dmf_case *c)
{
    double vT = unknown_value(t, x, K_VT, t->vT_fixed), alpha = unknown_value(t, x, K_ALPHA, 0);
    double gamma = unknown_value(t, x, K_GAMMA, t->gamma_fixed);
    double body[DMF_TRIM_NX] = {-vT * cos(alpha), -vT * sin(alpha), 0, alpha + gamma};
    dmf_trim_write_state(c, body);
    return t->control ? set_control(t, v, c, unknown_value(t, x, K_CONTROL, 0)) : 0;
}

/* Steady: the body-axis accelerations and the pitch acceleration at t = 0
 * (q = 0 and wings level, so d(vB)/dt = R d(vI)/dt). */
static int steady_residual(trim_ctx *t, const double *x, double *F)
{
    if (apply_steady(t, x, &t->v, &t->c) != 0) return -1;
    dmf_sim *sim = dmf_sim_create(&t->v, &t->c, (dmf_recording){0, 0}, t->err, sizeof t->err);
    t->evals++;
    if (!sim) return -1;
    if (dmf_sim_current_loads(sim) != 0) return fly_fail(sim, t->err, sizeof t->err);
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(sim->now.U));
    vec3 aB = m3_mul_v(&R, v3(sim->dU[DMF_U], sim->dU[DMF_V], sim->dU[DMF_W]));
    F[0] = aB.x;
    F[1] = aB.z;
    F[2] = sim->dU[DMF_Q];
    dmf_sim_free(sim);
    return 0;
}

/* Periodic: what the first two periods of a run from x change of the
 * body state, on average.  The first starts on the prerolled wake, the
 * second on the wake of the first (periodic): a state one of them gave
 * back exactly would miss by the whole start error of the prerolled wake
 * at the other; their mean splits it between them. */
static int periodic_residual(trim_ctx *t, const double *x, double *F)
{
    dmf_trim_write_state(&t->c, x);
    double xs[3][DMF_TRIM_NX], means[2][4];
    t->evals += 2;
    if (dmf_trim_cycle_map(&t->v, &t->c, t->period, 2, xs, means, t->err, sizeof t->err) != 0)
        return -1;
    for (int i = 0; i < DMF_TRIM_NX; i++) F[i] = (xs[1][i] + xs[2][i]) / 2 - x[i];
    for (int i = 0; i < 4; i++) t->means[i] = (means[0][i] + means[1][i]) / 2;
    return 0;
}

/* ---- Newton's method ------------------------------------------------------------ */

static double scaled_norm(const trim_ctx *t, const double *F)
{
    double s = 0;
    for (int i = 0; i < t->n; i++) s += (F[i] / t->fscale[i]) * (F[i] / t->fscale[i]);
    return sqrt(s);
}

static int jacobian(trim_ctx *t, const double *x, const double *F, double *J)
{
    for (int j = 0; j < t->n; j++) {
        double xp[DMF_TRIM_MAXEQ], Fp[DMF_TRIM_MAXEQ];
        memcpy(xp, x, sizeof xp);
        double h = x[j] + t->fd[j] <= t->hi[j] ? t->fd[j] : -t->fd[j];
        xp[j] += h;
        if (t->f(t, xp, Fp) != 0) return -1;
        for (int i = 0; i < t->n; i++) J[i * t->n + j] = (Fp[i] - F[i]) / h;
    }
    return 0;
}

/* A Newton step dx = -J^-1 F; -1 when J is singular. */
static int newton_step(const trim_ctx *t, const double *J, const double *F, double *dx)
{
    double A[DMF_TRIM_MAXEQ * DMF_TRIM_MAXEQ];
    lapack_int ipiv[DMF_TRIM_MAXEQ], n = t->n;
    memcpy(A, J, sizeof(double) * (size_t)(n * n));
    for (int i = 0; i < n; i++) dx[i] = -F[i];
    double big = 0;
    for (int i = 0; i < n * n; i++) big = fmax(big, fabs(A[i]));
    if (LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, A, n, ipiv, dx, 1) != 0) return -1;
    for (int i = 0; i < n; i++) /* a pivot at rounding level: no direction */
        if (!(fabs(A[i * n + i]) > 1e-12 * big) || !isfinite(dx[i])) return -1;
    return 0;
}

/* x + lam dx, each unknown's change at most its max_step, clipped to the bounds. */
static void trial_point(const trim_ctx *t, const double *x, const double *dx, double lam,
                        double *xn)
{
    double shrink = 1;
    for (int j = 0; j < t->n; j++)
        if (fabs(dx[j]) * lam > t->max_step[j]) shrink = fmin(shrink, t->max_step[j] / (fabs(dx[j]) * lam));
    for (int j = 0; j < t->n; j++)
        xn[j] = fmin(t->hi[j], fmax(t->lo[j], x[j] + lam * shrink * dx[j]));
}

static void broyden_update(int n, double *J, const double *s, const double *y)
{
    double ss = 0, r[DMF_TRIM_MAXEQ];
    for (int j = 0; j < n; j++) ss += s[j] * s[j];
    if (!(ss > 0)) return;
    for (int i = 0; i < n; i++) {
        r[i] = y[i];
        for (int j = 0; j < n; j++) r[i] -= J[i * n + j] * s[j];
    }
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) J[i * n + j] += r[i] * s[j] / ss;
}

typedef enum { NEWTON_OK, NEWTON_STALLED, NEWTON_SINGULAR, NEWTON_ERROR } newton_status;

/* Solve F(x) = 0 from x (updated to the best point found, F its residual). */
static newton_status newton(trim_ctx *t, double *x, double *F)
{
    enum { MAX_ITER = 40 };
    int n = t->n, have_J = 0, fresh = 0; /* fresh: by differences at x, not updated */
    double J[DMF_TRIM_MAXEQ * DMF_TRIM_MAXEQ];
    if (t->f(t, x, F) != 0) return NEWTON_ERROR;
    memcpy(t->accepted_means, t->means, sizeof t->means);
    double norm = scaled_norm(t, F);
    for (t->iterations = 0; t->iterations < MAX_ITER && norm > t->tol_tight;) {
        if (!have_J) {
            if (jacobian(t, x, F, J) != 0) return NEWTON_ERROR;
            have_J = fresh = 1;
        }
        double dx[DMF_TRIM_MAXEQ], xn[DMF_TRIM_MAXEQ], Fn[DMF_TRIM_MAXEQ], norm_n = INFINITY;
        if (newton_step(t, J, F, dx) != 0) {
            if (!fresh) { have_J = 0; continue; }
            return NEWTON_SINGULAR;
        }
        double lam = 1;
        for (int tries = 0; tries < 4; tries++, lam /= 4) {
            trial_point(t, x, dx, lam, xn);
            if (t->f(t, xn, Fn) != 0) return NEWTON_ERROR;
            if ((norm_n = scaled_norm(t, Fn)) < norm) break;
            if (!fresh) break; /* an updated Jacobian: renew it before shorter steps */
        }
        if (!(norm_n < norm)) {
            if (!fresh) { have_J = 0; continue; }
            break; /* no step lowers the residual: converged to its noise, or stalled */
        }
        double s[DMF_TRIM_MAXEQ], y[DMF_TRIM_MAXEQ];
        for (int j = 0; j < n; j++) { s[j] = xn[j] - x[j]; y[j] = Fn[j] - F[j]; }
        memcpy(x, xn, sizeof(double) * (size_t)n);
        memcpy(F, Fn, sizeof(double) * (size_t)n);
        memcpy(t->accepted_means, t->means, sizeof t->means); /* Fn was the last evaluation */
        double before = norm;
        norm = norm_n;
        t->iterations++;
        if (norm <= t->tol_ok && norm > 0.5 * before) break; /* little gained: the noise level */
        if (t->broyden) {
            broyden_update(n, J, s, y);
            fresh = 0;
        } else {
            have_J = 0;
        }
    }
    return norm <= t->tol_ok ? NEWTON_OK : NEWTON_STALLED;
}

/* ---- set-up -------------------------------------------------------------------- */

/* The controls a trim frees: the elevator of each aero model (`trim vT`)
 * and the thrust (`trim gamma`, any model: it acts on the body); their
 * Newton step, difference step (SI: rad, or in units of the weight for a
 * force) and what their bound means. */
typedef struct {
    dmf_trim_kind kind;
    int aero;                /* -1: any */
    const char *param;
    double max_step, fd;
    int per_weight;          /* max_step and fd times m g */
    const char *why;
} control_row;

static const control_row controls[] = {
    {DMF_TRIM_SPEED, DMF_AERO_ID_uvlm, "tail.incidence", 3 * DEG, 1e-7, 0, "the tail cannot hold this speed"},
    {DMF_TRIM_SPEED, DMF_AERO_ID_linear, "de", 3 * DEG, 1e-7, 0, "the elevator cannot hold this speed"},
    {DMF_TRIM_GAMMA, -1, "thrust", 0.3, 1e-7, 1, "beyond any thrust this vehicle could carry"},
};

static const control_row *control_for(dmf_trim_kind kind, int aero)
{
    for (size_t i = 0; i < sizeof controls / sizeof controls[0]; i++)
        if (controls[i].kind == kind && (controls[i].aero == aero || controls[i].aero < 0))
            return &controls[i];
    return NULL;
}

/* A control's SI value per unit shown (rad per deg for an angle). */
static double control_unit(const dmf_param *p) { return p->type == DMF_P_ANGLE ? DEG : 1; }

static void add_unknown(trim_ctx *t, unknown_id k, double lo, double hi, double max_step, double fd)
{
    int j = t->n++;
    t->id[j] = k;
    t->lo[j] = lo;
    t->hi[j] = hi;
    t->max_step[j] = max_step;
    t->fd[j] = fd;
}

static void set_equation(trim_ctx *t, int i, const char *name, const char *unit, int angle,
                         double scale)
{
    t->eq_name[i] = name;
    t->eq_unit[i] = unit;
    t->eq_angle[i] = angle;
    t->fscale[i] = scale;
}

static int set_named(dmf_vehicle *v, dmf_case *c, const char *name, const char *text, char *err,
                     size_t errlen)
{
    const dmf_param *p = dmf_param_find(name);
    dmf_param_target target = {v, c, NULL};
    if (!p) {
        snprintf(err, errlen, "internal: no parameter %s", name);
        return -1;
    }
    return dmf_param_set(p, target, text, err, errlen);
}

/* Where Newton starts a steady trim: option 1 at its reference condition
 * (the point its derivatives hold about); any other model at the case's
 * initial speed and angles when it moves, else at the speed of a lift
 * coefficient of 0.5. */
static void steady_guess(const dmf_vehicle *v, const dmf_case *c, double *vT, double *alpha,
                         double *gamma)
{
    double U[DMF_NSTATE], x[DMF_TRIM_NX], f[4];
    dmf_case_initial_state(c, U);
    body_of(U, x, f);
    if (c->aero == DMF_AERO_ID_linear) {
        *vT = dmf_vehicle_linear(v)->u0;
        *alpha = 0;
        *gamma = dmf_vehicle_linear(v)->theta0;
    } else if (f[0] >= 1) {
        *vT = f[0];
        *alpha = fmax(-10 * DEG, fmin(10 * DEG, f[1]));
        *gamma = fmax(-60 * DEG, fmin(60 * DEG, f[2]));
    } else {
        *vT = sqrt(2 * v->m * c->g / (v->rho * v->S * 0.5));
        *alpha = *gamma = 0;
    }
    *vT = fmax(unknowns[K_VT].lo, fmin(unknowns[K_VT].hi, *vT));
}

static const unknown_row *row(unknown_id k) { return &unknowns[k]; }

static void setup_steady(trim_ctx *t, const dmf_trim_request *rq, double *x)
{
    double vT, alpha, gamma;
    steady_guess(&t->v, &t->c, &vT, &alpha, &gamma);
    if (rq->kind != DMF_TRIM_SPEED) {
        add_unknown(t, K_VT, row(K_VT)->lo, row(K_VT)->hi, 0.3 * vT, 1e-7 * vT);
    } else {
        t->vT_fixed = rq->vT;
        vT = rq->vT;
    }
    add_unknown(t, K_ALPHA, row(K_ALPHA)->lo, row(K_ALPHA)->hi, 3 * DEG, 1e-7);
    if (rq->kind != DMF_TRIM_GAMMA)
        add_unknown(t, K_GAMMA, row(K_GAMMA)->lo, row(K_GAMMA)->hi, 5 * DEG, 1e-7);
    else
        gamma = t->gamma_fixed = rq->gamma;
    if (t->control) {
        const control_row *cr = control_for(rq->kind, t->c.aero);
        double scale = cr->per_weight ? t->v.m * (t->c.g > 0 ? t->c.g : 9.81) : 1;
        double u = control_unit(t->control);
        add_unknown(t, K_CONTROL, t->control->lo * u, t->control->hi * u, cr->max_step * scale,
                    cr->fd * scale);
        t->control_why = cr->why;
    }
    for (int j = 0; j < t->n; j++) {
        dmf_param_target target = {&t->v, &t->c, NULL};
        x[j] = t->id[j] == K_VT ? vT : t->id[j] == K_ALPHA ? alpha : t->id[j] == K_GAMMA ? gamma
               : dmf_param_get_si(t->control, target);
    }
    set_equation(t, 0, "duB/dt", "m/s^2", 0, t->c.g > 0 ? t->c.g : 9.81);
    set_equation(t, 1, "dwB/dt", "m/s^2", 0, t->c.g > 0 ? t->c.g : 9.81);
    set_equation(t, 2, "dq/dt", "deg/s^2", 1, 1 * DEG);
    /* accepted: 1e-9 of the scales, or what the loads resolve (a model
     * whose loads are ragged at 1e-8 of themselves, uvlm.precision mixed,
     * cannot be held closer than some 1e-6: its wing's moment alone is some
     * 100 deg/s^2 on the drone) */
    const dmf_aero_type *aero = dmf_aero_models[t->c.aero];
    double resolution = 0;
    if (aero->loads_resolution) {
        dmf_aero_setup setup = dmf_aero_setup_of(&t->v, &t->c);
        resolution = aero->loads_resolution(&setup);
    }
    t->tol_ok = fmax(1e-9, 100 * resolution);
    t->tol_tight = 1e-14;
    t->broyden = !aero->memoryless;
    t->f = steady_residual;
}

static void setup_periodic(trim_ctx *t, const double *x0, double *x)
{
    double vT = hypot(x0[DMF_TRIM_UB], x0[DMF_TRIM_WB]);
    add_unknown(t, K_UB, row(K_UB)->lo, row(K_UB)->hi, 0.2 * vT, 1e-6 * vT);
    add_unknown(t, K_WB, row(K_WB)->lo, row(K_WB)->hi, 0.2 * vT, 1e-6 * vT);
    add_unknown(t, K_Q, row(K_Q)->lo, row(K_Q)->hi, 0.5, 1e-6);
    add_unknown(t, K_THETA, row(K_THETA)->lo, row(K_THETA)->hi, 3 * DEG, 1e-6);
    memcpy(x, x0, sizeof(double) * DMF_TRIM_NX);
    set_equation(t, 0, "uB(T,2T)-uB(0)", "m/s", 0, vT);
    set_equation(t, 1, "wB(T,2T)-wB(0)", "m/s", 0, vT);
    set_equation(t, 2, "q(T,2T)-q(0)", "deg/s", 1, 1 * DEG);
    set_equation(t, 3, "theta(T,2T)-theta(0)", "deg", 1, 1 * DEG);
    t->tol_ok = 1e-6;
    t->tol_tight = 1e-11;
    t->broyden = 1;
    t->f = periodic_residual;
}

/* What trim cannot do before it starts: -1 with the reason. */
static int refuse(const dmf_vehicle *v, const dmf_case *c, const dmf_trim_request *rq, double T,
                  const dmf_param **control, char *err, size_t errlen)
{
    const char *aero = dmf_aero_models[c->aero]->name;
    *control = NULL;
    if (c->aero == DMF_AERO_ID_none) {
        snprintf(err, errlen, "trim: aero none makes no aerodynamic force, so nothing holds the "
                 "weight and no steady flight exists; set aero linear or uvlm");
        return -1;
    }
    if (c->captive) {
        snprintf(err, errlen, "trim: the case's motion is captive (the body is held at its initial "
                 "state); trim needs `set motion free`");
        return -1;
    }
    if (rq->kind == DMF_TRIM_GLIDE) return 0;
    const control_row *cr = control_for(rq->kind, c->aero);
    if (cr) *control = dmf_param_find(cr->param);
    if (rq->kind == DMF_TRIM_GAMMA) {
        if (T > 0) {
            snprintf(err, errlen, "trim gamma: not for a flapping wing (yet); `trim` finds its "
                     "periodic flight at the controls as set");
            return -1;
        }
        if (!(fabs(rq->gamma) < unknowns[K_GAMMA].hi)) {
            snprintf(err, errlen, "trim gamma: %g deg is out of range; allowed: between %g and %g deg",
                     rq->gamma / DEG, unknowns[K_GAMMA].lo / DEG, unknowns[K_GAMMA].hi / DEG);
            return -1;
        }
        return 0;
    }
    if (!*control) {
        snprintf(err, errlen, "trim vT: aero %s has no elevator that trim frees (aero uvlm's "
                 "tail.incidence and aero linear's de), so nothing can hold another speed; `trim` "
                 "finds its flight at the controls as set", aero);
        return -1;
    }
    if (c->aero == DMF_AERO_ID_linear) {
        const dmf_linear_config *L = dmf_vehicle_linear(v);
        double Mde = L->dim[DMF_D_Mde];
        if (!(L->nd[DMF_D_Mde] != 0 || (!isnan(Mde) && Mde != 0))) {
            snprintf(err, errlen, "trim vT: the vehicle's Cmde is 0, so the elevator de makes no "
                     "pitching moment and holds no other speed; set Cmde (and Czde, Cxde: per "
                     "rad, trailing edge down positive) or use `trim`");
            return -1;
        }
    }
    if (T > 0) {
        snprintf(err, errlen, "trim vT: not for a flapping wing (yet); `trim` finds its periodic "
                 "flight at the controls as set");
        return -1;
    }
    const dmf_param *tail = dmf_param_find("tail.S");
    dmf_param_target target = {(dmf_vehicle *)v, (dmf_case *)c, NULL};
    if (c->aero == DMF_AERO_ID_uvlm && tail && !(dmf_param_get_si(tail, target) > 0)) {
        snprintf(err, errlen, "trim vT: the vehicle has no tail (tail.S = 0), so tail.incidence "
                 "holds no speed");
        return -1;
    }
    if (!(rq->vT >= unknowns[K_VT].lo && rq->vT <= unknowns[K_VT].hi)) {
        snprintf(err, errlen, "trim vT: %g m/s is out of range; allowed: %g to %g m/s", rq->vT,
                 unknowns[K_VT].lo, unknowns[K_VT].hi);
        return -1;
    }
    return 0;
}

/* ---- the result ---------------------------------------------------------------- */

/* The flight values of the unknowns x: vT, alpha, gamma, theta, q, and the body state. */
static void flight_of(const trim_ctx *t, const double *x, int periodic, double f[5],
                      double body[DMF_TRIM_NX])
{
    if (periodic) {
        memcpy(body, x, sizeof(double) * DMF_TRIM_NX);
        f[0] = hypot(x[DMF_TRIM_UB], x[DMF_TRIM_WB]);
        f[1] = atan2(-x[DMF_TRIM_WB], -x[DMF_TRIM_UB]);
        f[3] = x[DMF_TRIM_THETA];
        f[2] = f[3] - f[1];
        f[4] = x[DMF_TRIM_Q];
        return;
    }
    f[0] = unknown_value(t, x, K_VT, t->vT_fixed);
    f[1] = unknown_value(t, x, K_ALPHA, 0);
    f[2] = unknown_value(t, x, K_GAMMA, t->gamma_fixed);
    f[3] = f[1] + f[2];
    f[4] = 0;
    double b[DMF_TRIM_NX] = {-f[0] * cos(f[1]), -f[0] * sin(f[1]), 0, f[3]};
    memcpy(body, b, sizeof b);
}

static size_t append(char *buf, size_t len, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static size_t append(char *buf, size_t len, size_t n, const char *fmt, ...)
{
    if (len >= n) return len;
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(buf + len, n - len, fmt, ap);
    va_end(ap);
    return k > 0 ? len + (size_t)k : len;
}

static void failure(const trim_ctx *t, newton_status st, const double *x, const double *F,
                    int periodic, char *err, size_t n)
{
    int worst = 0;
    for (int i = 1; i < t->n; i++)
        if (fabs(F[i] / t->fscale[i]) > fabs(F[worst] / t->fscale[worst])) worst = i;
    double f[5], body[DMF_TRIM_NX];
    flight_of(t, x, periodic, f, body);
    size_t len = 0;
    const char *what = periodic ? "periodic flight" : "steady flight";
    if (st == NEWTON_SINGULAR)
        len = append(err, len, n, "trim: no %s: the equations do not fix the unknowns there "
                     "(a singular Jacobian: the model's loads do not change with them)", what);
    else
        len = append(err, len, n, "trim: no %s: %s = 0 could not be satisfied (residual %.3g %s)",
                     what, t->eq_name[worst], F[worst] / (t->eq_angle[worst] ? DEG : 1),
                     t->eq_unit[worst]);
    len = append(err, len, n, "; closest point: vT %.6g m/s, alpha %.4g deg, gamma %.4g deg, "
                 "theta %.4g deg", f[0], f[1] / DEG, f[2] / DEG, f[3] / DEG);
    if (periodic) len = append(err, len, n, ", q %.4g deg/s", f[4] / DEG);
    if (t->control)
        len = append(err, len, n, ", %s %.4g %s", t->control->name,
                     unknown_value(t, x, K_CONTROL, 0) / control_unit(t->control), t->control->unit);
    int bound = 0;
    for (int j = 0; j < t->n; j++) {
        if (x[j] != t->lo[j] && x[j] != t->hi[j]) continue;
        const unknown_row *r = row(t->id[j]);
        int is_control = t->id[j] == K_CONTROL;
        const char *name = is_control ? t->control->name : r->name;
        double shown = x[j] / (is_control ? control_unit(t->control) : r->angle ? DEG : 1);
        const char *why = is_control ? t->control_why : x[j] == t->lo[j] ? r->why_lo : r->why_hi;
        len = append(err, len, n, "; %s hit its bound %.4g %s (%s)", name, shown,
                     is_control ? t->control->unit : r->unit, why);
        bound = 1;
    }
    if (!bound && st == NEWTON_STALLED)
        append(err, len, n, "; no unknown at a bound: Newton's method stalled after %d iterations",
               t->iterations);
}

static void fill_result(const trim_ctx *t, const double *x, const double *F, int periodic,
                        dmf_trim_result *out)
{
    double f[5];
    flight_of(t, x, periodic, f, out->x);
    out->periodic = periodic;
    out->period = t->period;
    out->vT = f[0]; out->alpha = f[1]; out->gamma = f[2]; out->theta = f[3]; out->q = f[4];
    out->mean_vT = t->accepted_means[0]; out->mean_alpha = t->accepted_means[1];
    out->mean_gamma = t->accepted_means[2]; out->mean_theta = t->accepted_means[3];
    out->neq = t->n;
    for (int i = 0; i < t->n; i++) {
        out->eq_name[i] = t->eq_name[i];
        out->eq_unit[i] = t->eq_unit[i];
        out->eq_angle[i] = t->eq_angle[i];
        out->residual[i] = F[i];
    }
    out->iterations = t->iterations;
    out->evaluations = t->evals;
    out->control = t->control;
    if (t->control) out->control_value = unknown_value(t, x, K_CONTROL, 0);
    dmf_trim_write_state(&out->cas, out->x);
    if (t->control) {
        dmf_param_target target = {&out->vehicle, &out->cas, NULL};
        dmf_param_set_si(t->control, target, out->control_value, NULL, 0);
    }
}

int dmf_trim(const dmf_vehicle *v, const dmf_case *c, const dmf_trim_request *rq,
             dmf_trim_result *out, char *err, size_t errlen)
{
    trim_ctx t = {0};
    memset(out, 0, sizeof *out);
    double T = dmf_flap_period(v, c); /* 0: a steady trim */
    if (refuse(v, c, rq, T, &t.control, err, errlen) != 0) return -1;
    t.v = *v;
    t.c = *c;
    out->vehicle = *v;
    out->cas = *c;
    if (c->aero == DMF_AERO_ID_uvlm) { /* the wake of steady flight, as `run` prerolls it */
        const dmf_param *start = dmf_param_find("uvlm.start");
        dmf_param_target target = {(dmf_vehicle *)v, (dmf_case *)c, NULL};
        out->impulsive_start = start && dmf_param_get_si(start, target) != 0;
        if (set_named(&t.v, &t.c, "uvlm.start", "prerolled", err, errlen) != 0) return -1;
    }
    double x[DMF_TRIM_MAXEQ], F[DMF_TRIM_MAXEQ];
    if (T > 0) {
        /* Newton starts from the steady flight with the wing held still. */
        dmf_trim_result still;
        dmf_case held = t.c;
        if (set_named(&t.v, &held, "flap.h0", "0", err, errlen) != 0 ||
            set_named(&t.v, &held, "flap.theta0", "0", err, errlen) != 0)
            return -1;
        if (dmf_trim(&t.v, &held, rq, &still, err, errlen) != 0) {
            char why[400];
            snprintf(why, sizeof why, "%s", err);
            snprintf(err, errlen, "trim: the periodic flight starts from the steady one with "
                     "the wing held still, and %s", strncmp(why, "trim: ", 6) ? why : why + 6);
            return -1;
        }
        t.period = T;
        setup_periodic(&t, still.x, x);
    } else {
        setup_steady(&t, rq, x);
    }
    newton_status st = newton(&t, x, F);
    if (st == NEWTON_ERROR) {
        snprintf(err, errlen, "trim: %s", t.err);
        return -1;
    }
    if (st != NEWTON_OK) {
        failure(&t, st, x, F, T > 0, err, errlen);
        return -1;
    }
    fill_result(&t, x, F, T > 0, out);
    return 0;
}
