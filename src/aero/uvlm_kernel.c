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
 * from the CPU's features (one table, variants[]).
 *
 * uvlm.precision mixed: twice as many single-precision lanes per vector
 * instruction, and the kernel is bound by the vector instructions issued,
 * so the far part of a lattice in single precision costs about two thirds
 * of double's (see point_body_mixed for what keeps it accurate). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <omp.h>
#include "dmf/uvlm.h"


/* The velocity at one point of the segments of the first seg_rows point
 * rows (their spanwise segments and the chordwise ones to the next row;
 * seg_rows >= nrows: the whole lattice). */
typedef void (*point_fn)(const dmf_uvlm_lattice *, int seg_rows, double, double, double, double *,
                         size_t, double *, double *, double *);

/* The lattice's segments in single precision (mixed): each segment's vector
 * B - A and its strength, made at each call by each thread. */
typedef struct {
    float *sx, *sy, *sz, *gs; /* spanwise, q -> q+1 */
    float *cx, *cy, *cz, *gc; /* chordwise, q -> q+ncols */
} seg_single;
#define SEG_SINGLE_ARRAYS 8

typedef void (*point_fn_mixed)(const dmf_uvlm_lattice *, const seg_single *, double, double,
                               double, float *, size_t, double *, double *, double *);

struct dmf_uvlm_work {
    int nthreads, maxpts;
    int active;    /* threads used, 1..nthreads */
    size_t stride; /* doubles per thread, multiple of 8 */
    double *buf;   /* 64-byte aligned */
    point_fn plain, cored;
    point_fn_mixed plain_mixed;
    float *segbuf; /* the seg_single arrays, stride floats each, one set per thread */
    seg_single *seg; /* nthreads: each thread's own, made where it is read */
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
point_body(const dmf_uvlm_lattice *L, int seg_rows, double px, double py, double pz,
           double *restrict ws, size_t stride, double *ou, double *ov, double *ow, const int use_fma,
           const int cored)
{
    const int nc = L->ncols, whole = seg_rows >= L->nrows;
    const int np = whole ? L->nrows * nc : (seg_rows + 1) * nc; /* the points used */
    const int nboth = whole ? np - nc : seg_rows * nc; /* points starting both segments */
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
    for (int q = 0; q < nboth; q++) {
        SEG(q, q + 1, gs[q], cored ? l2s[q] : 0.0);
        SEG(q, q + nc, gc[q], cored ? l2c[q] : 0.0);
    }
#pragma omp simd reduction(+ : u, v, w)
    for (int q = (nboth > 0 ? nboth : 0); q < (whole ? np - 1 : 0); q++)
        SEG(q, q + 1, gs[q], cored ? l2s[q] : 0.0);
#undef SEG
#undef MADD
#undef MSUB
    *ou = INV4PI * u;
    *ov = INV4PI * v;
    *ow = INV4PI * w;
}

/* ---- mixed precision (uvlm.precision mixed) ----
 * The same sum with single-precision terms: r = P - X is formed in double
 * and rounded, so that a near point keeps its relative accuracy wherever
 * the lattice is; the cross product is L x r1 (= r1 x r2, L = B - A
 * rounded from double), which does not lose the digits that r1 x r2 loses
 * for a short segment far away; 1 + cos(r1, r2) has no cancellation but on
 * the segment itself, where it is held at TMIN_SINGLE.  Each block of
 * BLOCK_SINGLE segments is summed in single precision (a partial sum per
 * vector lane), the blocks in double. */
#define EPS2_SINGLE 1e-24f
#define TMIN_SINGLE 1e-6f
#define BLOCK_SINGLE 256
#define LANES 16 /* a 512-bit vector of floats */
#define NEAR_ROWS_DOUBLE 4

/* 1/sqrt(r2) in single precision: the bit-level guess, three Newton steps
 * (3.5e-2, 1.8e-3, 5e-6, 4e-11: below the float's 6e-8). */
static inline __attribute__((always_inline)) float rsqrt_newton_single(float r2, const int use_fma)
{
    union { float f; uint32_t u; } b = {r2};
    b.u = UINT32_C(0x5f3759df) - (b.u >> 1);
    float y = b.f;
    const float h = 0.5f * r2;
#define RSQ_STEP y = use_fma ? y * fmaf(-h, y * y, 1.5f) : y * (1.5f - h * (y * y))
    RSQ_STEP; RSQ_STEP; RSQ_STEP;
#undef RSQ_STEP
    return y;
}

static inline __attribute__((always_inline)) void
point_body_mixed(const dmf_uvlm_lattice *L, const seg_single *S, double px, double py, double pz,
                 float *restrict ws, size_t stride, double *ou, double *ov, double *ow,
                 const int use_fma)
{
    const int np = L->nrows * L->ncols, nc = L->ncols;
    float *restrict dx = __builtin_assume_aligned(ws, 64);
    float *restrict dy = __builtin_assume_aligned(ws + stride, 64);
    float *restrict dz = __builtin_assume_aligned(ws + 2 * stride, 64);
    float *restrict ir = __builtin_assume_aligned(ws + 3 * stride, 64);
    const double *restrict x = L->x, *restrict y = L->y, *restrict z = L->z;
    const float *restrict sx = S->sx, *restrict sy = S->sy, *restrict sz = S->sz;
    const float *restrict cx = S->cx, *restrict cy = S->cy, *restrict cz = S->cz;
    const float *restrict gs = S->gs, *restrict gc = S->gc;
#define MADDF(a, b, c) (use_fma ? fmaf((a), (b), (c)) : (a) * (b) + (c))
#define MSUBF(a, b, c) (use_fma ? fmaf((a), (b), -(c)) : (a) * (b) - (c))
#pragma omp simd
    for (int q = 0; q < np; q++) {
        dx[q] = (float)(px - x[q]);
        dy[q] = (float)(py - y[q]);
        dz[q] = (float)(pz - z[q]);
    }
#pragma omp simd
    for (int q = 0; q < np; q++) {
        float r2 = MADDF(dx[q], dx[q], MADDF(dy[q], dy[q], MADDF(dz[q], dz[q], EPS2_SINGLE)));
        ir[q] = rsqrt_newton_single(r2, use_fma);
    }
    /* segment a -> b with vector (lx, ly, lz), strength g */
#define SEGF(a, b, lx, ly, lz, g)                                             \
    do {                                                                          \
        float ex = MSUBF(ly, dz[a], lz * dy[a]);                                  \
        float ey = MSUBF(lz, dx[a], lx * dz[a]);                                  \
        float ez = MSUBF(lx, dy[a], ly * dx[a]);                                  \
        float dot = MADDF(dx[a], dx[b], MADDF(dy[a], dy[b], dz[a] * dz[b]));      \
        float iab = ir[a] * ir[b];                                                \
        float t = MADDF(dot, iab, 1.0f);                                          \
        t = t > TMIN_SINGLE ? t : TMIN_SINGLE;                                    \
        float k = (g) * (ir[a] + ir[b]) * iab / t;                                \
        u = MADDF(k, ex, u);                                                      \
        v = MADDF(k, ey, v);                                                      \
        w = MADDF(k, ez, w);                                                      \
    } while (0)
    double U = 0, V = 0, W = 0;
    for (int q0 = 0; q0 < np - nc; q0 += BLOCK_SINGLE) {
        const int q1 = q0 + BLOCK_SINGLE < np - nc ? q0 + BLOCK_SINGLE : np - nc;
        /* LANES partial sums, also where the compiler does not vectorize */
        float ul[LANES] = {0}, vl[LANES] = {0}, wl[LANES] = {0};
        int q = q0;
        for (; q + LANES <= q1; q += LANES) {
#pragma omp simd
            for (int l = 0; l < LANES; l++) {
                float u = ul[l], v = vl[l], w = wl[l];
                SEGF(q + l, q + l + 1, sx[q + l], sy[q + l], sz[q + l], gs[q + l]);
                SEGF(q + l, q + l + nc, cx[q + l], cy[q + l], cz[q + l], gc[q + l]);
                ul[l] = u; vl[l] = v; wl[l] = w;
            }
        }
        for (int l = 0; q < q1; q++, l++) {
            float u = ul[l], v = vl[l], w = wl[l];
            SEGF(q, q + 1, sx[q], sy[q], sz[q], gs[q]);
            SEGF(q, q + nc, cx[q], cy[q], cz[q], gc[q]);
            ul[l] = u; vl[l] = v; wl[l] = w;
        }
        for (int l = 0; l < LANES; l++) { U += ul[l]; V += vl[l]; W += wl[l]; }
    }
    {
        float u = 0, v = 0, w = 0;
#pragma omp simd reduction(+ : u, v, w)
        for (int q = (np - nc > 0 ? np - nc : 0); q < np - 1; q++)
            SEGF(q, q + 1, sx[q], sy[q], sz[q], gs[q]);
        U += u; V += v; W += w;
    }
#undef SEGF
#undef MADDF
#undef MSUBF
    *ou = INV4PI * U;
    *ov = INV4PI * V;
    *ow = INV4PI * W;
}

#define DEFINE_POINT(name, attr, fmaflag)                                                     \
    attr static void name##_plain(const dmf_uvlm_lattice *L, int rows, double px, double py,   \
                                  double pz, double *ws, size_t stride, double *u, double *v, \
                                  double *w)                                                  \
    {                                                                                         \
        point_body(L, rows, px, py, pz, ws, stride, u, v, w, fmaflag, 0);                     \
    }                                                                                         \
    attr static void name##_cored(const dmf_uvlm_lattice *L, int rows, double px, double py,   \
                                  double pz, double *ws, size_t stride, double *u, double *v, \
                                  double *w)                                                  \
    {                                                                                         \
        point_body(L, rows, px, py, pz, ws, stride, u, v, w, fmaflag, 1);                     \
    }                                                                                         \
    attr static void name##_plain_mixed(const dmf_uvlm_lattice *L, const seg_single *S,      \
                                        double px, double py, double pz, float *ws,           \
                                        size_t stride, double *u, double *v, double *w)       \
    {                                                                                         \
        point_body_mixed(L, S, px, py, pz, ws, stride, u, v, w, fmaflag);                     \
    }

#if defined(__x86_64__)
#define X86_DISPATCH 1
DEFINE_POINT(pt_avx512, __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma"))), 1)
DEFINE_POINT(pt_avx2, __attribute__((target("avx2,fma"))), 1)
#endif
DEFINE_POINT(pt_base, , 0)

/* The compiled variants, best first: the first the CPU runs is used. */
typedef struct {
    const char *isa;
    int (*supported)(void);
    point_fn plain, cored;
    point_fn_mixed plain_mixed;
} kernel_variant;

#ifdef X86_DISPATCH
static int has_avx512(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl");
}
static int has_avx2(void)
{
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}
#endif

#define VARIANT(isa, test, name) {isa, test, name##_plain, name##_cored, name##_plain_mixed}
static const kernel_variant variants[] = {
#ifdef X86_DISPATCH
    VARIANT("avx512+fma", has_avx512, pt_avx512),
    VARIANT("avx2+fma", has_avx2, pt_avx2),
#endif
    VARIANT("baseline", NULL, pt_base),
};
#undef VARIANT

static const kernel_variant *pick(void)
{
    const size_t n = sizeof variants / sizeof variants[0];
    for (size_t i = 0; i + 1 < n; i++)
        if (variants[i].supported()) return &variants[i];
    return &variants[n - 1];
}

const char *dmf_uvlm_kernel_isa(void) { return pick()->isa; }

dmf_uvlm_work *dmf_uvlm_work_new(int nthreads, int maxpts)
{
    if (nthreads < 1) nthreads = 1;
    if (maxpts < 1) maxpts = 1;
    dmf_uvlm_work *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->nthreads = w->active = nthreads;
    w->maxpts = maxpts;
    const kernel_variant *kv = pick();
    w->plain = kv->plain;
    w->cored = kv->cored;
    w->plain_mixed = kv->plain_mixed;
    w->stride = ((size_t)maxpts + 15) / 16 * 16;
    size_t bytes = (size_t)nthreads * 4 * w->stride * sizeof(double);
    size_t segbytes = (size_t)nthreads * SEG_SINGLE_ARRAYS * w->stride * sizeof(float);
    w->buf = aligned_alloc(64, (bytes + 63) / 64 * 64);
    w->segbuf = aligned_alloc(64, (segbytes + 63) / 64 * 64);
    w->seg = calloc((size_t)nthreads, sizeof *w->seg);
    if (!w->buf || !w->segbuf || !w->seg) { dmf_uvlm_work_free(w); return NULL; }
    memset(w->buf, 0, bytes);
    memset(w->segbuf, 0, segbytes);
    for (int t = 0; t < nthreads; t++) {
        seg_single *S = &w->seg[t];
        float **arrays[SEG_SINGLE_ARRAYS] = {&S->sx, &S->sy, &S->sz, &S->gs, &S->cx, &S->cy, &S->cz, &S->gc};
        for (int k = 0; k < SEG_SINGLE_ARRAYS; k++)
            *arrays[k] = w->segbuf + ((size_t)t * SEG_SINGLE_ARRAYS + k) * w->stride;
    }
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
    free(w->segbuf);
    free(w->seg);
    free(w);
}

/* The segments' vectors and strengths in single precision; the vectors
 * from the double-precision points, so that a short segment keeps its
 * direction. */
static void single_segments(const dmf_uvlm_lattice *L, seg_single *S)
{
    const int nc = L->ncols, np = L->nrows * nc;
#pragma omp simd
    for (int q = 0; q < np - 1; q++) {
        float ax = (float)(L->x[q + 1] - L->x[q]), ay = (float)(L->y[q + 1] - L->y[q]),
              az = (float)(L->z[q + 1] - L->z[q]);
        S->sx[q] = ax; S->sy[q] = ay; S->sz[q] = az;
        S->gs[q] = (float)L->gs[q];
    }
#pragma omp simd
    for (int q = 0; q < np - nc; q++) {
        float ax = (float)(L->x[q + nc] - L->x[q]), ay = (float)(L->y[q + nc] - L->y[q]),
              az = (float)(L->z[q + nc] - L->z[q]);
        S->cx[q] = ax; S->cy[q] = ay; S->cz[q] = az;
        S->gc[q] = (float)L->gc[q];
    }
}

void dmf_uvlm_induce(dmf_uvlm_work *wk, const dmf_uvlm_lattice *lat, int npts, const double *px,
                     const double *py, const double *pz, double *u, double *v, double *wv)
{
    const int np = lat->nrows * lat->ncols;
    if (np < 2 || lat->nrows < 1 || np > wk->maxpts) {
        for (int i = 0; i < npts; i++) u[i] = v[i] = wv[i] = 0;
        return;
    }
    const size_t stride = wk->stride;
    double *const buf = wk->buf;
    /* Below ~30 k segment evaluations a fork/join costs more than it saves.
     * The points are dealt out in chunks as threads finish, some eight per
     * thread (with a static half each, a core slowed by other work keeps
     * the other waiting). */
    const int par = wk->active > 1 && (double)npts * np > 3e4;
    const int chunk = npts / (8 * wk->active) > 1 ? npts / (8 * wk->active) : 1;
    const point_fn fn = lat->core2 > 0 ? wk->cored : wk->plain;
    /* mixed (the wing's solve; a cored lattice, the free wake's, is summed
     * in double): the first NEAR_ROWS_DOUBLE point rows' segments, the
     * largest terms at the collocation points, in double, the rest of the
     * lattice in single precision */
    const int near_rows = lat->mixed && lat->core2 == 0 ? NEAR_ROWS_DOUBLE : lat->nrows;
    dmf_uvlm_lattice far = *lat;
    const int with_far = lat->nrows > near_rows + 1;
    if (with_far) {
        const size_t o = (size_t)near_rows * lat->ncols;
        far.x += o; far.y += o; far.z += o; far.gs += o; far.gc += o;
        far.nrows -= near_rows;
    }
    /* Each thread makes its own single-precision segments: made by one
     * thread and read by the other, they would cross between the cores'
     * caches at every call (measured: 13 of the 53 us of the drone's call
     * on 2 threads). */
#pragma omp parallel num_threads(wk->active) if (par)
    {
        const int tid = omp_get_thread_num();
        double *ws = buf + (size_t)tid * 4 * stride;
        seg_single *seg = &wk->seg[tid];
        if (with_far) single_segments(&far, seg);
#pragma omp for schedule(dynamic, chunk)
        for (int i = 0; i < npts; i++) {
            fn(lat, with_far ? near_rows : lat->nrows, px[i], py[i], pz[i], ws, stride, &u[i], &v[i],
               &wv[i]);
            if (with_far) {
                double uf, vf, wf;
                wk->plain_mixed(&far, seg, px[i], py[i], pz[i], (float *)ws, 2 * stride, &uf, &vf, &wf);
                u[i] += uf; v[i] += vf; wv[i] += wf;
            }
        }
    }
}
