/* aero.c - the registry of aerodynamic models, built from DMF_AERO_MODELS. */
#include <string.h>
#include "dmf/aero.h"

#define DMF_AERO_EXTERN(id, nout) extern const dmf_aero_type dmf_aero_##id;
DMF_AERO_MODELS(DMF_AERO_EXTERN)
#undef DMF_AERO_EXTERN

const dmf_aero_type *const dmf_aero_models[] = {
#define DMF_AERO_ROW(id, nout) [DMF_AERO_ID_##id] = &dmf_aero_##id,
    DMF_AERO_MODELS(DMF_AERO_ROW)
#undef DMF_AERO_ROW
    NULL,
};

const char *const dmf_aero_names[] = {
#define DMF_AERO_NAME(id, nout) [DMF_AERO_ID_##id] = #id,
    DMF_AERO_MODELS(DMF_AERO_NAME)
#undef DMF_AERO_NAME
    NULL,
};

const dmf_aero_type *dmf_aero_find(const char *name)
{
    for (int i = 0; dmf_aero_models[i]; i++)
        if (strcmp(dmf_aero_models[i]->name, name) == 0) return dmf_aero_models[i];
    return NULL;
}

int dmf_aero_advance_nothing(void *self, double t, const double *U, const dmf_inputs *in)
{
    (void)self; (void)t; (void)U; (void)in;
    return 0;
}
