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

/* One Stockham stage: sub-transforms of length 2l at stride s (l s = n/2):
 *     y[k + 2 j s]     = a + b
 *     y[k + 2 j s + s] = w_j (a - b),   a = x[k + j s], b = x[k + j s + l s],
 * w_j = e^(-+ 2 pi i j s / n). Elementwise: vector width does not change the
 * bits; the complex product uses MULADD so FMA builds agree with each other. */
#define FD_FFT_STAGE(SUFFIX, ATTR, MULADD)                                                      \
    ATTR static void fft_stage_##SUFFIX(size_t l, size_t s, double sign,                       \
                                        const double *restrict tw_re,                          \
                                        const double *restrict tw_im,                          \
                                        const double *restrict xr, const double *restrict xi,  \
                                        double *restrict yr, double *restrict yi)              \
    {                                                                                          \
        const size_t half = l * s;                                                             \
        if (s == 1) {                                                                          \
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
            const double *restrict ar = xr + j * s, *restrict ai = xi + j * s;                 \
            const double *restrict br = ar + half, *restrict bi = ai + half;                   \
            double *restrict sr = yr + 2 * j * s, *restrict si = yi + 2 * j * s;               \
            double *restrict dr_out = sr + s, *restrict di_out = si + s;                       \
            for (size_t k = 0; k < s; ++k) {                                                   \
                const double dr = ar[k] - br[k], di = ai[k] - bi[k];                           \
                sr[k] = ar[k] + br[k];                                                         \
                si[k] = ai[k] + bi[k];                                                         \
                dr_out[k] = MULADD(wr, dr, -(wi * di));                                        \
                di_out[k] = MULADD(wr, di, wi * dr);                                           \
            }                                                                                  \
        }                                                                                      \
    }

FD_SIMD_KERNELS(FD_FFT_STAGE)

void fd__fft(const fd_fft *f, int inverse, double *re, double *im, double *work_re,
             double *work_im)
{
    const double sign = inverse ? -1.0 : 1.0;
    double *xr = re, *xi = im, *yr = work_re, *yi = work_im;
    for (size_t l = f->n / 2, s = 1; l >= 1; l /= 2, s *= 2) {
        FD_SIMD_CALL(f->simd, fft_stage, l, s, sign, f->tw_re, f->tw_im, xr, xi, yr, yi);
        double *t = xr;
        xr = yr;
        yr = t;
        t = xi;
        xi = yi;
        yi = t;
    }
    if (xr != re) {
        memcpy(re, xr, f->n * sizeof(double));
        memcpy(im, xi, f->n * sizeof(double));
    }
}
