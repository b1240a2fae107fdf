/* trim_modes.h - the modes of a trimmed flight (`modes trim`): the full
 * model's Jacobian about the trim for a memoryless aero model, a linear
 * model identified from perturbation runs for one with a wake (see
 * src/analysis/trim_modes.c). */
#ifndef DMF_TRIM_MODES_H
#define DMF_TRIM_MODES_H

#include <stddef.h>
#include "dmf/analysis.h"
#include "dmf/trim.h"

/* How an identified model came about and how well it reproduces the runs. */
typedef struct {
    int runs;        /* perturbation runs flown (0: the exact Jacobian) */
    double window;   /* s, each run's length */
    double residual; /* rms misfit of the identified model's solution / rms deviation; NaN: exact */
} dmf_trim_fit;

/* Default length of each perturbation run, s: long enough for the slow
 * modes to move, short against the cost of a simulation. */
#define DMF_TRIM_MODES_WINDOW 2.0

/* The modes of trim tr (as dmf_modes: longitudinal then lateral, named by
 * their eigenvectors).  Returns the number of modes, or -1 with err. */
int dmf_trim_modes(const dmf_trim_result *tr, double window, dmf_mode *modes, dmf_trim_fit *fit,
                   char *err, size_t errlen);

#endif
