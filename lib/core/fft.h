/* SPDX-License-Identifier: MIT */
/* Private: complex FFT of a power-of-two length, split re/im arrays.
 * Radix-2 Stockham (self-sorting: no bit reversal, contiguous inner loops),
 * twiddles precomputed. Forward: X_k = sum_n x_n e^(-2 pi i k n / N);
 * inverse: the same with +i and no 1/N. */
#ifndef FD_FFT_H
#define FD_FFT_H

#include <stddef.h>

#include "simd.h"

typedef struct fd_fft {
    size_t n;
    fd_simd simd;
    const double *tw_re, *tw_im; /* e^(-2 pi i t / n), t < n / 2 */
} fd_fft;

/* Doubles of twiddle storage an n-point transform needs. */
#define FD_FFT_TWIDDLES(n) (n)

/* n a power of two >= 2; `twiddles` holds FD_FFT_TWIDDLES(n) doubles. */
void fd__fft_init(fd_fft *f, size_t n, double *twiddles, fd_simd simd);

/* The same plan on twiddles that fd__fft_init already filled for n. */
void fd__fft_attach(fd_fft *f, size_t n, const double *twiddles, fd_simd simd);

/* Transform (re, im) in place; (work_re, work_im) are n doubles each. */
void fd__fft(const fd_fft *f, int inverse, double *re, double *im, double *work_re,
             double *work_im);

/* B transforms at once, interleaved: element e of transform b at e B + b
 * in each array (n B doubles). Each transform gets the bits fd__fft gives
 * it alone; every stage's inner loop is then at least B long, so the short
 * strides of the first stages vectorise too. */
void fd__fft_batch(const fd_fft *f, size_t B, int inverse, double *re, double *im,
                   double *work_re, double *work_im);

#endif /* FD_FFT_H */
