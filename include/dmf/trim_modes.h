/* trim_modes.h - the modes of a trimmed flight (`modes trim`): the full
 * model's Jacobian about the trim for a memoryless aero model, a linear
 * model identified from perturbation runs for one with a wake (see
 * src/analysis/trim_modes.c). */
#ifndef DMF_TRIM_MODES_H
#define DMF_TRIM_MODES_H

#include <complex.h>
#include <stddef.h>
#include "dmf/analysis.h"
#include "dmf/trim.h"

/* How an identified model came about and how well it reproduces the runs. */
#define DMF_FLOQUET_N 8 /* uB vB wB p q r phi theta: the body state of the monodromy matrix */

/* Multipliers below this are beneath the resolution of the monodromy
 * matrix's differences (1e-5 relative): such a mode is reported as
 * "unresolved-N", its exponent the bound ln(DMF_FLOQUET_MU_MIN) / T (it
 * decays faster), its multiplier and eigenvector 0. */
#define DMF_FLOQUET_MU_MIN 1e-3

typedef struct {
    int runs;        /* perturbation runs flown (0: the exact Jacobian) */
    double window;   /* s, each run's length (periodic: the period flown, after the warm-up) */
    double residual; /* rms misfit of the identified model's solution / rms deviation; NaN: exact */
    /* A periodic trim (Floquet): the multipliers, the eigenvalues of the
     * monodromy matrix, in the order of the modes they give (mode k's
     * multiplier is mu[k]); warm-up cycles flown before each period. */
    int floquet, warmup;
    double complex mu[DMF_MAX_MODES];
} dmf_trim_fit;

/* Default length of each perturbation run, s: long enough for the slow
 * modes to move, short against the cost of a simulation. */
#define DMF_TRIM_MODES_WINDOW 2.0

/* The modes of trim tr (as dmf_modes: longitudinal then lateral, named by
 * their eigenvectors).  For a periodic trim, the Floquet modes: the
 * exponents ln(mu) / T of the monodromy matrix's multipliers mu, each
 * named after the mode of the same flight with the wing held still whose
 * eigenvector it matches, on the branch of the logarithm (im + 2 pi k / T)
 * nearest that mode.  Returns the number of modes, or -1 with err. */
int dmf_trim_modes(const dmf_trim_result *tr, double window, dmf_mode *modes, dmf_trim_fit *fit,
                   char *err, size_t errlen);

/* Case c = trim tr's case started on mode m: the trimmed state plus the
 * mode's eigenvector (phased so that its largest component is real)
 * scaled so that the largest of |duB|/vT, |vB|/vT, |wB|/vT and the angles
 * (rad) is `amplitude`.  For a periodic trim, at the cycle start.  0, or
 * -1 with err (a mode with no eigenvector). */
int dmf_trim_excite(const dmf_trim_result *tr, const dmf_mode *m, double amplitude, dmf_case *c,
                    char *err, size_t errlen);

#endif
