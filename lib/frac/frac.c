/* SPDX-License-Identifier: MIT */
/* The fd_frac handle: argument checks, then dispatch to the backend table.
 * Every check happens before anything is written, so an error leaves the
 * handle and the outputs untouched. */
#include <math.h>

#include "frac_impl.h"
#include "../core/error.h"

static int alpha_status(double alpha)
{
    if (!isfinite(alpha))
        return FD_ENOTFINITE;
    if (!(alpha > 0.0 && alpha < 1.0))
        return FD_EDOMAIN;
    return FD_OK;
}

/* Allocate an empty handle with `ops`; the backend init fills it. */
static fd_status frac_new(fd_frac **op, const fd_frac_ops *ops, double alpha,
                          const fd_alloc_fns *fns)
{
    fd_frac *h = fns->malloc_fn(sizeof *h, fns->user);
    if (!h)
        return FD_ENOMEM;
    h->ops = ops;
    h->alloc = *fns;
    h->alpha = alpha;
    h->dt = 0.0;
    h->stream_len = 0;
    *op = h;
    return FD_OK;
}

/* Create a Maxwell handle from validated nodes. */
static fd_status maxwell_create(fd_frac **out, double alpha, size_t n, const double *y,
                                const double *dy, const fd_allocator *alloc)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_frac *op;
    fd_status st = frac_new(&op, &fd__maxwell_ops, alpha, &fns);
    if (st != FD_OK)
        return st;
    st = fd__maxwell_init(op, n, y, dy);
    if (st != FD_OK) {
        fns.free_fn(op, fns.user);
        return st;
    }
    *out = op;
    return FD_OK;
}

/* Builders that generate their nodes fill temporary arrays, taken from the
 * caller's allocator so that a failure there is reported like any other. */
typedef void (*node_fill_fn)(size_t n, double *y, double *dy, const void *ctx);

static fd_status maxwell_create_generated(fd_frac **out, double alpha, size_t n,
                                          node_fill_fn fill, const void *ctx,
                                          const fd_allocator *alloc)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    double *nodes = fd__alloc_array(&fns, n, 2 * sizeof(double));
    if (!nodes)
        return FD_ENOMEM;
    fill(n, nodes, nodes + n, ctx);
    fd_status st = maxwell_create(out, alpha, n, nodes, nodes + n, alloc);
    fd__free(&fns, nodes);
    return st;
}

typedef struct segments_spec {
    size_t nseg;
    const double *y_lo, *y_hi;
    const size_t *count;
} segments_spec;

/* The paper's rule: right endpoints y_lo + k dy, k = 1..count, weight dy. */
static void fill_segments(size_t n, double *y, double *dy, const void *ctx)
{
    (void)n;
    const segments_spec *sp = ctx;
    size_t j = 0;
    for (size_t s = 0; s < sp->nseg; ++s) {
        const double step = (sp->y_hi[s] - sp->y_lo[s]) / (double)sp->count[s];
        for (size_t k = 1; k <= sp->count[s]; ++k, ++j) {
            y[j] = sp->y_lo[s] + (double)k * step;
            dy[j] = step;
        }
    }
}

/* Trapezoid rule in s = ln y on [range[0], range[1]]: the integrand
 * y^(2a) u_y(t) is smooth in s and decays at both ends, where the tails
 * take over. */
static void fill_log(size_t n, double *y, double *dy, const void *ctx)
{
    const double *range = ctx;
    const double s0 = log(range[0]), ds = (log(range[1]) - s0) / (double)(n - 1);
    for (size_t j = 0; j < n; ++j) {
        y[j] = j + 1 == n ? range[1] : exp(s0 + ds * (double)j);
        dy[j] = y[j] * ds * ((j == 0 || j + 1 == n) ? 0.5 : 1.0);
    }
}

fd_status fd_frac_create_maxwell_nodes(fd_frac **out, double alpha, size_t n,
                                       const double *y, const double *dy,
                                       const fd_allocator *alloc)
{
    if (!out || !y || !dy)
        return FD_FAIL_NULLS(out, y, dy);
    fd_status st = alpha_status(alpha);
    if (st != FD_OK)
        return st;
    if (n == 0 || n > FD_FRAC_MAX_STATES)
        return FD_ESIZE;
    for (size_t j = 0; j < n; ++j)
        if (!isfinite(y[j]) || !isfinite(dy[j]))
            return FD_ENOTFINITE;
    for (size_t j = 0; j < n; ++j)
        if (!(y[j] > 0.0) || !(dy[j] > 0.0))
            return FD_EDOMAIN;
    return maxwell_create(out, alpha, n, y, dy, alloc);
}

fd_status fd_frac_create_maxwell_segments(fd_frac **out, double alpha, size_t nseg,
                                          const double *y_lo, const double *y_hi,
                                          const size_t *count, const fd_allocator *alloc)
{
    if (!out || !y_lo || !y_hi || !count)
        return FD_FAIL_NULLS(out, y_lo, y_hi, count);
    fd_status st = alpha_status(alpha);
    if (st != FD_OK)
        return st;
    if (nseg == 0)
        return FD_ESIZE;
    size_t n = 0;
    for (size_t s = 0; s < nseg; ++s) {
        if (!isfinite(y_lo[s]) || !isfinite(y_hi[s]))
            return FD_ENOTFINITE;
        if (!(y_lo[s] >= 0.0) || !(y_hi[s] > y_lo[s]))
            return FD_EDOMAIN;
        /* Compare before adding so the running total cannot wrap. */
        if (count[s] == 0 || count[s] > FD_FRAC_MAX_STATES - n)
            return FD_ESIZE;
        n += count[s];
    }
    const segments_spec spec = {nseg, y_lo, y_hi, count};
    return maxwell_create_generated(out, alpha, n, fill_segments, &spec, alloc);
}

fd_status fd_frac_create_maxwell_log(fd_frac **out, double alpha, size_t n, double y_min,
                                     double y_max, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    fd_status st = alpha_status(alpha);
    if (st != FD_OK)
        return st;
    if (n < 2 || n > FD_FRAC_MAX_STATES)
        return FD_ESIZE;
    if (!isfinite(y_min) || !isfinite(y_max))
        return FD_ENOTFINITE;
    if (!(y_min > 0.0) || !(y_max > y_min))
        return FD_EDOMAIN;
    const double range[2] = {y_min, y_max};
    st = maxwell_create_generated(out, alpha, n, fill_log, range, alloc);
    if (st == FD_OK)
        fd__maxwell_set_tails(*out, y_min, y_max);
    return st;
}

fd_status fd_frac_create_maxwell_grid(fd_frac **out, double alpha, fd_frac_grid grid,
                                      const fd_allocator *alloc)
{
    switch (grid) {
    case FD_FRAC_GRID_PAPER: {
        /* Seed paper, section 3: 200 steps on [0, 0.05], 100 on [0.05, 20]. */
        static const double lo[] = {0.0, 0.05};
        static const double hi[] = {0.05, 20.0};
        static const size_t count[] = {200, 100};
        return fd_frac_create_maxwell_segments(out, alpha, 2, lo, hi, count, alloc);
    }
    }
    if (!out)
        return FD_FAIL_NULLS(out);
    return FD_EDOMAIN;
}

fd_status fd_frac_create_gl(fd_frac **out, double alpha, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    fd_status st = alpha_status(alpha);
    if (st != FD_OK)
        return st;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_frac *op;
    st = frac_new(&op, &fd__gl_ops, alpha, &fns);
    if (st != FD_OK)
        return st;
    st = fd__gl_init(op);
    if (st != FD_OK) {
        fns.free_fn(op, fns.user);
        return st;
    }
    *out = op;
    return FD_OK;
}

fd_status fd_frac_clone(const fd_frac *src, fd_frac **out)
{
    if (!src || !out)
        return FD_FAIL_NULLS(src, out);
    fd_frac *op;
    fd_status st = frac_new(&op, src->ops, src->alpha, &src->alloc);
    if (st != FD_OK)
        return st;
    st = src->ops->copy(src, op);
    if (st != FD_OK) {
        src->alloc.free_fn(op, src->alloc.user);
        return st;
    }
    *out = op;
    return FD_OK;
}

void fd_frac_free(fd_frac **op)
{
    if (!op || !*op)
        return;
    fd_frac *h = *op;
    const fd_alloc_fns fns = h->alloc;
    h->ops->release(h);
    fns.free_fn(h, fns.user);
    *op = NULL;
}

fd_status fd_frac_alpha(const fd_frac *op, double *alpha)
{
    if (!op || !alpha)
        return FD_FAIL_NULLS(op, alpha);
    *alpha = op->alpha;
    return FD_OK;
}

fd_status fd_frac_get_backend(const fd_frac *op, fd_frac_backend *backend)
{
    if (!op || !backend)
        return FD_FAIL_NULLS(op, backend);
    *backend = op->ops->backend;
    return FD_OK;
}

fd_status fd_frac_states(const fd_frac *op, size_t *n)
{
    if (!op || !n)
        return FD_FAIL_NULLS(op, n);
    *n = op->ops->backend == FD_FRAC_MAXWELL ? op->b.mw.n : 0;
    return FD_OK;
}

/* Common checks of the Maxwell query functions. */
static fd_status maxwell_query_status(const fd_frac *op, size_t n, const void *a,
                                      const void *b)
{
    if (!op || (!a && !b))
        return FD_ENULL;
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    if (n != op->b.mw.n)
        return FD_ESIZE;
    return FD_OK;
}

static void copy_doubles(double *dst, const double *src, size_t n)
{
    if (dst)
        for (size_t j = 0; j < n; ++j)
            dst[j] = src[j];
}

fd_status fd_frac_maxwell_nodes(const fd_frac *op, size_t n, double *y, double *dy)
{
    fd_status st = maxwell_query_status(op, n, y, dy);
    if (st != FD_OK)
        return st;
    copy_doubles(y, op->b.mw.y, n);
    copy_doubles(dy, op->b.mw.dy, n);
    return FD_OK;
}

fd_status fd_frac_maxwell_coefficients(const fd_frac *op, size_t n, double *rate,
                                       double *weight)
{
    fd_status st = maxwell_query_status(op, n, rate, weight);
    if (st != FD_OK)
        return st;
    copy_doubles(rate, op->b.mw.rate, n);
    copy_doubles(weight, op->b.mw.weight, n);
    return FD_OK;
}

fd_status fd_frac_maxwell_set_tails(fd_frac *op, double y_low, double y_high)
{
    if (!op)
        return FD_FAIL_NULLS(op);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    if (!isfinite(y_low) || !isfinite(y_high))
        return FD_ENOTFINITE;
    if (y_low < 0.0 || y_high < 0.0 || (y_high > 0.0 && y_high <= y_low))
        return FD_EDOMAIN;
    if (y_high > 0.0 && op->b.mw.split_lag > 0.0)
        return FD_EDOMAIN; /* a split bank's short lags are exact already */
    fd__maxwell_set_tails(op, y_low, y_high);
    return FD_OK;
}

fd_status fd_frac_maxwell_tails(const fd_frac *op, double *k_elastic, double *k_viscous)
{
    if (!op || !k_elastic || !k_viscous)
        return FD_FAIL_NULLS(op, k_elastic, k_viscous);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    *k_elastic = op->b.mw.k_elastic;
    *k_viscous = op->b.mw.k_viscous;
    return FD_OK;
}

fd_status fd_frac_maxwell_split_lag(const fd_frac *op, double *lag)
{
    if (!op || !lag)
        return FD_FAIL_NULLS(op, lag);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    *lag = op->b.mw.split_lag;
    return FD_OK;
}

fd_status fd_frac_maxwell_derivs(const fd_frac *op, const double *u, double xdot, double *du)
{
    if (!op || !u || !du)
        return FD_FAIL_NULLS(op, u, du);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    if (!isfinite(xdot))
        return FD_ENOTFINITE;
    const fd_maxwell *mw = &op->b.mw;
    for (size_t j = 0; j < mw->n; ++j)
        du[j] = xdot - mw->rate[j] * u[j];
    return FD_OK;
}

fd_status fd_frac_maxwell_eval(const fd_frac *op, const double *u, double *dax)
{
    if (!op || !u || !dax)
        return FD_FAIL_NULLS(op, u, dax);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    const fd_maxwell *mw = &op->b.mw;
    double acc = 0.0;
    for (size_t j = 0; j < mw->n; ++j)
        acc += mw->weight[j] * u[j];
    *dax = acc;
    return FD_OK;
}

fd_status fd_frac_maxwell_response(const fd_frac *op, double omega, double *re, double *im)
{
    if (!op || !re || !im)
        return FD_FAIL_NULLS(op, re, im);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return FD_EBACKEND;
    if (!isfinite(omega))
        return FD_ENOTFINITE;
    if (omega < 0.0)
        return FD_EDOMAIN;
    const fd_maxwell *mw = &op->b.mw;
    if (mw->split_lag > 0.0) {
        fd__split_response(op, omega, re, im);
        return FD_OK;
    }
    /* i w / (r + i w) = (w^2 + i w r) / (r^2 + w^2), real arithmetic only. */
    const double w2 = omega * omega;
    double acc_re = 0.0, acc_im = 0.0;
    for (size_t j = 0; j < mw->n; ++j) {
        const double r = mw->rate[j];
        const double scale = mw->weight[j] / (r * r + w2);
        acc_re += scale * w2;
        acc_im += scale * omega * r;
    }
    /* Tails: k_elastic + i w k_viscous. */
    *re = acc_re + mw->k_elastic;
    *im = acc_im + omega * mw->k_viscous;
    return FD_OK;
}

fd_status fd_frac_gl_coefficients(const fd_frac *op, size_t n, double *g)
{
    if (!op || !g)
        return FD_FAIL_NULLS(op, g);
    if (op->ops->backend != FD_FRAC_GL)
        return FD_EBACKEND;
    if (n == 0)
        return FD_ESIZE;
    /* The handle caches the first `cap` coefficients; beyond them continue
     * the same recursion, so every entry equals what a stream uses. */
    const fd_gl *gl = &op->b.gl;
    const size_t cached = n < gl->cap ? n : gl->cap;
    copy_doubles(g, gl->coef, cached);
    for (size_t k = cached; k < n; ++k)
        g[k] = g[k - 1] * ((double)k - op->alpha - 1.0) / (double)k;
    return FD_OK;
}

static fd_status step_status(double dt)
{
    if (!isfinite(dt))
        return FD_ENOTFINITE;
    if (!(dt > 0.0))
        return FD_EDOMAIN;
    return FD_OK;
}

/* A split bank's history is fitted for lags >= its split lag only. */
static fd_status split_step_status(const fd_frac *op, double dt)
{
    if (op->ops->backend == FD_FRAC_MAXWELL && dt < op->b.mw.split_lag)
        return FD_EDOMAIN;
    return FD_OK;
}

fd_status fd_frac_stream_begin(fd_frac *op, double dt, double x0)
{
    if (!op)
        return FD_FAIL_NULLS(op);
    if (!isfinite(x0))
        return FD_ENOTFINITE;
    fd_status st = step_status(dt);
    if (st == FD_OK)
        st = split_step_status(op, dt);
    if (st != FD_OK)
        return st;
    op->ops->begin(op, dt, x0);
    op->dt = dt;
    op->stream_len = 1;
    return FD_OK;
}

fd_status fd_frac_stream_push(fd_frac *op, double x, double *dax)
{
    if (!op || !dax)
        return FD_FAIL_NULLS(op, dax);
    if (!isfinite(x))
        return FD_ENOTFINITE;
    if (op->stream_len == 0)
        return FD_ESTATE;
    double value;
    fd_status st = op->ops->push(op, x, &value);
    if (st != FD_OK)
        return st;
    *dax = value;
    return FD_OK;
}

fd_status fd_frac_stream_length(const fd_frac *op, size_t *n)
{
    if (!op || !n)
        return FD_FAIL_NULLS(op, n);
    if (op->stream_len == 0)
        return FD_ESTATE;
    *n = op->stream_len;
    return FD_OK;
}

fd_status fd_frac_apply(const fd_frac *op, double dt, size_t n, const double *x, double *dax)
{
    if (!op || !x || !dax)
        return FD_FAIL_NULLS(op, x, dax);
    fd_status st = step_status(dt);
    if (st == FD_OK)
        st = split_step_status(op, dt);
    if (st != FD_OK)
        return st;
    /* The largest scratch is GL's two n-arrays; refuse sizes it cannot hold. */
    if (n == 0 || n > SIZE_MAX / (2 * sizeof(double)))
        return FD_ESIZE;
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i]))
            return FD_ENOTFINITE;
    return op->ops->apply(op, dt, n, x, dax);
}
