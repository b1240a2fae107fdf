/* uvlm_tree.h - a Barnes-Hut tree code for the velocity induced by a
 * vortex lattice (dmf_uvlm_lattice, uvlm.h) at many points: the free wake's
 * velocities at its own points in O(N log N) instead of the direct O(N^2)
 * sum of dmf_uvlm_induce.
 *
 * Method (src/aero/uvlm_tree.c).  The lattice's vortex segments are sorted
 * into an octree by their midpoints; each cell keeps the multipole moments
 * of its segments' vector potential A = 1/(4 pi) sum G int dl / |P - x|
 * about its centre - monopole (sum G dl), dipole and quadrupole - so that
 * the velocity v = curl A of a distant cell is a few dozen multiply-adds.
 * The evaluation points are sorted into groups of a second octree; for each
 * group the source tree is walked once: a cell is accepted (its expansion
 * used) when its estimated error at the nearest point of the group,
 *     (B3 / rho^2 + S core) / (pi rho^3)
 * is at most tol * Vref / 2.  B3 = sum |G| l s^3 bounds the truncation
 * (4/(4 pi) B3 / rho^5 is the Taylor remainder of one cell), S core the
 * core the expansion lacks (S = sum |G| l; a point at the core radius from
 * a segment's line sees its velocity halved by the core, a difference of
 * at most S core / (8 pi rho^3)); the factors 8 on the core term and 1/2
 * on the whole were fitted on the tests' rolled wake, where the cells'
 * errors add up.  rho is the distance from the group to the cell's
 * enclosing sphere.  A cell not accepted is opened, down to leaves summed
 * directly with the same regularized kernel as dmf_uvlm_induce.  Vref is
 * the rms velocity at up to 32 of the points (a coarse pass).
 * Measured (tests/unit/test_uvlm_tree.c): the largest error at any point,
 * over the rms velocity, stays below tol and falls with it; tol = 0 opens
 * every cell, the direct sum to round-off.
 *
 * Memory: every pool is sized by dmf_uvlm_tree_new; dmf_uvlm_tree_induce
 * allocates nothing.  Deterministic: each point is summed by one thread in
 * an order fixed by the inputs, so the results do not depend on the number
 * of threads.  Not re-entrant: one caller at a time. */
#ifndef DMF_UVLM_TREE_H
#define DMF_UVLM_TREE_H

#include "dmf/team.h"
#include "dmf/uvlm.h"

#define DMF_UVLM_TREE_TOL 1e-4 /* the default relative error */
/* The free wake takes the tree code from this many lattice points on; below
 * it the exact direct sum is faster (measured on this project's 2-core
 * machine, flapping, 2 threads: tree / direct 1.30 at 1428 points (the
 * drone's 4 x 20, 62 rows), 0.99 at 2170, 0.70 at 2952, 0.43 at 5494). */
#define DMF_UVLM_TREE_MIN_POINTS 2000

typedef struct dmf_uvlm_tree dmf_uvlm_tree;

/* A tree for lattices of up to maxpts points and up to maxeval evaluation
 * points, evaluated by up to nthreads threads (< 1: one).  NULL when out of
 * memory. */
dmf_uvlm_tree *dmf_uvlm_tree_new(int maxpts, int maxeval, int nthreads);
/* The threads the tree's calls share with other work (the solver's
 * kernel: dmf_uvlm_work_team), instead of a team of its own; t does not
 * free it. */
void dmf_uvlm_tree_use_team(dmf_uvlm_tree *t, dmf_team *team);
void dmf_uvlm_tree_free(dmf_uvlm_tree *t);

/* Velocity (u, v, w) induced at npts points by the lattice, like
 * dmf_uvlm_induce, to the relative error tol >= 0 (above).  0, or
 * DMF_UVLM_EINVAL when the sizes exceed those of dmf_uvlm_tree_new or tol
 * is not >= 0 (the outputs are then zero). */
int dmf_uvlm_tree_induce(dmf_uvlm_tree *t, const dmf_uvlm_lattice *lat, double tol, int npts,
                         const double *px, const double *py, const double *pz, double *u,
                         double *v, double *w);

/* Work of the last call: segments, cells, interactions summed directly
 * and by expansion (for benchmarks). */
typedef struct {
    long segments, cells, direct, expansions;
} dmf_uvlm_tree_stats;
void dmf_uvlm_tree_get_stats(const dmf_uvlm_tree *t, dmf_uvlm_tree_stats *st);

#endif
