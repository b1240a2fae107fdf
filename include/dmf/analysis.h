/* analysis.h - linear models about the reference condition and their
 * modes: eq. 3.5 (longitudinal), eq. 3.6 (lateral), and a numerical
 * Jacobian of the full nonlinear model.  Eigenvalues with LAPACK. */
#ifndef DMF_ANALYSIS_H
#define DMF_ANALYSIS_H

#include <complex.h>
#include <stddef.h>
#include "dmf/model.h"
#include "dmf/sim.h"

#define DMF_LIN_N 4      /* [du, w, q, dtheta] or [v, p, r, phi], FM axes */
#define DMF_FULL_N 12    /* [x y z uB vB wB p q r phi theta psi], body axes */
#define DMF_MAX_MODES DMF_FULL_N

typedef enum { DMF_LONG, DMF_LAT, DMF_FULL } dmf_linsys;

#define DMF_LIN_NIN 4    /* inputs of a linear system: long de thrust ug wg, lat da dr vg */

typedef struct {
    dmf_linsys sys;
    int n;
    double u0;                          /* reference speed, m/s (scales eigenvectors) */
    double A[DMF_FULL_N * DMF_FULL_N];  /* row-major n x n */
    /* x' = A x + B u (long and lat; full: nin = 0).  Inputs (SI): long
     * [de, thrust, ug, wg], lat [da, dr, vg], the wind's components in
     * the FM axes of the reference attitude (ug forward, wg down, vg to
     * starboard): the derivatives see the velocity relative to the air. */
    int nin;
    double B[DMF_LIN_N * DMF_LIN_NIN];  /* row-major n x nin */
} dmf_linmodel;

typedef struct {
    char name[32];        /* short-period, phugoid, dutch-roll, roll-subsidence, spiral, ... */
    double complex lambda;
    double zeta, wn;      /* damping ratio, natural frequency rad/s */
    double period;        /* s, 0 for a real root */
    double t_half;        /* s: time to half (stable) or double (unstable) amplitude */
    double complex vec[DMF_FULL_N]; /* eigenvector (the state order of the system) */
} dmf_mode;

/* Variable names of each system's state, for messages; of its inputs. */
const char *const *dmf_linsys_vars(dmf_linsys sys);
const char *const *dmf_linsys_inputs(dmf_linsys sys);

/* Linear state matrix of the option-1 model about the reference condition
 * (from E xdot = K x, solved with LAPACK so that all w-dot terms count). */
int dmf_linear_matrix(const dmf_vehicle *v, double g, dmf_linsys sys, dmf_linmodel *out,
                      char *err, size_t errlen);

/* Central-difference Jacobian of the full nonlinear model (aero model of
 * the case) about the reference state of the vehicle. */
int dmf_full_jacobian(const dmf_vehicle *v, const dmf_case *c, dmf_linmodel *out, char *err,
                      size_t errlen);
/* The same about any state, in the full model's coordinates z = (x y z uB
 * vB wB p q r phi theta psi) (body velocity and rates, 3-2-1 Euler angles). */
int dmf_full_jacobian_at(const dmf_vehicle *v, const dmf_case *c, const double z0[DMF_FULL_N],
                         dmf_linmodel *out, char *err, size_t errlen);

/* All eigenpairs of lm (LAPACK dgeev): lambda[k] and its eigenvector
 * vec[k * DMF_FULL_N + i], i < lm->n (complex; conjugates both kept). */
int dmf_eigen(const dmf_linmodel *lm, double complex *lambda, double complex *vec, char *err,
              size_t errlen);

/* Eigen-analysis and naming.  Returns the number of modes (conjugate pairs
 * count once, the positive-imaginary member kept; neutral roots of the
 * full model -- position and heading -- are dropped), or -1. */
int dmf_modes(const dmf_linmodel *lm, dmf_mode *modes, char *err, size_t errlen);

/* The same from eigenpairs already found (as dmf_eigen gives them, for
 * lm's system, size and u0; lm->A is not used). */
int dmf_modes_of_eigen(const dmf_linmodel *lm, const double complex *lambda,
                       const double complex *vec, dmf_mode *modes);
/* A mode's zeta, wn, period and t_half from its lambda. */
void dmf_mode_figures(dmf_mode *m);
/* Reference state of the vehicle: level stability axes at u0, theta0. */
void dmf_reference_state(const dmf_vehicle *v, double U[DMF_NSTATE]);

/* Initial state = reference + amplitude * (the mode's eigenvector, phased
 * so that its largest normalized component is real and scaled so that the
 * largest of |du|/u0, |w|/u0, |v|/u0 and the angles is `amplitude`). */
int dmf_excite(const dmf_vehicle *v, const dmf_mode *mode, dmf_linsys sys, double amplitude,
               dmf_case *c, char *err, size_t errlen);

/* Compare a recorded nonlinear run with the linear solution from the same
 * initial perturbation.  max_err[i] is the largest |nonlinear - linear| of
 * state i of the system over the trace, normalized by u0 for velocities
 * and by the largest |linear| value for rates and angles.  The du line is
 * the seed's epsilon_u; its epsilon_v is normalized by |v|max instead. */
int dmf_compare_linear(const dmf_sim *sim, double g, dmf_linsys sys, double *max_err,
                       double *t_at, double *series, char *err, size_t errlen);
/* series (may be NULL): trace.n rows of 1 + 2 * DMF_LIN_N values: t, then
 * the signed normalized errors, then the linear solution, per variable. */

/* Perturbation of a state from the reference, in the system's variables. */
void dmf_perturbation(const dmf_vehicle *v, const double *U, dmf_linsys sys, double *x);

#endif
