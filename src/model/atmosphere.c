/* atmosphere.c - the air of atmosphere.h. */
#include <math.h>
#include <stdio.h>
#include "dmf/atmosphere.h"

const char *const dmf_atmosphere_names[] = {"constant", "isa", NULL};

/* The 1976 standard's constants (its Table 2 and section 1.2). */
#define G0 9.80665                  /* m/s^2 */
#define R_AIR (8314.32 / 28.9644)   /* R* / M0, J/(kg K) */
#define GAMMA 1.4
#define R_EARTH 6356766.0           /* r0, m */
#define T_SEA 288.15                /* K */
#define P_SEA 101325.0              /* Pa */

/* The layers: base geopotential altitude (m) and lapse rate (K/m); the base
 * temperatures and pressures follow from the sea-level values. */
static const struct {
    double H, lapse;
} layers[] = {
    {0, -0.0065}, {11000, 0}, {20000, 0.001}, {32000, 0.0028},
    {47000, 0}, {51000, -0.0028}, {71000, -0.002},
};
#define NLAYERS ((int)(sizeof layers / sizeof layers[0]))

/* Temperature and pressure at geopotential H within the layer whose base
 * has T_b, p_b. */
static void in_layer(int k, double T_b, double p_b, double H, double *T, double *p)
{
    double L = layers[k].lapse, dH = H - layers[k].H;
    *T = T_b + L * dH;
    *p = L == 0 ? p_b * exp(-G0 * dH / (R_AIR * T_b)) : p_b * pow(*T / T_b, -G0 / (L * R_AIR));
}

int dmf_isa(double z, dmf_air *air)
{
    if (!(z >= DMF_ISA_Z_MIN && z <= DMF_ISA_Z_MAX)) return -1;
    double H = R_EARTH * z / (R_EARTH + z);
    double T = T_SEA, p = P_SEA;
    int k = 0;
    for (; k + 1 < NLAYERS && H > layers[k + 1].H; k++) /* up to the base of H's layer */
        in_layer(k, T, p, layers[k + 1].H, &T, &p);
    in_layer(k, T, p, H, &T, &p);
    air->T = T;
    air->p = p;
    air->rho = p / (R_AIR * T);
    air->a = sqrt(GAMMA * R_AIR * T);
    return 0;
}

int dmf_air_at(int model, double rho_constant, double z, dmf_air *air, char *err, size_t errlen)
{
    if (model == DMF_ATMOSPHERE_CONSTANT) {
        *air = (dmf_air){rho_constant, T_SEA, P_SEA, sqrt(GAMMA * R_AIR * T_SEA)};
        return 0;
    }
    if (dmf_isa(z, air) == 0) return 0;
    snprintf(err, errlen, "atmosphere isa: the altitude z = %.6g m is outside the standard "
             "atmosphere's %.0f km to %.0f km", z, DMF_ISA_Z_MIN / 1000, DMF_ISA_Z_MAX / 1000);
    return -1;
}
