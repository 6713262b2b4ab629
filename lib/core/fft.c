/* SPDX-License-Identifier: MIT */
#include "fft.h"

#include <math.h>
#include <string.h>

#include "constants.h"

void fd__fft_init(fd_fft *f, size_t n, double *twiddles, fd_simd simd)
{
    f->n = n;
    f->simd = simd;
    double *re = twiddles, *im = twiddles + n / 2;
    for (size_t t = 0; t < n / 2; ++t) {
        const double arg = -2.0 * FD_PI * (double)t / (double)n;
        re[t] = cos(arg);
        im[t] = sin(arg);
    }
    f->tw_re = re;
    f->tw_im = im;
}

void fd__fft_attach(fd_fft *f, size_t n, const double *twiddles, fd_simd simd)
{
    f->n = n;
    f->simd = simd;
    f->tw_re = twiddles;
    f->tw_im = twiddles + n / 2;
}

/* One Stockham stage: sub-transforms of length 2l at stride s (l s = n/2),
 * of B interleaved transforms (element e of transform b at e B + b):
 *     y[k + 2 j S]     = a + b
 *     y[k + 2 j S + S] = w_j (a - b),   a = x[k + j S], b = x[k + j S + l S],
 * S = s B, k < S, w_j = e^(-+ 2 pi i j s / n). Elementwise: neither the
 * vector width nor B changes the bits; the complex product uses MULADD so
 * FMA builds agree with each other. */
#define FD_FFT_STAGE(SUFFIX, ATTR, MULADD)                                                      \
    ATTR static void fft_stage_##SUFFIX(size_t l, size_t s, size_t S, double sign,             \
                                        const double *restrict tw_re,                          \
                                        const double *restrict tw_im,                          \
                                        const double *restrict xr, const double *restrict xi,  \
                                        double *restrict yr, double *restrict yi)              \
    {                                                                                          \
        const size_t half = l * S;                                                             \
        if (S == 1) {                                                                          \
            for (size_t j = 0; j < l; ++j) {                                                   \
                const double wr = tw_re[j], wi = sign * tw_im[j];                              \
                const double ar = xr[j], ai = xi[j], br = xr[j + half], bi = xi[j + half];     \
                const double dr = ar - br, di = ai - bi;                                       \
                yr[2 * j] = ar + br;                                                           \
                yi[2 * j] = ai + bi;                                                           \
                yr[2 * j + 1] = MULADD(wr, dr, -(wi * di));                                    \
                yi[2 * j + 1] = MULADD(wr, di, wi * dr);                                       \
            }                                                                                  \
            return;                                                                            \
        }                                                                                      \
        for (size_t j = 0; j < l; ++j) {                                                       \
            const double wr = tw_re[j * s], wi = sign * tw_im[j * s];                          \
            const double *restrict ar = xr + j * S, *restrict ai = xi + j * S;                 \
            const double *restrict br = ar + half, *restrict bi = ai + half;                   \
            double *restrict sr = yr + 2 * j * S, *restrict si = yi + 2 * j * S;               \
            double *restrict dr_out = sr + S, *restrict di_out = si + S;                       \
            for (size_t k = 0; k < S; ++k) {                                                   \
                const double dr = ar[k] - br[k], di = ai[k] - bi[k];                           \
                sr[k] = ar[k] + br[k];                                                         \
                si[k] = ai[k] + bi[k];                                                         \
                dr_out[k] = MULADD(wr, dr, -(wi * di));                                        \
                di_out[k] = MULADD(wr, di, wi * dr);                                           \
            }                                                                                  \
        }                                                                                      \
    }

/* Two consecutive stages, (l, s) then (l/2, 2s), in one pass: the four
 * inputs x[k + j S + {0, 1, 2, 3} (l/2) S] feed stage 1's butterflies j
 * and j + l/2, whose sums and differences feed stage 2's butterflies
 * (k, j) and (k + S, j). The same operations on the same values as the two
 * stages apart (so the same bits), with half the passes over memory. */
#define FD_FFT_BUTTERFLY(MULADD, wr, wi, ar, ai, br, bi, sr, si, dr_out, di_out)                \
    do {                                                                                       \
        const double dr_ = (ar) - (br), di_ = (ai) - (bi);                                     \
        sr = (ar) + (br);                                                                      \
        si = (ai) + (bi);                                                                      \
        dr_out = MULADD(wr, dr_, -((wi) * di_));                                               \
        di_out = MULADD(wr, di_, (wi) * dr_);                                                  \
    } while (0)
/* The k loop of a stage pair, on its own so that the compiler sees the
 * eight input and eight output streams apart (restrict parameters) and
 * vectorises it. */
#define FD_FFT_QUAD(SUFFIX, ATTR, MULADD)                                                       \
    ATTR static void fft_quad_##SUFFIX(                                                        \
        size_t S, const double w[6], const double *restrict ar, const double *restrict ai,     \
        const double *restrict br, const double *restrict bi, const double *restrict cr,       \
        const double *restrict ci, const double *restrict dr, const double *restrict di,       \
        double *restrict z0r, double *restrict z0i, double *restrict z1r,                      \
        double *restrict z1i, double *restrict z2r, double *restrict z2i,                      \
        double *restrict z3r, double *restrict z3i)                                            \
    {                                                                                          \
        const double w0r = w[0], w0i = w[1], w1r = w[2], w1i = w[3], w2r = w[4], w2i = w[5];   \
        for (size_t k = 0; k < S; ++k) {                                                       \
            double p0r, p0i, d0r, d0i, p1r, p1i, d1r, d1i;                                     \
            FD_FFT_BUTTERFLY(MULADD, w0r, w0i, ar[k], ai[k], cr[k], ci[k], p0r, p0i, d0r,      \
                             d0i);                                                             \
            FD_FFT_BUTTERFLY(MULADD, w1r, w1i, br[k], bi[k], dr[k], di[k], p1r, p1i, d1r,      \
                             d1i);                                                             \
            FD_FFT_BUTTERFLY(MULADD, w2r, w2i, p0r, p0i, p1r, p1i, z0r[k], z0i[k], z2r[k],     \
                             z2i[k]);                                                          \
            FD_FFT_BUTTERFLY(MULADD, w2r, w2i, d0r, d0i, d1r, d1i, z1r[k], z1i[k], z3r[k],     \
                             z3i[k]);                                                          \
        }                                                                                      \
    }
#define FD_FFT_STAGE2(SUFFIX, ATTR, MULADD)                                                     \
    ATTR static void fft_stage2_##SUFFIX(size_t l, size_t s, size_t S, double sign,            \
                                         const double *restrict tw_re,                         \
                                         const double *restrict tw_im,                         \
                                         const double *restrict xr,                            \
                                         const double *restrict xi, double *restrict yr,       \
                                         double *restrict yi)                                  \
    {                                                                                          \
        const size_t q = (l / 2) * S; /* a quarter of the data */                              \
        for (size_t j = 0; j < l / 2; ++j) {                                                   \
            const double w[6] = {tw_re[j * s],           sign * tw_im[j * s],                  \
                                 tw_re[(j + l / 2) * s], sign * tw_im[(j + l / 2) * s],        \
                                 tw_re[j * 2 * s],       sign * tw_im[j * 2 * s]};             \
            const double *a_r = xr + j * S, *a_i = xi + j * S;                                 \
            double *z_r = yr + 4 * j * S, *z_i = yi + 4 * j * S;                               \
            fft_quad_##SUFFIX(S, w, a_r, a_i, a_r + q, a_i + q, a_r + 2 * q, a_i + 2 * q,      \
                              a_r + 3 * q, a_i + 3 * q, z_r, z_i, z_r + S, z_i + S,            \
                              z_r + 2 * S, z_i + 2 * S, z_r + 3 * S, z_i + 3 * S);             \
        }                                                                                      \
    }

FD_SIMD_KERNELS(FD_FFT_QUAD)
FD_SIMD_KERNELS(FD_FFT_STAGE)
FD_SIMD_KERNELS(FD_FFT_STAGE2)

void fd__fft_batch(const fd_fft *f, size_t B, int inverse, double *re, double *im,
                   double *work_re, double *work_im)
{
    const double sign = inverse ? -1.0 : 1.0;
    double *xr = re, *xi = im, *yr = work_re, *yi = work_im;
    for (size_t l = f->n / 2, s = 1; l >= 1;) {
        /* Stage pairs where the inner loop is long enough to vectorise. */
        if (l >= 2 && s * B >= 4) {
            FD_SIMD_CALL(f->simd, fft_stage2, l, s, s * B, sign, f->tw_re, f->tw_im, xr, xi,
                         yr, yi);
            l /= 4;
            s *= 4;
        } else {
            FD_SIMD_CALL(f->simd, fft_stage, l, s, s * B, sign, f->tw_re, f->tw_im, xr, xi,
                         yr, yi);
            l /= 2;
            s *= 2;
        }
        double *t = xr;
        xr = yr;
        yr = t;
        t = xi;
        xi = yi;
        yi = t;
    }
    if (xr != re) {
        memcpy(re, xr, f->n * B * sizeof(double));
        memcpy(im, xi, f->n * B * sizeof(double));
    }
}

void fd__fft(const fd_fft *f, int inverse, double *re, double *im, double *work_re,
             double *work_im)
{
    fd__fft_batch(f, 1, inverse, re, im, work_re, work_im);
}
