/* wind.c - the gust fields of wind.h. */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/wind.h"

#define DRYDEN_PER_L 50          /* grid points per scale length */
#define DRYDEN_MAX_POINTS 100000000 /* 800 MB: far beyond any flight */

double dmf_wind_xi(const dmf_wind_field *w, vec3 r_I) { return v3_dot(v3_sub(r_I, w->r0), w->e_track); }

/* Linear between the Dryden record's points, its ends held. */
static double dryden_at(const dmf_wind_field *w, double xi)
{
    if (w->nvalues == 0) return 0;
    double u = (xi - w->xi_start) / w->dx;
    if (!(u > 0)) return w->values[0];
    size_t k = (size_t)u;
    if (k + 1 >= w->nvalues) return w->values[w->nvalues - 1];
    double f = u - (double)k;
    return w->values[k] + f * (w->values[k + 1] - w->values[k]);
}

double dmf_wind_along(const dmf_wind_field *w, double xi)
{
    switch (w->model) {
    case DMF_GUST_SHARP: return xi >= w->xi_front ? w->w0 : 0;
    case DMF_GUST_1COS: {
        double s = xi - w->xi_front;
        return s < 0 || s > w->length ? 0 : 0.5 * w->w0 * (1 - cos(2 * M_PI * s / w->length));
    }
    case DMF_GUST_TABLE: return dmf_table_lookup(w->d, w->v, w->n, xi);
    case DMF_GUST_DRYDEN: return dryden_at(w, xi);
    }
    return 0;
}

vec3 dmf_wind_at_point(const void *ctx, double t, vec3 r_I)
{
    (void)t; /* frozen in the air */
    const dmf_wind_field *w = ctx;
    return v3_scale(w->e_wind, dmf_wind_along(w, dmf_wind_xi(w, r_I)));
}

/* The shaping filter's stationary state (unit intensity), and its exact
 * one-grid-step update: z1 = x1 / (1 + L s), z2 = z1 / (1 + L s) of white
 * noise (transverse; the output is sqrt(3) z1 + (1 - sqrt(3)) z2, of
 * variance 1/L), or the AR(1) of exp(-|xi|/L) (longitudinal). */
static void dryden_next(dmf_wind_field *w, int first)
{
    gsl_rng *r = w->rng;
    double n1 = gsl_ran_gaussian_ziggurat(r, 1), n2 = w->transverse ? gsl_ran_gaussian_ziggurat(r, 1) : 0;
    double L = w->L, h = w->dx, a = exp(-h / L);
    if (!w->transverse) {
        w->z1 = first ? n1 : a * w->z1 + sqrt(1 - a * a) * n1;
        return;
    }
    double q11, q12, q22; /* the covariance of the state (first) or of one step's noise, times L^2 */
    if (first) {
        q11 = L / 2; q12 = L / 4; q22 = L / 4;
    } else {
        double x = 2 * h / L, e = exp(-x);
        q11 = L / 2 * (1 - e);
        q12 = L * L / 4 * (1 - e * (1 + x)) / L;
        q22 = L * L * L / 4 * (1 - e * (1 + x + x * x / 2)) / (L * L);
    }
    double c11 = sqrt(q11) / L, c21 = q12 / L / L / c11;
    double c22 = sqrt(fmax(q22 / (L * L) - c21 * c21, 0));
    double e1 = c11 * n1, e2 = c21 * n1 + c22 * n2;
    if (first) { w->z1 = e1; w->z2 = e2; return; }
    double z1 = a * w->z1 + e1, z2 = a * (w->z2 + h / L * w->z1) + e2;
    w->z1 = z1;
    w->z2 = z2;
}

static double dryden_output(const dmf_wind_field *w)
{
    if (!w->transverse) return w->sigma * w->z1;
    return w->sigma * sqrt(w->L) * (sqrt(3) * w->z1 + (1 - sqrt(3)) * w->z2);
}

int dmf_wind_reserve(dmf_wind_field *w, double xi_max, char *err, size_t errlen)
{
    if (w->model != DMF_GUST_DRYDEN) return 0;
    double want = ceil((xi_max - w->xi_start) / w->dx) + 2;
    if (!(want <= DRYDEN_MAX_POINTS)) {
        snprintf(err, errlen, "gust.model dryden: %.3g m of turbulence at gust.L / %d would take %.3g "
                 "points, more than %d: a larger gust.L or a shorter flight", xi_max - w->xi_start,
                 DRYDEN_PER_L, want, DRYDEN_MAX_POINTS);
        return -1;
    }
    size_t need = (size_t)want;
    if (need <= w->nvalues) return 0;
    if (need > w->cap) {
        size_t cap = w->cap ? w->cap : 1024;
        while (cap < need) cap *= 2;
        double *v = realloc(w->values, cap * sizeof *v);
        if (!v) {
            snprintf(err, errlen, "gust.model dryden: out of memory for %zu points", need);
            return -1;
        }
        w->values = v;
        w->cap = cap;
    }
    for (size_t k = w->nvalues; k < need; k++) {
        dryden_next(w, k == 0);
        w->values[k] = dryden_output(w);
    }
    w->nvalues = need;
    return 0;
}

int dmf_wind_init(dmf_wind_field *w, const dmf_case *c, char *err, size_t errlen)
{
    memset(w, 0, sizeof *w);
    const dmf_gust_config *g = &c->gust;
    w->model = g->model;
    if (g->model == DMF_GUST_NONE) return 0;
    vec3 v0 = v3(c->uI, c->vI, c->wI);
    w->speed0 = v3_norm(v0);
    if (!(w->speed0 > 0)) {
        snprintf(err, errlen, "gust.model %s: the initial velocity is zero, so the gust has no track "
                 "to lie along (set init.uI, init.vI or init.wI)", dmf_gust_model_names[g->model]);
        return -1;
    }
    w->r0 = v3(c->x, c->y, c->z);
    w->e_track = v3_scale(v0, 1 / w->speed0);
    vec3 side = v3_cross(w->e_track, v3(0, 0, 1));
    double ns = v3_norm(side);
    side = ns > 1e-9 ? v3_scale(side, 1 / ns) : v3(0, -1, 0);
    w->e_wind = g->dir == DMF_GUST_VERTICAL ? v3(0, 0, 1) : g->dir == DMF_GUST_LATERAL ? side
                : v3_scale(w->e_track, -1);
    w->w0 = g->w0;
    w->length = g->length;
    w->xi_front = w->speed0 * g->start;
    if (g->model == DMF_GUST_TABLE) {
        if (dmf_gust_table_parse(g->table, w->d, w->v, &w->n, err, errlen) != 0) return -1;
        if (w->n == 0) {
            snprintf(err, errlen, "gust.model table: gust.table is off; `input gust table FILE` reads one");
            return -1;
        }
    }
    if (g->model == DMF_GUST_DRYDEN) {
        w->sigma = g->sigma;
        w->L = g->L;
        w->dx = g->L / DRYDEN_PER_L;
        w->transverse = g->dir != DMF_GUST_HEAD;
        w->xi_start = -2 * g->L; /* some record behind the start too */
        gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
        if (!r) {
            snprintf(err, errlen, "gust.model dryden: out of memory");
            return -1;
        }
        gsl_rng_set(r, (unsigned long)g->seed);
        w->rng = r;
        if (dmf_wind_reserve(w, 10 * g->L, err, errlen) != 0) {
            dmf_wind_free(w);
            return -1;
        }
    }
    return 0;
}

void dmf_wind_free(dmf_wind_field *w)
{
    if (w->rng) gsl_rng_free(w->rng);
    free(w->values);
    w->rng = NULL;
    w->values = NULL;
    w->nvalues = w->cap = 0;
}
