/* aero_constant.c - a constant force along the body's X and Z axes through
 * the CG, and no moment: a crude thrust (or a test load), and the smallest
 * example of a model that owns its parameters and an output variable
 * (this file and one row in DMF_AERO_MODELS are all it takes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include "dmf/aero.h"

typedef struct {
    double Fx, Fz; /* N, body axes (X aft, Z up) */
} constant_config;
DMF_MODEL_CFG_FITS(constant_config);

static const dmf_param constant_params[] = {
    DMF_PARAM_REAL("constant.Fx", DMF_SCOPE_VEHICLE, constant_config, Fx, "N", 0, -1e9, 1e9, 0,
                   "aero constant: force along X body (aft; negative pushes forward)"),
    DMF_PARAM_REAL("constant.Fz", DMF_SCOPE_VEHICLE, constant_config, Fz, "N", 0, -1e9, 1e9, 0,
                   "aero constant: force along Z body (up)"),
};

static const dmf_var constant_outputs[] = {
    {"Fconst", "N", "body", "magnitude of the constant force (aero constant)", 0},
};
DMF_AERO_OUTPUTS_MATCH(constant, constant_outputs);

static void *constant_create(const dmf_aero_setup *su, char *err, size_t n)
{
    constant_config *m = malloc(sizeof *m);
    if (!m) {
        snprintf(err, n, "aero constant: out of memory");
        return NULL;
    }
    *m = *(const constant_config *)su->vehicle_cfg;
    return m;
}

static int constant_loads(void *self, double t, const double *U, const dmf_inputs *in,
                          dmf_loads *out)
{
    (void)t; (void)in;
    const constant_config *m = self;
    mat3 R = dmf_quat_to_dcm(dmf_state_quat(U));
    out->force_I = m3_tmul_v(&R, v3(m->Fx, 0, m->Fz));
    out->moment_B = v3(0, 0, 0);
    out->out[0] = hypot(m->Fx, m->Fz);
    return 0;
}

static void constant_destroy(void *self) { free(self); }

const dmf_aero_type dmf_aero_constant = {
    .name = "constant",
    .help = "a constant force along X and Z body through the CG (constant.Fx, constant.Fz)",
    .trial_ok = 1, .memoryless = 1,
    .controls_why = "its loads are constant",
    .params = constant_params, .nparams = DMF_COUNT(constant_params),
    .outputs = constant_outputs, .noutputs = DMF_COUNT(constant_outputs),
    .create = constant_create, .loads = constant_loads, .advance = dmf_aero_advance_nothing,
    .destroy = constant_destroy,
};
