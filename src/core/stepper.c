/* stepper.c - the registry of steppers: adding one is a file and a row. */
#include <string.h>
#include "dmf/stepper.h"

#define DMF_STEPPER_EXTERN(id) extern const dmf_stepper_type dmf_step_##id;
DMF_STEPPERS(DMF_STEPPER_EXTERN)
#undef DMF_STEPPER_EXTERN

const dmf_stepper_type *const dmf_steppers[] = {
#define DMF_STEPPER_ROW(id) [DMF_STEPPER_ID_##id] = &dmf_step_##id,
    DMF_STEPPERS(DMF_STEPPER_ROW)
#undef DMF_STEPPER_ROW
    NULL,
};

const char *const dmf_stepper_names[] = {
#define DMF_STEPPER_NAME(id) [DMF_STEPPER_ID_##id] = #id,
    DMF_STEPPERS(DMF_STEPPER_NAME)
#undef DMF_STEPPER_NAME
    NULL,
};

const dmf_stepper_type *dmf_stepper_find(const char *name)
{
    for (int i = 0; dmf_steppers[i]; i++)
        if (strcmp(dmf_steppers[i]->name, name) == 0) return dmf_steppers[i];
    return NULL;
}

void dmf_stepper_reset(dmf_stepper_state *s, int trial_ok)
{
    memset(s, 0, sizeof *s);
    s->trial_ok = trial_ok;
}
