/* SPDX-License-Identifier: MIT */
/* Private: the fd_frac handle and the backend table behind it. The table is
 * never exposed, so backends can be added or changed without an soname bump. */
#ifndef FD_FRAC_IMPL_H
#define FD_FRAC_IMPL_H

#include <stddef.h>

#include "../core/alloc_internal.h"
#include "../core/simd.h"
#include "fracdamp/frac.h"
#include "gl_history.h"

typedef struct fd_maxwell {
    size_t n;
    /* One block of 9n doubles: the bank (y, dy, rate, weight) and the stream
     * state (u, decay, gain, and for a split bank lag_weight, gain1), so a
     * handle is one allocation and a stream never allocates. */
    double *y, *dy, *rate, *weight;
    double *u, *decay, *gain, *lag_weight, *gain1;
    double x_prev, x_prev2;
    /* A split bank (fd_frac_create_maxwell_split): the states carry the
     * history up to one step back, the last step is integrated exactly with
     * the true kernel. split_lag is the shortest lag the bank was fitted for
     * (0: a classic bank); local[] the exact weights of the stream's step. */
    double split_lag;
    double local[2];
    /* Analytic tails of the y-integral outside the nodes:
     * D^a x += k_elastic (x - x_0) + k_viscous x'. Zero when not set. */
    double k_elastic, k_viscous;
    double x0; /* first sample of the current stream */
} fd_maxwell;

/* The GL memory sum_{k=1..i} g_k h_(i-k) is evaluated by blocks of
 * FD_GL_BLOCK consecutive i: once per block, the part from the history
 * before the block start b0 for all its i at once ("far" sums: a Toeplitz
 * matrix-vector product, one pass over the history for FD_GL_BLOCK steps,
 * vectorised over a reversed coefficient array); per i, the at most
 * FD_GL_BLOCK - 1 terms since b0. */
#define FD_GL_BLOCK 8

/* Long histories: the fast convolution of gl_fast.c, for rows from
 * FD_GL_CROSSOVER on (below it the blocked direct sum is faster: measured
 * by `fracdamp bench`, docs/performance.md). Leaf blocks of FD_GL_LEAF rows
 * (a multiple of FD_GL_BLOCK) are summed directly; squares of side
 * FD_GL_LEAF 2^k, k < FD_GL_LEVELS, by FFT. */
#define FD_GL_LEAF 256
#define FD_GL_CROSSOVER 1024
#define FD_GL_LEVELS 40

typedef struct fd_gl_conv {
    fd_simd simd;
    size_t levels;
    /* level[k], squares of side S = FD_GL_LEAF 2^k: the 2S-point transform
     * of the lags 1 .. 2S - 1 at k <= S (re, im), W^k, and the S-point FFT's twiddles. */
    double *level[FD_GL_LEVELS];
    double *acc; /* acc[i]: the squares' part of the sum at row i */
    size_t acc_cap, acc_valid; /* rows < acc_valid are initialised */
    double *work;
    size_t work_cap;
    size_t done; /* last leaf boundary whose square is in acc */
    size_t near_b0; /* as fd_gl_engine's b0, within the leaf block */
    double near[FD_GL_BLOCK];
} fd_gl_conv;

typedef struct fd_gl_engine {
    fd_simd simd;
    size_t b0;                /* block start the far sums are for; SIZE_MAX: none */
    double far[FD_GL_BLOCK];  /* far[q]: history before b0 in the sum at i = b0 + q */
    fd_gl_conv conv;
} fd_gl_engine;

void fd__gl_conv_init(fd_gl_conv *c);
void fd__gl_conv_release(fd_gl_conv *c, const fd_alloc_fns *alloc);
/* A new history (keeps the prepared transforms). */
void fd__gl_conv_restart(fd_gl_conv *c);
/* Before the sum at row n, with hist[0 .. n) known and g[0 .. gcap) the
 * coefficients: add the square that starts at n, if any, to acc. Called
 * again for the same n it does nothing. FD_ENOMEM / FD_ESIZE leave the
 * history as it was. */
fd_status fd__gl_conv_prepare(fd_gl_conv *c, const fd_alloc_fns *alloc, fd_simd simd,
                              double alpha, const double *g, size_t gcap, const double *hist,
                              size_t n, const char *fn);
/* The memory sum at row i >= FD_GL_CROSSOVER, after prepare(i); rc and cap
 * as for the blocked sum. */
double fd__gl_conv_memory(fd_gl_conv *c, const double *g, const double *rc, size_t cap,
                          const double *hist, size_t i);

typedef struct fd_gl {
    /* hist[i] = x_i - x_0 and coef[k] = g_k grow together (same capacity):
     * the sum at sample i needs exactly i + 1 of each. rcoef holds the
     * coefficients reversed, rcoef[cap - 1 - k] = g_k, so that the far sums
     * read both arrays forwards. */
    double *hist, *coef, *rcoef;
    size_t cap;
    fd_gl_engine engine;
    double dt_pow; /* dt^(-alpha) of the current stream */
    double x0;
} fd_gl;

/* Members that can fail take `fn`, the public function the user called, for
 * the message of fd_last_error_message() (lib/core/error.h). */
typedef struct fd_frac_ops {
    fd_frac_backend backend;
    /* Free backend storage (not the handle). */
    void (*release)(fd_frac *op);
    /* Give `dst` (alloc and alpha already set) its own copy of src's bank. */
    fd_status (*copy)(const fd_frac *src, fd_frac *dst, const char *fn);
    /* Reset the stream; arguments are validated. Cannot fail. */
    void (*begin)(fd_frac *op, double dt, double x0);
    /* Advance the stream by one validated sample (and count it). */
    fd_status (*push)(fd_frac *op, double x, double *dax, const char *fn);
    /* Bulk evaluation with arguments validated. */
    fd_status (*apply)(const fd_frac *op, double dt, size_t n, const double *x, double *dax,
                       const char *fn);
} fd_frac_ops;

struct fd_frac {
    const fd_frac_ops *ops;
    fd_alloc_fns alloc;
    double alpha;
    double dt;
    size_t stream_len; /* samples in the current stream; 0 = none begun */
    union {
        fd_maxwell mw;
        fd_gl gl;
    } b;
};

extern const fd_frac_ops fd__maxwell_ops;
extern const fd_frac_ops fd__gl_ops;

/* far[q] = sum_{m < len} hist[m] win[m - q], q < FD_GL_BLOCK (gl_kernel.c);
 * win[-FD_GL_BLOCK + 1 .. len - 1] must be readable. */
void fd__gl_far_sums(fd_simd simd, size_t len, const double *hist, const double *win,
                     double far[FD_GL_BLOCK]);

/* Allocate a bank of n states in `op` (alpha set) and fill it from y and dy,
 * both validated; FD_EDOMAIN if a rate or weight is not finite. Failures
 * are reported as the public function `fn`'s (also fd__gl_init). */
fd_status fd__maxwell_init(fd_frac *op, size_t n, const double *y, const double *dy,
                           const char *fn);
/* Set the tails for validated cut-offs (0 = no tail on that side). */
void fd__maxwell_set_tails(fd_frac *op, double y_low, double y_high);
fd_status fd__gl_init(fd_frac *op, const char *fn);
/* G(omega) of a split bank's continuous model (split.c). */
void fd__split_response(const fd_frac *op, double omega, double *re, double *im);


#endif /* FD_FRAC_IMPL_H */
