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
#include <string.h>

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

/* Where a test expects `call` (a direct call of a public fd_ function) to
 * fail, it also checks that the failure set fd_last_error_message() afresh:
 * the message is primed by another function's failure first, and must then
 * name the called function and say more than its name. */
#define assert_status(call, expected)                                                     \
    do {                                                                                  \
        if ((expected) != FD_OK)                                                          \
            fd_test_prime_error(#call);                                                   \
        fd_status fd_test_st_ = (call);                                                   \
        if (fd_test_st_ != (expected))                                                    \
            fail_msg("%s:%d: %s returned %d (%s), expected %s", __FILE__, __LINE__, #call, \
                     (int)fd_test_st_, fd_status_string(fd_test_st_), #expected);         \
        if (fd_test_st_ != FD_OK)                                                         \
            fd_test_check_message(#call, __FILE__, __LINE__);                             \
    } while (0)

/* The public function a call's text names ("fd_x_y(...)" gives fd_x_y), or
 * 0 when the text is anything else (a variable, a test's own wrapper). */
static inline size_t fd_test_called_name(const char *call)
{
    if (strncmp(call, "fd_", 3) != 0 || strncmp(call, "fd_test_", 8) == 0)
        return 0;
    size_t n = 0;
    while (call[n] == '_' || (call[n] >= 'a' && call[n] <= 'z') || (call[n] >= '0' && call[n] <= '9'))
        ++n;
    return call[n] == '(' ? n : 0;
}

/* Leave a message that no call but fd_rk4_dim (or, for that one,
 * fd_frac_alpha) could have written. */
static inline void fd_test_prime_error(const char *call)
{
    if (strncmp(call, "fd_rk4_dim(", 11) == 0)
        (void)fd_frac_alpha(NULL, NULL);
    else
        (void)fd_rk4_dim(NULL, NULL);
}

static inline void fd_test_check_message(const char *call, const char *file, int line)
{
    const size_t n = fd_test_called_name(call);
    if (n == 0)
        return;
    const char *msg = fd_last_error_message();
    if (strncmp(msg, call, n) != 0 || msg[n] != ':' || msg[n + 1] != ' ' || msg[n + 2] == '\0')
        fail_msg("%s:%d: %s failed, but fd_last_error_message() is \"%s\", not \"%.*s: <why>\"",
                 file, line, call, msg, (int)n, call);
}

#define assert_ok(call) assert_status(call, FD_OK)

/* x'' = -x as z = [x, v]: an fd_ode_fn for a user system's stepper. */
static inline int fd_test_unit_oscillator(double t, const double *z, double *dz, void *user)
{
    (void)t;
    (void)user;
    dz[0] = z[1];
    dz[1] = -z[0];
    return 0;
}

/* ---- Recording a run ---- */

/* Where fd_test_keep (an fd_output_fn) appends the states it is sent. */
typedef struct fd_test_trace {
    double *x, *v;
    size_t n, cap;
} fd_test_trace;

/* Append (x, v); a full trace stops the run (FD_ECANCELLED), not overflows. */
static inline int fd_test_keep(double t, double x, double v, void *user)
{
    (void)t;
    fd_test_trace *tr = user;
    if (tr->n >= tr->cap)
        return 1;
    tr->x[tr->n] = x;
    tr->v[tr->n] = v;
    ++tr->n;
    return 0;
}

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

/* The library's log-spaced bank (trapezoid rule in ln y on [lo, hi], n
 * nodes) without its analytic tails, so that tests measure the bare
 * quadrature. */
static inline fd_status fd_test_log_bank(fd_frac **out, double a, double lo, double hi,
                                         size_t n, const fd_allocator *alloc)
{
    fd_status st = fd_frac_create_maxwell_log(out, a, n, lo, hi, alloc);
    if (st == FD_OK)
        st = fd_frac_maxwell_set_tails(*out, 0.0, 0.0);
    return st;
}

/* ---- Steady-state harmonic fit ----
 * Least-squares fit x(t) ~= A cos(W t) + B sin(W t) over t >= t_from, fed by
 * a driver's output callback. The amplitude is hypot(A, B) and the phase
 * lag atan2(B, A), to compare with H(W). */
typedef struct fd_test_fit {
    double omega, t_from;
    double sxc, sxs, scc, sss, scs;
} fd_test_fit;

static inline int fd_test_fit_output(double t, double x, double v, void *user)
{
    (void)v;
    fd_test_fit *f = user;
    if (t >= f->t_from) {
        const double c = cos(f->omega * t), s = sin(f->omega * t);
        f->sxc += x * c;
        f->sxs += x * s;
        f->scc += c * c;
        f->sss += s * s;
        f->scs += c * s;
    }
    return 0;
}

static inline void fd_test_fit_result(const fd_test_fit *f, double *amp, double *lag)
{
    const double det = f->scc * f->sss - f->scs * f->scs;
    const double a = (f->sxc * f->sss - f->sxs * f->scs) / det;
    const double b = (f->sxs * f->scc - f->sxc * f->scs) / det;
    *amp = hypot(a, b);
    *lag = atan2(b, a);
}

/* |H(W)| and the phase lag of H(W) = 1 / (w0^2 - W^2 + c G), G = g_re + i g_im
 * (G = (iW)^a for the exact operator, fd_frac_maxwell_response for a bank). */
static inline void fd_test_transfer(double w0, double c, double omega, double g_re, double g_im,
                                    double *amp, double *lag)
{
    const double re = w0 * w0 - omega * omega + c * g_re, im = c * g_im;
    *amp = 1.0 / hypot(re, im);
    *lag = atan2(im, re);
}

static inline void fd_test_exact_transfer(double w0, double c, double a, double omega,
                                          double *amp, double *lag)
{
    const double m = pow(omega, a), phi = a * 1.57079632679489661923;
    fd_test_transfer(w0, c, omega, m * cos(phi), m * sin(phi), amp, lag);
}

#endif /* FD_TEST_H */
