/* SPDX-License-Identifier: MIT */
/* Grunwald-Letnikov backend against exact references. */
#include "fd_test.h"

static const double alphas[] = {0.1, 0.3, 0.5, 0.6, 0.9};
static const double powers[] = {1.0, 2.0, 1.5};

/* D^a of t^p at t = 1 by bulk GL with step dt. */
static double gl_power_at_one(double a, double p, double dt)
{
    const size_t n = (size_t)llround(1.0 / dt) + 1;
    double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d);
    assert_non_null(x);
    assert_non_null(d);
    for (size_t i = 0; i < n; ++i)
        x[i] = pow((double)i * dt, p);
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, a, NULL));
    assert_ok(fd_frac_apply(op, dt, n, x, d));
    const double v = d[n - 1];
    fd_frac_free(&op);
    free(x);
    free(d);
    return v;
}

static void coefficients_match_binomial_form(void **state)
{
    (void)state;
    /* g_k = (-1)^k binom(a, k) = Gamma(k - a) / (Gamma(-a) k!). The check
     * runs past the handle's cached 1024 coefficients. lgamma's absolute
     * error grows like eps * lgamma(k) ~ 1e-16 * 3e4 at k = 4000, so 1e-10
     * relative is a safe bound for the recursion's agreement. */
    const size_t n = 4000;
    double *g = malloc(n * sizeof *g);
    assert_non_null(g);
    for (size_t ia = 0; ia < 5; ++ia) {
        const double a = alphas[ia];
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_gl(&op, a, NULL));
        assert_ok(fd_frac_gl_coefficients(op, n, g));
        assert_true(g[0] == 1.0);
        assert_close(g[1], -a, 0.0, 1e-15);
        assert_close(g[2], a * (a - 1.0) / 2.0, 0.0, 4e-15); /* a few ulps */
        const size_t ks[] = {3, 10, 100, 1023, 1024, 1025, 3999};
        for (size_t i = 0; i < sizeof ks / sizeof ks[0]; ++i) {
            const double k = (double)ks[i];
            const double ref = -exp(lgamma(k - a) - lgamma(k + 1.0) - lgamma(-a));
            assert_close(g[ks[i]], ref, 0.0, 1e-10);
        }
        /* Partial sums have the closed form Gamma(N+1-a) / (Gamma(1-a) N!). */
        double sum = 0.0;
        for (size_t k = 0; k < n; ++k)
            sum += g[k];
        const double N = (double)(n - 1);
        assert_close(sum, exp(lgamma(N + 1.0 - a) - lgamma(1.0 - a) - lgamma(N + 1.0)), 0.0,
                     1e-10);
        fd_frac_free(&op);
    }
    free(g);
}

static void caputo_of_powers_matches_gamma_form(void **state)
{
    (void)state;
    /* GL is first order: its error on t^p at t = 1 is ~ c(a, p) dt with
     * c <= 0.5 measured over this sweep (worst a = 0.9, p = 2: 4.95e-4 at
     * dt = 1e-3). 1e-3 relative leaves a factor 2 and still catches an
     * off-by-one in the history (an O(1) error). */
    const double dt = 1e-3;
    for (size_t ia = 0; ia < 5; ++ia)
        for (size_t ip = 0; ip < 3; ++ip) {
            const double a = alphas[ia], p = powers[ip];
            assert_close(gl_power_at_one(a, p, dt), fd_test_caputo_power(p, a, 1.0), 0.0, 1e-3);
        }
}

static void converges_at_first_order(void **state)
{
    (void)state;
    /* Three halvings of dt; the observed order log2(e(dt)/e(dt/2)) must be
     * 1 within 0.1 (measured 0.99-1.01 for this smooth case). */
    const double a = 0.6, p = 2.0;
    const double exact = fd_test_caputo_power(p, a, 1.0);
    double err_prev = 0.0;
    for (int k = 0; k < 4; ++k) {
        const double dt = 0.01 / (double)(1 << k);
        const double err = fabs(gl_power_at_one(a, p, dt) - exact);
        if (k > 0) {
            const double order = log2(err_prev / err);
            if (fabs(order - 1.0) > 0.1)
                fail_msg("observed order %.3f at dt = %g", order, dt);
        }
        err_prev = err;
    }
}

static void stream_equals_bulk_bitwise(void **state)
{
    (void)state;
    /* 3000 samples cross the history's first two reallocations and the
     * fast convolution's start (row 1024). */
    const size_t n = 3000;
    const double dt = 0.01;
    double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d);
    assert_non_null(x);
    assert_non_null(d);
    for (size_t i = 0; i < n; ++i)
        x[i] = sin(0.37 * (double)i * dt) + 0.2;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.45, NULL));
    assert_ok(fd_frac_apply(op, dt, n, x, d));
    assert_ok(fd_frac_stream_begin(op, dt, x[0]));
    for (size_t i = 1; i < n; ++i) {
        double v;
        assert_ok(fd_frac_stream_push(op, x[i], &v));
        if (v != d[i])
            fail_msg("sample %zu: stream %.17g != bulk %.17g", i, v, d[i]);
    }
    size_t len = 0;
    assert_ok(fd_frac_stream_length(op, &len));
    assert_int_equal(len, n);
    fd_frac_free(&op);
    free(x);
    free(d);
}

/* The GL sum at row i of x (x_m - x_0 history), in long double (64-bit
 * mantissa): 2^-11 of double's rounding, a reference for both sums. */
static long double gl_sum_long(double a, const double *x, size_t i)
{
    long double g = 1.0L, acc = 0.0L;
    for (size_t k = 0; k <= i; ++k) {
        if (k > 0)
            g *= ((long double)k - (long double)a - 1.0L) / (long double)k;
        acc += g * (long double)(x[i - k] - x[0]);
    }
    return acc;
}

static void fast_convolution_matches_the_exact_sum(void **state)
{
    (void)state;
    /* 40 000 rows: the fast convolution (from row 1024) runs squares of
     * side 256 .. 32 768, each through FFTs of twice that. Checked at every
     * 97th row and on both sides of each square boundary against the
     * long-double sum. FFT convolution errors are ~eps log2(2S) times the
     * sum's size (measured 1.7e-15 of max |D| at 4e4 rows; the
     * double-precision direct sum itself is 4e-14 off); bound 1e-12,
     * the agreement figure. */
    const size_t n = 40000;
    double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d);
    assert_non_null(x);
    assert_non_null(d);
    for (size_t i = 0; i < n; ++i) {
        const double t = 0.002 * (double)i;
        x[i] = sin(1.3 * t) + 0.3 * cos(2.1 * t) + 0.01 * sin(50.0 * t) + 0.2;
    }
    const double as[] = {0.3, 0.6, 0.9};
    for (size_t ia = 0; ia < 3; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_gl(&op, as[ia], NULL));
        assert_ok(fd_frac_apply(op, 1.0, n, x, d));
        double err = 0.0, big = 0.0;
        for (size_t i = 1; i < n; ++i) {
            const int edge = i % 256 == 0 || i % 256 == 255 || i % 256 == 1;
            if (i % 97 != 0 && !edge)
                continue;
            const long double exact = gl_sum_long(as[ia], x, i);
            err = fmax(err, fabs((double)((long double)d[i] - exact)));
            big = fmax(big, fabs((double)exact));
        }
        print_message("# a = %.1f: max |fast - exact| = %.2e, max |D| = %.3f\n", as[ia], err,
                      big);
        assert_close(err, 0.0, 1e-12 * big, 0.0);
        fd_frac_free(&op);
    }
    free(x);
    free(d);
}

static void restarted_streams_repeat_bitwise(void **state)
{
    (void)state;
    /* A second stream reuses the first's transforms and arrays: the same
     * bits, and a shorter third one agrees with its prefix. */
    const size_t n = 9000;
    const double dt = 0.002;
    double *first = malloc(n * sizeof *first);
    assert_non_null(first);
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.35, NULL));
    for (int run = 0; run < 3; ++run) {
        const size_t len = run == 2 ? n / 3 : n;
        assert_ok(fd_frac_stream_begin(op, dt, 0.5));
        for (size_t i = 1; i < len; ++i) {
            double v;
            assert_ok(fd_frac_stream_push(op, 0.5 + sin(0.7 * (double)i * dt), &v));
            if (run == 0)
                first[i] = v;
            else if (v != first[i])
                fail_msg("run %d, sample %zu: %.17g != %.17g", run, i, v, first[i]);
        }
    }
    fd_frac_free(&op);
    free(first);
}

static void caputo_ignores_constant_offset(void **state)
{
    (void)state;
    /* The Caputo derivative of a constant is 0, so D^a(x + c) = D^a x
     * (unlike Riemann-Liouville). Equal up to rounding of x + c. */
    const size_t n = 500;
    double x[500], xc[500], d[500], dc[500];
    for (size_t i = 0; i < n; ++i) {
        x[i] = cos(0.05 * (double)i);
        xc[i] = x[i] + 3.0;
    }
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.3, NULL));
    assert_ok(fd_frac_apply(op, 0.02, n, x, d));
    assert_ok(fd_frac_apply(op, 0.02, n, xc, dc));
    for (size_t i = 0; i < n; ++i)
        assert_close(dc[i], d[i], 1e-12, 1e-12);
    fd_frac_free(&op);
}

static void clone_and_restart_are_independent(void **state)
{
    (void)state;
    fd_frac *op = NULL, *copy = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.7, NULL));
    assert_ok(fd_frac_stream_begin(op, 0.1, 0.0));
    double v1, v2;
    assert_ok(fd_frac_stream_push(op, 1.0, &v1));
    assert_ok(fd_frac_clone(op, &copy));
    size_t len;
    assert_status(fd_frac_stream_length(copy, &len), FD_ESTATE); /* copy starts fresh */
    fd_frac_backend be;
    double a;
    assert_ok(fd_frac_get_backend(copy, &be));
    assert_ok(fd_frac_alpha(copy, &a));
    assert_int_equal(be, FD_FRAC_GL);
    assert_true(a == 0.7);
    assert_ok(fd_frac_stream_begin(copy, 0.1, 0.0));
    assert_ok(fd_frac_stream_push(copy, 1.0, &v2));
    assert_true(v1 == v2);
    /* Restarting gives the same first value again. */
    assert_ok(fd_frac_stream_begin(op, 0.1, 0.0));
    assert_ok(fd_frac_stream_push(op, 1.0, &v2));
    assert_true(v1 == v2);
    /* One step from 0 to 1: dt^(-a) (g_0 x_1 + g_1 x_0) = 0.1^(-0.7). */
    assert_close(v1, pow(0.1, -0.7), 0.0, 1e-15);
    size_t ns = 5;
    assert_ok(fd_frac_states(op, &ns));
    assert_int_equal(ns, 0);
    fd_frac_free(&op);
    fd_frac_free(&copy);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(coefficients_match_binomial_form),
        cmocka_unit_test(caputo_of_powers_matches_gamma_form),
        cmocka_unit_test(converges_at_first_order),
        cmocka_unit_test(stream_equals_bulk_bitwise),
        cmocka_unit_test(fast_convolution_matches_the_exact_sum),
        cmocka_unit_test(restarted_streams_repeat_bitwise),
        cmocka_unit_test(caputo_ignores_constant_offset),
        cmocka_unit_test(clone_and_restart_are_independent),
    };
    return cmocka_run_group_tests_name("gl", tests, NULL, NULL);
}
