/* inputs.h - what a flight is given besides its initial state: control
 * settings (elevator, aileron, rudder, thrust), the flapping kinematics as
 * inputs, their schedules in time, and the gust field's parameters.
 *
 * A schedule is a case parameter of text, input.NAME ("off", "step 1 2",
 * "table 0 0 1 2 ..."), so that it is part of the case: stored with saved
 * cases and with every run's parameter snapshot like any parameter, and a
 * `rerun` reads back the same text and flies the same inputs, bit for bit.
 * The numbers of the text are in the input's display unit (deg for the
 * angles) and seconds; the schedule's value is added to the set value
 * (the case's de, da, dr, thrust, or the flap.* parameter).
 * Model layer: no I/O (the prompt reads a table file and hands its numbers
 * here as words). */
#ifndef DMF_INPUTS_H
#define DMF_INPUTS_H

#include <stddef.h>
#include "dmf/descriptor.h"

/* The inputs: X(id, name, variable, unit, angle, help).  `name` is what
 * `input NAME` takes and the schedule's parameter is input.NAME; the
 * variable holds the applied value (set value + schedule). */
#define DMF_INPUT_LIST(X)                                                                   \
    X(de, "de", "de", "deg", 1, "elevator deflection, trailing edge down positive")         \
    X(da, "da", "da", "deg", 1, "aileron deflection (Etkin: positive gives a negative roll)") \
    X(dr, "dr", "dr", "deg", 1, "rudder deflection (Etkin: positive gives a negative yaw)")  \
    X(thrust, "thrust", "thrust", "N", 0, "thrust along the body's forward axis through the CG") \
    X(flap_f, "flap.f", "flap_f", "Hz", 0, "flapping frequency")                            \
    X(flap_h0, "flap.h0", "flap_h0", "m", 0, "heave amplitude")                             \
    X(flap_theta0, "flap.theta0", "flap_theta0", "deg", 1, "pitch amplitude")               \
    X(flap_thetaM, "flap.thetaM", "flap_thetaM", "deg", 1, "mean pitch")                    \
    X(flap_phase, "flap.phase", "flap_phase", "deg", 1, "phase of the pitch ahead of the heave")

enum dmf_input_id {
#define DMF_IN_ENUM(id, name, var, unit, angle, help) DMF_IN_##id,
    DMF_INPUT_LIST(DMF_IN_ENUM)
#undef DMF_IN_ENUM
    DMF_NINPUTS
};
#define DMF_IN_FIRST_FLAP DMF_IN_flap_f
#define DMF_NFLAP (DMF_NINPUTS - DMF_IN_FIRST_FLAP)

typedef struct {
    const char *name, *var, *unit, *help;
    int angle;
} dmf_input_info;
const dmf_input_info *dmf_input_at(int i); /* 0 <= i < DMF_NINPUTS */
int dmf_input_find(const char *name);      /* index, or -1 */
/* Factor from the input's display unit to SI (pi/180 for angles). */
double dmf_input_to_si(int i);

/* Schedule kinds and the words each takes after its name. */
typedef enum {
    DMF_SCHED_OFF, DMF_SCHED_STEP, DMF_SCHED_RAMP, DMF_SCHED_DOUBLET, DMF_SCHED_3211,
    DMF_SCHED_SINE, DMF_SCHED_TABLE, DMF_NSCHED
} dmf_schedule_kind;

#define DMF_TABLE_MAX 128  /* points of a table schedule or wind table */

typedef struct {
    dmf_schedule_kind kind;
    double a[3];   /* the numbers after the kind's name, display units and s */
    int n;         /* table: points t[0..n-1] (increasing), v[] */
    double t[DMF_TABLE_MAX], v[DMF_TABLE_MAX];
} dmf_schedule;

/* The kinds' names and usages ("step T VALUE"), for help and errors. */
const char *dmf_schedule_kind_name(int kind);
const char *dmf_schedule_usage(int kind);

/* A schedule from its words: words[0] the kind, then its numbers (a
 * number may carry a unit: "500 ms" is two words, "0.5s" one; a value of
 * an angle input may be "0.01rad"); for a table, t and value pairs.
 * input says what the value is.  0, or -1 with one line in err. */
int dmf_schedule_parse_words(int input, int nwords, char **words, dmf_schedule *out, char *err,
                             size_t errlen);
/* The same from a schedule's text (blank-separated words). */
int dmf_schedule_parse(int input, const char *text, dmf_schedule *out, char *err, size_t errlen);
/* Its text, exact (%.17g): parsing it gives the same schedule.  -1 when
 * it does not fit in n bytes. */
int dmf_schedule_format(const dmf_schedule *s, char *buf, size_t n);
/* Value at time t (s), display units: 0 when off or before it starts. */
double dmf_schedule_value(const dmf_schedule *s, double t);

/* Piecewise-linear table lookup, end values held outside (shared by the
 * table schedule and the wind table). */
double dmf_table_lookup(const double *x, const double *y, int n, double at);

/* ---- the wind field's parameters (a case's; evaluated in src/sim/wind.c) ---- */
typedef enum { DMF_GUST_NONE, DMF_GUST_SHARP, DMF_GUST_1COS, DMF_GUST_DRYDEN, DMF_GUST_TABLE } dmf_gust_model;
typedef enum { DMF_GUST_VERTICAL, DMF_GUST_LATERAL, DMF_GUST_HEAD } dmf_gust_dir;
extern const char *const dmf_gust_model_names[];
extern const char *const dmf_gust_dir_names[];

typedef struct {
    int model;                 /* dmf_gust_model */
    int dir;                   /* dmf_gust_dir */
    double w0;                 /* m/s: sharp and 1-cos amplitude */
    double start;              /* s: when the front reaches the CG flying on at its initial velocity */
    double length;             /* m: the 1-cos gust's length */
    double sigma, L;           /* m/s, m: Dryden intensity and scale length */
    long seed;                 /* Dryden: the random-number seed */
    char table[DMF_TEXT_MAX];  /* table: "d v d v ...", wind (m/s) against distance flown (m) */
} dmf_gust_config;

/* The wind table's points from gust.table's text ("off" or empty: none).
 * 0, or -1 with a message. */
int dmf_gust_table_parse(const char *text, double *d, double *v, int *n, char *err, size_t errlen);

/* The case's parameters of the inputs: the set values de, da, dr, thrust,
 * the schedules input.NAME and the gust.* parameters, with offsets into
 * dmf_case (the parameter table adds them). */
extern const struct dmf_param dmf_input_params[];
extern const int dmf_input_nparams;

#endif
