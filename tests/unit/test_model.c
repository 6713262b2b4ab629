/* SPDX-License-Identifier: MIT */
/* Forcing and Duffing model handles: values, ownership, bad input. */
#include "fd_test.h"

#define SENTINEL 12345.0

static double ramp(double t, void *user)
{
    return *(const double *)user * t;
}

static void forcing_values(void **state)
{
    (void)state;
    fd_forcing *h = NULL, *cb = NULL;
    assert_ok(fd_forcing_create_harmonic(&h, 2.5, 0.7, NULL));
    double slope = 3.0, v;
    assert_ok(fd_forcing_create_callback(&cb, ramp, &slope, NULL));
    const double ts[] = {0.0, 0.3, 17.0, 1e4};
    for (size_t i = 0; i < 4; ++i) {
        assert_ok(fd_forcing_eval(h, ts[i], &v));
        assert_true(v == 2.5 * cos(0.7 * ts[i]));
        assert_ok(fd_forcing_eval(cb, ts[i], &v));
        assert_true(v == 3.0 * ts[i]);
    }
    fd_forcing_free(&h);
    fd_forcing_free(&cb);
    assert_null(h);
    fd_forcing_free(NULL);
}

static void forcing_rejects_bad_input(void **state)
{
    (void)state;
    fd_forcing *f = (fd_forcing *)(uintptr_t)0x1234;
    assert_status(fd_forcing_create_harmonic(NULL, 1.0, 1.0, NULL), FD_ENULL);
    assert_status(fd_forcing_create_harmonic(&f, NAN, 1.0, NULL), FD_ENOTFINITE);
    assert_status(fd_forcing_create_harmonic(&f, 1.0, INFINITY, NULL), FD_ENOTFINITE);
    assert_status(fd_forcing_create_harmonic(&f, 1.0, -1.0, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_callback(&f, NULL, NULL, NULL), FD_ENULL);
    assert_status(fd_forcing_create_callback(NULL, ramp, NULL, NULL), FD_ENULL);
    assert_ptr_equal(f, (fd_forcing *)(uintptr_t)0x1234);
    fd_forcing *h = NULL;
    assert_ok(fd_forcing_create_harmonic(&h, 1.0, 1.0, NULL));
    double v = SENTINEL;
    assert_status(fd_forcing_eval(NULL, 0.0, &v), FD_ENULL);
    assert_status(fd_forcing_eval(h, 0.0, NULL), FD_ENULL);
    assert_status(fd_forcing_eval(h, NAN, &v), FD_ENOTFINITE);
    assert_true(v == SENTINEL);
    fd_forcing_free(&h);
}

static void duffing_parameters_and_state(void **state)
{
    (void)state;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&op, 0.3, FD_FRAC_GRID_PAPER, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create(&m, 1.0, 2.0, -0.5, op, NULL));
    fd_frac_free(&op); /* the model owns a copy */
    double c, w0, e, s, x0, v0;
    assert_ok(fd_duffing_parameters(m, &c, &w0, &e, &s));
    assert_true(c == 1.0 && w0 == 2.0 && e == -0.5 && s == 1.0);
    assert_ok(fd_duffing_parameters(m, NULL, NULL, &e, NULL));
    assert_ok(fd_duffing_initial(m, &x0, &v0));
    assert_true(x0 == 0.0 && v0 == 0.0);
    assert_ok(fd_duffing_set_initial(m, 0.25, -1.5));
    size_t dim = 0;
    assert_ok(fd_duffing_state_size(m, &dim));
    assert_int_equal(dim, 302);
    double z[302];
    z[301] = SENTINEL;
    assert_ok(fd_duffing_initial_state(m, dim, z));
    assert_true(z[0] == 0.25 && z[1] == -1.5 && z[2] == 0.0 && z[301] == 0.0);
    assert_status(fd_duffing_initial_state(m, 301, z), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_duffing_initial_state: dim = 301 must be 302 (fd_duffing_state_size)");
    const fd_frac *own = NULL;
    assert_ok(fd_duffing_operator(m, &own));
    size_t n = 0;
    assert_ok(fd_frac_states(own, &n));
    assert_int_equal(n, 300);
    fd_duffing_free(&m);
    assert_null(m);
    fd_duffing_free(NULL);
}

static void physical_form_is_normalised(void **state)
{
    (void)state;
    /* m x'' + C D^a x + k x + eps x^3 = f  ->  c = C/m, w0 = sqrt(k/m), eps/m, s = 1/m */
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.6, NULL));
    fd_duffing *m = NULL;
    assert_ok(fd_duffing_create_physical(&m, 4.0, 2.0, 16.0, 8.0, op, NULL));
    double c, w0, e, s;
    assert_ok(fd_duffing_parameters(m, &c, &w0, &e, &s));
    assert_true(c == 0.5 && w0 == 2.0 && e == 2.0 && s == 0.25);
    size_t dim;
    assert_ok(fd_duffing_state_size(m, &dim));
    assert_int_equal(dim, 2);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void duffing_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *op = NULL;
    assert_ok(fd_frac_create_gl(&op, 0.6, NULL));
    fd_duffing *m = (fd_duffing *)(uintptr_t)0x1234;
    assert_status(fd_duffing_create(NULL, 1, 1, 1, op, NULL), FD_ENULL);
    assert_status(fd_duffing_create(&m, 1, 1, 1, NULL, NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_duffing_create: op is NULL");
    assert_status(fd_duffing_create(&m, NAN, 1, 1, op, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_duffing_create: c is NaN or infinite (nan)");
    assert_status(fd_duffing_create(&m, 1, INFINITY, 1, op, NULL), FD_ENOTFINITE);
    assert_status(fd_duffing_create(&m, 1, 1, NAN, op, NULL), FD_ENOTFINITE);
    assert_status(fd_duffing_create(&m, -1, 1, 1, op, NULL), FD_EDOMAIN);
    assert_status(fd_duffing_create(&m, 1, -1, 1, op, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_duffing_create: omega0 = -1 must be >= 0");
    assert_status(fd_duffing_create_physical(&m, 0, 1, 1, 1, op, NULL), FD_EDOMAIN);
    assert_status(fd_duffing_create_physical(&m, -2, 1, 1, 1, op, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_duffing_create_physical: m = -2 must be > 0");
    assert_status(fd_duffing_create_physical(&m, 1, -1, 1, 1, op, NULL), FD_EDOMAIN);
    assert_status(fd_duffing_create_physical(&m, 1, 1, -1, 1, op, NULL), FD_EDOMAIN);
    assert_status(fd_duffing_create_physical(&m, 1e-310, 1, 1e10, 1, op, NULL), FD_EDOMAIN);
    assert_status(fd_duffing_create_physical(&m, NAN, 1, 1, 1, op, NULL), FD_ENOTFINITE);
    assert_ptr_equal(m, (fd_duffing *)(uintptr_t)0x1234);
    fd_duffing *ok = NULL;
    assert_ok(fd_duffing_create(&ok, 0, 0, 0, op, NULL)); /* undamped, no spring: allowed */
    assert_status(fd_duffing_set_initial(ok, NAN, 0), FD_ENOTFINITE);
    assert_status(fd_duffing_set_initial(NULL, 0, 0), FD_ENULL);
    double x0 = SENTINEL, v0 = SENTINEL;
    assert_status(fd_duffing_initial(ok, NULL, &v0), FD_ENULL);
    assert_ok(fd_duffing_initial(ok, &x0, &v0));
    assert_true(x0 == 0.0 && v0 == 0.0);
    assert_status(fd_duffing_parameters(NULL, NULL, NULL, NULL, NULL), FD_ENULL);
    const fd_frac *view = NULL;
    assert_status(fd_duffing_operator(ok, NULL), FD_ENULL);
    assert_status(fd_duffing_operator(NULL, &view), FD_ENULL);
    size_t dim;
    assert_status(fd_duffing_state_size(NULL, &dim), FD_ENULL);
    double z[2];
    assert_status(fd_duffing_initial_state(ok, 2, NULL), FD_ENULL);
    assert_ok(fd_duffing_initial_state(ok, 2, z));
    fd_duffing_free(&ok);
    fd_frac_free(&op);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(forcing_values),
        cmocka_unit_test(forcing_rejects_bad_input),
        cmocka_unit_test(duffing_parameters_and_state),
        cmocka_unit_test(physical_form_is_normalised),
        cmocka_unit_test(duffing_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("model", tests, NULL, NULL);
}
