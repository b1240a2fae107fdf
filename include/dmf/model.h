/* model.h - vehicles and flight cases: plain structs that the parameter
 * table (param.h) reads and writes by offset.  SI units and radians.
 * The core fields are what every model shares; each aero model and
 * stepper keeps its own parameters in its slot of `aero` / `stepper_cfg`
 * (a struct of its own, described by its own descriptors). */
#ifndef DMF_MODEL_H
#define DMF_MODEL_H

#include <stddef.h>
#include "dmf/aero.h"
#include "dmf/aero_linear.h"
#include "dmf/inputs.h"
#include "dmf/stepper.h"

typedef struct {
    char name[DMF_NAME_MAX];
    double m;                  /* mass, kg */
    double Ix, Iy, Iz, Ixz;    /* body-axis inertia, kg m^2 */
    double S, b, c;            /* wing area m^2, span m, mean chord m */
    double rho;                /* air density, kg/m^3 */
    dmf_model_cfg aero[DMF_NAERO]; /* each aero model's vehicle parameters */
} dmf_vehicle;

typedef struct {
    char name[DMF_NAME_MAX];
    int aero;                  /* enum dmf_aero_id */
    int stepper;               /* enum dmf_stepper_id */
    int captive;               /* 1: loads computed, motion not integrated */
    double dt, tend, g;        /* s, s, m/s^2 */
    double x, y, z;            /* initial CG position, inertial, m */
    double uI, vI, wI;         /* initial CG velocity, inertial, m/s */
    double p, q, r;            /* initial body rates, rad/s */
    double phi, theta, psi;    /* initial 3-2-1 Euler angles, rad */
    double de, da, dr, thrust; /* set values of the controls: rad, rad, rad, N (inputs.h) */
    char input[DMF_NINPUTS][DMF_TEXT_MAX]; /* the inputs' schedules, input.NAME */
    dmf_gust_config gust;      /* the wind field */
    int atmosphere;            /* enum dmf_atmosphere_model (atmosphere.h) */
    int stop_ground;           /* 1: a run stops when z goes below 0 (dmf_stop_rules) */
    dmf_model_cfg aero_cfg[DMF_NAERO];       /* each aero model's case parameters */
    dmf_model_cfg stepper_cfg[DMF_NSTEPPERS]; /* each stepper's parameters */
} dmf_case;

/* Session-wide settings (not part of a vehicle or a case). */
typedef struct {
    double store_dt;           /* s between kept samples; NaN: auto (dmf_record_for) */
    long store_every;          /* N > 0: keep every N-th step instead (and the last); 0: store_dt rules */
    int store_runs;            /* store runs in the database: 0 off, 1 on */
    double metrics_tol;        /* %: the settling band of the metrics, of the stationary value */
    int plot_term;             /* index into dmf_plot_terms */
    int plot_logx, plot_logy;  /* 0 off, 1 on */
    long plot_width, plot_height; /* pixels for png, svg, pdf (100 px = 1 inch) */
    char gnuplot[DMF_TEXT_MAX]; /* program name or path */
    long threads;              /* OpenMP threads of the vortex-lattice kernel; 0: all cores */
    char slurm_time[DMF_TEXT_MAX];      /* a sweep's job array on Slurm: --time ("auto": estimated), */
    char slurm_partition[DMF_TEXT_MAX]; /* --partition and --account ("default": Slurm's) */
    char slurm_account[DMF_TEXT_MAX];
} dmf_settings;

/* gnuplot terminals plot.term chooses from (the plot layer's one list). */
extern const char *const dmf_plot_terms[];

void dmf_vehicle_defaults(dmf_vehicle *v, const char *name);
void dmf_case_defaults(dmf_case *c, const char *name);
void dmf_settings_defaults(dmf_settings *s);

/* A model's configuration inside a vehicle or a case.  Like strchr, they
 * take a const object and give a writable pointer: the caller knows
 * whether the object may be written. */
void *dmf_vehicle_aero_cfg(const dmf_vehicle *v, int aero_id);
void *dmf_case_aero_cfg(const dmf_case *c, int aero_id);
void *dmf_case_stepper_cfg(const dmf_case *c, int stepper_id);

/* The option-1 parameters of a vehicle (the linear model's part). */
static inline dmf_linear_config *dmf_vehicle_linear(const dmf_vehicle *v)
{
    return dmf_vehicle_aero_cfg(v, DMF_AERO_ID_linear);
}

dmf_airframe dmf_vehicle_airframe(const dmf_vehicle *v);

/* What aero model c->aero is built from, for vehicle v and case c (its
 * configuration pointers point into v and c, which must outlive it). */
dmf_aero_setup dmf_aero_setup_of(const dmf_vehicle *v, const dmf_case *c);

/* Dimensional derivatives of vehicle v with gravity g (see
 * dmf_linear_derivatives). */
void dmf_derivatives(const dmf_vehicle *v, double g, double out[DMF_NDERIV],
                     double computed[DMF_NDERIV]);

/* Initial state U of a case (eq. 2.18 for the quaternion); U has
 * DMF_NSTATE (13) values. */
void dmf_case_initial_state(const dmf_case *c, double *U);

/* Checks that cannot be expressed as one parameter's range (e.g.
 * Ix Iz > Ixz^2).  Returns 0, or -1 with a message in err. */
int dmf_vehicle_check(const dmf_vehicle *v, char *err, size_t errlen);

#endif
