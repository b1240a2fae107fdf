/* param.h - the one parameter table: name, where it lives, type, unit,
 * default, valid range, help (descriptor.h).  It drives `set`, `show`,
 * validation, completion, the store and the man page's parameter list. */
#ifndef DMF_PARAM_H
#define DMF_PARAM_H

#include <stddef.h>
#include "dmf/descriptor.h"
#include "dmf/model.h"

/* The table: the core's parameters, then every aero model's and every
 * stepper's (in registry order), each at its offset in dmf_vehicle,
 * dmf_case or dmf_settings.  Built on first use; never changes after. */
int dmf_param_count(void);
const dmf_param *dmf_param_at(int i); /* NULL outside 0 .. count - 1 */
const dmf_param *dmf_param_find(const char *name);

/* The object a parameter lives in. */
typedef struct {
    dmf_vehicle *vehicle;
    dmf_case *cas;
    dmf_settings *settings;
} dmf_param_target;

/* Parse text (value with an optional unit suffix, "auto", or a choice
 * name) and store it.  Returns 0, or -1 with one line in err naming the
 * offending token and what is allowed; nothing is changed then. */
int dmf_param_set(const dmf_param *p, dmf_param_target t, const char *text, char *err,
                  size_t errlen);
/* The same; when the text's unit is neither the parameter's own nor its
 * SI unit (rad, rad/s for angles and rates), note receives "m =
 * 0.45359237 kg (from 1 lb)", else "".  Units: those of udunits2 (units.h), angles in any
 * angle unit, rates in any angular rate (deg/s, rad/s, rpm). */
int dmf_param_set_noted(const dmf_param *p, dmf_param_target t, const char *text, char *note,
                        size_t notelen, char *err, size_t errlen);

/* Value as text with its unit ("136.33 m/s", "2.5 deg", "ab2", "auto"). */
void dmf_param_format(const dmf_param *p, dmf_param_target t, char *buf, size_t n);

/* Value in display units (deg for angles; NaN for auto; index for choices). */
double dmf_param_get(const dmf_param *p, dmf_param_target t);

/* The stored value itself (SI, radians; index for choices, NaN for auto),
 * and setting it back exactly, with the range checked.  The store uses
 * these so that a saved object loads back bit for bit. */
double dmf_param_get_si(const dmf_param *p, dmf_param_target t);
int dmf_param_set_si(const dmf_param *p, dmf_param_target t, double si, char *err,
                     size_t errlen);

/* The text of a DMF_P_TEXT parameter. */
const char *dmf_param_text(const dmf_param *p, dmf_param_target t);

/* Allowed values as text ("0 < value <= 1e+09 kg", "one of: euler ab2 ..."). */
void dmf_param_describe_range(const dmf_param *p, char *buf, size_t n);

/* Set every parameter of a scope to its default. */
void dmf_param_defaults(dmf_scope scope, void *object);

/* Parse a real number with an optional unit suffix (any unit of the same
 * quantity, converted) into SI/rad, for a quantity of the given type and
 * unit.  Used by `set` and by commands that
 * take a time or an angle.  Returns 0, or -1 with a message. */
int dmf_parse_quantity(const char *text, dmf_ptype type, const char *unit, double *out,
                       char *err, size_t errlen);

#endif
