/* SPDX-License-Identifier: MIT */
/* The GL memory sum by fast convolution (Hairer, Lubich & Schlichte, SIAM
 * J. Sci. Stat. Comput. 6, 1985), kept online: the sum at row i needs
 * h_0 .. h_(i-1) only, so the Newmark step stays implicit.
 *
 * The strictly lower triangle {(i, m): m < i} of the Toeplitz matrix
 * g_(i-m) is tiled in units of FD_GL_LEAF rows. Rows and columns in the
 * same leaf block are summed directly (near). Every other pair (i, m) lies
 * in exactly one square: at each leaf boundary n = c FD_GL_LEAF, with
 * S = FD_GL_LEAF lowbit(c), the square of columns [n - S, n) and rows
 * [n, n + S). (The aligned dyadic block of 2S leaves that holds both m and
 * i in different halves is unique, and its halves meet at n.) A square is a
 * Toeplitz product with lags 1 .. 2S - 1, the same lags for every square
 * of its size: one cyclic convolution of length 2S by FFT against a
 * transform prepared once per size; its S results wait in acc[] until
 * their rows come. Cost per step O(log^2 N) against O(N) for the direct
 * sum; exact in exact arithmetic. */
#include <math.h>
#include <string.h>

#include "../core/constants.h"
#include "../core/error.h"
#include "../core/fft.h"
#include "frac_impl.h"

/* Square side at leaf boundary n (n a positive multiple of FD_GL_LEAF). */
static size_t square_side(size_t n)
{
    const size_t c = n / FD_GL_LEAF;
    return FD_GL_LEAF * (c & (~c + 1));
}

static size_t level_of(size_t side)
{
    size_t k = 0;
    while (((size_t)FD_GL_LEAF << k) < side)
        ++k;
    return k;
}

void fd__gl_conv_init(fd_gl_conv *c)
{
    memset(c, 0, sizeof *c);
}

void fd__gl_conv_release(fd_gl_conv *c, const fd_alloc_fns *alloc)
{
    for (size_t k = 0; k < FD_GL_LEVELS; ++k)
        fd__free(alloc, c->level[k]);
    fd__free(alloc, c->acc);
    fd__free(alloc, c->work);
    fd__gl_conv_init(c);
}

void fd__gl_conv_restart(fd_gl_conv *c)
{
    c->acc_valid = 0;
    c->done = 0;
    c->near_b0 = SIZE_MAX;
}

/* Room for `count` doubles in *buf (contents not kept). */
static fd_status ensure(const fd_alloc_fns *alloc, double **buf, size_t *cap, size_t count)
{
    if (*cap >= count)
        return FD_OK;
    double *p = fd__alloc_array(alloc, count, sizeof(double));
    if (!p)
        return FD_ENOMEM;
    fd__free(alloc, *buf);
    *buf = p;
    *cap = count;
    return FD_OK;
}

/* Level k, squares of side S = Q: G_j = g_(j+1) / 2S (j < 2S - 1;
 * G_(2S-1) = 0) as its 2S-point transform at k = 0 .. Q (the rest is its
 * conjugate: G is real), the factors W^k = e^(-2 pi i k / 2S) that join
 * the Q-point transforms of even and odd samples, and the Q-point FFT's
 * twiddles. The coefficients beyond the caller's continue
 * its recursion (eq. 7), with the same bits. */
static fd_status prepare_level(fd_gl_conv *c, const fd_alloc_fns *alloc, fd_simd simd,
                               double alpha, const double *g, size_t gcap, size_t k)
{
    const size_t q = (size_t)FD_GL_LEAF << k, len = 2 * q;
    double *lv = fd__alloc_array(alloc, 4 * (q + 1) + FD_FFT_TWIDDLES(q), sizeof(double));
    /* The one full-length transform: 4 arrays of 2S and its twiddles. */
    double *tmp = fd__alloc_array(alloc, 4 * len + FD_FFT_TWIDDLES(len), sizeof(double));
    if (!lv || !tmp) {
        fd__free(alloc, lv);
        fd__free(alloc, tmp);
        return FD_ENOMEM;
    }
    double *re = tmp, *im = tmp + len, *wre = tmp + 2 * len, *wim = tmp + 3 * len,
           *tw = tmp + 4 * len;
    const size_t have = gcap < len ? gcap : len;
    memcpy(wre, g, have * sizeof(double));
    for (size_t j = have; j < len; ++j)
        wre[j] = wre[j - 1] * ((double)j - alpha - 1.0) / (double)j;
    const double scale = 1.0 / (double)len;
    for (size_t j = 0; j + 1 < len; ++j) {
        re[j] = wre[j + 1] * scale;
        im[j] = 0.0;
    }
    re[len - 1] = im[len - 1] = 0.0;
    fd_fft f;
    fd__fft_init(&f, len, tw, simd);
    fd__fft(&f, 0, re, im, wre, wim);
    double *gre = lv, *gim = lv + (q + 1), *jre = lv + 2 * (q + 1), *jim = lv + 3 * (q + 1);
    memcpy(gre, re, (q + 1) * sizeof(double));
    memcpy(gim, im, (q + 1) * sizeof(double));
    for (size_t j = 0; j <= q; ++j) {
        const double arg = -2.0 * FD_PI * (double)j / (double)len;
        jre[j] = cos(arg);
        jim[j] = sin(arg);
    }
    fd__fft_init(&f, q, lv + 4 * (q + 1), simd);
    fd__free(alloc, tmp);
    c->level[k] = lv;
    if (c->levels <= k)
        c->levels = k + 1;
    return FD_OK;
}

/* acc[n + r] += sum_{m < S} g_(S + r - m) hist[n - S + m], r < S: the
 * cyclic convolution of length 2S of the columns (zero-padded) with G,
 * read at S - 1 + r, where no index wraps. Both sequences are real, so the
 * 2S-point transforms are done by S-point ones of the even samples + i
 * the odd ones, split and joined by W^k (the classic real-FFT packing). */
static void apply_square(fd_gl_conv *c, const double *hist, size_t n, size_t side)
{
    const size_t q = side, k = level_of(side);
    const double *gre = c->level[k], *gim = gre + (q + 1), *jre = gre + 2 * (q + 1),
                 *jim = gre + 3 * (q + 1), *tw = gre + 4 * (q + 1);
    double *zr = c->work, *zi = zr + q, *wr = zi + q, *wi = wr + q, *yr = wi + q,
           *yi = yr + (q + 1);
    const double *cols = hist + (n - side);
    for (size_t j = 0; j < q / 2; ++j) {
        zr[j] = cols[2 * j];
        zi[j] = cols[2 * j + 1];
    }
    memset(zr + q / 2, 0, (q - q / 2) * sizeof(double));
    memset(zi + q / 2, 0, (q - q / 2) * sizeof(double));
    fd_fft f;
    fd__fft_attach(&f, q, tw, c->simd);
    fd__fft(&f, 0, zr, zi, wr, wi);
    /* A_k = E_k + W^k O_k, E = (Z_k + conj Z_(Q-k)) / 2,
     * O = (Z_k - conj Z_(Q-k)) / 2i; then Y_k = A_k G_k. */
    for (size_t j = 0; j <= q; ++j) {
        const size_t a = j % q, b = (q - j) % q;
        const double er = 0.5 * (zr[a] + zr[b]), ei = 0.5 * (zi[a] - zi[b]);
        const double or_ = 0.5 * (zi[a] + zi[b]), oi = -0.5 * (zr[a] - zr[b]);
        const double ar = er + (jre[j] * or_ - jim[j] * oi);
        const double ai = ei + (jre[j] * oi + jim[j] * or_);
        yr[j] = ar * gre[j] - ai * gim[j];
        yi[j] = ar * gim[j] + ai * gre[j];
    }
    /* Even outputs from U_k = Y_k + Y_(k+Q), odd ones from
     * V_k = (Y_k - Y_(k+Q)) W^-k, Y_(k+Q) = conj Y_(Q-k): one inverse
     * transform of U + i V gives both. */
    for (size_t j = 0; j < q; ++j) {
        const double cr = yr[q - j], ci = -yi[q - j];
        const double ur = yr[j] + cr, ui = yi[j] + ci;
        const double dr = yr[j] - cr, di = yi[j] - ci;
        const double vr = dr * jre[j] + di * jim[j], vi = di * jre[j] - dr * jim[j];
        zr[j] = ur - vi;
        zi[j] = ui + vr;
    }
    fd__fft(&f, 1, zr, zi, wr, wi);
    if (c->acc_valid < n + side) { /* rows no earlier square reached */
        const size_t from = c->acc_valid > n ? c->acc_valid : n;
        memset(c->acc + from, 0, (n + side - from) * sizeof(double));
        c->acc_valid = n + side;
    }
    /* Output index t = S - 1 + r: even t in zr[t / 2], odd in zi[t / 2]. */
    for (size_t r = 0; r < side; ++r) {
        const size_t t = side - 1 + r;
        c->acc[n + r] += t % 2 ? zi[t / 2] : zr[t / 2];
    }
}

fd_status fd__gl_conv_prepare(fd_gl_conv *c, const fd_alloc_fns *alloc, fd_simd simd,
                              double alpha, const double *g, size_t gcap, const double *hist,
                              size_t n, const char *fn)
{
    c->simd = simd;
    if (n == 0 || n % FD_GL_LEAF != 0 || n <= c->done)
        return FD_OK;
    const size_t side = square_side(n);
    if (n + side <= FD_GL_CROSSOVER) { /* rows the direct sum serves */
        c->done = n;
        return FD_OK;
    }
    if (side > SIZE_MAX / 8 / sizeof(double) || n > SIZE_MAX / 4 - side)
        return fd__fail(FD_ESIZE, fn, "a history of %zu samples is too long", n);
    const size_t k = level_of(side);
    if (k >= FD_GL_LEVELS)
        return fd__fail(FD_ESIZE, fn, "a history of %zu samples is too long", n);
    fd_status st = c->level[k] ? FD_OK : prepare_level(c, alloc, simd, alpha, g, gcap, k);
    if (st == FD_OK && c->acc_cap < n + side) {
        /* Rows up to 2n at least; keep what is accumulated. */
        const size_t want = 2 * (n + side);
        double *acc = fd__realloc_array(alloc, c->acc, want, sizeof(double));
        if (!acc)
            return fd__fail(FD_ENOMEM, fn, "out of memory");
        c->acc = acc;
        c->acc_cap = want;
    }
    if (st == FD_OK)
        st = ensure(alloc, &c->work, &c->work_cap, 6 * side + 2);
    if (st != FD_OK) /* prepare_level and ensure fail only for memory */
        return fd__fail(st, fn, "out of memory");
    apply_square(c, hist, n, side);
    c->done = n;
    return FD_OK;
}

double fd__gl_conv_memory(fd_gl_conv *c, const double *g, const double *rc, size_t cap,
                          const double *hist, size_t i)
{
    const size_t leaf0 = i - i % FD_GL_LEAF, b0 = i - i % FD_GL_BLOCK;
    if (c->near_b0 != b0) {
        const size_t len = b0 - leaf0;
        if (len)
            fd__gl_far_sums(c->simd, len, hist + leaf0, rc + (cap - 1 - len), c->near);
        else
            memset(c->near, 0, sizeof c->near);
        c->near_b0 = b0;
    }
    double acc = c->near[i - b0];
    for (size_t m = b0; m < i; ++m)
        acc += g[i - m] * hist[m];
    return (leaf0 > 0 ? c->acc[i] : 0.0) + acc;
}
