/* clones.h - DMF_CLONES: a function compiled for AVX-512, AVX2 and the
 * baseline, the best one the machine has picked when the program loads.
 * For loops the baseline build (SSE2) keeps two doubles wide.  C11 does
 * not contract a * b + c into a fused multiply-add, so the clones of a
 * loop without a reduction give the same bits. */
#ifndef DMF_AERO_CLONES_H
#define DMF_AERO_CLONES_H
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define DMF_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define DMF_CLONES
#endif
#endif
