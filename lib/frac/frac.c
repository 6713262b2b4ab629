/* SPDX-License-Identifier: MIT */
/* The fd_frac handle: argument checks, then dispatch to the backend table.
 * Every check happens before anything is written, so an error leaves the
 * handle and the outputs untouched. */
#include <math.h>

#include "frac_impl.h"
#include "../core/error.h"

/* Helpers that check or allocate take the public caller's name `fn`. */
static fd_status alpha_status(const char *fn, double alpha)
{
    if (!isfinite(alpha))
        return fd__fail(FD_ENOTFINITE, fn, "alpha is NaN or infinite (%g)", alpha);
    if (!(alpha > 0.0 && alpha < 1.0))
        return fd__fail(FD_EDOMAIN, fn, "alpha = %g outside (0, 1)", alpha);
    return FD_OK;
}

static fd_status not_maxwell(const char *fn)
{
    return fd__fail(FD_EBACKEND, fn, "not a Maxwell-bank operator (backend is GL)");
}

/* Allocate an empty handle with `ops`; the backend init fills it. */
static fd_status frac_new(fd_frac **op, const fd_frac_ops *ops, double alpha,
                          const fd_alloc_fns *fns, const char *fn)
{
    fd_frac *h = fns->malloc_fn(sizeof *h, fns->user);
    if (!h)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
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
                                const double *dy, const fd_allocator *alloc, const char *fn)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_frac *op;
    fd_status st = frac_new(&op, &fd__maxwell_ops, alpha, &fns, fn);
    if (st != FD_OK)
        return st;
    st = fd__maxwell_init(op, n, y, dy, fn);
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
                                          const fd_allocator *alloc, const char *fn)
{
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    double *nodes = fd__alloc_array(&fns, n, 2 * sizeof(double));
    if (!nodes)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    fill(n, nodes, nodes + n, ctx);
    fd_status st = maxwell_create(out, alpha, n, nodes, nodes + n, alloc, fn);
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
    fd_status st = alpha_status(__func__, alpha);
    if (st != FD_OK)
        return st;
    if (n == 0 || n > FD_FRAC_MAX_STATES)
        return FD_FAIL(FD_ESIZE, "n = %zu outside [1, %zu]", n, FD_FRAC_MAX_STATES);
    for (size_t j = 0; j < n; ++j)
        if (!isfinite(y[j]) || !isfinite(dy[j]))
            return FD_FAIL(FD_ENOTFINITE, "%s[%zu] is NaN or infinite (%g)",
                           isfinite(y[j]) ? "dy" : "y", j, isfinite(y[j]) ? dy[j] : y[j]);
    for (size_t j = 0; j < n; ++j)
        if (!(y[j] > 0.0) || !(dy[j] > 0.0))
            return FD_FAIL(FD_EDOMAIN, "%s[%zu] = %g must be > 0", y[j] > 0.0 ? "dy" : "y", j,
                           y[j] > 0.0 ? dy[j] : y[j]);
    return maxwell_create(out, alpha, n, y, dy, alloc, __func__);
}

fd_status fd_frac_create_maxwell_segments(fd_frac **out, double alpha, size_t nseg,
                                          const double *y_lo, const double *y_hi,
                                          const size_t *count, const fd_allocator *alloc)
{
    if (!out || !y_lo || !y_hi || !count)
        return FD_FAIL_NULLS(out, y_lo, y_hi, count);
    fd_status st = alpha_status(__func__, alpha);
    if (st != FD_OK)
        return st;
    if (nseg == 0)
        return FD_FAIL(FD_ESIZE, "nseg = 0 must be >= 1");
    size_t n = 0;
    for (size_t s = 0; s < nseg; ++s) {
        if (!isfinite(y_lo[s]) || !isfinite(y_hi[s]))
            return FD_FAIL(FD_ENOTFINITE, "%s[%zu] is NaN or infinite (%g)",
                           isfinite(y_lo[s]) ? "y_hi" : "y_lo", s,
                           isfinite(y_lo[s]) ? y_hi[s] : y_lo[s]);
        if (!(y_lo[s] >= 0.0))
            return FD_FAIL(FD_EDOMAIN, "y_lo[%zu] = %g must be >= 0", s, y_lo[s]);
        if (!(y_hi[s] > y_lo[s]))
            return FD_FAIL(FD_EDOMAIN, "y_hi[%zu] = %g must be > y_lo[%zu] = %g", s, y_hi[s],
                           s, y_lo[s]);
        /* Compare before adding so the running total cannot wrap. */
        if (count[s] == 0)
            return FD_FAIL(FD_ESIZE, "count[%zu] = 0 must be >= 1", s);
        if (count[s] > FD_FRAC_MAX_STATES - n)
            return FD_FAIL(FD_ESIZE, "count[%zu] = %zu takes the total past %zu states", s,
                           count[s], FD_FRAC_MAX_STATES);
        n += count[s];
    }
    const segments_spec spec = {nseg, y_lo, y_hi, count};
    return maxwell_create_generated(out, alpha, n, fill_segments, &spec, alloc, __func__);
}

fd_status fd_frac_create_maxwell_log(fd_frac **out, double alpha, size_t n, double y_min,
                                     double y_max, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    fd_status st = alpha_status(__func__, alpha);
    if (st != FD_OK)
        return st;
    if (n < 2 || n > FD_FRAC_MAX_STATES)
        return FD_FAIL(FD_ESIZE, "n = %zu outside [2, %zu]", n, FD_FRAC_MAX_STATES);
    if (!isfinite(y_min))
        return FD_FAIL(FD_ENOTFINITE, "y_min is NaN or infinite (%g)", y_min);
    if (!isfinite(y_max))
        return FD_FAIL(FD_ENOTFINITE, "y_max is NaN or infinite (%g)", y_max);
    if (!(y_min > 0.0))
        return FD_FAIL(FD_EDOMAIN, "y_min = %g must be > 0", y_min);
    if (!(y_max > y_min))
        return FD_FAIL(FD_EDOMAIN, "y_max = %g must be > y_min = %g", y_max, y_min);
    const double range[2] = {y_min, y_max};
    st = maxwell_create_generated(out, alpha, n, fill_log, range, alloc, __func__);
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
        return fd__fail_as(fd_frac_create_maxwell_segments(out, alpha, 2, lo, hi, count, alloc),
                           __func__);
    }
    }
    if (!out)
        return FD_FAIL_NULLS(out);
    return FD_FAIL(FD_EDOMAIN, "grid = %d is not a known fd_frac_grid", (int)grid);
}

fd_status fd_frac_create_gl(fd_frac **out, double alpha, const fd_allocator *alloc)
{
    if (!out)
        return FD_FAIL_NULLS(out);
    fd_status st = alpha_status(__func__, alpha);
    if (st != FD_OK)
        return st;
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    fd_frac *op;
    st = frac_new(&op, &fd__gl_ops, alpha, &fns, __func__);
    if (st != FD_OK)
        return st;
    st = fd__gl_init(op, __func__);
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
    fd_status st = frac_new(&op, src->ops, src->alpha, &src->alloc, __func__);
    if (st != FD_OK)
        return st;
    st = src->ops->copy(src, op, __func__);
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
static fd_status maxwell_query_status(const char *fn, const fd_frac *op, size_t n,
                                      const void *a, const void *b, const char *names)
{
    if (!op)
        return fd__fail(FD_ENULL, fn, "op is NULL");
    if (!a && !b)
        return fd__fail(FD_ENULL, fn, "%s are both NULL", names);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return not_maxwell(fn);
    if (n != op->b.mw.n)
        return fd__fail(FD_ESIZE, fn, "n = %zu does not match the bank's %zu states", n,
                        op->b.mw.n);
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
    fd_status st = maxwell_query_status(__func__, op, n, y, dy, "y and dy");
    if (st != FD_OK)
        return st;
    copy_doubles(y, op->b.mw.y, n);
    copy_doubles(dy, op->b.mw.dy, n);
    return FD_OK;
}

fd_status fd_frac_maxwell_coefficients(const fd_frac *op, size_t n, double *rate,
                                       double *weight)
{
    fd_status st = maxwell_query_status(__func__, op, n, rate, weight, "rate and weight");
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
        return not_maxwell(__func__);
    if (!isfinite(y_low))
        return FD_FAIL(FD_ENOTFINITE, "y_low is NaN or infinite (%g)", y_low);
    if (!isfinite(y_high))
        return FD_FAIL(FD_ENOTFINITE, "y_high is NaN or infinite (%g)", y_high);
    if (y_low < 0.0 || y_high < 0.0)
        return FD_FAIL(FD_EDOMAIN, "%s = %g must be >= 0", y_low < 0.0 ? "y_low" : "y_high",
                       y_low < 0.0 ? y_low : y_high);
    if (y_high > 0.0 && y_high <= y_low)
        return FD_FAIL(FD_EDOMAIN, "y_high = %g must be 0 or > y_low = %g", y_high, y_low);
    if (y_high > 0.0 && op->b.mw.split_lag > 0.0) /* its short lags are exact already */
        return FD_FAIL(FD_EDOMAIN, "y_high = %g must be 0 on a split bank", y_high);
    fd__maxwell_set_tails(op, y_low, y_high);
    return FD_OK;
}

fd_status fd_frac_maxwell_tails(const fd_frac *op, double *k_elastic, double *k_viscous)
{
    if (!op || !k_elastic || !k_viscous)
        return FD_FAIL_NULLS(op, k_elastic, k_viscous);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return not_maxwell(__func__);
    *k_elastic = op->b.mw.k_elastic;
    *k_viscous = op->b.mw.k_viscous;
    return FD_OK;
}

fd_status fd_frac_maxwell_split_lag(const fd_frac *op, double *lag)
{
    if (!op || !lag)
        return FD_FAIL_NULLS(op, lag);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return not_maxwell(__func__);
    *lag = op->b.mw.split_lag;
    return FD_OK;
}

fd_status fd_frac_maxwell_derivs(const fd_frac *op, const double *u, double xdot, double *du)
{
    if (!op || !u || !du)
        return FD_FAIL_NULLS(op, u, du);
    if (op->ops->backend != FD_FRAC_MAXWELL)
        return not_maxwell(__func__);
    if (!isfinite(xdot))
        return FD_FAIL(FD_ENOTFINITE, "xdot is NaN or infinite (%g)", xdot);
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
        return not_maxwell(__func__);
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
        return not_maxwell(__func__);
    if (!isfinite(omega))
        return FD_FAIL(FD_ENOTFINITE, "omega is NaN or infinite (%g)", omega);
    if (omega < 0.0)
        return FD_FAIL(FD_EDOMAIN, "omega = %g must be >= 0", omega);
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
        return FD_FAIL(FD_EBACKEND, "not a GL operator (backend is Maxwell)");
    if (n == 0)
        return FD_FAIL(FD_ESIZE, "n = 0 must be >= 1");
    /* The handle caches the first `cap` coefficients; beyond them continue
     * the same recursion, so every entry equals what a stream uses. */
    const fd_gl *gl = &op->b.gl;
    const size_t cached = n < gl->cap ? n : gl->cap;
    copy_doubles(g, gl->coef, cached);
    for (size_t k = cached; k < n; ++k)
        g[k] = g[k - 1] * ((double)k - op->alpha - 1.0) / (double)k;
    return FD_OK;
}

static fd_status step_status(const char *fn, double dt)
{
    if (!isfinite(dt))
        return fd__fail(FD_ENOTFINITE, fn, "dt is NaN or infinite (%g)", dt);
    if (!(dt > 0.0))
        return fd__fail(FD_EDOMAIN, fn, "dt = %g must be > 0", dt);
    return FD_OK;
}

/* A split bank's history is fitted for lags >= its split lag only. */
static fd_status split_step_status(const char *fn, const fd_frac *op, double dt)
{
    if (op->ops->backend == FD_FRAC_MAXWELL && dt < op->b.mw.split_lag)
        return fd__fail(FD_EDOMAIN, fn, "dt = %g must be >= the split lag %g", dt,
                        op->b.mw.split_lag);
    return FD_OK;
}

fd_status fd_frac_stream_begin(fd_frac *op, double dt, double x0)
{
    if (!op)
        return FD_FAIL_NULLS(op);
    if (!isfinite(x0))
        return FD_FAIL(FD_ENOTFINITE, "x0 is NaN or infinite (%g)", x0);
    fd_status st = step_status(__func__, dt);
    if (st == FD_OK)
        st = split_step_status(__func__, op, dt);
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
        return FD_FAIL(FD_ENOTFINITE, "x is NaN or infinite (%g)", x);
    if (op->stream_len == 0)
        return FD_FAIL(FD_ESTATE, "no stream begun: call fd_frac_stream_begin first");
    double value;
    fd_status st = op->ops->push(op, x, &value, __func__);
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
        return FD_FAIL(FD_ESTATE, "no stream begun: call fd_frac_stream_begin first");
    *n = op->stream_len;
    return FD_OK;
}

fd_status fd_frac_apply(const fd_frac *op, double dt, size_t n, const double *x, double *dax)
{
    if (!op || !x || !dax)
        return FD_FAIL_NULLS(op, x, dax);
    fd_status st = step_status(__func__, dt);
    if (st == FD_OK)
        st = split_step_status(__func__, op, dt);
    if (st != FD_OK)
        return st;
    /* The largest scratch is GL's two n-arrays; refuse sizes it cannot hold. */
    if (n == 0)
        return FD_FAIL(FD_ESIZE, "n = 0 must be >= 1");
    if (n > SIZE_MAX / (2 * sizeof(double)))
        return FD_FAIL(FD_ESIZE, "n = %zu is too large", n);
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(x[i]))
            return FD_FAIL(FD_ENOTFINITE, "x[%zu] is NaN or infinite (%g)", i, x[i]);
    return op->ops->apply(op, dt, n, x, dax, __func__);
}
