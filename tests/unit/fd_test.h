/* SPDX-License-Identifier: MIT */
/* Shared test helpers: a float-safe closeness assertion (cmocka 1.1.5 has no
 * assert_double_equal and assert_float_equal casts to float), a counting
 * allocator that can be told to fail, and small signal builders. */
#ifndef FD_TEST_H
#define FD_TEST_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <cmocka.h>

#include <fracdamp/fracdamp.h>

/* Pass when |a - b| <= abs_tol + rel_tol * |b| (b is the reference). */
#define assert_close(a, b, abs_tol, rel_tol) \
    fd_test_assert_close((a), (b), (abs_tol), (rel_tol), #a, __FILE__, __LINE__)

static inline void fd_test_assert_close(double a, double b, double abs_tol, double rel_tol,
                                        const char *expr, const char *file, int line)
{
    const double err = fabs(a - b);
    if (!(err <= abs_tol + rel_tol * fabs(b))) {
        fail_msg("%s:%d: %s = %.17g, expected %.17g (|diff| %.3g > %.3g + %.3g * |ref|)", file,
                 line, expr, a, b, err, abs_tol, rel_tol);
    }
}

#define assert_status(call, expected)                                                     \
    do {                                                                                  \
        fd_status fd_test_st_ = (call);                                                   \
        if (fd_test_st_ != (expected))                                                    \
            fail_msg("%s:%d: %s returned %d (%s), expected %s", __FILE__, __LINE__, #call, \
                     (int)fd_test_st_, fd_status_string(fd_test_st_), #expected);         \
    } while (0)

#define assert_ok(call) assert_status(call, FD_OK)

/* ---- Counting allocator with failure injection ---- */

typedef struct fd_test_heap {
    long live;        /* blocks currently allocated */
    long calls;       /* malloc + realloc calls so far */
    long fail_at;     /* the call index that fails (0-based); -1 = never */
    size_t max_bytes; /* requests above this fail; 0 = no limit */
} fd_test_heap;

static inline void *fd_test_malloc(size_t size, void *user)
{
    fd_test_heap *h = user;
    if (h->fail_at >= 0 && h->calls++ == h->fail_at)
        return NULL;
    if (h->max_bytes && size > h->max_bytes)
        return NULL;
    void *p = malloc(size);
    if (p)
        ++h->live;
    return p;
}

static inline void *fd_test_realloc(void *ptr, size_t size, void *user)
{
    fd_test_heap *h = user;
    if (h->fail_at >= 0 && h->calls++ == h->fail_at)
        return NULL;
    if (h->max_bytes && size > h->max_bytes)
        return NULL;
    void *p = realloc(ptr, size);
    if (p && !ptr)
        ++h->live;
    return p;
}

static inline void fd_test_free(void *ptr, void *user)
{
    fd_test_heap *h = user;
    if (ptr)
        --h->live;
    free(ptr);
}

/* ---- Signals ---- */

/* Caputo derivative of t^p (p > 0): Gamma(p+1)/Gamma(p+1-a) t^(p-a). */
static inline double fd_test_caputo_power(double p, double a, double t)
{
    return tgamma(p + 1.0) / tgamma(p + 1.0 - a) * pow(t, p - a);
}

/* A Maxwell bank accurate to ~1e-5 or better in D^a (measured, see the
 * tests): trapezoid rule in s = ln y on [ln lo, ln hi] with n nodes. */
static inline fd_status fd_test_log_bank(fd_frac **out, double a, double lo, double hi,
                                         size_t n, const fd_allocator *alloc)
{
    double *y = malloc(n * sizeof *y), *dy = malloc(n * sizeof *dy);
    if (!y || !dy) {
        free(y);
        free(dy);
        return FD_ENOMEM;
    }
    const double h = (log(hi) - log(lo)) / (double)(n - 1);
    for (size_t j = 0; j < n; ++j) {
        y[j] = exp(log(lo) + h * (double)j);
        dy[j] = y[j] * h * ((j == 0 || j == n - 1) ? 0.5 : 1.0); /* dy = y ds */
    }
    fd_status st = fd_frac_create_maxwell_nodes(out, a, n, y, dy, alloc);
    free(y);
    free(dy);
    return st;
}

#endif /* FD_TEST_H */
