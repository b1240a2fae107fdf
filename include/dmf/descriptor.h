/* descriptor.h - field descriptors: what a parameter or an output variable
 * is (name, type, unit, range, help) and where a parameter lives.  Core
 * layer, so that models below the parameter table (steppers, aero models,
 * a wing) can describe their own parameters and outputs. */
#ifndef DMF_DESCRIPTOR_H
#define DMF_DESCRIPTOR_H

#include <stddef.h>

#define DMF_NAME_MAX 64
#define DMF_TEXT_MAX 2048 /* a text parameter: a path, a schedule or a table (inputs.h) */

/* The object a parameter lives in. */
typedef enum { DMF_SCOPE_VEHICLE, DMF_SCOPE_CASE, DMF_SCOPE_SETTINGS } dmf_scope;

typedef enum {
    DMF_P_REAL,   /* double in `unit` */
    DMF_P_ANGLE,  /* stored in rad, entered and shown in deg (or with a rad suffix) */
    DMF_P_RATE,   /* stored in rad/s, entered and shown in deg/s (or rad/s) */
    DMF_P_AUTO,   /* double, or "auto" (stored as NaN): a computed value is used */
    DMF_P_INT,    /* long */
    DMF_P_CHOICE, /* int: an enum value, the index into `choices` */
    DMF_P_TEXT,   /* char[DMF_TEXT_MAX] */
} dmf_ptype;

/* A parameter.  A model's descriptors give the offset into the model's own
 * configuration struct; the parameter table (param.h) rebases them to an
 * offset into dmf_vehicle, dmf_case or dmf_settings. */
typedef struct dmf_param {
    const char *name;
    dmf_scope scope;
    size_t offset;
    dmf_ptype type;
    const char *unit;             /* as shown; "" for dimensionless */
    double def;                   /* default, display units (deg for angles) */
    double lo, hi;                /* valid range, display units */
    int lo_open;                  /* lo itself is not allowed */
    const char *const *choices;   /* DMF_P_CHOICE: names by enum value, NULL-terminated */
    const char *def_text;         /* DMF_P_CHOICE: the default's name; DMF_P_TEXT: the default */
    const char *help;
    /* DMF_P_TEXT (may be NULL): refuses a text that is not allowed (0, or
     * -1 with one line in err) */
    int (*check)(const char *text, char *err, size_t errlen);
} dmf_param;

/* Rows of a descriptor table, by type (offsets into struct T). */
#define DMF_PARAM_REAL(name, scope, T, field, unit, def, lo, hi, lo_open, help) \
    {name, scope, offsetof(T, field), DMF_P_REAL, unit, def, lo, hi, lo_open, NULL, NULL, help, NULL}
#define DMF_PARAM_ANGLE(name, scope, T, field, def, lo, hi, help) \
    {name, scope, offsetof(T, field), DMF_P_ANGLE, "deg", def, lo, hi, 0, NULL, NULL, help, NULL}
#define DMF_PARAM_RATE(name, scope, T, field, def, lo, hi, help) \
    {name, scope, offsetof(T, field), DMF_P_RATE, "deg/s", def, lo, hi, 0, NULL, NULL, help, NULL}
/* A double that may be "auto" (NaN), the default. */
#define DMF_PARAM_AUTO(name, scope, T, field, unit, lo, hi, lo_open, help) \
    {name, scope, offsetof(T, field), DMF_P_AUTO, unit, NAN, lo, hi, lo_open, NULL, NULL, help, NULL}
#define DMF_PARAM_INT(name, scope, T, field, unit, def, lo, hi, help) \
    {name, scope, offsetof(T, field), DMF_P_INT, unit, def, lo, hi, 0, NULL, NULL, help, NULL}
#define DMF_PARAM_CHOICE(name, scope, T, field, names, def_name, help) \
    {name, scope, offsetof(T, field), DMF_P_CHOICE, "", 0, 0, 0, 0, names, def_name, help, NULL}
#define DMF_PARAM_TEXT(name, scope, T, field, def_text, help) \
    {name, scope, offsetof(T, field), DMF_P_TEXT, "", 0, 0, 0, 0, NULL, def_text, help, NULL}
/* A text whose value `check` accepts or refuses. */
#define DMF_PARAM_TEXT_CHECKED(name, scope, T, field, def_text, check, help) \
    {name, scope, offsetof(T, field), DMF_P_TEXT, "", 0, 0, 0, 0, NULL, def_text, help, check}

#define DMF_COUNT(array) ((int)(sizeof(array) / sizeof((array)[0])))

/* "off"/"on", the names of a boolean choice. */
extern const char *const dmf_onoff_names[];

/* An output variable: a quantity `print`, `watch`, plots and the store
 * can name.  `angle`: the value is kept in rad and shown in deg. */
typedef struct {
    const char *name;
    const char *unit;   /* as shown; "" for dimensionless */
    const char *frame;  /* "inertial", "body", "wind", "wing", "-" */
    const char *help;
    int angle;
} dmf_var;

/* Room for one model's configuration inside a vehicle or a case: a model
 * checks at compile time that its struct fits (DMF_MODEL_CFG_FITS). */
#define DMF_MODEL_CFG_BYTES 512
typedef union {
    double align_d;
    long align_l;
    unsigned char bytes[DMF_MODEL_CFG_BYTES];
} dmf_model_cfg;
#define DMF_MODEL_CFG_FITS(T) \
    _Static_assert(sizeof(T) <= DMF_MODEL_CFG_BYTES, #T " does not fit in dmf_model_cfg")

#endif
