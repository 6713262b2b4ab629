/* SPDX-License-Identifier: MIT */
/* The spectral representation w(t) = sum_k A_k cos(k dw t + phi_k) (seed
 * paper, eq. 29, and any PSD): phases, the direct sum, and the grid values
 * the steppers read, by a rotation recurrence or by Bluestein's chirp-z
 * transform (forcing_impl.h). */
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "forcing_impl.h"

/* Smallest power of two >= 4 (M + 1), at least 1024: blocks of P - M >= 3/4 P
 * points, so the two FFTs cost ~10 log2(P) / 0.75 flops per point. */
static size_t chirp_length(size_t M)
{
    size_t P = 1024;
    while (P < 4 * (M + 1))
        P *= 2;
    return P;
}

/* Point the arrays into `block` (if not NULL); return the doubles needed. */
static size_t spectral_layout(fd_spectral *sp, int coloured, double *block)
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
    if (coloured)
        TAKE(sp->amp_k, M);
    else if (block)
        sp->amp_k = NULL;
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
    TAKE(sp->bh_re, P);
    TAKE(sp->bh_im, P);
    TAKE(sp->ch_re, sp->block);
    TAKE(sp->ch_im, sp->block);
    TAKE(sp->x_re, P);
    TAKE(sp->x_im, P);
    TAKE(sp->y_re, P);
    TAKE(sp->y_im, P);
    TAKE(twiddles, FD_FFT_TWIDDLES(P));
    TAKE(sp->small_re, FD_SPECTRAL_SMALL);
    TAKE(sp->small_im, FD_SPECTRAL_SMALL);
    TAKE(sp->big_re, nbig);
    TAKE(sp->big_im, nbig);
#undef TAKE
    if (block)
        fd__fft_init(&sp->fft, P, twiddles, sp->simd);
    return off;
}

fd_status fd__spectral_init(fd_spectral *sp, const fd_alloc_fns *fns, double dw, size_t M,
                            int coloured)
{
    memset(sp, 0, sizeof *sp);
    sp->dw = dw;
    sp->period = 2.0 * FD_PI / dw;
    sp->M = M;
    sp->simd = fd__simd_select();
    sp->use_fft = sp->simd != FD_SIMD_REFERENCE && M >= FD_SPECTRAL_FFT_MIN &&
                  M <= FD_SPECTRAL_FFT_MAX;
    sp->P = sp->use_fft ? chirp_length(M) : 0;
    sp->block = sp->use_fft ? sp->P - M : FD_SPECTRAL_BLOCK;
    double *block = fd__alloc_array(fns, spectral_layout(sp, coloured, NULL), sizeof(double));
    if (!block)
        return FD_ENOMEM;
    spectral_layout(sp, coloured, block);
    return FD_OK;
}

void fd__spectral_release(fd_spectral *sp, const fd_alloc_fns *fns)
{
    fd__free(fns, sp->phase);
    sp->phase = NULL;
}

fd_status fd__spectral_copy(fd_spectral *dst, const fd_spectral *src, const fd_alloc_fns *fns)
{
    const int coloured = src->amp_k != NULL;
    fd_spectral copy = *src;
    double *block = fd__alloc_array(fns, spectral_layout(&copy, coloured, NULL), sizeof(double));
    if (!block)
        return FD_ENOMEM;
    spectral_layout(&copy, coloured, block);
    memcpy(copy.phase, src->phase, src->M * sizeof(double));
    if (coloured)
        memcpy(copy.amp_k, src->amp_k, src->M * sizeof(double));
    copy.delta = 0.0;
    copy.filled = 0;
    copy.pre_ready = 0;
    *dst = copy;
    return FD_OK;
}

void fd__spectral_draw(fd_spectral *sp, uint64_t seed, uint64_t sample)
{
    fd_rng rng;
    fd__rng_seed(&rng, seed, sample);
    for (size_t k = 0; k < sp->M; ++k)
        sp->phase[k] = 2.0 * FD_PI * fd__rng_uniform(&rng);
    sp->filled = 0;
    sp->pre_ready = 0;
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
 * A block n0 .. n0 + L - 1 (L = P - M) is Re y_m with
 *     y_m = sum_{k=1..M} a_k zeta^(k m),  a_k = A_k e^(i (k dw t0 + phi_k)),
 * and zeta^(k m) = zeta^(k^2/2) zeta^(m^2/2) zeta^(-(m-k)^2/2), so
 *     y_m = zeta^(m^2/2) sum_k [a_k zeta^(k^2/2)] beta_(m-k),  beta_j = zeta^(-j^2/2):
 * a linear convolution with m - k in [-M, L - 1], exact as a cyclic one of
 * length P >= L + M. The chirp's FFT depends on delta only; a_k zeta^(k^2/2)
 * = pre_k e^(i k dw t0) with pre_k fixed per sample. */

/* e^(i theta) for theta = (zeta's angle) j^2 / 2: j^2 is exact in a double
 * for j < 2^26, so the argument carries one rounding. */
static double chirp_angle(double theta, size_t j)
{
    return 0.5 * theta * (double)((uint64_t)j * (uint64_t)j);
}

static void chirp_prepare(fd_spectral *sp)
{
    const size_t P = sp->P, M = sp->M, L = sp->block;
    const double theta = sp->dw * sp->delta;
    /* beta_j at index j mod P, j in [-M, L - 1]; beta is even in j. */
    for (size_t j = 0; j < L; ++j) {
        const double arg = chirp_angle(theta, j);
        sp->ch_re[j] = cos(arg);
        sp->ch_im[j] = sin(arg);
        sp->bh_re[j] = sp->ch_re[j];
        sp->bh_im[j] = -sp->ch_im[j];
    }
    for (size_t j = 1; j <= M; ++j) {
        const double arg = chirp_angle(theta, j);
        sp->bh_re[P - j] = cos(arg);
        sp->bh_im[P - j] = -sin(arg);
    }
    fd__fft(&sp->fft, 0, sp->bh_re, sp->bh_im, sp->y_re, sp->y_im);
    const double scale = 1.0 / (double)P;
    for (size_t j = 0; j < P; ++j) {
        sp->bh_re[j] *= scale;
        sp->bh_im[j] *= scale;
    }
}

static void chirp_pre(fd_spectral *sp)
{
    const double theta = sp->dw * sp->delta;
    for (size_t k = 0; k < sp->M; ++k) {
        const double A = amplitude(sp, k), arg = chirp_angle(theta, k + 1) + sp->phase[k];
        sp->pre_re[k] = A * cos(arg);
        sp->pre_im[k] = A * sin(arg);
    }
    sp->pre_ready = 1;
}

static void chirp_fill(fd_spectral *sp, uint64_t n0)
{
    const size_t P = sp->P, M = sp->M, L = sp->block;
    if (!sp->pre_ready)
        chirp_pre(sp);
    /* e^(i k theta0), theta0 = dw t0, as big_(k/32) small_(k%32): each factor
     * from its own cos/sin, so one rounding of a product, not k of a power. */
    const double theta0 = sp->dw * fmod((double)n0 * sp->delta, sp->period);
    for (size_t r = 0; r < FD_SPECTRAL_SMALL; ++r) {
        sp->small_re[r] = cos((double)r * theta0);
        sp->small_im[r] = sin((double)r * theta0);
    }
    for (size_t q = 0; q <= M / FD_SPECTRAL_SMALL; ++q) {
        const double arg = (double)(q * FD_SPECTRAL_SMALL) * theta0;
        sp->big_re[q] = cos(arg);
        sp->big_im[q] = sin(arg);
    }
    double *xr = sp->x_re, *xi = sp->x_im;
    xr[0] = xi[0] = 0.0;
    for (size_t k = 1; k <= M; ++k) {
        const size_t q = k / FD_SPECTRAL_SMALL, r = k % FD_SPECTRAL_SMALL;
        const double er = sp->big_re[q] * sp->small_re[r] - sp->big_im[q] * sp->small_im[r];
        const double ei = sp->big_re[q] * sp->small_im[r] + sp->big_im[q] * sp->small_re[r];
        const double pr = sp->pre_re[k - 1], pi = sp->pre_im[k - 1];
        xr[k] = pr * er - pi * ei;
        xi[k] = pr * ei + pi * er;
    }
    memset(xr + M + 1, 0, (P - M - 1) * sizeof(double));
    memset(xi + M + 1, 0, (P - M - 1) * sizeof(double));
    fd__fft(&sp->fft, 0, xr, xi, sp->y_re, sp->y_im);
    for (size_t j = 0; j < P; ++j) {
        const double re = xr[j] * sp->bh_re[j] - xi[j] * sp->bh_im[j];
        const double im = xr[j] * sp->bh_im[j] + xi[j] * sp->bh_re[j];
        xr[j] = re;
        xi[j] = im;
    }
    fd__fft(&sp->fft, 1, xr, xi, sp->y_re, sp->y_im);
    for (size_t m = 0; m < L; ++m)
        sp->values[m] = sp->ch_re[m] * xr[m] - sp->ch_im[m] * xi[m];
}

double fd__spectral_grid(fd_spectral *sp, double delta, uint64_t n)
{
    if (delta != sp->delta) {
        sp->delta = delta;
        sp->filled = 0;
        sp->pre_ready = 0;
        if (sp->use_fft)
            chirp_prepare(sp);
        else
            recurrence_prepare(sp);
    }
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
