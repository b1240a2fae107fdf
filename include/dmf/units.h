/* units.h - converting a value from the unit a user typed ("kt", "slug ft^2",
 * "rpm") to a parameter's unit, with the factors of the udunits2 library
 * and its database (loaded once, on the first conversion). */
#ifndef DMF_UNITS_H
#define DMF_UNITS_H

#include <stddef.h>

typedef enum {
    DMF_UNIT_OK,
    DMF_UNIT_UNKNOWN,  /* `from` is not a unit udunits2 knows */
    DMF_UNIT_FOREIGN,  /* `to` is not one either ("px"): only `to` itself is taken */
    DMF_UNIT_MISMATCH, /* another quantity (ft for a mass, Hz for a rate, deg for a length) */
    DMF_UNIT_NO_DB,    /* the udunits2 database did not load */
} dmf_unit_status;

/* x in `from` as `to` into *out (only when DMF_UNIT_OK).  Angles are a
 * quantity of their own here (udunits2 counts them as pure numbers): an
 * angle or an angular rate converts only to another, and rpm never to Hz. */
dmf_unit_status dmf_unit_convert(double x, const char *from, const char *to, double *out);

#endif
