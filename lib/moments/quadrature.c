/* SPDX-License-Identifier: MIT */
#include "quadrature.h"

#include <math.h>
#include <string.h>

#include "../core/error.h"

/* Kronrod nodes on [-1, 1] (positive half, the last is 0) and weights; the
 * Gauss weights belong to the odd-indexed nodes (QUADPACK's qk15 rule). */
static const double XK[8] = {0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
                             0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
                             0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
                             0.207784955007898467600689403773245, 0.0};
static const double WK[8] = {0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
                             0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
                             0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
                             0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
static const double WG[4] = {0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
                             0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

/* One interval: its K15 integral and |K15 - G7| per component, into
 * sum[dim] and err[dim]; work: dim doubles. */
static fd_status rule(fd_quad_fn f, void *user, size_t dim, double a, double b, double *sum,
                      double *err, double *work)
{
    const double mid = 0.5 * (a + b), half = 0.5 * (b - a);
    double *gauss = err; /* the G7 sum, turned into the error at the end */
    for (size_t j = 0; j < dim; ++j)
        sum[j] = gauss[j] = 0.0;
    for (int i = 0; i < 15; ++i) {
        const int k = i < 8 ? i : 14 - i; /* node index in the half tables */
        const double x = i < 8 ? -XK[k] : XK[k];
        fd_status st = f(mid + half * x, work, user);
        if (st != FD_OK)
            return st;
        for (size_t j = 0; j < dim; ++j) {
            sum[j] += WK[k] * work[j];
            if (k % 2 == 1) /* the Gauss nodes, 0 (k = 7) included */
                gauss[j] += WG[k / 2] * work[j];
        }
    }
    for (size_t j = 0; j < dim; ++j) {
        sum[j] *= half;
        err[j] = fabs(sum[j] - half * gauss[j]);
    }
    return FD_OK;
}

/* The largest relative error over the components; NaN once one is NaN (a
 * NaN total or error must not pass for a zero error: issue 26). */
static double worst(size_t dim, const double *total, const double *err)
{
    double w = 0.0;
    for (size_t j = 0; j < dim; ++j) {
        if (isnan(total[j]) || isnan(err[j]))
            return NAN;
        const double scale = fabs(total[j]);
        const double r = scale > 0.0 ? err[j] / scale : (err[j] > 0.0 ? INFINITY : 0.0);
        if (!(r <= w))
            w = r;
    }
    return w;
}

fd_status fd__quad_adaptive(fd_quad_fn f, void *user, size_t dim, double rel_tol,
                            size_t max_intervals, const fd_alloc_fns *fns, double *result,
                            double *rel_err, const char *fn)
{
    /* Per interval: [a, b], then dim sums and dim errors. */
    const size_t stride = 2 + 2 * dim, start = 16;
    if (max_intervals < start || dim > SIZE_MAX / 8 / max_intervals)
        return fd__fail(FD_ESIZE, fn, "quadrature sizes out of range (%zu quantities, %zu "
                        "intervals)", dim, max_intervals);
    double *store = fd__alloc_array(fns, max_intervals * stride + 2 * dim, sizeof(double));
    if (!store)
        return fd__fail(FD_ENOMEM, fn, "out of memory");
    double *work = store + max_intervals * stride, *err_total = work + dim;
    size_t count = 0;
    fd_status st = FD_OK;
    /* A uniform start finds narrow peaks a single interval could miss. */
    for (size_t i = 0; i < start && st == FD_OK; ++i, ++count) {
        double *iv = store + count * stride;
        iv[0] = (double)i / (double)start;
        iv[1] = (double)(i + 1) / (double)start;
        st = rule(f, user, dim, iv[0], iv[1], iv + 2, iv + 2 + dim, work);
    }
    while (st == FD_OK) {
        memset(result, 0, dim * sizeof(double));
        memset(err_total, 0, dim * sizeof(double));
        for (size_t i = 0; i < count; ++i) {
            const double *iv = store + i * stride;
            for (size_t j = 0; j < dim; ++j) {
                result[j] += iv[2 + j];
                err_total[j] += iv[2 + dim + j];
            }
        }
        /* Splitting on cannot make an integral finite once a node's value
         * overflowed: stop, the totals show which component it was. */
        size_t bad = dim;
        for (size_t j = 0; j < dim && bad == dim; ++j)
            if (!isfinite(result[j]))
                bad = j;
        if (bad < dim) {
            *rel_err = NAN;
            st = fd__fail(FD_EDIVERGED, fn, "the integral of component %zu is not finite (%g)",
                          bad, result[bad]);
            break;
        }
        *rel_err = worst(dim, result, err_total);
        if (*rel_err <= rel_tol)
            break;
        if (count == max_intervals) {
            st = *rel_err == *rel_err
                     ? fd__fail(FD_ENOCONVERGE, fn, "the adaptive quadrature did not converge: "
                                "relative error %.3g > rel_tol = %g with %zu intervals",
                                *rel_err, rel_tol, count)
                     : fd__fail(FD_ENOCONVERGE, fn, "the adaptive quadrature did not converge: "
                                "the integral is not finite (%zu intervals)", count);
            break;
        }
        /* Split the interval whose error weighs most on some component. */
        size_t pick = 0;
        double pick_w = -1.0;
        for (size_t i = 0; i < count; ++i) {
            const double w = worst(dim, result, store + i * stride + 2 + dim);
            if (w > pick_w) {
                pick_w = w;
                pick = i;
            }
        }
        double *left = store + pick * stride, *right = store + count * stride;
        const double a = left[0], b = left[1], mid = 0.5 * (a + b);
        left[1] = right[0] = mid;
        right[1] = b;
        st = rule(f, user, dim, a, mid, left + 2, left + 2 + dim, work);
        if (st == FD_OK)
            st = rule(f, user, dim, mid, b, right + 2, right + 2 + dim, work);
        ++count;
    }
    fd__free(fns, store);
    return st;
}
