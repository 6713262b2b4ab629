/* SPDX-License-Identifier: MIT */
/* The RK4 stepper: order, wiring of the Duffing + Maxwell system, errors. */
#include "fd_test.h"

/* x'' = -w^2 x as z = [x, v]. */
static int oscillator(double t, const double *z, double *dz, void *user)
{
    (void)t;
    const double w = *(const double *)user;
    dz[0] = z[1];
    dz[1] = -w * w * z[0];
    return 0;
}

static int refuse(double t, const double *z, double *dz, void *user)
{
    (void)z;
    (void)dz;
    (void)user;
    return t > 0.5; /* the second and later stages fail */
}

/* x(t) of x'' + w^2 x = F cos(W t), x(0) = x0, v(0) = v0. */
static double forced_solution(double w, double F, double W, double x0, double v0, double t)
{
    const double p = F / (w * w - W * W);
    return (x0 - p) * cos(w * t) + v0 / w * sin(w * t) + p * cos(W * t);
}

static double generic_error(double h)
{
    double w = 1.3, z[2] = {1.0, 0.0};
    fd_rk4 *s = NULL;
    assert_ok(fd_rk4_create(&s, 2, oscillator, &w, NULL));
    const int steps = (int)llround(10.0 / h);
    for (int i = 0; i < steps; ++i)
        assert_ok(fd_rk4_step(s, i * h, h, z));
    fd_rk4_free(&s);
    return fabs(z[0] - cos(w * 10.0));
}

static void generic_stepper_is_fourth_order(void **state)
{
    (void)state;
    /* Halving h divides the global error by 16. From h = 0.1 the ratio is
     * still pre-asymptotic (measured order 3.79 for w h = 0.13); from
     * h = 0.05 to 0.00625 it is 3.91, 3.96, 3.98 (errors 4.8e-8 .. 2e-10), so
     * the observed order must be within 0.1 of 4. */
    double prev = generic_error(0.05);
    for (int k = 1; k <= 3; ++k) {
        const double err = generic_error(0.05 / (1 << k));
        const double order = log2(prev / err);
        print_message("# h = %g: error %.3g, order %.3f\n", 0.05 / (1 << k), err, order);
        if (fabs(order - 4.0) > 0.1)
            fail_msg("observed order %.3f at h = %g", order, 0.05 / (1 << k));
        prev = err;
    }
}

static double duffing_undamped_error(double h)
{
    /* c = 0: the Maxwell states are driven but do not act back, so the
     * system is x'' + 4 x = 0.5 cos(1.3 t) with a closed-form solution. */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.5, FD_FRAC_GRID_PAPER, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 0.0, 2.0, 0.0, op, NULL));
    assert_ok(fd_duffing_set_initial(m, 0.3, -0.2));
    fd_forcing *f = NULL;
    assert_ok(fd_forcing_create_harmonic(&f, 0.5, 1.3, NULL));
    fd_rk4 *s = NULL;
    assert_ok(fd_rk4_create_duffing(&s, m, f, NULL));
    double z[302];
    assert_ok(fd_duffing_initial_state(m, 302, z));
    const int steps = (int)llround(5.0 / h);
    for (int i = 0; i < steps; ++i)
        assert_ok(fd_rk4_step(s, i * h, h, z));
    const double err = fabs(z[0] - forced_solution(2.0, 0.5, 1.3, 0.3, -0.2, 5.0));
    fd_rk4_free(&s);
    fd_forcing_free(&f);
    fd_duffing_free(&m);
    fd_frac_free(&op);
    return err;
}

static void duffing_system_is_fourth_order(void **state)
{
    (void)state;
    /* The paper grid's fastest state (r = 400) keeps RK4 stable only for
     * h <= 2.78 / 400 ~= 0.0069, so h = 0.005, 0.0025, 0.00125: measured
     * errors 7e-11, 4.4e-12, 2.8e-13, order 4.00 twice. Within 0.3 of 4,
     * since at the finest h rounding (~1e-14 per step) is near. */
    double prev = duffing_undamped_error(0.005);
    for (int k = 1; k <= 2; ++k) {
        const double err = duffing_undamped_error(0.005 / (1 << k));
        const double order = log2(prev / err);
        print_message("# h = %g: error %.3g, order %.3f\n", 0.005 / (1 << k), err, order);
        if (fabs(order - 4.0) > 0.3)
            fail_msg("observed order %.3f (errors %.3g -> %.3g)", order, prev, err);
        prev = err;
    }
}

static void duffing_matches_the_banks_own_transfer_function(void **state)
{
    (void)state;
    /* Linear model (eps = 0) on a 48-node log bank with tails: the late
     * response to cos(W t) must have the amplitude and phase of
     * H(W) = 1 / (w0^2 - W^2 + c G(W)), G the bank's own response. This
     * isolates the time integration from the quadrature. Measured: |error|
     * <= 3e-6 in amplitude at t = 150, where what is left is the slow
     * transient of the near-elastic states; bound 2e-5. */
    const double as[] = {0.3, 0.6}, Ws[] = {0.7, 2.0};
    for (int ia = 0; ia < 2; ++ia)
        for (int iw = 0; iw < 2; ++iw) {
            const double a = as[ia], W = Ws[iw], dt = 0.002;
            fd_frac *op = NULL;
            assert_ok(fd_frac_create_maxwell_log(&op, a, 48, 1e-4, 35.0, NULL));
            fd_duffing *m = NULL;
            assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, op, NULL));
            fd_forcing *f = NULL;
            assert_ok(fd_forcing_create_harmonic(&f, 1.0, W, NULL));
            fd_driver *d = NULL;
            assert_ok(fd_driver_create(&d, m, dt, NULL));
            fd_test_fit fit = {.omega = W, .t_from = 150.0 - 4.0 * 2.0 * 3.14159265358979 / W};
            assert_ok(fd_driver_set_output(d, 1, fd_test_fit_output, &fit));
            assert_ok(fd_driver_run(d, f, 150.0));
            double amp, lag, ref_amp, ref_lag, g_re, g_im;
            fd_test_fit_result(&fit, &amp, &lag);
            assert_ok(fd_frac_maxwell_response(op, W, &g_re, &g_im));
            fd_test_transfer(1.0, 1.0, W, g_re, g_im, &ref_amp, &ref_lag);
            assert_close(amp, ref_amp, 0.0, 2e-5);
            assert_close(lag, ref_lag, 5e-5, 0.0);
            fd_driver_free(&d);
            fd_forcing_free(&f);
            fd_duffing_free(&m);
            fd_frac_free(&op);
        }
}

static void rk4_rejects_bad_input(void **state)
{
    (void)state;
    double w = 1.0, z[2] = {1.0, 2.0};
    fd_rk4 *s = (fd_rk4 *)(uintptr_t)0x1234;
    assert_status(fd_rk4_create(NULL, 2, oscillator, &w, NULL), FD_ENULL);
    assert_status(fd_rk4_create(&s, 2, NULL, &w, NULL), FD_ENULL);
    assert_status(fd_rk4_create(&s, 0, oscillator, &w, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(), "fd_rk4_create: dim = 0 must be >= 1");
    assert_status(fd_rk4_create(&s, SIZE_MAX, oscillator, &w, NULL), FD_ESIZE);
    assert_ptr_equal(s, (fd_rk4 *)(uintptr_t)0x1234);
    assert_ok(fd_rk4_create(&s, 2, oscillator, &w, NULL));
    size_t dim = 0;
    assert_ok(fd_rk4_dim(s, &dim));
    assert_int_equal(dim, 2);
    assert_status(fd_rk4_dim(NULL, &dim), FD_ENULL);
    assert_status(fd_rk4_step(NULL, 0.0, 0.1, z), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_rk4_step: stepper is NULL");
    assert_status(fd_rk4_step(s, 0.0, 0.1, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_rk4_step: z is NULL");
    assert_status(fd_rk4_step(s, NAN, 0.1, z), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_rk4_step: t is NaN or infinite (nan)");
    assert_status(fd_rk4_step(s, 0.0, INFINITY, z), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_rk4_step: h is NaN or infinite (inf)");
    assert_status(fd_rk4_step(s, 0.0, 0.0, z), FD_EDOMAIN);
    assert_status(fd_rk4_step(s, 0.0, -0.1, z), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_rk4_step: h = -0.1 must be > 0");
    assert_true(z[0] == 1.0 && z[1] == 2.0);
    fd_rk4_free(&s);
    assert_null(s);

    /* A refusing rhs cancels the step and leaves z as it was. */
    assert_ok(fd_rk4_create(&s, 2, refuse, NULL, NULL));
    assert_status(fd_rk4_step(s, 0.0, 2.0, z), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_rk4_step: the right-hand side returned 1 at t = 1");
    assert_true(z[0] == 1.0 && z[1] == 2.0);
    fd_rk4_free(&s);

    /* The Duffing stepper needs a Maxwell operator. */
    fd_frac *gl = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 1.0, gl, NULL));
    assert_status(fd_rk4_create_duffing(&s, m, NULL, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_rk4_create_duffing: model's operator is not a Maxwell bank "
                        "(backend is GL): use fd_newmark");
    assert_status(fd_rk4_create_duffing(&s, NULL, NULL, NULL), FD_ENULL);
    assert_status(fd_rk4_create_duffing(NULL, m, NULL, NULL), FD_ENULL);
    fd_duffing_free(&m);
    fd_frac_free(&gl);
}

static int stop_at_one(double d, double ddot, double t, double *force, double *dforce_dd,
                       double *dforce_dddot, void *user)
{
    (void)d;
    (void)ddot;
    (void)dforce_dd;
    (void)dforce_dddot;
    (void)user;
    *force = 0.0;
    return t >= 1.0 ? 7 : 0;
}

/* The system steppers' messages: the kernel's, under the public name. */
static void rk4_system_messages(void **state)
{
    (void)state;
    fd_frac *gl = NULL, *split = NULL;
    assert_ok(fd_frac_create_gl(&gl, 0.5, NULL));
    assert_ok(fd_frac_create_maxwell_split(&split, 0.5, 0.002, 50.0, 1e-8, NULL));
    fd_system *sys = NULL;
    fd_rk4 *s = NULL;
    assert_ok(fd_system_create(&sys, 1, NULL));
    assert_ok(fd_system_add_spring(sys, 0, FD_GROUND, 1.0, 0.0));
    assert_ok(fd_system_add_springpot(sys, 0, FD_GROUND, 1.0, gl));
    assert_status(fd_rk4_create_system(&s, sys, NULL, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_rk4_create_system: element 1 is a springpot on a GL operator, "
                        "not a Maxwell bank: use fd_newmark");
    fd_system_free(&sys);

    assert_ok(fd_system_create(&sys, 1, NULL));
    assert_ok(fd_system_add_element(sys, 0, FD_GROUND, stop_at_one, NULL));
    assert_ok(fd_rk4_create_system(&s, sys, NULL, NULL));
    double z[2] = {1.0, 0.0};
    assert_ok(fd_rk4_step(s, 0.0, 0.5, z));
    assert_status(fd_rk4_step(s, 0.5, 0.5, z), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(), "fd_rk4_step: a user element returned 7 at t = 1");
    fd_rk4_free(&s);
    fd_system_free(&sys);

    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 1.0, 0.0, split, NULL));
    assert_ok(fd_rk4_create_duffing(&s, m, NULL, NULL));
    size_t dim = 0;
    assert_ok(fd_rk4_dim(s, &dim));
    assert_true(dim <= 80);
    double zs[80] = {1.0};
    assert_status(fd_rk4_step(s, 0.0, 0.001, zs), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_rk4_step: h = 0.001 must be >= 0.002 (a split Maxwell bank's lag)");
    fd_rk4_free(&s);
    fd_duffing_free(&m);
    fd_frac_free(&split);
    fd_frac_free(&gl);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(generic_stepper_is_fourth_order),
        cmocka_unit_test(duffing_system_is_fourth_order),
        cmocka_unit_test(duffing_matches_the_banks_own_transfer_function),
        cmocka_unit_test(rk4_rejects_bad_input),
        cmocka_unit_test(rk4_system_messages),
    };
    return cmocka_run_group_tests_name("rk4", tests, NULL, NULL);
}
