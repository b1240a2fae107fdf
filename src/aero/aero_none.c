/* aero_none.c - no aerodynamic loads: a ballistic body (seed section 3.1-3.2). */
#include <stdlib.h>
#include "dmf/aero.h"

static char none_instance; /* create must return non-NULL; nothing to keep */

static void *none_create(const dmf_aero_setup *su, char *err, size_t n)
{
    (void)su; (void)err; (void)n;
    return &none_instance;
}

static int none_loads(void *self, double t, const double *U, const dmf_inputs *in, dmf_loads *out)
{
    (void)self; (void)t; (void)U; (void)in;
    out->force_I = v3(0, 0, 0);
    out->moment_B = v3(0, 0, 0);
    return 0;
}

static void none_destroy(void *self) { (void)self; }

const dmf_aero_type dmf_aero_none = {
    .name = "none",
    .help = "no aerodynamic loads (ballistic body)",
    .trial_ok = 1, .memoryless = 1,
    .controls_why = "it has no aerodynamics",
    .create = none_create, .loads = none_loads, .advance = dmf_aero_advance_nothing,
    .destroy = none_destroy,
};
