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
 * from the CPU's features (one table, variants[]); the AVX-512 variant is
 * written with intrinsics (point_body_avx512, block_mixed_avx512), for the
 * instructions the compiler does not choose.
 *
 * uvlm.precision mixed: twice as many single-precision lanes per vector
 * instruction, and the kernel is bound by the vector instructions issued,
 * so the far part of a lattice in single precision costs about 60 % of
 * double's (see "mixed precision" below for what keeps it accurate). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/uvlm.h"
#include "dmf/team.h"


/* The velocity at one point of the segments of the first seg_rows point
 * rows (their spanwise segments and the chordwise ones to the next row;
 * seg_rows >= nrows: the whole lattice). */
typedef void (*point_fn)(const dmf_uvlm_lattice *, int seg_rows, double, double, double, double *,
                         size_t, double *, double *, double *);

/* The lattice in single precision (mixed): each segment's vector B - A
 * times its strength, each point as a float and the float
 * of its remainder (x = xh + xl to ~1e-14 relative); each part of the far
 * lattice made by the thread that sums it and kept between calls
 * (dmf_uvlm_induce, make_part). */
typedef struct {
    float *sx, *sy, *sz, *gs; /* spanwise, q -> q+1 */
    float *cx, *cy, *cz, *gc; /* chordwise, q -> q+ncols */
    float *xh, *yh, *zh, *xl, *yl, *zl;
    float *l2s, *l2c; /* squared lengths, a cored lattice's (the free wake's) */
    float *ts;        /* a cored lattice's 1 + cos offset, spanwise: 1, 5 at a row's end (no segment) */
} seg_single;
#define SEG_SINGLE_ARRAYS 17
#define SEG_PLAIN_ARRAYS 12 /* the first 12 of seg_arrays: all a lattice without a core has */

/* S's arrays, those of a lattice without a core first. */
static void seg_arrays(seg_single *S, float **a[SEG_SINGLE_ARRAYS])
{
    float **all[SEG_SINGLE_ARRAYS] = {&S->xh, &S->yh, &S->zh, &S->xl, &S->yl, &S->zl,
                                      &S->sx, &S->sy, &S->sz, &S->cx, &S->cy, &S->cz,
                                      &S->gs, &S->gc, &S->l2s, &S->l2c, &S->ts};
    memcpy(a, all, sizeof all);
}

typedef void (*tile_fn_mixed)(const dmf_uvlm_lattice *, const seg_single *, int, int, int,
                              const double *, const double *, const double *, float *, size_t,
                              double *);
typedef void (*segments_fn)(const dmf_uvlm_lattice *, seg_single *);

struct dmf_uvlm_work {
    int nthreads, maxpts;
    int active;    /* threads used, 1..nthreads */
    size_t stride; /* doubles per thread, multiple of 8 */
    double *buf;   /* 64-byte aligned */
    point_fn plain, cored;
    tile_fn_mixed tile_mixed;
    segments_fn segments;
    float *segbuf; /* the seg_single arrays, stride floats each, one set per far part */
    seg_single *seg; /* FAR_PARTS: each part's, made by the thread that sums it */
    /* what each part's set holds: its rows' ids (the lattice's row_ids), 0
     * where not known (valid 0: nothing known) */
    struct part_cache { long *ids; int rows, ncols, cored, valid; } *cache;
    double *far_sums; /* FAR_PARTS x 3 x maxpts: each far part's sums at the points */
    dmf_team *team;   /* the calls' helper threads (dmf_uvlm_work_team) */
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
 * The same sum with single-precision terms: r = P - X is (Ph - Xh) + (Pl -
 * Xl), each coordinate split into a float and the float of its remainder
 * (the high parts of near points cancel exactly), so that a near point
 * keeps its relative accuracy wherever the lattice is; the cross product is L x r1 (= r1 x r2, L = B - A
 * rounded from double), which does not lose the digits that r1 x r2 loses
 * for a short segment far away; 1 + cos(r1, r2) has no cancellation but on
 * the segment itself, where it is held at TMIN_SINGLE.  Each block of
 * BLOCK_SINGLE segments is summed in single precision (a partial sum per
 * vector lane), the blocks in double, TILE_POINTS points a block. */
#define EPS2_SINGLE 1e-24f
/* A cored lattice's (the free wake's) points are its own: at a segment's
 * end B, r2 = 0 and r1 = B - A rounded otherwise than L, so L x r1 is a
 * rounding, not 0, and 1/|r2| = 1/sqrt(EPS2) multiplies it into a term of
 * the order of the strength (measured: 200 times the rms velocity with
 * 1e-24).  With 1e-16 m^2 that term is below 1e-7 of a segment's, and a
 * point 1 mm away keeps 1/|r| to 1e-10. */
#define EPS2_CORED_SINGLE 1e-16f
/* ... and where P is close to a segment's line between its ends (1 +
 * cos(r1, r2) small, the largest terms of a cored sum), 1 + cos is a
 * difference of nearly equal floats: such a pair, rare, is taken in
 * double (seg_cored_double). */
#define TCLOSE_SINGLE 0.1f
/* A cored segment's least G^2 l^2 (m^6/s^2) in single precision: its
 * factor's c2 and core^2 G^2 l^2 stay normal floats. */
#define GL2_MIN 1e-24

/* Segment a -> b of cored lattice L at P, in double (point_body's terms),
 * added to (u, v, w) without 1/(4 pi). */
static inline __attribute__((always_inline)) void
seg_cored_double(const dmf_uvlm_lattice *L, int a, int b, double g, double l2, double px, double py,
                 double pz, double *u, double *v, double *w)
{
    const double ax = px - L->x[a], ay = py - L->y[a], az = pz - L->z[a];
    const double bx = px - L->x[b], by = py - L->y[b], bz = pz - L->z[b];
    const double ia = 1 / sqrt(ax * ax + ay * ay + az * az + EPS2);
    const double ib = 1 / sqrt(bx * bx + by * by + bz * bz + EPS2);
    const double cx = ay * bz - az * by, cy = az * bx - ax * bz, cz = ax * by - ay * bx;
    const double iab = ia * ib, t = (ax * bx + ay * by + az * bz) * iab + 1.0 + TDELTA;
    const double c2 = cx * cx + cy * cy + cz * cz;
    const double k = g * (ia + ib) * iab * c2 / (t * (L->core2 * l2 + c2));
    *u += k * cx;
    *v += k * cy;
    *w += k * cz;
}
#define TMIN_SINGLE 1e-6f
/* Segments a block (in the L1 cache with its points' r, 1/|r|: ~40 KB)
 * and points that share it: each point's r of a block's next row is made
 * again by the next block, and each block ends in a double sum per point
 * (measured, one thread: 256 x 8 -> 512 x 16, the rolled wake 1.85 ->
 * 1.76 ms, the drone's collocation points 48.5 -> 46.5 us). */
#define BLOCK_SINGLE 512
#define LANES 16 /* a 512-bit vector of floats */
/* The spanwise segments of the first point rows (the shedding line and the
 * row after it) in double: lines across the span just behind the last
 * collocation points, 1 + cos small there, and the shedding line's term
 * cancels most of the wing's trailing segment.  All the other segments of
 * these rows in single precision: with the two rows all in double the
 * drone's step was 5 % slower for about the same kernel error (1.7e-7 to
 * 3.1e-7 of the rms against 2.2e-7 to 3.0e-7, circulations 0.9e-9 against
 * 2e-9 from double's); with the shedding line's segments alone, 7e-7. */
#define NEAR_SPANWISE_DOUBLE 2
#define TILE_POINTS 16
#define FAR_PARTS 2   /* the far lattice's parts: one per thread (see dmf_uvlm_induce) */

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

/* The far lattice's segments that start at points q0..q1-1 (spanwise and
 * chordwise; spanwise_only: the last row's) at the points (PX, PY, PZ)[0..n-1],
 * the block's sum added to that point's U (x, y, z) in double.  A block's points
 * and segments stay in the L1 cache while all n points use them (3 %
 * faster, measured, than point by point over the whole lattice). */
static inline __attribute__((always_inline)) void
block_mixed(const dmf_uvlm_lattice *L, const seg_single *S, int q0, int q1, int spanwise_only,
            int n, const double *PX, const double *PY, const double *PZ, float *restrict ws, size_t stride,
            double *U, const int use_fma, const int cored)
{
    const int np = L->nrows * L->ncols, nc = L->ncols;
    const int qe = spanwise_only ? q1 + 1 : (q1 + nc < np ? q1 + nc : np); /* points read */
    float *restrict dx = __builtin_assume_aligned(ws, 64);
    float *restrict dy = __builtin_assume_aligned(ws + stride, 64);
    float *restrict dz = __builtin_assume_aligned(ws + 2 * stride, 64);
    float *restrict ir = __builtin_assume_aligned(ws + 3 * stride, 64);
    const float *restrict xh = S->xh + q0, *restrict yh = S->yh + q0, *restrict zh = S->zh + q0;
    const float *restrict xl = S->xl + q0, *restrict yl = S->yl + q0, *restrict zl = S->zl + q0;
    const float *restrict sx = S->sx + q0, *restrict sy = S->sy + q0, *restrict sz = S->sz + q0;
    const float *restrict cx = S->cx + q0, *restrict cy = S->cy + q0, *restrict cz = S->cz + q0;
    const float *restrict gs = S->gs + q0, *restrict gc = S->gc + q0;
    const float *restrict l2s = cored ? S->l2s + q0 : NULL, *restrict l2c = cored ? S->l2c + q0 : NULL;
    const float core2 = (float)L->core2, eps2 = cored ? EPS2_CORED_SINGLE : EPS2_SINGLE;
    const int nq = q1 - q0, nr = qe - q0;
    unsigned char close_s[BLOCK_SINGLE], close_c[BLOCK_SINGLE]; /* cored: the pairs in double */
    /* the close pairs of point i (and chordwise ones unless the last row's) */
#define CLOSE_PAIRS(chordwise)                                                                    \
    for (int qq = 0; cored && qq < nq; qq++) {                                                    \
        const int qa = q0 + qq;                                                                   \
        if (close_s[qq])                                                                          \
            seg_cored_double(L, qa, qa + 1, L->gs[qa], L->l2s[qa], PX[i], PY[i], PZ[i], &U[3 * i],  \
                             &U[3 * i + 1], &U[3 * i + 2]);                                       \
        if ((chordwise) && close_c[qq])                                                           \
            seg_cored_double(L, qa, qa + nc, L->gc[qa], L->l2c[qa], PX[i], PY[i], PZ[i], &U[3 * i], \
                             &U[3 * i + 1], &U[3 * i + 2]);                                       \
    }
#define MADDF(a, b, c) (use_fma ? fmaf((a), (b), (c)) : (a) * (b) + (c))
#define MSUBF(a, b, c) (use_fma ? fmaf((a), (b), -(c)) : (a) * (b) - (c))
    /* segment a -> b with vector (lx, ly, lz) times its strength; g the
     * strength (0: no segment, never a close pair) */
#define SEGF(a, b, lx, ly, lz, g, l2, CLOSE)                                   \
    do {                                                                          \
        float ex = MSUBF(ly, dz[a], lz * dy[a]);                                  \
        float ey = MSUBF(lz, dx[a], lx * dz[a]);                                  \
        float ez = MSUBF(lx, dy[a], ly * dx[a]);                                  \
        float dot = MADDF(dx[a], dx[b], MADDF(dy[a], dy[b], dz[a] * dz[b]));      \
        float iab = ir[a] * ir[b];                                                \
        float t0 = MADDF(dot, iab, 1.0f);                                         \
        float t = t0 > TMIN_SINGLE ? t0 : TMIN_SINGLE;                            \
        float k = (ir[a] + ir[b]) * iab / t; /* (l carries g) */                  \
        if (cored) { /* close pairs: in double after the loop */                 \
            float c2 = MADDF(ex, ex, MADDF(ey, ey, ez * ez));                     \
            int cl = (g) != 0 && t0 < TCLOSE_SINGLE;                              \
            k = cl ? 0.0f : k * c2 / MADDF(core2, (l2), c2);                      \
            CLOSE[a] = (unsigned char)cl;                                         \
        }                                                                         \
        u = MADDF(k, ex, u);                                                      \
        v = MADDF(k, ey, v);                                                      \
        w = MADDF(k, ez, w);                                                      \
    } while (0)
    for (int i = 0; i < n; i++) {
        const float pxh = (float)PX[i], pyh = (float)PY[i], pzh = (float)PZ[i];
        const float pxl = (float)(PX[i] - pxh), pyl = (float)(PY[i] - pyh), pzl = (float)(PZ[i] - pzh);
#pragma omp simd
        for (int q = 0; q < nr; q++) {
            dx[q] = (pxh - xh[q]) + (pxl - xl[q]);
            dy[q] = (pyh - yh[q]) + (pyl - yl[q]);
            dz[q] = (pzh - zh[q]) + (pzl - zl[q]);
        }
#pragma omp simd
        for (int q = 0; q < nr; q++) {
            float r2 = MADDF(dx[q], dx[q], MADDF(dy[q], dy[q], MADDF(dz[q], dz[q], eps2)));
            ir[q] = rsqrt_newton_single(r2, use_fma);
        }
        if (spanwise_only) { /* the last row: one partial sum */
            float u = 0, v = 0, w = 0;
#pragma omp simd reduction(+ : u, v, w)
            for (int q = 0; q < nq; q++) SEGF(q, q + 1, sx[q], sy[q], sz[q], cored ? gs[q] : 1.0f, cored ? l2s[q] : 1.0f, close_s);
            U[3 * i] += u; U[3 * i + 1] += v; U[3 * i + 2] += w;
            CLOSE_PAIRS(0);
            continue;
        }
        /* LANES partial sums, also where the compiler does not vectorize */
        float ul[LANES] = {0}, vl[LANES] = {0}, wl[LANES] = {0};
        int q = 0;
        for (; q + LANES <= nq; q += LANES) {
#pragma omp simd
            for (int l = 0; l < LANES; l++) {
                float u = ul[l], v = vl[l], w = wl[l];
                SEGF(q + l, q + l + 1, sx[q + l], sy[q + l], sz[q + l], cored ? gs[q + l] : 1.0f, cored ? l2s[q + l] : 1.0f, close_s);
                SEGF(q + l, q + l + nc, cx[q + l], cy[q + l], cz[q + l], cored ? gc[q + l] : 1.0f, cored ? l2c[q + l] : 1.0f, close_c);
                ul[l] = u; vl[l] = v; wl[l] = w;
            }
        }
        for (int l = 0; q < nq; q++, l++) {
            float u = ul[l], v = vl[l], w = wl[l];
            SEGF(q, q + 1, sx[q], sy[q], sz[q], cored ? gs[q] : 1.0f, cored ? l2s[q] : 1.0f, close_s);
            SEGF(q, q + nc, cx[q], cy[q], cz[q], cored ? gc[q] : 1.0f, cored ? l2c[q] : 1.0f, close_c);
            ul[l] = u; vl[l] = v; wl[l] = w;
        }
        double bu = 0, bv = 0, bw = 0;
        for (int l = 0; l < LANES; l++) { bu += ul[l]; bv += vl[l]; bw += wl[l]; }
        U[3 * i] += bu; U[3 * i + 1] += bv; U[3 * i + 2] += bw;
        CLOSE_PAIRS(1);
    }
#undef CLOSE_PAIRS
#undef SEGF
#undef MADDF
#undef MSUBF
}

#if defined(__x86_64__)
#define X86_DISPATCH 1
#include <immintrin.h>
#define AVX512_TARGET __attribute__((target("avx512f,avx512dq,avx512vl,avx2,fma")))
#define MASKED(p) _mm512_maskz_loadu_ps(m, p) /* lanes past the mask read as 0 */
/* p[0..15] for an aligned p - 1, from two aligned loads: an unaligned 512-bit
 * load spans two cache lines (measured: 3 % of the kernel) */
#define SHIFTED(p)                                                                            \
    _mm512_castsi512_ps(_mm512_alignr_epi32(_mm512_castps_si512(_mm512_load_ps((p) + 15)),      \
                                            _mm512_castps_si512(_mm512_load_ps((p) - 1)), 1))

/* block_mixed in AVX-512 intrinsics, for the instructions the compiler does
 * not choose: the hardware's 14-bit 1/sqrt with one Newton step (error
 * ~1e-8, below the float's 6e-8) instead of the bit-level guess and three,
 * one max for the clamp, masked loads for the last lanes.  The same sums
 * per lane as block_mixed; the results differ from it in the last bits. */
AVX512_TARGET static inline __attribute__((always_inline)) void
block_mixed_avx512(const dmf_uvlm_lattice *L, const seg_single *S, int q0, int q1, int spanwise_only,
                   int n, const double *PX, const double *PY, const double *PZ, float *restrict ws,
                   size_t stride, double *UL, const int cored)
{
    const int np = L->nrows * L->ncols, nc = L->ncols;
    const int qe = spanwise_only ? q1 + 1 : (q1 + nc < np ? q1 + nc : np);
    float *restrict dx = __builtin_assume_aligned(ws, 64);
    float *restrict dy = __builtin_assume_aligned(ws + stride, 64);
    float *restrict dz = __builtin_assume_aligned(ws + 2 * stride, 64);
    float *restrict ir = __builtin_assume_aligned(ws + 3 * stride, 64);
    const float *xh = S->xh + q0, *yh = S->yh + q0, *zh = S->zh + q0;
    const float *xl = S->xl + q0, *yl = S->yl + q0, *zl = S->zl + q0;
    const float *sx = S->sx + q0, *sy = S->sy + q0, *sz = S->sz + q0, *gs = S->gs + q0;
    const float *cx = S->cx + q0, *cy = S->cy + q0, *cz = S->cz + q0, *gc = S->gc + q0;
    const float *l2s = cored ? S->l2s + q0 : NULL, *l2c = cored ? S->l2c + q0 : NULL;
    const float *ts = cored ? S->ts + q0 : NULL;
    const __m512 core2 = _mm512_set1_ps((float)L->core2);
    const int nq = q1 - q0, nr = qe - q0;
    const __m512 one = _mm512_set1_ps(1.0f), half = _mm512_set1_ps(0.5f),
                 three_halves = _mm512_set1_ps(1.5f), tmin = _mm512_set1_ps(TMIN_SINGLE),
                 eps2 = _mm512_set1_ps(cored ? EPS2_CORED_SINGLE : EPS2_SINGLE),
                 tclose = _mm512_set1_ps(TCLOSE_SINGLE), zero = _mm512_setzero_ps();
    for (int i = 0; i < n; i++) {
        const float pxh = (float)PX[i], pyh = (float)PY[i], pzh = (float)PZ[i];
        const __m512 Pxh = _mm512_set1_ps(pxh), Pyh = _mm512_set1_ps(pyh), Pzh = _mm512_set1_ps(pzh);
        const __m512 Pxl = _mm512_set1_ps((float)(PX[i] - pxh)), Pyl = _mm512_set1_ps((float)(PY[i] - pyh)),
                     Pzl = _mm512_set1_ps((float)(PZ[i] - pzh));
        /* full vectors, then the last lanes masked (a masked load is an
         * instruction of its own: a full one folds into the arithmetic) */
#define PREP(LD)                                                                                  \
    do {                                                                                          \
        const __m512 ax = _mm512_add_ps(_mm512_sub_ps(Pxh, LD(xh + q)), _mm512_sub_ps(Pxl, LD(xl + q))); \
        const __m512 ay = _mm512_add_ps(_mm512_sub_ps(Pyh, LD(yh + q)), _mm512_sub_ps(Pyl, LD(yl + q))); \
        const __m512 az = _mm512_add_ps(_mm512_sub_ps(Pzh, LD(zh + q)), _mm512_sub_ps(Pzl, LD(zl + q))); \
        const __m512 r2 = _mm512_fmadd_ps(ax, ax, _mm512_fmadd_ps(ay, ay, _mm512_fmadd_ps(az, az, eps2))); \
        __m512 g = _mm512_rsqrt14_ps(r2);                                                         \
        /* g (1.5 - r2 g^2 / 2) */                                                                \
        g = _mm512_mul_ps(g, _mm512_fnmadd_ps(_mm512_mul_ps(half, r2), _mm512_mul_ps(g, g), three_halves)); \
        _mm512_store_ps(dx + q, ax);                                                              \
        _mm512_store_ps(dy + q, ay);                                                              \
        _mm512_store_ps(dz + q, az);                                                              \
        _mm512_store_ps(ir + q, g);                                                               \
    } while (0)
        int q = 0;
        for (; q + LANES <= nr; q += LANES) PREP(_mm512_loadu_ps);
        if (q < nr) {
            const __mmask16 m = (__mmask16)((1u << (nr - q)) - 1);
            PREP(MASKED);
        }
#undef PREP
        /* segment from the points at a to those at b (loaded by LDB), vector l
         * times its strength, ll its squared length times the strength's
         * square; 1 + cos offset by tt - 1 (t0), held by HOLD: its term k */
#define SEG_TERM(LD, LDB, a, b, lx, ly, lz, ll, tt, HOLD)                                         \
    const __m512 xa = LD(dx + (a)), ya = LD(dy + (a)), za = LD(dz + (a)), ia = LD(ir + (a));       \
    const __m512 xb = LDB(dx + (b)), yb = LDB(dy + (b)), zb = LDB(dz + (b)), ib = LDB(ir + (b));   \
    const __m512 ex = _mm512_fmsub_ps(ly, za, _mm512_mul_ps(lz, ya));                             \
    const __m512 ey = _mm512_fmsub_ps(lz, xa, _mm512_mul_ps(lx, za));                             \
    const __m512 ez = _mm512_fmsub_ps(lx, ya, _mm512_mul_ps(ly, xa));                             \
    const __m512 dot = _mm512_fmadd_ps(xa, xb, _mm512_fmadd_ps(ya, yb, _mm512_mul_ps(za, zb)));   \
    const __m512 iab = _mm512_mul_ps(ia, ib);                                                     \
    const __m512 t0 = _mm512_fmadd_ps(dot, iab, tt);                                              \
    const __m512 t = HOLD(t0);                                                                    \
    const __m512 num = _mm512_mul_ps(_mm512_add_ps(ia, ib), iab);                                 \
    /* the core's factor c2 / (core^2 l^2 + c2) */                                                \
    const __m512 c2 = _mm512_fmadd_ps(ex, ex, _mm512_fmadd_ps(ey, ey, _mm512_mul_ps(ez, ez)));    \
    __m512 k = _mm512_div_ps(_mm512_mul_ps(num, c2), _mm512_mul_ps(t, _mm512_fmadd_ps(core2, ll, c2)))
#define SEG_ADD()                                                                                 \
    do {                                                                                          \
        u = _mm512_fmadd_ps(k, ex, u);                                                            \
        v = _mm512_fmadd_ps(k, ey, v);                                                            \
        w = _mm512_fmadd_ps(k, ez, w);                                                            \
    } while (0)
#define HELD(t0) _mm512_max_ps((t0), tmin)
#define AS_IS(t0) (t0)
        /* ... the pairs close to its line between its ends (strength gg:
         * 0 is no segment) marked in CLOSE and left out */
#define SEGV(LD, LDB, a, b, lx, ly, lz, gg, ll, CLOSE, VALID)                                     \
    do {                                                                                          \
        SEG_TERM(LD, LDB, a, b, lx, ly, lz, ll, one, HELD);                                       \
        /* (a row's last point to the next row's first is no segment: g = 0) */                  \
        const __mmask16 close = _mm512_mask_cmp_ps_mask(                                          \
            _mm512_cmp_ps_mask(gg, zero, _CMP_NEQ_UQ) & (VALID), t0, tclose, _CMP_LT_OQ);        \
        k = _mm512_maskz_mov_ps((__mmask16)~close, k);                                            \
        CLOSE[(a) / LANES] = close;                                                               \
        SEG_ADD();                                                                                \
    } while (0)
/* ... without the close pairs' masks: 1 + cos offset by tt (1, or 5 at a
 * row's end, where g = 0 and no pair is close) and its least value kept in
 * tm.  When no pair of the block is close, the same terms as SEGV's (1 +
 * cos >= TCLOSE_SINGLE needs no hold at TMIN_SINGLE); else the block is
 * summed again, its terms here whatever they are. */
#define SEGV_FAST(LD, LDB, a, b, lx, ly, lz, ll, tt)                                              \
    do {                                                                                          \
        SEG_TERM(LD, LDB, a, b, lx, ly, lz, ll, tt, AS_IS);                                       \
        tm = _mm512_min_ps(tm, t0);                                                               \
        SEG_ADD();                                                                                \
    } while (0)
#define SEGS_FAST(LD, LDB1, LDL)                                                                  \
    do {                                                                                          \
        SEGV_FAST(LD, LDB1, q, q + 1, LD(sx + q), LD(sy + q), LD(sz + q), LDL(l2s + q), LDL(ts + q)); \
        if (!spanwise_only)                                                                       \
            SEGV_FAST(LD, LD, q, q + nc, LD(cx + q), LD(cy + q), LD(cz + q), LDL(l2c + q), one);  \
    } while (0)
/* Without a core both segments from point a share r1: k_s (L_s x r1) +
 * k_c (L_c x r1) = (k_s L_s + k_c L_c) x r1, one cross product (as two
 * fused multiply-adds into the sums) instead of two: 6 of ~59 vector
 * instructions per 16 point pairs. */
#define KPLAIN(K, LD, LDB, b)                                                                     \
    __m512 K;                                                                                     \
    do {                                                                                          \
        const __m512 xb = LDB(dx + (b)), yb = LDB(dy + (b)), zb = LDB(dz + (b)), ib = LDB(ir + (b)); \
        const __m512 dot = _mm512_fmadd_ps(xa, xb, _mm512_fmadd_ps(ya, yb, _mm512_mul_ps(za, zb))); \
        const __m512 iab = _mm512_mul_ps(ia, ib);                                                 \
        const __m512 t = _mm512_max_ps(_mm512_fmadd_ps(dot, iab, one), tmin);                     \
        K = _mm512_div_ps(_mm512_mul_ps(_mm512_add_ps(ia, ib), iab), t);                          \
    } while (0)
#define SEGS(LD, LDB1, LDL, VALID)                                                            \
    do {                                                                                          \
        if (cored) {                                                                              \
            SEGV(LD, LDB1, q, q + 1, LD(sx + q), LD(sy + q), LD(sz + q), LD(gs + q),              \
                 LDL(l2s + q), close_s, VALID);                                                   \
            if (!spanwise_only)                                                                   \
                SEGV(LD, LD, q, q + nc, LD(cx + q), LD(cy + q), LD(cz + q), LD(gc + q),           \
                     LDL(l2c + q), close_c, VALID);                                               \
        } else {                                                                                  \
            const __m512 xa = LD(dx + q), ya = LD(dy + q), za = LD(dz + q), ia = LD(ir + q);      \
            KPLAIN(ks, LD, LDB1, q + 1); /* (the vectors carry the strengths) */                  \
            __m512 mx = _mm512_mul_ps(ks, LD(sx + q)), my = _mm512_mul_ps(ks, LD(sy + q)),        \
                   mz = _mm512_mul_ps(ks, LD(sz + q));                                            \
            if (!spanwise_only) {                                                                 \
                KPLAIN(kc, LD, LD, q + nc);                                                       \
                mx = _mm512_fmadd_ps(kc, LD(cx + q), mx);                                         \
                my = _mm512_fmadd_ps(kc, LD(cy + q), my);                                         \
                mz = _mm512_fmadd_ps(kc, LD(cz + q), mz);                                         \
            }                                                                                     \
            u = _mm512_fnmadd_ps(mz, ya, _mm512_fmadd_ps(my, za, u));                             \
            v = _mm512_fnmadd_ps(mx, za, _mm512_fmadd_ps(mz, xa, v));                             \
            w = _mm512_fnmadd_ps(my, xa, _mm512_fmadd_ps(mx, ya, w));                             \
        }                                                                                         \
    } while (0)
        __m512 u = _mm512_setzero_ps(), v = u, w = u;
        /* a length of 1 past the mask: 0 c2 / (core^2 + 0), not 0/0 */
#define MASKED_ONE(p) _mm512_mask_loadu_ps(one, m, p)
        /* A cored block first without the close pairs' masks (4 of ~40
         * vector instructions a segment): the block again with them only
         * where a pair is close (none on a flapping wake's blocks but at
         * its own segments' lines). */
        int masks = !cored;
        if (cored) {
            __m512 tm = one;
#pragma GCC unroll 2
            for (q = 0; q + LANES <= nq; q += LANES) SEGS_FAST(_mm512_loadu_ps, SHIFTED, _mm512_loadu_ps);
            if (q < nq) {
                const __mmask16 m = (__mmask16)((1u << (nq - q)) - 1);
                SEGS_FAST(MASKED, MASKED, MASKED_ONE);
            }
            masks = _mm512_cmp_ps_mask(tm, tclose, _CMP_LT_OQ) != 0;
        }
        /* each vector's close pairs (cored), taken in double after the loop */
        __mmask16 close_s[BLOCK_SINGLE / LANES + 1] = {0}, close_c[BLOCK_SINGLE / LANES + 1] = {0};
        if (masks) {
            u = v = w = _mm512_setzero_ps();
#pragma GCC unroll 2 /* 1.5 % (measured) */
            for (q = 0; q + LANES <= nq; q += LANES) SEGS(_mm512_loadu_ps, SHIFTED, _mm512_loadu_ps, 0xffff);
            if (q < nq) {
                const __mmask16 m = (__mmask16)((1u << (nq - q)) - 1);
                SEGS(MASKED, MASKED, MASKED_ONE, m);
            }
        }
#undef MASKED_ONE
#undef SEGS
#undef SEGS_FAST
#undef SEGV_FAST
#undef SEG_ADD
#undef SEG_TERM
#undef HELD
#undef AS_IS
#undef KPLAIN
#undef SEGV
        /* the block's 16 float lanes into the point's 16 double lanes (and
         * the close pairs into its first) */
        double *ul = UL + (size_t)i * 3 * LANES;
        for (int e = 0; cored && masks && e * LANES < nq; e++) {
            for (unsigned m2 = close_s[e]; m2; m2 &= m2 - 1) {
                const int qa = q0 + e * LANES + __builtin_ctz(m2);
                seg_cored_double(L, qa, qa + 1, L->gs[qa], L->l2s[qa], PX[i], PY[i], PZ[i], &ul[0],
                                 &ul[LANES], &ul[2 * LANES]);
            }
            for (unsigned m2 = close_c[e]; m2; m2 &= m2 - 1) {
                const int qa = q0 + e * LANES + __builtin_ctz(m2);
                seg_cored_double(L, qa, qa + nc, L->gc[qa], L->l2c[qa], PX[i], PY[i], PZ[i], &ul[0],
                                 &ul[LANES], &ul[2 * LANES]);
            }
        }
        const __m512 c[3] = {u, v, w};
        for (int k = 0; k < 3; k++) {
            double *d = ul + k * LANES;
            _mm512_storeu_pd(d, _mm512_add_pd(_mm512_loadu_pd(d),
                                              _mm512_cvtps_pd(_mm512_castps512_ps256(c[k]))));
            _mm512_storeu_pd(d + 8, _mm512_add_pd(_mm512_loadu_pd(d + 8),
                                                  _mm512_cvtps_pd(_mm512_extractf32x8_ps(c[k], 1))));
        }
    }
}

/* point_body in AVX-512 intrinsics: the hardware's 14-bit 1/sqrt and two
 * Newton steps (error ~5e-17), shifted neighbours from aligned loads,
 * masked last lanes; the same terms, summed in another order. */
AVX512_TARGET static void
point_body_avx512(const dmf_uvlm_lattice *L, int seg_rows, double px, double py, double pz,
                  double *restrict ws, size_t stride, double *ou, double *ov, double *ow,
                  const int use_fma, const int cored)
{
    (void)use_fma;
    const int nc = L->ncols, whole = seg_rows >= L->nrows;
    const int np = whole ? L->nrows * nc : (seg_rows + 1) * nc;
    const int nboth = whole ? np - nc : seg_rows * nc;
    double *restrict dx = __builtin_assume_aligned(ws, 64);
    double *restrict dy = __builtin_assume_aligned(ws + stride, 64);
    double *restrict dz = __builtin_assume_aligned(ws + 2 * stride, 64);
    double *restrict ir = __builtin_assume_aligned(ws + 3 * stride, 64);
    const double *x = L->x, *y = L->y, *z = L->z, *gs = L->gs, *gc = L->gc;
    const double *l2s = L->l2s, *l2c = L->l2c;
    const __m512d Px = _mm512_set1_pd(px), Py = _mm512_set1_pd(py), Pz = _mm512_set1_pd(pz);
    const __m512d eps2 = _mm512_set1_pd(EPS2), half = _mm512_set1_pd(0.5),
                  three_halves = _mm512_set1_pd(1.5), one = _mm512_set1_pd(1.0 + TDELTA),
                  core2 = _mm512_set1_pd(L->core2);
#define MASKED_PD(p) _mm512_maskz_loadu_pd(m, p)
#define MASKED_ONE_PD(p) _mm512_mask_loadu_pd(one, m, p) /* a length: 1 past the mask, not 0/0 */
#define PREP(LD)                                                                              \
    do {                                                                                      \
        const __m512d ax = _mm512_sub_pd(Px, LD(x + q)), ay = _mm512_sub_pd(Py, LD(y + q)),     \
                      az = _mm512_sub_pd(Pz, LD(z + q));                                      \
        const __m512d r2 = _mm512_fmadd_pd(ax, ax, _mm512_fmadd_pd(ay, ay, _mm512_fmadd_pd(az, az, eps2))); \
        const __m512d h = _mm512_mul_pd(half, r2);                                            \
        __m512d g = _mm512_rsqrt14_pd(r2);                                                    \
        g = _mm512_mul_pd(g, _mm512_fnmadd_pd(h, _mm512_mul_pd(g, g), three_halves));         \
        g = _mm512_mul_pd(g, _mm512_fnmadd_pd(h, _mm512_mul_pd(g, g), three_halves));         \
        _mm512_store_pd(dx + q, ax);                                                          \
        _mm512_store_pd(dy + q, ay);                                                          \
        _mm512_store_pd(dz + q, az);                                                          \
        _mm512_store_pd(ir + q, g);                                                           \
    } while (0)
    int q = 0;
    for (; q + 8 <= np; q += 8) PREP(_mm512_loadu_pd);
    if (q < np) {
        const __mmask8 m = (__mmask8)((1u << (np - q)) - 1);
        PREP(MASKED_PD);
    }
#undef PREP
    __m512d u = _mm512_setzero_pd(), v = u, w = u;
    /* segment a -> b (b's values loaded by LDB), strength gg, squared length ll */
#define SEGD(LD, LDB, a, b, gg, ll)                                                           \
    do {                                                                                      \
        const __m512d xa = LD(dx + (a)), ya = LD(dy + (a)), za = LD(dz + (a)), ia = LD(ir + (a)); \
        const __m512d xb = LDB(dx + (b)), yb = LDB(dy + (b)), zb = LDB(dz + (b)), ib = LDB(ir + (b)); \
        const __m512d ex = _mm512_fmsub_pd(ya, zb, _mm512_mul_pd(za, yb));                    \
        const __m512d ey = _mm512_fmsub_pd(za, xb, _mm512_mul_pd(xa, zb));                    \
        const __m512d ez = _mm512_fmsub_pd(xa, yb, _mm512_mul_pd(ya, xb));                    \
        const __m512d dot = _mm512_fmadd_pd(xa, xb, _mm512_fmadd_pd(ya, yb, _mm512_mul_pd(za, zb))); \
        const __m512d iab = _mm512_mul_pd(ia, ib);                                            \
        const __m512d t = _mm512_fmadd_pd(dot, iab, one);                                     \
        const __m512d num = _mm512_mul_pd(_mm512_mul_pd(gg, _mm512_add_pd(ia, ib)), iab);     \
        __m512d k;                                                                            \
        if (cored) {                                                                          \
            const __m512d c2 = _mm512_fmadd_pd(ex, ex, _mm512_fmadd_pd(ey, ey, _mm512_mul_pd(ez, ez))); \
            k = _mm512_div_pd(_mm512_mul_pd(num, c2), _mm512_mul_pd(t, _mm512_fmadd_pd(core2, ll, c2))); \
        } else {                                                                              \
            k = _mm512_div_pd(num, t);                                                        \
        }                                                                                     \
        u = _mm512_fmadd_pd(k, ex, u);                                                        \
        v = _mm512_fmadd_pd(k, ey, v);                                                        \
        w = _mm512_fmadd_pd(k, ez, w);                                                        \
    } while (0)
#define SHIFTED_PD(p)                                                                         \
    _mm512_castsi512_pd(_mm512_alignr_epi64(_mm512_castpd_si512(_mm512_load_pd((p) + 7)),      \
                                            _mm512_castpd_si512(_mm512_load_pd((p) - 1)), 1))
#define BOTH(LD, LDB, LDL)                                                                    \
    do {                                                                                      \
        SEGD(LD, LDB, q, q + 1, LD(gs + q), cored ? LDL(l2s + q) : one);                      \
        SEGD(LD, LD, q, q + nc, LD(gc + q), cored ? LDL(l2c + q) : one);                      \
    } while (0)
    for (q = 0; q + 8 <= nboth; q += 8) BOTH(_mm512_loadu_pd, SHIFTED_PD, _mm512_loadu_pd);
    if (q < nboth) {
        const __mmask8 m = (__mmask8)((1u << (nboth - q)) - 1);
        BOTH(MASKED_PD, MASKED_PD, MASKED_ONE_PD);
    }
    /* the last row's spanwise segments (the whole lattice) */
    const int q_end = whole ? np - 1 : 0;
    for (q = nboth > 0 ? nboth : 0; q < q_end; q += 8) {
        const int left = q_end - q;
        const __mmask8 m = left >= 8 ? 0xff : (__mmask8)((1u << left) - 1);
        SEGD(MASKED_PD, MASKED_PD, q, q + 1, MASKED_PD(gs + q), cored ? MASKED_ONE_PD(l2s + q) : one);
    }
#undef BOTH
#undef SHIFTED_PD
#undef SEGD
#undef MASKED_PD
#undef MASKED_ONE_PD
    *ou = INV4PI * _mm512_reduce_add_pd(u);
    *ov = INV4PI * _mm512_reduce_add_pd(v);
    *ow = INV4PI * _mm512_reduce_add_pd(w);
}

/* tile_mixed with block_mixed_avx512: the lanes stay apart over the blocks
 * and are summed at the end, in lane order. */
AVX512_TARGET static void
tile_mixed_avx512(const dmf_uvlm_lattice *L, const seg_single *S, int cored, int last_spanwise, int n,
                  const double *PX, const double *PY, const double *PZ, float *restrict ws,
                  size_t stride, double *U)
{
    const int np = L->nrows * L->ncols, nc = L->ncols;
    double UL[3 * LANES * TILE_POINTS];
    memset(UL, 0, sizeof UL);
#define BLOCK(a, b, span)                                                                     \
    do {                                                                                      \
        if (cored) block_mixed_avx512(L, S, a, b, span, n, PX, PY, PZ, ws, stride, UL, 1);    \
        else block_mixed_avx512(L, S, a, b, span, n, PX, PY, PZ, ws, stride, UL, 0);          \
    } while (0)
    for (int q0 = 0; q0 < np - nc; q0 += BLOCK_SINGLE) {
        const int q1 = q0 + BLOCK_SINGLE < np - nc ? q0 + BLOCK_SINGLE : np - nc;
        BLOCK(q0, q1, 0);
    }
    if (last_spanwise && np - 1 > np - nc) BLOCK(np - nc > 0 ? np - nc : 0, np - 1, 1);
#undef BLOCK
    for (int i = 0; i < 3 * n; i++) {
        double sum = 0;
        for (int l = 0; l < LANES; l++) sum += UL[i * LANES + l];
        U[i] = sum;
    }
}
#endif

/* The far lattice at n <= TILE_POINTS points, in blocks of BLOCK_SINGLE
 * segments (the last row's spanwise ones when last_spanwise: a part of the
 * far lattice but its last ends at its last row's points); U: their
 * velocities (x, y, z interleaved) without 1/(4 pi). */
static inline __attribute__((always_inline)) void
tile_mixed(const dmf_uvlm_lattice *L, const seg_single *S, int cored, int last_spanwise, int n,
           const double *PX, const double *PY, const double *PZ, float *restrict ws, size_t stride,
           double *U, const int use_fma)
{
    const int np = L->nrows * L->ncols, nc = L->ncols;
#define BLOCK(a, b, span)                                                                     \
    do {                                                                                      \
        if (cored) block_mixed(L, S, a, b, span, n, PX, PY, PZ, ws, stride, U, use_fma, 1);   \
        else block_mixed(L, S, a, b, span, n, PX, PY, PZ, ws, stride, U, use_fma, 0);         \
    } while (0)
    for (int i = 0; i < 3 * n; i++) U[i] = 0;
    for (int q0 = 0; q0 < np - nc; q0 += BLOCK_SINGLE) {
        const int q1 = q0 + BLOCK_SINGLE < np - nc ? q0 + BLOCK_SINGLE : np - nc;
        BLOCK(q0, q1, 0);
    }
    if (last_spanwise && np - 1 > np - nc) BLOCK(np - nc > 0 ? np - nc : 0, np - 1, 1);
#undef BLOCK
}

/* A cored segment of strength g and squared length l2 in single precision:
 * g, G^2 l^2 (gl2) and, when that is below GL2_MIN, 1 with the vector v
 * (G L, already made) 0. */
static inline void cored_strength(double g, double l2, float *gf, float *gl2, float *vx, float *vy,
                                  float *vz)
{
    const double g2l2 = g * g * l2;
    *gf = (float)g;
    *gl2 = g2l2 >= GL2_MIN ? (float)g2l2 : 1.0f;
    if (!(g2l2 >= GL2_MIN)) *vx = *vy = *vz = 0;
}

/* The segments' vectors and strengths in single precision; the vectors
 * from the double-precision points, so that a short segment keeps its
 * direction. */
static inline __attribute__((always_inline)) void single_segments(const dmf_uvlm_lattice *L,
                                                                 seg_single *S)
{
    const int nc = L->ncols, np = L->nrows * nc;
#pragma omp simd
    for (int q = 0; q < np; q++) {
        float xh = (float)L->x[q], yh = (float)L->y[q], zh = (float)L->z[q];
        S->xh[q] = xh; S->yh[q] = yh; S->zh[q] = zh;
        S->xl[q] = (float)(L->x[q] - xh);
        S->yl[q] = (float)(L->y[q] - yh);
        S->zl[q] = (float)(L->z[q] - zh);
    }
    /* The vectors carry their strengths, G (B - A): the kernel's terms are
     * G times the rest, one multiplication fewer.  A core's factor, c2 /
     * (core^2 l^2 + c2) with c2 = |L x r1|^2, is the same with G L for L
     * and G^2 l^2 for l^2; a strength so small that G^2 l^2 is near the
     * floats' least (its terms below 1e-12 of a unit's) is 0, with l^2 = 1
     * for the factor's 0 / core^2 (gs, gc keep the strengths: the close
     * pairs' test). */
    const int cored = L->core2 > 0;
#pragma omp simd
    for (int q = 0; q < np - 1; q++) {
        const double g = L->gs[q];
        S->sx[q] = (float)(g * (L->x[q + 1] - L->x[q]));
        S->sy[q] = (float)(g * (L->y[q + 1] - L->y[q]));
        S->sz[q] = (float)(g * (L->z[q + 1] - L->z[q]));
    }
#pragma omp simd
    for (int q = 0; q < np - nc; q++) {
        const double g = L->gc[q];
        S->cx[q] = (float)(g * (L->x[q + nc] - L->x[q]));
        S->cy[q] = (float)(g * (L->y[q + nc] - L->y[q]));
        S->cz[q] = (float)(g * (L->z[q + nc] - L->z[q]));
    }
    if (cored) {
        for (int q = 0; q < np - 1; q++) {
            cored_strength(L->gs[q], L->l2s[q], &S->gs[q], &S->l2s[q], &S->sx[q], &S->sy[q], &S->sz[q]);
            S->ts[q] = (q + 1) % nc == 0 ? 5.0f : 1.0f;
        }
        for (int q = 0; q < np - nc; q++)
            cored_strength(L->gc[q], L->l2c[q], &S->gc[q], &S->l2c[q], &S->cx[q], &S->cy[q], &S->cz[q]);
    }
}

#define DEFINE_POINT(name, attr, fmaflag, body, ...)                                                   \
    attr static void name##_plain(const dmf_uvlm_lattice *L, int rows, double px, double py,   \
                                  double pz, double *ws, size_t stride, double *u, double *v, \
                                  double *w)                                                  \
    {                                                                                         \
        body(L, rows, px, py, pz, ws, stride, u, v, w, fmaflag, 0);                           \
    }                                                                                         \
    attr static void name##_cored(const dmf_uvlm_lattice *L, int rows, double px, double py,   \
                                  double pz, double *ws, size_t stride, double *u, double *v, \
                                  double *w)                                                  \
    {                                                                                         \
        body(L, rows, px, py, pz, ws, stride, u, v, w, fmaflag, 1);                           \
    }                                                                                         \
    attr static void name##_tile_mixed(const dmf_uvlm_lattice *L, const seg_single *S, int cored, \
                                       int last, int n, const double *px, const double *py,   \
                                       const double *pz, float *ws, size_t stride, double *U) \
    {                                                                                         \
        __VA_ARGS__;                                                                          \
    }                                                                                         \
    attr static void name##_segments(const dmf_uvlm_lattice *L, seg_single *S)                \
    {                                                                                         \
        single_segments(L, S);                                                                \
    }

#ifdef X86_DISPATCH
DEFINE_POINT(pt_avx512, AVX512_TARGET, 1, point_body_avx512, tile_mixed_avx512(L, S, cored, last, n, px, py, pz, ws, stride, U))
DEFINE_POINT(pt_avx2, __attribute__((target("avx2,fma"))), 1, point_body,
             tile_mixed(L, S, cored, last, n, px, py, pz, ws, stride, U, 1))
#endif
DEFINE_POINT(pt_base, , 0, point_body, tile_mixed(L, S, cored, last, n, px, py, pz, ws, stride, U, 0))

/* The compiled variants, best first: the first the CPU runs is used. */
typedef struct {
    const char *isa;
    int (*supported)(void);
    point_fn plain, cored;
    tile_fn_mixed tile_mixed;
    segments_fn segments;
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

#define VARIANT(isa, test, name) \
    {isa, test, name##_plain, name##_cored, name##_tile_mixed, name##_segments}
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

int dmf_uvlm_work_set_isa(dmf_uvlm_work *w, const char *isa)
{
    for (size_t i = 0; i < sizeof variants / sizeof variants[0]; i++) {
        const kernel_variant *kv = &variants[i];
        if (strcmp(kv->isa, isa) != 0 || (kv->supported && !kv->supported())) continue;
        for (int k = 0; w->cache && k < FAR_PARTS; k++) w->cache[k].valid = 0;
        w->plain = kv->plain;
        w->cored = kv->cored;
        w->tile_mixed = kv->tile_mixed;
        w->segments = kv->segments;
        return 0;
    }
    return -1;
}

dmf_uvlm_work *dmf_uvlm_work_new(int nthreads, int maxpts)
{
    if (nthreads < 1) nthreads = 1;
    if (maxpts < 1) maxpts = 1;
    dmf_uvlm_work *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    w->nthreads = w->active = nthreads;
    w->maxpts = maxpts;
    dmf_uvlm_work_set_isa(w, pick()->isa);
    w->stride = ((size_t)maxpts + 15) / 16 * 16;
    size_t bytes = (size_t)nthreads * 4 * w->stride * sizeof(double);
    size_t segbytes = (size_t)FAR_PARTS * SEG_SINGLE_ARRAYS * w->stride * sizeof(float);
    w->buf = aligned_alloc(64, (bytes + 63) / 64 * 64);
    w->segbuf = aligned_alloc(64, (segbytes + 63) / 64 * 64);
    w->seg = calloc(FAR_PARTS, sizeof *w->seg);
    w->cache = calloc(FAR_PARTS, sizeof *w->cache);
    w->far_sums = malloc((size_t)FAR_PARTS * 3 * (size_t)maxpts * sizeof(double));
    int ok = w->buf && w->segbuf && w->seg && w->cache && w->far_sums;
    for (int k = 0; ok && k < FAR_PARTS; k++) ok = (w->cache[k].ids = calloc((size_t)maxpts, sizeof(long))) != NULL;
    if (!ok) { dmf_uvlm_work_free(w); return NULL; }
    memset(w->buf, 0, bytes);
    memset(w->segbuf, 0, segbytes);
    for (int t = 0; t < FAR_PARTS; t++) {
        float **arrays[SEG_SINGLE_ARRAYS];
        seg_arrays(&w->seg[t], arrays);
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
    for (int k = 0; w->cache && k < FAR_PARTS; k++) free(w->cache[k].ids);
    free(w->cache);
    free(w->far_sums);
    dmf_team_free(w->team);
    free(w);
}

/* The lattice of L's point rows r0 .. r0 + nrows - 1. */
static dmf_uvlm_lattice lattice_rows(const dmf_uvlm_lattice *L, int r0, int nrows)
{
    dmf_uvlm_lattice P = *L;
    const size_t o = (size_t)r0 * L->ncols;
    P.x += o; P.y += o; P.z += o; P.gs += o; P.gc += o;
    if (P.l2s) { P.l2s += o; P.l2c += o; }
    if (P.row_ids) P.row_ids += r0;
    P.nrows = nrows;
    return P;
}

/* Part k of nparts of lattice L: the segments that start at its point rows
 * [r0, r1) (and at r1, the last row, spanwise, when it is the last part),
 * as a lattice of the rows r0..r1.  Cut at whole rows, about the same
 * number of segments each. */
static dmf_uvlm_lattice far_part(const dmf_uvlm_lattice *L, int k, int nparts, int *r0, int *last)
{
    const int starts = L->nrows - 1; /* rows that start chordwise segments */
    const int r1 = starts * (k + 1) / nparts;
    *r0 = starts * k / nparts;
    *last = k == nparts - 1;
    return lattice_rows(L, *r0, r1 - *r0 + 1);
}

/* S's arrays from point row r on. */
static seg_single seg_from_row(const seg_single *S, int r, int nc)
{
    const size_t o = (size_t)r * nc;
    seg_single R = *S;
    float **arrays[SEG_SINGLE_ARRAYS];
    seg_arrays(&R, arrays);
    for (int k = 0; k < SEG_SINGLE_ARRAYS; k++) *arrays[k] += o;
    return R;
}

#define MAX_SHIFT 4 /* rows a part's content may have moved between calls */
/* Far part k (lattice P) in single precision in its set.  Where P has row
 * ids, the rows the set holds from the last call (moved by the rows
 * committed since) are kept and only the others made: a prescribed wake
 * moves by one row a step, and a call writes only its first and last
 * rows (measured: the drone's call on two threads, 1.6 us of ~30 per
 * thread to make a whole part; the same bits, tests/unit/test_uvlm_rings.c). */
static void make_part(dmf_uvlm_work *wk, int k, const dmf_uvlm_lattice *P, int cored)
{
    struct part_cache *c = &wk->cache[k];
    seg_single *S = &wk->seg[k];
    const int rows = P->nrows, nc = P->ncols;
    const long *ids = P->row_ids;
    /* new row r is old row r - shift: found from the first old row known */
    int found = 0, shift = 0;
    if (ids && c->valid && c->ncols == nc && c->cored == cored) {
        int j0 = 0;
        while (j0 < c->rows && c->ids[j0] == 0) j0++;
        for (int r = j0 - MAX_SHIFT; j0 < c->rows && r <= j0 + MAX_SHIFT && !found; r++)
            if (r >= 0 && r < rows && ids[r] == c->ids[j0]) { found = 1; shift = r - j0; }
    }
    if (!found) { /* all of it */
        wk->segments(P, S);
    } else {
        /* the new rows [lo, hi) that old rows hold, moved into place */
        const int lo = shift > 0 ? shift : 0, hi = rows < c->rows + shift ? rows : c->rows + shift;
        if (shift != 0 && hi > lo) {
            float **arrays[SEG_SINGLE_ARRAYS];
            seg_arrays(S, arrays);
            for (int a = 0; a < (cored ? SEG_SINGLE_ARRAYS : SEG_PLAIN_ARRAYS); a++)
                memmove(*arrays[a] + (size_t)lo * nc, *arrays[a] + (size_t)(lo - shift) * nc,
                        (size_t)(hi - lo) * nc * sizeof(float));
        }
        /* row r is what old row r - shift was when it and the row after it
         * (its chordwise segments' ends) are */
#define SAME(r) ((r) >= lo && (r) < hi && ids[r] != 0 && ids[r] == c->ids[(r) - shift])
#define KEPT(r) (SAME(r) && ((r) == rows - 1 || SAME((r) + 1)))
        for (int r = 0; r < rows;) {
            if (KEPT(r)) { r++; continue; }
            int e = r + 1; /* rows r..e-1 to make, with row e's points for their segments */
            while (e < rows && !KEPT(e)) e++;
            const dmf_uvlm_lattice R = lattice_rows(P, r, (e < rows ? e + 1 : rows) - r);
            seg_single Sr = seg_from_row(S, r, nc);
            wk->segments(&R, &Sr);
            r = e;
        }
#undef KEPT
#undef SAME
    }
    c->valid = ids != NULL;
    c->rows = rows;
    c->ncols = nc;
    c->cored = cored;
    if (ids) memcpy(c->ids, ids, (size_t)rows * sizeof(long));
}

/* Part k's spanwise segments of its rows [0, nrows) out of its single-
 * precision copy (a lattice without a core: the vectors carry the
 * strengths), those rows not to be kept for the next call. */
static void drop_spanwise(dmf_uvlm_work *wk, int k, int nrows, int nc)
{
    seg_single *S = &wk->seg[k];
    for (int q = 0; q < nrows * nc; q++) S->sx[q] = S->sy[q] = S->sz[q] = 0;
    for (int r = 0; r < nrows && r < wk->cache[k].rows; r++) wk->cache[k].ids[r] = 0;
}

dmf_team *dmf_uvlm_work_team(dmf_uvlm_work *w)
{
    if (!w->team && w->nthreads > 1) w->team = dmf_team_new(w->nthreads - 1);
    return w->team;
}

/* A call in double (induce_points): point i by thread tid. */
typedef struct {
    dmf_uvlm_work *wk;
    const dmf_uvlm_lattice *lat;
    point_fn fn;
    const double *px, *py, *pz;
    double *u, *v, *wv;
} double_call;

static void double_point(void *arg, int i, int tid)
{
    const double_call *c = arg;
    double *ws = c->wk->buf + (size_t)tid * 4 * c->wk->stride;
    c->fn(c->lat, c->lat->nrows, c->px[i], c->py[i], c->pz[i], ws, c->wk->stride, &c->u[i], &c->v[i], &c->wv[i]);
}

/* One mixed call (induce_points), shared by the team's threads. */
typedef struct {
    dmf_uvlm_work *wk;
    const dmf_uvlm_lattice *lat;
    dmf_uvlm_lattice near; /* the near spanwise segments, as one row */
    int npts, nparts, near_rows, cored;
    const double *px, *py, *pz;
    double *u, *v, *wv;
    point_fn fn;
    _Alignas(64) int next_chunk; /* the near segments' next chunk of points (off the line the threads read) */
    int next_part, parts_made;   /* a cored lattice's parts taken and made */
} mixed_call;

#define NEAR_CHUNK 8 /* points: a cache line of each output array is one thread's */

static void cored_thread(mixed_call *c, int tid);

/* A thread's share of a mixed call runs with denormal floats read and made
 * as 0 (x86: MXCSR's DAZ and FTZ; its terms go through function pointers,
 * which the compiler cannot move across the switch): a steady wake's rows
 * have nearly equal circulations, and the squares of its segments' G L x r
 * fell below 1.2e-38 - measured, the gliding drone's free wake 8 to 15 %
 * slower a step than a flapping one's, and as fast with them flushed; the
 * drone's flights the same to 15 digits, the rolled wake of the precision
 * test 2.17e-6 -> 2.14e-6 of the rms from double.  Restored at the share's
 * end. */
static unsigned flush_denormals(void)
{
#if defined(__x86_64__)
    const unsigned csr = _mm_getcsr();
    _mm_setcsr(csr | 0x8040); /* FTZ | DAZ */
    return csr;
#else
    return 0;
#endif
}

static void restore_denormals(unsigned csr)
{
#if defined(__x86_64__)
    _mm_setcsr(csr);
#else
    (void)csr;
#endif
}

static __attribute__((noinline)) void mixed_share(mixed_call *c, int tid, int nth);

static void mixed_thread(void *arg, int tid, int nth)
{
    const unsigned csr = flush_denormals();
    mixed_share(arg, tid, nth);
    restore_denormals(csr);
}

/* Thread tid's share of a mixed call: far part k by thread k mod nth (a
 * part's segments stay in the cache of the core that made them, and each
 * thread makes only its own, half of the lattice on two threads; the
 * drone's call on two threads, 38 -> 34 us: dealt out by points, every
 * thread made the whole lattice and worked on tiles of two points), then
 * the near segments a chunk of points at a time as threads finish: the one
 * whose part went faster (the cores' speeds differ) takes more.  A cored
 * lattice (the free wake at its own points, where the core bounds every
 * term) is all in single precision. */
static void mixed_share(mixed_call *c, int tid, int nth)
{
    dmf_uvlm_work *wk = c->wk;
    const int npts = c->npts;
    double *ws = wk->buf + (size_t)tid * 4 * wk->stride;
    if (c->cored) { cored_thread(c, tid); return; }
    for (int k = tid; k < c->nparts; k += nth) {
        int r0, last;
        const dmf_uvlm_lattice P = far_part(c->lat, k, c->nparts, &r0, &last);
        make_part(wk, k, &P, c->cored);
        /* the part's rows among the near ones (all that start its
         * spanwise segments) */
        if (r0 < c->near_rows) drop_spanwise(wk, k, c->near_rows - r0, P.ncols);
        const seg_single *seg = &wk->seg[k];
        double *U = wk->far_sums + (size_t)k * 3 * npts;
        for (int i0 = 0; i0 < npts; i0 += TILE_POINTS) {
            const int n = npts - i0 < TILE_POINTS ? npts - i0 : TILE_POINTS;
            wk->tile_mixed(&P, seg, c->cored, last, n, c->px + i0, c->py + i0, c->pz + i0, (float *)ws,
                           2 * wk->stride, U + 3 * i0);
        }
    }
    for (int i0; (i0 = dmf_team_next_chunk(&c->next_chunk, NEAR_CHUNK)) < npts;)
        for (int i = i0; i < i0 + NEAR_CHUNK && i < npts; i++) {
            if (c->near_rows > 0)
                c->fn(&c->near, 1, c->px[i], c->py[i], c->pz[i], ws, wk->stride, &c->u[i], &c->v[i], &c->wv[i]);
            else
                c->u[i] = c->v[i] = c->wv[i] = 0;
        }
}

/* Thread tid's share of a cored call (a free wake at its own points): the
 * parts made as threads take them, then, when all are, the points a tile
 * at a time as threads finish, each tile through every part in order
 * (the same sums as mixed_thread's).  Every copy is remade at each call
 * (the points move), so no core keeps its own; the cores' speeds differ,
 * and a static half each kept the faster one waiting (~5 % of a step). */
static void cored_thread(mixed_call *c, int tid)
{
    dmf_uvlm_work *wk = c->wk;
    const int npts = c->npts;
    float *ws = (float *)(wk->buf + (size_t)tid * 4 * wk->stride);
    for (int k; (k = dmf_team_next_chunk(&c->next_part, 1)) < c->nparts;) {
        int r0, last;
        const dmf_uvlm_lattice P = far_part(c->lat, k, c->nparts, &r0, &last);
        make_part(wk, k, &P, 1);
        __atomic_add_fetch(&c->parts_made, 1, __ATOMIC_RELEASE);
    }
    dmf_team_wait_count(&c->parts_made, c->nparts);
    for (int i0; (i0 = dmf_team_next_chunk(&c->next_chunk, TILE_POINTS)) < npts;) {
        const int n = npts - i0 < TILE_POINTS ? npts - i0 : TILE_POINTS;
        for (int i = i0; i < i0 + n; i++) c->u[i] = c->v[i] = c->wv[i] = 0; /* no near segments */
        for (int k = 0; k < c->nparts; k++) {
            int r0, last;
            const dmf_uvlm_lattice P = far_part(c->lat, k, c->nparts, &r0, &last);
            wk->tile_mixed(&P, &wk->seg[k], 1, last, n, c->px + i0, c->py + i0, c->pz + i0, ws,
                           2 * wk->stride, wk->far_sums + (size_t)k * 3 * npts + 3 * i0);
        }
    }
}

/* dmf_uvlm_induce at up to maxpts points. */
static void induce_points(dmf_uvlm_work *wk, const dmf_uvlm_lattice *lat, int npts, const double *px,
                          const double *py, const double *pz, double *u, double *v, double *wv)
{
    const int np = lat->nrows * lat->ncols;
    /* Below ~30 k segment evaluations a fork/join costs more than it saves. */
    const int par = wk->active > 1 && (double)npts * np > 3e4;
    const point_fn fn = lat->core2 > 0 ? wk->cored : wk->plain;
    if (!lat->mixed || lat->nrows < 2) {
        /* The points dealt out in chunks as threads finish, some eight per
         * thread (with a static half each, a core slowed by other work
         * keeps the other waiting). */
        double_call call = {wk, lat, fn, px, py, pz, u, v, wv};
        const int chunk = npts / (8 * wk->active) > 1 ? npts / (8 * wk->active) : 1;
        dmf_team_for(par ? dmf_uvlm_work_team(wk) : NULL, par ? wk->active : 1, npts, chunk, double_point, &call);
        return;
    }
    /* Mixed: the lattice in FAR_PARTS parts of whole rows, each made in
     * single precision and summed at all the points by one thread
     * (mixed_thread), then, without a core, the first rows' spanwise
     * segments in double.  The parts' sums are added in their order: the
     * same bits on any number of threads. */
    const int cored = lat->core2 > 0;
    const int near_rows = cored ? 0 : lat->nrows < NEAR_SPANWISE_DOUBLE ? lat->nrows : NEAR_SPANWISE_DOUBLE;
    mixed_call call = {.wk = wk, .lat = lat, .near = lattice_rows(lat, 0, 1), .npts = npts,
                       .nparts = lat->nrows - 1 >= 2 * FAR_PARTS ? FAR_PARTS : 1, .near_rows = near_rows,
                       .cored = cored, .px = px, .py = py, .pz = pz, .u = u, .v = v, .wv = wv, .fn = fn};
    /* those rows' spanwise segments, as one row of theirs (gs is 0 at a
     * row's end: no segment joins the rows) */
    call.near.ncols = near_rows * lat->ncols;
    dmf_team_run(par ? dmf_uvlm_work_team(wk) : NULL, par ? wk->active : 1, mixed_thread, &call);
    const int nparts = call.nparts;
    double *const sums = wk->far_sums;
    for (int i = 0; i < npts; i++) {
        double su = 0, sv = 0, sw = 0;
        for (int k = 0; k < nparts; k++) {
            const double *U = sums + (size_t)k * 3 * npts + 3 * i;
            su += U[0]; sv += U[1]; sw += U[2];
        }
        u[i] += INV4PI * su;
        v[i] += INV4PI * sv;
        wv[i] += INV4PI * sw;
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
    /* the far parts' sums are kept for maxpts points at a time */
    for (int i0 = 0; i0 < npts; i0 += wk->maxpts) {
        const int n = npts - i0 < wk->maxpts ? npts - i0 : wk->maxpts;
        induce_points(wk, lat, n, px + i0, py + i0, pz + i0, u + i0, v + i0, wv + i0);
    }
}
