/* uvlm_kernel.c - the Biot-Savart kernel of the vortex-lattice solver.
 *
 * Velocity of a straight vortex segment A->B of strength G at P, with
 * r1 = P - A, r2 = P - B, ia = 1/|r1|, ib = 1/|r2| (Katz & Plotkin eq.
 * 10.115 rewritten so that the norms come from the points):
 *     v = G/(4 pi) (r1 x r2) (ia + ib) ia ib / (1 + (r1 . r2) ia ib).
 * The per-point part (r and 1/|r|) is computed once per lattice point and
 * evaluation point, then every segment - each shared ring side once, with
 * the net strength of the two rings that share it - is a few multiply-adds
 * and one division.  The lattice is row-major structure-of-arrays, so the
 * spanwise segments pair point q with q+1 and the chordwise ones q with
 * q+ncols: unit-stride loops that the compiler vectorizes (omp simd with a
 * sum reduction; the partial sums are combined in a fixed order, so the
 * result does not depend on the thread that computes a point).
 *
 * The library is built with the project's generic flags, so the loop body is
 * compiled three times (AVX-512, AVX2+FMA, baseline) and one is chosen once
 * from the CPU's features. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <omp.h>
#include "dmf/uvlm.h"


typedef void (*point_fn)(const dmf_uvlm_lattice *, double, double, double, double *, size_t,
                         double *, double *, double *);

struct dmf_uvlm_work {
    int nthreads, maxpts;
    int active;    /* threads used, 1..nthreads */
    size_t stride; /* doubles per thread, multiple of 8 */
    double *buf;   /* 64-byte aligned */
    point_fn plain, cored;
};

#define EPS2 1e-24   /* m^2, keeps 1/|r| finite at a lattice point */
#define TDELTA 1e-12 /* keeps 1 + cos(r1, r2) > 0 on a segment */
#define INV4PI 0.07957747154594767

/* 1/sqrt(r2) for r2 > 0 without a library call (sqrt() may set errno in C,
 * which keeps compilers from vectorizing it): the classic bit-level first
 * guess (relative error < 3.5 %), then four Newton steps (error ~ 1.5 e^2
 * each: 3.5e-2, 1.8e-3, 5e-6, 4e-11, below 1e-16).  Deterministic. */
static inline __attribute__((always_inline)) double rsqrt_newton(double r2, const int use_fma)
{
    union { double d; uint64_t u; } b = {r2}; /* type punning through a union (C11 6.5.2.3) */
    b.u = UINT64_C(0x5fe6eb50c7b537a9) - (b.u >> 1);
    double y = b.d;
    const double h = 0.5 * r2;
#define RSQ_STEP y = use_fma ? y * fma(-h, y * y, 1.5) : y * (1.5 - h * (y * y))
    RSQ_STEP; RSQ_STEP; RSQ_STEP; RSQ_STEP;
#undef RSQ_STEP
    return y;
}

static inline __attribute__((always_inline)) void
point_body(const dmf_uvlm_lattice *L, double px, double py, double pz, double *restrict ws,
           size_t stride, double *ou, double *ov, double *ow, const int use_fma, const int cored)
{
    const int np = L->nrows * L->ncols, nc = L->ncols;
    double *restrict dx = __builtin_assume_aligned(ws, 64);
    double *restrict dy = __builtin_assume_aligned(ws + stride, 64);
    double *restrict dz = __builtin_assume_aligned(ws + 2 * stride, 64);
    double *restrict ir = __builtin_assume_aligned(ws + 3 * stride, 64);
    const double *restrict x = L->x, *restrict y = L->y, *restrict z = L->z;
    const double *restrict gs = L->gs, *restrict gc = L->gc;
    const double *restrict l2s = L->l2s, *restrict l2c = L->l2c;
    const double core2 = L->core2;
#define MADD(a, b, c) (use_fma ? fma((a), (b), (c)) : (a) * (b) + (c))
#define MSUB(a, b, c) (use_fma ? fma((a), (b), -(c)) : (a) * (b) - (c))
#pragma omp simd
    for (int q = 0; q < np; q++) {
        double ax = px - x[q], ay = py - y[q], az = pz - z[q];
        double r2 = MADD(ax, ax, MADD(ay, ay, MADD(az, az, EPS2)));
        dx[q] = ax;
        dy[q] = ay;
        dz[q] = az;
        ir[q] = rsqrt_newton(r2, use_fma);
    }
    /* one segment A = point a, B = point b, strength g */
#define SEG(a, b, g, l2)                                                          \
    do {                                                                          \
        double cx = MSUB(dy[a], dz[b], dz[a] * dy[b]);                            \
        double cy = MSUB(dz[a], dx[b], dx[a] * dz[b]);                            \
        double cz = MSUB(dx[a], dy[b], dy[a] * dx[b]);                            \
        double dot = MADD(dx[a], dx[b], MADD(dy[a], dy[b], dz[a] * dz[b]));       \
        double iab = ir[a] * ir[b];                                               \
        double t = MADD(dot, iab, 1.0 + TDELTA);                                  \
        double num = (g) * (ir[a] + ir[b]) * iab;                                 \
        double k;                                                                 \
        if (cored) {                                                              \
            double c2 = MADD(cx, cx, MADD(cy, cy, cz * cz));                      \
            k = num * c2 / (t * MADD(core2, (l2), c2));                           \
        } else {                                                                  \
            k = num / t;                                                          \
        }                                                                         \
        u = MADD(k, cx, u);                                                       \
        v = MADD(k, cy, v);                                                       \
        w = MADD(k, cz, w);                                                       \
    } while (0)
    double u = 0, v = 0, w = 0;
#pragma omp simd reduction(+ : u, v, w)
    for (int q = 0; q < np - nc; q++) {
        SEG(q, q + 1, gs[q], cored ? l2s[q] : 0.0);
        SEG(q, q + nc, gc[q], cored ? l2c[q] : 0.0);
    }
#pragma omp simd reduction(+ : u, v, w)
    for (int q = (np - nc > 0 ? np - nc : 0); q < np - 1; q++)
        SEG(q, q + 1, gs[q], cored ? l2s[q] : 0.0);
#undef SEG
#undef MADD
#undef MSUB
    *ou = INV4PI * u;
    *ov = INV4PI * v;
    *ow = INV4PI * w;
}

#define DEFINE_POINT(name, attr, fmaflag)                                                     \
    attr static void name##_plain(const dmf_uvlm_lattice *L, double px, double py, double pz, \
                                  double *ws, size_t stride, double *u, double *v, double *w) \
    {                                                                                         \
        point_body(L, px, py, pz, ws, stride, u, v, w, fmaflag, 0);                           \
    }                                                                                         \
    attr static void name##_cored(const dmf_uvlm_lattice *L, double px, double py, double pz, \
                                  double *ws, size_t stride, double *u, double *v, double *w) \
    {                                                                                         \
        point_body(L, px, py, pz, ws, stride, u, v, w, fmaflag, 1);                           \
    }

#if defined(__x86_64__)
#define X86_DISPATCH 1
DEFINE_POINT(pt_avx512, __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma"))), 1)
DEFINE_POINT(pt_avx2, __attribute__((target("avx2,fma"))), 1)
#endif
DEFINE_POINT(pt_base, , 0)

static point_fn pick(int cored, const char **isa)
{
#ifdef X86_DISPATCH
    __builtin_cpu_init();
    if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
        __builtin_cpu_supports("avx512vl")) {
        if (isa) *isa = "avx512+fma";
        return cored ? pt_avx512_cored : pt_avx512_plain;
    }
    if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
        if (isa) *isa = "avx2+fma";
        return cored ? pt_avx2_cored : pt_avx2_plain;
    }
#endif
    if (isa) *isa = "baseline";
    return cored ? pt_base_cored : pt_base_plain;
}

const char *dmf_uvlm_kernel_isa(void)
{
    const char *isa = "baseline";
    pick(0, &isa);
    return isa;
}

dmf_uvlm_work *dmf_uvlm_work_new(int nthreads, int maxpts)
{
    if (nthreads < 1) nthreads = 1;
    if (maxpts < 1) maxpts = 1;
    dmf_uvlm_work *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->nthreads = w->active = nthreads;
    w->maxpts = maxpts;
    w->plain = pick(0, NULL);
    w->cored = pick(1, NULL);
    w->stride = ((size_t)maxpts + 7) / 8 * 8;
    size_t bytes = (size_t)nthreads * 4 * w->stride * sizeof(double);
    w->buf = aligned_alloc(64, (bytes + 63) / 64 * 64);
    if (!w->buf) { free(w); return NULL; }
    memset(w->buf, 0, bytes);
    return w;
}

void dmf_uvlm_work_set_threads(dmf_uvlm_work *w, int nthreads)
{
    w->active = nthreads < 1 ? 1 : nthreads > w->nthreads ? w->nthreads : nthreads;
}

void dmf_uvlm_work_free(dmf_uvlm_work *w)
{
    if (!w) return;
    free(w->buf);
    free(w);
}

void dmf_uvlm_induce(dmf_uvlm_work *wk, const dmf_uvlm_lattice *lat, int npts, const double *px,
                     const double *py, const double *pz, double *u, double *v, double *wv)
{
    const int np = lat->nrows * lat->ncols;
    if (np < 2 || lat->nrows < 1 || np > wk->maxpts) {
        for (int i = 0; i < npts; i++) u[i] = v[i] = wv[i] = 0;
        return;
    }
    const point_fn fn = lat->core2 > 0 ? wk->cored : wk->plain;
    const size_t stride = wk->stride;
    double *const buf = wk->buf;
    /* Below ~30 k segment evaluations a fork/join costs more than it saves. */
    const int par = wk->active > 1 && (double)npts * np > 3e4;
#pragma omp parallel for schedule(static) num_threads(wk->active) if (par)
    for (int i = 0; i < npts; i++) {
        double *ws = buf + (size_t)omp_get_thread_num() * 4 * stride;
        fn(lat, px[i], py[i], pz[i], ws, stride, &u[i], &v[i], &wv[i]);
    }
}
