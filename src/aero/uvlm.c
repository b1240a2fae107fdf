/* uvlm.c - unsteady vortex-lattice solver (see include/dmf/uvlm.h).
 *
 * Plate frame P: the wing frame W rotated by the pitch Theta about the pivot
 * and raised by the heave h; the lattice is fixed in P, so the influence
 * matrix of the wing on itself (A), and that of its chordwise segments (T,
 * for the induced drag), are built once.  The wake lives in the air frame,
 * in which the solver keeps the pose (position p, rotation R: W -> air) of
 * the wing.
 *
 * Committed state at time t_c: pose, Gamma, Phi (and Phi one step earlier),
 * the wake point rows Wp[0..nr] (Wp[0] = the shedding line at t_c) and ring
 * circulations G[0..nr-1] (newest first), and, once rows have been dropped,
 * the circulation of the far row that continues the wake to infinity.
 *
 * Evaluating at t > t_c: move the wing, put a new wake row between the
 * shedding line at t and Wp[0] with the committed trailing-edge circulation
 * (Kutta condition), keep N rows in all (the N-th one becomes the far row),
 * solve A Gamma = rhs with the LU factors, then the loads.  Advance does the
 * same and keeps the result. */
#include <assert.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cblas.h>
#include <lapacke.h>
#include <omp.h>
#include "dmf/uvlm.h"
#include "clones.h"
#include "dmf/uvlm_tree.h"
#include "dmf/vec.h"

#define MAX_PANELS 4096
#define MAX_ROWS 100000
/* The seed's restriction on dt: the shedding line moves at most a quarter
 * chord per step.  A step of exactly a quarter chord (U dt = c / 4) is
 * within it whatever the round-off of the positions, hence the margin
 * (relative 1e-6: far above round-off, far below what matters). */
#define LONG_STEP_CHORDS (0.25 * (1 + 1e-6))

static inline vec3 v3p(const double *a) { return v3(a[0], a[1], a[2]); }

/* A B (vec.h has only matrix-vector products); sums in column order. */
static mat3 m3_mul(const mat3 *A, const mat3 *B)
{
    mat3 C;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            C.m[i][j] = A->m[i][0] * B->m[0][j] + A->m[i][1] * B->m[1][j] + A->m[i][2] * B->m[2][j];
    return C;
}
/* Rotation by the vector w (angle |w|), Rodrigues. */
static mat3 rotvec(vec3 w)
{
    double th = v3_norm(w);
    double a, b;
    if (th < 1e-8) { a = 1 - th * th / 6; b = 0.5 - th * th / 24; }
    else { a = sin(th) / th; b = (1 - cos(th)) / (th * th); }
    mat3 K = {{{0, -w.z, w.y}, {w.z, 0, -w.x}, {-w.y, w.x, 0}}}, E;
    mat3 K2 = m3_mul(&K, &K);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) E.m[i][j] = (i == j ? 1.0 : 0.0) + a * K.m[i][j] + b * K2.m[i][j];
    return E;
}

/* Velocity of a unit segment A->B at P (scalar reference version, for the
 * matrices built once). */
static vec3 seg_vel(vec3 P, vec3 A, vec3 B)
{
    vec3 r1 = v3_sub(P, A), r2 = v3_sub(P, B);
    vec3 c = v3_cross(r1, r2);
    double n1 = v3_norm(r1), n2 = v3_norm(r2), c2 = v3_dot(c, c);
    double l2 = v3_dot(v3_sub(B, A), v3_sub(B, A));
    if (n1 < 1e-12 || n2 < 1e-12 || c2 <= 1e-20 * l2 * (n1 * n1 + n2 * n2)) return v3(0, 0, 0);
    double k = (n1 + n2) / (n1 * n2 * (n1 * n2 + v3_dot(r1, r2))) / (4 * M_PI);
    return v3_scale(c, k);
}

typedef struct {
    double t;
    double h, hd, th, thd;
    mat3 R; vec3 p;      /* pose: W -> air, W origin in air */
    mat3 Q;              /* plate -> air = R * Ry(theta) */
    double ct, st;
} pose;

#define RING_SAVES 16 /* rows a solve's lattice changes: points of 1, strengths of 4 x 2 */
struct dmf_uvlm {
    dmf_uvlm_config cfg;
    int flap_on;          /* the kinematics are inputs (dmf_uvlm_set_flap) */
    dmf_uvlm_flap flap;
    int nx, ny, n, N, np1; /* np1 = ny + 1 */
    double dx, dy, S, dshed, w, xp; /* panel chord, panel span, area, shed offset, omega, pivot x */
    double *xi_row;   /* nx + 1 lattice row positions (plate x) */
    double *eta;      /* ny + 1 spanwise panel edges */
    double *eta_c;    /* ny: collocation points' spanwise position */
    double *eta_m;    /* ny: panel mid-spans, where a panel's load acts */
    double *deta;     /* ny: panel spans */
    double *dgy_w;    /* ny: weight of Gamma_{j+1} - Gamma_{j-1} in a panel's spanwise
                         vortex term, deta_j / (eta_m_{j+1} - eta_m_{j-1}) (1/2 uniform) */
    double *A_lu;     /* n x n LU (column-major, LAPACK) */
    int *ipiv;
    /* the inverses of the full and half systems (column-major), up to
     * INVERSE_MAX_N unknowns (NULL beyond: the LU factors solve), and the
     * product's result */
    double *A_inv, *Ah_inv, *g_inv;
    double *T;        /* n x n row-major: normal velocity of the chordwise segments */
    /* The half span (uvlm.h, Symmetry): columns j < nyh = ceil(ny/2), nh =
     * nx nyh collocation points (k_h = i nyh + j); the LU factors of the
     * half system, a ring plus its mirror image per column (NULL: the
     * symmetry is off); its right-hand side and solution. */
    int nyh, nh;
    double *Ah_lu;
    double *Th;           /* T folded onto the half span (half_matrix) */
    int *ipivh;
    double *gam_h;
    int sym;              /* the committed solution was solved on the half span */
    /* committed */
    double t, tprev;
    int nhist;
    pose pc;
    dmf_uvlm_motion mc;   /* mc.wind: NULL or windc */
    double *windc;        /* 3 n: the committed wind */
    double *gam, *phi, *phi_prev, *dphi;
    int nr, has_far;
    /* The committed wake lives in double-mapped rings (wake_ring_*): each
     * slot stored twice, C rows apart, so that the rows from any slot on
     * are contiguous and a commit moves the head back one slot instead of
     * moving every row; wx, wy, wz and wg are the views from the head. */
    double *wx, *wy, *wz; /* (N+1) x np1 views: point rows 0..nr */
    double *wg;           /* N x ny view: ring circulations 0..nr-1 */
    double *ring_x, *ring_y, *ring_z, *ring_g; /* 2 C rows of np1, 2 Cg rows of ny */
    int ring_C, ring_Cg, ring_head, ring_ghead; /* heads in 1..C, 1..Cg */
    /* The point rows' segment strengths beside the points (2 C rows of
     * np1): those of the committed circulations alone (ring_regular); a
     * solve's lattice is read from the rings in place (ring_lattice), its
     * rows that differ saved and put back after it. */
    double *ring_gs, *ring_gc;
    double *ring_saved;                  /* RING_SAVES x np1, then 2 rows of scratch */
    double *ring_saved_at[RING_SAVES];
    int ring_nsaved;
    /* Committed point row k's serial number is ring_serial - k (each push
     * a new one, never 0); lattice_ids: a solve's lattice's rows' (0 where
     * the call writes them), for the kernel's single-precision copy. */
    long ring_serial;
    long *lattice_ids;
    double *gfar;         /* ny */
    double *fex, *fey, *fez; /* far row's end: the starting vortex's line, fixed in the air */
    double *vwx, *vwy, *vwz; /* free wake: velocity at Wp */
    dmf_uvlm_forces fc;
    double *strip_c;
    long nlong;
    double maxtravel;
    /* scratch */
    int maxlat;           /* lattice points */
    double *lx, *ly, *lz, *lgs, *lgc, *ll2s, *ll2c, *lcirc; /* lattice and ring circulations */
    double *cx, *cy, *cz, *ux, *uy, *uz; /* evaluation points and velocities (>= n and wake pts) */
    double *gam_t, *phi_t, *dphi_t, *wtr, *strip_t;
    double *vkx, *vky, *vkz; /* kinematic velocity at collocation points, plate frame */
    double *vpx, *vpy, *vpz; /* wake-induced velocity, plate frame */
    double *Sx, *Sy, *Sz; /* shedding line at the evaluation time */
    dmf_uvlm_work *work;
    dmf_uvlm_tree *tree;  /* free wake with tree_tol > 0 on a lattice of tree_min_points or more */
    int nthreads;
    /* The solve's kernel call on the team or on one thread (uvlm.h,
     * Threads): calls so far, the next probe's, the
     * choice, the probe's fastest call each way (other work only slows a
     * call, so the fastest is what each way can do). */
    long solve_calls, probe_at;
    int solve_team;
    double probe_s[2];
    dmf_uvlm_stats stats;
    char err[256];
};

static int fail(dmf_uvlm *s, int code, const char *fmt, const char *what)
{
    snprintf(s->err, sizeof s->err, fmt, what);
    return code;
}

const char *const dmf_uvlm_spacing_names[] = {[DMF_UVLM_SPACING_UNIFORM] = "uniform",
                                              [DMF_UVLM_SPACING_COSINE] = "cosine", NULL};

/* The set-up's progress to the caller; ECANCELLED when it asks to stop. */
static int report(dmf_uvlm *s, const char *stage, double done)
{
    if (dmf_progress_report(s->cfg.progress, stage, done) == 0) return 0;
    return fail(s, DMF_UVLM_ECANCELLED, "uvlm: set-up cancelled%s", "");
}

void dmf_uvlm_defaults(dmf_uvlm_config *cfg)
{
    memset(cfg, 0, sizeof *cfg);
    cfg->b = 3.28;
    cfg->c = 0.2;
    cfg->nx = 4;
    cfg->ny = 20;
    cfg->rho = 1.225;
    cfg->dt = 0.00065;
    cfg->t0 = 0;
    cfg->wake_rows = 0;
    cfg->nc = 4;
    cfg->far_wake = 1;
    cfg->wake = DMF_UVLM_WAKE_PRESCRIBED;
    cfg->start = DMF_UVLM_START_PREROLLED;
    cfg->suction = DMF_UVLM_SUCTION_KP;
    cfg->shed_fraction = 0.25;
    cfg->ddt_order = 2;
    cfg->core = 0;
    cfg->tree_tol = DMF_UVLM_TREE_TOL;
    cfg->tree_min_points = DMF_UVLM_TREE_MIN_POINTS;
    cfg->threads = 0;
    cfg->symmetry = 1;
    cfg->kin.pivot = 0.25;
}

int dmf_uvlm_rows_for(double nc, double c, double U, double dt)
{
    if (!(nc > 0) || !(c > 0) || !(U > 0) || !(dt > 0)) return 0;
    double r = nearbyint(nc * c / (U * dt));
    if (!(r >= 0) || r > MAX_ROWS) return 0;
    return (int)r;
}

void dmf_uvlm_set_flap(dmf_uvlm *s, const dmf_uvlm_flap *f)
{
    s->flap_on = f != NULL;
    if (f) s->flap = *f;
}

double dmf_uvlm_k_chord(double f, double c, double U) { return 2 * M_PI * f * c / U; }
double dmf_uvlm_k_semichord(double f, double c, double U) { return M_PI * f * c / U; }
double dmf_uvlm_f_from_k_chord(double k, double c, double U) { return k * U / (2 * M_PI * c); }

/* ---- kinematics and geometry ---- */

static void relative(const dmf_uvlm *s, double t, pose *P)
{
    const dmf_uvlm_kinematics *k = &s->cfg.kin;
    double wt = s->w * t;
    P->t = t;
    if (s->flap_on) { /* the kinematics as inputs */
        const dmf_uvlm_flap *f = &s->flap;
        double a = f->psi + f->phi;
        P->h = f->h0 * sin(f->psi);
        P->hd = f->h0_rate * sin(f->psi) + f->h0 * f->psi_rate * cos(f->psi);
        P->th = f->theta_m + f->theta0 * sin(a);
        P->thd = f->theta_m_rate + f->theta0_rate * sin(a) + f->theta0 * (f->psi_rate + f->phi_rate) * cos(a);
        P->ct = cos(P->th);
        P->st = sin(P->th);
        return;
    }
    P->h = k->h0 * sin(wt);
    P->hd = k->h0 * s->w * cos(wt);
    P->th = k->theta_m + k->theta0 * sin(wt + k->phi);
    P->thd = k->theta0 * s->w * cos(wt + k->phi);
    P->ct = cos(P->th);
    P->st = sin(P->th);
}

/* Ry(theta) as a matrix (x aft, z up, nose up positive). */
static mat3 ry(double ct, double st)
{
    mat3 M = {{{ct, 0, st}, {0, 1, 0}, {-st, 0, ct}}};
    return M;
}

/* Collocation point of panel (i, j) in plate axes: three-quarter chord,
 * mid-span. */
static inline vec3 colloc(const dmf_uvlm *s, int i, int j)
{
    return v3(-0.25 * s->cfg.c + (i + 0.75) * s->dx, s->eta_c[j], 0);
}

/* Plate point (xi, eta, 0) in wing axes. */
static inline vec3 plate_to_w(const dmf_uvlm *s, const pose *P, double xi, double eta)
{
    double d = xi - s->xp;
    return v3(s->xp + d * P->ct, eta, P->h - d * P->st);
}
/* Collocation point of panel (i, j) in wing axes at pose P. */
static inline vec3 colloc_w(const dmf_uvlm *s, const pose *P, int i, int j)
{
    vec3 pc = colloc(s, i, j);
    return plate_to_w(s, P, pc.x, pc.y);
}
static inline vec3 w_to_air(const pose *P, vec3 r)
{
    return v3_add(m3_mul_v(&P->R, r), P->p);
}
/* Kinematic velocity (wing axes) of the wing point r_W. */
static inline vec3 kin_vel(const dmf_uvlm *s, const pose *P, const dmf_uvlm_motion *m, vec3 r)
{
    vec3 V = v3p(m->v), W = v3p(m->omega);
    vec3 rel = v3_sub(r, v3(s->xp, 0, P->h));
    vec3 vr = v3_add(v3(0, 0, P->hd), v3_cross(v3(0, P->thd, 0), rel));
    return v3_add(v3_add(V, v3_cross(W, r)), vr);
}
/* The wind at collocation point k, W axes (uvlm.h: blocks u, v, w of n). */
static inline vec3 wind_at(const dmf_uvlm *s, const double *wind, int k)
{
    return v3(wind[k], wind[s->n + k], wind[2 * s->n + k]);
}
/* Velocity of the wing point r_W relative to the air around it, taken as
 * the wind at collocation point k; the kinematic velocity in still air. */
static inline vec3 rel_vel(const dmf_uvlm *s, const pose *P, const dmf_uvlm_motion *m, vec3 r, int k)
{
    vec3 v = kin_vel(s, P, m, r);
    return m->wind ? v3_sub(v, wind_at(s, m->wind, k)) : v;
}
/* wing axes -> plate axes */
static inline vec3 w_to_plate(const pose *P, vec3 v)
{
    return v3(P->ct * v.x - P->st * v.z, v.y, P->st * v.x + P->ct * v.z);
}
static inline vec3 plate_to_wv(const pose *P, vec3 v)
{
    return v3(P->ct * v.x + P->st * v.z, v.y, -P->st * v.x + P->ct * v.z);
}

/* Pose at time t from the committed one (trapezoid / mean rate). */
static void move(const dmf_uvlm *s, double t, const dmf_uvlm_motion *m, pose *P)
{
    relative(s, t, P);
    double tau = t - s->t;
    if (tau == 0) {
        P->R = s->pc.R;
        P->p = s->pc.p;
    } else {
        vec3 wbar = v3(0.5 * (s->mc.omega[0] + m->omega[0]) * tau,
                      0.5 * (s->mc.omega[1] + m->omega[1]) * tau,
                      0.5 * (s->mc.omega[2] + m->omega[2]) * tau);
        mat3 E = rotvec(wbar);
        P->R = m3_mul(&s->pc.R, &E);
        vec3 a = m3_mul_v(&s->pc.R, v3p(s->mc.v));
        vec3 b = m3_mul_v(&P->R, v3p(m->v));
        P->p = v3_add(s->pc.p, v3_scale(v3_add(a, b), 0.5 * tau)); /* x s commutes: same bits */
    }
    mat3 Ry = ry(P->ct, P->st);
    P->Q = m3_mul(&P->R, &Ry);
}

/* ---- the lattice of one evaluation ---- */
/* Fill gs, gc (and the squared lengths) of the lattice in s->l* with npr
 * point rows already in lx/ly/lz and ring circulations in lcirc (nrings =
 * npr - 1 rows of ny); row 0 starts a lattice, no ring before it. */
/* ---- the committed wake's rings ---- */

/* Storage row of view row k's twin (view row k is storage row head + k). */
static inline size_t ring_twin(int C, int head, int k)
{
    int p = head + k;
    return (size_t)(p >= C ? p - C : p + C);
}

/* Copies view rows k0..k1 to their twins, after writes through the view. */
static void ring_sync(double *base, int width, int C, int head, int k0, int k1)
{
    for (int k = k0; k <= k1; k++)
        memcpy(base + ring_twin(C, head, k) * width, base + ((size_t)head + k) * width,
               (size_t)width * sizeof *base);
}

static void wake_ring_views(dmf_uvlm *s)
{
    size_t o = (size_t)s->ring_head * s->np1;
    s->wx = s->ring_x + o; s->wy = s->ring_y + o; s->wz = s->ring_z + o;
    s->wg = s->ring_g + (size_t)s->ring_ghead * s->ny;
}

/* After writing point rows k0..k1 of wx, wy, wz through the view. */
static void wake_ring_sync_points(dmf_uvlm *s, int k0, int k1)
{
    double *b[3] = {s->ring_x, s->ring_y, s->ring_z};
    for (int c = 0; c < 3; c++) ring_sync(b[c], s->np1, s->ring_C, s->ring_head, k0, k1);
}

static void wake_ring_sync_circulations(dmf_uvlm *s, int k0, int k1)
{
    ring_sync(s->ring_g, s->ny, s->ring_Cg, s->ring_ghead, k0, k1);
}

/* Every row one further from the head: point row 0 and ring 0 are new
 * (and still to be written). */
static void wake_ring_push(dmf_uvlm *s)
{
    s->ring_serial++;
    s->ring_head = s->ring_head > 1 ? s->ring_head - 1 : s->ring_C;
    s->ring_ghead = s->ring_ghead > 1 ? s->ring_ghead - 1 : s->ring_Cg;
    wake_ring_views(s);
}

/* The strengths of a point row's segments between the rings before it
 * (bef) and after it (cur; NULL: none): spanwise gs (np1, the last 0) and,
 * when cur is a ring, chordwise gc (np1). */
static void row_strengths(double *gs, double *gc, const double *cur, const double *bef, int ny)
{
    for (int j = 0; j < ny; j++) gs[j] = (cur ? cur[j] : 0) - (bef ? bef[j] : 0);
    gs[ny] = 0;
    if (cur)
        for (int j = 0; j <= ny; j++) gc[j] = (j > 0 ? cur[j - 1] : 0) - (j < ny ? cur[j] : 0);
}

static void strengths(dmf_uvlm *s, int npr, int cored)
{
    const int ny = s->ny, np1 = s->np1, nrings = npr - 1;
    for (int r = 0; r < npr; r++)
        row_strengths(s->lgs + (size_t)r * np1, s->lgc + (size_t)r * np1,
                      r < nrings ? s->lcirc + (size_t)r * ny : NULL,
                      r > 0 ? s->lcirc + (size_t)(r - 1) * ny : NULL, ny);
    if (cored) {
        const int np = npr * np1;
        for (int q = 0; q + 1 < np; q++) {
            double ax = s->lx[q + 1] - s->lx[q], ay = s->ly[q + 1] - s->ly[q],
                   az = s->lz[q + 1] - s->lz[q];
            s->ll2s[q] = ax * ax + ay * ay + az * az;
        }
        for (int q = 0; q + np1 < np; q++) {
            double ax = s->lx[q + np1] - s->lx[q], ay = s->ly[q + np1] - s->ly[q],
                   az = s->lz[q + np1] - s->lz[q];
            s->ll2c[q] = ax * ax + ay * ay + az * az;
        }
    }
}

static void put_row(dmf_uvlm *s, int r, const double *x, const double *y, const double *z)
{
    size_t o = (size_t)r * s->np1;
    memcpy(s->lx + o, x, s->np1 * sizeof *x);
    memcpy(s->ly + o, y, s->np1 * sizeof *y);
    memcpy(s->lz + o, z, s->np1 * sizeof *z);
}

/* Far end row (fixed in the air frame) after point row r. */
static void far_row(dmf_uvlm *s, int r)
{
    put_row(s, r + 1, s->fex, s->fey, s->fez);
}

/* The far row's end for a wake that starts at infinity (prerolled): the
 * last point row moved 1000 (b + c) along the mean direction of the wake. */
static void far_end_at_infinity(dmf_uvlm *s, int last, const pose *P)
{
    const int np1 = s->np1;
    double ux = 0, uy = 0, uz = 0;
    for (int j = 0; j < np1; j++) {
        ux += s->wx[(size_t)last * np1 + j] - s->wx[j];
        uy += s->wy[(size_t)last * np1 + j] - s->wy[j];
        uz += s->wz[(size_t)last * np1 + j] - s->wz[j];
    }
    double nu = sqrt(ux * ux + uy * uy + uz * uz);
    vec3 u;
    if (nu > 1e-9 * s->cfg.c) u = v3(ux / nu, uy / nu, uz / nu);
    else u = m3_mul_v(&P->R, v3(1, 0, 0));
    double L = 1000 * (s->cfg.b + s->cfg.c);
    size_t i = (size_t)last * np1;
    for (int j = 0; j < np1; j++) {
        s->fex[j] = s->wx[i + j] + L * u.x;
        s->fey[j] = s->wy[i + j] + L * u.y;
        s->fez[j] = s->wz[i + j] + L * u.z;
    }
}

/* Copy committed wake point row k, moved by tau * vw (free wake). */
static void put_wake_row(dmf_uvlm *s, int r, int k, double tau)
{
    const int np1 = s->np1;
    size_t o = (size_t)r * np1, w = (size_t)k * np1;
    if (s->cfg.wake == DMF_UVLM_WAKE_FREE && tau != 0) {
        for (int j = 0; j < np1; j++) {
            s->lx[o + j] = s->wx[w + j] + tau * s->vwx[w + j];
            s->ly[o + j] = s->wy[w + j] + tau * s->vwy[w + j];
            s->lz[o + j] = s->wz[w + j] + tau * s->vwz[w + j];
        }
    } else {
        put_row(s, r, s->wx + w, s->wy + w, s->wz + w);
    }
}

/* Shedding line at pose P into s->S*. */
static void shed_line(dmf_uvlm *s, const pose *P)
{
    double xi = s->xi_row[s->nx];
    for (int j = 0; j < s->np1; j++) {
        vec3 a = w_to_air(P, plate_to_w(s, P, xi, s->eta[j]));
        s->Sx[j] = a.x; s->Sy[j] = a.y; s->Sz[j] = a.z;
    }
}

/* Build the wake lattice seen by the wing at pose P (tau = t - t_c) into
 * s->l*, starting at point row `base`.  Returns the number of point rows
 * written (0: no wake); *nrings_out rings. */
/* The rings of a solve's lattice: the shed ring (gte) first when shed
 * (tau > 0), the committed rings 0..keep-1, the far ring (gfar) last when
 * far; the far row's points are committed row N itself at the first drop
 * (far_end_is_last), else the starting vortex's line fex. */
typedef struct {
    int shed, keep, far, nrings, far_end_is_last;
    const double *gte, *gfar;
} solve_rings;

static solve_rings plan_rings(const dmf_uvlm *s, double tau)
{
    solve_rings d = {tau > 0, s->nr, 0, 0, 0, s->gam + (size_t)(s->nx - 1) * s->ny, NULL};
    if (d.shed && s->nr == s->N) {
        d.keep = s->N - 1; /* committed rows kept after the new one */
        if (s->cfg.far_wake) {
            d.far = 1;
            d.gfar = s->wg + (size_t)(s->N - 1) * s->ny;
            d.far_end_is_last = !s->has_far;
        }
    } else if (!d.shed && s->has_far) {
        d.far = 1;
        d.gfar = s->gfar;
    }
    d.nrings = d.shed + d.keep + d.far;
    return d;
}

static const double *solve_ring(const dmf_uvlm *s, const solve_rings *d, int r)
{
    if (r < 0 || r >= d->nrings) return NULL;
    if (d->shed && r-- == 0) return d->gte;
    return r < d->keep ? s->wg + (size_t)r * s->ny : d->gfar;
}

static int wake_lattice(dmf_uvlm *s, const pose *P, double tau, int base, int *nrings_out)
{
    const int ny = s->ny;
    const solve_rings d = plan_rings(s, tau);
    *nrings_out = d.nrings;
    if (d.nrings == 0) return 0;
    int r = base;
    if (d.shed) {
        shed_line(s, P);
        put_row(s, r++, s->Sx, s->Sy, s->Sz);
    }
    for (int k = 0; k <= d.keep; k++) put_wake_row(s, r++, k, tau); /* committed rows 0..keep */
    if (d.far) {
        if (d.far_end_is_last) put_wake_row(s, r, s->N, tau);
        else far_row(s, r - 1);
        r++;
    }
    for (int g = 0; g < d.nrings; g++)
        memcpy(s->lcirc + (size_t)(base + g) * ny, solve_ring(s, &d, g), ny * sizeof(double));
    return r - base;
}

/* ---- the solve's lattice in place in the rings (prescribed wake) ---- */

/* Committed point row k's strengths from the committed circulations alone
 * (rings k-1 and k): those of every solve's lattice but at its first two
 * and last two rows.  gs is regular for 1 <= k < nr, gc for 0 <= k < nr. */
static void ring_regular(dmf_uvlm *s, int k)
{
    const int np1 = s->np1, ny = s->ny;
    size_t o = ((size_t)s->ring_head + k) * np1;
    row_strengths(s->ring_gs + o, s->ring_gc + o, s->wg + (size_t)k * ny,
                  k > 0 ? s->wg + (size_t)(k - 1) * ny : NULL, ny);
    ring_sync(s->ring_gs, np1, s->ring_C, s->ring_head, k, k);
    ring_sync(s->ring_gc, np1, s->ring_C, s->ring_head, k, k);
}

/* Overwrites np1 values at dst (in a ring), keeping them for ring_restore. */
static void ring_overwrite(dmf_uvlm *s, double *dst, const double *src)
{
    assert(s->ring_nsaved < RING_SAVES);
    double *save = s->ring_saved + (size_t)s->ring_nsaved * s->np1;
    memcpy(save, dst, s->np1 * sizeof *dst);
    s->ring_saved_at[s->ring_nsaved++] = dst;
    memcpy(dst, src, s->np1 * sizeof *dst);
}

static void ring_restore(dmf_uvlm *s)
{
    while (s->ring_nsaved > 0) {
        s->ring_nsaved--;
        memcpy(s->ring_saved_at[s->ring_nsaved], s->ring_saved + (size_t)s->ring_nsaved * s->np1,
               s->np1 * sizeof(double));
    }
}

/* wake_lattice's lattice (base 0) in place: its point rows are view rows
 * *first.. of the rings (the shedding line at -1 when tau > 0, the far row
 * after the committed ones).  Returns the point rows (0: no wake). */
static int ring_lattice(dmf_uvlm *s, const pose *P, double tau, int *first, int *nrings_out)
{
    const int np1 = s->np1, ny = s->ny;
    const solve_rings d = plan_rings(s, tau);
    *nrings_out = d.nrings;
    if (d.nrings == 0) return 0;
    if (d.shed) {
        size_t o = ((size_t)s->ring_head - 1) * np1; /* view row -1: a spare slot */
        shed_line(s, P);
        memcpy(s->ring_x + o, s->Sx, np1 * sizeof(double));
        memcpy(s->ring_y + o, s->Sy, np1 * sizeof(double));
        memcpy(s->ring_z + o, s->Sz, np1 * sizeof(double));
    }
    const int npr = d.nrings + 1;
    *first = -d.shed;
    s->ring_nsaved = 0;
    if (d.far && !d.far_end_is_last) { /* at the first drop, row N is in place */
        size_t o = ((size_t)s->ring_head + *first + npr - 1) * np1;
        ring_overwrite(s, s->ring_x + o, s->fex);
        ring_overwrite(s, s->ring_y + o, s->fey);
        ring_overwrite(s, s->ring_z + o, s->fez);
    }
    /* the rows the call does not write, committed rows 2 on (row 1's
     * strengths change with each commit): their serial numbers */
    for (int r = 0; r < npr; r++) {
        const int v = *first + r;
        s->lattice_ids[r] = v >= 2 && r < npr - 2 ? s->ring_serial - v : 0;
    }
    /* the first two and last two rows' strengths; the others are regular */
    double *gs = s->ring_saved + (size_t)RING_SAVES * np1, *gc = gs + np1;
    for (int r = 0; r < npr; r++) {
        if (r == 2 && npr - 2 > 2) r = npr - 2;
        size_t o = ((size_t)s->ring_head + *first + r) * np1;
        const double *cur = solve_ring(s, &d, r);
        row_strengths(gs, gc, cur, solve_ring(s, &d, r - 1), ny);
        ring_overwrite(s, s->ring_gs + o, gs);
        if (cur) ring_overwrite(s, s->ring_gc + o, gc);
    }
    return npr;
}

#define PROBE_CALLS 8  /* timed each way */
/* Calls to the next probe.  Not lengthened while one thread wins: on a
 * loaded host a probe can find the team slower for a moment, and a verdict
 * kept for 64 times as long cost a 200-s flight up to 40 % of its calls
 * on one thread; probing costs ~0.3 % of a call's time. */
#define REPROBE 2048
/* The team or one thread for a solve's kernel call (the free wake's calls
 * always take the team): during a probe alternately one and the other,
 * timed, then the faster. */
static int solve_threads(dmf_uvlm *s, int solve, int *probing)
{
    *probing = 0;
    if (s->nthreads < 2 || !solve) return s->nthreads;
    if (s->solve_calls++ < s->probe_at) return s->solve_team ? s->nthreads : 1;
    *probing = 1 + (int)(s->solve_calls % 2); /* 1: one thread, 2: the team */
    return *probing == 2 ? s->nthreads : 1;
}

static int mixed(const dmf_uvlm *s) { return s->cfg.precision == DMF_UVLM_PRECISION_MIXED; }

/* solve: a solve's call at the collocation points (else the free wake's). */
static void kernel(dmf_uvlm *s, int solve, const dmf_uvlm_lattice *L, int npts, const double *px,
                   const double *py, const double *pz, double *u, double *v, double *w)
{
    int probing;
    dmf_uvlm_work_set_threads(s->work, solve_threads(s, solve, &probing));
    double t0 = omp_get_wtime();
    dmf_uvlm_induce(s->work, L, npts, px, py, pz, u, v, w);
    double el = omp_get_wtime() - t0;
    s->stats.seconds += el;
    if (probing) {
        if (el < s->probe_s[probing - 1]) s->probe_s[probing - 1] = el;
        if (s->solve_calls == s->probe_at + 2 * PROBE_CALLS) {
            s->solve_team = s->probe_s[1] < s->probe_s[0];
            s->probe_at = s->solve_calls + REPROBE;
            s->probe_s[0] = s->probe_s[1] = INFINITY;
        }
    }
    s->stats.calls++;
    double np = (double)L->nrows * L->ncols;
    double nseg = 2 * np - L->ncols - 1;
    s->stats.flops += (double)npts * (11 * np + 28 * nseg);
}

/* ---- one evaluation: solve and loads at (t, m) ---- */

enum { EVAL_TRIAL, EVAL_SAME, EVAL_START };

typedef struct {
    pose P;
    dmf_uvlm_forces f;
    double travel;
    int half;             /* solved on the half span */
} evalres;

static void loads(dmf_uvlm *s, const pose *P, const dmf_uvlm_motion *m, evalres *E);

/* 1 when there is no wind or all its 3 n values are finite. */
static int wind_finite(const double *wind, int n)
{
    for (int k = 0; wind && k < 3 * n; k++)
        if (!isfinite(wind[k])) return 0;
    return 1;
}

/* 1 when the wind (NULL: none) is mirror-symmetric to the last bit: at
 * the mirrored collocation point (u, -v, w). */
static int wind_symmetric(const dmf_uvlm *s, const double *wind)
{
    const int n = s->n, ny = s->ny;
    for (int i = 0; wind && i < s->nx; i++)
        for (int j = 0; j < s->nyh; j++) {
            int k = i * ny + j, km = i * ny + ny - 1 - j;
            if (wind[k] != wind[km] || wind[n + k] != -wind[n + km] || wind[2 * n + k] != wind[2 * n + km])
                return 0;
        }
    return 1;
}

/* Solve on the half span at motion m (uvlm.h, Symmetry): the symmetry is
 * on, the committed state symmetric, the motion and the wind too. */
static int half_span(const dmf_uvlm *s, const dmf_uvlm_motion *m)
{
    return s->Ah_lu && s->sym && m->v[1] == 0 && m->omega[0] == 0 && m->omega[2] == 0 &&
           wind_symmetric(s, m->wind);
}

/* dgetrs for one right-hand side g (n): the row interchanges, then the two
 * triangular solves column by column, the operations of the reference
 * dtrsv in its order (the same bits), as loops the compiler vectorizes:
 * through the reference BLAS they were ~2 % of the drone's step. */
DMF_CLONES static void lu_solve(const double *LU, const int *ipiv, int n, double *g)
{
    for (int i = 0; i < n; i++) {
        const int p = ipiv[i] - 1;
        if (p != i) { double t = g[i]; g[i] = g[p]; g[p] = t; }
    }
    for (int j = 0; j < n; j++) { /* L, unit diagonal */
        const double x = g[j];
        if (x == 0) continue;
        const double *col = LU + (size_t)j * n;
#pragma omp simd
        for (int i = j + 1; i < n; i++) g[i] -= x * col[i];
    }
    for (int j = n - 1; j >= 0; j--) { /* U */
        if (g[j] == 0) continue;
        const double *col = LU + (size_t)j * n;
        const double x = g[j] /= col[j];
#pragma omp simd
        for (int i = 0; i < j; i++) g[i] -= x * col[i];
    }
}

/* x = Ainv b (Ainv n x n, column-major): the columns' multiples summed in
 * order, element by element (the same bits in every clone); for the
 * drone's 40 unknowns ~0.1 us against ~0.5 us for the two triangular
 * solves, whose inner loops are 1 to 39 long. */
DMF_CLONES static void inverse_apply(const double *Ainv, int n, const double *b, double *x)
{
    for (int i = 0; i < n; i++) x[i] = 0;
    for (int j = 0; j < n; j++) {
        const double bj = b[j], *col = Ainv + (size_t)j * n;
#pragma omp simd
        for (int i = 0; i < n; i++) x[i] += col[i] * bj;
    }
}

static int evaluate(dmf_uvlm *s, double t, const dmf_uvlm_motion *m, int mode, evalres *E)
{
    const int nx = s->nx, ny = s->ny, n = s->n;
    /* the loads' padding too: callers may compare them as bytes (the
     * same bits on rerun and on any number of threads) */
    memset(&E->f, 0, sizeof E->f);
    for (int k = 0; k < 3; k++)
        if (!isfinite(m->v[k]) || !isfinite(m->omega[k]))
            return fail(s, DMF_UVLM_EINVAL, "uvlm: the body motion is not finite%s", "");
    if (!wind_finite(m->wind, n)) return fail(s, DMF_UVLM_EINVAL, "uvlm: the wind is not finite%s", "");
    if (!isfinite(t)) return fail(s, DMF_UVLM_EINVAL, "uvlm: time is not finite%s", "");
    double tau = t - s->t;
    if (mode == EVAL_TRIAL && !(tau >= 0))
        return fail(s, DMF_UVLM_ETIME, "uvlm: time before the committed step%s", "");
    if (mode != EVAL_TRIAL) tau = 0;
    pose *P = &E->P;
    move(s, mode == EVAL_TRIAL ? t : s->t, m, P);

    /* The columns solved: all, or the half span's (point k = i ny + j of
     * the wing is ka = i ncol + j among them). */
    const int half = E->half = half_span(s, m);
    const int ncol = half ? s->nyh : ny, nsolve = nx * ncol;
    /* collocation points (air) and their velocities relative to the air
     * around them (plate): the normal-flow right-hand side and V_rel */
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < ncol; j++) {
            int k = i * ny + j, ka = i * ncol + j;
            vec3 rw = colloc_w(s, P, i, j);
            vec3 a = w_to_air(P, rw);
            s->cx[ka] = a.x; s->cy[ka] = a.y; s->cz[ka] = a.z;
            vec3 vk = w_to_plate(P, rel_vel(s, P, m, rw, k));
            s->vkx[k] = vk.x; s->vky[k] = vk.y; s->vkz[k] = vk.z;
        }
    }
    /* wake-induced velocity; a prescribed wake's lattice is read in place */
    const int in_rings = s->cfg.wake == DMF_UVLM_WAKE_PRESCRIBED && !s->cfg.lattice_copy;
    int nrings, first = 0;
    int npr = in_rings ? ring_lattice(s, P, tau, &first, &nrings) : wake_lattice(s, P, tau, 0, &nrings);
    E->travel = 0;
    if (tau > 0) {
        for (int j = 0; j < s->np1; j++) {
            double ddx = s->Sx[j] - s->wx[j], ddy = s->Sy[j] - s->wy[j], ddz = s->Sz[j] - s->wz[j];
            double d = sqrt(ddx * ddx + ddy * ddy + ddz * ddz) / s->cfg.c;
            if (d > E->travel) E->travel = d;
        }
    }
    if (npr > 0) {
        /* no core at the collocation points: the wing's own matrix has none,
         * and the segment on the shedding line must cancel the wing's
         * trailing segment exactly (the core is for wake-on-wake only) */
        dmf_uvlm_lattice L = {s->lx, s->ly, s->lz, s->lgs, s->lgc, NULL, NULL, npr, s->np1, 0, mixed(s), NULL};
        if (in_rings) {
            size_t o = ((size_t)s->ring_head + first) * s->np1;
            L.x = s->ring_x + o; L.y = s->ring_y + o; L.z = s->ring_z + o;
            L.gs = s->ring_gs + o; L.gc = s->ring_gc + o;
            L.row_ids = s->lattice_ids;
        } else {
            strengths(s, npr, 0);
        }
        kernel(s, 1, &L, nsolve, s->cx, s->cy, s->cz, s->ux, s->uy, s->uz);
        if (in_rings) ring_restore(s);
        for (int i = 0; i < nx; i++)
            for (int j = 0; j < ncol; j++) {
                int k = i * ny + j, ka = i * ncol + j;
                vec3 vp = m3_tmul_v(&P->Q, v3(s->ux[ka], s->uy[ka], s->uz[ka]));
                s->vpx[k] = vp.x; s->vpy[k] = vp.y; s->vpz[k] = vp.z;
            }
    } else {
        for (int k = 0; k < n; k++) s->vpx[k] = s->vpy[k] = s->vpz[k] = 0;
    }
    E->f.wake_rows = nrings;
    /* solve; the half span's solution mirrored onto the other half */
    double *g = half ? s->gam_h : s->gam_t;
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ncol; j++) g[i * ncol + j] = s->vkz[i * ny + j] - s->vpz[i * ny + j];
    const double *inv = half ? s->Ah_inv : s->A_inv;
    if (inv) {
        inverse_apply(inv, nsolve, g, s->g_inv);
        memcpy(g, s->g_inv, (size_t)nsolve * sizeof *g);
    } else {
        lu_solve(half ? s->Ah_lu : s->A_lu, half ? s->ipivh : s->ipiv, nsolve, g);
    }
    for (int i = 0; half && i < nx; i++)
        for (int j = 0; j < ncol; j++)
            s->gam_t[i * ny + j] = s->gam_t[i * ny + ny - 1 - j] = g[i * ncol + j];
    /* potential and its rate */
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < ny; j++) {
            int k = i * ny + j;
            s->phi_t[k] = 0.5 * (s->gam_t[k] + (i > 0 ? s->gam_t[k - ny] : 0));
        }
    if (mode == EVAL_START) {
        for (int k = 0; k < n; k++) s->dphi_t[k] = s->phi_t[k] / s->cfg.dt;
    } else if (mode == EVAL_SAME || tau == 0) {
        memcpy(s->dphi_t, s->dphi, n * sizeof(double));
    } else if (s->cfg.ddt_order == 2 && s->nhist >= 2 && s->t > s->tprev) {
        double h1 = tau, h2 = s->t - s->tprev;
        double a = (2 * h1 + h2) / (h1 * (h1 + h2)), b = (h1 + h2) / (h1 * h2),
               c = h1 / (h2 * (h1 + h2));
        for (int k = 0; k < n; k++)
            s->dphi_t[k] = a * s->phi_t[k] - b * s->phi[k] + c * s->phi_prev[k];
    } else {
        for (int k = 0; k < n; k++) s->dphi_t[k] = (s->phi_t[k] - s->phi[k]) / tau;
    }
    loads(s, P, m, E);
    return 0;
}

/* a . b with vector partial sums (omp simd: an order fixed by the build):
 * one running sum is a chain of dependent additions, 2 us of a 45-us step
 * for the drone's 40 x 80 downwash product (measured). */
DMF_CLONES static double dot_lanes(const double *a, const double *b, int n)
{
    double acc = 0;
#pragma omp simd simdlen(8) reduction(+ : acc)
    for (int l = 0; l < n; l++) acc += a[l] * b[l];
    return acc;
}

typedef struct {
    dmf_uvlm *s;
    int half, ncol, nsolve;
} downwash_rows;

/* Row ka of the trailing-segment downwash product. */
static void downwash_row(void *arg, int ka, int tid)
{
    (void)tid;
    const downwash_rows *D = arg;
    dmf_uvlm *s = D->s;
    const int k = ka / D->ncol * s->ny + ka % D->ncol;
    s->wtr[k] = D->half ? dot_lanes(s->Th + (size_t)ka * D->nsolve, s->gam_h, D->nsolve)
                        : dot_lanes(s->T + (size_t)k * s->n, s->gam_t, s->n);
}

static void loads(dmf_uvlm *s, const pose *P, const dmf_uvlm_motion *m, evalres *E)
{
    const int nx = s->nx, ny = s->ny, n = s->n;
    const double rho = s->cfg.rho, dx = s->dx;
    /* The half span: its columns, each counted twice but the middle one
     * of an odd ny. */
    const int half = E->half, ncol = half ? s->nyh : ny, nsolve = nx * ncol;
    /* trailing-segment downwash (on the kernel's threads: others would
     * spin beside them) */
    const int par = n >= 256;
    downwash_rows D = {s, half, ncol, nsolve};
    dmf_team_for(par ? dmf_uvlm_work_team(s->work) : NULL, par ? s->nthreads : 1, nsolve, 16,
                 downwash_row, &D);
    vec3 V = v3p(m->v);
    double Vn = v3_norm(V);
    vec3 eD = Vn > 0 ? v3_scale(V, -1 / Vn) : v3(1, 0, 0);
    vec3 eL = v3_cross(eD, v3(0, 1, 0));
    double nl = v3_norm(eL);
    eL = nl > 1e-12 ? v3_scale(eL, 1 / nl) : v3(0, 0, 1);
    vec3 nW = plate_to_wv(P, v3(0, 0, 1));
    double sina = v3_dot(nW, eD);
    vec3 Vp = w_to_plate(P, V); /* body translation in plate axes (still air) */
    vec3 F = v3(0, 0, 0), M = v3(0, 0, 0), ref = v3p(s->cfg.ref);
    double Di = 0, Fs = 0;
    for (int j = 0; j < ny; j++) s->strip_t[j] = 0;
    for (int i = 0; i < nx; i++) {
        double xb = s->xi_row[i];
        double xcen = -0.25 * s->cfg.c + (i + 0.5) * dx;
        for (int j = 0; j < ncol; j++) {
            int k = i * ny + j;
            const double wj = half && j != ny - 1 - j ? 2 : 1;
            double et = s->eta_m[j], dy = s->deta[j];
            double g = s->gam_t[k];
            double dgx = g - (i > 0 ? s->gam_t[k - ny] : 0);
            double dgy = s->dgy_w[j] * ((j < ny - 1 ? s->gam_t[k + 1] : 0) - (j > 0 ? s->gam_t[k - 1] : 0));
            double vrx = -s->vkx[k] + s->vpx[k], vry = -s->vky[k] + s->vpy[k];
            double Nqs = rho * (vrx * dgx * dy + vry * dgy * dx);
            double Nus = rho * s->dphi_t[k] * dx * dy;
            double w_ind = s->vpz[k] + s->wtr[k];
            double Fx = 0;
            if (s->cfg.suction == DMF_UVLM_SUCTION_KP) {
                double vtn = m->wind ? w_to_plate(P, v3_sub(V, wind_at(s, m->wind, k))).z : Vp.z;
                Fx = -rho * dgx * dy * (-vtn + w_ind);
            } else if (s->cfg.suction == DMF_UVLM_SUCTION_FULL) {
                vec3 rb = plate_to_w(s, P, xb, et);
                double vkn = w_to_plate(P, rel_vel(s, P, m, rb, k)).z;
                Fx = -rho * dgx * dy * (-vkn + w_ind);
            }
            Di += wj * (Nus * sina - rho * w_ind * dgx * dy);
            Fs -= wj * Fx;
            vec3 fq = plate_to_wv(P, v3(Fx, 0, Nqs)), fu = plate_to_wv(P, v3(0, 0, Nus));
            vec3 rb = v3_sub(plate_to_w(s, P, xb, et), ref);
            vec3 rc = v3_sub(plate_to_w(s, P, xcen, et), ref);
            F = v3_add(F, v3_scale(v3_add(fq, fu), wj));
            M = v3_add(M, v3_scale(v3_add(v3_cross(rb, fq), v3_cross(rc, fu)), wj));
            s->strip_t[j] += v3_dot(v3_add(fq, fu), eL);
        }
    }
    if (half) { /* the mirror image's side force, rolling and yawing moments cancel */
        F.y = M.x = M.z = 0;
        for (int j = 0; j < ncol; j++) s->strip_t[ny - 1 - j] = s->strip_t[j];
    }
    dmf_uvlm_forces *f = &E->f;
    f->F[0] = F.x; f->F[1] = F.y; f->F[2] = F.z;
    f->M[0] = M.x; f->M[1] = M.y; f->M[2] = M.z;
    f->L = v3_dot(F, eL);
    f->D = v3_dot(F, eD);
    f->Di = Di;
    f->suction = Fs;
    f->q = 0.5 * rho * Vn * Vn;
    double qS = f->q * s->S;
    f->CL = qS > 0 ? f->L / qS : 0;
    f->CD = qS > 0 ? f->D / qS : 0;
    f->CDi = qS > 0 ? f->Di / qS : 0;
    f->CM = qS > 0 ? f->M[1] / (qS * s->cfg.c) : 0;
    for (int j = 0; j < ny; j++)
        s->strip_t[j] = f->q > 0 ? s->strip_t[j] / (f->q * s->cfg.c * s->deta[j]) : 0;
    f->h = P->h;
    f->theta = P->th;
    double gte = 0;
    for (int j = 0; j < ny; j++) gte += s->gam_t[(nx - 1) * ny + j] * s->deta[j];
    f->gamma_te = gte / s->cfg.b;
    f->travel = E->travel;
}

/* Velocities of the committed wake points (free wake), from the whole
 * committed lattice: the wing's rings and the wake. */
static void wake_velocities(dmf_uvlm *s)
{
    const int nx = s->nx, ny = s->ny, np1 = s->np1;
    const pose *P = &s->pc;
    for (int i = 0; i < nx; i++) {
        double *x = s->lx + (size_t)i * np1, *y = s->ly + (size_t)i * np1, *z = s->lz + (size_t)i * np1;
        for (int j = 0; j < np1; j++) {
            vec3 a = w_to_air(P, plate_to_w(s, P, s->xi_row[i], s->eta[j]));
            x[j] = a.x; y[j] = a.y; z[j] = a.z;
        }
        memcpy(s->lcirc + (size_t)i * ny, s->gam + (size_t)i * ny, ny * sizeof(double));
    }
    int nrings, npr = wake_lattice(s, P, 0, nx, &nrings);
    if (npr == 0) npr = 1; /* Wp[0] only: the shedding line closes the wing */
    if (npr == 1) put_wake_row(s, nx, 0, 0);
    int tot = nx + npr;
    strengths(s, tot, 1);
    dmf_uvlm_lattice L = {s->lx, s->ly, s->lz, s->lgs, s->lgc, s->ll2s, s->ll2c, tot, np1,
                          s->cfg.core * s->cfg.core,
                          s->cfg.wake_precision == DMF_UVLM_PRECISION_MIXED, NULL};
    /* Once the wake is full its last point row is dropped at the next step
     * (the far wake's end stays where the first dropped row was, or there
     * is none): its velocities are not found (1/64 of the sum at 62 rows)
     * but 0. */
    const int rows = s->nr == s->N && (s->has_far || !s->cfg.far_wake) ? s->nr : s->nr + 1;
    for (size_t q = (size_t)rows * np1; q < (size_t)(s->nr + 1) * np1; q++) s->vwx[q] = s->vwy[q] = s->vwz[q] = 0;
    int npts = rows * np1;
    /* A symmetric flight's wake is the mirror image of itself to the last
     * bit: the velocities of one half's points (and the middle column's)
     * are found, the other half's are their mirror images (u, -v, w), so
     * that it stays so. */
    const int half = s->sym && s->Ah_lu, nh = (np1 + 1) / 2;
    const double *px = s->wx, *py = s->wy, *pz = s->wz;
    double *u = s->vwx, *v = s->vwy, *w = s->vwz;
    if (half) {
        npts = 0;
        for (int r = 0; r < rows; r++)
            for (int j = 0; j < nh; j++, npts++) {
                size_t q = (size_t)r * np1 + j;
                s->cx[npts] = s->wx[q]; s->cy[npts] = s->wy[q]; s->cz[npts] = s->wz[q];
            }
        px = s->cx; py = s->cy; pz = s->cz;
        u = s->ux; v = s->uy; w = s->uz;
    }
    if (!s->tree) {
        kernel(s, 0, &L, npts, px, py, pz, u, v, w);
    } else {
        double t0 = omp_get_wtime(); /* the sizes fit by construction (alloc_solver) */
        dmf_uvlm_tree_induce(s->tree, &L, s->cfg.tree_tol, npts, px, py, pz, u, v, w);
        s->stats.seconds += omp_get_wtime() - t0;
        s->stats.calls++;
    }
    for (int r = 0, k = 0; half && r < rows; r++)
        for (int j = 0; j < nh; j++, k++) {
            size_t q = (size_t)r * np1 + j, qm = (size_t)r * np1 + (np1 - 1 - j);
            s->vwx[q] = s->vwx[qm] = s->ux[k];
            s->vwy[q] = q == qm ? 0 : s->uy[k]; /* the middle column stays in the plane */
            if (qm != q) s->vwy[qm] = -s->uy[k];
            s->vwz[q] = s->vwz[qm] = s->uz[k];
        }
}

static void commit(dmf_uvlm *s, const evalres *E, const dmf_uvlm_motion *m, int mode)
{
    const int n = s->n, ny = s->ny, np1 = s->np1;
    double tau = E->P.t - s->t;
    if (mode == EVAL_TRIAL) {
        /* move the free wake, then shift in the new row */
        if (s->cfg.wake == DMF_UVLM_WAKE_FREE) {
            int npts = (s->nr + 1) * np1;
            for (int q = 0; q < npts; q++) {
                s->wx[q] += tau * s->vwx[q];
                s->wy[q] += tau * s->vwy[q];
                s->wz[q] += tau * s->vwz[q];
            }
            wake_ring_sync_points(s, 0, s->nr);
        }
        if (s->nr == s->N && s->cfg.far_wake) {
            /* the dropped row's circulation continues to the starting
             * vortex, which stays where it was shed */
            if (!s->has_far) {
                size_t o = (size_t)s->N * np1;
                memcpy(s->fex, s->wx + o, np1 * sizeof(double));
                memcpy(s->fey, s->wy + o, np1 * sizeof(double));
                memcpy(s->fez, s->wz + o, np1 * sizeof(double));
            }
            memcpy(s->gfar, s->wg + (size_t)(s->N - 1) * ny, ny * sizeof(double));
            s->has_far = 1;
        }
        int keep = s->nr == s->N ? s->N - 1 : s->nr; /* committed rings kept */
        wake_ring_push(s); /* rows 0..keep become 1..keep+1 */
        memcpy(s->wx, s->Sx, np1 * sizeof(double));
        memcpy(s->wy, s->Sy, np1 * sizeof(double));
        memcpy(s->wz, s->Sz, np1 * sizeof(double));
        memcpy(s->wg, s->gam + (size_t)(s->nx - 1) * ny, ny * sizeof(double));
        wake_ring_sync_points(s, 0, 0);
        wake_ring_sync_circulations(s, 0, 0);
        ring_regular(s, 0);
        if (keep + 1 >= 2) ring_regular(s, 1);
        s->nr = keep + 1;
        if (E->travel > LONG_STEP_CHORDS) {
            s->nlong++;
            if (E->travel > s->maxtravel) s->maxtravel = E->travel;
        }
        memcpy(s->phi_prev, s->phi, n * sizeof(double));
        s->tprev = s->t;
        s->nhist++;
    } else if (mode == EVAL_START) {
        for (int k = 0; k < n; k++) s->phi_prev[k] = 0;
        s->tprev = s->t - s->cfg.dt;
        s->nhist = 1;
    }
    s->t = E->P.t;
    s->pc = E->P;
    s->mc = *m;
    if (m->wind) { /* the caller's buffer may change: keep a copy */
        if (m->wind != s->windc) memcpy(s->windc, m->wind, 3 * (size_t)n * sizeof(double));
        s->mc.wind = s->windc;
    }
    memcpy(s->gam, s->gam_t, n * sizeof(double));
    memcpy(s->phi, s->phi_t, n * sizeof(double));
    memcpy(s->dphi, s->dphi_t, n * sizeof(double));
    memcpy(s->strip_c, s->strip_t, ny * sizeof(double));
    s->fc = E->f;
    s->sym = E->half;
    if (s->cfg.wake == DMF_UVLM_WAKE_FREE) wake_velocities(s);
}

/* ---- set-up ---- */

static int check_config(const dmf_uvlm_config *c, const dmf_uvlm_motion *m0, char *err, size_t n)
{
#define REFUSE(...) do { snprintf(err, n, __VA_ARGS__); return -1; } while (0)
    if (c->nx < 1 || c->ny < 1)
        REFUSE("uvlm: the wing needs at least one panel each way (nx = %d, ny = %d)", c->nx, c->ny);
    if (c->spacing != DMF_UVLM_SPACING_UNIFORM && c->spacing != DMF_UVLM_SPACING_COSINE)
        REFUSE("uvlm: spacing %d is neither uniform nor cosine", (int)c->spacing);
    if ((long)c->nx * c->ny > MAX_PANELS)
        REFUSE("uvlm: %d x %d panels is more than %d", c->nx, c->ny, MAX_PANELS);
    if (!(c->c > 0) || !isfinite(c->c)) REFUSE("uvlm: the chord must be positive and finite (c = %g)", c->c);
    if (!(c->b > 0) || !isfinite(c->b)) REFUSE("uvlm: the span must be positive and finite (b = %g)", c->b);
    if (!(c->rho > 0) || !isfinite(c->rho)) REFUSE("uvlm: the density must be positive (rho = %g)", c->rho);
    if (!(c->dt > 0) || !isfinite(c->dt)) REFUSE("uvlm: the time step must be positive (dt = %g)", c->dt);
    if (!isfinite(c->t0)) REFUSE("uvlm: t0 is not finite%s", "");
    if (c->wake_rows < 0) REFUSE("uvlm: wake rows cannot be negative (%d)", c->wake_rows);
    if (c->wake_rows > MAX_ROWS) REFUSE("uvlm: %d wake rows is too many", c->wake_rows);
    if (c->wake_rows == 0 && !(c->nc > 0 && isfinite(c->nc)))
        REFUSE("uvlm: the wake length nc must be positive (nc = %g chords)", c->nc);
    if (c->wake != DMF_UVLM_WAKE_PRESCRIBED && c->wake != DMF_UVLM_WAKE_FREE) REFUSE("uvlm: unknown wake model%s", "");
    if (c->start != DMF_UVLM_START_PREROLLED && c->start != DMF_UVLM_START_IMPULSIVE) REFUSE("uvlm: unknown start%s", "");
    if (c->suction != DMF_UVLM_SUCTION_KP && c->suction != DMF_UVLM_SUCTION_FULL &&
        c->suction != DMF_UVLM_SUCTION_NONE) REFUSE("uvlm: unknown suction model%s", "");
    if (!(c->shed_fraction >= 0 && c->shed_fraction <= 1))
        REFUSE("uvlm: shed_fraction must be in [0, 1] (%g)", c->shed_fraction);
    if (c->ddt_order != 1 && c->ddt_order != 2) REFUSE("uvlm: ddt_order must be 1 or 2 (%d)", c->ddt_order);
    if (!(c->core >= 0) || !isfinite(c->core)) REFUSE("uvlm: the core radius must be >= 0 (%g)", c->core);
    if (!(c->tree_tol >= 0 && c->tree_tol <= 0.1))
        REFUSE("uvlm: the tree code's tolerance must be in [0, 0.1] (%g)", c->tree_tol);
    if (c->threads < 0) REFUSE("uvlm: threads must be >= 0 (%d)", c->threads);
    const dmf_uvlm_kinematics *k = &c->kin;
    double kv[6] = {k->h0, k->f, k->theta_m, k->theta0, k->phi, k->pivot};
    for (int i = 0; i < 6; i++) if (!isfinite(kv[i])) REFUSE("uvlm: the wing kinematics are not finite%s", "");
    if (k->f < 0) REFUSE("uvlm: the frequency must be >= 0 (f = %g Hz)", k->f);
    for (int i = 0; i < 3; i++)
        if (!isfinite(c->ref[i]) || !isfinite(m0->v[i]) || !isfinite(m0->omega[i]))
            REFUSE("uvlm: the reference point or the initial motion is not finite%s", "");
    if (!wind_finite(m0->wind, c->nx * c->ny)) REFUSE("uvlm: the wind is not finite%s", "");
#undef REFUSE
    return 0;
}

static double *dalloc(size_t n)
{
    size_t bytes = (n ? n : 1) * sizeof(double);
    double *p = aligned_alloc(64, (bytes + 63) / 64 * 64);
    if (p) memset(p, 0, bytes);
    return p;
}

void dmf_uvlm_destroy(dmf_uvlm *s)
{
    if (!s) return;
    double **arr[] = {&s->xi_row, &s->eta, &s->eta_c, &s->eta_m, &s->deta, &s->dgy_w, &s->A_lu, &s->T, &s->gam, &s->phi, &s->phi_prev,
                      &s->dphi, &s->ring_x, &s->ring_y, &s->ring_z, &s->ring_g, &s->ring_gs, &s->ring_gc, &s->ring_saved, &s->gfar, &s->fex, &s->fey, &s->fez, &s->vwx, &s->vwy,
                      &s->vwz, &s->windc, &s->strip_c, &s->lx, &s->ly, &s->lz, &s->lgs, &s->lgc,
                      &s->ll2s, &s->ll2c, &s->lcirc, &s->cx, &s->cy, &s->cz, &s->ux, &s->uy,
                      &s->uz, &s->gam_t, &s->phi_t, &s->dphi_t, &s->wtr, &s->strip_t,
                      &s->vkx, &s->vky, &s->vkz, &s->vpx, &s->vpy, &s->vpz, &s->Sx, &s->Sy,
                      &s->Sz, &s->Ah_lu, &s->Th, &s->gam_h, &s->A_inv, &s->Ah_inv, &s->g_inv};
    for (size_t i = 0; i < sizeof arr / sizeof arr[0]; i++) free(*arr[i]);
    free(s->ipiv);
    free(s->ipivh);
    free(s->lattice_ids);
    dmf_uvlm_work_free(s->work);
    dmf_uvlm_tree_free(s->tree);
    free(s);
}

/* Influence matrices of the wing on itself, plate frame: in blocks of
 * collocation points, with a report between them (each element is
 * computed alone: the blocks change no bit).  0 or ECANCELLED. */
#define REPORTS_PER_STAGE 50
#define MIN_BLOCK 64 /* collocation points: a small lattice is one block */
typedef struct {
    dmf_uvlm *s;
    double *A;
    int k0;
} matrix_columns;

/* Column k0 + c of the influence matrix A (column-major) and row k0 + c of
 * the downwash matrix T. */
static void matrix_column(void *arg, int c, int tid)
{
    (void)tid;
    const matrix_columns *M = arg;
    dmf_uvlm *s = M->s;
    const int nx = s->nx, ny = s->ny, n = s->n, k = M->k0 + c;
    int ik = k / ny, jk = k % ny;
    vec3 P = colloc(s, ik, jk);
    for (int l = 0; l < n; l++) {
        int i = l / ny, j = l % ny;
        vec3 a = v3(s->xi_row[i], s->eta[j], 0), b = v3(s->xi_row[i], s->eta[j + 1], 0);
        vec3 cc = v3(s->xi_row[i + 1], s->eta[j + 1], 0), d = v3(s->xi_row[i + 1], s->eta[j], 0);
        double tr = seg_vel(P, b, cc).z + seg_vel(P, d, a).z;
        double te = seg_vel(P, cc, d).z;
        M->A[(size_t)l * n + k] = seg_vel(P, a, b).z + te + tr;
        /* induced-drag downwash: the chordwise segments, and the last
         * ring's trailing segment, which with the first wake segment
         * (in the wake velocity) carries the net shed circulation */
        s->T[(size_t)k * n + l] = tr + (i == nx - 1 ? te : 0);
    }
}

static int build_matrices(dmf_uvlm *s, double *A, const char *stage)
{
    const int n = s->n;
    const int block = n / REPORTS_PER_STAGE > MIN_BLOCK ? n / REPORTS_PER_STAGE : MIN_BLOCK;
    for (int k0 = 0; k0 < n; k0 += block) {
        int rc = report(s, stage, (double)k0 / n);
        if (rc != 0) return rc;
        const int k1 = k0 + block < n ? k0 + block : n;
        /* on the kernel's threads, as every loop of the solver's */
        matrix_columns M = {s, A, k0};
        dmf_team_for(dmf_uvlm_work_team(s->work), s->nthreads, k1 - k0, 1, matrix_column, &M);
    }
    return 0;
}

/* The LU factors of the n x n column-major A, as LAPACK's dgetrf gives
 * them, with a report between column panels: dgetrf's blocked algorithm
 * (the reference LAPACK's, with its panel width) spelled out, each panel
 * factored by dgetrf itself, the interchanges, the triangular solve and
 * the update of the rest by the same calls in the same order, so the same
 * bits with the reference LAPACK (stage NULL: no reports).  0, ECANCELLED
 * or ESINGULAR. */
#define LU_PANEL 64
#define INVERSE_MAX_N 256 /* unknowns (512 KB; its set-up 2x the factors'): beyond, the two triangular solves cost the same per step */
static int lu_factor(dmf_uvlm *s, double *A, lapack_int *ipiv, lapack_int n, const char *stage)
{
    for (lapack_int j = 0; j < n; j += LU_PANEL) {
        double left = (double)(n - j) / n; /* the work left goes as its cube */
        int rc = stage ? report(s, stage, 1 - left * left * left) : 0;
        if (rc != 0) return rc;
        lapack_int jb = n - j < LU_PANEL ? n - j : LU_PANEL, rest = n - j - jb;
        double *Ajj = A + j + (size_t)j * n;
        lapack_int info = LAPACKE_dgetrf_work(LAPACK_COL_MAJOR, n - j, jb, Ajj, n, ipiv + j);
        if (info != 0) {
            snprintf(s->err, sizeof s->err, "uvlm: the influence matrix is singular (dgetrf info %d)",
                     (int)(info > 0 ? info + j : info));
            return DMF_UVLM_ESINGULAR;
        }
        for (lapack_int i = j; i < j + jb; i++) ipiv[i] += j;
        LAPACKE_dlaswp_work(LAPACK_COL_MAJOR, j, A, n, j + 1, j + jb, ipiv, 1);
        if (rest == 0) continue;
        double *Aright = A + (size_t)(j + jb) * n;
        LAPACKE_dlaswp_work(LAPACK_COL_MAJOR, rest, Aright, n, j + 1, j + jb, ipiv, 1);
        cblas_dtrsm(CblasColMajor, CblasLeft, CblasLower, CblasNoTrans, CblasUnit, jb, rest, 1.0,
                    Ajj, n, Aright + j, n);
        cblas_dgemm(CblasColMajor, CblasNoTrans, CblasNoTrans, rest, rest, jb, -1.0, Ajj + jb, n,
                    Aright + j, n, 1.0, Aright + j + jb, n);
    }
    return 0;
}

/* inv = A^-1 from A's LU factors (LAPACK's dgetri). */
static int invert(dmf_uvlm *s, double *inv, const double *lu, const lapack_int *ipiv, lapack_int n)
{
    memcpy(inv, lu, (size_t)n * n * sizeof *inv);
    lapack_int info = LAPACKE_dgetri(LAPACK_COL_MAJOR, n, inv, n, ipiv);
    if (info != 0) {
        snprintf(s->err, sizeof s->err, "uvlm: the influence matrix is singular (dgetri info %d)", (int)info);
        return DMF_UVLM_ESINGULAR;
    }
    return 0;
}

/* Wake rows kept: cfg->wake_rows, or eq. 2.31 at the t0 speed U; 0 with a
 * message when that gives no row. */
static int start_rows(const dmf_uvlm_config *cfg, double U, char *err, size_t errlen)
{
    int N = cfg->wake_rows > 0 ? cfg->wake_rows : dmf_uvlm_rows_for(cfg->nc, cfg->c, U, cfg->dt);
    if (N >= 1) return N;
    if (cfg->wake_rows == 0 && !(U > 0))
        snprintf(err, errlen, "uvlm: the wing does not move at t0 (|V| = 0): give the wake "
                              "rows directly");
    else
        snprintf(err, errlen, "uvlm: a wake of zero rows: nc c / (U dt) = %g rounds to 0; "
                              "give more chords or the rows directly",
                 cfg->nc * cfg->c / (U * cfg->dt));
    return 0;
}

/* The half span can be used (uvlm.h, Symmetry): asked for and the moment
 * reference in the plane of symmetry. */
static int symmetry_possible(const dmf_uvlm_config *cfg)
{
    return cfg->symmetry && cfg->ref[1] == 0;
}

/* The solver's sizes and zeroed arrays, the kernel's scratch; NULL with a
 * message when out of memory. */
static dmf_uvlm *alloc_solver(const dmf_uvlm_config *cfg, int N, char *err, size_t errlen)
{
    dmf_uvlm *s = calloc(1, sizeof *s);
    if (!s) { snprintf(err, errlen, "uvlm: out of memory"); return NULL; }
    s->cfg = *cfg;
    s->nx = cfg->nx; s->ny = cfg->ny; s->n = cfg->nx * cfg->ny; s->N = N; s->np1 = cfg->ny + 1;
    const int n = s->n, ny = s->ny, np1 = s->np1;
    s->maxlat = (s->nx + N + 3) * np1;
    size_t wpts = (size_t)(N + 1) * np1;
    size_t neval = (size_t)n > wpts ? (size_t)n : wpts;
    int ok = 1;
#define AL(p, cnt) do { (p) = dalloc(cnt); ok &= (p) != NULL; } while (0)
    AL(s->xi_row, s->nx + 1); AL(s->eta, np1); AL(s->eta_c, ny); AL(s->eta_m, ny); AL(s->deta, ny); AL(s->dgy_w, ny); AL(s->A_lu, (size_t)n * n); AL(s->T, (size_t)n * n);
    AL(s->gam, n); AL(s->phi, n); AL(s->phi_prev, n); AL(s->dphi, n);
    if (n <= INVERSE_MAX_N) { AL(s->A_inv, (size_t)n * n); AL(s->g_inv, n); }
    /* the rings: point rows 0..N and a spare, rings 0..N-1 and a spare */
    s->ring_C = N + 2;
    s->ring_Cg = N + 1;
    s->ring_head = s->ring_ghead = 1;
    AL(s->ring_x, 2 * (size_t)s->ring_C * np1); AL(s->ring_y, 2 * (size_t)s->ring_C * np1);
    AL(s->ring_z, 2 * (size_t)s->ring_C * np1); AL(s->ring_g, 2 * (size_t)s->ring_Cg * ny);
    AL(s->ring_gs, 2 * (size_t)s->ring_C * np1); AL(s->ring_gc, 2 * (size_t)s->ring_C * np1);
    AL(s->ring_saved, (size_t)(RING_SAVES + 2) * np1);
    s->lattice_ids = calloc((size_t)N + 4, sizeof *s->lattice_ids);
    ok &= s->lattice_ids != NULL;
    s->ring_serial = MAX_ROWS + 1; /* > any row index: serials stay > 0 */
    AL(s->gfar, ny);
    AL(s->fex, np1); AL(s->fey, np1); AL(s->fez, np1);
    AL(s->vwx, wpts); AL(s->vwy, wpts); AL(s->vwz, wpts); AL(s->windc, 3 * (size_t)n); AL(s->strip_c, ny);
    AL(s->lx, s->maxlat); AL(s->ly, s->maxlat); AL(s->lz, s->maxlat); AL(s->lgs, s->maxlat);
    AL(s->lgc, s->maxlat); AL(s->ll2s, s->maxlat); AL(s->ll2c, s->maxlat);
    AL(s->lcirc, (size_t)(s->nx + N + 3) * ny);
    AL(s->cx, neval); AL(s->cy, neval); AL(s->cz, neval); AL(s->ux, neval); AL(s->uy, neval); AL(s->uz, neval);
    AL(s->gam_t, n); AL(s->phi_t, n); AL(s->dphi_t, n); AL(s->wtr, n); AL(s->strip_t, ny);
    AL(s->vkx, n); AL(s->vky, n); AL(s->vkz, n); AL(s->vpx, n); AL(s->vpy, n); AL(s->vpz, n);
    AL(s->Sx, np1); AL(s->Sy, np1); AL(s->Sz, np1);
    if (ok) wake_ring_views(s);
    s->nyh = (ny + 1) / 2;
    s->nh = s->nx * s->nyh;
    if (symmetry_possible(cfg)) {
        AL(s->Ah_lu, (size_t)s->nh * s->nh); AL(s->Th, (size_t)s->nh * s->nh); AL(s->gam_h, s->nh);
        if (s->A_inv) AL(s->Ah_inv, (size_t)s->nh * s->nh);
        s->ipivh = calloc((size_t)s->nh, sizeof *s->ipivh);
        ok &= s->ipivh != NULL;
    }
#undef AL
    s->ipiv = calloc((size_t)n, sizeof *s->ipiv);
    s->nthreads = cfg->threads > 0 ? cfg->threads : omp_get_max_threads();
    s->work = dmf_uvlm_work_new(s->nthreads, s->maxlat);
    s->solve_team = 1;
    s->probe_s[0] = s->probe_s[1] = INFINITY;
    if (cfg->wake == DMF_UVLM_WAKE_FREE && cfg->tree_tol > 0 && s->maxlat >= cfg->tree_min_points) {
        s->tree = dmf_uvlm_tree_new(s->maxlat, (int)wpts, s->nthreads);
        ok &= s->tree != NULL;
        if (s->tree && s->work) dmf_uvlm_tree_use_team(s->tree, dmf_uvlm_work_team(s->work));
    }
    if (!ok || !s->ipiv || !s->work) {
        dmf_uvlm_destroy(s);
        snprintf(err, errlen, "uvlm: out of memory for %d panels and %d wake rows", n, N);
        return NULL;
    }
    s->stats.isa = dmf_uvlm_kernel_isa();
    return s;
}

/* Spanwise panel edges, collocation stations and spans.  Cosine spacing
 * puts the edges at theta_j = pi j / ny and the collocation points midway
 * in theta, at pi (j + 1/2) / ny (the "semicircle" rule of lifting-line
 * and vortex-lattice practice): with them the lift converges about as
 * h^3 against h^0.7 for uniform panels (man page, Option 2).  Uniform keeps
 * the arithmetic of a constant dy.  Both are made mirror-symmetric to the
 * last bit (the starboard half the mirror image of the port half), so
 * that a symmetric flight stays symmetric (uvlm.h, Symmetry). */
static double cosine_station(double b, double theta_steps, int ny)
{
    /* -b/2 cos(pi k / ny) for k = theta_steps, computed on the nearer
     * half and mirrored */
    int mirror = 2 * theta_steps > ny;
    double e = 0.5 * b * cos(M_PI * (mirror ? ny - theta_steps : theta_steps) / ny);
    return 2 * theta_steps == ny ? 0 : mirror ? e : -e;
}

/* The stations of the starboard half as the mirror images of the port
 * half's (a middle one at 0). */
static void mirror_stations(double *v, int count)
{
    for (int j = 0; j < count / 2; j++) v[count - 1 - j] = -v[j];
    if (count % 2) v[count / 2] = 0;
}

static void span_stations(dmf_uvlm *s)
{
    const int ny = s->ny, uniform = s->cfg.spacing == DMF_UVLM_SPACING_UNIFORM;
    const double b = s->cfg.b;
    for (int j = 0; j <= ny; j++)
        s->eta[j] = uniform ? -0.5 * b + j * s->dy : cosine_station(b, j, ny);
    mirror_stations(s->eta, ny + 1);
    for (int j = 0; j < ny; j++) {
        s->eta_m[j] = uniform ? -0.5 * b + (j + 0.5) * s->dy : 0.5 * (s->eta[j] + s->eta[j + 1]);
        s->eta_c[j] = uniform ? s->eta_m[j] : cosine_station(b, j + 0.5, ny);
        s->deta[j] = uniform ? s->dy : s->eta[j + 1] - s->eta[j];
    }
    mirror_stations(s->eta_m, ny);
    mirror_stations(s->eta_c, ny);
    for (int j = 0; j < ny; j++) {
        /* beyond a tip, a phantom station one panel span out where Gamma = 0 */
        double lo = j > 0 ? s->eta_m[j - 1] : s->eta_m[j] - s->deta[j];
        double hi = j < ny - 1 ? s->eta_m[j + 1] : s->eta_m[j] + s->deta[j];
        s->dgy_w[j] = uniform ? 0.5 : s->deta[j] / (hi - lo);
    }
}

/* The half span's matrix from the wing's (column-major, not yet
 * factored): the normal velocity at a collocation point of the half span
 * of a ring there plus its mirror image (the middle column of an odd ny
 * is its own image). */
static void half_matrix(dmf_uvlm *s)
{
    const int n = s->n, ny = s->ny, nyh = s->nyh, nh = s->nh;
    for (int lh = 0; lh < nh; lh++) {
        int il = lh / nyh, jl = lh % nyh, l = il * ny + jl, lm = il * ny + ny - 1 - jl;
        for (int kh = 0; kh < nh; kh++) {
            int k = kh / nyh * ny + kh % nyh;
            double a = s->A_lu[(size_t)l * n + k];
            s->Ah_lu[(size_t)lh * nh + kh] = lm != l ? a + s->A_lu[(size_t)lm * n + k] : a;
            /* the trailing segments' downwash matrix (row-major) likewise */
            double t = s->T[(size_t)k * n + l];
            s->Th[(size_t)kh * nh + lh] = lm != l ? t + s->T[(size_t)k * n + lm] : t;
        }
    }
}

/* Panel sizes, the lattice rows (the last one on the shedding line, at U
 * of t0) and the LU factors of the wing's influence matrix (and of the
 * half span's). */
static int build_geometry(dmf_uvlm *s, double U)
{
    const dmf_uvlm_config *cfg = &s->cfg;
    s->dx = cfg->c / cfg->nx; s->dy = cfg->b / cfg->ny; s->S = cfg->b * cfg->c;
    s->dshed = cfg->shed_fraction * U * cfg->dt;
    s->w = 2 * M_PI * cfg->kin.f;
    s->xp = (cfg->kin.pivot - 0.25) * cfg->c;
    if (s->cfg.core == 0) s->cfg.core = 0.1 * s->dx;
    for (int i = 0; i < s->nx; i++) s->xi_row[i] = -0.25 * cfg->c + (i + 0.25) * s->dx;
    s->xi_row[s->nx] = 0.75 * cfg->c + s->dshed;
    span_stations(s);
    int rc = build_matrices(s, s->A_lu, "the influence matrix");
    if (rc == 0 && s->Ah_lu) {
        half_matrix(s);
        rc = lu_factor(s, s->Ah_lu, s->ipivh, s->nh, NULL); /* an eighth of the work: unreported */
        if (rc == 0 && s->Ah_inv) rc = invert(s, s->Ah_inv, s->Ah_lu, s->ipivh, s->nh);
    }
    if (rc == 0) rc = lu_factor(s, s->A_lu, s->ipiv, s->n, "its LU factors");
    if (rc == 0 && s->A_inv) rc = invert(s, s->A_inv, s->A_lu, s->ipiv, s->n);
    return rc;
}

/* The pose at t0 (air frame = wing axes at t0), Wp[0] on its shedding
 * line, and the first step counted as long when |v| dt > c/4 there. */
static void start_pose(dmf_uvlm *s, const dmf_uvlm_motion *m0, pose *P0)
{
    const dmf_uvlm_config *cfg = &s->cfg;
    const int np1 = s->np1;
    s->t = cfg->t0;
    s->tprev = cfg->t0 - cfg->dt;
    memset(&s->pc, 0, sizeof s->pc);
    s->pc.R.m[0][0] = s->pc.R.m[1][1] = s->pc.R.m[2][2] = 1;
    s->mc = *m0;
    s->mc.wind = NULL; /* commit sets it */
    move(s, cfg->t0, m0, P0);
    s->pc = *P0;
    shed_line(s, P0);
    memcpy(s->wx, s->Sx, np1 * sizeof(double));
    memcpy(s->wy, s->Sy, np1 * sizeof(double));
    memcpy(s->wz, s->Sz, np1 * sizeof(double));
    wake_ring_sync_points(s, 0, 0);
    s->nr = 0;
    s->sym = 1; /* nothing asymmetric has happened yet */
    double xi = s->xi_row[s->nx], tr = 0;
    for (int j = 0; j < np1; j++) {
        vec3 v = kin_vel(s, P0, m0, plate_to_w(s, P0, xi, s->eta[j]));
        double d = v3_norm(v) * cfg->dt / cfg->c;
        if (d > tr) tr = d;
    }
    if (tr > LONG_STEP_CHORDS) { s->nlong = 1; s->maxtravel = tr; }
}

/* The prerolled wake: that of a long flight at the t0 velocities,
 * Wp[k] = S - k dt v_S, N rows and the far row to infinity.  In a wind v_S
 * is relative to the air, whose velocity at S is the mean of the two
 * trailing-edge panels beside it (one at a tip): a steady uniform wind W
 * is then the flight at V - W. */
static void preroll_wake(dmf_uvlm *s, const pose *P0, const dmf_uvlm_motion *m0)
{
    const int np1 = s->np1, ny = s->ny, N = s->N, te = (s->nx - 1) * s->ny;
    const double dt = s->cfg.dt, xi = s->xi_row[s->nx];
    for (int j = 0; j < np1; j++) {
        vec3 v = kin_vel(s, P0, m0, plate_to_w(s, P0, xi, s->eta[j]));
        if (m0->wind) {
            vec3 wl = wind_at(s, m0->wind, te + (j > 0 ? j - 1 : 0));
            vec3 wr = wind_at(s, m0->wind, te + (j < ny ? j : ny - 1));
            v = v3_sub(v, v3_scale(v3_add(wl, wr), 0.5));
        }
        vec3 vs = m3_mul_v(&P0->R, v);
        for (int k = 1; k <= N; k++) {
            size_t q = (size_t)k * np1 + j;
            s->wx[q] = s->Sx[j] - k * dt * vs.x;
            s->wy[q] = s->Sy[j] - k * dt * vs.y;
            s->wz[q] = s->Sz[j] - k * dt * vs.z;
        }
    }
    wake_ring_sync_points(s, 1, N);
    s->nr = N;
    s->has_far = s->cfg.far_wake;
    far_end_at_infinity(s, N, P0);
}

/* The steady circulation on the prerolled wake, into gam_t and the wake
 * rings: (A + W) Gamma = rhs, W[:, TE j] = normal velocity of wake strip j
 * with unit circulation. */
static int preroll_solve(dmf_uvlm *s, const pose *P0, const dmf_uvlm_motion *m0)
{
    const int n = s->n, ny = s->ny, np1 = s->np1, N = s->N;
    double *Af = dalloc((size_t)n * n), *Wv = dalloc((size_t)n * ny);
    lapack_int *ip = calloc((size_t)n, sizeof *ip);
    if (!Af || !Wv || !ip) {
        free(Af); free(Wv); free(ip);
        return fail(s, DMF_UVLM_ENOMEM, "uvlm: out of memory%s", "");
    }
    /* positions of the collocation points at t0 */
    for (int i = 0; i < s->nx; i++)
        for (int j = 0; j < ny; j++) {
            int k = i * ny + j;
            vec3 a = w_to_air(P0, colloc_w(s, P0, i, j));
            s->cx[k] = a.x; s->cy[k] = a.y; s->cz[k] = a.z;
        }
    int rc = 0;
    for (int jj = 0; jj < ny && rc == 0; jj++) {
        if ((rc = report(s, "the prerolled wake's influence", (double)jj / ny)) != 0) break;
        for (int k = 0; k < N; k++)
            for (int j = 0; j < ny; j++) s->wg[(size_t)k * ny + j] = j == jj;
        for (int j = 0; j < ny; j++) s->gfar[j] = j == jj;
        int nrings, npr = wake_lattice(s, P0, 0, 0, &nrings);
        strengths(s, npr, 0);
        dmf_uvlm_lattice L = {s->lx, s->ly, s->lz, s->lgs, s->lgc, NULL, NULL, npr, np1, 0, mixed(s), NULL};
        dmf_uvlm_induce(s->work, &L, n, s->cx, s->cy, s->cz, s->ux, s->uy, s->uz);
        for (int k = 0; k < n; k++)
            Wv[(size_t)jj * n + k] = m3_tmul_v(&P0->Q, v3(s->ux[k], s->uy[k], s->uz[k])).z;
    }
    if (rc == 0) rc = build_matrices(s, Af, "the steady system with that wake");
    for (int jj = 0; jj < ny && rc == 0; jj++) {
        int l = (s->nx - 1) * ny + jj;
        for (int k = 0; k < n; k++) Af[(size_t)l * n + k] += Wv[(size_t)jj * n + k];
    }
    for (int k = 0; k < n && rc == 0; k++)
        s->gam_t[k] = w_to_plate(P0, rel_vel(s, P0, m0, colloc_w(s, P0, k / ny, k % ny), k)).z;
    if (rc == 0) rc = lu_factor(s, Af, ip, n, "its LU factors");
    if (rc == 0 && LAPACKE_dgetrs(LAPACK_COL_MAJOR, 'N', n, 1, Af, n, ip, s->gam_t, n) != 0) rc = -1;
    free(Af); free(Wv); free(ip);
    if (rc == DMF_UVLM_ECANCELLED) return rc;
    if (rc != 0)
        return fail(s, DMF_UVLM_ESINGULAR, "uvlm: the steady system of the prerolled start is singular%s", "");
    if (half_span(s, m0)) /* a symmetric wake to the last bit */
        for (int k = 0; k < n; k++)
            if (k % ny >= s->nyh) s->gam_t[k] = s->gam_t[k - k % ny + ny - 1 - k % ny];
    const double *gte = s->gam_t + (size_t)(s->nx - 1) * ny;
    for (int k = 0; k < N; k++) memcpy(s->wg + (size_t)k * ny, gte, ny * sizeof(double));
    wake_ring_sync_circulations(s, 0, N - 1);
    for (int k = 0; k < N; k++) ring_regular(s, k);
    memcpy(s->gfar, gte, ny * sizeof(double));
    return 0;
}

/* The first solution of a prerolled start, committed with a steady
 * history (dGamma/dt = 0, Phi one step earlier = Phi). */
static int preroll(dmf_uvlm *s, const pose *P0, const dmf_uvlm_motion *m0)
{
    preroll_wake(s, P0, m0);
    int rc = preroll_solve(s, P0, m0);
    if (rc != 0) return rc;
    memset(s->dphi, 0, s->n * sizeof(double));
    evalres E;
    if ((rc = report(s, "the first solution", 0)) != 0) return rc;
    if ((rc = evaluate(s, s->cfg.t0, m0, EVAL_SAME, &E)) != 0) return rc;
    commit(s, &E, m0, EVAL_SAME);
    memcpy(s->phi_prev, s->phi, s->n * sizeof(double));
    s->tprev = s->cfg.t0 - s->cfg.dt;
    s->nhist = 2;
    return 0;
}

/* The first solution of an impulsive start: no wake, the flow at rest
 * just before t0. */
static int impulsive(dmf_uvlm *s, const dmf_uvlm_motion *m0)
{
    evalres E;
    int rc = report(s, "the first solution", 0);
    if (rc == 0) rc = evaluate(s, s->cfg.t0, m0, EVAL_START, &E);
    if (rc == 0) commit(s, &E, m0, EVAL_START);
    return rc;
}

dmf_uvlm *dmf_uvlm_create(const dmf_uvlm_config *cfg, const dmf_uvlm_motion *m0, char *err,
                          size_t errlen)
{
    char dummy[8];
    if (!err || errlen == 0) { err = dummy; errlen = sizeof dummy; }
    if (!cfg || !m0) { snprintf(err, errlen, "uvlm: no configuration"); return NULL; }
    if (check_config(cfg, m0, err, errlen) != 0) return NULL;
    double U = v3_norm(v3p(m0->v));
    int N = start_rows(cfg, U, err, errlen);
    if (N < 1) return NULL;
    dmf_uvlm *s = alloc_solver(cfg, N, err, errlen);
    if (!s) return NULL;
    int rc = build_geometry(s, U);
    if (rc == 0) {
        pose P0;
        start_pose(s, m0, &P0);
        rc = cfg->start == DMF_UVLM_START_PREROLLED ? preroll(s, &P0, m0) : impulsive(s, m0);
    }
    if (rc != 0) {
        snprintf(err, errlen, "%s", s->err);
        dmf_uvlm_destroy(s);
        return NULL;
    }
    s->cfg.progress = NULL; /* the caller's, for this call only */
    dmf_uvlm_reset_stats(s);
    return s;
}

/* ---- public stepping ---- */

/* m is the committed motion: the same bits of v, omega and the wind's values. */
static int committed_motion(const dmf_uvlm *s, const dmf_uvlm_motion *m)
{
    if (memcmp(m->v, s->mc.v, sizeof m->v) != 0 || memcmp(m->omega, s->mc.omega, sizeof m->omega) != 0)
        return 0;
    if (!m->wind || !s->mc.wind) return m->wind == s->mc.wind;
    return memcmp(m->wind, s->mc.wind, 3 * (size_t)s->n * sizeof(double)) == 0;
}

int dmf_uvlm_loads(dmf_uvlm *s, double t, const dmf_uvlm_motion *m, dmf_uvlm_forces *out)
{
    if (!s || !m || !out) return DMF_UVLM_EINVAL;
    if (t == s->t && committed_motion(s, m)) { *out = s->fc; return 0; }
    evalres E;
    int rc = evaluate(s, t, m, t == s->t ? EVAL_SAME : EVAL_TRIAL, &E);
    if (rc != 0) return rc;
    *out = E.f;
    return 0;
}

int dmf_uvlm_advance(dmf_uvlm *s, double t, const dmf_uvlm_motion *m, dmf_uvlm_forces *out)
{
    if (!s || !m) return DMF_UVLM_EINVAL;
    if (!(t > s->t))
        return fail(s, DMF_UVLM_ETIME, "uvlm: advance needs a time after the committed one%s", "");
    evalres E;
    int rc = evaluate(s, t, m, EVAL_TRIAL, &E);
    if (rc != 0) return rc;
    commit(s, &E, m, EVAL_TRIAL);
    if (out) *out = s->fc;
    return 0;
}

const char *dmf_uvlm_error(const dmf_uvlm *s) { return s ? s->err : "uvlm: no solver"; }
double dmf_uvlm_time(const dmf_uvlm *s) { return s->t; }
int dmf_uvlm_rows(const dmf_uvlm *s) { return s->N; }
int dmf_uvlm_panels(const dmf_uvlm *s, int *nx, int *ny)
{
    if (nx) *nx = s->nx;
    if (ny) *ny = s->ny;
    return s->n;
}
const double *dmf_uvlm_gamma(const dmf_uvlm *s) { return s->gam; }
int dmf_uvlm_symmetric(const dmf_uvlm *s) { return s->sym; }

/* Rows of the committed wake's rings (points 0..nr, their strengths, the
 * circulations 0..nr-1) that differ from their twins. */
int dmf_uvlm_ring_mismatches(const dmf_uvlm *s)
{
    const int np1 = s->np1, ny = s->ny;
    const double *pts[5] = {s->ring_x, s->ring_y, s->ring_z, s->ring_gs, s->ring_gc};
    int bad = 0;
    for (int k = 0; k <= s->nr; k++)
        for (int a = 0; a < 5; a++) {
            const double *row = pts[a] + ((size_t)s->ring_head + k) * np1;
            const double *twin = pts[a] + ring_twin(s->ring_C, s->ring_head, k) * np1;
            bad += memcmp(row, twin, np1 * sizeof *row) != 0;
        }
    for (int k = 0; k < s->nr; k++)
        bad += memcmp(s->ring_g + ((size_t)s->ring_ghead + k) * ny,
                      s->ring_g + ring_twin(s->ring_Cg, s->ring_ghead, k) * ny, ny * sizeof(double)) != 0;
    return bad;
}
int dmf_uvlm_collocation_points(const dmf_uvlm *s, double *x, double *y, double *z)
{
    if (!s || !x || !y || !z) return DMF_UVLM_EINVAL;
    for (int i = 0; i < s->nx; i++)
        for (int j = 0; j < s->ny; j++) {
            int k = i * s->ny + j;
            vec3 r = colloc_w(s, &s->pc, i, j);
            x[k] = r.x; y[k] = r.y; z[k] = r.z;
        }
    return 0;
}
int dmf_uvlm_strip_cl(const dmf_uvlm *s, double *cl)
{
    memcpy(cl, s->strip_c, s->ny * sizeof(double));
    return s->fc.q > 0 ? 0 : -1;
}
long dmf_uvlm_long_steps(const dmf_uvlm *s, double *max_travel)
{
    if (max_travel) *max_travel = s->maxtravel;
    return s->nlong;
}
void dmf_uvlm_get_stats(const dmf_uvlm *s, dmf_uvlm_stats *st) { *st = s->stats; }
void dmf_uvlm_reset_stats(dmf_uvlm *s)
{
    s->stats.calls = 0;
    s->stats.seconds = 0;
    s->stats.flops = 0;
}
