/* SPDX-License-Identifier: MIT */
/* W lanes of the Duffing shape's steps (lanes_kernel.h). Each function is
 * its scalar twin in duffing_kernel.c with every scalar turned into W
 * values: keep the two in step when changing either. */
#include "lanes_kernel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "bank_kernel.h"
#include "split_kernel.h"

#define PARTIALS 8 /* bank_kernel.c's lanes: state j goes to partial j % 8 */

size_t fd__lanes_width(fd_simd simd)
{
    const char *want = getenv("FRACDAMP_LANES");
    if (want && (!strcmp(want, "1") || !strcmp(want, "2") || !strcmp(want, "4") ||
                 !strcmp(want, "8")))
        return (size_t)atoi(want);
    return simd == FD_SIMD_AVX512 ? 8 : simd == FD_SIMD_AVX2 ? 4 : 1;
}

void fd__lanes_spread(const fd_syskernel *k, size_t W, const double *z, double *Z)
{
    for (size_t i = 0; i < k->dim; ++i)
        for (size_t w = 0; w < W; ++w)
            Z[i * W + w] = z[i];
}

/* The fused passes of bank_kernel.c over W lanes: dots[s W + w] =
 * sum_j coef_s,j U[j W + w] in bank_dots's partials and tree, and
 * U <- R U + B1 s1 + B2 s2 + B3 s3 + last in bank_update's order. */
#define FD_LANES_PASSES(SUFFIX, ATTR, MULADD)                                                  \
    ATTR static void lanes_dots_##SUFFIX(size_t n, size_t W, const double *restrict u,        \
                                         const double *restrict coef, double *restrict dots)   \
    {                                                                                          \
        double acc[4][PARTIALS][FD_LANES_MAX];                                                 \
        for (size_t s = 0; s < 4; ++s)                                                         \
            for (size_t l = 0; l < PARTIALS; ++l)                                              \
                for (size_t w = 0; w < FD_LANES_MAX; ++w)                                      \
                    acc[s][l][w] = 0.0;                                                        \
        for (size_t j = 0; j < n; ++j) {                                                       \
            const size_t l = j % PARTIALS;                                                     \
            const double *restrict uj = u + j * W;                                             \
            const double c1 = coef[j], c2 = coef[n + j], c3 = coef[2 * n + j],                 \
                         c4 = coef[3 * n + j];                                                 \
            for (size_t w = 0; w < W; ++w) {                                                   \
                acc[0][l][w] = MULADD(c1, uj[w], acc[0][l][w]);                                \
                acc[1][l][w] = MULADD(c2, uj[w], acc[1][l][w]);                                \
                acc[2][l][w] = MULADD(c3, uj[w], acc[2][l][w]);                                \
                acc[3][l][w] = MULADD(c4, uj[w], acc[3][l][w]);                                \
            }                                                                                  \
        }                                                                                      \
        for (size_t s = 0; s < 4; ++s)                                                         \
            for (size_t w = 0; w < W; ++w) {                                                   \
                double(*a)[FD_LANES_MAX] = acc[s];                                             \
                dots[s * W + w] = ((a[0][w] + a[4][w]) + (a[2][w] + a[6][w])) +                \
                                  ((a[1][w] + a[5][w]) + (a[3][w] + a[7][w]));                 \
            }                                                                                  \
    }                                                                                          \
    ATTR static void lanes_update_##SUFFIX(size_t n, size_t W, double *restrict u,            \
                                           const double *restrict coef,                        \
                                           const double *restrict s1,                          \
                                           const double *restrict s2,                          \
                                           const double *restrict s3,                          \
                                           const double *restrict last)                        \
    {                                                                                          \
        for (size_t j = 0; j < n; ++j) {                                                       \
            const double r = coef[4 * n + j], b1 = coef[5 * n + j], b2 = coef[6 * n + j],      \
                         b3 = coef[7 * n + j];                                                 \
            double *restrict uj = u + j * W;                                                   \
            for (size_t w = 0; w < W; ++w) {                                                   \
                double acc = MULADD(b3, s3[w], last[w]);                                       \
                acc = MULADD(b2, s2[w], acc);                                                  \
                acc = MULADD(b1, s1[w], acc);                                                  \
                uj[w] = MULADD(r, uj[w], acc);                                                 \
            }                                                                                  \
        }                                                                                      \
    }

FD_SIMD_KERNELS(FD_LANES_PASSES)

#ifdef FD_SIMD_X86
#include <immintrin.h>

/* A full vector of lanes (8 in a 512-bit, 4 in a 256-bit register): the
 * same FMAs as above with the partial sums held in registers - two dot
 * products per pass (16 of AVX-512's 32 registers) or one (8 of AVX2's
 * 16). */
#define FD_LANES_VECTOR(SUFFIX, ATTR, VEC, SET1, LOAD, STORE, FMADD, ADD, PER_PASS)              \
    ATTR static void lanes_dots_full_##SUFFIX(size_t n, const double *restrict u,              \
                                              const double *restrict coef,                     \
                                              double *restrict dots)                           \
    {                                                                                          \
        const size_t W = sizeof(VEC) / sizeof(double);                                         \
        for (size_t s0 = 0; s0 < 4; s0 += PER_PASS) {                                          \
            VEC acc[PER_PASS][PARTIALS];                                                       \
            for (size_t s = 0; s < PER_PASS; ++s)                                              \
                for (size_t l = 0; l < PARTIALS; ++l)                                          \
                    acc[s][l] = SET1(0.0);                                                     \
            size_t j = 0;                                                                      \
            for (; j + PARTIALS <= n; j += PARTIALS)                                           \
                for (size_t l = 0; l < PARTIALS; ++l) {                                        \
                    const VEC uj = LOAD(u + (j + l) * W);                                      \
                    for (size_t s = 0; s < PER_PASS; ++s)                                      \
                        acc[s][l] = FMADD(SET1(coef[(s0 + s) * n + j + l]), uj, acc[s][l]);    \
                }                                                                              \
            for (size_t l = 0; j + l < n; ++l) {                                               \
                const VEC uj = LOAD(u + (j + l) * W);                                          \
                for (size_t s = 0; s < PER_PASS; ++s)                                          \
                    acc[s][l] = FMADD(SET1(coef[(s0 + s) * n + j + l]), uj, acc[s][l]);        \
            }                                                                                  \
            for (size_t s = 0; s < PER_PASS; ++s) {                                            \
                const VEC *a = acc[s];                                                         \
                STORE(dots + (s0 + s) * W,                                                     \
                      ADD(ADD(ADD(a[0], a[4]), ADD(a[2], a[6])),                               \
                          ADD(ADD(a[1], a[5]), ADD(a[3], a[7]))));                             \
            }                                                                                  \
        }                                                                                      \
    }                                                                                          \
    ATTR static void lanes_update_full_##SUFFIX(size_t n, double *restrict u,                 \
                                                const double *restrict coef,                   \
                                                const double *restrict s1,                     \
                                                const double *restrict s2,                     \
                                                const double *restrict s3,                     \
                                                const double *restrict last)                   \
    {                                                                                          \
        const size_t W = sizeof(VEC) / sizeof(double);                                         \
        const VEC v1 = LOAD(s1), v2 = LOAD(s2), v3 = LOAD(s3), c = LOAD(last);                 \
        for (size_t j = 0; j < n; ++j) {                                                       \
            VEC acc = FMADD(SET1(coef[7 * n + j]), v3, c);                                     \
            acc = FMADD(SET1(coef[6 * n + j]), v2, acc);                                       \
            acc = FMADD(SET1(coef[5 * n + j]), v1, acc);                                       \
            STORE(u + j * W, FMADD(SET1(coef[4 * n + j]), LOAD(u + j * W), acc));              \
        }                                                                                      \
    }

FD_LANES_VECTOR(avx512, FD_TARGET_AVX512, __m512d, _mm512_set1_pd, _mm512_loadu_pd,
                _mm512_storeu_pd, _mm512_fmadd_pd, _mm512_add_pd, 2)
FD_LANES_VECTOR(avx2, FD_TARGET_AVX2, __m256d, _mm256_set1_pd, _mm256_loadu_pd,
                _mm256_storeu_pd, _mm256_fmadd_pd, _mm256_add_pd, 1)
#endif

static void lanes_dots(fd_simd simd, size_t n, size_t W, const double *u, const double *coef,
                       double *dots)
{
#ifdef FD_SIMD_X86
    if (simd == FD_SIMD_AVX512 && W == 8) {
        lanes_dots_full_avx512(n, u, coef, dots);
        return;
    }
    if (simd >= FD_SIMD_AVX2 && W == 4) {
        lanes_dots_full_avx2(n, u, coef, dots);
        return;
    }
#endif
    FD_SIMD_CALL(simd, lanes_dots, n, W, u, coef, dots);
}

static void lanes_update(fd_simd simd, size_t n, size_t W, double *u, const double *coef,
                         const double *s1, const double *s2, const double *s3,
                         const double *last)
{
#ifdef FD_SIMD_X86
    if (simd == FD_SIMD_AVX512 && W == 8) {
        lanes_update_full_avx512(n, u, coef, s1, s2, s3, last);
        return;
    }
    if (simd >= FD_SIMD_AVX2 && W == 4) {
        lanes_update_full_avx2(n, u, coef, s1, s2, s3, last);
        return;
    }
#endif
    FD_SIMD_CALL(simd, lanes_update, n, W, u, coef, s1, s2, s3, last);
}

/* duffing_kernel.c's duffing_accel, the same operations, on the model's
 * constants copied out of the kernel (so that the compiler sees that the
 * lanes' stores do not change them, and runs the lanes in vectors). */
typedef struct lanes_model {
    double load_p, c, k_elastic, d0, k_viscous, spring_k, spring_e3, mass;
} lanes_model;

static inline lanes_model model_of(const fd_syskernel *k)
{
    const fd_sk_bank *bk = &k->bank[0];
    return (lanes_model){k->load_p[0], bk->c,       bk->k_elastic,  bk->d0,
                         bk->k_viscous, k->spring_k, k->spring_e3, k->mass[0]};
}

static inline __attribute__((always_inline)) double accel(const lanes_model *m, double w,
                                                          double x, double v, double S)
{
    double acc = m->load_p * w;
    acc -= m->c * (S + m->k_elastic * (x - m->d0) + m->k_viscous * v);
    acc -= (m->spring_k + m->spring_e3 * x * x) * x;
    return acc / m->mass;
}

/* Per-lane work of a step: the dots (4 W) and the stage values the update
 * reads (4 W). */
typedef struct lanes_work {
    double d[4 * FD_LANES_MAX];
    double s1[FD_LANES_MAX], s2[FD_LANES_MAX], s3[FD_LANES_MAX], last[FD_LANES_MAX];
} lanes_work;

static inline __attribute__((always_inline)) void rk4_lanes_body(const fd_syskernel *k,
                                                                  size_t W, double h,
                                                                  const double *restrict w,
                                                                  double *Z)
{
    const fd_sk_bank *bk = &k->bank[0];
    double *restrict X = Z, *restrict V = Z + W, *U = Z + 2 * W;
    lanes_work t;
    lanes_dots(k->simd, bk->n, W, U, bk->coef, t.d);
    const lanes_model m = model_of(k);
    const double half = 0.5 * h, sixth = h / 6.0, sum0 = bk->sum[0], sum1 = bk->sum[1],
                 sum2 = bk->sum[2];
    const double *restrict d = t.d;
    for (size_t l = 0; l < W; ++l) {
        const double x = X[l], v = V[l];
        const double a1 = accel(&m, w[l], x, v, d[l]);
        const double x2 = x + half * v, v2 = v + half * a1;
        const double a2 = accel(&m, w[W + l], x2, v2, d[W + l] + half * v * sum0);
        const double x3 = x + half * v2, v3 = v + half * a2;
        const double a3 = accel(&m, w[W + l], x3, v3,
                                d[2 * W + l] + half * v2 * sum0 - 0.25 * h * h * v * sum1);
        const double x4 = x + h * v3, v4 = v + h * a3;
        const double s4 = d[3 * W + l] + h * v3 * sum0 - half * h * v2 * sum1 +
                          0.25 * h * h * h * v * sum2;
        const double a4 = accel(&m, w[2 * W + l], x4, v4, s4);
        t.s1[l] = v;
        t.s2[l] = v2;
        t.s3[l] = v3;
        t.last[l] = sixth * v4;
        X[l] = x + sixth * (v + 2.0 * (v2 + v3) + v4);
        V[l] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4);
    }
    lanes_update(k->simd, bk->n, W, U, bk->coef, t.s1, t.s2, t.s3, t.last);
}

static inline __attribute__((always_inline)) void etd4_lanes_body(const fd_syskernel *k,
                                                                   size_t W, double h,
                                                                   const double *restrict w,
                                                                   double *Z)
{
    const fd_sk_bank *bk = &k->bank[0];
    double *restrict X = Z, *restrict V = Z + W, *U = Z + 2 * W;
    lanes_work t;
    lanes_dots(k->simd, bk->n, W, U, bk->coef, t.d);
    const lanes_model m = model_of(k);
    const double half = 0.5 * h, sixth = h / 6.0, sum0 = bk->sum[0], sum1 = bk->sum[1];
    const double *restrict d = t.d;
    for (size_t l = 0; l < W; ++l) {
        const double x = X[l], v = V[l];
        const double acc_u = accel(&m, w[l], x, v, d[l]);
        const double xa = x + half * v, va = v + half * acc_u;
        const double acc_a = accel(&m, w[W + l], xa, va, d[W + l] + v * sum0);
        const double xb = x + half * va, vb = v + half * acc_a;
        const double acc_b = accel(&m, w[W + l], xb, vb, d[W + l] + va * sum0);
        const double xc = x + h * vb, vc = v + h * acc_b;
        const double acc_c =
            accel(&m, w[2 * W + l], xc, vc, d[2 * W + l] + v * sum1 + 2.0 * vb * sum0);
        X[l] = x + sixth * (v + 2.0 * (va + vb) + vc);
        V[l] = v + sixth * (acc_u + 2.0 * (acc_a + acc_b) + acc_c);
        t.s1[l] = v;
        t.s2[l] = va + vb;
        t.s3[l] = vc;
        t.last[l] = 0.0;
    }
    lanes_update(k->simd, bk->n, W, U, bk->coef, t.s1, t.s2, t.s3, t.last);
}

static inline __attribute__((always_inline)) void split_lanes_body(fd_syskernel *k, size_t W,
                                                                    double h,
                                                                    const double *restrict w,
                                                                    double *Z)
{
    const fd_sk_bank *bk = &k->bank[0];
    double *restrict X = Z, *restrict V = Z + W, *U = Z + 2 * W;
    double *restrict Q = U + bk->n * W;
    lanes_work t;
    const lanes_model m = model_of(k);
    const double m0[3] = {bk->moment[0], bk->moment[3], bk->moment[6]},
                 m1[3] = {bk->moment[1], bk->moment[4], bk->moment[7]},
                 m2[3] = {bk->moment[2], bk->moment[5], bk->moment[8]};
    /* fd__split_previous per lane. */
    double prev[3][FD_LANES_MAX];
    for (int c = 0; c < 3; ++c)
        for (size_t l = 0; l < W; ++l)
            prev[c][l] = m0[c] * Q[l] + m1[c] * Q[W + l] + m2[c] * Q[2 * W + l];
    lanes_dots(k->simd, bk->n, W, U, bk->coef, t.d);
    const double half = 0.5 * h, sixth = h / 6.0, oma = bk->one_minus_a;
    const double lam1 = bk->lambda[1], lam2 = bk->lambda[2];
    const double *restrict d = t.d;
    double g1[FD_LANES_MAX];
    for (size_t l = 0; l < W; ++l) {
        const double x = X[l], v = V[l];
        /* fd__split_force at stages 1 .. 4 (c = 0, 1, 1, 2). */
        const double a1 = accel(&m, w[l], x, v, d[l] + prev[0][l]);
        const double x2 = x + half * v, v2 = v + half * a1;
        const double a2 =
            accel(&m, w[W + l], x2, v2, d[W + l] + prev[1][l] + lam1 * (oma * v + v2));
        const double x3 = x + half * v2, v3 = v + half * a2;
        const double a3 =
            accel(&m, w[W + l], x3, v3, d[W + l] + prev[1][l] + lam1 * (oma * v + v3));
        const double x4 = x + h * v3, v4 = v + h * a3;
        const double a4 = accel(&m, w[2 * W + l], x4, v4,
                                d[2 * W + l] + prev[2][l] + lam2 * (oma * v + v4));
        X[l] = x + sixth * (v + 2.0 * (v2 + v3) + v4);
        V[l] = v + sixth * (a1 + 2.0 * (a2 + a3) + a4);
        t.s1[l] = v; /* the step's rate d1, for the quadratic */
        g1[l] = a1;
        t.last[l] = 0.0;
    }
    /* fd__split_finish: the previous step into U, this one into Q. */
    lanes_update(k->simd, bk->n, W, U, bk->coef, Q, Q + W, Q + 2 * W, t.last);
    for (size_t l = 0; l < W; ++l) {
        const double d1 = t.s1[l];
        Q[l] = d1;
        Q[W + l] = g1[l];
        Q[2 * W + l] = (V[l] - d1 - h * g1[l]) / (h * h);
        Q[3 * W + l] = h;
    }
}

/* The stage chains compiled per instruction set, so that the compiler can
 * run the lanes' scalar operations in vectors (no FMA contraction: the
 * same bits). */
#define FD_LANES_STEPS(SUFFIX, ATTR, MULADD)                                                   \
    ATTR static void rk4_lanes_##SUFFIX(const fd_syskernel *k, size_t W, double h,            \
                                        const double *w, double *Z)                            \
    {                                                                                          \
        rk4_lanes_body(k, W, h, w, Z);                                                         \
    }                                                                                          \
    ATTR static void etd4_lanes_##SUFFIX(const fd_syskernel *k, size_t W, double h,           \
                                         const double *w, double *Z)                           \
    {                                                                                          \
        etd4_lanes_body(k, W, h, w, Z);                                                        \
    }                                                                                          \
    ATTR static void split_lanes_##SUFFIX(fd_syskernel *k, size_t W, double h,                \
                                          const double *w, double *Z)                          \
    {                                                                                          \
        split_lanes_body(k, W, h, w, Z);                                                       \
    }

FD_SIMD_KERNELS(FD_LANES_STEPS)

fd_status fd__lanes_step(fd_syskernel *k, size_t W, double h, const double *w, double *Z)
{
    fd_sk_bank *bk = &k->bank[0];
    if (bk->split) {
        /* fd__syskernel_step's split_begin, from lane 0's previous step
         * length (every lane took the same steps). */
        const double hp = Z[(2 + bk->n + 3) * W];
        fd_status st = fd__syskernel_prepare(k, h, hp);
        if (st != FD_OK)
            return st;
        FD_SIMD_CALL(k->simd, split_lanes, k, W, h, w, Z);
        return FD_OK;
    }
    fd_status st = fd__syskernel_prepare(k, h, 0.0);
    if (st != FD_OK)
        return st;
    if (k->scheme == FD_SK_RK4)
        FD_SIMD_CALL(k->simd, rk4_lanes, k, W, h, w, Z);
    else
        FD_SIMD_CALL(k->simd, etd4_lanes, k, W, h, w, Z);
    return FD_OK;
}
