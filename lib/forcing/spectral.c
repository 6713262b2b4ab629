/* SPDX-License-Identifier: MIT */
/* The spectral representation w(t) = sum_k A_k cos(k dw t + phi_k) (seed
 * paper, eq. 29, and any PSD): phases, the direct sum, and the grid values
 * the steppers read, by a rotation recurrence or by Bluestein's chirp-z
 * transform (forcing_impl.h). */
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "forcing_impl.h"

/* Smallest power of two >= 4 (2M + 1), at least 1024: each transform gives
 * two half-blocks of P - 2M >= 3/4 P points, so the two FFTs cost
 * ~10 log2(P) / 1.5 flops per point. */
static size_t chirp_length(size_t M)
{
    size_t P = 1024;
    while (P < 4 * (2 * M + 1))
        P *= 2;
    return P;
}

/* Point the arrays into `block` (if not NULL); return the doubles needed. */
static size_t spectral_layout(fd_spectral *sp, int mode, double *block)
{
    const size_t M = sp->M;
    size_t off = 0;
#define TAKE(ptr, len)                                   \
    do {                                                 \
        if (block)                                       \
            (ptr) = block + off;                         \
        off += (len);                                    \
    } while (0)
    TAKE(sp->phase, M);
    if (mode != FD_SPECTRAL_FLAT)
        TAKE(sp->amp_k, M);
    else if (block)
        sp->amp_k = NULL;
    if (mode == FD_SPECTRAL_GAUSSIAN)
        TAKE(sp->base_k, M);
    else if (block)
        sp->base_k = NULL;
    TAKE(sp->values, sp->block);
    if (!sp->use_fft) {
        TAKE(sp->z_re, M);
        TAKE(sp->z_im, M);
        TAKE(sp->rot_re, M);
        TAKE(sp->rot_im, M);
        return off;
    }
    const size_t P = sp->P, nbig = M / FD_SPECTRAL_SMALL + 1;
    double *twiddles = NULL;
    TAKE(sp->pre_re, M);
    TAKE(sp->pre_im, M);
    TAKE(sp->prem_re, M);
    TAKE(sp->prem_im, M);
    TAKE(sp->bh_re, P);
    TAKE(sp->bh_im, P);
    TAKE(sp->ch_re, sp->block / 2);
    TAKE(sp->ch_im, sp->block / 2);
    TAKE(sp->x_re, P);
    TAKE(sp->x_im, P);
    TAKE(sp->y_re, P);
    TAKE(sp->y_im, P);
    TAKE(twiddles, FD_FFT_TWIDDLES(P));
    for (int h = 0; h < 2; ++h) {
        TAKE(sp->small_re[h], FD_SPECTRAL_SMALL);
        TAKE(sp->small_im[h], FD_SPECTRAL_SMALL);
        TAKE(sp->big_re[h], nbig);
        TAKE(sp->big_im[h], nbig);
    }
#undef TAKE
    if (block)
        fd__fft_init(&sp->fft, P, twiddles, sp->simd);
    return off;
}

fd_status fd__spectral_init(fd_spectral *sp, const fd_alloc_fns *fns, double dw, size_t M,
                            int mode)
{
    memset(sp, 0, sizeof *sp);
    sp->dw = dw;
    sp->period = 2.0 * FD_PI / dw;
    sp->M = M;
    sp->simd = fd__simd_select();
    sp->use_fft = sp->simd != FD_SIMD_REFERENCE && M >= FD_SPECTRAL_FFT_MIN &&
                  M <= FD_SPECTRAL_FFT_MAX;
    sp->P = sp->use_fft ? chirp_length(M) : 0;
    sp->block = sp->use_fft ? 2 * (sp->P - 2 * M) : FD_SPECTRAL_BLOCK;
    double *block = fd__alloc_array(fns, spectral_layout(sp, mode, NULL), sizeof(double));
    if (!block)
        return FD_ENOMEM;
    spectral_layout(sp, mode, block);
    return FD_OK;
}

static int spectral_mode(const fd_spectral *sp)
{
    return sp->base_k ? FD_SPECTRAL_GAUSSIAN : sp->amp_k ? FD_SPECTRAL_COLOURED : FD_SPECTRAL_FLAT;
}

void fd__spectral_release(fd_spectral *sp, const fd_alloc_fns *fns)
{
    fd__free(fns, sp->phase);
    sp->phase = NULL;
}

fd_status fd__spectral_copy(fd_spectral *dst, const fd_spectral *src, const fd_alloc_fns *fns)
{
    const int mode = spectral_mode(src);
    fd_spectral copy = *src;
    double *block = fd__alloc_array(fns, spectral_layout(&copy, mode, NULL), sizeof(double));
    if (!block)
        return FD_ENOMEM;
    spectral_layout(&copy, mode, block);
    memcpy(copy.phase, src->phase, src->M * sizeof(double));
    if (src->amp_k)
        memcpy(copy.amp_k, src->amp_k, src->M * sizeof(double));
    if (src->base_k)
        memcpy(copy.base_k, src->base_k, src->M * sizeof(double));
    copy.delta = 0.0;
    copy.filled = 0;
    copy.pre_ready = 0;
    *dst = copy;
    return FD_OK;
}

void fd__spectral_changed(fd_spectral *sp)
{
    sp->filled = 0;
    sp->pre_ready = 0;
}

void fd__spectral_gaussian_harmonic(fd_spectral *sp, size_t k, double a, double b)
{
    /* sd (a cos wt + b sin wt) = sd r cos(wt + phi), r cos phi = a, r sin phi = -b. */
    sp->amp_k[k] = fd__gaussian_amplitude(sp->base_k[k], a, b);
    sp->phase[k] = atan2(-b, a);
}

void fd__spectral_draw(fd_spectral *sp, uint64_t seed, uint64_t sample)
{
    if (sp->base_k) {
        const fd_rng_key key = fd__rng_key(seed, sample);
        for (size_t k = 0; k < sp->M; ++k) {
            double a, b;
            fd__rng_normal_pair(key, k, &a, &b);
            fd__spectral_gaussian_harmonic(sp, k, a, b);
        }
    } else {
        fd_rng rng;
        fd__rng_seed(&rng, seed, sample);
        for (size_t k = 0; k < sp->M; ++k)
            sp->phase[k] = 2.0 * FD_PI * fd__rng_uniform(&rng);
    }
    fd__spectral_changed(sp);
}

static double amplitude(const fd_spectral *sp, size_t k)
{
    return sp->amp_k ? sp->amp_k[k] : sp->amp;
}

double fd__spectral_direct(const fd_spectral *sp, double t)
{
    /* The sum is exactly periodic and smaller arguments keep cos accurate. */
    const double tr = fmod(t, sp->period);
    double acc = 0.0;
    if (sp->amp_k) {
        for (size_t k = 0; k < sp->M; ++k)
            acc += sp->amp_k[k] * cos((double)(k + 1) * sp->dw * tr + sp->phase[k]);
        return acc;
    }
    for (size_t k = 0; k < sp->M; ++k)
        acc += cos((double)(k + 1) * sp->dw * tr + sp->phase[k]);
    return sp->amp * acc;
}

/* ---- The rotation recurrence ---- */

static void recurrence_prepare(fd_spectral *sp)
{
    for (size_t k = 0; k < sp->M; ++k) {
        const double arg = (double)(k + 1) * sp->dw * sp->delta;
        sp->rot_re[k] = cos(arg);
        sp->rot_im[k] = sin(arg);
    }
}

static void recurrence_fill(fd_spectral *sp, uint64_t n0)
{
    const size_t M = sp->M;
    const double t0 = fmod((double)n0 * sp->delta, sp->period);
    for (size_t k = 0; k < M; ++k) {
        const double arg = (double)(k + 1) * sp->dw * t0 + sp->phase[k];
        sp->z_re[k] = cos(arg);
        sp->z_im[k] = sin(arg);
    }
    double *zr = sp->z_re, *zi = sp->z_im;
    const double *rr = sp->rot_re, *ri = sp->rot_im;
    for (size_t m = 0; m < sp->block; ++m) {
        /* Four partial sums in a fixed order: the same bits on every
         * machine, and room for the compiler to use vector adds. */
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        size_t k = 0;
        if (sp->amp_k) {
            const double *ak = sp->amp_k;
            for (; k + 4 <= M; k += 4)
                for (size_t j = 0; j < 4; ++j)
                    acc[j] += ak[k + j] * zr[k + j];
            for (; k < M; ++k)
                acc[0] += ak[k] * zr[k];
            sp->values[m] = (acc[0] + acc[1]) + (acc[2] + acc[3]);
        } else {
            for (; k + 4 <= M; k += 4)
                for (size_t j = 0; j < 4; ++j)
                    acc[j] += zr[k + j];
            for (; k < M; ++k)
                acc[0] += zr[k];
            sp->values[m] = sp->amp * ((acc[0] + acc[1]) + (acc[2] + acc[3]));
        }
        for (k = 0; k < M; ++k) {
            const double re = zr[k] * rr[k] - zi[k] * ri[k];
            const double im = zr[k] * ri[k] + zi[k] * rr[k];
            zr[k] = re;
            zi[k] = im;
        }
    }
}

/* ---- Bluestein's chirp-z transform ----
 * A block n0 .. n0 + 2L - 1 (L = P - 2M) is two half-blocks of real values
 * Re y(n), y(n) = sum_{k=1..M} a_k zeta^(k n), zeta = e^(i dw delta). Both
 * come from one complex sequence,
 *     u_m = Re y(n0 + m) + i Re y(n0 + L + m) = sum_{k=-M..M} c_k zeta^(k m),
 *     c_k = (b_k + i b'_k) / 2,  c_-k = (conj b_k + i conj b'_k) / 2,
 * b_k = a_k zeta^(k n0), b'_k = a_k zeta^(k (n0 + L)), since Re z =
 * (z + conj z) / 2: the real-signal packing that halves the transforms per
 * value. With zeta^(k m) = zeta^(k^2/2) zeta^(m^2/2) zeta^(-(m-k)^2/2),
 *     u_m = zeta^(m^2/2) sum_k [c_k zeta^(k^2/2)] beta_(m-k),  beta_j = zeta^(-j^2/2):
 * a linear convolution with m - k in [-M, L - 1 + M], exact as a cyclic one
 * of length P = L + 2M. The chirp's FFT depends on delta only (kept across
 * the samples of an ensemble: only the phases differ); a_k zeta^(k^2/2) =
 * pre_k and conj(a_k) zeta^(k^2/2) = prem_k are fixed per sample. */

/* e^(i theta) for theta = (zeta's angle) j^2 / 2: j^2 is exact in a double
 * for j < 2^26, so the argument carries one rounding. */
static double chirp_angle(double theta, size_t j)
{
    return 0.5 * theta * (double)((uint64_t)j * (uint64_t)j);
}

static void chirp_prepare(fd_spectral *sp)
{
    const size_t P = sp->P, M = sp->M, L = sp->block / 2;
    const double theta = sp->dw * sp->delta;
    /* beta_j at index j mod P, j in [-M, L - 1 + M]; beta is even in j. */
    for (size_t j = 0; j < L + M; ++j) {
        const double arg = chirp_angle(theta, j);
        sp->bh_re[j] = cos(arg);
        sp->bh_im[j] = -sin(arg);
        if (j < L) {
            sp->ch_re[j] = sp->bh_re[j];
            sp->ch_im[j] = -sp->bh_im[j];
        }
    }
    for (size_t j = 1; j <= M; ++j) {
        const double arg = chirp_angle(theta, j);
        sp->bh_re[P - j] = cos(arg);
        sp->bh_im[P - j] = -sin(arg);
    }
    fd__fft(&sp->fft, 0, sp->bh_re, sp->bh_im, sp->y_re, sp->y_im);
    /* 1/2 of c_k and 1/P of the inverse transform, folded in once. */
    const double scale = 0.5 / (double)P;
    for (size_t j = 0; j < P; ++j) {
        sp->bh_re[j] *= scale;
        sp->bh_im[j] *= scale;
    }
}

static void chirp_pre(fd_spectral *sp)
{
    const double theta = sp->dw * sp->delta;
    for (size_t k = 0; k < sp->M; ++k) {
        const double A = amplitude(sp, k), chirp = chirp_angle(theta, k + 1);
        const double plus = chirp + sp->phase[k], minus = chirp - sp->phase[k];
        sp->pre_re[k] = A * cos(plus);
        sp->pre_im[k] = A * sin(plus);
        sp->prem_re[k] = A * cos(minus);
        sp->prem_im[k] = A * sin(minus);
    }
    sp->pre_ready = 1;
}

/* e^(i k theta0) for k <= M as big[h][k/32] small[h][k%32]: each factor
 * from its own cos/sin, so one rounding of a product, not k of a power. */
static void rotation_tables(fd_spectral *sp, int h, double theta0)
{
    for (size_t r = 0; r < FD_SPECTRAL_SMALL; ++r) {
        sp->small_re[h][r] = cos((double)r * theta0);
        sp->small_im[h][r] = sin((double)r * theta0);
    }
    for (size_t q = 0; q <= sp->M / FD_SPECTRAL_SMALL; ++q) {
        const double arg = (double)(q * FD_SPECTRAL_SMALL) * theta0;
        sp->big_re[h][q] = cos(arg);
        sp->big_im[h][q] = sin(arg);
    }
}

/* The elementwise passes of a block, per instruction set (vector width
 * does not change their bits; MULADD does, as in the FFT). The data are W
 * interleaved blocks (element j of block b at j W + b; W = 1: one block),
 * all under the same chirp. */
#define FD_CHIRP_PASSES(SUFFIX, ATTR, MULADD)                                                   \
    ATTR static void chirp_product_##SUFFIX(size_t P, size_t W, const double *restrict br,     \
                                            const double *restrict bi, double *restrict xr,    \
                                            double *restrict xi)                               \
    {                                                                                          \
        for (size_t j = 0; j < P; ++j)                                                         \
            for (size_t b = 0; b < W; ++b) {                                                   \
                const double yr = xr[j * W + b], yi = xi[j * W + b];                           \
                xr[j * W + b] = MULADD(yr, br[j], -(yi * bi[j]));                              \
                xi[j * W + b] = MULADD(yr, bi[j], yi * br[j]);                                 \
            }                                                                                  \
    }                                                                                          \
    ATTR static void chirp_output_##SUFFIX(size_t L, const double *restrict cr,                \
                                           const double *restrict ci,                          \
                                           const double *restrict xr,                          \
                                           const double *restrict xi, double *restrict lo,     \
                                           double *restrict hi)                                \
    {                                                                                          \
        for (size_t m = 0; m < L; ++m) {                                                       \
            lo[m] = MULADD(cr[m], xr[m], -(ci[m] * xi[m]));                                    \
            hi[m] = MULADD(cr[m], xi[m], ci[m] * xr[m]);                                       \
        }                                                                                      \
    }                                                                                          \
    ATTR static void chirp_output_lanes_##SUFFIX(size_t L, size_t W,                           \
                                                 const double *restrict cr,                    \
                                                 const double *restrict ci,                    \
                                                 const double *restrict xr,                    \
                                                 const double *restrict xi,                    \
                                                 double *const *out)                           \
    {                                                                                          \
        for (size_t m = 0; m < L; ++m)                                                         \
            for (size_t b = 0; b < W; ++b) {                                                   \
                const double yr = xr[m * W + b], yi = xi[m * W + b];                           \
                out[b][m] = MULADD(cr[m], yr, -(ci[m] * yi));                                  \
                out[b][m + L] = MULADD(cr[m], yi, ci[m] * yr);                                 \
            }                                                                                  \
    }

FD_SIMD_KERNELS(FD_CHIRP_PASSES)

/* The transform's input for the block at n0, x_k at xr[k W], xi[k W]. */
static void chirp_input(fd_spectral *sp, uint64_t n0, size_t W, double *xr, double *xi)
{
    const size_t P = sp->P, M = sp->M, L = sp->block / 2;
    if (!sp->pre_ready)
        chirp_pre(sp);
    rotation_tables(sp, 0, sp->dw * fmod((double)n0 * sp->delta, sp->period));
    rotation_tables(sp, 1, sp->dw * fmod((double)(n0 + L) * sp->delta, sp->period));
    xr[0] = xi[0] = 0.0;
    for (size_t j = M + 1; j < P - M; ++j)
        xr[j * W] = xi[j * W] = 0.0;
    for (size_t k = 1; k <= M; ++k) {
        const size_t q = k / FD_SPECTRAL_SMALL, r = k % FD_SPECTRAL_SMALL;
        /* e = e^(i k theta0) of each half-block. */
        double er[2], ei[2];
        for (int h = 0; h < 2; ++h) {
            er[h] = sp->big_re[h][q] * sp->small_re[h][r] - sp->big_im[h][q] * sp->small_im[h][r];
            ei[h] = sp->big_re[h][q] * sp->small_im[h][r] + sp->big_im[h][q] * sp->small_re[h][r];
        }
        /* x_k = pre_k (e0 + i e1), x_-k = prem_k (conj e0 + i conj e1). */
        const double pr = sp->pre_re[k - 1], pi = sp->pre_im[k - 1];
        const double sr = er[0] - ei[1], si = ei[0] + er[1];
        xr[k * W] = pr * sr - pi * si;
        xi[k * W] = pr * si + pi * sr;
        const double mr = sp->prem_re[k - 1], mi = sp->prem_im[k - 1];
        const double tr = er[0] + ei[1], ti = er[1] - ei[0];
        xr[(P - k) * W] = mr * tr - mi * ti;
        xi[(P - k) * W] = mr * ti + mi * tr;
    }
}

static void chirp_fill(fd_spectral *sp, uint64_t n0)
{
    const size_t P = sp->P, L = sp->block / 2;
    double *xr = sp->x_re, *xi = sp->x_im;
    chirp_input(sp, n0, 1, xr, xi);
    fd__fft(&sp->fft, 0, xr, xi, sp->y_re, sp->y_im);
    FD_SIMD_CALL(sp->simd, chirp_product, P, 1, sp->bh_re, sp->bh_im, xr, xi);
    fd__fft(&sp->fft, 1, xr, xi, sp->y_re, sp->y_im);
    FD_SIMD_CALL(sp->simd, chirp_output, L, sp->ch_re, sp->ch_im, xr, xi, sp->values,
                 sp->values + L);
}

/* A new grid step: the chirp's transform for it, the caches emptied. */
static void set_delta(fd_spectral *sp, double delta)
{
    sp->delta = delta;
    sp->filled = 0;
    sp->pre_ready = 0;
    if (sp->use_fft)
        chirp_prepare(sp);
    else
        recurrence_prepare(sp);
}

/* Blocks per batched transform: 4 keep the data and work arrays (4 P
 * doubles per block, 512 KB for P = 4096) in a core's L2 cache, where 8
 * spilled to L3 and gained nothing (measured); from the third stage on
 * the inner loops are 8 long or more. */
#define CHIRP_BATCH 4

size_t fd__spectral_lanes_scratch(const fd_spectral *sp, size_t W)
{
    return sp->use_fft ? 4 * sp->P * (W < CHIRP_BATCH ? W : CHIRP_BATCH) : 0;
}

/* One batch of W <= CHIRP_BATCH blocks. */
static void fill_batch(fd_spectral *const *sp, size_t W, uint64_t n0, double *scratch)
{
    const fd_spectral *first = sp[0];
    const size_t P = first->P, L = first->block / 2;
    double *xr = scratch, *xi = xr + P * W, *yr = xi + P * W, *yi = yr + P * W;
    double *out[CHIRP_BATCH];
    for (size_t b = 0; b < W; ++b) {
        chirp_input(sp[b], n0, W, xr + b, xi + b);
        out[b] = sp[b]->values;
    }
    /* Every lane's chirp transform holds the same bits (the same delta, P
     * and code): the first one's serves all. */
    fd__fft_batch(&first->fft, W, 0, xr, xi, yr, yi);
    FD_SIMD_CALL(first->simd, chirp_product, P, W, first->bh_re, first->bh_im, xr, xi);
    fd__fft_batch(&first->fft, W, 1, xr, xi, yr, yi);
    FD_SIMD_CALL(first->simd, chirp_output_lanes, L, W, first->ch_re, first->ch_im, xr, xi,
                 out);
    for (size_t b = 0; b < W; ++b) {
        sp[b]->n0 = n0;
        sp[b]->filled = 1;
    }
}

void fd__spectral_fill_lanes(fd_spectral *const *sp, size_t W, double delta, uint64_t n,
                             double *scratch)
{
    for (size_t b = 0; b < W; ++b)
        if (delta != sp[b]->delta)
            set_delta(sp[b], delta);
    const uint64_t n0 = n - n % sp[0]->block;
    for (size_t b = 0; b < W; b += CHIRP_BATCH)
        fill_batch(sp + b, W - b < CHIRP_BATCH ? W - b : CHIRP_BATCH, n0, scratch);
}

double fd__spectral_refill(fd_spectral *sp, double delta, uint64_t n)
{
    if (delta != sp->delta)
        set_delta(sp, delta);
    if (!sp->filled || n < sp->n0 || n - sp->n0 >= sp->block) {
        const uint64_t n0 = n - n % sp->block;
        if (sp->use_fft)
            chirp_fill(sp, n0);
        else
            recurrence_fill(sp, n0);
        sp->n0 = n0;
        sp->filled = 1;
    }
    return sp->values[n - sp->n0];
}
