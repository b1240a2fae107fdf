/* atmosphere.h - the air a flight flies in, at the CG's altitude z (m,
 * +Z inertial is up, z = 0 the ground and sea level).
 *   constant  the vehicle's rho everywhere, with the sea-level standard's
 *             temperature, pressure and speed of sound
 *   isa       the U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562),
 *             from -5 km to 80 km geometric altitude (above it the table
 *             distinguishes kinetic and molecular-scale temperature): its seven layers of
 *             constant lapse rate in geopotential altitude
 *             H = r0 z / (r0 + z), hydrostatic pressure, the ideal gas
 *             law and a = sqrt(gamma R T). */
#ifndef DMF_ATMOSPHERE_H
#define DMF_ATMOSPHERE_H

#include <stddef.h>

enum dmf_atmosphere_model { DMF_ATMOSPHERE_CONSTANT, DMF_ATMOSPHERE_ISA };
extern const char *const dmf_atmosphere_names[]; /* by enum, NULL-terminated */

typedef struct {
    double rho;  /* density, kg/m^3 */
    double T;    /* temperature, K */
    double p;    /* pressure, Pa */
    double a;    /* speed of sound, m/s */
} dmf_air;

/* Lowest and highest altitude (m) the isa model covers. */
#define DMF_ISA_Z_MIN (-5000.0)
#define DMF_ISA_Z_MAX 80000.0

/* The standard atmosphere at geometric altitude z (m); -1 outside
 * [DMF_ISA_Z_MIN, DMF_ISA_Z_MAX] (air not filled). */
int dmf_isa(double z, dmf_air *air);

/* The air of model `model` at z, rho_constant the density of the constant
 * model; -1 with a message in err when z is outside the isa model. */
int dmf_air_at(int model, double rho_constant, double z, dmf_air *air, char *err, size_t errlen);

#endif
