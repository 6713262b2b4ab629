/* SPDX-License-Identifier: MIT */
#include "bank_kernel.h"

#include <math.h>

/* The two passes, written once and compiled per instruction set. Lane l of
 * each dot product accumulates the states j = l (mod 8) and the lanes are
 * added in one fixed tree, so the AVX2 and AVX-512 builds (both with FMA)
 * give the same bits; the generic build (no FMA) rounds differently. */
#define LANES 8

#define FD_BANK_PASSES(SUFFIX, ATTR, MULADD)                                                    \
    ATTR static void bank_dots_##SUFFIX(size_t n, const double *restrict u,                   \
                                        const double *restrict coef, double dots[4])           \
    {                                                                                          \
        const double *restrict w1 = coef, *restrict w2 = coef + n, *restrict w3 = coef + 2 * n, \
                               *restrict w4 = coef + 3 * n;                                    \
        double a1[LANES] = {0}, a2[LANES] = {0}, a3[LANES] = {0}, a4[LANES] = {0};             \
        size_t j = 0;                                                                          \
        for (; j + LANES <= n; j += LANES)                                                     \
            for (size_t l = 0; l < LANES; ++l) {                                               \
                a1[l] = MULADD(w1[j + l], u[j + l], a1[l]);                                    \
                a2[l] = MULADD(w2[j + l], u[j + l], a2[l]);                                    \
                a3[l] = MULADD(w3[j + l], u[j + l], a3[l]);                                    \
                a4[l] = MULADD(w4[j + l], u[j + l], a4[l]);                                    \
            }                                                                                  \
        for (size_t l = 0; j + l < n; ++l) {                                                   \
            a1[l] = MULADD(w1[j + l], u[j + l], a1[l]);                                        \
            a2[l] = MULADD(w2[j + l], u[j + l], a2[l]);                                        \
            a3[l] = MULADD(w3[j + l], u[j + l], a3[l]);                                        \
            a4[l] = MULADD(w4[j + l], u[j + l], a4[l]);                                        \
        }                                                                                      \
        double *acc[4] = {a1, a2, a3, a4};                                                     \
        for (int s = 0; s < 4; ++s) {                                                          \
            const double *a = acc[s];                                                          \
            dots[s] = ((a[0] + a[4]) + (a[2] + a[6])) + ((a[1] + a[5]) + (a[3] + a[7]));       \
        }                                                                                      \
    }                                                                                          \
    ATTR static void bank_update_##SUFFIX(size_t n, double *restrict u,                       \
                                          const double *restrict coef, double v, double v2,    \
                                          double v3, double last)                              \
    {                                                                                          \
        const double *restrict r = coef + 4 * n, *restrict b1 = coef + 5 * n,                  \
                               *restrict b2 = coef + 6 * n, *restrict b3 = coef + 7 * n;       \
        for (size_t j = 0; j < n; ++j) {                                                       \
            double acc = MULADD(b3[j], v3, last);                                              \
            acc = MULADD(b2[j], v2, acc);                                                      \
            acc = MULADD(b1[j], v, acc);                                                       \
            u[j] = MULADD(r[j], u[j], acc);                                                    \
        }                                                                                      \
    }

FD_SIMD_KERNELS(FD_BANK_PASSES)

void fd__bank_rk4_init(fd_bank_rk4 *k, size_t n, double *coef)
{
    k->n = n;
    k->simd = fd__simd_select();
    k->h = 0.0;
    k->coef = coef;
    k->sw = k->swr = k->swr2 = 0.0;
}

/* Stage polynomials for step h (see the header): with z = r h,
 *   U2 = (1 - z/2) u + (h/2) v
 *   U3 = p3 u + (h/2) V2 - (r h^2/4) v,                    p3 = 1 - z/2 + z^2/4
 *   U4 = p4 u + h V3 - (r h^2/2) V2 + (r^2 h^3/4) v,       p4 = 1 - z p3
 *   u+ = R u + (h/6) [p4 v + (2 - z + z^2/2) V2 + (2 - z) V3 + V4],
 *   R = 1 - z + z^2/2 - z^3/6 + z^4/24. */
static void bank_prepare(fd_bank_rk4 *k, const fd_bank_system *sys, double h)
{
    const size_t n = k->n;
    double *c = k->coef, sw = 0.0, swr = 0.0, swr2 = 0.0;
    for (size_t j = 0; j < n; ++j) {
        const double w = sys->weight[j], r = sys->rate[j], z = r * h;
        const double p3 = 1.0 - 0.5 * z + 0.25 * z * z, p4 = 1.0 - z * p3;
        c[j] = w;
        c[n + j] = w * (1.0 - 0.5 * z);
        c[2 * n + j] = w * p3;
        c[3 * n + j] = w * p4;
        c[4 * n + j] = 1.0 - z * (1.0 - z * (0.5 - z * (1.0 / 6.0 - z / 24.0)));
        c[5 * n + j] = h / 6.0 * p4;
        c[6 * n + j] = h / 6.0 * (2.0 - z + 0.5 * z * z);
        c[7 * n + j] = h / 6.0 * (2.0 - z);
        sw += w;
        swr += w * r;
        swr2 += w * r * r;
    }
    k->sw = sw;
    k->swr = swr;
    k->swr2 = swr2;
    k->h = h;
}

void fd__bank_dots(fd_simd simd, size_t n, const double *u, const double *coef, double dots[4])
{
    FD_SIMD_CALL(simd, bank_dots, n, u, coef, dots);
}

void fd__bank_update(fd_simd simd, size_t n, double *u, const double *coef, double s1,
                     double s2, double s3, double c)
{
    FD_SIMD_CALL(simd, bank_update, n, u, coef, s1, s2, s3, c);
}

/* x'' for the bank force S (= sum_j w_j U_j at this stage); the same
 * expression as fd__bank_accel. */
double fd__bank_stage_accel(const fd_bank_system *sys, double load, double x, double v,
                            double S)
{
    const double dax = S + sys->k_elastic * (x - sys->x0) + sys->k_viscous * v;
    return load - sys->c * dax - (sys->omega0_sq + sys->eps * x * x) * x;
}

void fd__bank_rk4_step(fd_bank_rk4 *k, const fd_bank_system *sys, const double load[3],
                       double h, double *z)
{
    if (h != k->h)
        bank_prepare(k, sys, h);
    double *u = z + 2;
    double d[4];
    fd__bank_dots(k->simd, k->n, u, k->coef, d);
    const double x = z[0], v = z[1], half = 0.5 * h;
    const double a1 = fd__bank_stage_accel(sys, load[0], x, v, d[0]);
    const double x2 = x + half * v, v2 = v + half * a1;
    const double a2 = fd__bank_stage_accel(sys, load[1], x2, v2, d[1] + half * v * k->sw);
    const double x3 = x + half * v2, v3 = v + half * a2;
    const double s3 = d[2] + half * v2 * k->sw - 0.25 * h * h * v * k->swr;
    const double a3 = fd__bank_stage_accel(sys, load[1], x3, v3, s3);
    const double x4 = x + h * v3, v4 = v + h * a3;
    const double s4 = d[3] + h * v3 * k->sw - half * h * v2 * k->swr +
                      0.25 * h * h * h * v * k->swr2;
    const double a4 = fd__bank_stage_accel(sys, load[2], x4, v4, s4);
    const double sixth = h / 6.0;
    fd__bank_update(k->simd, k->n, u, k->coef, v, v2, v3, sixth * v4);
    z[0] = x + sixth * (v + 2.0 * (v2 + v3) + v4);
    z[1] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4);
}
