/* SPDX-License-Identifier: MIT */
/* Linear-acceleration Newmark on the GL series: order, steady state, Newton. */
#include "fd_test.h"

#define PI 3.14159265358979323846

static double forced_solution(double w, double F, double W, double x0, double v0, double t)
{
    const double p = F / (w * w - W * W);
    return (x0 - p) * cos(w * t) + v0 / w * sin(w * t) + p * cos(W * t);
}

typedef struct rig {
    fd_frac *op;
    fd_duffing *model;
    fd_forcing *forcing;
} rig;

static void rig_make(rig *r, double a, double c, double w0, double eps, double amp, double W)
{
    assert_ok(fd_frac_create_gl(&r->op, a, NULL));
    assert_ok(fd_duffing_create(&r->model, c, w0, eps, r->op, NULL));
    assert_ok(fd_forcing_create_harmonic(&r->forcing, amp, W, NULL));
}

static void rig_free(rig *r)
{
    fd_forcing_free(&r->forcing);
    fd_duffing_free(&r->model);
    fd_frac_free(&r->op);
}

static double undamped_error(double dt)
{
    rig r;
    rig_make(&r, 0.5, 0.0, 2.0, 0.0, 0.5, 1.3);
    assert_ok(fd_duffing_set_initial(r.model, 0.3, -0.2));
    fd_newmark *s = NULL;
    assert_ok(fd_newmark_create(&s, r.model, r.forcing, dt, NULL));
    const int steps = (int)llround(5.0 / dt);
    for (int i = 0; i < steps; ++i)
        assert_ok(fd_newmark_step(s));
    double t, x;
    assert_ok(fd_newmark_state(s, &t, &x, NULL, NULL));
    assert_close(t, 5.0, 1e-12, 0.0);
    fd_newmark_free(&s);
    rig_free(&r);
    return fabs(x - forced_solution(2.0, 0.5, 1.3, 0.3, -0.2, 5.0));
}

static void undamped_newmark_is_second_order(void **state)
{
    (void)state;
    /* c = 0 leaves x'' + 4x = 0.5 cos(1.3 t), solved exactly: the linear-
     * acceleration method is second order (measured 2.000 over these steps,
     * errors 6.6e-5 .. 1.0e-6); bound 0.1. */
    double prev = undamped_error(0.02);
    for (int k = 1; k <= 3; ++k) {
        const double err = undamped_error(0.02 / (1 << k));
        const double order = log2(prev / err);
        print_message("# dt = %g: error %.3g, order %.3f\n", 0.02 / (1 << k), err, order);
        if (fabs(order - 2.0) > 0.1)
            fail_msg("observed order %.3f at dt = %g", order, 0.02 / (1 << k));
        prev = err;
    }
}

/* Late amplitude and phase lag of the linear fractional oscillator. */
static void steady_state(double a, double W, double dt, double t_end, double *amp, double *lag)
{
    rig r;
    rig_make(&r, a, 1.0, 1.0, 0.0, 1.0, W);
    fd_driver *d = NULL;
    assert_ok(fd_driver_create(&d, r.model, dt, NULL));
    fd_method method;
    assert_ok(fd_driver_method(d, &method));
    assert_int_equal(method, FD_METHOD_NEWMARK);
    fd_test_fit fit = {.omega = W, .t_from = t_end - 4.0 * 2.0 * PI / W};
    assert_ok(fd_driver_set_output(d, 1, fd_test_fit_output, &fit));
    assert_ok(fd_driver_run(d, r.forcing, t_end));
    fd_test_fit_result(&fit, amp, lag);
    fd_driver_free(&d);
    rig_free(&r);
}

static void harmonic_steady_state_matches_transfer_function(void **state)
{
    (void)state;
    /* GL-Newmark is first order: at dt = 0.01, t = 100 the measured
     * amplitude errors are -1.1e-4 .. +3.7e-3 (worst a = 0.6, W = 2) and
     * phase errors <= 1.4e-3 rad against the exact H(W). Bounds 6e-3 and
     * 3e-3 leave a factor 1.6-2; a wrong sign of the memory term is off by
     * tens of percent. */
    const double as[] = {0.3, 0.6}, Ws[] = {0.7, 2.0};
    for (int ia = 0; ia < 2; ++ia)
        for (int iw = 0; iw < 2; ++iw) {
            double amp, lag, ref_amp, ref_lag;
            steady_state(as[ia], Ws[iw], 0.01, 100.0, &amp, &lag);
            fd_test_exact_transfer(1.0, 1.0, as[ia], Ws[iw], &ref_amp, &ref_lag);
            print_message("# a = %.1f W = %.1f: amplitude error %+.2e, phase error %+.2e\n",
                          as[ia], Ws[iw], amp / ref_amp - 1.0, lag - ref_lag);
            assert_close(amp, ref_amp, 0.0, 6e-3);
            assert_close(lag, ref_lag, 3e-3, 0.0);
        }
}

static void steady_state_error_is_first_order_in_dt(void **state)
{
    (void)state;
    /* The amplitude error halves with dt (measured 7.27e-3, 3.67e-3,
     * 1.85e-3 at a = 0.6, W = 2): order within 0.1 of 1. */
    double ref_amp, ref_lag, amp, lag;
    fd_test_exact_transfer(1.0, 1.0, 0.6, 2.0, &ref_amp, &ref_lag);
    steady_state(0.6, 2.0, 0.02, 100.0, &amp, &lag);
    double prev = fabs(amp - ref_amp);
    for (int k = 1; k <= 2; ++k) {
        steady_state(0.6, 2.0, 0.02 / (1 << k), 100.0, &amp, &lag);
        const double err = fabs(amp - ref_amp);
        const double order = log2(prev / err);
        if (fabs(order - 1.0) > 0.1)
            fail_msg("observed order %.3f at dt = %g", order, 0.02 / (1 << k));
        prev = err;
    }
}

static void newton_solves_the_equation_of_motion(void **state)
{
    (void)state;
    /* With Newton the step satisfies both the linear-acceleration kinematics
     *     x_{i+1} = x_i + h v_i + h^2/3 a_i + h^2/6 a_{i+1}
     * and the equation of motion (from which a_{i+1} is computed) to
     * rounding; the one-shot tangent leaves a residual of order
     * eps x dx^2 / inertia. Stiff cubic spring, large motion. */
    rig r;
    rig_make(&r, 0.6, 1.0, 1.0, 4.0, 3.0, 1.2);
    double worst[2] = {0.0, 0.0};
    for (int use_newton = 0; use_newton < 2; ++use_newton) {
        fd_newmark *s = NULL;
        const double h = 0.01;
        assert_ok(fd_newmark_create(&s, r.model, r.forcing, h, NULL));
        if (use_newton)
            assert_ok(fd_newmark_set_newton(s, 20, 1e-14));
        double x, v, a, x1, a1, v1;
        assert_ok(fd_newmark_state(s, NULL, &x, &v, &a));
        for (int i = 0; i < 2000; ++i) {
            assert_ok(fd_newmark_step(s));
            assert_ok(fd_newmark_state(s, NULL, &x1, &v1, &a1));
            const double kin = x + h * v + h * h / 3.0 * a + h * h / 6.0 * a1;
            worst[use_newton] = fmax(worst[use_newton], fabs(x1 - kin));
            x = x1;
            v = v1;
            a = a1;
        }
        fd_newmark_free(&s);
    }
    print_message("# kinematic residual: tangent %.3g, Newton %.3g\n", worst[0], worst[1]);
    assert_true(worst[1] < 1e-12);
    assert_true(worst[0] > 100.0 * worst[1]);
    rig_free(&r);
}

static void reset_reproduces_the_run(void **state)
{
    (void)state;
    rig r;
    rig_make(&r, 0.3, 1.0, 1.0, 2.0, 1.0, 0.9);
    assert_ok(fd_duffing_set_initial(r.model, 0.1, 0.2));
    fd_newmark *s = NULL;
    assert_ok(fd_newmark_create(&s, r.model, r.forcing, 0.01, NULL));
    double first[3], again[3], t;
    for (int i = 0; i < 1500; ++i) /* crosses the history's first growth */
        assert_ok(fd_newmark_step(s));
    assert_ok(fd_newmark_state(s, &t, &first[0], &first[1], &first[2]));
    assert_ok(fd_newmark_reset(s));
    assert_ok(fd_newmark_state(s, &t, &again[0], &again[1], NULL));
    assert_true(t == 0.0 && again[0] == 0.1 && again[1] == 0.2);
    for (int i = 0; i < 1500; ++i)
        assert_ok(fd_newmark_step(s));
    assert_ok(fd_newmark_state(s, &t, &again[0], &again[1], &again[2]));
    assert_true(first[0] == again[0] && first[1] == again[1] && first[2] == again[2]);
    assert_close(t, 15.0, 1e-12, 0.0);
    fd_newmark_free(&s);
    rig_free(&r);
}

static void failed_history_growth_changes_nothing(void **state)
{
    (void)state;
    fd_test_heap heap = {0, 0, -1, 0};
    fd_allocator *hook = NULL;
    assert_ok(fd_allocator_create(&hook, fd_test_malloc, fd_test_realloc, fd_test_free, &heap));
    rig r;
    rig_make(&r, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0);
    fd_newmark *s = NULL, *ref = NULL;
    assert_ok(fd_newmark_create(&s, r.model, r.forcing, 0.01, hook));
    assert_ok(fd_newmark_create(&ref, r.model, r.forcing, 0.01, NULL));
    for (int i = 0; i < 1023; ++i) {
        assert_ok(fd_newmark_step(s));
        assert_ok(fd_newmark_step(ref));
    }
    heap.max_bytes = 1;
    assert_status(fd_newmark_step(s), FD_ENOMEM);
    assert_string_equal(fd_last_error_message(), "fd_newmark_step: out of memory");
    heap.max_bytes = 0;
    assert_ok(fd_newmark_step(s));
    assert_ok(fd_newmark_step(ref));
    double x, xr, t;
    assert_ok(fd_newmark_state(s, &t, &x, NULL, NULL));
    assert_ok(fd_newmark_state(ref, NULL, &xr, NULL, NULL));
    assert_true(x == xr);
    assert_close(t, 10.24, 1e-12, 0.0);
    fd_newmark_free(&s);
    fd_newmark_free(&ref);
    rig_free(&r);
    fd_allocator_free(&hook);
    assert_int_equal(heap.live, 0);
}

static void newmark_rejects_bad_input(void **state)
{
    (void)state;
    fd_frac *mw = NULL;
    assert_ok(fd_frac_create_maxwell_grid(&mw, 0.5, FD_FRAC_GRID_PAPER, NULL));
    fd_duffing *wrong = NULL;
    assert_ok(fd_duffing_create(&wrong, 1.0, 1.0, 1.0, mw, NULL));
    rig r;
    rig_make(&r, 0.5, 1.0, 1.0, 1.0, 1.0, 1.0);
    fd_newmark *s = (fd_newmark *)(uintptr_t)0x1234;
    assert_status(fd_newmark_create(&s, wrong, NULL, 0.01, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_create: model's operator is not GL (backend is Maxwell): "
                        "use fd_rk4");
    assert_status(fd_newmark_create(NULL, r.model, NULL, 0.01, NULL), FD_ENULL);
    assert_status(fd_newmark_create(&s, NULL, NULL, 0.01, NULL), FD_ENULL);
    assert_status(fd_newmark_create(&s, r.model, NULL, 0.0, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(), "fd_newmark_create: dt = 0 must be > 0");
    assert_status(fd_newmark_create(&s, r.model, NULL, NAN, NULL), FD_ENOTFINITE);
    assert_string_equal(fd_last_error_message(), "fd_newmark_create: dt is NaN or infinite (nan)");
    assert_ptr_equal(s, (fd_newmark *)(uintptr_t)0x1234);
    assert_ok(fd_newmark_create(&s, r.model, NULL, 0.01, NULL));
    assert_status(fd_newmark_set_newton(s, 5, 0.0), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_set_newton: tol = 0 must be > 0 (max_iter = 5)");
    assert_status(fd_newmark_set_newton(s, 5, NAN), FD_ENOTFINITE);
    assert_status(fd_newmark_set_newton(NULL, 5, 1e-10), FD_ENULL);
    assert_ok(fd_newmark_set_newton(s, 0, 0.0)); /* off needs no tolerance */
    assert_status(fd_newmark_step(NULL), FD_ENULL);
    assert_string_equal(fd_last_error_message(), "fd_newmark_step: stepper is NULL");
    assert_status(fd_newmark_reset(NULL), FD_ENULL);
    assert_status(fd_newmark_state(NULL, NULL, NULL, NULL, NULL), FD_ENULL);
    /* Free vibration from rest stays at rest. */
    for (int i = 0; i < 10; ++i)
        assert_ok(fd_newmark_step(s));
    double x, v;
    assert_ok(fd_newmark_state(s, NULL, &x, &v, NULL));
    assert_true(x == 0.0 && v == 0.0);
    fd_newmark_free(&s);
    fd_newmark_free(NULL);
    rig_free(&r);
    fd_duffing_free(&wrong);
    fd_frac_free(&mw);
}

/* Returns *(int *)user from t >= 1 on (and from the start when negative). */
static int stop_late(double d, double ddot, double t, double *force, double *dforce_dd,
                     double *dforce_dddot, void *user)
{
    (void)ddot;
    (void)dforce_dddot;
    const int code = *(const int *)user;
    *force = d;
    *dforce_dd = 1.0;
    return t >= 1.0 || code < 0 ? code : 0;
}

/* The messages of a system's stepper: its user elements, its backends. */
static void newmark_system_messages(void **state)
{
    (void)state;
    int code = 7;
    fd_system *sys = NULL;
    fd_newmark *s = NULL;
    assert_ok(fd_system_create(&sys, 1, NULL));
    assert_ok(fd_system_add_element(sys, 0, FD_GROUND, stop_late, &code));
    assert_ok(fd_newmark_create_system(&s, sys, NULL, 0.5, NULL));
    assert_ok(fd_newmark_step(s));
    assert_status(fd_newmark_step(s), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_step: a user element returned 7 at t = 1");
    /* It failed in the accelerations at t = 1, which are lost: the stepper
     * is spent until a reset, even once the element would succeed (it
     * stepped on from the lost accelerations before). */
    code = 0;
    assert_status(fd_newmark_step(s), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_step: a user element stopped the stepper: call "
                        "fd_newmark_reset");
    double x[2];
    assert_status(fd_newmark_system_state(s, NULL, 2, x, NULL, NULL), FD_ESIZE);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_system_state: dofs = 2, the system has 1");
    code = -2;
    assert_status(fd_newmark_reset(s), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_reset: a user element returned -2 at t = 0");
    assert_status(fd_newmark_step(s), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_step: a user element stopped the stepper: call "
                        "fd_newmark_reset");
    fd_newmark_free(&s);
    assert_status(fd_newmark_create_system(&s, sys, NULL, 0.5, NULL), FD_ECANCELLED);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_create_system: a user element returned -2 at t = 0");
    fd_system_free(&sys);

    fd_frac *bank = NULL;
    assert_ok(fd_frac_create_maxwell_log(&bank, 0.5, 8, 1e-2, 10.0, NULL));
    assert_ok(fd_system_create(&sys, 1, NULL));
    assert_ok(fd_system_add_springpot(sys, 0, FD_GROUND, 1.0, bank));
    assert_status(fd_newmark_create_system(&s, sys, NULL, 0.01, NULL), FD_EBACKEND);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_create_system: element 0 is a Maxwell-bank springpot: "
                        "use fd_rk4");
    assert_status(fd_newmark_create_system(&s, sys, NULL, -1.0, NULL), FD_EDOMAIN);
    assert_string_equal(fd_last_error_message(),
                        "fd_newmark_create_system: dt = -1 must be > 0");
    fd_system_free(&sys);
    fd_frac_free(&bank);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(undamped_newmark_is_second_order),
        cmocka_unit_test(harmonic_steady_state_matches_transfer_function),
        cmocka_unit_test(steady_state_error_is_first_order_in_dt),
        cmocka_unit_test(newton_solves_the_equation_of_motion),
        cmocka_unit_test(reset_reproduces_the_run),
        cmocka_unit_test(failed_history_growth_changes_nothing),
        cmocka_unit_test(newmark_rejects_bad_input),
        cmocka_unit_test(newmark_system_messages),
    };
    return cmocka_run_group_tests_name("newmark", tests, NULL, NULL);
}
