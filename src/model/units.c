/* units.c - unit conversion through udunits2 (units.h).
 *
 * The factors are udunits2's; this file only spells.  A few words users
 * type mean something else to udunits2 or nothing at all, and are handed
 * to it under their full names (not factors): "nmi" would be a nano-mile,
 * "mph" a milli-phot, "deg" is unknown, and its "slug" is rounded to
 * 14.59390 kg, so a slug is given as what it is, lbf s^2/ft.
 *
 * udunits2 counts angles as pure numbers (rad = 1), which would let 1 rpm
 * be 0.105 Hz and 5 deg a slope of 0.087.  So every angle word is
 * replaced by its factor (from udunits2) times a base unit of this file's
 * own, ANGLE: deg/s becomes (0.0174... ANGLE)/s, and rad/s converts to
 * deg/s and rpm but no longer to Hz.  A number inside a unit ("5 kg" as
 * the unit of `set m 2 5 kg`) is refused rather than multiplied in. */
#include <stdio.h>
#include <string.h>
#include <udunits2.h>
#include "dmf/units.h"

#define ANGLE "dmf_angle"

/* Words that udunits2 spells differently; `accel`: only for an
 * acceleration (elsewhere g is a gram). */
static const struct {
    const char *typed, *udunits;
    int accel;
} spellings[] = {
    {"deg", "degree", 0},     {"rev", "revolution", 0}, {"nmi", "nautical_mile", 0},
    {"mph", "mile/hour", 0},  {"kph", "km/h", 0},       {"slug", "lbf s^2/ft", 0},
    {"slugs", "lbf s^2/ft", 0}, {"lbm", "lb", 0},       {"g", "standard_free_fall", 1},
};

/* The angle words, after spelling, and the SI unit of each. */
static const struct {
    const char *name, *si;
} angles[] = {
    {"rad", "rad"},           {"radian", "rad"},     {"radians", "rad"},
    {"degree", "rad"},        {"degrees", "rad"},    {"arc_degree", "rad"},
    {"\xc2\xb0", "rad"},      {"revolution", "rad"}, {"revolutions", "rad"},
    {"turn", "rad"},          {"turns", "rad"},      {"rpm", "rad/s"},
};

static ut_system *units;
static int load_tried;

static ut_system *system_once(void)
{
    if (!load_tried) {
        load_tried = 1;
        ut_set_error_message_handler(ut_ignore);
        units = ut_read_xml(NULL);
        ut_unit *angle = units ? ut_new_base_unit(units) : NULL;
        if (angle) ut_map_name_to_unit(ANGLE, UT_ASCII, angle);
        else if (units) {
            ut_free_system(units);
            units = NULL;
        }
        ut_free(angle); /* the system keeps its own */
    }
    return units;
}

/* Factor of 1 `name` in `si` (both udunits2 spellings), 0 if none. */
static double factor(ut_system *sys, const char *name, const char *si)
{
    ut_unit *a = ut_parse(sys, name, UT_UTF8), *b = ut_parse(sys, si, UT_UTF8);
    cv_converter *cv = a && b && ut_are_convertible(a, b) ? ut_get_converter(a, b) : NULL;
    double f = cv ? cv_convert_double(cv, 1.0) : 0;
    cv_free(cv);
    ut_free(a);
    ut_free(b);
    return f;
}

static int word_char(unsigned char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c >= 0x80;
}

/* A digit that is neither an exponent (ft2, ft^2, s-1) nor the 1 of 1/s. */
static int stray_number(const char *text, const char *p)
{
    char before = p > text ? p[-1] : ' ';
    if (*p < '0' || *p > '9' || word_char((unsigned char)before) || before == '^' ||
        before == '-' || (before >= '0' && before <= '9'))
        return 0;
    return !(p[0] == '1' && p[strspn(p + 1, " ") + 1] == '/');
}

/* text in udunits2's spelling, angles on ANGLE, into out; -1 if it has a
 * number in it or does not fit (no unit is that long). */
static int respell(ut_system *sys, const char *text, int accel, char *out, size_t n)
{
    size_t len = 0;
    while (*text == ' ') text++;
    for (const char *p = text; *p;) {
        char piece[96];
        size_t w = 0;
        while (word_char((unsigned char)p[w])) w++;
        if (w == 0) {
            if (stray_number(text, p)) return -1;
            snprintf(piece, sizeof piece, "%c", *p++);
        } else {
            char word[64];
            if (w >= sizeof word) return -1;
            memcpy(word, p, w);
            word[w] = '\0';
            p += w;
            const char *name = word;
            for (size_t i = 0; i < sizeof spellings / sizeof spellings[0]; i++)
                if (strcmp(word, spellings[i].typed) == 0 && (accel || !spellings[i].accel))
                    name = spellings[i].udunits;
            snprintf(piece, sizeof piece, name == word ? "%s" : "(%s)", name);
            for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++)
                if (strcmp(name, angles[i].name) == 0)
                    snprintf(piece, sizeof piece, "(%.17g %s%s)", factor(sys, name, angles[i].si),
                             ANGLE, strchr(angles[i].si, '/') ? "/s" : "");
        }
        size_t k = strlen(piece);
        if (len + k >= n) return -1;
        memcpy(out + len, piece, k + 1);
        len += k;
    }
    while (len > 0 && out[len - 1] == ' ') out[--len] = '\0';
    return len > 0 ? 0 : -1;
}

static ut_unit *parse(ut_system *sys, const char *text, int accel)
{
    char spelled[512];
    return respell(sys, text, accel, spelled, sizeof spelled) == 0 ? ut_parse(sys, spelled, UT_UTF8)
                                                                    : NULL;
}

/* The same quantity: udunits2 also converts reciprocals (2 s to 0.5 Hz). */
static int same_quantity(ut_system *sys, const ut_unit *a, const ut_unit *b)
{
    ut_unit *ratio = ut_divide(a, b);
    int same = ratio && ut_are_convertible(ratio, ut_get_dimensionless_unit_one(sys));
    ut_free(ratio);
    return same;
}

dmf_unit_status dmf_unit_convert(double x, const char *from, const char *to, double *out)
{
    ut_system *sys = system_once();
    if (!sys) return DMF_UNIT_NO_DB;
    ut_unit *target = parse(sys, to, 0);
    if (!target) return DMF_UNIT_FOREIGN;
    ut_unit *accel = ut_parse(sys, "m/s^2", UT_ASCII);
    ut_unit *given = parse(sys, from, ut_are_convertible(target, accel));
    dmf_unit_status st = !given ? DMF_UNIT_UNKNOWN
                         : !same_quantity(sys, given, target) ? DMF_UNIT_MISMATCH : DMF_UNIT_OK;
    if (st == DMF_UNIT_OK) {
        cv_converter *cv = ut_get_converter(given, target);
        *out = cv_convert_double(cv, x);
        cv_free(cv);
    }
    ut_free(given);
    ut_free(accel);
    ut_free(target);
    return st;
}
