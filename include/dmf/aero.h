/* aero.h - aerodynamic models behind one small ops table.
 *   create   build an instance for a vehicle and a case (no I/O)
 *   loads    forces and moments at a (trial) state, without side effects
 *   advance  commit a completed step (a vortex-lattice model sheds wake)
 *   destroy  free the instance
 * A model owns its parameters (descriptors with offsets into its own
 * vehicle and case configuration structs) and its output variables.
 * Adding a model is a file src/aero/aero_ID.c that defines
 * `const dmf_aero_type dmf_aero_ID`, plus one row in DMF_AERO_MODELS. */
#ifndef DMF_AERO_H
#define DMF_AERO_H

#include <stddef.h>
#include "dmf/descriptor.h"
#include "dmf/progress.h"
#include "dmf/state.h"

/* The registry, in the order `help aero` lists them:
 * X(id, number of output variables).  The count is checked against the
 * model's own output table at compile time (DMF_AERO_OUTPUTS_MATCH). */
#define DMF_AERO_MODELS(X) \
    X(none, 0)             \
    X(linear, 0)           \
    X(uvlm, 7)             \
    X(constant, 1)

enum dmf_aero_id {
#define DMF_AERO_ENUM(id, nout) DMF_AERO_ID_##id,
    DMF_AERO_MODELS(DMF_AERO_ENUM)
#undef DMF_AERO_ENUM
    DMF_NAERO
};

/* Output counts: per model, their sum (variables of all models) and the
 * largest (room in dmf_loads). */
enum {
#define DMF_AERO_NOUT(id, nout) DMF_AERO_NOUT_##id = nout,
    DMF_AERO_MODELS(DMF_AERO_NOUT)
#undef DMF_AERO_NOUT
};
#define DMF_AERO_SUM(id, nout) +(nout)
#define DMF_AERO_NOUT_TOTAL (0 DMF_AERO_MODELS(DMF_AERO_SUM))
/* The largest count: the size of a union of char[nout + 1]. */
#define DMF_AERO_ROOM(id, nout) char id[(nout) + 1];
typedef union { DMF_AERO_MODELS(DMF_AERO_ROOM) } dmf_aero_room_;
#define DMF_AERO_NOUT_ROOM (sizeof(dmf_aero_room_) - 1)
#define DMF_AERO_OUTPUTS_MATCH(id, table)                  \
    _Static_assert(DMF_COUNT(table) == DMF_AERO_NOUT_##id, \
                   "DMF_AERO_MODELS row " #id ": output count differs from " #table)

/* Aerodynamic loads on the vehicle: force in inertial axes (N), moment
 * about the CG in body axes (N m).  Gravity is not included.  `out` holds
 * the outputs of model `model` (an enum dmf_aero_id), in its table's
 * order and SI units (rad for angle outputs). */
typedef struct {
    vec3 force_I;
    vec3 moment_B;
    int model;
    double out[DMF_AERO_NOUT_ROOM];
} dmf_loads;

/* The airframe a model flies: mass, inertia and reference geometry. */
typedef struct {
    double m;                  /* kg */
    double Ix, Iy, Iz, Ixz;    /* body axes, kg m^2 */
    double S, b, c;            /* reference area m^2, span m, mean chord m */
    double rho;                /* air density, kg/m^3 */
} dmf_airframe;

/* The time-varying inputs of a flight, handed to loads and advance:
 * control settings and the wind (the sim layer evaluates the case's
 * schedules and gust field into them).  A model ignores what it has no use
 * for; the controls it honours are in dmf_aero_type.controls, and a flight
 * that sets another one is refused before it starts. */
typedef struct {
    double de, da, dr;         /* elevator, aileron, rudder deflections, rad */
    double thrust;             /* N, along the body's forward axis (-X body) through the CG */
    /* The flapping kinematics as inputs (when flap_given): frequency Hz,
     * heave amplitude m, pitch amplitude, mean pitch and phase rad. */
    int flap_given;
    double flap_f, flap_h0, flap_theta0, flap_thetaM, flap_phase;
} dmf_controls;

enum { DMF_CTRL_DE = 1, DMF_CTRL_DA = 2, DMF_CTRL_DR = 4 };

/* Velocity of the air (inertial axes, m/s) at time t and inertial point r;
 * at == NULL: still air. */
typedef struct {
    vec3 (*at)(const void *ctx, double t, vec3 r_I);
    const void *ctx;
} dmf_wind;

typedef struct {
    dmf_controls controls;
    dmf_wind wind;
    /* The air's density at the CG (the case's atmosphere), kg/m^3; 0: the
     * airframe's rho.  Models scale their loads with it (dymoflaps(1),
     * ATMOSPHERE AND STOP CONDITIONS). */
    double rho;
} dmf_inputs;

/* The local density over the airframe's rho_ref: what the loads scale with. */
static inline double dmf_density_ratio(const dmf_inputs *in, double rho_ref)
{
    return in && in->rho > 0 ? in->rho / rho_ref : 1;
}

static inline vec3 dmf_wind_at(const dmf_inputs *in, double t, vec3 r_I)
{
    return in && in->wind.at ? in->wind.at(in->wind.ctx, t, r_I) : v3(0, 0, 0);
}

/* What create receives: the airframe, the model's own parts of the vehicle
 * and of the case, and the case's numerics. */
typedef struct {
    const char *vehicle_name;
    dmf_airframe air;
    const void *vehicle_cfg;   /* the model's vehicle configuration struct */
    const void *case_cfg;      /* its case configuration struct */
    double dt, g;              /* s, m/s^2 */
    int captive;               /* the motion is not integrated (a wind-tunnel run) */
    double U0[DMF_NSTATE];     /* initial state */
    /* The progress of a long create (NULL: none): a model whose create
     * takes long reports through it, and stops when it asks to cancel. */
    const dmf_progress *progress;
} dmf_aero_setup;

typedef struct dmf_aero_type {
    const char *name;
    const char *help;
    int trial_ok;   /* loads may be evaluated at trial states (allows rk4) */
    int memoryless; /* loads depend on the state only (no wake): a Jacobian means something */
    unsigned controls; /* DMF_CTRL_* it honours; why it refuses the others (NULL: none) */
    const char *controls_why;
    /* Its parameters (offsets into its vehicle or case configuration, by
     * scope) and its output variables. */
    const dmf_param *params;
    int nparams;
    const dmf_var *outputs;
    int noutputs;
    /* NULL with a message in err (always filled) when it cannot be built. */
    void *(*create)(const dmf_aero_setup *setup, char *err, size_t errlen);
    int (*loads)(void *self, double t, const double *U, const dmf_inputs *in, dmf_loads *out);
    int (*advance)(void *self, double t, const double *U, const dmf_inputs *in);
    void (*destroy)(void *self);
    /* Optional (NULL): why the last loads or advance failed; and a warning
     * about the run so far (returns 1 and fills msg when there is one). */
    const char *(*error)(void *self);
    int (*warning)(void *self, char *msg, size_t n);
    /* Optional: the period (s) of the motion the model prescribes (a
     * flapping wing's), 0 when it prescribes none; store.dt auto resolves
     * it with 50 samples per period. */
    double (*motion_period)(const dmf_aero_setup *setup);
    /* Optional: the relative noise of its loads (their round-off from one
     * state to a state a rounding away, as a fraction of the loads), 0 or
     * NULL: double precision's.  A trim cannot bring a residual below it. */
    double (*loads_resolution)(const dmf_aero_setup *setup);
} dmf_aero_type;

/* The advance of a model with nothing to commit (no memory). */
int dmf_aero_advance_nothing(void *self, double t, const double *U, const dmf_inputs *in);

extern const dmf_aero_type *const dmf_aero_models[]; /* by enum dmf_aero_id, NULL-terminated */
extern const char *const dmf_aero_names[];           /* their names, NULL-terminated */
const dmf_aero_type *dmf_aero_find(const char *name);

#endif
