/* SPDX-License-Identifier: MIT */
/* Tabulated loads: interpolation exactness and order, the record's edges,
 * copies, bad input. */
#include <string.h>

#include "fd_test.h"

static fd_forcing *table_of(double (*fn)(double), size_t n, double t0, double t1, int uniform,
                            fd_interp interp)
{
    double *t = malloc(n * sizeof *t), *f = malloc(n * sizeof *f);
    assert_non_null(t);
    assert_non_null(f);
    for (size_t i = 0; i < n; ++i) {
        const double u = (double)i / (double)(n - 1);
        /* non-uniform: denser at the start, still strictly increasing */
        t[i] = t0 + (t1 - t0) * (uniform ? u : u * (0.5 + 0.5 * u));
        f[i] = fn(t[i]);
    }
    fd_forcing *fc = NULL;
    assert_ok(fd_forcing_create_table(&fc, n, t, f, interp, NULL));
    free(t);
    free(f);
    return fc;
}

static double line(double t) { return 3.0 - 2.0 * t; }
static double cubic_poly(double t) { return 1.0 + t - 0.5 * t * t + 0.1 * t * t * t; }
static double smooth(double t) { return sin(1.3 * t) + 0.5 * cos(0.4 * t); }

static double max_error(fd_forcing *fc, double (*fn)(double), double t0, double t1)
{
    double worst = 0.0;
    for (int i = 0; i <= 997; ++i) {
        const double t = t0 + (t1 - t0) * i / 997.0;
        double v;
        assert_ok(fd_forcing_eval(fc, t, &v));
        worst = fmax(worst, fabs(v - fn(t)));
    }
    return worst;
}

static void linear_data_is_reproduced_exactly(void **state)
{
    (void)state;
    /* Both interpolants are exact on straight lines (the natural spline's
     * second derivatives are then 0), uniform or not: rounding only. */
    for (int uniform = 0; uniform < 2; ++uniform) {
        fd_forcing *lin = table_of(line, 37, 0.0, 10.0, uniform, FD_INTERP_LINEAR);
        fd_forcing *cub = table_of(line, 37, 0.0, 10.0, uniform, FD_INTERP_CUBIC);
        assert_true(max_error(lin, line, 0.0, 10.0) < 1e-13);
        assert_true(max_error(cub, line, 0.0, 10.0) < 1e-13);
        fd_forcing_free(&lin);
        fd_forcing_free(&cub);
    }
}

static void interpolation_orders_on_smooth_data(void **state)
{
    (void)state;
    /* Doubling the samples divides the error by 4 (linear) and by 16 (the
     * cubic spline, measured away from the ends, where the natural end
     * condition costs accuracy). Measured orders 2.00 and 3.9-4.0; bounds
     * [1.9, 2.1] and >= 3.7. */
    double prev_lin = 0.0, prev_cub = 0.0;
    for (int k = 0; k < 3; ++k) {
        const size_t n = (size_t)(50 << k) + 1;
        fd_forcing *lin = table_of(smooth, n, 0.0, 20.0, 1, FD_INTERP_LINEAR);
        fd_forcing *cub = table_of(smooth, n, 0.0, 20.0, 1, FD_INTERP_CUBIC);
        const double el = max_error(lin, smooth, 0.0, 20.0);
        const double ec = max_error(cub, smooth, 4.0, 16.0);
        if (k > 0) {
            const double ol = log2(prev_lin / el), oc = log2(prev_cub / ec);
            print_message("# n = %zu: linear error %.3g (order %.2f), cubic %.3g (order %.2f)\n",
                          n, el, ol, ec, oc);
            assert_true(ol > 1.9 && ol < 2.1);
            assert_true(oc >= 3.7);
        }
        prev_lin = el;
        prev_cub = ec;
        fd_forcing_free(&lin);
        fd_forcing_free(&cub);
    }
    /* A cubic polynomial: the spline is exact in the interior up to the
     * natural end condition's influence, which decays geometrically. */
    fd_forcing *cub = table_of(cubic_poly, 201, 0.0, 10.0, 1, FD_INTERP_CUBIC);
    assert_true(max_error(cub, cubic_poly, 3.0, 7.0) < 1e-9);
    fd_forcing_free(&cub);
}

static void outside_the_record_the_load_is_zero(void **state)
{
    (void)state;
    const double t[] = {1.0, 2.0, 4.0}, f[] = {5.0, 7.0, -1.0};
    fd_forcing *fc = NULL;
    assert_ok(fd_forcing_create_table(&fc, 3, t, f, FD_INTERP_LINEAR, NULL));
    double v;
    assert_ok(fd_forcing_eval(fc, 0.999, &v));
    assert_true(v == 0.0);
    assert_ok(fd_forcing_eval(fc, 4.001, &v));
    assert_true(v == 0.0);
    assert_ok(fd_forcing_eval(fc, 1.0, &v));
    assert_true(v == 5.0);
    assert_ok(fd_forcing_eval(fc, 4.0, &v));
    assert_true(v == -1.0);
    assert_ok(fd_forcing_eval(fc, 3.0, &v));
    assert_close(v, 3.0, 1e-15, 0.0);
    /* Out-of-order reads (the interval cache) give the same values. */
    assert_ok(fd_forcing_eval(fc, 1.5, &v));
    assert_close(v, 6.0, 1e-15, 0.0);
    fd_forcing *copy = NULL;
    assert_ok(fd_forcing_clone(fc, &copy));
    fd_forcing_free(&fc);
    assert_ok(fd_forcing_eval(copy, 3.0, &v));
    assert_close(v, 3.0, 1e-15, 0.0);
    fd_forcing_free(&copy);
}

static void table_rejects_bad_input(void **state)
{
    (void)state;
    const double t[] = {0.0, 1.0, 2.0}, f[] = {1.0, 2.0, 3.0};
    const double t_flat[] = {0.0, 1.0, 1.0}, t_back[] = {0.0, 2.0, 1.0}, t_nan[] = {0.0, NAN, 2.0};
    const double f_inf[] = {1.0, INFINITY, 3.0};
    fd_forcing *fc = (fd_forcing *)(uintptr_t)0x1234;
    assert_status(fd_forcing_create_table(NULL, 3, t, f, FD_INTERP_LINEAR, NULL), FD_ENULL);
    assert_status(fd_forcing_create_table(&fc, 3, NULL, f, FD_INTERP_LINEAR, NULL), FD_ENULL);
    assert_status(fd_forcing_create_table(&fc, 3, t, NULL, FD_INTERP_LINEAR, NULL), FD_ENULL);
    assert_status(fd_forcing_create_table(&fc, 1, t, f, FD_INTERP_LINEAR, NULL), FD_ESIZE);
    assert_status(fd_forcing_create_table(&fc, SIZE_MAX, t, f, FD_INTERP_LINEAR, NULL), FD_ESIZE);
    assert_status(fd_forcing_create_table(&fc, 3, t_flat, f, FD_INTERP_LINEAR, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_table: t[2] = 1 must be > t[1] = 1 (times increase)");
    assert_status(fd_forcing_create_table(&fc, 3, t_back, f, FD_INTERP_CUBIC, NULL), FD_EDOMAIN);
    assert_status(fd_forcing_create_table(&fc, 3, t_nan, f, FD_INTERP_LINEAR, NULL), FD_ENOTFINITE);
    assert_status(fd_forcing_create_table(&fc, 3, t, f_inf, FD_INTERP_LINEAR, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_table: f[1] is NaN or infinite (inf)");
    assert_status(fd_forcing_create_table(&fc, 3, t, f, (fd_interp)9, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_forcing_create_table: interp = 9 is not FD_INTERP_LINEAR or "
                        "FD_INTERP_CUBIC");
    assert_ptr_equal(fc, (fd_forcing *)(uintptr_t)0x1234);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(linear_data_is_reproduced_exactly),
        cmocka_unit_test(interpolation_orders_on_smooth_data),
        cmocka_unit_test(outside_the_record_the_load_is_zero),
        cmocka_unit_test(table_rejects_bad_input),
    };
    return cmocka_run_group_tests_name("table", tests, NULL, NULL);
}
