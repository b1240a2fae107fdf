/* rolledwake.h - a vortex lattice like the drone's free wake, for the
 * tree code's test (test_uvlm_tree.c) and benchmark (bench_freewake.c). */
#ifndef DMF_ROLLEDWAKE_H
#define DMF_ROLLEDWAKE_H

#include <math.h>
#include <string.h>
#include "dmf/uvlm.h"

#define MAXP 4096

typedef struct {
    double x[MAXP], y[MAXP], z[MAXP], gs[MAXP], gc[MAXP], l2s[MAXP], l2c[MAXP];
    dmf_uvlm_lattice L;
    int npts;         /* evaluation points (px, py, pz) */
    double px[MAXP], py[MAXP], pz[MAXP];
} lattice;

/* Spanwise and chordwise strengths of rings circ (nrows - 1 rows of
 * ncols - 1), and the squared lengths. */
static inline void strengths(lattice *T, const double *circ, int nrows, int ncols, double core)
{
    const int ny = ncols - 1, np = nrows * ncols;
    for (int r = 0; r < nrows; r++)
        for (int j = 0; j < ncols; j++) {
            int q = r * ncols + j;
            double cur = r < nrows - 1 && j < ny ? circ[r * ny + j] : 0;
            double bef = r > 0 && j < ny ? circ[(r - 1) * ny + j] : 0;
            T->gs[q] = j < ny ? cur - bef : 0;
            double left = r < nrows - 1 && j > 0 ? circ[r * ny + j - 1] : 0;
            T->gc[q] = r < nrows - 1 ? left - cur : 0;
        }
    for (int q = 0; q < np; q++) {
        int a = q + 1 < np ? q + 1 : q, b = q + ncols < np ? q + ncols : q;
        T->l2s[q] = pow(T->x[a] - T->x[q], 2) + pow(T->y[a] - T->y[q], 2) + pow(T->z[a] - T->z[q], 2);
        T->l2c[q] = pow(T->x[b] - T->x[q], 2) + pow(T->y[b] - T->y[q], 2) + pow(T->z[b] - T->z[q], 2);
    }
    T->L = (dmf_uvlm_lattice){T->x, T->y, T->z, T->gs, T->gc, T->l2s, T->l2c, nrows, ncols,
                              core * core, 0, NULL};
}

/* The drone's wing (b 3.28 m, c 0.2 m, 4 x 20) and a 62-row wake at
 * U dt = 0.013 m, heaving (0.05 m, wavelength 0.4 m) and rolled up about
 * two tip vortices (up to 6 rad at the wake's end), elliptic loading that
 * varies along the wake, and the far row 100 m downstream.  Evaluation
 * points: the wake's points, as the free wake needs. */
static inline void rolled_wake(lattice *T)
{
    const int ny = 20, nx = 4, rows = 62, ncols = ny + 1, nrows = nx + rows + 2;
    const double b = 3.28, c = 0.2, step = 0.013, core = 0.1 * c / nx;
    static double circ[MAXP];
    for (int r = 0; r < nrows; r++) {
        int wr = r - nx;              /* wake point row, 0 on the shedding line */
        double xr = r < nx ? -0.25 * c + (r + 0.25) * c / nx : 0.75 * c + 0.0033 + wr * step;
        if (r == nrows - 1) xr = 0.75 * c + 100;
        double dist = r < nx ? 0 : xr - 0.75 * c;
        double heave = r < nx ? 0 : 0.05 * sin(2 * M_PI * dist / 0.4);
        double turn = r < nx || r == nrows - 1 ? 0 : 6 * fmin(dist, 0.8) / 0.8;
        for (int j = 0; j < ncols; j++) {
            double y = -0.5 * b + j * b / ny, z = heave;
            double yc = (y < 0 ? -1 : 1) * 0.42 * b, zc = heave - 0.02;
            double wgt = exp(-pow((fabs(y) - 0.5 * b) / (0.12 * b), 2));
            double ang = turn * wgt, dy = y - yc, dz = z - zc;
            int q = r * ncols + j;
            T->x[q] = xr;
            T->y[q] = yc + cos(ang) * dy - sin(ang) * dz;
            T->z[q] = zc + sin(ang) * dy + cos(ang) * dz;
        }
        if (r < nrows - 1)
            for (int j = 0; j < ny; j++) {
                double eta = (j + 0.5) / ny * 2 - 1;
                double phase = r < nx ? 0 : 2 * M_PI * (xr - 0.75 * c) / 0.4;
                double chord = r < nx ? (r + 1.0) / nx : 1;
                circ[r * ny + j] = 1.2 * sqrt(1 - eta * eta) * chord * (1 + 0.3 * sin(phase));
            }
    }
    strengths(T, circ, nrows, ncols, core);
    T->npts = (rows + 1) * ncols;
    memcpy(T->px, T->x + nx * ncols, T->npts * sizeof(double));
    memcpy(T->py, T->y + nx * ncols, T->npts * sizeof(double));
    memcpy(T->pz, T->z + nx * ncols, T->npts * sizeof(double));
}

/* max |(u, v, w) - (u0, v0, w0)| / rms |(u0, v0, w0)| over n points. */
static inline double max_error(int n, const double *u0, const double *v0, const double *w0,
                               const double *u, const double *v, const double *w)
{
    double emax = 0, rms = 0;
    for (int i = 0; i < n; i++) {
        double e = sqrt(pow(u[i] - u0[i], 2) + pow(v[i] - v0[i], 2) + pow(w[i] - w0[i], 2));
        if (e > emax) emax = e;
        rms += u0[i] * u0[i] + v0[i] * v0[i] + w0[i] * w0[i];
    }
    return emax / sqrt(rms / n);
}

#endif
