/* SPDX-License-Identifier: MIT */
/* Maxwell-bank backend against exact references. */
#include "fd_test.h"

#define PI 3.14159265358979323846

static const double alphas[] = {0.1, 0.3, 0.5, 0.6, 0.9};
static const double powers[] = {1.0, 2.0, 1.5};

/* A bank wide enough that its truncation error (~mu lo^(2a)/(2a) at the
 * small end, ~mu hi^(2a-2)/(2-2a) at the large end) is ~5e-5 even for
 * a = 0.1 and 0.9, and dense enough (400 nodes, ln-step 0.25) that the
 * trapezoid rule's own error is ~1e-8. */
#define WIDE_LO 1e-22
#define WIDE_HI 1e22
#define WIDE_N 400

static double bank_power_at_one(const fd_frac *op, double p, double dt)
{
    const size_t n = (size_t)llround(1.0 / dt) + 1;
    double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d);
    assert_non_null(x);
    assert_non_null(d);
    for (size_t i = 0; i < n; ++i)
        x[i] = pow((double)i * dt, p);
    assert_ok(fd_frac_apply(op, dt, n, x, d));
    const double v = d[n - 1];
    free(x);
    free(d);
    return v;
}

/* |G(w) - (iw)^a| / w^a. */
static double response_error(const fd_frac *op, double a, double w)
{
    double re, im;
    assert_ok(fd_frac_maxwell_response(op, w, &re, &im));
    const double m = pow(w, a);
    return hypot(re - m * cos(a * PI / 2), im - m * sin(a * PI / 2)) / m;
}

static void paper_grid_has_the_papers_nodes(void **state)
{
    (void)state;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
    size_t n = 0;
    assert_ok(fd_frac_states(op, &n));
    assert_int_equal(n, 300);
    double y[300], dy[300];
    assert_ok(fd_frac_maxwell_nodes(op, n, y, dy));
    /* Right endpoints: y_j = y_lo + j dy, j = 1..count. */
    assert_close(y[0], 0.05 / 200, 0.0, 1e-15);
    assert_close(y[199], 0.05, 0.0, 1e-15);
    assert_close(y[200], 0.05 + 19.95 / 100, 0.0, 1e-15);
    assert_close(y[299], 20.0, 0.0, 1e-15);
    assert_close(dy[0], 0.05 / 200, 0.0, 1e-15);
    assert_close(dy[299], 19.95 / 100, 0.0, 1e-15);
    for (size_t j = 1; j < n; ++j)
        assert_true(y[j] > y[j - 1]);
    fd_frac_free(&op);
}

static void coefficients_follow_the_change_of_variable(void **state)
{
    (void)state;
    const double y[] = {0.1, 1.0, 7.5}, dy[] = {0.05, 0.5, 2.0};
    for (size_t ia = 0; ia < 5; ++ia) {
        const double a = alphas[ia], mu = 2.0 * sin(a * PI) / PI;
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_nodes(&op, a, 3, y, dy, NULL));
        double r[3], w[3], yy[3], dd[3];
        assert_ok(fd_frac_maxwell_coefficients(op, 3, r, w));
        assert_ok(fd_frac_maxwell_nodes(op, 3, yy, NULL));
        assert_ok(fd_frac_maxwell_nodes(op, 3, NULL, dd));
        for (size_t j = 0; j < 3; ++j) {
            assert_close(r[j], y[j] * y[j], 0.0, 1e-15);
            assert_close(w[j], mu * dy[j] * pow(y[j], 2.0 * a - 1.0), 0.0, 1e-14);
            assert_true(yy[j] == y[j] && dd[j] == dy[j]);
        }
        /* Kernels: du = xdot - r u, D^a = sum w u. */
        const double u[] = {0.3, -1.2, 2.0};
        double du[3], dax;
        assert_ok(fd_frac_maxwell_derivs(op, u, 0.7, du));
        assert_ok(fd_frac_maxwell_eval(op, u, &dax));
        double ref = 0.0;
        for (size_t j = 0; j < 3; ++j) {
            assert_close(du[j], 0.7 - r[j] * u[j], 0.0, 1e-15);
            ref += w[j] * u[j];
        }
        assert_close(dax, ref, 0.0, 1e-15);
        /* In place is allowed. */
        double uu[] = {0.3, -1.2, 2.0};
        assert_ok(fd_frac_maxwell_derivs(op, uu, 0.7, uu));
        for (size_t j = 0; j < 3; ++j)
            assert_true(uu[j] == du[j]);
        fd_frac_free(&op);
    }
}

static void caputo_of_powers_matches_gamma_form(void **state)
{
    (void)state;
    /* Error budget at dt = 2.5e-4: bank truncation (~4e-5 for a = 0.1, 0.9,
     * ~1e-10 otherwise) plus the piecewise-linear reading of the samples,
     * O(dt^(2-a)): worst measured 9.1e-5 (a = 0.9, p = 2). 3e-4 keeps a
     * factor 3 and still fails on a wrong weight exponent (errors >= 1e-2). */
    const double dt = 2.5e-4;
    for (size_t ia = 0; ia < 5; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_test_log_bank(&op, alphas[ia], WIDE_LO, WIDE_HI, WIDE_N, NULL));
        for (size_t ip = 0; ip < 3; ++ip) {
            const double a = alphas[ia], p = powers[ip];
            assert_close(bank_power_at_one(op, p, dt), fd_test_caputo_power(p, a, 1.0), 0.0,
                         3e-4);
        }
        fd_frac_free(&op);
    }
}

static void linear_input_isolates_the_quadrature(void **state)
{
    (void)state;
    /* x = t is read exactly (piecewise linear), so what remains is the
     * quadrature alone: measured 1e-10 for a in {0.3, 0.5, 0.6} where the
     * truncation is negligible; 1e-8 allows for the summation order. */
    const double mid[] = {0.3, 0.5, 0.6};
    for (size_t ia = 0; ia < 3; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_test_log_bank(&op, mid[ia], WIDE_LO, WIDE_HI, WIDE_N, NULL));
        const double t_end[] = {1.0, 10.0, 100.0};
        for (size_t k = 0; k < 3; ++k) {
            double x[2] = {0.0, t_end[k]}, d[2];
            /* One step of length t: exact for a straight line. */
            assert_ok(fd_frac_apply(op, t_end[k], 2, x, d));
            assert_close(d[1], fd_test_caputo_power(1.0, mid[ia], t_end[k]), 0.0, 1e-8);
        }
        fd_frac_free(&op);
    }
}

static void bank_converges_as_grid_is_refined(void **state)
{
    (void)state;
    /* Trapezoid rule in ln y converges exponentially in the node count until
     * the truncation floor: measured 0.96, 0.17, 1.6e-2, 1.2e-4, 7e-9 for
     * n = 25..400 at a = 0.5, w = 1. Require a strict decrease each doubling
     * and 1e-7 at n = 400. */
    double prev = INFINITY;
    for (size_t n = 25; n <= 400; n *= 2) {
        fd_frac *op = NULL;
        assert_ok(fd_test_log_bank(&op, 0.5, WIDE_LO, WIDE_HI, n, NULL));
        const double err = response_error(op, 0.5, 1.0);
        if (!(err < prev))
            fail_msg("n = %zu: error %.3g did not decrease from %.3g", n, err, prev);
        prev = err;
        fd_frac_free(&op);
    }
    assert_true(prev < 1e-7);

    /* The paper's right-endpoint segments converge too, at first order in
     * dy: decades 1e-6..1e6 with m steps each; doubling m must roughly halve
     * the error (ratio in [1.6, 2.4]). */
    double err_prev = 0.0;
    for (int k = 0; k < 4; ++k) {
        double lo[12], hi[12];
        size_t cnt[12];
        for (int s = 0; s < 12; ++s) {
            lo[s] = pow(10.0, s - 6);
            hi[s] = pow(10.0, s - 5);
            cnt[s] = (size_t)(16 << k);
        }
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_segments(&op, 0.5, 12, lo, hi, cnt, NULL));
        const double err = response_error(op, 0.5, 1.0);
        if (k > 0) {
            const double ratio = err_prev / err;
            if (ratio < 1.6 || ratio > 2.4)
                fail_msg("m = %d: error ratio %.3f (errors %.3g -> %.3g)", 16 << k, ratio,
                         err_prev, err);
        }
        err_prev = err;
        fd_frac_free(&op);
    }
}

static void wide_bank_reproduces_the_frequency_response(void **state)
{
    (void)state;
    /* G(w) vs (iw)^a over the band of the paper's noise: measured 6-7e-9 for
     * a in {0.3, 0.5, 0.6} (flat in w: the trapezoid error), and the
     * truncation 3-5e-5 for a = 0.1 and 0.9. */
    const double ws[] = {0.05, 0.2, 1.0, 5.0, 25.0};
    for (size_t ia = 0; ia < 5; ++ia) {
        const double a = alphas[ia];
        const double tol = (a < 0.2 || a > 0.8) ? 1e-4 : 1e-7;
        fd_frac *op = NULL;
        assert_ok(fd_test_log_bank(&op, a, WIDE_LO, WIDE_HI, WIDE_N, NULL));
        for (size_t k = 0; k < 5; ++k)
            if (response_error(op, a, ws[k]) > tol)
                fail_msg("a = %.1f, w = %g: error %.3g > %.3g", a, ws[k],
                         response_error(op, a, ws[k]), tol);
        fd_frac_free(&op);
    }
}

static void paper_grid_error_is_characterised(void **state)
{
    (void)state;
    /* Characterisation, not accuracy: the paper grid's |G(w)| / w^a - 1,
     * measured with this library, must stay what docs/ reports. A change of
     * more than 0.005 means the grid or the weights changed. */
    const double ws[] = {0.05, 0.2, 1.0, 5.0, 25.0};
    const double measured[2][5] = {
        {-0.3278, -0.2014, -0.1263, -0.0848, -0.0724}, /* a = 0.3 */
        {-0.1619, -0.0866, -0.0773, -0.1118, -0.1948}, /* a = 0.6 */
    };
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_grid(&op, as[ia], FD_FRAC_GRID_PAPER, NULL));
        for (int k = 0; k < 5; ++k) {
            double re, im;
            assert_ok(fd_frac_maxwell_response(op, ws[k], &re, &im));
            assert_close(hypot(re, im) / pow(ws[k], as[ia]) - 1.0, measured[ia][k], 0.005, 0.0);
        }
        /* In the time domain: D^a t at t = 1 and 10 (dt = 1e-3), measured
         * relative errors -13.2 % and -24.8 % (a = 0.3), -9.4 % and -15.1 %
         * (a = 0.6). */
        const double t_err[2][2] = {{-0.132, -0.248}, {-0.094, -0.151}};
        const double dt = 1e-3;
        for (int k = 0; k < 2; ++k) {
            const double t = k == 0 ? 1.0 : 10.0;
            const size_t n = (size_t)llround(t / dt) + 1;
            double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d);
            assert_non_null(x);
            assert_non_null(d);
            for (size_t i = 0; i < n; ++i)
                x[i] = (double)i * dt;
            assert_ok(fd_frac_apply(op, dt, n, x, d));
            assert_close(d[n - 1] / fd_test_caputo_power(1.0, as[ia], t) - 1.0, t_err[ia][k],
                         0.005, 0.0);
            free(x);
            free(d);
        }
        fd_frac_free(&op);
    }
}

static void stream_equals_bulk_bitwise(void **state)
{
    (void)state;
    const size_t n = 2000;
    const double dt = 0.002;
    double *x = malloc(n * sizeof *x), *d = malloc(n * sizeof *d);
    assert_non_null(x);
    assert_non_null(d);
    for (size_t i = 0; i < n; ++i)
        x[i] = sin(2.0 * (double)i * dt) * exp(-0.1 * (double)i * dt) + 0.5;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.6, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_frac_apply(op, dt, n, x, d));
    assert_true(d[0] == 0.0);
    assert_ok(fd_frac_stream_begin(op, dt, x[0]));
    for (size_t i = 1; i < n; ++i) {
        double v;
        assert_ok(fd_frac_stream_push(op, x[i], &v));
        if (v != d[i])
            fail_msg("sample %zu: stream %.17g != bulk %.17g", i, v, d[i]);
    }
    fd_frac_free(&op);
    free(x);
    free(d);
}

static void stiff_nodes_relax_exactly(void **state)
{
    (void)state;
    /* r dt = 1e8: explicit schemes explode; the exact update must give the
     * quasi-static state u = x'/r at once, so D^a = w x'/r for a ramp. */
    const double y[] = {1e5}, dy[] = {1.0};
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_nodes(&op, 0.5, 1, y, dy, NULL));
    double w;
    assert_ok(fd_frac_maxwell_coefficients(op, 1, NULL, &w));
    assert_ok(fd_frac_stream_begin(op, 0.01, 0.0));
    double v = 0.0;
    for (int i = 1; i <= 100; ++i) {
        assert_ok(fd_frac_stream_push(op, 2.0 * 0.01 * i, &v)); /* x' = 2 */
        assert_true(isfinite(v));
    }
    assert_close(v, w * 2.0 / 1e10, 0.0, 1e-12);
    fd_frac_free(&op);
}

static void clone_is_deep_and_independent(void **state)
{
    (void)state;
    fd_frac *op = NULL, *copy = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_frac_stream_begin(op, 0.01, 0.0));
    double v_orig, v_copy;
    assert_ok(fd_frac_stream_push(op, 0.5, &v_orig));
    assert_ok(fd_frac_clone(op, &copy));
    fd_frac_free(&op); /* the copy owns its own bank */
    assert_ok(fd_frac_stream_begin(copy, 0.01, 0.0));
    assert_ok(fd_frac_stream_push(copy, 0.5, &v_copy));
    assert_true(v_orig == v_copy);
    size_t n;
    assert_ok(fd_frac_states(copy, &n));
    assert_int_equal(n, 300);
    fd_frac_free(&copy);
}

static void log_bank_with_tails_is_compact_and_accurate(void **state)
{
    (void)state;
    /* 48 log nodes on [1e-4, 35] plus the analytic tails: the frequency
     * response over the paper's band w in [0.05, 25] is within 2e-3 of
     * (iw)^a: measured max 3.6e-4 (a = 0.3) and 1.15e-3 (a = 0.6). The
     * tails carry the ranges y < 1e-4 and y > 35: without them the errors
     * are 2.5e-2 and 1.6e-1, so removing them must make it worse. */
    const double ws[] = {0.05, 0.2, 1.0, 5.0, 25.0};
    const double as[] = {0.3, 0.6};
    for (int ia = 0; ia < 2; ++ia) {
        fd_frac *op = NULL;
        assert_ok(fd_frac_create_maxwell_log(&op, as[ia], 48, 1e-4, 35.0, NULL));
        size_t n;
        assert_ok(fd_frac_states(op, &n));
        assert_int_equal(n, 48);
        double y[48], dy[48];
        assert_ok(fd_frac_maxwell_nodes(op, n, y, dy));
        assert_close(y[0], 1e-4, 0.0, 1e-15);
        assert_true(y[47] == 35.0);
        double worst_with = 0.0, worst_without = 0.0;
        for (int k = 0; k < 5; ++k)
            worst_with = fmax(worst_with, response_error(op, as[ia], ws[k]));
        double ke, kv;
        assert_ok(fd_frac_maxwell_tails(op, &ke, &kv));
        const double mu = 2.0 * sin(as[ia] * PI) / PI;
        assert_close(ke, mu * pow(1e-4, 2.0 * as[ia]) / (2.0 * as[ia]), 0.0, 1e-14);
        assert_close(kv, mu * pow(35.0, 2.0 * as[ia] - 2.0) / (2.0 - 2.0 * as[ia]), 0.0, 1e-14);
        assert_ok(fd_frac_maxwell_set_tails(op, 0.0, 0.0));
        assert_ok(fd_frac_maxwell_tails(op, &ke, &kv));
        assert_true(ke == 0.0 && kv == 0.0);
        for (int k = 0; k < 5; ++k)
            worst_without = fmax(worst_without, response_error(op, as[ia], ws[k]));
        print_message("# a = %.1f: worst response error %.2e with tails, %.2e without\n", as[ia],
                      worst_with, worst_without);
        assert_true(worst_with < 2e-3);
        assert_true(worst_without > 3.0 * worst_with);
        fd_frac_free(&op);
    }
}

static void tails_act_in_the_time_domain(void **state)
{
    (void)state;
    /* On x = t (exact in time), the viscous tail adds k_v * 1 and the
     * elastic tail k_e * t: stream and bulk both carry them. */
    const double y[] = {1.0}, dy[] = {0.5};
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_nodes(&op, 0.5, 1, y, dy, NULL));
    double x[11], plain[11], tailed[11];
    for (int i = 0; i <= 10; ++i)
        x[i] = 0.1 * i;
    assert_ok(fd_frac_apply(op, 0.1, 11, x, plain));
    assert_ok(fd_frac_maxwell_set_tails(op, 0.01, 100.0));
    double ke, kv;
    assert_ok(fd_frac_maxwell_tails(op, &ke, &kv));
    assert_ok(fd_frac_apply(op, 0.1, 11, x, tailed));
    for (int i = 1; i <= 10; ++i)
        assert_close(tailed[i] - plain[i], ke * x[i] + kv * 1.0, 1e-15, 1e-12);
    double v;
    assert_ok(fd_frac_stream_begin(op, 0.1, 0.0));
    for (int i = 1; i <= 10; ++i) {
        assert_ok(fd_frac_stream_push(op, x[i], &v));
        assert_true(v == tailed[i]);
    }
    /* Clones keep the tails. */
    fd_frac *copy = NULL;
    double ke2, kv2;
    assert_ok(fd_frac_clone(op, &copy));
    assert_ok(fd_frac_maxwell_tails(copy, &ke2, &kv2));
    assert_true(ke2 == ke && kv2 == kv);
    fd_frac_free(&copy);
    fd_frac_free(&op);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_grid_has_the_papers_nodes),
        cmocka_unit_test(coefficients_follow_the_change_of_variable),
        cmocka_unit_test(caputo_of_powers_matches_gamma_form),
        cmocka_unit_test(linear_input_isolates_the_quadrature),
        cmocka_unit_test(bank_converges_as_grid_is_refined),
        cmocka_unit_test(wide_bank_reproduces_the_frequency_response),
        cmocka_unit_test(paper_grid_error_is_characterised),
        cmocka_unit_test(stream_equals_bulk_bitwise),
        cmocka_unit_test(stiff_nodes_relax_exactly),
        cmocka_unit_test(clone_is_deep_and_independent),
        cmocka_unit_test(log_bank_with_tails_is_compact_and_accurate),
        cmocka_unit_test(tails_act_in_the_time_domain),
    };
    return cmocka_run_group_tests_name("maxwell", tests, NULL, NULL);
}
