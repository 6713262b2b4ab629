/* SPDX-License-Identifier: MIT */
/* Compact Maxwell banks: kernel error bound, state counts, passivity,
 * determinism, and the response against the exact linear oscillator. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846
#define DT 0.002
#define HORIZON 200.0 /* horizon / dt = 1e5 */

/* Independent check: the kernel from the bank's own coefficients. */
static double kernel_error_by_hand(const fd_frac *op, double a)
{
    size_t n;
    assert_ok(fd_frac_states(op, &n));
    double *r = malloc(n * sizeof *r), *w = malloc(n * sizeof *w), ke, kv;
    assert_non_null(r);
    assert_non_null(w);
    assert_ok(fd_frac_maxwell_coefficients(op, n, r, w));
    assert_ok(fd_frac_maxwell_tails(op, &ke, &kv));
    double worst = 0.0;
    for (int i = 0; i < 5001; ++i) { /* a grid other than the builder's */
        const double t = DT * pow(HORIZON / DT, i / 5000.0);
        double sum = ke;
        for (size_t j = 0; j < n; ++j)
            sum += w[j] * exp(-r[j] * t);
        worst = fmax(worst, fabs(sum / (pow(t, -a) / tgamma(1.0 - a)) - 1.0));
    }
    free(r);
    free(w);
    return worst;
}

static void kernel_error_meets_the_tolerance(void **state)
{
    (void)state;
    /* Every a in [0.05, 0.95] at three levels; the bound must hold on an
     * independent 5001-point grid too (the builder checks 4000 points; the
     * kernel error is smooth in ln t, so the two agree to a few percent).
     * States at 1e-6 must be <= 32 (measured 20-27). */
    const double tols[] = {1e-4, 1e-6, 1e-8};
    for (int k = 0; k < 3; ++k) {
        size_t most = 0;
        for (int ia = 0; ia <= 18; ++ia) {
            const double a = 0.05 + 0.05 * ia;
            fd_frac *op = NULL;
            assert_ok(fd_frac_create_maxwell_compact(&op, a, DT, HORIZON, tols[k], NULL));
            size_t n;
            assert_ok(fd_frac_states(op, &n));
            most = n > most ? n : most;
            double err;
            assert_ok(fd_frac_maxwell_kernel_error(op, DT, HORIZON, &err));
            if (!(err <= tols[k]) || !(kernel_error_by_hand(op, a) <= 1.05 * tols[k]))
                fail_msg("a = %.2f, tol %.0e: error %.3g (by hand %.3g) with %zu states", a,
                         tols[k], err, kernel_error_by_hand(op, a), n);
            fd_frac_free(&op);
        }
        print_message("# tol %.0e: at most %zu states over a in [0.05, 0.95]\n", tols[k], most);
        if (k == 1)
            assert_true(most <= 32);
    }
}

static void weights_and_rates_are_positive_and_builds_repeat(void **state)
{
    (void)state;
    /* Passivity: a Maxwell bank with w_j > 0, r_j > 0 and k_v >= 0 only
     * dissipates. Determinism: two builds give the same bits. */
    for (int ia = 0; ia < 10; ++ia) {
        const double a = 0.05 + 0.1 * ia;
        fd_frac *one = NULL, *two = NULL;
        assert_ok(fd_frac_create_maxwell_compact(&one, a, DT, HORIZON, 1e-6, NULL));
        assert_ok(fd_frac_create_maxwell_compact(&two, a, DT, HORIZON, 1e-6, NULL));
        size_t n, m;
        assert_ok(fd_frac_states(one, &n));
        assert_ok(fd_frac_states(two, &m));
        assert_int_equal(n, m);
        double r1[64], w1[64], r2[64], w2[64], ke, kv;
        assert_ok(fd_frac_maxwell_coefficients(one, n, r1, w1));
        assert_ok(fd_frac_maxwell_coefficients(two, n, r2, w2));
        assert_int_equal(memcmp(r1, r2, n * sizeof *r1), 0);
        assert_int_equal(memcmp(w1, w2, n * sizeof *w1), 0);
        for (size_t j = 0; j < n; ++j)
            assert_true(r1[j] > 0.0 && w1[j] > 0.0);
        assert_ok(fd_frac_maxwell_tails(one, &ke, &kv));
        assert_true(ke == 0.0 && kv >= 0.0);
        fd_frac_free(&one);
        fd_frac_free(&two);
    }
}

static void harmonic_amplitude_matches_the_exact_oscillator(void **state)
{
    (void)state;
    /* e0 = 0, dt = 0.002, 200 s, fitted over the last four periods: measured
     * amplitude errors against the exact |H(W)| of at most 1.8e-5 (a = 0.3)
     * and 5.4e-5 (a = 0.6) for W in [0.3, 3]; the bound is 1e-4. The
     * driver steps the bank with ETD-RK4 (its fastest states have r dt > 2.785). */
    const double as[] = {0.3, 0.6}, Ws[] = {0.3, 0.7, 1.5, 3.0};
    for (int ia = 0; ia < 2; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_compact(&op, as[ia], DT, HORIZON, 1e-6, NULL));
        fd_duffing *m = NULL;
        assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
        for (int iw = 0; iw < 4; ++iw) {
            const double W = Ws[iw];
            fd_forcing *f = NULL;
            assert_ok(fd_forcing_create_harmonic(&f, 1.0, W, NULL));
            fd_driver *d = NULL;
            assert_ok(fd_driver_create(&d, m, DT, NULL));
            fd_method method;
            assert_ok(fd_driver_method(d, &method));
            assert_int_equal(method, FD_METHOD_ETDRK4);
            fd_test_fit fit = {.omega = W, .t_from = HORIZON - 4.0 * 2.0 * PI / W};
            assert_ok(fd_driver_set_output(d, 1, fd_test_fit_output, &fit));
            assert_ok(fd_driver_run(d, f, HORIZON));
            double amp, lag, ref_amp, ref_lag;
            fd_test_fit_result(&fit, &amp, &lag);
            fd_test_exact_transfer(1.0, 1.0, as[ia], W, &ref_amp, &ref_lag);
            print_message("# a = %.1f, W = %.1f: amplitude error %+.2e\n", as[ia], W,
                          amp / ref_amp - 1.0);
            assert_close(amp, ref_amp, 0.0, 1e-4);
            fd_driver_free(&d);
            fd_forcing_free(&f);
        }
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

static void compact_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *op = (fd_frac *)(uintptr_t)0x1234;
    assert_status(fd_frac_create_maxwell_compact(NULL, 0.5, DT, HORIZON, 1e-6, NULL), FD_ENULL);
    assert_status(fd_frac_create_maxwell_compact(&op, NAN, DT, HORIZON, 1e-6, NULL),
                  FD_ENOTFINITE);
    assert_status(fd_frac_create_maxwell_compact(&op, 0.01, DT, HORIZON, 1e-6, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_compact(&op, 0.99, DT, HORIZON, 1e-6, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_create_maxwell_compact: alpha = 0.99 outside [0.02, 0.98]");
    assert_status(fd_frac_create_maxwell_compact(&op, 0.5, 0.0, HORIZON, 1e-6, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_compact(&op, 0.5, DT, DT, 1e-6, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_compact(&op, 0.5, DT, HORIZON, 1e-11, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_frac_create_maxwell_compact: tol = 1e-11 outside [1e-10, 1)");
    assert_status(fd_frac_create_maxwell_compact(&op, 0.5, DT, HORIZON, 1.0, NULL), FD_EDOMAIN);
    assert_status(fd_frac_create_maxwell_compact(&op, 0.5, 1e-9, 10.0, 1e-6, NULL), FD_ESIZE);
    assert_status(fd_frac_create_maxwell_split(&op, 0.5, 0.0, HORIZON, 1e-6, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_frac_create_maxwell_split: dt = 0 must be > 0");
    assert_ptr_equal(op, (fd_frac *)(uintptr_t)0x1234);
    fd_frac *gl = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    double e = 7.0;
    assert_status(fd_frac_maxwell_kernel_error(gl, DT, HORIZON, &e), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(), "fd_frac_maxwell_kernel_error: not a "
                                                 "Maxwell-bank operator (backend is GL)");
    assert_ok(fd_frac_create_maxwell_compact(&op, 0.5, DT, HORIZON, 1e-4, NULL));
    assert_status(fd_frac_maxwell_kernel_error(op, 0.0, HORIZON, &e), FD_EDOMAIN);
    assert_status(fd_frac_maxwell_kernel_error(op, DT, DT, &e), FD_EDOMAIN);
    assert_status(fd_frac_maxwell_kernel_error(op, NAN, HORIZON, &e), FD_ENOTFINITE);
    assert_status(fd_frac_maxwell_kernel_error(op, DT, HORIZON, NULL), FD_ENULL);
    assert_true(e == 7.0);
    fd_frac_free(&op);
    fd_frac_free(&gl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(kernel_error_meets_the_tolerance),
        cmocka_unit_test(weights_and_rates_are_positive_and_builds_repeat),
        cmocka_unit_test(harmonic_amplitude_matches_the_exact_oscillator),
        cmocka_unit_test(compact_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("compact", tests, NULL, NULL);
}
