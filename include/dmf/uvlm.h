/* uvlm.h - option 2 of the seed (section 2.4.2): an unsteady vortex-lattice
 * solver for a thin flat rectangular wing with prescribed heave and pitch
 * relative to the body, in the style of Katz & Plotkin, "Low-Speed
 * Aerodynamics", ch. 13.  No I/O: every call returns 0 or a negative code
 * with a message (dmf_uvlm_error, or the err buffer of dmf_uvlm_create).
 *
 * Frames (frames.h).  Wing axes W are parallel to the body axes B (X aft,
 * Y starboard, Z up) with their origin at the quarter chord of the wing in
 * its neutral position (h = 0, Theta = 0, in the plane z = 0).  The plate
 * spans y in [-b/2, b/2], its leading edge is at x = -c/4 and its trailing
 * edge at x = 3c/4 when neutral.  The solver keeps its own "air frame":
 * an inertial frame in which the air is at rest, equal to W at creation.
 *
 * Relative kinematics (seed section 2.4.2), along and about W axes:
 *     heave  h(t)     = h0 sin(w t)                  (m, +Z up)
 *     pitch  Theta(t) = ThetaM + Theta0 sin(w t + Phi) (rad, nose up, about
 *                        the spanwise axis through x = (pivot - 1/4) c, z = h)
 * with w = 2 pi f.  THE FREQUENCY IS GIVEN AS f IN HERTZ.  Two helpers turn
 * it into reduced frequencies, and they differ by a factor of two:
 *     dmf_uvlm_k_chord(f, c, U)     = w c / U        (the seed's k, full chord)
 *     dmf_uvlm_k_semichord(f, c, U) = w c / (2 U)    (Theodorsen's and Garrick's k)
 *
 * Each call gives the body motion at that instant (dmf_uvlm_motion): the
 * velocity of the W origin relative to the air and the angular velocity of
 * W, both in W axes.  A point r of the plate moves with
 *     v = V + Omega x r + h' Z + Theta' Y x (r - pivot).
 * The solver integrates its own pose in the air frame from these (trapezoid
 * rule for the position, the mean rate for the attitude).
 *
 * Wind (for gusts): the motion may carry the air's velocity w at each
 * collocation point, relative to the air frame.  The normal flow, the
 * loads' V_rel and the suction's normal velocity then use v - w (w of the
 * panel); so does the prerolled wake (it trails along the velocity relative
 * to the air at t0), so that a steady uniform wind W gives the first
 * solution of the flight at V - W.  Not (yet) moved by the wind: the wake
 * after t0 (shed rows stay in the air frame); U, L, D, q and the
 * coefficients use V.
 *
 * Lattice: nx * ny vortex rings; ring leading segments on the panel quarter-
 * chord lines, collocation points at the panel three-quarter chords, normal
 * flow there.  The last ring ends on the shedding line, shed_fraction * U dt
 * behind the trailing edge (U = |V| at creation; Katz & Plotkin use 0.2-0.3).
 * Rigid flat plate: the influence matrix is built and LU-factored (LAPACK
 * dgetrf) once; each solve is one dgetrs.
 *
 * Wake: one row of rings shed per step; the row next to the wing carries
 * the trailing-edge circulation of the previous step (Kutta condition), so
 * the right-hand side is known before the solve.  Rows kept N = wake_rows,
 * or round(nc c / (U dt)) (seed eq. 2.31).  With far_wake (default) the
 * circulation of the row being dropped continues, as one long "far" row, to
 * the starting vortex, which stays where it was shed (impulsive start) or
 * at infinity (prerolled start): the steady limit is that of an infinite
 * wake and dropping rows causes no jump.  Without it the wake just ends (the
 * seed): its last spanwise segment acts as a starting vortex N rows behind,
 * which lowers the steady lift (1.9 % for the drone with an 8-chord wake).
 * Wake models: prescribed (points stay where they were shed, in the air
 * frame: the seed) and free (points move with the local induced velocity,
 * explicit Euler, Scully vortex core of radius `core` for the wake's own
 * velocities; none at the collocation points, like the wing's matrix).
 * The free wake's velocities come from the tree code of uvlm_tree.h to the
 * relative error tree_tol, or the exact direct sum: with tree_tol = 0, and
 * on lattices below tree_min_points, where it is the faster.
 *
 * Loads (per panel, unsteady Bernoulli, Katz & Plotkin eq. 13.147-13.150):
 *     dp dS = rho [ (V_rel . tau_x) dGamma_x dy + (V_rel . tau_y) dGamma_y dx
 *                   + dPhi/dt dx dy ]
 * normal to the plate, V_rel = air velocity relative to the panel (wind -
 * kinematic + wake-induced), Phi = panel potential jump (mean of the two
 * rings over the panel), dPhi/dt by a backward difference of order
 * ddt_order in time.
 * In the plane of the plate (leading-edge suction, along -x of the plate):
 *     SUCTION_KP    Katz & Plotkin / the seed: the Kutta-Joukowski in-plane
 *                   force of the bound vortices in the body's translation
 *                   only (plus the induced downwash), so that the drag is
 *                   K&P's induced drag; flapping makes no thrust.
 *     SUCTION_FULL  the same with the whole kinematic normal velocity
 *                   (heave, pitch rate, body rotation): full leading-edge
 *                   suction, a heaving plate makes Garrick's thrust.
 *     SUCTION_NONE  no in-plane force (pressure only).
 * The induced drag of K&P (eq. 13.150 as in their program 16):
 *     Di = sum rho [ dPhi/dt dS sin(alpha) - w_ind dGamma_x dy ],
 * w_ind = normal velocity induced by the wake and the wing's chordwise
 * (trailing) segments, at the collocation points.
 *
 * Symmetry (cfg.symmetry = 1): while the flight is
 * mirror-symmetric about the wing's plane y = 0 - no sideslip v[1], no
 * roll or yaw rate omega[0], omega[2] (all exactly 0), a wind whose values
 * at mirrored collocation points are mirrored exactly (u, -v, w), and a
 * committed state that has been symmetric since t0 (the flapping, heave
 * and pitch of the whole wing, always is) - each solve takes the
 * collocation points of one half of the span (j < ceil(ny/2)) only: their
 * velocities from the whole lattice (a ring and its mirror image), the
 * half-size system whose columns are a ring plus its mirror (LU-factored
 * once), the other half by mirroring, the loads summed over one half and
 * doubled (the side force, rolling and yawing moments exactly 0).  The
 * state (Gamma, the wake) is kept over the full span, so the first
 * asymmetric step goes on over the full span from the same state; the
 * asymmetry it sheds stays in the wake, so the solver stays on the full
 * span from then on.  The loads equal the full-span solve's to round-off
 * (the stations are mirror-symmetric to the last bit).  A free wake's
 * velocities are found at one half of its points and mirrored, so that it
 * stays its own mirror image.
 *
 * Threads: the kernel call of each solve runs on the team of cfg.threads
 * or on one thread, whichever was faster when last timed (the fastest of
 * 8 calls each way, every 2048 calls; the fastest, because other work
 * only slows a call: a sum let one slow call put a third of a flight on
 * one thread, and so did probes spaced out while one thread won): on a machine
 * shared with other work a team
 * that waits at each step's barrier for a descheduled thread can be many
 * times slower than one thread.  The results do not depend on it.
 *
 * dmf_uvlm_loads has no side effects on the solver's state (it may be called
 * at trial states, any number of times); dmf_uvlm_advance commits a step
 * (sheds a wake row, stores Gamma and Phi for dGamma/dt).  An instance is not
 * re-entrant: one caller at a time.  Results are bit-reproducible run to run
 * on one machine (each collocation point is summed by one thread in a fixed
 * order; the vector kernel is chosen once by CPU features). */
#ifndef DMF_UVLM_H
#define DMF_UVLM_H

#include <stddef.h>
#include "dmf/progress.h"
#include "dmf/team.h"

typedef enum { DMF_UVLM_WAKE_PRESCRIBED, DMF_UVLM_WAKE_FREE } dmf_uvlm_wake_model;
typedef enum { DMF_UVLM_START_PREROLLED, DMF_UVLM_START_IMPULSIVE } dmf_uvlm_start;
typedef enum { DMF_UVLM_SUCTION_KP, DMF_UVLM_SUCTION_FULL, DMF_UVLM_SUCTION_NONE } dmf_uvlm_suction;

/* Spanwise panel edges: uniform, or cosine (eta_j = -b/2 cos(pi j / ny),
 * finer at the tips, where the circulation falls to zero steeply). */
typedef enum { DMF_UVLM_SPACING_UNIFORM, DMF_UVLM_SPACING_COSINE } dmf_uvlm_spacing;
extern const char *const dmf_uvlm_spacing_names[]; /* by dmf_uvlm_spacing, NULL-terminated */

/* Error codes (all negative). */
enum { DMF_UVLM_EINVAL = -1, DMF_UVLM_ENOMEM = -2, DMF_UVLM_ESINGULAR = -3, DMF_UVLM_ETIME = -4,
       DMF_UVLM_ECANCELLED = -5 };

typedef struct {
    double h0;       /* heave amplitude, m */
    double f;        /* frequency of heave and pitch, Hz (w = 2 pi f) */
    double theta_m;  /* mean pitch ThetaM, rad (acts as the wing's incidence) */
    double theta0;   /* pitch amplitude Theta0, rad */
    double phi;      /* phase Phi of the pitch ahead of the heave, rad */
    double pivot;    /* pitch axis as a chord fraction from the leading edge (0.25) */
} dmf_uvlm_kinematics;

typedef struct {
    double b, c;              /* span, chord, m */
    int nx, ny;               /* chordwise, spanwise panels */
    dmf_uvlm_spacing spacing; /* spanwise panel edges (uniform) */
    double rho;               /* air density, kg/m^3 */
    double dt;                /* time step, s (wake row spacing, shedding line) */
    double t0;                /* time of the first solution, s */
    int wake_rows;            /* > 0: rows kept; 0: round(nc c / (U dt)) */
    double nc;                /* wake length in chords when wake_rows = 0 (4) */
    int far_wake;             /* 1: dropped rows continue to infinity (default); 0: truncated */
    dmf_uvlm_wake_model wake; /* prescribed (default) or free */
    dmf_uvlm_start start;     /* prerolled (default, the seed's smooth start) or impulsive */
    dmf_uvlm_suction suction; /* KP (default), FULL, NONE */
    double shed_fraction;     /* shedding line at this fraction of U dt behind the TE (0.25) */
    int ddt_order;            /* 1 or 2: backward difference for dPhi/dt (2) */
    double core;              /* free-wake vortex core radius, m (0: c / (10 nx)) */
    double tree_tol;          /* free wake: the tree code's relative error (uvlm_tree.h) for
                                 the wake's velocities; 0: the direct sum (1e-4) */
    int tree_min_points;      /* the tree code from this many lattice points on, the exact
                                 direct sum below (DMF_UVLM_TREE_MIN_POINTS: the faster) */
    double ref[3];            /* moment reference point, wing axes, m (origin) */
    int threads;              /* OpenMP threads at most, 0: the OpenMP default (see Threads) */
    /* 1 (the default): solve half the span with its mirror image while the
     * flight is symmetric (see Symmetry above); 0: always the full span. */
    int symmetry;
    int precision;            /* DMF_UVLM_PRECISION_*: the kernel's terms (uvlm_kernel.c) */
    int wake_precision;       /* the free wake's velocities' (its direct sum; the tree's are double) */
    /* 1: a prescribed wake's solve copies its lattice as the free wake's
     * does (the reference the default, read in place from the committed
     * rows, is tested against: the same bits); 0 (the default). */
    int lattice_copy;
    /* The set-up's progress (NULL: none), read by dmf_uvlm_create only:
     * reported by stage (the influence matrix, its LU factors, the
     * prerolled wake's influence, ...) several times a second on a large
     * lattice; a nonzero return cancels the set-up. */
    const dmf_progress *progress;
    dmf_uvlm_kinematics kin;
} dmf_uvlm_config;

typedef struct {
    double v[3];     /* velocity of the W origin relative to the air, W axes, m/s */
    double omega[3]; /* angular velocity of W (the body's p, q, r), W axes, rad/s */
    /* NULL: still air.  Else 3 nx ny values, the air's velocity at the
     * collocation points (dmf_uvlm_collocation_points, point k = i ny + j),
     * W axes, m/s, in blocks: u[0..n-1], v[0..n-1], w[0..n-1] (n = nx ny),
     * like the points' x, y, z.  Read during the call only. */
    const double *wind;
} dmf_uvlm_motion;

typedef struct {
    double F[3];     /* aerodynamic force on the wing, W axes, N */
    double M[3];     /* moment about cfg.ref, W axes, N m */
    double L, D;     /* lift and drag, N: F along e_L = unit(e_D x Y) and e_D = -V/|V| */
    double Di;       /* induced drag of Katz & Plotkin, N */
    double suction;  /* in-plane (leading-edge suction) force included in F, N, > 0 forward */
    double q;        /* dynamic pressure rho |V|^2 / 2 used for the coefficients, Pa */
    double CL, CD, CDi, CM; /* L, D, Di / (q S); M_y / (q S c) */
    double h, theta; /* relative heave (m) and pitch (rad) at this instant */
    double gamma_te; /* mean trailing-edge ring circulation, m^2/s */
    int wake_rows;   /* rings of wake the wing sees: the new row, the kept rows, the far row */
    double travel;   /* largest distance a shedding-line point moved in this step, chords */
} dmf_uvlm_forces;

enum { DMF_UVLM_PRECISION_DOUBLE, DMF_UVLM_PRECISION_MIXED };

typedef struct dmf_uvlm dmf_uvlm;

/* The drone of seed table 2.1 with option 2 (4 x 20 panels, dt = 0.00065 s,
 * 4-chord wake, prescribed, prerolled, K&P drag), no flapping. */
void dmf_uvlm_defaults(dmf_uvlm_config *cfg);

/* Rows kept by eq. 2.31 for nc chords at speed U: round(nc c / (U dt));
 * 0 when it cannot be computed. */
int dmf_uvlm_rows_for(double nc, double c, double U, double dt);

/* Reduced frequencies of f (Hz) for chord c at speed U (see the top). */
double dmf_uvlm_k_chord(double f, double c, double U);
double dmf_uvlm_k_semichord(double f, double c, double U);
/* f (Hz) of a reduced frequency k = w c / U (full-chord definition). */
double dmf_uvlm_f_from_k_chord(double k, double c, double U);

/* Build the wing and its first solution at cfg->t0 with body motion m0.
 * Most of the time of a large lattice goes here (64 x 64 panels: two n x n
 * matrices built and LU-factored; 100 000 wake rows: the prerolled wake's
 * influence); cfg->progress hears of it, and may cancel it (NULL, with
 * "uvlm: set-up cancelled").
 * Prerolled: the wake of a long flight at the t0 velocities (N rows at the
 * t0 spacing, steady circulation), dGamma/dt = 0.  Impulsive: no wake, the
 * flow at rest just before t0 (the first loads hold the added-mass spike).
 * NULL with a message when the settings cannot work. */
dmf_uvlm *dmf_uvlm_create(const dmf_uvlm_config *cfg, const dmf_uvlm_motion *m0, char *err,
                          size_t errlen);
void dmf_uvlm_destroy(dmf_uvlm *s);

/* Loads at time t >= the committed time with body motion m.  No side
 * effects.  At the committed time with the committed motion (v, omega and
 * the wind's values) it returns the committed loads. */
int dmf_uvlm_loads(dmf_uvlm *s, double t, const dmf_uvlm_motion *m, dmf_uvlm_forces *out);

/* Commit a step to time t > the committed time with body motion m: move the
 * wing, solve, shed one wake row, store Gamma.  out (may be NULL) receives
 * the loads there. */
int dmf_uvlm_advance(dmf_uvlm *s, double t, const dmf_uvlm_motion *m, dmf_uvlm_forces *out);

const char *dmf_uvlm_error(const dmf_uvlm *s);

/* The flapping kinematics as inputs, for the loads and advance calls that
 * follow (until set again): heave h0 sin(psi), pitch ThetaM + Theta0
 * sin(psi + Phi), with the phase psi (rad) and the rates of all of them,
 * which the wing's velocity takes (the caller integrates the phase, so
 * that a change of frequency does not jump the wing).  NULL: the
 * configuration's kinematics at psi = w t. */
typedef struct {
    double psi, psi_rate;        /* rad, rad/s */
    double h0, theta_m, theta0, phi;
    double h0_rate, theta_m_rate, theta0_rate, phi_rate;
} dmf_uvlm_flap;
void dmf_uvlm_set_flap(dmf_uvlm *s, const dmf_uvlm_flap *f);

/* Committed state. */
double dmf_uvlm_time(const dmf_uvlm *s);
int dmf_uvlm_rows(const dmf_uvlm *s);              /* N, the rows kept */
int dmf_uvlm_panels(const dmf_uvlm *s, int *nx, int *ny);
const double *dmf_uvlm_gamma(const dmf_uvlm *s);   /* nx*ny ring circulations, row i*ny + j */
/* The nx*ny collocation points (k = i*ny + j) at the committed time, W axes,
 * m: where a caller would evaluate a wind field (for the next step they lag
 * the heave and pitch by that step).  0, or DMF_UVLM_EINVAL. */
int dmf_uvlm_collocation_points(const dmf_uvlm *s, double *x, double *y, double *z);
/* Sectional lift coefficients (lift per span / (q c)) of the committed
 * loads, ny values from y = -b/2 to b/2.  Returns 0, or -1 when q = 0. */
int dmf_uvlm_strip_cl(const dmf_uvlm *s, double *cl);
/* 1 when the committed solution was solved on the half span (the
 * flight has been symmetric so far), else 0. */
int dmf_uvlm_symmetric(const dmf_uvlm *s);
/* A self-check for tests: the rows of the committed wake (stored twice
 * over, uvlm.c) whose two copies differ; 0 when it is consistent. */
int dmf_uvlm_ring_mismatches(const dmf_uvlm *s);
/* Steps whose shedding line moved more than a quarter chord (the seed's
 * restriction on dt; a step of exactly c/4 is within it, round-off
 * aside), and the largest such travel in chords; the first solution
 * counts too when |V| dt > c/4. */
long dmf_uvlm_long_steps(const dmf_uvlm *s, double *max_travel);

/* Counters of the Biot-Savart kernel for benchmarks: calls, wall seconds
 * inside it, nominal floating-point operations (11 per lattice point and 28
 * per segment, per evaluation point), and the instruction set it runs. */
typedef struct {
    long calls;
    double seconds, flops;
    const char *isa;
} dmf_uvlm_stats;
void dmf_uvlm_get_stats(const dmf_uvlm *s, dmf_uvlm_stats *st);
void dmf_uvlm_reset_stats(dmf_uvlm *s);

/* ---- the Biot-Savart kernel (src/aero/uvlm_kernel.c) ----
 * A lattice of nrows x ncols points (row-major, structure of arrays) with
 * a vortex segment from point q to q+1 of strength gs[q] (spanwise; gs must
 * be 0 where q ends a row) and from q to q+ncols of strength gc[q]
 * (chordwise).  Each segment is evaluated once per evaluation point, from
 * per-point distances computed once.  core2 > 0 applies a Scully core
 * h^2 / (h^2 + core2) with l2s/l2c the squared segment lengths. */
typedef struct {
    const double *x, *y, *z;
    const double *gs, *gc;
    const double *l2s, *l2c; /* NULL when core2 == 0 */
    int nrows, ncols;
    double core2;
    /* 1: single-precision terms summed in double: without a core
     * (uvlm.precision mixed) all but the spanwise segments of the first
     * NEAR_SPANWISE_DOUBLE rows (uvlm_kernel.c), the terms that cancel at
     * a wing's collocation points; with one
     * (uvlm.wake_precision mixed, the free wake at its own points) all but
     * the pairs close to a segment between its ends, taken in double */
    int mixed;
    /* NULL, or an id per point row: a row whose id is nonzero and was the
     * id of a row in an earlier call on the same work has that row's points
     * and strengths (the kernel keeps its single-precision copy of the far
     * rows between calls and makes only the rows that changed) */
    const long *row_ids;
} dmf_uvlm_lattice;

typedef struct dmf_uvlm_work dmf_uvlm_work;

/* Scratch for up to nthreads threads and lattices of up to maxpts points. */
dmf_uvlm_work *dmf_uvlm_work_new(int nthreads, int maxpts);
void dmf_uvlm_work_free(dmf_uvlm_work *w);
/* Threads the next dmf_uvlm_induce calls use, 1 to the nthreads of
 * dmf_uvlm_work_new (the results do not depend on it). */
void dmf_uvlm_work_set_threads(dmf_uvlm_work *w, int nthreads);
/* The helper threads of w's calls (nthreads - 1, made at the first call
 * that wants them; NULL with one thread): shared with the solver's other
 * loops of a step, so that no other threads spin beside them. */
dmf_team *dmf_uvlm_work_team(dmf_uvlm_work *w);
/* The kernel's instruction set, the best of "avx512+fma", "avx2+fma" and
 * "baseline" that the CPU runs; dmf_uvlm_work_set_isa makes w use another
 * that it runs (tests compare them): 0, or -1 when the CPU does not. */
const char *dmf_uvlm_kernel_isa(void);
int dmf_uvlm_work_set_isa(dmf_uvlm_work *w, const char *isa);

/* Velocity (u, v, w) induced at npts points (px, py, pz) by the lattice,
 * including the 1/(4 pi), on the work's threads (dmf_uvlm_work_team); no
 * allocation (but the team's, at the first call on several threads). */
void dmf_uvlm_induce(dmf_uvlm_work *w, const dmf_uvlm_lattice *lat, int npts, const double *px,
                     const double *py, const double *pz, double *u, double *v, double *wv);

#endif
