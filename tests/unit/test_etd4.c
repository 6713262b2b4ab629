/* SPDX-License-Identifier: MIT */
/* ETD-RK4 on the Duffing + Maxwell system: equal to RK4 where it must be,
 * convergence, stiff stability, selection by the driver, errors. */
#include <string.h>

#include "fd_test.h"

#define PI 3.14159265358979323846

/* x(T) from x(0) = 0.3 under cos(1.3 t), eps = 1, with either stepper. */
static double final_x(const fd_frac *op, double c, double h, double T, int etd)
{
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, c, 1.0, 1.0, op, NULL));
    assert_ok(fd_duffing_set_initial(m, 0.3, 0.0));
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_harmonic(&f, 1.0, 1.3, NULL));
    size_t dim;
    assert_ok(fd_duffing_state_size(m, &dim));
    double *z = malloc(dim * sizeof *z);
    assert_non_null(z);
    assert_ok(fd_duffing_initial_state(m, dim, z));
    fd_etd4 *e = NULL;
    fd_rk4 *r = NULL;
    if (etd)
        assert_ok(fd_etd4_create(&e, m, f, NULL));
    else
        assert_ok(fd_rk4_create_duffing(&r, m, f, NULL));
    const long steps = lround(T / h);
    for (long i = 0; i < steps; ++i) {
        if (etd)
            assert_ok(fd_etd4_step(e, (double)i * h, h, z));
        else
            assert_ok(fd_rk4_step(r, (double)i * h, h, z));
    }
    const double x = z[0];
    fd_etd4_free(&e);
    fd_rk4_free(&r);
    free(z);
    fd_forcing_free(&f);
    fd_duffing_free(&m);
    return x;
}

static void equals_classic_rk4_for_x_and_v(void **state)
{
    (void)state;
    /* With c = 0 the states do not act back: x and x' follow the very same
     * arithmetic as classic RK4 (the exponential part only concerns u). */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_log(&op, 0.5, 24, 1e-3, 10.0, NULL));
    assert_true(final_x(op, 0.0, 0.01, 10.0, 1) == final_x(op, 0.0, 0.01, 10.0, 0));
    /* With c = 1 on a bank that RK4 handles, both are fourth order and agree
     * closely (measured 7e-9 at h = 0.005). */
    assert_close(final_x(op, 1.0, 0.005, 10.0, 1), final_x(op, 1.0, 0.005, 10.0, 0), 5e-8, 0.0);
    fd_frac_free(&op);
}

static void fourth_order_on_a_mildly_stiff_bank(void **state)
{
    (void)state;
    /* r_max = 100: at h = 0.04, r h = 4 is already beyond classic RK4's
     * stability (2.785). Self-convergence against h = 1e-4: measured orders
     * 3.76, 3.88, 3.94 for h = 0.005, 0.0025, 0.00125 (pre-asymptotic 3.2
     * at h = 0.04). Require >= 3.7 over the last two halvings. */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_log(&op, 0.5, 24, 1e-3, 10.0, NULL));
    const double ref = final_x(op, 1.0, 1e-4, 10.0, 1);
    double prev = fabs(final_x(op, 1.0, 0.005, 10.0, 1) - ref);
    for (int k = 1; k <= 2; ++k) {
        const double h = 0.005 / (1 << k);
        const double err = fabs(final_x(op, 1.0, h, 10.0, 1) - ref);
        const double order = log2(prev / err);
        print_message("# r_max = 100, h = %g: error %.3g, order %.2f\n", h, err, order);
        assert_true(order >= 3.7);
        prev = err;
    }
    fd_frac_free(&op);
}

static void stable_and_accurate_on_a_very_stiff_bank(void **state)
{
    (void)state;
    /* r_max = 1e6: r h = 2000 at the paper's h = 0.002, where explicit RK4
     * explodes. Known property of Cox-Matthews ETD-RK4 (stiff order
     * reduction, Hochbruck & Ostermann 2005): the observed order drops to
     * ~1.5 (measured 1.52-1.56 for h = 0.04 .. 0.00125), while the error
     * stays small: 1.6e-6 at h = 0.0025. Require convergence (order > 1.3)
     * and error < 5e-6 at h = 0.0025, so a regression to instability or to
     * first order fails. */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_log(&op, 0.5, 24, 1e-3, 1e3, NULL));
    const double ref = final_x(op, 1.0, 1e-4, 10.0, 1);
    const double e1 = fabs(final_x(op, 1.0, 0.005, 10.0, 1) - ref);
    const double e2 = fabs(final_x(op, 1.0, 0.0025, 10.0, 1) - ref);
    print_message("# r_max = 1e6: errors %.3g (h = 0.005), %.3g (h = 0.0025), order %.2f\n", e1,
                  e2, log2(e1 / e2));
    assert_true(log2(e1 / e2) > 1.3);
    assert_true(e2 < 5e-6);
    fd_frac_free(&op);
}

static void steady_state_matches_the_banks_transfer_function(void **state)
{
    (void)state;
    /* Linear, stiff bank (y up to 1e3 with tails; r h = 2000 at h = 0.002):
     * amplitude and phase against the bank's own H(W). Measured 6.7e-6 and
     * -1.4e-5 rad, the size of the slow transient left at t = 150 (RK4 on a
     * non-stiff bank: 3e-6, tests/unit/test_rk4.c); same bounds as there,
     * 2e-5 and 5e-5. */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_log(&op, 0.6, 48, 1e-4, 1e3, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_harmonic(&f, 1.0, 1.5, NULL));
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, m, 0.002, NULL));
    fd_method method;
    assert_ok(fd_driver_method(d, &method));
    assert_int_equal(method, FD_METHOD_ETDRK4); /* RK4 would be unstable here */
    fd_test_fit fit = {.omega = 1.5, .t_from = 150.0 - 4.0 * 2.0 * PI / 1.5};
    assert_ok(fd_driver_set_output(d, 1, fd_test_fit_output, &fit));
    assert_ok(fd_driver_run(d, f, 150.0));
    double amp, lag, g_re, g_im, ref_amp, ref_lag;
    fd_test_fit_result(&fit, &amp, &lag);
    assert_ok(fd_frac_maxwell_response(op, 1.5, &g_re, &g_im));
    fd_test_transfer(1.0, 1.0, 1.5, g_re, g_im, &ref_amp, &ref_lag);
    print_message("# stiff bank: amplitude error %.2e, phase error %.2e\n", amp / ref_amp - 1.0,
                  lag - ref_lag);
    assert_close(amp, ref_amp, 0.0, 2e-5);
    assert_close(lag, ref_lag, 5e-5, 0.0);
    fd_driver_free(&d);
    fd_forcing_free(&f);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void driver_selects_and_accepts_methods(void **state)
{
    (void)state;
    fd_frac *paper = NULL, *gl = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&paper, 0.5, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    fd_duffing *mp = NULL, *mg = NULL;
    assert_ok(fd_duffing_create(&mp, 1, 1, 1, paper, NULL));
    assert_ok(fd_duffing_create(&mg, 1, 1, 1, gl, NULL));
    fd_driver *d = NULL;
    fd_method method;
    /* Paper grid: r_max = 400, RK4 up to dt = 0.00696. */
    assert_ok(fd_driver_create(&d, mp, 0.005, NULL));
    assert_ok(fd_driver_method(d, &method));
    assert_int_equal(method, FD_METHOD_RK4);
    assert_ok(fd_driver_set_method(d, FD_METHOD_ETDRK4));
    assert_ok(fd_driver_method(d, &method));
    assert_int_equal(method, FD_METHOD_ETDRK4);
    assert_status(fd_driver_set_method(d, FD_METHOD_NEWMARK), FD_EBACKEND);
    assert_status(fd_driver_set_method(d, (fd_method)99), FD_ESIZE);
    assert_status(fd_driver_set_method(NULL, FD_METHOD_RK4), FD_ENULL);
    fd_driver_free(&d);
    assert_ok(fd_driver_create(&d, mp, 0.01, NULL));
    assert_ok(fd_driver_method(d, &method));
    assert_int_equal(method, FD_METHOD_ETDRK4);
    assert_status(fd_driver_set_method(d, FD_METHOD_RK4), FD_EUNSTABLE);
    assert_ok(fd_driver_run(d, NULL, 1.0));
    fd_driver_free(&d);
    assert_ok(fd_driver_create(&d, mg, 0.01, NULL));
    assert_status(fd_driver_set_method(d, FD_METHOD_ETDRK4), FD_EBACKEND);
    assert_status(fd_driver_set_method(d, FD_METHOD_RK4), FD_EBACKEND);
    assert_ok(fd_driver_set_method(d, FD_METHOD_NEWMARK));
    fd_driver_free(&d);
    fd_duffing_free(&mp);
    fd_duffing_free(&mg);
    fd_frac_free(&paper);
    fd_frac_free(&gl);
}

static void etd4_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *gl = NULL, *mw = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    assert_ok(fd_frac_create_maxwell_log(&mw, 0.5, 8, 1e-2, 10.0, NULL));
    fd_duffing *mg = NULL, *mm = NULL;
    assert_ok(fd_duffing_create(&mg, 1, 1, 1, gl, NULL));
    assert_ok(fd_duffing_create(&mm, 1, 1, 1, mw, NULL));
    fd_etd4 *s = (fd_etd4 *)(uintptr_t)0x1234;
    assert_status(fd_etd4_create(&s, mg, NULL, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_etd4_create: model's operator is not a Maxwell bank (backend is GL): "
                        "use fd_newmark");
    assert_status(fd_etd4_create(NULL, mm, NULL, NULL), FD_ENULL);
    assert_status(fd_etd4_create(&s, NULL, NULL, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_etd4_create: model is NULL");
    assert_ptr_equal(s, (fd_etd4 *)(uintptr_t)0x1234);
    assert_ok(fd_etd4_create(&s, mm, NULL, NULL));
    double z[10] = {0.5, 0.0};
    assert_status(fd_etd4_step(NULL, 0, 0.1, z), FD_ENULL);
    assert_status(fd_etd4_step(s, 0, 0.1, NULL), FD_ENULL);
    assert_status(fd_etd4_step(s, NAN, 0.1, z), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_etd4_step: t is NaN or infinite (nan)");
    assert_status(fd_etd4_step(s, 0, 0.0, z), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_etd4_step: h = 0 must be > 0");
    assert_true(z[0] == 0.5);
    assert_ok(fd_etd4_step(s, 0, 0.1, z));
    fd_etd4_free(&s);
    assert_null(s);
    fd_etd4_free(NULL);
    fd_duffing_free(&mg);
    fd_duffing_free(&mm);
    fd_frac_free(&gl);
    fd_frac_free(&mw);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(equals_classic_rk4_for_x_and_v),
        cmocka_unit_test(fourth_order_on_a_mildly_stiff_bank),
        cmocka_unit_test(stable_and_accurate_on_a_very_stiff_bank),
        cmocka_unit_test(steady_state_matches_the_banks_transfer_function),
        cmocka_unit_test(driver_selects_and_accepts_methods),
        cmocka_unit_test(etd4_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("etd4", tests, NULL, NULL);
}
