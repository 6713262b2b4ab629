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

size_t fd__lanes_width(fd_simd simd, size_t states)
{
    const char *want = getenv("FRACDAMP_LANES");
    if (want && (!strcmp(want, "1") || !strcmp(want, "2") || !strcmp(want, "4") ||
                 !strcmp(want, "8") || !strcmp(want, "16")))
        return (size_t)atoi(want);
    if (simd == FD_SIMD_AVX512)
        return states <= FD_LANES_SMALL_BANK ? 16 : 8;
    return simd == FD_SIMD_AVX2 ? 4 : 1;
}

void fd__lanes_spread(const fd_syskernel *k, size_t W, const double *z, double *Z)
{
    const size_t n = k->banks ? k->bank[0].n : 0; /* the oscillator shape has none */
    for (size_t i = 0; i < k->dim; ++i)
        for (size_t w = 0; w < W; ++w) {
            const int in_bank = i >= 2 && i < 2 + n;
            Z[in_bank ? 2 * W + w * n + (i - 2) : i * W + w] = z[i];
        }
}

#ifdef FD_SIMD_X86
#include <immintrin.h>

/* r[i] = ((a_i[0] + a_i[4]) + (a_i[2] + a_i[6])) + ((a_i[1] + a_i[5]) +
 * (a_i[3] + a_i[7])) for i < 8: bank_dots's tree over its 8 partials, for
 * eight accumulators at once (additions commute exactly, so the operand
 * order within each sum does not matter). */
FD_TARGET_AVX512 static inline __m512d tree8_avx512(const __m512d a[8])
{
    /* Level 1, p_l = a[l] + a[l + 4]: two accumulators per vector. */
#define FD_HALVES(x, y)                                                                        \
    _mm512_add_pd(_mm512_shuffle_f64x2(x, y, 0x44), _mm512_shuffle_f64x2(x, y, 0xEE))
    const __m512d t02 = FD_HALVES(a[0], a[2]), t46 = FD_HALVES(a[4], a[6]),
                  t13 = FD_HALVES(a[1], a[3]), t57 = FD_HALVES(a[5], a[7]);
#undef FD_HALVES
    /* Level 2, (p0 + p2, p1 + p3) per accumulator: X holds a0 a2 a4 a6, Y
     * a1 a3 a5 a7, so that level 3's interleave puts result i in lane i. */
    const __m512d X = _mm512_add_pd(_mm512_shuffle_f64x2(t02, t46, 0x88),
                                    _mm512_shuffle_f64x2(t02, t46, 0xDD));
    const __m512d Y = _mm512_add_pd(_mm512_shuffle_f64x2(t13, t57, 0x88),
                                    _mm512_shuffle_f64x2(t13, t57, 0xDD));
    return _mm512_add_pd(_mm512_unpacklo_pd(X, Y), _mm512_unpackhi_pd(X, Y));
}

/* bank_dots for the G <= 4 lanes at u (lane l's bank at u + l n) at once:
 * each 8-state block of a coefficient row is loaded once for the G lanes,
 * and a lane's accumulator holds the partials j mod 8 in its elements, as
 * bank_dots's vector does. The tail is loaded masked (zeros: fma(0, 0,
 * acc) = acc, acc never being -0). dots[s W + l] for lane l. */
FD_TARGET_AVX512 static inline __attribute__((always_inline)) void
dots_group_avx512(size_t n, size_t G, size_t W, const double *restrict u,
                  const double *restrict coef, double *restrict dots)
{
    const size_t body = n - n % 8;
    const __mmask8 tail = (__mmask8)((1u << (n % 8)) - 1u);
    __m512d acc[4][4]; /* [dot][lane of the group]; unused lanes stay 0 */
    for (size_t s = 0; s < 4; ++s)
        for (size_t l = 0; l < 4; ++l)
            acc[s][l] = _mm512_setzero_pd();
    for (size_t j = 0; j < body; j += 8) {
        __m512d c[4];
        for (size_t s = 0; s < 4; ++s)
            c[s] = _mm512_loadu_pd(coef + s * n + j);
        for (size_t l = 0; l < G; ++l) {
            const __m512d x = _mm512_loadu_pd(u + l * n + j);
            for (size_t s = 0; s < 4; ++s)
                acc[s][l] = _mm512_fmadd_pd(c[s], x, acc[s][l]);
        }
    }
    if (tail) {
        __m512d c[4];
        for (size_t s = 0; s < 4; ++s)
            c[s] = _mm512_maskz_loadu_pd(tail, coef + s * n + body);
        for (size_t l = 0; l < G; ++l) {
            const __m512d x = _mm512_maskz_loadu_pd(tail, u + l * n + body);
            for (size_t s = 0; s < 4; ++s)
                acc[s][l] = _mm512_fmadd_pd(c[s], x, acc[s][l]);
        }
    }
    for (size_t s = 0; s < 4; s += 2) {
        const __m512d a[8] = {acc[s][0],     acc[s][1],     acc[s][2],     acc[s][3],
                              acc[s + 1][0], acc[s + 1][1], acc[s + 1][2], acc[s + 1][3]};
        const __m512d r = tree8_avx512(a);
        if (G == 4) { /* vector stores: the stage chain reads them as vectors */
            _mm256_storeu_pd(dots + s * W, _mm512_castpd512_pd256(r));
            _mm256_storeu_pd(dots + (s + 1) * W, _mm512_extractf64x4_pd(r, 1));
            continue;
        }
        double lane[8];
        _mm512_storeu_pd(lane, r);
        for (size_t l = 0; l < G; ++l) {
            dots[s * W + l] = lane[l];
            dots[(s + 1) * W + l] = lane[4 + l];
        }
    }
}

/* bank_update, in its order of FMAs, for the G <= 4 lanes at u; the
 * coefficient blocks are loaded once for the G lanes. */
FD_TARGET_AVX512 static inline __attribute__((always_inline)) void
update_group_avx512(size_t n, size_t G, double *restrict u, const double *restrict coef,
                    const double *restrict s1, const double *restrict s2,
                    const double *restrict s3, const double *restrict last)
{
    const double *restrict r = coef + 4 * n, *restrict b1 = coef + 5 * n,
                           *restrict b2 = coef + 6 * n, *restrict b3 = coef + 7 * n;
    const size_t body = n - n % 8;
    const __mmask8 tail = (__mmask8)((1u << (n % 8)) - 1u);
    __m512d v1[4], v2[4], v3[4], c[4];
    for (size_t l = 0; l < G; ++l) {
        v1[l] = _mm512_set1_pd(s1[l]);
        v2[l] = _mm512_set1_pd(s2[l]);
        v3[l] = _mm512_set1_pd(s3[l]);
        c[l] = _mm512_set1_pd(last[l]);
    }
    for (size_t j = 0; j < body; j += 8) {
        const __m512d R = _mm512_loadu_pd(r + j), B1 = _mm512_loadu_pd(b1 + j),
                      B2 = _mm512_loadu_pd(b2 + j), B3 = _mm512_loadu_pd(b3 + j);
        for (size_t l = 0; l < G; ++l) {
            double *restrict ul = u + l * n + j;
            __m512d acc = _mm512_fmadd_pd(B3, v3[l], c[l]);
            acc = _mm512_fmadd_pd(B2, v2[l], acc);
            acc = _mm512_fmadd_pd(B1, v1[l], acc);
            _mm512_storeu_pd(ul, _mm512_fmadd_pd(R, _mm512_loadu_pd(ul), acc));
        }
    }
    if (tail) {
        const __m512d R = _mm512_maskz_loadu_pd(tail, r + body),
                      B1 = _mm512_maskz_loadu_pd(tail, b1 + body),
                      B2 = _mm512_maskz_loadu_pd(tail, b2 + body),
                      B3 = _mm512_maskz_loadu_pd(tail, b3 + body);
        for (size_t l = 0; l < G; ++l) {
            double *restrict ul = u + l * n + body;
            __m512d acc = _mm512_fmadd_pd(B3, v3[l], c[l]);
            acc = _mm512_fmadd_pd(B2, v2[l], acc);
            acc = _mm512_fmadd_pd(B1, v1[l], acc);
            _mm512_mask_storeu_pd(ul, tail,
                                  _mm512_fmadd_pd(R, _mm512_maskz_loadu_pd(tail, ul), acc));
        }
    }
}

/* The W lanes in groups of 4, each group size a constant of its own copy. */
FD_TARGET_AVX512 static void lanes_dots_avx512(size_t n, size_t W, const double *u,
                                               const double *coef, double *dots)
{
    for (size_t g = 0; g < W; g += 4) {
        const double *ug = u + g * n;
        double *dg = dots + g;
        switch (W - g < 4 ? W - g : 4) {
        case 1: dots_group_avx512(n, 1, W, ug, coef, dg); break;
        case 2: dots_group_avx512(n, 2, W, ug, coef, dg); break;
        case 3: dots_group_avx512(n, 3, W, ug, coef, dg); break;
        default: dots_group_avx512(n, 4, W, ug, coef, dg); break;
        }
    }
}

FD_TARGET_AVX512 static void lanes_update_avx512(size_t n, size_t W, double *u,
                                                 const double *coef, const double *s1,
                                                 const double *s2, const double *s3,
                                                 const double *last)
{
    for (size_t g = 0; g < W; g += 4) {
        double *ug = u + g * n;
        switch (W - g < 4 ? W - g : 4) {
        case 1: update_group_avx512(n, 1, ug, coef, s1 + g, s2 + g, s3 + g, last + g); break;
        case 2: update_group_avx512(n, 2, ug, coef, s1 + g, s2 + g, s3 + g, last + g); break;
        case 3: update_group_avx512(n, 3, ug, coef, s1 + g, s2 + g, s3 + g, last + g); break;
        default: update_group_avx512(n, 4, ug, coef, s1 + g, s2 + g, s3 + g, last + g); break;
        }
    }
}
#endif

/* The lanes' dots, dots[s W + l], and updates: on AVX-512 four lanes per
 * pass, elsewhere lane by lane on the scalar passes (lane l's states are
 * U + l n; AVX2 has too few registers to hold more than one lane's 4 x 8
 * partials). */
static void lanes_dots(fd_simd simd, size_t n, size_t W, const double *u, const double *coef,
                       double *dots)
{
#ifdef FD_SIMD_X86
    if (simd == FD_SIMD_AVX512) {
        lanes_dots_avx512(n, W, u, coef, dots);
        return;
    }
#endif
    for (size_t l = 0; l < W; ++l) {
        double d[4];
        fd__bank_dots(simd, n, u + l * n, coef, d);
        for (size_t s = 0; s < 4; ++s)
            dots[s * W + l] = d[s];
    }
}

static void lanes_update(fd_simd simd, size_t n, size_t W, double *u, const double *coef,
                         const double *s1, const double *s2, const double *s3,
                         const double *last)
{
#ifdef FD_SIMD_X86
    if (simd == FD_SIMD_AVX512) {
        lanes_update_avx512(n, W, u, coef, s1, s2, s3, last);
        return;
    }
#endif
    for (size_t l = 0; l < W; ++l)
        fd__bank_update(simd, n, u + l * n, coef, s1[l], s2[l], s3[l], last[l]);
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

static inline __attribute__((always_inline)) double accel(const lanes_model *m, int unit_mass,
                                                          double w,
                                                          double x, double v, double S)
{
    double acc = m->load_p * w;
    acc -= m->c * (S + m->k_elastic * (x - m->d0) + m->k_viscous * v);
    acc -= (m->spring_k + m->spring_e3 * x * x) * x;
    /* x / 1 is x exactly: the paper's unit mass skips a division on the
     * stage chain's critical path, the bits unchanged. */
    return unit_mass ? acc : acc / m->mass;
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
                                                                  double *Z, const int unit_mass)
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
        const double a1 = accel(&m, unit_mass, w[l], x, v, d[l]);
        const double x2 = x + half * v, v2 = v + half * a1;
        const double a2 = accel(&m, unit_mass, w[W + l], x2, v2, d[W + l] + half * v * sum0);
        const double x3 = x + half * v2, v3 = v + half * a2;
        const double a3 = accel(&m, unit_mass, w[W + l], x3, v3,
                                d[2 * W + l] + half * v2 * sum0 - 0.25 * h * h * v * sum1);
        const double x4 = x + h * v3, v4 = v + h * a3;
        const double s4 = d[3 * W + l] + h * v3 * sum0 - half * h * v2 * sum1 +
                          0.25 * h * h * h * v * sum2;
        const double a4 = accel(&m, unit_mass, w[2 * W + l], x4, v4, s4);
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
                                                                   double *Z, const int unit_mass)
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
        const double acc_u = accel(&m, unit_mass, w[l], x, v, d[l]);
        const double xa = x + half * v, va = v + half * acc_u;
        const double acc_a = accel(&m, unit_mass, w[W + l], xa, va, d[W + l] + v * sum0);
        const double xb = x + half * va, vb = v + half * acc_a;
        const double acc_b = accel(&m, unit_mass, w[W + l], xb, vb, d[W + l] + va * sum0);
        const double xc = x + h * vb, vc = v + h * acc_b;
        const double acc_c =
            accel(&m, unit_mass, w[2 * W + l], xc, vc, d[2 * W + l] + v * sum1 + 2.0 * vb * sum0);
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
                                                                    double *Z, const int unit_mass)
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
        const double a1 = accel(&m, unit_mass, w[l], x, v, d[l] + prev[0][l]);
        const double x2 = x + half * v, v2 = v + half * a1;
        const double a2 =
            accel(&m, unit_mass, w[W + l], x2, v2, d[W + l] + prev[1][l] + lam1 * (oma * v + v2));
        const double x3 = x + half * v2, v3 = v + half * a2;
        const double a3 =
            accel(&m, unit_mass, w[W + l], x3, v3, d[W + l] + prev[1][l] + lam1 * (oma * v + v3));
        const double x4 = x + h * v3, v4 = v + h * a3;
        const double a4 = accel(&m, unit_mass, w[2 * W + l], x4, v4,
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
        if (k->mass[0] == 1.0)                                                                 \
            rk4_lanes_body(k, W, h, w, Z, 1);                                                  \
        else                                                                                   \
            rk4_lanes_body(k, W, h, w, Z, 0);                                                  \
    }                                                                                          \
    ATTR static void etd4_lanes_##SUFFIX(const fd_syskernel *k, size_t W, double h,           \
                                         const double *w, double *Z)                           \
    {                                                                                          \
        if (k->mass[0] == 1.0)                                                                 \
            etd4_lanes_body(k, W, h, w, Z, 1);                                                 \
        else                                                                                   \
            etd4_lanes_body(k, W, h, w, Z, 0);                                                 \
    }                                                                                          \
    ATTR static void split_lanes_##SUFFIX(fd_syskernel *k, size_t W, double h,                \
                                          const double *w, double *Z)                          \
    {                                                                                          \
        if (k->mass[0] == 1.0)                                                                 \
            split_lanes_body(k, W, h, w, Z, 1);                                                \
        else                                                                                   \
            split_lanes_body(k, W, h, w, Z, 0);                                                \
    }

FD_SIMD_KERNELS(FD_LANES_STEPS)

fd_status fd__lanes_step(fd_syskernel *k, size_t W, double h, const double *w, double *Z)
{
    if (k->oscillator) { /* no bank: RK4 and ETD-RK4 are one step (oscillator_kernel.c) */
        const fd_status st = fd__syskernel_prepare(k, h, 0.0);
        if (st == FD_OK)
            fd__oscillator_lanes(k, W, h, w, Z);
        return st;
    }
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
