/* SPDX-License-Identifier: MIT */
/* Grunwald-Letnikov backend: D^a x(t_i) ~= dt^(-a) sum_k g_k (x_{i-k} - x_0). */
#include <math.h>

#include "../core/error.h"
#include "frac_impl.h"

/* A first stream of a few thousand samples needs no reallocation. */
#define GL_INITIAL_CAPACITY 1024

/* g_k for k in [from, to), given g_{from-1} in g[from-1] (eq. 7). */
static void gl_extend_coefficients(double alpha, double *g, size_t from, size_t to)
{
    for (size_t k = from; k < to; ++k)
        g[k] = g[k - 1] * ((double)k - alpha - 1.0) / (double)k;
}

/* The memory term sum_{k=1..i} g_k h_{i-k}: the part of the sum at sample i
 * that is known before sample i arrives, term by term (the reference,
 * FRACDAMP_KERNEL=reference). */
static double gl_memory_sum(const double *g, const double *hist, size_t i)
{
    double acc = 0.0;
    for (size_t k = 1; k <= i; ++k)
        acc += g[k] * hist[i - k];
    return acc;
}

/* The same sum by blocks (frac_impl.h): rc[cap - 1 - k] = g_k with
 * cap >= i - i % FD_GL_BLOCK + FD_GL_BLOCK. Streaming, bulk and the Newmark
 * stepper all use this one function, so they agree bit for bit. */
static double gl_memory_blocked(fd_gl_engine *e, const double *g, const double *rc, size_t cap,
                                const double *hist, size_t i)
{
    if (e->simd == FD_SIMD_REFERENCE)
        return gl_memory_sum(g, hist, i);
    if (i >= FD_GL_CROSSOVER)
        return fd__gl_conv_memory(&e->conv, g, rc, cap, hist, i);
    const size_t b0 = i - i % FD_GL_BLOCK;
    if (e->b0 != b0) {
        fd__gl_far_sums(e->simd, b0, hist, rc + (cap - 1 - b0), e->far);
        e->b0 = b0;
    }
    double acc = e->far[i - b0];
    for (size_t m = b0; m < i; ++m)
        acc += g[i - m] * hist[m];
    return acc;
}

static void gl_engine_reset(fd_gl_engine *e)
{
    e->simd = fd__simd_select();
    e->b0 = SIZE_MAX;
    fd__gl_conv_init(&e->conv);
    fd__gl_conv_restart(&e->conv);
}

/* Before the sum at row i: the fast convolution's square that starts there. */
static fd_status gl_engine_prepare(fd_gl_engine *e, const fd_alloc_fns *alloc, double alpha,
                                   const double *g, size_t gcap, const double *hist, size_t i,
                                   const char *fn)
{
    if (e->simd == FD_SIMD_REFERENCE)
        return FD_OK;
    return fd__gl_conv_prepare(&e->conv, alloc, e->simd, alpha, g, gcap, hist, i, fn);
}

static void gl_reverse(const double *g, size_t cap, double *rc)
{
    for (size_t k = 0; k < cap; ++k)
        rc[cap - 1 - k] = g[k];
}

fd_status fd__gl_init(fd_frac *op, const char *fn)
{
    fd_gl *gl = &op->b.gl;
    gl->hist = fd__alloc_array(&op->alloc, GL_INITIAL_CAPACITY, sizeof(double));
    gl->coef = fd__alloc_array(&op->alloc, GL_INITIAL_CAPACITY, sizeof(double));
    gl->rcoef = fd__alloc_array(&op->alloc, GL_INITIAL_CAPACITY, sizeof(double));
    if (!gl->hist || !gl->coef || !gl->rcoef) {
        fd__free(&op->alloc, gl->hist);
        fd__free(&op->alloc, gl->coef);
        fd__free(&op->alloc, gl->rcoef);
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    }
    gl->cap = GL_INITIAL_CAPACITY;
    gl->coef[0] = 1.0;
    gl_extend_coefficients(op->alpha, gl->coef, 1, gl->cap);
    gl_reverse(gl->coef, gl->cap, gl->rcoef);
    gl_engine_reset(&gl->engine);
    gl->dt_pow = 1.0;
    gl->x0 = 0.0;
    return FD_OK;
}

static void gl_release(fd_frac *op)
{
    fd__gl_conv_release(&op->b.gl.engine.conv, &op->alloc);
    fd__free(&op->alloc, op->b.gl.hist);
    fd__free(&op->alloc, op->b.gl.coef);
    fd__free(&op->alloc, op->b.gl.rcoef);
}

static fd_status gl_copy(const fd_frac *src, fd_frac *dst, const char *fn)
{
    (void)src;
    return fd__gl_init(dst, fn);
}

static void gl_begin(fd_frac *op, double dt, double x0)
{
    op->b.gl.dt_pow = pow(dt, -op->alpha);
    op->b.gl.x0 = x0;
    op->b.gl.hist[0] = 0.0;
    op->b.gl.engine.b0 = SIZE_MAX; /* a new history */
    fd__gl_conv_restart(&op->b.gl.engine.conv);
}

/* Double the capacity of both arrays (the coefficients continue the
 * recursion). Each realloc that succeeds is kept even
 * if the other fails: the stream's contents are unchanged either way. */
static fd_status gl_grow(fd_frac *op, const char *fn)
{
    fd_gl *gl = &op->b.gl;
    if (gl->cap > SIZE_MAX / 2 / sizeof(double))
        return fd__fail(FD_ESIZE, fn, "a history of %zu samples cannot grow", gl->cap);
    const size_t cap = 2 * gl->cap;
    double *hist = fd__realloc_array(&op->alloc, gl->hist, cap, sizeof(double));
    if (!hist)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    gl->hist = hist;
    double *coef = fd__realloc_array(&op->alloc, gl->coef, cap, sizeof(double));
    if (!coef)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    gl->coef = coef;
    double *rcoef = fd__realloc_array(&op->alloc, gl->rcoef, cap, sizeof(double));
    if (!rcoef) /* coef's new tail is unused until cap grows */
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    gl->rcoef = rcoef;
    gl_extend_coefficients(op->alpha, gl->coef, gl->cap, cap);
    gl_reverse(gl->coef, cap, gl->rcoef);
    gl->cap = cap;
    return FD_OK;
}

static fd_status gl_reserve(fd_frac *op, const char *fn)
{
    fd_gl *gl = &op->b.gl;
    const fd_status st = op->stream_len < gl->cap ? FD_OK : gl_grow(op, fn);
    if (st != FD_OK)
        return st;
    return gl_engine_prepare(&gl->engine, &op->alloc, op->alpha, gl->coef, gl->cap, gl->hist,
                             op->stream_len, fn);
}

/* Its one caller outside lib/frac is fd_newmark_step (gl_history.h), whose
 * name a failure carries (callers of that relabel it). */
fd_status fd__gl_reserve(fd_frac *op)
{
    return gl_reserve(op, "fd_newmark_step");
}

double fd__gl_memory(fd_frac *op)
{
    fd_gl *gl = &op->b.gl;
    return gl_memory_blocked(&gl->engine, gl->coef, gl->rcoef, gl->cap, gl->hist,
                             op->stream_len);
}

void fd__gl_append(fd_frac *op, double x)
{
    op->b.gl.hist[op->stream_len] = x - op->b.gl.x0;
    ++op->stream_len;
}

static fd_status gl_push(fd_frac *op, double x, double *dax, const char *fn)
{
    fd_status st = gl_reserve(op, fn);
    if (st != FD_OK)
        return st;
    const fd_gl *gl = &op->b.gl;
    const double memory = fd__gl_memory(op);
    *dax = gl->dt_pow * (gl->coef[0] * (x - gl->x0) + memory);
    fd__gl_append(op, x);
    return FD_OK;
}

static fd_status gl_apply(const fd_frac *op, double dt, size_t n, const double *x,
                          double *dax, const char *fn)
{
    /* Coefficients for one block beyond n: the far sums of the last block. */
    if (n > SIZE_MAX / 3 / sizeof(double) - FD_GL_BLOCK)
        return fd__fail(FD_ESIZE, fn, "n = %zu is too large", n);
    const size_t cap = n + FD_GL_BLOCK;
    double *scratch = fd__alloc_array(&op->alloc, 3 * cap, sizeof(double));
    if (!scratch)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    double *g = scratch, *rc = scratch + cap, *hist = scratch + 2 * cap;
    g[0] = 1.0;
    gl_extend_coefficients(op->alpha, g, 1, cap);
    gl_reverse(g, cap, rc);
    const double dt_pow = pow(dt, -op->alpha);
    for (size_t i = 0; i < n; ++i)
        hist[i] = x[i] - x[0];
    fd_gl_engine engine;
    gl_engine_reset(&engine);
    dax[0] = 0.0;
    fd_status st = FD_OK;
    for (size_t i = 1; i < n && st == FD_OK; ++i) {
        st = gl_engine_prepare(&engine, &op->alloc, op->alpha, g, cap, hist, i, fn);
        if (st == FD_OK)
            dax[i] = dt_pow * (g[0] * hist[i] + gl_memory_blocked(&engine, g, rc, cap, hist, i));
    }
    fd__gl_conv_release(&engine.conv, &op->alloc);
    fd__free(&op->alloc, scratch);
    return st;
}

const fd_frac_ops fd__gl_ops = {
    .backend = FD_FRAC_GL,
    .release = gl_release,
    .copy = gl_copy,
    .begin = gl_begin,
    .push = gl_push,
    .apply = gl_apply,
};
