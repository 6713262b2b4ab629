/* SPDX-License-Identifier: MIT */
/* Tabulated loads (fd_forcing_create_table): a record's samples, read by
 * linear interpolation or a natural cubic spline, zero outside. */
#include <math.h>
#include <string.h>

#include "forcing_impl.h"
#include "../core/error.h"

/* Natural cubic spline: second derivatives m with m_0 = m_{n-1} = 0 from the
 * tridiagonal system h_{i-1} m_{i-1} + 2 (h_{i-1} + h_i) m_i + h_i m_{i+1}
 * = 6 (slope_i - slope_{i-1}), solved by elimination (diagonally dominant,
 * so no pivoting). `work` holds n doubles. */
static void spline_second_derivatives(size_t n, const double *t, const double *f, double *m,
                                      double *work)
{
    m[0] = m[n - 1] = 0.0;
    if (n < 3)
        return;
    double *c = work; /* modified super-diagonal */
    double prev_slope = (f[1] - f[0]) / (t[1] - t[0]);
    for (size_t i = 1; i + 1 < n; ++i) {
        const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        const double slope = (f[i + 1] - f[i]) / h1;
        const double diag = 2.0 * (h0 + h1) - (i > 1 ? h0 * c[i - 1] : 0.0);
        const double rhs = 6.0 * (slope - prev_slope) - (i > 1 ? h0 * m[i - 1] : 0.0);
        c[i] = h1 / diag;
        m[i] = rhs / diag;
        prev_slope = slope;
    }
    for (size_t i = n - 2; i >= 1; --i)
        m[i] -= c[i] * m[i + 1];
}

fd_status fd_forcing_create_table(fd_forcing **out, size_t n, const double *t, const double *f,
                                  fd_interp interp, const fd_allocator *alloc)
{
    if (!out || !t || !f)
        return FD_FAIL_NULLS(out, t, f);
    if (n < 2 || n > FD_FORCING_MAX_SAMPLES)
        return FD_FAIL(FD_ESIZE, "n = %zu outside [2, %zu]", n, FD_FORCING_MAX_SAMPLES);
    for (size_t i = 0; i < n; ++i) {
        if (!isfinite(t[i]))
            return FD_FAIL(FD_ENOTFINITE, "t[%zu] is NaN or infinite (%g)", i, t[i]);
        if (!isfinite(f[i]))
            return FD_FAIL(FD_ENOTFINITE, "f[%zu] is NaN or infinite (%g)", i, f[i]);
    }
    for (size_t i = 1; i < n; ++i)
        if (!(t[i] > t[i - 1]))
            return FD_FAIL(FD_EDOMAIN, "t[%zu] = %g must be > t[%zu] = %g (times increase)", i,
                           t[i], i - 1, t[i - 1]);
    if (interp != FD_INTERP_LINEAR && interp != FD_INTERP_CUBIC)
        return FD_FAIL(FD_EDOMAIN, "interp = %d is not FD_INTERP_LINEAR or FD_INTERP_CUBIC",
                       (int)interp);
    fd_alloc_fns fns;
    fd__alloc_init(&fns, alloc);
    double *block = fd__alloc_array(&fns, n, 4 * sizeof(double));
    if (!block)
        return FD_FAIL_NOMEM();
    fd_forcing *fc;
    fd_status st = fd__forcing_new(&fc, FD_FORCING_TABLE, &fns, __func__);
    if (st != FD_OK) {
        fd__free(&fns, block);
        return st;
    }
    fd_table *tb = &fc->p.table;
    tb->n = n;
    tb->t = block;
    tb->f = block + n;
    tb->m = block + 2 * n;
    tb->interp = interp;
    tb->last = 0;
    memcpy(tb->t, t, n * sizeof(double));
    memcpy(tb->f, f, n * sizeof(double));
    memset(tb->m, 0, n * sizeof(double));
    if (interp == FD_INTERP_CUBIC)
        spline_second_derivatives(n, tb->t, tb->f, tb->m, block + 3 * n);
    *out = fc;
    return FD_OK;
}

double fd__table_value(fd_table *tb, double t)
{
    if (!(t >= tb->t[0]) || !(t <= tb->t[tb->n - 1]))
        return 0.0;
    /* Steppers read in time order: try the previous interval and its
     * neighbour before a binary search. */
    size_t i = tb->last;
    if (!(tb->t[i] <= t && t <= tb->t[i + 1])) {
        if (i + 2 < tb->n && tb->t[i + 1] <= t && t <= tb->t[i + 2]) {
            ++i;
        } else {
            size_t lo = 0, hi = tb->n - 1;
            while (hi - lo > 1) {
                const size_t mid = lo + (hi - lo) / 2;
                if (tb->t[mid] <= t)
                    lo = mid;
                else
                    hi = mid;
            }
            i = lo;
        }
        tb->last = i;
    }
    const double h = tb->t[i + 1] - tb->t[i];
    const double u = (t - tb->t[i]) / h, v = 1.0 - u;
    double value = v * tb->f[i] + u * tb->f[i + 1];
    if (tb->interp == FD_INTERP_CUBIC)
        value += h * h / 6.0 * ((v * v * v - v) * tb->m[i] + (u * u * u - u) * tb->m[i + 1]);
    return value;
}
