/* uvlm_tree.c - Barnes-Hut tree code for the velocity of a vortex lattice
 * (uvlm_tree.h has the method and its error).
 *
 * Multipoles of the vector potential.  With R = P - c and a source point
 * x = c + s, 1/|P - x| = G - s_l d_l G + s_l s_m d_l d_m G / 2 - ...
 * (G = 1/|R|), so A_k = 1/(4 pi) [M0_k G - M1_kl d_l G + M2_klm d_lm G / 2]
 * with the moments of the cell's segments
 *     M0_k = sum g d_k,  M1_kl = sum g d_k m_l,
 *     M2_klm = sum g d_k (m_l m_m + d_l d_m / 12)
 * (d = B - A, m = its midpoint - c: the integrals along a straight
 * segment).  v = curl A is then, times 1/(4 pi),
 *     M0 x R / R^3
 *   - 3 R x (M1 R) / R^5 - ax(M1) / R^3
 *   - 7.5 R x Q / R^7 + 1.5 R x tr / R^5 - 3 ax(N) / R^5
 * with Q_k = M2_klm R_l R_m, tr_k = M2_kll, N_kj = M2_kjm R_m and
 * ax(M)_i = e_ijk M_jk.  A parent's moments are its children's, shifted
 * (s = s' + delta).  The error bounds use B_p = sum |g| l rho^p (rho: the
 * farthest point of a segment from c), shifted with rho <= rho' + |delta|.
 *
 * The direct part is the segment formula of uvlm_kernel.c (same
 * regularization, EPS2 and TDELTA), so that with every cell opened the sum
 * is the direct one to round-off. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include "dmf/uvlm_tree.h"
#include "clones.h"
#include "dmf/team.h"

#define LEAF_SEGS 16
#define GROUP_PTS 16
#define MAX_DEPTH 48
#define NSAMPLE 32     /* points of the coarse pass that sets Vref */
#define THETA_COARSE 0.5
#define EPS2 1e-24
#define TDELTA 1e-12
#define INV4PI 0.07957747154594767
#define NCOEF 33       /* c (3), M0 (3), M1 (9), M2 (18) */

/* A node of either tree: the bounding box's centre, the radius of the
 * sphere about it that holds its items, its items [first, first + count)
 * in sorted order, its children [child, child + nchild). */
typedef struct {
    double c[3], r;
    int first, count, child, nchild;
} node;

/* A source cell's expansion and error-bound moments. */
typedef struct {
    double m0[3], m1[9], m2[18];
    double b[4];
} moments;

/* per-thread interaction lists: far cells' coefficients, near segments */
typedef struct {
    double *far;   /* NCOEF x maxcells */
    double *near;  /* 8 x maxseg: ax ay az bx by bz g l2 */
    int *stack;
    long direct, expansions;
    char pad[64]; /* the counts, written by each group, off the next thread's line */
} scratch;

struct dmf_uvlm_tree {
    int maxseg, maxeval, nthreads, maxcells, maxgroups;
    /* segments: unsorted (u*) and sorted */
    double *ua[3], *ub[3], *ug, *ul2, *mid[3];
    double *sa[3], *sb[3], *sg, *sl2;
    int *idx, *tmp;
    node *cells;
    moments *mom;
    int ncells;
    /* evaluation points, sorted, and their velocities */
    double *tp[3], *tv[3];
    int *tidx;
    node *groups;
    int ngroups;
    int *leaves; /* the groups' leaf nodes */
    int nleaves;
    scratch *scr;
    dmf_uvlm_tree_stats stats;
    /* the threads of a call: dmf_uvlm_tree_use_team's, or its own (made
     * at the first call on several) */
    dmf_team *team;
    int own_team;
};

static const int SYM[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};

/* ---- building: an adaptive octree over points X (by index) ---- */

/* Sort items idx[0..n-1] (positions X) into nodes, breadth first, so that
 * children are contiguous and after their parents.  A node is split along
 * the dimensions longer than half its longest side, at the box's middle;
 * it stays a leaf with <= leaf items, at MAX_DEPTH, or when the split would
 * leave all its items on one side.  Returns the number of nodes. */
static int build(node *nodes, int maxnodes, const double *const X[3], int *idx, int *tmp, int n,
                 int leaf)
{
    int nn = 1, depth_end = 1, depth = 0;
    nodes[0] = (node){{0, 0, 0}, 0, 0, n, 0, 0};
    for (int k = 0; k < nn; k++) {
        if (k == depth_end) { depth++; depth_end = nn; }
        node *N = &nodes[k];
        const int f = N->first, cnt = N->count;
        double lo[3], hi[3];
        for (int d = 0; d < 3; d++) lo[d] = hi[d] = X[d][idx[f]];
        for (int i = f + 1; i < f + cnt; i++)
            for (int d = 0; d < 3; d++) {
                double x = X[d][idx[i]];
                if (x < lo[d]) lo[d] = x;
                if (x > hi[d]) hi[d] = x;
            }
        double ext = 0;
        for (int d = 0; d < 3; d++) {
            N->c[d] = 0.5 * (lo[d] + hi[d]);
            if (hi[d] - lo[d] > ext) ext = hi[d] - lo[d];
        }
        if (cnt <= leaf || depth >= MAX_DEPTH || ext == 0 || nn + 8 > maxnodes) continue;
        int split[3];
        for (int d = 0; d < 3; d++) split[d] = hi[d] - lo[d] > 0.5 * ext;
        int counts[8] = {0}, start[8];
        for (int i = f; i < f + cnt; i++) {
            int key = 0;
            for (int d = 0; d < 3; d++) key |= (split[d] && X[d][idx[i]] > N->c[d]) << d;
            counts[key]++;
        }
        int nonempty = 0;
        for (int o = 0; o < 8; o++) nonempty += counts[o] > 0;
        if (nonempty < 2) continue;
        for (int o = 0, s = f; o < 8; o++) { start[o] = s; s += counts[o]; }
        for (int i = f; i < f + cnt; i++) {
            int key = 0;
            for (int d = 0; d < 3; d++) key |= (split[d] && X[d][idx[i]] > N->c[d]) << d;
            tmp[start[key]++] = idx[i];
        }
        memcpy(idx + f, tmp + f, (size_t)cnt * sizeof *idx);
        N->child = nn;
        for (int o = 0, s = f; o < 8; o++) {
            if (counts[o]) nodes[nn++] = (node){{0, 0, 0}, 0, s, counts[o], 0, 0};
            s += counts[o];
        }
        N->nchild = nn - N->child;
    }
    return nn;
}

static inline double dist3(const double *a, double x, double y, double z)
{
    double dx = x - a[0], dy = y - a[1], dz = z - a[2];
    return sqrt(dx * dx + dy * dy + dz * dz);
}

/* A leaf's moments from its (sorted) segments. */
static void leaf_moments(dmf_uvlm_tree *t, node *N, moments *M)
{
    memset(M, 0, sizeof *M);
    N->r = 0;
    for (int i = N->first; i < N->first + N->count; i++) {
        double A[3] = {t->sa[0][i], t->sa[1][i], t->sa[2][i]};
        double B[3] = {t->sb[0][i], t->sb[1][i], t->sb[2][i]};
        double g = t->sg[i], d[3], m[3];
        for (int k = 0; k < 3; k++) {
            d[k] = B[k] - A[k];
            m[k] = 0.5 * (A[k] + B[k]) - N->c[k];
        }
        for (int k = 0; k < 3; k++) {
            M->m0[k] += g * d[k];
            for (int l = 0; l < 3; l++) M->m1[3 * k + l] += g * d[k] * m[l];
            for (int l = 0; l < 3; l++)
                for (int mm = l; mm < 3; mm++)
                    M->m2[6 * k + SYM[l][mm]] += g * d[k] * (m[l] * m[mm] + d[l] * d[mm] / 12);
        }
        double ra = dist3(N->c, A[0], A[1], A[2]), rb = dist3(N->c, B[0], B[1], B[2]);
        double rho = ra > rb ? ra : rb;
        double w = fabs(g) * sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        M->b[0] += w;
        M->b[1] += w * rho;
        M->b[2] += w * rho * rho;
        M->b[3] += w * rho * rho * rho;
        if (rho > N->r) N->r = rho;
    }
}

/* Add child moments Mc about cc to M about c. */
static void shift_moments(moments *M, const moments *Mc, const double *c, const double *cc)
{
    double dl[3] = {cc[0] - c[0], cc[1] - c[1], cc[2] - c[2]};
    double dn = sqrt(dl[0] * dl[0] + dl[1] * dl[1] + dl[2] * dl[2]);
    for (int k = 0; k < 3; k++) {
        M->m0[k] += Mc->m0[k];
        for (int l = 0; l < 3; l++) M->m1[3 * k + l] += Mc->m1[3 * k + l] + Mc->m0[k] * dl[l];
        for (int l = 0; l < 3; l++)
            for (int m = l; m < 3; m++)
                M->m2[6 * k + SYM[l][m]] += Mc->m2[6 * k + SYM[l][m]] + Mc->m1[3 * k + l] * dl[m] +
                                            Mc->m1[3 * k + m] * dl[l] + Mc->m0[k] * dl[l] * dl[m];
    }
    const double *b = Mc->b;
    M->b[0] += b[0];
    M->b[1] += b[1] + dn * b[0];
    M->b[2] += b[2] + 2 * dn * b[1] + dn * dn * b[0];
    M->b[3] += b[3] + 3 * dn * b[2] + 3 * dn * dn * b[1] + dn * dn * dn * b[0];
}

/* The lattice's nonzero segments into the unsorted arrays; their count. */
static int gather_segments(dmf_uvlm_tree *t, const dmf_uvlm_lattice *L)
{
    const int nc = L->ncols, np = L->nrows * nc, cored = L->core2 > 0;
    int ns = 0;
    for (int q = 0; q < np; q++) {
        for (int dir = 0; dir < 2; dir++) {
            int b = dir == 0 ? q + 1 : q + nc;
            if (dir == 0 ? (q % nc == nc - 1) : (b >= np)) continue;
            double g = dir == 0 ? L->gs[q] : L->gc[q];
            if (g == 0) continue;
            t->ua[0][ns] = L->x[q]; t->ua[1][ns] = L->y[q]; t->ua[2][ns] = L->z[q];
            t->ub[0][ns] = L->x[b]; t->ub[1][ns] = L->y[b]; t->ub[2][ns] = L->z[b];
            for (int d = 0; d < 3; d++) t->mid[d][ns] = 0.5 * (t->ua[d][ns] + t->ub[d][ns]);
            t->ug[ns] = g;
            t->ul2[ns] = cored ? (dir == 0 ? L->l2s[q] : L->l2c[q]) : 0;
            ns++;
        }
    }
    return ns;
}

static void build_sources(dmf_uvlm_tree *t, int ns)
{
    for (int i = 0; i < ns; i++) t->idx[i] = i;
    const double *const X[3] = {t->mid[0], t->mid[1], t->mid[2]};
    t->ncells = build(t->cells, t->maxcells, X, t->idx, t->tmp, ns, LEAF_SEGS);
    for (int i = 0; i < ns; i++) {
        int j = t->idx[i];
        for (int d = 0; d < 3; d++) { t->sa[d][i] = t->ua[d][j]; t->sb[d][i] = t->ub[d][j]; }
        t->sg[i] = t->ug[j];
        t->sl2[i] = t->ul2[j];
    }
    for (int k = t->ncells - 1; k >= 0; k--) {
        node *N = &t->cells[k];
        moments *M = &t->mom[k];
        if (N->nchild == 0) { leaf_moments(t, N, M); continue; }
        memset(M, 0, sizeof *M);
        N->r = 0;
        for (int ch = N->child; ch < N->child + N->nchild; ch++) {
            const node *C = &t->cells[ch];
            shift_moments(M, &t->mom[ch], N->c, C->c);
            double r = dist3(N->c, C->c[0], C->c[1], C->c[2]) + C->r;
            if (r > N->r) N->r = r;
        }
    }
}

static void build_groups(dmf_uvlm_tree *t, int npts, const double *px, const double *py,
                         const double *pz)
{
    for (int i = 0; i < npts; i++) t->tidx[i] = i;
    const double *const X[3] = {px, py, pz};
    t->ngroups = build(t->groups, t->maxgroups, X, t->tidx, t->tmp, npts, GROUP_PTS);
    for (int i = 0; i < npts; i++) {
        int j = t->tidx[i];
        t->tp[0][i] = px[j]; t->tp[1][i] = py[j]; t->tp[2][i] = pz[j];
    }
    t->nleaves = 0;
    for (int k = 0; k < t->ngroups; k++) {
        node *G = &t->groups[k];
        if (G->nchild) continue;
        G->r = 0;
        for (int i = G->first; i < G->first + G->count; i++) {
            double r = dist3(G->c, t->tp[0][i], t->tp[1][i], t->tp[2][i]);
            if (r > G->r) G->r = r;
        }
        t->leaves[t->nleaves++] = k;
    }
}

/* ---- evaluation ---- */

typedef struct {
    int coarse;     /* accept on geometry alone: r < THETA_COARSE D */
    double eps;     /* tol Vref: the error allowed per cell (0: open every cell) */
    double core;    /* core radius, m */
} mac;

/* Whether cell k's expansion serves points at distance >= D from its centre. */
static inline int accept(const dmf_uvlm_tree *t, int k, double D, const mac *m)
{
    const node *N = &t->cells[k];
    double rho = D - N->r;
    if (rho <= 0) return 0;
    if (m->coarse) return N->r < THETA_COARSE * D;
    if (!(m->eps > 0)) return 0;
    const moments *M = &t->mom[k];
    double i = 1 / rho, i3 = i * i * i;
    double e = (M->b[3] * i * i + M->b[0] * m->core) * i3 / M_PI;
    return e <= m->eps;
}

/* The interaction lists of the points within r of c into sc; the far and
 * near counts. */
static void lists(const dmf_uvlm_tree *t, const double *c, double r, const mac *m, scratch *sc,
                  int *nfar, int *nnear)
{
    const int mc = t->maxcells, ms = t->maxseg;
    int top = 0, nf = 0, nn = 0;
    sc->stack[top++] = 0;
    while (top > 0) {
        int k = sc->stack[--top];
        const node *N = &t->cells[k];
        double D = dist3(N->c, c[0], c[1], c[2]) - r;
        if (accept(t, k, D, m)) {
            const moments *M = &t->mom[k];
            double *f = sc->far + nf;
            for (int d = 0; d < 3; d++) f[d * mc] = N->c[d];
            for (int d = 0; d < 3; d++) f[(3 + d) * mc] = M->m0[d];
            for (int d = 0; d < 9; d++) f[(6 + d) * mc] = M->m1[d];
            for (int d = 0; d < 18; d++) f[(15 + d) * mc] = M->m2[d];
            nf++;
        } else if (N->nchild == 0) {
            for (int i = N->first; i < N->first + N->count; i++, nn++) {
                double *s = sc->near + nn;
                s[0] = t->sa[0][i]; s[ms] = t->sa[1][i]; s[2 * ms] = t->sa[2][i];
                s[3 * ms] = t->sb[0][i]; s[4 * ms] = t->sb[1][i]; s[5 * ms] = t->sb[2][i];
                s[6 * ms] = t->sg[i]; s[7 * ms] = t->sl2[i];
            }
        } else {
            for (int ch = N->child + N->nchild - 1; ch >= N->child; ch--) sc->stack[top++] = ch;
        }
    }
    *nfar = nf;
    *nnear = nn;
}

/* 1/sqrt(r2), r2 > 0, in multiply-adds that vectorize (sqrt and division
 * are the slow part of the direct sum): the bit-level first guess
 * (relative error < 3.5 %) and four Newton steps (each squares the error,
 * times 1.5: below 1e-16 after four). */
static inline __attribute__((always_inline)) double rsqrt(double r2)
{
    union { double d; uint64_t u; } b = {r2}; /* type punning through a union (C11 6.5.2.3) */
    b.u = UINT64_C(0x5fe6eb50c7b537a9) - (b.u >> 1);
    double y = b.d;
    const double h = 0.5 * r2;
    y = y * (1.5 - h * (y * y));
    y = y * (1.5 - h * (y * y));
    y = y * (1.5 - h * (y * y));
    y = y * (1.5 - h * (y * y));
    return y;
}

/* Velocity (times 4 pi) at P of the near segments, added to uvw. */
static inline __attribute__((always_inline)) void
near_sum(const double *restrict near, int nn, int ms, double core2, double px, double py,
         double pz, double uvw[3], const int cored)
{
    const double *ax = near, *ay = near + ms, *az = near + 2 * ms, *bx = near + 3 * ms,
                 *by = near + 4 * ms, *bz = near + 5 * ms, *g = near + 6 * ms, *l2 = near + 7 * ms;
    double u = 0, v = 0, w = 0;
#pragma omp simd reduction(+ : u, v, w)
    for (int i = 0; i < nn; i++) {
        double r1x = px - ax[i], r1y = py - ay[i], r1z = pz - az[i];
        double r2x = px - bx[i], r2y = py - by[i], r2z = pz - bz[i];
        double ia = rsqrt(r1x * r1x + (r1y * r1y + (r1z * r1z + EPS2)));
        double ib = rsqrt(r2x * r2x + (r2y * r2y + (r2z * r2z + EPS2)));
        double cx = r1y * r2z - r1z * r2y, cy = r1z * r2x - r1x * r2z, cz = r1x * r2y - r1y * r2x;
        double dot = r1x * r2x + (r1y * r2y + r1z * r2z);
        double iab = ia * ib;
        double tt = dot * iab + (1.0 + TDELTA);
        double num = g[i] * (ia + ib) * iab;
        double k;
        if (cored) {
            double c2 = cx * cx + (cy * cy + cz * cz);
            k = num * c2 / (tt * (core2 * l2[i] + c2));
        } else {
            k = num / tt;
        }
        u += k * cx;
        v += k * cy;
        w += k * cz;
    }
    uvw[0] += u;
    uvw[1] += v;
    uvw[2] += w;
}

/* Velocity at P (times 4 pi) of the near segments and the far cells. */
DMF_CLONES static void point_sum(const double *restrict near, int nn, int ms, double core2,
                             const double *restrict far, int nf, int mc, double px, double py,
                             double pz, double out[3])
{
    double uvw[3] = {0, 0, 0};
    if (core2 > 0) near_sum(near, nn, ms, core2, px, py, pz, uvw, 1);
    else near_sum(near, nn, ms, core2, px, py, pz, uvw, 0);
    double u = uvw[0], v = uvw[1], w = uvw[2];
#define F(j) (far + (size_t)(j) * mc)
    const double *cx = F(0), *cy = F(1), *cz = F(2), *m0 = F(3), *m1 = F(6), *m2 = F(15);
#pragma omp simd reduction(+ : u, v, w)
    for (int j = 0; j < nf; j++) {
        double Rx = px - cx[j], Ry = py - cy[j], Rz = pz - cz[j];
        double R2 = Rx * Rx + Ry * Ry + Rz * Rz;
        double iR = 1 / sqrt(R2), iR2 = iR * iR, iR3 = iR * iR2, iR5 = iR3 * iR2, iR7 = iR5 * iR2;
        double Mx = m0[j], My = m0[mc + j], Mz = m0[2 * mc + j];
        /* monopole */
        double vx = (My * Rz - Mz * Ry) * iR3, vy = (Mz * Rx - Mx * Rz) * iR3,
               vz = (Mx * Ry - My * Rx) * iR3;
        /* dipole */
#define M1(k, l) m1[(3 * (k) + (l)) * mc + j]
        double ax1 = M1(0, 0) * Rx + M1(0, 1) * Ry + M1(0, 2) * Rz;
        double ay1 = M1(1, 0) * Rx + M1(1, 1) * Ry + M1(1, 2) * Rz;
        double az1 = M1(2, 0) * Rx + M1(2, 1) * Ry + M1(2, 2) * Rz;
        vx -= 3 * iR5 * (Ry * az1 - Rz * ay1) + iR3 * (M1(1, 2) - M1(2, 1));
        vy -= 3 * iR5 * (Rz * ax1 - Rx * az1) + iR3 * (M1(2, 0) - M1(0, 2));
        vz -= 3 * iR5 * (Rx * ay1 - Ry * ax1) + iR3 * (M1(0, 1) - M1(1, 0));
#undef M1
        /* quadrupole */
#define M2(k, s) m2[(6 * (k) + (s)) * mc + j]
        double xx = Rx * Rx, yy = Ry * Ry, zz = Rz * Rz, xy = 2 * Rx * Ry, xz = 2 * Rx * Rz,
               yz = 2 * Ry * Rz;
#define QK(k) (M2(k, 0) * xx + M2(k, 3) * yy + M2(k, 5) * zz + M2(k, 1) * xy + M2(k, 2) * xz + \
               M2(k, 4) * yz)
#define TRK(k) (M2(k, 0) + M2(k, 3) + M2(k, 5))
        const double Q[3] = {QK(0), QK(1), QK(2)}, tr[3] = {TRK(0), TRK(1), TRK(2)};
#undef QK
#undef TRK
        /* N_kj = M2_kjm R_m; ax(N) */
        double Nyz = M2(1, 2) * Rx + M2(1, 4) * Ry + M2(1, 5) * Rz;
        double Nzy = M2(2, 1) * Rx + M2(2, 3) * Ry + M2(2, 4) * Rz;
        double Nzx = M2(2, 0) * Rx + M2(2, 1) * Ry + M2(2, 2) * Rz;
        double Nxz = M2(0, 2) * Rx + M2(0, 4) * Ry + M2(0, 5) * Rz;
        double Nxy = M2(0, 1) * Rx + M2(0, 3) * Ry + M2(0, 4) * Rz;
        double Nyx = M2(1, 0) * Rx + M2(1, 1) * Ry + M2(1, 2) * Rz;
#undef M2
        double a7 = 7.5 * iR7, a5 = 1.5 * iR5, b5 = 3 * iR5;
        vx += -a7 * (Ry * Q[2] - Rz * Q[1]) + a5 * (Ry * tr[2] - Rz * tr[1]) - b5 * (Nyz - Nzy);
        vy += -a7 * (Rz * Q[0] - Rx * Q[2]) + a5 * (Rz * tr[0] - Rx * tr[2]) - b5 * (Nzx - Nxz);
        vz += -a7 * (Rx * Q[1] - Ry * Q[0]) + a5 * (Rx * tr[1] - Ry * tr[0]) - b5 * (Nxy - Nyx);
        u += vx;
        v += vy;
        w += vz;
    }
#undef F
    out[0] = u;
    out[1] = v;
    out[2] = w;
}

/* ---- the public calls ---- */

dmf_uvlm_tree *dmf_uvlm_tree_new(int maxpts, int maxeval, int nthreads)
{
    if (maxpts < 2) maxpts = 2;
    if (maxeval < 1) maxeval = 1;
    if (nthreads < 1) nthreads = 1;
    dmf_uvlm_tree *t = calloc(1, sizeof *t);
    if (!t) return NULL;
    t->maxseg = 2 * maxpts;
    t->maxeval = maxeval;
    t->nthreads = nthreads;
    t->maxcells = 2 * t->maxseg + 8;
    t->maxgroups = 2 * maxeval + 8;
    const size_t ms = (size_t)t->maxseg, me = (size_t)maxeval;
    int ok = 1;
#define AL(p, n) do { (p) = calloc((n), sizeof *(p)); ok &= (p) != NULL; } while (0)
    for (int d = 0; d < 3; d++) {
        AL(t->ua[d], ms); AL(t->ub[d], ms); AL(t->mid[d], ms); AL(t->sa[d], ms); AL(t->sb[d], ms);
        AL(t->tp[d], me); AL(t->tv[d], me);
    }
    AL(t->ug, ms); AL(t->ul2, ms); AL(t->sg, ms); AL(t->sl2, ms);
    AL(t->idx, ms > me ? ms : me); AL(t->tmp, ms > me ? ms : me); AL(t->tidx, me);
    AL(t->cells, (size_t)t->maxcells); AL(t->mom, (size_t)t->maxcells);
    AL(t->groups, (size_t)t->maxgroups); AL(t->leaves, (size_t)t->maxgroups);
    AL(t->scr, (size_t)nthreads);
    for (int i = 0; ok && i < nthreads; i++) {
        AL(t->scr[i].far, NCOEF * (size_t)t->maxcells);
        AL(t->scr[i].near, 8 * ms);
        AL(t->scr[i].stack, (size_t)t->maxcells);
    }
#undef AL
    if (!ok) { dmf_uvlm_tree_free(t); return NULL; }
    return t;
}

void dmf_uvlm_tree_free(dmf_uvlm_tree *t)
{
    if (!t) return;
    for (int d = 0; d < 3; d++) {
        free(t->ua[d]); free(t->ub[d]); free(t->mid[d]); free(t->sa[d]); free(t->sb[d]);
        free(t->tp[d]); free(t->tv[d]);
    }
    free(t->ug); free(t->ul2); free(t->sg); free(t->sl2);
    free(t->idx); free(t->tmp); free(t->tidx);
    free(t->cells); free(t->mom); free(t->groups); free(t->leaves);
    for (int i = 0; t->scr && i < t->nthreads; i++) {
        free(t->scr[i].far); free(t->scr[i].near); free(t->scr[i].stack);
    }
    free(t->scr);
    if (t->own_team) dmf_team_free(t->team);
    free(t);
}

/* The rms velocity (times 4 pi) at up to NSAMPLE of the points, by the
 * coarse criterion. */
static double reference_velocity(dmf_uvlm_tree *t, int npts, const double *px, const double *py,
                                 const double *pz, double core2)
{
    const mac coarse = {1, 0, 0};
    scratch *sc = &t->scr[0];
    int ns = npts < NSAMPLE ? npts : NSAMPLE;
    double sum = 0;
    for (int s = 0; s < ns; s++) {
        int i = (int)((long)s * npts / ns);
        double c[3] = {px[i], py[i], pz[i]}, v[3];
        int nf, nn;
        lists(t, c, 0, &coarse, sc, &nf, &nn);
        point_sum(sc->near, nn, t->maxseg, core2, sc->far, nf, t->maxcells, c[0], c[1], c[2], v);
        sum += v[0] * v[0] + v[1] * v[1] + v[2] * v[2];
    }
    return ns > 0 ? sqrt(sum / ns) : 0;
}

typedef struct {
    dmf_uvlm_tree *t;
    const mac *m;
    double core2;
} tree_call;

/* The velocities at target group g's points (thread tid's scratch). */
static void group_sum(void *arg, int g, int tid)
{
    const tree_call *c = arg;
    dmf_uvlm_tree *t = c->t;
    scratch *sc = &t->scr[tid];
    const node *G = &t->groups[t->leaves[g]];
    int nf, nn;
    lists(t, G->c, G->r, c->m, sc, &nf, &nn);
    for (int i = G->first; i < G->first + G->count; i++) {
        double r[3];
        point_sum(sc->near, nn, t->maxseg, c->core2, sc->far, nf, t->maxcells, t->tp[0][i], t->tp[1][i],
                  t->tp[2][i], r);
        for (int d = 0; d < 3; d++) t->tv[d][i] = INV4PI * r[d];
    }
    sc->direct += (long)nn * G->count;
    sc->expansions += (long)nf * G->count;
}

void dmf_uvlm_tree_use_team(dmf_uvlm_tree *t, dmf_team *team)
{
    if (t->own_team) dmf_team_free(t->team);
    t->team = team;
    t->own_team = 0;
}

int dmf_uvlm_tree_induce(dmf_uvlm_tree *t, const dmf_uvlm_lattice *lat, double tol, int npts,
                         const double *px, const double *py, const double *pz, double *u,
                         double *v, double *w)
{
    for (int i = 0; i < npts; i++) u[i] = v[i] = w[i] = 0;
    memset(&t->stats, 0, sizeof t->stats);
    const int np = lat->nrows * lat->ncols;
    if (npts < 0 || npts > t->maxeval || np > t->maxseg / 2 || !(tol >= 0)) return DMF_UVLM_EINVAL;
    if (np < 2 || npts == 0) return 0;
    int ns = gather_segments(t, lat);
    if (ns == 0) return 0;
    build_sources(t, ns);
    build_groups(t, npts, px, py, pz);
    const double core2 = lat->core2 > 0 ? lat->core2 : 0;
    double vref = tol > 0 ? reference_velocity(t, npts, px, py, pz, core2) : 0;
    const mac m = {0, isfinite(vref) ? 0.5 * tol * vref : 0, sqrt(core2)};
    const int par = t->nthreads > 1 && (double)npts * ns > 3e4;
    if (par && !t->team) {
        t->team = dmf_team_new(t->nthreads - 1);
        t->own_team = 1;
    }
    tree_call call = {t, &m, core2};
    for (int k = 0; k < t->nthreads; k++) t->scr[k].direct = t->scr[k].expansions = 0;
    dmf_team_for(t->team, par ? t->nthreads : 1, t->nleaves, 1, group_sum, &call);
    long direct = 0, expansions = 0;
    for (int k = 0; k < t->nthreads; k++) {
        direct += t->scr[k].direct;
        expansions += t->scr[k].expansions;
    }
    for (int i = 0; i < npts; i++) {
        int j = t->tidx[i];
        u[j] = t->tv[0][i]; v[j] = t->tv[1][i]; w[j] = t->tv[2][i];
    }
    t->stats = (dmf_uvlm_tree_stats){ns, t->ncells, direct, expansions};
    return 0;
}

void dmf_uvlm_tree_get_stats(const dmf_uvlm_tree *t, dmf_uvlm_tree_stats *st) { *st = t->stats; }
