/* SPDX-License-Identifier: MIT */
/* The driver: output cadence, divergence, cancellation, bad input. */
#include "fd_test.h"

typedef struct log_rows {
    size_t n, stop_after;
    double t[64], x[64];
} log_rows;

static int record(double t, double x, double v, void *user)
{
    (void)v;
    log_rows *r = user;
    if (r->n < 64) {
        r->t[r->n] = t;
        r->x[r->n] = x;
    }
    ++r->n;
    return r->stop_after && r->n >= r->stop_after;
}

static void make_model(fd_frac_backend backend, double eps, fd_frac **op, fd_duffing **m)
{
    if (backend == FD_FRAC_GL)
        assert_ok(fd_frac_create_gl(op, 0.5, NULL));
    else
        assert_ok(fd_frac_create_maxwell_grid(op, 0.5, FD_FRAC_GRID_PAPER, NULL));
    assert_ok(fd_duffing_create(m, 1.0, 1.0, eps, *op, NULL));
}

static void output_every_k_steps_from_zero(void **state)
{
    (void)state;
    const fd_frac_backend backends[] = {FD_FRAC_MAXWELL, FD_FRAC_GL};
    for (int b = 0; b < 2; ++b) {
        fd_frac *op;
        fd_duffing *m;
        make_model(backends[b], 1.0, &op, &m);
        assert_ok(fd_duffing_set_initial(m, 0.5, 0.0));
        fd_driver *d = NULL;
        assert_ok(fd_driver_create(&d, m, 0.005, NULL));
        log_rows rows = {0};
        assert_ok(fd_driver_set_output(d, 7, record, &rows));
        assert_ok(fd_driver_run(d, NULL, 0.5)); /* 100 steps: rows at 0, 7, ..., 98 */
        assert_int_equal(rows.n, 15);
        assert_true(rows.t[0] == 0.0 && rows.x[0] == 0.5);
        for (size_t i = 0; i < rows.n; ++i)
            assert_close(rows.t[i], 0.035 * (double)i, 1e-12, 0.0);
        double t, x;
        assert_ok(fd_driver_state(d, &t, &x, NULL));
        assert_close(t, 0.5, 1e-12, 0.0);
        /* t_end = 0: only the initial state. */
        rows.n = 0;
        assert_ok(fd_driver_run(d, NULL, 0.0));
        assert_int_equal(rows.n, 1);
        /* A run that is not a whole number of steps rounds to the nearest. */
        rows.n = 0;
        assert_ok(fd_driver_set_output(d, 1, record, &rows));
        assert_ok(fd_driver_run(d, NULL, 0.0274)); /* 5.48 steps -> 5 */
        assert_int_equal(rows.n, 6);
        fd_driver_free(&d);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

static void softening_spring_diverges_cleanly(void **state)
{
    (void)state;
    /* eps < 0: past x = sqrt(w0^2 / -eps) the spring pushes outwards and x
     * runs away in finite time. The run must stop with FD_EDIVERGED, not
     * hand NaN to the caller. */
    const fd_frac_backend backends[] = {FD_FRAC_MAXWELL, FD_FRAC_GL};
    for (int b = 0; b < 2; ++b) {
        fd_frac *op;
        fd_duffing *m;
        make_model(backends[b], -1.0, &op, &m);
        fd_forcing *f = NULL;
        assert_ok(fd_forcing_create_harmonic(&f, 5.0, 0.5, NULL));
        fd_driver *d = NULL;
        assert_ok(fd_driver_create(&d, m, 0.002, NULL));
        log_rows rows = {0};
        assert_ok(fd_driver_set_output(d, 100, record, &rows));
        assert_status(fd_driver_run(d, f, 100.0), FD_EDIVERGED);
        double t, x, v;
        assert_ok(fd_driver_state(d, &t, &x, NULL));
        char said[64];
        snprintf(said, sizeof said, "fd_driver_run: the state diverged at t = %g (", t);
        assert_memory_equal(fd_last_error_message(), said, strlen(said));
        assert_true(t > 0.0 && t < 100.0);
        for (size_t i = 0; i < rows.n && i < 64; ++i)
            assert_true(isfinite(rows.x[i]));
        /* A tighter bound stops it earlier. */
        double t_loose = t;
        assert_ok(fd_driver_set_bound(d, 3.0));
        assert_status(fd_driver_run(d, f, 100.0), FD_EDIVERGED);
        assert_ok(fd_driver_state(d, &t, &x, &v));
        assert_true(t <= t_loose);
        assert_true(isfinite(x) && isfinite(v) && (fabs(x) > 3.0 || fabs(v) > 3.0));
        fd_driver_free(&d);
        fd_forcing_free(&f);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

static void output_callback_can_stop_the_run(void **state)
{
    (void)state;
    fd_frac *op;
    fd_duffing *m;
    make_model(FD_FRAC_GL, 0.0, &op, &m);
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, m, 0.1, NULL));
    log_rows rows = {.stop_after = 3};
    assert_ok(fd_driver_set_output(d, 2, record, &rows));
    assert_status(fd_driver_run(d, NULL, 10.0), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_driver_run: the output callback stopped the run at t = 0.4");
    assert_int_equal(rows.n, 3);
    double t;
    assert_ok(fd_driver_state(d, &t, NULL, NULL));
    assert_close(t, 0.4, 1e-12, 0.0);
    fd_driver_free(&d);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void driver_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *op;
    fd_duffing *m;
    make_model(FD_FRAC_MAXWELL, 0.0, &op, &m);
    fd_driver *d = (fd_driver *)(uintptr_t)0x1234;
    assert_status(fd_driver_create(NULL, m, 0.1, NULL), FD_ENULL);
    assert_status(fd_driver_create(&d, NULL, 0.1, NULL), FD_ENULL);
    assert_status(fd_driver_create(&d, m, 0.0, NULL), FD_EDOMAIN);
    assert_status(fd_driver_create(&d, m, -1.0, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_driver_create: dt = -1 must be > 0");
    assert_status(fd_driver_create(&d, m, NAN, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_driver_create: dt is NaN or infinite (nan)");
    /* Paper grid: r_max = 400, so RK4 needs dt <= 2.785 / 400 = 0.00696;
     * beyond, the driver takes ETD-RK4 (tests/unit/test_etd4.c). */
    assert_ptr_equal(d, (fd_driver *)(uintptr_t)0x1234);
    assert_ok(fd_driver_create(&d, m, 0.005, NULL));
    fd_method method;
    assert_ok(fd_driver_method(d, &method));
    assert_int_equal(method, FD_METHOD_RK4);
    assert_status(fd_driver_method(NULL, &method), FD_ENULL);
    assert_status(fd_driver_set_output(d, 0, record, NULL), FD_ESIZE);
    assert_status(fd_driver_set_output(NULL, 1, record, NULL), FD_ENULL);
    assert_status(fd_driver_set_bound(d, 0.0), FD_EDOMAIN);
    assert_status(fd_driver_set_bound(d, INFINITY), FD_ENOTFINITE);
    assert_status(fd_driver_set_newton(d, 5, 1e-10), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_driver_set_newton: the method is RK4: Newton needs Newmark");
    assert_status(fd_driver_run(d, NULL, -1.0), FD_EDOMAIN);
    assert_status(fd_driver_run(d, NULL, NAN), FD_ENOTFINITE);
    assert_status(fd_driver_run(d, NULL, 1e300), FD_ESIZE);
    assert_status(fd_driver_run(NULL, NULL, 1.0), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_driver_run: driver is NULL");
    assert_status(fd_driver_state(NULL, NULL, NULL, NULL), FD_ENULL);
    fd_driver_free(&d);
    assert_null(d);
    fd_driver_free(NULL);
    /* dt = 0.01: r_max dt = 4, past RK4's 2.785; the driver took ETD-RK4. */
    assert_ok(fd_driver_create(&d, m, 0.01, NULL));
    assert_status(fd_driver_set_method(d, FD_METHOD_RK4), FD_EUNSTABLE);
    assert_string_equal(fd_last_error_message(),
                        "fd_driver_set_method: RK4 is unstable here: r_max dt = 4 > 2.785 "
                        "(use ETD-RK4 or dt <= 0.0069625)");
    fd_driver_free(&d);
    fd_duffing_free(&m);
    fd_frac_free(&op);
}

static void driver_uses_its_allocator(void **state)
{
    (void)state;
    /* Every run's stepper and state come from the driver's hook, and a
     * failure there is reported, for both methods. */
    const fd_frac_backend backends[] = {FD_FRAC_MAXWELL, FD_FRAC_GL};
    for (int b = 0; b < 2; ++b) {
        fd_frac *op;
        fd_duffing *m;
        make_model(backends[b], 0.0, &op, &m);
        fd_test_heap heap = {0, 0, -1, 0};
        fd_allocator *hook = NULL;
        assert_ok(fd_allocator_create(&hook, fd_test_malloc, fd_test_realloc, fd_test_free,
                                      &heap));
        fd_driver *d = NULL;
        assert_ok(fd_driver_create(&d, m, 0.005, hook));
        assert_ok(fd_driver_run(d, NULL, 1.0));
        const long calls_before = heap.calls;
        heap.fail_at = heap.calls; /* the next allocation fails */
        assert_status(fd_driver_run(d, NULL, 1.0), FD_ENOMEM);
        assert_true(heap.calls > calls_before);
        heap.fail_at = -1;
        fd_driver_free(&d);
        fd_allocator_free(&hook);
        assert_int_equal(heap.live, 0);
        fd_duffing_free(&m);
        fd_frac_free(&op);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(output_every_k_steps_from_zero),
        cmocka_unit_test(softening_spring_diverges_cleanly),
        cmocka_unit_test(output_callback_can_stop_the_run),
        cmocka_unit_test(driver_rejects_bad_input),
        cmocka_unit_test(driver_uses_its_allocator),
    };
    return cmocka_run_group_tests_name("driver", tests, NULL, NULL);
}
