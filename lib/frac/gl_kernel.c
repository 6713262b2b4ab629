/* SPDX-License-Identifier: MIT */
/* The GL far sums (frac_impl.h), per instruction set. Lane l of sum q takes
 * the history entries m = l (mod 8); the lanes are added in one fixed tree,
 * so the AVX2 and AVX-512 builds give the same bits. Each history vector is
 * loaded once and used for all FD_GL_BLOCK sums; their coefficient windows
 * overlap, so the pass streams each array once per block of steps. */
#include "frac_impl.h"

#include <math.h>

#define LANES 8

/* One lane-group step: the 8 sums at history entries m .. m + 7 (or fewer). */
#define FD_GL_LANE(MULADD, l, m)                                                                \
    do {                                                                                       \
        const double h_ = hist[(m) + (l)];                                                     \
        a0[l] = MULADD(h_, win[(m) + (l)], a0[l]);                                             \
        a1[l] = MULADD(h_, win[(m) + (l) - 1], a1[l]);                                         \
        a2[l] = MULADD(h_, win[(m) + (l) - 2], a2[l]);                                         \
        a3[l] = MULADD(h_, win[(m) + (l) - 3], a3[l]);                                         \
        a4[l] = MULADD(h_, win[(m) + (l) - 4], a4[l]);                                         \
        a5[l] = MULADD(h_, win[(m) + (l) - 5], a5[l]);                                         \
        a6[l] = MULADD(h_, win[(m) + (l) - 6], a6[l]);                                         \
        a7[l] = MULADD(h_, win[(m) + (l) - 7], a7[l]);                                         \
    } while (0)

#define FD_GL_FAR(SUFFIX, ATTR, MULADD)                                                         \
    ATTR static void gl_far_##SUFFIX(size_t len, const double *restrict hist,                  \
                                     const double *restrict win, double far[FD_GL_BLOCK])      \
    {                                                                                          \
        double a0[LANES] = {0}, a1[LANES] = {0}, a2[LANES] = {0}, a3[LANES] = {0};             \
        double a4[LANES] = {0}, a5[LANES] = {0}, a6[LANES] = {0}, a7[LANES] = {0};             \
        size_t m = 0;                                                                          \
        for (; m + LANES <= len; m += LANES)                                                   \
            for (size_t l = 0; l < LANES; ++l)                                                 \
                FD_GL_LANE(MULADD, l, m);                                                      \
        for (size_t l = 0; m + l < len; ++l)                                                   \
            FD_GL_LANE(MULADD, l, m);                                                          \
        const double *acc[FD_GL_BLOCK] = {a0, a1, a2, a3, a4, a5, a6, a7};                     \
        for (size_t q = 0; q < FD_GL_BLOCK; ++q) {                                             \
            const double *a = acc[q];                                                          \
            far[q] = ((a[0] + a[4]) + (a[2] + a[6])) + ((a[1] + a[5]) + (a[3] + a[7]));        \
        }                                                                                      \
    }

FD_SIMD_KERNELS(FD_GL_FAR)

void fd__gl_far_sums(fd_simd simd, size_t len, const double *hist, const double *win,
                     double far[FD_GL_BLOCK])
{
    FD_SIMD_CALL(simd, gl_far, len, hist, win, far);
}
